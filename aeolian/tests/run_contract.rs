//! The coupled run's contracts (issue 7), on a short run of a small scene (a 2 cm strip, 40 ms):
//!
//! - momentum: the x-momentum the air loses to drag equals what the grains gain from it, summed
//!   over the run, to rounding (relative 1e-12: both are sums of the same per-grain impulses in a
//!   different order);
//! - no grain lost or buried: the snapshot holds every grain, inside the period and above the
//!   floor, no contact overlapped past the run-time stop bound (half a radius), and an overlap past
//!   the soft-spring bound (6 % of the summed radii, from the stiffness study) is reported with its fix;
//! - determinism: same seed, same `series.csv` and `profiles.csv`, byte for byte, with 1 and 2
//!   worker threads (the wall-time column excepted);
//! - resume: a run stopped with `--stop-at` and continued with `--resume` writes exactly the files of
//!   the uninterrupted run;
//! - bad input: a damaged checkpoint, an output folder that cannot be written, `--resume` with a
//!   scene: exit status 1, a message that says what is wrong, no panic.

use std::path::Path;
use std::process::Command;

mod common;
use common::*;

const SMALL: &[&str] = &[
    "--set",
    "domain.length=0.02",
    "--set",
    "init.injected=150",
    "--set",
    "run.t_max=0.04",
    "--set",
    "output.interval=0.005",
    "--set",
    "output.checkpoint=0.01",
    "--set",
    "output.snapshots=0.02",
    "--set",
    "run.steady_window=0.02",
];

fn aeolian(args: &[&str], out: &Path, threads: Option<usize>) -> std::process::Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_aeolian"));
    cmd.arg("--quiet").args(args).arg("--out").arg(out);
    if let Some(n) = threads {
        cmd.env("RAYON_NUM_THREADS", n.to_string());
    }
    let output = cmd.output().expect("the binary runs");
    assert!(
        !String::from_utf8_lossy(&output.stderr).contains("panicked"),
        "{output:?}"
    );
    output
}

