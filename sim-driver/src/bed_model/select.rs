//! The one `match` on `bed.model`: the scene's bed model built for a run, or restored from a
//! checkpoint. Apart from the trait (`mod.rs`) so that the trait does not depend on the splash
//! table, whose measurement fires shots into a DEM bed.

use crate::{CheckpointError, Result};

use super::{BedModel, BedState, DemBed, MidAir, SplashBed, SplashSetup, Start};
use crate::bed::BedReport;
use crate::scene::{BedModelKind, SceneParams};

/// The scene's bed model (`bed.model`) on the bed of `report`, started as a run starts it. A
/// `Splash` bed loads its table (or measures it into the cache: `progress(done, total)`).
pub fn build(
    params: &SceneParams,
    report: &BedReport,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Box<dyn BedModel>> {
    Ok(match params.bed_model.model {
        BedModelKind::Dem => Box::new(DemBed::new(params, report, Start::Run)?),
        BedModelKind::Splash => Box::new(SplashBed::new(splash_setup(
            params,
            report.surface,
            &report.bed.radii,
            progress,
        )?)),
    })
}

/// A saved bed model of the scene `params` (the scene it was saved with).
pub fn restore(params: &SceneParams, state: BedState) -> Result<Box<dyn BedModel>> {
    match state {
        BedState::Dem(world) => Ok(Box::new(DemBed::from_state(params, world)?)),
        BedState::Splash(state) => {
            if params.bed_model.model != BedModelKind::Splash {
                return Err(CheckpointError::SplashBedInDemScene.into());
            }
            let setup = splash_setup(params, state.surface, &state.bed_radii, &|_, _| {})?;
            Ok(Box::new(SplashBed::from_state(setup, state)?))
        }
    }
}

fn splash_setup(
    params: &SceneParams,
    surface: f64,
    bed_radii: &[f64],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<SplashSetup> {
    let (function, identity) = crate::splash_table::function(params, bed_radii, progress)?;
    let dem = &params.scene.dem;
    Ok(SplashSetup {
        midair: params.bed_model.splash.midair_collisions.then_some(MidAir {
            restitution: dem.restitution,
            friction: dem.friction,
        }),
        function,
        identity,
        surface,
        length: params.bed.length,
        density: params.material.density,
        gravity: params.dem.gravity(),
        seed: params.seed,
        bed_radii: bed_radii.to_vec(),
    })
}
