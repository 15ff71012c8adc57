//! `aeolian sweep`: one `run` per point of a grid, in parallel (the plan, the points, the gathering
//! and the Slurm scripts are [`studies::sweep`]'s; this is the command: its arguments, the order of
//! the work, the progress bar and Ctrl-C).

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::Args;
use rayon::prelude::*;

use sim_driver::job::interrupted;
use sim_driver::progress::Silent;
use studies::sweep::plan::{self, Plan, Sweep};
use studies::sweep::point::{self, PointEnd};
use studies::sweep::{gather, slurm};

use super::SceneArgs;
use super::run::install_interrupt_handler;
use crate::progress::Bar;

/// Arguments of `aeolian sweep`.
#[derive(Args, Clone, Debug, Default)]
pub struct SweepArgs {
    #[command(flatten)]
    /// Scene, overrides, output folder.
    pub scene: SceneArgs,
    /// The scene path swept, e.g. `env.rh`. A second `--param` with its own `--values` makes a
    /// grid (values × values2).
    #[arg(long, value_name = "PATH")]
    pub param: Vec<String>,
    /// The values of the `--param` it follows: comma-separated RON values, e.g. `5,10,20,30`
    /// (commas inside brackets or quotes belong to a value: `Hertz(youngs_modulus: 1e8),Linear`).
    #[arg(long, value_name = "A,B,...", allow_hyphen_values = true)]
    pub values: Vec<String>,
    /// Run each grid point with N seeds: the scene's `seed`, `seed + 1`, ...; `sweep.csv` then
    /// gives the mean and the standard deviation over the seeds.
    #[arg(long, value_name = "N")]
    pub seeds: Option<u64>,
    /// Continue the sweep planned in DIR (its `sweep.ron`): finished points are kept, open ones
    /// continue from their checkpoints (no SCENE, --set, --param, --values or --seeds with it).
    #[arg(long, value_name = "DIR")]
    pub resume: Option<PathBuf>,
    /// With --resume: run point I of the sweep only (what a Slurm array task calls), continuing
    /// it from its checkpoint if it has one.
    #[arg(long, value_name = "I")]
    pub point: Option<usize>,
    /// With --resume: collect the finished points into sweep.csv, points.csv and sweep.svg; exit 1,
    /// naming them, if some are not finished.
    #[arg(long)]
    pub gather: bool,
    /// Plan the sweep and write the Slurm scripts (sweep.sbatch, gather.sbatch, submit.sh)
    /// instead of running it.
    #[arg(long)]
    pub slurm: bool,
    /// Stop every run at this simulated time (s), leaving checkpoints; continue with --resume.
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub stop_at: Option<f64>,
}

/// Runs the sweep (plans it, continues it, runs one point, gathers, or writes the Slurm scripts).
pub fn run(args: &SweepArgs, quiet: bool) -> Result<()> {
    if let Some(t) = args.stop_at
        && !(t.is_finite() && t > 0.0)
    {
        bail!("--stop-at = {t}: must be a simulated time > 0 s");
    }
    let Some(dir) = &args.resume else {
        if args.point.is_some() || args.gather {
            bail!(
                "--point and --gather work on a planned sweep: give its folder with --resume DIR"
            );
        }
        let sweep = plan_new(args)?;
        if args.slurm {
            if args.stop_at.is_some() {
                bail!(
                    "--stop-at with --slurm: the array tasks run their points to the end (a task that is stopped continues when rerun)"
                );
            }
            let exe = std::env::current_exe()
                .context("--slurm: cannot tell the path of this aeolian binary")?;
            let submit = slurm::write(&sweep, &exe)?;
            println!(
                "sweep planned: {} points of {} in {}\nsubmit with: bash {}\n(or sbatch sweep.sbatch, then sbatch --dependency=afterany:<array job id> gather.sbatch)",
                sweep.points.len(),
                sweep.describe(),
                sweep.dir.path().display(),
                submit.display()
            );
            // A splash bed's table: every array task reads it from the cache, and a task that
            // finds none measures it, all at once. Say so while it can still be measured once.
            for p in &sweep.points {
                let params = p.params(&sweep.plan)?;
                if sim_driver::splash_table::draws_from_table(&params)
                    && !sim_driver::splash_table::location(&params)?.1
                {
                    eprintln!(
                        "warning: the points use bed.model = Splash and the splash table is not in the \
                         cache yet ({}): measure it once before submitting (`aeolian splash --table` \
                         with the same scene, on a node that shares the cache folder), or every array \
                         task measures its own",
                        sim_driver::splash_table::location(&params)?.0.display()
                    );
                    break;
                }
            }
            return Ok(());
        }
        return run_all(&sweep, quiet, args.stop_at);
    };
    let s = &args.scene;
    if s.scene.is_some()
        || !s.set.is_empty()
        || s.out.is_some()
        || !args.param.is_empty()
        || !args.values.is_empty()
        || args.seeds.is_some()
        || args.slurm
    {
        bail!(
            "--resume DIR continues the sweep planned in DIR with its own scene and grid: give no SCENE, --set, --out, --param, --values, --seeds or --slurm with it"
        );
    }
    let sweep = Sweep::open(dir)?;
    if args.gather {
        if args.point.is_some() || args.stop_at.is_some() {
            bail!("--gather collects the finished points: give no --point or --stop-at with it");
        }
        gather::gather(&sweep)?;
        println!(
            "sweep: gathered {} points of {} -> {}",
            sweep.points.len(),
            sweep.describe(),
            sweep.dir.path().display()
        );
        return Ok(());
    }
    match args.point {
        Some(i) => run_one(&sweep, i, quiet, args.stop_at),
        None => run_all(&sweep, quiet, args.stop_at),
    }
}

