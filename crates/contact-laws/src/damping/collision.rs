//! The head-on binary collision as an ODE: calibration of dashpots and the
//! contact time of non-linear laws.

use super::{DampingInput, NormalDamping, restitution_in_range};
use crate::error::{ParameterError, positive};
use crate::normal::NormalLaw;
use crate::space::Space;

/// `δ_max / v`: the undamped maximum overlap over the impact speed, a time
/// scale of the collision. From energy balance
/// `½ m v² = f(δ_max) δ_max/(α+1)`.
pub(crate) fn collision_time_scale<S: Space, N: NormalLaw>(law: &N, d: f64, m: f64, v: f64) -> f64 {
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

/// The rate `γ` of a one-parameter dashpot family `make(γ)` that gives
/// restitution `e` to the reference collision: bracket by doubling from
/// `1/t_scale`, then 60 bisections.
pub(crate) fn calibrate<S: Space, N: NormalLaw, D: NormalDamping>(
    law: &N,
    restitution: f64,
    pair_diameter: f64,
    effective_mass: f64,
    impact_speed: f64,
    make: impl Fn(f64) -> D,
) -> Result<f64, ParameterError> {
    let e = restitution_in_range(restitution)?;
    let d = positive("pair_diameter", pair_diameter)?;
    let m = positive("effective_mass", effective_mass)?;
    let v = positive("impact_speed", impact_speed)?;
    if e == 1.0 {
        return Ok(0.0);
    }
    let t_scale = collision_time_scale::<S, N>(law, d, m, v);
    let e_of = |g: f64| collision_restitution::<S, N>(law, &make(g), d, m, v);
    // Bracket: e(0) = 1 > target; grow γ until e(γ) < target.
    let mut lo = 0.0;
    let mut hi = 1.0 / t_scale;
    let mut doublings = 0;
    while e_of(hi) > e {
        lo = hi;
        hi *= 2.0;
        doublings += 1;
        if doublings > 80 {
            return Err(ParameterError {
                field: "restitution",
                value: e,
                allowed: "reachable by this damping form for this law",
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
    Ok(0.5 * (lo + hi))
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
    // A Runge–Kutta stage may probe δ ≤ 0 right at contact: no spring there,
    // and the dashpot of a zero overlap.
    let acc = |delta: f64, u: f64| {
        let (fel, input) = if delta > 0.0 {
            let k = law.secant_stiffness::<S>(delta, d);
            (
                k * delta,
                DampingInput {
                    overlap: delta,
                    pair_diameter: d,
                    effective_mass: m,
                    stiffness: k,
                },
            )
        } else {
            // The dashpot's limit at δ → 0⁺ (so a dashpot that is on at
            // first touch, as the Hookean restitution one, acts from the
            // first stage and the onset error stays O(h²)).
            let k0 = law.secant_stiffness::<S>(0.0, d);
            let input = DampingInput {
                overlap: 0.0,
                pair_diameter: d,
                effective_mass: m,
                stiffness: if k0.is_finite() { k0 } else { 0.0 },
            };
            (0.0, input)
        };
        (-fel - damping.force(-u, &input)) / m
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
