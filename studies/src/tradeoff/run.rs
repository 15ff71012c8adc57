//! Stage `run`: the whole coupled simulation, brute force against multi-rate and sleeping.
//!
//! # The problem
//!
//! The scene itself on a short strip ([`Strip`]: `domain.length` 1 cm, 80 ms simulated, 8 grains
//! injected; quick mode 5 mm, 20 ms, 4 grains), run by [`Simulation`] as `aeolian run` runs it,
//! on one thread, once per method, setting and seed ([`seeds`]: the scene's and the next ones,
//! 4; quick mode 3):
//!
//! - **brute force** (`modules.multirate: false`, `dem.sleeping.enabled: false`): every awake
//!   grain, airborne or not, sub-stepped at Δt2 (the coupled run starts its bed asleep, as every
//!   run does, and with sleeping off a grain once woken stays awake);
//! - **multi-rate** (sleeping off): free grains take one flight step Δt1, the rest Δt2;
//! - **multi-rate + sleeping** at the scene's thresholds, its `wake_speed` swept from 5e-3 to
//!   1e-1 m/s ([`WAKE_SPEEDS`]; the knob the splash study found to matter).
//!
//! The runs of one seed see the same bed and the same injected grains, and every run the same
//! output window ([`Strip::window_start`] to the end). The reference is brute force; the error of
//! a method is the deviation of its window mean from brute force's in the three observables of a
//! run: the sand flux Q, the charge-to-mass ratio Σq/Σm of the airborne grains (each row weighted
//! by its airborne mass) and the field E_y at the first output height above `x = L/2`.
//!
//! # Error bars: replicas, not batch means
//!
//! A saltating bed is chaotic: any change of method changes the trajectories within a few
//! impacts, so two exact methods differ by realization noise. The natural error bar, the batch
//! means of one run's output rows, does not measure it here: the window of a short run is part of
//! the developing phase, whose level is set by the first splashes, not by the fluctuations within
//! the window. (MethodRuns: on the quick strip, brute force with the next seed differed from brute
//! force by 9.5 batch-means standard errors in the flux.) The stage therefore runs every method
//! with the same [`seeds`] and takes the **paired** differences `x_m(s) − x_bf(s)` ([`Deviation`]):
//! their mean is the method's bias, their standard error `s_d/√n` is exact for independent seeds,
//! and the pairing removes what the seeds share. Two kinds of panel show it: the relative
//! deviation `|Δ| / |ref|`, and the deviation in standard errors `z = |Δ| / σ_Δ` on a linear
//! axis, where a point below Student's [`t_975`] for `n − 1` degrees of freedom (3.18 for 4
//! seeds, 4.30 for 3) is **within the statistical noise**: no bias is resolved, the relative
//! deviation is then only a bound. The notes print every deviation as `Δ ± σ_Δ` with that verdict.
//!
//! # Costs
//!
//! The wall time of a point is the mean over the seeds of one run's stepping (the bed generation,
//! common to all, excluded), not a median of repeated batches: a run lasts a fraction of a second
//! to seconds, far above the clock's resolution, and as noisy as the machine. What a method
//! integrates is counted exactly ([`RunResult::particle_steps`]; [`RunResult::every_grain_steps`]
//! is what brute force on the whole bed would integrate), and the tests assert the cost from
//! those counts, never from times.

use dem::QuietTime;
use std::time::Instant;

use crate::{Error, Result};

use super::{ChartSpec, Context, Point, StageReport, with_setting};
use sim_driver::saltation::Simulation;
use sim_driver::saltation::executor::{Control, Executor, Observer};
use sim_driver::scene::SceneParams;

/// Method label: brute force.
pub const BRUTE_FORCE: &str = "brute force (sleeping off)";
/// Method label: multi-rate without sleeping.
pub const MULTI_RATE: &str = "multi-rate (sleeping off)";
/// Method label: multi-rate with sleeping (the knob: the wake speed).
pub const SLEEPING: &str = "multi-rate + sleeping";

/// Error measure: flux, relative deviation.
pub const FLUX: &str =
    "sand flux Q over the window: |Q - Q_bf| / Q_bf (bf: brute force, same seed)";
/// Error measure: flux, in standard errors.
pub const FLUX_Z: &str =
    "sand flux Q: |Q - Q_bf| / sigma (paired over the seeds; below t_0.975: within the noise)";
