//! The build of the working set and its neighbour list: broad phase, cell order, the CSR list,
//! the carry-over of contact history (from the old list by row scans, else from the dormant
//! store), the pass order and the accumulator slots of the cross-chunk shares.

use super::ContactStepper;
use super::requery::near_image;
use crate::broad_phase::{PairQuery, Role};
use crate::contact::{
    NormalLaw, RollingLaw, TangentialLaw, reduced_mass, reduced_radius, rolling_inertia_wall,
};
use crate::stepping::plan::RunPlan;
use crate::stepping::records::{
    AT_REST, Acc, Body, CHUNK, ChunkEvent, ChunkOutput, FloorContact, INDEX_MASK, Mobile, NONE,
    ON_WALL, PairState, reverse,
};
use crate::storage::WorldStorage;
use glam::DVec2;

impl<N: NormalLaw, T: TangentialLaw, R: RollingLaw> ContactStepper<N, T, R> {
    /// Builds the working set and neighbour list for the mobile grains `mobile` (world ids,
    /// ascending), carrying the contact history over from the previous list. With `kick` (a build
    /// in the middle of a run), grains new to the set get the half kick and drift they missed.
    /// With `patch`, only the grains whose reference changed are searched when that is cheaper
    /// (`requery.rs`); the list is the same either way, for the same references.
    pub(super) fn build(
        &mut self,
        store: &mut WorldStorage,
        mobile: &[u32],
        plan: &RunPlan<'_>,
        kick: bool,
        patch: bool,
    ) {
        let n_world = store.grains.len();
        let length = store.params.scene().length;
        let cell = store.params.cell_size();

        // Keep the old list for the history carry-over.
        std::mem::swap(&mut self.old_global, &mut self.global);
        std::mem::swap(&mut self.old_row_start, &mut self.row_start);
        std::mem::swap(&mut self.old_pair_b, &mut self.pair_b);
        std::mem::swap(&mut self.old_state, &mut self.pair_state);
        std::mem::swap(&mut self.old_loop_of_csr, &mut self.loop_of_csr);
        let old_n_mobile = if self.valid { self.n_mobile } else { 0 };
        if !self.valid {
            self.old_global.clear();
            self.old_row_start.clear();
            self.old_row_start.push(0);
            self.old_pair_b.clear();
            self.old_state.clear();
            self.old_loop_of_csr.clear();
        }
        self.ws_of_world.resize(n_world, NONE);
        self.old_ws_of_world.resize(n_world, NONE);
        for (k, &g) in self.old_global.iter().enumerate() {
            self.old_ws_of_world[g as usize] = k as u32;
        }

        self.ref_pos.resize(n_world, DVec2::ZERO);
        // The pairs: from the previous list and a search for the few grains whose reference
        // changed when that is exact and cheaper (see `requery.rs`), else a full broad phase.
        let partial = patch
            && self.valid
            && !self.stale
            && !store.positions_edited
            && self.partial_pairs(store, mobile, old_n_mobile);
        if !partial {
            self.full_pairs(store, mobile);
        }
        let gr = &store.grains;
        store.positions_edited = false;

        // Working-set order: mobile grains by cell (row-major), then the sleeping grains they
        // touch, by cell. The key depends only on positions, so both broad phases give the same
        // order (and the same trajectory, bit for bit).
        let nx = ((length / cell).floor() as u64).max(1);
        let key = |p: DVec2| -> u64 {
            let col = ((p.x.rem_euclid(length) / length * nx as f64) as u64).min(nx - 1);
            let row = (p.y / cell).max(0.0) as u64;
            (row * nx + col) << 32
        };
        self.keyed.clear();
        self.keyed.extend(
            mobile
                .iter()
                .map(|&g| (key(self.ref_pos[g as usize]) | g as u64, g)),
        );
        self.keyed.sort_unstable();
        self.global.clear();
        self.global.extend(self.keyed.iter().map(|&(_, g)| g));
        self.n_mobile = self.global.len();
        for &g in mobile {
            self.ws_of_world[g as usize] = 0; // mobile
        }
        self.keyed.clear();
        for p in &self.pairs {
            for &g in p {
                // A sleeping partner, listed once (a restored world's first build may integrate a
                // grain that fell asleep since the saved build: it is mobile).
                if gr.asleep[g as usize] && self.ws_of_world[g as usize] == NONE {
                    self.ws_of_world[g as usize] = 0; // listed
                    self.ref_pos[g as usize] = gr.pos[g as usize];
                    self.keyed.push((key(gr.pos[g as usize]) | g as u64, g));
                }
            }
        }
        self.keyed.sort_unstable();
        self.global.extend(self.keyed.iter().map(|&(_, g)| g));
        for (k, &g) in self.global.iter().enumerate() {
            self.ws_of_world[g as usize] = k as u32;
        }
        let n_mob = self.n_mobile;

        // Neighbour list: counting sort of the pairs by their lower ws index, rows sorted.
        self.row_start.clear();
        self.row_start.resize(n_mob + 1, 0);
        for p in &self.pairs {
            let (a, b) = (
                self.ws_of_world[p[0] as usize],
                self.ws_of_world[p[1] as usize],
            );
            self.row_start[a.min(b) as usize + 1] += 1;
        }
        for k in 0..n_mob {
            self.row_start[k + 1] += self.row_start[k];
        }
        let n_pairs = self.pairs.len();
        self.pair_b.clear();
        self.pair_b.resize(n_pairs, 0);
        self.cursor.clear();
        self.cursor.extend_from_slice(&self.row_start[..n_mob]);
        for p in &self.pairs {
            let (a, b) = (
                self.ws_of_world[p[0] as usize],
                self.ws_of_world[p[1] as usize],
            );
            let c = &mut self.cursor[a.min(b) as usize];
            self.pair_b[*c as usize] = a.max(b);
            *c += 1;
        }
        for k in 0..n_mob {
            let (s, e) = (self.row_start[k] as usize, self.row_start[k + 1] as usize);
            self.pair_b[s..e].sort_unstable();
        }
        // Contact state (CSR order): from the old list (row scan), else from the dormant store,
        // else fresh.
        self.carried.clear();
        self.carried.resize(self.old_pair_b.len(), false);
        self.csr_state.clear();
        self.csr_state.reserve(n_pairs);
        for a in 0..n_mob {
            let ga = self.global[a] as usize;
            for p in self.row_start[a] as usize..self.row_start[a + 1] as usize {
                let gb = self.global[self.pair_b[p] as usize] as usize;
                let (oa, ob) = (self.old_ws_of_world[ga], self.old_ws_of_world[gb]);
                // The history is the displacement of the owner relative to the partner: it is
                // reversed when the other grain owned the contact before (ws order changes).
                let mut found = None;
                if oa != NONE && ob != NONE {
                    let (lo, hi) = (oa.min(ob) as usize, oa.max(ob));
                    if lo < old_n_mobile {
                        let (s, e) = (
                            self.old_row_start[lo] as usize,
                            self.old_row_start[lo + 1] as usize,
                        );
                        if let Ok(i) = self.old_pair_b[s..e].binary_search(&hi) {
                            let mut st = self.old_state[self.old_loop_of_csr[s + i] as usize];
                            if lo != oa as usize {
                                reverse::<N, T, R>(&mut st);
                            }
                            found = Some(st);
                            self.carried[s + i] = true;
                        }
                    }
                }
                if found.is_none() && !self.dormant.is_empty() {
                    // Dormant contacts are stored as owned by the lower world id.
                    found = self
                        .dormant
                        .remove(&(ga.min(gb) as u32, ga.max(gb) as u32))
                        .map(|mut st| {
                            if ga > gb {
                                reverse::<N, T, R>(&mut st);
                            }
                            st
                        });
                }
                let st = found.unwrap_or_else(|| {
                    let m_eff = reduced_mass(gr.mass[ga], gr.mass[gb]);
                    let r_eff = reduced_radius(gr.radius[ga], gr.radius[gb]);
                    PairState {
                        max_overlap: -1.0,
                        normal: self.normal.pair(r_eff, m_eff),
                        tangential: self.tangential.contact(r_eff, m_eff),
                        rolling: self.pair_rolling(gr, ga, gb, r_eff),
                    }
                });
                self.csr_state.push(st);
            }
        }
        // Touching contacts that left the list (both grains asleep now) keep their state.
        for lo in 0..old_n_mobile {
            for p in self.old_row_start[lo] as usize..self.old_row_start[lo + 1] as usize {
                let mut st = self.old_state[self.old_loop_of_csr[p] as usize];
                if !self.carried[p] && st.max_overlap >= 0.0 {
                    let (ga, gb) = (
                        self.old_global[lo],
                        self.old_global[self.old_pair_b[p] as usize],
                    );
                    if ga > gb {
                        reverse::<N, T, R>(&mut st);
                    }
                    self.dormant.insert((ga.min(gb), ga.max(gb)), st);
                }
            }
        }

        // Pass order and partner images. Groups within a chunk: touching with a mobile partner,
        // touching with a sleeping one, not touching. Images are fixed until the next build (no
        // grain moves half a skin meanwhile, and the working set keeps unwrapped coordinates).
        let n_chunks = n_mob.div_ceil(CHUNK).max(1);
        self.group.clear();
        self.group.resize(n_pairs, 0);
        self.pair_code.clear();
        self.pair_code.resize(n_pairs, 0);
        for a in 0..n_mob {
            let pa = self.ref_pos[self.global[a] as usize];
            let ra = gr.radius[self.global[a] as usize];
            for p in self.row_start[a] as usize..self.row_start[a + 1] as usize {
                let b = self.pair_b[p];
                let gb = self.global[b as usize] as usize;
                let pb = self.ref_pos[gb];
                let dx = pa.x - pb.x;
                let image = if dx < -0.5 * length {
                    1
                } else if dx > 0.5 * length {
                    2
                } else {
                    0
                };
                let d = DVec2::new(dx + [0.0, length, -length][image as usize], pa.y - pb.y);
                let touching = d.length_squared() < (ra + gr.radius[gb]).powi(2);
                self.group[p] = match (touching, (b as usize) < n_mob) {
                    (true, true) => 0,
                    (true, false) => 1,
                    (false, _) => 2,
                };
                self.pair_code[p] = b | image << 30;
            }
        }
        self.loop_of_csr.clear();
        self.loop_of_csr.resize(n_pairs, 0);
        for c in 0..n_chunks {
            let (k0, k1) = ((c * CHUNK).min(n_mob), ((c + 1) * CHUNK).min(n_mob));
            let (p0, p1) = (self.row_start[k0] as usize, self.row_start[k1] as usize);
            let mut pos = p0;
            for g in 0..3u8 {
                for p in p0..p1 {
                    if self.group[p] == g {
                        self.loop_of_csr[p] = pos as u32;
                        pos += 1;
                    }
                }
            }
        }
        // Loop-ordered pair arrays and the accumulator slots.
        let mut codes = std::mem::take(&mut self.cursor);
        codes.clear();
        codes.resize(n_pairs, 0);
        self.pair_a.clear();
        self.pair_a.resize(n_pairs, 0);
        self.pair_state.clear();
        self.pair_state.resize(n_pairs, PairState::default());
        for a in 0..n_mob {
            for p in self.row_start[a] as usize..self.row_start[a + 1] as usize {
                let l = self.loop_of_csr[p] as usize;
                codes[l] = self.pair_code[p];
                self.pair_a[l] = a as u32;
                self.pair_state[l] = self.csr_state[p];
            }
        }
        std::mem::swap(&mut codes, &mut self.pair_code);
        self.cursor = codes;
        self.pair_dest.clear();
        self.pair_dest.resize(n_pairs, 0);
        self.acc_start.clear();
        self.acc_start.push(0);
        // cursor[b]: shares of grain b from other chunks, counted then listed.
        self.cursor.clear();
        self.cursor.resize(n_mob + 1, 0);
        for c in 0..n_chunks {
            let (k0, k1) = ((c * CHUNK).min(n_mob), ((c + 1) * CHUNK).min(n_mob));
            let (p0, p1) = (self.row_start[k0] as usize, self.row_start[k1] as usize);
            let mut slot = (k1 - k0) as u32;
            for l in p0..p1 {
                let b = (self.pair_code[l] & INDEX_MASK) as usize;
                if b < k1 {
                    self.pair_dest[l] = (b - k0) as u32;
                } else if b < n_mob {
                    self.pair_dest[l] = slot;
                    self.cursor[b + 1] += 1;
                    slot += 1;
                }
            }
            // Sleeping partners' shares go to one sink slot.
            for l in p0..p1 {
                if (self.pair_code[l] & INDEX_MASK) as usize >= n_mob {
                    self.pair_dest[l] = slot;
                }
            }
            let start = *self.acc_start.last().unwrap();
            self.acc_start.push(start + slot + 1);
        }
        for k in 0..n_mob {
            self.cursor[k + 1] += self.cursor[k];
        }
        // (grain, slot) entries grouped by the grain's chunk, grains ascending, each grain's
        // slots in (source chunk, pass order).
        self.cross.clear();
        self.cross.resize(self.cursor[n_mob] as usize, [0, 0]);
        let mut fill = self.cursor.clone();
        for c in 0..n_chunks {
            let (k0, k1) = ((c * CHUNK).min(n_mob), ((c + 1) * CHUNK).min(n_mob));
            let (p0, p1) = (self.row_start[k0] as usize, self.row_start[k1] as usize);
            for l in p0..p1 {
                let b = (self.pair_code[l] & INDEX_MASK) as usize;
                if b >= k1 && b < n_mob {
                    self.cross[fill[b] as usize] =
                        [(b % CHUNK) as u32, self.acc_start[c] + self.pair_dest[l]];
                    fill[b] += 1;
                }
            }
        }
        self.cross_start.clear();
        for c in 0..=n_chunks {
            self.cross_start.push(self.cursor[(c * CHUNK).min(n_mob)]);
        }
        self.acc.clear();
        self.acc
            .resize(*self.acc_start.last().unwrap() as usize, Acc::default());

        // Bodies and mobile state.
        let gravity = store.params.gravity();
        self.bodies.clear();
        self.wake.clear();
        self.mob.clear();
        self.floor_contacts.clear();
        self.total.clear();
        let mut fresh = std::mem::take(&mut self.cursor);
        fresh.clear();
        for (k, &g) in self.global.iter().enumerate() {
            let gi = g as usize;
            if k < n_mob {
                self.bodies.push(Body {
                    pos: near_image(gr.pos[gi], self.ref_pos[gi], length),
                    vel: gr.vel[gi],
                    omega: gr.omega[gi],
                    radius: gr.radius[gi],
                });
                self.wake.push(f64::INFINITY);
                let ext = plan.external.get(gi).copied().unwrap_or(DVec2::ZERO);
                self.mob.push(Mobile {
                    a_const: gravity + ext * gr.inv_mass[gi],
                    inv_mass: gr.inv_mass[gi],
                    inv_inertia: gr.inv_inertia[gi],
                    theta: gr.theta[gi],
                    build: self.ref_pos[gi],
                    quiet: gr.quiet[gi] as f32,
                    flags: if gr.at_rest[gi] { AT_REST } else { 0 }
                        | if gr.wall_overlap[gi] >= 0.0 {
                            ON_WALL
                        } else {
                            0
                        },
                });
                let mut wall = self.tangential.contact(gr.radius[gi], gr.mass[gi]);
                T::set_history(&mut wall, gr.wall_hist[gi]);
                let mut wall_rolling = self.rolling.contact(
                    gr.radius[gi],
                    rolling_inertia_wall(gr.mass[gi], gr.radius[gi]),
                );
                R::set_history(&mut wall_rolling, gr.wall_roll[gi]);
                self.floor_contacts.push(FloorContact {
                    wall_law: self.normal.pair(gr.radius[gi], gr.mass[gi]),
                    wall,
                    wall_rolling,
                    wall_overlap: gr.wall_overlap[gi],
                    sleep_wake_speed: self.wake_speed(store, gi),
                });
                self.total.push(Acc {
                    f: gr.f_contact[gi],
                    t: gr.t_contact[gi],
                });
                let o = self.old_ws_of_world[gi];
                if kick && !(o != NONE && (o as usize) < old_n_mobile) {
                    fresh.push(k as u32);
                }
            } else {
                self.bodies.push(Body {
                    pos: gr.pos[gi],
                    vel: DVec2::ZERO,
                    omega: 0.0,
                    radius: gr.radius[gi],
                });
                self.wake.push(self.wake_speed(store, gi));
            }
        }
        // Reset the world -> ws maps for the next build.
        for &g in &self.old_global {
            self.old_ws_of_world[g as usize] = NONE;
        }
        for &g in &self.global {
            self.ws_of_world[g as usize] = NONE;
        }
        self.mobile_ids.clear();
        self.mobile_ids.extend_from_slice(mobile);
        self.n_frozen = 0;
        self.valid = true;
        self.stale = false;
        self.chunk_outputs
            .resize_with(n_chunks, ChunkOutput::default);
        for (c, s) in self.chunk_outputs.iter_mut().enumerate() {
            let (k0, k1) = ((c * CHUNK).min(n_mob), ((c + 1) * CHUNK).min(n_mob));
            let pairs = (self.row_start[k1] - self.row_start[k0]) as usize;
            let need = pairs.max(2 * (k1 - k0)) + 1;
            if s.buf.len() < need {
                s.buf.resize(need, ChunkEvent::Wake { k: 0 });
            }
        }

        // GrainArrays that joined mid-run (woken) get the half kick and drift of this step.
        let (dt, h) = (plan.dt, 0.5 * plan.dt);
        for &k in &fresh {
            let k = k as usize;
            let (m, b, a) = (&mut self.mob[k], &mut self.bodies[k], &self.total[k]);
            let acc = a.f * m.inv_mass + m.a_const;
            b.vel += acc * h;
            self.build_impulse += a.f * h;
            b.omega += a.t * m.inv_inertia * h;
            b.pos += b.vel * dt;
            m.theta += b.omega * dt;
        }
        self.cursor = fresh;
    }

