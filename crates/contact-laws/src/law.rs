//! The [`ContactLaw`] plugin trait.

use crate::space::Space;

/// What a law sees of one contact, in the frame of body `i` (body `j` feels
/// the opposite force).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ContactInput<S: Space> {
    /// Overlap `δ = r_i + r_j − |x_i − x_j| > 0`.
    pub overlap: f64,
    /// Unit normal pointing from `j` towards `i`.
    pub normal: S::Vector,
    /// Velocity of `i`'s material at the contact point relative to `j`'s
    /// (translation plus spin). Its normal part `v·n` is negative while the
    /// bodies approach.
    pub relative_velocity: S::Vector,
    /// Pair diameter `d_ij = 2 d_i d_j/(d_i + d_j)` (`2 d_i` against a wall).
    pub pair_diameter: f64,
    /// Effective mass `m_i m_j/(m_i + m_j)` (`m_i` against a fixed wall).
    pub effective_mass: f64,
    /// Radii `[r_i, r_j]` of the two bodies (`r_j = ∞` for a wall), so a law
    /// can treat some pairs apart (see [`crate::BySize`]).
    pub radii: [f64; 2],
    /// Time step, for laws that integrate a history (tangential springs).
    pub dt: f64,
}

/// The force a law puts on body `i`: `normal · n + tangential`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ContactForce<S: Space> {
    /// Signed normal force along `n` (positive: repulsive).
    pub normal: f64,
    /// Tangential force, perpendicular to `n` (zero for frictionless laws).
    pub tangential: S::Vector,
}

impl<S: Space> ContactForce<S> {
    /// The force vector on body `i`.
    #[inline(always)]
    pub fn total(&self, normal: &S::Vector) -> S::Vector {
        *normal * self.normal + self.tangential
    }
}

/// A contact force law between two bodies, generic over the space.
///
/// This is the plugin point of the workspace: the engine (`dem-core`) is
/// generic over `L: ContactLaw<S>`, so each law gets its own monomorphized
/// hot loop with no dynamic dispatch per pair. A law from another crate needs
/// only this trait (see the crate's `custom_law` example).
///
/// The engine calls [`ContactLaw::force`] only while the bodies overlap
/// (`δ > 0`) and resets the history to `History::default()` as soon as they
/// separate.
pub trait ContactLaw<S: Space>: Send + Sync {
    /// Per-contact state carried from step to step (e.g. the tangential
    /// spring). `()` for laws that keep none, so they cost zero bytes.
    type History: Copy + core::fmt::Debug + Default + PartialEq + Send + Sync + 'static;

    /// Whether the law can produce tangential forces. When `false` the law
    /// promises `tangential == 0` always, and the engine then skips spin,
    /// torques and the tangential relative velocity entirely.
    const TANGENTIAL: bool;

    /// The force on body `i` for one contact, updating `history`.
    fn force(&self, contact: &ContactInput<S>, history: &mut Self::History) -> ContactForce<S>;

    /// Elastic energy stored in a contact (normal and tangential springs),
    /// used for energy diagnostics.
    fn elastic_energy(&self, overlap: f64, pair_diameter: f64, history: &Self::History) -> f64;
    /// [`ContactLaw::elastic_energy`] for a contact between bodies of radii
    /// `[r_i, r_j]` (`r_j = ∞` for a wall). The default derives the pair
    /// diameter and calls `elastic_energy`; laws that depend on more than
    /// the pair diameter (such as [`crate::BySize`]) override it.
    fn elastic_energy_between(
        &self,
        overlap: f64,
        radii: [f64; 2],
        history: &Self::History,
    ) -> f64 {
        let pair_diameter = if radii[1].is_finite() {
            crate::pair_diameter(radii[0], radii[1])
        } else {
            4.0 * radii[0]
        };
        self.elastic_energy(overlap, pair_diameter, history)
    }
}
