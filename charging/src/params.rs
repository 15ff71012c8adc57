//! Validated parameters: [`EnvParams`], [`GrainMaterial`], [`ChargingParams`].

use crate::config::{
    ChargingConfig, ChargingModelConfig, ContactAreaConfig, DonorSign, EnvConfig, IsothermConfig,
    LeakageConfig, SurfaceConductionConfig, Xi0Config,
};
use crate::constant_density::ConstantDensityModel;
use crate::constants::CODATA_2022;
use crate::contact::{ContactAreaParams, effective_modulus};
use crate::error::{ChargingError, invalid};
use crate::isotherm::{IsothermParams, IsothermTable};
use crate::leakage::{Leakage, time_constant_surface_conduction};
use crate::mosaic::MosaicModel;
use crate::pd0::{
    Adsorption, Pd0Terms, adsorption_energy_for_half, donor_probability_initial,
    donor_probability_terms,
};
use crate::roots::brent;
use crate::selected::SelectedModel;
use crate::trapped::TrappedElectronModel;
use crate::vapour::{
    BOLTON_FIT_RANGE_CELSIUS, BOLTON_POLE_KELVIN, ZERO_CELSIUS, saturation_vapour_pressure_bolton,
};

/// Air temperatures (K) the model accepts: −40 … 60 °C. The carriers move in a liquid water film,
/// which freezes below about −38 °C, and Bolton's saturation pressure (fitted −30 … 35 °C) stays
/// within 0.8 % of IAPWS and of Murphy & Koop's supercooled water over this range (1.5 % at
/// −60 °C, 3.3 % at 100 °C, where RH loses its meaning at ambient pressure).
pub const TEMPERATURE_RANGE_KELVIN: (f64, f64) = (ZERO_CELSIUS - 40.0, ZERO_CELSIUS + 60.0);

/// The smallest non-zero relative humidity (%). Even dry laboratory gas (1 ppm of water) is at about
/// 4e-3 % at 20 °C; near 1e-312 % the vapour pressure and the BET film underflow together and
/// P_D(0) is 0/0 (at RH = 0 exactly it is 1, the dry limit).
pub const MIN_NONZERO_RH: f64 = 1e-6;

/// Carrier masses (kg) the model accepts: from the electron (9.109e-31 kg) to a heavy molecular
/// ion (1e-22 kg, about 60 000 u). Outside, Λ³ and with it ξ0 overflow.
pub const CARRIER_MASS_RANGE: (f64, f64) = (9.1e-31, 1e-22);

/// The largest carrier charge (C) the model accepts: ten elementary charges, an ion of a few
/// charges being what moves in the film. Beyond, the image parameter a ∝ q² and ξ0 overflow.
pub const MAX_CARRIER_CHARGE: f64 = 10.0 * CODATA_2022.elementary_charge;

/// Monolayer thicknesses (m) of the BET isotherm the model accepts: one molecular layer, 0.1 to
/// 10 nm (water: 0.3 nm). Thinner films underflow Π = E_2(a) and ξ0.
pub const MONOLAYER_RANGE: (f64, f64) = (1e-10, 1e-8);

/// BET constants the model accepts: c = exp((E1 − EL)/RT) with |E1 − EL| up to about 14 RT
/// (34 kJ/mol at 20 °C, near water's heat of condensation). Smaller c underflow the film.
pub const BET_C_RANGE: (f64, f64) = (1e-6, 1e6);

/// The largest density ρ_H of high-energy trapped electrons (m⁻²) the trapped-electron model
/// accepts: about one per surface atom (a silica surface has ~10¹⁹ atoms per m²). Measured
/// contact charges are ~10¹⁴ e/m², five orders below.
pub const MAX_TRAPPED_ELECTRON_DENSITY: f64 = 1e19;

/// The largest `min_approach_speed` (m/s): saltation impacts stay under 10 m/s.
const MAX_MIN_APPROACH_SPEED: f64 = 10.0;

