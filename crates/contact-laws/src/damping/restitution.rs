//! [`RestitutionDashpot`]: the Tsuji-form dashpot, whose restitution does
//! not depend on the impact speed.

use super::{
    DampingInput, NormalDamping, binary_collision, linear_damping_ratio, restitution_in_range,
};
use wide::f64x4;

use crate::error::{ParameterError, non_negative, positive};
use crate::lanes::Lanes;
use crate::normal::PowerLaw;
use crate::space::Dim3;

/// The restitution (Tsuji-form) dashpot
/// $$f_d = -\beta\,\sqrt{m_\text{eff}\,k_n(\delta)}\;v_n, \qquad k_n = f_\text{el}(\delta)/\delta,$$
/// the form of LAMMPS's `damping tsuji`, LIGGGHTS's and EDEM's Hertz–Mindlin
/// defaults.
///
/// **Why the restitution is speed-independent.** For `f_el = A δ^α` the
/// collision `m δ'' = −A δ^α − β sqrt(m A δ^{α−1}) δ'` is invariant under
/// `δ → λ δ`, `t → λ^{(1−α)/2} sqrt(m/A) t`: every term scales as `A λ^α`.
/// So `e` depends on `β` and `α` only — not on the speed, the masses, the
/// sizes or the modulus — and one calibration per `α` serves every pair.
///
/// **Calibration `e → β`.**
/// - `α = 1` (closed form, the linear oscillator):
///   $\beta = 2|\ln e|/\sqrt{\pi^2 + \ln^2 e}$.
/// - any `α` ([`RestitutionDashpot::from_restitution`]): bisection on `β`
///   of the 1D collision solved by RK4 ([`binary_collision`]), to 1e-9 in
///   `β`; the collision solver itself is good to ~1e-6 in `e`.
/// - LAMMPS's `damping tsuji` uses instead a polynomial fit for Hertz,
///   [`RestitutionDashpot::lammps_tsuji`], whose `β` is `√2` too small
///   (see its docs); give LAMMPS the `e` whose polynomial is our `β` to
///   get the same forces.
///
/// ```
/// use contact_laws::{RestitutionDashpot};
/// let hooke = RestitutionDashpot::from_restitution(1.0, 0.5)?;
/// let hertz = RestitutionDashpot::from_restitution(1.5, 0.5)?;
/// let l = 0.5_f64.ln();
/// assert!((hooke.beta - 2.0 * l.abs() / (std::f64::consts::PI.powi(2) + l * l).sqrt()).abs() < 1e-15);
/// assert!((hertz.restitution(1.5) - 0.5).abs() < 1e-6);
/// # Ok::<(), contact_laws::ParameterError>(())
/// ```
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct RestitutionDashpot {
    /// `β ≥ 0` (dimensionless; LAMMPS's `α(e)` for `damping tsuji`).
    pub beta: f64,
}

impl RestitutionDashpot {
    /// The dashpot with coefficient `beta` (finite, ≥ 0).
    pub fn new(beta: f64) -> Result<Self, ParameterError> {
        Ok(Self {
            beta: non_negative("beta", beta)?,
        })
    }

    /// The `β` that gives restitution `e` (in (0, 1]) to every collision of
    /// a normal law with exponent `alpha`.
    pub fn from_restitution(alpha: f64, restitution: f64) -> Result<Self, ParameterError> {
        let alpha = positive("alpha", alpha)?;
        let e = restitution_in_range(restitution)?;
        if e == 1.0 {
            return Ok(Self { beta: 0.0 });
        }
        if alpha == 1.0 {
            return Ok(Self {
                beta: linear_damping_ratio(e),
            });
        }
        // e(β) falls monotonically; bracket, then bisect.
        let e_of = |beta: f64| Self { beta }.restitution(alpha);
        let (mut lo, mut hi) = (0.0, 0.5);
        while e_of(hi) > e {
            lo = hi;
            hi *= 2.0;
            if hi > 1e3 {
                return Err(ParameterError {
                    field: "restitution",
                    value: e,
                    allowed: "reachable by the restitution dashpot for this alpha",
                });
            }
        }
        while hi - lo > 1e-9 * hi {
            let mid = 0.5 * (lo + hi);
            if e_of(mid) > e {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(Self {
            beta: 0.5 * (lo + hi),
        })
    }

    /// LAMMPS's `damping tsuji` map from the restitution `e` to `β`, a
    /// polynomial fit (Tsuji et al. 1992):
    /// `β = 1.2728 − 4.2783 e + 11.087 e² − 22.348 e³ + 27.467 e⁴ − 18.022 e⁵ + 4.8218 e⁶`.
    ///
    /// **It does not give `e`.** Against the exact calibration its `β` is
    /// low by a factor `√2` (measured 1.414 at `e = 0.5`, 1.41–1.45 over
    /// `e ∈ [0.05, 0.95]`; `tests/blocks.rs`), so a LAMMPS run asked for
    /// `e = 0.5` collides with `e ≈ 0.62` (`cargo run -p contact-laws
    /// --example tsuji_fit` prints the table). A `√2` in this fit has been
    /// discussed by LAMMPS's developers (lammps/lammps pull request #5113).
    /// Use this to reproduce a LAMMPS run number for number, and
    /// [`RestitutionDashpot::from_restitution`] to get `e` itself;
    /// [`crate::lammps`] writes the LAMMPS `e` that gives our `β`.
    pub fn lammps_tsuji(restitution: f64) -> Result<Self, ParameterError> {
        let e = restitution_in_range(restitution)?;
        let c = [1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218];
        let beta = c.iter().rev().fold(0.0, |acc, &k| acc * e + k);
        Ok(Self { beta })
    }

    /// The restitution of this dashpot under a normal law of exponent
    /// `alpha` (any speed, pair or modulus: see the type's docs), from the
    /// 1D collision.
    pub fn restitution(&self, alpha: f64) -> f64 {
        let law = PowerLaw {
            modulus: 1.0,
            alpha,
        };
        binary_collision::<Dim3, _>(&law, self, 1.0, 1.0, 1.0).restitution
    }
}

impl NormalDamping for RestitutionDashpot {
    #[inline(always)]
    fn coefficient(&self, c: &DampingInput) -> f64 {
        self.beta * (c.effective_mass * c.stiffness).sqrt()
    }
    #[inline(always)]
    fn coefficient_lanes(
        &self,
        _: Lanes,
        _: Lanes,
        effective_mass: Lanes,
        stiffness: Lanes,
    ) -> Lanes {
        let ms = f64x4::new(effective_mass) * f64x4::new(stiffness);
        (f64x4::splat(self.beta) * ms.sqrt()).to_array()
    }
}
