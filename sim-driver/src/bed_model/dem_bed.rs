//! [`DemBed`]: the bed of DESIGN sections 2–3, every grain integrated by the `dem` crate's
//! contact mechanics, with sleeping and multi-rate stepping. The one place that builds a
//! [`dem::World`] from a scene's bed.

use dem::{AdvanceMode, Grain, Motion, Partner, World};
use glam::DVec2;

use super::{
    BedAdvance, BedEvents, BedModel, BedState, ContactBegin, ContactEnd, Stepping, Touched,
};
use crate::bed::BedReport;
use crate::scene::SceneParams;
use crate::{CheckpointError, Error, Result};

/// How the bed's grains start.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Start {
    /// As the coupled run starts them: a generated bed asleep (an AFT-MEP bed is at rest, each
    /// grain on two supports); an imported bed (`domain.bed_from`) with the file's densities, and,
    /// with `dem.sleeping.enabled = false`, awake with the file's velocities and spins (a bed put
    /// to sleep would make a brute-force benchmark like `scenes/bench-bed10k.ron` measure
    /// nothing; with sleeping on it starts asleep like a generated bed, a settled bed's µm/s
    /// being below any sleep threshold). Grains below `domain.active_depth` never wake.
    Run,
    /// Every grain awake, with an imported bed's densities, velocities and spins: a bed about to
    /// be settled under gravity (`aeolian splash`).
    Settle,
}

/// The DEM bed.
pub struct DemBed {
    world: World,
}

fn touched(p: Partner) -> Touched {
    match p {
        Partner::Grain(j) => Touched::Grain(j),
        Partner::Wall => Touched::Floor,
    }
}

impl DemBed {
    /// The bed of `report` (as [`crate::bed::build`] made it) in a DEM world of the scene's
    /// contact laws; the never-wake depth is measured from the report's surface height y_s.
    pub fn new(params: &SceneParams, report: &BedReport, start: Start) -> Result<Self> {
        let bed = &report.bed;
        let mut world = World::new(params.dem.clone());
        world
            .add_grains(
                bed.centers
                    .iter()
                    .zip(&bed.radii)
                    .map(|(c, r)| Grain::at_rest(*c, *r)),
            )
            .map_err(Error::BedDoesNotFit)?;
        let sleeping = params.dem.config().sleeping.enabled;
        if start == Start::Run {
            for i in 0..world.len() {
                world.put_to_sleep(i);
            }
            world.set_never_wake_below(Some(report.surface - params.scene.domain.active_depth));
        }
        if let Some(imported) = &report.imported {
            let n = bed.len();
            for i in 0..n {
                world
                    .set_grain_size(i, bed.radii[i], Some(imported.densities[i]))
                    .map_err(|source| Error::ImportedGrain {
                        grain: i,
                        file: imported.source.clone(),
                        source,
                    })?;
            }
            if start == Start::Settle || !sleeping {
                for i in 0..n {
                    world.wake(i);
                }
                world.velocities_mut()[..n].copy_from_slice(&imported.velocities);
                world.angular_velocities_mut()[..n].copy_from_slice(&imported.spins);
            }
        }
        Ok(Self { world })
    }

    /// A saved DEM bed of the scene `params`.
    pub fn from_state(params: &SceneParams, state: dem::WorldState) -> Result<Self> {
        let world = World::from_state(params.dem.clone(), state).map_err(CheckpointError::Dem)?;
        Ok(Self { world })
    }

    /// The DEM world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The DEM world, mutably (settling, splash experiments).
    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }
}

impl BedModel for DemBed {
    fn len(&self) -> usize {
        self.world.len()
    }

    fn positions(&self) -> &[DVec2] {
        self.world.positions()
    }

    fn velocities(&self) -> &[DVec2] {
        self.world.velocities()
    }

    fn radii(&self) -> &[f64] {
        self.world.radii()
    }

    fn masses(&self) -> &[f64] {
        self.world.masses()
    }

    fn spins(&self) -> &[f64] {
        self.world.angular_velocities()
    }

    fn contact_counts(&self) -> &[u32] {
        self.world.contact_counts()
    }

    fn is_asleep(&self, i: usize) -> bool {
        self.world.is_asleep(i)
    }

    fn rest_delay(&self) -> Option<f64> {
        Some(self.world.params().quiet_time())
    }

    fn quiet_time(&self, i: usize) -> f64 {
        self.world.quiet_time(i)
    }

    fn add_grain(&mut self, position: DVec2, radius: f64, velocity: DVec2) -> Result<usize> {
        Ok(self
            .world
            .add_grain(Grain::at_rest(position, radius).with_velocity(velocity))?)
    }

    fn advance(&mut self, dt1: f64, external: &[DVec2], stepping: Stepping) -> Result<BedAdvance> {
        let mode = match stepping {
            Stepping::MultiRate => AdvanceMode::MultiRate,
            Stepping::BruteForce => AdvanceMode::BruteForce,
        };
        let r = self.world.advance(dt1, external, mode)?;
        Ok(BedAdvance {
            substeps: r.substeps,
            particle_steps: r.particle_steps,
            worst_overlap_ratio: r.worst_overlap_ratio,
            moved: r.contact_active + r.free,
            contact_impulse: r.contact_impulse,
            momentum_slept: r.momentum_slept,
        })
    }

    fn was_stepped(&self, i: usize) -> bool {
        self.world.motions()[i] == Motion::Contact
    }

    fn free_grains(&self) -> &[u32] {
        self.world.free_grains()
    }

    fn set_free_grain(&mut self, i: usize, position: DVec2, velocity: DVec2) -> Result<()> {
        Ok(self.world.set_free_grain(i, position, velocity)?)
    }

    fn drain_events(&mut self) -> BedEvents {
        let begins = self
            .world
            .drain_impacts()
            .map(|e| ContactBegin {
                grain: e.grain,
                partner: touched(e.partner),
                normal_speed: e.normal_speed,
                r_eff: e.r_eff,
                m_eff: e.m_eff,
                time: e.time,
            })
            .collect();
        let ends = self
            .world
            .drain_contact_ends()
            .map(|e| ContactEnd {
                grain: e.grain,
                partner: touched(e.partner),
                max_overlap: e.max_overlap,
                time: e.time,
            })
            .collect();
        let rests = self.world.drain_rests().map(|r| r.grain).collect();
        BedEvents {
            begins,
            ends,
            rests,
        }
    }

    fn reports_overlaps(&self) -> bool {
        true
    }

    fn state(&self) -> BedState {
        BedState::Dem(self.world.state())
    }

    fn dem_world(&self) -> Option<&World> {
        Some(&self.world)
    }
}
