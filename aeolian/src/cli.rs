//! The `aeolian` command line (clap). `main` only calls [`main`].

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::commands::{self, SceneArgs};

/// aeolian: wind-blown sand, the charge its grains pick up, and the Aeolian electric field.
#[derive(Parser, Debug)]
#[command(name = "aeolian", version, about, long_about = None)]
pub struct Cli {
    /// No progress bars.
    #[arg(long, global = true)]
    pub quiet: bool,
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// The main job: bed, wind, saltation, charging and field until steady: series.csv,
    /// profiles.csv, summary.json, snapshots/, plots.
    Run(commands::run::RunArgs),
    /// One run per point of a grid (the values of one or two scene parameters, times seeds), in
    /// parallel: sweep.csv, points.csv, sweep.svg, a folder per point; --resume DIR continues a
    /// stopped sweep, --slurm writes a Slurm job array instead of running it.
    Sweep(commands::sweep::SweepArgs),
    /// Validate a scene and print the derived numbers.
    Check(commands::check::CheckArgs),
    /// Generate and describe the bed only: bed.csv, bed.svg, summary.json.
    Bed(SceneArgs),
    /// The charging model alone: P_D(0) and single-collision charge vs RH, charge over repeated
    /// collisions: pd0_vs_rh.csv, single_collision.csv, multi_collision.csv, plots, summary.json.
    Charge(commands::charge::ChargeArgs),
    /// Fire single grains into the bed and measure rebound and ejection: splash.csv,
    /// summary.json, splash.svg.
    Splash(commands::splash::SplashArgs),
    /// Speed against accuracy for each stage and method, and where each method fails:
    /// tradeoff.csv, `tradeoff_<stage>.svg`, summary.json.
    Tradeoff(commands::tradeoff::TradeoffArgs),
}

/// Runs the command line; exit status 0 on success, 1 on any error (printed with its causes).
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    init_logging();
    let result = match &cli.command {
        Command::Run(args) => commands::run::run(args, cli.quiet),
        Command::Sweep(args) => commands::sweep::run(args, cli.quiet),
        Command::Check(args) => commands::check::run(args),
        Command::Bed(args) => commands::bed::run(args, cli.quiet),
        Command::Charge(args) => commands::charge::run(args),
        Command::Tradeoff(args) => commands::tradeoff::run(args, cli.quiet),
        Command::Splash(args) => commands::splash::run(args, cli.quiet),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error}");
            for cause in error.chain().skip(1) {
                eprintln!("  caused by: {cause}");
            }
            ExitCode::FAILURE
        }
    }
}

/// Logs to stderr at the level `RUST_LOG` asks (default: warnings).
fn init_logging() {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("warn"));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_target(false)
        .try_init();
}
