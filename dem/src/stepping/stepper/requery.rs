//! The pairs of a partial rebuild: the previous list's pairs between grains that kept their
//! reference position, plus a search for the few grains whose reference changed.
//!
//! Why. In the coupled run the working set changes every flight step or so (grains land, lift
//! off, fall asleep, are woken mid-run) and a fast grain crosses half the skin every few dozen
//! sub-steps; a full rebuild re-queries every mobile grain in the broad phase, which at a few
//! hundred mobile grains costs as much as the sub-steps between two rebuilds (issue 13, item 4:
//! the grid broad phase was 22 % of the 5 cm strip's wall time at k_n = 200 N/m).
//!
//! What makes it exact. Every mobile grain has a reference position `ref_pos` (its position when
//! it was last queried, [`Mobile::build`](crate::stepping::records::Mobile)); a sleeping grain's
//! is its position. The list always holds exactly the pairs whose *reference* disks, enlarged by
//! half a skin each, overlap, and every mobile grain stays within half a skin of its reference
//! (the passes check it), so no pair outside the list can touch. A full build sets every
//! reference to the current position; a partial one re-queries only the grains whose reference
//! or role changed (`Q`): mobile grains past half a skin, grains new to the mobile set, and
//! grains that fell asleep (now obstacles at a new place). A pair of two grains outside `Q` was
//! found at their current references and stays; a pair with a grain in `Q` is found again here.
//! The list, hence the layout, is therefore a pure function of the references and the sleeping
//! set, whichever way it was found: a restored world that builds in full from the saved
//! references (`StepperState::list`) gets the same list, order and sums as the original.

use super::ContactStepper;
use super::neighbour_list::skin_pairs;
use crate::broad_phase::{Role, within_reach};
use crate::contact::{NormalLaw, RollingLaw, TangentialLaw};
use crate::stepping::records::NONE;
use crate::storage::WorldStorage;
use glam::DVec2;

/// `mark` values (world-indexed, 0 = not in the new working set's mobile part nor in `Q`).
const KEPT: u8 = 1;
const REQUERY_MOBILE: u8 = 2;
const REQUERY_ASLEEP: u8 = 3;

/// A patch also re-queries every kept grain past this share of its half skin. Left at their old
/// references, grains that had used most of their skin crossed it one after the other: with 1.0
/// (in a first version that patched the drift rebuilds too) the 5 cm strip rebuilt for drift 29
/// times per flight step instead of 2.2 (0–0.1 s, measured 2026-12-17); with 0.5 it does so as
/// often as without patches (2.4).
const REQUERY_DRIFT: f64 = 0.5;

/// A partial rebuild re-queries each grain of `Q` against every kept mobile grain by brute force
/// (the kept grains are not at their references, so the grid cannot answer for them): it pays
/// while |Q| is small against the working set. Past this share of the mobile grains, plus a few,
/// a full build is cheaper. On the 5 cm strip (0–0.1 s, measured 2026-12-17 with counters) a
/// patch re-queried 2.4 grains on average (3.7 at k_n = 200 N/m) and none of 2 300 patches hit
/// the bound: it only matters for the rare mass changes.
const MAX_REQUERY_SHARE: usize = 8;
const MAX_REQUERY_MIN: usize = 16;

