//! The bed as a swappable model (DESIGN section 4b): the seam between the coupled run and
//! whatever decides what happens when a grain meets the bed.
//!
//! The coupled run ([`crate::saltation::Simulation`]) needs from the bed: the grains it knows
//! (positions, velocities, sizes, whether each touches something), one flight step of the grains
//! that may touch something under the forces the run gives them, the grains left free for the
//! run's own flight integrator, and what happened (contacts that began and ended, grains that
//! came to rest), as plain data. Charging, the field, the wind and the observables see only this
//! trait and its types, never the DEM's, so a bed that draws each impact's outcome from splash
//! statistics can stand in for the DEM without any of them changing.
//!
//! Two implementations, chosen by the scene's `bed.model`:
//! - [`DemBed`] (`Dem`, the default and the reference): the bed of DESIGN sections 2–3
//!   integrated by the `dem` crate;
//! - [`SplashBed`] (`Splash`): the bed is the flat surface y_s, each impact's outcome drawn from
//!   a splash function (the `splash` crate): a table measured on the scene's own DEM bed
//!   ([`crate::splash_table`]), or Kok & Renno 2009.
//!
//! To add one: implement [`BedModel`], give its state a [`BedState`] variant (checkpoints), and
//! build it in [`build`] and [`restore`].

pub mod dem_bed;
mod select;
pub mod splash_bed;

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::Result;

pub use dem_bed::{DemBed, Start};
pub use select::{build, restore};
pub use splash_bed::{CoverageCounts, MidAir, SplashBed, SplashBedState, SplashSetup};

/// How a flight step treats the grains that may touch something.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stepping {
    /// Only the grains that may touch something within the flight step are sub-stepped; the
    /// others are left free for the run's flight integrator (DESIGN section 4).
    MultiRate,
    /// Every awake grain is sub-stepped (the reference multi-rate stepping is compared with).
    BruteForce,
}

/// What one flight step of the bed did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BedAdvance {
    /// Contact sub-steps taken.
    pub substeps: u32,
    /// Grain-steps integrated by the bed (Σ over sub-steps of the grains sub-stepped).
    pub particle_steps: u64,
    /// Largest overlap / (R_i + R_j) met in any contact.
    pub worst_overlap_ratio: f64,
    /// Grains the step moved: sub-stepped by the bed, or left free for the run to fly.
    pub moved: usize,
    /// Impulse of the contact forces on the grains the bed moved [N s] (a 2D grain's).
    pub contact_impulse: DVec2,
    /// Momentum removed from grains that came to rest and stopped being integrated [kg m/s].
    pub momentum_slept: DVec2,
}

/// What a grain touched.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Touched {
    /// Another grain (its index).
    Grain(usize),
    /// The floor under the bed.
    Floor,
    /// A grain of a bed that is not integrated (a [`SplashBed`]'s): the contact's radius and
    /// mass are in the [`ContactBegin`].
    Bed,
}

/// A contact that began: what the charging model needs of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactBegin {
    /// The grain (for a grain–grain contact, the lower index).
    pub grain: usize,
    /// What it touched.
    pub partner: Touched,
    /// Normal approach speed at first touch [m/s].
    pub normal_speed: f64,
    /// Reduced radius `R* = R_i R_j / (R_i + R_j)` (m) (`R_i` for the floor).
    pub r_eff: f64,
    /// Reduced mass `m* = m_i m_j / (m_i + m_j)` (kg) (`m_i` for the floor).
    pub m_eff: f64,
    /// Time (s).
    pub time: f64,
}

/// A contact that ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactEnd {
    /// The grain (for a grain–grain contact, the lower index).
    pub grain: usize,
    /// What it touched.
    pub partner: Touched,
    /// Largest overlap of the contact (m); NaN from a bed model that has no overlaps.
    pub max_overlap: f64,
    /// Time (s).
    pub time: f64,
}

