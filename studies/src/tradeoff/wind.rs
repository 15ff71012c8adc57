//! Stage `wind`: the wind column's time step and cells, implicit against explicit.
//!
//! # The problem
//!
//! The column of the scene's `wind` section starts at its clean-air steady profile, the log law
//! (which the discretization reproduces to rounding on every grid: the stage checks it and notes the
//! largest deviation). At `t = 0` saltation switches on: the grains take over part of the stress
//! near the bed, with the air-borne stress `τ_air = ρ_a v*² (1 − βλ/(y + λ))²` of the wind crate's
//! grid-convergence test (β = ½, λ = 5 mm; the drag in each cell is the exact jump of `τ_air` across
//! it), and the wind near the bed slows, in about 15 ms at 1 mm and 0.2 s at 1 cm. The stage
//! integrates this transient for `T` (50 ms; 10 ms in quick mode) and compares the profile at `T`:
//!
//! - **time step** (80 cells, the scene's grid): backward Euler and Crank–Nicolson at `Δt` from
//!   1e-5 to 1e-3 s, and forward Euler at fractions of its stability bound, against Crank–Nicolson
//!   at `Δt = 1e-6 s` on the same grid (the converged transient). Expected orders 1, 2 and 1.
//! - **cells** (backward Euler at the scene's flight step `Δt1`): 20 to 320 cells against 1280 cells at the
//!   same step (the converged grid), read at the coarse grid's nodes. Expected order 2 in the cell
//!   spacing.
//!
//! Error: the largest nodal difference in units of `u*/κ`.
//!
//! # Where the explicit scheme fails
//!
//! Forward Euler is stable only for `Δt ≤ 2/λ_max` of the linearized diffusion (about 3e-7 s at
//! the defaults, set by the 1.2 µm cells at the bed). Asked for a step 2 % past it, the column
//! refuses with `WindError::ExplicitUnstable`, which names the bound; forced past it with
//! `step_unchecked`, the near-bed wind oscillates and, further past, blows up (`NonFinite`). The
//! stability map draws the error against `Δt/bound` with the enforced bound at 1.

use crate::{Error, Result};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wind::{BodyForce, ExplicitColumn, Scheme, WindColumn, WindConfig, WindError, WindParams};

use super::{ChartSpec, Context, Point, StageReport};

/// Fraction of the stress the grains carry at the bed in the stage's transient.
pub const GRAIN_STRESS_FRACTION: f64 = 0.5;
/// Height scale of the grain-borne stress (m).
pub const GRAIN_LAYER: f64 = 5e-3;
/// Step of the converged transient (Crank–Nicolson) (s).
pub const REFERENCE_DT: f64 = 1e-6;

/// Error measure of the time-step panel, steady drag.
pub const TIME_STEADY: &str =
    "wind at T (steady drag): max nodal error / (u*/kappa) vs Crank-Nicolson at dt = 1e-6 s";
/// Error measure of the time-step panel, fluctuating drag.
pub const TIME_FLUCTUATING: &str = "wind at T (drag changing every 1e-4 s): max nodal error / (u*/kappa) vs Crank-Nicolson at dt = 1e-6 s";
/// Error measure of the cells panel.
pub const SPACE: &str = "wind at T (steady drag): max nodal error / (u*/kappa) vs the finest grid at dt1 (backward Euler)";
/// Error measure of the quasi-steady panel.
pub const TIME_QUASI: &str = "quasi-steady column at T (drag changing every 1e-4 s): max nodal error / (u*/kappa) vs the same scheme at dt = 1e-6 s";
/// The quasi-steady scheme's label.
pub const QUASI_STEADY: &str = "QuasiSteady (relaxed equilibrium)";
/// Error measure of the stability map.
pub const STABILITY: &str = "explicit: wind at T (drag changing every 1e-4 s): max nodal error / (u*/kappa) vs Crank-Nicolson at dt = 1e-6 s";

/// Method labels.
pub const BACKWARD_EULER: &str = "Implicit (backward Euler)";
/// Crank–Nicolson's label.
pub const CRANK_NICOLSON: &str = "Crank-Nicolson";
/// Forward Euler's label.
pub const EXPLICIT: &str = "Explicit (forward Euler)";
/// The cells sweep's label.
pub const CELLS: &str = "Implicit (backward Euler) on N cells";

