//! The one run loop: the [`Executor`] owns the time stepping of a [`Simulation`] (flight steps
//! grouped into output intervals, the invariants checked at each, the end at `run.t_max`), and
//! everything else a caller wants done at output times is an [`Observer`]: the rows of
//! `series.csv`, snapshots, the progress bar, the steady-state test, checkpoints, Ctrl-C and
//! `--stop-at` (`commands::run`), a trade-off study's rows (`tradeoff::run`), a benchmark's
//! timings (`examples/run_speedup.rs`). A simulation writes only its step; the loop is written
//! once (as argmin's `Executor` owns the loop and its observers while a solver writes one
//! iteration).

use super::{Output, Simulation};
use crate::Result;
use crate::scene::SceneParams;

/// What an observer asks for after an output interval.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// Go on to the next interval.
    Continue,
    /// The run is over (steady, the saltation died out): stop now.
    Finish,
    /// Stop now, to be continued (Ctrl-C, `--stop-at`); the observer saved what it needs.
    Pause,
}

/// How a run of the executor ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ended {
    /// `run.t_max` was reached.
    TimeUp,
    /// An observer finished the run.
    Finished,
    /// An observer paused the run.
    Paused,
}

/// Called after every output interval (and, if it asks, after every flight step).
pub trait Observer {
    /// The interval that just ended, with its measurements; the simulation as it is at its end.
    fn interval(&mut self, sim: &Simulation, output: Output) -> Result<Control>;

    /// After every flight step, the simulation as it is then (default: nothing). For a study that
    /// follows the grains step by step (`studies/examples/hop_origins.rs`); an error stops the
    /// run.
    fn step(&mut self, _sim: &Simulation) -> Result<()> {
        Ok(())
    }
}

/// Steps a simulation interval by interval to `run.t_max`.
#[derive(Clone, Copy, Debug)]
pub struct Executor {
    /// Flight steps per output interval.
    steps_per_output: u64,
    /// The output interval (s).
    interval: f64,
    /// End of the run (s).
    t_max: f64,
    /// Time tolerance: a billionth of an output interval (s).
    eps: f64,
}

impl Executor {
    /// The executor of the scene `params` (its `output.interval` and `run.t_max`).
    pub fn new(params: &SceneParams) -> Self {
        let dt1 = params.flight.dt;
        Self {
            steps_per_output: (params.output.interval / dt1).round().max(1.0) as u64,
            interval: params.output.interval,
            t_max: params.run.t_max,
            eps: 1e-9 * params.output.interval,
        }
    }

    /// Output intervals from t = 0 to the end.
    pub fn intervals(&self) -> u64 {
        (self.t_max / self.interval).ceil() as u64
    }

    /// Time tolerance (s) for comparing output times.
    pub fn eps(&self) -> f64 {
        self.eps
    }

    /// One output interval: its flight steps, its measurements, and the invariants of DESIGN
    /// section 11 checked at its end.
    pub fn interval(&self, sim: &mut Simulation) -> Result<Output> {
        self.interval_stepped(sim, &mut |_| Ok(()))
    }

    /// [`Executor::interval`], calling `after_step` after each flight step.
    fn interval_stepped(
        &self,
        sim: &mut Simulation,
        after_step: &mut dyn FnMut(&Simulation) -> Result<()>,
    ) -> Result<Output> {
        for _ in 0..self.steps_per_output {
            sim.step()?;
            after_step(sim)?;
        }
        let o = sim.output()?;
        sim.check_invariants()?;
        Ok(o)
    }

    /// Runs `sim` from where it is to the end, or until `observer` finishes or pauses it.
    pub fn run_intervals(
        &self,
        sim: &mut Simulation,
        observer: &mut dyn Observer,
    ) -> Result<Ended> {
        while sim.time() < self.t_max - self.eps {
            let o = self.interval_stepped(sim, &mut |s| observer.step(s))?;
            match observer.interval(sim, o)? {
                Control::Continue => {}
                Control::Finish => return Ok(Ended::Finished),
                Control::Pause => return Ok(Ended::Paused),
            }
        }
        Ok(Ended::TimeUp)
    }
}
