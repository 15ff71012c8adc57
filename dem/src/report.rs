//! Counters of one advance (what tests assert and the driver logs).

/// What one [`World::advance`](crate::World::advance) (or [`World::run`](crate::World::run)) did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AdvanceReport {
    /// Awake grains left to the flight integrator for this flight step (0 in brute-force mode).
    pub free: usize,
    /// Grains sub-stepped with the contact step (awake at the start, plus any woken during it).
    pub contact_active: usize,
    /// Sleeping grains at the end.
    pub asleep: usize,
    /// Grain–grain contacts at the end, among the contacts evaluated (those with an awake grain).
    pub contacts: usize,
    /// Grain–floor contacts at the end, of awake grains.
    pub wall_contacts: usize,
    /// Contact sub-steps taken.
    pub substeps: u32,
    /// The sub-step used (s): Δt1/⌈Δt1/Δt2⌉ for an advance, Δt2 for a run.
    pub dt: f64,
    /// Grain-steps integrated (Σ over sub-steps of the grains integrated).
    pub particle_steps: u64,
    /// Largest overlap / (R_i + R_j) met in any contact during the advance (the soft-spring check
    /// of the driver warns above 6 %, the threshold of the stiffness study).
    pub worst_overlap_ratio: f64,
    /// Neighbour-list builds (the first one of an advance included when the active set changed).
    pub rebuilds: u32,
    /// Grains woken by impacts.
    pub woken: u32,
    /// Grains that fell asleep.
    pub fell_asleep: u32,
    /// Contacts that began (impact events queued).
    pub impacts: usize,
    /// Impulse of the contact forces (grain–grain, grain–floor, and from sleeping grains, which
    /// act as fixed obstacles) on the integrated grains over the advance (N s): the sum of the
    /// force times the time of every half kick, so that `Σ m Δv = contact_impulse + Σ (m g +
    /// F_ext) Δt − momentum_slept` over the integrated grains to rounding.
    pub contact_impulse: glam::DVec2,
    /// Momentum removed from grains that fell asleep (their velocity is zeroed) (kg m/s).
    pub momentum_slept: glam::DVec2,
}