/// Interval over which the grains' drag is held constant (s): the flight step at which the
/// coupled run updates it.
pub const FORCE_INTERVAL: f64 = 1e-4;
/// Relative size of the per-cell, per-interval fluctuation of the drag in the fluctuating
/// transient (uniform with this standard deviation).
pub const FLUCTUATION: f64 = 0.5;

/// The stage's transient for one grid and scheme.
#[derive(Clone, Debug)]
pub struct Transient {
    /// The column's parameters (the scene's, with the cells and scheme of this run).
    pub params: WindParams,
    /// Duration `T` (s), a whole number of [`FORCE_INTERVAL`]s.
    pub duration: f64,
    /// The drag in each cell for each force interval [N/m²] (`intervals × cells`, row-major).
    forces: Vec<Vec<f64>>,
}

impl Transient {
    /// The scene's column with `cells` and `scheme`, over `duration`; the grains' drag fluctuates
    /// by `fluctuation` (relative standard deviation, per cell and per flight step, seeded by
    /// the scene's seed) around its mean, or is steady for `fluctuation = 0`.
    pub fn new(
        ctx: &Context<'_>,
        cells: usize,
        scheme: Scheme,
        duration: f64,
        fluctuation: f64,
    ) -> Result<Self> {
        let config = WindConfig {
            cells,
            scheme,
            ..ctx.params.scene.wind.clone()
        };
        let params = WindParams::new(&config, ctx.params.bed.sizes.mean_diameter())
            .map_err(|e| Error::setup("wind parameters of the trade-off study")(e.into()))?;
        let mean = mean_force(&params);
        let intervals = (duration / FORCE_INTERVAL).round().max(1.0) as usize;
        let mut rng = ChaCha8Rng::seed_from_u64(ctx.params.seed);
        let half_width = 3f64.sqrt() * fluctuation;
        let forces = (0..intervals)
            .map(|_| {
                mean.iter()
                    .map(|f| {
                        if fluctuation > 0.0 {
                            f * (1.0 + rng.random_range(-half_width..=half_width))
                        } else {
                            *f
                        }
                    })
                    .collect()
            })
            .collect();
        Ok(Self {
            params,
            duration: intervals as f64 * FORCE_INTERVAL,
            forces,
        })
    }

    /// `u*/κ` [m/s], the unit of the errors.
    pub fn scale(&self) -> f64 {
        self.params.u_star() / self.params.kappa()
    }

    /// The step actually taken for a requested `dt` and the number of force intervals per step
    /// (`0`: several steps per interval, `steps_per_interval` of them): a step divides the force
    /// interval or is a whole number of them, so each step sees a constant (or exactly averaged)
    /// force.
    pub fn schedule(&self, dt: f64) -> Schedule {
        if dt <= FORCE_INTERVAL * (1.0 + 1e-12) {
            let n = (FORCE_INTERVAL / dt * (1.0 - 1e-12)).ceil().max(1.0) as usize;
            Schedule {
                dt: FORCE_INTERVAL / n as f64,
                substeps: n,
                intervals: 1,
            }
        } else {
            let m = (dt / FORCE_INTERVAL).round().max(1.0) as usize;
            Schedule {
                dt: m as f64 * FORCE_INTERVAL,
                substeps: 1,
                intervals: m,
            }
        }
    }

    /// Steps the column over `T` with `step(dt, force)`; a step spanning several force intervals
    /// sees their mean (the exact impulse).
    fn drive(
        &self,
        dt: f64,
        mut step: impl FnMut(f64, &BodyForce) -> Result<(), WindError>,
    ) -> Result<(), WindError> {
        let s = self.schedule(dt);
        let grid = self.params.grid();
        for chunk in self.forces.chunks(s.intervals) {
            let mean: Vec<f64> = (0..grid.cells())
                .map(|k| chunk.iter().map(|f| f[k]).sum::<f64>() / chunk.len() as f64)
                .collect();
            let force = BodyForce::from_layers(&grid, &mean)?;
            for _ in 0..s.substeps {
                step(s.dt, &force)?;
            }
        }
        Ok(())
    }

    /// Runs the transient with the scheme of `params` at (about) `dt`; the velocities at `T`.
    pub fn final_velocities(&self, dt: f64) -> Result<Vec<f64>, WindError> {
        let mut column = wind::build(&self.params);
        self.drive(dt, |dt, f| column.step(dt, f).map(|_| ()))?;
        Ok(column.velocities().to_vec())
    }

