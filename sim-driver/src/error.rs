//! The error of the coupling library: every way a scene, a bed, a run, a splash table or a
//! checkpoint can fail, as one enum a caller matches on (the command line prints it; a sweep
//! records it per point; a test asserts which it got).
//!
//! Two rules keep the messages what they were when this crate used `anyhow`:
//!
//! - an error of a physics crate (or of the scene) that needs no word from the driver is wrapped
//!   `transparent`: its message and its causes are the whole story;
//! - where the driver adds where or what it was doing (the grain, the time, the file), the variant
//!   says that and keeps the error it wraps as its [`source`](std::error::Error::source), so that
//!   a caller printing the chain (the binary: `error: …`, then `caused by: …`) prints both, and
//!   one matching on the variant still reaches the physics crate's error.

use std::path::PathBuf;

use glam::DVec2;

use crate::scene::SceneError;

/// `Result` with this crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// What can go wrong in the coupling library.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    // ----- The scene and the physics crates, as they say it -----
    /// The scene cannot be used (a file, an override or a value: the error says which).
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The bed generator failed. Scene validation turns the generator's configuration errors into
    /// [`SceneError`]s, so what reaches this is a generation that did not succeed.
    #[error("bed generation failed")]
    Bed(#[from] bed_gen::BedError),
    /// The DEM refused a grain or a step.
    #[error(transparent)]
    Dem(#[from] dem::DemError),
    /// The charging model refused an impact, a collision or a leakage step.
    #[error(transparent)]
    Charging(#[from] charging::ChargingError),
    /// The wind column refused a step.
    #[error(transparent)]
    Wind(#[from] wind::WindError),
    /// The field solver refused its sources.
    #[error(transparent)]
    Field(#[from] efield::FieldError),
    /// A splash table built from shots is not a valid table.
    #[error(transparent)]
    Splash(#[from] splash::TableError),

    // ----- Files -----
    /// A file or folder could not be read, written, created or moved.
    #[error("cannot {action} {}", path.display())]
    Io {
        /// What was being done, as a verb phrase (`create the output folder`).
        action: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// An output path without a file name (`/`, `..`).
    #[error("an output path needs a file name")]
    NoFileName {
        /// The path given.
        path: PathBuf,
    },
    /// A caller's charts ([`crate::job::Charts`]) failed; their error as they said it.
    #[error(transparent)]
    Charts(Box<dyn std::error::Error + Send + Sync>),

    // ----- Building a run -----
    /// The worker thread pool (`run.threads`) could not be started.
    #[error("cannot start the worker threads")]
    ThreadPool(#[from] rayon::ThreadPoolBuildError),
    /// The bed's grains cannot be put into a DEM world.
    #[error("the bed does not fit the DEM")]
    BedDoesNotFit(#[source] dem::DemError),
    /// A grain of an imported bed (`domain.bed_from`) that the DEM refuses.
    #[error("grain {grain} of {}", file.display())]
    ImportedGrain {
        /// Index of the grain (its order in the file).
        grain: usize,
        /// The bed file.
        file: PathBuf,
        /// What the DEM says.
        source: dem::DemError,
    },

    // ----- A run that stops -----
    /// A stage of the coupled step failed at simulated time `t`; the run stops there.
    #[error("{stage} at t = {t:.6} s")]
    Stopped {
        /// Which stage, and which grains.
        stage: Stage,
        /// Simulated time \[s\].
        t: f64,
        /// What the stage said.
        source: Box<Error>,
    },
    /// A grain outside the periodic domain (x in [0, L), y ≥ 0) or not finite: the step went
    /// unstable.
    #[error("grain {grain} left the domain at t = {t:.6} s: position {position}")]
    LeftDomain {
        /// The grain.
        grain: usize,
        /// Simulated time \[s\].
        t: f64,
        /// Where it was \[m\].
        position: DVec2,
    },
    /// A grain a splash bed cannot hold (not finite, or of radius ≤ 0).
    #[error("a grain at {position} of radius {radius} with velocity {velocity}")]
    InvalidGrain {
        /// Its centre \[m\].
        position: DVec2,
        /// Its radius \[m\].
        radius: f64,
        /// Its velocity \[m/s\].
        velocity: DVec2,
    },
    /// The flight integrator gave a splash bed's grain a non-finite position or velocity.
    #[error("grain {grain}: the flight integrator returned a non-finite state")]
    NonFiniteFlight {
        /// The grain.
        grain: usize,
    },
    /// Ctrl-C ([`crate::job::interrupt`]): the run saved a checkpoint and stopped.
    #[error("interrupted at t = {t:.4} s (checkpoint in {})", dir.display())]
    Interrupted {
        /// Simulated time of the checkpoint \[s\].
        t: f64,
        /// The run's folder.
        dir: PathBuf,
    },

    // ----- Checkpoints -----
    /// The checkpoint in a run's folder cannot be resumed from.
    #[error("cannot resume from {}", dir.display())]
    Resume {
        /// The run's folder.
        dir: PathBuf,
        /// Why ([`Error::Io`] or [`Error::Checkpoint`]).
        source: Box<Error>,
    },
    /// A checkpoint that is damaged or does not fit the scene.
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),

    // ----- The splash bed: its table and its shots -----
    /// No folder to cache a measured splash table in.
    #[error(
        "no cache folder for the splash table: set AEOLIAN_CACHE (or HOME), or give \
         bed.splash.table a file made by `aeolian splash --table`"
    )]
    NoCacheFolder,
    /// `bed.splash.table` names a file that is not there (an explicit table is never measured:
    /// the user named a file).
    #[error(
        "bed.splash.table = {}: no such file (make one with `aeolian splash --table`, or leave \
         bed.splash.table unset to measure one into the cache)",
        path.display()
    )]
    TableMissing {
        /// The file.
        path: PathBuf,
    },
    /// A splash table file (`bed.splash.table` or the cache's) that cannot be read.
    #[error("bed.splash.table: cannot read {}", path.display())]
    TableUnreadable {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A splash table file that is refused: truncated, of another format, altered, or made for
    /// another scene (the [`splash::TableError`] says which).
    #[error("bed.splash.table = {}", path.display())]
    TableRefused {
        /// The file.
        path: PathBuf,
        /// Why.
        source: splash::TableError,
    },
    /// The strip a splash table is measured on is not a valid scene.
    #[error("the splash table's strip of the scene's bed")]
    TableStrip(#[source] SceneError),
    /// The DEM failed while the bed of a splash experiment settled.
    #[error("settling the bed")]
    Settle(#[source] dem::DemError),
    /// The DEM failed during a shot into the settled bed.
    #[error("shot {shot} (speed {speed} m/s, angle {angle}°, x = {x:.6} m)")]
    Shot {
        /// The shot's number at its condition.
        shot: u64,
        /// Impact speed \[m/s\].
        speed: f64,
        /// Impact angle below the horizontal \[degrees\].
        angle: f64,
        /// Where it was aimed \[m\].
        x: f64,
        /// What the DEM says (boxed: it is large, and this is rare).
        source: Box<dem::DemError>,
    },
    /// A shot's grain that never reached the bed.
    #[error(
        "shot {shot}: the grain fired at x = {x:.6} m never reached the bed within {t_max:.3} s"
    )]
    ShotMissed {
        /// The shot's number at its condition.
        shot: u64,
        /// Where it was aimed \[m\].
        x: f64,
        /// How long it was followed \[s\].
        t_max: f64,
    },
    /// A ballistic shot that cannot arrive at its impact velocity: a grain starting above the bed
    /// falls faster than that.
    #[error(
        "--speed {speed} --angle {angle}: the vertical impact speed v sin θ = {vertical:.3e} m/s \
         is less than a grain falling from above the bed ({height:.2e} m up) already has: raise \
         --speed or --angle"
    )]
    ImpactTooSlow {
        /// Impact speed \[m/s\].
        speed: f64,
        /// Impact angle \[degrees\].
        angle: f64,
        /// Its vertical component \[m/s\].
        vertical: f64,
        /// The height the grain starts above its impact point \[m\].
        height: f64,
    },
    /// Splash shots need gravity straight down.
    #[error("aeolian splash needs gravity along −y (dem.gravity = {gravity})")]
    SplashGravity {
        /// `dem.gravity` \[m/s²\].
        gravity: DVec2,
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

    /// `self` as the failure of `stage` at simulated time `t`.
    pub fn stopped(self, stage: Stage, t: f64) -> Self {
        Self::Stopped {
            stage,
            t,
            source: Box::new(self),
        }
    }
}

/// The stage of the coupled step that failed ([`Error::Stopped`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Stage {
    /// The bed model's advance (the DEM, or the splash bed).
    Bed,
    /// The wind column's step.
    Wind,
    /// The charge of a grain's impact on the bed.
    Impact {
        /// The airborne grain.
        grain: usize,
    },
    /// The charge exchanged by two airborne grains.
    Collision {
        /// The lower index.
        a: usize,
        /// The higher index.
        b: usize,
    },
    /// A grain's charge leaking away (`charging.leakage`).
    Leakage {
        /// The grain.
        grain: usize,
    },
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Bed => write!(f, "the bed model stopped"),
            Self::Wind => write!(f, "the wind column stopped"),
            Self::Impact { grain } => write!(f, "charging grain {grain}"),
            Self::Collision { a, b } => write!(f, "charging the collision of grains {a} and {b}"),
            Self::Leakage { grain } => write!(f, "leakage of grain {grain}"),
        }
    }
}

