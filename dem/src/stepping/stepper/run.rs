//! A run of the stepper: rebuild if needed, the first half kick, then per step the pair pass, the
//! events, the grain pass and a rebuild when grains drifted, woke or fell asleep; and the saved
//! state (export and import) of [`StepperState`].

use super::ContactStepper;
use crate::contact::{NormalLaw, RollingLaw, TangentialLaw, reduced_mass, reduced_radius};
use crate::error::DemError;
use crate::report::AdvanceReport;
use crate::stepping::passes::{GrainPass, PairPass};
use crate::stepping::plan::{ErasedStepper, RunPlan, StepperState};
use crate::stepping::records::{
    CHUNK, INDEX_MASK, ON_WALL, PairState, PairStateOf, StepConstants, reverse,
};
use crate::storage::WorldStorage;
use glam::DVec2;

impl<N: NormalLaw, T: TangentialLaw, R: RollingLaw> ContactStepper<N, T, R> {
    fn n_chunks(&self) -> usize {
        self.n_mobile.div_ceil(CHUNK).max(1)
    }

    fn pair_pass(&mut self, c: StepConstants<N, T, R>) {
        let ctx = PairPass {
            c,
            bodies: &self.bodies,
            wake: &self.wake,
            row_start: &self.row_start,
            acc_start: &self.acc_start,
            pair_code: &self.pair_code,
            pair_a: &self.pair_a,
            pair_dest: &self.pair_dest,
            n_mob: self.n_mobile,
        };
        let nc = self.n_chunks();
        ctx.rec(
            0,
            nc,
            &mut self.acc,
            &mut self.pair_state,
            &mut self.chunk_outputs[..nc],
        );
    }

    fn grain_pass(&mut self, c: StepConstants<N, T, R>, last: bool, kick_only: bool) {
        let ctx = GrainPass {
            c,
            acc: &self.acc,
            acc_start: &self.acc_start,
            cross_start: &self.cross_start,
            cross: &self.cross,
            last,
            kick_only,
        };
        let nc = self.n_chunks();
        let n = self.n_mobile;
        ctx.rec(
            0,
            nc,
            &mut self.bodies[..n],
            &mut self.mob,
            &mut self.floor_contacts,
            &mut self.total,
            &mut self.chunk_outputs[..nc],
        );
    }
}

impl<N: NormalLaw, T: TangentialLaw, R: RollingLaw> ErasedStepper for ContactStepper<N, T, R> {
    fn run(
        &mut self,
        store: &mut WorldStorage,
        plan: &RunPlan<'_>,
        rep: &mut AdvanceReport,
    ) -> Result<(), DemError> {
        let c = self.consts(store, plan.dt);
        rep.dt = plan.dt;
        let same_set = self.valid
            && !self.stale
            && !store.positions_edited
            && self.mobile_ids.as_slice() == plan.active;
        // A changed set is patched (`requery.rs`); a grain past half a skin rebuilds in full,
        // which gives every grain its whole skin again.
        if !same_set || self.refresh(store, c.half_skin_sq) {
            self.build(store, plan.active, plan, false, !same_set);
            rep.rebuilds += 1;
        } else {
            let gravity = store.params.gravity();
            for k in 0..self.n_mobile {
                let g = self.global[k] as usize;
                let ext = plan.external.get(g).copied().unwrap_or(DVec2::ZERO);
                self.mob[k].a_const = gravity + ext * store.grains.inv_mass[g];
            }
        }
        rep.contact_active = rep.contact_active.max(self.n_mobile);
        if self.n_mobile == 0 {
            store.time += plan.dt * plan.steps as f64;
            store.step += plan.steps;
            rep.substeps += plan.steps as u32;
            return Ok(());
        }
        // First half kick and drift.
        self.grain_pass(c, false, true);
        for s in &self.chunk_outputs[..self.n_chunks()] {
            rep.contact_impulse += s.impulse;
        }
        if self.chunk_outputs.iter().any(|s| s.rebuild) {
            self.write_back(store);
            let mobile = self.mobile_ids.clone();
            self.build(store, &mobile, plan, false, false);
            rep.rebuilds += 1;
        }
        for s in 0..plan.steps {
            let last = s + 1 == plan.steps;
            let time = store.time + plan.dt;
            self.pair_pass(c);
            let (fail, worst, wake_rebuild) = self.collect(store, rep, time);
            if let Some(f) = fail {
                return Err(self.failure(store, f, plan.dt));
            }
            rep.worst_overlap_ratio = rep.worst_overlap_ratio.max(worst);
            self.grain_pass(c, last, false);
            let (fail, worst, drift_rebuild) = self.collect(store, rep, time);
            if let Some(f) = fail {
                return Err(self.failure(store, f, plan.dt));
            }
            rep.worst_overlap_ratio = rep.worst_overlap_ratio.max(worst);
            rep.particle_steps += (self.n_mobile - self.n_frozen) as u64;
            rep.substeps += 1;
            store.time = time;
            store.step += 1;
            if !last && (drift_rebuild || wake_rebuild || !self.woken.is_empty()) {
                self.write_back(store);
                let mobile = self.next_mobile();
                self.build(store, &mobile, plan, true, !drift_rebuild);
                rep.rebuilds += 1;
                rep.contact_active = rep.contact_active.max(self.n_mobile);
            }
        }
        self.write_back(store);
        self.woken.clear();
        rep.contact_impulse += std::mem::take(&mut self.build_impulse);
        Ok(())
    }

