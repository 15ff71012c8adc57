//! The main job of `aeolian run`, as a library: the loop's observer at each output time (rows,
//! snapshots, the steady-state test, checkpoints, Ctrl-C, `--stop-at`), its state as a checkpoint
//! keeps it, and the files it writes ([`files`]: `series.csv`, `profiles.csv`, `summary.json`,
//! `snapshots/`) with its steady values and warnings ([`report`]).
//!
//! It is the library's, not the command line's, because a sweep's points run it too and their
//! files must be the very same; the command line adds the terminal: its progress bar (through
//! [`Progress`]), the Ctrl-C handler (which calls [`interrupt`]) and the printed summary. The
//! charts (`series.svg`, `profiles.svg`) are drawn by a caller's [`Charts`], so that this crate
//! depends on no plotting crate.
//!
//! Files (INTERFACE.md): `series.csv` (one row per output interval), `profiles.csv` (one row per
//! output time and height bin), `summary.json`, `snapshots/particles_<t>.{csv,vtk}`, and plots
//! (`series.svg`: the developing and steady time series; `profiles.svg`: flux, charge-to-mass ratio,
//! field and wind against height, developing and steady). A checkpoint (`checkpoint.bin`) is
//! written every `output.checkpoint` seconds of simulated time (and on Ctrl-C, and at `--stop-at`);
//! `run --resume DIR` continues from it, bit for bit as if the run had not stopped.

pub mod files;
pub mod report;

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use crate::output::OutDir;
use crate::progress::Progress;
use crate::saltation::executor::{Control, Ended, Executor, Observer};
use crate::saltation::steady::{LastToSettle, SteadyDetector, Verdict};
use crate::saltation::{Output, Simulation, checkpoint};
use crate::scene::{Scene, SceneParams};
use crate::{CheckpointError, Error, Result};
pub use files::{
    ChartError, Charts, RunView, mean_profile, num, q_over_m_column, size_class_columns,
    write_outputs,
};
use report::splash_coverage_warning;
pub use report::{RunReport, SOFT_SPRING_BOUND, soft_spring_warning, summarize};

/// One row of `series.csv`.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct SeriesRow {
    /// Time (s).
    pub t: f64,
    /// Mean number of airborne grains over the interval.
    pub airborne: f64,
    /// Total flux Q [kg/m/s].
    pub flux: f64,
    /// Σq/Σm of the airborne grains [C/kg].
    pub q_over_m: f64,
    /// E_y at (L/2, first output height) [V/m].
    pub ey_ref: f64,
    /// Wind at the first output height [m/s].
    pub u_ref: f64,
    /// Mean number of grains integrated per flight step.
    pub awake: f64,
    /// Wall time since the start (over every session of a resumed run) (s).
    pub wall_s: f64,
    /// Σq/Σm of the airborne grains within ±1 bin of each output height [C/kg].
    pub q_over_m_heights: Vec<f64>,
    /// Σq/Σm of the airborne grains in each size class [C/kg].
    #[serde(default)]
    pub q_over_m_sizes: Vec<f64>,
}

pub(crate) const SERIES_HEADER: [&str; 8] = [
    "t_s",
    "airborne",
    "flux_kg_m_s",
    "q_over_m_C_kg",
    "ey_ref_V_m",
    "u_ref_m_s",
    "awake",
    "wall_s",
];
pub(crate) const PROFILE_HEADER: [&str; 12] = [
    "t_s",
    "y_m",
    "flux_h_kg_m2_s",
    "flux_v_kg_m2_s",
    "q_over_m_C_kg",
    "ex_V_m",
    "ey_V_m",
    "u_m_s",
    "airborne",
    "flux_up_kg_m2_s",
    "q_over_m_per_volume_C_kg_m3",
    "ey_mean_V_m",
];

/// Name of the checkpoint file in a run's output folder.
pub const CHECKPOINT: &str = "checkpoint.bin";

/// Set by Ctrl-C: the loop saves a checkpoint at the next output time and stops.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Asks every running loop to save a checkpoint at its next output time and stop (what the
/// binary's Ctrl-C handler calls). One flag for the process, as there is one Ctrl-C.
pub fn interrupt() {
    INTERRUPTED.store(true, Ordering::SeqCst);
}

