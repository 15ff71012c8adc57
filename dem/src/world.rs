//! The grains and the public stepping API ([`World`]): adding and reading grains, the brute-force
//! [`World::run`], and the multi-rate [`World::advance`] of DESIGN section 4.
//!
//! This is the facade: it maps the configuration to the law types (`World::new`), validates what
//! the driver hands in, and delegates. The arrays it reads and edits are the world's storage
//! (`storage.rs`), the choice of free grains is the classifier's (`stepping/classifier.rs`), the
//! contact steps are the stepper's (`stepping/stepper/`); none of those knows this file.

use crate::broad_phase::{BroadPhase, BvhBroadPhase, CellGrid};
use crate::config::BroadPhaseKind;
use crate::contact::{
    CoulombSpring, DampedCoulombSpring, NoFriction, NoRolling, NormalLaw, RollingLaw, TangentialLaw,
};
use crate::error::DemError;
use crate::events::{ContactEnd, EventLog, Impact, Rest};
use crate::params::{DemParams, NormalLawParams, sphere_mass};
use crate::report::AdvanceReport;
use crate::stepping::{ContactStepper, ErasedStepper, MultiRateClassifier, RunPlan};
use crate::storage::{Motion, WorldStorage};
use glam::DVec2;

/// A grain to add to a world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grain {
    /// Centre (m); x is wrapped into [0, L).
    pub position: DVec2,
    /// Velocity (m/s).
    pub velocity: DVec2,
    /// Angular velocity about z (rad/s, counter-clockwise positive).
    pub angular_velocity: f64,
    /// Radius (m), within the scene's [r_min, r_max].
    pub radius: f64,
    /// Density (kg/m³); `None`: the scene's.
    pub density: Option<f64>,
}

impl Grain {
    /// A grain at rest at `position` with radius `radius` and the scene's density.
    pub fn at_rest(position: DVec2, radius: f64) -> Self {
        Self {
            position,
            velocity: DVec2::ZERO,
            angular_velocity: 0.0,
            radius,
            density: None,
        }
    }

    /// The same grain with velocity `v`.
    pub fn with_velocity(mut self, v: DVec2) -> Self {
        self.velocity = v;
        self
    }
}

/// How [`World::advance`] chooses the grains it sub-steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AdvanceMode {
    /// DESIGN section 4: only the grains that may touch something within the flight step are
    /// sub-stepped; the others are [`Motion::Free`] and the driver moves them.
    MultiRate,
    /// Every awake grain is sub-stepped (no free grains): the reference the multi-rate scheme is
    /// compared with.
    BruteForce,
}

fn broad_phase(kind: BroadPhaseKind, params: &DemParams) -> Box<dyn BroadPhase> {
    match kind {
        BroadPhaseKind::Grid => Box::new(CellGrid::new(params.scene().length, params.cell_size())),
        BroadPhaseKind::Bvh => Box::new(BvhBroadPhase::new()),
    }
}

/// The DEM world: grains, contact laws, broad phase, sleeping and events.
///
/// Between calls the world arrays are authoritative: the driver may read and edit positions and
/// velocities (e.g. move the free grains) through the `*_mut` accessors.
pub struct World {
    /// The grain arrays, parameters, events and clock.
    pub(crate) store: WorldStorage,
    /// Which grains the last advance left free, and the search that decided it.
    pub(crate) classifier: MultiRateClassifier,
    /// The contact stepper of the selected laws (monomorphised behind the trait).
    pub(crate) stepper: Box<dyn ErasedStepper>,
}

impl std::fmt::Debug for World {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("World")
            .field("grains", &self.store.grains.len())
            .field("time", &self.store.time)
            .field("step", &self.store.step)
            .finish()
    }
}

impl World {
    /// An empty world with the laws the parameters select: the one place that maps the
    /// configuration to types, one `match` per side of the contact. To add a normal law, add its
    /// arm here; a tangential law, its arm in `World::with_normal_law`; a rolling law, its arm
    /// in `World::with_tangential_law`.
    pub fn new(params: DemParams) -> Self {
        match *params.normal_law() {
            NormalLawParams::Linear(n) => Self::with_normal_law(params, n),
            NormalLawParams::Hertz(n, _) => Self::with_normal_law(params, n),
        }
    }

