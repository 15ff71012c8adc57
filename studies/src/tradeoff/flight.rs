//! Stage `flight`: a grain's hop through the clean-air wind, `Δt1` against the integrator.
//!
//! # The problem
//!
//! A grain of the scene's mean diameter and density leaves the bed surface at a typical lift-off
//! velocity (1 m/s at 60° from the horizontal) and flies under gravity and drag (the scene's drag
//! law) through the clean-air log-law wind of the scene's `wind` section, `u = (u*/κ) ln(y/y0)`,
//! until it comes back down to its launch height. It starts resting on the surface plane (centre one
//! radius above the surface, where the log-law wind is already several m/s): the hop is a saltation
//! trajectory, and near the launch the wind changes over a fraction of a millimetre, which is what
//! makes the step matter. Each scheme (Euler, Heun, RK4) integrates it at `Δt1` from 1e-5 to 1e-2 s.
//! The landing is located inside the last step with the scheme's own partial step (Newton on its
//! length), so the measured error is the integrator's, not an interpolation's.
//!
//! Errors: the relative error of the **hop length** and of the **impact speed** against RK4 at
//! `Δt1 = 1e-6 s` (its own error there is below 1e-13, far under every point). Expected orders 1, 2
//! and 4.
//!
//! # Where a large step fails
//!
//! Free flight is not stiff: the drag relaxation rate is a few per second, so the explicit schemes'
//! absolute-stability bounds (`Δt1 λ ≤ 2` for Euler and Heun, `≤ 2.785` for RK4 on the negative
//! real axis, `λ` the largest rate of the linearized drag `|∂a/∂v|`) lie near 0.1–0.3 s, thousands
//! of default steps away. The stability map shows them on the second problem: a grain in its
//! terminal motion in a uniform wind, perturbed by 1 % of its settling speed, integrated over
//! `200/λ`. Below the bound the perturbation decays; just past it, it grows every step, and
//! [`Relaxation::amplification`] stops with [`FlightFailure::Unstable`], which names the bound. For the hop,
//! accuracy fails long before stability: at `Δt1 = 1e-2 s` Euler is already off by several percent.

use crate::Result;
use glam::DVec2;

use super::{ChartSpec, Context, Point, StageReport};
use sim_driver::flight::{DragLaw, FlightConfig, FlightIntegrator};

/// Standard gravity [m/s²].
const GRAVITY: f64 = 9.81;
/// Lift-off speed of the hop [m/s] (typical of saltation: a few times u*).
pub const LAUNCH_SPEED: f64 = 1.0;
/// Lift-off angle from the horizontal (degrees).
pub const LAUNCH_ANGLE_DEG: f64 = 60.0;
/// Step of the reference hop (RK4) (s).
pub const REFERENCE_DT: f64 = 1e-6;
/// The hop gives up after this simulated time (s) (a hop takes about 0.2 s).
const MAX_FLIGHT_TIME: f64 = 10.0;
/// Real-axis stability limit `|z|` of the classical RK4 (`|R(−z)| = 1`).
pub const RK4_REAL_LIMIT: f64 = 2.785_293_563;

/// The schemes, in chart order.
pub const SCHEMES: [FlightIntegrator; 3] = [
    FlightIntegrator::Euler,
    FlightIntegrator::Heun,
    FlightIntegrator::Rk4,
];

/// A chart label of a scheme.
pub fn scheme_label(scheme: FlightIntegrator) -> &'static str {
    match scheme {
        FlightIntegrator::Euler => "Euler",
        FlightIntegrator::Heun => "Heun",
        FlightIntegrator::Rk4 => "RK4",
    }
}

/// The largest `Δt λ` for which the scheme damps a mode decaying at rate `λ` (negative real axis).
pub fn stability_limit(scheme: FlightIntegrator) -> f64 {
    match scheme {
        FlightIntegrator::Euler | FlightIntegrator::Heun => 2.0,
        FlightIntegrator::Rk4 => RK4_REAL_LIMIT,
    }
}