/// Runs `f` on a pool of `threads` workers (`0`: the global pool, every core). Results do not
/// depend on the count (every parallel reduction has a fixed order); only the speed does. `f`
/// may return any error that a failure to start the pool ([`Error::ThreadPool`]) converts into.
pub fn with_threads<T: Send, E: From<Error> + Send>(
    threads: usize,
    f: impl FnOnce() -> Result<T, E> + Send,
) -> Result<T, E> {
    if threads == 0 {
        return f();
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(Error::from)?;
    pool.install(f)
}

/// A run of `params` that has not started: its bed built, the simulation on it, the loop empty.
pub fn start(params: &SceneParams) -> Result<(Simulation, LoopState)> {
    let bed = crate::bed::build(params, &mut |_| {})?;
    let sim = Simulation::new(params, &bed)?;
    Ok((sim, LoopState::new(params)))
}

/// The run saved in `out` (its checkpoint): its scene, validated, the simulation and the loop,
/// as they were when it was saved.
pub fn resume(out: &OutDir) -> Result<(SceneParams, Simulation, LoopState)> {
    remove_stale_temporaries(out.path());
    let saved: RunCheckpoint = read_checkpoint(out)?;
    let scene = Scene::from_ron_str(&saved.scene, "<checkpoint scene>")?;
    let params = scene.validate().map_err(CheckpointError::Scene)?;
    let sim = Simulation::from_state(&params, saved.simulation)?;
    Ok((params, sim, saved.run))
}

/// A run that ended: its report, for `sweep`.
#[derive(Clone, Debug)]
pub struct Finished {
    /// Steady values and warnings.
    pub report: RunReport,
    /// Grains in the world.
    pub grains: usize,
    /// Simulated time at the end (s).
    pub t_end: f64,
    /// Wall time (s).
    pub wall_s: f64,
}

/// Runs a validated scene into `out` for one point of a sweep: continues the checkpoint in `out`
/// when there is one (it must be of this very scene; another is refused), else starts from the
/// bed, and runs to the end or to `stop_at` ([`Outcome::Stopped`], a checkpoint left to continue
/// from). The results are bit for bit those of a run from the start (the contract of `run --resume`).
/// Ctrl-C ([`interrupt`]) stops it like `run` (an error, the checkpoint saved). The caller
/// measures a splash bed's table first if it wants a progress bar for it (else the simulation
/// measures it silently); `charts` draws `series.svg` and `profiles.svg`.
pub fn execute_resumable(
    params: &SceneParams,
    out: &OutDir,
    progress: &dyn Progress,
    stop_at: Option<f64>,
    charts: &Charts,
) -> Result<(Outcome, Finished)> {
    let saved_at = out.file(CHECKPOINT);
    let (mut sim, mut state) = if saved_at.is_file() {
        remove_stale_temporaries(out.path());
        let saved: RunCheckpoint = read_checkpoint(out)?;
        let scene = Scene::from_ron_str(&saved.scene, "<checkpoint scene>")?;
        if scene != params.scene {
            return Err(CheckpointError::OtherScene { path: saved_at }.into());
        }
        let sim = Simulation::from_state(params, saved.simulation)?;
        (sim, saved.run)
    } else {
        let bed = crate::bed::build(params, &mut |_| {})?;
        let sim = Simulation::new(params, &bed)?;
        (sim, LoopState::new(params))
    };
    let outcome = drive(params, &mut sim, &mut state, out, progress, stop_at)?;
    let report = summarize(params, &sim, &state);
    write_outputs(params, &sim, out, &state, &report, charts)?;
    if outcome == Outcome::Interrupted {
        return Err(Error::Interrupted {
            t: sim.time(),
            dir: out.path().to_path_buf(),
        });
    }
    let finished = Finished {
        grains: sim.bed().len(),
        t_end: sim.time(),
        wall_s: state.wall_s(),
        report,
    };
    Ok((outcome, finished))
}

/// Whether Ctrl-C has been pressed (a sweep then starts no further run).
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// Everything of the run loop that a checkpoint must keep besides the simulation.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct LoopState {
    /// Rows of `series.csv`.
    pub series: Vec<SeriesRow>,
    /// Output times, with their profiles and fields.
    pub outputs: Vec<Output>,
    /// The steady-state detector.
    pub steady: SteadyDetector,
    /// Start of the steady windows, once steady.
    pub steady_since: Option<f64>,
    /// Which of flux and q/m settled last, once steady.
    pub steady_last: Option<LastToSettle>,
    /// Time of the next snapshot (s).
    pub next_snapshot: f64,
    /// Time of the next checkpoint (s).
    pub next_checkpoint: f64,
    /// Since when no grain has been airborne.
    pub quiet_since: Option<f64>,
    /// The run ended (steady, t_max, or saltation died).
    pub done: bool,
    /// Warnings found by the loop.
    pub warnings: Vec<String>,
    /// Wall time of the earlier sessions of a resumed run (s).
    pub wall_before: f64,
    #[serde(skip)]
    session_start: Option<Instant>,
}