fn in_range(
    field: &str,
    v: f64,
    (lo, hi): (f64, f64),
    what: &str,
    why: &str,
) -> Result<(), ChargingError> {
    if v >= lo && v <= hi {
        Ok(())
    } else {
        Err(invalid(
            field,
            v,
            format!("{what} must be in [{lo:e}, {hi:e}]: {why}"),
        ))
    }
}

/// Validated `env` section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvParams {
    rh: f64,
    temperature: f64,
}

impl TryFrom<&EnvConfig> for EnvParams {
    type Error = ChargingError;

    /// Errors name `"rh"` or `"temperature"` (the driver prefixes `env.`).
    fn try_from(c: &EnvConfig) -> Result<Self, Self::Error> {
        check_rh("rh", c.rh)?;
        if !(c.temperature.is_finite() && c.temperature > BOLTON_POLE_KELVIN) {
            return Err(invalid(
                "temperature",
                c.temperature,
                format!(
                    "temperature must be finite and above {BOLTON_POLE_KELVIN:.2} K (> 0 K, and Bolton's saturation-pressure formula has its pole at -243.5 °C)"
                ),
            ));
        }
        let (lo, hi) = TEMPERATURE_RANGE_KELVIN;
        if !(lo..=hi).contains(&c.temperature) {
            return Err(invalid(
                "temperature",
                c.temperature,
                format!(
                    "the air temperature must be in [{lo:.2}, {hi:.2}] K (-40 ... 60 °C): the carriers move in a \
                     liquid water film, which freezes below about -38 °C, and Bolton's saturation pressure \
                     (fitted -30 ... 35 °C) is within 1 % of IAPWS only over this range"
                ),
            ));
        }
        let tc = c.temperature - ZERO_CELSIUS;
        if !(BOLTON_FIT_RANGE_CELSIUS.0..=BOLTON_FIT_RANGE_CELSIUS.1).contains(&tc) {
            tracing::warn!(
                temperature = c.temperature,
                "temperature outside Bolton's fitted range -30..35 °C: the saturation vapour pressure is extrapolated"
            );
        }
        Ok(Self {
            rh: c.rh,
            temperature: c.temperature,
        })
    }
}

impl EnvParams {
    /// Relative humidity (%).
    pub fn rh(&self) -> f64 {
        self.rh
    }
    /// Temperature (K).
    pub fn temperature(&self) -> f64 {
        self.temperature
    }
    /// Water vapour pressure P = RH/100 · P_s(T) (Pa).
    pub fn vapour_pressure(&self) -> f64 {
        self.rh / 100.0 * saturation_vapour_pressure_bolton(self.temperature)
    }
    /// Whether T lies in Bolton's fitted range (−30 … 35 °C).
    pub fn in_bolton_range(&self) -> bool {
        let tc = self.temperature - ZERO_CELSIUS;
        (BOLTON_FIT_RANGE_CELSIUS.0..=BOLTON_FIT_RANGE_CELSIUS.1).contains(&tc)
    }
}

fn check_rh(field: &str, rh: f64) -> Result<(), ChargingError> {
    if !(rh.is_finite() && (0.0..=100.0).contains(&rh)) {
        Err(invalid(
            field,
            rh,
            "relative humidity must be in [0, 100] %",
        ))
    } else if rh > 0.0 && rh < MIN_NONZERO_RH {
        Err(invalid(
            field,
            rh,
            format!(
                "a relative humidity must be 0 (dry air, P_D(0) = 1) or at least {MIN_NONZERO_RH:e} %: even dry \
                 laboratory gas is at about 4e-3 %, and near 1e-312 % the vapour pressure and the film \
                 underflow (P_D(0) would be 0/0)"
            ),
        ))
    } else {
        Ok(())
    }
}

/// Elastic constants of the grains (both the saltating and the bed grain), validated. Read from
/// the scene's `grains` section by the driver; errors name `"youngs_modulus"` / `"poisson_ratio"`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrainMaterial {
    youngs_modulus: f64,
    poisson_ratio: f64,
}

