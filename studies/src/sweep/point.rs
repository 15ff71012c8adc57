//! One point of a sweep: run it (or continue it from its checkpoint), and mark it finished.
//!
//! A point is finished when its folder holds `point.done`: its results (RON, every `f64` bit
//! for bit, NaN included), written atomically after every other file of the run. A run killed at
//! any moment therefore leaves either no marker (the point is open: `--resume` continues it from
//! its last checkpoint, or starts it if it has none) or a complete point. A marker whose index,
//! values or seed are not the plan's is not this sweep's and counts as open.

use serde::{Deserialize, Serialize};

use super::plan::{DONE_FILE, Point, Sweep};
use crate::{Error, Result};
use sim_driver::job::{Finished, Outcome, execute_resumable};
use sim_driver::output::OutDir;
use sim_driver::progress::Progress;
use sim_driver::scene::ron_options;

/// The results of a finished point (`point.done`), what `sweep.csv` and `points.csv` are made of.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointResult {
    /// The point's index in the plan.
    pub index: usize,
    /// Its value of each swept parameter.
    pub values: Vec<String>,
    /// Its seed.
    pub seed: u64,
    /// Whether the run became steady.
    pub steady: bool,
    /// Start of the steady windows (s), if steady.
    pub t_steady: Option<f64>,
    /// Flux [kg/m/s] (steady, else over the last window, as `summary.json`).
    pub flux: f64,
    /// Σq/Σm of the airborne grains [C/kg].
    pub q_over_m: f64,
    /// E_y at the output heights [V/m].
    pub ey: Vec<f64>,
    /// Σq/Σm of the airborne grains near each output height [C/kg].
    pub q_over_m_heights: Vec<f64>,
    /// Simulated time at the end (s).
    pub t_end: f64,
    /// Wall time of the run, over every session (s).
    pub wall_s: f64,
    /// Grains in the world.
    pub grains: usize,
    /// The run's warnings.
    pub warnings: Vec<String>,
}

impl PointResult {
    fn new(point: &Point, f: &Finished) -> Self {
        Self {
            index: point.index,
            values: point.values.clone(),
            seed: point.seed,
            steady: f.report.steady_since.is_some(),
            t_steady: f.report.steady_since,
            flux: f.report.flux,
            q_over_m: f.report.q_over_m,
            ey: f.report.ey.clone(),
            q_over_m_heights: f.report.q_over_m_heights.clone(),
            t_end: f.t_end,
            wall_s: f.wall_s,
            grains: f.grains,
            warnings: f.report.warnings.clone(),
        }
    }

    fn belongs_to(&self, point: &Point) -> bool {
        self.index == point.index && self.values == point.values && self.seed == point.seed
    }
}

/// The results of `point` if it is finished (see the module docs), else `None`.
pub fn finished(sweep: &Sweep, point: &Point) -> Option<PointResult> {
    let text = std::fs::read_to_string(sweep.folder(point).join(DONE_FILE)).ok()?;
    let result: PointResult = ron_options().from_str(&text).ok()?;
    result.belongs_to(point).then_some(result)
}

/// How a point was left.
#[derive(Clone, Debug)]
pub enum PointEnd {
    /// Finished (now or earlier): its results.
    Done(PointResult),
    /// Stopped at `--stop-at` with a checkpoint, at this time (s).
    Stopped(f64),
}

/// Runs `point` to its end (or `stop_at`): nothing if it is finished, from its checkpoint if it
/// has one, else from the start; then writes its marker.
pub fn run_point(
    sweep: &Sweep,
    point: &Point,
    progress: &dyn Progress,
    stop_at: Option<f64>,
) -> Result<PointEnd> {
    if let Some(done) = finished(sweep, point) {
        return Ok(PointEnd::Done(done));
    }
    // What fails in the coupling library names the point.
    let at_point = |e: sim_driver::Error| Error::Point {
        point: point.describe(&sweep.plan),
        source: Box::new(e),
    };
    let params = point.params(&sweep.plan)?;
    let out = OutDir::create(sweep.folder(point)).map_err(at_point)?;
    let (outcome, f) =
        execute_resumable(&params, &out, progress, stop_at, &crate::plot::run::charts)
            .map_err(at_point)?;
    if outcome == Outcome::Stopped {
        return Ok(PointEnd::Stopped(f.t_end));
    }
    let result = PointResult::new(point, &f);
    let text = ron_options()
        .to_string(&result)
        .map_err(Error::SerializeResults)?;
    out.write_bytes(DONE_FILE, format!("{text}\n").as_bytes())
        .map_err(at_point)?;
    Ok(PointEnd::Done(result))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_marker_keeps_every_bit_nan_included() {
        let r = PointResult {
            index: 3,
            values: vec!["5".into(), "Hertz(youngs_modulus: 1e8)".into()],
            seed: 7,
            steady: false,
            t_steady: None,
            flux: 0.1 + 0.2,
            q_over_m: f64::NAN,
            ey: vec![-1.234_567_890_123_456_7e-5, 3e300, f64::MIN_POSITIVE],
            q_over_m_heights: vec![f64::NAN, -0.0],
            t_end: 0.02,
            wall_s: 1.5,
            grains: 120,
            warnings: vec!["a \"quoted\" warning".into()],
        };
        let text = ron_options().to_string(&r).unwrap();
        let back: PointResult = ron_options().from_str(&text).unwrap();
        assert!(back.q_over_m.is_nan() && back.q_over_m_heights[0].is_nan());
        assert_eq!(back.flux.to_bits(), r.flux.to_bits());
        for (a, b) in back.ey.iter().zip(&r.ey) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        assert_eq!(back.q_over_m_heights[1].to_bits(), (-0.0f64).to_bits());
        assert_eq!((back.values, back.warnings), (r.values, r.warnings));
    }
}
