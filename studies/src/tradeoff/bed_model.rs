//! Stage `bed-model`: the DEM bed against the splash bed (DESIGN section 4b): what skipping the
//! bed's integration costs in accuracy, and what it buys in time.
//!
//! # The problem
//!
//! The scene on a strip ([`Strip`]: 2 cm, 0.5 s, 16 grains injected, the window from 0.2 s; quick
//! mode 1 cm, 60 ms, 8 grains, from 30 ms), run as `aeolian run` runs it, on one thread, by
//! each bed model with the same [`super::run::seeds`] (4; quick 3):
//!
//! - `Dem`, the reference: the scene's own DEM bed (multi-rate and sleeping as the scene sets);
//! - `Splash(table)`: the measured shots of the scene's own DEM bed, resampled;
//! - `Splash(fitted)`: Kok & Renno's forms with constants fitted to those shots;
//! - `Splash(Kok & Renno 2009)`: COMSALT's constants, no table.
//!
//! The table is the scene's (its grid, its cache: measured once, on first use, and not timed:
//! its cost is a note); quick mode measures a small one (3 speeds × 2 angles × 3 shots on a
//! 1 cm strip) so that the stage stays a test.
//!
//! The errors are the paired deviations from `Dem` (same seed, same window) of the flux, the
//! charge-to-mass ratio of the airborne grains, the field E_y at the first output height (as in
//! stage `run`: relative, and in standard errors with Student's threshold), and of the e-folding
//! height of the flux profile. A splash bed is a different model, not a coarser step of the same
//! one: its deviations do not vanish at any setting, and the stage measures how large they are.
//!
//! # What a difference means
//!
//! The table's shots are fired into a quiet, settled bed; in a run the bed is still ringing from
//! the previous impacts, and a DEM bed's surface grains are lifted by the rain of impacts without
//! clearing a diameter (they count as airborne in a `Dem` run, never in a `Splash` one: the
//! table counts an ejectum only when it clears the surface by D̄, the experiments' criterion).
//! DESIGN section 4b names the first; docs/tradeoff.md measures both.

use crate::Result;

use super::run::{
    Deviation, Panel, ReplicaMean, RunResult, Strip, deviation_charts, seeds, simulate,
};
use super::{Context, Point, StageReport};
use sim_driver::scene::{SceneParams, SplashSource};

/// Method label: the DEM bed.
pub const DEM: &str = "Dem (the scene's DEM bed)";
/// Method label: the splash bed resampling the table.
pub const TABLE: &str = "Splash(table)";
/// Method label: the splash bed with the forms fitted to the table.
pub const FITTED: &str = "Splash(fitted)";
/// Method label: the splash bed with COMSALT's constants.
pub const KOK_RENNO: &str = "Splash(Kok & Renno 2009)";

/// Error measures: the relative deviations from `Dem` (same seed).
pub const FLUX: &str = "sand flux Q over the window: |Q - Q_dem| / Q_dem (same seed)";
/// See [`FLUX`].
pub const Q_OVER_M: &str =
    "charge-to-mass ratio of the airborne grains: |q/m - (q/m)_dem| / |q/m|_dem";
/// See [`FLUX`].
pub const FIELD: &str = "field E_y at the first output height: |E - E_dem| / |E_dem|";
/// See [`FLUX`].
pub const HEIGHT: &str =
    "e-folding height of the flux profile: |h - h_dem| / h_dem (a saltation layer's thickness)";
/// The same in standard errors.
pub const FLUX_Z: &str =
    "sand flux Q: |Q - Q_dem| / sigma (paired; below t_0.975: within the noise)";
/// See [`FLUX_Z`].
pub const Q_OVER_M_Z: &str =
    "charge-to-mass ratio: |q/m - (q/m)_dem| / sigma (paired; below t_0.975: within the noise)";
