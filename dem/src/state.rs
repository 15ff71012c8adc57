//! Saving and restoring a world exactly ([`WorldState`]): what `aeolian run --resume` needs.
//!
//! A [`WorldState`] holds everything that determines the future of a [`World`]: every grain's
//! kinematics, the forces of its last evaluation (velocity Verlet starts a step from them), its
//! rest, sleep and contact bookkeeping, the tangential and rolling histories of every touching
//! contact (with the grains and with the floor), the neighbour list as it was last built, the time and step
//! counters and the events not yet drained. [`World::from_state`] builds a world that continues
//! **bit-identically** (same positions, velocities and events after any number of further steps
//! or advances, any thread count).
//!
//! Why the neighbour list is part of the state: a step sums each grain's contact forces in the
//! order of the list (the working set sorted by cell at the build, cut into fixed chunks).
//! Floating-point addition is not associative, so a list built at another moment would change the
//! last bits of the forces, and a chaotic granular flow amplifies them within a few thousand
//! steps. The list is a pure function of the grains' reference positions (where each was last
//! searched, its "build position") and of which grains were
//! integrated and asleep, so the state saves those (the build positions of the integrated grains)
//! and the restored world builds its list again from them: the same pairs, pass order and chunks.
//! (The alternative, summing every grain's forces in a canonical order, would give up the chunked,
//! branch-predictable pair pass that makes a step fast.) The contact states are keyed by pair
//! identity, so they land in the right slots whatever the order; pairs not touching carry no
//! state (a released contact equals a fresh one).
//!
//! The state is plain data with serde derives (JSON, RON, bincode, ...). Non-finite sentinels are
//! written as `Option`s, so JSON round trips are exact (serde_json writes the shortest decimal
//! that reads back to the same `f64`). The rolling histories (rolling resistance, `dem.rolling`)
//! are `#[serde(default)]`: a self-describing state written before they existed reads back with
//! zero rolling springs, which is what it had. A binary, non-self-describing encoding (postcard)
//! of an older state does not read: its container must version its layout.
//!
//! Restoring assumes the same [`DemParams`] (the laws' per-contact constants are recomputed from
//! them and the grains' radii and masses) and the same calls afterwards: a restored world that is
//! then edited differently (e.g. [`World::positions_mut`]) diverges, as the original would.

use crate::error::DemError;
use crate::events::EventLog;
use crate::params::{DemParams, sphere_mass};
use crate::stepping::StepperState;
use crate::storage::Motion;
use crate::world::World;
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// Version of the [`WorldState`] layout; [`World::from_state`] refuses any other.
pub const STATE_FORMAT: u32 = 1;

/// One grain of a saved world.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GrainState {
    /// Centre (m), x in [0, L).
    pub position: DVec2,
    /// Velocity (m/s).
    pub velocity: DVec2,
    /// Angular velocity about z (rad/s).
    pub angular_velocity: f64,
    /// Rotation angle (rad).
    pub rotation: f64,
    /// Radius (m).
    pub radius: f64,
    /// Mass (kg) (kept rather than the density: it is what the step uses, bit for bit).
    pub mass: f64,
    /// Rotation blocked ([`World::set_rotation_locked`]).
    pub rotation_locked: bool,
    /// Total contact force of the last evaluation (N).
    pub contact_force: DVec2,
    /// Total contact torque of the last evaluation (N m).
    pub contact_torque: f64,
    /// Tangential history of the floor contact (m) (zero when not on the floor).
    pub wall_history: DVec2,
    /// Rolling spring torque of the floor contact (N m) (zero when not on the floor or without
    /// rolling resistance).
    #[serde(default)]
    pub wall_rolling: f64,
    /// Largest overlap of the current floor contact (m); `None` when not on the floor.
    pub wall_overlap: Option<f64>,
    /// How long the grain has been quiescent in contact (s).
    pub quiet_time: f64,
    /// Contacts at the last evaluation.
    pub contacts: u32,
    /// Asleep.
    pub asleep: bool,
    /// Came to rest (its rest event was reported).
    pub at_rest: bool,
    /// How it took part in the last advance.
    pub motion: Motion,
}

/// A touching grain–grain contact of a saved world.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactState {
    /// The lower grain index.
    pub a: u32,
    /// The higher grain index.
    pub b: u32,
    /// Largest overlap of the contact so far (m).
    pub max_overlap: f64,
    /// Accumulated tangential displacement of `a` relative to `b` (m).
    pub history: DVec2,
    /// Rolling spring torque on `a` (N m; `b` feels its opposite) (zero without rolling
    /// resistance).
    #[serde(default)]
    pub rolling: f64,
}

