//! Validated parameters ([`DemParams`]) built from the scene section ([`DemConfig`]) and what other
//! sections provide ([`DemScene`]: the domain length and the grains' density and sizes).

use crate::config::{DemConfig, NormalLawConfig, QuietTime, RollingConfig, Skin};
use crate::contact::{
    ElasticPlasticRolling, HertzSpringDashpot, LinearSpringDashpot, NormalLaw,
    damping_ratio_from_restitution,
};
use crate::error::{DemError, invalid};
use glam::DVec2;
use std::f64::consts::PI;

/// Smallest accepted `min_steps_per_contact`: a packed bed of the lightest grains blows up near
/// Δt2 = t_c/2.3 (`aeolian tradeoff --stage dem`, the settling-bed map), so no scene may ask for a
/// step within a factor 1.3 of that.
pub const MIN_STEPS_PER_CONTACT_FLOOR: f64 = 3.0;

/// The accuracy budget of the step, Δt2 ≤ t_c / `ACCURACY_STEPS` (DESIGN section 3: 1 % on the
/// head-on restitution and contact time; `aeolian tradeoff --stage dem` measured 0.43 % and 0.95 %
/// at t_c/10, first order in the step). A larger step (up to the refusal) runs with
/// [`DemParams::step_warning`].
pub const ACCURACY_STEPS: f64 = 10.0;

/// The head-on contact-time error measured at Δt2 = t_c/[`ACCURACY_STEPS`] (the larger of the
/// two errors of the budget), from which [`DemParams::step_warning`] extrapolates at first order.
const CONTACT_TIME_ERROR_AT_BUDGET: f64 = 0.0095;

/// What the `dem` section needs from the rest of the scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DemScene {
    /// Periodic length L of the domain in x (m) (`domain.length`).
    pub length: f64,
    /// Grain density ρ_p (kg/m³) (`grains.density`).
    pub density: f64,
    /// Smallest grain radius (m): sets the lightest pair, hence the contact time and the step.
    pub r_min: f64,
    /// Largest grain radius (m): sets the broad-phase cell.
    pub r_max: f64,
    /// Mean diameter D̄ (m): the unit of `skin: Fraction(..)`.
    pub mean_diameter: f64,
}

impl DemScene {
    /// Monodisperse grains of radius `r`.
    pub fn monodisperse(length: f64, density: f64, r: f64) -> Self {
        Self {
            length,
            density,
            r_min: r,
            r_max: r,
            mean_diameter: 2.0 * r,
        }
    }
}

/// Mass of a sphere of radius `r` and density `rho` (kg).
pub fn sphere_mass(r: f64, rho: f64) -> f64 {
    4.0 / 3.0 * PI * r * r * r * rho
}

/// The normal law chosen by the configuration, built once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NormalLawParams {
    /// Linear spring–dashpot.
    Linear(LinearSpringDashpot),
    /// Hertz with calibrated Tsuji damping, and the speed at which its contact time is evaluated.
    Hertz(HertzSpringDashpot, f64),
}

/// Validated DEM parameters with the derived numbers (contact time, step, skin, cell size).
#[derive(Debug, Clone, PartialEq)]
pub struct DemParams {
    config: DemConfig,
    scene: DemScene,
    normal: NormalLawParams,
    k_t: f64,
    skin: f64,
    contact_time: f64,
    dt: f64,
}

fn positive(field: &str, v: f64, reason: &str) -> Result<(), DemError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, reason))
    }
}

fn non_negative(field: &str, v: f64, reason: &str) -> Result<(), DemError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, reason))
    }
}