/// See [`FLUX_Z`].
pub const HEIGHT_Z: &str =
    "e-folding height: |h - h_dem| / sigma (paired; below t_0.975: within the noise)";

/// The models of the stage, `Dem` first.
pub const MODELS: [(&str, Option<SplashSource>); 4] = [
    (DEM, None),
    (TABLE, Some(SplashSource::Table)),
    (FITTED, Some(SplashSource::Fitted)),
    (KOK_RENNO, Some(SplashSource::KokRenno2009)),
];

/// The stage's strip.
pub fn strip(ctx: &Context<'_>) -> Strip {
    if ctx.quick {
        Strip {
            length: 0.01,
            t_max: 0.06,
            window_start: 0.03,
            interval: 0.005,
            injected: 8,
            extra: Vec::new(),
        }
    } else {
        Strip {
            length: 0.02,
            t_max: 0.5,
            window_start: 0.2,
            interval: 0.01,
            injected: 16,
            extra: Vec::new(),
        }
    }
}

/// The quick mode's small table grid (`--set` overrides).
const QUICK_TABLE: [&str; 4] = [
    "bed.splash.speeds=[0.5, 1.5, 4.0]",
    "bed.splash.angles=[10.0, 40.0]",
    "bed.splash.repeat=3",
    "bed.splash.strip=0.01",
];

/// The scene on `strip` with the bed model `splash` (`None`: Dem) and `seed`.
pub fn params_for(
    ctx: &Context<'_>,
    strip: &Strip,
    splash: Option<SplashSource>,
    seed: u64,
) -> Result<SceneParams> {
    let mut scene = ctx.params.scene.clone();
    let mut set = strip.overrides();
    set.push(format!("seed={seed}"));
    match splash {
        None => set.push("bed.model=Dem".into()),
        Some(source) => {
            set.push("bed.model=Splash".into());
            set.push(format!("bed.splash.source={source:?}"));
            // Every seed draws from the scene's one table (its shots have their own seed,
            // `bed.splash.seed`).
            if ctx.quick {
                set.extend(QUICK_TABLE.iter().map(|s| s.to_string()));
            }
        }
    }
    scene.apply_overrides(&set)?;
    Ok(scene.validate()?)
}

/// A model's runs, one per seed.
pub struct ModelRuns {
    /// Method label.
    pub method: &'static str,
    /// The runs.
    pub runs: Vec<RunResult>,
    /// The e-folding heights, one per run (m).
    pub heights: Vec<f64>,
}

impl ModelRuns {
    fn values(&self, k: usize) -> Vec<f64> {
        match k {
            3 => self.heights.clone(),
            k => self.runs.iter().map(|r| r.means[k]).collect(),
        }
    }

    fn wall_s(&self) -> f64 {
        self.runs.iter().map(|r| r.wall_s).sum::<f64>() / self.runs.len().max(1) as f64
    }
}

/// Runs the stage.
pub fn measure_stage(ctx: &Context<'_>) -> Result<StageReport> {
    super::single_threaded(|| {
        let strip = strip(ctx);
        // The table first (measured into the cache if it is not there), untimed.
        let start = std::time::Instant::now();
        let table_params = params_for(ctx, &strip, Some(SplashSource::Table), ctx.params.seed)?;
        let (table, path) = sim_driver::splash_table::load_or_measure(&table_params, &|_, _| {})?;
        let table_note = format!(
            "splash table: {} shots ({} speeds × {} angles × {}), {} ({:.1} s here; measured in {:.1} s)",
            table.shots.len(),
            table.speeds.len(),
            table.angles_deg.len(),
            table.repeat,
            path.display(),
            start.elapsed().as_secs_f64(),
            table.wall_s
        );
        let mut all = Vec::new();
        for (method, splash) in MODELS {
            let mut runs = Vec::new();
            let mut heights = Vec::new();
            for &seed in &seeds(ctx) {
                let p = params_for(ctx, &strip, splash, seed)?;
                let (r, h) = simulate_with_height(&p, &strip)?;
                runs.push(r);
                heights.push(h);
            }
            all.push(ModelRuns {
                method,
                runs,
                heights,
            });
        }
        Ok(report(&strip, &all, table_note))
    })?
}

