//! Law: rolling resistance (DESIGN section 3), Ai, Chen, Rotter & Ooi (2011, Powder Technol. 206,
//! 269) model C: a spring torque on the relative rolling angle, k_r = 2.25 k_n μ_r² R*², capped
//! at μ_r R* |F_n|, with a dashpot below the cap.
//!
//! 1. A sphere rolling without slip on the floor at v0 stops: on the cap the torque
//!    M = μ_r R m g does the work M θ = M d/R that takes its kinetic energy ½ (m + I/R²) v0²
//!    (I = 2/5 m R²), so it stops after d = 0.7 v0²/(μ_r g), at t = 1.4 v0/(μ_r g) (constant
//!    deceleration μ_r g/1.4; friction holds the no-slip while μ_r/1.4 ≤ μ). Tolerance: the elastic
//!    range of the springs. At the stop the rolling spring, on the cap, unloads: the grain rocks
//!    back by up to twice R θ_el, θ_el = M/k_r = m g/(2.25 k_n μ_r R), and the tangential spring,
//!    which held the friction force m μ_r g/1.4, releases its deflection ξ = F_t/k_t; so the grain
//!    ends in [d − 2(R θ_el + ξ), d + 2ξ] (about 1e-9 m of 1.8 mm: the step adds nothing, the
//!    deceleration is constant and velocity Verlet integrates it exactly). The stop time is
//!    checked to the 100-step granularity of the run. Control: without rolling resistance the
//!    sphere keeps rolling at v0.
//! 2. A heap holds a steeper angle with rolling resistance: a column of 200 polydisperse grains
//!    collapses on the floor; the fitted flank angle grows with μ_r (0 < 0.1 < 0.3) and
//!    tan θ(0.3) ≥ 2 tan θ(0). Over seeds 1–4 the angles were 3.4–4.5°, 8.4–9.9° and 11.2–13.8°:
//!    the margins hold for any seed, the test uses one (it is deterministic).
//! 3. The law is passive: with μ = 0 (central normal forces) only the rolling law acts on the
//!    spins, so over a sequence of ~300 collisions of spinning grains the rotational energy at
//!    instants without any contact (all springs released: kinetic = total energy of the spins)
//!    never grows (tolerance 1e-12 of the initial energy: round-off), it decreases (the law
//!    dissipates), and the angular momentum Σ I ω is conserved (the torques are couples: 1e-12 of
//!    Σ I |ω|, round-off).
//! 4. `rolling: ElasticPlastic(mu_r: 0)` is `rolling: None`, bit for bit (μ_r = 0 selects the
//!    law without rolling code, as μ = 0 selects the frictionless one). That `None` reproduces
//!    the first build exactly is by construction (the stepper's rolling code is compiled out) and
//!    is checked by every other test of this crate, unchanged.

mod common;
use common::*;
use dem::{
    DemConfig, DemParams, DemScene, ElasticPlasticConfig, Grain, RollingConfig, SleepingConfig,
    World,
};
use glam::DVec2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const G: f64 = 9.8;

fn rolling(mu_r: f64, damping_ratio: f64) -> RollingConfig {
    RollingConfig::ElasticPlastic(ElasticPlasticConfig {
        mu_r,
        damping_ratio,
    })
}

fn no_sleep() -> SleepingConfig {
    SleepingConfig {
        enabled: false,
        ..Default::default()
    }
}

// ---------------------------------------------------------------------------------------------
// 1. Rolling to a stop on the floor.
// ---------------------------------------------------------------------------------------------

/// A sphere resting on the floor at its static overlap, rolling without slip at `v0`.
fn rolling_sphere(cfg: &DemConfig, v0: f64) -> World {
    let mut w = World::new(DemParams::new(cfg, &scene(R, R)).unwrap());
    let overlap = mass(R) * G / cfg.k_n;
    w.add_grain(
        Grain::at_rest(DVec2::new(0.01, R - overlap), R).with_velocity(DVec2::new(v0, 0.0)),
    )
    .unwrap();
    w.angular_velocities_mut()[0] = -v0 / R;
    w
}