impl DemParams {
    /// Validates `config` against `scene` and derives the solver numbers. Every error names the
    /// field inside the `dem` section (or `scene.*` for the values another section provided).
    pub fn new(config: &DemConfig, scene: &DemScene) -> Result<Self, DemError> {
        positive(
            "scene.length",
            scene.length,
            "the periodic length must be > 0 m",
        )?;
        positive(
            "scene.density",
            scene.density,
            "the grain density must be > 0 kg/m^3",
        )?;
        positive(
            "scene.r_min",
            scene.r_min,
            "the smallest radius must be > 0 m",
        )?;
        if !(scene.r_max.is_finite() && scene.r_max >= scene.r_min) {
            return Err(invalid("scene.r_max", scene.r_max, "must be >= r_min"));
        }
        if !(scene.mean_diameter >= 2.0 * scene.r_min && scene.mean_diameter <= 2.0 * scene.r_max) {
            return Err(invalid(
                "scene.mean_diameter",
                scene.mean_diameter,
                format!(
                    "must lie in [2 r_min, 2 r_max] = [{}, {}] m",
                    2.0 * scene.r_min,
                    2.0 * scene.r_max
                ),
            ));
        }
        positive("k_n", config.k_n, "must be > 0 N/m (a spring stiffness)")?;
        if !(config.restitution > 0.0 && config.restitution <= 1.0) {
            return Err(invalid(
                "restitution",
                config.restitution,
                "must be in (0, 1] (1 = elastic; 0 has no finite damping)",
            ));
        }
        if let Some(g) = config.gamma_n {
            non_negative(
                "gamma_n",
                g,
                "must be >= 0 1/s (LAMMPS's mass-normalized damping)",
            )?;
            if matches!(config.normal_law, NormalLawConfig::Hertz(_)) {
                return Err(invalid(
                    "gamma_n",
                    g,
                    "LAMMPS's gamma_n is the linear law's damping; with Hertz give `restitution` \
                     (its damping is calibrated to it)",
                ));
            }
        }
        non_negative(
            "friction",
            config.friction,
            "must be >= 0 (a Coulomb coefficient)",
        )?;
        let k_t = config.k_t.unwrap_or(2.0 / 7.0 * config.k_n);
        positive("k_t", k_t, "must be > 0 N/m (a spring stiffness)")?;
        non_negative("gamma_t", config.gamma_t, "must be >= 0 1/s")?;
        if let RollingConfig::ElasticPlastic(r) = &config.rolling {
            if !(r.mu_r >= 0.0 && r.mu_r <= 1.0) {
                return Err(invalid(
                    "rolling.ElasticPlastic.mu_r",
                    r.mu_r,
                    "must be in [0, 1] (the rolling torque is capped at mu_r R* |F_n|: the normal \
                     force at most one reduced radius off the contact centre; the contact step \
                     resolves the rolling spring up to mu_r = 1)",
                ));
            }
            if !(r.damping_ratio >= 0.0 && r.damping_ratio <= 1.0) {
                return Err(invalid(
                    "rolling.ElasticPlastic.damping_ratio",
                    r.damping_ratio,
                    "must be in [0, 1] (a fraction of the critical rolling damping)",
                ));
            }
        }
        let s = &config.sleeping;
        positive("sleeping.speed", s.speed, "must be > 0 m/s")?;
        match s.time {
            QuietTime::ContactTimes(n) => positive(
                "sleeping.time.ContactTimes",
                n,
                "must be > 0 (contact times of the lightest pair)",
            )?,
            QuietTime::Seconds(t) => positive("sleeping.time.Seconds", t, "must be > 0 s")?,
        }
        positive("sleeping.wake_speed", s.wake_speed, "must be > 0 m/s")?;
        non_negative(
            "flight_margin",
            config.flight_margin,
            "must be >= 0 (a fraction of the radius)",
        )?;
        if !(config.gravity.x.is_finite()) {
            return Err(invalid("gravity.x", config.gravity.x, "must be finite"));
        }
        if !(config.gravity.y.is_finite()) {
            return Err(invalid("gravity.y", config.gravity.y, "must be finite"));
        }
        let skin = match config.skin {
            Skin::Fraction(f) => {
                if !(f > 0.0 && f <= 1.0) {
                    return Err(invalid(
                        "skin.Fraction",
                        f,
                        "must be in (0, 1] of the mean diameter (LAMMPS's bench uses 0.1)",
                    ));
                }
                f * scene.mean_diameter
            }
            Skin::Metres(m) => {
                if !(m > 0.0 && m <= 2.0 * scene.r_max) {
                    return Err(invalid(
                        "skin.Metres",
                        m,
                        format!(
                            "must be in (0, {}] m (at most the largest diameter)",
                            2.0 * scene.r_max
                        ),
                    ));
                }
                m
            }
        };
        let cell = 2.0 * scene.r_max + skin;
        if scene.length < 3.0 * cell {
            return Err(invalid(
                "scene.length",
                scene.length,
                format!(
                    "must be at least 3 broad-phase cells (3 × (2 R_max + skin) = {} m)",
                    3.0 * cell
                ),
            ));
        }

        let normal = match &config.normal_law {
            NormalLawConfig::Linear => NormalLawParams::Linear(match config.gamma_n {
                Some(g) => LinearSpringDashpot::with_gamma_n(config.k_n, g),
                None => LinearSpringDashpot::with_restitution(config.k_n, config.restitution),
            }),
            NormalLawConfig::Hertz(h) => {
                positive(
                    "normal_law.Hertz.youngs_modulus",
                    h.youngs_modulus,
                    "must be > 0 Pa",
                )?;
                if !(h.poisson_ratio > -1.0 && h.poisson_ratio < 0.5) {
                    return Err(invalid(
                        "normal_law.Hertz.poisson_ratio",
                        h.poisson_ratio,
                        "must be in (-1, 0.5) (thermodynamic bounds of an isotropic solid)",
                    ));
                }
                positive(
                    "normal_law.Hertz.design_speed",
                    h.design_speed,
                    "must be > 0 m/s",
                )?;
                if config.restitution < 0.05 {
                    return Err(invalid(
                        "restitution",
                        config.restitution,
                        "must be >= 0.05 with Hertz (the calibrated damping diverges as e -> 0)",
                    ));
                }
                NormalLawParams::Hertz(
                    HertzSpringDashpot::new(h.youngs_modulus, h.poisson_ratio, config.restitution),
                    h.design_speed,
                )
            }
        };

        // The stiffest, lightest pair: two smallest grains.
        let m_min = sphere_mass(scene.r_min, scene.density);
        let (r_eff, m_eff) = (scene.r_min / 2.0, m_min / 2.0);
        let contact_time = match normal {
            NormalLawParams::Linear(l) => l.contact_time(r_eff, m_eff, 0.0),
            NormalLawParams::Hertz(h, v) => h.contact_time(r_eff, m_eff, v),
        };
        let divisor = config.min_steps_per_contact;
        if !(divisor.is_finite() && divisor >= MIN_STEPS_PER_CONTACT_FLOOR) {
            return Err(invalid(
                "min_steps_per_contact",
                divisor,
                format!(
                    "must be >= {MIN_STEPS_PER_CONTACT_FLOOR} (a packed bed blows up near dt = t_c/2.3)"
                ),
            ));
        }
        let per_contact = config.steps_per_contact;
        if !(per_contact.is_finite() && per_contact >= divisor) {
            return Err(invalid(
                "steps_per_contact",
                per_contact,
                format!(
                    "must be >= dem.min_steps_per_contact = {divisor} (the default step \
                     t_c/steps_per_contact may not exceed the refusal t_c/min_steps_per_contact)"
                ),
            ));
        }
        let bound = contact_time / divisor;
        let dt = match config.dt {
            None => contact_time / per_contact,
            Some(dt) => {
                positive("dt", dt, "must be > 0 s")?;
                if dt > bound {
                    return Err(invalid(
                        "dt",
                        dt,
                        format!(
                            "exceeds the stability bound t_c/{divisor} = {bound:.4e} s (t_c = {contact_time:.4e} s \
                             is the contact time of the two lightest grains); use dt <= {bound:.4e} s \
                             (or, knowingly, a smaller min_steps_per_contact)"
                        ),
                    ));
                }
                dt
            }
        };
        Ok(Self {
            config: config.clone(),
            scene: *scene,
            normal,
            k_t,
            skin,
            contact_time,
            dt,
        })
    }

