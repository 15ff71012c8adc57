//! Law: the grains' momentum changes only by the impulses acting on them. Over any sequence of
//! advances, `Σ m Δv_x` of all grains (x: gravity has none, so no grain that wakes or falls
//! asleep within a step leaves a partial gravity impulse unaccounted) equals the contact impulse the engine reports (the force of
//! every half kick times its time: grain–grain, grain–floor, and from sleeping grains, which are
//! fixed obstacles so contacts with them do not cancel), plus gravity and the external forces
//! times the time, minus the momentum of grains that fell asleep (their velocity is zeroed).
//! This is what lets the coupled run check its drag accounting against the grains' own motion
//! (`sim-driver/tests/momentum_ledger.rs`).
//! Source: DESIGN section 3 (velocity Verlet: every velocity change is a half kick).
//! Tolerance: 1e-10 of Σ m|v| plus the impulses: a few thousand steps of rounding (ε = 1.1e-16)
//! on each of a few dozen grains.

mod common;
use common::*;
use dem::{AdvanceMode, DemConfig, DemParams, Grain, World};
use glam::DVec2;

fn momentum(w: &World) -> DVec2 {
    w.masses()
        .iter()
        .zip(w.velocities())
        .map(|(m, v)| *v * *m)
        .sum()
}

fn ledger(mode: AdvanceMode, sleeping: bool) {
    let cfg = DemConfig {
        // A short quiescence time, so that grains fall asleep (and lose their last velocity)
        // within the test.
        sleeping: dem::SleepingConfig {
            enabled: sleeping,
            time: dem::QuietTime::Seconds(2e-4),
            speed: 2e-2,
            ..Default::default()
        },
        ..DemConfig::default()
    };
    let params = DemParams::new(&cfg, &scene(R, R)).unwrap();
    let gravity = params.gravity();
    let mut w = World::new(params);
    hex_bed(&mut w, R, 40, 4);
    let bed = w.len();
    if sleeping {
        // The bottom rows asleep: fixed obstacles under the impacts.
        for i in 0..bed / 2 {
            w.put_to_sleep(i);
        }
    }
    // Three grains shot into the bed from above, at different speeds and angles.
    for (k, (vx, vy)) in [(1.5, -1.0), (-0.8, -2.0), (2.5, -0.5)]
        .into_iter()
        .enumerate()
    {
        let x = 0.005 + 0.004 * k as f64;
        w.add_grain(Grain::at_rest(DVec2::new(x, 12.0 * R), R).with_velocity(DVec2::new(vx, vy)))
            .unwrap();
    }
    let n = w.len();
    let p0 = momentum(&w);
    let (mut impulse, mut slept, mut forced) = (0.0, 0.0, 0.0);
    let mut scale = 0.0_f64;
    let dt1 = 1e-4;
    let mut impacts = 0;
    for _ in 0..150 {
        // A push on the grains that touch nothing (a stand-in for drag and qE, which the coupled
        // run gives only those): such a grain cannot fall asleep within the step, so the whole
        // push is applied.
        let external: Vec<DVec2> = (0..n)
            .map(|i| {
                if i >= bed && w.contact_counts()[i] == 0 {
                    DVec2::new(2e-8, 1e-8)
                } else {
                    DVec2::ZERO
                }
            })
            .collect();
        let r = w.advance(dt1, &external, mode).unwrap();
        impacts += r.impacts;
        // Free grains are moved by the caller; here by a drift under the same forces, exactly.
        let free: Vec<u32> = w.free_grains().to_vec();
        for &i in &free {
            let i = i as usize;
            let m = w.masses()[i];
            let a = gravity + external[i] / m;
            let (x, v) = (w.positions()[i], w.velocities()[i]);
            w.set_free_grain(i, x + v * dt1 + 0.5 * a * dt1 * dt1, v + a * dt1)
                .unwrap();
        }
        forced += external.iter().map(|f| f.x * dt1).sum::<f64>();
        impulse += r.contact_impulse.x;
        slept += r.momentum_slept.x;
        scale = scale.max(
            w.masses()
                .iter()
                .zip(w.velocities())
                .map(|(m, v)| m * v.length())
                .sum::<f64>(),
        );
    }
    assert!(impacts > 0, "the shot grains never reached the bed");
    assert!(impulse != 0.0 && forced != 0.0);
    if sleeping {
        assert!(slept != 0.0, "no grain fell asleep with a velocity to lose");
    }
    let change = (momentum(&w) - p0).x;
    let expected = impulse + forced - slept;
    let tol = 1e-10 * (scale + impulse.abs() + forced.abs());
    assert!(
        (change - expected).abs() <= tol,
        "{mode:?}, sleeping {sleeping}: Σ m Δv = {change:?}, impulses {expected:?} (tolerance {tol:e})"
    );
}

#[test]
fn multi_rate_with_sleeping_grains_accounts_for_every_impulse() {
    ledger(AdvanceMode::MultiRate, true);
}

#[test]
fn brute_force_without_sleeping_accounts_for_every_impulse() {
    ledger(AdvanceMode::BruteForce, false);
}
