//! `aeolian splash [SCENE] --speed V --angle DEG --repeat N`: fire single grains into the scene's
//! bed and measure rebound and ejection (the experiment is [`studies::splash`]'s; this is the
//! command: its arguments, checked, and its files).
//!
//! Files: `splash.csv` (one row per shot: `speed_m_s,angle_deg,rebound,restitution,
//! rebound_angle_deg,ejecta`, then `vertical_restitution,x_m,shot,particle_steps`; the restitution
//! and rebound angle of a shot that does not rebound are `NaN`), `summary.json` (per condition:
//! the means and their standard errors, the rebound fraction; the cost in grain-steps),
//! `splash.svg`. With `--table`, the splash table instead ([`super::splash_table`]).

use anyhow::{Result, bail};
use clap::Args;
use serde_json::json;
use sim_driver::splash_shot::{MAX_SPEED, SETTLE_TIME, WINDOW};
use studies::splash::{MAX_REPEAT, SplashOptions, compute, num, render};

use super::SceneArgs;

/// Arguments of `aeolian splash`.
#[derive(Args, Clone, Debug)]
pub struct SplashArgs {
    #[command(flatten)]
    /// Scene, overrides, output folder.
    pub scene: SceneArgs,
    /// Impact speed(s) [m/s], > 0; a comma-separated list runs every speed.
    #[arg(
        long,
        value_name = "V",
        value_delimiter = ',',
        default_value = "2",
        allow_hyphen_values = true
    )]
    pub speed: Vec<f64>,
    /// Impact angle(s) below the horizontal (degrees), in (0, 90]; a list runs every angle.
    #[arg(
        long,
        value_name = "DEG",
        value_delimiter = ',',
        default_value = "15",
        allow_hyphen_values = true
    )]
    pub angle: Vec<f64>,
    /// Shots per (speed, angle), 1 to 100000.
    #[arg(
        long,
        value_name = "N",
        default_value_t = 20,
        allow_negative_numbers = true
    )]
    pub repeat: i64,
    /// Measure the splash table a `Splash` bed draws from, over the scene's `bed.splash` grid
    /// (`--speed`, `--angle`, `--repeat` are then unused): `splash_table.json` in `--out` and in
    /// the cache, where `aeolian run --set bed.model=Splash` finds it.
    #[arg(long)]
    pub table: bool,
}

impl Default for SplashArgs {
    fn default() -> Self {
        Self {
            scene: SceneArgs::default(),
            speed: vec![2.0],
            angle: vec![15.0],
            repeat: 20,
            table: false,
        }
    }
}

impl SplashArgs {
    /// The options, checked (before anything is read or written).
    pub fn options(&self) -> Result<SplashOptions> {
        if self.speed.is_empty() {
            bail!("--speed: give at least one impact speed [m/s]");
        }
        for &v in &self.speed {
            if !(v.is_finite() && v > 0.0 && v <= MAX_SPEED) {
                bail!("--speed = {v}: an impact speed must be in (0, {MAX_SPEED}] m/s");
            }
        }
        if self.angle.is_empty() {
            bail!("--angle: give at least one impact angle [degrees]");
        }
        for &a in &self.angle {
            if !(a.is_finite() && a > 0.0 && a <= 90.0) {
                bail!(
                    "--angle = {a}: an impact angle below the horizontal must be in (0, 90] degrees"
                );
            }
        }
        if !(1..=MAX_REPEAT as i64).contains(&self.repeat) {
            bail!(
                "--repeat = {}: the shots per condition must be 1 to {MAX_REPEAT}",
                self.repeat
            );
        }
        Ok(SplashOptions {
            speeds: self.speed.clone(),
            angles: self.angle.clone(),
            repeat: self.repeat as u64,
        })
    }
}

