//! The coupled saltation simulation (DESIGN sections 4, 8 and 9; the draft's section 2.6).
//!
//! [`Simulation`] owns one instance of each physics module and advances them together by flight
//! steps `Δt1`:
//!
//! 1. **forces**: every awake airborne grain gets the drag of the wind at its height (eq. 5; none in
//!    the bed, as the draft says) and the electric force `qE` of the field of the charged grains
//!    (the `force_solver`, layer-averaged by default);
//! 2. **contacts**: the bed model ([`crate::bed_model`]; the DEM bed by default) classifies the
//!    grains (free, or may touch something within `Δt1`) and sub-steps the second kind at `Δt2`
//!    under contacts, gravity and those forces held constant;
//! 3. **flight**: the free grains are integrated over `Δt1` (drag re-evaluated along the path);
//! 4. **the air**: the drag impulse every grain received is taken from the wind column, in the cell
//!    where the grain is (momentum is exchanged exactly), and the column steps;
//! 5. **charge**: every impact of a saltating grain on a bed grain charges it (the `charging`
//!    crate; at first touch, or at the contact's end with `contact_area: Overlap`); a grain that
//!    has lain still in the bed for `bed.rest_time` is neutralized; a bed grain that lifts off
//!    starts fresh.
//!
//! The observables are over the **airborne** grains (DESIGN section 8): lifted off and touching
//! nothing ([`Simulation::is_airborne`]).
//!
//! What crosses between crates is plain data; this module is where one crate's output becomes the
//! next one's input. Sleeping and multi-rate stepping (the DEM's) are what make a run cheap: the
//! cost follows the grains that are actually colliding, not the 20 000 of the bed.

pub mod checkpoint;
pub mod executor;
pub mod observe;
pub mod phases;
pub mod steady;

use std::collections::BTreeMap;

use charging::{ChargeCounters, ChargingModel, GrainCharge};
use efield::{FieldSolver, Sources};
use glam::DVec2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use wind::{BodyForce, WindColumn};

use crate::bed_model::{self, BedModel, BedState, Touched};
use crate::scene::error::IntoSceneError as _;
use crate::scene::{SceneError, SceneParams};
use crate::{CheckpointError, Error, Result, Stage};
use observe::{ProfileAccumulator, Profiles};

/// Everything counted over a run (in `summary.json`; the tests assert them).
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub struct RunCounters {
    /// Flight steps taken.
    pub flight_steps: u64,
    /// Grain-steps integrated: DEM sub-steps of contact-active grains plus one per free grain
    /// per flight step.
    pub particle_steps: u64,
    /// DEM sub-steps taken.
    pub substeps: u64,
    /// Impacts of a saltating grain on a bed grain (each charges the grain).
    pub bed_impacts: u64,
    /// Impacts between two saltating grains (not charged: the model is for bed collisions).
    pub airborne_collisions: u64,
    /// Grains that came to rest (and were neutralized).
    pub rests: u64,
    /// Bed grains that lifted off (ejecta).
    pub lift_offs: u64,
    /// x-momentum the grains received from drag, per unit width [kg m⁻¹ s⁻¹ · s = N s/m].
    pub drag_impulse_grains: f64,
    /// x-momentum taken from the air by the body force, per unit width [N s/m].
    pub drag_impulse_air: f64,
    /// x-impulse of the electric force `qE` on the grains, per unit width [N s/m].
    pub electric_impulse: f64,
    /// x-impulse of the contact forces on the integrated grains (from the DEM), per unit width
    /// [N s/m].
    pub contact_impulse: f64,
    /// x-momentum removed from grains that fell asleep, per unit width [N s/m].
    pub momentum_slept: f64,
    /// x-momentum the far field supplied to the air column, `ρ_a u*² L Δt` summed [N s/m].
    pub far_field_impulse: f64,
    /// x-momentum the air column lost to the bed through its surface stress, summed [N s/m].
    pub surface_impulse: f64,
    /// Largest overlap / (R_i + R_j) met in any contact.
    pub worst_overlap_ratio: f64,
    /// Charge the impacts gave the grains, summed over the 2D grains (C).
    pub charge_from_impacts: f64,
    /// Charge removed from grains that came to rest (neutralized) or were reset at lift-off (C).
    pub charge_neutralized: f64,
    /// Charge that leaked off the grains (`charging.leakage`) (C): the grains' total charge is
    /// `charge_from_impacts − charge_neutralized − charge_leaked` to rounding.
    pub charge_leaked: f64,
    /// Charge moved between airborne grains in their collisions (`modules.airborne_charging`),
    /// Σ |Δq| (C); it changes no total.
    pub charge_exchanged_in_air: f64,
}