impl LoopState {
    /// The state of a run that has not started.
    pub fn new(params: &SceneParams) -> Self {
        Self {
            series: Vec::new(),
            outputs: Vec::new(),
            steady: SteadyDetector::new(
                params.run.steady_window,
                params.run.steady_tolerance,
                params.run.steady_after,
            ),
            steady_since: None,
            steady_last: None,
            next_snapshot: 0.0,
            next_checkpoint: params.output.checkpoint,
            quiet_since: None,
            done: false,
            warnings: Vec::new(),
            wall_before: 0.0,
            session_start: None,
        }
    }

    /// Wall time over every session (s).
    pub fn wall_s(&self) -> f64 {
        self.wall_before
            + self
                .session_start
                .map_or(0.0, |s| s.elapsed().as_secs_f64())
    }
}

/// How the loop ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Steady, `t_max`, or saltation died out.
    Finished,
    /// `--stop-at` reached; a checkpoint was saved.
    Stopped,
    /// Ctrl-C; a checkpoint was saved.
    Interrupted,
}

/// A checkpoint of a run: the scene it runs, the simulation, the loop.
#[derive(serde::Serialize, serde::Deserialize)]
struct RunCheckpoint {
    /// The resolved scene as RON (overrides applied).
    scene: String,
    simulation: crate::saltation::SimulationState,
    run: LoopState,
}

fn save_checkpoint(
    params: &SceneParams,
    sim: &Simulation,
    state: &LoopState,
    out: &OutDir,
) -> Result<()> {
    let mut run = state.clone();
    run.wall_before = state.wall_s();
    let saved = RunCheckpoint {
        scene: params.scene.to_ron(),
        simulation: sim.state(),
        run,
    };
    checkpoint::write(&out.file(CHECKPOINT), &saved)?;
    // The series so far, so that a killed run has its results up to here.
    files::write_tables(params, out, state)
}

/// The checkpoint in `out`, or why the run cannot resume from it.
fn read_checkpoint(out: &OutDir) -> Result<RunCheckpoint> {
    checkpoint::read(&out.file(CHECKPOINT)).map_err(|e| Error::Resume {
        dir: out.path().to_path_buf(),
        source: Box::new(e),
    })
}

/// A run killed while writing leaves a temporary file; it is never read, so remove it.
pub fn remove_stale_temporaries(dir: &std::path::Path) {
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') && name.ends_with(".tmp") {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
}

/// Steps the simulation until the run ends, `stop_at`, or Ctrl-C.
pub fn drive(
    params: &SceneParams,
    sim: &mut Simulation,
    state: &mut LoopState,
    out: &OutDir,
    progress: &dyn Progress,
    stop_at: Option<f64>,
) -> Result<Outcome> {
    state.session_start = Some(Instant::now());
    if state.done {
        return Ok(Outcome::Finished);
    }
    let executor = Executor::new(params);
    let t_max = params.run.t_max;
    let intervals = executor.intervals();
    progress.update(state.series.len() as u64, intervals);
    let snapshots = if params.output.snapshots > 0.0 {
        Some(out.sub("snapshots")?)
    } else {
        None
    };
    let mut observer = RunObserver {
        params,
        state: &mut *state,
        out,
        progress,
        intervals,
        snapshots,
        stop_at,
        eps: executor.eps(),
        paused: None,
    };
    let ended = executor.run_intervals(sim, &mut observer)?;
    let paused = observer.paused;
    if ended == Ended::Paused {
        progress.finish();
        return Ok(paused.unwrap_or(Outcome::Stopped));
    }
    progress.finish();
    state.done = true;
    if state.steady_since.is_none() && state.warnings.is_empty() {
        let changing = state.steady.still_changing();
        let which = if changing.is_empty() {
            "no two windows after run.steady_after could be compared".to_string()
        } else {
            format!(
                "{} still changed between the last two windows",
                changing.join(" and ")
            )
        };
        state.warnings.push(format!(
            "the flux and q/m did not both become steady by run.t_max = {t_max} s ({which}; run.steady_after = {} s): values are over the last window",
            params.run.steady_after
        ));
    }
    if let Some(warning) = soft_spring_warning(params, sim.counters().worst_overlap_ratio) {
        state.warnings.push(warning);
    }
    if let Some(warning) = params.dem.step_warning() {
        state.warnings.push(warning);
    }
    if let Some(warning) = sim
        .bed()
        .splash_coverage()
        .and_then(splash_coverage_warning)
    {
        state.warnings.push(warning);
    }
    save_checkpoint(params, sim, state, out)?;
    Ok(Outcome::Finished)
}