    /// The same parameters with a contact step that is *not* checked against t_c/20: for
    /// experiments that show where the scheme fails (`aeolian tradeoff`) and for the test that
    /// proves the blow-up is detected. Panics never; a non-positive step is kept and will fail.
    pub fn with_dt_unchecked(mut self, dt: f64) -> Self {
        self.dt = dt;
        self
    }

    /// The configuration these parameters were built from.
    pub fn config(&self) -> &DemConfig {
        &self.config
    }

    /// What the other scene sections provided.
    pub fn scene(&self) -> &DemScene {
        &self.scene
    }

    /// The normal law.
    pub fn normal_law(&self) -> &NormalLawParams {
        &self.normal
    }

    /// Contact time t_c of the two lightest grains (s), with the configured damping (Hertz: at
    /// `design_speed`).
    pub fn contact_time(&self) -> f64 {
        self.contact_time
    }

    /// Contact time of a pair of grains of radii `r_i`, `r_j` (m) and the scene's density (s),
    /// with the configured law and damping (Hertz: at `design_speed`); 0-sized radii are refused
    /// by returning NaN. `contact_time()` is this for the two smallest grains.
    pub fn pair_contact_time(&self, r_i: f64, r_j: f64) -> f64 {
        if !(r_i > 0.0 && r_j > 0.0) {
            return f64::NAN;
        }
        let rho = self.scene.density;
        let m_eff = crate::contact::reduced_mass(sphere_mass(r_i, rho), sphere_mass(r_j, rho));
        let r_eff = crate::contact::reduced_radius(r_i, r_j);
        match self.normal {
            NormalLawParams::Linear(l) => l.contact_time(r_eff, m_eff, 0.0),
            NormalLawParams::Hertz(h, v) => h.contact_time(r_eff, m_eff, v),
        }
    }

