//! The charging study of `aeolian charge [SCENE]`: the charging model alone, as a contact-electrification researcher
//! explores it, with the scene's air (`env`), model (`charging`) and material (`grains`).
//!
//! Writes, in `--out` (default `out/charge`):
//!
//! - `pd0_vs_rh.csv` (`rh_percent,z0_m,pi,pd0`): the initial donor probability P_D(0) and its
//!   intermediates (film thickness z0, image-charge factor Π = E_2(a)) from 0.5 to 99 % RH in steps
//!   of `--rh-step`, with the scene's ξ0 (a material property: fixed while RH varies);
//! - `single_collision.csv` (`rh_percent,dq_C`): the net charge one collision of two identical
//!   fresh spheres of `--diameter` at `--speed` leaves on a sphere, on the same grid: the
//!   single-collision experiment of Xie et al. (2016, AIP Advances 6, 035117);
//! - `multi_collision.csv` (`n,q_C,pd`): a grain of `--diameter` hitting fresh bed grains (of the
//!   scene's mean diameter) `n = 1 … --collisions` times at `--speed`, at the scene's RH;
//! - `pd0_vs_rh.svg`, `single_collision.svg`, `multi_collision.svg` and `summary.json`.
//!
//! Without a DEM there is no measured overlap: every impact carries the Hertz maximum overlap of
//! the scene's material (`charging::experiment`), so `contact_area: Overlap` gives the Hertz
//! numbers here. The computation ([`compute`]) is separate from the files ([`write()`]) so that it
//! can be called and tested without the binary; the command's arguments are the binary's.

use crate::{Error, Result};
use charging::experiment::{
    SingleCollision, experiment_impact, multi_collision, pd0_vs_rh, rh_grid, single_collision_vs_rh,
};
use charging::{
    ChargeCounters, ChargeStep, ChargingModel, ChargingModelConfig, Pd0Terms, Sphere,
    contact_area_hertz, max_overlap_hertz,
};
use serde_json::json;

use sim_driver::output::OutDir;
use sim_driver::scene::SceneParams;

use crate::plot::{self, Chart, Series};

/// Default normal impact speed (m/s). Xie et al. (2016) do not give a speed we could find; 1 m/s
/// is the low end of the 1–3 m/s impact speeds of saltating sand, where the Hertz contact (and
/// the charge) is smallest, and the speed of the crate's own peak test.
pub const DEFAULT_SPEED: f64 = 1.0;
/// Default number of collisions of `multi_collision.csv`: enough for the 0.8ⁿ term to fade
/// (tenfold by n ≈ 10) and for the charge to reach the measured tens of µC/kg (20–45 collisions at
/// 1–3 m/s for 250 µm quartz, `docs/charging.md`).
pub const DEFAULT_COLLISIONS: i64 = 50;
/// Default humidity step of the RH grid (%): the grid of the crate's peak tests.
pub const DEFAULT_RH_STEP: f64 = 0.5;
/// The humidity grid spans `[RH_MIN, RH_MAX]` % (clipped to a table isotherm's range).
pub const RH_MIN: f64 = 0.5;
/// Upper end of the humidity grid (%).
pub const RH_MAX: f64 = 99.0;
/// Finest `--rh-step` (%): 98 501 rows per file; P_D(0) changes on a scale of ~1 % RH.
pub const MIN_RH_STEP: f64 = 1e-3;
/// Most collisions `--collisions` accepts: a CSV of a million rows (~40 MB).
pub const MAX_COLLISIONS: i64 = 1_000_000;
/// A measured |q/m| of saltating sand (C/kg), drawn in `multi_collision.svg` and used for
/// `collisions_to_field_q_over_m`: about −60 µC/kg at White Sands (Schmidt et al. 1998, J.
/// Geophys. Res. 103, 8997); Zheng et al. (2003) report tens of µC/kg in a wind tunnel.
pub const FIELD_Q_OVER_M: f64 = 60e-6;

/// The validated options of one `aeolian charge`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChargeOptions {
    /// Diameter of the spheres (m).
    pub diameter: f64,
    /// Normal impact speed (m/s).
    pub speed: f64,
    /// Collisions of the multi-collision series.
    pub collisions: u32,
    /// Humidity step (%).
    pub rh_step: f64,
}

