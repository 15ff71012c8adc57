//! `aeolian tradeoff [SCENE] [--stage NAME|all] [--quick]`: speed against accuracy for every stage
//! and method, and where each method fails (see [`studies::tradeoff`]).
//!
//! Writes `tradeoff.csv` (`stage,method,setting,wall_s,error,error_measure,failed`, then `knob`,
//! `default` and `message`: the failure's message), one `tradeoff_<stage>.svg` per stage, and
//! `summary.json` (per stage: wall time, notes, and the Pareto check of each default). Prints,
//! per stage, whether each default is on the Pareto front of its chart.

use std::time::Instant;

use anyhow::{Context as _, Result, bail};
use clap::Args;
use serde_json::json;

use super::SceneArgs;
use studies::plot;
use studies::tradeoff::{self, Context, StageName, StageReport};

/// Arguments of `aeolian tradeoff`.
#[derive(Args, Clone, Debug)]
pub struct TradeoffArgs {
    #[command(flatten)]
    /// Scene, overrides, output folder.
    pub scene: SceneArgs,
    /// The stage(s) to measure: `all`, or names separated by commas (bed, flight, wind, field, dem, run, bed-model, stiffness).
    #[arg(long, default_value = "all", value_name = "NAME|all", value_parser = parse_stages)]
    pub stage: Stages,
    /// Smaller problems, fewer settings, short timing batches (CI: every stage in well under a
    /// minute); the same methods and error measures.
    #[arg(long)]
    pub quick: bool,
}

/// The stages asked for, in the order `all` runs them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Stages(pub Vec<StageName>);

fn parse_stages(text: &str) -> Result<Stages, String> {
    let mut stages = Vec::new();
    for name in text.split(',').map(str::trim) {
        if name.eq_ignore_ascii_case("all") {
            stages.extend_from_slice(StageName::all());
            continue;
        }
        match StageName::parse(name) {
            Some(stage) => stages.push(stage),
            None => {
                let known: Vec<&str> = StageName::all().iter().map(|s| s.as_str()).collect();
                return Err(format!(
                    "unknown stage `{name}`: expected all or one of {}",
                    known.join(", ")
                ));
            }
        }
    }
    stages.sort();
    stages.dedup();
    if stages.is_empty() {
        return Err("no stage given: expected all or a stage name".into());
    }
    Ok(Stages(stages))
}

/// Header of `tradeoff.csv`.
pub const CSV_HEADER: [&str; 10] = [
    "stage",
    "method",
    "setting",
    "wall_s",
    "error",
    "error_measure",
    "failed",
    "knob",
    "default",
    "message",
];

/// Measures the stages and writes the files.
pub fn run(args: &TradeoffArgs, quiet: bool) -> Result<()> {
    let params = args.scene.params()?;
    let out = args.scene.out_dir("tradeoff")?;
    let ctx = Context::new(&params, args.quick);
    let bar = crate::progress::bar(args.stage.0.len() as u64, "tradeoff", quiet);
    let start = Instant::now();
    let mut reports: Vec<(StageReport, f64)> = Vec::new();
    for &stage in &args.stage.0 {
        bar.set_prefix(stage.as_str());
        let t = Instant::now();
        let report = tradeoff::run_stage(stage, &ctx)
            .with_context(|| format!("tradeoff stage `{stage}` failed"))?;
        let wall = t.elapsed().as_secs_f64();
        if report.points.is_empty() {
            bail!("tradeoff stage `{stage}` measured nothing");
        }
        out.write_bytes(
            &format!("tradeoff_{stage}.svg"),
            plot::tradeoff::render(&report)?.as_bytes(),
        )?;
        bar.inc(1);
        bar.suspend(|| print_stage(&report, wall));
        reports.push((report, wall));
    }
    bar.finish_and_clear();
    let total = start.elapsed().as_secs_f64();

    out.write_csv("tradeoff.csv", &CSV_HEADER, |w| {
        for (report, _) in &reports {
            for p in &report.points {
                w.write_record([
                    report.stage.to_string(),
                    p.method.clone(),
                    p.setting.to_string(),
                    p.wall_s.to_string(),
                    p.error.to_string(),
                    p.error_measure.clone(),
                    p.is_failed().to_string(),
                    p.knob.clone(),
                    p.is_default.to_string(),
                    p.failure.clone().unwrap_or_default(),
                ])?;
            }
        }
        Ok(())
    })?;
    let stages: Vec<serde_json::Value> = reports
        .iter()
        .map(|(r, wall)| {
            json!({
                "stage": r.stage,
                "wall_s": wall,
                "points": r.points.len(),
                "failed": r.points.iter().filter(|p| p.is_failed()).count(),
                "notes": r.notes,
                "pareto": r.pareto().iter().map(|c| json!({
                    "method": c.default.method,
                    "setting": c.default.setting,
                    "error_measure": c.default.error_measure,
                    "error": c.default.error,
                    "wall_s": c.default.wall_s,
                    "front_method": c.front.method,
                    "front_setting": c.front.setting,
                    "front_wall_s": c.front.wall_s,
                    "time_ratio": c.time_ratio,
                    "on_front": c.on_front(),
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    out.write_json(
        "summary.json",
        &json!({
            "command": "tradeoff",
            "scene": params.scene.to_json(),
            "quick": args.quick,
            "wall_s": total,
            "stages": stages,
        }),
    )?;
    println!(
        "tradeoff: {} stage(s) in {total:.1} s{} -> {}",
        reports.len(),
        if args.quick { " (quick)" } else { "" },
        out.path().display()
    );
    Ok(())
}

fn print_stage(report: &StageReport, wall: f64) {
    let failed = report.points.iter().filter(|p| p.is_failed()).count();
    println!(
        "{}: {} points ({failed} failed or refused) in {wall:.1} s",
        report.stage,
        report.points.len()
    );
    for note in &report.notes {
        println!("  {note}");
    }
    for check in report.pareto() {
        let d = &check.default;
        let verdict = if check.on_front() {
            "on the Pareto front".to_string()
        } else {
            format!(
                "OFF the front: {} {}={} is as accurate ({:.3e}) in {:.3e} s",
                check.front.method,
                check.front.knob,
                check.front.setting,
                check.front.error,
                check.front.wall_s
            )
        };
        println!(
            "  default {} {}={}: error {:.3e}, {:.3e} s, time/front {:.2}: {verdict} [{}]",
            d.method, d.knob, d.setting, d.error, d.wall_s, check.time_ratio, d.error_measure
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stages_parse_by_name_list_and_all() {
        assert_eq!(parse_stages("all").unwrap().0, StageName::all().to_vec());
        assert_eq!(
            parse_stages("wind, bed").unwrap().0,
            vec![StageName::Bed, StageName::Wind]
        );
        let e = parse_stages("winds").unwrap_err();
        assert!(e.contains("winds") && e.contains("flight"), "{e}");
    }
}
