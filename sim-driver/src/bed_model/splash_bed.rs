//! [`SplashBed`]: the statistical bed of DESIGN section 4b. The bed is not integrated: it is the
//! flat surface `y = y_s`, and each impact's outcome is drawn from a splash function (the `splash`
//! crate: a table measured on the scene's own DEM bed, or Kok & Renno 2009).
//!
//! The grains it knows are the ones the run has in the air, and slots for grains at rest: a
//! grain that stays in the bed after an impact is put at rest just under the surface (asleep,
//! neutralized by the run's rest event), and its slot is reused for the next ejected grain, so
//! the grain count stays near the number in the air. An ejected grain starts with its bottom at
//! the surface and the drawn velocity; the run sees a grain that is not saltating, awake, above
//! the surface and touching nothing, which is a lift-off: it starts with a fresh (neutral)
//! surface, as in the DEM bed.
//!
//! Every grain carries a spin, as a DEM grain does: the impact's outcome is drawn for the spin
//! the grain arrives with (a table matches it), and leaves the rebound and the ejecta with the
//! spins drawn; nothing changes a spin in free flight (the DEM has no air torque either); a grain
//! at rest has none. A saltating grain's spin is not a detail: in the DEM bed one that arrives
//! rolling the way it moves rebounds a third higher than one spinning the other way
//! (docs/validation.md section 2.6).
//!
//! One flight step: every grain in the air whose bottom would reach the surface within the step,
//! moving with the step's held forces (gravity and the run's drag and qE, as the DEM's contact
//! stepping holds them), is stepped here: moved to the crossing, its outcome drawn, and moved on
//! for the rest of the step with the rebound velocity. The others are left free for the run's
//! flight integrator, which re-evaluates the drag along the path. A free grain whose integrated
//! path ends just below the surface (the held-force prediction missed it by a rounding) impacts
//! at the start of the next step.
//!
//! Mid-air collisions (`bed.splash.midair_collisions`, [`MidAir`]): at the start of a flight step
//! every pair of grains in the air that will touch within the step, moving apart from each other
//! along straight lines (over 0.1 ms the held forces bend a path by less than a micrometre), is
//! found by sweep and prune along x (periodic). In order of their contact times, each pair whose
//! grains have not yet collided in this step is moved to its contact under the held forces and
//! given the impulse of a binary collision of hard spheres (below); both then move on for the rest
//! of the step in this bed, which may still see them hit the surface. Grains that overlap do not
//! collide (ejecta are placed on the surface beside their impactor, where the DEM shot had them
//! touching): they pass until apart. A grain takes at most one
//! mid-air collision per step: the next is found at the start of the next step. The collision is
//! reported as a begin with `Touched::Grain` (lower index first), which the run counts and, with
//! `modules.airborne_charging`, charges.
//!
//! The collision: n the unit vector between the centres, m* the reduced mass, v_n the normal
//! relative velocity of the centres and g_t the sliding velocity of the two surfaces at the
//! contact point (the centres' tangential relative velocity plus ω_a R_a + ω_b R_b, the grains'
//! spins). The normal impulse is J_n = (1 + e) m* v_n, e the `dem` section's restitution; the
//! tangential impulse stops the sliding, J_t = (2/7) m* |g_t| (for solid spheres, I = 2/5 m R²,
//! the 2/7 is what brings g_t to zero), capped by Coulomb friction at μ J_n (Walton 1993's
//! hard-sphere model with a tangential restitution of 0), and changes each grain's spin by
//! R J_t / I. Momentum is conserved
//! exactly in the pair; the kinetic energy, translational and rotational, never grows (a test).
//!
//! The contacts of each impact are reported as begins with `Touched::Bed`, at the impact time, so
//! the run charges them as it charges a DEM bed's contacts (the Hertz area from the approach
//! speed). There are no overlaps: `charging.contact_area: Overlap` is refused.
//!
//! Randomness: impact `k` of a run draws from its own ChaCha8 stream (`k`) of the scene seed, so
//! a run is reproducible and a checkpoint needs to save only the impact counter.

