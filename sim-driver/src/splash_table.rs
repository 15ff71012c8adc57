//! The splash table a `Splash` bed draws from (DESIGN section 4b): measured on the scene's own
//! DEM bed by `aeolian splash --table`, or on first use by a run, and kept in a cache.
//!
//! **Measuring.** The scene's bed (its sand, depth and generator, its seed) on a strip of
//! `bed.splash.strip` (2 cm, 80 D̄ for the default sand: a splash spans about ten) is settled
//! once, as `aeolian splash` settles it, and every (speed, angle) of `bed.splash.speeds ×
//! angles` gets `repeat` shots at random x, each with an impactor drawn from the scene's size
//! distribution and spinning at its own part of `bed.splash.rolling` (the table then holds the
//! size and the spin dependence the resampler matches), approaching on a
//! straight line at exactly the impact velocity ([`Approach::Straight`]: a slow grazing impact
//! cannot be fired from above the bed under gravity). Shots are
//! independent and run in parallel; each has its own random numbers from the scene seed, so a
//! table does not depend on the thread count.
//!
//! The table's bed and shots take their own seed (`bed.splash.seed`), not the run's: the table is
//! part of the model, and every replica of a sweep draws from the same one.
//!
//! **The key.** What determines the statistics (the grain density and size distribution, the bed
//! depth and generator, the whole `dem` section, gravity with it) is the table's key; an explicit
//! `bed.splash.table` made for another key is refused, naming each difference. How it was
//! measured (the grid, the strip, the seed, the flight step) is recorded beside it; the cache's
//! file name is a hash of both, so a changed grid measures a new table instead of reusing one
//! that does not cover it.
//!
//! **The cache.** `$AEOLIAN_CACHE`, else `$XDG_CACHE_HOME/aeolian`, else `$HOME/.cache/aeolian`:
//! outside any run's `--out`, so a sweep's points and the next run share it. Written to a
//! temporary name and renamed, so a reader never sees half a table, and two runs measuring the
//! same table at once both end with a whole one.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use splash::{KokRenno, KokRennoParams, SplashFunction, SplashTable, TableResampler};

use crate::scene::{SceneParams, SplashSource};
use crate::splash_shot::{Aim, Approach, SettledBed, Shot, fire_recorded, settle};
use crate::{Error, Result};

/// A stream of the scene seed for the table's shots.
const TABLE_STREAM: u64 = 0x7ab1_e5b1_a500_0001;

/// Version of the shot protocol (a change in how a shot is measured changes every table).
const PROTOCOL: &str = "aeolian-splash-2: settle 1 ms, 15 ms window, clear by D̄, spin recorded";

fn json(v: &impl serde::Serialize) -> String {
    serde_json::to_string(v).unwrap_or_default()
}

/// What determines a table's statistics: scene path → value.
pub fn key(params: &SceneParams) -> BTreeMap<String, String> {
    let s = &params.scene;
    BTreeMap::from([
        ("grains.density".into(), json(&s.grains.density)),
        ("grains.size".into(), json(&s.grains.size)),
        ("domain.bed_depth".into(), json(&s.domain.bed_depth)),
        ("domain.generator".into(), json(&s.domain.generator)),
        ("domain.bed_from".into(), json(&s.domain.bed_from)),
        ("domain.active_depth".into(), json(&s.domain.active_depth)),
        ("dem".into(), json(&s.dem)),
    ])
}

/// How a table is measured (recorded beside the key; part of the cache name).
fn protocol(params: &SceneParams) -> BTreeMap<String, String> {
    let sp = &params.bed_model.splash;
    BTreeMap::from([
        ("protocol".into(), PROTOCOL.into()),
        ("protocol.speeds".into(), json(&sp.speeds)),
        ("protocol.angles".into(), json(&sp.angles)),
        ("protocol.repeat".into(), json(&sp.repeat)),
        ("protocol.rolling".into(), json(&sp.rolling)),
        ("protocol.strip".into(), json(&sp.strip)),
        ("protocol.seed".into(), json(&sp.seed)),
        ("protocol.flight_dt".into(), json(&params.flight.dt)),
    ])
}