/// The neighbour list of a saved world as it was last built.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ListState {
    /// The grains integrated at the build (ascending).
    pub integrated: Vec<u32>,
    /// Their positions at the build (m), aligned with `integrated`.
    pub build_positions: Vec<DVec2>,
}

/// Everything that determines the future of a [`World`] (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldState {
    /// Layout version, [`STATE_FORMAT`].
    pub format: u32,
    /// Simulated time (s).
    pub time: f64,
    /// Contact steps taken.
    pub step: u64,
    /// Grains below this height never wake ([`World::set_never_wake_below`]).
    pub never_wake_below: Option<f64>,
    /// The grains, by index.
    pub grains: Vec<GrainState>,
    /// Touching grain–grain contacts, sorted by `(a, b)`.
    pub contacts: Vec<ContactState>,
    /// The grains the last multi-rate advance left free (ascending).
    pub free: Vec<u32>,
    /// The neighbour list as last built; `None` before the first step.
    pub list: Option<ListState>,
    /// The next step rebuilds the list whatever the positions (grains were added, woken or edited).
    pub rebuild_pending: bool,
    /// Events not yet drained.
    pub events: EventLog,
}

fn bad(what: &str, reason: String) -> DemError {
    DemError::InvalidState {
        what: what.to_string(),
        reason,
    }
}

impl World {
    /// A snapshot of everything that determines this world's future (see [`WorldState`]).
    /// Take it between calls; [`World::from_state`] continues from it bit-identically.
    pub fn state(&self) -> WorldState {
        let c = &self.store;
        let g = &c.grains;
        let stepper = self.stepper.export();
        WorldState {
            format: STATE_FORMAT,
            time: c.time,
            step: c.step,
            never_wake_below: c.never_wake_below.is_finite().then_some(c.never_wake_below),
            grains: (0..g.len())
                .map(|i| GrainState {
                    position: g.pos[i],
                    velocity: g.vel[i],
                    angular_velocity: g.omega[i],
                    rotation: g.theta[i],
                    radius: g.radius[i],
                    mass: g.mass[i],
                    rotation_locked: g.inv_inertia[i] == 0.0,
                    contact_force: g.f_contact[i],
                    contact_torque: g.t_contact[i],
                    wall_history: g.wall_hist[i],
                    wall_rolling: g.wall_roll[i],
                    wall_overlap: (g.wall_overlap[i] >= 0.0).then_some(g.wall_overlap[i]),
                    quiet_time: g.quiet[i],
                    contacts: g.contacts[i],
                    asleep: g.asleep[i],
                    at_rest: g.at_rest[i],
                    motion: g.motion[i],
                })
                .collect(),
            contacts: stepper
                .contacts
                .iter()
                .map(|&(a, b, max_overlap, history, rolling)| ContactState {
                    a,
                    b,
                    max_overlap,
                    history,
                    rolling,
                })
                .collect(),
            free: self.classifier.free.clone(),
            list: stepper.list.map(|(integrated, build_positions)| ListState {
                integrated,
                build_positions,
            }),
            rebuild_pending: stepper.rebuild_pending || c.positions_edited,
            events: c.events.clone(),
        }
    }

    /// A world restored from `state` with `params` (the parameters the state was taken with).
    ///
    /// Validates the state against the parameters: layout version, every value finite, radii in
    /// the scene's [r_min, r_max], masses no lighter than the scene's lightest grain, positions in
    /// [0, L) and above the floor, contact and list indices in range; the error names the field.
    pub fn from_state(params: DemParams, state: WorldState) -> Result<World, DemError> {
        validate(&params, &state)?;
        let mut world = World::new(params);
        let n = state.grains.len();
        {
            let c = &mut world.store;
            let g = &mut c.grains;
            for s in &state.grains {
                g.pos.push(s.position);
                g.vel.push(s.velocity);
                g.omega.push(s.angular_velocity);
                g.theta.push(s.rotation);
                g.radius.push(s.radius);
                g.mass.push(s.mass);
                g.inv_mass.push(1.0 / s.mass);
                // The same expression as `add_grain`, so the same bits.
                g.inv_inertia.push(if s.rotation_locked {
                    0.0
                } else {
                    1.0 / (0.4 * s.mass * s.radius * s.radius)
                });
                g.f_contact.push(s.contact_force);
                g.t_contact.push(s.contact_torque);
                g.wall_hist.push(s.wall_history);
                g.wall_roll.push(s.wall_rolling);
                g.wall_overlap.push(s.wall_overlap.unwrap_or(-1.0));
                g.quiet.push(s.quiet_time);
                g.contacts.push(s.contacts);
                g.asleep.push(s.asleep);
                g.at_rest.push(s.at_rest);
                g.motion.push(s.motion);
            }
            c.time = state.time;
            c.step = state.step;
            c.never_wake_below = state.never_wake_below.unwrap_or(f64::NEG_INFINITY);
            c.events = state.events;
            c.moved_nlist.mark_all(n);
            c.moved_class.mark_all(n);
        }
        world.classifier.free = state.free;
        let stepper = StepperState {
            contacts: state
                .contacts
                .iter()
                .map(|c| (c.a, c.b, c.max_overlap, c.history, c.rolling))
                .collect(),
            list: state.list.map(|l| (l.integrated, l.build_positions)),
            rebuild_pending: state.rebuild_pending,
        };
        world.stepper.import(&mut world.store, &stepper);
        world.store.positions_edited = false;
        let n = world.store.grains.len();
        world.store.moved_nlist.mark_all(n);
        world.store.moved_class.mark_all(n);
        Ok(world)
    }
}

