//! The plan of a sweep: the base scene, the swept parameters with their values, the seeds; the
//! grid of points it spans (their order, seeds and folders); `sweep.ron`, the file that keeps it.
//!
//! The plan is the one source of truth of a sweep: `sweep --resume DIR`, `--point I` and
//! `--gather` read it back and derive the same points, so a sweep planned here and run on a
//! cluster gives the files of one run on this machine. Every point's scene is validated before
//! anything is written.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::RonSyntax;
use crate::{Error, Result};
use sim_driver::output::OutDir;
use sim_driver::scene::{Scene, SceneParams, ron_options};

/// Refuses a sweep's arguments with `format!`'s message ([`Error::Arguments`]).
macro_rules! refuse {
    ($($message:tt)*) => {
        return Err(Error::Arguments(format!($($message)*)))
    };
}

/// The plan file in a sweep's folder.
pub const PLAN_FILE: &str = "sweep.ron";
/// The resolved scene of a point, in its folder (`aeolian run <folder>/scene.ron` reruns it).
pub const SCENE_FILE: &str = "scene.ron";
/// The marker of a finished point, in its folder: its results, written last and atomically.
pub const DONE_FILE: &str = "point.done";
/// Version of the layout of `sweep.ron`; other versions are refused.
const FORMAT: u32 = 1;
/// At most this many swept parameters (a grid of values × values).
pub const MAX_AXES: usize = 2;

/// One swept parameter: a scene path and its values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// The scene path, as `--set` writes it (`env.rh`).
    pub param: String,
    /// The values, RON as given (`"5"`, `"Hertz(youngs_modulus: 1e8)"`).
    pub values: Vec<String>,
}

/// What `sweep.ron` holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    /// Layout version of this file.
    pub format: u32,
    /// The swept parameters, at most [`MAX_AXES`]; the first varies slowest.
    pub axes: Vec<Axis>,
    /// Seeds per grid point (`scene.seed`, `+1`, ...); `None`: the scene's seed only, and the
    /// columns of a sweep without `--seeds`.
    pub seeds: Option<u64>,
    /// The base scene, `--set` overrides applied and `domain.bed_from` made absolute.
    pub scene: Scene,
}

/// One run of the sweep.
#[derive(Clone, Debug)]
pub struct Point {
    /// Position in the grid (0-based): `(cell * seeds) + k`, cells in the order of the values,
    /// the first parameter slowest.
    pub index: usize,
    /// Index of the grid cell (the combination of values).
    pub cell: usize,
    /// Its value of each swept parameter.
    pub values: Vec<String>,
    /// Its seed.
    pub seed: u64,
    /// Its folder, relative to the sweep's.
    pub folder: String,
    /// Its resolved scene (not yet validated; see [`Point::params`]).
    pub scene: Scene,
}

/// A planned sweep: the plan, its points, its folder.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// The plan.
    pub plan: Plan,
    /// Every point, in index order.
    pub points: Vec<Point>,
    /// The sweep's folder (absolute).
    pub dir: OutDir,
}

/// Splits a `--values` list at the commas outside brackets and quotes, so that a RON value may
/// hold commas: `Hertz(youngs_modulus: 1e8, x: 2),Linear` is two values.
pub fn split_values(list: &str) -> Vec<String> {
    let mut values = Vec::new();
    let mut current = String::new();
    let (mut depth, mut quoted, mut escaped) = (0i32, false, false);
    for c in list.chars() {
        if quoted {
            current.push(c);
            match (escaped, c) {
                (true, _) => escaped = false,
                (false, '\\') => escaped = true,
                (false, '"') => quoted = false,
                _ => {}
            }
            continue;
        }
        match c {
            '"' => quoted = true,
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            ',' if depth <= 0 => {
                values.push(current.trim().to_string());
                current.clear();
                continue;
            }
            _ => {}
        }
        current.push(c);
    }
    values.push(current.trim().to_string());
    values
}

