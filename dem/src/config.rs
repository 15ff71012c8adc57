//! Scene section `dem`, owned by this crate ([`DemConfig`]).
//!
//! ```ron
//! dem: (
//!     normal_law: Linear,            // or Hertz(youngs_modulus: 5e8, poisson_ratio: 0.17, design_speed: 5.0)
//!     k_n: 2000.0,                   // N/m
//!     restitution: 0.9,
//!     gamma_n: None,                 // Some(20360.88): LAMMPS's mass-normalized damping (1/s), replaces restitution
//!     friction: 0.5,
//!     k_t: None,                     // Some(571.4): default 2/7 k_n
//!     gamma_t: 0.0,                  // LAMMPS's tangential damping (1/s)
//!     rolling: None,                 // or ElasticPlastic(mu_r: 0.1, damping_ratio: 0.0) (Ai et al. 2011)
//!     dt: None,                      // Some(2e-7): default t_c / steps_per_contact
//!     steps_per_contact: 10.0,       // the default dt is t_c / this (the accuracy budget)
//!     min_steps_per_contact: 5.0,    // dt may not exceed t_c / this (stability, refused above)
//!     sleeping: (enabled: true, speed: 1e-3, time: ContactTimes(50.0), wake_speed: 1e-2),
//!     broad_phase: Grid,             // or Bvh
//!     skin: Fraction(0.1),           // or Metres(2.5e-5)
//!     gravity: (0.0, -9.8),
//!     flight_margin: 0.25,
//! ),
//! ```

use glam::DVec2;
use serde::{Deserialize, Serialize};

/// Scene section `dem`: contact mechanics and stepping of the grains.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DemConfig {
    /// The normal contact law (default: `Linear`, the spring–dashpot of the draft's eq. 2).
    pub normal_law: NormalLawConfig,
    /// Normal spring stiffness k_n of the linear law (N/m), > 0 (default: `2000.0`). A modelling
    /// choice, not a material constant: at the fastest impacts (about 5 m/s) the largest overlap
    /// should stay under about 5% of the mean diameter; 2 kN/m does that for 250 µm quartz. The
    /// contact time, hence the step bound, scales as 1/√k_n. Not used by `Hertz`, except as the
    /// base of the default k_t.
    pub k_n: f64,
    /// Normal restitution coefficient e_n of a head-on collision, in (0, 1] (default: `0.9`).
    /// The linear law's damping ratio is ζ = −ln e / √(π² + ln² e), the same e for every pair;
    /// the Hertz law's damping is calibrated to give this e exactly. Ignored when `gamma_n` is set.
    pub restitution: f64,
    /// LAMMPS's mass-normalized normal damping γ_n (1/s), ≥ 0 (default: `None`). When set it
    /// replaces `restitution`: F_n = k_n δ − m* γ_n v_n, exactly as `pair_style gran/hooke/history`,
    /// so the restitution then depends on the pair's mass. Linear law only.
    pub gamma_n: Option<f64>,
    /// Coulomb friction coefficient μ, ≥ 0 (default: `0.5`). The tangential force is capped at
    /// μ |F_n|, F_n including its damping term (as LAMMPS). 0 selects the frictionless law, which
    /// keeps no contact history and costs nothing.
    pub friction: f64,
    /// Tangential spring stiffness k_t (N/m), > 0 (default: `None` = 2/7 k_n, which makes the
    /// tangential and normal oscillations of a sphere contact equally fast).
    pub k_t: Option<f64>,
    /// LAMMPS's mass-normalized tangential damping γ_t (1/s), ≥ 0 (default: `0.0`, as the LAMMPS
    /// bed-10k benchmark).
    pub gamma_t: f64,
    /// Rolling resistance, an option of the tangential side (default: `None`, the first build's
    /// contacts exactly): a torque opposing the relative rolling of two grains, capped at
    /// μ_r R* |F_n|, that stands for the angularity of sand that disks lack (DESIGN section 3).
    /// See [`RollingConfig`].
    pub rolling: RollingConfig,
    /// Contact time step Δt2 (s) (default: `None` = t_c / `steps_per_contact`, t_c the contact
    /// time of the lightest pair). A value past t_c / `min_steps_per_contact` is refused with the
    /// bound in the message; one past the accuracy budget t_c/[`ACCURACY_STEPS`](crate::ACCURACY_STEPS) runs with
    /// [`DemParams::step_warning`](crate::DemParams::step_warning).
    pub dt: Option<f64>,
    /// The default step Δt2 = t_c / `steps_per_contact` when `dt` is unset (default: `10.0`, the
    /// largest step within the 1 % budget; until 2026-12-17 `20.0`). DESIGN section 3: the step is
    /// set by accuracy. `aeolian tradeoff --stage dem` measures the head-on restitution and
    /// contact-time errors (t_c/20: 0.15 % and 0.37 %; t_c/10: 0.43 % and 0.95 %), and `--stage
    /// stiffness` what the step changes in the splash and the coupled run: nothing the errors of
    /// four 2 cm runs resolve from t_c/40 to t_c/5 (docs/tradeoff.md, "stiffness").
    pub steps_per_contact: f64,
    /// The refusal: Δt2 ≤ t_c / `min_steps_per_contact`, ≥ [`MIN_STEPS_PER_CONTACT_FLOOR`]
    /// (default: `5.0`). DESIGN section 3: the refusal is set by stability, with a margin: a
    /// packed bed of the lightest grains blows up near Δt2 = t_c/2.3 (`aeolian tradeoff --stage
    /// dem`, the settling-bed map), so t_c/5 keeps a factor two. Between the accuracy budget and
    /// the refusal a run goes on with a warning that names its error.
    ///
    /// [`MIN_STEPS_PER_CONTACT_FLOOR`]: crate::MIN_STEPS_PER_CONTACT_FLOOR
    pub min_steps_per_contact: f64,
    /// Sleeping of quiescent grains (default: enabled, see [`SleepingConfig`]).
    pub sleeping: SleepingConfig,
    /// Broad phase that finds the neighbour pairs (default: `Grid`, the faster one on the
    /// `dem_step` bench; both find exactly the same pairs).
    pub broad_phase: BroadPhaseKind,
    /// Verlet skin added to the contact distance of the neighbour list (default: `Fraction(0.1)`
    /// of the mean diameter, 25 µm for 250 µm grains, as the LAMMPS benchmark). The list is rebuilt
    /// only when some grain has moved more than half the skin since the last build (LAMMPS's
    /// `neigh_modify check yes`): a larger skin means fewer rebuilds but more pairs per step.
    pub skin: Skin,
    /// Gravitational acceleration (m/s²) (default: `(0.0, -9.8)`, along −y). Tilting it models an
    /// inclined floor.
    pub gravity: DVec2,
    /// Safety margin of the multi-rate classifier, as a fraction of the grain radius, ≥ 0 (default:
    /// `0.25`): a grain is left to the flight integrator for a flight step only if its swept disk,
    /// enlarged by this margin, cannot reach anything. It absorbs the difference between the
    /// constant-force bound of the classifier and the driver's real flight path (drag varies).
    pub flight_margin: f64,
}