/// Plans a new sweep from the command line: every point validated before anything is written,
/// then the plan written (and read back: what runs is what a `--resume` would run).
fn plan_new(args: &SweepArgs) -> Result<Sweep> {
    let axes = plan::axes(&args.param, &args.values)?;
    let scene = plan::base_scene(args.scene.scene.as_deref(), &args.scene.set)?;
    let plan = Plan::new(scene, axes, args.seeds)?;
    let points = plan.points()?;
    let heights = plan::validate_all(&plan, &points)?;
    let dir = args
        .scene
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join("sweep"));
    let planned = studies::sweep::create(&dir, plan, points, &heights)?;
    Ok(Sweep::open(planned.dir.path())?)
}

/// Runs point `index` only (finished: nothing to do).
fn run_one(sweep: &Sweep, index: usize, quiet: bool, stop_at: Option<f64>) -> Result<()> {
    let n = sweep.points.len();
    let Some(point) = sweep.points.get(index) else {
        bail!(
            "--point {index}: the sweep in {} has {n} points (0 to {})",
            sweep.dir.path().display(),
            n - 1
        );
    };
    let what = point.describe(&sweep.plan);
    let already = point::finished(sweep, point).is_some();
    let start = Instant::now();
    install_interrupt_handler();
    match point::run_point(sweep, point, &Bar::new("run", quiet), stop_at)? {
        PointEnd::Done(_) if already => println!("{what}: finished already -> {}", point.folder),
        PointEnd::Done(r) => println!(
            "{what}: t = {:.4} s ({}), {:.1} s wall -> {}",
            r.t_end,
            if r.steady { "steady" } else { "not steady" },
            start.elapsed().as_secs_f64(),
            sweep.folder(point).display()
        ),
        PointEnd::Stopped(t) => println!(
            "{what}: stopped at t = {t:.4} s (checkpoint saved): continue with `aeolian sweep --resume {} --point {index}`",
            sweep.dir.path().display()
        ),
    }
    Ok(())
}

/// Runs every open point (in parallel), then gathers. A failed point does not stop the others;
/// the error names every failed point once all have ended (the finished ones are kept).
fn run_all(sweep: &Sweep, quiet: bool, stop_at: Option<f64>) -> Result<()> {
    let open: Vec<&plan::Point> = sweep
        .points
        .iter()
        .filter(|p| point::finished(sweep, p).is_none())
        .collect();
    let n = sweep.points.len();
    if open.len() < n {
        eprintln!(
            "sweep: {} of {n} points finished already (kept), {} to run",
            n - open.len(),
            open.len()
        );
    }
    // A splash bed's table, measured once here rather than by every point at once.
    for p in &open {
        super::ensure_splash_table(&p.params(&sweep.plan)?, quiet)?;
    }
    install_interrupt_handler();
    let bar = crate::progress::bar(open.len() as u64, "sweep", quiet);
    let ends: Vec<(usize, Result<PointEnd>)> = open
        .par_iter()
        .map(|p| {
            if interrupted() {
                return (p.index, Err(anyhow::anyhow!("not started: interrupted")));
            }
            let end = point::run_point(sweep, p, &Silent, stop_at).map_err(anyhow::Error::from);
            bar.inc(1);
            (p.index, end)
        })
        .collect();
    bar.finish_and_clear();
    let mut failed = Vec::new();
    let mut stopped = 0;
    for (index, end) in ends {
        match end {
            Ok(PointEnd::Done(_)) => {}
            Ok(PointEnd::Stopped(_)) => stopped += 1,
            Err(e) => failed.push(format!(
                "{}: {e:#}",
                sweep.points[index].describe(&sweep.plan)
            )),
        }
    }
    let dir = sweep.dir.path().display();
    if interrupted() {
        bail!(
            "interrupted: the finished points are kept, the running ones saved checkpoints; continue with `aeolian sweep --resume {dir}`"
        );
    }
    if !failed.is_empty() {
        const SHOWN: usize = 20;
        let more = failed.len().saturating_sub(SHOWN);
        let mut list: Vec<String> = failed.iter().take(SHOWN).cloned().collect();
        if more > 0 {
            list.push(format!("and {more} more"));
        }
        bail!(
            "{} of {n} points failed (the others are kept; `aeolian sweep --resume {dir}` runs the open ones again):\n  {}",
            failed.len(),
            list.join("\n  ")
        );
    }
    if stopped > 0 {
        println!(
            "sweep stopped: {stopped} points at --stop-at with checkpoints; continue with `aeolian sweep --resume {dir}`"
        );
        return Ok(());
    }
    gather::gather(sweep)?;
    println!("sweep: {n} runs of {} -> {dir}", sweep.describe());
    Ok(())
}
