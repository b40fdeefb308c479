//! Elastic normal force laws.
//!
//! All laws share one form, with `d = d_ij` the pair diameter and `E` the
//! law's `modulus`:
//!
//! - 2D: $f_n = K\, d\, (\delta/d)^\alpha$ with `K = E* w` a stiffness per
//!   length (the paper's form for disks of thickness `w`);
//! - 3D: $f_n = E^*\, d^2\, (\delta/d)^\alpha$.
//!
//! i.e. $f_n = E\, d^{D-1} (\delta/d)^\alpha$ in `D` dimensions. `α = 1` is
//! Hookean (`f = K δ` in 2D, the pair diameter drops out), `α = 3/2`
//! Hertzian. The stored elastic energy is $\int_0^\delta f\,d\delta' =
//! f_n \delta/(\alpha+1)$.

use wide::f64x4;

use crate::error::{ParameterError, positive};
use crate::lanes::{Lanes, each};
use crate::space::Space;

/// An elastic normal force law `f_n(δ, d_ij)`.
pub trait NormalLaw: Copy + core::fmt::Debug + Send + Sync + 'static {
    /// Elastic normal force magnitude at overlap `δ > 0`.
    fn force<S: Space>(&self, overlap: f64, pair_diameter: f64) -> f64;
    /// Secant stiffness `f_n/δ` at overlap `δ > 0`: the scale for the
    /// tangential spring (LAMMPS's `kn·sqrt(δ R)` convention for Hertz).
    fn secant_stiffness<S: Space>(&self, overlap: f64, pair_diameter: f64) -> f64;
    /// [`NormalLaw::secant_stiffness`] of each lane, with the same bits
    /// (see [`crate::lanes`]); the default calls it lane by lane.
    #[inline(always)]
    fn secant_stiffness_lanes<S: Space>(&self, overlap: Lanes, pair_diameter: Lanes) -> Lanes {
        each(overlap, |l, x| {
            self.secant_stiffness::<S>(x, pair_diameter[l])
        })
    }
    /// Stored elastic energy `∫₀^δ f_n dδ'`.
    fn energy<S: Space>(&self, overlap: f64, pair_diameter: f64) -> f64;
    /// The force exponent `α`.
    fn exponent(&self) -> f64;
    /// The modulus `E` (`K` in 2D, `E*` in 3D).
    fn modulus(&self) -> f64;
}

/// `d^(D-2)`: 1 in 2D, `d` in 3D.
#[inline(always)]
fn dimension_factor<S: Space>(d: f64) -> f64 {
    if S::DIM == 2 { 1.0 } else { d }
}

/// [`dimension_factor`] of each lane.
#[inline(always)]
fn dimension_factor_lanes<S: Space>(d: Lanes) -> f64x4 {
    if S::DIM == 2 {
        f64x4::splat(1.0)
    } else {
        f64x4::new(d)
    }
}

/// Linear spring, `α = 1`: `f = K δ` in 2D, `f = E* d_ij δ` in 3D.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Hookean {
    /// `K` (2D, force per length) or `E*` (3D, force per area).
    pub modulus: f64,
}

impl Hookean {
    /// A Hookean law; `modulus` must be finite and > 0.
    pub fn new(modulus: f64) -> Result<Self, ParameterError> {
        Ok(Self {
            modulus: positive("modulus", modulus)?,
        })
    }

    /// The linear spring constant `k = f/δ` for a pair of diameter `d_ij`.
    #[inline(always)]
    pub fn spring_constant<S: Space>(&self, pair_diameter: f64) -> f64 {
        self.modulus * dimension_factor::<S>(pair_diameter)
    }
}

