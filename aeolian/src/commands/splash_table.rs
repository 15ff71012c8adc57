//! `aeolian splash --table`: measures the splash table a `Splash` bed draws from
//! ([`sim_driver::splash_table`] has the protocol, the key and the cache), and writes it with a flat
//! CSV view and the Kok & Renno constants fitted to it.

use anyhow::Result;
use serde_json::json;

use studies::splash::num;

use super::SceneArgs;

/// Runs `aeolian splash --table`: measures the scene's table, writes it to `--out` (with a
/// flat CSV view, one row per shot, and the chart of its conditions) and to the cache.
pub fn run(scene: &SceneArgs, quiet: bool) -> Result<()> {
    let params = scene.params()?;
    let out = scene.out_dir("splash")?;
    let sp = &params.bed_model.splash;
    let total = sp.speeds.len() * sp.angles.len() * sp.repeat as usize;
    let bar = crate::progress::bar(total as u64, "splash table", quiet);
    let table =
        sim_driver::splash_table::measure(&params, &|done, _| bar.set_position(done as u64))?;
    bar.finish_and_clear();
    let cache = sim_driver::splash_table::cache_path(&params)?;
    sim_driver::splash_table::write(&table, &cache)?;
    out.write_bytes("splash_table.json", &table.to_json())?;
    out.write_csv(
        "splash_table.csv",
        &[
            "speed_m_s",
            "angle_deg",
            "radius_m",
            "spin_rad_s",
            "rolling_fraction",
            "rebound",
            "rebound_vx_m_s",
            "rebound_vy_m_s",
            "rebound_spin_rad_s",
            "ejecta",
            "ejecta_mean_speed_m_s",
            "contacts",
            "first_contact_normal_speed_m_s",
        ],
        |w| {
            for s in &table.shots {
                let (vx, vy) = s.rebound.map_or((f64::NAN, f64::NAN), |v| (v.x, v.y));
                let mean_ej = s.ejecta.iter().map(|e| e.velocity.length()).sum::<f64>()
                    / s.ejecta.len() as f64;
                let first = s.contacts.first().map_or(f64::NAN, |c| c.normal_speed);
                w.write_record(&[
                    num(s.speed),
                    num(s.angle_deg),
                    num(s.radius),
                    num(s.spin),
                    num(splash::rolling_fraction(s.spin, s.radius, s.speed)),
                    u8::from(s.rebound.is_some()).to_string(),
                    num(vx),
                    num(vy),
                    num(s.rebound_spin),
                    s.ejecta.len().to_string(),
                    num(mean_ej),
                    s.contacts.len().to_string(),
                    num(first),
                ])?;
            }
            Ok(())
        },
    )?;
    let fit = splash::KokRennoParams::fitted(&table, -params.dem.gravity().y);
    let summary = json!({
        "command": "splash --table",
        "scene": params.scene.to_json(),
        "shots": table.shots.len(),
        "speeds_m_s": table.speeds,
        "angles_deg": table.angles_deg,
        "repeat": table.repeat,
        "mean_diameter_m": table.mean_diameter,
        "checksum": format!("{:08x}", table.checksum),
        "cache": cache.display().to_string(),
        "kok_renno_fit": fit,
        "wall_s": table.wall_s,
    });
    out.write_json("summary.json", &summary)?;
    println!(
        "splash table: {} shots ({} speeds × {} angles × {}) in {:.1} s -> {} (cached as {})",
        table.shots.len(),
        table.speeds.len(),
        table.angles_deg.len(),
        table.repeat,
        table.wall_s,
        out.path().display(),
        cache.display()
    );
    Ok(())
}