    /// The pairs of a full build (every mobile grain queried, its reference set to where it is),
    /// into `self.pairs`.
    fn full_pairs(&mut self, store: &mut WorldStorage, mobile: &[u32]) {
        // Broad phase: mobile grains query, sleeping grains are targets, the rest is ignored.
        let gr = &store.grains;
        store.roles.clear();
        store.roles.extend(
            gr.asleep
                .iter()
                .map(|&s| if s { Role::Target } else { Role::Ignore }),
        );
        for &g in mobile {
            store.roles[g as usize] = Role::Query;
        }
        skin_pairs(store, mobile, &mut self.pairs);
        for &g in mobile {
            self.ref_pos[g as usize] = store.grains.pos[g as usize];
        }
    }
}

/// The broad phase of the neighbour list: the pairs of `queries` with the grains `store.roles`
/// marks (set by the caller), every grain enlarged by half the skin, into `out`; the broad
/// phase's hint of the grains moved since its last search is used up.
pub(super) fn skin_pairs(store: &mut WorldStorage, queries: &[u32], out: &mut Vec<[u32; 2]>) {
    let half_skin = 0.5 * store.params.skin();
    let gr = &store.grains;
    store.extents.clear();
    store
        .extents
        .extend(gr.radius.iter().map(|r| r + half_skin));
    let q = PairQuery {
        length: store.params.scene().length,
        positions: &gr.pos,
        extents: &store.extents,
        roles: &store.roles,
        queries,
        max_extent: store.params.scene().r_max + half_skin,
        moved: store.moved_nlist.hint(),
    };
    store.nlist_bp.find_pairs(&q, out);
    store.moved_nlist.clear();
}