/// Why a flight could not be measured.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FlightFailure {
    /// The velocity perturbation grew: the step is past the scheme's stability bound.
    #[error(
        "{scheme} at dt1 = {dt:e} s is unstable: a velocity perturbation grew {growth:.3e}-fold in \
         {steps} steps ({per_step:.4} per step); the drag relaxes at {rate:.4} /s, so {scheme} needs dt1 <= {bound:.4e} s \
         ({limit} / rate)"
    )]
    Unstable {
        /// The scheme.
        scheme: &'static str,
        /// The step (s).
        dt: f64,
        /// Growth of the perturbation when stopped.
        growth: f64,
        /// Mean growth per step, `growth^(1/steps)` (> 1).
        per_step: f64,
        /// Steps taken.
        steps: usize,
        /// Largest drag relaxation rate `|∂a/∂v|` [1/s].
        rate: f64,
        /// The stability bound (s).
        bound: f64,
        /// The scheme's real-axis limit `Δt λ`.
        limit: f64,
    },
    /// A position or velocity became NaN or infinite.
    #[error("{scheme} at dt1 = {dt:e} s: the state became non-finite after {steps} steps")]
    NonFinite {
        /// The scheme.
        scheme: &'static str,
        /// The step (s).
        dt: f64,
        /// Steps taken.
        steps: usize,
    },
    /// The grain did not come back down within the time limit.
    #[error("{scheme} at dt1 = {dt:e} s: the grain did not land within {limit} s")]
    NoLanding {
        /// The scheme.
        scheme: &'static str,
        /// The step (s).
        dt: f64,
        /// The time limit (s).
        limit: f64,
    },
}

/// A grain in the clean-air log-law wind of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Grain {
    /// Radius (m).
    pub radius: f64,
    /// Mass (kg).
    pub mass: f64,
    /// Air density [kg/m³].
    pub air_density: f64,
    /// Kinematic viscosity of air [m²/s].
    pub viscosity: f64,
    /// Drag law.
    pub drag: DragLaw,
    /// Friction velocity u* [m/s].
    pub u_star: f64,
    /// Von Kármán constant.
    pub kappa: f64,
    /// Roughness height y0 (m) (the wind vanishes below it).
    pub roughness: f64,
}

impl Grain {
    /// The scene's mean grain in the scene's clean-air wind.
    pub fn from_scene(ctx: &Context<'_>, flight: &FlightConfig) -> Self {
        let p = ctx.params;
        let radius = 0.5 * p.bed.sizes.mean_diameter();
        Self {
            radius,
            mass: 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3) * p.material.density,
            air_density: p.wind.air_density(),
            viscosity: p.wind.viscosity(),
            drag: flight.drag_law,
            u_star: p.wind.u_star(),
            kappa: p.wind.kappa(),
            roughness: p.wind.roughness(),
        }
    }

    /// The log-law wind at height `y` above the bed surface [m/s] (0 below y0).
    pub fn wind(&self, y: f64) -> f64 {
        if y <= self.roughness {
            0.0
        } else {
            self.u_star / self.kappa * (y / self.roughness).ln()
        }
    }

    /// Acceleration under gravity and drag in a wind `u` [m/s²].
    pub fn accel_in(&self, u: DVec2, v: DVec2) -> DVec2 {
        let f = self
            .drag
            .force(self.radius, u - v, self.air_density, self.viscosity);
        DVec2::new(0.0, -GRAVITY) + f / self.mass
    }

    /// Acceleration at position `x` (y above the bed surface) and velocity `v` [m/s²].
    pub fn accel(&self, x: DVec2, v: DVec2) -> DVec2 {
        self.accel_in(DVec2::new(self.wind(x.y), 0.0), v)
    }

    /// The largest relaxation rate of the drag, `max |eig(∂a/∂v)|` [1/s], at velocity `v` in the
    /// wind `u` (central differences; the Jacobian is symmetric, its eigenvalues real).
    pub fn relaxation_rate(&self, u: DVec2, v: DVec2) -> f64 {
        let h = 1e-6 * (u - v).length().max(1e-3);
        let col =
            |e: DVec2| (self.accel_in(u, v + h * e) - self.accel_in(u, v - h * e)) / (2.0 * h);
        let (c0, c1) = (col(DVec2::X), col(DVec2::Y));
        // Eigenvalues of [[a, b], [c, d]].
        let (a, b, c, d) = (c0.x, c1.x, c0.y, c1.y);
        let tr = a + d;
        let disc = ((a - d) * (a - d) + 4.0 * b * c).max(0.0).sqrt();
        0.5 * (tr.abs() + disc)
    }

    /// The settling speed in still air [m/s]: drag balances gravity (bisection).
    pub fn settling_speed(&self) -> f64 {
        let weight = self.mass * GRAVITY;
        let drag = |w: f64| {
            self.drag
                .force(
                    self.radius,
                    DVec2::new(0.0, w),
                    self.air_density,
                    self.viscosity,
                )
                .y
        };
        let (mut lo, mut hi) = (0.0, 1.0);
        while drag(hi) < weight {
            hi *= 2.0;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if drag(mid) < weight {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }
}

/// What a hop measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hop {
    /// Horizontal distance from lift-off to landing (m).
    pub length: f64,
    /// Speed at landing [m/s].
    pub impact_speed: f64,
    /// Flight time (s).
    pub duration: f64,
    /// Full steps taken (plus the partial landing step).
    pub steps: usize,
}

