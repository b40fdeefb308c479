//! Contacts in lanes: [`LANES`] contacts at once, in structure-of-arrays
//! form, for [`ContactLaw::force_lanes`].
//!
//! A law evaluated one contact at a time spends most of its time in a few
//! square roots and divisions whose results do not depend on each other
//! across contacts. Laid out by field (`overlap[lane]`, `normal[axis][lane]`,
//! …), the lanes load straight into SIMD registers; the built-in normal laws
//! and dashpots then evaluate all lanes in one pass
//! ([`wide::f64x4`](https://docs.rs/wide): AVX where the build enables it,
//! else two SSE2 halves).
//!
//! **Same numbers.** A lane form performs, lane by lane, the scalar form's
//! operations in the scalar form's order (IEEE addition, multiplication,
//! division and square root, no fused multiply-add), so it gives the same
//! bits as [`ContactLaw::force`]; the crate's property test checks this for
//! every built-in law. A law that gives no lane form (a user's law, the
//! power law's `powf`, the tangential springs) runs through the default,
//! which calls [`ContactLaw::force`] per live lane.

use crate::kind::Kind;
use crate::law::{ContactForce, ContactInput, ContactLaw};
use crate::space::Space;

/// Contacts per batch.
pub const LANES: usize = 4;

/// One value per lane.
pub type Lanes = [f64; LANES];

/// Up to [`LANES`] contacts, field by field. Lanes `len()..LANES` are
/// padding: a benign contact (zero overlap, unit pair diameter and mass)
/// whose results are ignored, so that every lane can be computed without
/// a NaN.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ContactLanes<S: Space> {
    len: usize,
    /// [`ContactInput::overlap`] of each lane.
    pub overlap: Lanes,
    /// [`ContactInput::normal`], component `k` of lane `l` at `[k][l]`
    /// (components past `S::DIM` stay zero).
    pub normal: [Lanes; 3],
    /// [`ContactInput::relative_velocity`], as `normal`.
    pub relative_velocity: [Lanes; 3],
    /// [`ContactInput::relative_spin`] of each lane.
    pub relative_spin: [S::Angular; LANES],
    /// [`ContactInput::pair_diameter`] of each lane.
    pub pair_diameter: Lanes,
    /// [`ContactInput::effective_mass`] of each lane.
    pub effective_mass: Lanes,
    /// [`ContactInput::radii`]: `radii[b][l]` of body `b` in lane `l`.
    pub radii: [Lanes; 2],
    /// [`ContactInput::kinds`]: `kinds[b][l]`.
    pub kinds: [[Kind; LANES]; 2],
    /// [`ContactInput::dt`] of each lane.
    pub dt: Lanes,
}

impl<S: Space> Default for ContactLanes<S> {
    fn default() -> Self {
        Self::new()
    }
}

impl<S: Space> ContactLanes<S> {
    /// No live lane; every lane padding.
    pub fn new() -> Self {
        let mut normal = [[0.0; LANES]; 3];
        normal[S::DIM - 1] = [1.0; LANES];
        Self {
            len: 0,
            overlap: [0.0; LANES],
            normal,
            relative_velocity: [[0.0; LANES]; 3],
            relative_spin: [S::zero_angular(); LANES],
            pair_diameter: [1.0; LANES],
            effective_mass: [1.0; LANES],
            radii: [[0.5; LANES]; 2],
            kinds: [[Kind::GRAIN; LANES]; 2],
            dt: [0.0; LANES],
        }
    }

    /// Live lanes.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no lane is live.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Whether every lane is live.
    pub fn is_full(&self) -> bool {
        self.len == LANES
    }

    /// Puts `contact` in the next lane; `false` (and nothing changed) when
    /// all lanes are live.
    #[inline(always)]
    pub fn push(&mut self, contact: &ContactInput<S>) -> bool {
        let l = self.len;
        if l == LANES {
            return false;
        }
        self.overlap[l] = contact.overlap;
        for k in 0..S::DIM {
            self.normal[k][l] = S::component(&contact.normal, k);
            self.relative_velocity[k][l] = S::component(&contact.relative_velocity, k);
        }
        self.relative_spin[l] = contact.relative_spin;
        self.pair_diameter[l] = contact.pair_diameter;
        self.effective_mass[l] = contact.effective_mass;
        self.radii[0][l] = contact.radii[0];
        self.radii[1][l] = contact.radii[1];
        self.kinds[0][l] = contact.kinds[0];
        self.kinds[1][l] = contact.kinds[1];
        self.dt[l] = contact.dt;
        self.len += 1;
        true
    }

    /// Back to no live lane, every lane padding again.
    pub fn clear(&mut self) {
        *self = Self::new();
    }

    /// Back to no live lane, the old lanes left in place as padding: they
    /// hold contacts that were evaluated once, so they are as safe to
    /// compute as the padding contact, and cheaper than [`Self::clear`].
    #[inline(always)]
    pub fn reuse(&mut self) {
        self.len = 0;
    }

