//! The error of the studies: the coupling library's ([`sim_driver::Error`]) and the physics
//! crates' errors as they are, and what the studies themselves refuse (a sweep's arguments, its
//! plan file, an unfinished gather, a trade-off's reference problem, a chart).
//!
//! As in `sim-driver`, an error that needs no word from the study is wrapped `transparent`, and a
//! variant that says where (a sweep point, a plan file) keeps the error it wraps as its source,
//! so that the chain a caller prints is the one it was before the studies had a typed error.

use std::path::PathBuf;

use sim_driver::scene::SceneError;

/// `Result` with this crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// What can go wrong in a study.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    // ----- The coupling library, the scene and the physics crates, as they say it -----
    /// A run, a bed, a splash shot or an output file of the coupling library.
    #[error(transparent)]
    Driver(#[from] sim_driver::Error),
    /// A scene the study built (a grid point, a strip) or read.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The bed generator refused a strip or failed.
    #[error(transparent)]
    Bed(#[from] bed_gen::BedError),
    /// The DEM refused a setting or a step.
    #[error(transparent)]
    Dem(#[from] dem::DemError),
    /// The charging model refused an impact or a setting.
    #[error(transparent)]
    Charging(#[from] charging::ChargingError),
    /// The wind column refused a setting or a step.
    #[error(transparent)]
    Wind(#[from] wind::WindError),
    /// The field solver refused its sources.
    #[error(transparent)]
    Field(#[from] efield::FieldError),
    /// The flight trade-off's reference hop could not be flown.
    #[error(transparent)]
    Flight(#[from] crate::tradeoff::flight::FlightFailure),
    /// The one-thread pool of a timed measurement could not be started.
    #[error(transparent)]
    ThreadPool(#[from] rayon::ThreadPoolBuildError),

    // ----- Files and charts -----
    /// A file or folder could not be read, written, created, moved or resolved.
    #[error("cannot {action} {}", path.display())]
    Io {
        /// What was being done, as a verb phrase (`remove`, `resolve`).
        action: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A chart could not be drawn (plotters' error, whose type depends on the backend, as text).
    #[error("plot: {0}")]
    Plot(String),
    /// A point's results could not be written as RON.
    #[error("cannot serialize a point's results")]
    SerializeResults(#[source] ron::Error),

    // ----- A sweep -----
    /// The arguments of a sweep do not make a sweep (no parameter, a list given twice, ...).
    #[error("{0}")]
    Arguments(String),
    /// `--slurm` cannot write scripts for this folder or binary (a path #SBATCH cannot hold).
    #[error("--slurm: {0}")]
    Slurm(String),
    /// A grid point's values cannot be applied to the base scene.
    #[error("grid point {values}")]
    GridPoint {
        /// `env.rh=5, wind.u_star=0.3`.
        values: String,
        /// What `--set` says.
        source: SceneError,
    },
    /// A seed of a point past `u64::MAX`.
    #[error("seed {seed} + {offset} does not fit in 64 bits")]
    SeedOverflow {
        /// The scene's seed.
        seed: u64,
        /// The point's offset from it.
        offset: u64,
    },
    /// A point's scene that does not validate.
    #[error("{point} has an invalid scene")]
    InvalidPoint {
        /// The point, as [`crate::sweep::plan::Point::describe`] says it.
        point: String,
        /// What validation says.
        source: SceneError,
    },
    /// The points of a sweep must share `field.heights` (the columns of `sweep.csv`).
    #[error(
        "{point} has the output heights {heights:?}, point 0 {first:?}: the points of a sweep \
         must share field.heights (the columns of sweep.csv)"
    )]
    HeightsDiffer {
        /// The point.
        point: String,
        /// Its heights \[m\].
        heights: Vec<f64>,
        /// Point 0's \[m\].
        first: Vec<f64>,
    },
    /// A point's run failed (its folder, its checkpoint, the run, its files).
    #[error("{point}")]
    Point {
        /// The point.
        point: String,
        /// What failed (boxed: the coupling library's error is large).
        source: Box<sim_driver::Error>,
    },
    /// `--resume DIR` on a folder that is not there.
    #[error("--resume {}: no such folder", dir.display())]
    NoSuchFolder {
        /// The folder.
        dir: PathBuf,
    },
    /// `--resume DIR` on a folder without a plan.
    #[error(
        "--resume {}: not a planned sweep (it has no {}; a sweep writes it when it starts: \
         `aeolian sweep [SCENE] --param PATH --values ... --out DIR`)",
        dir.display(),
        crate::sweep::plan::PLAN_FILE
    )]
    NotASweep {
        /// The folder.
        dir: PathBuf,
    },
    /// A plan file that does not parse.
    #[error("--resume {}: the plan is unreadable", dir.display())]
    PlanUnreadable {
        /// The sweep's folder.
        dir: PathBuf,
        /// Where in the plan file (boxed: the parser's error is large, and this is rare).
        source: Box<RonSyntax>,
    },
    /// A plan written by a build with another layout.
    #[error("{}: plan format {found}, this build reads format {expected}", file.display())]
    PlanFormat {
        /// The plan file.
        file: PathBuf,
        /// Its format.
        found: u32,
        /// This build's.
        expected: u32,
    },
    /// A plan that parses but cannot be a sweep's (edited by hand).
    #[error("{}: {reason}", file.display())]
    PlanInvalid {
        /// The plan file.
        file: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// A plan whose points cannot be derived.
    #[error("the plan in {}", file.display())]
    PlanPoints {
        /// The plan file.
        file: PathBuf,
        /// Why ([`Error::GridPoint`] or [`Error::SeedOverflow`]).
        source: Box<Error>,
    },
    /// `--gather` while points are open: nothing is gathered.
    #[error("{}", unfinished(open, *total, dir, indices))]
    Unfinished {
        /// Each open point: `point 3 (env.rh=50, seed 2) in env.rh=50_seed=2: not started`.
        open: Vec<String>,
        /// Points of the sweep.
        total: usize,
        /// The sweep's folder.
        dir: PathBuf,
        /// Indices of the open points (for `sbatch --array=`).
        indices: Vec<usize>,
    },

    // ----- The trade-off and charging studies -----
    /// A trade-off's reference problem (its strip, its parameters) cannot be set up.
    #[error("{what}")]
    TradeoffSetup {
        /// Which problem.
        what: String,
        /// Why.
        source: Box<Error>,
    },
    /// The run trade-off was given its methods without brute force first.
    #[error("the run trade-off needs brute force first, as its reference")]
    NoReference,
    /// The stiffness trade-off's reference (the scene's k_n at t_c/40) stopped: nothing to
    /// compare with.
    #[error("the stiffness stage's reference (k_n = {k_n} N/m at t_c/40) stopped: {why}")]
    ReferenceStopped {
        /// Its stiffness \[N/m\].
        k_n: f64,
        /// The DEM's message (the splash's, the run's, or both).
        why: String,
    },
    /// The head-on collision did not end within its step budget.
    #[error("{law}: no complete collision at dt = {dt:e} s within {max_steps} steps")]
    NoCollision {
        /// The contact law.
        law: &'static str,
        /// The step \[s\].
        dt: f64,
        /// The budget.
        max_steps: u64,
    },
    /// A table isotherm that covers none of the humidity grid of `aeolian charge`.
    #[error(
        "charging.isotherm covers RH [{lo}, {hi}] %, which leaves no humidity of the grid \
         [{min}, {max}] % to tabulate"
    )]
    NoHumidity {
        /// The isotherm's lowest RH [%].
        lo: f64,
        /// Its highest [%].
        hi: f64,
        /// The grid's lowest [%].
        min: f64,
        /// Its highest [%].
        max: f64,
    },
}

impl Error {
    /// An I/O error on `path` while doing `action` (a verb phrase: `cannot {action} {path}`).
    pub fn io(
        action: &'static str,
        path: impl Into<PathBuf>,
    ) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| Self::Io {
            action,
            path,
            source,
        }
    }

    /// `self` as the failure of setting up the trade-off's problem `what`.
    pub(crate) fn setup(what: impl Into<String>) -> impl FnOnce(Error) -> Self {
        move |e| Self::TradeoffSetup {
            what: what.into(),
            source: Box::new(e),
        }
    }
}

/// A RON file that does not parse: the file, and where in it (`sweep.ron:1:20-2:1: Expected …`).
#[derive(Debug, thiserror::Error)]
#[error("{}:{error}", file.display())]
pub struct RonSyntax {
    /// The file.
    pub file: PathBuf,
    /// What the parser says, with the span.
    pub error: ron::error::SpannedError,
}

/// The message of [`Error::Unfinished`]: the open points (the first 20), and how to run them.
fn unfinished(open: &[String], total: usize, dir: &std::path::Path, indices: &[usize]) -> String {
    const SHOWN: usize = 20;
    let mut list: Vec<String> = open.iter().take(SHOWN).cloned().collect();
    if open.len() > SHOWN {
        list.push(format!("and {} more", open.len() - SHOWN));
    }
    let indices: Vec<String> = indices.iter().map(ToString::to_string).collect();
    format!(
        "{} of {total} points of the sweep in {dir} are not finished, nothing was gathered:\n  {}\n\
         run them with `aeolian sweep --resume {dir}` (or `--point I` each; on Slurm: `sbatch \
         --array={} sweep.sbatch`), then gather again",
        open.len(),
        list.join("\n  "),
        indices.join(","),
        dir = dir.display(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Variants stay small: a `Result` of this error is returned by every study function.
    #[test]
    fn the_error_is_small() {
        assert!(size_of::<Error>() <= 128, "{}", size_of::<Error>());
    }
}
