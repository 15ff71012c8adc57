//! Contracts of the `Splash` bed model (DESIGN section 4b): its table is measured, written, read
//! and refused for another scene; a run on it keeps the momentum and charge ledgers a DEM run
//! keeps; it resumes bit for bit; impacts outside its table are counted and said; a table is
//! measured once into the cache and reused.

mod common;

use std::path::Path;
use std::process::Command;

use sim_driver::saltation::Simulation;
use sim_driver::scene::SceneParams;
use sim_driver::scene::SceneSource;
use sim_driver::{CheckpointError, Error};
use splash::TableError;

/// A small table's grid: 2 speeds × 2 angles × 2 shots on a 1 cm strip (a few seconds).
const SMALL_TABLE: &[&str] = &[
    "bed.splash.speeds=[0.5, 2.0]",
    "bed.splash.angles=[10.0, 40.0]",
    "bed.splash.repeat=2",
    "bed.splash.strip=0.01",
];

fn params(extra: &[&str]) -> SceneParams {
    let mut set: Vec<String> = ["domain.length=0.01", "bed.model=Splash"]
        .iter()
        .chain(SMALL_TABLE)
        .map(|s| s.to_string())
        .collect();
    set.extend(extra.iter().map(|s| s.to_string()));
    SceneSource {
        set,
        ..SceneSource::default()
    }
    .params()
    .unwrap()
}

/// The error and its causes on one line, `outer: inner`, as the binary prints them (one per line).
fn chain(e: &Error) -> String {
    let mut text = e.to_string();
    let mut cause = std::error::Error::source(e);
    while let Some(c) = cause {
        text.push_str(&format!(": {c}"));
        cause = c.source();
    }
    text
}

fn small_table(dir: &Path) -> std::path::PathBuf {
    let p = params(&[]);
    let table = sim_driver::splash_table::measure(&p, &|_, _| {}).unwrap();
    assert_eq!(table.shots.len(), 8);
    let path = dir.join("table.json");
    sim_driver::splash_table::write(&table, &path).unwrap();
    path
}

