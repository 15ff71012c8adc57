//! Law: velocity Verlet on a head-on collision converges to the analytic restitution and contact
//! time; past its stability limit a bed blows up, and the run stops with the error naming the fix.
//!
//! 1. With damping (e_n = 0.9), both laws converge at **first** order in Δt2/t_c: the dashpot acts
//!    on the half-step velocity (as LAMMPS's `nve/sphere`), an O(Δt) lag. Without it (e_n = 1)
//!    the linear law's restitution error is third order (the O(Δt²) error of the modified energy
//!    vanishes after the contact; what is left comes from the force kinks at touch and release)
//!    and the contact time second order. Tolerances: ±0.15 on the order between t_c/80 and
//!    t_c/160 (averaged over 32 touch phases), except Hertz's damped restitution, whose O(Δt^1.5)
//!    part from its √δ stiffness at touch still lifts the observed order to 1.2 there: [0.9, 1.35].
//! 2. The scene check refuses Δt2 above t_c/5 (the refusal, DESIGN section 3) and says the bound.
//! 3. A hexagonal bed of the smallest grains settles at t_c/20 and at the refusal t_c/5 (its kinetic energy stays tiny), and
//!    at t_c/2, past the stability limit of its stiffest mode, the overlap explodes and the run
//!    stops with the DEM's blow-up error, which names the step bound and the fix.
//!
//! Source: DESIGN sections 3 and 11; Hairer, Lubich & Wanner (2006) §IX; dem crate docs.

use sim_driver::scene::Scene;
use studies::tradeoff::dem::*;
use studies::tradeoff::{Context, observed_orders};

fn orders(c: &Collision) -> (f64, f64) {
    let steps = [c.contact_time / 80.0, c.contact_time / 160.0];
    let errors: Vec<(f64, f64, f64)> = steps
        .iter()
        .map(|&dt| c.errors(&c.params_with(dt)).unwrap())
        .collect();
    let e: Vec<f64> = errors.iter().map(|r| r.0).collect();
    let t: Vec<f64> = errors.iter().map(|r| r.1).collect();
    eprintln!(
        "{:?} e_n = {}: restitution {e:?}, contact time {t:?}",
        c.law, c.restitution
    );
    (
        observed_orders(&steps, &e)[0],
        observed_orders(&steps, &t)[0],
    )
}

#[test]
fn damped_collisions_converge_at_first_order_and_elastic_ones_faster() {
    let params = Scene::default().validate().unwrap();
    let ctx = Context::new(&params, true);
    let (e, t) = orders(&Collision::new(&ctx, Law::Linear, None).unwrap());
    assert!(
        (e - 1.0).abs() < 0.15 && (t - 1.0).abs() < 0.15,
        "linear damped: {e} {t}"
    );
    let (e, t) = orders(&Collision::new(&ctx, Law::Hertz, None).unwrap());
    assert!(
        (0.9..=1.35).contains(&e) && (t - 1.0).abs() < 0.15,
        "Hertz damped: {e} {t}"
    );
    let (e, t) = orders(&Collision::new(&ctx, Law::Linear, Some(1.0)).unwrap());
    assert!(
        (e - 3.0).abs() < 0.15 && (t - 2.0).abs() < 0.15,
        "linear elastic: {e} {t}"
    );
    let (e, t) = orders(&Collision::new(&ctx, Law::Hertz, Some(1.0)).unwrap());
    assert!(e > 2.0 && (t - 2.0).abs() < 0.15, "Hertz elastic: {e} {t}");
}

#[test]
fn the_check_refuses_a_step_past_t_c_over_5_and_a_bed_past_the_limit_stops_with_the_fix() {
    let params = Scene::default().validate().unwrap();
    let ctx = Context::new(&params, true);
    let c = Collision::new(&ctx, Law::Linear, None).unwrap();
    let bound = c.params.dt_bound();
    assert!((bound - c.contact_time / 5.0).abs() < 1e-12 * bound);
    assert!(c.refusal(0.99 * bound).is_none());
    let msg = c.refusal(1.01 * bound).expect("refused");
    assert!(
        msg.starts_with("dem.dt") && msg.contains(&format!("{bound:.4e}")),
        "{msg}"
    );

    let bed = SettlingBed::new(&ctx, Law::Linear, 20, 5).unwrap();
    // The refusal keeps a margin: the bed still settles at the largest accepted step.
    for n in [20.0, 5.0] {
        let settled = bed.settle(bed.contact_time / n).unwrap();
        assert!(
            settled < 1e-3,
            "kinetic energy per grain {settled} m g D at t_c/{n}"
        );
    }
    let err = bed.settle(bed.contact_time / 2.0).unwrap_err();
    assert!(
        matches!(
            err,
            dem::DemError::ExcessiveOverlap { .. } | dem::DemError::NonFinite { .. }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("use dem.dt <="), "{err}");
}

#[test]
fn the_stage_circles_linear_at_the_default_step_and_marks_the_refused_steps() {
    let params = Scene::default().validate().unwrap();
    let (default, refusal) = (
        1.0 / params.dem.config().steps_per_contact,
        1.0 / params.dem.config().min_steps_per_contact,
    );
    let report = studies::tradeoff::run_stage(
        studies::tradeoff::StageName::Dem,
        &Context::new(&params, true),
    )
    .unwrap();
    for measure in [RESTITUTION, CONTACT_TIME] {
        let d: Vec<_> = report
            .points
            .iter()
            .filter(|p| p.is_default && p.error_measure == measure)
            .collect();
        assert_eq!(d.len(), 1);
        assert_eq!(
            (d[0].method.as_str(), d[0].setting),
            (Law::Linear.label(), default)
        );
        for p in report.points.iter().filter(|p| p.error_measure == measure) {
            // Exactly the steps past the refusal are refused by the scene check.
            assert_eq!(p.is_failed(), p.setting > refusal * (1.0 + 1e-12), "{p:?}");
        }
    }
    assert!(
        report
            .series(Law::Linear.label(), BED_ENERGY)
            .iter()
            .any(|p| p.is_failed())
    );
}