use std::sync::Arc;

use dem::sphere_mass;
use glam::DVec2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use splash::{Coverage, Impact, SplashFunction};

use super::{BedAdvance, BedEvents, BedModel, BedState, ContactBegin, Stepping, Touched};
use crate::{CheckpointError, Error, Result};

/// A stream of the scene seed for the splash draws.
const SPLASH_STREAM: u64 = 0x5b1a_5000_0000_0b0d;

/// At most this many impacts of one grain in one flight step (a grazing grain that rebounds into
/// the surface again and again is put to rest after them).
const MAX_IMPACTS_PER_STEP: usize = 8;

/// Impacts counted by coverage of the splash function (`summary.json`: `splash_coverage`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct CoverageCounts {
    /// Inside the function's range.
    pub inside: u64,
    /// Faster than its fastest condition.
    pub above_speed: u64,
    /// Slower than its slowest condition.
    pub below_speed: u64,
    /// At an angle outside its angles.
    pub outside_angle: u64,
}

impl CoverageCounts {
    fn count(&mut self, c: Coverage) {
        match c {
            Coverage::Inside => self.inside += 1,
            Coverage::AboveSpeed => self.above_speed += 1,
            Coverage::BelowSpeed => self.below_speed += 1,
            Coverage::OutsideAngle => self.outside_angle += 1,
        }
    }

    /// Impacts outside the function's range.
    pub fn outside(&self) -> u64 {
        self.above_speed + self.below_speed + self.outside_angle
    }
}

/// The saved state of a [`SplashBed`].
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SplashBedState {
    /// Which splash function (its name and, for a table, its checksum): a checkpoint is refused
    /// by another.
    pub function: String,
    /// Centre positions (m).
    pub positions: Vec<DVec2>,
    /// Velocities [m/s].
    pub velocities: Vec<DVec2>,
    /// Angular velocities (rad/s, counter-clockwise positive).
    pub spins: Vec<f64>,
    /// Radii (m).
    pub radii: Vec<f64>,
    /// Whether each slot is at rest in the bed.
    pub resting: Vec<bool>,
    /// Impacts drawn so far (the next one's random stream).
    pub impacts: u64,
    /// Impacts by coverage.
    pub coverage: CoverageCounts,
    /// Time (s).
    pub time: f64,
    /// Surface height y_s (m).
    pub surface: f64,
    /// Radii of the run's bed (m) (see [`SplashSetup::bed_radii`]).
    pub bed_radii: Vec<f64>,
}

/// Binary collisions of the grains in the air (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MidAir {
    /// Normal restitution e of a head-on collision, in (0, 1].
    pub restitution: f64,
    /// Coulomb friction coefficient μ, ≥ 0.
    pub friction: f64,
}

/// A mid-air collision found at the start of a step.
#[derive(Clone, Copy, Debug)]
struct Meeting {
    /// Time into the step (s).
    t: f64,
    /// The grains, `a < b`.
    a: usize,
    b: usize,
}

/// What a [`SplashBed`] is built from.
#[derive(Clone)]
pub struct SplashSetup {
    /// The splash function.
    pub function: Arc<dyn SplashFunction>,
    /// Its identity for checkpoints (name, and a table's checksum).
    pub identity: String,
    /// Surface height y_s (m).
    pub surface: f64,
    /// Strip length L (m) (periodic).
    pub length: f64,
    /// Grain density [kg/m³] (a 2D grain's mass is a sphere's, as in the DEM).
    pub density: f64,
    /// Gravity [m/s²].
    pub gravity: DVec2,
    /// The scene seed.
    pub seed: u64,
    /// Radii of the run's bed (a Kok & Renno function draws from them; saved with the state so
    /// that a restored run draws the same).
    pub bed_radii: Vec<f64>,
    /// Mid-air collisions of the grains in the air; `None`: they pass through each other.
    pub midair: Option<MidAir>,
}

