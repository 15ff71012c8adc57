//! Contract of the run loop's per-step hook (`Observer::step`): it is called after every flight
//! step, in order, with the simulation as it is then, and watching changes nothing: the run ends
//! bit for bit where `Executor::interval` alone takes it.

use sim_driver::saltation::Output;
use sim_driver::saltation::Simulation;
use sim_driver::saltation::executor::{Control, Executor, Observer};
use sim_driver::scene::{SceneParams, SceneSource};

fn scene() -> SceneParams {
    SceneSource {
        set: [
            "domain.length=0.01",
            "run.t_max=0.05",
            "output.interval=0.01",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        ..SceneSource::default()
    }
    .params()
    .unwrap()
}

/// Counts the steps and intervals, checking the time at each.
struct Watcher {
    dt1: f64,
    steps: u64,
    intervals: u64,
    steps_at_intervals: Vec<u64>,
}

impl Observer for Watcher {
    fn interval(&mut self, sim: &Simulation, _output: Output) -> sim_driver::Result<Control> {
        self.intervals += 1;
        self.steps_at_intervals.push(self.steps);
        assert_eq!(sim.counters().flight_steps, self.steps);
        Ok(Control::Continue)
    }

    fn step(&mut self, sim: &Simulation) -> sim_driver::Result<()> {
        self.steps += 1;
        assert_eq!(
            sim.counters().flight_steps,
            self.steps,
            "one call per step, in order"
        );
        assert!((sim.time() - self.steps as f64 * self.dt1).abs() < 1e-12);
        Ok(())
    }
}

#[test]
fn the_step_hook_sees_every_flight_step_and_changes_nothing() {
    let p = scene();
    let bed = sim_driver::bed::build(&p, &mut |_| {}).unwrap();
    let executor = Executor::new(&p);
    let mut watched = Simulation::new(&p, &bed).unwrap();
    let mut w = Watcher {
        dt1: p.flight.dt,
        steps: 0,
        intervals: 0,
        steps_at_intervals: Vec::new(),
    };
    executor.run_intervals(&mut watched, &mut w).unwrap();
    assert_eq!((w.steps, w.intervals), (500, 5));
    assert_eq!(w.steps_at_intervals, vec![100, 200, 300, 400, 500]);
    let mut plain = Simulation::new(&p, &bed).unwrap();
    for _ in 0..executor.intervals() {
        executor.interval(&mut plain).unwrap();
    }
    assert_eq!(watched.bed().positions(), plain.bed().positions());
    assert_eq!(watched.bed().velocities(), plain.bed().velocities());
    assert_eq!(
        watched.charges().collect::<Vec<_>>(),
        plain.charges().collect::<Vec<_>>()
    );
}