#[test]
fn a_table_is_read_back_and_refused_for_another_sand_or_when_damaged() {
    let dir = tempfile::tempdir().unwrap();
    let path = small_table(dir.path());
    let table_set = format!("bed.splash.table=\"{}\"", path.display());
    let p = params(&[&table_set]);
    let table = sim_driver::splash_table::read(&p, &path).unwrap();
    table.validate().unwrap();
    // Every shot was fired at its condition with an impactor of the scene's sizes.
    for s in &table.shots {
        assert!((0.75e-4..=2.0e-4).contains(&s.radius), "{}", s.radius);
        assert!(!s.contacts.is_empty(), "a shot that hit nothing: {s:?}");
        for c in &s.contacts {
            assert!(
                c.normal_speed <= 1.001 * s.speed,
                "{c:?} at {} m/s",
                s.speed
            );
        }
    }
    // The two shots of a condition spin at the midpoints of the halves of the default range of
    // rolling, (−1, 1): −0.5 and +0.5 of rolling; a grain leaves its impact spinning (the DEM's
    // friction), and the table keeps that spin for the splash bed to carry.
    for pair in table.shots.chunks(2) {
        let rolling: Vec<f64> = pair
            .iter()
            .map(|s| splash::rolling_fraction(s.spin, s.radius, s.speed))
            .collect();
        assert!(
            (rolling[0] + 0.5).abs() < 1e-12 && (rolling[1] - 0.5).abs() < 1e-12,
            "{rolling:?}"
        );
    }
    assert!(
        table
            .shots
            .iter()
            .any(|s| s.rebound.is_some() && s.rebound_spin != 0.0),
        "no rebound left spinning"
    );

    // Another stiffness: refused, naming the section that differs; the error is the table
    // variant, naming the file, with the splash crate's reason as its cause.
    let other = params(&[&table_set, "dem.k_n=1000"]);
    match sim_driver::splash_table::read(&other, &path).unwrap_err() {
        Error::TableRefused {
            path: file,
            source: TableError::OtherScene(differences),
        } => {
            assert_eq!(file, path);
            assert!(
                differences.iter().any(|d| d.starts_with("dem =")),
                "{differences:?}"
            );
        }
        other => panic!("not a refused table: {other}"),
    }
    // Another sand: refused, naming it (in the message chain, as the binary prints it).
    let other = params(&[&table_set, "grains.density=1500"]);
    let e = chain(&sim_driver::splash_table::read(&other, &path).unwrap_err());
    assert!(
        e.contains("another scene") && e.contains("grains.density"),
        "{e}"
    );

    // Truncated, and one number altered: refused with the reason, never drawn from.
    let bytes = std::fs::read(&path).unwrap();
    let cut = dir.path().join("cut.json");
    std::fs::write(&cut, &bytes[..bytes.len() * 2 / 3]).unwrap();
    let e = sim_driver::splash_table::read(&p, &cut).unwrap_err();
    assert!(
        matches!(
            &e,
            Error::TableRefused {
                source: TableError::Unreadable(_),
                ..
            }
        ),
        "{e:?}"
    );
    assert!(chain(&e).contains("truncated"), "{}", chain(&e));
    let text = String::from_utf8(bytes).unwrap();
    let at = text.find("\"radius\": ").unwrap() + 12;
    let mut altered = text.clone();
    altered.replace_range(at..at + 1, if &text[at..at + 1] == "1" { "2" } else { "1" });
    let bad = dir.path().join("altered.json");
    std::fs::write(&bad, altered).unwrap();
    let e = sim_driver::splash_table::read(&p, &bad).unwrap_err();
    assert!(
        matches!(
            &e,
            Error::TableRefused {
                source: TableError::Checksum { .. },
                ..
            }
        ),
        "{e:?}"
    );
    assert!(chain(&e).contains("checksum"), "{}", chain(&e));
    // A table that is not there: named, and never measured in its place.
    let missing = dir.path().join("missing.json");
    let set_missing = format!("bed.splash.table=\"{}\"", missing.display());
    match sim_driver::splash_table::load_or_measure(&params(&[&set_missing]), &|_, _| {}) {
        Err(Error::TableMissing { path }) => assert_eq!(path, missing),
        other => panic!("not a missing table: {:?}", other.map(|(_, p)| p)),
    }

    // And through the command: an error naming the field, no output written.
    let out = dir.path().join("run");
    let o = common::aeolian_any(&[
        "run",
        "--set",
        "domain.length=0.01",
        "--set",
        "bed.model=Splash",
        "--set",
        &format!("bed.splash.table=\"{}\"", cut.display()),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("bed.splash.table") && stderr.contains("truncated"),
        "{stderr}"
    );
    assert!(!out.join("summary.json").exists());
}

/// x-momentum of every grain of the run [kg m/s].
fn momentum(sim: &Simulation) -> f64 {
    let b = sim.bed();
    b.masses()
        .iter()
        .zip(b.velocities())
        .map(|(m, v)| m * v.x)
        .sum()
}

#[test]
fn a_splash_run_keeps_the_momentum_and_charge_ledgers() {
    // As `momentum_ledger.rs` for the DEM bed: the grains' own momentum change, less what the
    // bed gave them (impacts, ejecta; the splash bed sums it as the DEM sums its contact
    // forces), less qE, equals what the air lost to drag; the charges equal their ledger, with
    // the mid-air collisions charged (their equal and opposite charges add nothing to it).
    let p = params(&[
        "domain.length=0.02",
        "bed.splash.source=KokRenno2009",
        "init.injected=1000",
        "charging.rho0=0.2",
        "field.force_solver=Periodic",
        "modules.airborne_charging=true",
    ]);
    let bed = sim_driver::bed::build(&p, &mut |_| {}).unwrap();
    let mut sim = Simulation::new(&p, &bed).unwrap();
    assert_eq!(
        sim.bed().len(),
        20,
        "a splash bed holds only the injected grains at first"
    );
    let p0 = momentum(&sim);
    for _ in 0..3000 {
        sim.step().unwrap();
    }
    let c = *sim.counters();
    assert!(
        c.bed_impacts > 50 && c.lift_offs > 0 && c.rests > 0,
        "{c:?}"
    );
    assert!(
        c.airborne_collisions > 0 && c.charge_exchanged_in_air > 0.0,
        "{c:?}"
    );
    let per_width = p.lateral_factor / sim.mean_diameter();
    let grains = per_width * (momentum(&sim) - p0) - c.contact_impulse - c.electric_impulse
        + c.momentum_slept;
    assert!(
        c.drag_impulse_air > 0.0 && c.electric_impulse != 0.0,
        "{c:?}"
    );
    let tol = 1e-9 * c.drag_impulse_air;
    assert!(
        (grains - c.drag_impulse_air).abs() <= tol,
        "the grains gained {grains:e} N s/m from drag, the air lost {:e}",
        c.drag_impulse_air
    );
    let total: f64 = sim.charges().sum();
    let ledger = c.charge_from_impacts - c.charge_neutralized - c.charge_leaked;
    assert!(c.charge_from_impacts != 0.0);
    assert!(
        (total - ledger).abs() <= 1e-9 * c.charge_from_impacts.abs(),
        "{total:e} against {ledger:e}"
    );
    // No grain below the surface unless at rest in it, none outside the strip.
    sim.check_invariants().unwrap();
    for i in 0..sim.bed().len() {
        let (x, r) = (sim.bed().positions()[i], sim.bed().radii()[i]);
        if !sim.bed().is_asleep(i) {
            assert!(
                x.y - r >= sim.surface() - 1e-12,
                "grain {i} under the surface at {x}"
            );
        }
    }
}

#[test]
fn a_splash_run_resumes_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let path = small_table(dir.path());
    // Four grains dropped on the 1 cm strip, so that some meet in the air.
    let p = params(&[
        &format!("bed.splash.table=\"{}\"", path.display()),
        "init.injected=400",
    ]);
    let bed = sim_driver::bed::build(&p, &mut |_| {}).unwrap();
    let mut whole = Simulation::new(&p, &bed).unwrap();
    let mut first = Simulation::new(&p, &bed).unwrap();
    for _ in 0..500 {
        whole.step().unwrap();
        first.step().unwrap();
    }
    let saved = serde_json::to_string(&first.state()).unwrap();
    let mut resumed = Simulation::from_state(&p, serde_json::from_str(&saved).unwrap()).unwrap();
    for _ in 0..500 {
        whole.step().unwrap();
        resumed.step().unwrap();
    }
    // Impacts and mid-air collisions on both sides of the checkpoint.
    assert!(whole.counters().bed_impacts > 10, "{:?}", whole.counters());
    assert!(
        whole.counters().airborne_collisions > 0,
        "{:?}",
        whole.counters()
    );
    assert_eq!(whole.bed().positions(), resumed.bed().positions());
    assert_eq!(whole.bed().velocities(), resumed.bed().velocities());
    assert_eq!(
        whole.charges().collect::<Vec<_>>(),
        resumed.charges().collect::<Vec<_>>()
    );
    // A checkpoint of a splash bed is refused by a scene of another function.
    let other = params(&["bed.splash.source=KokRenno2009"]);
    let e = Simulation::from_state(&other, serde_json::from_str(&saved).unwrap())
        .err()
        .unwrap();
    assert!(
        matches!(
            &e,
            Error::Checkpoint(CheckpointError::SplashFunction { saved, scene })
                if saved != scene && scene == "kok-renno-2009"
        ),
        "{e}"
    );
    assert!(e.to_string().contains("splash function"), "{e}");
}

