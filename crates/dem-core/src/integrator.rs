//! Time integration: velocity Verlet with a predicted velocity for the
//! dissipative forces, in two passes around the force pass.
//!
//! One step of length `dt`, for each particle of mass `m` (and, with spin,
//! moment of inertia `I`), under contact force `F` and gravity `g`:
//!
//! 1. **Drift** (`drift_pass`), with the forces of the last step:
//!    $$\mathbf v_{n+1/2} = \mathbf v_n + \tfrac{\Delta t}{2}\,\mathbf a_n,\qquad
//!    \mathbf x_{n+1} = \mathbf x_n + \Delta t\,\mathbf v_{n+1/2},\qquad
//!    \tilde{\mathbf v} = \mathbf v_{n+1/2} + \tfrac{\Delta t}{2}\,\mathbf a_n,$$
//!    with `a_n = F_n/m + g`; `ṽ` is the first-order prediction of
//!    `v_{n+1}`, and the spin is predicted the same way,
//!    `ω̃ = ω_n + Δt τ_n/I`. A background drag `γ` first scales `v` and `ω`
//!    by `exp(−γ Δt)`.
//! 2. **Forces** (the `forces` module) at `x_{n+1}` with the predicted `ṽ`,
//!    `ω̃`: `F_{n+1}`, `τ_{n+1}`.
//! 3. **Kick** (`kick_pass`):
//!    $$\mathbf v_{n+1} = \mathbf v_{n+1/2} + \tfrac{\Delta t}{2}\,\mathbf a_{n+1}
//!    = \tilde{\mathbf v} + \tfrac{\Delta t}{2m}\,(\mathbf F_{n+1} - \mathbf F_n),$$
//!    and `ω_{n+1} = ω̃ + Δt (τ_{n+1} − τ_n)/(2I)`.
//!
//! Why the prediction: damping evaluated with the half-step velocity
//! `v_{n+½}` (LAMMPS's choice) lags by `½ dt` and makes an O(γ dt) error in
//! the dissipated energy; evaluated with `ṽ` the error is O(dt²). Without
//! velocity-dependent forces the scheme is the usual velocity Verlet:
//! second order, time-reversible and symplectic.
//!
//! With the active region on ([`crate::active`]), only active bodies drift
//! and kick; the others keep their position and velocity, and both passes
//! visit the moving bodies only (`active::Movers`).
//!
//! Both passes run over fixed chunks in parallel; each particle's update
//! reads only its own data, so the result does not depend on the thread
//! count.

use contact_laws::Space;
use rayon::prelude::*;

use crate::active::{ACTIVE, Movers, each_in_chunk};
use crate::parallel::CHUNK;

