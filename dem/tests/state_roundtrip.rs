//! Law: a world restored from a saved state ([`World::state`] → JSON → [`World::from_state`])
//! continues exactly as the original: after any number of further `run`s or multi-rate
//! `advance`s with the same arguments, positions, velocities, spins, the whole state and every
//! event are equal bit for bit, on 1 or 2 threads, whichever thread count took the state.
//! Exercised: a settling polydisperse bed of 3 000 grains (three parallel chunks, neighbour-list
//! rebuilds, grains falling asleep mid-run), and a multi-rate run with impacts on a sleeping bed,
//! external forces on the airborne grains, free flight, woken and re-sleeping grains, a restore
//! taken in the middle of it; and a settling bed with rolling resistance, whose rolling springs
//! (grain–grain and floor) are part of the state (the control: a restore without them drifts).
//! Why it needs care: the force sums follow the neighbour list's order, so the restored world must
//! build the same list (see `dem::state`); the control case shows that a restore that lets the
//! list be rebuilt at another moment does drift, so the test can fail.
//! Source: the `aeolian run --resume` contract. Tolerance: bit-identical (`to_bits`, `==`).

mod common;
use common::*;
use dem::{
    AdvanceMode, ContactEnd, DemConfig, DemParams, DemScene, ElasticPlasticConfig, Grain, Impact,
    QuietTime, Rest, RollingConfig, SleepingConfig, World, WorldState,
};
use glam::DVec2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

/// Through JSON, as a checkpoint file would be.
fn round_trip(state: &WorldState) -> WorldState {
    let text = serde_json::to_string(state).unwrap();
    let back: WorldState = serde_json::from_str(&text).unwrap();
    assert_eq!(&back, state, "the JSON round trip is exact");
    back
}

fn bits(w: &World) -> Vec<u64> {
    let mut b = Vec::new();
    for i in 0..w.len() {
        let (p, v) = (w.positions()[i], w.velocities()[i]);
        b.extend(
            [
                p.x,
                p.y,
                v.x,
                v.y,
                w.angular_velocities()[i],
                w.rotations()[i],
            ]
            .map(f64::to_bits),
        );
    }
    b
}

type Events = (Vec<Impact>, Vec<ContactEnd>, Vec<Rest>);

fn drain(w: &mut World) -> Events {
    (
        w.drain_impacts().collect(),
        w.drain_contact_ends().collect(),
        w.drain_rests().collect(),
    )
}

// ---------------------------------------------------------------------------------------------
// 1. Brute-force `run`: a loose polydisperse bed settling under gravity, sleeping on.
// ---------------------------------------------------------------------------------------------

fn settling_params() -> DemParams {
    let cfg = DemConfig {
        // Thresholds high enough that grains fall asleep within the test.
        sleeping: SleepingConfig {
            enabled: true,
            speed: 2e-2,
            time: QuietTime::Seconds(2e-4),
            wake_speed: 5e-2,
        },
        // The scenarios are timed in steps (the bed still lively at the snapshot, asleep in part
        // by the end) at the step they were written for.
        steps_per_contact: 20.0,
        ..DemConfig::default()
    };
    DemParams::new(&cfg, &scene(R, R)).unwrap()
}

fn settling_bed(params: &DemParams) -> World {
    let mut w = World::new(params.clone());
    // A hexagonal bed of 200 x 15 grains, stirred: the agitation decays through damped
    // collisions and the grains that calm down first fall asleep.
    hex_bed(&mut w, R, 200, 15);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for v in w.velocities_mut() {
        *v = DVec2::new(rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3));
    }
    w
}

/// Steps before the snapshot (the bed is still lively: contacts open and close, grains change
/// cells), and the call pattern both worlds follow after it (grains fall asleep meanwhile).
const SNAPSHOT_AT: u64 = 300;
const RUNS: [u64; 3] = [200, 350, 1450];

#[test]
fn a_restored_settling_bed_continues_bit_identically() {
    let params = settling_params();
    for (threads_orig, threads_restored) in [(1, 2), (2, 1), (2, 2)] {
        let (snapshot, reference, events, asleep) = pool(threads_orig).install(|| {
            let mut w = settling_bed(&params);
            let rep = w.run(SNAPSHOT_AT).unwrap();
            assert!(rep.rebuilds >= 2, "{rep:?}");
            let snapshot = round_trip(&w.state());
            let mut events = Vec::new();
            for steps in RUNS {
                w.run(steps).unwrap();
                events.push(drain(&mut w));
            }
            (snapshot, w.state(), events, w.asleep_count())
        });
        // The scenario exercises sleeping mid-run and contacts across chunks.
        assert!(
            asleep > 0 && asleep < reference.grains.len(),
            "asleep {asleep}"
        );
        assert!(
            snapshot.contacts.len() > 2000,
            "{}",
            snapshot.contacts.len()
        );
        pool(threads_restored).install(|| {
            let mut w = World::from_state(params.clone(), snapshot.clone()).unwrap();
            for (k, steps) in RUNS.into_iter().enumerate() {
                w.run(steps).unwrap();
                assert!(drain(&mut w) == events[k], "events of run {k}");
            }
            let state = w.state();
            assert!(
                state == reference,
                "{threads_orig} -> {threads_restored} threads"
            );
            let orig = World::from_state(params.clone(), reference.clone()).unwrap();
            assert_eq!(bits(&w), bits(&orig));
        });
    }
}

