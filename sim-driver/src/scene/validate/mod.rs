//! [`SceneParams`]: a scene validated once, with what its sections derive.

use bed_gen::{AftMep, BedSpec};

mod checks;

use super::error::IntoSceneError as _;
use super::{
    GeneratorConfig, InitConfig, ModulesConfig, OutputConfig, RunConfig, Scene, SceneError,
};
use crate::flight::FlightConfig;
use checks::{charging_error, positive, rounded, size_bound_paths, within, without_variants};

/// Bulk area fraction assumed for the grain-count estimate of `aeolian check` (AFT-MEP beds come
/// out at 0.82–0.84).
pub const TYPICAL_PACKING: f64 = 0.83;

/// The largest bed the driver accepts: beyond this the bed alone needs gigabytes and a run hours.
pub const MAX_GRAINS: f64 = 5.0e6;

/// Grain diameters the driver accepts (m): from fine dust to fine gravel. Below, the contact step
/// of the lightest pair underflows (and cohesion, which the model lacks, rules); above, a grain no
/// longer saltates.
const DIAMETER_RANGE: (f64, f64) = (1e-6, 1e-2);

/// Grain densities the driver accepts [kg/m³]: from foam beads (about 15) to the densest metals
/// (osmium, 22 590).
const DENSITY_RANGE: (f64, f64) = (10.0, 3e4);

/// Friction velocities the driver accepts [m/s]: below 1 mm/s the air is still (sand moves from
/// about 0.2 m/s); a hurricane's u* is about 3 m/s.
const U_STAR_RANGE: (f64, f64) = (1e-3, 10.0);

/// von Kármán constants the driver accepts (measured: 0.38–0.42).
const KAPPA_RANGE: (f64, f64) = (0.1, 1.0);

/// The thinnest wind-column length the driver accepts (roughness, lowest cell) (m): a nanometre,
/// a few water molecules.
const MIN_WIND_LENGTH: f64 = 1e-9;

/// The tallest wind column the driver accepts (m): the atmospheric surface layer.
const MAX_WIND_HEIGHT: f64 = 1e3;

/// At most this many contact steps Δt2 per flight step Δt1.
const MAX_CONTACT_STEPS_PER_FLIGHT_STEP: f64 = 1e6;

/// At most this many flight steps in a run (`run.t_max / flight.dt`): about a day of simulated
/// time at the default step, weeks of computing.
const MAX_FLIGHT_STEPS: f64 = 1e9;

/// At most this many output rows in a run (`run.t_max / output.interval`): a run keeps every row's
/// profiles in memory, a few kilobytes each.
const MAX_OUTPUT_ROWS: f64 = 1e5;

/// At most this many profile bins (`output.profile_height / output.bin_height`).
const MAX_PROFILE_BINS: f64 = 1e4;

/// At most this many size class edges (`output.size_classes`): a column of `series.csv` each.
const MAX_SIZE_EDGES: usize = 16;

/// Relative tolerance of "a whole number of flight steps" (`output.interval`).
const WHOLE_STEPS_TOLERANCE: f64 = 1e-9;

/// The validated grain material.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Density ρ_p [kg/m³].
    pub density: f64,
    /// Elastic constants for the charge model's Hertz contact area.
    pub elastic: charging::GrainMaterial,
}

/// A validated scene.
#[derive(Clone, Debug)]
pub struct SceneParams {
    /// The scene it was built from (after overrides), for `summary.json`.
    pub scene: Scene,
    /// Seed of every random number.
    pub seed: u64,
    /// What bed to generate.
    pub bed: BedSpec,
    /// The bed read from `domain.bed_from`, if any (then `bed` is not generated).
    pub bed_from: Option<crate::bed::ImportedBed>,
    /// The bed generator.
    pub generator: AftMep,
    /// The bed model and its splash statistics (`bed`).
    pub bed_model: super::BedConfig,
    /// Grain material.
    pub material: Material,
    /// The air.
    pub env: charging::EnvParams,
    /// The charge model, at the scene's humidity.
    pub charging: charging::ChargingParams,
    /// The wind column (roughness resolved with the distribution's mean diameter; a run resolves
    /// it again with the bed's measured one).
    pub wind: wind::WindParams,
    /// The field solvers.
    pub field: efield::FieldParams,
    /// Contact mechanics, with the contact time and step Δt2.
    pub dem: dem::DemParams,
    /// Free flight: Δt1, drag law, integrator.
    pub flight: FlightConfig,
    /// η, the lateral factor.
    pub lateral_factor: f64,
    /// The initial disturbance.
    pub init: InitConfig,
    /// Module switches.
    pub modules: ModulesConfig,
    /// Outputs.
    pub output: OutputConfig,
    /// Run control.
    pub run: RunConfig,
}