/// The hop of the stage: a grain launched from the surface plane at `speed` and `angle`.
#[derive(Clone, Debug, PartialEq)]
pub struct HopProblem {
    /// The grain and the wind.
    pub grain: Grain,
    /// Launch height above the bed surface (one radius: resting on the surface) (m).
    pub launch_height: f64,
    /// Launch velocity [m/s].
    pub launch_velocity: DVec2,
}

impl HopProblem {
    /// The stage's hop for the scene's grain: 1 m/s at 60°, from one radius above the surface.
    pub fn new(grain: Grain) -> Self {
        let a = LAUNCH_ANGLE_DEG.to_radians();
        Self {
            launch_height: grain.radius,
            launch_velocity: LAUNCH_SPEED * DVec2::new(a.cos(), a.sin()),
            grain,
        }
    }

    /// Integrates the hop with `scheme` at step `dt` until the grain is back at its launch height.
    pub fn fly(&self, scheme: FlightIntegrator, dt: f64) -> Result<Hop, FlightFailure> {
        let label = scheme_label(scheme);
        let g = &self.grain;
        let accel = |x: DVec2, v: DVec2| g.accel(x, v);
        let h0 = self.launch_height;
        let (mut x, mut v) = (DVec2::new(0.0, h0), self.launch_velocity);
        let max_steps = (MAX_FLIGHT_TIME / dt).ceil() as usize;
        for step in 0..max_steps {
            let (x1, v1) = scheme.step(x, v, dt, accel);
            if !(x1.is_finite() && v1.is_finite()) {
                return Err(FlightFailure::NonFinite {
                    scheme: label,
                    dt,
                    steps: step + 1,
                });
            }
            if x1.y < h0 && v1.y < 0.0 {
                // Landed inside this step: find the partial step tau that ends at the launch height,
                // with the scheme's own step (Newton on tau, slope = the vertical velocity there).
                let mut tau = dt * (x.y - h0) / (x.y - x1.y);
                let (mut xe, mut ve) = scheme.step(x, v, tau, accel);
                for _ in 0..50 {
                    let next = (tau - (xe.y - h0) / ve.y).clamp(0.0, dt);
                    let change = (next - tau).abs();
                    tau = next;
                    (xe, ve) = scheme.step(x, v, tau, accel);
                    if change <= 1e-15 * dt {
                        break;
                    }
                }
                return Ok(Hop {
                    length: xe.x,
                    impact_speed: ve.length(),
                    duration: step as f64 * dt + tau,
                    steps: step + 1,
                });
            }
            (x, v) = (x1, v1);
        }
        Err(FlightFailure::NoLanding {
            scheme: label,
            dt,
            limit: MAX_FLIGHT_TIME,
        })
    }

