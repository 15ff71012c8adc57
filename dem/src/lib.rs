//! # dem: contact mechanics of grains in a periodic 2D bed
//!
//! Grains are 3D spheres (mass m = 4/3 π R³ ρ, moment of inertia 2/5 m R²) whose centres move in
//! the (x, y) plane with one rotation each; the domain is periodic in x with length L; the floor
//! y = 0 is a wall with the same contact laws (m* = m, R* = R, as LAMMPS `fix wall/gran`). Every
//! contact of overlap δ = R_i + R_j − |x_i − x_j| > 0 carries (the draft's eqs. 1–3, DESIGN §3):
//!
//! - a normal force, [`NormalLaw`]: the linear spring–dashpot F_n = k_n δ − c v_n (default), with
//!   c from the restitution (ζ = −ln e/√(π² + ln² e), c = 2ζ√(k_n m*)) or LAMMPS's
//!   mass-normalized c = m* γ_n; or Hertz, F_n = 4/3 E* √R* δ^{3/2} − α √(m* k_h) δ^{1/4} v_n
//!   (Tsuji's damping, α calibrated so that the restitution is exactly e_n);
//! - a tangential force, [`TangentialLaw`]: a spring k_t on the accumulated tangential
//!   displacement, projected on the current tangent every step, capped at μ |F_n| (F_n with its
//!   damping) and reset to the cap when sliding; optional γ_t dashpot; `NoFriction` costs nothing;
//! - torques R F_t on both grains (LAMMPS's convention: the full radii);
//! - optionally, beside the tangential law, a rolling resistance torque, [`RollingLaw`] (see
//!   below; `rolling: None` by default, which runs exactly the arithmetic above).
//!
//! This is exactly LAMMPS `pair_style gran/hooke/history` + `fix wall/gran` + `fix nve/sphere`:
//! on the LAMMPS bed-10k benchmark the bed keeps LAMMPS's contacts (16 397 vs 16 326 after
//! 21 000 steps), coordination (3.28 vs 3.27) and kinetic energy (6e-13 vs 5.5e-13 J). In the
//! plane the tangent of a contact is the single direction t = (n_y, −n_x), so the tangential
//! law works on scalars (slip s = v_rel·t + R_i ω_i + R_j ω_j, force F_t along t, torque
//! +R F_t): the same arithmetic as LAMMPS's 3D vectors with a third of the operations.
//!
//! ## Rolling resistance
//!
//! Disks lack the angularity of natural sand: nothing stops a disk rolling on a bed, and without
//! a rolling torque the first build's 2D bed ejected 2.5× the grains Beladjine et al. (2007)
//! measure, rebounded twice as steeply, and its top layers kept rolling (and awake) under the
//! impacts (DESIGN section 3). `rolling: ElasticPlastic(mu_r: .., damping_ratio: ..)`
//! ([`RollingConfig`]) adds the elastic–plastic spring–dashpot of Ai, Chen, Rotter & Ooi (2011,
//! Powder Technol. 206, 269, "model C"; LIGGGHTS's `epsd`): on the relative rolling
//! ω_r = ω_i − ω_j (the floor: ω_j = 0) a spring torque M^k −= k_r ω_r Δt, k_r = 2.25 k_n μ_r² R*²,
//! capped at μ_r R* |F_n| (reset to the cap while the contact rolls), plus a dashpot
//! −η_r 2√(I_r k_r) ω_r below the cap (η_r = `damping_ratio`, default 0). M acts on i, −M on j.
//! The spring torque is the contact's history, kept beside the tangential one (carried over by
//! the neighbour list, kept by sleeping contacts, saved in [`WorldState`]). A rolling sphere stops
//! after 0.7 v0²/(μ_r g) (`tests/rolling_resistance.rs`). What it costs: 24 bytes per contact and
//! a few multiplications per contact and step when on; nothing when off (the law is a type
//! parameter of the stepper: [`contact::NoRolling`] compiles the rolling code out, and
//! μ_r = 0 selects it). μ_r is to be fitted to the splash experiments (DESIGN section 3).
//!
//! ## Integration and its accuracy
//!
//! Velocity Verlet as `fix nve/sphere`: half kick, drift, forces (with the half-step velocities
//! in the dashpots), half kick; one fused pass per step. It is second order; the energy error of
//! a whole elastic collision is *third* order, measured p = 3.0 over Δt2 = t_c/20, t_c/40, t_c/80
//! (`tests/energy_convergence.rs`): the O(Δt²) error of the modified energy vanishes once the
//! contact is over, and what remains comes from the force's kinks at touch and release. The step
//! must resolve the contact: the default step is t_c/`steps_per_contact` (t_c = π/(ω0 √(1 − ζ²))
//! of the two lightest grains; Hertz at `design_speed`), chosen by accuracy; [`DemParams`] refuses
//! Δt2 > t_c/`min_steps_per_contact` (t_c/5 by default: stability, with a margin of two over the
//! measured blow-up of a packed bed) and says the bound, and a step past the accuracy budget
//! t_c/[`ACCURACY_STEPS`] gets [`DemParams::step_warning`]; at run time an overlap beyond half the smaller radius, or a non-finite velocity, stops
//! the step with [`DemError`] naming the grains, the step and the likely fix.
//!
//! ## Design decision 1: a deterministic, allocation-free parallel step
//!
//! Results must be bit-identical for any thread count, and a step must be at least twice as fast
//! as LAMMPS. Atomics and per-thread force arrays are both out (the first makes sums depend on
//! the schedule, the second costs a reduction over all grains per thread). Instead the working
//! set of integrated grains is sorted by broad-phase cell and cut into fixed chunks of 1 024
//! grains; a chunk computes its own half list of pairs and adds each force to both grains when
//! both are in the chunk (most pairs: the set is sorted), or writes the partner's share to a
//! dedicated slot that the partner's chunk adds later in a fixed order. The chunks are a
//! constant, so every force is summed in the same order on 1 or 64 threads, and the grid and the
//! BVH (which return the same sorted pairs) give the same trajectory bit for bit. Two passes per
//! step (pairs, then grains), each a `rayon::join` recursion over chunks, no allocation.
//! What it costs: the slots (24 bytes per cross-chunk pair) and one more pass than a sequential
//! code. What else made it fast, measured with `perf` and `callgrind`: a flat loop over a chunk's
//! pairs (no per-row loop whose exit mispredicts once per grain), pairs visited grouped as
//! touching / touching a sleeper / not touching at the last build (the touching test was
//! mispredicted for 40% of the pairs: grouping gave +37%), events written without a function call
//! (a call in the loop made every register spill), and the partner's periodic image stored in the
//! pair's index (no wrapping arithmetic).
//!
//! ## Design decision 2: the cost follows the grains that collide
//!
//! A saltation run has a 20 000-grain bed and a few dozen grains in the air; the step must not
//! cost the bed. Two mechanisms, both exposed to the driver:
//! - **sleeping** ([`SleepingConfig`]): a grain quiescent (max(|v|, R|ω|) < `speed`) while in
//!   contact for `time` (contact times t_c by default) comes to rest (a [`Rest`] event, sleeping on or off) and, with sleeping
//!   on, falls asleep: it leaves the working set and becomes a fixed obstacle, kept only where an
//!   awake grain touches it. An awake grain approaching it faster than `wake_speed` wakes it, so
//!   an impact wakes what it hits and the wake spreads as far as woken grains move fast enough
//!   (a force threshold would not do: the static load of deep grains on force chains exceeds any
//!   force a gentle touch gives); grains below [`World::set_never_wake_below`] never wake. A
//!   sleeping contact keeps its tangential history.
//!   A sleeping bed is not stepped at all: `dem_step/10k/*/asleep` is the cost of the bookkeeping.
//! - **multi-rate stepping** ([`World::advance`], DESIGN §4): per flight step Δt1, an awake grain
//!   with no contact whose swept disk (R + |v| Δt1 + ½ |g + F/m| Δt1² + `flight_margin` R) cannot
//!   reach any other grain's swept disk or the floor is [`Motion::Free`], and the driver's flight
//!   integrator moves it ([`World::set_free_grain`]); all others are sub-stepped with
//!   Δt1/⌈Δt1/Δt2⌉. Grains in contact sweep (|v| + 2V) Δt1, V the fastest contact-active speed
//!   (a collision can at most double a speed: a light grain hit by a heavy one), sleeping grains
//!   2V Δt1, and the classification is iterated until V is consistent with the set it selects.
//!   A grain therefore cannot tunnel into the bed, whatever Δt1 (`tests/multirate_flight.rs`).
//!
//! The neighbour list is a Verlet list with a skin, rebuilt only when a grain has moved more than
//! half the skin since the last build (LAMMPS's `check yes`) or the set of integrated grains
//! changed; the tangential history lives in arrays aligned with the list and is carried over by
//! row scans (no hash map in the step). The broad phase ([`BroadPhase`]) is a uniform cell grid
//! (default: it rebins only moved grains, so a rebuild costs what the awake grains cost) or
//! `parry2d-f64`'s BVH; a property test checks they find exactly the same pairs across the seam.
//!
//! ## Using it
//!
//! ```
//! use dem::{AdvanceMode, DemConfig, DemParams, DemScene, Grain, World};
//! use glam::DVec2;
//!
//! let scene = DemScene::monodisperse(0.01, 2650.0, 1.25e-4);
//! let params = DemParams::new(&DemConfig::default(), &scene)?;
//! let mut world = World::new(params);
//! world.add_grain(Grain::at_rest(DVec2::new(0.005, 2e-4), 1.25e-4).with_velocity(DVec2::new(0.0, -0.5)))?;
//! // One flight step of 1e-4 s: the grain is near the floor, so it is sub-stepped.
//! let report = world.advance(1e-4, &[], AdvanceMode::MultiRate)?;
//! assert_eq!(report.contact_active, 1);
//! for free in world.free_grains().to_vec() {
//!     // ... the driver integrates drag, gravity and qE for these, then:
//!     let (p, v) = (world.positions()[free as usize], world.velocities()[free as usize]);
//!     world.set_free_grain(free as usize, p, v)?;
//! }
//! let _impacts: Vec<dem::Impact> = world.drain_impacts().collect(); // to the charging model
//! # Ok::<(), dem::DemError>(())
//! ```

pub mod broad_phase;
pub mod config;
pub mod contact;
pub mod error;
pub mod events;
pub mod params;
pub mod report;
pub mod state;
mod stepping;
mod storage;
mod world;

pub use broad_phase::{BroadPhase, BvhBroadPhase, CellGrid, PairQuery, Role};
pub use config::{
    BroadPhaseKind, DemConfig, ElasticPlasticConfig, HertzConfig, NormalLawConfig,
    QUIET_CONTACT_TIMES, QuietTime, RollingConfig, Skin, SleepingConfig,
};
pub use contact::{NormalLaw, RollingLaw, TangentialLaw};
pub use error::{DemError, Partner, StepContext};
pub use events::{ContactEnd, EventLog, Impact, Rest};
pub use params::{
    ACCURACY_STEPS, DemParams, DemScene, MIN_STEPS_PER_CONTACT_FLOOR, NormalLawParams, sphere_mass,
};
pub use report::AdvanceReport;
pub use state::{ContactState, GrainState, ListState, STATE_FORMAT, WorldState};
pub use storage::Motion;
pub use world::{AdvanceMode, Grain, World};
