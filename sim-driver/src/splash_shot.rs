//! One splash shot: the settled bed every shot starts from, and a grain fired into it (what
//! `aeolian splash` and the splash table a `Splash` bed draws from both measure). It is the
//! library's, not the command's: the table ([`crate::splash_table`]) fires these shots too, and the
//! scene's validation bounds `bed.splash.speeds` by [`MAX_SPEED`].
//!
//! The experiment, step by step (Beladjine et al. 2007, Phys. Rev. E 75, 061305; Ammi et al. 2009,
//! Phys. Rev. E 79, 021305):
//!
//! 1. **bed**: the scene's bed (generated, or `domain.bed_from`), released under gravity in the
//!    DEM with every grain integrated for [`SETTLE_TIME`] (1 ms, some 140 contact times of the
//!    default law: a contact's damped oscillation decays as exp(−ζ ω0 t), by 1e-6 in that time,
//!    and an AFT-MEP bed is at rest to begin with, so this only lets the springs take the weight).
//!    With `dem.sleeping.enabled` the settled bed is then put to sleep and the grains deeper than
//!    `domain.active_depth` below the surface never wake, as in a run; otherwise it stays awake.
//!    The settled bed is saved ([`dem::WorldState`]) and every shot starts from exactly it.
//! 2. **shot**: a grain of the bed's mean diameter is launched above the bed so that, under
//!    gravity, its bottom reaches the surface height y_s (`bed_gen::analysis::surface_height`) at
//!    a random x with exactly the speed V and the angle θ below the horizontal. Shots are at
//!    random x from the scene seed (deterministic, any thread count); they run in parallel.
//! 3. **measure**, for [`WINDOW`] (15 ms) after the first contact, at every flight step
//!    (`flight.dt`; the DEM sub-steps whatever may touch something, free grains fly ballistically:
//!    there is no wind):
//!    - `v_in`: the velocity at the last flight step before the first contact;
//!    - rebound: the grain leaves its last contact moving up and its bottom then rises more than
//!      one mean diameter D̄ above the surface; `v_out` is its velocity when it left that contact
//!      (the first flight step without contact), the rebound angle that of `v_out` above the
//!      horizontal, the restitution |v_out|/|v_in| (and the vertical one, v_out,y/|v_in,y|);
//!    - ejecta: bed grains whose bottom rises more than one D̄ above the surface (the experiments'
//!      criterion: a bead counts when it clears the packing by a diameter).
//!
//!    15 ms is long enough for a grain ejected at the slowest speed that can clear one diameter
//!    (√(2 g D̄) ≈ 0.07 m/s for 250 µm) to do so, and for the rebounding grain to clear it.

use bed_gen::Bed;
use dem::{AdvanceMode, Grain, World, WorldState};
use glam::DVec2;
use serde::Serialize;

use crate::bed_model::{DemBed, Start};
use crate::scene::SceneParams;
use crate::{Error, Result};

/// How long the bed settles under gravity before the first shot (s) (see the module docs).
pub const SETTLE_TIME: f64 = 1e-3;
/// How long a shot is followed after its first contact (s) (see the module docs).
pub const WINDOW: f64 = 15e-3;
/// Fastest accepted impact speed [m/s]: beyond it soft DEM springs (and the DEM's overlap check)
/// fail long before, and saltation impacts stay under ~10 m/s.
pub const MAX_SPEED: f64 = 100.0;

/// One shot.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Shot {
    /// Index of the shot within its condition.
    pub shot: u64,
    /// Nominal impact speed [m/s].
    pub speed: f64,
    /// Nominal impact angle (degrees).
    pub angle: f64,
    /// Aimed x (m).
    pub x: f64,
    /// Whether the grain rebounded (see the module docs).
    pub rebound: bool,
    /// |v_out|/|v_in| (NaN without rebound).
    pub restitution: f64,
    /// v_out,y/|v_in,y| (NaN without rebound).
    pub vertical_restitution: f64,
    /// Angle of v_out above the horizontal (degrees) (NaN without rebound).
    pub rebound_angle: f64,
    /// Bed grains lifted more than one mean diameter above the surface.
    pub ejecta: u32,
    /// Grain-steps the DEM integrated for this shot (its cost).
    pub particle_steps: u64,
}

