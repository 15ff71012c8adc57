//! `aeolian tradeoff`: speed against accuracy for every stage, and where each method fails.
//!
//! Each stage of a run (the bed, the flight of a grain, the wind column, the electric field, the
//! contacts, the whole coupled run) has methods and knobs. For every stage this module sweeps
//! each method's accuracy knob, and measures for each setting the **wall time** and the
//! **error** against a reference (an analytic result where one exists, else the converged finest
//! setting; for the whole run, brute force, with error bars from replicas). The result is a list of
//! [`Point`]s (the rows of `tradeoff.csv`) and the charts to draw from them ([`ChartSpec`]): the
//! trade-off itself (error against time, log axes, one line per method, the default circled) and,
//! for explicit methods, a **stability map** (error against the step, up to and past the bound the
//! program enforces, the bound drawn).
//!
//! # Design decisions
//!
//! - **Every stage measures the scene's own problem.** The stages read the validated scene
//!   ([`SceneParams`]): the grain size and density, the wind's `u*`, the field's heights, the DEM's
//!   contact law. A chart is therefore about the user's scene, not a toy, and the default it
//!   circles is the scene's setting. Each stage's problem is small (one hop, one column, one
//!   collision, one airborne layer) so that a whole sweep costs seconds, and each error measure
//!   isolates one knob (the other knobs at their converged values), so the observed order of each
//!   method can be read off the chart and asserted in `tests/tradeoff_<stage>.rs`.
//! - **Times are medians of repeated batches on one thread.** Every measured closure is repeated
//!   until one batch lasts at least [`Timing::min_batch`] (20 ms by default), and the per-call time
//!   is the median of [`Timing::repeats`] batches: robust to a neighbour's compile job on a shared
//!   machine, and cheap points are not lost in clock resolution. Stages run on a one-thread rayon
//!   pool, so the time is the work, not the scheduling. Errors are deterministic (the same numbers
//!   on every run); times are not, so tests assert orders from errors only, never from times.
//!
//! # Adding a stage
//!
//! Write a module with `pub fn measure_stage(ctx: &Context<'_>) -> Result<StageReport>` (this
//! crate's [`Result`]: a setting that fails is a `failed` point, not an error; an error is a
//! problem the stage cannot set up, [`crate::Error::TradeoffSetup`]), add a [`StageName`] variant
//! (its name on the command line comes from clap) and its arm in [`run_stage`]. That is all:
//! `--stage all`, the CSV, the charts and the Pareto check pick it up.

pub mod bed;
pub mod bed_model;
pub mod dem;
pub mod field;
pub mod flight;
pub mod run;
pub mod stiffness;
pub mod wind;

use std::time::Instant;

use crate::Result;
use sim_driver::scene::SceneParams;

/// A stage of `aeolian tradeoff --stage NAME`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum StageName {
    /// AFT-MEP bed generation: `candidates` against packing and closeness to exact minimum energy.
    Bed,
    /// A grain's hop through the log-law wind: `Δt1` and the integrator.
    Flight,
    /// The wind column: `Δt` and cells, implicit against explicit.
    Wind,
    /// The electric field: Direct (with ±K images), Periodic, LayerAveraged.
    Field,
    /// A head-on DEM collision: `Δt2/t_c` and the normal law; the stability limit.
    Dem,
    /// The whole coupled run on a short strip: brute force, multi-rate, multi-rate with sleeping
    /// (its thresholds), against brute force's flux, q/m and field, with error bars.
    Run,
    /// The bed model: the DEM bed against the splash bed (table, fitted, Kok & Renno 2009), in
    /// flux, q/m, field and saltation height, with error bars.
    BedModel,
    /// The DEM's stiffness `k_n` and step `Δt2`: what they change in the splash and the coupled
    /// run, against a stiff, fine reference, with error bars.
    Stiffness,
}

impl StageName {
    /// Every stage, in the order `--stage all` runs them.
    pub fn all() -> &'static [StageName] {
        &[
            Self::Bed,
            Self::Flight,
            Self::Wind,
            Self::Field,
            Self::Dem,
            Self::Run,
            Self::BedModel,
            Self::Stiffness,
        ]
    }

    /// The stage of a command-line name ([`Self::as_str`], any case), if there is one.
    pub fn parse(name: &str) -> Option<Self> {
        Self::all()
            .iter()
            .copied()
            .find(|s| s.as_str().eq_ignore_ascii_case(name))
    }

    /// The name used on the command line and in the CSV (`"bed"`).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Bed => "bed",
            Self::Flight => "flight",
            Self::Wind => "wind",
            Self::Field => "field",
            Self::Dem => "dem",
            Self::Run => "run",
            Self::BedModel => "bed-model",
            Self::Stiffness => "stiffness",
        }
    }
}

