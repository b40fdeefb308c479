//! Normal damping: the dashpot of a contact, `f_d = −η_n v_n`.
//!
//! `v_n = v_rel · n` is negative while the bodies approach. Each form gives
//! the dashpot coefficient `η_n ≥ 0` (force per unit normal velocity) from
//! the contact's overlap `δ`, pair diameter `d` (effective radius
//! `R = d/4`), effective mass `m` and secant stiffness `k = f_el/δ`:
//!
//! | form | `η_n` | restitution against impact speed | LAMMPS |
//! |---|---|---|---|
//! | [`Undamped`] | 0 | 1 | — |
//! | [`Viscous`] | `γ_n m` | constant for α = 1; for α > 1 rises with speed | `gran/hooke`, `damping mass_velocity` |
//! | [`HertzViscous`] | `γ_n m sqrt(δ R)` | for Hertz falls with speed | `gran/hertz/history` |
//! | [`RestitutionDashpot`] | `β sqrt(m k)` | constant for every α | `damping tsuji` |
//!
//! The total normal force `f_el + f_d` is **not** clamped at zero: near the
//! end of a damped contact it can briefly be attractive, exactly as in the
//! linear spring-dashpot model whose restitution has the closed form of
//! [`Viscous::from_restitution_linear`].
//!
//! A damping form also scales the tangential dashpot of
//! [`crate::CundallStrack`] (`γ_t m` times
//! [`NormalDamping::tangential_scale`]): LAMMPS's `gran/hertz/history`
//! scales both dashpots by `sqrt(δ R)`.
//!
//! Because `γ_n` of [`Viscous`] multiplies `m_eff`, a single `γ_n` gives the
//! same restitution to every Hookean pair with the same `k/m_eff`; a heavier
//! pair (a grain against a large intruder) has a larger `m_eff`, a longer
//! contact and is therefore *more* damped (lower restitution) than two
//! grains. [`RestitutionDashpot`] gives every pair the same restitution.

mod collision;
mod hertz;
mod restitution;

pub use collision::{CollisionOutcome, binary_collision, collision_restitution};
pub use hertz::HertzViscous;
pub use restitution::RestitutionDashpot;

use wide::f64x4;

use crate::error::{ParameterError, non_negative};
use crate::lanes::{LANES, Lanes, each};
use crate::normal::{Hookean, NormalLaw};
use crate::space::Space;

/// What a damping form sees of a contact.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct DampingInput {
    /// Overlap `δ ≥ 0`.
    pub overlap: f64,
    /// Pair diameter `d_ij` (`R_eff = d_ij/4`).
    pub pair_diameter: f64,
    /// Effective mass `m_eff`.
    pub effective_mass: f64,
    /// Secant normal stiffness `k_n = f_el(δ)/δ` (0 at `δ = 0`).
    pub stiffness: f64,
}

/// `f` of each lane's [`DampingInput`] (the default lane forms).
#[inline(always)]
fn each_input(
    overlap: Lanes,
    pair_diameter: Lanes,
    effective_mass: Lanes,
    stiffness: Lanes,
    f: impl Fn(&DampingInput) -> f64,
) -> Lanes {
    each(overlap, |l, x| {
        f(&DampingInput {
            overlap: x,
            pair_diameter: pair_diameter[l],
            effective_mass: effective_mass[l],
            stiffness: stiffness[l],
        })
    })
}

/// A normal dashpot `f_d = −η_n v_n`.
pub trait NormalDamping: Copy + core::fmt::Debug + Send + Sync + 'static {
    /// The dashpot coefficient `η_n ≥ 0` (force per unit normal velocity).
    fn coefficient(&self, contact: &DampingInput) -> f64;

    /// [`NormalDamping::coefficient`] of each lane, from the lanes'
    /// overlaps, pair diameters, effective masses and secant stiffnesses,
    /// with the same bits (see [`crate::lanes`]); the default calls it lane
    /// by lane.
    #[inline(always)]
    fn coefficient_lanes(
        &self,
        overlap: Lanes,
        pair_diameter: Lanes,
        effective_mass: Lanes,
        stiffness: Lanes,
    ) -> Lanes {
        each_input(overlap, pair_diameter, effective_mass, stiffness, |c| {
            self.coefficient(c)
        })
    }

    /// The factor this form puts on a tangential dashpot written per unit
    /// effective mass, `η_t = γ_t m_eff × scale` (1 unless said otherwise).
    #[inline(always)]
    fn tangential_scale(&self, contact: &DampingInput) -> f64 {
        let _ = contact;
        1.0
    }

    /// [`NormalDamping::tangential_scale`] of each lane (arguments as in
    /// [`NormalDamping::coefficient_lanes`]), with the same bits; the
    /// default calls it lane by lane.
    #[inline(always)]
    fn tangential_scale_lanes(
        &self,
        overlap: Lanes,
        pair_diameter: Lanes,
        effective_mass: Lanes,
        stiffness: Lanes,
    ) -> Lanes {
        each_input(overlap, pair_diameter, effective_mass, stiffness, |c| {
            self.tangential_scale(c)
        })
    }

    /// Damping force along `n` on body `i`, `−η_n v_n` (so `f_d v_n ≤ 0`:
    /// it never injects energy).
    #[inline(always)]
    fn force(&self, normal_velocity: f64, contact: &DampingInput) -> f64 {
        -self.coefficient(contact) * normal_velocity
    }
}

