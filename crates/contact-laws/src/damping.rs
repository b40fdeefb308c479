//! Normal damping.
//!
//! [`Viscous`] damping is `f_d = −γ_n m_eff v_n` (LAMMPS's `gamman` form),
//! with `v_n = v_rel · n` negative while the bodies approach. The total normal
//! force `f_el + f_d` is **not** clamped at zero: near the end of a damped
//! contact it can briefly be attractive, exactly as in the linear
//! spring-dashpot model whose restitution has the closed form below.
//!
//! Because `γ_n` multiplies `m_eff`, a single `γ_n` gives the same
//! restitution to every Hookean pair with the same `k/m_eff`; a heavier pair
//! (a grain against a large intruder) has a larger `m_eff`, a longer contact
//! and is therefore *more* damped (lower restitution) than two grains.

use crate::error::{ParameterError, non_negative};
use crate::normal::{Hookean, NormalLaw};
use crate::space::Space;

/// A normal damping force `f_d(v_n, m_eff)`.
pub trait NormalDamping: Copy + core::fmt::Debug + Send + Sync + 'static {
    /// Damping force along `n` on body `i`; must satisfy `f_d · v_n ≤ 0`
    /// (never injects energy).
    fn force(&self, normal_velocity: f64, effective_mass: f64) -> f64;
}

/// No normal damping: elastic collisions (restitution 1).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Undamped;

impl NormalDamping for Undamped {
    #[inline(always)]
    fn force(&self, _normal_velocity: f64, _effective_mass: f64) -> f64 {
        0.0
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
    fn force(&self, normal_velocity: f64, effective_mass: f64) -> f64 {
        -self.gamma_n * effective_mass * normal_velocity
    }
}

fn restitution_in_range(e: f64) -> Result<f64, ParameterError> {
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
        let l = -e.ln();
        Ok(Self {
            gamma_n: 2.0 * omega0 * l / (core::f64::consts::PI.powi(2) + l * l).sqrt(),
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
    /// impact speed grows (the contact lasts `∝ v^{(1-α)/(1+α)}`, for Hertz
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
        let e = restitution_in_range(restitution)?;
        let d = crate::error::positive("pair_diameter", pair_diameter)?;
        let m = crate::error::positive("effective_mass", effective_mass)?;
        let v = crate::error::positive("impact_speed", impact_speed)?;
        if e == 1.0 {
            return Ok(Self { gamma_n: 0.0 });
        }
        let t_scale = collision_time_scale::<S, N>(law, d, m, v);
        let e_of = |g: f64| collision_restitution::<S, N>(law, &Viscous { gamma_n: g }, d, m, v);
        // Bracket: e(0) = 1 > target; grow γ until e(γ) < target.
        let mut lo = 0.0;
        let mut hi = 1.0 / t_scale;
        while e_of(hi) > e {
            lo = hi;
            hi *= 2.0;
            if hi > 1e6 / t_scale {
                return Err(ParameterError {
                    field: "restitution",
                    value: e,
                    allowed: "reachable by viscous damping for this law",
                });
            }
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if e_of(mid) > e {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(Self {
            gamma_n: 0.5 * (lo + hi),
        })
    }
}

/// `δ_max / v`: the undamped maximum overlap over the impact speed, a time
/// scale of the collision. From energy balance
/// `½ m v² = f(δ_max) δ_max/(α+1)`.
fn collision_time_scale<S: Space, N: NormalLaw>(law: &N, d: f64, m: f64, v: f64) -> f64 {
    let kinetic = 0.5 * m * v * v;
    // Solve energy(δ) = kinetic by bisection on δ in (0, hi].
    let mut hi = d;
    while law.energy::<S>(hi, d) < kinetic {
        hi *= 2.0;
    }
    let mut lo = 0.0;
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if law.energy::<S>(mid, d) < kinetic {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi / v
}

/// Outcome of a head-on binary collision solved as an ODE.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct CollisionOutcome {
    /// `−v_out/v_in` (0 if the pair never separates: captured by damping).
    pub restitution: f64,
    /// Time from touching to separating (`f64::INFINITY` if captured).
    pub duration: f64,
    /// Largest overlap reached.
    pub max_overlap: f64,
}

/// Restitution of a head-on collision (see [`binary_collision`]).
pub fn collision_restitution<S: Space, N: NormalLaw>(
    law: &N,
    damping: &impl NormalDamping,
    pair_diameter: f64,
    effective_mass: f64,
    impact_speed: f64,
) -> f64 {
    binary_collision::<S, N>(law, damping, pair_diameter, effective_mass, impact_speed).restitution
}

/// A head-on collision solved as an ODE: overlap `δ(0) = 0`, `δ'(0) = v`,
/// `m δ'' = −f_el(δ) + f_d(−δ')` until `δ` returns to 0, by classical RK4
/// with 4000 steps per `δ_max/v`; the exit is interpolated linearly inside
/// the last step. The pair counts as captured if it has not separated after
/// 200 `δ_max/v`. Useful to calibrate damping and to choose time steps for
/// non-linear laws (whose contact time depends on the impact speed).
pub fn binary_collision<S: Space, N: NormalLaw>(
    law: &N,
    damping: &impl NormalDamping,
    pair_diameter: f64,
    effective_mass: f64,
    impact_speed: f64,
) -> CollisionOutcome {
    let (d, m, v0) = (pair_diameter, effective_mass, impact_speed);
    let ts = collision_time_scale::<S, N>(law, d, m, v0);
    let h = ts / 4000.0;
    // State (δ, u = δ'); the normal velocity of i relative to j is −u.
    let acc = |delta: f64, u: f64| {
        let fel = if delta > 0.0 {
            law.force::<S>(delta, d)
        } else {
            0.0
        };
        (-fel - damping.force(-u, m)) / m
    };
    let (mut delta, mut u) = (0.0_f64, v0);
    let mut max_overlap: f64 = 0.0;
    let max_steps = 200 * 4000;
    for step in 0..max_steps {
        let (k1x, k1v) = (u, acc(delta, u));
        let (k2x, k2v) = (
            u + 0.5 * h * k1v,
            acc(delta + 0.5 * h * k1x, u + 0.5 * h * k1v),
        );
        let (k3x, k3v) = (
            u + 0.5 * h * k2v,
            acc(delta + 0.5 * h * k2x, u + 0.5 * h * k2v),
        );
        let (k4x, k4v) = (u + h * k3v, acc(delta + h * k3x, u + h * k3v));
        let nd = delta + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        let nu = u + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        max_overlap = max_overlap.max(nd);
        if nd <= 0.0 && delta > 0.0 {
            let s = delta / (delta - nd);
            return CollisionOutcome {
                restitution: -(u + s * (nu - u)) / v0,
                duration: (step as f64 + s) * h,
                max_overlap,
            };
        }
        delta = nd;
        u = nu;
    }
    CollisionOutcome {
        restitution: 0.0,
        duration: f64::INFINITY,
        max_overlap,
    }
}