/// The axes of `--param`/`--values` pairs, refused with a clear message when they do not make a
/// grid: no `--param`, more than two, a `--param` without its `--values` (or the reverse), an
/// empty list or value, a value or a parameter given twice.
pub fn axes(params: &[String], values: &[String]) -> Result<Vec<Axis>> {
    if params.is_empty() {
        refuse!(
            "give the parameter to sweep: --param PATH --values A,B,... (e.g. --param env.rh --values 5,10,20), or --resume DIR"
        );
    }
    if params.len() > MAX_AXES {
        refuse!(
            "--param is given {} times: a sweep is over one parameter or a grid of two",
            params.len()
        );
    }
    if params.len() != values.len() {
        refuse!(
            "each --param needs its own --values list: {} --param, {} --values",
            params.len(),
            values.len()
        );
    }
    let mut seen = HashSet::new();
    let mut axes = Vec::new();
    for (param, list) in params.iter().zip(values) {
        let param = param.trim().to_string();
        if param.is_empty() {
            refuse!("--param: give a scene path, e.g. env.rh");
        }
        if !seen.insert(param.clone()) {
            refuse!("--param {param} is given twice: sweep two different parameters");
        }
        let values = split_values(list);
        if values.iter().all(String::is_empty) {
            refuse!("--values of --param {param}: give at least one value");
        }
        if values.iter().any(String::is_empty) {
            refuse!("--values of --param {param} = `{list}`: an empty value between commas");
        }
        let mut distinct = HashSet::new();
        for v in &values {
            if !distinct.insert(v) {
                refuse!("--values of --param {param}: {v} is given twice");
            }
        }
        axes.push(Axis { param, values });
    }
    Ok(axes)
}