/// No normal damping: elastic collisions (restitution 1).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Undamped;

impl NormalDamping for Undamped {
    #[inline(always)]
    fn coefficient(&self, _: &DampingInput) -> f64 {
        0.0
    }
    #[inline(always)]
    fn coefficient_lanes(&self, _: Lanes, _: Lanes, _: Lanes, _: Lanes) -> Lanes {
        [0.0; LANES]
    }
}

/// Viscous damping `f_d = −γ_n m_eff v_n` (γ_n is a rate, 1/time).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Viscous {
    /// `γ_n ≥ 0`, per unit effective mass.
    pub gamma_n: f64,
}

impl NormalDamping for Viscous {
    #[inline(always)]
    fn coefficient(&self, c: &DampingInput) -> f64 {
        self.gamma_n * c.effective_mass
    }
    #[inline(always)]
    fn coefficient_lanes(&self, _: Lanes, _: Lanes, effective_mass: Lanes, _: Lanes) -> Lanes {
        (f64x4::splat(self.gamma_n) * f64x4::new(effective_mass)).to_array()
    }
}

pub(crate) fn restitution_in_range(e: f64) -> Result<f64, ParameterError> {
    if e.is_finite() && e > 0.0 && e <= 1.0 {
        Ok(e)
    } else {
        Err(ParameterError {
            field: "restitution",
            value: e,
            allowed: "finite and in (0, 1]",
        })
    }
}

/// `2 |ln e| / sqrt(π² + ln² e)`: the damping ratio `γ/ω₀` of a linear
/// oscillator that leaves contact with restitution `e`.
pub(crate) fn linear_damping_ratio(e: f64) -> f64 {
    let l = -e.ln();
    2.0 * l / (core::f64::consts::PI.powi(2) + l * l).sqrt()
}

impl Viscous {
    /// Viscous damping with rate `gamma_n` (finite, ≥ 0).
    pub fn new(gamma_n: f64) -> Result<Self, ParameterError> {
        Ok(Self {
            gamma_n: non_negative("gamma_n", gamma_n)?,
        })
    }

    /// The `γ_n` that gives restitution `e` to a linear spring-dashpot pair of
    /// spring constant `k` and effective mass `m_eff`.
    ///
    /// The damped oscillator $\ddot\delta + \gamma\dot\delta + \omega_0^2\delta = 0$,
    /// $\omega_0^2 = k/m_\text{eff}$, leaves contact after half a damped period
    /// $t_c = \pi/\omega$, $\omega = \sqrt{\omega_0^2 - \gamma^2/4}$, with
    /// $e = \exp(-\gamma t_c/2)$, hence
    /// $$\gamma_n = \frac{2\,\omega_0 \,|\ln e|}{\sqrt{\pi^2 + \ln^2 e}}.$$
    pub fn from_restitution_linear(
        restitution: f64,
        spring_constant: f64,
        effective_mass: f64,
    ) -> Result<Self, ParameterError> {
        let e = restitution_in_range(restitution)?;
        let k = crate::error::positive("spring_constant", spring_constant)?;
        let m = crate::error::positive("effective_mass", effective_mass)?;
        let omega0 = (k / m).sqrt();
        Ok(Self {
            gamma_n: omega0 * linear_damping_ratio(e),
        })
    }

    /// [`Viscous::from_restitution_linear`] for a [`Hookean`] law and a pair
    /// of diameter `d_ij` (the spring constant is `K` in 2D, `E* d_ij` in 3D).
    pub fn from_restitution_hookean<S: Space>(
        law: &Hookean,
        restitution: f64,
        pair_diameter: f64,
        effective_mass: f64,
    ) -> Result<Self, ParameterError> {
        let d = crate::error::positive("pair_diameter", pair_diameter)?;
        Self::from_restitution_linear(restitution, law.spring_constant::<S>(d), effective_mass)
    }

    /// Closed-form restitution of a linear pair (inverse of
    /// [`Viscous::from_restitution_linear`]); 0 when over-damped
    /// (`γ_n ≥ 2 ω₀`: the overlap never returns to zero).
    pub fn restitution_linear(&self, spring_constant: f64, effective_mass: f64) -> f64 {
        let omega0_sq = spring_constant / effective_mass;
        let w_sq = omega0_sq - 0.25 * self.gamma_n * self.gamma_n;
        if w_sq <= 0.0 {
            return 0.0;
        }
        (-0.5 * self.gamma_n * core::f64::consts::PI / w_sq.sqrt()).exp()
    }

    /// The `γ_n` that gives restitution `e` to a head-on collision at
    /// relative speed `impact_speed` for any normal law.
    ///
    /// For non-linear laws (`α ≠ 1`) viscous damping gives a
    /// *speed-dependent* restitution: with constant `γ_n`, `e` falls as the
    /// impact speed drops (the contact lasts `∝ v^{(1-α)/(1+α)}`, for Hertz
    /// `∝ v^{-1/5}`, so slower impacts are damped longer). Here `e` means the
    /// restitution of one reference collision — the pair `(d_ij, m_eff)` at
    /// `impact_speed` — found by solving the 1D collision numerically
    /// ([`collision_restitution`]) and bisecting on `γ_n`.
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
            |g| Viscous { gamma_n: g },
        )?;
        Ok(Self { gamma_n })
    }
}