    /// The quiescence time after which a grain in contact comes to rest (s): `sleeping.time`.
    pub fn quiet_time(&self) -> f64 {
        self.config.sleeping.time.seconds(self.contact_time)
    }

    /// Stability bound t_c / `min_steps_per_contact` (t_c/5 by default) (s): a larger step is
    /// refused.
    pub fn dt_bound(&self) -> f64 {
        self.contact_time / self.config.min_steps_per_contact
    }

    /// The accuracy budget t_c / [`ACCURACY_STEPS`] (s): the largest step within 1 % on the
    /// head-on restitution and contact time.
    pub fn dt_budget(&self) -> f64 {
        self.contact_time / ACCURACY_STEPS
    }

    /// Contact steps per contact time of the lightest pair, t_c / Δt2.
    pub fn steps_per_contact(&self) -> f64 {
        self.contact_time / self.dt
    }

    /// A warning when the step is past the accuracy budget (but within the refusal): the step as
    /// a fraction of t_c and the contact-time error it costs, extrapolated at first order from the
    /// measured error at the budget (`aeolian tradeoff --stage dem` measures it exactly).
    pub fn step_warning(&self) -> Option<String> {
        let n = self.steps_per_contact();
        // A rounding of dt set from t_c/10 must not warn.
        if n >= ACCURACY_STEPS * (1.0 - 1e-9) {
            return None;
        }
        let error = CONTACT_TIME_ERROR_AT_BUDGET * ACCURACY_STEPS / n;
        Some(format!(
            "dem.dt = {:.3e} s is t_c/{n:.1}, past the accuracy budget t_c/{ACCURACY_STEPS} = {:.3e} s: \
             head-on contacts are off by about {:.1} % in contact time (and less in restitution); \
             lower dem.dt (or leave it unset) for results within 1 %",
            self.dt,
            self.dt_budget(),
            100.0 * error
        ))
    }

    /// Contact step Δt2 (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Contact sub-steps in a flight step `dt1` (s): ⌈dt1 / Δt2⌉, forgiving a rounding of 1e-12
    /// (`World::advance` takes this many equal steps of dt1 / n ≤ Δt2).
    pub fn substeps(&self, dt1: f64) -> u64 {
        ((dt1 / self.dt) * (1.0 - 1e-12)).ceil().max(1.0) as u64
    }

    /// Tangential stiffness k_t (N/m).
    pub fn k_t(&self) -> f64 {
        self.k_t
    }

    /// The rolling resistance law, `None` without one (`rolling: None`, or μ_r = 0).
    pub fn rolling(&self) -> Option<ElasticPlasticRolling> {
        match self.config.rolling {
            RollingConfig::None => None,
            RollingConfig::ElasticPlastic(r) if r.mu_r > 0.0 => Some(ElasticPlasticRolling {
                k_n: self.config.k_n,
                mu_r: r.mu_r,
                damping_ratio: r.damping_ratio,
            }),
            RollingConfig::ElasticPlastic(_) => None,
        }
    }

