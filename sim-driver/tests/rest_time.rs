//! Contract: a saltating grain that comes to rest in the bed without lifting off again is
//! neutralized (DESIGN section 5) once it has lain still for `bed.rest_time`, whatever the DEM's
//! sleeping time (`dem.sleeping.time`, a numerical choice counted in contact times).
//!
//! One grain dropped onto a 1 cm bed, no wind and no electric force, so that charging cannot
//! change its motion: the runs differ only in `bed.rest_time`, so their DEM reports the same
//! rest at the same time. With a rest time shorter than the sleeping time the grain is
//! neutralized at that report; with a longer one, `rest_time − sleeping time` later, whether the
//! grain sleeps in between (asleep and still charged) or stays awake (sleeping off: its
//! quiescence clock runs on). Tolerance: the driver looks once per flight step (1e-4 s), and the
//! report comes at the end of the step in which the clock passed the sleeping time.

mod common;

/// The time of the first neutralization, and the DEM's quiescence time.
fn first_rest(set: &[&str]) -> (f64, f64) {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let (p, mut sim) = common::one_grain_dropped(&set);
    // The grain lands within 40 ms and bounces out its energy in well under a second.
    for _ in 0..10_000 {
        sim.step().unwrap();
        if sim.counters().rests > 0 {
            return (sim.time(), p.dem.quiet_time());
        }
    }
    panic!("the grain did not come to rest within 1 s");
}

#[test]
fn a_sleeping_grain_is_neutralized_after_the_rest_time_not_the_sleeping_time() {
    let dt1 = 1e-4;
    let (at_report, quiet) = first_rest(&["bed.rest_time=1e-5"]);
    let (later, _) = first_rest(&["bed.rest_time=3e-3"]);
    let (wait, expected) = (later - at_report, 3e-3 - quiet);
    assert!(
        quiet < 3e-3 && (wait - expected).abs() <= 1.5 * dt1,
        "neutralized {wait:.2e} s after the DEM's rest, expected {expected:.2e} s"
    );
}

#[test]
fn an_awake_grain_is_neutralized_when_its_quiescence_clock_reaches_the_rest_time() {
    // Sleeping off: the sleeping time changes no motion, so the DEM's own report at a
    // quiescence time of 3 ms is when the grain has first been still for 3 ms (its neighbours
    // ring, and the clock restarts whenever it moves).
    let dt1 = 1e-4;
    let off = "dem.sleeping.enabled=false";
    let (by_driver, _) = first_rest(&[off, "bed.rest_time=3e-3"]);
    let (by_dem, _) = first_rest(&[off, "dem.sleeping.time=Seconds(3e-3)", "bed.rest_time=1e-5"]);
    assert!(
        (by_driver - by_dem).abs() <= 1.5 * dt1,
        "neutralized at {by_driver:.4e} s; the DEM's clock reached 3 ms at {by_dem:.4e} s"
    );
}
