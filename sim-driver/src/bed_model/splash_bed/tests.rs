//! Unit tests of the splash bed: impacts, ejecta, rests, mid-air collisions, checkpoints.
use super::*;

/// A splash bed without gravity, its surface far below (no grain reaches it), with `midair`.
fn bed_in_the_air(midair: Option<MidAir>, length: f64) -> SplashBed {
    let function = splash::KokRenno::new(
        splash::KokRennoParams::kok_renno_2009(),
        vec![1.25e-4],
        9.81,
        "kok-renno-2009",
    );
    SplashBed::new(SplashSetup {
        function: Arc::new(function),
        identity: "test".into(),
        surface: -1.0,
        length,
        density: 2650.0,
        gravity: DVec2::ZERO,
        seed: 1,
        bed_radii: vec![1.25e-4],
        midair,
    })
}

fn energy(bed: &SplashBed) -> f64 {
    (0..bed.len())
        .map(|i| 0.5 * bed.masses[i] * bed.velocities[i].length_squared())
        .sum()
}

fn momentum(bed: &SplashBed) -> DVec2 {
    (0..bed.len())
        .map(|i| bed.masses[i] * bed.velocities[i])
        .sum()
}

#[test]
fn meeting_time_is_when_the_gap_closes_while_approaching() {
    // 1 mm apart centre to centre, reach 0.5 mm, closing at 2 m/s: 0.25 ms.
    let d = DVec2::new(1e-3, 0.0);
    let t = meeting_time(d, DVec2::new(-2.0, 0.0), 5e-4, 1e-3).unwrap();
    assert!((t - 2.5e-4).abs() < 1e-18, "{t}");
    assert_eq!(meeting_time(d, DVec2::new(-2.0, 0.0), 5e-4, 2e-4), None);
    assert_eq!(
        meeting_time(d, DVec2::new(2.0, 0.0), 5e-4, 1.0),
        None,
        "receding"
    );
    // Passing 1 mm apart sideways never closes to 0.5 mm.
    let w = DVec2::new(-2.0, 0.0);
    assert_eq!(meeting_time(DVec2::new(1e-3, 1e-3), w, 5e-4, 1.0), None);
    // Already overlapping (placed so): they pass until apart.
    assert_eq!(meeting_time(DVec2::new(4e-4, 0.0), w, 5e-4, 1.0), None);
}

#[test]
fn a_head_on_collision_of_equal_grains_reverses_the_relative_velocity_by_e() {
    let e = 0.9;
    let law = MidAir {
        restitution: e,
        friction: 0.5,
    };
    let mut bed = bed_in_the_air(Some(law), 0.1);
    let r = 1.25e-4;
    // 0.3 mm gap at 2 m/s relative: they meet 0.15 ms into a 0.2 ms step.
    bed.add_grain(DVec2::new(0.05, 0.0), r, DVec2::new(1.0, 0.0))
        .unwrap();
    bed.add_grain(
        DVec2::new(0.05 + 2.0 * r + 3e-4, 0.0),
        r,
        DVec2::new(-1.0, 0.0),
    )
    .unwrap();
    let p0 = momentum(&bed);
    bed.advance(2e-4, &[DVec2::ZERO; 2], Stepping::MultiRate)
        .unwrap();
    let (va, vb) = (bed.velocities[0], bed.velocities[1]);
    assert!(
        (va.x - (-e)).abs() < 1e-12 && (vb.x - e).abs() < 1e-12,
        "{va} {vb}"
    );
    assert!((momentum(&bed) - p0).length() < 1e-22);
    // At the contact 0.15 ms in, then apart at their new speeds for 0.05 ms.
    let gap = bed.positions[1].x - bed.positions[0].x - 2.0 * r;
    assert!((gap - 2.0 * e * 5e-5).abs() < 1e-12, "{gap}");
    let events = bed.drain_events();
    assert_eq!(events.begins.len(), 1);
    let b = events.begins[0];
    assert_eq!((b.grain, b.partner), (0, Touched::Grain(1)));
    assert!((b.normal_speed - 2.0).abs() < 1e-12 && (b.time - 1.5e-4).abs() < 1e-15);
    assert!(bed.was_stepped(0) && bed.was_stepped(1) && bed.free_grains().is_empty());
}