/// What happened in the bed since the last drain, each list in time order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BedEvents {
    /// Contacts that began.
    pub begins: Vec<ContactBegin>,
    /// Contacts that ended.
    pub ends: Vec<ContactEnd>,
    /// Grains that came to rest.
    pub rests: Vec<usize>,
}

/// The saved state of a bed model, for checkpoints.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum BedState {
    /// A [`DemBed`]: the DEM world with its contact histories and neighbour list.
    Dem(dem::WorldState),
    /// A [`SplashBed`]: the grains in the air and the resting slots, the impact counter.
    Splash(SplashBedState),
}

/// A bed the coupled run can step. Grains are indexed `0..len()`; a bed model never reorders
/// them (the run keeps per-grain state, charges, beside them).
pub trait BedModel: Send {
    /// Number of grains.
    fn len(&self) -> usize;
    /// Whether there are none.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Centre positions (m).
    fn positions(&self) -> &[DVec2];
    /// Velocities [m/s].
    fn velocities(&self) -> &[DVec2];
    /// Radii (m).
    fn radii(&self) -> &[f64];
    /// Masses (kg) (a 2D grain stands for a sphere).
    fn masses(&self) -> &[f64];
    /// Angular velocities (rad/s, counter-clockwise positive): a DEM grain's, or the spin a
    /// splash bed carries from one impact to the next.
    fn spins(&self) -> &[f64];
    /// Contacts each grain had at the end of the last step (0: it touches nothing).
    fn contact_counts(&self) -> &[u32];
    /// Whether grain `i` is at rest and not integrated (it moves only when something wakes it).
    fn is_asleep(&self, i: usize) -> bool;
    /// How long a grain has been still when the bed reports it at rest ([`BedEvents::rests`]):
    /// the DEM's quiescence time `dem.sleeping.time` (s); `None` for a bed whose rests are
    /// final when reported (a splash bed puts a grain that does not rebound to rest at once).
    fn rest_delay(&self) -> Option<f64> {
        None
    }
    /// How long grain `i` has been still in contact (s), as of the last step (a DEM grain's
    /// quiescence clock; it stops while the grain sleeps and restarts when a touch moves it).
    fn quiet_time(&self, _i: usize) -> f64 {
        f64::INFINITY
    }
    /// Adds a grain at `position` with `velocity` (the initial disturbance); its index.
    fn add_grain(&mut self, position: DVec2, radius: f64, velocity: DVec2) -> Result<usize>;
    /// One flight step `dt1` (s): the grains that may touch something move under contacts,
    /// gravity and `external` (one force per grain (N), held over the step: drag, qE); the
    /// others are left for the run to fly ([`BedModel::free_grains`]).
    fn advance(&mut self, dt1: f64, external: &[DVec2], stepping: Stepping) -> Result<BedAdvance>;
    /// Whether the last step moved grain `i` under contacts (its external force was applied for
    /// the whole step by the bed, not by the run's flight integrator).
    fn was_stepped(&self, i: usize) -> bool;
    /// The grains the last step left to the run's flight integrator (ascending).
    fn free_grains(&self) -> &[u32];
    /// Sets a free grain's new position and velocity (from the run's flight integrator).
    fn set_free_grain(&mut self, i: usize, position: DVec2, velocity: DVec2) -> Result<()>;
    /// The events since the last drain.
    fn drain_events(&mut self) -> BedEvents;
    /// Whether the model measures contact overlaps (`charging.contact_area: Overlap` needs them).
    fn reports_overlaps(&self) -> bool;
    /// The state to save in a checkpoint.
    fn state(&self) -> BedState;
    /// The DEM world, for a DEM bed (diagnostics and the DEM's own tests); `None` otherwise.
    fn dem_world(&self) -> Option<&dem::World> {
        None
    }
    /// Impacts by the splash function's coverage, for a splash bed; `None` otherwise.
    fn splash_coverage(&self) -> Option<CoverageCounts> {
        None
    }
}