/// A checkpoint that cannot be used: damaged, of another build, or not of this scene.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CheckpointError {
    /// The file is not a whole checkpoint of this build's format.
    #[error("the checkpoint {} is unusable: {problem}", path.display())]
    Unusable {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        problem: CheckpointProblem,
    },
    /// The state could not be encoded.
    #[error("cannot serialize the checkpoint")]
    Encode(#[source] postcard::Error),
    /// A sweep point's checkpoint made for another scene than the point's.
    #[error(
        "{} is a checkpoint of another scene than this run's: remove it to start again",
        path.display()
    )]
    OtherScene {
        /// The file.
        path: PathBuf,
    },
    /// The scene saved in the checkpoint no longer validates (a stricter build).
    #[error("the checkpoint's scene")]
    Scene(#[source] SceneError),
    /// The DEM refuses the saved world.
    #[error("the checkpoint's DEM world")]
    Dem(#[source] dem::DemError),
    /// A saved splash bed, and a scene with a DEM bed.
    #[error("the checkpoint holds a Splash bed, the scene has bed.model = Dem")]
    SplashBedInDemScene,
    /// A saved splash bed drawing from another splash function than the scene's.
    #[error("the checkpoint was made with the splash function {saved}, the scene has {scene}")]
    SplashFunction {
        /// The saved function's identity.
        saved: String,
        /// The scene's.
        scene: String,
    },
    /// Saved parts that do not fit each other or the scene (lengths, the wind grid).
    #[error("{0}")]
    Inconsistent(String),
}

/// Why a checkpoint file is unusable ([`CheckpointError::Unusable`]).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum CheckpointProblem {
    /// Not an aeolian checkpoint at all.
    #[error("it is not an aeolian checkpoint (wrong header)")]
    NotACheckpoint,
    /// Written by a build with another payload layout.
    #[error("format {found}, this build reads format {expected}")]
    Format {
        /// The file's format.
        found: u32,
        /// This build's.
        expected: u32,
    },
    /// Fewer (or more) payload bytes than the header says: cut short.
    #[error("{found} payload bytes where the header says {expected} (truncated?)")]
    Truncated {
        /// Payload bytes in the file.
        found: usize,
        /// What the header says.
        expected: usize,
    },
    /// The payload does not match its CRC-32.
    #[error("its checksum does not match (the file was damaged)")]
    Checksum,
    /// The payload does not decode as a run's state.
    #[error("cannot decode it: {0}")]
    Decode(postcard::Error),
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Variants stay small: a `Result` of this error is returned by every step.
    #[test]
    fn the_error_is_small() {
        assert!(size_of::<Error>() <= 128, "{}", size_of::<Error>());
    }

    #[test]
    fn a_stopped_stage_says_where_and_keeps_the_cause() {
        let cause = Error::NonFiniteFlight { grain: 3 };
        let e = cause.stopped(Stage::Bed, 0.125);
        assert_eq!(e.to_string(), "the bed model stopped at t = 0.125000 s");
        let source = std::error::Error::source(&e).map(ToString::to_string);
        assert_eq!(
            source.as_deref(),
            Some("grain 3: the flight integrator returned a non-finite state")
        );
    }
}
