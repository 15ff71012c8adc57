//! The multi-rate classifier of DESIGN section 4: per flight step, which awake grains the contact
//! stepper must sub-step ([`Motion::Contact`]) and which the driver's flight integrator may move
//! ([`Motion::Free`]), decided with swept disks in a broad phase of its own.
//!
//! It reads the world's storage (positions, velocities, contacts, the awake set) and writes only
//! its own sets and the moved-grain hints; it knows nothing of the contact laws or the stepper.
//!
//! [`Motion::Contact`]: crate::Motion::Contact
//! [`Motion::Free`]: crate::Motion::Free

use crate::broad_phase::{BroadPhase, PairQuery, Role};
use crate::storage::WorldStorage;
use glam::DVec2;

/// The classifier's broad phase, its query buffers and its result: the free and the
/// contact-active grains of the last advance (formerly fields of `Core` and `World::classify`).
pub(crate) struct MultiRateClassifier {
    broad_phase: Box<dyn BroadPhase>,
    roles: Vec<Role>,
    extents: Vec<f64>,
    pairs: Vec<[u32; 2]>,
    queries: Vec<u32>,
    hit: Vec<bool>,
    /// The grains left to the driver's flight integrator (ascending).
    pub free: Vec<u32>,
    /// The grains to sub-step (ascending).
    pub active: Vec<u32>,
}

impl MultiRateClassifier {
    /// A classifier searching with `broad_phase`.
    pub fn new(broad_phase: Box<dyn BroadPhase>) -> Self {
        Self {
            broad_phase,
            roles: Vec::new(),
            extents: Vec::new(),
            pairs: Vec::new(),
            queries: Vec::new(),
            hit: Vec::new(),
            free: Vec::new(),
            active: Vec::new(),
        }
    }

    /// [`AdvanceMode::BruteForce`](crate::AdvanceMode::BruteForce): every awake grain of `store`
    /// is contact-active, none is free.
    pub fn select_all(&mut self, store: &WorldStorage) {
        self.free.clear();
        self.active.clear();
        self.active.extend_from_slice(&store.awake);
    }

    /// The multi-rate classification of the awake grains of `store` over a flight step `dt1`
    /// under the external forces `ext` (see [`World::advance`]): fills [`Self::free`] and
    /// [`Self::active`], and marks the free grains as moved (the driver moves them).
    ///
    /// [`World::advance`]: crate::World::advance
    pub fn classify(&mut self, store: &mut WorldStorage, dt1: f64, ext: &[DVec2]) {
        let g = &store.grains;
        let n = g.len();
        let gravity = store.params.gravity();
        let margin = store.params.config().flight_margin;
        let accel = |i: usize| {
            let f = ext.get(i).copied().unwrap_or(DVec2::ZERO);
            (gravity + f * g.inv_mass[i]).length()
        };
        // Free candidates: awake grains without contact.
        self.queries.clear();
        self.queries.extend(
            store
                .awake
                .iter()
                .copied()
                .filter(|&i| g.contacts[i as usize] == 0),
        );
        let mut v_kick = store
            .awake
            .iter()
            .filter(|&&i| g.contacts[i as usize] > 0)
            .map(|&i| g.vel[i as usize].length())
            .fold(0.0_f64, f64::max);
        self.roles.clear();
        self.roles.resize(n, Role::Target);
        for &i in &self.queries {
            self.roles[i as usize] = Role::Query;
        }
        self.extents.resize(n, 0.0);
        let mut hit = std::mem::take(&mut self.hit);
        hit.clear();
        hit.resize(n, false);
        if self.queries.is_empty() {
            // Everything awake is in contact: nothing can be free.
            self.free.clear();
            self.active.clear();
            self.active.extend_from_slice(&store.awake);
            self.hit = hit;
            return;
        }
        let mut first = true;
        loop {
            let mut max_extent = 0.0_f64;
            for i in 0..n {
                let r = g.radius[i];
                let half_a = 0.5 * accel(i) * dt1 * dt1;
                let reach = match self.roles[i] {
                    Role::Query => g.vel[i].length() * dt1 + half_a,
                    _ if g.asleep[i] => 2.0 * v_kick * dt1,
                    _ => (g.vel[i].length() + 2.0 * v_kick) * dt1 + half_a,
                } + margin * r;
                let e = r + reach;
                self.extents[i] = e;
                max_extent = max_extent.max(e);
            }
            let q = PairQuery {
                length: store.params.scene().length,
                positions: &g.pos,
                extents: &self.extents,
                roles: &self.roles,
                queries: &self.queries,
                max_extent,
                moved: if first {
                    store.moved_class.hint()
                } else {
                    Some(&[])
                },
            };
            self.broad_phase.find_pairs(&q, &mut self.pairs);
            if first {
                store.moved_class.clear();
                first = false;
            }
            hit.clear();
            hit.resize(n, false);
            for p in &self.pairs {
                for &i in p {
                    if self.roles[i as usize] == Role::Query {
                        hit[i as usize] = true;
                    }
                }
            }
            for &i in &self.queries {
                let i = i as usize;
                // The floor: the swept disk must stay above y = 0.
                if g.pos[i].y - self.extents[i] <= 0.0 {
                    hit[i] = true;
                }
            }
            // A candidate that can reach something is contact-active: from now on a target,
            // which may be kicked as hard as any contact-active grain (2 v_kick), so the next
            // pass must see whether a remaining candidate lies within that reach. (Leaving it
            // a query with its own reach let a grain hit in mid-step fly into a free neighbour
            // that the flight integrator then moved through it: a 57 % overlap in a 2 cm run.)
            let mut changed = false;
            for &i in &self.queries {
                if hit[i as usize] {
                    self.roles[i as usize] = Role::Target;
                    v_kick = v_kick.max(g.vel[i as usize].length());
                    changed = true;
                }
            }
            self.queries.retain(|&i| !hit[i as usize]);
            if !changed || self.queries.is_empty() {
                break;
            }
        }
        self.free.clear();
        self.active.clear();
        for &i in &store.awake {
            if self.roles[i as usize] == Role::Query {
                self.free.push(i);
                // The driver moves it after this advance.
                store.moved_nlist.mark(i);
                store.moved_class.mark(i);
            } else {
                self.active.push(i);
            }
        }
        self.hit = hit;
    }
}