/// What an output time measures (one row of `series.csv`, the rows of `profiles.csv`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Output {
    /// Time (s).
    pub t: f64,
    /// Profiles averaged over the interval.
    pub profiles: Profiles,
    /// `E_x` at `(L/2, y_s + h)` for each profile bin centre `h` [V/m].
    pub ex: Vec<f64>,
    /// `E_y` at `(L/2, y_s + h)` for each bin centre [V/m].
    pub ey: Vec<f64>,
    /// The x-averaged `E_y` at each bin centre [V/m] (layer-averaged field).
    pub ey_mean: Vec<f64>,
    /// `E_x` at the output heights `field.heights` [V/m].
    pub ex_heights: Vec<f64>,
    /// `E_y` at the output heights [V/m].
    pub ey_heights: Vec<f64>,
    /// Wind speed at each bin centre [m/s].
    pub wind: Vec<f64>,
    /// Wind at the first output height [m/s].
    pub wind_ref: f64,
    /// `Σq/Σm` of the airborne grains within ±1 bin of each output height `field.heights`
    /// [C/kg] (NaN where none was), what an instrument at that height samples.
    pub q_over_m_heights: Vec<f64>,
    /// Mean airborne mass per flight step in those bins (kg) (weights intervals in averages).
    pub airborne_mass_heights: Vec<f64>,
    /// `Σq/Σm` of the airborne grains in each size class of [`SceneParams::size_class_edges`]
    /// [C/kg] (NaN where none was).
    pub q_over_m_sizes: Vec<f64>,
    /// Mean airborne mass per flight step in each size class (kg).
    pub airborne_mass_sizes: Vec<f64>,
    /// Mean number of grains the DEM integrated per flight step over the interval.
    pub awake: f64,
}

/// The coupled simulation.
pub struct Simulation {
    params: SceneParams,
    /// The bed model (DESIGN section 4b): every grain the run knows lives in it.
    bed: Box<dyn BedModel>,
    /// Charge state per grain.
    charges: Vec<GrainCharge>,
    /// Whether a grain is saltating: it left the bed (or was injected) and has not come to rest.
    saltating: Vec<bool>,
    column: Box<dyn WindColumn>,
    body_force: BodyForce,
    force_solver: Box<dyn FieldSolver>,
    measurement_solver: Box<dyn FieldSolver>,
    profile_solver: efield::LayerAveraged,
    /// Bed surface height y_s (m) (DESIGN section 1), where the wind column and the ground plane sit.
    surface: f64,
    /// Mean grain diameter D̄ of the bed (m).
    mean_diameter: f64,
    /// η / (D̄ L): turns a grain's force into a force per unit area of bed [m⁻²].
    areal_density: f64,
    external: Vec<DVec2>,
    drag: Vec<DVec2>,
    touched: Vec<u32>,
    accumulator: ProfileAccumulator,
    awake_sum: f64,
    time: f64,
    counters: RunCounters,
    charge_counters: ChargeCounters,
    /// Impacts waiting for their contact to end (`contact_area: Overlap`): keyed by the DEM's
    /// pair (lower index, partner), the grain to charge and the impact without its overlap.
    open_contacts: BTreeMap<(usize, usize), (usize, charging::Impact)>,
    /// Collisions of two airborne grains waiting for their contact to end (`contact_area:
    /// Overlap` with `modules.airborne_charging`), keyed by the pair.
    open_collisions: BTreeMap<(usize, usize), charging::Collision>,
    /// Saltating grains the bed reported at rest before they had been still for `bed.rest_time`
    /// (a DEM bed that sleeps sooner), and the time at which they will have been: still charged
    /// until then, neutralized then if they still lie still.
    pending_rests: BTreeMap<usize, f64>,
    /// The impacts charged in the last flight step: the grain and what the model was told.
    charged: Vec<(usize, charging::Impact)>,
    /// The drag impulses of the free grains' flight, to deposit in the air (phase `flight` →
    /// phase `air`): height above the surface, radius, x-impulse.
    flight_impulses: Vec<(f64, f64, f64)>,
    /// Wall time spent in each phase of the step (not saved in checkpoints: a measurement).
    stage_times: phases::StageTimes,
}

