//! Stage `stiffness`: the DEM's contact stiffness `k_n` and contact step `Δt2`, chosen by what
//! they change in the splash and in the coupled run (DESIGN section 3; issue 13, item 2).
//!
//! # The problem
//!
//! Both knobs set a run's cost: the sub-steps per flight step are `Δt1 / Δt2`, and
//! `Δt2 = t_c / n` with `t_c ∝ 1/√k_n`, so a spring ten times softer or a step twice as large
//! is 3.2× or 2× fewer sub-steps. Neither is a material constant: a soft spring only lets the
//! grains overlap more (the charge model takes its contact area from Hertz theory with the real
//! elastic constants, DESIGN section 5, so the spring does not reach the charging), and the
//! step's own error is measured on one collision by stage `dem`. What they change in the
//! observables is measured here, against one reference: the scene's `k_n` at `t_c/40`.
//!
//! - **Step series** at the scene's `k_n`: `Δt2 = t_c/20, t_c/10, t_c/5` (quick: the scene's).
//! - **Stiffness series** at the scene's step (`t_c/10`): `k_n` × 0.3, 0.1, 0.03 (2000 → 600, 200
//!   and 60 N/m; quick: × 0.1).
//! - **Both at once**: `k_n` × 0.1 at `t_c/10` (the full stage only, when the scene's step is not
//!   already `t_c/10`).
//!
//! For each setting, with the same seeds:
//!
//! 1. **the splash** ([`crate::splash`]: the experiment of `aeolian splash`): a grain of the bed's
//!    mean diameter fired at `v/√(g D̄) = 107` (Beladjine et al. 2007) at 10°, 40° and 90° into a
//!    2 cm strip of the scene's bed, [`SPLASH_SHOTS`] shots each at the same aims for every
//!    setting: the restitution, the rebound angle and the ejecta, against the reference's in
//!    units of their combined standard error;
//! 2. **the coupled run** on the `bed-model` stage's strip (2 cm, 0.5 s, the window from 0.2 s;
//!    quick 1 cm, 40 ms), one thread, [`super::run::seeds`] seeds: the flux, q/m of the airborne
//!    grains, the field at the first output height and the e-folding height of the flux profile,
//!    as paired deviations from the reference (same seed), and the largest overlap any contact
//!    reached (`worst_overlap_ratio` of `summary.json`, which the soft-spring warning reads).
//!
//! A setting whose splash or run stops (an overlap past half a radius: a spring too soft for a
//! 5 m/s impact) is drawn as failed, with the DEM's message.
//!
//! # Reading it
//!
//! The default `k_n` is the softest whose deviations are all within the noise (DESIGN section 3);
//! the default step the largest. A deviation within the noise of four 2 cm runs is not proof of
//! agreement: the errors of the reference runs themselves (noted) say how large a change the
//! stage can resolve. docs/tradeoff.md (`stiffness`) reads the measured chart.

use crate::Result;

use super::run::{Deviation, ReplicaMean, RunResult, Strip, seeds, simulate, t_975};
use super::{ChartSpec, Context, Point, StageReport};
use crate::splash::{Condition, SampleMean, SplashOptions, beladjine_speed_ratio};
use sim_driver::scene::SceneParams;

/// Shots per impact angle of the splash part (quick: 2).
pub const SPLASH_SHOTS: u64 = 24;
/// Impact angles of the splash part (degrees) (Beladjine et al.'s 10°, 40° and 90°).
pub const SPLASH_ANGLES: [f64; 3] = [10.0, 40.0, 90.0];

/// Method label: the step series at the scene's stiffness.
pub const STEP: &str = "dt2 = t_c/n at the scene's k_n";
/// Method label: the stiffness series at the scene's step.
pub const STIFFNESS: &str = "k_n at the scene's dt2";
/// Method label: a softer spring and a larger step at once.
pub const BOTH: &str = "k_n x 0.1 at t_c/10";