/// A value as a file-system-safe folder name part.
fn clean(value: &str) -> String {
    value
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || ".-_".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

impl Plan {
    /// The plan of a new sweep, checked (see [`axes`]); the points are validated by
    /// [`Plan::points`].
    pub fn new(scene: Scene, axes: Vec<Axis>, seeds: Option<u64>) -> Result<Self> {
        if seeds == Some(0) {
            refuse!("--seeds 0: give at least one seed");
        }
        if seeds.is_some() && axes.iter().any(|a| a.param == "seed") {
            refuse!(
                "--param seed with --seeds: the seeds of a point are the scene's seed, seed + 1, ...; sweep one or the other"
            );
        }
        Ok(Self {
            format: FORMAT,
            axes,
            seeds,
            scene,
        })
    }

    /// Number of seeds per grid cell.
    pub fn seeds_per_cell(&self) -> usize {
        self.seeds.unwrap_or(1) as usize
    }

    /// Number of grid cells (combinations of values).
    pub fn cells(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// Whether the files have the columns of a sweep without seeds (one run per value).
    pub fn legacy(&self) -> bool {
        self.seeds.is_none()
    }

    /// The values of grid cell `cell`, one per axis.
    pub fn cell_values(&self, cell: usize) -> Vec<String> {
        let mut rest = cell;
        let mut values = vec![String::new(); self.axes.len()];
        for (k, axis) in self.axes.iter().enumerate().rev() {
            values[k] = axis.values[rest % axis.values.len()].clone();
            rest /= axis.values.len();
        }
        values
    }

    /// Every point of the grid with its resolved scene (overrides applied, seed set), not yet
    /// validated. A value that is not a value of its parameter (`--set` refuses it) is an error
    /// naming the point.
    pub fn points(&self) -> Result<Vec<Point>> {
        let per_cell = self.seeds_per_cell();
        let mut points = Vec::with_capacity(self.cells() * per_cell);
        for cell in 0..self.cells() {
            let values = self.cell_values(cell);
            let mut scene = self.scene.clone();
            let overrides: Vec<String> = self
                .axes
                .iter()
                .zip(&values)
                .map(|(a, v)| format!("{}={v}", a.param))
                .collect();
            scene
                .apply_overrides(&overrides)
                .map_err(|source| Error::GridPoint {
                    values: describe_values(self, &values),
                    source,
                })?;
            for k in 0..per_cell {
                let mut scene = scene.clone();
                if self.seeds.is_some() {
                    scene.seed = scene
                        .seed
                        .checked_add(k as u64)
                        .ok_or(Error::SeedOverflow {
                            seed: scene.seed,
                            offset: k as u64,
                        })?;
                }
                let mut folder: Vec<String> = self
                    .axes
                    .iter()
                    .zip(&values)
                    .map(|(a, v)| format!("{}={}", a.param, clean(v)))
                    .collect();
                if self.seeds.is_some() {
                    folder.push(format!("seed={}", scene.seed));
                }
                points.push(Point {
                    index: points.len(),
                    cell,
                    values: values.clone(),
                    seed: scene.seed,
                    folder: folder.join("_"),
                    scene,
                });
            }
        }
        // Two values that differ only in characters a folder name cannot hold would share a
        // folder: give those the point's index too.
        let mut count: HashMap<String, usize> = HashMap::new();
        for p in &points {
            *count.entry(p.folder.clone()).or_default() += 1;
        }
        for p in &mut points {
            if count[&p.folder] > 1 {
                p.folder = format!("{}_p{}", p.folder, p.index);
            }
        }
        Ok(points)
    }

    /// The plan as RON, with a comment that says what it is.
    pub(super) fn to_ron(&self) -> String {
        let pretty = ron::ser::PrettyConfig::default()
            .struct_names(false)
            .indentor("    ".to_string());
        let body = ron_options()
            .to_string_pretty(self, pretty)
            .expect("a plan always serializes");
        format!(
            "// The plan of an `aeolian sweep`, written when it started: the base scene (overrides\n\
             // applied), the swept parameters and their values, the seeds per grid point.\n\
             // `aeolian sweep --resume DIR` (and `--point I`, `--gather`) read it; do not edit it.\n\
             {body}\n"
        )
    }
}

/// `env.rh=5, wind.u_star=0.3` for the values of a cell.
fn describe_values(plan: &Plan, values: &[String]) -> String {
    plan.axes
        .iter()
        .zip(values)
        .map(|(a, v)| format!("{}={v}", a.param))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Point {
    /// `point 3 (env.rh=5, seed 2)`, for messages.
    pub fn describe(&self, plan: &Plan) -> String {
        let mut what = describe_values(plan, &self.values);
        if plan.seeds.is_some() {
            what.push_str(&format!(", seed {}", self.seed));
        }
        format!("point {} ({what})", self.index)
    }

    /// The point's validated scene; an invalid one names the point and the field.
    pub fn params(&self, plan: &Plan) -> Result<SceneParams> {
        self.scene.validate().map_err(|source| Error::InvalidPoint {
            point: self.describe(plan),
            source,
        })
    }
}

/// Makes a relative `domain.bed_from` absolute (against the working directory), so that the
/// points find the bed wherever they run.
fn absolute_bed_from(scene: &mut Scene) -> Result<()> {
    if let Some(p) = &scene.domain.bed_from
        && p.is_relative()
    {
        scene.domain.bed_from = Some(std::path::absolute(p).map_err(Error::io("resolve", p))?);
    }
    Ok(())
}

/// The base scene of a new sweep: the scene file (or the embedded scene) with `--set` applied,
/// `domain.bed_from` resolved as `aeolian run` resolves it and made absolute.
pub fn base_scene(file: Option<&Path>, set: &[String]) -> Result<Scene> {
    let mut scene = Scene::load(file)?;
    if let Some(file) = file {
        let folder = file.parent().unwrap_or(Path::new(""));
        scene.domain.resolve_bed_from(folder);
        scene.bed.resolve_table(folder);
    }
    scene.apply_overrides(set)?;
    absolute_bed_from(&mut scene)?;
    Ok(scene)
}

/// Validates every point of `plan` (all of them: a grid with one bad point is refused before
/// anything runs), and checks that they share the output heights (the columns of `sweep.csv`).
pub fn validate_all(plan: &Plan, points: &[Point]) -> Result<Vec<f64>> {
    let mut heights: Option<Vec<f64>> = None;
    for p in points {
        let params = p.params(plan)?;
        let h = params.field.heights().to_vec();
        match &heights {
            None => heights = Some(h),
            Some(first) if *first != h => {
                return Err(Error::HeightsDiffer {
                    point: p.describe(plan),
                    heights: h,
                    first: first.clone(),
                });
            }
            Some(_) => {}
        }
    }
    Ok(heights.unwrap_or_default())
}

impl Sweep {
    /// Opens the sweep planned in `dir` (its `sweep.ron`); the points are not validated here
    /// (each is when it runs).
    pub fn open(dir: &Path) -> Result<Self> {
        let file = dir.join(PLAN_FILE);
        if !dir.is_dir() {
            return Err(Error::NoSuchFolder {
                dir: dir.to_path_buf(),
            });
        }
        if !file.is_file() {
            return Err(Error::NotASweep {
                dir: dir.to_path_buf(),
            });
        }
        let text = std::fs::read_to_string(&file).map_err(Error::io("read", &file))?;
        let plan: Plan = match ron_options().from_str(&text) {
            Ok(plan) => plan,
            Err(error) => {
                return Err(Error::PlanUnreadable {
                    dir: dir.to_path_buf(),
                    source: Box::new(RonSyntax { file, error }),
                });
            }
        };
        let invalid = |reason: String| Error::PlanInvalid {
            file: file.clone(),
            reason,
        };
        if plan.format != FORMAT {
            return Err(Error::PlanFormat {
                file,
                found: plan.format,
                expected: FORMAT,
            });
        }
        if plan.axes.is_empty() || plan.axes.len() > MAX_AXES {
            return Err(invalid(format!(
                "{} swept parameters (1 or {MAX_AXES} allowed)",
                plan.axes.len()
            )));
        }
        if plan.axes.iter().any(|a| a.values.is_empty()) || plan.seeds == Some(0) {
            return Err(invalid("a parameter without values, or no seed".into()));
        }
        let points = plan.points().map_err(|e| Error::PlanPoints {
            file: file.clone(),
            source: Box::new(e),
        })?;
        let out = OutDir::create(std::path::absolute(dir).map_err(Error::io("resolve", dir))?)?;
        Ok(Self {
            plan,
            points,
            dir: out,
        })
    }

    /// The folder of a point.
    pub fn folder(&self, point: &Point) -> PathBuf {
        self.dir.file(&point.folder)
    }

    /// `env.rh` or `env.rh × wind.u_star`, with `× N seeds`.
    pub fn describe(&self) -> String {
        let mut what = self
            .plan
            .axes
            .iter()
            .map(|a| format!("{} ({} values)", a.param, a.values.len()))
            .collect::<Vec<_>>()
            .join(" × ");
        if let Some(n) = self.plan.seeds {
            what.push_str(&format!(" × {n} seeds"));
        }
        what
    }
}

/// Writes `path` through a temporary name and a rename (a reader never sees half of it), without
/// waiting for the disk.
pub(super) fn write_unsynced(path: &Path, bytes: &[u8]) -> Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy())
        .unwrap_or_default();
    let temporary = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    std::fs::write(&temporary, bytes).map_err(Error::io("write", &temporary))?;
    std::fs::rename(&temporary, path).map_err(Error::io("rename the temporary file to", path))
}

pub(super) fn remove_if_present(path: &Path) -> Result<()> {
    match std::fs::remove_file(path) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(Error::io("remove", path)(e)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_split_at_commas_outside_brackets_and_quotes() {
        assert_eq!(split_values("5, 10,20"), ["5", "10", "20"]);
        assert_eq!(
            split_values("Hertz(youngs_modulus: 1e8, x: 2),Linear"),
            ["Hertz(youngs_modulus: 1e8, x: 2)", "Linear"]
        );
        assert_eq!(
            split_values("[0.01, 0.02],[0.05]"),
            ["[0.01, 0.02]", "[0.05]"]
        );
        assert_eq!(
            split_values("\"a,b\",\"c\\\",d\""),
            ["\"a,b\"", "\"c\\\",d\""]
        );
        assert_eq!(split_values(""), [""]);
    }

    #[test]
    fn the_grid_runs_the_second_parameter_fastest_then_the_seeds() {
        let axes = axes(
            &["env.rh".into(), "wind.u_star".into()],
            &["5,50".into(), "0.3,0.4,0.5".into()],
        )
        .unwrap();
        let plan = Plan::new(Scene::default(), axes, Some(2)).unwrap();
        let points = plan.points().unwrap();
        assert_eq!(points.len(), 12);
        let p = &points[7];
        assert_eq!(
            (p.cell, p.values.clone(), p.seed),
            (3, vec!["50".into(), "0.3".into()], 2)
        );
        assert_eq!(p.folder, "env.rh=50_wind.u_star=0.3_seed=2");
        assert_eq!(p.scene.env.rh, 50.0);
        assert_eq!(p.scene.wind.u_star, 0.3);
    }

    #[test]
    fn without_seeds_the_folders_are_those_of_a_one_value_sweep() {
        let axes = axes(&["env.rh".into()], &["5,1e1".into()]).unwrap();
        let points = Plan::new(Scene::default(), axes, None)
            .unwrap()
            .points()
            .unwrap();
        let folders: Vec<&str> = points.iter().map(|p| p.folder.as_str()).collect();
        assert_eq!(folders, ["env.rh=5", "env.rh=1e1"]);
        assert!(points.iter().all(|p| p.seed == 1));
    }

    #[test]
    fn colliding_folder_names_get_the_point_index() {
        let axes = axes(
            &["domain.bed_from".into()],
            &["\"a b\",\"a_b\",\"c\"".into()],
        )
        .unwrap();
        let points = Plan::new(Scene::default(), axes, None)
            .unwrap()
            .points()
            .unwrap();
        let folders: Vec<&str> = points.iter().map(|p| p.folder.as_str()).collect();
        assert_eq!(
            folders,
            [
                "domain.bed_from=_a_b__p0",
                "domain.bed_from=_a_b__p1",
                "domain.bed_from=_c_"
            ]
        );
    }

    #[test]
    fn the_plan_round_trips_through_its_file() {
        let axes = axes(&["env.rh".into()], &["5,10".into()]).unwrap();
        let mut scene = Scene::default();
        scene.domain.length = 0.013;
        scene.wind.u_star = 0.1 + 0.2;
        let plan = Plan::new(scene, axes, Some(3)).unwrap();
        let back: Plan = ron_options().from_str(&plan.to_ron()).unwrap();
        assert_eq!(back, plan);
    }

    #[test]
    fn a_folder_that_is_not_a_sweep_is_refused_by_kind() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("missing");
        assert!(matches!(
            Sweep::open(&missing),
            Err(Error::NoSuchFolder { dir: d }) if d == missing
        ));
        assert!(matches!(
            Sweep::open(dir.path()),
            Err(Error::NotASweep { dir: d }) if d == dir.path()
        ));
        std::fs::write(dir.path().join(PLAN_FILE), "(format: 1, axes: [").unwrap();
        match Sweep::open(dir.path()) {
            Err(Error::PlanUnreadable { source, .. }) => {
                assert_eq!(source.file, dir.path().join(PLAN_FILE));
                // The cause names the file and the place in it, as `--resume` prints it.
                assert!(
                    source
                        .to_string()
                        .starts_with(&format!("{}:1:", dir.path().join(PLAN_FILE).display())),
                    "{source}"
                );
            }
            other => panic!("not an unreadable plan: {:?}", other.err()),
        }
        assert!(matches!(
            axes(&["env.rh".into()], &[]),
            Err(Error::Arguments(m)) if m.contains("1 --param, 0 --values")
        ));
    }
}
