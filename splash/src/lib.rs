//! The outcome of a grain's impact on a sand bed, drawn from splash statistics instead of
//! integrated (DESIGN section 4b, the `Splash` bed model).
//!
//! What a coupled saltation run needs from the bed is, per impact: whether the grain rebounds and
//! with what velocity, which bed grains are ejected and with what velocities, and the contacts
//! the impactor made (for charging). A *splash function* gives that as a random draw conditioned
//! on the impact: its speed, its angle below the horizontal, the impactor's radius and its spin
//! ([`Impact`] → [`Outcome`]). Everything is 2D and in the **impact frame**: `+x` is the
//! impactor's horizontal direction of travel, `+y` up, spins counter-clockwise positive; the
//! caller mirrors for a grain moving in −x (which also reverses a spin).
//!
//! Three functions, behind one trait ([`SplashFunction`]):
//!
//! - [`TableResampler`] (the default of the `Splash` bed): draws a measured shot of a
//!   [`SplashTable`], the shots a DEM fired into the scene's own bed over a grid of impact speeds
//!   and angles. Between grid points it picks a neighbouring condition at random with the
//!   interpolation weights (so every mean is interpolated, and the correlations within a shot,
//!   rebound against ejecta, are kept); within the condition, one of the shots nearest in impactor
//!   size and spin. The rebound velocity, its spin and the contacts' approach speeds are scaled by the ratio of the
//!   impact speed to the shot's, the restitution being nearly speed-independent in the
//!   experiments (Beladjine et al. 2007); the ejecta are taken as measured, their speeds being
//!   nearly independent of the impact speed (ibid.). A rebound scaled below the vertical speed
//!   that clears the surface by D̄ (the table's criterion of a rebound) is none: the grain stays.
//! - [`KokRenno`] with [`KokRennoParams::kok_renno_2009`]: the splash function COMSALT uses
//!   (Kok & Renno 2009, J. Geophys. Res. 114, D17204), projected to 2D.
//! - [`KokRenno`] with [`KokRennoParams::fitted`]: the same functional forms with their constants
//!   fitted to a [`SplashTable`], a smooth alternative to resampling.
//!
//! Why a table drawn from the project's own DEM, rather than a published function only: a
//! published splash function is measured for another sand, another packing and 3D grains; the
//! table is the DEM bed's own response, so the difference between a `Dem` run and a
//! `Splash(table)` run measures what skipping the bed's integration costs, and nothing else. What
//! it cannot capture is said in DESIGN section 4b: a bed that has not recovered from the
//! previous impact (the table's bed is always quiet).
//!
//! Out of range: an impact faster or slower than the table's speeds, or at an angle outside its
//! angles, is drawn from the nearest condition and flagged in [`Outcome::coverage`], so the
//! caller counts and reports it; nothing is silently extrapolated.
//!
//! This crate depends on no other physics crate of the workspace: the DEM that measures a table
//! lives elsewhere (`aeolian splash --table` in the driver).

pub mod kok_renno;
pub mod resample;
pub mod table;

pub use kok_renno::{KokRenno, KokRennoParams};
pub use resample::TableResampler;
pub use table::{SplashTable, TableError, TableShot};

use glam::DVec2;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// An impact on the bed, in the impact frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Impact {
    /// Impact speed |v| [m/s], > 0.
    pub speed: f64,
    /// Angle of the velocity below the horizontal (degrees), in (0, 90].
    pub angle_deg: f64,
    /// Radius of the impactor (m).
    pub radius: f64,
    /// The impactor's angular velocity ω (rad/s, counter-clockwise positive, impact frame): a
    /// grain rolling the way it moves has ω = −|v|/r. A saltating grain arrives spinning from its
    /// last rebound, and its spin changes the rebound (docs/validation.md section 2.6).
    pub spin: f64,
}

impl Impact {
    /// The spin as a fraction of rolling, `−ω r / |v|`: +1 rolling the way the grain moves
    /// (topspin), −1 against it, 0 none. The dimensionless coordinate a table is matched in.
    pub fn rolling_fraction(&self) -> f64 {
        rolling_fraction(self.spin, self.radius, self.speed)
    }
}

/// `−ω r / v`: a spin `spin` of a grain of radius `radius` moving at `speed` in +x, as a
/// fraction of rolling (see [`Impact::rolling_fraction`]); 0 at rest.
pub fn rolling_fraction(spin: f64, radius: f64, speed: f64) -> f64 {
    if speed > 0.0 {
        -spin * radius / speed
    } else {
        0.0
    }
}

/// A bed grain the impact ejected.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ejectum {
    /// Radius (m).
    pub radius: f64,
    /// Velocity as it leaves the surface (its bottom at the surface height) [m/s], impact frame.
    pub velocity: DVec2,
    /// Where it leaves the surface, horizontally from the impact point (m), impact frame.
    pub dx: f64,
    /// Angular velocity as it leaves (rad/s, counter-clockwise positive), impact frame.
    pub spin: f64,
}

/// A contact the impactor made with a bed grain (what charging needs).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Contact {
    /// Normal approach speed at first touch [m/s].
    pub normal_speed: f64,
    /// Radius of the bed grain touched (m).
    pub partner_radius: f64,
}

/// Whether an impact lay inside what the splash function was measured for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Coverage {
    /// Inside.
    #[default]
    Inside,
    /// Faster than the fastest condition: drawn there, the rebound scaled to the impact speed.
    AboveSpeed,
    /// Slower than the slowest condition: drawn there, the rebound scaled, no ejecta.
    BelowSpeed,
    /// Speed inside, angle outside the measured angles: drawn at the nearest angle.
    OutsideAngle,
}

/// What an impact did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outcome {
    /// The impactor's velocity as it leaves the surface, impact frame [m/s]; `None`: it stays in
    /// the bed (comes to rest).
    pub rebound: Option<DVec2>,
    /// The rebounding impactor's angular velocity (rad/s, counter-clockwise positive), impact
    /// frame (0 without rebound, or from a function that has no spin).
    pub rebound_spin: f64,
    /// The ejected bed grains.
    pub ejecta: Vec<Ejectum>,
    /// The impactor's contacts with bed grains, in order.
    pub contacts: Vec<Contact>,
    /// Whether the impact was inside the function's range.
    pub coverage: Coverage,
}

/// A splash function: the random outcome of an impact.
///
/// One required method. A new function needs only [`SplashFunction::splash`]; it must be a pure
/// function of the impact and the random stream (the caller seeds one stream per impact, so runs
/// are reproducible and independent of the thread count).
pub trait SplashFunction: Send + Sync {
    /// Draws the outcome of `impact`.
    fn splash(&self, impact: &Impact, rng: &mut ChaCha8Rng) -> Outcome;

    /// A short name for logs and summaries.
    fn name(&self) -> &'static str;
}

/// Normal approach speed of a sphere hitting a resting sphere with speed `speed`, for an impact
/// parameter `s = b / (r + R)` in [0, 1): `speed √(1 − s²)` (the two centres' line makes the
/// angle asin s with the velocity). With `s` uniform, as for grains arriving at random positions
/// over a bed grain, the mean is π/4 of the speed. The splash functions without measured contacts
/// give the impactor this one contact.
pub fn normal_speed_at_impact_parameter(speed: f64, s: f64) -> f64 {
    speed * (1.0 - s * s).max(0.0).sqrt()
}
