//! The sweep of `aeolian sweep`: one `run` per point of a grid (values of one or two scene parameters, times
//! seeds), in parallel, each in its own subfolder; then `sweep.csv`, `points.csv` and `sweep.svg`.
//!
//! The headline of the project is `--param env.rh --values 5,10,20,30,40,50,60,70,80,90 --seeds 8`:
//! the steady field at the output heights, the steady charge-to-mass ratio and the flux against
//! relative humidity (the draft's study), with their spread over seeds.
//!
//! A sweep is planned before it runs ([`plan`]: `sweep.ron`, written when it starts), so that it
//! can stop and continue (`--resume DIR`: finished points are kept, open ones continue from their
//! checkpoints), run point by point (`--point I`, what a Slurm array task calls) and be gathered
//! from its points' results alone (`--gather`). The design decision: every file of a sweep is made
//! from the points' `point.done` markers, never from memory, so an uninterrupted sweep, a resumed
//! one and one run on a cluster write the same `sweep.csv`, wall times aside. It costs reading a
//! small file per point at the end.
//!
//! Files: [`plan`] (the plan and its points), [`point`] (running a point, its marker), [`gather`]
//! (the tables and the plot), [`slurm`] (`--slurm`: the job scripts).

pub mod gather;
pub mod plan;
pub mod point;
pub mod slurm;

use std::path::Path;

use rayon::prelude::*;
use sim_driver::output::OutDir;

use crate::{Error, Result};

use plan::{
    DONE_FILE, PLAN_FILE, Plan, Point, SCENE_FILE, Sweep, remove_if_present, write_unsynced,
};

/// Plans a new sweep in `dir`: creates it, removes what an earlier sweep there left that
/// could be mistaken for this one's (finished-point markers, checkpoints, gathered files),
/// writes each point's `scene.ron` and `points.csv`, and last `sweep.ron` (so that a folder
/// with a `sweep.ron` is completely planned). `points` must have been validated, and share
/// the output `heights`.
pub fn create(dir: &Path, plan: Plan, points: Vec<Point>, heights: &[f64]) -> Result<Sweep> {
    let out = OutDir::create(dir)?;
    let absolute = std::path::absolute(out.path()).map_err(Error::io("resolve", out.path()))?;
    let out = OutDir::create(absolute)?;
    for stale in [PLAN_FILE, "sweep.csv", "sweep.svg"] {
        remove_if_present(&out.file(stale))?;
    }
    // In parallel, and the scenes without fsync: they are for the user (`aeolian run` on
    // one), the plan is what the sweep reads; 80 synced files would take most of a second.
    points.par_iter().try_for_each(|p| -> Result<()> {
        let sub = out.file(&p.folder);
        std::fs::create_dir_all(&sub).map_err(Error::io("create the folder", &sub))?;
        remove_if_present(&sub.join(DONE_FILE))?;
        remove_if_present(&sub.join(sim_driver::job::CHECKPOINT))?;
        write_unsynced(&sub.join(SCENE_FILE), p.scene.to_ron().as_bytes())
    })?;
    let sweep = Sweep {
        plan,
        points,
        dir: out,
    };
    gather::write_points_csv(&sweep, heights, &vec![None; sweep.points.len()])?;
    sweep
        .dir
        .write_bytes(PLAN_FILE, sweep.plan.to_ron().as_bytes())?;
    Ok(sweep)
}