impl Default for DemConfig {
    fn default() -> Self {
        Self {
            normal_law: NormalLawConfig::Linear,
            k_n: 2000.0,
            restitution: 0.9,
            gamma_n: None,
            friction: 0.5,
            k_t: None,
            gamma_t: 0.0,
            rolling: RollingConfig::None,
            dt: None,
            steps_per_contact: 10.0,
            min_steps_per_contact: 5.0,
            sleeping: SleepingConfig::default(),
            broad_phase: BroadPhaseKind::Grid,
            skin: Skin::Fraction(0.1),
            gravity: DVec2::new(0.0, -9.8),
            flight_margin: 0.25,
        }
    }
}

impl DemConfig {
    /// The exact contact law of the LAMMPS bed-10k benchmark
    /// (`../shared/anchors/lammps-bed10k/in.bench`): `gran/hooke/history` with k_n = 1000 N/m,
    /// k_t = 2/7 k_n, γ_n = 20 360.88 1/s, γ_t = 0, μ = 0.5, dt = 5e-7 s, skin 25 µm, g = 9.8 m/s²,
    /// sleeping off. Its step is t_c/14.8 for the lightest pair (two 0.2 mm grains), within the
    /// accuracy budget and the refusal.
    pub fn lammps_bed10k() -> Self {
        Self {
            normal_law: NormalLawConfig::Linear,
            k_n: 1000.0,
            restitution: 0.9,
            gamma_n: Some(20360.88),
            friction: 0.5,
            k_t: Some(2.0 / 7.0 * 1000.0),
            gamma_t: 0.0,
            rolling: RollingConfig::None,
            dt: Some(5.0e-7),
            steps_per_contact: 10.0,
            min_steps_per_contact: 5.0,
            sleeping: SleepingConfig {
                enabled: false,
                ..SleepingConfig::default()
            },
            broad_phase: BroadPhaseKind::Grid,
            skin: Skin::Metres(2.5e-5),
            gravity: DVec2::new(0.0, -9.8),
            flight_margin: 0.25,
        }
    }
}