/// Error measures: the paired relative deviations of the coupled run from the reference.
pub const FLUX: &str = "coupled run: sand flux |Q - Q_ref| / Q_ref (same seed)";
/// See [`FLUX`].
pub const Q_OVER_M: &str = "coupled run: q/m of the airborne grains |d(q/m)| / |q/m|_ref";
/// See [`FLUX`].
pub const FIELD: &str = "coupled run: field E_y at the first output height |dE| / |E_ref|";
/// See [`FLUX`].
pub const HEIGHT: &str = "coupled run: e-folding height of the flux |dh| / h_ref";
/// The coupled run's deviations in standard errors (the largest of flux, q/m and height).
pub const RUN_Z: &str =
    "coupled run: largest of |dQ|, |d(q/m)|, |dh| / sigma (paired; below t_0.975: noise)";
/// The splash's deviations in standard errors (the largest over the angles and statistics).
pub const SPLASH_Z: &str = "splash at v/sqrt(gD) = 107: largest |d| / sigma of e, rebound angle, ejecta over 10, 40, 90 deg";
/// The splash's largest relative deviation.
pub const SPLASH: &str =
    "splash at v/sqrt(gD) = 107: largest |d| / ref of e, rebound angle, ejecta over 10, 40, 90 deg";
/// Not an error: the largest overlap of the coupled run, as a fraction of the sum of radii.
pub const OVERLAP: &str =
    "coupled run: largest overlap / (R_i + R_j) (the soft-spring warning's measure)";

/// One setting of the knobs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setting {
    /// Its series ([`STEP`], [`STIFFNESS`], [`BOTH`]; the reference has none).
    pub method: &'static str,
    /// `dem.k_n` [N/m].
    pub k_n: f64,
    /// `Δt2 = t_c / steps_per_contact`.
    pub steps_per_contact: f64,
}

impl Setting {
    /// The knob the series sweeps, and its value.
    fn knob(&self) -> (&'static str, f64) {
        match self.method {
            STEP => ("dt2/t_c", 1.0 / self.steps_per_contact),
            _ => ("k_n_N_per_m", self.k_n),
        }
    }

    /// The scene `params` with this setting's `dem.k_n` and step (`dem.dt` unset).
    fn apply(&self, params: &SceneParams, extra: &[String]) -> Result<SceneParams> {
        let mut scene = params.scene.clone();
        let mut set = extra.to_vec();
        set.extend([
            format!("dem.k_n={:e}", self.k_n),
            "dem.dt=None".to_string(),
            format!("dem.steps_per_contact={:e}", self.steps_per_contact),
            format!(
                "dem.min_steps_per_contact={:e}",
                params
                    .dem
                    .config()
                    .min_steps_per_contact
                    .min(self.steps_per_contact)
            ),
        ]);
        scene.apply_overrides(&set)?;
        Ok(scene.validate()?)
    }
}

/// The reference (the scene's `k_n` at `t_c/40`) and the settings, in order.
pub fn settings(ctx: &Context<'_>) -> (Setting, Vec<Setting>) {
    let k = ctx.params.dem.config().k_n;
    let n = ctx.params.dem.config().steps_per_contact;
    let reference = Setting {
        method: "reference",
        k_n: k,
        steps_per_contact: 40.0,
    };
    let step = |steps| Setting {
        method: STEP,
        k_n: k,
        steps_per_contact: steps,
    };
    let stiffness = |factor: f64| Setting {
        method: STIFFNESS,
        k_n: factor * k,
        steps_per_contact: n,
    };
    let list = if ctx.quick {
        vec![step(n), stiffness(0.1)]
    } else {
        let mut list = vec![
            step(20.0),
            step(10.0),
            step(5.0),
            stiffness(0.3),
            stiffness(0.1),
            stiffness(0.03),
        ];
        if n != 10.0 {
            list.push(Setting {
                method: BOTH,
                k_n: 0.1 * k,
                steps_per_contact: 10.0,
            });
        }
        list
    };
    (reference, list)
}

