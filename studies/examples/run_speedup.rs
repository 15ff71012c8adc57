//! The wall-time ratio brute force : multi-rate : multi-rate + sleeping of the coupled run
//! (issue 7's "≥ 20× faster than brute force at equal accuracy"), measured side by side.
//!
//!     cargo run --release -p studies --example run_speedup -- \
//!         [--lengths 0.015,0.03] [--depths 0.0025,0.005] [--t-max 0.25] [--methods bf,mr,mrs] \
//!         [--injected-per-m 40] [--seed 1]
//!
//! For each strip length and bed depth, the three methods run the same scene (the default scene
//! on that strip: its bed, its injected grains at the default scene's density per metre, rounded
//! up) **interleaved**: one output interval (10 ms) of each in turn, on one thread, each interval
//! timed. A neighbour's job on the shared machine then slows all three alike, and the ratios hold
//! even when the absolute times do not. Printed per method: the wall time of the stepping, the
//! particle-steps integrated, the mean grains integrated per flight step, the flux, q/m and E_y
//! over the last two thirds, and the ratios to brute force. "every grain" is brute force on the
//! whole bed (every grain at every sub-step: what issue 7 calls brute force), whose particle-steps
//! are exact and whose time is brute force's measured time per particle-step times that count
//! (the coupled run starts its bed asleep, and with sleeping off only the woken grains are
//! integrated).

use std::time::Instant;

use sim_driver::saltation::Simulation;
use sim_driver::saltation::executor::Executor;
use sim_driver::scene::SceneSource;
use studies::tradeoff::run::{Method, Row, Strip, params_for, window_means};

/// Any error, printed by `main` (an example needs no error type of its own).
type Result<T> = std::result::Result<T, Box<dyn std::error::Error + Send + Sync>>;

fn arg(args: &[String], name: &str, default: &str) -> String {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .cloned()
        .unwrap_or_else(|| default.to_string())
}

fn list(text: &str) -> Vec<f64> {
    text.split(',')
        .filter_map(|s| s.trim().parse().ok())
        .collect()
}

struct Lane {
    label: &'static str,
    sim: Simulation,
    rows: Vec<Row>,
    wall: f64,
    grains: usize,
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let lengths = list(&arg(&args, "--lengths", "0.03"));
    let depths = list(&arg(&args, "--depths", "0.0025"));
    let t_max: f64 = arg(&args, "--t-max", "0.25").parse()?;
    let per_m: f64 = arg(&args, "--injected-per-m", "40").parse()?;
    let seed: u64 = arg(&args, "--seed", "1").parse()?;
    let methods = arg(&args, "--methods", "bf,mr,mrs");
    let base = SceneSource::default().params()?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    println!(
        "one thread, seed {seed}, t_max {t_max} s, Δt1 {} s, Δt2 {:.4e} s",
        base.flight.dt,
        base.dem.dt()
    );
    for &depth in &depths {
        for &length in &lengths {
            pool.install(|| measure(&base, length, depth, t_max, per_m, seed, &methods))?;
        }
    }
    Ok(())
}