/// Error measure: charge-to-mass ratio, relative deviation.
pub const Q_OVER_M: &str =
    "charge-to-mass ratio of the airborne grains: |q/m - (q/m)_bf| / |q/m|_bf";
/// Error measure: charge-to-mass ratio, in standard errors.
pub const Q_OVER_M_Z: &str = "charge-to-mass ratio: |q/m - (q/m)_bf| / sigma (paired over the seeds; below t_0.975: within the noise)";
/// Error measure: field, relative deviation.
pub const FIELD: &str = "field E_y at the first output height, x = L/2: |E - E_bf| / |E_bf|";
/// Error measure: field, in standard errors.
pub const FIELD_Z: &str =
    "field E_y: |E - E_bf| / sigma (paired over the seeds; below t_0.975: within the noise)";

/// Wake speeds of the sweep [m/s] (the scene's is added).
pub const WAKE_SPEEDS: [f64; 5] = [5e-3, 1e-2, 2e-2, 5e-2, 1e-1];

/// The strip the stage runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Strip {
    /// `domain.length` (m).
    pub length: f64,
    /// `run.t_max` (s).
    pub t_max: f64,
    /// Start of the averaging window (s) (after the injected grains' first impacts).
    pub window_start: f64,
    /// `output.interval` (s): one row per interval.
    pub interval: f64,
    /// Grains injected on the strip (sent as `init.injected`, per metre: `injected / length`).
    pub injected: usize,
    /// Other `--set` overrides (the example's bed depth, say).
    pub extra: Vec<String>,
}

impl Strip {
    /// The stage's strip: 1 cm, 80 ms, 8 grains injected (their first splashes are over by about
    /// 20 ms), the window from 30 ms; quick mode 5 mm, 20 ms, 4 grains, the window from 8 ms.
    pub fn new(ctx: &Context<'_>) -> Self {
        if ctx.quick {
            Self {
                length: 0.005,
                t_max: 0.02,
                window_start: 0.008,
                interval: 0.001,
                injected: 4,
                extra: Vec::new(),
            }
        } else {
            Self {
                length: 0.01,
                t_max: 0.08,
                window_start: 0.03,
                interval: 0.002,
                injected: 8,
                extra: Vec::new(),
            }
        }
    }

    /// The `--set` overrides of the strip (run to `t_max`: no steady stop, no snapshots).
    pub fn overrides(&self) -> Vec<String> {
        let mut set = vec![
            format!("domain.length={:e}", self.length),
            format!("run.t_max={:e}", self.t_max),
            format!("output.interval={:e}", self.interval),
            "output.snapshots=0".to_string(),
            format!("output.checkpoint={:e}", 10.0 * self.t_max),
            format!("run.steady_window={:e}", 10.0 * self.t_max),
            format!("init.injected={:e}", self.injected as f64 / self.length),
        ];
        set.extend(self.extra.iter().cloned());
        set
    }
}

/// How a run steps its grains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Every awake grain at Δt2, sleeping off.
    BruteForce,
    /// Multi-rate, sleeping off.
    MultiRate,
    /// Multi-rate with sleeping at these thresholds.
    Sleeping {
        /// `dem.sleeping.speed` [m/s].
        speed: f64,
        /// `dem.sleeping.time`.
        time: QuietTime,
        /// `dem.sleeping.wake_speed` [m/s].
        wake_speed: f64,
    },
}

impl Method {
    /// The scene's own method (brute force if it switches multi-rate off).
    pub fn of_scene(params: &SceneParams) -> Self {
        let s = &params.dem.config().sleeping;
        match (params.modules.multirate, s.enabled) {
            (false, _) => Self::BruteForce,
            (true, false) => Self::MultiRate,
            (true, true) => Self::Sleeping {
                speed: s.speed,
                time: s.time,
                wake_speed: s.wake_speed,
            },
        }
    }

    /// The `--set` overrides that select the method.
    pub fn overrides(&self) -> Vec<String> {
        match *self {
            Self::BruteForce => vec![
                "modules.multirate=false".into(),
                "dem.sleeping.enabled=false".into(),
            ],
            Self::MultiRate => vec![
                "modules.multirate=true".into(),
                "dem.sleeping.enabled=false".into(),
            ],
            Self::Sleeping {
                speed,
                time,
                wake_speed,
            } => vec![
                "modules.multirate=true".into(),
                "dem.sleeping.enabled=true".into(),
                format!("dem.sleeping.speed={speed:e}"),
                format!("dem.sleeping.time={time}"),
                format!("dem.sleeping.wake_speed={wake_speed:e}"),
            ],
        }
    }
}