impl std::fmt::Display for StageName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Runs one stage. Adding a stage: its module, its [`StageName`] variant and its arm here.
pub fn run_stage(stage: StageName, ctx: &Context<'_>) -> Result<StageReport> {
    let _span = tracing::info_span!("tradeoff", stage = stage.as_str()).entered();
    let mut report = match stage {
        StageName::Bed => bed::measure_stage(ctx)?,
        StageName::Flight => flight::measure_stage(ctx)?,
        StageName::Wind => wind::measure_stage(ctx)?,
        StageName::Field => field::measure_stage(ctx)?,
        StageName::Dem => dem::measure_stage(ctx)?,
        StageName::Run => run::measure_stage(ctx)?,
        StageName::BedModel => bed_model::measure_stage(ctx)?,
        StageName::Stiffness => stiffness::measure_stage(ctx)?,
    };
    report.stage = stage.as_str();
    Ok(report)
}

/// What a stage is measured with.
#[derive(Clone, Debug)]
pub struct Context<'a> {
    /// The validated scene: each stage measures the scene's own problem and circles its defaults.
    pub params: &'a SceneParams,
    /// Quick mode (`--quick`): smaller problems, fewer settings, shorter timing batches; the same
    /// methods and the same error measures (for CI and tests).
    pub quick: bool,
    /// How the wall time of a point is measured.
    pub timing: Timing,
}

impl<'a> Context<'a> {
    /// A context for `params`; quick mode shortens the timing batches too.
    pub fn new(params: &'a SceneParams, quick: bool) -> Self {
        Self {
            params,
            quick,
            timing: if quick {
                Timing::quick()
            } else {
                Timing::default()
            },
        }
    }

    /// Picks the full or the quick value of a setting.
    pub fn pick<T>(&self, full: T, quick: T) -> T {
        if self.quick { quick } else { full }
    }
}

/// How a point's wall time is measured: batches of calls lasting at least `min_batch` seconds,
/// the median per-call time of `repeats` batches.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    /// Shortest batch (s) (default 0.02: well above the clock's resolution and a scheduler tick).
    pub min_batch: f64,
    /// Batches whose median is taken (default 3).
    pub repeats: usize,
}

impl Default for Timing {
    fn default() -> Self {
        Self {
            min_batch: 0.02,
            repeats: 3,
        }
    }
}

impl Timing {
    /// The quick-mode timing: one short batch (times are then indicative only).
    pub fn quick() -> Self {
        Self {
            min_batch: 0.005,
            repeats: 1,
        }
    }

    /// Calls `f` in batches (see [`Timing`]) and returns the median time per call (s) and the
    /// result of the first call. `f` must compute the same thing every call.
    pub fn measure<T>(&self, mut f: impl FnMut() -> T) -> (f64, T) {
        let start = Instant::now();
        let first = f();
        let once = start.elapsed().as_secs_f64();
        // Calls per batch from the first (cold) call; a call longer than a batch is its own batch.
        let calls = if once >= self.min_batch {
            1
        } else {
            ((self.min_batch / once.max(1e-9)).ceil() as usize).clamp(1, 1_000_000_000)
        };
        let mut per_call: Vec<f64> = Vec::with_capacity(self.repeats.max(1));
        if calls == 1 && self.repeats <= 1 {
            return (once, first);
        }
        for _ in 0..self.repeats.max(1) {
            let start = Instant::now();
            for _ in 0..calls {
                std::hint::black_box(f());
            }
            per_call.push(start.elapsed().as_secs_f64() / calls as f64);
        }
        (median(&mut per_call), first)
    }
}

/// The median of `values` (sorted in place); NaN for none.
pub fn median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// One measured setting of one method: a row of `tradeoff.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// The method (`"Heun"`, `"Implicit (backward Euler)"`).
    pub method: String,
    /// The name of the knob `setting` is a value of (`"dt1_s"`, `"candidates"`, `"dt2/t_c"`).
    pub knob: String,
    /// The knob's value.
    pub setting: f64,
    /// Wall time of the point (s) (median per call; see [`Timing`]); for a refused setting the time
    /// to refuse.
    pub wall_s: f64,
    /// The error against the reference, in the unit `error_measure` names; NaN when the method
    /// failed before producing a result.
    pub error: f64,
    /// What `error` measures, against what (also the chart panel the point is drawn in).
    pub error_measure: String,
    /// Why the method failed at this setting (refused, blew up, unstable); `None` if it did not.
    pub failure: Option<String>,
    /// The scene's default setting of this method.
    pub is_default: bool,
}

impl Point {
    /// A successful point.
    pub fn ok(
        method: impl Into<String>,
        knob: impl Into<String>,
        setting: f64,
        wall_s: f64,
        error: f64,
        error_measure: impl Into<String>,
    ) -> Self {
        Self {
            method: method.into(),
            knob: knob.into(),
            setting,
            wall_s,
            error,
            error_measure: error_measure.into(),
            failure: None,
            is_default: false,
        }
    }