/// Everything `aeolian charge` computes.
#[derive(Clone, Debug)]
pub struct ChargeReport {
    /// The options used.
    pub options: ChargeOptions,
    /// The sphere of the single-collision experiment and the hopping grain.
    pub sphere: Sphere,
    /// A bed grain of the multi-collision series (the scene's mean diameter).
    pub bed_grain: Sphere,
    /// Rows of `pd0_vs_rh.csv`.
    pub pd0: Vec<Pd0Terms>,
    /// Rows of `single_collision.csv`.
    pub single: Vec<SingleCollision>,
    /// Rows of `multi_collision.csv`, n = 1 … N.
    pub multi: Vec<ChargeStep>,
    /// Clamp counters of the multi-collision series.
    pub counters: ChargeCounters,
    /// Hertz maximum overlap of the single collision (m).
    pub single_overlap: f64,
    /// Hertz maximum contact area of the single collision (m²).
    pub single_area: f64,
    /// Hertz maximum contact area of a grain–bed impact (m²).
    pub bed_area: f64,
    /// Net charge of the single collision at the scene's humidity (C).
    pub single_at_scene_rh: f64,
    /// Humidity of the largest |Δq| on the grid, and that Δq (C); `None` if Δq does not vary
    /// with humidity (a model without humidity dependence).
    pub peak: Option<(f64, f64)>,
    /// Humidity where P_D(0) = 1/2 with the scene's ξ0 (%), root-found; `None` if not crossed.
    pub half_donor_rh: Option<f64>,
    /// Largest |q| the mosaic recursion can give the grain (C): P_D → 1; `None` for another model.
    pub saturation_charge: Option<f64>,
    /// Mosaic model: the charge per collision once the δⁿ term has faded, with the grain's P_D
    /// still ≈ P_D(0): `s α ρ0 S P_D(0)(1 − P_D(0))` (C); `None` for another model.
    pub faded_collision_charge: Option<f64>,
    /// First n at which |q/m| reaches [`FIELD_Q_OVER_M`], if within the series.
    pub collisions_to_field: Option<u32>,
    /// What the reader should know (a flat curve, a peak at the edge of the grid).
    pub warnings: Vec<String>,
}

impl ChargeReport {
    /// Mass of the hopping grain (kg).
    pub fn grain_mass(&self) -> f64 {
        self.sphere.mass()
    }
    /// The last row of the multi-collision series.
    pub fn last(&self) -> ChargeStep {
        *self.multi.last().expect("at least one collision")
    }
}

/// Runs the three experiments of `aeolian charge` for a validated scene.
pub fn compute(params: &SceneParams, options: &ChargeOptions) -> Result<ChargeReport> {
    let p = &params.charging;
    let density = params.material.density;
    let sphere = Sphere {
        radius: 0.5 * options.diameter,
        density,
    };
    let bed_grain = Sphere {
        radius: 0.5 * params.expected_mean_diameter(),
        density,
    };

    // A table isotherm covers only its measured range: the grid stays inside it.
    let (lo, hi) = p.isotherm().rh_range();
    let (rh_lo, rh_hi) = (RH_MIN.max(lo), RH_MAX.min(hi));
    let grid = rh_grid(rh_lo, rh_hi, options.rh_step);
    if grid.is_empty() {
        return Err(Error::NoHumidity {
            lo,
            hi,
            min: RH_MIN,
            max: RH_MAX,
        });
    }
    let mut warnings = Vec::new();
    if rh_lo > RH_MIN || rh_hi < RH_MAX {
        warnings.push(format!(
            "the isotherm table covers RH [{lo}, {hi}] %: the humidity grid is clipped to [{rh_lo}, {rh_hi}] %"
        ));
    }

    let pd0 = pd0_vs_rh(p, &grid)?;
    let single = single_collision_vs_rh(p, &grid, sphere, options.speed)?;
    let pair = experiment_impact(p, sphere, sphere, options.speed);
    let single_at_scene_rh = p
        .model()
        .first_collision_charge(&pair)
        .map_err(charging::ChargingError::from)?;
    let (mut rows, counters) =
        multi_collision(p, sphere, bed_grain, options.speed, options.collisions)?;
    rows.retain(|r| r.n > 0);

    let e_star = p.effective_modulus();
    let bed_impact = experiment_impact(p, sphere, bed_grain, options.speed);
    let bed_area = contact_area_hertz(options.speed, bed_impact.r_eff, bed_impact.m_eff, e_star);
    // The saturation and faded-charge formulas are the mosaic recursion's.
    let mosaic = matches!(params.scene.charging.model, ChargingModelConfig::Mosaic);
    let peak = grid_peak(&single);
    match peak {
        None => warnings.push(
            "the single-collision charge is the same at every humidity (the model has no humidity dependence): no peak"
                .to_owned(),
        ),
        Some((rh, _)) if rh == grid[0] || rh == grid[grid.len() - 1] => warnings.push(format!(
            "the single-collision charge peaks at the edge of the grid ({rh} % RH): the true peak may lie outside [{}, {}] %",
            grid[0],
            grid[grid.len() - 1]
        )),
        Some(_) => {}
    }
    if counters.clamped() > 0 {
        warnings.push(format!(
            "P_D was clamped to [0, 1] {} times (largest excursion {:.3e}): one collision moved it by more than its room",
            counters.clamped(),
            counters.max_excursion
        ));
    }
    let mass = sphere.mass();
    let collisions_to_field = rows
        .iter()
        .find(|r| (r.charge / mass).abs() >= FIELD_Q_OVER_M)
        .map(|r| r.n);

    Ok(ChargeReport {
        options: *options,
        sphere,
        bed_grain,
        pd0,
        single,
        multi: rows,
        counters,
        single_overlap: max_overlap_hertz(options.speed, pair.r_eff, pair.m_eff, e_star),
        single_area: contact_area_hertz(options.speed, pair.r_eff, pair.m_eff, e_star),
        bed_area,
        single_at_scene_rh,
        peak,
        half_donor_rh: p.half_donor_rh(),
        saturation_charge: mosaic.then(|| p.saturation_charge(sphere.radius)),
        faded_collision_charge: mosaic.then(|| {
            let pd0 = p.pd0();
            p.donor_sign().factor() * p.alpha() * p.rho0() * bed_area * pd0 * (1.0 - pd0)
        }),
        collisions_to_field,
        warnings,
    })
}

