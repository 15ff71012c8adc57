//! Scene sections owned by this crate: `env` ([`EnvConfig`]) and `charging` ([`ChargingConfig`]).
//!
//! ```ron
//! env: (rh: 30.0, temperature: 293.15),
//! charging: (
//!     model: Mosaic,                         // or ConstantDensity(charge_density: -6.6e-4),
//!                                            // or TrappedElectron(density: 1e14, transfer_probability: 1.0)
//!     alpha: 0.132, alpha_decay: 0.8, rho0: 0.02, site_area: 1e-17,
//!     carrier_mass: 1.67262192595e-27, carrier_charge: 1.602176634e-19,
//!     film_permittivity: 80.0,
//!     isotherm: Bet(monolayer: 3e-10, c: 10.0), // or Table(points: [(5.0, 1.1e-10), ...])
//!     xi0: PeakRh(30.0),                     // or Ev(0.3075)
//!     contact_area: Hertz,                   // or Overlap
//!     donor_sign: Negative,                  // or Positive
//!     leakage: None,                         // or SurfaceConduction(tau_ref: 1000.0, rh_ref: 30.0, rh_per_decade: 15.0)
//!     min_approach_speed: 0.0,               // (m/s) contacts slower than this do not charge
//! ),
//! ```

use crate::constants::CODATA_2022;
use serde::{Deserialize, Serialize};

/// Scene section `env`: the air the grains move in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnvConfig {
    /// Relative humidity RH (%), in [0, 100], and 0 or at least 1e-6 (below, the vapour pressure and
    /// the film underflow) (default: `30.0`). Sets the water film and the vapour pressure, hence
    /// P_D(0) of every fresh surface.
    pub rh: f64,
    /// Air temperature T (K), in [233.15, 333.15], i.e. −40 … 60 °C: the film is liquid water, and
    /// Bolton's formula, fitted −30 … 35 °C (a warning is logged outside), stays within 1 % of IAPWS
    /// there (default: `293.15`). Enters k_B T, Λ and P_s(T).
    pub temperature: f64,
}

impl Default for EnvConfig {
    fn default() -> Self {
        Self {
            rh: 30.0,
            temperature: 293.15,
        }
    }
}

/// Scene section `charging`: the collision-charging model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ChargingConfig {
    /// Which model charges the impacts (default: `Mosaic`).
    pub model: ChargingModelConfig,
    /// α, the probability that a donor of the bed grain crosses to the saltating grain in a contact,
    /// in (0, 1] (default: `0.132`, the draft's).
    pub alpha: f64,
    /// δ of the reverse transfer probability α_i(n) = α δⁿ, in [0, 1] (default: `0.8`, the draft's).
    /// δ < 1 makes the saltating grain's own donors transfer less with every collision, so the
    /// charge keeps growing; δ = 1 gives a symmetric exchange that relaxes P_D^i to P_D(0).
    pub alpha_decay: f64,
    /// ρ0, charge density of a donor site (C/m²), > 0 (default: `0.02`). Charge per collision and
    /// saturation charge scale with it.
    pub rho0: f64,
    /// A0, area of one donor/acceptor site (m²), > 0 (default: `1e-17`, 10 nm², Baytekin et al.).
    /// It cancels from the mean recursion of eqs. 7–10 (N = S/A0 and ρ = ρ0 A0 enter as ρ N = ρ0 S);
    /// it sets the derived charge per site ρ0 A0 (2e-19 C ≥ e by default) and site counts.
    pub site_area: f64,
    /// Mass of a charge carrier m (kg), in [9.1e-31, 1e-22], the electron to a heavy molecular ion
    /// (default: `1.67262192595e-27`, the proton, CODATA 2022: H⁺ in the water film). Enters Λ.
    pub carrier_mass: f64,
    /// Charge of a carrier q (C), > 0 and at most 10 e (default: `1.602176634e-19`, e). Enters the
    /// image parameter a ∝ q².
    pub carrier_charge: f64,
    /// ε_w, relative permittivity of the water film, ≥ 1 (default: `80.0`, water). The draft's ε0
    /// alone is ε_w = 1, which collapses the humidity dependence (crate docs).
    pub film_permittivity: f64,
    /// Film thickness against humidity (default: `Bet(monolayer: 3e-10, c: 10.0)`).
    pub isotherm: IsothermConfig,
    /// Adsorption energy ξ0 (default: `PeakRh(30.0)`).
    pub xi0: Xi0Config,
    /// How the contact area of an impact is computed (default: `Hertz`).
    pub contact_area: ContactAreaConfig,
    /// Sign of the charge a donor carries (default: `Negative`: electron-like, q = −Q). Read by
    /// the mosaic model only (the trapped-electron model's carriers are electrons).
    pub donor_sign: DonorSign,
    /// How a grain's charge leaks away (default: `None`: it does not, and nothing changes; or
    /// `SurfaceConduction(...)`, written without `Some` as the driver reads RON with
    /// `IMPLICIT_SOME`).
    pub leakage: Option<LeakageConfig>,
    /// The slowest normal approach speed of a contact that charges (m/s), ≥ 0 (default `0.0`:
    /// every contact charges, as DESIGN section 5 has it). An experiment's knob: in a DEM bed
    /// most charging contacts are the slow touches of grains jostled in the top layer (96 % are
    /// slower than 2 cm/s; docs/validation.md section 2.6), and whether such a touch is a
    /// charging collision is open; a threshold shows how much of the charge they carry.
    pub min_approach_speed: f64,
}