impl GrainMaterial {
    /// Quartz: E = 70 GPa, ν = 0.17 (DESIGN section 10).
    pub const QUARTZ: Self = Self {
        youngs_modulus: 70e9,
        poisson_ratio: 0.17,
    };

    /// Young's modulus E (Pa) > 0 and Poisson ratio ν in (−1, 0.5].
    pub fn new(youngs_modulus: f64, poisson_ratio: f64) -> Result<Self, ChargingError> {
        if !(youngs_modulus.is_finite() && youngs_modulus > 0.0) {
            return Err(invalid(
                "youngs_modulus",
                youngs_modulus,
                "Young's modulus must be finite and > 0 Pa",
            ));
        }
        if !(poisson_ratio > -1.0 && poisson_ratio <= 0.5) {
            return Err(invalid(
                "poisson_ratio",
                poisson_ratio,
                "Poisson's ratio must be in (-1, 0.5] (a stable isotropic elastic solid)",
            ));
        }
        Ok(Self {
            youngs_modulus,
            poisson_ratio,
        })
    }
    /// E (Pa).
    pub fn youngs_modulus(&self) -> f64 {
        self.youngs_modulus
    }
    /// ν.
    pub fn poisson_ratio(&self) -> f64 {
        self.poisson_ratio
    }
    /// E* of two grains of this material, E / (2 (1 − ν²)) (Pa).
    pub fn effective_modulus(&self) -> f64 {
        let (e, nu) = (self.youngs_modulus, self.poisson_ratio);
        effective_modulus(e, nu, e, nu)
    }
}

impl Default for GrainMaterial {
    fn default() -> Self {
        Self::QUARTZ
    }
}

/// Validated `charging` section, with the run constants derived: ξ0 (calibrated if asked), P_D(0)
/// at the scene's humidity, the Hertz constant. Built once; nothing re-validates afterwards.
#[derive(Debug, Clone, PartialEq)]
pub struct ChargingParams {
    env: EnvParams,
    adsorption: Adsorption,
    isotherm: IsothermParams,
    xi0: f64,
    pd0: f64,
    alpha: f64,
    alpha_decay: f64,
    rho0: f64,
    site_area: f64,
    e_star: f64,
    contact: ContactAreaParams,
    donor_sign: DonorSign,
    model: ChargingModelConfig,
    leakage_config: Option<LeakageConfig>,
    leakage: Leakage,
    min_approach_speed: f64,
}

fn positive(field: &str, v: f64, what: &str) -> Result<(), ChargingError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, format!("{what} must be finite and > 0")))
    }
}

