//! Law: sleeping (DESIGN section 3, "model no more than a scene needs"): a grain quiescent in
//! contact for `sleeping.time` (contact times t_c, following the stiffness) falls asleep and costs nothing; an impact wakes the grains it
//! loads; grains below the never-wake depth stay asleep; and sleeping does not change the
//! outcome of an impact measurably.
//! Source: DESIGN section 3; the design of sleeping in rigid-body engines (Erleben 2005, §6).
//! Tolerances: counts are exact. The rebound speed of a 1 m/s impact into a sleeping bed equals
//! that into the same awake bed within 5%: the woken neighbourhood responds as an awake bed, the
//! residual difference is the stiffness of the still-sleeping grains beyond it, which carry a
//! small part of the impact.

mod common;
use common::*;
use dem::{AdvanceMode, DemConfig, DemParams, DemScene, Grain, Motion, Partner, World};
use glam::DVec2;

const COLS: usize = 40;
const ROWS: usize = 10;

fn bed(sleeping: bool) -> World {
    let scene = DemScene {
        length: COLS as f64 * 2.0 * R,
        ..scene(R, R)
    };
    let cfg = DemConfig {
        sleeping: dem::SleepingConfig {
            enabled: sleeping,
            ..Default::default()
        },
        ..DemConfig::default()
    };
    let mut w = World::new(DemParams::new(&cfg, &scene).unwrap());
    hex_bed(&mut w, R, COLS, ROWS);
    w
}

fn top(w: &World) -> f64 {
    w.positions()
        .iter()
        .zip(w.radii())
        .map(|(p, r)| p.y + r)
        .fold(0.0, f64::max)
}

#[test]
fn a_quiet_bed_falls_asleep_and_then_costs_nothing() {
    let mut w = bed(true);
    let n = w.len();
    let mut rests = 0;
    // The quiescence time is a fraction of a millisecond; grains that freeze jolt their lightly
    // loaded neighbours (the top row holds its contacts with an overlap of only
    // m g/k_n = 1e-10 m), which restarts their clocks: 6 ms is enough for all.
    for _ in 0..60 {
        w.advance(1e-4, &[], AdvanceMode::BruteForce).unwrap();
        rests += w.drain_rests().filter(|r| r.fell_asleep).count();
    }
    assert_eq!(w.asleep_count(), n, "after 6 ms");
    assert_eq!(rests, n, "one rest event per grain");
    let rep = w.advance(1e-3, &[], AdvanceMode::MultiRate).unwrap();
    assert_eq!(
        (rep.particle_steps, rep.contact_active, rep.asleep),
        (0, 0, n)
    );
    assert!(rep.substeps > 0);
    assert!(w.motions().iter().all(|&m| m == Motion::Asleep));
}

/// Drops a grain at 1 m/s onto the top of a grain of the bed (all asleep, or all awake) and returns
/// its rebound speed and the bed after.
fn impact(sleeping: bool) -> (f64, World) {
    let mut w = bed(sleeping);
    if sleeping {
        for i in 0..w.len() {
            w.put_to_sleep(i);
        }
    } else {
        w.run(2000).unwrap(); // settle the contacts under gravity
    }
    let x = w.positions()[(ROWS - 1) * COLS + COLS / 2].x;
    let y = top(&w) + R + 1e-5;
    let k = w
        .add_grain(Grain::at_rest(DVec2::new(x, y), R).with_velocity(DVec2::new(0.0, -1.0)))
        .unwrap();
    let mut up = None;
    for _ in 0..100 {
        w.advance(1e-5, &[], AdvanceMode::BruteForce).unwrap();
        let v = w.velocities()[k];
        if v.y > 0.0 && w.contact_counts()[k] == 0 {
            up = Some(v.length());
            break;
        }
    }
    (up.expect("no rebound"), w)
}

#[test]
fn an_impact_wakes_the_bed_and_rebounds_as_from_an_awake_bed() {
    let (v_awake, _) = impact(false);
    let (v_sleep, w) = impact(true);
    assert!(
        (v_sleep - v_awake).abs() < 0.05 * v_awake,
        "rebound {v_sleep} (sleeping) vs {v_awake} (awake)"
    );
    let awake = (0..w.len() - 1).filter(|&i| !w.is_asleep(i)).count();
    assert!(awake >= 1, "the impact woke nothing");
}

