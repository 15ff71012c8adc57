//! The flight step Δt1 in its phases (the module docs of [`super`] list them): each a method of
//! [`Simulation`], under its own `tracing` span (`RUST_LOG=aeolian=trace` or a span-aware
//! subscriber shows them), its wall time summed in [`StageTimes`] (in `summary.json` as
//! `stage_wall_s`, and logged at debug level at each output time), so that where a step's time
//! goes is measured, not guessed.
//!
//! Order matters for the results, bit for bit: the body force is deposited in the order the
//! grains' impulses are known (the contact-stepped grains, then the free ones), the column steps
//! after both, and the charge sees the events of the contacts phase.

use std::time::Instant;

use efield::Sources;
use glam::DVec2;
use serde::Serialize;

use super::Simulation;
use super::observe::Sample;
use crate::bed_model::Stepping;
use crate::flight::FlightIntegrator;
use crate::{Error, Result, Stage};

/// Wall time spent in each phase of the flight steps so far (s).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct StageTimes {
    /// Drag and the field's force `qE` on the grains in the air.
    pub forces: f64,
    /// The bed model's step of the grains that may touch something (the DEM's sub-steps).
    pub contacts: f64,
    /// The free grains' flight.
    pub flight: f64,
    /// The air: the grains' drag taken from the column, and its step.
    pub air: f64,
    /// Charging at impacts, rests and lift-offs.
    pub charge: f64,
    /// The observables' samples.
    pub observe: f64,
}

impl StageTimes {
    /// The sum over the phases (s).
    pub fn total(&self) -> f64 {
        self.forces + self.contacts + self.flight + self.air + self.charge + self.observe
    }
}

/// Runs `phase` under a trace span named `name` and adds its wall time to `slot`.
macro_rules! timed {
    ($self:ident, $slot:ident, $name:literal, $body:expr) => {{
        let _span = tracing::trace_span!($name).entered();
        let start = Instant::now();
        let out = $body;
        $self.stage_times.$slot += start.elapsed().as_secs_f64();
        out
    }};
}

impl Simulation {
    /// One flight step Δt1.
    pub fn step(&mut self) -> Result<()> {
        let electric_impulse = timed!(self, forces, "forces", self.forces()?);
        timed!(self, contacts, "contacts", self.contacts(electric_impulse)?);
        timed!(self, flight, "flight", self.flight()?);
        timed!(self, air, "air", self.air()?);
        timed!(self, charge, "charge", {
            self.charge_impacts()?;
            self.leak()?;
            self.counters.flight_steps += 1;
            // Time as a multiple of the step, not a running sum: output times stay exact
            // multiples.
            self.time = self.counters.flight_steps as f64 * self.params.flight.dt;
        });
        timed!(self, observe, "observe", self.observe());
        Ok(())
    }

    /// Phase 1, forces on the awake grains in the air: drag (none in the bed) and `qE`. Returns
    /// the x-impulse of `qE` over the step (for the momentum ledger).
    fn forces(&mut self) -> Result<f64> {
        let dt1 = self.params.flight.dt;
        let n = self.bed.len();
        for &i in &self.touched {
            self.external[i as usize] = DVec2::ZERO;
            self.drag[i as usize] = DVec2::ZERO;
        }
        self.touched.clear();
        let mut electric = vec![DVec2::ZERO; 0];
        let mut electric_index = Vec::new();
        if self.params.modules.electric_force {
            let (pos, lambda, radius, index) = self.charged_grains();
            if !pos.is_empty() {
                let sources = Sources::new(&pos, &lambda, &radius)?;
                electric = vec![DVec2::ZERO; pos.len()];
                self.force_solver
                    .field_on_sources(&sources, &mut electric)?;
                electric_index = index;
            }
        }
        let mut electric_impulse = 0.0;
        for (k, &i) in electric_index.iter().enumerate() {
            let i = i as usize;
            if self.bed.contact_counts()[i] == 0 {
                let qe = self.charges[i].charge * electric[k];
                self.external[i] += qe;
                electric_impulse += qe.x * dt1;
                self.touched.push(i as u32);
            }
        }
        if self.params.modules.wind {
            for i in 0..n {
                if self.bed.is_asleep(i) || self.bed.contact_counts()[i] > 0 {
                    continue;
                }
                let f = self.drag_force(i, self.bed.positions()[i], self.bed.velocities()[i]);
                self.drag[i] = f;
                self.external[i] += f;
                self.touched.push(i as u32);
            }
        }
        // A charged grain in the air has both forces: one entry each, so keep one (the drag
        // impulse is deposited once per entry; it was once taken from the air twice).
        self.touched.sort_unstable();
        self.touched.dedup();
        Ok(electric_impulse)
    }