    /// The reference hop: RK4 at [`REFERENCE_DT`].
    pub fn reference(&self) -> Result<Hop, FlightFailure> {
        self.fly(FlightIntegrator::Rk4, REFERENCE_DT)
    }

    /// The drag time `τ_r = 4 D ρ_p / (3 C_D ρ_a |u − v|)` at lift-off (s).
    pub fn launch_drag_time(&self) -> f64 {
        let g = &self.grain;
        let rel = DVec2::new(g.wind(self.launch_height), 0.0) - self.launch_velocity;
        let density = g.mass / (4.0 / 3.0 * std::f64::consts::PI * g.radius.powi(3));
        g.drag
            .relaxation_time(g.radius, density, rel.length(), g.air_density, g.viscosity)
    }

    /// The largest drag relaxation rate along the reference hop [1/s] (sampled every 1 ms): the
    /// stability bound of a scheme on the hop is its real-axis limit over this rate.
    pub fn max_relaxation_rate(&self) -> f64 {
        let g = &self.grain;
        let (mut x, mut v) = (DVec2::new(0.0, self.launch_height), self.launch_velocity);
        let dt = 1e-5;
        let mut rate = 0.0_f64;
        for step in 0..(MAX_FLIGHT_TIME / dt) as usize {
            if step % 100 == 0 {
                rate = rate.max(g.relaxation_rate(DVec2::new(g.wind(x.y), 0.0), v));
            }
            (x, v) = FlightIntegrator::Rk4.step(x, v, dt, |x, v| g.accel(x, v));
            if x.y < self.launch_height && v.y < 0.0 {
                break;
            }
        }
        rate
    }
}

/// The stability problem: a grain in its terminal motion in a uniform wind, perturbed.
#[derive(Clone, Debug, PartialEq)]
pub struct Relaxation {
    /// The grain.
    pub grain: Grain,
    /// The uniform wind [m/s] (the log law at 5 cm).
    pub wind: DVec2,
    /// Terminal velocity `(u, −w_s)` [m/s].
    pub terminal: DVec2,
    /// Initial perturbation of the velocity (1 % of the settling speed, vertical: the stiffest
    /// direction) [m/s].
    pub perturbation: DVec2,
    /// Largest relaxation rate `|∂a/∂v|` at the terminal state [1/s].
    pub rate: f64,
}

impl Relaxation {
    /// Rates `200/λ` of simulated time: a mode past the bound grows by `e^{200 ln|R|/(Δt λ)}`, a
    /// decade or more 2 % past it.
    pub const DURATION_RATES: f64 = 200.0;

    /// The problem for `grain`.
    pub fn new(grain: Grain) -> Self {
        let wind = DVec2::new(grain.wind(0.05), 0.0);
        let ws = grain.settling_speed();
        let terminal = wind - DVec2::new(0.0, ws);
        let rate = grain.relaxation_rate(wind, terminal);
        Self {
            perturbation: DVec2::new(0.0, 0.01 * ws),
            grain,
            wind,
            terminal,
            rate,
        }
    }

    /// The scheme's stability bound for this problem (s).
    pub fn bound(&self, scheme: FlightIntegrator) -> f64 {
        stability_limit(scheme) / self.rate
    }