/// Everything of a [`Simulation`] that its future depends on, for checkpoints: restoring it with
/// [`Simulation::from_state`] continues the run bit for bit (the solvers and the wind's scheme are
/// rebuilt from the scene; they hold no state between flight steps).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SimulationState {
    /// The bed model.
    pub bed: BedState,
    /// Charge state per grain.
    pub charges: Vec<GrainCharge>,
    /// Saltating flag per grain.
    pub saltating: Vec<bool>,
    /// The wind column.
    pub column: wind::ColumnState,
    /// Bed surface height (m).
    pub surface: f64,
    /// Mean bed grain diameter (m).
    pub mean_diameter: f64,
    /// The open output interval's sums.
    pub accumulator: ProfileAccumulator,
    /// The open interval's sum of integrated grains.
    pub awake_sum: f64,
    /// Simulated time (s).
    pub time: f64,
    /// Counters.
    pub counters: RunCounters,
    /// Charge-model counters.
    pub charge_counters: ChargeCounters,
    /// Impacts waiting for their contact to end (`contact_area: Overlap`).
    pub open_contacts: Vec<((usize, usize), (usize, charging::Impact))>,
    /// Airborne collisions waiting for their contact to end.
    pub open_collisions: Vec<((usize, usize), charging::Collision)>,
    /// Grains at rest waiting out `bed.rest_time`, with the time they will have.
    pub pending_rests: Vec<(usize, f64)>,
}

/// A stream of the scene seed for the injected grains (the bed uses the seed itself).
const INJECTION_STREAM: u64 = 0x5a17_a710_11e0_0001;

impl Simulation {
    /// Builds the simulation on the scene's bed as [`crate::bed::build`] made it: the bed model
    /// (the DEM bed, [`DemBed`](bed_model::DemBed), started as [`bed_model::Start::Run`] says), the wind at its
    /// clean-air profile, the injected grains above the bed.
    pub fn new(params: &SceneParams, report: &crate::bed::BedReport) -> Result<Self> {
        let bed = &report.bed;
        let surface = report.surface;
        let mean_diameter = bed.mean_diameter();
        let mut grains = bed_model::build(params, report, &|_, _| {})?;
        if matches!(
            params.charging.contact(),
            charging::ContactAreaParams::Overlap
        ) && !grains.reports_overlaps()
        {
            // A scene error, though only the bed model knows it: the user fixes the scene.
            return Err(SceneError::invalid(
                "charging.contact_area",
                "Overlap",
                "this bed model measures no contact overlaps; use contact_area: Hertz (the area \
                 from the impact speed and the real moduli)",
            )
            .into());
        }
        let mut rng = ChaCha8Rng::seed_from_u64(params.seed ^ INJECTION_STREAM);
        let init = &params.init;
        let mut placed: Vec<(f64, f64)> = Vec::new();
        for _ in 0..init.count(params.bed.length) {
            let r = 0.5 * params.bed.sizes.sample(&mut rng);
            // All start at the same height: redraw x until the grain clears the others (a domain
            // too short for them all is refused by the scene check).
            let x = loop {
                let x = rng.random_range(0.0..params.bed.length);
                let clear = placed.iter().all(|(xj, rj)| {
                    let mut dx = (x - xj).abs();
                    dx = dx.min(params.bed.length - dx);
                    dx > 1.05 * (r + rj)
                });
                if clear {
                    break x;
                }
            };
            placed.push((x, r));
            let speed = if init.speed_max > init.speed_min {
                rng.random_range(init.speed_min..init.speed_max)
            } else {
                init.speed_min
            };
            let angle = rng.random_range(0.0..init.angle_max).to_radians();
            let v = speed * DVec2::new(angle.cos(), -angle.sin());
            grains.add_grain(DVec2::new(x, surface + init.height), r, v)?;
        }
        let n = grains.len();
        // Every grain the bed model had before the injection is a bed grain (none for a splash
        // bed), every one after it saltates.
        let mut saltating = vec![false; n];
        saltating[n - init.count(params.bed.length)..]
            .iter_mut()
            .for_each(|s| *s = true);
        let model = params.charging.model();
        let charges = vec![model.fresh(); n];

        // The wind's roughness follows the bed's own mean diameter (D̄/30 unless set).
        // Validated against the nominal mean diameter; the bed's own may differ (a scene error all
        // the same, as the user changes `wind` to fix it).
        let wind_params = wind::WindParams::new(&params.scene.wind, mean_diameter)
            .map_err(|e| e.in_section("wind"))?;
        let column = wind::build(&wind_params);
        let body_force = BodyForce::zero(wind_params.cells());
        let force_solver = params.field.force_solver(surface)?;
        let measurement_solver = params.field.measurement_solver(surface)?;
        let profile_solver = params.field.profile_solver(surface)?;
        let bins = (params.output.profile_top() / params.output.bin_height).ceil() as usize;
        Ok(Self {
            params: params.clone(),
            bed: grains,
            charges,
            saltating,
            column,
            body_force,
            force_solver,
            measurement_solver,
            profile_solver,
            surface,
            mean_diameter,
            areal_density: params.lateral_factor / (mean_diameter * params.bed.length),
            external: vec![DVec2::ZERO; n],
            drag: vec![DVec2::ZERO; n],
            touched: Vec::new(),
            accumulator: ProfileAccumulator::new(bins.max(1), params.output.bin_height)
                .with_size_classes(&params.size_class_edges()),
            awake_sum: 0.0,
            time: 0.0,
            counters: RunCounters::default(),
            charge_counters: ChargeCounters::default(),
            open_contacts: BTreeMap::new(),
            open_collisions: BTreeMap::new(),
            pending_rests: BTreeMap::new(),
            charged: Vec::new(),
            flight_impulses: Vec::new(),
            stage_times: phases::StageTimes::default(),
        })
    }

