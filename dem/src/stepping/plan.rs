//! What the world facade asks of a stepper, with the laws' types erased: the run it is asked to do
//! ([`RunPlan`]), the trait ([`ErasedStepper`]) and the part of a saved world that lives in the
//! stepper ([`StepperState`]).
//!
//! The world holds its stepper as a `Box<dyn ErasedStepper>`: one virtual call per advance, and
//! the monomorphised hot loops behind it (STYLE: dyn at the stage level, generics in hot loops).

use crate::error::DemError;
use crate::report::AdvanceReport;
use crate::storage::WorldStorage;
use glam::DVec2;

/// What a run is asked to do.
pub(crate) struct RunPlan<'a> {
    /// GrainArrays to integrate (world ids, ascending).
    pub active: &'a [u32],
    /// External force per grain (empty: none).
    pub external: &'a [DVec2],
    pub steps: u64,
    pub dt: f64,
}

/// The contact stepper as the world sees it: one monomorphised [`ContactStepper`] per law
/// combination behind one object-safe trait, so that `World` is not generic over the laws.
/// (Formerly `Engine`; the name now says what it is: a stepper with its law types erased.)
///
/// [`ContactStepper`]: crate::stepping::ContactStepper
pub(crate) trait ErasedStepper: Send {
    fn run(
        &mut self,
        store: &mut WorldStorage,
        plan: &RunPlan<'_>,
        rep: &mut AdvanceReport,
    ) -> Result<(), DemError>;
    /// Grain–grain and floor contacts currently touching among the evaluated ones.
    fn contacts(&self) -> (usize, usize);
    /// Forces a rebuild at the next run (the contact history is kept).
    fn invalidate(&mut self);
    /// Pairs in the neighbour list.
    fn neighbour_pairs(&self) -> usize;
    /// What a saved state needs of the stepper: the touching contacts (the current list's and the
    /// dormant ones), the list as last built, and whether a rebuild is pending.
    fn export(&self) -> StepperState;
    /// Rebuilds the stepper of a restored world exactly as the saved one was (see
    /// [`StepperState`]); the world arrays must already hold the restored grains.
    fn import(&mut self, store: &mut WorldStorage, state: &StepperState);
}

/// The part of a saved world that lives in the stepper (formerly `EngineState`).
///
/// A step's force sums run in the order of the neighbour list (working set sorted by cell at the
/// build, fixed chunks), so a restored world continues bit-identically only if its list is the
/// one the original had. The list is a pure function of each integrated grain's reference
/// position (where it was last searched: a full build searches all, a patched one only the grains
/// that changed, see `stepper/requery.rs`), the set of integrated grains and the sleeping ones:
/// saving that set and those positions, and building again from them in full, gives the same
/// list, pass order and chunking, hence the same sums. The contact
/// states are carried by pair identity (world ids), so they land in the right slots whatever the
/// order. Non-touching pairs need no saving: a released contact equals a fresh one (the
/// [`TangentialLaw::release`](crate::contact::TangentialLaw::release) contract: the history is
/// forgotten, the constants come from the pair).
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct StepperState {
    /// Touching contacts `(a, b, max_overlap, history, rolling history)`, `a < b` world ids, the
    /// histories as seen from `a`, sorted by `(a, b)`.
    pub contacts: Vec<(u32, u32, f64, DVec2, f64)>,
    /// The integrated grains of the last build (world ids, ascending) and their positions then;
    /// `None` before the first build.
    pub list: Option<(Vec<u32>, Vec<DVec2>)>,
    /// The next run rebuilds whatever the positions (grains added, woken or edited by hand).
    pub rebuild_pending: bool,
}
