//! `dem_step`: contact steps of the 10 000-grain settled bed of the LAMMPS bed-10k benchmark
//! (`../shared/anchors/lammps-bed10k/bed10k_settled.data`, the exact LAMMPS law: k_n = 1000 N/m,
//! γ_n = 20 360.88 1/s, μ = 0.5, dt = 5e-7 s), 100 steps per iteration, for each broad phase,
//! sleeping off (every grain integrated) and on (the bed put to sleep after the warm-up: the cost
//! of a step with nothing to do), on 1 and 2 threads. Measures the step only: the world is built and warmed up (1 000
//! steps, as LAMMPS's `in.bench`) outside the timed closure, and the neighbour list is not rebuilt
//! in the timed steps (the bed moves far less than half a skin), as in LAMMPS's timed window.
//! `dem_broad_phase/10k` times one neighbour search of the same bed by each broad phase (what a
//! rebuild costs): from scratch, incrementally after every grain moved, and with the bed asleep
//! and only the 100 top grains awake (the rebuilds of a saltation run).
//! `dem_coupled/5cm` times what the coupled run asks of the DEM on the 5 cm strip (issue 13, item
//! 4): the scene's settled bed asleep, its top 300 grains awake and ringing, a few grains
//! impacting at 1–3 m/s, and `FLIGHT_STEPS` flight steps of `World::advance` with a toy driver
//! (a drag-like force, ballistic flight of the free grains), so the active set changes between
//! flight steps (grains wake, fall asleep, land and lift off) as in a run; at the default
//! stiffness and at `dem.k_n = 200`, `dem.min_steps_per_contact = 10`, on 1 and 2 threads.
//! Particle-steps/s = 10 000 × 100 / (time per iteration). The data file is read with a minimal
//! private parser (the scene reader lives in `sim-driver`); `AEOLIAN_BED10K` overrides its path.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use dem::{
    BroadPhase, BroadPhaseKind, BvhBroadPhase, CellGrid, DemConfig, DemParams, DemScene, Grain,
    PairQuery, Role, World,
};
use glam::DVec2;
use std::hint::black_box;

/// Diameter, density, position, velocity, spin of one atom.
type Atom = (f64, f64, DVec2, DVec2, f64);

/// The period and every atom of a LAMMPS `atom_style sphere` data file (the project's reader,
/// `lammps_data`), in file order (the reader sorts by id; the bench keeps the memory
/// layout LAMMPS's own file gives the grains).
fn read_bed() -> (f64, Vec<Atom>) {
    let path = std::env::var("AEOLIAN_BED10K").unwrap_or_else(|_| {
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../shared/anchors/lammps-bed10k/bed10k_settled.data"
        )
        .into()
    });
    let data =
        lammps_data::read(std::path::Path::new(&path)).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut in_file_order: Vec<_> = data.atoms.iter().collect();
    in_file_order.sort_by_key(|a| a.line);
    let atoms = in_file_order
        .into_iter()
        .map(|a| {
            (
                a.diameter,
                a.density,
                DVec2::new(a.position[0], a.position[1]),
                DVec2::new(a.velocity[0], a.velocity[1]),
                a.angular_velocity[2],
            )
        })
        .collect();
    (data.period(), atoms)
}

fn bed_world(bp: BroadPhaseKind, sleeping: bool) -> World {
    let (length, atoms) = read_bed();
    let r_min = atoms
        .iter()
        .map(|a| 0.5 * a.0)
        .fold(f64::INFINITY, f64::min);
    let r_max = atoms.iter().map(|a| 0.5 * a.0).fold(0.0, f64::max);
    let mean_d = atoms.iter().map(|a| a.0).sum::<f64>() / atoms.len() as f64;
    let rho = atoms.iter().map(|a| a.1).fold(f64::INFINITY, f64::min);
    let scene = DemScene {
        length,
        density: rho,
        r_min,
        r_max,
        mean_diameter: mean_d,
    };
    let mut cfg = DemConfig::lammps_bed10k();
    cfg.broad_phase = bp;
    cfg.sleeping.enabled = sleeping;
    let mut w = World::new(DemParams::new(&cfg, &scene).expect("bench parameters"));
    for &(d, rho, p, v, om) in &atoms {
        w.add_grain(Grain {
            position: p,
            velocity: v,
            angular_velocity: om,
            radius: 0.5 * d,
            density: Some(rho),
        })
        .expect("grain");
    }
    w.run(1000).expect("warm-up");
    if sleeping {
        // The settled bed, asleep (it falls asleep by itself within ~50 ms, see the bed10k
        // example; here the setup is kept short).
        for i in 0..w.len() {
            w.put_to_sleep(i);
        }
        w.run(10).expect("asleep");
    }
    w
}