/// The splash bed.
pub struct SplashBed {
    setup: SplashSetup,
    positions: Vec<DVec2>,
    velocities: Vec<DVec2>,
    /// Angular velocities (rad/s, counter-clockwise positive): a grain keeps the spin its last
    /// impact or collision left it with (nothing changes it in free flight, as in the DEM), and
    /// the table's outcome depends on it.
    spins: Vec<f64>,
    radii: Vec<f64>,
    masses: Vec<f64>,
    contacts: Vec<u32>,
    resting: Vec<bool>,
    stepped: Vec<bool>,
    free: Vec<u32>,
    events: BedEvents,
    impacts: u64,
    coverage: CoverageCounts,
    time: f64,
}

/// The first time in (0, `dt`] at which `y0 + v t + ½ a t²` falls to `floor` moving down, if
/// any; 0 when it is already at or below it and moving down.
fn crossing(y0: f64, v: f64, a: f64, floor: f64, dt: f64) -> Option<f64> {
    let h = y0 - floor;
    if h <= 0.0 {
        return (v < 0.0).then_some(0.0);
    }
    // ½ a t² + v t + h = 0, the smallest positive root.
    let t = if a.abs() < 1e-300 {
        (v < 0.0).then(|| -h / v)?
    } else {
        let disc = v * v - 2.0 * a * h;
        if disc < 0.0 {
            return None;
        }
        let s = disc.sqrt();
        // Numerically stable roots of the quadratic.
        let q = -0.5 * (v + v.signum() * s);
        let (r1, r2) = if q != 0.0 {
            (q / (0.5 * a), h / q)
        } else {
            (-1.0, -1.0)
        };
        let mut roots = [r1, r2];
        roots.sort_by(f64::total_cmp);
        *roots.iter().find(|t| **t > 0.0)?
    };
    (t <= dt).then_some(t)
}

/// The first time in (0, `dt`] at which two grains at separation `d` = x_b − x_a with relative
/// velocity `w` = v_b − v_a, on straight lines, are `reach` = R_a + R_b apart while approaching.
/// Grains that already overlap do not meet: hard spheres never overlap after a collision, so an
/// overlap is an artefact of placement (ejecta set on the surface beside their impactor, where
/// the DEM shot had them in contact), and they pass until they are apart.
fn meeting_time(d: DVec2, w: DVec2, reach: f64, dt: f64) -> Option<f64> {
    let approach = d.dot(w);
    if approach >= 0.0 {
        return None;
    }
    let c = d.length_squared() - reach * reach;
    if c <= 0.0 {
        return None;
    }
    let a = w.length_squared();
    // a t² + 2 (d·w) t + c = 0, the smaller root (d·w < 0 and c > 0: both roots positive).
    let disc = approach * approach - a * c;
    if disc < 0.0 {
        return None;
    }
    let t = c / (-approach + disc.sqrt());
    (t <= dt).then_some(t)
}

/// The impulse on grain a of a binary hard-sphere collision (module docs): `n` the unit vector
/// from a to b, `w` = v_b − v_a, `spin_slip` = ω_a R_a + ω_b R_b (the spins' part of a's surface
/// velocity relative to b's at the contact, along ẑ × n), `m_eff` the reduced mass. Grain b takes
/// the opposite; [`spin_kicks`] gives what it does to the spins.
fn collision_impulse(n: DVec2, w: DVec2, spin_slip: f64, m_eff: f64, law: MidAir) -> DVec2 {
    let v_n = -w.dot(n);
    if v_n <= 0.0 {
        return DVec2::ZERO;
    }
    let j_n = (1.0 + law.restitution) * m_eff * v_n;
    // Velocity of a's surface relative to b's at the contact, its part along the contact plane.
    let tangent = DVec2::new(-n.y, n.x);
    let slide = -w - v_n * n + spin_slip * tangent;
    let v_t = slide.length();
    let j_t = (2.0 / 7.0 * m_eff * v_t).min(law.friction * j_n);
    let t = if v_t > 0.0 { slide / v_t } else { DVec2::ZERO };
    -j_n * n - j_t * t
}

