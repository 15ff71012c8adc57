//! One module per `aeolian` command. Each takes its parsed arguments and returns `Ok(())` or an
//! error whose chain `main` prints; none of them exits the process itself.

pub mod bed;
pub mod charge;
pub mod check;
pub mod run;
pub mod splash;
pub mod splash_table;
pub mod sweep;
pub mod tradeoff;

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use sim_driver::output::OutDir;
use sim_driver::scene::{SceneParams, SceneSource};

/// Arguments every command takes: the scene, overrides, the output folder.
#[derive(Args, Clone, Debug, Default)]
pub struct SceneArgs {
    /// Scene file (RON); without one, the embedded default scene (`scenes/default.ron`).
    pub scene: Option<PathBuf>,
    /// Override one scene value, e.g. `--set env.rh=50` (repeatable; VALUE is RON).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// Output folder (default `out/<command>`).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

impl SceneArgs {
    /// The scene file and the overrides.
    pub fn source(&self) -> SceneSource {
        SceneSource {
            scene: self.scene.clone(),
            set: self.set.clone(),
        }
    }

    /// Loads, overrides and validates the scene. Nothing is written before this succeeds.
    pub fn params(&self) -> Result<SceneParams> {
        Ok(self.source().params()?)
    }

    /// The output folder of `command`, created.
    pub fn out_dir(&self, command: &str) -> Result<OutDir> {
        Ok(OutDir::create(
            self.out
                .clone()
                .unwrap_or_else(|| PathBuf::from("out").join(command)),
        )?)
    }
}

/// Makes sure the table a `Splash` scene needs is there before a run starts: measures it into the
/// cache with a progress bar on first use (nothing for a DEM bed, Kok & Renno 2009, or a table
/// that is there). Called once before a sweep's points run in parallel, so that they do not all
/// measure the same table.
pub fn ensure_splash_table(params: &SceneParams, quiet: bool) -> Result<()> {
    let Some(total) = sim_driver::splash_table::shots_to_measure(params)? else {
        return Ok(());
    };
    eprintln!(
        "bed.model = Splash: measuring the splash table of this scene's bed ({total} shots), once: \
         it is kept in {}",
        sim_driver::splash_table::cache_dir()?.display()
    );
    let bar = crate::progress::bar(total as u64, "splash table", quiet);
    sim_driver::splash_table::load_or_measure(params, &|done, _| bar.set_position(done as u64))?;
    bar.finish_and_clear();
    Ok(())
}
