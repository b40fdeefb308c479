//! An owner's touching pairs waiting to be evaluated in lanes
//! ([`ContactLaw::force_lanes`], for laws with [`ContactLaw::BATCHED`]).
//!
//! The force pass hands each touching pair's contact to the batch instead
//! of calling the law; when the batch is full, and at the end of the row,
//! the law runs on all its lanes at once and the results are added in the
//! order the pairs were pushed, which is the list's order. The lane forms
//! give the scalar form's bits, so every body's force is the same sum, in
//! the same order, as one pair at a time gives.

use contact_laws::{ContactLanes, ContactLaw, LANES, PairContact, PairForces, Space};

/// Up to [`LANES`] touching pairs of one owner.
pub(crate) struct PairBatch<S: Space, L: ContactLaw<S>> {
    lanes: ContactLanes<S>,
    /// Branch lengths of each lane's pair.
    levers: [[f64; 2]; LANES],
    /// Each lane's place in the owner's row and its partner.
    slots: [(u32, u32); LANES],
    history: [L::History; LANES],
}

impl<S: Space, L: ContactLaw<S>> PairBatch<S, L> {
    #[inline(always)]
    pub fn new() -> Self {
        Self {
            lanes: ContactLanes::new(),
            levers: [[0.0; 2]; LANES],
            slots: [(0, 0); LANES],
            history: [L::History::default(); LANES],
        }
    }

    /// Adds the pair at `row` (with partner `j`) and its spring; `true`
    /// when the batch is then full.
    #[inline(always)]
    pub fn push(
        &mut self,
        row: usize,
        j: usize,
        contact: &PairContact<S>,
        history: L::History,
    ) -> bool {
        let l = self.lanes.len();
        self.lanes.push(&contact.input);
        self.levers[l] = contact.levers;
        self.slots[l] = (row as u32, j as u32);
        self.history[l] = history;
        self.lanes.is_full()
    }

    /// Evaluates the pairs waiting, writes their springs back into the
    /// row's `history` and hands each pair's forces to `add` with its
    /// partner, in the order they were pushed; the batch is then empty.
    #[inline(always)]
    pub fn flush(
        &mut self,
        law: &L,
        history: &mut [L::History],
        mut add: impl FnMut(usize, PairForces<S>),
    ) {
        let n = self.lanes.len();
        if n == 0 {
            return;
        }
        let forces = law.force_lanes(&self.lanes, &mut self.history);
        for l in 0..n {
            let (row, j) = self.slots[l];
            history[row as usize] = self.history[l];
            let contact = PairContact {
                input: self.lanes.input(l),
                levers: self.levers[l],
            };
            add(j as usize, contact.forces_of::<L>(&forces.get(l)));
        }
        self.lanes.reuse();
    }
}
