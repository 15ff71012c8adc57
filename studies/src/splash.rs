//! The splash experiment of `aeolian splash [SCENE] --speed V --angle DEG --repeat N`: fire single
//! grains into the scene's bed (no wind) and measure, per shot, what the splash experiments measure (Beladjine et al.
//! 2007, Phys. Rev. E 75, 061305; Ammi et al. 2009, Phys. Rev. E 79, 021305): whether the grain
//! rebounds, its restitution `v_out/v_in`, its rebound angle, and the number of grains ejected.
//!
//! The experiment, step by step:
//!
//! 1. **bed**: the scene's bed (generated, or `domain.bed_from`), released under gravity in the
//!    DEM with every grain integrated for [`SETTLE_TIME`](sim_driver::splash_shot::SETTLE_TIME) (1 ms, some 140 contact times of the
//!    default law: a contact's damped oscillation decays as exp(−ζ ω0 t), by 1e-6 in that time,
//!    and an AFT-MEP bed is at rest to begin with, so this only lets the springs take the weight).
//!    With `dem.sleeping.enabled` the settled bed is then put to sleep and the grains deeper than
//!    `domain.active_depth` below the surface never wake, as in a run; otherwise it stays awake.
//!    The settled bed is saved ([`dem::WorldState`]) and every shot starts from exactly it.
//! 2. **shot**: a grain of the bed's mean diameter is launched above the bed so that, under
//!    gravity, its bottom reaches the surface height y_s (`bed_gen::analysis::surface_height`) at
//!    a random x with exactly the speed V and the angle θ below the horizontal. Shots are at
//!    random x from the scene seed (deterministic, any thread count); they run in parallel.
//! 3. **measure**, for [`WINDOW`](sim_driver::splash_shot::WINDOW) (15 ms) after the first contact, at every flight step
//!    (`flight.dt`; the DEM sub-steps whatever may touch something, free grains fly ballistically:
//!    there is no wind):
//!    - `v_in`: the velocity at the last flight step before the first contact;
//!    - rebound: the grain leaves its last contact moving up and its bottom then rises more than
//!      one mean diameter D̄ above the surface; `v_out` is its velocity when it left that contact
//!      (the first flight step without contact), the rebound angle that of `v_out` above the
//!      horizontal, the restitution |v_out|/|v_in| (and the vertical one, v_out,y/|v_in,y|);
//!    - ejecta: bed grains whose bottom rises more than one D̄ above the surface (the experiments'
//!      criterion: a bead counts when it clears the packing by a diameter).
//!
//!    15 ms is long enough for a grain ejected at the slowest speed that can clear one diameter
//!    (√(2 g D̄) ≈ 0.07 m/s for 250 µm) to do so, and for the rebounding grain to clear it.
//!
//! Files: `splash.csv` (one row per shot: `speed_m_s,angle_deg,rebound,restitution,
//! rebound_angle_deg,ejecta`, then `vertical_restitution,x_m,shot,particle_steps`; the restitution
//! and rebound angle of a shot that does not rebound are `NaN`), `summary.json` (per condition:
//! the means and their standard errors, the rebound fraction; the cost in grain-steps),
//! `splash.svg` (restitution and rebound angle against the impact angle, ejecta against the
//! impact speed, with the fit of Beladjine et al.).

use std::time::Instant;

use crate::Result;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;
use sim_driver::scene::SceneParams;
pub use sim_driver::splash_shot::{SettledBed, Shot};
use sim_driver::splash_shot::{fire, settle};

use crate::plot::{self, Chart, Series};

/// Most shots per condition.
pub const MAX_REPEAT: u64 = 100_000;
/// A stream of the scene seed for the shot positions.
const SPLASH_STREAM: u64 = 0x005b_1a54_0000_0001;
/// Beladjine et al. (2007): e = A − B sin θ, fitted to their 6 mm beads at 26 m/s.
pub const BELADJINE_A: f64 = 0.87;
/// See [`BELADJINE_A`].
pub const BELADJINE_B: f64 = 0.72;

/// Beladjine et al.'s dimensionless impact speed `v/√(g d)`: 26 m/s on 6 mm beads (about 107),
/// the speed their restitution, rebound angle and ejecta were measured at.
pub fn beladjine_speed_ratio() -> f64 {
    26.0 / (9.8_f64 * 0.006).sqrt()
}

/// The validated conditions of a splash experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct SplashOptions {
    /// Impact speeds [m/s].
    pub speeds: Vec<f64>,
    /// Impact angles below the horizontal (degrees).
    pub angles: Vec<f64>,
    /// Shots per condition.
    pub repeat: u64,
}

/// Mean and standard error of a sample (NaN for an empty sample, se NaN for one value).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SampleMean {
    /// Sample mean.
    pub mean: f64,
    /// Standard error of the mean, s/√n.
    pub se: f64,
    /// Sample size.
    pub n: usize,
}

impl SampleMean {
    /// Of the finite values of `values`.
    pub fn of(values: impl Iterator<Item = f64>) -> Self {
        let v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
        let n = v.len();
        if n == 0 {
            return Self {
                mean: f64::NAN,
                se: f64::NAN,
                n,
            };
        }
        let mean = v.iter().sum::<f64>() / n as f64;
        let se = if n > 1 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64 / n as f64).sqrt()
        } else {
            f64::NAN
        };
        Self { mean, se, n }
    }
}