    /// Phase 2, contacts: the bed model sub-steps what may touch something, under the forces of
    /// phase 1 held constant.
    fn contacts(&mut self, electric_impulse: f64) -> Result<()> {
        let dt1 = self.params.flight.dt;
        let stepping = if self.params.modules.multirate {
            Stepping::MultiRate
        } else {
            Stepping::BruteForce
        };
        let report = self
            .bed
            .advance(dt1, &self.external, stepping)
            .map_err(|e| e.stopped(Stage::Bed, self.time))?;
        self.grow_to_bed();
        self.counters.substeps += u64::from(report.substeps);
        let per_width = self.areal_density * self.params.bed.length;
        self.counters.electric_impulse += electric_impulse * per_width;
        self.counters.contact_impulse += report.contact_impulse.x * per_width;
        self.counters.momentum_slept += report.momentum_slept.x * per_width;
        self.counters.particle_steps += report.particle_steps;
        self.counters.worst_overlap_ratio = self
            .counters
            .worst_overlap_ratio
            .max(report.worst_overlap_ratio);
        self.awake_sum += report.moved as f64;
        Ok(())
    }

    /// Phase 3, flight: the free grains are integrated over Δt1 with the drag re-evaluated along
    /// the path, gravity and `qE` held; their drag impulse (the velocity change less gravity and
    /// `qE`) waits for phase 4.
    fn flight(&mut self) -> Result<()> {
        let dt1 = self.params.flight.dt;
        let free: Vec<u32> = self.bed.free_grains().to_vec();
        let gravity = self.params.dem.gravity();
        let integrator: FlightIntegrator = self.params.flight.integrator;
        self.flight_impulses.clear();
        for &i in &free {
            let i = i as usize;
            let (x0, v0) = (self.bed.positions()[i], self.bed.velocities()[i]);
            let m = self.bed.masses()[i];
            let qe = self.external[i] - self.drag[i];
            let (x1, v1) = integrator.step(x0, v0, dt1, |x, v| {
                gravity + (self.drag_force(i, x, v) + qe) / m
            });
            let impulse = m * (v1 - v0) - dt1 * (m * gravity + qe);
            if self.params.modules.wind && impulse.x != 0.0 {
                self.flight_impulses
                    .push((x0.y - self.surface, self.bed.radii()[i], impulse.x));
            }
            self.bed.set_free_grain(i, x1, v1)?;
        }
        self.counters.particle_steps += free.len() as u64;
        Ok(())
    }

    /// Phase 4, the air: it loses what the grains gained (the held drag of the contact-stepped
    /// grains, the flight impulse of the free ones), in the cells where they are, and steps.
    fn air(&mut self) -> Result<()> {
        let dt1 = self.params.flight.dt;
        self.body_force.clear();
        let grid = self.column.grid().clone();
        let mut impulse_grains = 0.0;
        for &i in &self.touched {
            let i = i as usize;
            if self.bed.was_stepped(i) && self.drag[i].x != 0.0 {
                let fx = self.drag[i].x;
                impulse_grains += fx * dt1;
                let h = self.bed.positions()[i].y - self.surface;
                self.body_force.deposit_sphere(
                    &grid,
                    h,
                    self.bed.radii()[i],
                    fx * self.areal_density,
                )?;
            }
        }
        for &(h, radius, impulse) in &self.flight_impulses {
            impulse_grains += impulse;
            self.body_force
                .deposit_sphere(&grid, h, radius, impulse / dt1 * self.areal_density)?;
        }
        if self.params.modules.wind {
            let length = self.params.bed.length;
            self.counters.drag_impulse_grains += impulse_grains * self.areal_density * length;
            self.counters.drag_impulse_air += self.body_force.total() * dt1 * length;
            let step = self
                .column
                .step(dt1, &self.body_force)
                .map_err(|e| Error::from(e).stopped(Stage::Wind, self.time))?;
            let rho_u2 = self.column.state().air_density() * self.column.state().u_star().powi(2);
            self.counters.far_field_impulse += rho_u2 * dt1 * length;
            self.counters.surface_impulse += step.surface_stress * dt1 * length;
        }
        Ok(())
    }

    /// Phase 5, charge, its second part: with `charging.leakage`, every charged grain's charge
    /// relaxes toward zero over the step (exactly, `q e^{−Δt/τ}`), and what leaves is counted.
    /// Nothing is done without leakage (the default), so that a run without it is unchanged.
    fn leak(&mut self) -> Result<()> {
        let leakage = self.params.charging.leakage();
        if matches!(leakage, charging::Leakage::None) {
            return Ok(());
        }
        let dt1 = self.params.flight.dt;
        let mut leaked = 0.0;
        for (i, c) in self.charges.iter_mut().enumerate() {
            if c.charge != 0.0 {
                leaked += leakage.relax(c, dt1).map_err(|e| {
                    Error::Charging(e.into()).stopped(Stage::Leakage { grain: i }, self.time)
                })?;
            }
        }
        self.counters.charge_leaked += leaked;
        Ok(())
    }

    /// Phase 6, observe: one sample of the airborne grains for the output interval's profiles.
    fn observe(&mut self) {
        let surface = self.surface;
        let samples: Vec<Sample> = (0..self.bed.len())
            .filter(|&i| self.is_airborne(i))
            .map(|i| {
                let (x, v) = (self.bed.positions()[i], self.bed.velocities()[i]);
                Sample {
                    height: x.y - surface,
                    mass: self.bed.masses()[i],
                    vx: v.x,
                    vy: v.y,
                    charge: self.charges[i].charge,
                    diameter: 2.0 * self.bed.radii()[i],
                }
            })
            .collect();
        self.accumulator.add(samples);
    }
}