fn run(out: &Path, extra: &[&str], threads: Option<usize>) {
    let mut args = vec!["run"];
    args.extend_from_slice(SMALL);
    args.extend_from_slice(extra);
    let o = aeolian(&args, out, threads);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn the_air_loses_exactly_the_momentum_the_grains_gain() {
    let dir = tempfile::tempdir().unwrap();
    run(dir.path(), &[], None);
    let s = summary(dir.path());
    let grains = s["drag_impulse_grains_N_s_m"].as_f64().unwrap();
    let air = s["drag_impulse_air_N_s_m"].as_f64().unwrap();
    assert!(grains > 0.0, "the wind must have pushed the grains");
    assert!(
        (grains - air).abs() <= 1e-12 * grains,
        "grains {grains} vs air {air}"
    );
    for file in [
        "series.csv",
        "profiles.csv",
        "series.svg",
        "profiles.svg",
        "checkpoint.bin",
    ] {
        assert!(dir.path().join(file).is_file(), "{file} missing");
    }
    assert!(
        dir.path()
            .join("snapshots/particles_000.0200.vtk")
            .is_file()
    );

    // Every grain is still there, in the domain, and none was pushed into another.
    let n = s["n_grains"].as_u64().unwrap() as usize;
    let length = s["scene"]["domain"]["length"].as_f64().unwrap();
    let snapshot =
        std::fs::read_to_string(dir.path().join("snapshots/particles_000.0200.csv")).unwrap();
    let rows: Vec<Vec<f64>> = snapshot
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), n, "grains lost or duplicated");
    for r in &rows {
        let (x, y, radius) = (r[0], r[1], r[2]);
        assert!(
            (0.0..length).contains(&x),
            "grain outside the period: x = {x}"
        );
        assert!(
            y >= radius * (1.0 - 0.05),
            "grain in the floor: y = {y}, r = {radius}"
        );
    }
    // The run never stopped on an overlap (the hard bound is half a radius, a quarter of the
    // summed radii), and an overlap past the soft-spring bound (6 %) was reported with its fix.
    let worst = s["worst_overlap_ratio"].as_f64().unwrap();
    assert!(
        worst > 0.0 && worst < 0.25,
        "worst overlap {worst} of the summed radii"
    );
    let warned = s["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .any(|w| w.as_str().unwrap().contains("raise dem.k_n"));
    assert_eq!(
        warned,
        worst > sim_driver::job::SOFT_SPRING_BOUND,
        "worst overlap {worst}, warnings {}",
        s["warnings"]
    );
    // The default step is within the accuracy budget: no step warning.
    assert!(
        !s["warnings"].to_string().contains("accuracy budget"),
        "{}",
        s["warnings"]
    );
    let header = std::fs::read_to_string(dir.path().join("series.csv")).unwrap();
    // INTERFACE.md's columns, then q/m at each output height, then in the size classes (the
    // default lognormal sand: finer and coarser than its median).
    assert!(
        header.starts_with(
            "t_s,airborne,flux_kg_m_s,q_over_m_C_kg,ey_ref_V_m,u_ref_m_s,awake,wall_s,\
             q_over_m_0.005m_C_kg,q_over_m_0.01m_C_kg,q_over_m_0.017m_C_kg,q_over_m_0.02m_C_kg,\
             q_over_m_0.05m_C_kg,q_over_m_0.1m_C_kg,q_over_m_0.2m_C_kg,\
             q_over_m_d_lt_2.5e-4m_C_kg,q_over_m_d_ge_2.5e-4m_C_kg\n"
        ),
        "{}",
        header.lines().next().unwrap()
    );
    // profiles.csv: INTERFACE.md's columns, then q/m in the size classes per bin. The bin's q/m
    // is the mass-weighted mean of its classes': equal to the one class present, between the two.
    let profiles = std::fs::read_to_string(dir.path().join("profiles.csv")).unwrap();
    let mut lines = profiles.lines();
    let columns: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        &columns[columns.len() - 3..],
        &[
            "ey_mean_V_m",
            "q_over_m_d_lt_2.5e-4m_C_kg",
            "q_over_m_d_ge_2.5e-4m_C_kg"
        ]
    );
    let col = |name: &str| columns.iter().position(|c| *c == name).unwrap();
    let (all, fine, coarse) = (
        col("q_over_m_C_kg"),
        col("q_over_m_d_lt_2.5e-4m_C_kg"),
        col("q_over_m_d_ge_2.5e-4m_C_kg"),
    );
    let mut checked = 0;
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let (q, a, b) = (v[all], v[fine], v[coarse]);
        match (a.is_finite(), b.is_finite()) {
            (false, false) => assert!(q.is_nan(), "{line}"),
            (true, false) => assert_eq!(q, a, "{line}"),
            (false, true) => assert_eq!(q, b, "{line}"),
            (true, true) => {
                let slack = 1e-12 * q.abs();
                assert!(q >= a.min(b) - slack && q <= a.max(b) + slack, "{line}");
                checked += 1;
            }
        }
    }
    assert!(checked > 0, "no bin held both classes");
}

#[test]
fn a_step_past_the_accuracy_budget_runs_and_says_what_it_costs() {
    // t_c/6: past the budget t_c/10, within the refusal t_c/5 (DESIGN section 3).
    let dir = tempfile::tempdir().unwrap();
    run(
        dir.path(),
        &[
            "--set",
            "dem.steps_per_contact=6",
            "--set",
            "run.t_max=0.01",
        ],
        None,
    );
    let warnings = summary(dir.path())["warnings"].to_string();
    assert!(
        warnings.contains("t_c/6.0, past the accuracy budget t_c/10"),
        "{warnings}"
    );
    // Past the refusal: refused before anything runs, with the bound.
    let o = aeolian(
        &["run", "--set", "dem.steps_per_contact=4.5"],
        &dir.path().join("refused"),
        None,
    );
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("dem.steps_per_contact = 4.5"), "{err}");
}