fn run_with_cache(cache: &Path, out: &Path, extra: &[&str]) -> serde_json::Value {
    let mut args: Vec<String> = ["--quiet", "run"].iter().map(|s| s.to_string()).collect();
    for s in common::TINY
        .iter()
        .copied()
        .filter(|a| *a != "--set")
        .filter(|a| !a.starts_with("domain.length"))
        .chain([
            "domain.length=0.01",
            "bed.model=Splash",
            "run.t_max=0.1",
            "run.steady_window=0.1",
        ])
        .chain(SMALL_TABLE.iter().copied())
        .chain(extra.iter().copied())
    {
        args.push("--set".into());
        args.push(s.into());
    }
    args.push("--out".into());
    args.push(out.display().to_string());
    let o = Command::new(env!("CARGO_BIN_EXE_aeolian"))
        .args(&args)
        .env("AEOLIAN_CACHE", cache)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn a_table_is_measured_once_into_the_cache_and_impacts_beyond_it_are_counted() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let first = run_with_cache(&cache, &dir.path().join("a"), &[]);
    let tables: Vec<_> = std::fs::read_dir(&cache).unwrap().flatten().collect();
    assert_eq!(tables.len(), 1, "one table in the cache");
    let made = tables[0].metadata().unwrap().modified().unwrap();
    let second = run_with_cache(&cache, &dir.path().join("b"), &[]);
    assert_eq!(
        tables[0].metadata().unwrap().modified().unwrap(),
        made,
        "the second run reused the table"
    );
    // The same table and seed: the same run.
    assert_eq!(first["flux_kg_m_s"], second["flux_kg_m_s"]);
    assert_eq!(first["bed_model"], "Splash");
    // The grid tops out at 2 m/s; the injected grains hit at up to 4 m/s.
    let c = &first["splash_coverage"];
    let above = c["above_speed"].as_u64().unwrap();
    assert!(above > 0, "{c}");
    let warnings = first["warnings"].to_string();
    assert!(warnings.contains("outside the splash table"), "{warnings}");
    // A changed grid is another table, measured beside the first.
    run_with_cache(
        &cache,
        &dir.path().join("c"),
        &["bed.splash.speeds=[0.5, 4.0]"],
    );
    assert_eq!(std::fs::read_dir(&cache).unwrap().count(), 2);
}

