//! Law: the contact stiffness and step change what the bed's contacts do, and the stiffness
//! stage measures it against a stiff, fine reference.
//!
//! 1. A linear spring's largest overlap in an impact is `v_n √(m*/k_n)` (damping lowers it by
//!    the same factor at every stiffness): a spring ten times softer overlaps √10 = 3.16 times
//!    more for the same impact. On a short strip the hardest impact is usually an injected
//!    grain's first, the same in every setting, but it need not be (the runs' trajectories part
//!    after the first contacts), so the ratio of the runs' largest overlaps is asserted within a
//!    factor 1.6 of √10 either way; at the same stiffness a step half as large leaves the largest
//!    overlap within 20 % (on the same impact the step moves the sampled peak by (π/2n)²/2, under
//!    1 %).
//! 2. The stage circles the scene's default, marks nothing failed, and every deviation it draws
//!    is a finite number. Whether a setting is within the noise is what the full stage measures:
//!    three paired 40 ms runs on 1 cm cannot tell (their paired standard error is itself a
//!    two-degree-of-freedom estimate, and a deviation of 6 "standard errors" at t_c/10 was seen).
//!
//! Source: DESIGN section 3 (the step by accuracy, the stiffness by the observables); issue 13,
//! item 2.

use sim_driver::scene::Scene;
use studies::tradeoff::stiffness::*;
use studies::tradeoff::{Context, StageName, run_stage};

#[test]
fn a_softer_spring_overlaps_as_the_linear_law_says_and_the_quick_stage_draws_every_point() {
    let params = Scene::default().validate().unwrap();
    let report = run_stage(StageName::Stiffness, &Context::new(&params, true)).unwrap();
    assert!(report.points.iter().all(|p| !p.is_failed()), "{report:?}");
    let default: Vec<_> = report.points.iter().filter(|p| p.is_default).collect();
    assert!(!default.is_empty());
    assert!(default.iter().all(|p| p.method == STEP));

    let overlap = |method: &str| {
        report
            .series(method, OVERLAP)
            .first()
            .map(|p| p.error)
            .unwrap()
    };
    // The reference's largest overlap is in its note; the step series has the same stiffness.
    let (stiff, soft) = (overlap(STEP), overlap(STIFFNESS));
    let ratio = soft / stiff;
    let sqrt10 = 10f64.sqrt();
    assert!(
        ratio > sqrt10 / 1.6 && ratio < sqrt10 * 1.6,
        "overlap {soft} at k_n/10 against {stiff}: ratio {ratio}"
    );
    let reference_overlap: f64 = report.notes[0]
        .split("largest overlap ")
        .nth(1)
        .and_then(|s| s.split(',').next())
        .and_then(|s| s.parse().ok())
        .expect("the reference note names its largest overlap");
    assert!(
        (stiff / reference_overlap - 1.0).abs() < 0.2,
        "t_c/20 {stiff} against t_c/40 {reference_overlap}"
    );

    for p in &report.points {
        assert!(p.error.is_finite() && p.error >= 0.0, "{p:?}");
    }
}