    /// Integrates over `200/λ` at step `dt`; returns the mean amplification of the perturbation
    /// per step, `(|v(T) − v_t| / |δv(0)|)^(1/steps)` (for the linearized ODE the scheme's
    /// `|R(−Δt λ)|`, below 1 when stable), or `Unstable` as soon as the perturbation has grown
    /// tenfold, or at the end if it grew at all.
    pub fn amplification(&self, scheme: FlightIntegrator, dt: f64) -> Result<f64, FlightFailure> {
        let label = scheme_label(scheme);
        let g = &self.grain;
        let wind = self.wind;
        let accel = |_: DVec2, v: DVec2| g.accel_in(wind, v);
        let steps = (Self::DURATION_RATES / (self.rate * dt)).ceil() as usize;
        let (mut x, mut v) = (DVec2::ZERO, self.terminal + self.perturbation);
        let size = self.perturbation.length();
        let unstable = |growth: f64, steps: usize| FlightFailure::Unstable {
            scheme: label,
            dt,
            growth,
            per_step: growth.powf(1.0 / steps as f64),
            steps,
            rate: self.rate,
            bound: self.bound(scheme),
            limit: stability_limit(scheme),
        };
        for step in 0..steps {
            (x, v) = scheme.step(x, v, dt, accel);
            if !v.is_finite() {
                return Err(FlightFailure::NonFinite {
                    scheme: label,
                    dt,
                    steps: step + 1,
                });
            }
            let growth = (v - self.terminal).length() / size;
            if growth > 10.0 {
                return Err(unstable(growth, step + 1));
            }
            // Decayed a millionfold: stable. Stop before rounding (1e-16 of the velocity, 1e-14
            // of the perturbation) floors the measured factor.
            if growth < 1e-6 {
                return Ok(growth.powf(1.0 / (step + 1) as f64));
            }
        }
        let growth = (v - self.terminal).length() / size;
        if growth > 1.0 {
            return Err(unstable(growth, steps));
        }
        Ok(growth.powf(1.0 / steps as f64))
    }
}

/// The steps `Δt1` of the hop sweep (s).
pub fn hop_steps(quick: bool) -> Vec<f64> {
    if quick {
        vec![2e-5, 1e-4, 5e-4, 2e-3, 1e-2]
    } else {
        vec![1e-5, 2e-5, 5e-5, 1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2]
    }
}

/// The `Δt1 λ` of the stability sweep: around and past each scheme's limit.
pub fn stability_steps(quick: bool) -> Vec<f64> {
    if quick {
        vec![0.5, 1.5, 1.98, 2.02, 2.7, 2.85]
    } else {
        vec![
            0.25, 0.5, 1.5, 1.9, 1.98, 2.02, 2.1, 2.5, 2.7, 2.76, 2.81, 2.9, 3.2,
        ]
    }
}

/// Error measure of the hop length.
pub const HOP_LENGTH: &str = "hop length: relative error vs RK4 at dt1 = 1e-6 s";
/// Error measure of the impact speed.
pub const IMPACT_SPEED: &str = "impact speed: relative error vs RK4 at dt1 = 1e-6 s";
/// Error measure of the stability map.
pub const AMPLIFICATION: &str =
    "amplification of a perturbation of terminal motion per step (exact: e^-(dt1 rate))";

/// Runs the stage.
pub fn measure_stage(ctx: &Context<'_>) -> Result<StageReport> {
    super::single_threaded(|| run_here(ctx))?
}