impl NormalLaw for Hookean {
    #[inline(always)]
    fn force<S: Space>(&self, overlap: f64, pair_diameter: f64) -> f64 {
        self.spring_constant::<S>(pair_diameter) * overlap
    }
    #[inline(always)]
    fn secant_stiffness<S: Space>(&self, _overlap: f64, pair_diameter: f64) -> f64 {
        self.spring_constant::<S>(pair_diameter)
    }
    #[inline(always)]
    fn secant_stiffness_lanes<S: Space>(&self, _overlap: Lanes, pair_diameter: Lanes) -> Lanes {
        (f64x4::splat(self.modulus) * dimension_factor_lanes::<S>(pair_diameter)).to_array()
    }
    #[inline(always)]
    fn energy<S: Space>(&self, overlap: f64, pair_diameter: f64) -> f64 {
        0.5 * self.spring_constant::<S>(pair_diameter) * overlap * overlap
    }
    fn exponent(&self) -> f64 {
        1.0
    }
    fn modulus(&self) -> f64 {
        self.modulus
    }
}

/// Hertzian contact, `α = 3/2`, written as `E d^(D-2) δ sqrt(δ/d)` (no `powf`).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Hertzian {
    /// `K` (2D) or `E*` (3D).
    pub modulus: f64,
}

impl Hertzian {
    /// A Hertzian law; `modulus` must be finite and > 0.
    pub fn new(modulus: f64) -> Result<Self, ParameterError> {
        Ok(Self {
            modulus: positive("modulus", modulus)?,
        })
    }
}

impl NormalLaw for Hertzian {
    #[inline(always)]
    fn force<S: Space>(&self, overlap: f64, pair_diameter: f64) -> f64 {
        self.secant_stiffness::<S>(overlap, pair_diameter) * overlap
    }
    #[inline(always)]
    fn secant_stiffness<S: Space>(&self, overlap: f64, pair_diameter: f64) -> f64 {
        self.modulus * dimension_factor::<S>(pair_diameter) * (overlap / pair_diameter).sqrt()
    }
    #[inline(always)]
    fn secant_stiffness_lanes<S: Space>(&self, overlap: Lanes, pair_diameter: Lanes) -> Lanes {
        let d = f64x4::new(pair_diameter);
        (f64x4::splat(self.modulus)
            * dimension_factor_lanes::<S>(pair_diameter)
            * (f64x4::new(overlap) / d).sqrt())
        .to_array()
    }
    #[inline(always)]
    fn energy<S: Space>(&self, overlap: f64, pair_diameter: f64) -> f64 {
        0.4 * self.force::<S>(overlap, pair_diameter) * overlap
    }
    fn exponent(&self) -> f64 {
        1.5
    }
    fn modulus(&self) -> f64 {
        self.modulus
    }
}

/// General power law `f = E d^(D-1) (δ/d)^α` (uses `powf`; prefer
/// [`Hookean`] or [`Hertzian`] for α = 1 or 3/2).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct PowerLaw {
    /// `K` (2D) or `E*` (3D).
    pub modulus: f64,
    /// Force exponent `α > 0`.
    pub alpha: f64,
}

impl PowerLaw {
    /// A power law; `modulus` and `alpha` must be finite and > 0.
    pub fn new(modulus: f64, alpha: f64) -> Result<Self, ParameterError> {
        Ok(Self {
            modulus: positive("modulus", modulus)?,
            alpha: positive("alpha", alpha)?,
        })
    }
}

impl NormalLaw for PowerLaw {
    #[inline(always)]
    fn force<S: Space>(&self, overlap: f64, pair_diameter: f64) -> f64 {
        self.secant_stiffness::<S>(overlap, pair_diameter) * overlap
    }
    #[inline(always)]
    fn secant_stiffness<S: Space>(&self, overlap: f64, pair_diameter: f64) -> f64 {
        self.modulus
            * dimension_factor::<S>(pair_diameter)
            * (overlap / pair_diameter).powf(self.alpha - 1.0)
    }
    #[inline(always)]
    fn energy<S: Space>(&self, overlap: f64, pair_diameter: f64) -> f64 {
        self.force::<S>(overlap, pair_diameter) * overlap / (self.alpha + 1.0)
    }
    fn exponent(&self) -> f64 {
        self.alpha
    }
    fn modulus(&self) -> f64 {
        self.modulus
    }
}
