//! Criterion benches of the `splash` crate and of the splash bed in the coupled run.
//!
//! `splash/draw`: one impact's outcome, for 1 024 impacts per iteration (speeds 0.1–5 m/s,
//! angles 5–90°, radii 75–200 µm, fixed seed, one random stream per impact as the splash bed
//! seeds them). Throughput is in impacts. Variants: [`TableResampler`] on a table of 8 speeds ×
//! 6 angles × 10 shots (drawn, for the bench, from Kok & Renno's forms: the resampler's cost does
//! not depend on where the shots came from), and [`KokRenno`] with COMSALT's constants.
//! `splash/flight_step`: one flight step Δt1 of the coupled run on a splash bed (Kok & Renno 2009,
//! no table to measure), the default scene on a 5 cm strip after 0.3 s of saltation: every phase
//! of the step (forces, the bed model, flight, air, charge, observe) at the saltation's own
//! number of grains in the air.
//! Not measured: measuring a table (a DEM splash experiment: `aeolian splash --table` reports its
//! wall time), reading one (once per run).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sim_driver::saltation::Simulation;
use sim_driver::scene::SceneSource;
use splash::{
    Impact, KokRenno, KokRennoParams, SplashFunction, SplashTable, TableResampler, TableShot,
};
use std::hint::black_box;

const IMPACTS: usize = 1024;
const GRAVITY: f64 = 9.8;

fn impacts(seed: u64) -> Vec<Impact> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..IMPACTS)
        .map(|_| {
            let (speed, radius) = (rng.random_range(0.1..5.0), rng.random_range(7.5e-5..2.0e-4));
            Impact {
                speed,
                angle_deg: rng.random_range(5.0..90.0),
                radius,
                // Between rolling against and with the motion, as saltating grains arrive.
                spin: rng.random_range(-1.0..1.0) * speed / radius,
            }
        })
        .collect()
}

fn comsalt() -> KokRenno {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let radii: Vec<f64> = (0..2000)
        .map(|_| rng.random_range(7.5e-5..2.0e-4))
        .collect();
    KokRenno::new(
        KokRennoParams::kok_renno_2009(),
        radii,
        GRAVITY,
        "kok-renno-2009",
    )
}

fn table() -> SplashTable {
    let f = comsalt();
    let speeds = vec![0.1, 0.25, 0.5, 1.0, 1.5, 2.2, 3.2, 4.6];
    let angles = vec![5.0, 10.0, 20.0, 35.0, 60.0, 90.0];
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let mut shots = Vec::new();
    for &v in &speeds {
        for &a in &angles {
            for _ in 0..10 {
                let radius = rng.random_range(7.5e-5..2.0e-4);
                // A table fired with spins, as `aeolian splash --table` fires them (Kok & Renno
                // ignore them; the resampler matches them).
                let spin = rng.random_range(-1.0..1.0) * v / radius;
                let o = f.splash(
                    &Impact {
                        speed: v,
                        angle_deg: a,
                        radius,
                        spin,
                    },
                    &mut rng,
                );
                shots.push(TableShot {
                    speed: v,
                    angle_deg: a,
                    radius,
                    spin,
                    rebound: o.rebound,
                    rebound_spin: o.rebound_spin,
                    ejecta: o.ejecta,
                    contacts: o.contacts,
                });
            }
        }
    }
    SplashTable::new(Default::default(), 2.5e-4, speeds, angles, 10, shots, 0.0).unwrap()
}

fn draw_all(f: &dyn SplashFunction, impacts: &[Impact]) -> usize {
    let mut n = 0;
    for (k, i) in impacts.iter().enumerate() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        rng.set_stream(k as u64);
        n += f.splash(i, &mut rng).ejecta.len();
    }
    n
}

fn draw(c: &mut Criterion) {
    let imp = impacts(1);
    let mut g = c.benchmark_group("splash/draw");
    g.throughput(Throughput::Elements(IMPACTS as u64));
    let resampler = TableResampler::new(table(), GRAVITY);
    g.bench_function("table_resampler", |b| {
        b.iter(|| draw_all(black_box(&resampler), black_box(&imp)))
    });
    let kr = comsalt();
    g.bench_function("kok_renno_2009", |b| {
        b.iter(|| draw_all(black_box(&kr), black_box(&imp)))
    });
    g.finish();
}

/// A 5 cm splash-bed run after 0.3 s (the saltation developed), with `extra` settings.
fn developed_run(extra: &[&str]) -> Simulation {
    let params = SceneSource {
        set: [
            "domain.length=0.05",
            "bed.model=Splash",
            "bed.splash.source=KokRenno2009",
        ]
        .iter()
        .chain(extra)
        .map(|s| s.to_string())
        .collect(),
        ..SceneSource::default()
    }
    .params()
    .unwrap();
    let bed = sim_driver::bed::build(&params, &mut |_| {}).unwrap();
    let mut sim = Simulation::new(&params, &bed).unwrap();
    for _ in 0..3000 {
        sim.step().unwrap();
    }
    sim
}

/// One flight step of the splash bed, with its mid-air collisions (the default) and without:
/// what finding and resolving them costs.
fn flight_step(c: &mut Criterion) {
    let mut with = developed_run(&[]);
    let mut without = developed_run(&["bed.splash.midair_collisions=false"]);
    let mut g = c.benchmark_group("splash/flight_step");
    g.throughput(Throughput::Elements(1));
    g.bench_function("kok_renno_2009_5cm", |b| b.iter(|| with.step().unwrap()));
    g.bench_function("kok_renno_2009_5cm_no_midair", |b| {
        b.iter(|| without.step().unwrap())
    });
    g.finish();
}

criterion_group!(benches, draw, flight_step);
criterion_main!(benches);