    /// The state to save in a checkpoint (between flight steps).
    pub fn state(&self) -> SimulationState {
        SimulationState {
            bed: self.bed.state(),
            charges: self.charges.clone(),
            saltating: self.saltating.clone(),
            column: self.column.state().clone(),
            surface: self.surface,
            mean_diameter: self.mean_diameter,
            accumulator: self.accumulator.clone(),
            awake_sum: self.awake_sum,
            time: self.time,
            counters: self.counters,
            charge_counters: self.charge_counters,
            open_contacts: self.open_contacts.iter().map(|(k, v)| (*k, *v)).collect(),
            open_collisions: self.open_collisions.iter().map(|(k, v)| (*k, *v)).collect(),
            pending_rests: self.pending_rests.iter().map(|(k, v)| (*k, *v)).collect(),
        }
    }

    /// Restores a saved simulation of the scene `params` (the scene it was saved with).
    pub fn from_state(params: &SceneParams, state: SimulationState) -> Result<Self> {
        let bed = bed_model::restore(params, state.bed)?;
        let n = bed.len();
        if state.charges.len() != n || state.saltating.len() != n {
            return Err(CheckpointError::Inconsistent(format!(
                "the checkpoint is inconsistent: {} grains but {} charge states",
                n,
                state.charges.len()
            ))
            .into());
        }
        let wind_params = wind::WindParams::new(&params.scene.wind, state.mean_diameter)
            .map_err(|e| e.in_section("wind"))?;
        let mut column = wind::build(&wind_params);
        if column.state().grid() != state.column.grid() {
            return Err(CheckpointError::Inconsistent(
                "the checkpoint's wind grid does not match its scene".into(),
            )
            .into());
        }
        *column.state_mut() = state.column;
        let surface = state.surface;
        Ok(Self {
            params: params.clone(),
            bed,
            charges: state.charges,
            saltating: state.saltating,
            body_force: BodyForce::zero(wind_params.cells()),
            column,
            force_solver: params.field.force_solver(surface)?,
            measurement_solver: params.field.measurement_solver(surface)?,
            profile_solver: params.field.profile_solver(surface)?,
            surface,
            mean_diameter: state.mean_diameter,
            areal_density: params.lateral_factor / (state.mean_diameter * params.bed.length),
            external: vec![DVec2::ZERO; n],
            drag: vec![DVec2::ZERO; n],
            touched: Vec::new(),
            accumulator: state.accumulator,
            awake_sum: state.awake_sum,
            time: state.time,
            counters: state.counters,
            charge_counters: state.charge_counters,
            open_contacts: state.open_contacts.into_iter().collect(),
            open_collisions: state.open_collisions.into_iter().collect(),
            pending_rests: state.pending_rests.into_iter().collect(),
            charged: Vec::new(),
            flight_impulses: Vec::new(),
            stage_times: phases::StageTimes::default(),
        })
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The bed surface height y_s (m).
    pub fn surface(&self) -> f64 {
        self.surface
    }

    /// Mean diameter of the bed grains (m).
    pub fn mean_diameter(&self) -> f64 {
        self.mean_diameter
    }

    /// Counters of the run so far.
    pub fn counters(&self) -> &RunCounters {
        &self.counters
    }

    /// Wall time spent in each phase of the flight step so far (this session of the run).
    pub fn stage_times(&self) -> &phases::StageTimes {
        &self.stage_times
    }

    /// Counters of the charge model (clamped probabilities).
    pub fn charge_counters(&self) -> &ChargeCounters {
        &self.charge_counters
    }

    /// The bed model: every grain of the run, the bed's and the airborne ones.
    pub fn bed(&self) -> &dyn BedModel {
        self.bed.as_ref()
    }

    /// The DEM world of a DEM bed (diagnostics, the DEM's own contracts); `None` for another
    /// bed model.
    pub fn dem_world(&self) -> Option<&dem::World> {
        self.bed.dem_world()
    }

    /// Charge of each grain (C).
    pub fn charges(&self) -> impl Iterator<Item = f64> + '_ {
        self.charges.iter().map(|c| c.charge)
    }