/// The scene `base` on `strip`, stepped by `method`, with `seed`.
pub fn params_for(
    base: &SceneParams,
    strip: &Strip,
    method: Method,
    seed: u64,
) -> Result<SceneParams> {
    let mut scene = base.scene.clone();
    let mut set = strip.overrides();
    set.extend(method.overrides());
    set.push(format!("seed={seed}"));
    scene.apply_overrides(&set)?;
    scene.validate().map_err(|e| {
        Error::setup(format!(
            "the strip of the run trade-off ({})",
            set.join(" ")
        ))(e.into())
    })
}

/// The 97.5 % quantile of Student's t with `dof` degrees of freedom (two-sided 95 %): a
/// deviation of fewer standard errors is within the statistical noise.
pub fn t_975(dof: usize) -> f64 {
    const TABLE: [f64; 12] = [
        f64::INFINITY,
        12.706,
        4.303,
        3.182,
        2.776,
        2.571,
        2.447,
        2.365,
        2.306,
        2.262,
        2.228,
        2.201,
    ];
    match dof {
        0..=11 => TABLE[dof],
        12..=29 => 2.2 - 0.2 * (dof - 12) as f64 / 17.0,
        _ => 1.96,
    }
}

/// The mean of one observable over replicas and its standard error, `s / √n`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReplicaMean {
    /// The mean over the replicas.
    pub mean: f64,
    /// Its standard error (NaN with one replica).
    pub se: f64,
    /// Replicas.
    pub n: usize,
}

impl ReplicaMean {
    /// Of the finite values of `values`.
    pub fn of(values: &[f64]) -> Self {
        let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        let n = v.len();
        let mean = v.iter().sum::<f64>() / n as f64;
        let se = if n >= 2 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64 / n as f64).sqrt()
        } else {
            f64::NAN
        };
        Self { mean, se, n }
    }
}

/// A method's window means against the reference's, seed by seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Deviation {
    /// Mean over the seeds of `value − reference value` (same seed).
    pub delta: f64,
    /// Its standard error (of the paired differences).
    pub se: f64,
    /// `|Δ| / |reference mean|`.
    pub relative: f64,
    /// `|Δ| / σ_Δ`.
    pub z: f64,
    /// The noise threshold of `z`: [`t_975`] of the seeds' degrees of freedom.
    pub threshold: f64,
}

impl Deviation {
    /// The paired deviation of `values` from `reference` (one window mean per seed, the same
    /// seeds in the same order; pairs with a non-finite member are left out).
    pub fn paired(values: &[f64], reference: &[f64]) -> Self {
        let pairs: Vec<(f64, f64)> = values
            .iter()
            .zip(reference)
            .map(|(a, b)| (*a, *b))
            .filter(|(a, b)| a.is_finite() && b.is_finite())
            .collect();
        let d: Vec<f64> = pairs.iter().map(|(a, b)| a - b).collect();
        let e = ReplicaMean::of(&d);
        let r = ReplicaMean::of(&pairs.iter().map(|p| p.1).collect::<Vec<_>>());
        let z = if e.mean == 0.0 {
            0.0
        } else {
            e.mean.abs() / e.se
        };
        Self {
            delta: e.mean,
            se: e.se,
            relative: e.mean.abs() / r.mean.abs(),
            z,
            threshold: t_975(e.n.saturating_sub(1)),
        }
    }

    /// Whether the deviation is within the statistical noise (`z` below its threshold; also
    /// when one seed leaves no standard error to resolve anything with).
    pub fn within_noise(&self) -> bool {
        self.z.is_nan() || self.z < self.threshold
    }

    /// `Δ ± σ (z = ..: within the noise | resolved)`.
    pub fn describe(&self) -> String {
        format!(
            "{:+.2e} ± {:.1e} (z = {:.1}: {})",
            self.delta,
            self.se,
            self.z,
            if self.within_noise() {
                "within the noise"
            } else {
                "resolved"
            }
        )
    }
}

/// One output row of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// Time (s).
    pub t: f64,
    /// Flux Q [kg/m/s].
    pub flux: f64,
    /// Σq/Σm of the airborne grains [C/kg] (NaN with none).
    pub q_over_m: f64,
    /// Airborne mass (the weight of `q_over_m`) [kg/m, per unit width].
    pub airborne_mass: f64,
    /// E_y at the first output height [V/m].
    pub ey: f64,
    /// Grains the DEM integrated per flight step (mean over the interval).
    pub awake: f64,
}

