//! Tangential (friction) laws.
//!
//! Both spring laws keep an elastic tangential displacement `ξ` while the
//! contact lasts, `ξ ← R(ξ) + v_t dt`, where `R` rotates the old `ξ` into
//! the current tangent plane keeping its length (the contact frame turns with
//! the pair). The force is
//! $$\mathbf f_t = -k_t\,\boldsymbol\xi - \eta_t\,\mathbf v_t,
//! \qquad |\mathbf f_t| \le \mu \max(f_n, 0),$$
//! and when the Coulomb cap bites both `f_t` and `ξ` are scaled by
//! `μ f_n/|f_t|` (so capping never stores energy in the spring). They differ
//! in `k_t` and `η_t`:
//!
//! | law | `k_t` | `η_t` | LAMMPS |
//! |---|---|---|---|
//! | [`CundallStrack`] | `κ k_n`, `k_n = f_el/δ` the secant normal stiffness | `γ_t m_eff` × the damping form's [`crate::NormalDamping::tangential_scale`] | `gran/hooke/history`, `gran/hertz/history` |
//! | [`Mindlin`] | `8 G* a`, `a = sqrt(δ R_eff)` | `x_γt η_n` (a multiple of the normal dashpot) | `pair granular … tangential mindlin` |
//!
//! [`CundallStrack`]'s `k_t` is constant for Hookean contacts and
//! `∝ sqrt(d_ij δ)` for Hertz (LAMMPS's `kt·sqrt(δR)` convention), with
//! `κ = k_t/k_n` (default 2/7).
//!
//! On sliding the force and the spring are scaled by one factor,
//! `μ f_n/|f_t|`; LAMMPS instead sets the spring so that `k_t ξ + η_t v_t`
//! is the capped force, caps at `μ |f_n|`, and takes a body's spin into
//! `v_t` at its full radius `r` rather than at the contact point `r − δ/2`.
//! [`Mindlin`] offers LAMMPS's three choices together as
//! [`Convention::Lammps`], to match `tangential mindlin` number for number.
//!
//! [`Frictionless`] keeps no history and returns zero, and it tells the engine
//! (through [`crate::ContactLaw::TANGENTIAL`]) that no spin is needed at all.

mod lanes;
mod mindlin;

pub use lanes::TangentialLanes;
pub use mindlin::Mindlin;

use serde::{Deserialize, Serialize};

use wide::f64x4;

use crate::error::{ParameterError, non_negative};
use crate::lanes::{LANES, Lanes};
use crate::space::Space;

/// Whose kinematics and sliding rule a tangential law follows.
///
/// With `f_t = −k_t ξ − η_t v_t` the trial force:
/// - [`Convention::Ours`]: the spin of body `i` enters the relative
///   velocity at the contact point, `ω_i × (−(r_i − δ/2) n)`; the cap is
///   `F_c = μ max(f_n, 0)`, and on sliding `f_t ← (F_c/|f_t|) f_t` and
///   `ξ ← (F_c/|f_t|) ξ` (capping never stores energy in the spring);
/// - [`Convention::Lammps`]: LAMMPS's (`pair granular`, 2021): the spin
///   enters at the full radius, `ω_i × (−r_i n)`; the cap is `F_c = μ |f_n|`,
///   and on sliding `f_t ← (F_c/|f_t|) f_t` and
///   $$\boldsymbol\xi \leftarrow -\frac{\mathbf f_t + \eta_t \mathbf v_t}{k_t},$$
///   so that spring plus dashpot give the capped force; a contact whose
///   spring is still zero gets no friction that step (LAMMPS's `shrmag = 0`
///   branch).
///
/// Torques act at `r − δ/2` in both (as in `pair granular`). The spin's
/// lever differs by `δ/2r`: nothing in a settled bed, up to tens of percent
/// for the grains an intruder presses at `v0 ~ v_b`. The sliding rules
/// differ only while a contact slides with a tangential dashpot, or is
/// attractive.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Convention {
    /// Spin at the contact point; force and spring scaled together on
    /// sliding; cap `μ max(f_n, 0)`.
    #[default]
    Ours,
    /// LAMMPS's: spin at the full radius; on sliding the spring set so that
    /// spring plus dashpot meet the cap `μ |f_n|`.
    Lammps,
}

