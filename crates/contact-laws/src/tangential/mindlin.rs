//! [`Mindlin`]: the no-slip Mindlin tangential stiffness of Hertz contacts.

use super::{
    Convention, TangentialInput, TangentialLaw, TangentialSpring, capped_spring,
    lammps_capped_spring,
};
use wide::f64x4;

use super::TangentialLanes;
use crate::error::{ParameterError, non_negative, positive};
use crate::lanes::{LANES, Lanes};
use crate::space::Space;

/// Hertz–Mindlin friction: a tangential spring of Mindlin's no-slip
/// stiffness, a dashpot proportional to the normal one, Coulomb-capped:
/// $$k_t = 8 G^* a, \quad a = \sqrt{\delta R_\text{eff}}, \qquad
/// \eta_t = x_{\gamma t}\,\eta_n, \qquad |\mathbf f_t| \le \mu \max(f_n, 0).$$
///
/// **`G*` from `E*` and `ν`.** Our 3D normal law writes Hertz as
/// `f = E* d² (δ/d)^{3/2} = 2 E* sqrt(R) δ^{3/2}` (`R = d/4`), while Hertz's
/// own form is `f = (4/3) E_H sqrt(R) δ^{3/2}` with
/// `E_H = E/(2(1 − ν²))` for two grains of Young's modulus `E`: so
/// `E_H = (3/2) E*` and `E = 3 (1 − ν²) E*` (the `hertz/material` mapping of
/// DESIGN.md §6). Mindlin's `G* = G/(2(2 − ν))` with `G = E/(2(1 + ν))`
/// then gives
/// $$G^* = \frac{3 (1-\nu)}{4 (2-\nu)}\,E^*,$$
/// and the classical ratio of tangential to (tangent) normal stiffness,
/// `k_t / (df/dδ) = 8 G* a / (3 E* a) = 2(1 − ν)/(2 − ν)` (0.824 at
/// `ν = 0.3`).
///
/// A 3D law: it needs the contact radius of a sphere pair (a 2D disk
/// contact has no `a = sqrt(δ R)`), so [`crate::LawSpec`] refuses it in 2D.
/// Like LAMMPS's `mindlin` (not `mindlin_rescale`), the spring `ξ` is not
/// rescaled when `a` shrinks on unloading. Its [`Mindlin::convention`] is
/// ours by default; with [`Convention::Lammps`] the force is LAMMPS's
/// `tangential mindlin` number for number, spinning and sliding contacts
/// included.
///
/// ```
/// use contact_laws::Mindlin;
/// let t = Mindlin::new(0.5, 1.0e4, 0.3, 0.0)?;
/// assert!((t.shear_modulus - 1.0e4 * 3.0 * 0.7 / (4.0 * 1.7)).abs() < 1e-9);
/// // k_t at δ = 0.01, d = 1: 8 G* sqrt(δ d/4)
/// assert!((t.stiffness(0.01, 1.0) - 8.0 * t.shear_modulus * 0.05).abs() < 1e-9);
/// # Ok::<(), contact_laws::ParameterError>(())
/// ```
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Mindlin {
    /// Friction coefficient `μ ≥ 0`.
    pub mu: f64,
    /// `G* > 0`, from [`Mindlin::new`]'s `E*` and `ν`.
    pub shear_modulus: f64,
    /// `x_γt ≥ 0`: the tangential dashpot as a multiple of the normal one
    /// (LAMMPS's `x_gammat`).
    pub damping_ratio: f64,
    /// Whose spin lever and sliding rule ([`Convention`]).
    pub convention: Convention,
}

impl Mindlin {
    /// Hertz–Mindlin friction for grains of normal modulus `E*` (our
    /// convention, see the type's docs) and Poisson ratio `ν ∈ [0, 0.5]`.
    pub fn new(
        mu: f64,
        modulus: f64,
        poisson: f64,
        damping_ratio: f64,
    ) -> Result<Self, ParameterError> {
        let e = positive("modulus", modulus)?;
        if !(poisson.is_finite() && (0.0..=0.5).contains(&poisson)) {
            return Err(ParameterError {
                field: "poisson",
                value: poisson,
                allowed: "finite and in [0, 0.5]",
            });
        }
        Ok(Self {
            mu: non_negative("mu", mu)?,
            shear_modulus: Self::shear_modulus_of(e, poisson),
            damping_ratio: non_negative("tangential_damping", damping_ratio)?,
            convention: Convention::Ours,
        })
    }

    /// The same law under `convention`.
    pub fn with_convention(self, convention: Convention) -> Self {
        Self { convention, ..self }
    }

    /// `G* = 3 (1 − ν) E* / (4 (2 − ν))`.
    pub fn shear_modulus_of(modulus: f64, poisson: f64) -> f64 {
        0.75 * (1.0 - poisson) / (2.0 - poisson) * modulus
    }

    /// `k_t = 8 G* sqrt(δ d_ij/4)`.
    #[inline(always)]
    pub fn stiffness(&self, overlap: f64, pair_diameter: f64) -> f64 {
        4.0 * self.shear_modulus * (overlap * pair_diameter).sqrt()
    }
}

impl<S: Space> TangentialLaw<S> for Mindlin {
    type History = TangentialSpring<S>;
    const ACTIVE: bool = true;

    #[inline(always)]
    fn force(&self, c: &TangentialInput<S>, history: &mut TangentialSpring<S>) -> S::Vector {
        let kt = self.stiffness(c.overlap, c.pair_diameter);
        let eta = self.damping_ratio * c.normal_damping;
        match self.convention {
            Convention::Ours => {
                capped_spring(c, kt, eta, self.mu * c.normal_force.max(0.0), history)
            }
            Convention::Lammps => {
                lammps_capped_spring(c, kt, eta, self.mu * c.normal_force.abs(), history)
            }
        }
    }

    /// Our convention in lanes; LAMMPS's lane by lane.
    #[inline(always)]
    fn force_lanes(
        &self,
        c: &TangentialLanes,
        history: &mut [TangentialSpring<S>; LANES],
    ) -> [Lanes; 3] {
        if self.convention == Convention::Lammps {
            return super::lanes::force_each_lane(self, c, history);
        }
        let kt = f64x4::splat(4.0 * self.shear_modulus)
            * (f64x4::new(c.overlap) * f64x4::new(c.pair_diameter)).sqrt();
        let eta = f64x4::splat(self.damping_ratio) * f64x4::new(c.normal_damping);
        let cap = super::lanes::coulomb_cap_lanes(self.mu, c.normal_force);
        super::lanes::capped_spring_lanes(c, kt, eta, cap, history)
    }

    #[inline(always)]
    fn spin_lever(&self, radius: f64, overlap: f64) -> f64 {
        match self.convention {
            Convention::Ours => radius - 0.5 * overlap,
            Convention::Lammps => radius,
        }
    }

    fn energy(&self, overlap: f64, pair_diameter: f64, _: f64, h: &TangentialSpring<S>) -> f64 {
        0.5 * self.stiffness(overlap, pair_diameter) * S::norm_squared(&h.displacement)
    }
}