fn measure(
    base: &sim_driver::scene::SceneParams,
    length: f64,
    depth: f64,
    t_max: f64,
    per_m: f64,
    seed: u64,
    methods: &str,
) -> Result<()> {
    let strip = Strip {
        length,
        t_max,
        window_start: t_max / 3.0,
        interval: 0.01,
        injected: (per_m * length).ceil().max(1.0) as usize,
        extra: vec![format!("domain.bed_depth={depth:e}")],
    };
    let s = base.dem.config().sleeping.clone();
    let mut lanes = Vec::new();
    for (key, label, how) in [
        ("bf", "brute force", Method::BruteForce),
        ("mr", "multi-rate", Method::MultiRate),
        (
            "mrs",
            "multi-rate + sleeping",
            Method::Sleeping {
                speed: s.speed,
                time: s.time,
                wake_speed: s.wake_speed,
            },
        ),
    ] {
        if !methods.split(',').any(|m| m.trim() == key) {
            continue;
        }
        let params = params_for(base, &strip, how, seed)?;
        let bed = sim_driver::bed::build(&params, &mut |_| {})?;
        let sim = Simulation::new(&params, &bed)?;
        let grains = sim.bed().len();
        lanes.push(Lane {
            label,
            sim,
            rows: Vec::new(),
            wall: 0.0,
            grains,
        });
    }
    let dt1 = base.flight.dt;
    let steps = (strip.interval / dt1).round() as u64;
    let n_rows = (t_max / strip.interval).round() as usize;
    let substeps = ((dt1 / base.dem.dt()) * (1.0 - 1e-12)).ceil() as u64;
    println!(
        "\nstrip L = {length} m, bed depth {depth} m, {} grains, {} injected, {} flight steps, {substeps} sub-steps each",
        lanes.first().map_or(0, |l| l.grains),
        strip.injected,
        steps * n_rows as u64
    );
    // Every lane has the strip's output interval (params_for sets it), so one executor steps all.
    let executor = Executor::new(&params_for(base, &strip, Method::MultiRate, seed)?);
    let started = Instant::now();
    for _ in 0..n_rows {
        for lane in &mut lanes {
            let t = Instant::now();
            let o = executor.interval(&mut lane.sim)?;
            lane.wall += t.elapsed().as_secs_f64();
            lane.rows.push(Row::of(&o));
        }
    }
    let every = lanes
        .first()
        .map_or(0, |l| l.grains as u64 * substeps * steps * n_rows as u64);
    let reference = lanes.iter().find(|l| l.label == "brute force").map(|l| {
        let c = l.sim.counters();
        (l.wall, c.particle_steps)
    });
    println!(
        "{:<22} {:>9} {:>12} {:>8} {:>10} {:>11} {:>10} {:>9} {:>9}",
        "method",
        "wall [s]",
        "part.-steps",
        "awake",
        "Q [kg/m/s]",
        "q/m [C/kg]",
        "E_y [V/m]",
        "bf/wall",
        "bf/steps"
    );
    if let Some((wall_bf, steps_bf)) = reference {
        let every_wall = wall_bf * every as f64 / steps_bf as f64;
        println!(
            "{:<22} {:>9.1} {:>12.4e} {:>8} {:>10} {:>11} {:>10} {:>9} {:>9}",
            "every grain (est.)", every_wall, every as f64, lanes[0].grains, "", "", "", "", ""
        );
    }
    for lane in &lanes {
        let c = lane.sim.counters();
        let [q, qm, e] = window_means(&lane.rows, strip.window_start);
        let awake = lane.rows.iter().map(|r| r.awake).sum::<f64>() / lane.rows.len() as f64;
        let (r_wall, r_steps) = reference.map_or((f64::NAN, f64::NAN), |(w, s)| {
            (w / lane.wall, s as f64 / c.particle_steps as f64)
        });
        println!(
            "{:<22} {:>9.1} {:>12.4e} {:>8.0} {:>10.3e} {:>11.3e} {:>10.3e} {:>9.2} {:>9.2}",
            lane.label, lane.wall, c.particle_steps as f64, awake, q, qm, e, r_wall, r_steps
        );
        if let Some((wall_bf, steps_bf)) = reference {
            let every_wall = wall_bf * every as f64 / steps_bf as f64;
            println!(
                "{:<22} every grain / this: {:.2} in wall time, {:.2} in particle-steps; {} lift-offs",
                "",
                every_wall / lane.wall,
                every as f64 / c.particle_steps as f64,
                c.lift_offs
            );
        }
    }
    // The awake count over time: what sleeping saves, and when.
    let awake_at: Vec<String> = lanes
        .iter()
        .map(|l| {
            let v: Vec<String> = l
                .rows
                .iter()
                .step_by(5)
                .map(|r| format!("{:.0}", r.awake))
                .collect();
            format!("{}: {}", l.label, v.join(" "))
        })
        .collect();
    println!(
        "grains integrated per flight step every 50 ms:\n  {}",
        awake_at.join("\n  ")
    );
    println!(
        "(this strip: {:.0} s wall)",
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