#[test]
fn a_rolling_sphere_stops_where_the_plastic_torque_has_taken_its_energy() {
    for (mu_r, damping_ratio, v0) in [
        (0.1, 0.0, 0.05),
        (0.1, 0.5, 0.05),
        (0.3, 0.0, 0.05),
        (0.1, 0.0, 0.02),
    ] {
        let cfg = DemConfig {
            rolling: rolling(mu_r, damping_ratio),
            sleeping: no_sleep(),
            // The step this law was checked at. At the default t_c/10 the stop with mu_r = 0.3 is
            // 1.1 % late (a slow tail of v_x as the plastic torque hands over to the spring),
            // against 0.05 % at t_c/20 and t_c/40 and for mu_r = 0.1 at t_c/10: not yet
            // understood, so the law is held to the step it was validated at (docs/tradeoff.md,
            // "stiffness").
            steps_per_contact: 20.0,
            ..DemConfig::default()
        };
        let mut w = rolling_sphere(&cfg, v0);
        let dt = w.params().dt();
        let k_t = w.params().k_t();
        let x0 = w.positions()[0].x;
        while w.velocities()[0].x > 0.0 {
            w.run(100).unwrap();
        }
        let t_stop = w.time();
        // The rocking at rest (undamped with damping_ratio 0): sample 5 ms of it, after 5 ms.
        w.run((0.005 / dt) as u64).unwrap();
        let mut xs = Vec::new();
        for _ in 0..500 {
            w.run(((0.005 / dt) as u64 / 500).max(1)).unwrap();
            xs.push(w.positions()[0].x - x0);
        }
        let m = mass(R);
        let d = 0.7 * v0 * v0 / (mu_r * G);
        let t = 1.4 * v0 / (mu_r * G);
        let theta_el = m * G / (2.25 * cfg.k_n * mu_r * R);
        let xi = m * mu_r * G / 1.4 / k_t;
        let (lo, hi) = (d - 2.0 * (R * theta_el + xi), d + 2.0 * xi);
        let case = format!("mu_r {mu_r}, damping {damping_ratio}, v0 {v0}");
        assert!(
            (t_stop - t).abs() <= 101.0 * dt,
            "{case}: stopped at {t_stop} s, expected {t} s"
        );
        for &x in &xs {
            assert!(
                x >= lo && x <= hi,
                "{case}: rests at {x:.12e} m, expected [{lo:.12e}, {hi:.12e}] (d = {d:.12e})"
            );
        }
    }
    // Control: without rolling resistance the sphere does not slow down.
    let cfg = DemConfig {
        sleeping: no_sleep(),
        ..DemConfig::default()
    };
    let mut w = rolling_sphere(&cfg, 0.05);
    w.run((0.08 / w.params().dt()) as u64).unwrap();
    let v = w.velocities()[0].x;
    assert!((v - 0.05).abs() < 1e-9, "free rolling: v = {v}");
}

// ---------------------------------------------------------------------------------------------
// 2. A collapsed column: the heap's angle.
// ---------------------------------------------------------------------------------------------

/// 200 grains (radii uniform in [0.8, 1.2] R) in a loose column 10 wide and 20 high, released
/// at rest above the floor. k_n = 10 N/m: the heap's statics do not depend on the stiffness while
/// the overlaps are small (the bottom grain's static overlap is 0.3% of R, the collapse's impacts
/// about 5%), and the soft spring makes the 0.3 s of the collapse 80 000 steps.
fn collapsed_column(mu_r: f64) -> World {
    let sc = DemScene {
        length: L,
        density: RHO,
        r_min: 0.8 * R,
        r_max: 1.2 * R,
        mean_diameter: 2.0 * R,
    };
    let cfg = DemConfig {
        k_n: 10.0,
        rolling: rolling(mu_r, 0.3),
        sleeping: no_sleep(),
        ..DemConfig::default()
    };
    let params = DemParams::new(&cfg, &sc).unwrap();
    let steps = (0.3 / params.dt()) as u64;
    let mut w = World::new(params);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let (cols, rows) = (10, 20);
    let pitch = 3.0 * R;
    for j in 0..rows {
        for i in 0..cols {
            let r = R * rng.random_range(0.8..1.2);
            let x =
                0.5 * L + (i as f64 - 0.5 * cols as f64) * pitch + rng.random_range(-0.1..0.1) * R;
            w.add_grain(Grain::at_rest(DVec2::new(x, 1.2 * R + j as f64 * pitch), r))
                .unwrap();
        }
    }
    w.run(steps).unwrap();
    w
}

/// Angle of the heap's flanks (degrees): the surface profile h(x) (highest grain top per bin of
/// one diameter), a least-squares line through the bins between 15% and 85% of the peak height
/// on each side of the peak (walking out until the profile drops below 15%), the two slopes
/// averaged.
fn flank_angle(w: &World) -> f64 {
    let bin = 2.0 * R;
    let nb = (L / bin) as usize;
    let mut h = vec![0.0_f64; nb];
    for (p, r) in w.positions().iter().zip(w.radii()) {
        let b = ((p.x / bin) as usize).min(nb - 1);
        h[b] = h[b].max(p.y + r);
    }
    let top = h.iter().copied().fold(0.0, f64::max);
    let peak = h.iter().position(|&v| v == top).unwrap() as i64;
    let mut slopes = Vec::new();
    for dir in [-1_i64, 1] {
        let mut pts = Vec::new();
        let mut k = peak;
        loop {
            k += dir;
            let hk = h[k.rem_euclid(nb as i64) as usize];
            if hk < 0.15 * top || (k - peak).abs() > nb as i64 / 2 {
                break;
            }
            if hk <= 0.85 * top {
                pts.push((k as f64 * bin, hk));
            }
        }
        assert!(pts.len() >= 5, "a flank of {} bins", pts.len());
        let n = pts.len() as f64;
        let (mx, my) = (
            pts.iter().map(|p| p.0).sum::<f64>() / n,
            pts.iter().map(|p| p.1).sum::<f64>() / n,
        );
        let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
        slopes.push((sxy / sxx).abs());
    }
    (0.5 * (slopes[0] + slopes[1])).atan().to_degrees()
}