/// Which normal contact law (`normal_law: Linear` or `normal_law: Hertz(...)`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub enum NormalLawConfig {
    /// Linear spring–dashpot F_n = k_n δ − c v_n (the default).
    #[default]
    Linear,
    /// Hertz F_n = 4/3 E* √R* δ^{3/2} with Tsuji's damping ∝ δ^{1/4} (see [`HertzConfig`]).
    Hertz(HertzConfig),
}

/// Parameters of the Hertz law. They are the *contact* moduli of the DEM, separate from the
/// grains' real elastic constants (`grains.youngs_modulus`), which the charging model uses for its
/// contact area: with quartz's 70 GPa a 250 µm contact lasts under a microsecond and the step would
/// be ~40 ns, so DEM practice softens the modulus, as it softens k_n.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HertzConfig {
    /// Young's modulus E of the contact law (Pa), > 0 (default: `5e8`, softened: a 5 m/s impact of
    /// two 250 µm quartz grains then overlaps by 2.8% of the diameter and lasts 4 µs).
    pub youngs_modulus: f64,
    /// Poisson ratio ν, in (−1, 0.5) (default: `0.17`, quartz). E* = E / (2 (1 − ν²)) for two
    /// grains of the same material.
    pub poisson_ratio: f64,
    /// Impact speed (m/s) at which the Hertz contact time is evaluated for the step bound, > 0
    /// (default: `5.0`, the fastest impacts of saltation). Hertz contacts get shorter at higher
    /// speed (t_c ∝ v^{−1/5}), so faster impacts need this raised.
    pub design_speed: f64,
}

impl Default for HertzConfig {
    fn default() -> Self {
        Self {
            youngs_modulus: 5e8,
            poisson_ratio: 0.17,
            design_speed: 5.0,
        }
    }
}

/// Rolling resistance of the contacts (scene field `dem.rolling`).
///
/// ```ron
/// rolling: None,                                          // the default
/// rolling: ElasticPlastic(mu_r: 0.1),                     // damping_ratio 0
/// rolling: ElasticPlastic(mu_r: 0.1, damping_ratio: 0.3),
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub enum RollingConfig {
    /// No rolling resistance (the default): disks roll freely, as in the first build; no history,
    /// no cost.
    #[default]
    None,
    /// Ai et al. (2011, Powder Technol. 206, 269) model C, the elastic–plastic spring–dashpot: a
    /// spring torque on the accumulated relative rolling angle, stiffness k_r = 2.25 k_n μ_r² R*²,
    /// capped at μ_r R* |F_n| (reset to the cap while rolling), with a dashpot below the cap
    /// ([`ElasticPlasticRolling`](crate::contact::ElasticPlasticRolling)).
    ElasticPlastic(ElasticPlasticConfig),
}

/// Parameters of [`RollingConfig::ElasticPlastic`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ElasticPlasticConfig {
    /// Rolling resistance coefficient μ_r, in [0, 1] (default: `0.1`, a placeholder until the
    /// splash fit of DESIGN section 3): the largest rolling torque is μ_r R* |F_n|, i.e. the
    /// normal force acting μ_r R* ahead of the contact centre. 0 selects no rolling resistance.
    /// The rolling stiffness 2.25 k_n μ_r² R*² uses `k_n` (also with Hertz).
    pub mu_r: f64,
    /// Damping ratio η_r of the rolling dashpot, in [0, 1] (default: `0.0`, none): C_r = η_r 2
    /// √(I_r k_r), I_r the inertia of the relative rotation about the contact point; switched off
    /// while the contact rolls on the cap, as Ai et al. do. It damps the elastic rocking of a
    /// grain at rest.
    pub damping_ratio: f64,
}

impl Default for ElasticPlasticConfig {
    fn default() -> Self {
        Self {
            mu_r: 0.1,
            damping_ratio: 0.0,
        }
    }
}