/// [`simulate`], and the e-folding height of the window's mean flux profile (NaN if it has
/// none).
fn simulate_with_height(params: &SceneParams, strip: &Strip) -> Result<(RunResult, f64)> {
    let r = simulate(params, strip)?;
    let h = r.e_folding.unwrap_or(f64::NAN);
    Ok((r, h))
}

fn report(strip: &Strip, all: &[ModelRuns], table_note: String) -> StageReport {
    let mut report = StageReport::default();
    let reference = &all[0];
    let est: Vec<ReplicaMean> = (0..4)
        .map(|k| ReplicaMean::of(&reference.values(k)))
        .collect();
    report.notes.push(format!(
        "strip L = {} m, t_max = {} s, window ({}, {}] s, {} seeds; reference Dem: Q = {:.3e} ± {:.1e} kg/m/s, \
         q/m = {:.3e} ± {:.1e} C/kg, E_y = {:.3e} ± {:.1e} V/m, e-folding height {:.2e} ± {:.1e} m \
         (mean ± standard error over the seeds), {:.2} s per run",
        strip.length,
        strip.t_max,
        strip.window_start,
        strip.t_max,
        reference.runs.len(),
        est[0].mean,
        est[0].se,
        est[1].mean,
        est[1].se,
        est[2].mean,
        est[2].se,
        est[3].mean,
        est[3].se,
        reference.wall_s()
    ));
    report.notes.push(table_note);
    let measures = [
        (FLUX, Some(FLUX_Z)),
        (Q_OVER_M, Some(Q_OVER_M_Z)),
        (FIELD, None),
        (HEIGHT, Some(HEIGHT_Z)),
    ];
    for m in &all[1..] {
        let dev: Vec<Deviation> = (0..4)
            .map(|k| Deviation::paired(&m.values(k), &reference.values(k)))
            .collect();
        report.notes.push(format!(
            "{}: {:.3} s per run ({:.0}× faster than Dem); dQ {} ({:.0} %), d(q/m) {} ({:.0} %), dE {} ({:.0} %), \
             dh {} ({:.0} %)",
            m.method,
            m.wall_s(),
            reference.wall_s() / m.wall_s().max(1e-12),
            dev[0].describe(),
            100.0 * dev[0].relative,
            dev[1].describe(),
            100.0 * dev[1].relative,
            dev[2].describe(),
            100.0 * dev[2].relative,
            dev[3].describe(),
            100.0 * dev[3].relative,
        ));
        for (d, (rel, z)) in dev.iter().zip(measures) {
            let mut p = Point::ok(m.method, "model", 1.0, m.wall_s(), d.relative, rel);
            if m.method == TABLE {
                p = p.default_setting();
            }
            report.points.push(p);
            if let Some(z) = z {
                report
                    .points
                    .push(Point::ok(m.method, "model", 1.0, m.wall_s(), d.z, z));
            }
        }
    }
    report.charts = deviation_charts(
        "the DEM bed",
        reference.runs.len(),
        &[
            Panel::new("sand flux", FLUX, "|Q - Q_dem| / Q_dem").with_z(FLUX_Z, "|dQ| / sigma"),
            Panel::new("q/m", Q_OVER_M, "|d(q/m)| / |q/m|_dem")
                .with_z(Q_OVER_M_Z, "|d(q/m)| / sigma"),
            Panel::new("field E_y", FIELD, "|dE| / |E_dem|"),
            Panel::new("e-folding height", HEIGHT, "|h - h_dem| / h_dem")
                .with_z(HEIGHT_Z, "|dh| / sigma"),
        ],
    );
    report
}