/// What a tangential law sees of a contact.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct TangentialInput<S: Space> {
    /// Unit normal from `j` to `i`.
    pub normal: S::Vector,
    /// Relative velocity of the material at the contact point.
    pub relative_velocity: S::Vector,
    /// The total normal force `f_n` (elastic + dashpot): the Coulomb cap is
    /// `μ max(f_n, 0)`.
    pub normal_force: f64,
    /// Secant normal stiffness `k_n = f_el/δ`.
    pub normal_stiffness: f64,
    /// The normal dashpot coefficient `η_n`.
    pub normal_damping: f64,
    /// The damping form's scale for a per-mass tangential dashpot
    /// ([`crate::NormalDamping::tangential_scale`]).
    pub damping_scale: f64,
    /// Overlap `δ`.
    pub overlap: f64,
    /// Pair diameter `d_ij` (`R_eff = d_ij/4`).
    pub pair_diameter: f64,
    /// Effective mass.
    pub effective_mass: f64,
    /// Time step.
    pub dt: f64,
}

/// A tangential force law.
pub trait TangentialLaw<S: Space>: Copy + core::fmt::Debug + Send + Sync + 'static {
    /// Per-contact state (`()` for none), written as numbers by
    /// [`crate::HistoryValues`].
    type History: Copy
        + core::fmt::Debug
        + Default
        + PartialEq
        + Send
        + Sync
        + crate::HistoryValues
        + 'static;
    /// Whether the law can produce a non-zero force.
    const ACTIVE: bool;
    /// Tangential force on `i`, updating the history.
    fn force(&self, contact: &TangentialInput<S>, history: &mut Self::History) -> S::Vector;

    /// [`TangentialLaw::force`] for the live lanes of `contacts` at once,
    /// as components (`[k][l]`, zero in padding lanes, whose history stays
    /// as it was), with the same bits; the default calls `force` per lane.
    #[inline(always)]
    fn force_lanes(
        &self,
        contacts: &TangentialLanes,
        history: &mut [Self::History; LANES],
    ) -> [Lanes; 3] {
        lanes::force_each_lane(self, contacts, history)
    }
    /// The branch length at which a body of radius `radius` brings its spin
    /// into the relative velocity (see [`crate::ContactLaw::spin_lever`]):
    /// the contact point, `r − δ/2`, unless the law follows another
    /// [`Convention`].
    #[inline(always)]
    fn spin_lever(&self, radius: f64, overlap: f64) -> f64 {
        radius - 0.5 * overlap
    }
    /// Elastic energy in the tangential spring at overlap `overlap` (pair
    /// diameter `pair_diameter`, secant normal stiffness `normal_stiffness`).
    fn energy(
        &self,
        overlap: f64,
        pair_diameter: f64,
        normal_stiffness: f64,
        history: &Self::History,
    ) -> f64;
}

/// No friction: zero tangential force, no history, no spin.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Frictionless;

impl<S: Space> TangentialLaw<S> for Frictionless {
    type History = ();
    const ACTIVE: bool = false;
    #[inline(always)]
    fn force(&self, _: &TangentialInput<S>, _: &mut ()) -> S::Vector {
        S::zero()
    }
    fn energy(&self, _: f64, _: f64, _: f64, _: &()) -> f64 {
        0.0
    }
}

/// The tangential spring of a contact: the elastic tangential
/// displacement `ξ`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct TangentialSpring<S: Space> {
    /// `ξ`, kept in the current tangent plane.
    pub displacement: S::Vector,
}

impl<S: Space> Default for TangentialSpring<S> {
    fn default() -> Self {
        Self {
            displacement: S::zero(),
        }
    }
}

/// Rotates `xi` into the plane normal to `n`, keeping its length.
#[inline(always)]
pub(crate) fn rotate_into_plane<S: Space>(xi: S::Vector, n: &S::Vector) -> S::Vector {
    let old_sq = S::norm_squared(&xi);
    let mut xi_t = xi - *n * S::dot(&xi, n);
    let new_sq = S::norm_squared(&xi_t);
    if new_sq > 0.0 && new_sq != old_sq {
        xi_t *= (old_sq / new_sq).sqrt();
    }
    xi_t
}

/// The trial step of a spring law: `v_t`, the spring `ξ` rotated into the
/// tangent plane plus `v_t dt`, and `f_t = −k_t ξ − η_t v_t` before the cap.
#[inline(always)]
fn trial_force<S: Space>(
    c: &TangentialInput<S>,
    stiffness: f64,
    damping: f64,
    history: &TangentialSpring<S>,
) -> (S::Vector, S::Vector, S::Vector) {
    let (n, v) = (&c.normal, &c.relative_velocity);
    let vt = *v - *n * S::dot(v, n);
    let mut xi_t = rotate_into_plane::<S>(history.displacement, n);
    xi_t += vt * c.dt;
    let ft = -(xi_t * stiffness) - vt * damping;
    (vt, xi_t, ft)
}

