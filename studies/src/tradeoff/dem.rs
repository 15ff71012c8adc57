//! Stage `dem`: the contact step `Δt2/t_c` and the normal law, and where the step fails.
//!
//! # The problem
//!
//! A head-on collision of the pair that sets the step bound, two grains of the scene's smallest
//! radius, at [`IMPACT_SPEED`] (the fastest impacts of saltation; the Hertz law's design speed),
//! gravity off, for each normal law of the scene's `dem` section: the linear spring–dashpot and
//! Hertz with Tsuji damping, both calibrated to the scene's restitution. Both have exact answers: the restitution is `e_n` by
//! construction, and the contact time is `π/ω_d` (linear) or the damped Hertz time of the
//! dimensionless collision at that speed (the `dem` crate's calibration). The step is
//! `Δt2 = t_c/n`, `n` from 160 down to 2; each collision is averaged over [`PHASES`] positions of
//! the first touch within a step (the kink of the force at touch and release otherwise makes
//! the error depend on luck). The touch and release times are located between steps by linear
//! interpolation of the gap (second order), so the contact-time error is the integrator's.
//!
//! Errors: `|e − e_n| / e_n` and `|t − t_c| / t_c`. Both laws are also run without damping
//! (`e_n = 1`), because the damped collision is **first order** in the step: the dashpot acts on
//! the half-step velocity (velocity Verlet as LAMMPS's `nve/sphere`), a lag of `Δt/2` in a force
//! that changes over `t_c`. Without the dashpot the same integrator is third order in the
//! restitution (about 2.5 for Hertz, whose stiffness `√δ` is not smooth at touch) and second order in
//! the contact time.
//!
//! # Where the step fails
//!
//! The scene check refuses `Δt2 > t_c/5` with the bound (DESIGN sections 3 and 11; the collision
//! points past it are built with `with_dt_unchecked`). The stability map is a bed: a hexagonal
//! packing of the smallest grains, released under gravity at exact tangency, stepped for
//! [`BED_CONTACT_TIMES`] contact times; it settles (its kinetic energy decays) while the step is
//! stable, and past the stability limit of velocity Verlet on the bed's stiffest mode its energy
//! grows until the overlap passes half a radius and the run stops with the blow-up error, which
//! names the grains, the step and the fix. The map draws the accuracy budget `t_c/10` (1 % on
//! the restitution and the contact time; a step past it runs with a warning) and the refusal
//! `t_c/5` (the bed's blow-up near `t_c/2.3`, with a margin of two).

use crate::{Error, Result};
use dem::{
    DemConfig, DemParams, DemScene, Grain, HertzConfig, NormalLaw, NormalLawConfig,
    NormalLawParams, SleepingConfig, World,
};
use glam::DVec2;

use super::{ChartSpec, Context, Point, StageReport};

/// Impact speed of the collision [m/s] (the fastest saltation impacts; Hertz's design speed).
pub const IMPACT_SPEED: f64 = 5.0;
/// First-touch phases averaged per collision.
pub const PHASES: usize = 32;
/// Duration of the bed stability run, in contact times.
pub const BED_CONTACT_TIMES: f64 = 200.0;

/// Error measure: restitution.
pub const RESTITUTION: &str = "head-on collision: |e - e_n| / e_n (analytic)";
/// Error measure: contact time.
pub const CONTACT_TIME: &str = "head-on collision: |t - t_c| / t_c (analytic)";
/// Error measure: the bed's kinetic energy after the stability run.
pub const BED_ENERGY: &str =
    "settling bed: kinetic energy per grain after 200 t_c / (m g D) (decays when stable)";

/// A normal law of the stage.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Law {
    /// Linear spring–dashpot.
    Linear,
    /// Hertz with Tsuji damping.
    Hertz,
}

impl Law {
    /// Both laws.
    pub const ALL: [Law; 2] = [Law::Linear, Law::Hertz];

