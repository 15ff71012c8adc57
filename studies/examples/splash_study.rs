//! The splash study behind the sleeping defaults and `docs/validation.md` (section "Splash").
//!
//!     cargo run --release -p studies --example splash_study -- sleeping [--shots 64]
//!     cargo run --release -p studies --example splash_study -- validation [--shots 32]
//!
//! `sleeping`: the same shots (2 m/s at 15°, a 2 cm strip of the default bed) with sleeping off
//! (the reference) and over a grid of sleeping thresholds; prints, per setting, the cost (DEM
//! grain-steps per shot) and each splash statistic's difference from the reference in units of
//! its combined standard error, and writes `docs/img/splash_sleeping_<speed>.svg` (`--svg NAME`).
//! `validation`: restitution, rebound angle and ejecta against impact angle and speed, against
//! Beladjine et al. (2007); writes `docs/img/splash_*.svg` and prints the tables.

use dem::QuietTime;
use sim_driver::scene::SceneSource;
use studies::plot::{self, Chart, Series};
use studies::splash::{self, Condition, SplashOptions};
use studies::splash::{BELADJINE_A, BELADJINE_B};

/// Any error, printed by `main` (an example needs no error type of its own).
type Result<T> = std::result::Result<T, Box<dyn std::error::Error + Send + Sync>>;

/// Beladjine et al. (2007), 6 mm PVC beads on a 3D packing at 26 m/s, as tabulated from their
/// figures: impact angle [°], restitution e, rebound angle [°], ejected beads.
const BELADJINE: ([f64; 5], [f64; 5], [f64; 5], [f64; 5]) = (
    [10.0, 20.0, 40.0, 60.0, 90.0],
    [0.77, 0.61, 0.43, 0.26, 0.22],
    [21.21, 26.68, 33.87, 40.94, 90.01],
    [9.0, 14.0, 17.0, 21.0, 19.0],
);

fn arg(args: &[String], name: &str, default: u64) -> u64 {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn text(args: &[String], name: &str, default: &str) -> String {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .cloned()
        .unwrap_or_else(|| default.to_string())
}

/// The default grid: (sleep speed [m/s], quiet time, wake speed [m/s], never-wake depth (m);
/// 1 = none).
const DEFAULT_GRID: [(f64, QuietTime, f64, f64); 12] = [
    (1e-3, QuietTime::Seconds(2e-3), 5e-3, 1e-3),
    (1e-3, QuietTime::Seconds(2e-3), 5e-3, 1.0),
    (1e-3, QuietTime::Seconds(2e-3), 2e-2, 1.0),
    (1e-3, QuietTime::Seconds(2e-3), 5e-2, 1e-3),
    (1e-3, QuietTime::Seconds(2e-3), 5e-2, 1.0),
    (1e-3, QuietTime::Seconds(2e-3), 1e-1, 1.0),
    (2e-3, QuietTime::Seconds(2e-3), 5e-2, 1.0),
    (3e-3, QuietTime::Seconds(1e-3), 5e-2, 1.0),
    (1e-2, QuietTime::Seconds(1e-3), 5e-2, 1e-3),
    (1e-2, QuietTime::Seconds(1e-3), 5e-2, 1.0),
    (3e-2, QuietTime::Seconds(5e-4), 6e-2, 1.0),
    (3e-2, QuietTime::Seconds(5e-4), 1e-1, 1e-3),
];

/// One `--grid` entry `speed:time:wake:depth`, the time in seconds (`2e-3`) or in contact times
/// of the lightest pair (`20tc`).
fn grid_entry(g: &str) -> Result<(f64, QuietTime, f64, f64)> {
    let v: Vec<&str> = g.split(':').collect();
    let [speed, time, wake, depth] = v[..] else {
        return Err(format!("--grid entry {g:?}: expected speed:time:wake:depth").into());
    };
    let time = match time.strip_suffix("tc") {
        Some(n) => QuietTime::ContactTimes(n.parse()?),
        None => QuietTime::Seconds(time.parse()?),
    };
    Ok((speed.parse()?, time, wake.parse()?, depth.parse()?))
}

fn run(set: &[String], options: &SplashOptions) -> studies::Result<splash::SplashResults> {
    let args = SceneSource {
        set: set.to_vec(),
        ..SceneSource::default()
    };
    splash::compute(&args.params()?, options)
}

/// Ejecta of the same shots (same bed, same aim: the shot positions come from the scene seed
/// alone) with a setting and with the reference: the mean per-shot difference relative to the
/// reference mean, and its standard error. Pairing removes the shot-to-shot scatter of where a
/// grain lands, which dominates the unpaired standard errors, so this resolves changes of a few
/// percent that the unpaired z cannot.
fn paired_ejecta(on: &[splash::Shot], off: &[splash::Shot]) -> (f64, f64) {
    let d: Vec<f64> = on
        .iter()
        .zip(off)
        .map(|(a, b)| f64::from(a.ejecta) - f64::from(b.ejecta))
        .collect();
    let reference = off.iter().map(|s| f64::from(s.ejecta)).sum::<f64>() / off.len() as f64;
    let n = d.len() as f64;
    let mean = d.iter().sum::<f64>() / n;
    let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean / reference, (var / n).sqrt() / reference)
}