#[test]
fn a_restore_that_rebuilds_the_list_elsewhere_drifts() {
    // The control: the same snapshot without its neighbour list is restored with a list built
    // from the current positions, so the force sums run in another order. Rounding then grows
    // (granular flow is chaotic) and the bits differ: what the saved list prevents.
    let params = settling_params();
    let mut w = settling_bed(&params);
    w.run(SNAPSHOT_AT).unwrap();
    let mut snapshot = w.state();
    snapshot.list = None;
    snapshot.rebuild_pending = true;
    let mut other = World::from_state(params, snapshot).unwrap();
    for steps in RUNS {
        w.run(steps).unwrap();
        other.run(steps).unwrap();
    }
    assert_ne!(bits(&w), bits(&other));
}

// ---------------------------------------------------------------------------------------------
// 2. Multi-rate `advance`: impacts on a sleeping bed, external forces, free flight.
// ---------------------------------------------------------------------------------------------

const COLS: usize = 120;
const DT1: f64 = 1e-4;

fn splash_params() -> DemParams {
    let scene = DemScene {
        length: COLS as f64 * 2.0 * R,
        ..scene(R, R)
    };
    let cfg = DemConfig {
        sleeping: SleepingConfig {
            enabled: true,
            speed: 1e-2,
            time: QuietTime::Seconds(1e-3),
            wake_speed: 5e-2,
        },
        ..DemConfig::default()
    };
    DemParams::new(&cfg, &scene).unwrap()
}

/// A sleeping hexagonal bed (8 rows, the lower 4 never wake) and 8 grains fired at it.
fn splash_world(params: &DemParams) -> World {
    let mut w = World::new(params.clone());
    hex_bed(&mut w, R, COLS, 8);
    for i in 0..w.len() {
        w.put_to_sleep(i);
    }
    w.set_never_wake_below(Some(R + 3.5 * R * 3.0_f64.sqrt()));
    let top = R + 7.0 * R * 3.0_f64.sqrt() + R;
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let length = params.scene().length;
    for k in 0..8 {
        let x = (k as f64 + rng.random_range(0.2..0.8)) * length / 8.0;
        let speed = rng.random_range(1.0..3.0);
        let angle = rng.random_range(10.0_f64..30.0).to_radians();
        w.add_grain(
            Grain::at_rest(DVec2::new(x, top + rng.random_range(1e-3..3e-3)), R)
                .with_velocity(speed * DVec2::new(angle.cos(), -angle.sin())),
        )
        .unwrap();
    }
    w
}

/// One flight step of a toy driver: a drag-like force towards a 2 m/s wind on every awake grain
/// without contact, the DEM advance, then explicit ballistic flight of the free grains.
fn flight_step(w: &mut World, force: &mut Vec<DVec2>) -> dem::AdvanceReport {
    let n = w.len();
    force.clear();
    force.resize(n, DVec2::ZERO);
    for i in 0..n {
        if !w.is_asleep(i) && w.contact_counts()[i] == 0 {
            let m = w.masses()[i];
            force[i] = m / 0.05 * (DVec2::new(2.0, 0.0) - w.velocities()[i]);
        }
    }
    let rep = w.advance(DT1, force, AdvanceMode::MultiRate).unwrap();
    let g = w.params().gravity();
    for i in w.free_grains().to_vec() {
        let i = i as usize;
        let (p, v, m) = (w.positions()[i], w.velocities()[i], w.masses()[i]);
        let a = g + force[i] / m;
        w.set_free_grain(i, p + v * DT1 + 0.5 * a * DT1 * DT1, v + a * DT1)
            .unwrap();
    }
    rep
}

