//! Law: the multi-rate scheme of DESIGN section 4. A grain whose swept disk over the flight step
//! Δt1 cannot reach anything is left to the driver's flight integrator; every other awake grain
//! is sub-stepped with Δt2. Two consequences tested here: (1) no tunnelling: a grain fired at the
//! bed faster than it can travel in one flight step is classified contact-active in the step in
//! which it would reach the bed, collides, and never passes into the bed; (2) under gravity alone
//! the scheme reproduces the brute-force run: the flight integrator here is the exact ballistic
//! solution, which velocity Verlet also reproduces exactly for a constant force, so both runs
//! differ by rounding only.
//! Source: DESIGN sections 4 and 11. Tolerances: (1) exact (the grain's centre never goes below
//! the top of the bed); (2) 1e-9 relative on the rebound velocity, rounding amplified by the
//! ~10⁴ steps of the contact.

mod common;
use common::*;
use dem::{AdvanceMode, DemConfig, DemParams, DemScene, Grain, Motion, World};
use glam::DVec2;

const COLS: usize = 40;

fn bed() -> World {
    let scene = DemScene {
        length: COLS as f64 * 2.0 * R,
        ..scene(R, R)
    };
    let mut w = World::new(DemParams::new(&DemConfig::default(), &scene).unwrap());
    hex_bed(&mut w, R, COLS, 6);
    for i in 0..w.len() {
        w.put_to_sleep(i);
    }
    w
}

fn top(w: &World, n: usize) -> f64 {
    w.positions()[..n]
        .iter()
        .zip(w.radii())
        .map(|(p, r)| p.y + r)
        .fold(0.0, f64::max)
}

/// The driver's flight integrator for this test: exact ballistic motion under gravity.
fn fly(w: &mut World, dt1: f64) {
    let g = w.params().gravity();
    let free: Vec<u32> = w.free_grains().to_vec();
    for i in free {
        let (p, v) = (w.positions()[i as usize], w.velocities()[i as usize]);
        w.set_free_grain(i as usize, p + v * dt1 + 0.5 * g * dt1 * dt1, v + g * dt1)
            .unwrap();
    }
}

#[test]
fn a_fast_grain_never_tunnels_into_the_bed() {
    for (speed, dt1) in [(20.0, 1e-3), (5.0, 1e-3), (2.0, 1e-4)] {
        let mut w = bed();
        let n = w.len();
        let surface = top(&w, n);
        // 5 mm above the bed, falling at `speed`: it crosses the whole bed within one flight step.
        let k = w
            .add_grain(
                Grain::at_rest(DVec2::new(0.005, surface + 5e-3), R)
                    .with_velocity(DVec2::new(0.0, -speed)),
            )
            .unwrap();
        let mut lowest = f64::INFINITY;
        let mut hit = false;
        let n_steps = (2.0 * 5e-3 / (speed * dt1)).ceil() as usize + 5;
        for _ in 0..n_steps {
            let rep = w.advance(dt1, &[], AdvanceMode::MultiRate).unwrap();
            fly(&mut w, dt1);
            lowest = lowest.min(w.positions()[k].y);
            hit |= w
                .drain_impacts()
                .any(|i| i.grain == k || i.partner == dem::Partner::Grain(k));
            // Every grain is classified, and a bed grain flies freely only once the impact has
            // thrown it out of the bed (an ejectum, above the bed top), never inside it.
            assert!(
                rep.free + rep.asleep + rep.contact_active + rep.woken as usize >= w.len(),
                "{rep:?}"
            );
            for &i in w.free_grains() {
                let i = i as usize;
                assert!(
                    i == k || w.positions()[i].y > surface,
                    "v = {speed}: bed grain {i} free inside the bed at y = {}",
                    w.positions()[i].y
                );
            }
        }
        assert!(hit, "v = {speed}: no impact recorded");
        assert!(
            lowest > surface,
            "v = {speed}, dt1 = {dt1}: centre reached {lowest}, bed top {surface}"
        );
        assert!(
            w.velocities()[k].y > 0.0 || w.contact_counts()[k] > 0,
            "v = {speed}: it passed through"
        );
    }
}