/// What one run measured and cost.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// Wall time of the stepping (bed generation excluded) (s).
    pub wall_s: f64,
    /// Grain-steps integrated (DEM sub-steps of contact-active grains plus one per free grain
    /// per flight step).
    pub particle_steps: u64,
    /// Grains in the world.
    pub grains: usize,
    /// DEM sub-steps per flight step, ⌈Δt1/Δt2⌉.
    pub substeps_per_flight_step: u64,
    /// Flight steps.
    pub flight_steps: u64,
    /// Impacts of a saltating grain on the bed (each charges it).
    pub bed_impacts: u64,
    /// Bed grains that lifted off (and started saltating).
    pub lift_offs: u64,
    /// Output rows.
    pub rows: Vec<Row>,
    /// Window means: flux [kg/m/s], Σq/Σm [C/kg] (rows weighted by airborne mass), E_y [V/m].
    pub means: [f64; 3],
    /// E-folding height of the window's mean horizontal flux profile (m) (`None`: no flux).
    pub e_folding: Option<f64>,
    /// The largest overlap any contact reached, as a fraction of the sum of radii.
    pub worst_overlap_ratio: f64,
}

impl RunResult {
    /// The particle-steps of brute force on the whole bed: every grain at every sub-step.
    pub fn every_grain_steps(&self) -> u64 {
        self.grains as u64 * self.substeps_per_flight_step * self.flight_steps
    }

    /// Mean grains integrated per flight step over the run.
    pub fn mean_awake(&self) -> f64 {
        self.rows.iter().map(|r| r.awake).sum::<f64>() / self.rows.len().max(1) as f64
    }
}

/// Runs `params` (a strip of [`params_for`]) to its `t_max`, recording a row per output
/// interval, and its means over `strip`'s window (on the calling thread's rayon pool).
pub fn simulate(params: &SceneParams, strip: &Strip) -> Result<RunResult> {
    let bed = sim_driver::bed::build(params, &mut |_| {})?;
    let mut sim = Simulation::new(params, &bed)?;
    let dt1 = params.flight.dt;
    let mut rows = Rows {
        rows: Vec::new(),
        window_start: strip.window_start,
        heights: Vec::new(),
        flux_sum: Vec::new(),
    };
    let start = Instant::now();
    Executor::new(params).run_intervals(&mut sim, &mut rows)?;
    let e_folding = sim_driver::saltation::observe::e_folding_height(&rows.heights, &rows.flux_sum);
    let rows = rows.rows;
    let wall_s = start.elapsed().as_secs_f64();
    let c = sim.counters();
    Ok(RunResult {
        wall_s,
        particle_steps: c.particle_steps,
        grains: sim.bed().len(),
        substeps_per_flight_step: params.dem.substeps(dt1),
        flight_steps: c.flight_steps,
        bed_impacts: c.bed_impacts,
        lift_offs: c.lift_offs,
        means: window_means(&rows, strip.window_start),
        e_folding,
        worst_overlap_ratio: c.worst_overlap_ratio,
        rows,
    })
}

/// The stage's observer: one [`Row`] per output interval, to `run.t_max`, and the sum of the
/// window's horizontal flux profiles.
struct Rows {
    rows: Vec<Row>,
    window_start: f64,
    heights: Vec<f64>,
    flux_sum: Vec<f64>,
}

impl Observer for Rows {
    fn interval(
        &mut self,
        _sim: &Simulation,
        o: sim_driver::saltation::Output,
    ) -> sim_driver::Result<Control> {
        self.rows.push(Row::of(&o));
        if o.t > self.window_start + 1e-12 {
            if self.flux_sum.is_empty() {
                self.heights = o.profiles.heights.clone();
                self.flux_sum = vec![0.0; o.profiles.flux_h.len()];
            }
            for (s, f) in self.flux_sum.iter_mut().zip(&o.profiles.flux_h) {
                *s += f;
            }
        }
        Ok(Control::Continue)
    }
}

impl Row {
    /// The row of an output interval.
    pub fn of(o: &sim_driver::saltation::Output) -> Self {
        Self {
            t: o.t,
            flux: o.profiles.flux,
            q_over_m: o.profiles.q_over_m_total,
            airborne_mass: o.profiles.airborne_mass,
            ey: o.ey_heights.first().copied().unwrap_or(f64::NAN),
            awake: o.awake,
        }
    }
}