    /// Chart label.
    pub fn label(self) -> &'static str {
        match self {
            Self::Linear => "Linear spring-dashpot",
            Self::Hertz => "Hertz (Tsuji damping)",
        }
    }
}

/// The scene's `dem` section with `law`, for an isolated problem: the scene's step rule (not its
/// fixed step, if any: the stage sets the step), no sleeping, and (for the collision) no gravity.
/// Hertz keeps the scene's moduli if the scene uses Hertz, with the design speed set to the
/// stage's impact speed so that the scene check's `t_c` is the collision's.
pub fn config(ctx: &Context<'_>, law: Law, gravity: bool) -> DemConfig {
    let base = DemConfig {
        dt: None,
        ..ctx.params.scene.dem.clone()
    };
    let normal_law = match (law, &base.normal_law) {
        (Law::Linear, _) => NormalLawConfig::Linear,
        (Law::Hertz, NormalLawConfig::Hertz(h)) => NormalLawConfig::Hertz(HertzConfig {
            design_speed: IMPACT_SPEED,
            ..h.clone()
        }),
        (Law::Hertz, NormalLawConfig::Linear) => NormalLawConfig::Hertz(HertzConfig {
            design_speed: IMPACT_SPEED,
            ..HertzConfig::default()
        }),
    };
    DemConfig {
        normal_law,
        gravity: if gravity { base.gravity } else { DVec2::ZERO },
        sleeping: SleepingConfig {
            enabled: false,
            ..SleepingConfig::default()
        },
        ..base
    }
}

/// The stage's pair: two grains of the scene's smallest radius.
#[derive(Clone, Debug, PartialEq)]
pub struct Collision {
    /// The law.
    pub law: Law,
    /// Validated parameters at the scene's default step.
    pub params: DemParams,
    /// Grain radius (m).
    pub radius: f64,
    /// Restitution the law is calibrated to.
    pub restitution: f64,
    /// Exact contact time at [`IMPACT_SPEED`] (s).
    pub contact_time: f64,
}

/// What one collision measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionOutcome {
    /// Restitution.
    pub restitution: f64,
    /// Contact time (s).
    pub contact_time: f64,
    /// Wall time of the stepping, set-up of the world excluded (s).
    pub wall_s: f64,
}

impl Collision {
    /// The pair of `law` for the scene, with the scene's restitution or `restitution`.
    pub fn new(ctx: &Context<'_>, law: Law, restitution: Option<f64>) -> Result<Self> {
        let p = ctx.params;
        let radius = 0.5 * p.bed.sizes.min_diameter();
        let scene = DemScene::monodisperse(p.bed.length, p.material.density, radius);
        let mut config = config(ctx, law, false);
        if let Some(e) = restitution {
            config.restitution = e;
        }
        let params = DemParams::new(&config, &scene)
            .map_err(|e| Error::setup("DEM parameters of the trade-off")(e.into()))?;
        let m_eff = 0.5 * dem::sphere_mass(radius, p.material.density);
        let r_eff = 0.5 * radius;
        let contact_time = match params.normal_law() {
            NormalLawParams::Linear(l) => l.contact_time(r_eff, m_eff, IMPACT_SPEED),
            NormalLawParams::Hertz(h, _) => h.contact_time(r_eff, m_eff, IMPACT_SPEED),
        };
        Ok(Self {
            law,
            restitution: config.restitution,
            params,
            radius,
            contact_time,
        })
    }

    /// The parameters with `dt`: checked against the bound where it allows, unchecked past it.
    pub fn params_with(&self, dt: f64) -> DemParams {
        let checked = DemConfig {
            dt: Some(dt),
            ..self.params.config().clone()
        };
        DemParams::new(&checked, self.params.scene())
            .unwrap_or_else(|_| self.params.clone().with_dt_unchecked(dt))
    }

    /// Whether the scene check would refuse `dt`, and its message.
    pub fn refusal(&self, dt: f64) -> Option<String> {
        let checked = DemConfig {
            dt: Some(dt),
            ..self.params.config().clone()
        };
        DemParams::new(&checked, self.params.scene())
            .err()
            .map(|e| format!("dem.{e}"))
    }

