//! [`HertzViscous`]: the dashpot of LAMMPS's `gran/hertz/history`.

use wide::f64x4;

use super::{DampingInput, NormalDamping, collision};
use crate::error::{ParameterError, non_negative};
use crate::lanes::Lanes;
use crate::normal::NormalLaw;
use crate::space::Space;

/// The viscous dashpot scaled by the Hertz contact radius, as LAMMPS's
/// `gran/hertz/history` writes it:
/// $$f_d = -\gamma_n\, m_\text{eff}\, \sqrt{\delta R_\text{eff}}\; v_n,
/// \qquad R_\text{eff} = d_{ij}/4,$$
/// with the tangential dashpot of [`crate::CundallStrack`] scaled by the same
/// `sqrt(δ R_eff)`. `γ_n` has units 1/(time·length): it is LAMMPS's
/// `gamman` for this style, number for number.
///
/// For a Hertz law the restitution then *falls* as the impact speed grows
/// (the dashpot stiffens with the overlap faster than the contact
/// shortens), the opposite trend to [`crate::Viscous`].
///
/// ```
/// use contact_laws::{DampingInput, HertzViscous, NormalDamping};
/// let d = HertzViscous::new(2.0)?;
/// let c = DampingInput { overlap: 0.01, pair_diameter: 1.0, effective_mass: 0.26, stiffness: 0.0 };
/// // η = γ m sqrt(δ d/4) = 2 · 0.26 · 0.05
/// assert!((d.coefficient(&c) - 0.026).abs() < 1e-15);
/// # Ok::<(), contact_laws::ParameterError>(())
/// ```
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct HertzViscous {
    /// `γ_n ≥ 0` (LAMMPS's `gamman` for `gran/hertz/history`).
    pub gamma_n: f64,
}

impl HertzViscous {
    /// The dashpot with rate `gamma_n` (finite, ≥ 0).
    pub fn new(gamma_n: f64) -> Result<Self, ParameterError> {
        Ok(Self {
            gamma_n: non_negative("gamma_n", gamma_n)?,
        })
    }

    /// The `γ_n` that gives restitution `e` to one reference head-on
    /// collision (pair diameter, effective mass, relative speed), found like
    /// [`crate::Viscous::from_restitution`] by bisection on the 1D collision.
    /// Other speeds then have other restitutions.
    pub fn from_restitution<S: Space, N: NormalLaw>(
        law: &N,
        restitution: f64,
        pair_diameter: f64,
        effective_mass: f64,
        impact_speed: f64,
    ) -> Result<Self, ParameterError> {
        let gamma_n = collision::calibrate::<S, N, _>(
            law,
            restitution,
            pair_diameter,
            effective_mass,
            impact_speed,
            |g| HertzViscous { gamma_n: g },
        )?;
        Ok(Self { gamma_n })
    }
}

/// `sqrt(δ R_eff) = ½ sqrt(δ d_ij)`.
#[inline(always)]
fn contact_radius(c: &DampingInput) -> f64 {
    0.5 * (c.overlap * c.pair_diameter).sqrt()
}

/// [`contact_radius`] of each lane.
#[inline(always)]
fn contact_radius_lanes(overlap: Lanes, pair_diameter: Lanes) -> f64x4 {
    f64x4::splat(0.5) * (f64x4::new(overlap) * f64x4::new(pair_diameter)).sqrt()
}

impl NormalDamping for HertzViscous {
    #[inline(always)]
    fn coefficient(&self, c: &DampingInput) -> f64 {
        self.gamma_n * c.effective_mass * contact_radius(c)
    }
    #[inline(always)]
    fn coefficient_lanes(
        &self,
        overlap: Lanes,
        pair_diameter: Lanes,
        effective_mass: Lanes,
        _: Lanes,
    ) -> Lanes {
        let a = contact_radius_lanes(overlap, pair_diameter);
        (f64x4::splat(self.gamma_n) * f64x4::new(effective_mass) * a).to_array()
    }
    #[inline(always)]
    fn tangential_scale(&self, c: &DampingInput) -> f64 {
        contact_radius(c)
    }
    #[inline(always)]
    fn tangential_scale_lanes(
        &self,
        overlap: Lanes,
        pair_diameter: Lanes,
        _: Lanes,
        _: Lanes,
    ) -> Lanes {
        contact_radius_lanes(overlap, pair_diameter).to_array()
    }
}