#[test]
fn grains_below_the_never_wake_depth_stay_asleep() {
    let mut w = bed(true);
    for i in 0..w.len() {
        w.put_to_sleep(i);
    }
    let depth = top(&w) - 4.0 * 2.0 * R;
    w.set_never_wake_below(Some(depth));
    let x = w.positions()[(ROWS - 1) * COLS + COLS / 2].x;
    let k = w
        .add_grain(
            Grain::at_rest(DVec2::new(x, top(&w) + R + 1e-5), R)
                .with_velocity(DVec2::new(0.0, -3.0)),
        )
        .unwrap();
    let mut woken = 0;
    for _ in 0..50 {
        woken += w.advance(1e-5, &[], AdvanceMode::BruteForce).unwrap().woken;
    }
    assert!(woken > 0);
    for i in 0..k {
        if w.positions()[i].y < depth {
            assert!(
                w.is_asleep(i),
                "grain {i} at y = {} woke",
                w.positions()[i].y
            );
        }
    }
    // The impact was seen: an impact event with the bed at ~3 m/s.
    let hit = w.drain_impacts().find(|i| {
        i.grain.max(match i.partner {
            Partner::Grain(j) => j,
            _ => 0,
        }) == k
    });
    assert!(hit.is_some_and(|i| (i.normal_speed - 3.0).abs() < 0.05));
}

#[test]
fn grains_put_to_sleep_by_hand_are_not_integrated() {
    let mut w = bed(false);
    w.run(100).unwrap();
    for i in 0..w.len() {
        w.put_to_sleep(i);
    }
    let rep = w.run(100).unwrap();
    assert_eq!((rep.particle_steps, rep.contact_active), (0, 0));
    w.wake(0);
    let rep = w.run(10).unwrap();
    assert_eq!(rep.contact_active, 1);
}

/// The time at which a grain placed at rest on the floor comes to rest, with `k_n` and
/// `sleeping.time`, and the contact time of the scene's lightest pair.
fn rest_time(k_n: f64, time: dem::QuietTime) -> (f64, f64) {
    let cfg = DemConfig {
        k_n,
        sleeping: dem::SleepingConfig {
            time,
            ..Default::default()
        },
        ..DemConfig::default()
    };
    let params = DemParams::new(&cfg, &scene(R, R)).unwrap();
    let t_c = params.contact_time();
    let mut w = World::new(params);
    // Resting on the floor at its static overlap m g / k_n: quiescent from the first step.
    let y = R - mass(R) * 9.8 / k_n;
    w.add_grain(Grain::at_rest(DVec2::new(0.01, y), R)).unwrap();
    for _ in 0..400 {
        w.run(10).unwrap();
        if let Some(r) = w.drain_rests().next() {
            return (r.time, t_c);
        }
    }
    panic!("no rest within 4000 steps");
}

#[test]
fn the_quiescence_time_is_counted_in_contact_times_and_follows_the_stiffness() {
    // Tolerance: the rest is detected at the end of a step (t_c/10) and checked every 10 steps,
    // so the rest time is N t_c within one t_c.
    let n = 50.0;
    for k_n in [2000.0, 500.0] {
        let (t, t_c) = rest_time(k_n, dem::QuietTime::ContactTimes(n));
        assert!(
            (t / t_c - n).abs() <= 1.0 + 1e-9,
            "k_n = {k_n}: rest after {:.2} t_c, expected {n}",
            t / t_c
        );
    }
    // A time in seconds does not follow the stiffness.
    let (stiff, _) = rest_time(2000.0, dem::QuietTime::Seconds(2e-4));
    let (soft, _) = rest_time(500.0, dem::QuietTime::Seconds(2e-4));
    assert!(
        (stiff - 2e-4).abs() < 1e-5 && (soft - 2e-4).abs() < 1e-5,
        "{stiff} {soft}"
    );
}