#[test]
fn grains_meet_across_the_periodic_end_and_pass_through_without_midair() {
    let r = 1.25e-4;
    for midair in [
        Some(MidAir {
            restitution: 1.0,
            friction: 0.0,
        }),
        None,
    ] {
        let length = 0.01;
        let mut bed = bed_in_the_air(midair, length);
        bed.add_grain(DVec2::new(length - 2e-4, 0.0), r, DVec2::new(1.0, 0.0))
            .unwrap();
        bed.add_grain(DVec2::new(2e-4, 0.0), r, DVec2::new(-1.0, 0.0))
            .unwrap();
        bed.add_grain(DVec2::new(0.005, 0.0), r, DVec2::new(0.0, 1.0))
            .unwrap();
        bed.advance(1e-4, &[DVec2::ZERO; 3], Stepping::MultiRate)
            .unwrap();
        let begins = bed.drain_events().begins;
        if midair.is_some() {
            assert_eq!(begins.len(), 1, "{begins:?}");
            assert!((bed.velocities[0].x + 1.0).abs() < 1e-12);
            assert!((bed.velocities[1].x - 1.0).abs() < 1e-12);
        } else {
            assert!(begins.is_empty());
            assert_eq!(bed.free_grains(), &[0, 1, 2]);
        }
        // The third grain, far from both, is left to the run's flight integrator.
        assert!(!bed.was_stepped(2));
    }
}

#[test]
fn collisions_conserve_momentum_and_never_make_energy() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    use rand::RngExt;
    for case in 0..2000 {
        let law = MidAir {
            restitution: rng.random_range(0.05..=1.0),
            friction: rng.random_range(0.0..2.0),
        };
        let angle = rng.random_range(0.0..std::f64::consts::TAU);
        let n = DVec2::new(angle.cos(), angle.sin());
        let w = DVec2::new(rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0));
        let (ra, rb) = (rng.random_range(5e-5..3e-4), rng.random_range(5e-5..3e-4));
        let (ma, mb) = (sphere_mass(ra, 2650.0), sphere_mass(rb, 2650.0));
        // Spins up to twice rolling at 5 m/s.
        let (wa, wb) = (
            rng.random_range(-1e4..1e4) * 1e-4 / ra,
            rng.random_range(-1e4..1e4) * 1e-4 / rb,
        );
        let m_eff = ma * mb / (ma + mb);
        let (va, vb) = (DVec2::ZERO, w);
        let j = collision_impulse(n, w, wa * ra + wb * rb, m_eff, law);
        let (ua, ub) = (va + j / ma, vb - j / mb);
        let (dwa, dwb) = spin_kicks(n, j, (ra, ma), (rb, mb));
        let (wa1, wb1) = (wa + dwa, wb + dwb);
        let rot = |m: f64, r: f64, w: f64| 0.5 * 0.4 * m * r * r * w * w;
        let before = 0.5 * (ma * va.length_squared() + mb * vb.length_squared())
            + rot(ma, ra, wa)
            + rot(mb, rb, wb);
        let after = 0.5 * (ma * ua.length_squared() + mb * ub.length_squared())
            + rot(ma, ra, wa1)
            + rot(mb, rb, wb1);
        assert!(
            after <= before * (1.0 + 1e-12),
            "case {case}: {before} -> {after}"
        );
        assert!((ma * ua + mb * ub - (ma * va + mb * vb)).length() <= 1e-12 * mb * w.length());
        // Angular momentum about the contact point is conserved: each grain's spin plus its
        // centre's moment about it.
        let (xa, xb, c) = (DVec2::ZERO, (ra + rb) * n, ra * n);
        let cross = |a: DVec2, b: DVec2| a.x * b.y - a.y * b.x;
        let l = |wa: f64, wb: f64, ua: DVec2, ub: DVec2| {
            0.4 * ma * ra * ra * wa
                + 0.4 * mb * rb * rb * wb
                + ma * cross(xa - c, ua)
                + mb * cross(xb - c, ub)
        };
        let (l0, l1) = (l(wa, wb, va, vb), l(wa1, wb1, ua, ub));
        assert!(
            (l1 - l0).abs() <= 1e-9 * (ma * 5.0 * ra).max(l0.abs()),
            "case {case}: {l0} -> {l1}"
        );
        if w.dot(n) >= 0.0 {
            assert_eq!(j, DVec2::ZERO, "receding grains do not collide");
        } else {
            // The normal relative velocity is reversed and scaled by e.
            let (vn0, vn1) = ((vb - va).dot(n), (ub - ua).dot(n));
            assert!(
                (vn1 + law.restitution * vn0).abs() < 1e-9 * w.length(),
                "case {case}"
            );
        }
    }
}