/// The spin changes (rad/s) of grains a and b (radius, mass) from the impulse `j` on a at their
/// contact, `n` the unit vector from a to b: the torque of `j` at R_a n on a, and of −`j` at
/// −R_b n on b, both R (j · ẑ × n), over the solid sphere's I = 2/5 m R².
fn spin_kicks(n: DVec2, j: DVec2, (ra, ma): (f64, f64), (rb, mb): (f64, f64)) -> (f64, f64) {
    let j_t = j.dot(DVec2::new(-n.y, n.x));
    (j_t / (0.4 * ma * ra), j_t / (0.4 * mb * rb))
}

impl SplashBed {
    /// An empty splash bed (the run adds the initial disturbance with [`BedModel::add_grain`]).
    pub fn new(setup: SplashSetup) -> Self {
        Self {
            setup,
            positions: Vec::new(),
            velocities: Vec::new(),
            spins: Vec::new(),
            radii: Vec::new(),
            masses: Vec::new(),
            contacts: Vec::new(),
            resting: Vec::new(),
            stepped: Vec::new(),
            free: Vec::new(),
            events: BedEvents::default(),
            impacts: 0,
            coverage: CoverageCounts::default(),
            time: 0.0,
        }
    }

    /// A saved splash bed.
    pub fn from_state(setup: SplashSetup, state: SplashBedState) -> Result<Self> {
        if state.function != setup.identity {
            return Err(CheckpointError::SplashFunction {
                saved: state.function,
                scene: setup.identity,
            }
            .into());
        }
        let n = state.positions.len();
        if state.velocities.len() != n
            || state.spins.len() != n
            || state.radii.len() != n
            || state.resting.len() != n
        {
            return Err(CheckpointError::Inconsistent(
                "the checkpoint's splash bed is inconsistent".into(),
            )
            .into());
        }
        let masses = state
            .radii
            .iter()
            .map(|r| sphere_mass(*r, setup.density))
            .collect();
        Ok(Self {
            positions: state.positions,
            velocities: state.velocities,
            spins: state.spins,
            masses,
            radii: state.radii,
            contacts: vec![0; n],
            resting: state.resting,
            stepped: vec![false; n],
            free: Vec::new(),
            events: BedEvents::default(),
            impacts: state.impacts,
            coverage: state.coverage,
            time: state.time,
            setup,
        })
    }

    /// Impacts by coverage of the splash function.
    pub fn coverage(&self) -> CoverageCounts {
        self.coverage
    }

    fn push(&mut self, position: DVec2, radius: f64, velocity: DVec2) -> usize {
        self.positions.push(position);
        self.velocities.push(velocity);
        self.spins.push(0.0);
        self.radii.push(radius);
        self.masses.push(sphere_mass(radius, self.setup.density));
        self.contacts.push(0);
        self.resting.push(false);
        self.stepped.push(false);
        self.positions.len() - 1
    }

    /// Puts an ejected grain in the air: in a resting slot if there is one, else a new one.
    fn eject(&mut self, position: DVec2, radius: f64, velocity: DVec2, spin: f64) {
        let slot = (0..self.len()).find(|&i| self.resting[i] && !self.stepped[i]);
        let i = match slot {
            Some(i) => {
                self.positions[i] = position;
                self.velocities[i] = velocity;
                self.radii[i] = radius;
                self.masses[i] = sphere_mass(radius, self.setup.density);
                self.resting[i] = false;
                i
            }
            None => self.push(position, radius, velocity),
        };
        self.spins[i] = spin;
        // Not moved again this step (it starts at the end of it), not free.
        self.stepped[i] = true;
    }

    fn wrap(&self, x: DVec2) -> DVec2 {
        let length = self.setup.length;
        let mut px = x.x.rem_euclid(length);
        if px >= length {
            px = 0.0;
        }
        DVec2::new(px, x.y)
    }

    /// The minimum image of a separation along the periodic x.
    fn periodic(&self, d: DVec2) -> DVec2 {
        let length = self.setup.length;
        DVec2::new(d.x - length * (d.x / length).round(), d.y)
    }