    /// Runs the transient with forward Euler, checked (refusing past its bound) or not.
    pub fn run_explicit(&self, dt: f64, checked: bool) -> Result<Vec<f64>, WindError> {
        let mut column = ExplicitColumn::new(&self.params);
        self.drive(dt, |dt, f| {
            if checked {
                column.step(dt, f).map(|_| ())
            } else {
                column.step_unchecked(dt, f).map(|_| ())
            }
        })?;
        Ok(column.velocities().to_vec())
    }

    /// The column after the transient at `dt`, for reading the wind between nodes.
    pub fn column_after(&self, dt: f64) -> Result<Box<dyn WindColumn>, WindError> {
        let mut column = wind::build(&self.params);
        self.drive(dt, |dt, f| column.step(dt, f).map(|_| ()))?;
        Ok(column)
    }

    /// The forward-Euler stability bound of the initial (log-law) profile (s).
    pub fn explicit_bound(&self) -> f64 {
        ExplicitColumn::new(&self.params).stability_bound()
    }

    /// The largest deviation of the initial (clean-air steady) profile from the log law, in u*/κ.
    pub fn log_law_error(&self) -> f64 {
        let column = wind::build(&self.params);
        column
            .velocities()
            .iter()
            .zip(column.grid().centres())
            .map(|(u, &y)| (u - self.params.log_law(y)).abs())
            .fold(0.0, f64::max)
            / self.scale()
    }
}

/// How a transient is stepped for a requested step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Schedule {
    /// The step taken (s).
    pub dt: f64,
    /// Steps per force interval (1 when a step spans several).
    pub substeps: usize,
    /// Force intervals per step (1 when a step divides one).
    pub intervals: usize,
}

/// The mean drag on the grains in each cell [N/m²]: the jump of the air-borne stress
/// `ρ_a v*² (1 − βλ/(y + λ))²` across it, `v*` such that the top stress stays `ρ_a u*²`.
pub fn mean_force(p: &WindParams) -> Vec<f64> {
    let (beta, lambda) = (GRAIN_STRESS_FRACTION, GRAIN_LAYER);
    let v_star = p.u_star() / (1.0 - beta * lambda / (p.height() + lambda));
    let tau = |y: f64| p.air_density() * (v_star * (1.0 - beta * lambda / (y + lambda))).powi(2);
    p.grid()
        .faces()
        .windows(2)
        .map(|f| tau(f[1]) - tau(f[0]))
        .collect()
}

/// Largest nodal difference of two profiles on the same grid, in `scale`.
pub fn max_difference(a: &[f64], b: &[f64], scale: f64) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

/// Largest difference of a coarse profile from a fine column's wind (interpolated linearly in
/// `ln y`, second order) at the coarse nodes, in `scale`.
pub fn max_difference_on(coarse: &Transient, u: &[f64], fine: &dyn WindColumn, scale: f64) -> f64 {
    coarse
        .params
        .grid()
        .centres()
        .iter()
        .zip(u)
        .map(|(&y, &v)| (v - fine.wind_at(y)).abs())
        .fold(0.0, f64::max)
        / scale
}

/// The implicit schemes' steps (s).
pub fn implicit_steps(quick: bool) -> Vec<f64> {
    if quick {
        vec![1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5]
    } else {
        vec![1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5]
    }
}

/// Forward Euler's steps as fractions of its bound: accepted ones, then past it.
pub fn explicit_fractions(quick: bool) -> (Vec<f64>, Vec<f64>) {
    if quick {
        (vec![0.99, 0.5, 0.25, 0.125], vec![1.02, 1.5])
    } else {
        (vec![0.99, 0.5, 0.25, 0.125], vec![1.02, 1.1, 1.5, 3.0])
    }
}

/// Cell counts of the cells sweep, and the reference grid.
pub fn cell_counts(quick: bool) -> (Vec<usize>, usize) {
    if quick {
        (vec![20, 40, 80, 160], 640)
    } else {
        (vec![20, 40, 80, 160, 320], 1280)
    }
}

/// Runs the stage.
pub fn measure_stage(ctx: &Context<'_>) -> Result<StageReport> {
    super::single_threaded(|| run_here(ctx))?
}

