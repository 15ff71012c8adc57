//! The scene's `bed` section: which bed model the coupled run talks to (DESIGN section 4b), and
//! for the `Splash` bed, where its splash statistics come from.
//!
//! ```ron
//! bed: (
//!     model: Dem,                 // or Splash
//!     splash: (                   // used by model: Splash only
//!         source: Table,          // Table (resample the shots) | Fitted | KokRenno2009
//!         table: None,            // or "table.json"; None: the cache (measured on first use)
//!         speeds: [0.1, 0.25, 0.5, 1.0, 1.5, 2.2, 3.2, 4.6],   // the table's grid [m/s]
//!         angles: [5.0, 10.0, 20.0, 35.0, 60.0, 90.0],    // [degrees below the horizontal]
//!         repeat: 10,             // shots per (speed, angle)
//!         rolling: (-1.0, 1.0),   // the impactors' spins, as fractions of rolling (−ω r/v)
//!         strip: 0.02,            // length of the bed the table's shots hit (m)
//!         seed: 1,                // of the table's bed and shots (not the run's seed)
//!         midair_collisions: true, // airborne grains collide with each other (hard spheres)
//!     ),
//!     rest_time: 0.002,           // (s) a landed grain that lies still this long is a bed grain
//! ),
//! ```
//!
//! `model` is a plain keyword (not `Splash(..)` with the options inside) so that
//! `--set bed.model=Splash` works, and a sweep can take `--param bed.model --values Dem,Splash`.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::SceneError;

/// Which bed model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum BedModelKind {
    /// The DEM bed, integrated (the default and the reference).
    #[default]
    Dem,
    /// The statistical splash bed (`bed.splash`).
    Splash,
}

/// Where a splash bed's statistics come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SplashSource {
    /// Measured shots of the scene's own DEM bed, resampled (`splash::TableResampler`).
    #[default]
    Table,
    /// The Kok & Renno forms with constants fitted to the table.
    Fitted,
    /// Kok & Renno 2009 (COMSALT's constants); no table is needed.
    KokRenno2009,
}

/// The splash table and how it is measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SplashConfig {
    /// Where the statistics come from.
    pub source: SplashSource,
    /// A table file (`aeolian splash --table` writes one; relative to the scene file's folder);
    /// `None`: the cache (`$AEOLIAN_CACHE`, else `$XDG_CACHE_HOME/aeolian`, else
    /// `~/.cache/aeolian`), measured there on first use.
    pub table: Option<PathBuf>,
    /// Impact speeds of the table's grid [m/s], ascending.
    pub speeds: Vec<f64>,
    /// Impact angles below the horizontal (degrees), ascending, in (0, 90].
    pub angles: Vec<f64>,
    /// Shots per (speed, angle).
    pub repeat: u32,
    /// The range of the impactors' spins, as fractions of rolling `−ω r / v` (+1: rolling the
    /// way it moves, −1 against): the `repeat` shots of a condition spin at the midpoints of
    /// `repeat` equal parts of it, and the resampler matches an impact's spin. A saltating grain
    /// arrives spinning from its last rebound (in a DEM run, 5–95 % of the impacts faster than
    /// 0.5 m/s at −0.76 to +0.94 of rolling), and its spin changes how high it rebounds
    /// (docs/validation.md section 2.6); `(0.0, 0.0)` fires every shot without spin.
    pub rolling: (f64, f64),
    /// Length of the strip of bed the shots hit (m) (the scene's bed depth and packing; periodic).
    pub strip: f64,
    /// Seed of the table's bed and shots. Not the run's `seed`: the table is part of the model,
    /// so every replica of a sweep (`--seeds`) draws from the same measured shots.
    pub seed: u64,
    /// Whether grains in the air collide with each other: binary hard-sphere collisions with the
    /// `dem` section's restitution and friction, found within each flight step (the DEM bed's
    /// airborne grains collide through its contacts; COMSALT has mid-air collisions too). With
    /// `modules.airborne_charging` they are charged. Not part of the table's key.
    pub midair_collisions: bool,
}

impl Default for SplashConfig {
    fn default() -> Self {
        Self {
            source: SplashSource::Table,
            table: None,
            // Saltation impacts at u* = 0.3–0.6 m/s are at 0.5–4 m/s; ejecta leave at about
            // 0.2 m/s and land as slowly (half the impacts of a run on the default sand are below
            // 0.25 m/s). The grid is spaced about evenly in ln v (the sampler interpolates in
            // ln v); below 0.1 m/s no rebound clears the surface by D̄ (√(2 g D̄) = 0.07 m/s).
            speeds: vec![0.1, 0.25, 0.5, 1.0, 1.5, 2.2, 3.2, 4.6],
            // Saltating grains land at 10–15°, ejecta and slow grains steeper.
            angles: vec![5.0, 10.0, 20.0, 35.0, 60.0, 90.0],
            repeat: 10,
            rolling: (-1.0, 1.0),
            strip: 0.02,
            seed: 1,
            midair_collisions: true,
        }
    }
}