    /// One collision with `params` (from [`Self::params_with`]) with the first touch at `phase`
    /// ∈ [0, 1) of a step.
    pub fn collide(&self, params: &DemParams, phase: f64) -> Result<CollisionOutcome> {
        let dt = params.dt();
        let mut w = World::new(params.clone());
        let r = self.radius;
        let v = IMPACT_SPEED;
        let y = 0.01;
        let x0 = 0.5 * self.params.scene().length;
        let gap = 1e-3 * r + phase * v * dt;
        w.add_grain(Grain::at_rest(DVec2::new(x0, y), r).with_velocity(DVec2::new(0.5 * v, 0.0)))?;
        w.add_grain(
            Grain::at_rest(DVec2::new(x0 + 2.0 * r + gap, y), r)
                .with_velocity(DVec2::new(-0.5 * v, 0.0)),
        )?;
        let gap_of = |w: &World| (w.positions()[1] - w.positions()[0]).length() - 2.0 * r;
        let mut previous = gap_of(&w);
        let mut touch = None;
        // Timed from the end of the first step: the first builds the neighbour list (set-up).
        let mut start = std::time::Instant::now();
        let max_steps = ((gap / v + 10.0 * self.contact_time) / dt).ceil() as u64 + 10;
        for step in 1..=max_steps {
            w.run(1)?;
            if step == 1 {
                start = std::time::Instant::now();
            }
            let g = gap_of(&w);
            let t = step as f64 * dt;
            let crossing = t - dt * g / (g - previous);
            match touch {
                None if g < 0.0 => touch = Some(crossing),
                Some(t0) if g >= 0.0 => {
                    let rel = w.velocities()[1].x - w.velocities()[0].x;
                    return Ok(CollisionOutcome {
                        restitution: rel / v,
                        contact_time: crossing - t0,
                        wall_s: start.elapsed().as_secs_f64(),
                    });
                }
                _ => {}
            }
            previous = g;
        }
        Err(Error::NoCollision {
            law: self.law.label(),
            dt,
            max_steps,
        })
    }

    /// The collision's relative errors `(restitution, contact time)` with `params`, averaged over
    /// the phases, and the mean stepping time of one collision (s).
    pub fn errors(&self, params: &DemParams) -> Result<(f64, f64, f64)> {
        let (mut e, mut t, mut wall) = (0.0, 0.0, 0.0);
        for k in 0..PHASES {
            let m = self.collide(params, k as f64 / PHASES as f64)?;
            e += (m.restitution - self.restitution).abs() / self.restitution;
            t += (m.contact_time - self.contact_time).abs() / self.contact_time;
            wall += m.wall_s;
        }
        let n = PHASES as f64;
        Ok((e / n, t / n, wall / n))
    }
}

/// The stability problem: a hexagonal bed of the pair's grains settling under gravity.
#[derive(Clone, Debug)]
pub struct SettlingBed {
    /// The law's parameters at the default step (gravity on).
    pub params: DemParams,
    /// Grain radius (m).
    pub radius: f64,
    /// Columns and rows of the lattice.
    pub shape: (usize, usize),
    /// Contact time of the two grains, as the scene check computes it (s).
    pub contact_time: f64,
}

impl SettlingBed {
    /// A `cols × rows` bed of `law` for the scene's smallest grains.
    pub fn new(ctx: &Context<'_>, law: Law, cols: usize, rows: usize) -> Result<Self> {
        let p = ctx.params;
        let radius = 0.5 * p.bed.sizes.min_diameter();
        let scene = DemScene::monodisperse(2.0 * radius * cols as f64, p.material.density, radius);
        let params = DemParams::new(&config(ctx, law, true), &scene)
            .map_err(|e| Error::setup("DEM parameters of the trade-off bed")(e.into()))?;
        Ok(Self {
            contact_time: params.contact_time(),
            params,
            radius,
            shape: (cols, rows),
        })
    }