/// The grid humidity of the largest |Δq| (the first if tied), or `None` if |Δq| is the same
/// everywhere to rounding (nothing peaks).
fn grid_peak(rows: &[SingleCollision]) -> Option<(f64, f64)> {
    let best = rows.iter().max_by(|a, b| {
        a.dq.abs()
            .total_cmp(&b.dq.abs())
            .then(b.rh_percent.total_cmp(&a.rh_percent))
    })?;
    let least = rows
        .iter()
        .map(|r| r.dq.abs())
        .fold(f64::INFINITY, f64::min);
    // A flat curve differs only by rounding of the same product (a few ulps).
    if best.dq.abs() - least <= 1e-12 * best.dq.abs() {
        return None;
    }
    Some((best.rh_percent, best.dq))
}

/// Writes the CSV files, the plots and `summary.json` into `out`.
pub fn write(params: &SceneParams, report: &ChargeReport, out: &OutDir, wall_s: f64) -> Result<()> {
    out.write_csv("pd0_vs_rh.csv", &["rh_percent", "z0_m", "pi", "pd0"], |w| {
        for t in &report.pd0 {
            w.write_record(&[num(t.rh_percent), num(t.z0), num(t.pi), num(t.pd0)])?;
        }
        Ok(())
    })?;
    out.write_csv("single_collision.csv", &["rh_percent", "dq_C"], |w| {
        for r in &report.single {
            w.write_record(&[num(r.rh_percent), num(r.dq)])?;
        }
        Ok(())
    })?;
    out.write_csv("multi_collision.csv", &["n", "q_C", "pd"], |w| {
        for r in &report.multi {
            w.write_record(&[r.n.to_string(), num(r.charge), num(r.donor_probability)])?;
        }
        Ok(())
    })?;
    out.write_bytes("pd0_vs_rh.svg", pd0_svg(params, report)?.as_bytes())?;
    out.write_bytes(
        "single_collision.svg",
        single_collision_svg(params, report)?.as_bytes(),
    )?;
    out.write_bytes(
        "multi_collision.svg",
        multi_collision_svg(params, report)?.as_bytes(),
    )?;
    out.write_json("summary.json", &summary(params, report, wall_s))?;
    Ok(())
}

/// A number as the shortest text that reads back to the same `f64`: plain for moderate
/// magnitudes, scientific (`7.03e-15`) otherwise, so that small charges stay readable; `-0` is
/// written `0`.
fn num(v: f64) -> String {
    if v == 0.0 {
        "0".to_owned()
    } else if (1e-3..1e6).contains(&v.abs()) {
        v.to_string()
    } else {
        format!("{v:e}")
    }
}