impl ChargingParams {
    /// Validates `config` for the air `env` and grains of `material`. Errors name the field inside
    /// the `charging` section (`"alpha"`, `"isotherm.c"`, `"xi0"`, `"model.charge_density"`,
    /// `"model.density"`, `"leakage.tau_ref"`, ...).
    pub fn new(
        config: &ChargingConfig,
        env: &EnvParams,
        material: &GrainMaterial,
    ) -> Result<Self, ChargingError> {
        let c = config;
        if !(c.alpha > 0.0 && c.alpha <= 1.0) {
            return Err(invalid(
                "alpha",
                c.alpha,
                "a transfer probability must be in (0, 1]",
            ));
        }
        if !(0.0..=1.0).contains(&c.alpha_decay) {
            return Err(invalid(
                "alpha_decay",
                c.alpha_decay,
                "the decay of the reverse transfer probability must be in [0, 1] (α δⁿ stays a probability)",
            ));
        }
        in_range(
            "min_approach_speed",
            c.min_approach_speed,
            (0.0, MAX_MIN_APPROACH_SPEED),
            "the slowest approach speed that charges (m/s)",
            "from 0 (every contact charges) to the fastest impacts of saltation",
        )?;
        positive("rho0", c.rho0, "the donor charge density (C/m²)")?;
        positive("site_area", c.site_area, "the site area (m²)")?;
        positive("carrier_mass", c.carrier_mass, "the carrier mass (kg)")?;
        in_range(
            "carrier_mass",
            c.carrier_mass,
            CARRIER_MASS_RANGE,
            "the carrier mass (kg)",
            "from the electron's to a heavy molecular ion's (about 60 000 u)",
        )?;
        positive(
            "carrier_charge",
            c.carrier_charge,
            "the carrier charge magnitude (C; the sign is donor_sign)",
        )?;
        if c.carrier_charge > MAX_CARRIER_CHARGE {
            return Err(invalid(
                "carrier_charge",
                c.carrier_charge,
                format!(
                    "the carrier charge must be at most {MAX_CARRIER_CHARGE:e} C (10 e): the carriers in the \
                     film are ions of a few elementary charges"
                ),
            ));
        }
        if !(c.film_permittivity.is_finite() && c.film_permittivity >= 1.0) {
            return Err(invalid(
                "film_permittivity",
                c.film_permittivity,
                "a relative permittivity must be finite and >= 1 (80 for water; 1 is the draft's vacuum value)",
            ));
        }
        let isotherm = match &c.isotherm {
            IsothermConfig::Bet(b) => {
                positive(
                    "isotherm.monolayer",
                    b.monolayer,
                    "the monolayer thickness (m)",
                )?;
                positive("isotherm.c", b.c, "the BET constant")?;
                in_range(
                    "isotherm.monolayer",
                    b.monolayer,
                    MONOLAYER_RANGE,
                    "the monolayer thickness (m)",
                    "one molecular layer (water: 3e-10 m)",
                )?;
                in_range(
                    "isotherm.c",
                    b.c,
                    BET_C_RANGE,
                    "the BET constant",
                    "c = exp((E1 - EL)/RT) with |E1 - EL| up to about 14 RT (34 kJ/mol at 20 °C)",
                )?;
                IsothermParams::Bet {
                    monolayer: b.monolayer,
                    c: b.c,
                }
            }
            IsothermConfig::Table(t) => {
                IsothermParams::Table(IsothermTable::new(&t.points, "isotherm.points")?)
            }
        };
        let (lo, hi) = isotherm.rh_range();
        if !(env.rh >= lo && env.rh <= hi) {
            return Err(invalid(
                "isotherm.points",
                env.rh,
                format!(
                    "the table covers RH [{lo}, {hi}] % but env.rh = {} % is outside it: extend the table",
                    env.rh
                ),
            ));
        }
        let adsorption = Adsorption {
            temperature: env.temperature,
            carrier_mass: c.carrier_mass,
            carrier_charge: c.carrier_charge,
            film_permittivity: c.film_permittivity,
            constants: CODATA_2022,
        };
        let e = adsorption.constants.elementary_charge;
        let xi0 = match c.xi0 {
            Xi0Config::Ev(ev) => {
                positive(
                    "xi0",
                    ev,
                    "the adsorption energy (eV; it binds the carrier)",
                )?;
                ev * e
            }
            Xi0Config::PeakRh(peak) => calibrate_xi0(peak, &isotherm, &adsorption)?,
        };
        let model = match &c.model {
            ChargingModelConfig::Mosaic => ChargingModelConfig::Mosaic,
            ChargingModelConfig::ConstantDensity(d) => {
                if !d.charge_density.is_finite() {
                    return Err(invalid(
                        "model.charge_density",
                        d.charge_density,
                        "the charge density must be finite (C/m², signed)",
                    ));
                }
                c.model.clone()
            }
            ChargingModelConfig::TrappedElectron(t) => {
                if !(t.density.is_finite()
                    && t.density > 0.0
                    && t.density <= MAX_TRAPPED_ELECTRON_DENSITY)
                {
                    return Err(invalid(
                        "model.density",
                        t.density,
                        format!(
                            "the density of high-energy trapped electrons must be in (0, {MAX_TRAPPED_ELECTRON_DENSITY:e}] \
                             m⁻² (at most about one per surface atom)"
                        ),
                    ));
                }
                if !(t.transfer_probability > 0.0 && t.transfer_probability <= 1.0) {
                    return Err(invalid(
                        "model.transfer_probability",
                        t.transfer_probability,
                        "a tunnelling probability must be in (0, 1]",
                    ));
                }
                c.model.clone()
            }
        };
        let leakage = leakage_at(&c.leakage, env.rh)?;
        let e_star = material.effective_modulus();
        let contact = match c.contact_area {
            ContactAreaConfig::Hertz => ContactAreaParams::hertz(e_star),
            ContactAreaConfig::Overlap => ContactAreaParams::Overlap,
        };
        let z0 = isotherm.film_thickness(env.rh)?;
        let pd0 = donor_probability_initial(env.rh, z0, xi0, &adsorption);
        tracing::debug!(xi0_ev = xi0 / e, pd0, rh = env.rh, "charging parameters");
        Ok(Self {
            env: *env,
            adsorption,
            isotherm,
            xi0,
            pd0,
            alpha: c.alpha,
            alpha_decay: c.alpha_decay,
            rho0: c.rho0,
            site_area: c.site_area,
            e_star,
            contact,
            donor_sign: c.donor_sign,
            model,
            leakage_config: c.leakage.clone(),
            leakage,
            min_approach_speed: c.min_approach_speed,
        })
    }