    /// Verlet skin (m).
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// Broad-phase cell size 2 R_max + skin (m).
    pub fn cell_size(&self) -> f64 {
        2.0 * self.scene.r_max + self.skin
    }

    /// Gravity (m/s²).
    pub fn gravity(&self) -> DVec2 {
        self.config.gravity
    }

    /// Damping ratio ζ of the linear law for the lightest pair (0 for Hertz).
    pub fn damping_ratio(&self) -> f64 {
        match self.normal {
            NormalLawParams::Linear(l) => {
                l.damping_ratio(sphere_mass(self.scene.r_min, self.scene.density) / 2.0)
            }
            NormalLawParams::Hertz(..) => 0.0,
        }
    }

    /// ζ that the configured restitution gives (the linear law with `restitution`).
    pub fn damping_ratio_from_restitution(&self) -> f64 {
        damping_ratio_from_restitution(self.config.restitution)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{ElasticPlasticConfig, HertzConfig};

    fn scene() -> DemScene {
        DemScene {
            length: 0.05,
            density: 2650.0,
            r_min: 1e-4,
            r_max: 1.5e-4,
            mean_diameter: 2.5e-4,
        }
    }

    #[test]
    fn default_step_is_the_contact_time_over_steps_per_contact() {
        let p = DemParams::new(&DemConfig::default(), &scene()).unwrap();
        let m = sphere_mass(1e-4, 2650.0) / 2.0;
        let zeta = damping_ratio_from_restitution(0.9);
        let tc = PI / ((2000.0 / m).sqrt() * (1.0 - zeta * zeta).sqrt());
        assert!((p.contact_time() - tc).abs() < 1e-12 * tc);
        assert_eq!(p.dt(), tc / DemConfig::default().steps_per_contact);
        assert!(p.dt() < p.dt_bound());
        assert!((p.k_t() - 2000.0 * 2.0 / 7.0).abs() < 1e-12);
        assert!((p.skin() - 2.5e-5).abs() < 1e-18);
    }

    #[test]
    fn the_lightest_pair_binds_the_step() {
        let p = DemParams::new(&DemConfig::default(), &scene()).unwrap();
        assert_eq!(p.pair_contact_time(1e-4, 1e-4), p.contact_time());
        assert!(p.pair_contact_time(1.5e-4, 1e-4) > p.contact_time());
        assert!(p.pair_contact_time(0.0, 1e-4).is_nan());
    }

    #[test]
    fn lammps_bench_step_is_within_the_bound() {
        let p = DemParams::new(&DemConfig::lammps_bed10k(), &scene()).unwrap();
        assert_eq!(p.dt(), 5e-7);
        assert!(p.dt_bound() > 5e-7, "bound {}", p.dt_bound());
    }

    #[test]
    fn a_step_past_the_bound_is_refused_with_the_bound() {
        let cfg = DemConfig {
            dt: Some(1e-5),
            ..DemConfig::default()
        };
        let err = DemParams::new(&cfg, &scene()).unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.starts_with("dt = 0.00001") && msg.contains("t_c/5 ="),
            "{msg}"
        );
        // The LAMMPS bench step is past t_c/20 for its lightest pair: refused with that bound.
        let cfg = DemConfig {
            min_steps_per_contact: 20.0,
            ..DemConfig::lammps_bed10k()
        };
        assert!(DemParams::new(&cfg, &scene()).is_err());
    }