    /// The mid-air collisions of the grains in the air within the next `dt1` on straight lines,
    /// in order of time (then of the grains: deterministic). Sweep and prune along x: two grains
    /// can meet only if their centres are within 2 R_max + 2 v_max dt1 of each other in x.
    fn meetings(&self, dt1: f64) -> Vec<Meeting> {
        let length = self.setup.length;
        let mut air: Vec<usize> = (0..self.len()).filter(|&i| !self.resting[i]).collect();
        if air.len() < 2 {
            return Vec::new();
        }
        let (mut r_max, mut v_max) = (0.0f64, 0.0f64);
        for &i in &air {
            r_max = r_max.max(self.radii[i]);
            v_max = v_max.max(self.velocities[i].length());
        }
        let reach = 2.0 * r_max + 2.0 * v_max * dt1;
        air.sort_by(|&i, &j| {
            self.positions[i]
                .x
                .total_cmp(&self.positions[j].x)
                .then(i.cmp(&j))
        });
        let mut found = Vec::new();
        let n = air.len();
        for (k, &i) in air.iter().enumerate() {
            let xi = self.positions[i].x;
            // The grains ahead in x, wrapping past the end of the strip once.
            for step in 1..n {
                let j = air[(k + step) % n];
                let ahead = self.positions[j].x - xi + if k + step >= n { length } else { 0.0 };
                if ahead > reach {
                    break;
                }
                let d = self.periodic(self.positions[j] - self.positions[i]);
                if d.y.abs() > reach {
                    continue;
                }
                let w = self.velocities[j] - self.velocities[i];
                if let Some(t) = meeting_time(d, w, self.radii[i] + self.radii[j], dt1) {
                    found.push(Meeting {
                        t,
                        a: i.min(j),
                        b: i.max(j),
                    });
                }
            }
        }
        found.sort_by(|p, q| p.t.total_cmp(&q.t).then(p.a.cmp(&q.a)).then(p.b.cmp(&q.b)));
        // On a strip shorter than 2 × reach a pair is seen from both sides: keep it once.
        found.dedup_by(|p, q| p.a == q.a && p.b == q.b && p.t == q.t);
        found
    }

    /// Steps grain `i`, which reaches the surface within `dt1`, under its held acceleration `a`;
    /// returns the momentum the bed gave the grains (the impactor's change, the ejecta's).
    fn step_impacting(&mut self, i: usize, dt1: f64, a: DVec2) -> DVec2 {
        let (x, v) = (self.positions[i], self.velocities[i]);
        self.step_from(i, x, v, dt1, dt1, a)
    }