    /// The same parameters at another humidity (same ξ0, the material property): P_D(0) and the
    /// leakage time constant recomputed. For humidity sweeps. Errors: `"rh"` out of [0, 100], or
    /// outside the isotherm table; `"leakage"` if τ leaves the floating-point range there.
    pub fn at_rh(&self, rh: f64) -> Result<Self, ChargingError> {
        check_rh("rh", rh)?;
        let z0 = self.isotherm.film_thickness(rh)?;
        let pd0 = donor_probability_initial(rh, z0, self.xi0, &self.adsorption);
        let leakage = leakage_at(&self.leakage_config, rh)?;
        Ok(Self {
            env: EnvParams { rh, ..self.env },
            pd0,
            leakage,
            ..self.clone()
        })
    }

    /// P_D(0) and its intermediate quantities at humidity `rh` (%), with this run's ξ0.
    pub fn pd0_terms(&self, rh: f64) -> Result<Pd0Terms, ChargingError> {
        check_rh("rh", rh)?;
        let z0 = self.isotherm.film_thickness(rh)?;
        Ok(donor_probability_terms(rh, z0, self.xi0, &self.adsorption))
    }

    /// The humidity (%) at which P_D(0) = 1/2 with this run's ξ0 (where the first-collision charge
    /// peaks), found with Brent's method over the isotherm's range; `None` if P_D(0) does not cross
    /// 1/2 there. Equals `peak_rh` when ξ0 was calibrated from it.
    pub fn half_donor_rh(&self) -> Option<f64> {
        let (lo, hi) = self.isotherm.rh_range();
        let f = |rh: f64| match self.isotherm.film_thickness(rh) {
            Ok(z0) => donor_probability_initial(rh, z0, self.xi0, &self.adsorption) - 0.5,
            Err(_) => f64::NAN,
        };
        brent(f, lo, hi, 1e-12).ok()
    }