/// The coupled run's strip (the `bed-model` stage's; quick: shorter, the reference at t_c/40
/// being the stage's cost).
pub fn strip(ctx: &Context<'_>) -> Strip {
    let strip = super::bed_model::strip(ctx);
    if ctx.quick {
        Strip {
            t_max: 0.04,
            window_start: 0.02,
            ..strip
        }
    } else {
        strip
    }
}

/// What one setting measured.
pub struct Measured {
    /// The setting.
    pub setting: Setting,
    /// The splash conditions, one per angle of [`SPLASH_ANGLES`] (quick: the first), or why it
    /// stopped.
    pub splash: std::result::Result<Vec<Condition>, String>,
    /// The coupled runs, one per seed, or why one stopped.
    pub runs: std::result::Result<Vec<RunResult>, String>,
    /// The largest overlap over the runs / (R_i + R_j).
    pub worst_overlap: f64,
    /// Sub-steps per flight step.
    pub substeps: f64,
    /// Wall time of the runs until one stopped (the cost of finding out) (s).
    pub elapsed_s: f64,
}

impl Measured {
    fn values(&self, k: usize) -> Vec<f64> {
        match &self.runs {
            Ok(runs) => runs
                .iter()
                .map(|r| match k {
                    3 => r.e_folding.unwrap_or(f64::NAN),
                    k => r.means[k],
                })
                .collect(),
            Err(_) => Vec::new(),
        }
    }

    fn wall_s(&self) -> f64 {
        match &self.runs {
            Ok(runs) => runs.iter().map(|r| r.wall_s).sum::<f64>() / runs.len().max(1) as f64,
            Err(_) => self.elapsed_s,
        }
    }
}