fn dem_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("dem_step/10k");
    g.sample_size(10)
        .warm_up_time(std::time::Duration::from_secs(1))
        .measurement_time(std::time::Duration::from_secs(3));
    g.throughput(Throughput::Elements(10_000 * 100));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        for (bp, name) in [(BroadPhaseKind::Grid, "grid"), (BroadPhaseKind::Bvh, "bvh")] {
            for sleeping in [false, true] {
                let mut w = pool.install(|| bed_world(bp, sleeping));
                let id = format!(
                    "{name}/{}/t{threads}",
                    if sleeping { "asleep" } else { "awake" }
                );
                g.bench_function(id, |b| {
                    b.iter(|| pool.install(|| black_box(w.run(100).unwrap())))
                });
            }
        }
    }
    g.finish();
}

fn dem_broad_phase(c: &mut Criterion) {
    let (length, atoms) = read_bed();
    let positions: Vec<DVec2> = atoms.iter().map(|a| a.2).collect();
    let skin = 2.5e-5;
    let extents: Vec<f64> = atoms.iter().map(|a| 0.5 * a.0 + 0.5 * skin).collect();
    let roles = vec![Role::Query; atoms.len()];
    let queries: Vec<u32> = (0..atoms.len() as u32).collect();
    let max_extent = extents.iter().cloned().fold(0.0, f64::max);
    let cell = 2.0 * atoms.iter().map(|a| 0.5 * a.0).fold(0.0, f64::max) + skin;
    let mut g = c.benchmark_group("dem_broad_phase/10k");
    g.sample_size(10)
        .warm_up_time(std::time::Duration::from_secs(1))
        .measurement_time(std::time::Duration::from_secs(3));
    let q = PairQuery {
        length,
        positions: &positions,
        extents: &extents,
        roles: &roles,
        queries: &queries,
        max_extent,
        moved: None,
    };
    let mut out = Vec::new();
    g.bench_function("grid/scratch", |b| {
        b.iter(|| CellGrid::new(length, cell).find_pairs(&q, &mut out))
    });
    g.bench_function("bvh/scratch", |b| {
        b.iter(|| BvhBroadPhase::new().find_pairs(&q, &mut out))
    });
    // Incremental: every grain moved (by less than a cell), the structure kept.
    let mut grid = CellGrid::new(length, cell);
    let mut bvh = BvhBroadPhase::new();
    grid.find_pairs(&q, &mut out);
    bvh.find_pairs(&q, &mut out);
    let moved = queries.clone();
    let q2 = PairQuery {
        moved: Some(&moved),
        ..q
    };
    g.bench_function("grid/update", |b| b.iter(|| grid.find_pairs(&q2, &mut out)));
    g.bench_function("bvh/update", |b| b.iter(|| bvh.find_pairs(&q2, &mut out)));
    // Saltation-like: the bed asleep (targets), the 100 highest grains awake and moving: the
    // rebuild a splash causes every few contact steps.
    let mut order: Vec<u32> = (0..atoms.len() as u32).collect();
    order.sort_by(|&a, &b| positions[b as usize].y.total_cmp(&positions[a as usize].y));
    let mut awake: Vec<u32> = order[..100].to_vec();
    awake.sort_unstable();
    let mut sparse_roles = vec![Role::Target; atoms.len()];
    for &i in &awake {
        sparse_roles[i as usize] = Role::Query;
    }
    let q3 = PairQuery {
        roles: &sparse_roles,
        queries: &awake,
        moved: Some(&awake),
        ..q
    };
    let mut grid = CellGrid::new(length, cell);
    let mut bvh = BvhBroadPhase::new();
    grid.find_pairs(&q3, &mut out);
    bvh.find_pairs(&q3, &mut out);
    g.bench_function("grid/100-awake", |b| {
        b.iter(|| grid.find_pairs(&q3, &mut out))
    });
    g.bench_function("bvh/100-awake", |b| {
        b.iter(|| bvh.find_pairs(&q3, &mut out))
    });
    g.finish();
}

/// Flight steps per iteration of `dem_coupled/5cm` (2 ms of a run: long enough for the active
/// set to change many times, short enough to keep the group near a minute).
const FLIGHT_STEPS: usize = 20;
/// Grains fired into the bed in the setup (a dozen woke nearly the whole strip at once).
const IMPACTORS: usize = 4;

