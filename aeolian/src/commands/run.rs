//! `aeolian run [SCENE]`: the main job. Bed, wind, saltation, charging and field, until the flux
//! is steady or `run.t_max` (the loop and its files are [`sim_driver::job`]'s; this is the
//! command: its arguments, the Ctrl-C handler, the progress bar and the printed summary).
//!
//! Files (INTERFACE.md): `series.csv`, `profiles.csv`, `summary.json`,
//! `snapshots/particles_<t>.{csv,vtk}`, `series.svg`, `profiles.svg`, and `checkpoint.bin`;
//! `--resume DIR` continues from the checkpoint, bit for bit as if the run had not stopped.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::Args;
use sim_driver::job::{self, Outcome};
use sim_driver::output::OutDir;

use super::SceneArgs;
use crate::progress::Bar;

/// Arguments of `aeolian run`.
#[derive(Args, Clone, Debug, Default)]
pub struct RunArgs {
    #[command(flatten)]
    /// Scene, overrides, output folder.
    pub scene: SceneArgs,
    /// Continue the run whose output folder is DIR from its last checkpoint (the scene and the
    /// overrides are the checkpoint's; giving others with it is refused).
    #[arg(long, value_name = "DIR")]
    pub resume: Option<PathBuf>,
    /// Stop at this simulated time (s) (before `run.t_max`), leaving a checkpoint to resume from:
    /// a long run split into pieces gives exactly the results of one uninterrupted run.
    #[arg(long, value_name = "T")]
    pub stop_at: Option<f64>,
}

/// Installs the Ctrl-C handler once: Ctrl-C then asks the running loops to save a checkpoint
/// and stop ([`job::interrupt`]).
pub fn install_interrupt_handler() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // If another handler is installed (a host program), keep it: the run then simply dies on
        // Ctrl-C and resumes from its last periodic checkpoint.
        let _ = ctrlc::set_handler(job::interrupt);
    });
}

/// Runs the main job (or resumes one).
pub fn run(args: &RunArgs, quiet: bool) -> Result<()> {
    install_interrupt_handler();
    let (params, out, mut sim, mut state) = match &args.resume {
        Some(dir) => {
            if args.scene.scene.is_some() || !args.scene.set.is_empty() || args.scene.out.is_some()
            {
                bail!(
                    "--resume DIR continues the run saved in DIR with its own scene: give no SCENE, --set or --out with it"
                );
            }
            let out = OutDir::create(dir)?;
            let (params, sim, state) = job::resume(&out)?;
            eprintln!("resuming {} at t = {:.4} s", dir.display(), sim.time());
            (params, out, sim, state)
        }
        None => {
            let params = args.scene.params()?;
            let out = args.scene.out_dir("run")?;
            super::ensure_splash_table(&params, quiet)?;
            let (sim, state) = job::start(&params)?;
            (params, out, sim, state)
        }
    };
    if let Some(t) = args.stop_at
        && !(t.is_finite() && t > 0.0)
    {
        bail!("--stop-at = {t}: must be a simulated time > 0 s");
    }
    let bar = Bar::new("run", quiet);
    let outcome = job::with_threads(params.run.threads, || {
        job::drive(&params, &mut sim, &mut state, &out, &bar, args.stop_at)
    })?;
    let report = job::summarize(&params, &sim, &state);
    job::write_outputs(
        &params,
        &sim,
        &out,
        &state,
        &report,
        &studies::plot::run::charts,
    )?;
    match outcome {
        Outcome::Finished => {}
        Outcome::Stopped => {
            println!(
                "run stopped at t = {:.4} s (checkpoint saved): continue with `aeolian run --resume {}`",
                sim.time(),
                out.path().display()
            );
            return Ok(());
        }
        Outcome::Interrupted => bail!(
            "interrupted at t = {:.4} s; the checkpoint is saved: continue with `aeolian run --resume {}`",
            sim.time(),
            out.path().display()
        ),
    }
    let steady = match state.steady_since {
        Some(t) => format!("steady since {t:.2} s"),
        None => "not steady".to_string(),
    };
    // q/m of no airborne grain is 0/0: say so rather than print NaN.
    let q_over_m = if report.q_over_m.is_finite() {
        format!("{:.3e} C/kg", report.q_over_m)
    } else {
        "none (no grain airborne)".to_string()
    };
    println!(
        "run: {} grains, t = {:.2} s ({steady}), flux {:.4e} kg/m/s, q/m {q_over_m}, E_y({} m) = {:.3e} V/m, {:.1} s wall -> {}",
        sim.bed().len(),
        sim.time(),
        report.flux,
        params.field.heights()[0],
        report.ey[0],
        state.wall_s(),
        out.path().display()
    );
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}