    /// Settles the bed for [`BED_CONTACT_TIMES`] contact times at `dt`; the kinetic energy per
    /// grain at the end over `m g D`, or the DEM's error (the blow-up stops the run).
    pub fn settle(&self, dt: f64) -> Result<f64, dem::DemError> {
        let params = self.params.clone().with_dt_unchecked(dt);
        let mut w = World::new(params);
        let r = self.radius;
        let (cols, rows) = self.shape;
        let dy = r * 3f64.sqrt();
        for j in 0..rows {
            for i in 0..cols {
                let x = (2 * i) as f64 * r + if j % 2 == 1 { r } else { 0.0 } + r;
                w.add_grain(Grain::at_rest(DVec2::new(x, r + j as f64 * dy), r))?;
            }
        }
        let steps = (BED_CONTACT_TIMES * self.contact_time / dt).ceil() as u64;
        w.run(steps)?;
        let m = dem::sphere_mass(r, self.params.scene().density);
        let scale = m * self.params.gravity().length() * 2.0 * r * w.len() as f64;
        Ok((w.kinetic_energy() + w.rotational_energy()) / scale)
    }
}

/// The divisors `n` of `Δt2 = t_c/n` of the collision sweep.
pub fn collision_divisors(quick: bool) -> Vec<f64> {
    if quick {
        vec![80.0, 40.0, 20.0, 10.0, 5.0]
    } else {
        vec![
            160.0, 113.0, 80.0, 56.0, 40.0, 28.0, 20.0, 14.0, 10.0, 7.0, 5.0, 3.5, 2.5,
        ]
    }
}

/// The divisors of the bed's stability map.
pub fn bed_divisors(quick: bool) -> Vec<f64> {
    if quick {
        vec![20.0, 10.0, 5.0, 3.0, 2.0]
    } else {
        vec![
            40.0, 20.0, 14.0, 10.0, 7.0, 5.0, 4.0, 3.5, 3.0, 2.5, 2.0, 1.7, 1.4, 1.2, 1.0,
        ]
    }
}

/// Runs the stage.
pub fn measure_stage(ctx: &Context<'_>) -> Result<StageReport> {
    super::single_threaded(|| run_here(ctx))?
}

