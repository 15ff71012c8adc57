//! Contract of `charging.min_approach_speed`: a contact whose normal approach speed is below it
//! is not a charging collision, and nothing else changes. One grain dropped onto a 1 cm bed with
//! no wind and no electric force (so the charge cannot change the motion): it lands at about
//! 1 m/s and settles through ever slower touches. With the threshold at 0 (the default) every
//! touch charges; at 5 cm/s only the faster ones; at 10 m/s none. The motion, and so the count
//! of impacts, is the same bit for bit in all three.

mod common;

/// Bed impacts, charge from impacts (C), and the slowest charged approach speed (m/s) of 0.3 s.
fn drop_with(threshold: f64) -> (u64, f64, f64) {
    let (_, mut sim) =
        common::one_grain_dropped(&[format!("charging.min_approach_speed={threshold:?}")]);
    let mut slowest = f64::INFINITY;
    for _ in 0..3000 {
        sim.step().unwrap();
        for (_, hit) in sim.charged_impacts() {
            slowest = slowest.min(hit.normal_speed);
        }
    }
    let c = sim.counters();
    (c.bed_impacts, c.charge_from_impacts, slowest)
}

#[test]
fn contacts_slower_than_the_threshold_do_not_charge_and_nothing_else_changes() {
    let (impacts, all, slowest_all) = drop_with(0.0);
    let (impacts_5, fast, slowest_5) = drop_with(0.05);
    let (impacts_none, none, _) = drop_with(10.0);
    assert!(impacts > 3, "{impacts} impacts");
    assert_eq!(
        (impacts_5, impacts_none),
        (impacts, impacts),
        "the motion changed"
    );
    assert!(
        slowest_all < 0.05,
        "no touch slower than 5 cm/s to test: {slowest_all}"
    );
    assert!(slowest_5 >= 0.05, "a touch at {slowest_5} m/s charged");
    assert_eq!(none, 0.0);
    // The slow touches carried some of the charge, the fast ones the rest (same sign).
    assert!(
        all.abs() > fast.abs() && fast.abs() > 0.0 && all * fast > 0.0,
        "{all:e} against {fast:e}"
    );
}