impl Default for ChargingConfig {
    fn default() -> Self {
        Self {
            model: ChargingModelConfig::Mosaic,
            alpha: 0.132,
            alpha_decay: 0.8,
            rho0: 0.02,
            site_area: 1e-17,
            carrier_mass: CODATA_2022.proton_mass,
            carrier_charge: CODATA_2022.elementary_charge,
            film_permittivity: 80.0,
            isotherm: IsothermConfig::default(),
            xi0: Xi0Config::default(),
            contact_area: ContactAreaConfig::Hertz,
            donor_sign: DonorSign::Negative,
            leakage: None,
            min_approach_speed: 0.0,
        }
    }
}

/// The charging model, by keyword.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub enum ChargingModelConfig {
    /// The donor/acceptor mosaic model, eqs. 7–10 (the default).
    #[default]
    Mosaic,
    /// A fixed charge per unit contact area.
    ConstantDensity(ConstantDensityConfig),
    /// Electrons trapped in high-energy states tunnel across the contact (Lacks & Levandovsky
    /// 2007; Kok & Lacks 2009): small grains end negative.
    TrappedElectron(TrappedElectronConfig),
}

/// Parameters of the trapped-electron model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrappedElectronConfig {
    /// ρ_H, the surface density of electrons trapped in high-energy states on a fresh surface
    /// (m⁻²), in (0, 1e19] (at most about one per surface atom) (default: `1e14`, e ρ_H =
    /// 1.6e-5 C/m²: between the surface charge density of saltating sand at −60 µC/kg and the
    /// density at which air breaks down at a grain's surface, 2.7e-5 C/m²; a chosen value, see
    /// `docs/charging.md`). Charge per contact and every limit scale with it.
    pub density: f64,
    /// p, the fraction of the high-energy electrons within the contact area that tunnel to the
    /// other surface's low-energy states, in (0, 1] (default: `1.0`: all of them). Scales the
    /// charge per contact and the depletion per contact alike, not the limits.
    pub transfer_probability: f64,
}

impl Default for TrappedElectronConfig {
    fn default() -> Self {
        Self {
            density: 1e14,
            transfer_probability: 1.0,
        }
    }
}

/// Charge leakage, by keyword (`charging.leakage`, an `Option`: `None`, the default, is no
/// leakage: a grain keeps its charge until it comes to rest).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum LeakageConfig {
    /// The charge relaxes exponentially toward zero with a time constant that falls tenfold every
    /// `rh_per_decade` % of humidity (conduction through the adsorbed water film).
    SurfaceConduction(SurfaceConductionConfig),
}