fn run_here(ctx: &Context<'_>) -> Result<StageReport> {
    let duration = ctx.pick(0.05, 0.01);
    let scene = &ctx.params.wind;
    let (cells, scheme) = (scene.cells(), scene.scheme());
    let flight_dt = ctx.params.flight.dt;
    let mut report = StageReport::default();
    let make = |s: Scheme, fluctuation: f64| Transient::new(ctx, cells, s, duration, fluctuation);
    let bound = make(Scheme::Explicit, 0.0)?.explicit_bound();
    report.notes.push(format!(
        "transients: {cells} cells, T = {duration} s, grains carry {GRAIN_STRESS_FRACTION} of the stress \
         at the bed (scale {GRAIN_LAYER} m), steady or fluctuating by {FLUCTUATION} per cell every \
         {FORCE_INTERVAL:e} s; explicit bound of the initial profile {bound:.4e} s; flight step \
         {flight_dt:e} s = {:.0} x the bound",
        flight_dt / bound
    ));

    // Time step, on the scene's grid, for the steady and the fluctuating drag.
    for (measure, fluctuation) in [(TIME_STEADY, 0.0), (TIME_FLUCTUATING, FLUCTUATION)] {
        let reference = make(Scheme::CrankNicolson, fluctuation)?.final_velocities(REFERENCE_DT)?;
        let scale = make(Scheme::Implicit, fluctuation)?.scale();
        for (label, s) in [
            (BACKWARD_EULER, Scheme::Implicit),
            (CRANK_NICOLSON, Scheme::CrankNicolson),
        ] {
            let t = make(s, fluctuation)?;
            for &dt in &super::with_setting(implicit_steps(ctx.quick), flight_dt) {
                let (wall, u) = ctx.timing.measure(|| t.final_velocities(dt));
                let dt = t.schedule(dt).dt;
                let mut point = match u {
                    Ok(u) => Point::ok(
                        label,
                        "dt_s",
                        dt,
                        wall,
                        max_difference(&u, &reference, scale),
                        measure,
                    ),
                    Err(e) => {
                        Point::ok(label, "dt_s", dt, wall, f64::NAN, measure).failed(e.to_string())
                    }
                };
                if s == scheme && (dt - flight_dt).abs() < 1e-12 * flight_dt {
                    point = point.default_setting();
                }
                report.points.push(point);
            }
        }
        if fluctuation == 0.0 {
            continue;
        }
        // Forward Euler, on the fluctuating drag only (it costs hundreds of times more).
        let explicit = make(Scheme::Explicit, fluctuation)?;
        let (accepted, past) = explicit_fractions(ctx.quick);
        for &f in &accepted {
            let (wall, u) = ctx
                .timing
                .measure(|| explicit.run_explicit(f * bound, true));
            let dt = explicit.schedule(f * bound).dt;
            match u {
                Ok(u) => {
                    let e = max_difference(&u, &reference, scale);
                    report
                        .points
                        .push(Point::ok(EXPLICIT, "dt_s", dt, wall, e, measure));
                    report.points.push(Point::ok(
                        EXPLICIT,
                        "dt/bound",
                        dt / bound,
                        wall,
                        e,
                        STABILITY,
                    ));
                }
                Err(e) => {
                    let why = e.to_string();
                    report.points.push(
                        Point::ok(EXPLICIT, "dt_s", dt, wall, f64::NAN, measure)
                            .failed(why.clone()),
                    );
                    report.points.push(
                        Point::ok(EXPLICIT, "dt/bound", dt / bound, wall, f64::NAN, STABILITY)
                            .failed(why),
                    );
                }
            }
        }
        for &f in &past {
            let dt = explicit.schedule(f * bound).dt;
            // Checked: refused at the first step, with the bound in the message.
            let start = std::time::Instant::now();
            let refused = explicit.run_explicit(dt, true);
            let wall = start.elapsed().as_secs_f64();
            let point = match &refused {
                Err(e) => {
                    if f == past[0] {
                        report.notes.push(format!("refused: {e}"));
                    }
                    Point::ok(EXPLICIT, "dt_s", dt, wall, f64::NAN, measure).failed(e.to_string())
                }
                Ok(u) => Point::ok(
                    EXPLICIT,
                    "dt_s",
                    dt,
                    wall,
                    max_difference(u, &reference, scale),
                    measure,
                )
                .failed("past the bound of the initial profile, yet accepted: the bound grew"),
            };
            report.points.push(point);
            // Forced past the bound: what the refusal prevents.
            let start = std::time::Instant::now();
            let forced = explicit.run_explicit(dt, false);
            let wall = start.elapsed().as_secs_f64();
            report.points.push(match forced {
                Ok(u) => {
                    let e = max_difference(&u, &reference, scale);
                    Point::ok(EXPLICIT, "dt/bound", dt / bound, wall, e, STABILITY).failed(format!(
                        "forced past the bound with step_unchecked: error {e:.3e} u*/kappa at T"
                    ))
                }
                Err(e) => Point::ok(EXPLICIT, "dt/bound", dt / bound, wall, f64::NAN, STABILITY)
                    .failed(format!("forced past the bound with step_unchecked: {e}")),
            });
        }
    }

    // The quasi-steady column (the driver's default): its own step convergence on the fluctuating
    // drag, against itself at the reference step (a different model from the time-dependent
    // column, so it has its own reference).
    {
        let t = make(Scheme::QuasiSteady, FLUCTUATION)?;
        let reference = t.final_velocities(REFERENCE_DT)?;
        let scale = t.scale();
        for &dt in &super::with_setting(implicit_steps(ctx.quick), flight_dt) {
            let (wall, u) = ctx.timing.measure(|| t.final_velocities(dt));
            let dt = t.schedule(dt).dt;
            let mut point = match u {
                Ok(u) => Point::ok(
                    QUASI_STEADY,
                    "dt_s",
                    dt,
                    wall,
                    max_difference(&u, &reference, scale),
                    TIME_QUASI,
                ),
                Err(e) => Point::ok(QUASI_STEADY, "dt_s", dt, wall, f64::NAN, TIME_QUASI)
                    .failed(e.to_string()),
            };
            if scheme == Scheme::QuasiSteady && (dt - flight_dt).abs() < 1e-12 * flight_dt {
                point = point.default_setting();
            }
            report.points.push(point);
        }
    }

    // Cells, at the flight step, steady drag (a fluctuation per cell would differ between grids).
    let (mut counts, finest) = cell_counts(ctx.quick);
    if !counts.contains(&cells) {
        counts.push(cells);
        counts.sort_unstable();
    }
    let fine =
        Transient::new(ctx, finest, Scheme::Implicit, duration, 0.0)?.column_after(flight_dt)?;
    let mut log_law = 0.0_f64;
    for &n in &counts {
        let t = Transient::new(ctx, n, Scheme::Implicit, duration, 0.0)?;
        log_law = log_law.max(t.log_law_error());
        let (wall, u) = ctx.timing.measure(|| t.final_velocities(flight_dt));
        let mut point = match u {
            Ok(u) => Point::ok(
                CELLS,
                "cells",
                n as f64,
                wall,
                max_difference_on(&t, &u, fine.as_ref(), t.scale()),
                SPACE,
            ),
            Err(e) => {
                Point::ok(CELLS, "cells", n as f64, wall, f64::NAN, SPACE).failed(e.to_string())
            }
        };
        // The cell count is the scene's whatever its scheme: the grid is shared.
        if n == cells {
            point = point.default_setting();
        }
        report.points.push(point);
    }
    report.notes.push(format!(
        "clean-air steady column vs the log law: largest nodal error {log_law:.2e} u*/kappa on every grid \
         from {} to {} cells (the discretization is exact for ln y)",
        counts[0],
        counts[counts.len() - 1]
    ));

    let y = "max error at T / (u*/kappa)";
    report.charts = vec![
        ChartSpec::tradeoff(
            format!("wind: time step, steady drag ({cells} cells)"),
            TIME_STEADY,
            y,
        ),
        ChartSpec::tradeoff(
            format!("wind: time step, drag changing every dt1 ({cells} cells)"),
            TIME_FLUCTUATING,
            y,
        ),
        ChartSpec::tradeoff("wind: cells (backward Euler at dt1)", SPACE, y),
        ChartSpec::tradeoff(
            format!("wind: quasi-steady column, drag changing every dt1 ({cells} cells)"),
            TIME_QUASI,
            y,
        ),
        ChartSpec::map(
            "wind: explicit stability map",
            STABILITY,
            y,
            "dt / forward-Euler bound",
            vec![(1.0, format!("enforced bound ({bound:.2e} s)"))],
        ),
    ];
    Ok(report)
}