    /// Steps grain `i` from `x`, `v` at `dt1 − left` into the step to its end, meeting the
    /// surface as often as it reaches it; returns the momentum the bed gave the grains.
    fn step_from(&mut self, i: usize, x: DVec2, v: DVec2, left: f64, dt1: f64, a: DVec2) -> DVec2 {
        let s = &self.setup;
        let (surface, seed) = (s.surface, s.seed);
        let r = self.radii[i];
        let m = self.masses[i];
        let (mut x, mut v, mut left) = (x, v, left);
        let mut impulse = DVec2::ZERO;
        for _ in 0..MAX_IMPACTS_PER_STEP {
            let Some(t) = crossing(x.y, v.y, a.y, surface + r, left) else {
                x += v * left + 0.5 * a * left * left;
                v += a * left;
                left = 0.0;
                break;
            };
            x += v * t + 0.5 * a * t * t;
            v += a * t;
            left -= t;
            let time = self.time + (dt1 - left);
            let direction = if v.x < 0.0 { -1.0 } else { 1.0 };
            let speed = v.length();
            let angle_deg = (-v.y).atan2(v.x.abs()).to_degrees().clamp(1e-6, 90.0);
            // Mirroring x reverses a rotation: the spin in the impact frame.
            let spin = direction * self.spins[i];
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ SPLASH_STREAM);
            rng.set_stream(self.impacts);
            self.impacts += 1;
            let outcome = self.setup.function.splash(
                &Impact {
                    speed,
                    angle_deg,
                    radius: r,
                    spin,
                },
                &mut rng,
            );
            self.coverage.count(outcome.coverage);
            let mirror = |u: DVec2| DVec2::new(direction * u.x, u.y);
            for c in &outcome.contacts {
                let rb = c.partner_radius;
                let mb = sphere_mass(rb, self.setup.density);
                self.events.begins.push(ContactBegin {
                    grain: i,
                    partner: Touched::Bed,
                    normal_speed: c.normal_speed,
                    r_eff: r * rb / (r + rb),
                    m_eff: m * mb / (m + mb),
                    time,
                });
            }
            let at = x;
            for e in &outcome.ejecta {
                let p = DVec2::new(at.x + direction * e.dx, surface + e.radius * (1.0 + 1e-9));
                let ve = mirror(e.velocity);
                impulse += sphere_mass(e.radius, self.setup.density) * ve;
                let p = self.wrap(p);
                self.eject(p, e.radius, ve, direction * e.spin);
            }
            match outcome.rebound {
                Some(u) if u.y > 0.0 => {
                    let u = mirror(u);
                    impulse += m * (u - v);
                    v = u;
                    self.spins[i] = direction * outcome.rebound_spin;
                    // Bottom just above the surface, so that it is seen as in the air.
                    x.y = surface + r * (1.0 + 1e-9);
                }
                _ => {
                    // It stays: the bed stops it, and holds it against the step's held forces
                    // for the rest of the step (as a DEM bed's contacts do; the run takes the
                    // held drag from the air for the whole step).
                    impulse -= m * v + m * a * left;
                    self.rest(i, x);
                    return impulse;
                }
            }
        }
        if x.y < surface + r {
            // Still at the surface after the most impacts a step allows: it stays.
            impulse -= m * v + m * a * left;
            self.rest(i, x);
            return impulse;
        }
        self.positions[i] = self.wrap(x);
        self.velocities[i] = v;
        impulse
    }

    /// Grain `i` stays in the bed at `x`: at rest just under the surface.
    fn rest(&mut self, i: usize, x: DVec2) {
        self.positions[i] = self.wrap(DVec2::new(x.x, self.setup.surface - self.radii[i]));
        self.velocities[i] = DVec2::ZERO;
        self.spins[i] = 0.0;
        self.resting[i] = true;
        self.events.rests.push(i);
    }
}

impl BedModel for SplashBed {
    fn len(&self) -> usize {
        self.positions.len()
    }

    fn positions(&self) -> &[DVec2] {
        &self.positions
    }

    fn velocities(&self) -> &[DVec2] {
        &self.velocities
    }

    fn radii(&self) -> &[f64] {
        &self.radii
    }

    fn masses(&self) -> &[f64] {
        &self.masses
    }

    fn spins(&self) -> &[f64] {
        &self.spins
    }

    fn contact_counts(&self) -> &[u32] {
        &self.contacts
    }

    fn is_asleep(&self, i: usize) -> bool {
        self.resting[i]
    }

    fn add_grain(&mut self, position: DVec2, radius: f64, velocity: DVec2) -> Result<usize> {
        if !(position.is_finite() && velocity.is_finite() && radius > 0.0) {
            return Err(Error::InvalidGrain {
                position,
                radius,
                velocity,
            });
        }
        let p = self.wrap(position);
        Ok(self.push(p, radius, velocity))
    }