/// The `bed` section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BedConfig {
    /// Which bed model.
    pub model: BedModelKind,
    /// The splash bed's statistics (used by `model: Splash`).
    pub splash: SplashConfig,
    /// How long a saltating grain must lie still in the bed before it is a bed grain again (s;
    /// positive, default `2e-3`): "a saltating grain that comes to rest in the bed without lifting off
    /// again is neutralized" (DESIGN section 5), and this is how long it must not lift off. It is
    /// physics, not numerics, so it is not the DEM's sleeping time (`dem.sleeping.time`, a few
    /// contact times): a DEM grain that falls asleep sooner waits, asleep and still charged,
    /// until it has been still for `rest_time` (a touch that moves it restarts the wait). 2 ms is
    /// the rest time of the former build, whose sleeping time it was. With sleeping on, 0.17 ms
    /// instead moves the steady q/m of the 5 cm strip by 6 ± 5 %; with sleeping off, where the
    /// ringing top layer is seldom still that long, 2 ms gives three times the q/m of 0.17 ms
    /// (docs/validation.md section 2.1). A splash bed puts a grain that does not rebound to rest
    /// at once, whatever this is.
    pub rest_time: f64,
}

impl Default for BedConfig {
    fn default() -> Self {
        Self {
            model: BedModelKind::Dem,
            splash: SplashConfig::default(),
            rest_time: 2e-3,
        }
    }
}

/// The longest `bed.rest_time` (s): longer than a run's output interval, a grain would never
/// count as a bed grain in practice.
const MAX_REST_TIME: f64 = 1.0;

/// Most shots per condition, and most conditions, of a splash table.
const MAX_REPEAT: u32 = 10_000;
const MAX_CONDITIONS: usize = 10_000;
/// The fastest impactor spin a table fires, as a fraction of rolling: twice rolling is beyond
/// what a rebound leaves a grain with.
pub const MAX_ROLLING: f64 = 2.0;

/// The longest strip a table is measured on (m): each shot copies the bed.
const MAX_STRIP: f64 = 1.0;

impl BedConfig {
    /// Resolves a relative `splash.table` against `folder` (the scene file's folder).
    pub fn resolve_table(&mut self, folder: &Path) {
        if let Some(p) = &self.splash.table
            && p.is_relative()
        {
            self.splash.table = Some(folder.join(p));
        }
    }

    /// Checks the section (the grid whichever the model, the strip for a splash bed);
    /// `mean_diameter` is the sizes' mean (m).
    pub fn validate(&self, mean_diameter: f64) -> Result<(), SceneError> {
        if !(self.rest_time > 0.0 && self.rest_time <= MAX_REST_TIME) {
            return Err(SceneError::invalid(
                "bed.rest_time",
                self.rest_time,
                format!("the time a landed grain must lie still must be in (0, {MAX_REST_TIME}] s"),
            ));
        }
        let s = &self.splash;
        let ascending = |v: &[f64]| v.windows(2).all(|w| w[0] < w[1]);
        if s.speeds.is_empty()
            || !ascending(&s.speeds)
            || !s
                .speeds
                .iter()
                .all(|v| v.is_finite() && *v > 0.0 && *v <= crate::splash_shot::MAX_SPEED)
        {
            return Err(SceneError::invalid(
                "bed.splash.speeds",
                format!("{:?}", s.speeds),
                format!(
                    "impact speeds must be ascending, at least one, each in (0, {}] m/s",
                    crate::splash_shot::MAX_SPEED
                ),
            ));
        }
        if s.angles.is_empty()
            || !ascending(&s.angles)
            || !s
                .angles
                .iter()
                .all(|a| a.is_finite() && *a > 0.0 && *a <= 90.0)
        {
            return Err(SceneError::invalid(
                "bed.splash.angles",
                format!("{:?}", s.angles),
                "impact angles below the horizontal must be ascending, at least one, each in (0, 90] degrees",
            ));
        }
        if s.speeds.len() * s.angles.len() > MAX_CONDITIONS {
            return Err(SceneError::invalid(
                "bed.splash.speeds",
                s.speeds.len(),
                format!(
                    "{} speeds × {} angles is more than the {MAX_CONDITIONS} conditions a table holds",
                    s.speeds.len(),
                    s.angles.len()
                ),
            ));
        }
        if !(1..=MAX_REPEAT).contains(&s.repeat) {
            return Err(SceneError::invalid(
                "bed.splash.repeat",
                s.repeat,
                format!("shots per condition must be 1 to {MAX_REPEAT}"),
            ));
        }
        let (lo, hi) = s.rolling;
        if !(lo.is_finite()
            && hi.is_finite()
            && lo <= hi
            && lo >= -MAX_ROLLING
            && hi <= MAX_ROLLING)
        {
            return Err(SceneError::invalid(
                "bed.splash.rolling",
                format!("({lo}, {hi})"),
                format!(
                    "the impactors' spins are a range (low, high) of fractions of rolling with \
                     -{MAX_ROLLING} <= low <= high <= {MAX_ROLLING}"
                ),
            ));
        }
        // The strip must hold a splash: an ejecta crater spans about ten diameters. Checked for
        // a splash bed only: it depends on the grain size, which a DEM scene may set to anything.
        if self.model != BedModelKind::Splash {
            return Ok(());
        }
        let shortest = 20.0 * mean_diameter;
        if !(s.strip.is_finite() && s.strip >= shortest && s.strip <= MAX_STRIP) {
            return Err(SceneError::invalid(
                "bed.splash.strip",
                s.strip,
                format!(
                    "the table's strip must be at least 20 mean diameters ({shortest:.2e} m: a splash \
                     spans about ten) and at most {MAX_STRIP} m"
                ),
            ));
        }
        Ok(())
    }
}