/// Means over the rows after `from`: flux, Σq/Σm (each row's q/m weighted by its airborne mass,
/// rows without airborne grains carry none), E_y.
pub fn window_means(rows: &[Row], from: f64) -> [f64; 3] {
    let w: Vec<&Row> = rows.iter().filter(|r| r.t > from + 1e-12).collect();
    let n = w.len() as f64;
    let (mut q, mut m) = (0.0, 0.0);
    for r in &w {
        if r.q_over_m.is_finite() && r.airborne_mass > 0.0 {
            q += r.q_over_m * r.airborne_mass;
            m += r.airborne_mass;
        }
    }
    [
        w.iter().map(|r| r.flux).sum::<f64>() / n,
        if m > 0.0 { q / m } else { f64::NAN },
        w.iter().map(|r| r.ey).sum::<f64>() / n,
    ]
}

/// One method and setting, run with every seed.
#[derive(Clone, Debug)]
pub struct MethodRuns {
    /// Method label.
    pub method: &'static str,
    /// Knob name.
    pub knob: &'static str,
    /// Knob value.
    pub setting: f64,
    /// The method.
    pub how: Method,
    /// One run per seed, the seeds of [`seeds`] in order.
    pub runs: Vec<RunResult>,
}

impl MethodRuns {
    /// Mean wall time per run (s).
    pub fn wall_s(&self) -> f64 {
        self.runs.iter().map(|r| r.wall_s).sum::<f64>() / self.runs.len() as f64
    }

    /// Particle-steps summed over the seeds.
    pub fn particle_steps(&self) -> u64 {
        self.runs.iter().map(|r| r.particle_steps).sum()
    }

    /// Every-grain brute-force particle-steps summed over the seeds.
    pub fn every_grain_steps(&self) -> u64 {
        self.runs.iter().map(RunResult::every_grain_steps).sum()
    }

    /// The window means of observable `k` (0 flux, 1 q/m, 2 field), one per seed.
    pub fn values(&self, k: usize) -> Vec<f64> {
        self.runs.iter().map(|r| r.means[k]).collect()
    }

    /// The paired deviations from `reference` in flux, q/m and field.
    pub fn deviations(&self, reference: &MethodRuns) -> [Deviation; 3] {
        [0, 1, 2].map(|k| Deviation::paired(&self.values(k), &reference.values(k)))
    }

    /// Lift-offs summed over the seeds.
    pub fn lift_offs(&self) -> u64 {
        self.runs.iter().map(|r| r.lift_offs).sum()
    }
}

/// The seeds of the replicas: the scene's and the next ones (4; quick mode 3).
pub fn seeds(ctx: &Context<'_>) -> Vec<u64> {
    (0..ctx.pick(4, 3)).map(|k| ctx.params.seed + k).collect()
}

/// One run of `how` per seed of [`seeds`] on `strip`.
pub fn measure(ctx: &Context<'_>, strip: &Strip, how: Method) -> Result<Vec<RunResult>> {
    seeds(ctx)
        .iter()
        .map(|&seed| simulate(&params_for(ctx.params, strip, how, seed)?, strip))
        .collect()
}

/// Every method and setting of the sweep (brute force first), each with every seed.
pub fn measure_all(ctx: &Context<'_>, strip: &Strip) -> Result<Vec<MethodRuns>> {
    let p = ctx.params;
    let s = p.dem.config().sleeping.clone();
    let dt2 = p.dem.dt();
    let mut plan: Vec<(&'static str, &'static str, f64, Method)> = vec![
        (BRUTE_FORCE, "dt2_s", dt2, Method::BruteForce),
        (MULTI_RATE, "dt2_s", dt2, Method::MultiRate),
    ];
    for w in with_setting(WAKE_SPEEDS.to_vec(), s.wake_speed) {
        let how = Method::Sleeping {
            speed: s.speed,
            time: s.time,
            wake_speed: w,
        };
        plan.push((SLEEPING, "wake_speed_m_s", w, how));
    }
    // Seeds outer, methods inner: a neighbour's job that slows the machine for a while slows
    // every method alike rather than one.
    let mut runs: Vec<Vec<RunResult>> = vec![Vec::new(); plan.len()];
    for seed in seeds(ctx) {
        for (k, (_, _, _, how)) in plan.iter().enumerate() {
            runs[k].push(simulate(&params_for(p, strip, *how, seed)?, strip)?);
        }
    }
    Ok(plan
        .into_iter()
        .zip(runs)
        .map(|((method, knob, setting, how), runs)| MethodRuns {
            method,
            knob,
            setting,
            how,
            runs,
        })
        .collect())
}