/// The settled bed every shot starts from.
pub struct SettledBed {
    /// The world state after settling (and, with sleeping on, put to sleep).
    pub state: WorldState,
    /// Surface height y_s of the settled bed (m).
    pub surface: f64,
    /// Mean diameter D̄ of the bed (m).
    pub mean_diameter: f64,
    /// Height of the highest grain top (m).
    pub top: f64,
    /// Grains in the bed.
    pub grains: usize,
    /// Grain-steps of the settling.
    pub particle_steps: u64,
}

/// Builds the scene's bed and settles it (step 1 of the module docs).
pub fn settle(params: &SceneParams) -> Result<SettledBed> {
    let report = crate::bed::build(params, &mut |_| {})?;
    let bed = &report.bed;
    // Every grain awake, with an imported bed's densities, velocities and spins.
    let mut dem_bed = DemBed::new(params, &report, Start::Settle)?;
    let world = dem_bed.world_mut();
    let steps = (SETTLE_TIME / params.dem.dt()).ceil() as u64;
    // Brute force, every grain awake: the bed takes its weight.
    let sleeping = params.dem.config().sleeping.enabled;
    let rep = world.run(steps).map_err(Error::Settle)?;
    let mut settled = Bed::new(bed.length);
    for (p, r) in world.positions().iter().zip(world.radii()) {
        settled.push(*p, *r);
    }
    let surface = bed_gen::analysis::surface_height(&settled);
    if sleeping {
        for i in 0..world.len() {
            world.put_to_sleep(i);
        }
        world.set_never_wake_below(Some(surface - params.scene.domain.active_depth));
    }
    let _ = world.drain_impacts().count();
    let _ = world.drain_contact_ends().count();
    let _ = world.drain_rests().count();
    Ok(SettledBed {
        surface,
        mean_diameter: settled.mean_diameter(),
        top: settled.top(),
        grains: world.len(),
        particle_steps: rep.particle_steps,
        state: world.state(),
    })
}

/// Launch position and velocity of a grain of radius `r` whose bottom must reach `(x, y_s)`
/// with speed `v` at `angle` (degrees below the horizontal), starting with its centre at `y0`.
fn launch(
    x: f64,
    y_s: f64,
    r: f64,
    y0: f64,
    v: f64,
    angle: f64,
    g: f64,
    length: f64,
) -> Result<(DVec2, DVec2)> {
    let (s, c) = angle.to_radians().sin_cos();
    let h = y0 - (y_s + r);
    // Height fallen in time T with impact vertical speed w = v sin θ: h = w T − ½ g T².
    let w = v * s;
    let disc = w * w - 2.0 * g * h;
    if disc < 0.0 {
        return Err(Error::ImpactTooSlow {
            speed: v,
            angle,
            vertical: w,
            height: h,
        });
    }
    let t = (w - disc.sqrt()) / g;
    let v_imp = DVec2::new(v * c, -w);
    let gv = DVec2::new(0.0, -g);
    let v0 = v_imp - gv * t;
    let p0 = DVec2::new((x - v_imp.x * t).rem_euclid(length), y0);
    Ok((p0, v0))
}

/// Fires one shot of a grain of the bed's mean diameter (steps 2 and 3 of the module docs).
pub fn fire(
    params: &SceneParams,
    bed: &SettledBed,
    speed: f64,
    angle: f64,
    x: f64,
    shot: u64,
) -> Result<Shot> {
    let r = 0.5 * bed.mean_diameter;
    let aim = Aim {
        speed,
        angle,
        x,
        radius: r,
        spin: 0.0,
    };
    Ok(fire_recorded(params, bed, &aim, shot, Approach::Ballistic)?.0)
}

/// How a shot's grain approaches the bed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Approach {
    /// Under gravity from above the highest grain (the experiments' protocol). A slow, grazing
    /// impact cannot be fired so: a grain falling from above the bed's top already has more
    /// vertical speed than `v sin θ`.
    Ballistic,
    /// On a straight line at exactly the impact velocity, gravity cancelled on the impactor until
    /// its first contact (a splash table, whose grid has slow grazing impacts: what a grain
    /// hopping along the surface does). The approach spans a few hundred µm; for the impacts the
    /// ballistic protocol can fire, the two differ by the gravity of that approach only.
    Straight,
}

