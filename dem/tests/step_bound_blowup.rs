//! Law: explicit integration of a contact is stable only for Δt2 well below the contact time;
//! past the bound (t_c/5: refused) the scheme overshoots and the overlap explodes. The run must stop with
//! an error that names the grains, the step and the fix, never continue with garbage or NaN.
//! Source: DESIGN section 11 (method failures). Tolerance: none (the error must occur, and it must
//! be the overlap error, raised before any position becomes non-finite).

mod common;
use common::*;
use dem::{DemConfig, DemError, DemParams, Partner};

#[test]
fn a_step_past_the_bound_stops_with_the_blow_up_error() {
    let cfg = free_space(DemConfig::default());
    let params = DemParams::new(&cfg, &scene(R, R)).unwrap();
    let bound = params.dt_bound();
    // Three contact times per step: the grains pass into each other in one step.
    let params = params
        .clone()
        .with_dt_unchecked(3.0 * params.contact_time());
    let mut w = head_on(params, R, R, 5.0);
    let err = w.run(2000).unwrap_err();
    match &err {
        DemError::ExcessiveOverlap {
            grain: 0,
            partner: Partner::Grain(1),
            overlap_ratio,
            context,
        } => {
            assert!(*overlap_ratio > 0.5);
            assert!(context.dt > context.dt_bound && (context.dt_bound - bound).abs() < 1e-18);
        }
        other => panic!("expected the overlap error, got {other:?}"),
    }
    let msg = err.to_string();
    assert!(
        msg.contains("grain 0") && msg.contains("grain 1") && msg.contains("step"),
        "{msg}"
    );
    assert!(msg.contains("use dem.dt <="), "{msg}");
    assert!(
        w.positions()
            .iter()
            .all(|p| p.x.is_finite() && p.y.is_finite())
    );
}

#[test]
fn a_spring_too_soft_for_the_impact_stops_with_the_stiffness_fix() {
    // Within the step bound, but 1 N/m cannot hold a 5 m/s impact: overlap v √(m*/k) > R.
    let cfg = free_space(DemConfig {
        k_n: 1.0,
        ..DemConfig::default()
    });
    let params = DemParams::new(&cfg, &scene(R, R)).unwrap();
    let mut w = head_on(params, R, R, 5.0);
    let err = w.run(100_000).unwrap_err();
    assert!(matches!(err, DemError::ExcessiveOverlap { .. }), "{err:?}");
    assert!(err.to_string().contains("raise dem.k_n"), "{err}");
}

#[test]
fn the_scene_check_refuses_the_step_and_says_the_bound() {
    let bound = DemParams::new(&DemConfig::default(), &scene(R, R))
        .unwrap()
        .dt_bound();
    let cfg = DemConfig {
        dt: Some(1.01 * bound),
        ..DemConfig::default()
    };
    let err = DemParams::new(&cfg, &scene(R, R)).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains(&format!("{bound:.4e}")), "{msg}");
}
