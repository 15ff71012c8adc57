//! The scenes several contract tests share.

use sim_driver::saltation::Simulation;
use sim_driver::scene::{SceneParams, SceneSource};

/// One grain dropped at 0.3 m/s onto a 1 cm bed, with no wind and no electric force, so that its
/// charge cannot change its motion (it lands within 40 ms and bounces out its energy in well
/// under a second), with the overrides `extra`: its scene and the simulation at t = 0.
pub fn one_grain_dropped(extra: &[String]) -> (SceneParams, Simulation) {
    let mut set: Vec<String> = [
        "domain.length=0.01",
        "init.injected=100",
        "init.speed_min=0.3",
        "init.speed_max=0.3",
        "modules.wind=false",
        "modules.electric_force=false",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    set.extend_from_slice(extra);
    let p = SceneSource {
        set,
        ..SceneSource::default()
    }
    .params()
    .unwrap();
    let bed = sim_driver::bed::build(&p, &mut |_| {}).unwrap();
    let sim = Simulation::new(&p, &bed).unwrap();
    (p, sim)
}
