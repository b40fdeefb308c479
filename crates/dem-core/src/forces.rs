//! The force pass and the gather pass.
//!
//! Time stepping is velocity Verlet with a *predicted* velocity for the
//! velocity-dependent (dissipative) forces: the drift pass stores
//! `ṽ = v_{n+½} + ½ dt a_n` (the first-order extrapolation of `v_{n+1}`),
//! forces are evaluated with `x_{n+1}` and `ṽ`, and the gather pass completes
//! `v_{n+1} = v_{n+½} + ½ dt a_{n+1} = ṽ + ½ dt (a_{n+1} − a_n)`. Damping
//! evaluated with the half-step velocity `v_{n+½}` (LAMMPS's choice) lags by
//! `½ dt` and makes an O(γ dt) error in the dissipated energy; the prediction
//! makes it O(dt²).
//!
//! Pass 1 walks the half list by owner in fixed chunks: each owner sums its
//! own pair and wall forces in list order and writes the reaction on each
//! partner into a per-pair slot. Pass 2 adds, for each particle, the
//! reactions of the pairs where it is the partner, in pair order. Every sum
//! therefore has one fixed order, whatever the thread count.

use contact_laws::{ContactLaw, PairState, Space, effective_mass, pair_forces, wall_forces};
use rayon::prelude::*;

use crate::domain::Wall;
use crate::neighbor::NeighborList;
use crate::parallel::CHUNK;

/// Minimum-image data for the hot loop.
#[derive(Copy, Clone, Debug)]
pub(crate) struct Periods {
    pub length: [f64; 3],
    pub active: [bool; 3],
}

impl Periods {
    #[inline(always)]
    fn image<S: Space>(&self, mut d: S::Vector) -> S::Vector {
        for k in 0..S::DIM {
            if self.active[k] {
                let l = self.length[k];
                let x = S::component(&d, k);
                if x > 0.5 * l {
                    S::set_component(&mut d, k, x - l);
                } else if x < -0.5 * l {
                    S::set_component(&mut d, k, x + l);
                }
            }
        }
        d
    }
}

/// Largest overlap relative to the smaller diameter in a pass.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) struct OverlapPeak {
    pub ratio: f64,
    /// Local indices (`j = None` for a wall).
    pub i: usize,
    pub j: Option<usize>,
}

impl OverlapPeak {
    const NONE: OverlapPeak = OverlapPeak {
        ratio: 0.0,
        i: 0,
        j: None,
    };
    fn max(self, other: OverlapPeak) -> OverlapPeak {
        if other.ratio > self.ratio {
            other
        } else {
            self
        }
    }
}

/// Read-only particle data for the force pass.
pub(crate) struct State<'a, S: Space> {
    pub position: &'a [S::Vector],
    pub velocity: &'a [S::Vector],
    pub angular_velocity: &'a [S::Angular],
    pub radius: &'a [f64],
    pub mass: &'a [f64],
}

struct Chunk<'a, S: Space, H> {
    owners: std::ops::Range<usize>,
    pair_start: usize,
    wall_start: usize,
    force: &'a mut [S::Vector],
    torque: &'a mut [S::Angular],
    reaction: &'a mut [S::Vector],
    reaction_torque: &'a mut [S::Angular],
    history: &'a mut [H],
    wall_history: &'a mut [H],
}