/// Sleeping of quiescent grains (DESIGN section 3: model no more than a scene needs).
///
/// A grain *comes to rest* when, while touching something, its speed max(|v|, R|ω|) stays below
/// `speed` for `time`. That is reported once as a rest event whether sleeping is on or not, and
/// [`World::quiet_time`](crate::World::quiet_time) tells how long it has been still since (the
/// driver neutralizes the charge of a grain that has been still for its own, physical rest time). With sleeping on, the grain also falls
/// asleep: it is no longer integrated and acts as a fixed obstacle. It wakes when an awake grain
/// touches it with a relative normal approach speed above `wake_speed`: an impact wakes the grains
/// it hits, and the wake spreads as far as the woken grains move faster than `wake_speed`, while
/// the vibration of grains slower than `sleeping.speed` never wakes a neighbour. (A threshold on
/// the contact *force* would not do: the static load of a deep grain on a force chain exceeds any
/// force small enough to be woken by a gentle touch.) Grains below the depth the driver sets with
/// [`World::set_never_wake_below`](crate::World::set_never_wake_below) never wake.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SleepingConfig {
    /// Whether quiescent grains fall asleep (default: `true`). Rest events are reported either way.
    pub enabled: bool,
    /// Speed threshold (m/s), > 0 (default: `1e-3`, 1/50 of √(g D̄) for 250 µm grains): below it,
    /// in contact, a grain counts as quiescent.
    pub speed: f64,
    /// Quiescence time, > 0 (default: `ContactTimes(QUIET_CONTACT_TIMES)`): how long a grain
    /// must stay below `speed` in contact before it comes to rest. What it must resolve is the
    /// decay of the grain's contact vibrations, whose period is about 2 t_c, so the default is
    /// counted in contact times and follows the stiffness (a fixed 2 ms, the former default, was
    /// 588 t_c at 2 kN/m but 186 t_c at 200 N/m). `speed / time` is the smallest acceleration a
    /// grain starting from rest may have and still reach `speed` before it could fall asleep.
    pub time: QuietTime,
    /// Relative normal approach speed above which a touch wakes a sleeping grain (m/s), > 0
    /// (default: `1e-2`, ten times the sleep speed, 1/5 of √(g D̄) for 250 µm grains). Sleeping
    /// grains are rigid, so the wake must reach every grain the splash really moves. The splash
    /// study (`docs/validation.md`, "Splash"; 128 paired shots at 15°) finds that 1e-2 leaves
    /// rebound, restitution and rebound angle unchanged (|z| < 0.35) and adds 5–7% ejecta
    /// (+7.4 ± 2.5% at 1 m/s, +4.7 ± 1.5% at 2 m/s); 5e-3 adds 3%, 2e-2 about 10%, 5e-2 up to
    /// 40% (at 1 m/s). What it costs: a shot integrates 3.9–6.2 times fewer grain-steps than with
    /// sleeping off (5e-3: 3.0–4.3; 2e-2: 5.7–11).
    pub wake_speed: f64,
}

impl Default for SleepingConfig {
    fn default() -> Self {
        Self {
            enabled: true,
            speed: 1e-3,
            time: QuietTime::ContactTimes(QUIET_CONTACT_TIMES),
            wake_speed: 1e-2,
        }
    }
}

/// The default quiescence time in contact times t_c of the lightest pair (DESIGN section 3). The
/// paired splash study of `docs/validation.md` section 1.2 (128 shots at 1 and 2 m/s, 15°) finds
/// rebound, restitution, rebound angle and ejecta unchanged within their errors from 588 t_c (the
/// former 2 ms) down to 6 t_c, for 1.4 times fewer grain-steps per shot at 50 t_c; in the
/// coupled run (section 2.1) the steady flux and layer height stay within 5 % and 17 % of
/// sleeping off, for 1.8 times fewer grain-steps than 2 ms. 50 t_c is the shortest time tried that
/// keeps `speed / time` (the slowest start from rest that is seen before it freezes) below g, at
/// the default stiffness and speed threshold.
pub const QUIET_CONTACT_TIMES: f64 = 50.0;

/// How long a grain must stay quiescent before it comes to rest (`sleeping.time`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum QuietTime {
    /// A number of contact times t_c of the lightest pair ([`DemParams::contact_time`](crate::DemParams::contact_time)).
    ContactTimes(f64),
    /// A time in seconds.
    Seconds(f64),
}

/// The scene-file (RON) form, e.g. `ContactTimes(5e1)` or `Seconds(2e-3)`.
impl std::fmt::Display for QuietTime {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::ContactTimes(n) => write!(f, "ContactTimes({n:e})"),
            Self::Seconds(t) => write!(f, "Seconds({t:e})"),
        }
    }
}