#[test]
fn one_and_two_threads_give_the_same_results_bit_for_bit() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    run(a.path(), &[], Some(1));
    run(b.path(), &[], Some(2));
    assert_eq!(
        without_wall(&a.path().join("series.csv")),
        without_wall(&b.path().join("series.csv"))
    );
    assert_eq!(
        std::fs::read(a.path().join("profiles.csv")).unwrap(),
        std::fs::read(b.path().join("profiles.csv")).unwrap()
    );
}

#[test]
fn a_resumed_run_equals_an_uninterrupted_one() {
    let (whole, split) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    run(whole.path(), &[], None);
    run(split.path(), &["--stop-at", "0.015"], None);
    let partial = std::fs::read_to_string(split.path().join("series.csv")).unwrap();
    assert_eq!(
        partial.lines().count(),
        1 + 3,
        "stopped after three output rows"
    );
    let split_dir = split.path().to_str().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_aeolian"))
        .args(["--quiet", "run", "--resume", split_dir])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        without_wall(&whole.path().join("series.csv")),
        without_wall(&split.path().join("series.csv"))
    );
    assert_eq!(
        std::fs::read(whole.path().join("profiles.csv")).unwrap(),
        std::fs::read(split.path().join("profiles.csv")).unwrap()
    );
    let (a, b) = (summary(whole.path()), summary(split.path()));
    for key in [
        "flux_kg_m_s",
        "q_over_m_C_kg",
        "ey_V_m",
        "bed_impacts",
        "particle_steps",
        "drag_impulse_air_N_s_m",
    ] {
        assert_eq!(a[key], b[key], "{key}");
    }
}

#[test]
fn bad_checkpoints_and_unwritable_folders_are_refused_clearly() {
    // A damaged checkpoint.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("checkpoint.bin"), b"AEOLIANCKPT\n garbage").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_aeolian"))
        .args(["--quiet", "run", "--resume", dir.path().to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("checkpoint") && err.contains("unusable"),
        "{err}"
    );
    assert!(!err.contains("panicked"));
    // A folder without a checkpoint.
    let empty = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_aeolian"))
        .args(["--quiet", "run", "--resume", empty.path().to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot read the checkpoint"));
    // --resume with a scene of its own.
    let o = Command::new(env!("CARGO_BIN_EXE_aeolian"))
        .args([
            "--quiet",
            "run",
            "--resume",
            empty.path().to_str().unwrap(),
            "--set",
            "env.rh=50",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("give no SCENE"));
    // An output folder that cannot be created (a file is in the way).
    let blocker = tempfile::NamedTempFile::new().unwrap();
    let out = blocker.path().join("run");
    let mut args = vec!["run"];
    args.extend_from_slice(SMALL);
    let o = aeolian(&args, &out, None);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("cannot create the output folder"),
        "{o:?}"
    );
}

#[test]
fn a_sweep_runs_every_value_in_its_folder_and_tabulates_them() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec!["sweep"];
    args.extend_from_slice(SMALL);
    args.extend_from_slice(&[
        "--set",
        "run.t_max=0.02",
        "--set",
        "output.snapshots=0",
        "--param",
        "env.rh",
        "--values",
        "10,60",
    ]);
    let o = aeolian(&args, dir.path(), None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = std::fs::read_to_string(dir.path().join("sweep.csv")).unwrap();
    let mut lines = table.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with("value,steady,flux_kg_m_s,q_over_m_C_kg,ey_0.005_V_m"),
        "{header}"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 2);
    assert!(rows[0].starts_with("10,") && rows[1].starts_with("60,"));
    for value in ["10", "60"] {
        let sub = dir.path().join(format!("env.rh={value}"));
        let s = summary(&sub);
        assert_eq!(
            s["scene"]["env"]["rh"].as_f64(),
            Some(value.parse().unwrap())
        );
    }
    assert!(dir.path().join("sweep.svg").is_file());
    // A bad value is refused before anything runs.
    let mut bad = vec!["sweep"];
    bad.extend_from_slice(SMALL);
    bad.extend_from_slice(&["--param", "env.rh", "--values", "10,150"]);
    let fresh = dir.path().join("bad");
    let o = aeolian(&bad, &fresh, None);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("env.rh = 150"));
    assert!(!fresh.exists(), "nothing may be written for a bad sweep");
}