/// Runs `aeolian splash`.
pub fn run(args: &SplashArgs, quiet: bool) -> Result<()> {
    if args.table {
        return super::splash_table::run(&args.scene, quiet);
    }
    let options = args.options()?;
    let params = args.scene.params()?;
    let out = args.scene.out_dir("splash")?;
    let bar = crate::progress::bar(1, "splash", quiet);
    let results = compute(&params, &options)?;
    bar.finish_and_clear();
    out.write_csv(
        "splash.csv",
        &[
            "speed_m_s",
            "angle_deg",
            "rebound",
            "restitution",
            "rebound_angle_deg",
            "ejecta",
            "vertical_restitution",
            "x_m",
            "shot",
            "particle_steps",
        ],
        |w| {
            for s in &results.shots {
                w.write_record(&[
                    num(s.speed),
                    num(s.angle),
                    u8::from(s.rebound).to_string(),
                    num(s.restitution),
                    num(s.rebound_angle),
                    s.ejecta.to_string(),
                    num(s.vertical_restitution),
                    num(s.x),
                    s.shot.to_string(),
                    s.particle_steps.to_string(),
                ])?;
            }
            Ok(())
        },
    )?;
    let b = &results.bed;
    let sqrt_gd = (9.8 * b.mean_diameter).sqrt();
    let mut warnings: Vec<String> = params.dem.step_warning().into_iter().collect();
    for c in &results.conditions {
        if c.rebound.mean == 0.0 {
            warnings.push(format!(
                "no shot rebounded at {} m/s, {}°: restitution and rebound angle are undefined",
                c.speed, c.angle
            ));
        }
    }
    let summary = json!({
        "command": "splash",
        "scene": params.scene.to_json(),
        "n_grains": b.grains,
        "mean_diameter_m": b.mean_diameter,
        "bed_surface_m": b.surface,
        "settle_time_s": SETTLE_TIME,
        "window_s": WINDOW,
        "sleeping": params.dem.config().sleeping.enabled,
        "repeat": options.repeat,
        "sqrt_g_d_m_s": sqrt_gd,
        "conditions": results.conditions,
        // The means of the first condition at the top level (the usual one-condition call).
        "rebound_fraction": results.conditions[0].rebound.mean,
        "restitution": results.conditions[0].restitution.mean,
        "restitution_se": results.conditions[0].restitution.se,
        "rebound_angle_deg": results.conditions[0].rebound_angle.mean,
        "rebound_angle_deg_se": results.conditions[0].rebound_angle.se,
        "ejecta": results.conditions[0].ejecta.mean,
        "ejecta_se": results.conditions[0].ejecta.se,
        "particle_steps": results.shots.iter().map(|s| s.particle_steps).sum::<u64>() + b.particle_steps,
        "wall_s": results.wall_s,
        "warnings": warnings,
    });
    out.write_json("summary.json", &summary)?;
    out.write_bytes("splash.svg", render(&results)?.as_bytes())?;
    for c in &results.conditions {
        println!(
            "splash {} m/s at {}°: rebound {:.2}, e = {:.3} ± {:.3}, rebound angle {:.1} ± {:.1}°, ejecta {:.2} ± {:.2} ({} shots)",
            c.speed,
            c.angle,
            c.rebound.mean,
            c.restitution.mean,
            c.restitution.se,
            c.rebound_angle.mean,
            c.rebound_angle.se,
            c.ejecta.mean,
            c.ejecta.se,
            options.repeat
        );
    }
    println!(
        "splash: {} shots on {} grains in {:.1} s -> {}",
        results.shots.len(),
        b.grains,
        results.wall_s,
        out.path().display()
    );
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_are_checked() {
        let ok = SplashArgs::default();
        assert!(ok.options().is_ok());
        for (speed, angle, repeat, words) in [
            (vec![0.0], vec![10.0], 5, "--speed = 0"),
            (vec![f64::NAN], vec![10.0], 5, "--speed"),
            (vec![2.0], vec![95.0], 5, "--angle = 95"),
            (vec![2.0], vec![10.0], 0, "--repeat = 0"),
        ] {
            let a = SplashArgs {
                speed,
                angle,
                repeat,
                ..SplashArgs::default()
            };
            let e = a.options().unwrap_err().to_string();
            assert!(e.contains(words), "{e}");
        }
    }
}