impl QuietTime {
    /// The time in seconds, for the contact time `t_c` (s) of the lightest pair.
    pub fn seconds(self, t_c: f64) -> f64 {
        match self {
            Self::ContactTimes(n) => n * t_c,
            Self::Seconds(s) => s,
        }
    }
}

/// Which broad phase finds the neighbour pairs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum BroadPhaseKind {
    /// Uniform cell grid (cell = max diameter + skin), periodic in x, incremental re-binning.
    #[default]
    Grid,
    /// `parry2d-f64`'s bounding-volume hierarchy of enlarged AABBs (refitted, pair traversal),
    /// with periodic images of the grains near the seam.
    Bvh,
}

/// The Verlet skin, relative to the mean diameter or absolute.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Skin {
    /// A fraction of the mean diameter D̄, in (0, 1].
    Fraction(f64),
    /// An absolute length (m), in (0, 2 R_max].
    Metres(f64),
}

impl Default for Skin {
    fn default() -> Self {
        Skin::Fraction(0.1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ron::extensions::Extensions;

    fn options() -> ron::Options {
        ron::Options::default().with_default_extension(Extensions::UNWRAP_VARIANT_NEWTYPES)
    }

    #[test]
    fn a_quiet_time_reads_back_from_its_display_form() {
        // The trade-off stages pass the scene's quiescence time on as a `--set` in this form.
        for q in [QuietTime::ContactTimes(50.0), QuietTime::Seconds(2e-3)] {
            let back: QuietTime = options().from_str(&q.to_string()).unwrap();
            assert_eq!(back, q);
        }
        assert_eq!(QuietTime::ContactTimes(50.0).seconds(2.0e-6), 50.0 * 2.0e-6);
        assert_eq!(QuietTime::Seconds(2e-3).seconds(2e-6), 2e-3);
    }

    #[test]
    fn ron_shape_matches_the_documented_one() {
        let text = "(normal_law: Hertz(youngs_modulus: 7e10, poisson_ratio: 0.17), \
                    k_n: 3000.0, gamma_n: Some(20360.88), skin: Metres(2.5e-5), \
                    sleeping: (enabled: false), gravity: (0.0, -9.81), broad_phase: Bvh)";
        let c: DemConfig = options().from_str(text).unwrap();
        assert_eq!(
            c.normal_law,
            NormalLawConfig::Hertz(HertzConfig {
                youngs_modulus: 7e10,
                poisson_ratio: 0.17,
                design_speed: 5.0
            })
        );
        assert_eq!(c.k_n, 3000.0);
        assert_eq!(c.gamma_n, Some(20360.88));
        assert_eq!(c.skin, Skin::Metres(2.5e-5));
        assert!(!c.sleeping.enabled);
        assert_eq!(c.sleeping.speed, SleepingConfig::default().speed);
        assert_eq!(c.gravity, DVec2::new(0.0, -9.81));
        assert_eq!(c.broad_phase, BroadPhaseKind::Bvh);
        // Round trip of the default.
        let d = DemConfig::default();
        let s = options().to_string(&d).unwrap();
        let back: DemConfig = options().from_str(&s).unwrap();
        assert_eq!(back, d);
    }

    #[test]
    fn unknown_fields_are_rejected() {
        assert!(options().from_str::<DemConfig>("(kn: 3.0)").is_err());
        assert!(
            options()
                .from_str::<DemConfig>("(rolling: ElasticPlastic(mu: 0.1))")
                .is_err()
        );
    }

    #[test]
    fn rolling_is_chosen_by_keyword() {
        let parse = |t: &str| options().from_str::<DemConfig>(t).unwrap().rolling;
        assert_eq!(parse("()"), RollingConfig::None);
        assert_eq!(parse("(rolling: None)"), RollingConfig::None);
        assert_eq!(
            parse("(rolling: ElasticPlastic(mu_r: 0.2))"),
            RollingConfig::ElasticPlastic(ElasticPlasticConfig {
                mu_r: 0.2,
                damping_ratio: 0.0
            })
        );
        assert_eq!(
            parse("(rolling: ElasticPlastic(mu_r: 0.2, damping_ratio: 0.3))"),
            RollingConfig::ElasticPlastic(ElasticPlasticConfig {
                mu_r: 0.2,
                damping_ratio: 0.3
            })
        );
        let c = DemConfig {
            rolling: RollingConfig::ElasticPlastic(ElasticPlasticConfig::default()),
            ..DemConfig::default()
        };
        let back: DemConfig = options()
            .from_str(&options().to_string(&c).unwrap())
            .unwrap();
        assert_eq!(back, c);
    }
}