impl SceneParams {
    /// Validates every section of `scene`; the first problem found is returned.
    pub fn new(scene: &Scene) -> Result<Self, SceneError> {
        let g = &scene.grains;
        positive("grains.density", g.density, "a density [kg/m³]")?;
        within(
            "grains.density",
            g.density,
            DENSITY_RANGE,
            "kg/m³",
            "a grain density",
            "from foam beads (about 15 kg/m³) to the densest metals (osmium: 22 590 kg/m³)",
        )?;
        let elastic = charging::GrainMaterial::new(g.youngs_modulus, g.poisson_ratio)
            .map_err(|e| charging_error("grains", e))?;
        let material = Material {
            density: g.density,
            elastic,
        };

        let d = &scene.domain;
        // The size distribution's own errors are BedSpec's below; a valid one must stay within the
        // diameters the contact step, the wind's roughness and the broad phase are made for.
        if let Ok(sizes) = bed_gen::SizeParams::try_from(&g.size) {
            let (min_path, max_path) = size_bound_paths(&g.size);
            let why = "from fine dust to fine gravel: the contact step of smaller grains underflows \
                       (and cohesion, which the model lacks, holds them), larger ones do not saltate";
            within(
                min_path,
                sizes.min_diameter(),
                DIAMETER_RANGE,
                "m",
                "the smallest diameter",
                why,
            )?;
            within(
                max_path,
                sizes.max_diameter(),
                DIAMETER_RANGE,
                "m",
                "the largest diameter",
                why,
            )?;
        }
        let bed = BedSpec::new(d.length, d.bed_depth, d.grain_count, &g.size).map_err(|e| {
            let e = e.in_section("domain");
            // BedSpec names the sizes `size.<field>`: they live in `grains`.
            match e {
                SceneError::Invalid {
                    path,
                    value,
                    reason,
                } if path.starts_with("domain.size") => SceneError::Invalid {
                    path: path.replacen("domain.", "grains.", 1),
                    value,
                    reason,
                },
                SceneError::Invalid {
                    path,
                    value,
                    reason,
                } if path == "domain.depth" => SceneError::Invalid {
                    path: "domain.bed_depth".into(),
                    value,
                    reason: if reason.contains("largest") {
                        format!("{reason}, the largest of grains.size")
                    } else {
                        reason
                    },
                },
                SceneError::Invalid {
                    path,
                    value,
                    reason,
                } if path == "domain.length" && reason.contains("largest") => SceneError::Invalid {
                    path,
                    value,
                    reason: format!("{reason}, the largest of grains.size"),
                },
                SceneError::Invalid {
                    path,
                    value,
                    reason,
                } if path == "domain.count" => SceneError::Invalid {
                    path: "domain.grain_count".into(),
                    value,
                    reason,
                },
                other => other,
            }
        })?;
        if d.bed_depth > d.length {
            return Err(SceneError::invalid(
                "domain.bed_depth",
                d.bed_depth,
                format!(
                    "the bed must not be deeper than the domain is long (domain.length = {} m): this is a column, not a bed",
                    d.length
                ),
            ));
        }
        let mean_diameters = d.length / bed.sizes.mean_diameter();
        if mean_diameters > MAX_GRAINS {
            return Err(SceneError::invalid(
                "domain.length",
                d.length,
                format!(
                    "the strip would be {mean_diameters:.2e} mean diameters long, more than the {MAX_GRAINS:.0e} \
                     grains the driver accepts in a bed even one grain deep: shorten it, or choose coarser \
                     grains (grains.size)"
                ),
            ));
        }
        let expected = bed.expected_count(TYPICAL_PACKING);
        if expected > MAX_GRAINS {
            return Err(SceneError::invalid(
                "domain.bed_depth",
                d.bed_depth,
                format!(
                    "the bed would hold about {expected:.2e} grains, more than the {MAX_GRAINS:.0e} the driver accepts: \
                     shorten domain.length or domain.bed_depth, choose coarser grains (grains.size), or set \
                     domain.grain_count"
                ),
            ));
        }
        // A bed made elsewhere (`domain.bed_from`): read and checked here, so that `aeolian check`
        // reports its problems, and so that the DEM's size range covers its grains.
        let bed_from = match &d.bed_from {
            Some(path) => Some(crate::bed::ImportedBed::load(path, d.length, g.density)?),
            None => None,
        };
        scene.bed.validate(bed.sizes.mean_diameter())?;
        let generator = match &d.generator {
            GeneratorConfig::AftMep(c) => {
                AftMep::try_from(c).map_err(|e| e.in_section("domain.generator"))?
            }
        };

        let env =
            charging::EnvParams::try_from(&scene.env).map_err(|e| charging_error("env", e))?;
        let charging = charging::ChargingParams::new(&scene.charging, &env, &material.elastic)
            .map_err(|e| match charging_error("charging", e) {
                // A calibrated ξ0 that is no binding energy: say which inputs it follows from.
                SceneError::Invalid {
                    path,
                    value,
                    reason,
                } if path == "charging.xi0" && reason.contains("needs ξ0") => SceneError::Invalid {
                    path,
                    value,
                    reason: format!(
                        "{reason} (that ξ0 follows from env.temperature, charging.carrier_mass, \
                         charging.carrier_charge, charging.film_permittivity and charging.isotherm)"
                    ),
                },
                other => other,
            })?;

        let w = &scene.wind;
        let wind = wind::WindParams::new(w, bed.sizes.mean_diameter()).map_err(|e| match e {
            // The default roughness D̄/30 is not the user's: a column below it is too short.
            wind::WindError::InvalidParameter { field, value, .. }
                if field == "roughness" && w.roughness.is_none() && w.height > 0.0 =>
            {
                SceneError::invalid(
                    "wind.height",
                    w.height,
                    format!(
                        "the column must reach above the roughness height y0 = {value} m (the mean \
                         diameter / 30, as wind.roughness = None)"
                    ),
                )
            }
            wind::WindError::InvalidParameter {
                field,
                value,
                reason,
            } => SceneError::Invalid {
                path: format!("wind.{field}"),
                value,
                reason,
            },
            other => SceneError::invalid("wind", "", other.to_string()),
        })?;
        within(
            "wind.u_star",
            w.u_star,
            U_STAR_RANGE,
            "m/s",
            "the friction velocity",
            "below, the air is still (sand moves from about 0.2 m/s); a hurricane's is about 3 m/s",
        )?;
        within(
            "wind.kappa",
            w.kappa,
            KAPPA_RANGE,
            "",
            "the von Karman constant",
            "it is measured at 0.38-0.42",
        )?;
        within(
            "wind.height",
            w.height,
            (0.0, MAX_WIND_HEIGHT),
            "m",
            "the column height",
            "the column is the surface layer above the strip",
        )?;
        for (path, length) in [
            ("wind.roughness", w.roughness),
            ("wind.first_cell", w.first_cell),
        ] {
            if let Some(length) = length
                && length < MIN_WIND_LENGTH
            {
                return Err(SceneError::invalid(
                    path,
                    length,
                    format!(
                        "must be at least {MIN_WIND_LENGTH:e} m: a length of the wind grid below a \
                         nanometre (a few water molecules) resolves nothing and underflows the \
                         explicit scheme's step bound"
                    ),
                ));
            }
        }
        let field = efield::FieldParams::new(&scene.field, d.length).map_err(|e| match e {
            efield::FieldError::InvalidParameter {
                field,
                value,
                reason,
            } => {
                let path = if field == "period" {
                    "domain.length".to_string()
                } else {
                    format!("field.{field}")
                };
                SceneError::Invalid {
                    path,
                    value,
                    reason,
                }
            }
            other => SceneError::invalid("field", "", other.to_string()),
        })?;

        let sizes = &bed.sizes;
        let mut dem_scene = dem::DemScene {
            length: d.length,
            density: g.density,
            r_min: 0.5 * sizes.min_diameter(),
            r_max: 0.5 * sizes.max_diameter(),
            mean_diameter: sizes.mean_diameter(),
        };
        // An imported bed keeps its own sizes: the DEM's range (step bound, broad-phase cell)
        // covers them as well as `grains.size` (the injected grains), and its D̄ is the bed's.
        if let Some(b) = &bed_from {
            dem_scene.r_min = dem_scene.r_min.min(b.r_min);
            dem_scene.r_max = dem_scene.r_max.max(b.r_max);
            dem_scene.mean_diameter = b.mean_diameter;
            dem_scene.density = dem_scene.density.min(
                b.data
                    .atoms
                    .iter()
                    .map(|a| a.density)
                    .fold(f64::INFINITY, f64::min),
            );
        }
        let dem = dem::DemParams::new(&scene.dem, &dem_scene).map_err(|e| match e {
            dem::DemError::InvalidParameter {
                field,
                value,
                reason,
            } => {
                let path = match field.strip_prefix("scene.") {
                    Some("length") => "domain.length".to_string(),
                    Some("density") => "grains.density".to_string(),
                    Some(other) => format!("grains.size ({other})"),
                    // The default k_t is 2/7 k_n: a k_n so small that it underflows is k_n's fault.
                    None if field == "k_t" && scene.dem.k_t.is_none() => {
                        return SceneError::invalid(
                            "dem.k_n",
                            scene.dem.k_n,
                            format!("the default dem.k_t = 2/7 dem.k_n = {value} N/m: {reason}"),
                        );
                    }
                    None => format!("dem.{}", without_variants(&field)),
                };
                SceneError::invalid(path, value, reason)
            }
            other => SceneError::invalid("dem", "", other.to_string()),
        })?;

        let f = &scene.flight;
        positive("flight.dt", f.dt, "the flight step [s]")?;
        // Where Δt2 comes from, for the messages that compare the two steps.
        let dt2_origin = match (scene.dem.dt, &scene.dem.normal_law) {
            (Some(_), _) => "as set".to_string(),
            (None, law) => format!(
                "t_c/dem.steps_per_contact of the lightest pair, from grains.density, grains.size and {}",
                match law {
                    dem::NormalLawConfig::Linear => "dem.k_n",
                    dem::NormalLawConfig::Hertz(_) => "dem.normal_law",
                }
            ),
        };
        if dem.dt().is_nan() || f.dt < dem.dt() {
            return Err(SceneError::invalid(
                "flight.dt",
                f.dt,
                format!(
                    "the flight step must not be shorter than the contact step dem.dt = {:.3e} s ({dt2_origin})",
                    dem.dt()
                ),
            ));
        }
        let substeps = f.dt / dem.dt();
        if substeps.is_nan() || substeps > MAX_CONTACT_STEPS_PER_FLIGHT_STEP {
            return Err(SceneError::invalid(
                "flight.dt",
                f.dt,
                format!(
                    "{substeps:.3e} contact steps dem.dt = {:.3e} s ({dt2_origin}) per flight step, more than \
                     the {MAX_CONTACT_STEPS_PER_FLIGHT_STEP:.0e} a run can take: shorten the flight step, or \
                     lengthen the contact step",
                    dem.dt()
                ),
            ));
        }
        if scene.wind.scheme == wind::Scheme::Explicit && scene.modules.wind {
            let bound = wind::ColumnState::new(&wind).explicit_stability_bound();
            if f.dt > bound {
                return Err(SceneError::invalid(
                    "wind.scheme",
                    "Explicit",
                    format!(
                        "the explicit wind scheme is stable only for steps up to {bound:.3e} s, and the wind steps \
                         with flight.dt = {:.3e} s: use Implicit (unconditionally stable), or flight.dt <= {bound:.3e}",
                        f.dt
                    ),
                ));
            }
        }
        let eta = scene.lateral_factor;
        if !(eta.is_finite() && eta > 0.0 && eta <= 1.0) {
            return Err(SceneError::invalid(
                "lateral_factor",
                eta,
                "must be in (0, 1]: a 2D grain stands for at most one close-packed row of grains per diameter across the wind",
            ));
        }
        let i = &scene.init;
        if !(i.speed_min.is_finite() && i.speed_min >= 0.0) {
            return Err(SceneError::invalid(
                "init.speed_min",
                i.speed_min,
                "a speed [m/s] must be finite and >= 0",
            ));
        }
        if !(i.speed_max.is_finite() && i.speed_max >= i.speed_min) {
            return Err(SceneError::invalid(
                "init.speed_max",
                i.speed_max,
                format!("must be finite and >= init.speed_min ({} m/s)", i.speed_min),
            ));
        }
        if !(i.angle_max.is_finite() && i.angle_max > 0.0 && i.angle_max <= 90.0) {
            return Err(SceneError::invalid(
                "init.angle_max",
                i.angle_max,
                "an angle below the horizontal must be in (0, 90] degrees",
            ));
        }
        positive(
            "init.height",
            i.height,
            "the injection height above the surface [m]",
        )?;
        if !(i.injected.is_finite() && i.injected >= 0.0) {
            return Err(SceneError::invalid(
                "init.injected",
                i.injected,
                "grains injected per metre of strip must be finite and >= 0",
            ));
        }
        let injected = i.injected * d.length;
        if injected > 100_000.0 {
            return Err(SceneError::invalid(
                "init.injected",
                i.injected,
                format!(
                    "at most 100000 injected grains: {} per metre on {} m is {injected:.0}",
                    i.injected, d.length
                ),
            ));
        }
        let count = i.count(d.length);
        if count as f64 * 2.2 * sizes.max_diameter() > d.length {
            return Err(SceneError::invalid(
                "init.injected",
                i.injected,
                format!(
                    "{count} grains ({} per metre) side by side at the injection height need more than the domain length ({} m)",
                    i.injected, d.length
                ),
            ));
        }
        if scene.modules.electric_force && !scene.modules.field {
            return Err(SceneError::invalid(
                "modules.electric_force",
                true,
                "the force qE needs the field: set modules.field = true, or modules.electric_force = false",
            ));
        }

        let o = &scene.output;
        positive("output.interval", o.interval, "the output interval [s]")?;
        // The run writes a row every round(interval / Δt1) flight steps: an interval that is not a
        // whole number of steps would silently become the nearest one.
        let steps_per_row = o.interval / f.dt;
        if steps_per_row < 1.0 - WHOLE_STEPS_TOLERANCE {
            return Err(SceneError::invalid(
                "output.interval",
                o.interval,
                format!(
                    "must be at least flight.dt ({:e} s): an output row averages whole flight steps",
                    f.dt
                ),
            ));
        }
        let whole = steps_per_row.round();
        if (steps_per_row - whole).abs() > WHOLE_STEPS_TOLERANCE * steps_per_row {
            let (below, above) = (steps_per_row.floor(), steps_per_row.ceil());
            return Err(SceneError::invalid(
                "output.interval",
                o.interval,
                format!(
                    "must be a whole number of flight steps flight.dt = {:e} s (it is {steps_per_row:.6}): an output \
                     row averages whole flight steps; use {:e} s or {:e} s",
                    f.dt,
                    rounded(below.max(1.0) * f.dt),
                    rounded(above * f.dt)
                ),
            ));
        }
        positive(
            "output.bin_height",
            o.bin_height,
            "the profile bin height [m]",
        )?;
        if !(o.profile_height.is_finite() && o.profile_height >= o.bin_height) {
            return Err(SceneError::invalid(
                "output.profile_height",
                o.profile_height,
                format!(
                    "must be at least one bin (output.bin_height = {} m)",
                    o.bin_height
                ),
            ));
        }
        let bins = (o.profile_top() / o.bin_height).ceil();
        if bins.is_nan() || bins > MAX_PROFILE_BINS {
            return Err(SceneError::invalid(
                "output.profile_height",
                o.profile_height,
                format!(
                    "{bins:.3e} bins of output.bin_height = {} m, more than the {MAX_PROFILE_BINS:.0e} a profile \
                     may have: lower the profile or widen the bins",
                    o.bin_height
                ),
            ));
        }
        if !(d.active_depth.is_finite() && d.active_depth >= 0.0) {
            return Err(SceneError::invalid(
                "domain.active_depth",
                d.active_depth,
                "a depth [m] must be finite and >= 0",
            ));
        }

        let r = &scene.run;
        positive("run.t_max", r.t_max, "the simulated time [s]")?;
        positive(
            "run.steady_window",
            r.steady_window,
            "the steady-state window [s]",
        )?;
        if !(r.steady_tolerance.is_finite() && r.steady_tolerance > 0.0 && r.steady_tolerance < 1.0)
        {
            return Err(SceneError::invalid(
                "run.steady_tolerance",
                r.steady_tolerance,
                "a relative tolerance must be in (0, 1)",
            ));
        }
        if !(r.steady_after.is_finite() && r.steady_after >= 0.0) {
            return Err(SceneError::invalid(
                "run.steady_after",
                r.steady_after,
                "the start of the steady-state comparison [s] must be finite and >= 0",
            ));
        }
        if o.interval > r.steady_window {
            return Err(SceneError::invalid(
                "output.interval",
                o.interval,
                format!(
                    "the output interval must not exceed run.steady_window ({} s): the steady test averages output rows",
                    r.steady_window
                ),
            ));
        }
        if o.interval > r.t_max {
            return Err(SceneError::invalid(
                "output.interval",
                o.interval,
                format!(
                    "the output interval must not exceed run.t_max ({} s): a run writes whole rows",
                    r.t_max
                ),
            ));
        }
        if !(o.checkpoint.is_finite() && o.checkpoint >= o.interval) {
            return Err(SceneError::invalid(
                "output.checkpoint",
                o.checkpoint,
                format!(
                    "the checkpoint interval [s] must be at least output.interval ({} s): checkpoints are \
                     written at output rows",
                    o.interval
                ),
            ));
        }
        let edges = &o.size_classes;
        if edges.len() > MAX_SIZE_EDGES
            || !edges.iter().all(|d| d.is_finite() && *d > 0.0)
            || !edges.windows(2).all(|w| w[0] < w[1])
        {
            return Err(SceneError::invalid(
                "output.size_classes",
                format!("{edges:?}"),
                format!(
                    "size class edges are diameters [m], positive and ascending, at most \
                     {MAX_SIZE_EDGES} ([] takes them from the sand)"
                ),
            ));
        }
        if !(o.snapshots.is_finite() && (o.snapshots == 0.0 || o.snapshots >= o.interval)) {
            return Err(SceneError::invalid(
                "output.snapshots",
                o.snapshots,
                format!(
                    "the snapshot interval [s] must be 0 (no snapshots) or at least output.interval \
                     ({} s): snapshots are taken at output rows",
                    o.interval
                ),
            ));
        }
        let flight_steps = r.t_max / f.dt;
        if flight_steps.is_nan() || flight_steps > MAX_FLIGHT_STEPS {
            return Err(SceneError::invalid(
                "run.t_max",
                r.t_max,
                format!(
                    "{flight_steps:.3e} flight steps of flight.dt = {:e} s, more than the {MAX_FLIGHT_STEPS:.0e} a \
                     run can take",
                    f.dt
                ),
            ));
        }
        let rows = r.t_max / o.interval;
        if rows.is_nan() || rows > MAX_OUTPUT_ROWS {
            return Err(SceneError::invalid(
                "run.t_max",
                r.t_max,
                format!(
                    "{rows:.3e} output rows of output.interval = {} s, more than the {MAX_OUTPUT_ROWS:.0e} a run \
                     keeps: lengthen the interval or shorten the run",
                    o.interval
                ),
            ));
        }
        if r.threads > 1024 {
            return Err(SceneError::invalid(
                "run.threads",
                r.threads,
                "at most 1024 threads (0 = every core)",
            ));
        }

        Ok(Self {
            scene: scene.clone(),
            seed: scene.seed,
            bed,
            bed_from,
            generator,
            bed_model: scene.bed.clone(),
            material,
            env,
            charging,
            wind,
            field,
            dem,
            flight: f.clone(),
            lateral_factor: eta,
            init: i.clone(),
            modules: scene.modules.clone(),
            output: o.clone(),
            run: r.clone(),
        })
    }
}

#[cfg(test)]
mod tests;