/// z = (a − b) / √(se_a² + se_b²).
fn z(a: &splash::SampleMean, b: &splash::SampleMean) -> f64 {
    (a.mean - b.mean) / (a.se * a.se + b.se * b.se).sqrt()
}

fn line(label: &str, c: &Condition, cost: f64, reference: Option<&Condition>) -> String {
    let zs = reference.map(|r| {
        format!(
            " | z: rebound {:+.2} e {:+.2} angle {:+.2} ejecta {:+.2}",
            z(&c.rebound, &r.rebound),
            z(&c.restitution, &r.restitution),
            z(&c.rebound_angle, &r.rebound_angle),
            z(&c.ejecta, &r.ejecta)
        )
    });
    format!(
        "{label:<44} cost {:>9.3e} | rebound {:.3}±{:.3} e {:.3}±{:.3} angle {:.1}±{:.1} ejecta {:.2}±{:.2}{}",
        cost,
        c.rebound.mean,
        c.rebound.se,
        c.restitution.mean,
        c.restitution.se,
        c.rebound_angle.mean,
        c.rebound_angle.se,
        c.ejecta.mean,
        c.ejecta.se,
        zs.unwrap_or_default()
    )
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).cloned().unwrap_or_else(|| "sleeping".into());
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/img");
    match mode.as_str() {
        "sleeping" => {
            let shots = arg(&args, "--shots", 64);
            // --condition V:DEG (default 2 m/s at 15°), --grid "speed:time:wake:depth;..." (time
            // in seconds, or `20tc` for contact times)
            let condition = text(&args, "--condition", "2:15");
            let (v, a) = condition.split_once(':').expect("--condition V:DEG");
            let options = SplashOptions {
                speeds: vec![v.parse()?],
                angles: vec![a.parse()?],
                repeat: shots,
            };
            let grid: Vec<(f64, QuietTime, f64, f64)> =
                match args.iter().position(|x| x == "--grid") {
                    Some(i) => args[i + 1]
                        .split(';')
                        .map(grid_entry)
                        .collect::<Result<_>>()?,
                    None => DEFAULT_GRID.to_vec(),
                };
            let base = vec!["domain.length=0.02".to_string()];
            let mut off = base.clone();
            off.push("dem.sleeping.enabled=false".into());
            let reference = run(&off, &options)?;
            let rc = reference.conditions[0];
            println!("condition {v} m/s at {a}°, {shots} shots");
            println!(
                "{}",
                line("sleeping off (reference)", &rc, rc.particle_steps, None)
            );
            let mut points = Vec::new();
            for (speed, time, wake, depth) in grid {
                let mut set = base.clone();
                set.extend([
                    format!("dem.sleeping.speed={speed}"),
                    format!("dem.sleeping.time={time}"),
                    format!("dem.sleeping.wake_speed={wake}"),
                    format!("domain.active_depth={depth}"),
                ]);
                let r = run(&set, &options)?;
                let c = r.conditions[0];
                let label = format!("speed {speed:.0e} time {time} wake {wake:.0e} depth {depth}");
                let (rel, rel_se) = paired_ejecta(&r.shots, &reference.shots);
                println!(
                    "{} | saving {:.2}x | paired ejecta change {:+.1}% ± {:.1}%",
                    line(&label, &c, c.particle_steps, Some(&rc)),
                    rc.particle_steps / c.particle_steps,
                    100.0 * rel,
                    100.0 * rel_se
                );
                let worst = [
                    z(&c.rebound, &rc.rebound),
                    z(&c.restitution, &rc.restitution),
                    z(&c.rebound_angle, &rc.rebound_angle),
                    z(&c.ejecta, &rc.ejecta),
                ]
                .into_iter()
                .filter(|v| v.is_finite())
                .map(f64::abs)
                .fold(0.0, f64::max);
                points.push((rc.particle_steps / c.particle_steps, worst, label));
            }
            let mut chart = Chart::new(
                format!("sleeping thresholds: saving against splash distortion ({v} m/s, {a}°)"),
                "cost saving: DEM grain-steps per shot, sleeping off / on",
                "largest |z| of the four splash statistics",
            );
            chart.x_log = true;
            // One series per setting, so the legend names every point.
            for (saving, worst, label) in points {
                chart = chart.with(Series::points(label, vec![(saving, worst)]));
            }
            chart.hlines.push((3.0, "|z| = 3".into()));
            let name = text(&args, "--svg", "sleeping_splash.svg");
            std::fs::write(
                format!("{root}/{name}"),
                plot::render(&[chart], 1, (900, 560))?,
            )?;
        }
        "validation" => {
            let shots = arg(&args, "--shots", 32);
            // A 5 cm strip of the default bed: 200 mean diameters, far more than a crater.
            let base = vec!["domain.length=0.05".to_string()];
            let d = 2.5e-4_f64;
            let sqrt_gd = (9.8 * d).sqrt();
            // Beladjine et al. (2007): 6 mm beads at 26 m/s, i.e. v/√(g d) = 107.
            let v_hat = splash::beladjine_speed_ratio();
            let v_b = v_hat * sqrt_gd;
            let angles = SplashOptions {
                speeds: vec![v_b],
                angles: BELADJINE.0.to_vec(),
                repeat: shots,
            };
            let by_angle = run(&base, &angles)?;
            let speeds = SplashOptions {
                speeds: vec![0.5, 1.0, 2.0, 3.0, 4.0, v_b],
                angles: vec![20.0],
                repeat: shots,
            };
            let by_speed = run(&base, &speeds)?;
            let sd = (9.8 * by_angle.bed.mean_diameter).sqrt();
            println!(
                "bed: {} grains, D = {:.4e} m, sqrt(g D) = {sd:.4} m/s",
                by_angle.bed.grains, by_angle.bed.mean_diameter
            );
            println!(
                "| θ (°) | e ours | e Beladjine | e_z ours | e_z Beladjine | rebound angle ours (°) | Beladjine (°) | ejecta ours | Beladjine |"
            );
            println!("|---|---|---|---|---|---|---|---|---|");
            for (k, c) in by_angle.conditions.iter().enumerate() {
                let th = BELADJINE.0[k];
                let ez_b =
                    BELADJINE.1[k] * BELADJINE.2[k].to_radians().sin() / th.to_radians().sin();
                println!(
                    "| {th} | {:.3} ± {:.3} | {:.2} | {:.3} ± {:.3} | {:.2} | {:.1} ± {:.1} | {:.1} | {:.2} ± {:.2} | {} |",
                    c.restitution.mean,
                    c.restitution.se,
                    BELADJINE.1[k],
                    c.vertical_restitution.mean,
                    c.vertical_restitution.se,
                    ez_b,
                    c.rebound_angle.mean,
                    c.rebound_angle.se,
                    BELADJINE.2[k],
                    c.ejecta.mean,
                    c.ejecta.se,
                    BELADJINE.3[k]
                );
            }
            println!("| v (m/s) | v/√(gD) | rebound fraction | e | rebound angle (°) | ejecta |");
            println!("|---|---|---|---|---|---|");
            for c in &by_speed.conditions {
                println!(
                    "| {:.2} | {:.1} | {:.2} ± {:.2} | {:.3} ± {:.3} | {:.1} ± {:.1} | {:.2} ± {:.2} |",
                    c.speed,
                    c.speed / sd,
                    c.rebound.mean,
                    c.rebound.se,
                    c.restitution.mean,
                    c.restitution.se,
                    c.rebound_angle.mean,
                    c.rebound_angle.se,
                    c.ejecta.mean,
                    c.ejecta.se
                );
            }
            // Linear fit N = a (v̂ − v̂_c) over the speeds with ejecta (least squares).
            let pts: Vec<(f64, f64)> = by_speed
                .conditions
                .iter()
                .map(|c| (c.speed / sd, c.ejecta.mean))
                .collect();
            let (n, sx, sy) = (
                pts.len() as f64,
                pts.iter().map(|p| p.0).sum::<f64>(),
                pts.iter().map(|p| p.1).sum::<f64>(),
            );
            let sxx = pts.iter().map(|p| p.0 * p.0).sum::<f64>();
            let sxy = pts.iter().map(|p| p.0 * p.1).sum::<f64>();
            let slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
            let icpt = (sy - slope * sx) / n;
            println!(
                "ejecta fit: N = {slope:.4} (v/√(gD) − {:.1})",
                -icpt / slope
            );

            let th_fit: Vec<(f64, f64)> = (5..=90)
                .map(|a| {
                    (
                        a as f64,
                        BELADJINE_A - BELADJINE_B * (a as f64).to_radians().sin(),
                    )
                })
                .collect();
            let ours = |f: &dyn Fn(&Condition) -> f64| -> Vec<(f64, f64)> {
                by_angle
                    .conditions
                    .iter()
                    .map(|c| (c.angle, f(c)))
                    .collect()
            };
            let theirs = |v: &[f64]| -> Vec<(f64, f64)> {
                BELADJINE.0.iter().copied().zip(v.iter().copied()).collect()
            };
            let e = Chart::new(
                format!("restitution at v/√(gd) = {v_hat:.0}"),
                "impact angle θ [°]",
                "e = |v_out| / |v_in|",
            )
            .with(Series::line(
                "Beladjine et al. 2007 fit: 0.87 − 0.72 sin θ",
                th_fit,
            ))
            .with(Series::points(
                "Beladjine et al. 2007 (6 mm beads, 3D)",
                theirs(&BELADJINE.1),
            ))
            .with(Series::points(
                "aeolian (250 µm, 2D), mean of shots",
                ours(&|c| c.restitution.mean),
            ));
            std::fs::write(
                format!("{root}/splash_restitution.svg"),
                plot::render(&[e], 1, (760, 520))?,
            )?;
            let ez_fit: Vec<(f64, f64)> = (8..=90)
                .map(|a| (a as f64, 0.30 / (a as f64).to_radians().sin() - 0.15))
                .collect();
            let ez_b: Vec<f64> = (0..5)
                .map(|k| {
                    BELADJINE.1[k] * BELADJINE.2[k].to_radians().sin()
                        / BELADJINE.0[k].to_radians().sin()
                })
                .collect();
            let ez = Chart::new(
                format!("vertical restitution at v/√(gd) = {v_hat:.0}"),
                "impact angle θ [°]",
                "e_z = v_out,z / |v_in,z|",
            )
            .with(Series::line(
                "Beladjine et al. 2007 fit: 0.30 / sin θ − 0.15",
                ez_fit,
            ))
            .with(Series::points(
                "Beladjine et al. 2007 (from e and the rebound angle)",
                theirs(&ez_b),
            ))
            .with(Series::points(
                "aeolian (250 µm, 2D)",
                ours(&|c| c.vertical_restitution.mean),
            ));
            let phi = Chart::new(
                format!("rebound angle at v/√(gd) = {v_hat:.0}"),
                "impact angle θ [°]",
                "rebound angle [°]",
            )
            .with(Series::points(
                "Beladjine et al. 2007",
                theirs(&BELADJINE.2),
            ))
            .with(Series::points("aeolian", ours(&|c| c.rebound_angle.mean)));
            std::fs::write(
                format!("{root}/splash_angles.svg"),
                plot::render(&[ez, phi], 2, (1400, 520))?,
            )?;
            let fit_line: Vec<(f64, f64)> = (0..=120)
                .map(|k| k as f64)
                .filter(|x| slope * x + icpt >= 0.0)
                .map(|x| (x, slope * x + icpt))
                .collect();
            // Two panels: against speed (ours at 20°, with the linear fit) and against angle at
            // Beladjine's v/√(gd) (ours beside theirs; on the speed axis they would all sit at one x).
            let nej = Chart::new(
                "ejected grains per impact, θ = 20°",
                "impact speed v / √(g D̄)",
                "ejecta per impact",
            )
            .with(Series::points("aeolian, θ = 20°", pts.clone()))
            .with(Series::line(
                format!("linear fit N = {slope:.3} (v/√(gD̄) − {:.0})", -icpt / slope),
                fit_line,
            ));
            let nej_angle = Chart::new(
                format!("ejected grains per impact at v/√(gd) = {v_hat:.0}"),
                "impact angle θ [°]",
                "ejecta per impact",
            )
            .with(Series::points(
                "Beladjine et al. 2007 (6 mm beads, 3D)",
                theirs(&BELADJINE.3),
            ))
            .with(Series::points(
                "aeolian (250 µm, 2D)",
                ours(&|c| c.ejecta.mean),
            ));
            std::fs::write(
                format!("{root}/splash_ejecta.svg"),
                plot::render(&[nej, nej_angle], 2, (1400, 520))?,
            )?;
        }
        other => return Err(format!("unknown mode {other}: sleeping or validation").into()),
    }
    Ok(())
}