    /// Whether grain `i` is airborne (DESIGN section 8): it has lifted off (saltating, or ejected
    /// and not yet at rest) and touches nothing. A bed grain is never airborne, whatever its
    /// height: a surface grain that never woke has no contact count, and an awake one loses its
    /// contacts for a moment under a rain of impacts; counting those once diluted q/m with
    /// neutral, resting grains.
    pub fn is_airborne(&self, i: usize) -> bool {
        self.saltating[i] && self.bed.contact_counts()[i] == 0
    }

    /// The wind column.
    pub fn column(&self) -> &dyn WindColumn {
        self.column.as_ref()
    }

    /// Indices and line charge densities of the charged saltating grains (the field's sources).
    fn charged_grains(&self) -> (Vec<DVec2>, Vec<f64>, Vec<f64>, Vec<u32>) {
        let lambda_per_charge = self.params.lateral_factor / self.mean_diameter;
        let (mut pos, mut lambda, mut radius, mut index) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for (i, c) in self.charges.iter().enumerate() {
            if c.charge != 0.0 {
                pos.push(self.bed.positions()[i]);
                lambda.push(lambda_per_charge * c.charge);
                radius.push(self.bed.radii()[i]);
                index.push(i as u32);
            }
        }
        (pos, lambda, radius, index)
    }

    /// Drag on grain `i` at position `x` with velocity `v` (N) (zero without wind).
    fn drag_force(&self, i: usize, x: DVec2, v: DVec2) -> DVec2 {
        if !self.params.modules.wind {
            return DVec2::ZERO;
        }
        let u = self.column.wind_at(x.y - self.surface);
        let w = &self.params.scene.wind;
        self.params.flight.drag_law.force(
            self.bed.radii()[i],
            DVec2::new(u, 0.0) - v,
            w.air_density,
            w.viscosity,
        )
    }