fn finite2(what: &str, v: DVec2) -> Result<(), DemError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(bad(what, format!("must be finite, got {v}")))
    }
}

fn finite(what: &str, v: f64) -> Result<(), DemError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(bad(what, format!("must be finite, got {v}")))
    }
}

fn validate(params: &DemParams, s: &WorldState) -> Result<(), DemError> {
    if s.format != STATE_FORMAT {
        return Err(bad(
            "format",
            format!(
                "this build reads state format {STATE_FORMAT}, the state has {}",
                s.format
            ),
        ));
    }
    let scene = params.scene();
    let n = s.grains.len();
    if n > u32::MAX as usize / 4 {
        return Err(bad(
            "grains",
            format!("{n} grains is more than a world holds"),
        ));
    }
    finite("time", s.time)?;
    if let Some(y) = s.never_wake_below {
        finite("never_wake_below", y)?;
    }
    let lightest = sphere_mass(scene.r_min, scene.density) * (1.0 - 1e-6);
    let tol = 1e-9;
    for (i, g) in s.grains.iter().enumerate() {
        let at = |f: &str| format!("grains[{i}].{f}");
        for (f, v) in [
            ("position", g.position),
            ("velocity", g.velocity),
            ("contact_force", g.contact_force),
            ("wall_history", g.wall_history),
        ] {
            finite2(&at(f), v)?;
        }
        for (f, v) in [
            ("angular_velocity", g.angular_velocity),
            ("rotation", g.rotation),
            ("contact_torque", g.contact_torque),
            ("quiet_time", g.quiet_time),
            ("wall_rolling", g.wall_rolling),
        ] {
            finite(&at(f), v)?;
        }
        if !(g.radius >= scene.r_min * (1.0 - tol) && g.radius <= scene.r_max * (1.0 + tol)) {
            return Err(bad(
                &at("radius"),
                format!(
                    "{} m is outside the parameters' [r_min, r_max] = [{}, {}] m: \
                     the state was taken with other parameters",
                    g.radius, scene.r_min, scene.r_max
                ),
            ));
        }
        if !(g.mass.is_finite() && g.mass >= lightest) {
            return Err(bad(
                &at("mass"),
                format!(
                    "{} kg must be finite and no lighter than the scene's lightest grain ({} kg)",
                    g.mass, lightest
                ),
            ));
        }
        if !(g.position.x >= 0.0 && g.position.x < scene.length) {
            return Err(bad(
                &at("position.x"),
                format!(
                    "{} m must be in [0, L) = [0, {}) m",
                    g.position.x, scene.length
                ),
            ));
        }
        if g.position.y < 0.0 {
            return Err(bad(
                &at("position.y"),
                format!("{} m is below the floor y = 0", g.position.y),
            ));
        }
        if let Some(w) = g.wall_overlap
            && !(w.is_finite() && w >= 0.0)
        {
            return Err(bad(&at("wall_overlap"), format!("must be >= 0 m, got {w}")));
        }
        if g.quiet_time < 0.0 {
            return Err(bad(
                &at("quiet_time"),
                format!("must be >= 0 s, got {}", g.quiet_time),
            ));
        }
    }
    let mut last = None;
    for (k, c) in s.contacts.iter().enumerate() {
        let at = format!("contacts[{k}]");
        if !(c.a < c.b && (c.b as usize) < n) {
            return Err(bad(
                &at,
                format!(
                    "grains ({}, {}) must satisfy a < b < {n} (the number of grains)",
                    c.a, c.b
                ),
            ));
        }
        if last.is_some_and(|l| l >= (c.a, c.b)) {
            return Err(bad(
                &at,
                "contacts must be sorted by (a, b), without duplicates".into(),
            ));
        }
        last = Some((c.a, c.b));
        finite(&format!("{at}.max_overlap"), c.max_overlap)?;
        if c.max_overlap < 0.0 {
            return Err(bad(
                &format!("{at}.max_overlap"),
                format!(
                    "a touching contact has an overlap >= 0 m, got {}",
                    c.max_overlap
                ),
            ));
        }
        finite2(&format!("{at}.history"), c.history)?;
        finite(&format!("{at}.rolling"), c.rolling)?;
    }
    let ascending = |ids: &[u32]| ids.windows(2).all(|w| w[0] < w[1]);
    if !(ascending(&s.free) && s.free.iter().all(|&i| (i as usize) < n)) {
        return Err(bad(
            "free",
            format!("must be ascending grain indices below {n}"),
        ));
    }
    if let Some(i) = s
        .free
        .iter()
        .find(|&&i| s.grains[i as usize].motion != Motion::Free)
    {
        return Err(bad(
            "free",
            format!("grain {i} is listed free but its motion is not Free"),
        ));
    }
    if let Some(l) = &s.list {
        if !(ascending(&l.integrated) && l.integrated.iter().all(|&i| (i as usize) < n)) {
            return Err(bad(
                "list.integrated",
                format!("must be ascending grain indices below {n}"),
            ));
        }
        if l.build_positions.len() != l.integrated.len() {
            return Err(bad(
                "list.build_positions",
                format!(
                    "needs one position per integrated grain ({}), got {}",
                    l.integrated.len(),
                    l.build_positions.len()
                ),
            ));
        }
        for (k, p) in l.build_positions.iter().enumerate() {
            finite2(&format!("list.build_positions[{k}]"), *p)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DemConfig, DemScene, Grain};

    fn world() -> World {
        let scene = DemScene::monodisperse(0.01, 2650.0, 1.25e-4);
        let mut w = World::new(DemParams::new(&DemConfig::default(), &scene).unwrap());
        w.add_grain(Grain::at_rest(DVec2::new(0.005, 1.2e-4), 1.25e-4))
            .unwrap();
        w.add_grain(Grain::at_rest(DVec2::new(0.005, 3.7e-4), 1.25e-4))
            .unwrap();
        w.run(200).unwrap();
        w
    }

    #[test]
    fn bad_states_are_refused_naming_the_field() {
        let w = world();
        let params = w.params().clone();
        let good = w.state();
        assert!(World::from_state(params.clone(), good.clone()).is_ok());
        type Edit = Box<dyn Fn(&mut WorldState)>;
        let cases: Vec<(Edit, &str)> = vec![
            (Box::new(|s| s.format = 99), "format"),
            (
                Box::new(|s| s.grains[1].velocity.x = f64::NAN),
                "grains[1].velocity",
            ),
            (Box::new(|s| s.grains[0].radius = 1e-3), "grains[0].radius"),
            (Box::new(|s| s.grains[0].mass = 1e-15), "grains[0].mass"),
            (
                Box::new(|s| s.grains[0].position.x = 0.02),
                "grains[0].position.x",
            ),
            (
                Box::new(|s| {
                    s.contacts.push(ContactState {
                        a: 1,
                        b: 7,
                        max_overlap: 0.0,
                        history: DVec2::ZERO,
                        rolling: 0.0,
                    })
                }),
                "contacts[",
            ),
            (Box::new(|s| s.free = vec![0]), "free"),
            (
                Box::new(|s| s.list.as_mut().unwrap().build_positions.clear()),
                "list.build_positions",
            ),
        ];
        for (edit, field) in cases {
            let mut s = good.clone();
            edit(&mut s);
            match World::from_state(params.clone(), s) {
                Err(DemError::InvalidState { what, .. }) => {
                    assert!(what.starts_with(field), "{what} vs {field}")
                }
                other => panic!("{field}: {other:?}"),
            }
        }
    }

    #[test]
    fn a_restored_world_reports_the_same_state() {
        let w = world();
        let back = World::from_state(w.params().clone(), w.state()).unwrap();
        assert_eq!(back.state(), w.state());
        assert_eq!(back.contact_numbers(), w.contact_numbers());
        assert_eq!(back.neighbour_pairs(), w.neighbour_pairs());
    }
}