/// The cache folder.
pub fn cache_dir() -> Result<PathBuf> {
    let var = |k: &str| {
        std::env::var_os(k)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    if let Some(p) = var("AEOLIAN_CACHE") {
        return Ok(p);
    }
    if let Some(p) = var("XDG_CACHE_HOME") {
        return Ok(p.join("aeolian"));
    }
    if let Some(p) = var("HOME") {
        return Ok(p.join(".cache").join("aeolian"));
    }
    Err(Error::NoCacheFolder)
}

/// The cache file of the scene's table.
pub fn cache_path(params: &SceneParams) -> Result<PathBuf> {
    let mut all = key(params);
    all.extend(protocol(params));
    let hash = crc32fast::hash(json(&all).as_bytes());
    Ok(cache_dir()?.join(format!("splash-{hash:08x}.json")))
}

/// The scene of the table's strip: the scene's sand and bed on `bed.splash.strip` (an imported
/// bed is used as it is).
fn strip_params(params: &SceneParams) -> Result<SceneParams> {
    let mut scene = params.scene.clone();
    scene.seed = params.bed_model.splash.seed;
    if scene.domain.bed_from.is_none() {
        scene.domain.length = params.bed_model.splash.strip;
        scene.domain.grain_count = None;
    }
    scene.validate().map_err(Error::TableStrip)
}

/// Measures the scene's table; `progress(done, total)` after each shot.
pub fn measure(
    params: &SceneParams,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<SplashTable> {
    let start = Instant::now();
    let strip = strip_params(params)?;
    let bed: SettledBed = settle(&strip)?;
    let sp = &params.bed_model.splash;
    let mut rng = ChaCha8Rng::seed_from_u64(sp.seed ^ TABLE_STREAM);
    let mut jobs = Vec::new();
    for &speed in &sp.speeds {
        for &angle in &sp.angles {
            for shot in 0..u64::from(sp.repeat) {
                let x = rng.random_range(0.0..strip.bed.length);
                let radius = 0.5 * strip.bed.sizes.sample(&mut rng);
                // The midpoint of the shot's part of the spin range, as ω.
                let (lo, hi) = sp.rolling;
                let rolling = lo + (hi - lo) * (shot as f64 + 0.5) / f64::from(sp.repeat);
                let aim = Aim {
                    speed,
                    angle,
                    x,
                    radius,
                    spin: -rolling * speed / radius,
                };
                jobs.push((shot, aim));
            }
        }
    }
    let total = jobs.len();
    let done = AtomicUsize::new(0);
    let shots: Vec<(Shot, splash::TableShot)> = jobs
        .par_iter()
        .map(|(shot, aim)| {
            let out = fire_recorded(&strip, &bed, aim, *shot, Approach::Straight);
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            out
        })
        .collect::<Result<_>>()?;
    let mut key = key(params);
    key.extend(protocol(params));
    Ok(SplashTable::new(
        key,
        bed.mean_diameter,
        sp.speeds.clone(),
        sp.angles.clone(),
        sp.repeat,
        shots.into_iter().map(|(_, t)| t).collect(),
        start.elapsed().as_secs_f64(),
    )?)
}

/// Writes `table` to `path` (temporary name, then rename).
pub fn write(table: &SplashTable, path: &Path) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(Error::io("create the folder", dir))?;
    }
    let tmp = path.with_extension(format!("json.tmp-{}", std::process::id()));
    std::fs::write(&tmp, table.to_json()).map_err(Error::io("write", &tmp))?;
    std::fs::rename(&tmp, path).map_err(Error::io("write", path))?;
    Ok(())
}

/// Reads the table at `path` and checks it is for this scene.
pub fn read(params: &SceneParams, path: &Path) -> Result<SplashTable> {
    let bytes = std::fs::read(path).map_err(|source| Error::TableUnreadable {
        path: path.to_path_buf(),
        source,
    })?;
    let refused = |source| Error::TableRefused {
        path: path.to_path_buf(),
        source,
    };
    let table = SplashTable::from_json(&bytes).map_err(refused)?;
    table.check_key(&key(params)).map_err(refused)?;
    Ok(table)
}

/// Where the scene's table is, and whether it is there yet.
pub fn location(params: &SceneParams) -> Result<(PathBuf, bool)> {
    let path = match &params.bed_model.splash.table {
        Some(p) => p.clone(),
        None => cache_path(params)?,
    };
    let exists = path.exists();
    Ok((path, exists))
}

/// The scene's table: read from `bed.splash.table` or the cache, or measured into the cache
/// (with `progress`) when the cache has none. An explicit table that is missing is an error, not
/// a measurement: the user named a file.
pub fn load_or_measure(
    params: &SceneParams,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(SplashTable, PathBuf)> {
    let (path, exists) = location(params)?;
    if exists {
        return Ok((read(params, &path)?, path));
    }
    if params.bed_model.splash.table.is_some() {
        return Err(Error::TableMissing { path });
    }
    tracing::info!(path = %path.display(), "measuring the splash table for this scene (first use)");
    let table = measure(params, progress)?;
    write(&table, &path)?;
    Ok((table, path))
}

/// Whether the scene's bed draws from a splash table (a `Splash` bed whose source is the table
/// or the forms fitted to it; Kok & Renno 2009 needs none).
pub fn draws_from_table(params: &SceneParams) -> bool {
    params.bed_model.model == crate::scene::BedModelKind::Splash
        && params.bed_model.splash.source != SplashSource::KokRenno2009
}

/// The shots a measurement of the scene's table would fire, when the scene needs one that is not
/// there yet (`None` for a DEM bed, Kok & Renno 2009, an explicit `bed.splash.table`, or a table
/// already in the cache). The command line measures it before a run, with a progress bar, so that
/// a sweep's points do not all measure the same table at once.
pub fn shots_to_measure(params: &SceneParams) -> Result<Option<usize>> {
    if !draws_from_table(params) || params.bed_model.splash.table.is_some() || location(params)?.1 {
        return Ok(None);
    }
    let sp = &params.bed_model.splash;
    Ok(Some(sp.speeds.len() * sp.angles.len() * sp.repeat as usize))
}

/// The scene's splash function and its identity (for checkpoints). `bed_radii` is the run's bed
/// (Kok & Renno draws the ejecta's and the contacts' sizes from it).
pub fn function(
    params: &SceneParams,
    bed_radii: &[f64],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(Arc<dyn SplashFunction>, String)> {
    let g = -params.dem.gravity().y;
    Ok(match params.bed_model.splash.source {
        SplashSource::KokRenno2009 => (
            Arc::new(KokRenno::new(
                KokRennoParams::kok_renno_2009(),
                bed_radii.to_vec(),
                g,
                "kok-renno-2009",
            )),
            "kok-renno-2009".to_string(),
        ),
        SplashSource::Table => {
            let (table, _) = load_or_measure(params, progress)?;
            let id = format!("table:{:08x}", table.checksum);
            (Arc::new(TableResampler::new(table, g)), id)
        }
        SplashSource::Fitted => {
            let (table, _) = load_or_measure(params, progress)?;
            let id = format!("fitted:{:08x}", table.checksum);
            let fit = KokRennoParams::fitted(&table, g);
            (
                Arc::new(KokRenno::new(fit, bed_radii.to_vec(), g, "fitted")),
                id,
            )
        }
    })
}