    fn contacts(&self) -> (usize, usize) {
        if !self.valid {
            return (0, 0);
        }
        let grain = self
            .pair_state
            .iter()
            .filter(|s| s.max_overlap >= 0.0)
            .count();
        let wall = self.mob.iter().filter(|m| m.flags & ON_WALL != 0).count();
        (grain, wall)
    }

    fn neighbour_pairs(&self) -> usize {
        self.pair_b.len()
    }

    fn invalidate(&mut self) {
        // Keep the history: the next build carries it over by world ids.
        self.stale = true;
    }

    fn export(&self) -> StepperState {
        let mut contacts = Vec::new();
        // History as seen from the lower world id (the owner of a list pair is the lower ws
        // index, of a dormant one the lower world id).
        let oriented = |st: &PairStateOf<N, T, R>, flip: bool| {
            let mut st = *st;
            if flip {
                reverse::<N, T, R>(&mut st);
            }
            (T::history(&st.tangential), R::history(&st.rolling))
        };
        if self.valid {
            for (l, st) in self.pair_state.iter().enumerate() {
                if st.max_overlap >= 0.0 {
                    let ga = self.global[self.pair_a[l] as usize];
                    let gb = self.global[(self.pair_code[l] & INDEX_MASK) as usize];
                    let (history, rolling) = oriented(st, ga > gb);
                    contacts.push((ga.min(gb), ga.max(gb), st.max_overlap, history, rolling));
                }
            }
        }
        for (&(a, b), st) in &self.dormant {
            let (history, rolling) = oriented(st, false);
            contacts.push((a, b, st.max_overlap, history, rolling));
        }
        contacts.sort_unstable_by_key(|c| (c.0, c.1));
        let list = self.valid.then(|| {
            let mut build: Vec<(u32, DVec2)> = (0..self.n_mobile)
                .map(|k| (self.global[k], self.mob[k].build))
                .collect();
            build.sort_unstable_by_key(|b| b.0);
            build.into_iter().unzip()
        });
        StepperState {
            contacts,
            list,
            rebuild_pending: self.stale,
        }
    }

    fn import(&mut self, store: &mut WorldStorage, state: &StepperState) {
        self.valid = false;
        self.dormant.clear();
        let gr = &store.grains;
        for &(a, b, max_overlap, history, rolling_history) in &state.contacts {
            let (ga, gb) = (a as usize, b as usize);
            let m_eff = reduced_mass(gr.mass[ga], gr.mass[gb]);
            let r_eff = reduced_radius(gr.radius[ga], gr.radius[gb]);
            let mut tangential = self.tangential.contact(r_eff, m_eff);
            T::set_history(&mut tangential, history);
            let mut rolling = self.pair_rolling(gr, ga, gb, r_eff);
            R::set_history(&mut rolling, rolling_history);
            self.dormant.insert(
                (a, b),
                PairState {
                    max_overlap,
                    normal: self.normal.pair(r_eff, m_eff),
                    tangential,
                    rolling,
                },
            );
        }
        if let Some((mobile, build)) = &state.list {
            // Build from the positions of the original build: the same list, the same order.
            let now: Vec<DVec2> = mobile
                .iter()
                .map(|&g| store.grains.pos[g as usize])
                .collect();
            for (&g, &p) in mobile.iter().zip(build) {
                store.grains.pos[g as usize] = p;
            }
            let n = store.grains.len();
            store.moved_nlist.mark_all(n);
            let plan = RunPlan {
                active: mobile,
                external: &[],
                steps: 0,
                dt: store.params.dt(),
            };
            self.build(store, mobile, &plan, false, false);
            for (&g, &p) in mobile.iter().zip(&now) {
                store.grains.pos[g as usize] = p;
            }
        }
        self.stale = state.rebuild_pending;
    }
}