    /// Applies the DEM's events to the charge states.
    ///
    /// With the Hertz contact area (the default) an impact is charged when it begins: the area
    /// follows from the approach speed. With `contact_area: Overlap` it is charged when it ends,
    /// with the largest overlap the DEM measured; until then it waits in `open_contacts` (saved in
    /// checkpoints, since a contact can outlast a flight step). Begins and ends are taken in time
    /// order, so a pair that touches twice within one flight step is charged twice.
    fn charge_impacts(&mut self) -> Result<()> {
        let charging_on = self.params.modules.charging;
        let at_end = matches!(
            self.params.charging.contact(),
            charging::ContactAreaParams::Overlap
        );
        let model = self.params.charging.model();
        self.charged.clear();
        let events = self.bed.drain_events();
        let (impacts, ends) = (&events.begins, &events.ends);
        let (mut a, mut b) = (0, 0);
        while a < impacts.len() || b < ends.len() {
            // A pair cannot begin and end in the same sub-step, so ties need no rule.
            let begin_next =
                b == ends.len() || (a < impacts.len() && impacts[a].time <= ends[b].time);
            if begin_next {
                let impact = impacts[a];
                a += 1;
                let i = impact.grain;
                // The grain to charge, and the pair whose end charges it with `contact_area:
                // Overlap` (none for a bed that is not integrated: it reports no ends, and is
                // refused with Overlap, so its contacts are charged at their begin).
                let (grain, pair) = match impact.partner {
                    // The saltating grain is charged; the bed grain is fresh (P_D(0)) by the model.
                    Touched::Grain(j) => match (self.saltating[i], self.saltating[j]) {
                        (true, false) => (i, Some((i, j))),
                        (false, true) => (j, Some((i, j))),
                        (true, true) => {
                            self.counters.airborne_collisions += 1;
                            if charging_on
                                && self.params.modules.airborne_charging
                                && self.params.charging.charges_at(impact.normal_speed)
                            {
                                let col = charging::Collision {
                                    normal_speed: impact.normal_speed,
                                    r_eff: impact.r_eff,
                                    m_eff: impact.m_eff,
                                    radius_a: self.bed.radii()[i],
                                    radius_b: self.bed.radii()[j],
                                    max_overlap: 0.0,
                                };
                                if at_end {
                                    self.open_collisions.insert((i, j), col);
                                } else {
                                    self.collide(i, j, &col, &model)?;
                                }
                            }
                            continue;
                        }
                        (false, false) => continue,
                    },
                    // A grain of a bed that is not integrated (a splash bed's) is a bed grain.
                    Touched::Bed if self.saltating[i] => (i, None),
                    Touched::Bed | Touched::Floor => continue,
                };
                self.counters.bed_impacts += 1;
                // Below `charging.min_approach_speed` a touch is not a charging collision.
                if !charging_on || !self.params.charging.charges_at(impact.normal_speed) {
                    continue;
                }
                let hit = charging::Impact {
                    normal_speed: impact.normal_speed,
                    r_eff: impact.r_eff,
                    m_eff: impact.m_eff,
                    radius: self.bed.radii()[grain],
                    max_overlap: 0.0,
                };
                match pair {
                    Some(pair) if at_end => {
                        self.open_contacts.insert(pair, (grain, hit));
                    }
                    _ => self.charge(grain, &hit, &model)?,
                }
            } else {
                let end = ends[b];
                b += 1;
                let Touched::Grain(j) = end.partner else {
                    continue;
                };
                if let Some(col) = self.open_collisions.remove(&(end.grain, j)) {
                    // Both still in the air (a grain that came to rest is a bed grain again).
                    if self.saltating[end.grain] && self.saltating[j] {
                        self.collide(end.grain, j, &col.with_max_overlap(end.max_overlap), &model)?;
                    }
                    continue;
                }
                let Some((grain, hit)) = self.open_contacts.remove(&(end.grain, j)) else {
                    continue;
                };
                // A grain that came to rest during the contact is part of the bed again.
                if self.saltating[grain] {
                    self.charge(grain, &hit.with_max_overlap(end.max_overlap), &model)?;
                }
            }
        }
        // Rests: a saltating grain that has lain still for `bed.rest_time` is a bed grain again.
        // A bed that reports a rest sooner (a DEM bed whose sleeping time is shorter) leaves the
        // grain waiting, charged, until it has; a touch that moves it in between restarts its
        // quiescence clock, and the bed reports it again when it is still again.
        let rest_time = self.params.bed_model.rest_time;
        let dt1 = self.params.flight.dt;
        let now = self.time + dt1;
        let delay = self.bed.rest_delay();
        for &i in &events.rests {
            if !self.saltating[i] {
                continue;
            }
            match delay {
                // Still for `delay` at most a flight step ago.
                Some(delay) if delay < rest_time * (1.0 - 1e-12) => {
                    self.pending_rests.insert(i, now - delay + rest_time);
                }
                _ => self.neutralize(i, &model),
            }
        }
        let due: Vec<usize> = self
            .pending_rests
            .extract_if(.., |_, at| *at <= now + 1e-9 * dt1)
            .map(|(i, _)| i)
            .collect();
        for i in due {
            // Still since then: asleep, or awake with its clock running the whole time (the
            // clock is summed in single precision: a flight step of slack).
            let still = self.bed.is_asleep(i) || self.bed.quiet_time(i) >= rest_time - dt1;
            if self.saltating[i] && still {
                self.neutralize(i, &model);
            }
        }
        // Lift-off: a bed grain whose bottom has cleared the surface with no contact saltates,
        // with the fresh surface of a bed grain. Every awake grain is tested, not only the free
        // ones of the multi-rate classifier: brute force has no free grains, and a grain just
        // above the surface but near another is in the air all the same.
        for i in 0..self.bed.len() {
            if !self.saltating[i]
                && !self.bed.is_asleep(i)
                && self.bed.contact_counts()[i] == 0
                && self.bed.positions()[i].y - self.bed.radii()[i] > self.surface
            {
                self.saltating[i] = true;
                // A bed grain carries no charge (a rest neutralizes it): nothing to book.
                self.charges[i] = model.fresh();
                self.counters.lift_offs += 1;
            }
        }
        Ok(())
    }

