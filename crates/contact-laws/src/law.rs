//! The [`ContactLaw`] plugin trait.

use crate::kind::Kind;
use crate::lanes::{ContactLanes, ForceLanes, LANES};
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
    /// Relative spin `ω_i − ω_j` (`ω_i` against a wall), for rolling
    /// resistance; zero for laws without tangential forces.
    pub relative_spin: S::Angular,
    /// Pair diameter `d_ij = 2 d_i d_j/(d_i + d_j)` (`2 d_i` against a wall);
    /// the effective radius is `R_eff = d_ij/4`.
    pub pair_diameter: f64,
    /// Effective mass `m_i m_j/(m_i + m_j)` (`m_i` against a fixed wall).
    pub effective_mass: f64,
    /// Radii `[r_i, r_j]` of the two bodies (`r_j = ∞` for a wall).
    pub radii: [f64; 2],
    /// Kinds of the two bodies (the wall's kind for a wall contact). The
    /// engine fills them only for laws with [`ContactLaw::KINDS`] `> 1`;
    /// otherwise both are [`Kind::GRAIN`].
    pub kinds: [Kind; 2],
    /// Time step, for laws that integrate a history (tangential springs).
    pub dt: f64,
}

impl<S: Space> ContactInput<S> {
    /// Two grains at rest (no relative motion) touching with `overlap`, for
    /// examples and tests: pair diameter from the radii, `dt = 1e-3`.
    pub fn at_rest(overlap: f64, normal: S::Vector, radii: [f64; 2], effective_mass: f64) -> Self {
        Self {
            overlap,
            normal,
            relative_velocity: S::zero(),
            relative_spin: S::zero_angular(),
            pair_diameter: crate::pair_diameter(radii[0], radii[1]),
            effective_mass,
            radii,
            kinds: [Kind::GRAIN; 2],
            dt: 1e-3,
        }
    }
}

/// The force a law puts on body `i`: `normal · n + tangential`, and a pure
/// torque (rolling resistance).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ContactForce<S: Space> {
    /// Signed normal force along `n` (positive: repulsive).
    pub normal: f64,
    /// Tangential force, perpendicular to `n` (zero for frictionless laws).
    pub tangential: S::Vector,
    /// A torque on `i` that comes with no force (rolling resistance); `j`
    /// feels `−torque`. Read by the engine only when [`ContactLaw::TORQUE`].
    pub torque: S::Angular,
}

impl<S: Space> ContactForce<S> {
    /// A force with no pure torque.
    #[inline(always)]
    pub fn new(normal: f64, tangential: S::Vector) -> Self {
        Self {
            normal,
            tangential,
            torque: S::zero_angular(),
        }
    }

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
    /// [`crate::HistoryValues`] writes it as numbers, so that a settled
    /// packing can be stored with its springs.
    type History: Copy
        + core::fmt::Debug
        + Default
        + PartialEq
        + Send
        + Sync
        + crate::HistoryValues
        + 'static;

    /// Whether the law can produce tangential forces. When `false` the law
    /// promises `tangential == 0` always, and the engine then skips spin,
    /// torques and the tangential relative velocity entirely.
    const TANGENTIAL: bool;

    /// Whether the law can produce a pure torque ([`ContactForce::torque`],
    /// rolling resistance). Needs [`ContactLaw::TANGENTIAL`] (spin).
    const TORQUE: bool = false;

    /// How many body kinds the law tells apart (a [`crate::PairTable`]).
    /// With 1 (the default) the engine does not read kinds at all; above 1
    /// it passes them in [`ContactInput::kinds`] and refuses bodies or walls
    /// of a kind `>= KINDS`.
    const KINDS: usize = 1;

    /// Whether the engine should evaluate this law's touching pairs in
    /// lanes ([`ContactLaw::force_lanes`], an owner's pairs four at a time)
    /// rather than one at a time. Off by default: it pays only where the
    /// lane form is faster than the scalar one (`BENCHMARKS.md`, "Contact
    /// kernels in lanes"). The result is the same either way.
    const BATCHED: bool = false;

    /// The force on body `i` for one contact, updating `history`.
    fn force(&self, contact: &ContactInput<S>, history: &mut Self::History) -> ContactForce<S>;

    /// [`ContactLaw::force`] for the live lanes of `contacts` at once
    /// (lane `l` updating `history[l]`), zero force in the padding lanes,
    /// whose history stays as it was. It must give what `force` gives,
    /// lane by lane. The default calls `force` per live lane
    /// ([`crate::lanes::force_each_lane`]), so a law that gives only
    /// `force` works unchanged; [`crate::Contact`] evaluates its normal law
    /// and dashpot in SIMD lanes.
    #[inline(always)]
    fn force_lanes(
        &self,
        contacts: &ContactLanes<S>,
        history: &mut [Self::History; LANES],
    ) -> ForceLanes<S> {
        crate::lanes::force_each_lane(self, contacts, history)
    }

    /// The branch length at which a body of radius `radius` brings its spin
    /// into the contact's relative velocity, `v_i + ω_i × (−a_i n) − …`:
    /// by default the contact point, `a = r − δ/2` (overlap `δ`), where the
    /// torques act too. A law may say otherwise (LAMMPS takes `a = r`,
    /// [`crate::Convention::Lammps`]); `kinds` are the pair's.
    #[inline(always)]
    fn spin_lever(&self, radius: f64, overlap: f64, kinds: [Kind; 2]) -> f64 {
        let _ = kinds;
        radius - 0.5 * overlap
    }

    /// Elastic energy stored in a contact (normal, tangential and rolling
    /// springs), used for energy diagnostics.
    fn elastic_energy(&self, overlap: f64, pair_diameter: f64, history: &Self::History) -> f64;

    /// [`ContactLaw::elastic_energy`] for a contact between bodies of radii
    /// `[r_i, r_j]` (`r_j = ∞` for a wall) and kinds `kinds`. The default
    /// derives the pair diameter and calls `elastic_energy`; laws that
    /// depend on more than the pair diameter (such as [`crate::PairTable`])
    /// override it.
    fn elastic_energy_between(
        &self,
        overlap: f64,
        radii: [f64; 2],
        kinds: [Kind; 2],
        history: &Self::History,
    ) -> f64 {
        let _ = kinds;
        let pair_diameter = if radii[1].is_finite() {
            crate::pair_diameter(radii[0], radii[1])
        } else {
            4.0 * radii[0]
        };
        self.elastic_energy(overlap, pair_diameter, history)
    }
}