#[test]
fn a_restore_in_the_middle_of_a_multirate_run_continues_bit_identically() {
    let params = splash_params();
    const BEFORE: usize = 60;
    const AFTER: usize = 140;
    for (threads_orig, threads_restored) in [(1, 2), (2, 1)] {
        let (snapshot, history, totals) = pool(threads_orig).install(|| {
            let mut w = splash_world(&params);
            let mut force = Vec::new();
            let mut totals = dem::AdvanceReport::default();
            let tally = |r: &dem::AdvanceReport, t: &mut dem::AdvanceReport| {
                t.impacts += r.impacts;
                t.woken += r.woken;
                t.fell_asleep += r.fell_asleep;
                t.free = t.free.max(r.free);
            };
            for _ in 0..BEFORE {
                let r = flight_step(&mut w, &mut force);
                tally(&r, &mut totals);
            }
            // Not drained: pending events are part of the state.
            let snapshot = round_trip(&w.state());
            let mut history = Vec::new();
            for _ in 0..AFTER {
                let r = flight_step(&mut w, &mut force);
                tally(&r, &mut totals);
                history.push((bits(&w), drain(&mut w), r));
            }
            (snapshot, history, totals)
        });
        // What the run went through: impacts, free flight, woken bed grains and grains that fell
        // asleep again.
        assert!(
            totals.impacts > 20 && totals.free > 0 && totals.woken > 10 && totals.fell_asleep > 0,
            "{totals:?}"
        );
        pool(threads_restored).install(|| {
            let mut w = World::from_state(params.clone(), snapshot.clone()).unwrap();
            let mut force = Vec::new();
            for (k, (b, events, report)) in history.iter().enumerate() {
                let r = flight_step(&mut w, &mut force);
                assert!(
                    bits(&w) == *b,
                    "flight step {k} after the restore: positions differ"
                );
                assert!(drain(&mut w) == *events, "flight step {k}: events differ");
                assert_eq!(r, *report, "flight step {k}: report differs");
            }
        });
    }
}

// ---------------------------------------------------------------------------------------------
// 3. Rolling resistance: the rolling springs are saved with the tangential history.
// ---------------------------------------------------------------------------------------------

fn rolling_params() -> DemParams {
    let cfg = DemConfig {
        rolling: RollingConfig::ElasticPlastic(ElasticPlasticConfig {
            mu_r: 0.2,
            damping_ratio: 0.3,
        }),
        ..settling_params().config().clone()
    };
    DemParams::new(&cfg, &scene(R, R)).unwrap()
}

/// A hexagonal bed of 200 x 4 grains, settled on the floor for 1000 steps, then set spinning at
/// random (the spins load the rolling springs of every contact, on the floor too).
fn rolling_bed(params: &DemParams) -> World {
    let mut w = World::new(params.clone());
    hex_bed(&mut w, R, 200, 4);
    w.run(1000).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for o in w.angular_velocities_mut() {
        *o = rng.random_range(-300.0..300.0);
    }
    w
}

#[test]
fn a_restored_bed_with_rolling_resistance_continues_bit_identically() {
    let params = rolling_params();
    let mut w = rolling_bed(&params);
    w.run(SNAPSHOT_AT).unwrap();
    let snapshot = round_trip(&w.state());
    // Loaded rolling springs on grain pairs and on the floor.
    let loaded = snapshot
        .contacts
        .iter()
        .filter(|c| c.rolling != 0.0)
        .count();
    let on_floor = snapshot
        .grains
        .iter()
        .filter(|g| g.wall_rolling != 0.0)
        .count();
    assert!(
        loaded > 100 && on_floor > 50,
        "{loaded} loaded pair springs, {on_floor} on the floor"
    );
    let mut events = Vec::new();
    for steps in RUNS {
        w.run(steps).unwrap();
        events.push(drain(&mut w));
    }
    assert!(
        w.asleep_count() > 0,
        "some grains fall asleep with their springs"
    );
    let mut back = World::from_state(params.clone(), snapshot.clone()).unwrap();
    for (k, steps) in RUNS.into_iter().enumerate() {
        back.run(steps).unwrap();
        assert!(drain(&mut back) == events[k], "events of run {k}");
    }
    assert!(back.state() == w.state());
    assert_eq!(bits(&back), bits(&w));
    // The control: the same snapshot without its rolling springs drifts.
    let mut forgetful = snapshot;
    for c in &mut forgetful.contacts {
        c.rolling = 0.0;
    }
    for g in &mut forgetful.grains {
        g.wall_rolling = 0.0;
    }
    let mut other = World::from_state(params, forgetful).unwrap();
    for steps in RUNS {
        other.run(steps).unwrap();
    }
    assert_ne!(bits(&other), bits(&w));
}

#[test]
fn a_state_written_before_rolling_resistance_reads_back() {
    // A self-describing state without the rolling fields (as the first build wrote it) reads with
    // zero rolling springs, which is what it had.
    let params = settling_params();
    let mut w = settling_bed(&params);
    w.run(50).unwrap();
    let state = w.state();
    let mut json: serde_json::Value = serde_json::to_value(&state).unwrap();
    for g in json["grains"].as_array_mut().unwrap() {
        assert!(g.as_object_mut().unwrap().remove("wall_rolling").is_some());
    }
    for c in json["contacts"].as_array_mut().unwrap() {
        assert!(c.as_object_mut().unwrap().remove("rolling").is_some());
    }
    let old: WorldState = serde_json::from_value(json).unwrap();
    assert_eq!(old, state);
}