    /// Grain `i` came to rest: it is a bed grain again, neutralized (`charging`'s rest).
    fn neutralize(&mut self, i: usize, model: &charging::SelectedModel) {
        self.saltating[i] = false;
        self.counters.charge_neutralized += self.charges[i].charge;
        model.rest(&mut self.charges[i]);
        self.counters.rests += 1;
        // Its open contacts will not charge it: it is a bed grain now.
        self.open_contacts.retain(|_, (g, _)| *g != i);
        self.open_collisions.retain(|(a, b), _| *a != i && *b != i);
    }

    /// Grows the per-grain state to the bed model's grains: a splash bed adds a grain for an
    /// ejectum when no resting slot is free (a bed grain: not saltating, fresh, no force yet).
    fn grow_to_bed(&mut self) {
        let n = self.bed.len();
        if n > self.charges.len() {
            let fresh = self.params.charging.model().fresh();
            self.charges.resize(n, fresh);
            self.saltating.resize(n, false);
            self.external.resize(n, DVec2::ZERO);
            self.drag.resize(n, DVec2::ZERO);
        }
    }

    /// Charges `grain` for one impact `hit`.
    fn charge(
        &mut self,
        grain: usize,
        hit: &charging::Impact,
        model: &charging::SelectedModel,
    ) -> Result<()> {
        let dq = model
            .impact(&mut self.charges[grain], hit, &mut self.charge_counters)
            .map_err(|e| Error::Charging(e.into()).stopped(Stage::Impact { grain }, self.time))?;
        self.counters.charge_from_impacts += dq;
        self.charged.push((grain, *hit));
        Ok(())
    }

    /// Charges the collision `col` of airborne grains `a < b` (the DEM's order): equal and
    /// opposite charges.
    fn collide(
        &mut self,
        a: usize,
        b: usize,
        col: &charging::Collision,
        model: &charging::SelectedModel,
    ) -> Result<()> {
        let (low, high) = self.charges.split_at_mut(b);
        let dq = model
            .collide(&mut low[a], &mut high[0], col, &mut self.charge_counters)
            .map_err(|e| Error::Charging(e.into()).stopped(Stage::Collision { a, b }, self.time))?;
        self.counters.charge_exchanged_in_air += dq.abs();
        Ok(())
    }

    /// The impacts charged in the last flight step, in the order they were charged: the grain
    /// and the impact as the charging model saw it (with the DEM's maximum overlap for
    /// `contact_area: Overlap`).
    pub fn charged_impacts(&self) -> &[(usize, charging::Impact)] {
        &self.charged
    }