#[test]
fn a_high_grain_is_free_and_the_bed_is_not_integrated() {
    let mut w = bed();
    let surface = top(&w, w.len());
    let k = w
        .add_grain(Grain::at_rest(DVec2::new(0.005, surface + 0.01), R))
        .unwrap();
    let rep = w.advance(1e-4, &[], AdvanceMode::MultiRate).unwrap();
    assert_eq!(w.motions()[k], Motion::Free);
    assert_eq!(
        (rep.free, rep.contact_active, rep.particle_steps),
        (1, 0, 0)
    );
    assert_eq!(w.free_grains(), &[k as u32]);
    // In brute force the same grain is sub-stepped.
    let rep = w.advance(1e-4, &[], AdvanceMode::BruteForce).unwrap();
    assert_eq!((rep.free, rep.contact_active), (0, 1));
}

#[test]
fn multi_rate_reproduces_brute_force_under_gravity() {
    let run = |mode: AdvanceMode| {
        let mut w = bed();
        let surface = top(&w, w.len());
        let k = w
            .add_grain(
                Grain::at_rest(DVec2::new(0.0051, surface + 2e-3), R)
                    .with_velocity(DVec2::new(0.3, -1.0)),
            )
            .unwrap();
        for _ in 0..60 {
            w.advance(1e-4, &[], mode).unwrap();
            fly(&mut w, 1e-4);
        }
        (w.positions()[k], w.velocities()[k])
    };
    let (pm, vm) = run(AdvanceMode::MultiRate);
    let (pb, vb) = run(AdvanceMode::BruteForce);
    assert!((vm - vb).length() < 1e-9 * vb.length(), "{vm:?} vs {vb:?}");
    assert!((pm - pb).length() < 1e-9 * pb.length(), "{pm:?} vs {pb:?}");
}

#[test]
fn a_grain_hit_in_mid_step_cannot_fly_into_a_free_neighbour() {
    // Three grains on a line in free space, none in contact: a fast grain A, then B at rest in
    // its way, then C at rest just beyond B. A hits B within the flight step and B, kicked to
    // about A's speed, reaches C within the same step. B's own reach (at rest: the margin) does
    // not touch C's, so the classifier may leave C free only if it forgets that B, once found
    // contact-active, can be kicked to twice the fastest contact-active speed: the driver would
    // then hold C still while B, sub-stepped alone, passes into it.
    let cfg = DemConfig {
        gravity: DVec2::ZERO,
        ..DemConfig::default()
    };
    let scene = DemScene {
        length: 0.05,
        ..scene(R, R)
    };
    let mut w = World::new(DemParams::new(&cfg, &scene).unwrap());
    let (dt1, v) = (1e-4, 2.0);
    let y = 0.01;
    let a = w
        .add_grain(Grain::at_rest(DVec2::new(0.01, y), R).with_velocity(DVec2::new(v, 0.0)))
        .unwrap();
    // A meets B after 0.25 Δt1; B then has 0.75 Δt1 at ~0.95 v to cross the 0.5 R gap to C.
    let b = w
        .add_grain(Grain::at_rest(
            DVec2::new(0.01 + 2.0 * R + 0.25 * v * dt1, y),
            R,
        ))
        .unwrap();
    let c = w
        .add_grain(Grain::at_rest(
            DVec2::new(0.01 + 4.5 * R + 0.25 * v * dt1, y),
            R,
        ))
        .unwrap();
    let ext = vec![DVec2::ZERO; w.len()];
    w.advance(dt1, &ext, AdvanceMode::MultiRate).unwrap();
    assert!(
        !w.free_grains().contains(&(c as u32)),
        "C was left to the flight integrator: {:?}",
        w.free_grains()
    );
    fly(&mut w, dt1);
    // B has hit C: C moves, and no two grains overlap by more than a contact does.
    assert!(w.velocities()[c].x > 0.1 * v, "{:?}", w.velocities());
    let p = w.positions();
    for (i, j) in [(a, b), (b, c)] {
        let gap = (p[j] - p[i]).length() - 2.0 * R;
        assert!(
            gap > -0.1 * R,
            "grains {i} and {j} overlap by {:.2} R",
            -gap / R
        );
    }
}
