//! Tangential (friction) laws.
//!
//! [`CundallStrack`]: an elastic tangential displacement `ξ` accumulates while
//! the contact lasts, `ξ ← R(ξ) + v_t dt`, where `R` rotates the old `ξ` into
//! the current tangent plane keeping its length (the contact frame turns with
//! the pair). The force is
//! $$\mathbf f_t = -k_t\,\boldsymbol\xi - \gamma_t m_\text{eff}\,\mathbf v_t,
//! \qquad |\mathbf f_t| \le \mu \max(f_n, 0),$$
//! and when the Coulomb cap bites both `f_t` and `ξ` are scaled by
//! `μ f_n/|f_t|` (so capping never stores energy in the spring). The spring
//! constant follows the contact's normal secant stiffness,
//! `k_t = κ f_n^el/δ`: constant for Hookean contacts, `∝ sqrt(d_ij δ)` for
//! Hertz (Mindlin's scaling, and LAMMPS's `kt·sqrt(δR)` convention), with
//! `κ = k_t/k_n` (default 2/7).
//!
//! [`Frictionless`] keeps no history and returns zero, and it tells the engine
//! (through [`crate::ContactLaw::TANGENTIAL`]) that no spin is needed at all.

use crate::error::{ParameterError, non_negative};
use crate::space::Space;

/// A tangential force law.
pub trait TangentialLaw<S: Space>: Copy + core::fmt::Debug + Send + Sync + 'static {
    /// Per-contact state (`()` for none).
    type History: Copy + core::fmt::Debug + Default + PartialEq + Send + Sync + 'static;
    /// Whether the law can produce a non-zero force.
    const ACTIVE: bool;
    /// Tangential force on `i` given the contact normal `n`, the relative
    /// contact velocity `v`, the total normal force `f_n` (the Coulomb cap) and
    /// the normal secant stiffness `k_n`.
    #[allow(clippy::too_many_arguments)]
    fn force(
        &self,
        normal: &S::Vector,
        relative_velocity: &S::Vector,
        normal_force: f64,
        normal_stiffness: f64,
        effective_mass: f64,
        dt: f64,
        history: &mut Self::History,
    ) -> S::Vector;
    /// Elastic energy in the tangential spring.
    fn energy(&self, normal_stiffness: f64, history: &Self::History) -> f64;
}

/// No friction: zero tangential force, no history, no spin.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Frictionless;

impl<S: Space> TangentialLaw<S> for Frictionless {
    type History = ();
    const ACTIVE: bool = false;
    #[inline(always)]
    fn force(
        &self,
        _: &S::Vector,
        _: &S::Vector,
        _: f64,
        _: f64,
        _: f64,
        _: f64,
        _: &mut (),
    ) -> S::Vector {
        S::zero()
    }
    fn energy(&self, _: f64, _: &()) -> f64 {
        0.0
    }
}

/// The tangential spring of a [`CundallStrack`] contact: the elastic
/// tangential displacement `ξ`.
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

/// Cundall–Strack friction: tangential spring + dashpot, Coulomb-capped.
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
    fn force(
        &self,
        n: &S::Vector,
        v: &S::Vector,
        normal_force: f64,
        normal_stiffness: f64,
        effective_mass: f64,
        dt: f64,
        history: &mut TangentialSpring<S>,
    ) -> S::Vector {
        let vt = *v - *n * S::dot(v, n);
        // Rotate ξ into the current tangent plane, keeping its length.
        let xi = history.displacement;
        let old_sq = S::norm_squared(&xi);
        let mut xi_t = xi - *n * S::dot(&xi, n);
        let new_sq = S::norm_squared(&xi_t);
        if new_sq > 0.0 && new_sq != old_sq {
            xi_t *= (old_sq / new_sq).sqrt();
        }
        xi_t += vt * dt;
        let kt = self.stiffness_ratio * normal_stiffness;
        let damping = vt * (self.gamma_t * effective_mass);
        let mut ft = -(xi_t * kt) - damping;
        let cap = self.mu * normal_force.max(0.0);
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

    fn energy(&self, normal_stiffness: f64, history: &TangentialSpring<S>) -> f64 {
        0.5 * self.stiffness_ratio * normal_stiffness * S::norm_squared(&history.displacement)
    }
}
