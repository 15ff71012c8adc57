//! The contact stepper: a compact working set of the grains being integrated, its neighbour list
//! with per-contact history, and the two passes of a velocity-Verlet step.
//!
//! Layout. The working set ("ws") holds the mobile grains first (ws indices 0..n_mobile, sorted by
//! broad-phase cell so that a contact's partner is a few cache lines away), then the sleeping
//! grains they touch (fixed obstacles). Per body, the data a contact reads at random fit in one
//! 48-byte record ([`Body`]); what only the grain's own pass touches is streamed from separate
//! arrays. The neighbour list is a half list in CSR form: row `a` (a mobile grain) holds its
//! partners b > a within R_a + R_b + skin; the per-contact state (history, law constants, largest
//! overlap) is aligned with it, so a rebuild carries the history over with a row scan, never a
//! hash map.
//!
//! A step is two parallel passes over fixed chunks of `CHUNK` mobile grains, with no atomics and no
//! dependence of any sum on the thread count:
//! 1. pair pass (per chunk, rows in order): each pair's force; the row owner sums its pairs in a
//!    register; the partner's share −F goes straight into the partner's accumulator when the
//!    partner is in the same chunk (most pairs: the ws is sorted by cell), into a per-pair slot
//!    when it is in another chunk, and nowhere when it is asleep;
//! 2. grain pass (per chunk): each grain adds the per-pair slots listed for it (a fixed order),
//!    the floor, gravity and the external force, and does the velocity-Verlet half kicks and
//!    drift.
//!
//! The chunk decomposition is a constant, so a grain's force is summed in the same order whatever
//! the number of threads; chunks are visited by `rayon::join` recursion that splits the slices at
//! chunk boundaries (no allocation per step).
//!
//! The files, each using only the ones before it: this one (the stepper's arrays and the small
//! helpers every part needs), `requery.rs` (the pairs of a patched list: the previous list's,
//! and a search for the grains whose reference changed), `neighbour_list.rs` (the build of the
//! working set and the list),
//! `exchange.rs` (copying grains between the world and the working set, turning the chunks'
//! events into the world's), `run.rs` (a run: the passes in order, rebuilds, saving and
//! restoring). The passes themselves are `../passes.rs`, the records `../records.rs`.

mod exchange;
mod neighbour_list;
mod requery;
mod run;

use crate::contact::{NormalLaw, RollingLaw, TangentialLaw, rolling_inertia};
use crate::stepping::records::{
    Acc, Body, ChunkOutput, FloorContactOf, Mobile, PairStateOf, StepConstants,
};
use crate::storage::{GrainArrays, WorldStorage};
use glam::DVec2;
use std::collections::BTreeMap;

/// The contact stepper of one law combination: `N` normal, `T` tangential, `R` rolling, all
/// monomorphised into the passes (the world sees it as an [`ErasedStepper`]). Formerly `Stepper`;
/// the name now says which grains it steps.
///
/// [`ErasedStepper`]: crate::stepping::ErasedStepper
pub(crate) struct ContactStepper<N: NormalLaw, T: TangentialLaw, R: RollingLaw> {
    normal: N,
    tangential: T,
    rolling: R,
    valid: bool,
    /// The world changed under the working set (grains added, woken, put to sleep by hand).
    stale: bool,
    n_mobile: usize,
    n_frozen: usize,
    /// ws index -> world index.
    global: Vec<u32>,
    bodies: Vec<Body>,
    /// Per ws body: the relative normal approach speed above which a contact wakes it (the wake
    /// speed for a sleeping or frozen body, ∞ for an awake one and below the never-wake depth).
    wake: Vec<f64>,
    mob: Vec<Mobile>,
    floor_contacts: Vec<FloorContactOf<N, T, R>>,
    /// Total contact force and torque of each mobile grain at the last evaluation.
    total: Vec<Acc>,
    /// Accumulators of the pair pass, chunk by chunk (`acc_start`): the chunk's own grains, then
    /// one slot per pair whose partner is a mobile grain of another chunk, then a sink for the
    /// shares of sleeping partners.
    acc: Vec<Acc>,
    acc_start: Vec<u32>,
    /// Neighbour list in CSR form (row = lower ws index), for the bookkeeping of builds.
    row_start: Vec<u32>,
    pair_b: Vec<u32>,
    /// Position in the pass order of each CSR pair.
    loop_of_csr: Vec<u32>,
    // The pass visits a chunk's pairs grouped as: touching with a mobile partner, touching with
    // a sleeping one, not touching (at the build), so that its branches are predictable. In that
    // order: the partner (ws index, periodic image in the top two bits, see `INDEX_MASK`), the
    // owner, where the partner's share goes (index in the chunk's accumulators), the state.
    pair_code: Vec<u32>,
    pair_a: Vec<u32>,
    pair_dest: Vec<u32>,
    pair_state: Vec<PairStateOf<N, T, R>>,
    /// Shares from other chunks: per chunk (`cross_start`), (local grain, slot in `acc`) pairs in
    /// a fixed order, added by the grain pass before its per-grain loop (no inner loop there).
    cross_start: Vec<u32>,
    cross: Vec<[u32; 2]>,
    /// World ids of the mobile grains, ascending (to detect a changed active set).
    mobile_ids: Vec<u32>,
    chunk_outputs: Vec<ChunkOutput>,
    dormant: BTreeMap<(u32, u32), PairStateOf<N, T, R>>,
    // Rebuild scratch, kept to avoid reallocating.
    ws_of_world: Vec<u32>,
    old_ws_of_world: Vec<u32>,
    old_global: Vec<u32>,
    old_row_start: Vec<u32>,
    old_pair_b: Vec<u32>,
    old_loop_of_csr: Vec<u32>,
    old_state: Vec<PairStateOf<N, T, R>>,
    csr_state: Vec<PairStateOf<N, T, R>>,
    group: Vec<u8>,
    carried: Vec<bool>,
    pairs: Vec<[u32; 2]>,
    keyed: Vec<(u64, u32)>,
    cursor: Vec<u32>,
    counts: Vec<u32>,
    woken: Vec<u32>,
    /// World-indexed: the reference position of each grain of the working set (see
    /// `requery.rs`): where a mobile grain was last queried, a sleeping grain's position.
    ref_pos: Vec<DVec2>,
    // Partial-rebuild scratch (world-indexed marks, the re-queried and kept grains, grid output).
    mark: Vec<u8>,
    q_mobile: Vec<u32>,
    q_asleep: Vec<u32>,
    kept: Vec<u32>,
    found: Vec<[u32; 2]>,
    /// Contact impulse of the half kicks that grains joining mid-run get in `build` (N s); moved
    /// into the run's report.
    build_impulse: DVec2,
}