/// `summary.json`.
fn summary(params: &SceneParams, r: &ChargeReport, wall_s: f64) -> serde_json::Value {
    let p = &params.charging;
    let last = r.last();
    let mass = r.grain_mass();
    let c = &r.counters;
    json!({
        "command": "charge",
        "scene": params.scene.to_json(),
        "options": {
            "diameter_m": r.options.diameter,
            "speed_m_s": r.options.speed,
            "collisions": r.options.collisions,
            "rh_step_percent": r.options.rh_step,
        },
        "bed_grain_diameter_m": 2.0 * r.bed_grain.radius,
        "grain_mass_kg": mass,
        "rh_percent": p.env().rh(),
        "temperature_K": p.env().temperature(),
        "pd0": p.pd0(),
        "xi0_eV": p.xi0_ev(),
        "half_donor_rh_percent": r.half_donor_rh,
        "single_collision_peak_rh_percent": r.peak.map(|(rh, _)| rh),
        "single_collision_peak_dq_C": r.peak.map(|(_, dq)| dq),
        "single_collision_dq_at_scene_rh_C": r.single_at_scene_rh,
        "single_collision_overlap_m": r.single_overlap,
        "single_collision_contact_area_m2": r.single_area,
        "bed_contact_area_m2": r.bed_area,
        "first_collision_charge_C": r.multi[0].charge,
        "q_C": last.charge,
        "q_over_m_C_kg": last.charge / mass,
        "pd": last.donor_probability,
        "saturation_charge_C": r.saturation_charge,
        "saturation_q_over_m_C_kg": r.saturation_charge.map(|q| q / mass),
        "faded_collision_charge_C": r.faded_collision_charge,
        "field_q_over_m_C_kg": FIELD_Q_OVER_M,
        "collisions_to_field_q_over_m": r.collisions_to_field,
        "counters": {
            "impacts": c.impacts,
            "clamped_low": c.clamped_low,
            "clamped_high": c.clamped_high,
            "max_excursion": c.max_excursion,
        },
        "wall_s": wall_s,
        "warnings": r.warnings,
    })
}

/// `pd0_vs_rh.svg`: P_D(0) and P_D(0)(1 − P_D(0)) with the half-donor humidity; the film and Π.
fn pd0_svg(params: &SceneParams, r: &ChargeReport) -> Result<String> {
    let p = &params.charging;
    let mut main = Chart::new(
        format!("P_D(0) against humidity (ξ0 = {:.4} eV)", p.xi0_ev()),
        "relative humidity (%)",
        "probability",
    )
    .with(Series::line(
        "P_D(0)",
        r.pd0.iter().map(|t| (t.rh_percent, t.pd0)).collect(),
    ))
    .with(Series::line(
        "P_D(0)(1 − P_D(0)) ∝ single-collision charge",
        r.pd0
            .iter()
            .map(|t| (t.rh_percent, t.pd0 * (1.0 - t.pd0)))
            .collect(),
    ))
    .with(Series::points(
        format!("scene: RH {} %, P_D(0) = {:.3}", p.env().rh(), p.pd0()),
        vec![(p.env().rh(), p.pd0())],
    ));
    if let Some(h) = r.half_donor_rh {
        main.vlines
            .push((h, format!("P_D(0) = 1/2 at {h:.2} % RH (peak)")));
    }
    let mut film =
        Chart::new("water film (isotherm)", "relative humidity (%)", "z0 (nm)").with(Series::line(
            "z0",
            r.pd0.iter().map(|t| (t.rh_percent, t.z0 * 1e9)).collect(),
        ));
    film.y_log = true;
    let mut image = Chart::new(
        "image-charge factor Π = E_2(a)",
        "relative humidity (%)",
        "Π",
    )
    .with(Series::line(
        "Π",
        r.pd0.iter().map(|t| (t.rh_percent, t.pi)).collect(),
    ));
    image.y_log = true;
    plot::render(&[main, film, image], 3, (1650, 480))
}

/// The scene's charging model, for legends.
fn model_name(params: &SceneParams) -> &'static str {
    match params.scene.charging.model {
        ChargingModelConfig::Mosaic => "mosaic",
        ChargingModelConfig::ConstantDensity(_) => "constant-density",
        ChargingModelConfig::TrappedElectron(_) => "trapped-electron",
    }
}