/// Pass 1: owner forces and per-pair reactions. Returns the overlap peak.
#[allow(clippy::too_many_arguments)]
pub(crate) fn pair_pass<S: Space, L: ContactLaw<S>, const PERIODIC: bool>(
    law: &L,
    state: &State<'_, S>,
    owner_force: &mut [S::Vector],
    owner_torque: &mut [S::Angular],
    list: &mut NeighborList<S, L::History>,
    walls: &[Wall<S>],
    periods: Periods,
    dt: f64,
    pool: &rayon::ThreadPool,
) -> OverlapPeak {
    let n = owner_force.len();
    let rot = L::TANGENTIAL;
    // Split every mutable array at the same fixed chunk boundaries.
    let mut chunks: Vec<Chunk<'_, S, L::History>> = Vec::with_capacity(n.div_ceil(CHUNK));
    {
        let (mut f, mut t) = (owner_force, owner_torque);
        let mut r = list.reaction.as_mut_slice();
        let mut rt = list.reaction_torque.as_mut_slice();
        let mut h = list.history.as_mut_slice();
        let mut wh = list.wall_history.as_mut_slice();
        let mut a = 0;
        while a < n {
            let b = (a + CHUNK).min(n);
            let (pa, pb) = (list.offsets[a] as usize, list.offsets[b] as usize);
            let (wa, wb) = (list.wall_offsets[a] as usize, list.wall_offsets[b] as usize);
            let (f1, f2) = std::mem::take(&mut f).split_at_mut(b - a);
            let (t1, t2) = std::mem::take(&mut t).split_at_mut(if rot { b - a } else { 0 });
            let (r1, r2) = std::mem::take(&mut r).split_at_mut(pb - pa);
            let (rt1, rt2) = std::mem::take(&mut rt).split_at_mut(if rot { pb - pa } else { 0 });
            let (h1, h2) = std::mem::take(&mut h).split_at_mut(pb - pa);
            let (wh1, wh2) = std::mem::take(&mut wh).split_at_mut(wb - wa);
            chunks.push(Chunk {
                owners: a..b,
                pair_start: pa,
                wall_start: wa,
                force: f1,
                torque: t1,
                reaction: r1,
                reaction_torque: rt1,
                history: h1,
                wall_history: wh1,
            });
            (f, t, r, rt, h, wh) = (f2, t2, r2, rt2, h2, wh2);
            a = b;
        }
    }
    let offsets = &list.offsets;
    let partners = &list.partners;
    let wall_offsets = &list.wall_offsets;
    let wall_ids = &list.wall_ids;
    pool.install(|| {
        chunks
            .into_par_iter()
            .map(|c| {
                let mut peak = OverlapPeak::NONE;
                for i in c.owners.clone() {
                    let li = i - c.owners.start;
                    let xi = state.position[i];
                    let vi = state.velocity[i];
                    let wi = state.angular_velocity[i];
                    let ri = state.radius[i];
                    let mi = state.mass[i];
                    let mut fi = S::zero();
                    let mut ti = S::zero_angular();
                    for k in offsets[i] as usize..offsets[i + 1] as usize {
                        let lk = k - c.pair_start;
                        let j = partners[k] as usize;
                        let mut d = xi - state.position[j];
                        if PERIODIC {
                            d = periods.image::<S>(d);
                        }
                        let rj = state.radius[j];
                        let pair = PairState {
                            separation: d,
                            radii: [ri, rj],
                            velocities: [vi, state.velocity[j]],
                            angular_velocities: if rot {
                                [wi, state.angular_velocity[j]]
                            } else {
                                [S::zero_angular(); 2]
                            },
                            effective_mass: effective_mass(mi, state.mass[j]),
                        };
                        match pair_forces(law, &pair, dt, &mut c.history[lk]) {
                            Some(p) => {
                                fi += p.force;
                                c.reaction[lk] = -p.force;
                                if rot {
                                    ti += p.torque_i;
                                    c.reaction_torque[lk] = p.torque_j;
                                }
                                let ratio = p.overlap / (2.0 * ri.min(rj));
                                if ratio > peak.ratio {
                                    peak = OverlapPeak {
                                        ratio,
                                        i,
                                        j: Some(j),
                                    };
                                }
                            }
                            None => {
                                c.history[lk] = L::History::default();
                                c.reaction[lk] = S::zero();
                                if rot {
                                    c.reaction_torque[lk] = S::zero_angular();
                                }
                            }
                        }
                    }
                    for k in wall_offsets[i] as usize..wall_offsets[i + 1] as usize {
                        let lk = k - c.wall_start;
                        let wall = &walls[wall_ids[k] as usize];
                        let dist = wall.distance(&xi);
                        match wall_forces(
                            law,
                            &wall.normal,
                            dist,
                            ri,
                            &vi,
                            &wi,
                            mi,
                            dt,
                            &mut c.wall_history[lk],
                        ) {
                            Some(w) => {
                                fi += w.force;
                                if rot {
                                    ti += w.torque;
                                }
                                let ratio = w.overlap / (2.0 * ri);
                                if ratio > peak.ratio {
                                    peak = OverlapPeak { ratio, i, j: None };
                                }
                            }
                            None => c.wall_history[lk] = L::History::default(),
                        }
                    }
                    c.force[li] = fi;
                    if rot {
                        c.torque[li] = ti;
                    }
                }
                peak
            })
            .reduce(|| OverlapPeak::NONE, OverlapPeak::max)
    })
}

/// Pass 2: total force = owner sum + reactions (in pair order); then, if
/// `kick`, the velocity completion `v = ṽ + ½ dt (F_new − F_old)/m` (and the
/// same for spin). Returns the first particle whose force or velocity is not
/// finite.
#[allow(clippy::too_many_arguments)]
pub(crate) fn gather_pass<S: Space, H: Send + Sync>(
    rot: bool,
    list: &NeighborList<S, H>,
    owner_force: &[S::Vector],
    owner_torque: &[S::Angular],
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
    let ro = &list.reverse_offsets;
    let rev = &list.reverse;
    let reaction = &list.reaction;
    let reaction_torque = &list.reaction_torque;
    pool.install(|| {
        force
            .par_chunks_mut(CHUNK)
            .zip(torque.par_chunks_mut(CHUNK))
            .zip(velocity.par_chunks_mut(CHUNK))
            .zip(angular_velocity.par_chunks_mut(CHUNK))
            .enumerate()
            .filter_map(|(c, (((f, t), v), w))| {
                let base = c * CHUNK;
                let mut bad = None;
                for li in 0..f.len() {
                    let i = base + li;
                    let pairs = &rev[ro[i] as usize..ro[i + 1] as usize];
                    let mut fi = owner_force[i];
                    for &k in pairs {
                        fi += reaction[k as usize];
                    }
                    if kick {
                        v[li] += (fi - f[li]) * (inv_mass[i] * half_dt);
                    }
                    f[li] = fi;
                    if rot {
                        let mut ti = owner_torque[i];
                        for &k in pairs {
                            ti += reaction_torque[k as usize];
                        }
                        if kick {
                            w[li] += (ti - t[li]) * (inv_inertia[i] * half_dt);
                        }
                        t[li] = ti;
                        if bad.is_none() && !S::angular_is_finite(&w[li]) {
                            bad = Some(i);
                        }
                    }
                    if bad.is_none() && !(S::is_finite(&fi) && S::is_finite(&v[li])) {
                        bad = Some(i);
                    }
                }
                bad
            })
            .min()
    })
}

/// Opening half of velocity Verlet (after the drag factor `decay`, if not 1):
/// `v_{n+½} = v_n + ½ dt a_n`,
/// `x += dt v_{n+½}`, then stores the predicted `ṽ = v_{n+½} + ½ dt a_n`
/// (same for spin). Returns the largest squared displacement since the last
/// rebuild.
#[allow(clippy::too_many_arguments)]
pub(crate) fn drift_pass<S: Space>(
    rot: bool,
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
                for li in 0..x.len() {
                    let i = base + li;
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
                }
                max_sq
            })
            .reduce(|| 0.0, f64::max)
    })
}