    /// P_D(0) at the run's humidity: the donor probability of every fresh surface.
    pub fn pd0(&self) -> f64 {
        self.pd0
    }
    /// ξ0 (J).
    pub fn xi0(&self) -> f64 {
        self.xi0
    }
    /// ξ0 (eV).
    pub fn xi0_ev(&self) -> f64 {
        self.xi0 / self.adsorption.constants.elementary_charge
    }
    /// The environment.
    pub fn env(&self) -> &EnvParams {
        &self.env
    }
    /// Temperature, carrier and film.
    pub fn adsorption(&self) -> &Adsorption {
        &self.adsorption
    }
    /// The isotherm.
    pub fn isotherm(&self) -> &IsothermParams {
        &self.isotherm
    }
    /// Film thickness at the run's humidity (m).
    pub fn film_thickness(&self) -> f64 {
        self.isotherm
            .film_thickness(self.env.rh)
            .unwrap_or(f64::NAN)
    }
    /// α.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }
    /// δ of α δⁿ.
    pub fn alpha_decay(&self) -> f64 {
        self.alpha_decay
    }
    /// ρ0 (C/m²).
    pub fn rho0(&self) -> f64 {
        self.rho0
    }
    /// A0 (m²).
    pub fn site_area(&self) -> f64 {
        self.site_area
    }
    /// ρ = ρ0 A0, the charge of one donor site (C).
    pub fn charge_per_site(&self) -> f64 {
        self.rho0 * self.site_area
    }
    /// T_i = 4π R² / A0, the number of sites on a grain of radius `radius` (m).
    pub fn sites(&self, radius: f64) -> f64 {
        4.0 * std::f64::consts::PI * radius * radius / self.site_area
    }
    /// The largest charge (C, magnitude) the mosaic recursion can give a grain of radius `radius`:
    /// P_D^i → 1, so |Q| → T_i ρ (1 − P_D(0)) (eqs. 9–10 telescope to Q = T_i ρ (P_D^i − P_D(0))).
    pub fn saturation_charge(&self, radius: f64) -> f64 {
        self.sites(radius) * self.charge_per_site() * (1.0 - self.pd0)
    }
    /// E* of the grains (Pa), used by Hertz.
    pub fn effective_modulus(&self) -> f64 {
        self.e_star
    }
    /// Whether a contact approaching at `normal_speed` (m/s) charges (`min_approach_speed`; 0:
    /// every contact).
    pub fn charges_at(&self, normal_speed: f64) -> bool {
        normal_speed >= self.min_approach_speed
    }
    /// The contact-area rule.
    pub fn contact(&self) -> &ContactAreaParams {
        &self.contact
    }
    /// Sign of a donor's charge.
    pub fn donor_sign(&self) -> DonorSign {
        self.donor_sign
    }

    /// The mosaic model of these parameters (whatever `model` says).
    pub fn mosaic(&self) -> MosaicModel {
        MosaicModel::new(
            self.pd0,
            self.alpha,
            self.alpha_decay,
            self.rho0,
            self.contact,
            self.donor_sign,
        )
    }

    /// The model the scene selects by keyword: the one `match` over the models (add a model here
    /// and in [`SelectedModel`]).
    pub fn model(&self) -> SelectedModel {
        match &self.model {
            ChargingModelConfig::Mosaic => SelectedModel::Mosaic(self.mosaic()),
            ChargingModelConfig::ConstantDensity(d) => SelectedModel::ConstantDensity(
                ConstantDensityModel::new(d.charge_density, self.contact, self.pd0),
            ),
            ChargingModelConfig::TrappedElectron(t) => {
                SelectedModel::TrappedElectron(TrappedElectronModel::new(
                    t.density,
                    t.transfer_probability,
                    self.contact,
                    self.pd0,
                    self.adsorption.constants.elementary_charge,
                ))
            }
        }
    }

    /// The model keyword as configured.
    pub fn model_config(&self) -> &ChargingModelConfig {
        &self.model
    }

    /// The leakage of these parameters, its time constant evaluated at the run's humidity.
    pub fn leakage(&self) -> Leakage {
        self.leakage
    }
}