/// Runs the stage: [`measure_all`] on the stage's [`Strip`], then [`report`].
pub fn measure_stage(ctx: &Context<'_>) -> Result<StageReport> {
    super::single_threaded(|| {
        let strip = Strip::new(ctx);
        let all = measure_all(ctx, &strip)?;
        report(ctx, &strip, &all)
    })?
}

const MEASURES: [(&str, &str); 3] = [(FLUX, FLUX_Z), (Q_OVER_M, Q_OVER_M_Z), (FIELD, FIELD_Z)];

/// One observable's panels in a stage of paired deviations from a reference: the relative
/// deviation, and the deviation in standard errors if it has one.
pub struct Panel {
    what: &'static str,
    relative: (&'static str, &'static str),
    z: Option<(&'static str, &'static str)>,
}

impl Panel {
    /// The observable `what` (`"sand flux"`), its relative measure and y label.
    pub fn new(what: &'static str, measure: &'static str, y_label: &'static str) -> Self {
        Self {
            what,
            relative: (measure, y_label),
            z: None,
        }
    }

    /// With the deviation in standard errors, its measure and y label.
    pub fn with_z(mut self, measure: &'static str, y_label: &'static str) -> Self {
        self.z = Some((measure, y_label));
        self
    }
}

/// The charts of `panels` against `reference` (`"brute force"`), the noise threshold Student's
/// [`t_975`] for `replicas` seeds.
pub fn deviation_charts(reference: &str, replicas: usize, panels: &[Panel]) -> Vec<ChartSpec> {
    let noise = t_975(replicas.saturating_sub(1));
    let mut charts = Vec::new();
    for p in panels {
        let (measure, y) = p.relative;
        charts.push(ChartSpec::tradeoff(
            format!("{}: deviation from {reference}", p.what),
            measure,
            y,
        ));
        if let Some((measure, y)) = p.z {
            charts.push(
                ChartSpec::tradeoff(
                    format!(
                        "{}: deviation in standard errors (below {noise:.2}: noise)",
                        p.what
                    ),
                    measure,
                    y,
                )
                .linear_y(),
            );
        }
    }
    charts
}