    /// Measures at an output time: the interval's profiles, the field and the wind now. Resets the
    /// interval's sums.
    pub fn output(&mut self) -> Result<Output> {
        let p = &self.params;
        let profiles =
            self.accumulator
                .profiles(p.lateral_factor, self.mean_diameter, p.bed.length);
        let awake = self.awake_sum / self.accumulator.samples().max(1) as f64;
        let st = &self.stage_times;
        tracing::debug!(
            t = self.time,
            forces = st.forces,
            contacts = st.contacts,
            flight = st.flight,
            air = st.air,
            charge = st.charge,
            observe = st.observe,
            "wall time of the step's phases so far [s]"
        );
        let (q_over_m_heights, airborne_mass_heights) = self
            .accumulator
            .q_over_m_near(p.field.heights())
            .into_iter()
            .unzip();
        let (q_over_m_sizes, airborne_mass_sizes) =
            self.accumulator.q_over_m_by_size().into_iter().unzip();
        self.accumulator.reset();
        self.awake_sum = 0.0;
        let heights = &profiles.heights;
        let nb = heights.len();
        let (mut ex, mut ey, mut ey_mean) = (vec![0.0; nb], vec![0.0; nb], vec![0.0; nb]);
        let field_heights = p.field.heights().to_vec();
        let (mut ex_h, mut ey_h) = (
            vec![0.0; field_heights.len()],
            vec![0.0; field_heights.len()],
        );
        if p.modules.field {
            let (pos, lambda, radius, _) = self.charged_grains();
            if !pos.is_empty() {
                let sources = Sources::new(&pos, &lambda, &radius)?;
                let x = 0.5 * p.bed.length;
                let abs: Vec<f64> = heights.iter().map(|h| self.surface + h).collect();
                let mut e = vec![DVec2::ZERO; nb];
                self.measurement_solver
                    .field_on_column(&sources, x, &abs, &mut e)?;
                for k in 0..nb {
                    (ex[k], ey[k]) = (e[k].x, e[k].y);
                }
                let targets: Vec<DVec2> = abs.iter().map(|y| DVec2::new(x, *y)).collect();
                self.profile_solver.field_at(&sources, &targets, &mut e)?;
                for k in 0..nb {
                    ey_mean[k] = e[k].y;
                }
                let abs_h: Vec<f64> = field_heights.iter().map(|h| self.surface + h).collect();
                let mut eh = vec![DVec2::ZERO; abs_h.len()];
                self.measurement_solver
                    .field_on_column(&sources, x, &abs_h, &mut eh)?;
                for k in 0..abs_h.len() {
                    (ex_h[k], ey_h[k]) = (eh[k].x, eh[k].y);
                }
            }
        }
        let wind: Vec<f64> = heights.iter().map(|h| self.column.wind_at(*h)).collect();
        let wind_ref = self.column.wind_at(field_heights[0]);
        Ok(Output {
            t: self.time,
            profiles,
            ex,
            ey,
            ey_mean,
            ex_heights: ex_h,
            ey_heights: ey_h,
            wind,
            wind_ref,
            q_over_m_heights,
            airborne_mass_heights,
            q_over_m_sizes,
            airborne_mass_sizes,
            awake,
        })
    }

    /// Per-grain state for a snapshot: `(position, radius, velocity, charge, airborne)`.
    pub fn particles(&self) -> impl Iterator<Item = (DVec2, f64, DVec2, f64, bool)> + '_ {
        (0..self.bed.len()).map(|i| {
            (
                self.bed.positions()[i],
                self.bed.radii()[i],
                self.bed.velocities()[i],
                self.charges[i].charge,
                self.is_airborne(i),
            )
        })
    }

    /// Number of airborne grains now.
    pub fn airborne_now(&self) -> usize {
        (0..self.bed.len()).filter(|&i| self.is_airborne(i)).count()
    }

    /// Checks the invariants a run must keep (DESIGN section 11): every position finite and in the
    /// domain. Called at output times.
    pub fn check_invariants(&self) -> Result<()> {
        for (i, x) in self.bed.positions().iter().enumerate() {
            if !x.is_finite() || x.x < 0.0 || x.x >= self.params.bed.length || x.y < 0.0 {
                return Err(Error::LeftDomain {
                    grain: i,
                    t: self.time,
                    position: *x,
                });
            }
        }
        Ok(())
    }
}