/// Measures one setting.
fn measure(ctx: &Context<'_>, setting: Setting, strip: &Strip) -> Result<Measured> {
    let angles: Vec<f64> = if ctx.quick {
        SPLASH_ANGLES[..1].to_vec()
    } else {
        SPLASH_ANGLES.to_vec()
    };
    let splash_params = setting.apply(ctx.params, &["domain.length=0.02".to_string()])?;
    let d = splash_params.bed.sizes.mean_diameter();
    let options = SplashOptions {
        speeds: vec![beladjine_speed_ratio() * (9.8_f64 * d).sqrt()],
        angles,
        repeat: ctx.pick(SPLASH_SHOTS, 2),
    };
    let splash = crate::splash::compute(&splash_params, &options)
        .map(|r| r.conditions)
        .map_err(|e| format!("{e:#}"));
    let mut runs = Vec::new();
    let mut worst_overlap: f64 = 0.0;
    let mut failure = None;
    let mut substeps = f64::NAN;
    let start = std::time::Instant::now();
    for &seed in &seeds(ctx) {
        let mut set = strip.overrides();
        set.push(format!("seed={seed}"));
        set.push("bed.model=Dem".into());
        let p = setting.apply(ctx.params, &set)?;
        substeps = p.dem.substeps(p.flight.dt) as f64;
        match simulate(&p, strip) {
            Ok(r) => {
                worst_overlap = worst_overlap.max(r.worst_overlap_ratio);
                runs.push(r);
            }
            Err(e) => {
                failure = Some(format!("seed {seed}: {e:#}"));
                break;
            }
        }
    }
    Ok(Measured {
        setting,
        splash,
        runs: match failure {
            None => Ok(runs),
            Some(why) => Err(why),
        },
        worst_overlap,
        substeps,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}

/// Runs the stage.
pub fn measure_stage(ctx: &Context<'_>) -> Result<StageReport> {
    super::single_threaded(|| {
        let strip = strip(ctx);
        let (reference, list) = settings(ctx);
        let reference = measure(ctx, reference, &strip)?;
        let mut all = Vec::new();
        for s in list {
            all.push(measure(ctx, s, &strip)?);
        }
        report(ctx, &strip, &reference, &all)
    })?
}

/// `|a − b| / √(se_a² + se_b²)` and `|a − b| / |b|` of two sample means (NaN without both).
fn splash_deviation(a: &SampleMean, b: &SampleMean) -> (f64, f64) {
    let d = (a.mean - b.mean).abs();
    (d / (a.se * a.se + b.se * b.se).sqrt(), d / b.mean.abs())
}

/// The largest z and relative deviation of `splash` from `reference` over the angles and the
/// three statistics (NaNs, where no shot rebounded, left out).
fn splash_largest(splash: &[Condition], reference: &[Condition]) -> (f64, f64) {
    let (mut z, mut rel) = (0.0_f64, 0.0_f64);
    for (c, r) in splash.iter().zip(reference) {
        for (a, b) in [
            (&c.restitution, &r.restitution),
            (&c.rebound_angle, &r.rebound_angle),
            (&c.ejecta, &r.ejecta),
        ] {
            let (zi, ri) = splash_deviation(a, b);
            if zi.is_finite() {
                z = z.max(zi);
            }
            if ri.is_finite() {
                rel = rel.max(ri);
            }
        }
    }
    (z, rel)
}

fn describe_splash(conditions: &[Condition]) -> String {
    conditions
        .iter()
        .map(|c| {
            format!(
                "{:.0}°: e {:.3} ± {:.3}, rebound {:.1} ± {:.1}°, ejecta {:.2} ± {:.2}",
                c.angle,
                c.restitution.mean,
                c.restitution.se,
                c.rebound_angle.mean,
                c.rebound_angle.se,
                c.ejecta.mean,
                c.ejecta.se
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

fn report(
    ctx: &Context<'_>,
    strip: &Strip,
    reference: &Measured,
    all: &[Measured],
) -> Result<StageReport> {
    let mut report = StageReport::default();
    let (Ok(ref_runs), Ok(ref_splash)) = (&reference.runs, &reference.splash) else {
        return Err(crate::Error::ReferenceStopped {
            k_n: reference.setting.k_n,
            why: [
                reference.runs.as_ref().err(),
                reference.splash.as_ref().err(),
            ]
            .into_iter()
            .flatten()
            .cloned()
            .collect::<Vec<String>>()
            .join("; "),
        });
    };
    let est: Vec<ReplicaMean> = (0..4)
        .map(|k| ReplicaMean::of(&reference.values(k)))
        .collect();
    report.notes.push(format!(
        "reference: k_n = {} N/m at t_c/40 ({} sub-steps per flight step); strip L = {} m, t_max = {} s, \
         window ({}, {}] s, {} seeds: Q = {:.3e} ± {:.1e} kg/m/s, q/m = {:.3e} ± {:.1e} C/kg, \
         E_y = {:.3e} ± {:.1e} V/m, e-folding height {:.2e} ± {:.1e} m, largest overlap {:.3}, {:.2} s per run; \
         splash: {}",
        reference.setting.k_n,
        reference.substeps,
        strip.length,
        strip.t_max,
        strip.window_start,
        strip.t_max,
        ref_runs.len(),
        est[0].mean,
        est[0].se,
        est[1].mean,
        est[1].se,
        est[2].mean,
        est[2].se,
        est[3].mean,
        est[3].se,
        reference.worst_overlap,
        reference.wall_s(),
        describe_splash(ref_splash)
    ));
    let scene = ctx.params.dem.config();
    for m in all {
        let s = m.setting;
        let (knob, setting) = s.knob();
        let is_default = s.k_n == scene.k_n && s.steps_per_contact == scene.steps_per_contact;
        let point = |wall: f64, error: f64, measure: &str| {
            let p = Point::ok(s.method, knob, setting, wall, error, measure);
            if is_default { p.default_setting() } else { p }
        };
        let label = format!(
            "k_n = {} N/m at t_c/{} ({} sub-steps per flight step)",
            s.k_n, s.steps_per_contact, m.substeps
        );
        match &m.runs {
            Ok(_) => {
                let dev: Vec<Deviation> = (0..4)
                    .map(|k| Deviation::paired(&m.values(k), &reference.values(k)))
                    .collect();
                let wall = m.wall_s();
                report.notes.push(format!(
                    "{label}: {:.2} s per run ({:.1}× faster than the reference), largest overlap {:.3}; \
                     dQ {} ({:.0} %), d(q/m) {} ({:.0} %), dE {} ({:.0} %), dh {} ({:.0} %)",
                    wall,
                    reference.wall_s() / wall.max(1e-12),
                    m.worst_overlap,
                    dev[0].describe(),
                    100.0 * dev[0].relative,
                    dev[1].describe(),
                    100.0 * dev[1].relative,
                    dev[2].describe(),
                    100.0 * dev[2].relative,
                    dev[3].describe(),
                    100.0 * dev[3].relative,
                ));
                for (d, measure) in dev.iter().zip([FLUX, Q_OVER_M, FIELD, HEIGHT]) {
                    report.points.push(point(wall, d.relative, measure));
                }
                let z = [dev[0].z, dev[1].z, dev[3].z]
                    .into_iter()
                    .filter(|z| z.is_finite())
                    .fold(0.0, f64::max);
                report.points.push(point(wall, z, RUN_Z));
                report.points.push(point(wall, m.worst_overlap, OVERLAP));
            }
            Err(why) => {
                report
                    .notes
                    .push(format!("{label}: the coupled run stopped: {why}"));
                for measure in [FLUX, Q_OVER_M, FIELD, HEIGHT, RUN_Z, OVERLAP] {
                    report
                        .points
                        .push(point(m.wall_s(), f64::NAN, measure).failed(why.clone()));
                }
            }
        }
        // The splash's cost is the coupled run's (the same sub-steps): its points share the
        // run's wall time so that the trade-off panels line up.
        let wall = m.wall_s();
        match &m.splash {
            Ok(conditions) => {
                let (z, rel) = splash_largest(conditions, ref_splash);
                report.notes.push(format!(
                    "{label}: splash {} (largest deviation {:.1} standard errors, {:.0} %)",
                    describe_splash(conditions),
                    z,
                    100.0 * rel
                ));
                report.points.push(point(wall, z, SPLASH_Z));
                report.points.push(point(wall, rel, SPLASH));
            }
            Err(why) => {
                report
                    .notes
                    .push(format!("{label}: the splash stopped: {why}"));
                for measure in [SPLASH_Z, SPLASH] {
                    report
                        .points
                        .push(point(wall, f64::NAN, measure).failed(why.clone()));
                }
            }
        }
    }
    let noise = t_975(ref_runs.len().saturating_sub(1));
    report.charts = vec![
        ChartSpec::tradeoff(
            "coupled run: flux, deviation from the reference",
            FLUX,
            "|Q - Q_ref| / Q_ref",
        ),
        ChartSpec::tradeoff(
            "coupled run: q/m, deviation from the reference",
            Q_OVER_M,
            "|d(q/m)| / |q/m|_ref",
        ),
        ChartSpec::tradeoff(
            "coupled run: e-folding height, deviation",
            HEIGHT,
            "|dh| / h_ref",
        ),
        ChartSpec::tradeoff(
            format!("coupled run: largest deviation in standard errors (below {noise:.2}: noise)"),
            RUN_Z,
            "|d| / sigma",
        )
        .linear_y(),
        ChartSpec::tradeoff(
            "splash at v/sqrt(gD) = 107: largest deviation in standard errors (below 2: noise)",
            SPLASH_Z,
            "|d| / sigma",
        )
        .linear_y(),
        ChartSpec::tradeoff(
            "coupled run: largest overlap",
            OVERLAP,
            "overlap / (R_i + R_j)",
        ),
    ];
    Ok(report)
}