#[test]
fn a_collision_with_enough_friction_stops_the_surfaces_sliding_whatever_the_spins() {
    // Two equal grains, a moving up past b with b spinning: with μ large the tangential impulse
    // is the sticking one, and the two surfaces leave the contact with the same velocity.
    let law = MidAir {
        restitution: 0.9,
        friction: 10.0,
    };
    let r = 1.25e-4;
    let m = sphere_mass(r, 2650.0);
    let n = DVec2::new(1.0, 0.0);
    let t = DVec2::new(-n.y, n.x);
    for (wa, wb) in [(0.0, 0.0), (3000.0, 0.0), (0.0, -8000.0), (-5000.0, 4000.0)] {
        let (va, vb) = (DVec2::new(1.0, 0.5), DVec2::new(-0.5, -0.2));
        let j = collision_impulse(n, vb - va, wa * r + wb * r, 0.5 * m, law);
        let (ua, ub) = (va + j / m, vb - j / m);
        let (dwa, dwb) = spin_kicks(n, j, (r, m), (r, m));
        // Surface velocities at the contact point: a's at +r n, b's at −r n.
        let sa = ua + (wa + dwa) * r * t;
        let sb = ub - (wb + dwb) * r * t;
        let slide = (sa - sb).dot(t);
        assert!(slide.abs() < 1e-12, "spins {wa}, {wb}: slide {slide}");
    }
    // Without friction the spins are untouched.
    let j = collision_impulse(
        n,
        DVec2::new(-1.0, 0.3),
        0.2,
        0.5 * m,
        MidAir {
            restitution: 0.9,
            friction: 0.0,
        },
    );
    assert_eq!(spin_kicks(n, j, (r, m), (r, m)), (0.0, 0.0));
}

#[test]
fn a_crowd_of_grains_loses_energy_and_keeps_its_momentum() {
    let mut bed = bed_in_the_air(
        Some(MidAir {
            restitution: 0.9,
            friction: 0.5,
        }),
        0.005,
    );
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    use rand::RngExt;
    for k in 0..40 {
        let x = DVec2::new((k % 10) as f64 * 5e-4, (k / 10) as f64 * 5e-4);
        let v = DVec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        bed.add_grain(x, rng.random_range(1e-4..1.5e-4), v).unwrap();
    }
    let (p0, e0) = (momentum(&bed), energy(&bed));
    let mut collisions = 0;
    for _ in 0..200 {
        bed.advance(1e-4, &[DVec2::ZERO; 40], Stepping::MultiRate)
            .unwrap();
        collisions += bed.drain_events().begins.len();
        // The run flies the free grains; here, straight lines.
        for &i in &bed.free.clone() {
            let i = i as usize;
            let x = bed.positions[i] + bed.velocities[i] * 1e-4;
            bed.set_free_grain(i, x, bed.velocities[i]).unwrap();
        }
    }
    assert!(collisions > 50, "{collisions} collisions");
    assert!((momentum(&bed) - p0).length() < 1e-12 * p0.length().max(1e-9));
    assert!(energy(&bed) < e0, "{} >= {e0}", energy(&bed));
}