/// The statistics of one condition (speed, angle).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Condition {
    /// Impact speed [m/s].
    pub speed: f64,
    /// Impact angle (degrees).
    pub angle: f64,
    /// Fraction of shots that rebound.
    pub rebound: SampleMean,
    /// Restitution, over the rebounds.
    pub restitution: SampleMean,
    /// Vertical restitution, over the rebounds.
    pub vertical_restitution: SampleMean,
    /// Rebound angle (degrees), over the rebounds.
    pub rebound_angle: SampleMean,
    /// Ejected grains per shot.
    pub ejecta: SampleMean,
    /// Mean grain-steps per shot.
    pub particle_steps: f64,
}

impl Condition {
    fn of(speed: f64, angle: f64, shots: &[Shot]) -> Self {
        let rebounds = || shots.iter().filter(|s| s.rebound);
        Self {
            speed,
            angle,
            rebound: SampleMean::of(shots.iter().map(|s| f64::from(u8::from(s.rebound)))),
            restitution: SampleMean::of(rebounds().map(|s| s.restitution)),
            vertical_restitution: SampleMean::of(rebounds().map(|s| s.vertical_restitution)),
            rebound_angle: SampleMean::of(rebounds().map(|s| s.rebound_angle)),
            ejecta: SampleMean::of(shots.iter().map(|s| f64::from(s.ejecta))),
            particle_steps: shots.iter().map(|s| s.particle_steps as f64).sum::<f64>()
                / shots.len().max(1) as f64,
        }
    }
}

/// Everything a splash experiment measured.
pub struct SplashResults {
    /// The bed.
    pub bed: SettledBed,
    /// Every shot, condition by condition (speeds outer, angles inner), shot order within.
    pub shots: Vec<Shot>,
    /// Per condition.
    pub conditions: Vec<Condition>,
    /// Wall time (s).
    pub wall_s: f64,
}

/// Runs the experiment: settles the bed once, then every shot of every condition (in parallel;
/// the results do not depend on the thread count).
pub fn compute(params: &SceneParams, options: &SplashOptions) -> Result<SplashResults> {
    let start = Instant::now();
    let bed = settle(params)?;
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed ^ SPLASH_STREAM);
    let mut jobs = Vec::new();
    for &speed in &options.speeds {
        for &angle in &options.angles {
            for shot in 0..options.repeat {
                jobs.push((speed, angle, shot, rng.random_range(0.0..params.bed.length)));
            }
        }
    }
    let shots: Vec<Shot> = jobs
        .par_iter()
        .map(|&(speed, angle, shot, x)| fire(params, &bed, speed, angle, x, shot))
        .collect::<sim_driver::Result<_>>()?;
    let per = options.repeat as usize;
    let conditions = shots
        .chunks(per)
        .map(|c| Condition::of(c[0].speed, c[0].angle, c))
        .collect();
    Ok(SplashResults {
        bed,
        shots,
        conditions,
        wall_s: start.elapsed().as_secs_f64(),
    })
}

/// A number for a CSV cell (`NaN` spelled as pandas reads it).
pub fn num(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else {
        format!("{x}")
    }
}

/// `splash.svg`: restitution and rebound angle against the impact angle, ejecta against the
/// dimensionless impact speed, one series per speed (or angle), with Beladjine et al.'s fit.
pub fn render(results: &SplashResults) -> Result<String> {
    let c = &results.conditions;
    let sqrt_gd = (9.8 * results.bed.mean_diameter).sqrt();
    let mut speeds: Vec<f64> = c.iter().map(|k| k.speed).collect();
    speeds.dedup();
    let mut angles: Vec<f64> = c.iter().map(|k| k.angle).collect();
    angles.sort_by(f64::total_cmp);
    angles.dedup();
    let fit: Vec<(f64, f64)> = (1..=90)
        .map(|a| {
            (
                a as f64,
                BELADJINE_A - BELADJINE_B * (a as f64).to_radians().sin(),
            )
        })
        .collect();
    let mut e = Chart::new("restitution", "impact angle θ [°]", "e = v_out / v_in").with(
        Series::line("Beladjine et al. 2007: 0.87 − 0.72 sin θ", fit),
    );
    let mut phi = Chart::new("rebound angle", "impact angle θ [°]", "rebound angle [°]");
    for &v in &speeds {
        let of = |f: &dyn Fn(&Condition) -> f64| -> Vec<(f64, f64)> {
            c.iter()
                .filter(|k| k.speed == v)
                .map(|k| (k.angle, f(k)))
                .collect()
        };
        e = e.with(Series::points(
            format!("ours, {v} m/s"),
            of(&|k| k.restitution.mean),
        ));
        phi = phi.with(Series::points(
            format!("ours, {v} m/s"),
            of(&|k| k.rebound_angle.mean),
        ));
    }
    let mut n = Chart::new(
        "ejected grains",
        "impact speed v / √(g D̄)",
        "ejecta per impact",
    );
    for &a in &angles {
        let pts = c
            .iter()
            .filter(|k| k.angle == a)
            .map(|k| (k.speed / sqrt_gd, k.ejecta.mean))
            .collect();
        n = n.with(Series::line_points(format!("ours, {a}°"), pts));
    }
    plot::render(&[e, phi, n], 3, (1500, 480))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimates_are_the_mean_and_its_standard_error() {
        let e = SampleMean::of([1.0, 2.0, 3.0, f64::NAN].into_iter());
        assert_eq!(e.n, 3);
        assert_eq!(e.mean, 2.0);
        assert!((e.se - (1.0_f64 / 3.0).sqrt()).abs() < 1e-15);
        assert!(SampleMean::of(std::iter::empty()).mean.is_nan());
    }
}