/// `single_collision.svg`: Δq of one collision of two identical spheres against humidity, its peak,
/// and the humidity band of the measured maximum.
fn single_collision_svg(params: &SceneParams, r: &ChargeReport) -> Result<String> {
    let fc = 1e15;
    let mut chart = Chart::new(
        format!(
            "single collision: two {:.0} µm spheres ({} kg/m³, E = {:.3e} Pa) at {} m/s",
            r.options.diameter * 1e6,
            params.material.density,
            params.material.elastic.youngs_modulus(),
            r.options.speed
        ),
        "relative humidity (%)",
        "net charge Δq (fC)",
    )
    .with(Series::line(
        format!(
            "{} model, ξ0 = {:.4} eV fixed",
            model_name(params),
            params.charging.xi0_ev()
        ),
        r.single.iter().map(|s| (s.rh_percent, s.dq * fc)).collect(),
    ));
    if let Some((rh, dq)) = r.peak {
        // Xie et al. (2016) report the measured net charge largest in 20–40 % RH: a humidity
        // range, not a magnitude comparable with this sphere (theirs are glass, of another
        // size), drawn just beyond the model's peak so that it hides neither.
        chart = chart
            .with(Series::line_points(
                "Xie et al. 2016 (AIP Adv. 6, 035117): measured maximum in 20–40 % RH (range only)",
                vec![(20.0, 1.04 * dq * fc), (40.0, 1.04 * dq * fc)],
            ))
            .with(Series::points(
                format!("peak: {rh} % RH, {:.3} fC", dq * fc),
                vec![(rh, dq * fc)],
            ));
    }
    plot::render(&[chart], 1, (900, 560))
}

/// `multi_collision.svg`: |q| and |q/m| against n with the saturation level (mosaic model) and a
/// field value, and the charge of each collision as the δⁿ term fades.
fn multi_collision_svg(params: &SceneParams, r: &ChargeReport) -> Result<String> {
    let mass = r.grain_mass();
    let sign = if r.last().charge < 0.0 {
        "q < 0"
    } else {
        "q ≥ 0"
    };
    let mut q = Chart::new(
        format!(
            "charge after n collisions ({sign}), {:.0} µm at {} m/s, RH {} %",
            r.options.diameter * 1e6,
            r.options.speed,
            params.env.rh()
        ),
        "collisions n",
        "|q| (C)",
    )
    .with(Series::line_points(
        "|q|",
        r.multi
            .iter()
            .map(|s| (f64::from(s.n), s.charge.abs()))
            .collect(),
    ));
    q.x_log = true;
    q.y_log = true;
    let mut qm = Chart::new("charge-to-mass ratio", "collisions n", "|q/m| (µC/kg)").with(
        Series::line_points(
            "|q/m|",
            r.multi
                .iter()
                .map(|s| (f64::from(s.n), (s.charge / mass).abs() * 1e6))
                .collect(),
        ),
    );
    qm.x_log = true;
    qm.y_log = true;
    if let Some(sat) = r.saturation_charge {
        q.hlines
            .push((sat, format!("saturation T_i ρ (1 − P_D(0)) = {sat:.3e} C")));
        qm.hlines.push((
            sat / mass * 1e6,
            format!("saturation {:.3e} µC/kg", sat / mass * 1e6),
        ));
    }
    qm.hlines.push((
        FIELD_Q_OVER_M * 1e6,
        format!(
            "measured in the field ≈ {} µC/kg (Schmidt et al. 1998)",
            FIELD_Q_OVER_M * 1e6
        ),
    ));
    let fc = 1e15;
    let mut previous = 0.0;
    let per_collision: Vec<(f64, f64)> = r
        .multi
        .iter()
        .map(|s| {
            let dq = s.charge - previous;
            previous = s.charge;
            (f64::from(s.n), dq * fc)
        })
        .collect();
    let mut each = Chart::new("charge of each collision", "collisions n", "Δq_n (fC)")
        .with(Series::line_points("Δq_n = q_n − q_(n−1)", per_collision));
    each.x_log = true;
    if let Some(faded) = r.faded_collision_charge {
        each.hlines.push((
            faded * fc,
            format!(
                "δⁿ faded: s α ρ0 S P_D(0)(1 − P_D(0)) = {:.3} fC",
                faded * fc
            ),
        ));
    }
    plot::render(&[q, qm, each], 3, (1650, 480))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back_exactly() {
        for v in [
            0.5,
            99.0,
            7.030891016954442e-15,
            -1.6e-12,
            6.9e-24,
            0.999_999_999_770_827_1,
            1e6,
            1e-3,
        ] {
            assert_eq!(num(v).parse::<f64>().unwrap(), v, "{}", num(v));
        }
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(7.03e-15), "7.03e-15");
        assert_eq!(num(0.5), "0.5");
    }
}