/// The 5 cm strip's DEM parameters (the default scene, `domain.length = 0.05`, and `extra`
/// overrides), its flight step, and the world after the splash settling and a disturbance: the
/// top 300 grains awake with random velocities of a few mm/s, `IMPACTORS` grains fired into the bed, and
/// 50 flight steps so that the active set is in its coupled-run state.
fn coupled_world(extra: &[&str]) -> (DemParams, f64, dem::WorldState) {
    use rand::{RngExt, SeedableRng};
    let mut scene = sim_driver::scene::Scene::load(None).expect("default scene");
    let mut overrides = vec!["domain.length=0.05".to_string()];
    overrides.extend(extra.iter().map(|s| s.to_string()));
    scene.apply_overrides(&overrides).expect("overrides");
    let params = scene.validate().expect("scene");
    let bed = sim_driver::splash_shot::settle(&params).expect("settled bed");
    let mut w = World::from_state(params.dem.clone(), bed.state).expect("restore");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(13);
    let mut order: Vec<usize> = (0..w.len()).collect();
    order.sort_by(|&a, &b| w.positions()[b].y.total_cmp(&w.positions()[a].y));
    for &i in &order[..300] {
        w.wake(i);
        w.velocities_mut()[i] = DVec2::new(
            rng.random_range(-0.005..0.005),
            rng.random_range(-0.005..0.005),
        );
    }
    let length = params.dem.scene().length;
    let r = 0.5 * bed.mean_diameter;
    for k in 0..IMPACTORS {
        let x = (k as f64 + rng.random_range(0.2..0.8)) * length / IMPACTORS as f64;
        let speed = rng.random_range(1.0..3.0);
        let angle = rng.random_range(10.0_f64..30.0).to_radians();
        let y = bed.top + r + rng.random_range(1e-4..2e-3);
        w.add_grain(
            Grain::at_rest(DVec2::new(x, y), r)
                .with_velocity(speed * DVec2::new(angle.cos(), -angle.sin())),
        )
        .expect("impactor");
    }
    let dt1 = params.flight.dt;
    let mut force = Vec::new();
    let mut active = 0;
    for _ in 0..50 {
        active += toy_flight_step(&mut w, dt1, &mut force);
    }
    eprintln!(
        "dem_coupled/5cm {extra:?}: {} grains, {} awake, {} sub-stepped per flight step on average",
        w.len(),
        w.len() - w.asleep_count(),
        active / 50
    );
    (params.dem, dt1, w.state())
}

/// One flight step of a toy driver (as `dem/tests/state_roundtrip.rs`): a drag-like force towards
/// a 2 m/s wind on the awake grains without contact, the advance, then ballistic flight.
fn toy_flight_step(w: &mut World, dt1: f64, force: &mut Vec<DVec2>) -> usize {
    let n = w.len();
    force.clear();
    force.resize(n, DVec2::ZERO);
    for i in 0..n {
        if !w.is_asleep(i) && w.contact_counts()[i] == 0 {
            let m = w.masses()[i];
            force[i] = m / 0.05 * (DVec2::new(2.0, 0.0) - w.velocities()[i]);
        }
    }
    let rep = w
        .advance(dt1, force, dem::AdvanceMode::MultiRate)
        .expect("advance");
    let g = w.params().gravity();
    for i in w.free_grains().to_vec() {
        let i = i as usize;
        let (p, v, m) = (w.positions()[i], w.velocities()[i], w.masses()[i]);
        let a = g + force[i] / m;
        w.set_free_grain(i, p + v * dt1 + 0.5 * a * dt1 * dt1, v + a * dt1)
            .expect("free grain");
    }
    let _ = w.drain_impacts().count();
    let _ = w.drain_contact_ends().count();
    let _ = w.drain_rests().count();
    rep.contact_active
}

fn dem_coupled(c: &mut Criterion) {
    let mut g = c.benchmark_group("dem_coupled/5cm");
    g.sample_size(10)
        .warm_up_time(std::time::Duration::from_secs(1))
        .measurement_time(std::time::Duration::from_secs(5));
    for (name, extra) in [
        ("default", &[][..]),
        ("soft", &["dem.k_n=200", "dem.min_steps_per_contact=10"][..]),
    ] {
        let (params, dt1, state) = coupled_world(extra);
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            g.bench_function(format!("{name}/t{threads}"), |b| {
                b.iter_batched(
                    || World::from_state(params.clone(), state.clone()).expect("restore"),
                    |mut w| {
                        pool.install(|| {
                            let mut force = Vec::new();
                            let mut active = 0;
                            for _ in 0..FLIGHT_STEPS {
                                active += toy_flight_step(&mut w, dt1, &mut force);
                            }
                            black_box(active)
                        })
                    },
                    criterion::BatchSize::LargeInput,
                )
            });
        }
    }
    g.finish();
}

criterion_group!(benches, dem_step, dem_broad_phase, dem_coupled);
criterion_main!(benches);