/// The capped spring–dashpot shared by the spring laws: rotates the
/// history, adds `v_t dt`, returns `−k_t ξ − η_t v_t` capped at `cap`
/// (rescaling `ξ` with it).
#[inline(always)]
pub(crate) fn capped_spring<S: Space>(
    c: &TangentialInput<S>,
    stiffness: f64,
    damping: f64,
    cap: f64,
    history: &mut TangentialSpring<S>,
) -> S::Vector {
    let (_, mut xi_t, mut ft) = trial_force(c, stiffness, damping, history);
    let ft_sq = S::norm_squared(&ft);
    if ft_sq > cap * cap {
        // Sliding: scale force and spring together (branch taken rarely
        // enough in dense packs; the scale is exact 0 when cap = 0).
        let scale = cap / ft_sq.sqrt();
        ft *= scale;
        xi_t *= scale;
    }
    history.displacement = xi_t;
    ft
}

/// The capped spring–dashpot under [`Convention::Lammps`]: as
/// [`capped_spring`], but on sliding `ξ = −(f_t + η_t v_t)/k_t` (no friction
/// while `ξ = 0` or `k_t = 0`).
#[inline(always)]
pub(crate) fn lammps_capped_spring<S: Space>(
    c: &TangentialInput<S>,
    stiffness: f64,
    damping: f64,
    cap: f64,
    history: &mut TangentialSpring<S>,
) -> S::Vector {
    let (vt, mut xi_t, mut ft) = trial_force(c, stiffness, damping, history);
    let ft_sq = S::norm_squared(&ft);
    if ft_sq > cap * cap {
        if S::norm_squared(&xi_t) > 0.0 && stiffness > 0.0 {
            ft *= cap / ft_sq.sqrt();
            xi_t = -(ft + vt * damping) * (1.0 / stiffness);
        } else {
            ft = S::zero();
        }
    }
    history.displacement = xi_t;
    ft
}

/// Cundall–Strack friction: tangential spring + dashpot, Coulomb-capped,
/// `k_t = κ k_n` (see the module docs).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct CundallStrack {
    /// Friction coefficient `μ ≥ 0`.
    pub mu: f64,
    /// `κ = k_t/k_n ≥ 0` (LAMMPS's Hookean-history default is 2/7).
    pub stiffness_ratio: f64,
    /// Tangential damping rate `γ_t ≥ 0` (per unit effective mass).
    pub gamma_t: f64,
}

impl CundallStrack {
    /// `k_t/k_n = 2/7`, no tangential damping.
    pub const DEFAULT_STIFFNESS_RATIO: f64 = 2.0 / 7.0;

    /// Friction with coefficient `mu` (≥ 0), `k_t/k_n = 2/7` and `γ_t = 0`.
    pub fn new(mu: f64) -> Result<Self, ParameterError> {
        Self::with_parameters(mu, Self::DEFAULT_STIFFNESS_RATIO, 0.0)
    }

    /// Friction with every parameter given; all must be finite and ≥ 0.
    pub fn with_parameters(
        mu: f64,
        stiffness_ratio: f64,
        gamma_t: f64,
    ) -> Result<Self, ParameterError> {
        Ok(Self {
            mu: non_negative("mu", mu)?,
            stiffness_ratio: non_negative("stiffness_ratio", stiffness_ratio)?,
            gamma_t: non_negative("gamma_t", gamma_t)?,
        })
    }
}

impl<S: Space> TangentialLaw<S> for CundallStrack {
    type History = TangentialSpring<S>;
    const ACTIVE: bool = true;

    #[inline(always)]
    fn force(&self, c: &TangentialInput<S>, history: &mut TangentialSpring<S>) -> S::Vector {
        let kt = self.stiffness_ratio * c.normal_stiffness;
        let eta = self.gamma_t * c.effective_mass * c.damping_scale;
        let cap = self.mu * c.normal_force.max(0.0);
        capped_spring(c, kt, eta, cap, history)
    }

    #[inline(always)]
    fn force_lanes(
        &self,
        c: &TangentialLanes,
        history: &mut [TangentialSpring<S>; LANES],
    ) -> [Lanes; 3] {
        let kt = f64x4::splat(self.stiffness_ratio) * f64x4::new(c.normal_stiffness);
        let eta =
            f64x4::splat(self.gamma_t) * f64x4::new(c.effective_mass) * f64x4::new(c.damping_scale);
        let cap = lanes::coulomb_cap_lanes(self.mu, c.normal_force);
        lanes::capped_spring_lanes(c, kt, eta, cap, history)
    }

    fn energy(&self, _: f64, _: f64, normal_stiffness: f64, history: &TangentialSpring<S>) -> f64 {
        0.5 * self.stiffness_ratio * normal_stiffness * S::norm_squared(&history.displacement)
    }
}