/// The leakage of `config` at humidity `rh` (%), validated. Errors name `"leakage.tau_ref"`,
/// `"leakage.rh_ref"`, `"leakage.rh_per_decade"`, or `"leakage"` (τ at `rh` not a normal
/// positive number).
fn leakage_at(config: &Option<LeakageConfig>, rh: f64) -> Result<Leakage, ChargingError> {
    match config {
        None => Ok(Leakage::None),
        Some(LeakageConfig::SurfaceConduction(SurfaceConductionConfig {
            tau_ref,
            rh_ref,
            rh_per_decade,
        })) => {
            positive(
                "leakage.tau_ref",
                *tau_ref,
                "the leakage time constant at rh_ref (s)",
            )?;
            // A time constant below a nanosecond (shorter than a contact) or above a century is
            // no leakage a run could see; either bound also keeps τ(RH) a normal float.
            if !(1e-9..=3e9).contains(tau_ref) {
                return Err(invalid(
                    "leakage.tau_ref",
                    *tau_ref,
                    "the leakage time constant at rh_ref must be in [1e-9, 3e9] s: from shorter than a \
                     contact to a century",
                ));
            }
            if !(0.0..=100.0).contains(rh_ref) {
                return Err(invalid(
                    "leakage.rh_ref",
                    *rh_ref,
                    "the reference humidity must be in [0, 100] %",
                ));
            }
            positive(
                "leakage.rh_per_decade",
                *rh_per_decade,
                "the humidity step per tenfold change of the surface conductivity (%)",
            )?;
            let tau = time_constant_surface_conduction(rh, *tau_ref, *rh_ref, *rh_per_decade);
            if !(tau.is_normal() && tau > 0.0) {
                return Err(invalid(
                    "leakage",
                    tau,
                    format!(
                        "the leakage time constant at env.rh = {rh} % is {tau:e} s, outside the floating-point \
                         range: raise rh_per_decade or bring tau_ref to a physical time"
                    ),
                ));
            }
            Ok(Leakage::SurfaceConduction { time_constant: tau })
        }
    }
}

/// ξ0 (J) that puts P_D(0) = 1/2 at `peak` %, or why that humidity is unreachable.
fn calibrate_xi0(
    peak: f64,
    isotherm: &IsothermParams,
    ads: &Adsorption,
) -> Result<f64, ChargingError> {
    let e = ads.constants.elementary_charge;
    if !(peak > 0.0 && peak < 100.0) {
        return Err(invalid(
            "xi0",
            peak,
            "peak_rh must be in (0, 100) %: P_D(0) = 1/2 needs vapour (RH > 0) and an adsorbed film (RH < 100)",
        ));
    }
    let z0 = isotherm.film_thickness(peak).map_err(|_| {
        let (lo, hi) = isotherm.rh_range();
        invalid(
            "xi0",
            peak,
            format!("peak_rh = {peak} % is outside the isotherm table [{lo}, {hi}] %"),
        )
    })?;
    let xi0 = adsorption_energy_for_half(peak, z0, ads);
    if xi0.is_finite() && xi0 > 0.0 {
        return Ok(xi0);
    }
    let lowest = lowest_reachable_peak_rh(isotherm, ads);
    let hint = match lowest {
        Some(rh) => format!(
            "with this film, P_D(0) = 1/2 is reachable with ξ0 > 0 only for peak_rh > {rh:.3} %"
        ),
        None => "no humidity in the isotherm's range is reachable with ξ0 > 0".to_owned(),
    };
    Err(invalid(
        "xi0",
        peak,
        format!(
            "peak_rh = {peak} % needs ξ0 = {:.4} eV, not a binding adsorption energy (must be > 0); {hint}; a film permittivity of 1 (the draft's ε0 alone) is the usual cause",
            xi0 / e
        ),
    ))
}

/// The lowest `peak_rh` (%) that a binding adsorption energy (ξ0 > 0) can reach with this film and
/// carrier: the root of ξ0_half(RH) = k_B T [ln(k_B T/Λ³) + ln Π(RH) − ln P(RH)], found with Brent's
/// method over the isotherm's range. ξ0_half increases with RH wherever P_D(0) decreases with RH,
/// so every humidity above it is reachable. `None` if ξ0_half does not change sign in the range.
/// About 1.74 % for the defaults, 93.8 % with the draft's ε_w = 1.
pub fn lowest_reachable_peak_rh(isotherm: &IsothermParams, ads: &Adsorption) -> Option<f64> {
    let (lo, hi) = isotherm.rh_range();
    let xi_half = |rh: f64| match isotherm.film_thickness(rh) {
        Ok(z) => adsorption_energy_for_half(rh, z, ads),
        Err(_) => f64::NAN,
    };
    // RH = 0 and 100 are singular (no vapour; BET film diverges): stay just inside.
    brent(xi_half, lo.max(1e-9), hi.min(100.0 - 1e-9), 1e-10).ok()
}
