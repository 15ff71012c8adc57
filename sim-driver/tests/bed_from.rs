//! `domain.bed_from`: a scene starts from a LAMMPS `atom_style sphere` data file. A relative path
//! in a scene file is resolved against the scene file's folder (not the working directory); a
//! `--set` value against the working directory. The file is checked against the scene (period
//! against `domain.length`, densities against `grains.density`), and the DEM's size range is
//! widened to the file's grains, so a bed of other sizes than `grains.size` is accepted as made.

use std::path::{Path, PathBuf};

use sim_driver::scene::SceneError;
use sim_driver::scene::SceneSource;

const DATA: &str = "\
bed made elsewhere

3 atoms
1 atom types
0 0.01 xlo xhi
0 0.01 ylo yhi
-1e-4 1e-4 zlo zhi

Atoms # sphere

1 1 1e-4 2650 0.001 0.00005 0 0 0 0
2 1 2.5e-4 2650 0.003 0.000125 0 0 0 0
3 1 3e-4 2650 0.0095 0.00015 0 0 0 0

Velocities

1 0.01 0 0 0 0 3.0
2 0 0 0 0 0 0
3 0 0 0 0 0 0
";

fn folder() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("beds")).unwrap();
    std::fs::write(dir.path().join("beds/small.data"), DATA).unwrap();
    std::fs::write(
        dir.path().join("scene.ron"),
        "(domain: (length: 0.01, bed_from: \"beds/small.data\"), \
          grains: (size: Uniform(min: 2e-4, max: 3e-4)), init: (injected: 200.0))",
    )
    .unwrap();
    dir
}

fn args(scene: &Path, set: &[&str]) -> SceneSource {
    SceneSource {
        scene: Some(scene.to_path_buf()),
        set: set.iter().map(|s| s.to_string()).collect(),
    }
}

#[test]
fn a_relative_path_is_resolved_against_the_scene_folder() {
    let dir = folder();
    // The working directory of the test is the crate's, not `dir`.
    assert!(!Path::new("beds/small.data").exists());
    let params = args(&dir.path().join("scene.ron"), &[]).params().unwrap();
    let imported = params.bed_from.as_ref().unwrap();
    assert_eq!(imported.path, dir.path().join("beds/small.data"));
    assert_eq!(
        params.scene.domain.bed_from.as_deref(),
        Some(dir.path().join("beds/small.data").as_path()),
        "summary.json shows the resolved path"
    );
    let report = sim_driver::bed::build(&params, &mut |_| {}).unwrap();
    assert_eq!(report.bed.len(), 3);
    let g = report.imported.as_ref().unwrap();
    assert_eq!(g.velocities[0].x, 0.01);
    assert_eq!(g.spins[0], 3.0);
    assert_eq!(report.bed.radii[0], 5e-5);
}

#[test]
fn the_dem_size_range_covers_the_file() {
    let dir = folder();
    let params = args(&dir.path().join("scene.ron"), &[]).params().unwrap();
    // grains.size says 0.2-0.3 mm; the file has a 0.1 mm grain: the DEM accepts it, and its
    // contact step bound is the one of the lighter pair.
    assert_eq!(params.dem.scene().r_min, 5e-5);
    assert_eq!(params.dem.scene().r_max, 1.5e-4);
    let sim = sim_driver::saltation::Simulation::new(
        &params,
        &sim_driver::bed::build(&params, &mut |_| {}).unwrap(),
    )
    .unwrap();
    assert_eq!(sim.bed().len(), 3 + 2, "the bed and the injected grains");
}

#[test]
fn set_values_are_relative_to_the_working_directory() {
    let dir = folder();
    let scene = dir.path().join("scene.ron");
    let absolute: PathBuf = dir.path().join("beds/small.data");
    let ok = args(
        &scene,
        &[&format!("domain.bed_from=\"{}\"", absolute.display())],
    );
    assert!(ok.params().is_ok());
    let relative = args(&scene, &["domain.bed_from=\"beds/small.data\""]);
    match relative.params().unwrap_err() {
        SceneError::Invalid { path, value, .. } => {
            assert_eq!(path, "domain.bed_from");
            assert_eq!(value, "beds/small.data");
        }
        other => panic!("{other}"),
    }
}

#[test]
fn a_scene_that_does_not_match_the_file_is_refused() {
    let dir = folder();
    let scene = dir.path().join("scene.ron");
    let cases = [
        ("domain.length=0.02", "domain.length", "0.01"),
        ("grains.density=2500", "grains.density", "line 11"),
    ];
    for (set, field, words) in cases {
        match args(&scene, &[set]).params().unwrap_err() {
            SceneError::Invalid { path, reason, .. } => {
                assert_eq!(path, field);
                assert!(reason.contains(words), "{reason}");
            }
            other => panic!("{other}"),
        }
    }
    std::fs::write(
        dir.path().join("beds/small.data"),
        DATA.replace("3 atoms", "4 atoms"),
    )
    .unwrap();
    let e = args(&scene, &[]).params().unwrap_err().to_string();
    assert!(
        e.contains("domain.bed_from") && e.contains("says 4 atoms"),
        "{e}"
    );
}