    /// An empty world with the normal law `normal` and the tangential law the parameters select:
    /// none (μ = 0), the plain Coulomb spring (γ_t = 0) or the damped one.
    fn with_normal_law<N: NormalLaw>(params: DemParams, normal: N) -> Self {
        let cfg = params.config();
        let (k_t, mu, gamma_t) = (params.k_t(), cfg.friction, cfg.gamma_t);
        if mu <= 0.0 {
            Self::with_tangential_law(params, normal, NoFriction)
        } else if gamma_t <= 0.0 {
            Self::with_tangential_law(params, normal, CoulombSpring { k_t, mu })
        } else {
            Self::with_tangential_law(params, normal, DampedCoulombSpring { k_t, gamma_t, mu })
        }
    }

    /// An empty world with the laws `normal`, `tangential` and the rolling resistance the
    /// parameters select: none (`rolling: None` or μ_r = 0; the stepper then has no rolling code
    /// at all) or Ai et al.'s elastic–plastic spring–dashpot.
    fn with_tangential_law<N: NormalLaw, T: TangentialLaw>(
        params: DemParams,
        normal: N,
        tangential: T,
    ) -> Self {
        match params.rolling() {
            None => Self::with_laws(params, normal, tangential, NoRolling),
            Some(rolling) => Self::with_laws(params, normal, tangential, rolling),
        }
    }

    /// An empty world with explicit laws (the parameters still give the step, skin, sleeping and
    /// gravity).
    pub fn with_laws<N: NormalLaw, T: TangentialLaw, R: RollingLaw>(
        params: DemParams,
        normal: N,
        tangential: T,
        rolling: R,
    ) -> Self {
        let kind = params.config().broad_phase;
        let nlist_bp = broad_phase(kind, &params);
        Self {
            classifier: MultiRateClassifier::new(broad_phase(kind, &params)),
            store: WorldStorage::new(params, nlist_bp),
            stepper: Box::new(ContactStepper::new(normal, tangential, rolling)),
        }
    }

    /// The parameters.
    pub fn params(&self) -> &DemParams {
        &self.store.params
    }

    /// Adds a grain; returns its index (indices are stable). Checks the radius against the
    /// scene's size range (the step bound and the broad-phase cell depend on it), the density
    /// (no grain lighter than the scene's lightest), finiteness, and that it is above the floor.
    pub fn add_grain(&mut self, grain: Grain) -> Result<usize, DemError> {
        let i = self.store.grains.len();
        let mass = self.validate(i, &grain)?;
        let scene = *self.store.params.scene();
        let p = grain.position;
        let g = &mut self.store.grains;
        let length = scene.length;
        g.pos.push(DVec2::new(p.x.rem_euclid(length), p.y));
        g.vel.push(grain.velocity);
        g.omega.push(grain.angular_velocity);
        g.theta.push(0.0);
        g.radius.push(grain.radius);
        g.mass.push(mass);
        g.inv_mass.push(1.0 / mass);
        g.inv_inertia
            .push(1.0 / (0.4 * mass * grain.radius * grain.radius));
        g.f_contact.push(DVec2::ZERO);
        g.t_contact.push(0.0);
        g.wall_hist.push(DVec2::ZERO);
        g.wall_roll.push(0.0);
        g.wall_overlap.push(-1.0);
        g.quiet.push(0.0);
        g.contacts.push(0);
        g.asleep.push(false);
        g.at_rest.push(false);
        g.motion.push(Motion::Contact);
        let n = g.len();
        self.store.positions_edited = true;
        self.store.moved_nlist.mark_all(n);
        self.store.moved_class.mark_all(n);
        self.stepper.invalidate();
        Ok(i)
    }