#[test]
fn q_over_m_by_size_partitions_the_airborne_grains_of_a_mixed_sand() {
    // A bidisperse sand (150 and 450 µm): two classes split at the geometric mean, 260 µm. The
    // classes' mass-weighted q/m is the total's, interval by interval, and both sizes fly.
    let p = params(&[
        "domain.length=0.02",
        "bed.splash.source=KokRenno2009",
        "init.injected=1000",
        "grains.size=Bidisperse(small: 1.5e-4, large: 4.5e-4, large_fraction: 0.5)",
    ]);
    let edges = p.size_class_edges();
    assert_eq!(edges.len(), 1);
    assert!((edges[0] - (1.5e-4f64 * 4.5e-4).sqrt()).abs() < 1e-15);
    let bed = sim_driver::bed::build(&p, &mut |_| {}).unwrap();
    let mut sim = Simulation::new(&p, &bed).unwrap();
    let mut seen = [false; 2];
    for _ in 0..10 {
        for _ in 0..200 {
            sim.step().unwrap();
        }
        let o = sim.output().unwrap();
        assert_eq!(o.q_over_m_sizes.len(), 2);
        let (mut q, mut m) = (0.0, 0.0);
        for k in 0..2 {
            let (r, w) = (o.q_over_m_sizes[k], o.airborne_mass_sizes[k]);
            if w > 0.0 {
                seen[k] = true;
                q += r * w;
                m += w;
            } else {
                assert!(r.is_nan());
            }
        }
        assert!(
            (m - o.profiles.airborne_mass).abs() <= 1e-12 * m.max(1e-30),
            "{m} {}",
            o.profiles.airborne_mass
        );
        if m > 0.0 && o.profiles.q_over_m_total != 0.0 {
            let total = o.profiles.q_over_m_total;
            assert!(
                (q / m - total).abs() <= 1e-9 * total.abs(),
                "{} against {total}",
                q / m
            );
        }
    }
    assert_eq!(seen, [true, true], "both sizes in the air");
}