/// The points, notes and panels of the measured sweep `all` (brute force first: the reference).
pub fn report(ctx: &Context<'_>, strip: &Strip, all: &[MethodRuns]) -> Result<StageReport> {
    let Some(reference) = all.first().filter(|m| m.how == Method::BruteForce) else {
        return Err(Error::NoReference);
    };
    let scene_method = Method::of_scene(ctx.params);
    let mut report = StageReport::default();
    let r0 = &reference.runs[0];
    let est: Vec<ReplicaMean> = (0..3)
        .map(|k| ReplicaMean::of(&reference.values(k)))
        .collect();
    report.notes.push(format!(
        "strip L = {} m ({} grains, {} injected), t_max = {} s, window ({}, {}] s, {} seeds; reference \
         brute force: Q = {:.3e} ± {:.1e} kg/m/s, q/m = {:.3e} ± {:.1e} C/kg, E_y = {:.3e} ± {:.1e} V/m \
         (mean ± standard error over the seeds)",
        strip.length,
        r0.grains,
        strip.injected,
        strip.t_max,
        strip.window_start,
        strip.t_max,
        reference.runs.len(),
        est[0].mean,
        est[0].se,
        est[1].mean,
        est[1].se,
        est[2].mean,
        est[2].se,
    ));
    let every = reference.every_grain_steps() as f64;
    for m in all {
        let dev = m.deviations(reference);
        report.notes.push(format!(
            "{} {}={:.3e}: {:.2} s per run, {:.3e} particle-steps ({:.1}% of every grain at dt2; {:.0} grains \
             integrated per flight step), {} lift-offs; dQ {}, d(q/m) {}, dE {}",
            m.method,
            m.knob,
            m.setting,
            m.wall_s(),
            m.particle_steps() as f64,
            100.0 * m.particle_steps() as f64 / every,
            m.runs.iter().map(RunResult::mean_awake).sum::<f64>() / m.runs.len() as f64,
            m.lift_offs(),
            dev[0].describe(),
            dev[1].describe(),
            dev[2].describe(),
        ));
        if m.method == BRUTE_FORCE {
            continue; // the reference: no deviation to draw on a log axis
        }
        for (d, (rel, z)) in dev.iter().zip(MEASURES) {
            for (error, measure) in [(d.relative, rel), (d.z, z)] {
                let mut p = Point::ok(m.method, m.knob, m.setting, m.wall_s(), error, measure);
                // The relative deviation is the accuracy the Pareto check ranks.
                if m.how == scene_method && measure == rel {
                    p = p.default_setting();
                }
                report.points.push(p);
            }
        }
    }
    if scene_method == Method::BruteForce {
        report.notes.push(
            "the scene runs brute force (modules.multirate = false): it is the reference itself"
                .into(),
        );
    }
    if let Some(mr) = all.iter().find(|m| m.method == MULTI_RATE)
        && reference.lift_offs() == 0
        && mr.lift_offs() > 0
    {
        report.notes.push(format!(
            "WARNING: brute force counted no lift-off where multi-rate counted {}: the driver looks for \
             lift-offs among the DEM's free grains only, and brute force has none, so its ejecta never \
             start saltating, are never charged, and its q/m and E_y are not the reference they should be",
            mr.lift_offs()
        ));
    }
    report.charts = deviation_charts(
        "brute force",
        reference.runs.len(),
        &[
            Panel::new("sand flux", FLUX, "|Q - Q_bf| / Q_bf").with_z(FLUX_Z, "|dQ| / sigma"),
            Panel::new("q/m", Q_OVER_M, "|d(q/m)| / |q/m|_bf")
                .with_z(Q_OVER_M_Z, "|d(q/m)| / sigma"),
            Panel::new("field E_y", FIELD, "|dE| / |E_bf|").with_z(FIELD_Z, "|dE| / sigma"),
        ],
    );
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paired_deviations_have_the_textbook_standard_error_and_threshold() {
        // Differences 1, 2, 3, 4: mean 2.5, s = 1.291, se = s / 2; 3 degrees of freedom.
        let reference = [10.0, 20.0, 30.0, 40.0];
        let values = [11.0, 22.0, 33.0, 44.0];
        let d = Deviation::paired(&values, &reference);
        assert!((d.delta - 2.5).abs() < 1e-12);
        let s = (5.0f64 / 3.0).sqrt();
        assert!((d.se - s / 2.0).abs() < 1e-12, "{d:?}");
        assert!((d.relative - 0.1).abs() < 1e-12);
        assert_eq!(d.threshold, 3.182);
        assert!((d.z - 2.5 / (s / 2.0)).abs() < 1e-9);
        assert!(!d.within_noise() && d.describe().contains("resolved"));
        // The same spread around zero is noise.
        let d = Deviation::paired(&[9.0, 22.0, 27.0, 44.0], &reference);
        assert!(
            d.within_noise() && d.describe().contains("within the noise"),
            "{d:?}"
        );
        // A pair without a value (no airborne grain: NaN q/m) is left out.
        let d = Deviation::paired(&[f64::NAN, 22.0, 33.0], &[10.0, 20.0, 30.0]);
        assert!((d.delta - 2.5).abs() < 1e-12 && d.threshold == 12.706);
        // Identical runs: no deviation at all.
        let d = Deviation::paired(&reference, &reference);
        assert!(d.delta == 0.0 && d.z == 0.0 && d.within_noise());
    }

    #[test]
    fn window_means_weight_q_over_m_by_the_airborne_mass() {
        let row = |t, q, m| Row {
            t,
            flux: t,
            q_over_m: q,
            airborne_mass: m,
            ey: 2.0 * t,
            awake: 0.0,
        };
        let rows = [
            row(1.0, 100.0, 1.0),
            row(2.0, 1.0, 1.0),
            row(3.0, 4.0, 3.0),
            row(4.0, f64::NAN, 0.0),
        ];
        let [q, qm, e] = window_means(&rows, 1.0);
        assert_eq!((q, e), (3.0, 6.0));
        assert!((qm - 13.0 / 4.0).abs() < 1e-15);
        assert_eq!(t_975(5), 2.571);
        assert!(t_975(1000) == 1.96 && t_975(0).is_infinite());
    }
}