    #[test]
    fn the_default_step_is_within_the_budget_and_a_step_past_it_warns_until_the_refusal() {
        let default = DemParams::new(&DemConfig::default(), &scene()).unwrap();
        let t_c = default.contact_time();
        assert!((default.dt() - t_c / DemConfig::default().steps_per_contact).abs() < 1e-9 * t_c);
        assert!(default.step_warning().is_none());
        // Exactly the budget: no warning (a rounding must not warn).
        let at = |n: f64| DemConfig {
            dt: Some(t_c / n),
            ..DemConfig::default()
        };
        let budget = DemParams::new(&at(ACCURACY_STEPS), &scene()).unwrap();
        assert!(budget.step_warning().is_none());
        // Between the budget and the refusal: accepted, with the error it costs.
        let p = DemParams::new(&at(6.0), &scene()).unwrap();
        let w = p.step_warning().expect("t_c/6 is past the budget");
        assert!(w.contains("t_c/6.0") && w.contains("1.6 %"), "{w}");
        // Past the refusal t_c/5: refused.
        assert!(DemParams::new(&at(4.9), &scene()).is_err());
        // The default step may not exceed the refusal, and the refusal has its floor.
        let err = DemParams::new(
            &DemConfig {
                steps_per_contact: 4.0,
                ..DemConfig::default()
            },
            &scene(),
        )
        .unwrap_err();
        assert!(
            err.to_string().starts_with("steps_per_contact = 4"),
            "{err}"
        );
        let err = DemParams::new(
            &DemConfig {
                min_steps_per_contact: 2.0,
                ..DemConfig::default()
            },
            &scene(),
        )
        .unwrap_err();
        assert!(err.to_string().contains(">= 3"), "{err}");
    }

    #[test]
    fn bad_values_name_their_field() {
        let mut cases: Vec<(DemConfig, &str)> = vec![
            (
                DemConfig {
                    k_n: -3.0,
                    ..DemConfig::default()
                },
                "k_n",
            ),
            (
                DemConfig {
                    restitution: 1.5,
                    ..DemConfig::default()
                },
                "restitution",
            ),
            (
                DemConfig {
                    friction: f64::NAN,
                    ..DemConfig::default()
                },
                "friction",
            ),
            (
                DemConfig {
                    skin: Skin::Fraction(0.0),
                    ..DemConfig::default()
                },
                "skin.Fraction",
            ),
            (
                DemConfig {
                    normal_law: NormalLawConfig::Hertz(HertzConfig {
                        poisson_ratio: 0.7,
                        ..HertzConfig::default()
                    }),
                    ..DemConfig::default()
                },
                "normal_law.Hertz.poisson_ratio",
            ),
        ];
        let rolling = |mu_r, damping_ratio| DemConfig {
            rolling: RollingConfig::ElasticPlastic(ElasticPlasticConfig {
                mu_r,
                damping_ratio,
            }),
            ..DemConfig::default()
        };
        for bad in [-0.1, 1.5, f64::NAN, f64::INFINITY] {
            cases.push((rolling(bad, 0.0), "rolling.ElasticPlastic.mu_r"));
            cases.push((rolling(0.1, bad), "rolling.ElasticPlastic.damping_ratio"));
        }
        for (cfg, field) in cases {
            match DemParams::new(&cfg, &scene()) {
                Err(DemError::InvalidParameter { field: f, .. }) => assert_eq!(f, field),
                other => panic!("{field}: {other:?}"),
            }
        }
    }

    #[test]
    fn rolling_resistance_is_built_only_when_it_acts() {
        let with = |mu_r| DemConfig {
            rolling: RollingConfig::ElasticPlastic(ElasticPlasticConfig {
                mu_r,
                damping_ratio: 0.5,
            }),
            ..DemConfig::default()
        };
        let p = DemParams::new(&DemConfig::default(), &scene()).unwrap();
        assert_eq!(p.rolling(), None);
        let p = DemParams::new(&with(0.0), &scene()).unwrap();
        assert_eq!(p.rolling(), None);
        let p = DemParams::new(&with(1.0), &scene()).unwrap();
        assert_eq!(
            p.rolling(),
            Some(ElasticPlasticRolling {
                k_n: 2000.0,
                mu_r: 1.0,
                damping_ratio: 0.5
            })
        );
    }

    #[test]
    fn hertz_contact_time_is_at_the_design_speed() {
        let cfg = DemConfig {
            normal_law: NormalLawConfig::Hertz(HertzConfig::default()),
            ..DemConfig::default()
        };
        let p = DemParams::new(&cfg, &scene()).unwrap();
        // A few microseconds for the softened modulus.
        assert!(
            p.contact_time() > 1e-6 && p.contact_time() < 1e-5,
            "{}",
            p.contact_time()
        );
    }
}