#[test]
fn the_crossing_is_the_first_downward_one_within_the_step() {
    // Falling from 1 mm at 1 m/s under gravity: t from ½ g t² + v t = h.
    let (h, v, g) = (1e-3, -1.0, -9.8);
    let t = crossing(h, v, g, 0.0, 1.0).unwrap();
    assert!((h + v * t + 0.5 * g * t * t).abs() < 1e-15);
    assert!(crossing(h, v, g, 0.0, 0.5 * t).is_none());
    // Rising, it comes down later: the downward root.
    let t = crossing(h, 1.0, g, 0.0, 1.0).unwrap();
    assert!(t > 2.0 / 9.8);
    // At the floor moving down: now; moving up: not this step.
    assert_eq!(crossing(0.0, -1.0, g, 0.0, 1e-4), Some(0.0));
    assert_eq!(crossing(-1e-9, 1.0, g, 0.0, 1e-4), None);
    // No gravity, moving up: never.
    assert_eq!(crossing(h, 1.0, 0.0, 0.0, 1.0), None);
}

/// A splash function that records the spin of each impact it is given and returns a rebound
/// and one ejectum with fixed spins (impact frame).
struct SpinProbe {
    seen: std::sync::Mutex<Vec<f64>>,
}

impl SplashFunction for SpinProbe {
    fn splash(&self, impact: &Impact, _rng: &mut ChaCha8Rng) -> splash::Outcome {
        self.seen.lock().unwrap().push(impact.spin);
        splash::Outcome {
            rebound: Some(DVec2::new(0.3, 0.5)),
            rebound_spin: 500.0,
            ejecta: vec![splash::Ejectum {
                radius: 1.25e-4,
                velocity: DVec2::new(0.1, 0.3),
                dx: 3e-4,
                spin: -200.0,
            }],
            contacts: Vec::new(),
            coverage: Coverage::Inside,
        }
    }

    fn name(&self) -> &'static str {
        "spin-probe"
    }
}

#[test]
fn a_grain_carries_its_spin_into_the_impact_and_out_of_it_mirrored_for_either_direction() {
    let probe = Arc::new(SpinProbe {
        seen: std::sync::Mutex::new(Vec::new()),
    });
    let mut bed = SplashBed::new(SplashSetup {
        function: probe.clone(),
        identity: "probe".into(),
        surface: 0.0,
        length: 0.05,
        density: 2650.0,
        gravity: DVec2::ZERO,
        seed: 1,
        bed_radii: vec![1.25e-4],
        midair: None,
    });
    let r = 1.25e-4;
    // Two grains just above the surface coming down, one moving +x and one −x, both spinning
    // counter-clockwise at 1000 rad/s: for the −x grain that is, mirrored, −1000 (it rolls the
    // way it moves, as the +x grain spinning clockwise would).
    let a = bed
        .add_grain(DVec2::new(0.01, r + 1e-5), r, DVec2::new(1.0, -0.5))
        .unwrap();
    let b = bed
        .add_grain(DVec2::new(0.03, r + 1e-5), r, DVec2::new(-1.0, -0.5))
        .unwrap();
    bed.spins[a] = 1000.0;
    bed.spins[b] = 1000.0;
    bed.advance(1e-4, &[DVec2::ZERO; 2], Stepping::MultiRate)
        .unwrap();
    assert_eq!(*probe.seen.lock().unwrap(), vec![1000.0, -1000.0]);
    // The rebound's spin, mirrored back; the ejecta's too (pushed after the two grains).
    assert_eq!((bed.spins[a], bed.spins[b]), (500.0, -500.0));
    assert_eq!(bed.len(), 4);
    assert_eq!((bed.spins[2], bed.spins[3]), (-200.0, 200.0));
    // Saved and restored with the state.
    let BedState::Splash(state) = bed.state() else {
        panic!("a splash bed saves a splash state")
    };
    assert_eq!(state.spins, vec![500.0, -500.0, -200.0, 200.0]);
    let setup = bed.setup.clone();
    let restored = SplashBed::from_state(setup.clone(), state.clone()).unwrap();
    assert_eq!(restored.spins, bed.spins);
    // A state whose spins do not match its grains is refused.
    let mut broken = state;
    broken.spins.pop();
    assert!(SplashBed::from_state(setup, broken).is_err());
    // A grain put to rest has no spin.
    bed.rest(a, bed.positions[a]);
    assert_eq!(bed.spins[a], 0.0);
}