#[test]
fn a_heap_holds_a_steeper_angle_with_rolling_resistance() {
    let angles: Vec<f64> = [0.0, 0.1, 0.3]
        .iter()
        .map(|&mu_r| flank_angle(&collapsed_column(mu_r)))
        .collect();
    assert!(
        angles[0] < angles[1] && angles[1] < angles[2],
        "angles {angles:?} for mu_r 0, 0.1, 0.3"
    );
    let tan = |a: f64| a.to_radians().tan();
    assert!(
        tan(angles[2]) >= 2.0 * tan(angles[0]),
        "angles {angles:?} for mu_r 0, 0.1, 0.3"
    );
}

// ---------------------------------------------------------------------------------------------
// 3. Passivity: spinning grains colliding on a ring.
// ---------------------------------------------------------------------------------------------

#[test]
fn the_rolling_law_never_adds_energy_and_conserves_angular_momentum() {
    let (n, length) = (16, 0.01);
    let sc = DemScene {
        length,
        density: RHO,
        r_min: 0.8 * R,
        r_max: 1.2 * R,
        mean_diameter: 2.0 * R,
    };
    for (mu_r, damping_ratio) in [(0.3, 0.0), (0.3, 0.5), (1.0, 1.0)] {
        let cfg = free_space(DemConfig {
            restitution: 1.0,
            friction: 0.0,
            rolling: rolling(mu_r, damping_ratio),
            ..DemConfig::default()
        });
        let params = DemParams::new(&cfg, &sc).unwrap();
        let steps = (0.05 / params.dt()) as u64;
        let mut w = World::new(params);
        // A ring of grains on one line (the normals stay along x), random speeds and spins.
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for i in 0..n {
            let r = R * rng.random_range(0.8..1.2);
            let x = (i as f64 + 0.5) * length / n as f64;
            let v = DVec2::new(rng.random_range(-0.5..0.5), 0.0);
            w.add_grain(Grain::at_rest(DVec2::new(x, 0.005), r).with_velocity(v))
                .unwrap();
            w.angular_velocities_mut()[i] = rng.random_range(-3000.0..3000.0);
        }
        let inertia: Vec<f64> = (0..n)
            .map(|i| 0.4 * w.masses()[i] * w.radii()[i] * w.radii()[i])
            .collect();
        let spins = |w: &World| -> (f64, f64, f64) {
            let o = w.angular_velocities();
            (
                (0..n).map(|i| 0.5 * inertia[i] * o[i] * o[i]).sum(),
                (0..n).map(|i| inertia[i] * o[i]).sum(),
                (0..n).map(|i| inertia[i] * o[i].abs()).sum(),
            )
        };
        let (e0, l0, scale) = spins(&w);
        let (mut last, mut collisions, mut samples) = (e0, 0, 0);
        for step in 0..steps {
            w.run(1).unwrap();
            collisions += w.drain_impacts().count();
            if w.contact_numbers() == (0, 0) {
                let (e, l, _) = spins(&w);
                assert!(
                    e <= last + 1e-12 * e0,
                    "mu_r {mu_r}, damping {damping_ratio}, step {step}: E_rot {e} after {last}"
                );
                assert!(
                    (l - l0).abs() <= 1e-12 * scale,
                    "mu_r {mu_r}, damping {damping_ratio}, step {step}: L {l} from {l0}"
                );
                last = e;
                samples += 1;
            }
        }
        assert!(
            collisions > 200 && samples > steps as usize / 2,
            "{collisions} {samples}"
        );
        assert!(
            last < 0.5 * e0,
            "mu_r {mu_r}: E_rot {last} of {e0}: nothing dissipated"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// 4. μ_r = 0 is no rolling resistance.
// ---------------------------------------------------------------------------------------------

#[test]
fn zero_mu_r_is_no_rolling_resistance_bit_for_bit() {
    let run = |r: RollingConfig| {
        let cfg = DemConfig {
            rolling: r,
            ..DemConfig::default()
        };
        let mut w = World::new(DemParams::new(&cfg, &scene(R, R)).unwrap());
        hex_bed(&mut w, R, 40, 4);
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        for v in w.velocities_mut() {
            *v = DVec2::new(rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2));
        }
        w.run(3000).unwrap();
        w.state()
    };
    let none = run(RollingConfig::None);
    assert_eq!(run(rolling(0.0, 0.5)), none);
    // The control: a small μ_r changes the run.
    assert_ne!(run(rolling(0.01, 0.0)), none);
}