    fn advance(&mut self, dt1: f64, external: &[DVec2], _stepping: Stepping) -> Result<BedAdvance> {
        let g = self.setup.gravity;
        let surface = self.setup.surface;
        let n = self.len();
        self.stepped.iter_mut().for_each(|s| *s = false);
        self.free.clear();
        let mut report = BedAdvance::default();
        let held = |bed: &Self, i: usize| {
            g + external.get(i).copied().unwrap_or(DVec2::ZERO) / bed.masses[i]
        };
        if let Some(law) = self.setup.midair {
            for m in self.meetings(dt1) {
                if self.stepped[m.a] || self.stepped[m.b] {
                    continue;
                }
                let (aa, ab) = (held(self, m.a), held(self, m.b));
                let fly =
                    |x: DVec2, v: DVec2, a: DVec2| (x + v * m.t + 0.5 * a * m.t * m.t, v + a * m.t);
                let (xa, va) = fly(self.positions[m.a], self.velocities[m.a], aa);
                let (xb, vb) = fly(self.positions[m.b], self.velocities[m.b], ab);
                let d = self.periodic(xb - xa);
                if d.length() == 0.0 {
                    // Two centres at one point have no normal: they pass (never seen in a run).
                    continue;
                }
                let normal = d / d.length();
                let w = vb - va;
                let (ma, mb) = (self.masses[m.a], self.masses[m.b]);
                let m_eff = ma * mb / (ma + mb);
                let (ra, rb) = (self.radii[m.a], self.radii[m.b]);
                self.events.begins.push(ContactBegin {
                    grain: m.a,
                    partner: Touched::Grain(m.b),
                    normal_speed: -w.dot(normal),
                    r_eff: ra * rb / (ra + rb),
                    m_eff,
                    time: self.time + m.t,
                });
                let spin_slip = self.spins[m.a] * ra + self.spins[m.b] * rb;
                let j = collision_impulse(normal, w, spin_slip, m_eff, law);
                let (dwa, dwb) = spin_kicks(normal, j, (ra, ma), (rb, mb));
                self.spins[m.a] += dwa;
                self.spins[m.b] += dwb;
                self.stepped[m.a] = true;
                self.stepped[m.b] = true;
                let left = dt1 - m.t;
                report.contact_impulse += self.step_from(m.a, xa, va + j / ma, left, dt1, aa);
                report.contact_impulse += self.step_from(m.b, xb, vb - j / mb, left, dt1, ab);
                report.particle_steps += 2;
            }
        }
        for i in 0..n {
            if self.resting[i] || self.stepped[i] {
                continue;
            }
            let a = held(self, i);
            let (y, vy) = (self.positions[i].y, self.velocities[i].y);
            if crossing(y, vy, a.y, surface + self.radii[i], dt1).is_some() {
                self.stepped[i] = true;
                report.contact_impulse += self.step_impacting(i, dt1, a);
                report.particle_steps += 1;
            }
        }
        // Ejecta pushed during the loop are stepped (they start at the end of the step).
        for i in 0..self.len() {
            if !self.resting[i] && !self.stepped[i] {
                self.free.push(i as u32);
            }
        }
        report.moved = self.free.len() + self.stepped.iter().filter(|s| **s).count();
        report.substeps = 0;
        self.time += dt1;
        Ok(report)
    }

    fn was_stepped(&self, i: usize) -> bool {
        self.stepped[i]
    }

    fn free_grains(&self) -> &[u32] {
        &self.free
    }

    fn set_free_grain(&mut self, i: usize, position: DVec2, velocity: DVec2) -> Result<()> {
        if !(position.is_finite() && velocity.is_finite()) {
            return Err(Error::NonFiniteFlight { grain: i });
        }
        self.positions[i] = self.wrap(position);
        self.velocities[i] = velocity;
        Ok(())
    }

    fn drain_events(&mut self) -> BedEvents {
        std::mem::take(&mut self.events)
    }

    fn reports_overlaps(&self) -> bool {
        false
    }

    fn state(&self) -> BedState {
        BedState::Splash(SplashBedState {
            function: self.setup.identity.clone(),
            positions: self.positions.clone(),
            velocities: self.velocities.clone(),
            spins: self.spins.clone(),
            radii: self.radii.clone(),
            resting: self.resting.clone(),
            impacts: self.impacts,
            coverage: self.coverage,
            time: self.time,
            surface: self.setup.surface,
            bed_radii: self.setup.bed_radii.clone(),
        })
    }

    fn splash_coverage(&self) -> Option<CoverageCounts> {
        Some(self.coverage)
    }
}

#[cfg(test)]
mod tests;