impl<N: NormalLaw, T: TangentialLaw, R: RollingLaw> ContactStepper<N, T, R> {
    /// The pairs of the list for the mobile set `mobile` (world ids, ascending) from the previous
    /// list (`old_*`, already swapped in by `build`), into `self.pairs`, and the references of the
    /// re-queried mobile grains into `ref_pos`. Returns false, having changed nothing, when a
    /// full build is cheaper (too many grains to re-query).
    pub(super) fn partial_pairs(
        &mut self,
        store: &mut WorldStorage,
        mobile: &[u32],
        old_n_mobile: usize,
    ) -> bool {
        let gr = &store.grains;
        let n_world = gr.len();
        let length = store.params.scene().length;
        let half_skin = 0.5 * store.params.skin();
        // Past half its budget a kept grain is re-queried too (see `REQUERY_DRIFT`).
        let far_sq = (REQUERY_DRIFT * half_skin).powi(2);
        self.mark.resize(n_world, 0);
        self.q_mobile.clear();
        self.q_asleep.clear();
        self.kept.clear();
        for &g in mobile {
            let gi = g as usize;
            let o = self.old_ws_of_world[gi];
            let requery = if o != NONE && (o as usize) < old_n_mobile {
                let r = self.ref_pos[gi];
                (near_image(gr.pos[gi], r, length) - r).length_squared() > far_sq
            } else {
                true
            };
            if requery {
                self.mark[gi] = REQUERY_MOBILE;
                self.q_mobile.push(g);
            } else {
                self.mark[gi] = KEPT;
                self.kept.push(g);
            }
        }
        for &g in &self.old_global[..old_n_mobile] {
            if self.mark[g as usize] == 0 && gr.asleep[g as usize] {
                self.mark[g as usize] = REQUERY_ASLEEP;
                self.q_asleep.push(g);
            }
        }
        let n_q = self.q_mobile.len() + self.q_asleep.len();
        if n_q > mobile.len() / MAX_REQUERY_SHARE + MAX_REQUERY_MIN {
            for &g in mobile.iter().chain(&self.q_asleep) {
                self.mark[g as usize] = 0;
            }
            return false;
        }

        // The previous list's pairs between kept grains: kept mobile ones, and sleeping ones that
        // still sleep (an old partner that is neither has gone free, or is in `Q`).
        let mark = &self.mark;
        let stays = |g: u32| {
            let m = mark[g as usize];
            m == KEPT || (m == 0 && gr.asleep[g as usize])
        };
        self.pairs.clear();
        for lo in 0..old_n_mobile {
            let ga = self.old_global[lo];
            if !stays(ga) {
                continue;
            }
            let (s, e) = (
                self.old_row_start[lo] as usize,
                self.old_row_start[lo + 1] as usize,
            );
            for &b in &self.old_pair_b[s..e] {
                let gb = self.old_global[b as usize];
                if stays(gb) {
                    self.pairs.push([ga.min(gb), ga.max(gb)]);
                }
            }
        }
        // Re-queried mobile grains against the kept mobile ones, at the kept ones' references.
        for &q in &self.q_mobile {
            let (pq, eq) = (gr.pos[q as usize], gr.radius[q as usize] + half_skin);
            for &g in &self.kept {
                let gi = g as usize;
                if within_reach(pq, self.ref_pos[gi], eq, gr.radius[gi] + half_skin, length) {
                    self.pairs.push([q.min(g), q.max(g)]);
                }
            }
        }
        // Grains that fell asleep against every mobile grain (kept ones at their references).
        for &s in &self.q_asleep {
            let (ps, es) = (gr.pos[s as usize], gr.radius[s as usize] + half_skin);
            for &g in mobile {
                let gi = g as usize;
                let p = if mark[gi] == KEPT {
                    self.ref_pos[gi]
                } else {
                    gr.pos[gi]
                };
                if within_reach(ps, p, es, gr.radius[gi] + half_skin, length) {
                    self.pairs.push([s.min(g), s.max(g)]);
                }
            }
        }
        // Re-queried mobile grains among themselves and against the sleeping grains (at their
        // positions, which are their references) in the grid; the kept mobile grains and the
        // re-queried sleeping ones were paired with them above.
        if !self.q_mobile.is_empty() {
            store.roles.clear();
            store
                .roles
                .extend(gr.asleep.iter().zip(mark.iter()).map(|(&s, &m)| {
                    if m == REQUERY_MOBILE {
                        Role::Query
                    } else if s && m == 0 {
                        Role::Target
                    } else {
                        Role::Ignore
                    }
                }));
            skin_pairs(store, &self.q_mobile, &mut self.found);
            self.pairs.extend_from_slice(&self.found);
        }
        for &g in &self.q_mobile {
            self.ref_pos[g as usize] = store.grains.pos[g as usize];
        }
        for &g in mobile.iter().chain(&self.q_asleep) {
            self.mark[g as usize] = 0;
        }
        #[cfg(debug_assertions)]
        self.check_partial_pairs(store, mobile);
        true
    }

    /// Tests (debug builds): the patched pairs are exactly those a full search at the references
    /// finds (brute force, so only for small worlds).
    #[cfg(debug_assertions)]
    fn check_partial_pairs(&self, store: &WorldStorage, mobile: &[u32]) {
        let gr = &store.grains;
        if gr.len() > 4000 {
            return;
        }
        let length = store.params.scene().length;
        let half_skin = 0.5 * store.params.skin();
        let mut is_mobile = vec![false; gr.len()];
        for &g in mobile {
            is_mobile[g as usize] = true;
        }
        let at = |g: usize| {
            if is_mobile[g] {
                self.ref_pos[g]
            } else {
                gr.pos[g]
            }
        };
        let mut want = Vec::new();
        for &a in mobile {
            let a = a as usize;
            for b in 0..gr.len() {
                if b != a
                    && (gr.asleep[b] && !is_mobile[b] || is_mobile[b] && b > a)
                    && within_reach(
                        at(a),
                        at(b),
                        gr.radius[a] + half_skin,
                        gr.radius[b] + half_skin,
                        length,
                    )
                {
                    want.push([a.min(b) as u32, a.max(b) as u32]);
                }
            }
        }
        let mut got = self.pairs.clone();
        want.sort_unstable();
        got.sort_unstable();
        assert_eq!(got, want, "a partial rebuild lost or invented pairs");
    }
}

/// The image of `p` nearest `reference` in x (periodic length `length`): the working set keeps
/// each mobile grain's coordinates unwrapped around its reference, so the passes need no wrap.
#[inline]
pub(super) fn near_image(mut p: DVec2, reference: DVec2, length: f64) -> DVec2 {
    p.x += length * ((reference.x - p.x) / length).round();
    p
}