fn run_here(ctx: &Context<'_>) -> Result<StageReport> {
    let mut report = StageReport::default();
    let scene = &ctx.params.scene.dem;
    let default_law = match scene.normal_law {
        NormalLawConfig::Linear => Law::Linear,
        NormalLawConfig::Hertz(_) => Law::Hertz,
    };
    // The scene's step as a fraction of its contact time (t_c/dem.steps_per_contact unless it
    // sets dt).
    let default_divisor = ctx.params.dem.contact_time() / ctx.params.dem.dt();
    // The scene's damped laws, and both without damping: the dashpot acts on the half-step
    // velocity (as LAMMPS's nve/sphere), which makes a damped collision first order in the step
    // while an elastic one is third order in the restitution and second in the contact time.
    let variants = [
        (Law::Linear, None, Law::Linear.label()),
        (Law::Hertz, None, Law::Hertz.label()),
        (Law::Linear, Some(1.0), "Linear, elastic (e_n = 1)"),
        (Law::Hertz, Some(1.0), "Hertz, elastic (e_n = 1)"),
    ];
    for (law, restitution, label) in variants {
        let c = Collision::new(ctx, law, restitution)?;
        report.notes.push(format!(
            "{label}: two {:.0} µm grains at {IMPACT_SPEED} m/s, e_n = {}, t_c = {:.4e} s; scene check bound t_c/{} = {:.4e} s",
            2e6 * c.radius,
            c.restitution,
            c.contact_time,
            c.params.config().min_steps_per_contact,
            c.params.dt_bound()
        ));
        for &n in &super::with_setting(collision_divisors(ctx.quick), default_divisor) {
            let dt = c.contact_time / n;
            // The parameters (for Hertz: the damping calibration) and the world are set-up, not
            // timed: the time is the stepping of one collision, the median of a few repeats.
            let params = c.params_with(dt);
            let errors = c.errors(&params);
            let mut walls: Vec<f64> = (0..ctx.timing.repeats.max(1) + 2)
                .filter_map(|_| c.errors(&params).ok().map(|r| r.2))
                .collect();
            let wall = super::median(&mut walls);
            let refused = c.refusal(dt);
            let mut points = match errors {
                Ok((e, t, _)) => [
                    Point::ok(label, "dt2/t_c", 1.0 / n, wall, e, RESTITUTION),
                    Point::ok(label, "dt2/t_c", 1.0 / n, wall, t, CONTACT_TIME),
                ],
                Err(e) => [
                    Point::ok(label, "dt2/t_c", 1.0 / n, wall, f64::NAN, RESTITUTION)
                        .failed(e.to_string()),
                    Point::ok(label, "dt2/t_c", 1.0 / n, wall, f64::NAN, CONTACT_TIME)
                        .failed(e.to_string()),
                ],
            };
            for p in &mut points {
                if let Some(why) = &refused {
                    // Measured with the check bypassed, to show what the refusal prevents.
                    *p = p
                        .clone()
                        .failed(format!("refused by the scene check: {why}"));
                }
                if law == default_law
                    && restitution.is_none()
                    && (n - default_divisor).abs() < 1e-9 * n
                {
                    *p = p.clone().default_setting();
                }
            }
            report.points.extend(points);
        }
    }
    let (cols, rows) = ctx.pick((40, 8), (20, 5));
    for law in Law::ALL {
        let bed = SettlingBed::new(ctx, law, cols, rows)?;
        let mut first_failure = None;
        for &n in &bed_divisors(ctx.quick) {
            let dt = bed.contact_time / n;
            let start = std::time::Instant::now();
            let result = bed.settle(dt);
            let wall = start.elapsed().as_secs_f64();
            report.points.push(match result {
                Ok(k) => Point::ok(law.label(), "dt2/t_c", 1.0 / n, wall, k, BED_ENERGY),
                Err(e) => {
                    if first_failure.is_none() {
                        first_failure = Some(n);
                        report
                            .notes
                            .push(format!("{} bed at dt2 = t_c/{n}: {e}", law.label()));
                    }
                    Point::ok(law.label(), "dt2/t_c", 1.0 / n, wall, f64::NAN, BED_ENERGY)
                        .failed(e.to_string())
                }
            });
        }
        if let Some(n) = first_failure {
            report.notes.push(format!(
                "{}: a {cols} x {rows} bed settles up to dt2 ~ t_c/{} and blows up from t_c/{n} on",
                law.label(),
                bed_divisors(ctx.quick)
                    .iter()
                    .copied()
                    .take_while(|&d| d > n)
                    .last()
                    .unwrap_or(f64::NAN)
            ));
        }
    }
    let bounds = || {
        vec![
            (
                1.0 / dem::ACCURACY_STEPS,
                format!("accuracy budget t_c/{}", dem::ACCURACY_STEPS),
            ),
            (
                1.0 / ctx.params.dem.config().min_steps_per_contact,
                format!(
                    "refused above t_c/{}",
                    ctx.params.dem.config().min_steps_per_contact
                ),
            ),
        ]
    };
    report.charts = vec![
        ChartSpec::tradeoff("dem: restitution", RESTITUTION, "|e - e_n| / e_n"),
        ChartSpec::tradeoff("dem: contact time", CONTACT_TIME, "|t - t_c| / t_c"),
        ChartSpec::map(
            "dem: restitution against the step",
            RESTITUTION,
            "|e - e_n| / e_n",
            "dt2 / t_c",
            bounds(),
        ),
        ChartSpec::map(
            "dem: stability map (settling bed)",
            BED_ENERGY,
            "kinetic energy per grain / (m g D)",
            "dt2 / t_c",
            bounds(),
        ),
    ];
    Ok(report)
}