/// What `aeolian run` does at each output time: the rows of `series.csv` and `profiles.csv`, the
/// progress bar, snapshots, the steady-state test, the end of a saltation that died out,
/// checkpoints, Ctrl-C and `--stop-at`.
struct RunObserver<'a> {
    params: &'a SceneParams,
    state: &'a mut LoopState,
    out: &'a OutDir,
    progress: &'a dyn Progress,
    intervals: u64,
    snapshots: Option<OutDir>,
    stop_at: Option<f64>,
    eps: f64,
    /// Why the run paused (Ctrl-C or `--stop-at`), once it has.
    paused: Option<Outcome>,
}

impl Observer for RunObserver<'_> {
    fn interval(&mut self, sim: &Simulation, o: Output) -> Result<Control> {
        let (params, eps) = (self.params, self.eps);
        let state = &mut *self.state;
        let row = SeriesRow {
            t: o.t,
            airborne: o.profiles.airborne_total,
            flux: o.profiles.flux,
            q_over_m: o.profiles.q_over_m_total,
            ey_ref: o.ey_heights[0],
            u_ref: o.wind_ref,
            awake: o.awake,
            wall_s: state.wall_s(),
            q_over_m_heights: o.q_over_m_heights.clone(),
            q_over_m_sizes: o.q_over_m_sizes.clone(),
        };
        self.progress
            .update(state.series.len() as u64 + 1, self.intervals);
        self.progress.status(&format!(
            "t {:.2} s, {:.0} airborne, Q {:.2e} kg/m/s",
            row.t, row.airborne, row.flux
        ));
        if let Some(dir) = &self.snapshots
            && o.t + eps >= state.next_snapshot
        {
            files::write_snapshot(dir, sim, o.t)?;
            state.next_snapshot += params.output.snapshots;
        }
        let verdict = state
            .steady
            .push(o.t, o.profiles.flux, o.profiles.q_over_m_total);
        if row.airborne == 0.0 {
            state.quiet_since.get_or_insert(o.t);
        } else {
            state.quiet_since = None;
        }
        state.series.push(row);
        state.outputs.push(o);
        if let Some(Verdict::Steady { since, last, .. }) = verdict {
            state.steady_since = Some(since);
            state.steady_last = Some(last);
            state.done = true;
            return Ok(Control::Finish);
        }
        if let Some(t0) = state.quiet_since
            && sim.time() - t0 >= params.run.steady_window
        {
            state.warnings.push(format!(
                "saltation died out: no grain airborne since t = {t0:.3} s (u* = {} m/s may be below the threshold, \
                 or too few grains were injected)",
                params.scene.wind.u_star
            ));
            state.done = true;
            return Ok(Control::Finish);
        }
        let interrupted = INTERRUPTED.load(Ordering::SeqCst);
        let stopping = self.stop_at.is_some_and(|t| sim.time() >= t - eps);
        if interrupted || stopping || sim.time() + eps >= state.next_checkpoint {
            while state.next_checkpoint <= sim.time() + eps {
                state.next_checkpoint += params.output.checkpoint;
            }
            save_checkpoint(params, sim, state, self.out)?;
            if interrupted || stopping {
                self.paused = Some(if interrupted {
                    Outcome::Interrupted
                } else {
                    Outcome::Stopped
                });
                return Ok(Control::Pause);
            }
        }
        Ok(Control::Continue)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resuming_a_folder_without_a_checkpoint_names_the_folder_and_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let out = OutDir::create(dir.path()).unwrap();
        let Err(e) = resume(&out) else {
            panic!("a folder without a checkpoint was resumed");
        };
        let Error::Resume {
            dir: folder,
            source,
        } = &e
        else {
            panic!("not a resume error: {e}");
        };
        assert_eq!(folder, dir.path());
        match source.as_ref() {
            Error::Io { path, source, .. } => {
                assert_eq!(*path, out.file(CHECKPOINT));
                assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
            }
            other => panic!("not an I/O error: {other}"),
        }
        // The message and its cause, as the binary prints them.
        assert_eq!(
            e.to_string(),
            format!("cannot resume from {}", dir.path().display())
        );
        assert_eq!(
            source.to_string(),
            format!(
                "cannot read the checkpoint {}",
                out.file(CHECKPOINT).display()
            )
        );
    }
}