fn run_here(ctx: &Context<'_>) -> Result<StageReport> {
    let flight = ctx.params.flight.clone();
    let grain = Grain::from_scene(ctx, &flight);
    let hop = HopProblem::new(grain.clone());
    let reference = hop.reference()?;
    let rate = hop.max_relaxation_rate();
    let mut report = StageReport {
        notes: vec![
            format!(
                "hop of a {:.0} µm grain: {:.4} m long, {:.4} s, impact at {:.4} m/s (RK4, dt1 = {REFERENCE_DT:e} s); \
                 drag time at lift-off {:.4} s, largest drag relaxation rate on the hop {:.3} /s",
                2e6 * grain.radius,
                reference.length,
                reference.duration,
                reference.impact_speed,
                hop.launch_drag_time(),
                rate
            ),
            format!(
                "stability bounds on the hop: Euler and Heun dt1 <= {:.3e} s, RK4 <= {:.3e} s",
                2.0 / rate,
                RK4_REAL_LIMIT / rate
            ),
        ],
        ..StageReport::default()
    };

    for scheme in SCHEMES {
        for &dt in &super::with_setting(hop_steps(ctx.quick), flight.dt) {
            let (wall, result) = ctx.timing.measure(|| hop.fly(scheme, dt));
            let label = scheme_label(scheme);
            let is_default = scheme == flight.integrator && (dt - flight.dt).abs() <= 1e-12 * dt;
            let (mut length, mut speed) = match result {
                Ok(h) => (
                    Point::ok(
                        label,
                        "dt1_s",
                        dt,
                        wall,
                        rel(h.length, reference.length),
                        HOP_LENGTH,
                    ),
                    Point::ok(
                        label,
                        "dt1_s",
                        dt,
                        wall,
                        rel(h.impact_speed, reference.impact_speed),
                        IMPACT_SPEED,
                    ),
                ),
                Err(e) => (
                    Point::ok(label, "dt1_s", dt, wall, f64::NAN, HOP_LENGTH).failed(e.to_string()),
                    Point::ok(label, "dt1_s", dt, wall, f64::NAN, IMPACT_SPEED)
                        .failed(e.to_string()),
                ),
            };
            if dt * rate > stability_limit(scheme) && length.failure.is_none() {
                let why = format!(
                    "dt1 = {dt:e} s is past {label}'s stability bound {:.3e} s",
                    stability_limit(scheme) / rate
                );
                length = length.failed(why.clone());
                speed = speed.failed(why);
            }
            if is_default {
                length = length.default_setting();
                speed = speed.default_setting();
            }
            report.points.push(length);
            report.points.push(speed);
        }
    }

    let relax = Relaxation::new(grain);
    report.notes.push(format!(
        "terminal motion: settling speed {:.4} m/s in a {:.3} m/s wind, relaxation rate {:.4} /s: \
         Euler/Heun bound {:.4e} s, RK4 {:.4e} s",
        -relax.terminal.y,
        relax.wind.x,
        relax.rate,
        relax.bound(FlightIntegrator::Euler),
        relax.bound(FlightIntegrator::Rk4)
    ));
    for scheme in SCHEMES {
        for &z in &stability_steps(ctx.quick) {
            let dt = z / relax.rate;
            let start = std::time::Instant::now();
            let result = relax.amplification(scheme, dt);
            let wall = start.elapsed().as_secs_f64();
            let label = scheme_label(scheme);
            let point = match result {
                Ok(a) => Point::ok(label, "dt1*rate", z, wall, a, AMPLIFICATION),
                Err(e) => {
                    let growth = match e {
                        FlightFailure::Unstable { per_step, .. } => per_step,
                        _ => f64::NAN,
                    };
                    if z > stability_limit(scheme) && z < stability_limit(scheme) * 1.02 {
                        report.notes.push(format!("refused: {e}"));
                    }
                    Point::ok(label, "dt1*rate", z, wall, growth, AMPLIFICATION)
                        .failed(e.to_string())
                }
            };
            report.points.push(point);
        }
    }

    report.charts = vec![
        ChartSpec::tradeoff(
            "flight: hop length",
            HOP_LENGTH,
            "relative error of the hop length",
        ),
        ChartSpec::tradeoff(
            "flight: impact speed",
            IMPACT_SPEED,
            "relative error of the impact speed",
        ),
        ChartSpec::map(
            "flight: hop length against dt1",
            HOP_LENGTH,
            "relative error of the hop length",
            "dt1 [s]",
            vec![
                (2.0 / rate, "Euler/Heun stability bound".into()),
                (RK4_REAL_LIMIT / rate, "RK4 stability bound".into()),
            ],
        ),
        ChartSpec::map(
            "flight: stability (perturbed terminal motion)",
            AMPLIFICATION,
            "amplification per step (> 1: grows)",
            "dt1 x relaxation rate",
            vec![
                (2.0, "Euler/Heun bound (2)".into()),
                (RK4_REAL_LIMIT, "RK4 bound (2.785)".into()),
            ],
        )
        .linear_y(),
    ];
    Ok(report)
}

/// Relative difference `|a − b| / |b|`.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