impl<N: NormalLaw, T: TangentialLaw, R: RollingLaw> ContactStepper<N, T, R> {
    pub(crate) fn new(normal: N, tangential: T, rolling: R) -> Self {
        Self {
            normal,
            tangential,
            rolling,
            valid: false,
            stale: false,
            n_mobile: 0,
            n_frozen: 0,
            global: Vec::new(),
            bodies: Vec::new(),
            wake: Vec::new(),
            mob: Vec::new(),
            floor_contacts: Vec::new(),
            total: Vec::new(),
            acc: Vec::new(),
            acc_start: vec![0],
            row_start: vec![0],
            pair_b: Vec::new(),
            loop_of_csr: Vec::new(),
            pair_code: Vec::new(),
            pair_a: Vec::new(),
            pair_dest: Vec::new(),
            pair_state: Vec::new(),
            cross_start: vec![0],
            cross: Vec::new(),
            mobile_ids: Vec::new(),
            chunk_outputs: Vec::new(),
            dormant: BTreeMap::new(),
            ws_of_world: Vec::new(),
            old_ws_of_world: Vec::new(),
            old_global: Vec::new(),
            old_row_start: Vec::new(),
            old_pair_b: Vec::new(),
            old_loop_of_csr: Vec::new(),
            old_state: Vec::new(),
            csr_state: Vec::new(),
            group: Vec::new(),
            carried: Vec::new(),
            pairs: Vec::new(),
            keyed: Vec::new(),
            cursor: Vec::new(),
            counts: Vec::new(),
            woken: Vec::new(),
            ref_pos: Vec::new(),
            mark: Vec::new(),
            q_mobile: Vec::new(),
            q_asleep: Vec::new(),
            kept: Vec::new(),
            found: Vec::new(),
            build_impulse: DVec2::ZERO,
        }
    }

    fn consts(&self, store: &WorldStorage, dt: f64) -> StepConstants<N, T, R> {
        let p = &store.params;
        let s = &p.config().sleeping;
        StepConstants {
            normal: self.normal,
            tangential: self.tangential,
            rolling: self.rolling,
            length: p.scene().length,
            dt,
            h: 0.5 * dt,
            half_skin_sq: 0.25 * p.skin() * p.skin(),
            sleep_speed_sq: s.speed * s.speed,
            sleep_time: p.quiet_time() as f32,
            sleeping: s.enabled,
            fail_ratio_floor: 0.25 * p.scene().r_min / p.scene().r_max,
            wake_speed: s.wake_speed,
        }
    }

    /// The rolling state of a fresh contact of world grains `a` and `b` of reduced radius `r_eff`.
    fn pair_rolling(&self, gr: &GrainArrays, a: usize, b: usize, r_eff: f64) -> R::Contact {
        let inertia = rolling_inertia(gr.mass[a], gr.radius[a], gr.mass[b], gr.radius[b]);
        self.rolling.contact(r_eff, inertia)
    }

    /// Wake speed of grain `g` when asleep (∞ below the never-wake depth).
    fn wake_speed(&self, store: &WorldStorage, g: usize) -> f64 {
        if store.grains.pos[g].y < store.never_wake_below {
            f64::INFINITY
        } else {
            store.params.config().sleeping.wake_speed
        }
    }
}