    /// Marks the point as failed, with the reason.
    pub fn failed(mut self, why: impl Into<String>) -> Self {
        self.failure = Some(why.into());
        self
    }

    /// Marks the point as the scene's default.
    pub fn default_setting(mut self) -> Self {
        self.is_default = true;
        self
    }

    /// Whether the method failed at this setting.
    pub fn is_failed(&self) -> bool {
        self.failure.is_some()
    }
}

/// What a chart panel shows.
#[derive(Clone, Debug, PartialEq)]
pub enum ChartKind {
    /// Error against wall time, log–log, one line per method: the trade-off.
    Tradeoff,
    /// Error against the knob (`x_label`), log–log, with the bounds the program enforces drawn as
    /// vertical lines: a stability (or convergence) map.
    Map {
        /// Label of the x axis (the knob, with its unit).
        x_label: String,
        /// Vertical lines `(x, label)`: the enforced bound, the instability limit.
        bounds: Vec<(f64, String)>,
    },
}

/// One panel of a stage's SVG: the points of one error measure, drawn as `kind` says.
#[derive(Clone, Debug, PartialEq)]
pub struct ChartSpec {
    /// Panel title.
    pub title: String,
    /// The `error_measure` of the points drawn.
    pub measure: String,
    /// Label of the y axis.
    pub y_label: String,
    /// Trade-off or map.
    pub kind: ChartKind,
    /// Logarithmic y axis (default); a linear one for quantities of order one (an amplification
    /// factor).
    pub y_log: bool,
}

impl ChartSpec {
    /// A trade-off panel (error against time) of the points with `measure`.
    pub fn tradeoff(
        title: impl Into<String>,
        measure: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            measure: measure.into(),
            y_label: y_label.into(),
            kind: ChartKind::Tradeoff,
            y_log: true,
        }
    }

    /// A map panel (error against the knob) of the points with `measure`.
    pub fn map(
        title: impl Into<String>,
        measure: impl Into<String>,
        y_label: impl Into<String>,
        x_label: impl Into<String>,
        bounds: Vec<(f64, String)>,
    ) -> Self {
        Self {
            title: title.into(),
            measure: measure.into(),
            y_label: y_label.into(),
            kind: ChartKind::Map {
                x_label: x_label.into(),
                bounds,
            },
            y_log: true,
        }
    }

    /// The same panel with a linear y axis.
    pub fn linear_y(mut self) -> Self {
        self.y_log = false;
        self
    }
}

/// What a stage measured.
#[derive(Clone, Debug, Default)]
pub struct StageReport {
    /// The stage's name (set by [`run_stage`]).
    pub stage: &'static str,
    /// The measured points, every method and setting.
    pub points: Vec<Point>,
    /// The panels of `tradeoff_<stage>.svg`.
    pub charts: Vec<ChartSpec>,
    /// Facts the stage found worth printing (the reference, a bound, a refusal message).
    pub notes: Vec<String>,
}

impl StageReport {
    /// The Pareto check of every default point of this stage (see [`pareto_check`]).
    pub fn pareto(&self) -> Vec<ParetoCheck> {
        pareto_check(&self.points)
    }

    /// The points of `method` with `measure`, in the order measured.
    pub fn series(&self, method: &str, measure: &str) -> Vec<&Point> {
        self.points
            .iter()
            .filter(|p| p.method == method && p.error_measure == measure)
            .collect()
    }
}

/// How a default point sits against the Pareto front of its panel.
#[derive(Clone, Debug, PartialEq)]
pub struct ParetoCheck {
    /// The default point.
    pub default: Point,
    /// The fastest successful point of the same panel at least as accurate as the default (the
    /// front at the default's error); the default itself if nothing beats it.
    pub front: Point,
    /// `default.wall_s / front.wall_s`: 1 on the front; the issue allows up to 1.1.
    pub time_ratio: f64,
    /// Successful points of the panel that are both faster and more accurate than the default.
    pub dominated_by: Vec<Point>,
}

impl ParetoCheck {
    /// Time slack allowed for "on or near the front" (10 %).
    pub const SLACK: f64 = 1.1;

    /// Whether the default is on or near the front (within [`Self::SLACK`] in time).
    pub fn on_front(&self) -> bool {
        self.time_ratio <= Self::SLACK
    }
}