    /// The contact in lane `lane` (padding lanes give the padding contact;
    /// `lane` is taken modulo [`LANES`]).
    #[inline(always)]
    pub fn input(&self, lane: usize) -> ContactInput<S> {
        let l = lane % LANES;
        ContactInput {
            overlap: self.overlap[l],
            normal: S::from_fn(|k| self.normal[k][l]),
            relative_velocity: S::from_fn(|k| self.relative_velocity[k][l]),
            relative_spin: self.relative_spin[l],
            pair_diameter: self.pair_diameter[l],
            effective_mass: self.effective_mass[l],
            radii: [self.radii[0][l], self.radii[1][l]],
            kinds: [self.kinds[0][l], self.kinds[1][l]],
            dt: self.dt[l],
        }
    }
}

/// The forces of a batch, field by field: lane `l`'s
/// [`ContactForce`] is `normal[l]`, `tangential[k][l]`, `torque[l]`.
/// Padding lanes hold zeros.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ForceLanes<S: Space> {
    /// [`ContactForce::normal`] of each lane.
    pub normal: Lanes,
    /// [`ContactForce::tangential`], component `k` of lane `l` at `[k][l]`.
    pub tangential: [Lanes; 3],
    /// [`ContactForce::torque`] of each lane.
    pub torque: [S::Angular; LANES],
}

impl<S: Space> Default for ForceLanes<S> {
    fn default() -> Self {
        Self {
            normal: [0.0; LANES],
            tangential: [[0.0; LANES]; 3],
            torque: [S::zero_angular(); LANES],
        }
    }
}

impl<S: Space> ForceLanes<S> {
    /// Lane `lane`'s force (`lane` modulo [`LANES`]).
    #[inline(always)]
    pub fn get(&self, lane: usize) -> ContactForce<S> {
        let l = lane % LANES;
        ContactForce {
            normal: self.normal[l],
            tangential: S::from_fn(|k| self.tangential[k][l]),
            torque: self.torque[l],
        }
    }

    /// Sets lane `lane`'s force (`lane` modulo [`LANES`]).
    #[inline(always)]
    pub fn set(&mut self, lane: usize, force: &ContactForce<S>) {
        let l = lane % LANES;
        self.normal[l] = force.normal;
        for k in 0..S::DIM {
            self.tangential[k][l] = S::component(&force.tangential, k);
        }
        self.torque[l] = force.torque;
    }
}

/// [`ContactLaw::force_lanes`] one live lane at a time through
/// [`ContactLaw::force`]: the default of every law, and the reference the
/// lane forms are tested against. Padding lanes get zero force, and their
/// history is left as it was.
#[inline(always)]
pub fn force_each_lane<S: Space, L: ContactLaw<S> + ?Sized>(
    law: &L,
    contacts: &ContactLanes<S>,
    history: &mut [L::History; LANES],
) -> ForceLanes<S> {
    let mut out = ForceLanes::default();
    for (l, h) in history.iter_mut().enumerate().take(contacts.len()) {
        out.set(l, &law.force(&contacts.input(l), h));
    }
    out
}

/// Applies `f` to each lane of `x` (the default lane form of a scalar
/// function).
#[inline(always)]
pub(crate) fn each(x: Lanes, f: impl Fn(usize, f64) -> f64) -> Lanes {
    core::array::from_fn(|l| f(l, x[l]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Dim2, Dim3, Vec3};

    #[test]
    fn lanes_round_trip_their_contacts_and_refuse_a_fifth() {
        let mut lanes = ContactLanes::<Dim3>::new();
        assert!(lanes.is_empty());
        let mut inputs = Vec::new();
        for l in 0..LANES {
            let mut c = ContactInput::<Dim3>::at_rest(
                0.01 * (l + 1) as f64,
                Vec3::new(0.6, 0.0, 0.8),
                [0.5, 0.7],
                0.3,
            );
            c.relative_velocity = Vec3::new(1.0, -2.0, 0.5 * l as f64);
            c.kinds = [Kind(1), Kind(l as u8)];
            assert!(lanes.push(&c));
            inputs.push(c);
        }
        assert!(lanes.is_full());
        assert!(
            !lanes.push(&inputs[0]),
            "a full batch takes no fifth contact"
        );
        for (l, c) in inputs.iter().enumerate() {
            assert_eq!(lanes.input(l), *c);
        }
        lanes.clear();
        assert_eq!(lanes, ContactLanes::new());
        // The padding contact is finite under every operation a law does.
        let pad = ContactLanes::<Dim2>::new().input(0);
        assert_eq!(
            (pad.overlap, pad.pair_diameter, pad.effective_mass),
            (0.0, 1.0, 1.0)
        );
    }
}