    /// The checks of `add_grain`; returns the grain's mass.
    fn validate(&self, i: usize, grain: &Grain) -> Result<f64, DemError> {
        let scene = *self.store.params.scene();
        let bad = |field: &'static str, value: f64, reason: String| DemError::InvalidGrain {
            grain: i,
            field,
            value,
            reason,
        };
        let tol = 1e-9;
        if !(grain.radius >= scene.r_min * (1.0 - tol) && grain.radius <= scene.r_max * (1.0 + tol))
        {
            return Err(bad(
                "radius",
                grain.radius,
                format!(
                    "must be within the scene's [r_min, r_max] = [{}, {}] m, which set the step and the grid",
                    scene.r_min, scene.r_max
                ),
            ));
        }
        let density = grain.density.unwrap_or(scene.density);
        let mass = sphere_mass(grain.radius, density);
        if !(density.is_finite() && mass >= sphere_mass(scene.r_min, scene.density) * (1.0 - 1e-6))
        {
            return Err(bad(
                "density",
                density,
                "must be finite and make the grain no lighter than the scene's lightest \
                 (the step bound assumes it)"
                    .into(),
            ));
        }
        let p = grain.position;
        for (field, v) in [
            ("position.x", p.x),
            ("position.y", p.y),
            ("velocity.x", grain.velocity.x),
            ("velocity.y", grain.velocity.y),
            ("angular_velocity", grain.angular_velocity),
        ] {
            if !v.is_finite() {
                return Err(bad(field, v, "must be finite".into()));
            }
        }
        if p.y < 0.5 * grain.radius {
            return Err(bad(
                "position.y",
                p.y,
                "the centre must be at least half a radius above the floor y = 0".into(),
            ));
        }
        Ok(mass)
    }

    /// Changes the size (and optionally the density) of grain `i`, with the checks of
    /// [`World::add_grain`]; its mass and moment of inertia follow, and the next step rebuilds the
    /// neighbour list.
    pub fn set_grain_size(
        &mut self,
        i: usize,
        radius: f64,
        density: Option<f64>,
    ) -> Result<(), DemError> {
        let g = &self.store.grains;
        if i >= g.len() {
            return Err(DemError::InvalidInput {
                what: "set_grain_size",
                reason: format!("no grain {i}"),
            });
        }
        let probe = Grain {
            position: g.pos[i],
            velocity: g.vel[i],
            angular_velocity: g.omega[i],
            radius,
            density,
        };
        let mass = self.validate(i, &probe)?;
        let g = &mut self.store.grains;
        g.radius[i] = radius;
        g.mass[i] = mass;
        g.inv_mass[i] = 1.0 / mass;
        if g.inv_inertia[i] != 0.0 {
            g.inv_inertia[i] = 1.0 / (0.4 * mass * radius * radius);
        }
        let n = g.len();
        self.store.positions_edited = true;
        self.store.moved_nlist.mark_all(n);
        self.store.moved_class.mark_all(n);
        self.stepper.invalidate();
        Ok(())
    }

    /// Adds several grains; returns the index range. Stops at the first invalid one (the grains
    /// before it are kept).
    pub fn add_grains(
        &mut self,
        grains: impl IntoIterator<Item = Grain>,
    ) -> Result<std::ops::Range<usize>, DemError> {
        let start = self.len();
        for g in grains {
            self.add_grain(g)?;
        }
        Ok(start..self.len())
    }

    /// Number of grains.
    pub fn len(&self) -> usize {
        self.store.grains.len()
    }

    /// Whether the world has no grains.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Centres (m), x in [0, L).
    pub fn positions(&self) -> &[DVec2] {
        &self.store.grains.pos
    }

    /// Mutable centres. Editing the position of a sleeping or contact grain is allowed; the next
    /// step re-bins everything and rebuilds the neighbour list (the contact history is kept).
    pub fn positions_mut(&mut self) -> &mut [DVec2] {
        let n = self.len();
        self.store.positions_edited = true;
        self.store.moved_nlist.mark_all(n);
        self.store.moved_class.mark_all(n);
        &mut self.store.grains.pos
    }

    /// Velocities (m/s), synchronized with the positions after an advance.
    pub fn velocities(&self) -> &[DVec2] {
        &self.store.grains.vel
    }

    /// Mutable velocities.
    pub fn velocities_mut(&mut self) -> &mut [DVec2] {
        &mut self.store.grains.vel
    }

    /// Angular velocities (rad/s).
    pub fn angular_velocities(&self) -> &[f64] {
        &self.store.grains.omega
    }

    /// Mutable angular velocities.
    pub fn angular_velocities_mut(&mut self) -> &mut [f64] {
        &mut self.store.grains.omega
    }

    /// Rotation angles (rad), integrated from the angular velocities.
    pub fn rotations(&self) -> &[f64] {
        &self.store.grains.theta
    }

    /// Radii (m).
    pub fn radii(&self) -> &[f64] {
        &self.store.grains.radius
    }

    /// Masses 4/3 π R³ ρ (kg).
    pub fn masses(&self) -> &[f64] {
        &self.store.grains.mass
    }

    /// How each grain took part in the last advance.
    pub fn motions(&self) -> &[Motion] {
        &self.store.grains.motion
    }

    /// Number of contacts of each grain (grains and floor) at the last force evaluation; 0 for a
    /// free grain; for a sleeping grain, the count when it fell asleep.
    pub fn contact_counts(&self) -> &[u32] {
        &self.store.grains.contacts
    }

    /// Whether grain `i` is in contact (at the last force evaluation).
    pub fn in_contact(&self, i: usize) -> bool {
        self.store.grains.contacts[i] > 0
    }

    /// How long grain `i` has been quiescent in contact (s), as of the last advance.
    pub fn quiet_time(&self, i: usize) -> f64 {
        self.store.grains.quiet[i]
    }

    /// Whether grain `i` is asleep.
    pub fn is_asleep(&self, i: usize) -> bool {
        self.store.grains.asleep[i]
    }

    /// Number of sleeping grains.
    pub fn asleep_count(&self) -> usize {
        self.store.grains.asleep.iter().filter(|&&s| s).count()
    }

    /// The grains the last multi-rate advance left free (ascending): the driver integrates these
    /// over the same flight step.
    pub fn free_grains(&self) -> &[u32] {
        &self.classifier.free
    }

    /// Moves a grain that the last advance left [`Motion::Free`]: the driver's flight integrator
    /// hands back its new position and velocity (for the same flight step). This is the cheap path
    /// (no neighbour-list rebuild); editing through [`World::positions_mut`] works too but makes
    /// the next advance rebuild everything. Refused for a grain that is not free.
    pub fn set_free_grain(
        &mut self,
        i: usize,
        position: DVec2,
        velocity: DVec2,
    ) -> Result<(), DemError> {
        if self.store.grains.motion.get(i) != Some(&Motion::Free) {
            return Err(DemError::InvalidInput {
                what: "set_free_grain",
                reason: format!(
                    "grain {i} is not free in the last advance (see World::free_grains)"
                ),
            });
        }
        if !(position.is_finite() && velocity.is_finite()) {
            return Err(DemError::InvalidGrain {
                grain: i,
                field: "position",
                value: f64::NAN,
                reason: "the flight integrator returned a non-finite state".into(),
            });
        }
        let length = self.store.params.scene().length;
        self.store.grains.pos[i] = DVec2::new(position.x.rem_euclid(length), position.y);
        self.store.grains.vel[i] = velocity;
        self.store.moved_nlist.mark(i as u32);
        self.store.moved_class.mark(i as u32);
        Ok(())
    }

    /// Puts grain `i` to sleep now (e.g. the deep layers of a freshly settled bed).
    pub fn put_to_sleep(&mut self, i: usize) {
        let g = &mut self.store.grains;
        if !g.asleep[i] {
            g.asleep[i] = true;
            g.vel[i] = DVec2::ZERO;
            g.omega[i] = 0.0;
            g.motion[i] = Motion::Asleep;
            self.stepper.invalidate();
        }
    }

    /// Wakes grain `i` now.
    pub fn wake(&mut self, i: usize) {
        let g = &mut self.store.grains;
        if g.asleep[i] {
            g.asleep[i] = false;
            g.quiet[i] = 0.0;
            g.at_rest[i] = false;
            g.motion[i] = Motion::Contact;
            self.stepper.invalidate();
        }
    }

    /// Grains whose centre is below `y` (m) never wake once asleep (DESIGN section 3: deep bed
    /// layers never wake). `None`: all can wake. Applies from the next neighbour-list build.
    pub fn set_never_wake_below(&mut self, y: Option<f64>) {
        self.store.never_wake_below = y.unwrap_or(f64::NEG_INFINITY);
        self.stepper.invalidate();
    }

    /// Blocks (or frees) the rotation of grain `i` (infinite moment of inertia): a non-rolling
    /// body, e.g. for friction experiments.
    pub fn set_rotation_locked(&mut self, i: usize, locked: bool) {
        let g = &mut self.store.grains;
        g.inv_inertia[i] = if locked {
            0.0
        } else {
            1.0 / (0.4 * g.mass[i] * g.radius[i] * g.radius[i])
        };
        if locked {
            g.omega[i] = 0.0;
        }
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.store.time
    }

    /// Contact steps taken since creation.
    pub fn steps(&self) -> u64 {
        self.store.step
    }

    /// The event queues (read without draining).
    pub fn events(&self) -> &EventLog {
        &self.store.events
    }

    /// Drains the contacts that began since the last drain.
    pub fn drain_impacts(&mut self) -> std::vec::Drain<'_, Impact> {
        self.store.events.impacts.drain(..)
    }

    /// Drains the contacts that ended since the last drain.
    pub fn drain_contact_ends(&mut self) -> std::vec::Drain<'_, ContactEnd> {
        self.store.events.contact_ends.drain(..)
    }

    /// Drains the rest events since the last drain.
    pub fn drain_rests(&mut self) -> std::vec::Drain<'_, Rest> {
        self.store.events.rests.drain(..)
    }

    /// Translational kinetic energy Σ ½ m v² (J) (LAMMPS's `compute ke`).
    pub fn kinetic_energy(&self) -> f64 {
        let g = &self.store.grains;
        g.vel
            .iter()
            .zip(&g.mass)
            .map(|(v, m)| 0.5 * m * v.length_squared())
            .sum()
    }

    /// Rotational kinetic energy Σ ½ I ω² (J).
    pub fn rotational_energy(&self) -> f64 {
        let g = &self.store.grains;
        (0..g.len())
            .map(|i| 0.2 * g.mass[i] * g.radius[i] * g.radius[i] * g.omega[i] * g.omega[i])
            .sum()
    }

    /// Grain–grain and grain–floor contacts touching at the last force evaluation, among the
    /// contacts with an awake grain.
    pub fn contact_numbers(&self) -> (usize, usize) {
        self.stepper.contacts()
    }

    /// Pairs in the current neighbour list (within R_i + R_j + skin, at least one grain awake).
    pub fn neighbour_pairs(&self) -> usize {
        self.stepper.neighbour_pairs()
    }

    fn refresh_awake(&mut self) {
        let c = &mut self.store;
        c.awake.clear();
        c.awake
            .extend((0..c.grains.len() as u32).filter(|&i| !c.grains.asleep[i as usize]));
    }

    /// Brute force: `steps` contact steps of Δt2 for every awake grain, no external force (the
    /// bench-bed10k scene).
    pub fn run(&mut self, steps: u64) -> Result<AdvanceReport, DemError> {
        self.refresh_awake();
        self.classifier.free.clear();
        let dt = self.store.params.dt();
        let active = std::mem::take(&mut self.store.awake);
        for &i in &active {
            self.store.grains.motion[i as usize] = Motion::Contact;
        }
        let plan = RunPlan {
            active: &active,
            external: &[],
            steps,
            dt,
        };
        let mut rep = AdvanceReport::default();
        let r = self.stepper.run(&mut self.store, &plan, &mut rep);
        self.store.awake = active;
        r?;
        self.finish_report(&mut rep);
        Ok(rep)
    }

    /// One flight step `dt1` (s) of DESIGN section 4.
    ///
    /// 1. Classifies every awake grain: [`Motion::Free`] if it has no contact and its swept disk
    ///    over `dt1` (radius + |v| dt1 + ½ |g + F/m| dt1² + `flight_margin` R) cannot reach any
    ///    other grain's swept disk or the floor; else [`Motion::Contact`]. Grains in contact sweep
    ///    radius + (|v| + 2V) dt1 + ..., V the fastest contact-active grain (a collision can at
    ///    most double a speed), so a grain cannot be hit by a splash it was not warned of; sleeping
    ///    grains sweep 2V dt1 (they move only if woken). The classification is iterated until V is
    ///    consistent with the set it selects. ([`AdvanceMode::BruteForce`]: every awake grain is
    ///    contact-active.)
    /// 2. Sub-steps the contact-active grains ⌈dt1/Δt2⌉ times with dt1/⌈dt1/Δt2⌉ under contacts,
    ///    gravity and `external_force[i]` (held constant over the flight step: drag, qE).
    ///
    /// Free grains are not moved: the driver integrates [`World::free_grains`] over the same
    /// `dt1` with its own flight integrator after this call (they cannot touch anything meanwhile).
    /// `external_force` has one entry per grain, or is empty for none.
    pub fn advance(
        &mut self,
        dt1: f64,
        external_force: &[DVec2],
        mode: AdvanceMode,
    ) -> Result<AdvanceReport, DemError> {
        if !(dt1.is_finite() && dt1 > 0.0) {
            return Err(DemError::InvalidInput {
                what: "dt1",
                reason: format!("must be > 0 s, got {dt1}"),
            });
        }
        if !external_force.is_empty() && external_force.len() != self.len() {
            return Err(DemError::InvalidInput {
                what: "external_force",
                reason: format!(
                    "needs one entry per grain ({}), got {}",
                    self.len(),
                    external_force.len()
                ),
            });
        }
        self.refresh_awake();
        let steps = self.store.params.substeps(dt1);
        let dt = dt1 / steps as f64;
        match mode {
            AdvanceMode::BruteForce => self.classifier.select_all(&self.store),
            AdvanceMode::MultiRate => {
                self.classifier
                    .classify(&mut self.store, dt1, external_force)
            }
        }
        let active = std::mem::take(&mut self.classifier.active);
        {
            let g = &mut self.store.grains;
            for &i in &active {
                g.motion[i as usize] = Motion::Contact;
            }
            for &i in &self.classifier.free {
                let i = i as usize;
                g.motion[i] = Motion::Free;
                g.contacts[i] = 0;
                // It touches nothing: no stale contact force may enter its next first half kick.
                g.f_contact[i] = DVec2::ZERO;
                g.t_contact[i] = 0.0;
                // No torque in flight: the spin is constant.
                g.theta[i] += g.omega[i] * dt1;
            }
        }
        let plan = RunPlan {
            active: &active,
            external: external_force,
            steps,
            dt,
        };
        let mut rep = AdvanceReport::default();
        let r = self.stepper.run(&mut self.store, &plan, &mut rep);
        self.classifier.active = active;
        r?;
        rep.free = self.classifier.free.len();
        self.finish_report(&mut rep);
        Ok(rep)
    }

    fn finish_report(&mut self, rep: &mut AdvanceReport) {
        rep.asleep = self.asleep_count();
        let (c, w) = self.stepper.contacts();
        rep.contacts = c;
        rep.wall_contacts = w;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DemConfig, DemScene};

    fn world() -> World {
        let scene = DemScene {
            length: 0.01,
            density: 2650.0,
            r_min: 1e-4,
            r_max: 1.5e-4,
            mean_diameter: 2.5e-4,
        };
        World::new(DemParams::new(&DemConfig::default(), &scene).unwrap())
    }

    #[test]
    fn bad_grains_are_refused_with_their_field() {
        let mut w = world();
        let cases = [
            (Grain::at_rest(DVec2::new(0.0, 1e-3), 2e-4), "radius"),
            (
                Grain::at_rest(DVec2::new(f64::NAN, 1e-3), 1e-4),
                "position.x",
            ),
            (Grain::at_rest(DVec2::new(0.0, 1e-5), 1e-4), "position.y"),
            (
                Grain {
                    density: Some(1000.0),
                    ..Grain::at_rest(DVec2::new(0.0, 1e-3), 1e-4)
                },
                "density",
            ),
        ];
        for (g, field) in cases {
            match w.add_grain(g) {
                Err(DemError::InvalidGrain {
                    field: f, grain: 0, ..
                }) => assert_eq!(f, field),
                other => panic!("{field}: {other:?}"),
            }
        }
        assert!(w.is_empty());
        let e = w
            .advance(1e-4, &[DVec2::ZERO; 3], AdvanceMode::MultiRate)
            .unwrap_err();
        assert!(matches!(
            e,
            DemError::InvalidInput {
                what: "external_force",
                ..
            }
        ));
        assert!(w.advance(-1.0, &[], AdvanceMode::MultiRate).is_err());
    }

    #[test]
    fn resizing_a_grain_updates_its_mass() {
        let mut w = world();
        w.add_grain(Grain::at_rest(DVec2::new(0.005, 1e-3), 1e-4))
            .unwrap();
        w.set_grain_size(0, 1.5e-4, None).unwrap();
        assert_eq!(w.radii()[0], 1.5e-4);
        assert!((w.masses()[0] - sphere_mass(1.5e-4, 2650.0)).abs() < 1e-20);
        assert!(w.set_grain_size(0, 3e-4, None).is_err());
        assert!(w.set_grain_size(5, 1e-4, None).is_err());
        assert!(
            w.set_free_grain(0, DVec2::ZERO, DVec2::ZERO).is_err(),
            "not free yet"
        );
    }
}