/// For each default point, the front of its panel at its error: among the successful points with
/// the same `error_measure` and an error no larger than the default's, the fastest. A default
/// whose time is within 10 % of that point's is on or near the front.
pub fn pareto_check(points: &[Point]) -> Vec<ParetoCheck> {
    points
        .iter()
        .filter(|d| d.is_default && !d.is_failed() && d.error.is_finite())
        .map(|d| {
            let panel = || {
                points.iter().filter(|p| {
                    p.error_measure == d.error_measure && !p.is_failed() && p.error.is_finite()
                })
            };
            let front = panel()
                .filter(|p| p.error <= d.error)
                .min_by(|a, b| a.wall_s.total_cmp(&b.wall_s))
                .unwrap_or(d)
                .clone();
            let dominated_by = panel()
                .filter(|p| p.error < d.error && p.wall_s < d.wall_s)
                .cloned()
                .collect();
            ParetoCheck {
                time_ratio: d.wall_s / front.wall_s,
                default: d.clone(),
                front,
                dominated_by,
            }
        })
        .collect()
}

/// Observed orders of convergence between consecutive points: `ln(e_k/e_{k+1}) / ln(h_k/h_{k+1})`
/// for settings `h` (a step, or `1/cells`) and errors `e`, in the order given.
pub fn observed_orders(settings: &[f64], errors: &[f64]) -> Vec<f64> {
    settings
        .windows(2)
        .zip(errors.windows(2))
        .map(|(h, e)| (e[0] / e[1]).ln() / (h[0] / h[1]).ln())
        .collect()
}

/// A geometric sequence of `n` values from `first` to `last` (inclusive), for knob sweeps.
pub fn geometric(first: f64, last: f64, n: usize) -> Vec<f64> {
    if n <= 1 {
        return vec![first];
    }
    let ratio = (last / first).powf(1.0 / (n - 1) as f64);
    (0..n).map(|k| first * ratio.powi(k as i32)).collect()
}

/// `values` with `extra` added (if no value is within 1e-9 of it, relatively), kept sorted in the
/// direction `values` is: a sweep always contains the scene's own setting, so its default is circled.
pub fn with_setting(mut values: Vec<f64>, extra: f64) -> Vec<f64> {
    if values
        .iter()
        .any(|v| (v - extra).abs() <= 1e-9 * extra.abs())
        || !extra.is_finite()
    {
        return values;
    }
    let descending = values.len() > 1 && values[0] > values[values.len() - 1];
    values.push(extra);
    values.sort_by(f64::total_cmp);
    if descending {
        values.reverse();
    }
    values
}

/// Runs `f` on a one-thread rayon pool, so that timings measure work, not scheduling, and do not
/// depend on what else the machine runs (the solvers are bit-identical for any thread count).
pub fn single_threaded<T: Send>(f: impl FnOnce() -> T + Send) -> Result<T> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    Ok(pool.install(f))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(method: &str, wall: f64, error: f64) -> Point {
        Point::ok(method, "k", 1.0, wall, error, "e")
    }

    #[test]
    fn a_default_beaten_in_time_at_its_error_is_off_the_front() {
        let points = vec![
            p("a", 1.0, 1e-3).default_setting(),
            p("b", 0.5, 5e-4),
            p("b", 0.1, 1e-2),
        ];
        let check = &pareto_check(&points)[0];
        assert_eq!(check.front.wall_s, 0.5);
        assert!((check.time_ratio - 2.0).abs() < 1e-15);
        assert!(!check.on_front());
        assert_eq!(check.dominated_by.len(), 1);
    }

    #[test]
    fn a_default_within_ten_percent_of_the_front_is_on_it() {
        let points = vec![
            p("a", 1.05, 1e-3).default_setting(),
            p("b", 1.0, 1e-3),
            p("c", 0.1, 2e-3),
            p("d", 0.01, f64::NAN).failed("blew up"),
        ];
        let check = &pareto_check(&points)[0];
        assert!(check.on_front(), "{check:?}");
    }

    #[test]
    fn orders_and_medians() {
        let o = observed_orders(&[0.1, 0.05, 0.025], &[1e-2, 2.5e-3, 6.25e-4]);
        assert!(o.iter().all(|o| (o - 2.0).abs() < 1e-12), "{o:?}");
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), 2.5);
        assert_eq!(
            with_setting(vec![3.0, 2.0, 1.0], 2.5),
            vec![3.0, 2.5, 2.0, 1.0]
        );
        assert_eq!(with_setting(vec![1.0, 2.0], 2.0), vec![1.0, 2.0]);
        let g = geometric(1e-5, 1e-2, 4);
        assert!(
            (g[1] - 1e-4).abs() < 1e-18 && (g[3] - 1e-2).abs() < 1e-16,
            "{g:?}"
        );
    }

    #[test]
    fn timing_returns_the_first_result_and_a_positive_time() {
        let timing = Timing {
            min_batch: 1e-4,
            repeats: 3,
        };
        let mut calls = 0;
        let (t, first) = timing.measure(|| {
            calls += 1;
            calls
        });
        assert_eq!(first, 1);
        assert!(calls > 3 && t > 0.0);
    }
}