/// Parameters of the surface-conduction leakage: `τ(RH) = tau_ref · 10^{−(RH − rh_ref)/rh_per_decade}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SurfaceConductionConfig {
    /// τ_ref, the relaxation time at `rh_ref` (s), finite and > 0 (default: `1000.0`: a chosen
    /// value that leaves a 1 s flight at 30 % RH 99.9 % of its charge, as lofted sand keeps its
    /// charge over a trajectory). The leakage rate scales as 1/τ.
    pub tau_ref: f64,
    /// RH_ref, the humidity at which τ = τ_ref (%), in [0, 100] (default: `30.0`).
    pub rh_ref: f64,
    /// D, the humidity step (%) over which the surface conductivity rises, and τ falls, tenfold,
    /// finite and > 0 (default: `15.0`, from porcelain's surface resistance at 30 and 98 % RH).
    /// Larger D: a weaker humidity dependence.
    pub rh_per_decade: f64,
}

impl Default for SurfaceConductionConfig {
    fn default() -> Self {
        Self {
            tau_ref: 1000.0,
            rh_ref: 30.0,
            rh_per_decade: 15.0,
        }
    }
}

/// Parameters of the constant-density model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ConstantDensityConfig {
    /// σ, charge gained by the saltating grain per unit contact area (C/m²), signed, finite
    /// (default: `-6.6e-4` = −α ρ0 / 4, the mosaic model's long-run charge per collision at
    /// P_D(0) = 1/2, with electron-like donors).
    pub charge_density: f64,
}

impl Default for ConstantDensityConfig {
    fn default() -> Self {
        Self {
            charge_density: -0.132 * 0.02 / 4.0,
        }
    }
}

/// Film thickness isotherm z0(RH).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum IsothermConfig {
    /// BET: `z0 = z_m c x / ((1 − x)(1 + (c − 1) x))`.
    Bet(BetConfig),
    /// A measured isotherm, interpolated monotonically; no extrapolation.
    Table(TableConfig),
}

impl Default for IsothermConfig {
    fn default() -> Self {
        Self::Bet(BetConfig::default())
    }
}

/// BET isotherm parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BetConfig {
    /// z_m, thickness of one water layer (m), in [1e-10, 1e-8] (default: `3e-10`).
    pub monolayer: f64,
    /// c, the BET constant, in [1e-6, 1e6] (default: `10.0`). Larger c fills the first layer at
    /// lower RH.
    pub c: f64,
}

impl Default for BetConfig {
    fn default() -> Self {
        Self {
            monolayer: 3e-10,
            c: 10.0,
        }
    }
}

/// A measured isotherm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct TableConfig {
    /// `(rh %, z0 m)` points: at least two, RH strictly increasing in [0, 100], z0 ≥ 0 and
    /// non-decreasing (default: empty, which is refused). The scene's `env.rh` (and `peak_rh`) must
    /// lie inside the table.
    pub points: Vec<(f64, f64)>,
}

/// The adsorption energy ξ0: given, or calibrated from the humidity of the charge peak.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Xi0Config {
    /// `peak_rh` (%): ξ0 such that P_D(0) = 1/2 at this humidity, where the first-collision
    /// charge ∝ P_D(0)(1 − P_D(0)) peaks. Must be in (0, 100), inside the isotherm, and give ξ0 > 0.
    PeakRh(f64),
    /// ξ0 given directly (eV), > 0.
    Ev(f64),
}

impl Default for Xi0Config {
    fn default() -> Self {
        Self::PeakRh(30.0)
    }
}

/// Contact area of an impact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum ContactAreaConfig {
    /// Hertz maximum contact area from the normal speed and the grains' real elastic constants.
    #[default]
    Hertz,
    /// `π R* δ_max` from the DEM's measured maximum overlap (the draft's literal choice).
    Overlap,
}

/// Sign of the charge a donor carries: q_i = s · Q_i.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum DonorSign {
    /// Electron-like donors: a grain gaining donors becomes negative (q = −Q).
    #[default]
    Negative,
    /// Hole-like (or cation) donors: q = +Q.
    Positive,
}

impl DonorSign {
    /// −1 or +1.
    pub fn factor(self) -> f64 {
        match self {
            Self::Negative => -1.0,
            Self::Positive => 1.0,
        }
    }
}