/// The closing pass: moves the new forces (`new_force`, summed by the force
/// pass) into `force`, resetting `new_force` to zero; then, if `kick`, the
/// velocity completion `v = ṽ + ½ dt (F_new − F_old)/m` (and the same for
/// spin); with `movers` (the active region), for the moving bodies only,
/// and the velocity for the active ones among them. A frozen
/// body is left alone: its summed reactions stay in `new_force` (reset when
/// it wakes, `crate::active::update`). Returns the first particle whose
/// force or velocity is not finite.
#[allow(clippy::too_many_arguments)]
pub(crate) fn kick_pass<S: Space>(
    rot: bool,
    movers: Option<&Movers>,
    mobility: &[u8],
    new_force: &mut [S::Vector],
    new_torque: &mut [S::Angular],
    force: &mut [S::Vector],
    torque: &mut [S::Angular],
    velocity: &mut [S::Vector],
    angular_velocity: &mut [S::Angular],
    inv_mass: &[f64],
    inv_inertia: &[f64],
    half_dt: f64,
    kick: bool,
    pool: &rayon::ThreadPool,
) -> Option<usize> {
    let moves = |i: usize| movers.is_none() || mobility[i] == ACTIVE;
    pool.install(|| {
        let bad_force = force
            .par_chunks_mut(CHUNK)
            .zip(velocity.par_chunks_mut(CHUNK))
            .zip(new_force.par_chunks_mut(CHUNK))
            .enumerate()
            .filter_map(|(c, ((f, v), nf))| {
                let base = c * CHUNK;
                let mut bad = None;
                each_in_chunk(movers, c, f.len(), |li| {
                    let i = base + li;
                    let fi = std::mem::replace(&mut nf[li], S::zero());
                    if kick && moves(i) {
                        v[li] += (fi - f[li]) * (inv_mass[i] * half_dt);
                    }
                    f[li] = fi;
                    if bad.is_none() && !(S::is_finite(&fi) && S::is_finite(&v[li])) {
                        bad = Some(i);
                    }
                });
                bad
            })
            .min();
        if !rot {
            return bad_force;
        }
        let bad_spin = torque
            .par_chunks_mut(CHUNK)
            .zip(angular_velocity.par_chunks_mut(CHUNK))
            .zip(new_torque.par_chunks_mut(CHUNK))
            .enumerate()
            .filter_map(|(c, ((t, w), nt))| {
                let base = c * CHUNK;
                let mut bad = None;
                each_in_chunk(movers, c, t.len(), |li| {
                    let i = base + li;
                    let ti = std::mem::replace(&mut nt[li], S::zero_angular());
                    if kick && moves(i) {
                        w[li] += (ti - t[li]) * (inv_inertia[i] * half_dt);
                    }
                    t[li] = ti;
                    if bad.is_none() && !S::angular_is_finite(&w[li]) {
                        bad = Some(i);
                    }
                });
                bad
            })
            .min();
        match (bad_force, bad_spin) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    })
}

/// Opening half of velocity Verlet (after the drag factor `decay`, if not 1):
/// `v_{n+½} = v_n + ½ dt a_n`,
/// `x += dt v_{n+½}`, then stores the predicted `ṽ = v_{n+½} + ½ dt a_n`
/// (same for spin); with `movers` (the active region), for the active
/// bodies among them only. Returns the largest squared displacement since
/// the last rebuild.
#[allow(clippy::too_many_arguments)]
pub(crate) fn drift_pass<S: Space>(
    rot: bool,
    movers: Option<&Movers>,
    mobility: &[u8],
    position: &mut [S::Vector],
    velocity: &mut [S::Vector],
    angular_velocity: &mut [S::Angular],
    force: &[S::Vector],
    torque: &[S::Angular],
    reference: &[S::Vector],
    inv_mass: &[f64],
    inv_inertia: &[f64],
    gravity: S::Vector,
    dt: f64,
    decay: f64,
    pool: &rayon::ThreadPool,
) -> f64 {
    let half = 0.5 * dt;
    pool.install(|| {
        position
            .par_chunks_mut(CHUNK)
            .zip(velocity.par_chunks_mut(CHUNK))
            .zip(angular_velocity.par_chunks_mut(CHUNK))
            .enumerate()
            .map(|(c, ((x, v), w))| {
                let base = c * CHUNK;
                let mut max_sq: f64 = 0.0;
                each_in_chunk(movers, c, x.len(), |li| {
                    let i = base + li;
                    if movers.is_some() && mobility[i] != ACTIVE {
                        return;
                    }
                    if decay != 1.0 {
                        v[li] *= decay;
                        if rot {
                            w[li] *= decay;
                        }
                    }
                    let kick = (force[i] * inv_mass[i] + gravity) * half;
                    let v_half = v[li] + kick;
                    x[li] += v_half * dt;
                    v[li] = v_half + kick;
                    if rot {
                        w[li] += torque[i] * (inv_inertia[i] * dt);
                    }
                    max_sq = max_sq.max(S::norm_squared(&(x[li] - reference[i])));
                });
                max_sq
            })
            .reduce(|| 0.0, f64::max)
    })
}