/// What a shot fires: a grain of `radius` at `speed` and `angle` (degrees below the horizontal,
/// moving in +x) onto the surface at `x`, spinning at `spin` (rad/s, counter-clockwise positive:
/// −speed/radius is rolling the way it moves, as a grain that left its last impact rolling
/// arrives).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aim {
    /// Impact speed [m/s].
    pub speed: f64,
    /// Impact angle below the horizontal (degrees).
    pub angle: f64,
    /// Aimed x (m).
    pub x: f64,
    /// Impactor radius (m).
    pub radius: f64,
    /// Impactor angular velocity (rad/s).
    pub spin: f64,
}

/// Fires one shot `aim` and records, beside the [`Shot`], what a splash table keeps of it
/// ([`splash::TableShot`]): the rebound and the ejecta as they leave the surface (their velocity
/// when their bottom first clears y_s + D̄, carried back ballistically to the surface height:
/// exact, there being no wind; their spin then, which nothing changes in free flight), and the
/// impactor's contacts with bed grains until it cleared the surface (or the end of the window).
pub fn fire_recorded(
    params: &SceneParams,
    bed: &SettledBed,
    aim: &Aim,
    shot: u64,
    approach: Approach,
) -> Result<(Shot, splash::TableShot)> {
    let &Aim {
        speed,
        angle,
        x,
        radius: r,
        spin,
    } = aim;
    let mut world = World::from_state(params.dem.clone(), bed.state.clone())?;
    let d = bed.mean_diameter;
    let gravity = params.dem.gravity();
    let g = -gravity.y;
    if !(g > 0.0 && gravity.x == 0.0) {
        return Err(Error::SplashGravity { gravity });
    }
    let length = params.bed.length;
    let y0 = bed.top + r + 0.5 * d;
    let (p0, v0) = match approach {
        Approach::Ballistic => launch(x, bed.surface, r, y0, speed, angle, g, length)?,
        Approach::Straight => {
            let (s, c) = angle.to_radians().sin_cos();
            let v_imp = DVec2::new(speed * c, -speed * s);
            let time = (y0 - (bed.surface + r)) / (speed * s);
            let p0 = DVec2::new((x - v_imp.x * time).rem_euclid(length), y0);
            (p0, v_imp)
        }
    };
    let p = world.add_grain(Grain::at_rest(p0, r).with_velocity(v0))?;
    world.angular_velocities_mut()[p] = spin;
    let n_bed = p;
    // The force that cancels gravity on a straight approach (zero otherwise, or once touched).
    let mut external = vec![DVec2::ZERO; n_bed + 1];
    if approach == Approach::Straight {
        external[p] = -world.masses()[p] * gravity;
    }
    let dt1 = params.flight.dt;
    let clear = bed.surface + d;
    let mut ejected = vec![false; n_bed];
    let mut ejecta = 0u32;
    let mut recorded_ejecta = Vec::new();
    let mut contacts = Vec::new();
    let mut rebound_at_clear: Option<DVec2> = None;
    let mut rebound_spin = 0.0;
    // Carries a grain seen at height `h` above the surface with velocity `v` back to the
    // surface along its ballistic path: the velocity there and the time it took.
    let to_surface = |v: DVec2, h: f64| -> (DVec2, f64) {
        let vy0 = (v.y * v.y + 2.0 * g * h.max(0.0)).sqrt();
        (DVec2::new(v.x, vy0), (vy0 - v.y) / g)
    };
    let wrap_dx = |dx: f64| dx - length * (dx / length).round();
    let mut v_before = v0;
    let mut t_first: Option<f64> = None;
    let mut v_in = DVec2::ZERO;
    let mut was_touching = false;
    let mut released: Option<DVec2> = None;
    let mut rebound: Option<DVec2> = None;
    let mut particle_steps = 0u64;
    // Time to reach the bed (at most a fall from y0 at the vertical speed given) plus the window.
    let t_max =
        2.0 * (y0 - bed.surface) / (speed * angle.to_radians().sin()).max(1e-3) + 0.1 + WINDOW;
    let mut t = 0.0;
    loop {
        let rep = world
            .advance(dt1, &external, AdvanceMode::MultiRate)
            .map_err(|source| Error::Shot {
                shot,
                speed,
                angle,
                x,
                source: Box::new(source),
            })?;
        particle_steps += rep.particle_steps;
        for i in world.free_grains().to_vec() {
            let i = i as usize;
            let (q, v) = (world.positions()[i], world.velocities()[i]);
            let a = gravity + external[i] / world.masses()[i];
            world.set_free_grain(i, q + v * dt1 + 0.5 * a * dt1 * dt1, v + a * dt1)?;
        }
        particle_steps += world.free_grains().len() as u64;
        t += dt1;
        let mine: Vec<(f64, usize)> = world
            .events()
            .impacts
            .iter()
            .filter_map(|e| match e.partner {
                dem::Partner::Grain(j) if j == p => Some((e.normal_speed, e.grain)),
                dem::Partner::Grain(j) if e.grain == p => Some((e.normal_speed, j)),
                _ => None,
            })
            .collect();
        if t_first.is_none() && !mine.is_empty() {
            t_first = Some(t);
            v_in = v_before;
            external[p] = DVec2::ZERO;
        }
        if rebound.is_none() {
            contacts.extend(mine.iter().map(|&(normal_speed, j)| splash::Contact {
                normal_speed,
                partner_radius: world.radii()[j],
            }));
        }
        let _ = world.drain_impacts().count();
        let _ = world.drain_contact_ends().count();
        let _ = world.drain_rests().count();
        let (q, v) = (world.positions()[p], world.velocities()[p]);
        let touching = world.contact_counts()[p] > 0;
        if t_first.is_none() {
            v_before = v;
        } else if rebound.is_none() {
            if was_touching && !touching && v.y > 0.0 {
                released = Some(v);
            }
            if q.y - r > clear && v.y > 0.0 {
                // Cleared the surface by a diameter on the way up: a rebound, with the velocity it
                // left its last contact with (or this one if it never touched, which cannot be).
                rebound = Some(released.unwrap_or(v));
                rebound_at_clear = Some(to_surface(v, q.y - r - bed.surface).0);
                rebound_spin = world.angular_velocities()[p];
            }
        }
        was_touching = touching;
        for (i, e) in ejected.iter_mut().enumerate() {
            let (qi, ri) = (world.positions()[i], world.radii()[i]);
            if !*e && qi.y - ri > clear {
                *e = true;
                ejecta += 1;
                let (v0, back) = to_surface(world.velocities()[i], qi.y - ri - bed.surface);
                recorded_ejecta.push(splash::Ejectum {
                    radius: ri,
                    velocity: v0,
                    dx: wrap_dx(qi.x - v0.x * back - x),
                    spin: world.angular_velocities()[i],
                });
            }
        }
        match t_first {
            Some(t0) if t - t0 >= WINDOW => break,
            None if t > t_max => return Err(Error::ShotMissed { shot, x, t_max }),
            _ => {}
        }
    }
    let (restitution, vertical, rebound_angle) = match rebound {
        Some(vo) => (
            vo.length() / v_in.length(),
            vo.y / v_in.y.abs(),
            vo.y.atan2(vo.x).to_degrees(),
        ),
        None => (f64::NAN, f64::NAN, f64::NAN),
    };
    let summary = Shot {
        shot,
        speed,
        angle,
        x,
        rebound: rebound.is_some(),
        restitution,
        vertical_restitution: vertical,
        rebound_angle,
        ejecta,
        particle_steps,
    };
    let record = splash::TableShot {
        speed,
        angle_deg: angle,
        radius: r,
        spin,
        rebound: rebound_at_clear,
        rebound_spin,
        ejecta: recorded_ejecta,
        contacts,
    };
    Ok((summary, record))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_launch_reaches_the_aim_with_the_asked_velocity() {
        let (x, y_s, r, y0, v, a, g, l) = (0.01, 0.002, 1.25e-4, 0.003, 2.0, 20.0, 9.8, 0.05);
        let (p0, v0) = launch(x, y_s, r, y0, v, a, g, l).unwrap();
        // Exact ballistic flight to the aim height.
        let w0 = -v0.y;
        let t = (-w0 + (w0 * w0 + 2.0 * g * (y0 - y_s - r)).sqrt()) / g;
        let vx = v0.x;
        let vy = v0.y - g * t;
        assert!(((vx * vx + vy * vy).sqrt() - v).abs() < 1e-12);
        assert!(((-vy).atan2(vx).to_degrees() - a).abs() < 1e-9);
        let xt = (p0.x + vx * t).rem_euclid(l);
        assert!((xt - x).abs() < 1e-12, "{xt}");
        assert!(
            launch(x, y_s, r, y0, 0.05, 5.0, g, l).is_err(),
            "too slow and grazing"
        );
    }
}
