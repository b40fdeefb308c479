//! Contact geometry: from two bodies (or a body and a wall) to a
//! [`ContactInput`], and from a [`ContactForce`] back to forces and torques.
//!
//! The contact point sits in the middle of the overlap, at a branch length
//! `a_i = r_i − δ/2` from the centre of `i` (and `a_j = r_j − δ/2`), so that
//! `a_i + a_j = |x_i − x_j|` and the pair's torques conserve angular momentum
//! exactly: `τ_i + τ_j + (x_i − x_j) × F = 0`. The spin enters the relative
//! velocity at the law's [`ContactLaw::spin_lever`], the same `a_i` unless
//! the law follows LAMMPS's convention.

use crate::kind::Kind;
use crate::law::{ContactForce, ContactInput, ContactLaw};
use crate::space::Space;

/// The kinematic state of two bodies `i`, `j` that may touch.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct PairState<S: Space> {
    /// `x_i − x_j` (already the minimum image under periodic boundaries).
    pub separation: S::Vector,
    /// Radii `[r_i, r_j]`.
    pub radii: [f64; 2],
    /// Velocities `[v_i, v_j]`.
    pub velocities: [S::Vector; 2],
    /// Angular velocities `[ω_i, ω_j]` (ignored by laws without tangential force).
    pub angular_velocities: [S::Angular; 2],
    /// Effective mass `m_i m_j/(m_i + m_j)`.
    pub effective_mass: f64,
    /// Kinds `[k_i, k_j]` (read by laws with [`ContactLaw::KINDS`] `> 1`).
    pub kinds: [Kind; 2],
}

/// Forces and torques on a touching pair.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct PairForces<S: Space> {
    /// Force on `i`; `j` feels `−force`.
    pub force: S::Vector,
    /// Torque on `i` about its centre.
    pub torque_i: S::Angular,
    /// Torque on `j` about its centre.
    pub torque_j: S::Angular,
    /// The overlap `δ > 0`.
    pub overlap: f64,
}

/// Harmonic-mean pair diameter `2 d_i d_j/(d_i + d_j) = 4 r_i r_j/(r_i + r_j)`.
#[inline(always)]
pub fn pair_diameter(radius_i: f64, radius_j: f64) -> f64 {
    4.0 * radius_i * radius_j / (radius_i + radius_j)
}

/// Effective mass `m_i m_j/(m_i + m_j)`.
#[inline(always)]
pub fn effective_mass(mass_i: f64, mass_j: f64) -> f64 {
    mass_i * mass_j / (mass_i + mass_j)
}

/// Evaluates `law` on a pair; `None` (history untouched) if they do not overlap.
///
/// ```
/// use contact_laws::{Contact, Dim3, Frictionless, Hertzian, Kind, PairState, Undamped, Vec3, pair_forces};
/// let law = Contact::new(Hertzian::new(1.0e4)?, Undamped, Frictionless);
/// let state = PairState::<Dim3> {
///     separation: Vec3::new(0.0, 0.0, 0.99),
///     radii: [0.5, 0.5],
///     velocities: [Vec3::zeros(); 2],
///     angular_velocities: [Vec3::zeros(); 2],
///     effective_mass: 0.26,
///     kinds: [Kind::GRAIN; 2],
/// };
/// let f = pair_forces(&law, &state, 1e-4, &mut ()).unwrap();
/// // f = E* d² (δ/d)^1.5 with d = 1, δ = 0.01
/// assert!((f.force.z - 1.0e4 * 0.01_f64.powf(1.5)).abs() < 1e-9);
/// # Ok::<(), contact_laws::ParameterError>(())
/// ```
#[inline(always)]
pub fn pair_forces<S: Space, L: ContactLaw<S>>(
    law: &L,
    state: &PairState<S>,
    dt: f64,
    history: &mut L::History,
) -> Option<PairForces<S>> {
    let contact = pair_contact(law, state, dt)?;
    let f = law.force(&contact.input, history);
    Some(contact.forces_of::<L>(&f))
}

/// A touching pair's [`ContactInput`] and the branch lengths its torques
/// act at: the first half of [`pair_forces`], for a caller that evaluates
/// the law elsewhere (in lanes, [`ContactLaw::force_lanes`]) and then
/// finishes with [`PairContact::forces_of`].
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct PairContact<S: Space> {
    /// What the law sees.
    pub input: ContactInput<S>,
    /// Branch lengths `a_i = r_i − δ/2`, `a_j = r_j − δ/2`.
    pub levers: [f64; 2],
}

/// The contact of `state`, or `None` when the bodies do not overlap (see
/// [`pair_forces`]).
#[inline(always)]
pub fn pair_contact<S: Space, L: ContactLaw<S>>(
    law: &L,
    state: &PairState<S>,
    dt: f64,
) -> Option<PairContact<S>> {
    let [ri, rj] = state.radii;
    let sum = ri + rj;
    let dist_sq = S::norm_squared(&state.separation);
    if dist_sq >= sum * sum {
        return None;
    }
    let dist = dist_sq.sqrt();
    let overlap = sum - dist;
    // Coincident centres: any direction is as good; pick the last axis.
    let normal = if dist > 0.0 {
        state.separation * (1.0 / dist)
    } else {
        S::from_fn(|k| if k == S::DIM - 1 { 1.0 } else { 0.0 })
    };
    let [vi, vj] = state.velocities;
    let mut relative_velocity = vi - vj;
    let (ai, aj) = (ri - 0.5 * overlap, rj - 0.5 * overlap);
    let mut relative_spin = S::zero_angular();
    if L::TANGENTIAL {
        let [wi, wj] = state.angular_velocities;
        // v_i + ω_i × (−a_i n) − (v_j + ω_j × (a_j n))
        let si = law.spin_lever(ri, overlap, state.kinds);
        let sj = law.spin_lever(rj, overlap, state.kinds);
        relative_velocity -= S::spin_velocity(&wi, &normal) * si;
        relative_velocity -= S::spin_velocity(&wj, &normal) * sj;
        if L::TORQUE {
            relative_spin = wi - wj;
        }
    }
    Some(PairContact {
        input: ContactInput {
            overlap,
            normal,
            relative_velocity,
            relative_spin,
            pair_diameter: pair_diameter(ri, rj),
            effective_mass: state.effective_mass,
            radii: [ri, rj],
            kinds: state.kinds,
            dt,
        },
        levers: [ai, aj],
    })
}

impl<S: Space> PairContact<S> {
    /// The forces and torques on the pair from the law's force `f` on `i`:
    /// the second half of [`pair_forces`]. `L` is the law that gave `f`
    /// (its `TANGENTIAL` and `TORQUE` say which parts to read).
    #[inline(always)]
    pub fn forces_of<L: ContactLaw<S>>(&self, f: &ContactForce<S>) -> PairForces<S> {
        let normal = self.input.normal;
        let [ai, aj] = self.levers;
        let force = f.total(&normal);
        let (torque_i, torque_j) = if L::TANGENTIAL {
            // τ_i = (−a_i n) × F, τ_j = (a_j n) × (−F): only f_t contributes;
            // a pure torque (rolling) acts on i and, reversed, on j.
            let m = S::moment(&normal, &f.tangential);
            let (ti, tj) = (m * (-ai), m * (-aj));
            if L::TORQUE {
                (ti + f.torque, tj - f.torque)
            } else {
                (ti, tj)
            }
        } else {
            (S::zero_angular(), S::zero_angular())
        };
        PairForces {
            force,
            torque_i,
            torque_j,
            overlap: self.input.overlap,
        }
    }
}

/// Forces and torque on a body touching a fixed wall.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct WallForces<S: Space> {
    /// Force on the body.
    pub force: S::Vector,
    /// Torque on the body about its centre.
    pub torque: S::Angular,
    /// The overlap `δ = r − distance > 0`.
    pub overlap: f64,
}

/// A body near a fixed plane wall.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct WallState<S: Space> {
    /// The wall's unit normal, pointing into the region where the body lives.
    pub normal: S::Vector,
    /// Signed distance of the body's centre from the plane.
    pub distance: f64,
    /// The body's radius.
    pub radius: f64,
    /// Its velocity.
    pub velocity: S::Vector,
    /// Its angular velocity.
    pub angular_velocity: S::Angular,
    /// Its mass (the effective mass against a fixed wall).
    pub mass: f64,
    /// Kinds `[body, wall]`.
    pub kinds: [Kind; 2],
}

/// Evaluates `law` between a body and a fixed plane wall (infinite radius and
/// mass: pair diameter `2 d`, effective mass `m`). `None` if they do not
/// overlap.
#[inline(always)]
pub fn wall_forces<S: Space, L: ContactLaw<S>>(
    law: &L,
    state: &WallState<S>,
    dt: f64,
    history: &mut L::History,
) -> Option<WallForces<S>> {
    let WallState {
        normal,
        distance,
        radius,
        velocity,
        angular_velocity,
        mass,
        kinds,
    } = *state;
    let overlap = radius - distance;
    if overlap <= 0.0 {
        return None;
    }
    let a = radius - 0.5 * overlap;
    let mut relative_velocity = velocity;
    let mut relative_spin = S::zero_angular();
    if L::TANGENTIAL {
        let lever = law.spin_lever(radius, overlap, kinds);
        relative_velocity -= S::spin_velocity(&angular_velocity, &normal) * lever;
        if L::TORQUE {
            relative_spin = angular_velocity;
        }
    }
    let input = ContactInput {
        overlap,
        normal,
        relative_velocity,
        relative_spin,
        pair_diameter: 4.0 * radius,
        effective_mass: mass,
        radii: [radius, f64::INFINITY],
        kinds,
        dt,
    };
    let f = law.force(&input, history);
    let force = f.total(&normal);
    let torque = if L::TANGENTIAL {
        let t = S::moment(&normal, &f.tangential) * (-a);
        if L::TORQUE { t + f.torque } else { t }
    } else {
        S::zero_angular()
    };
    Some(WallForces {
        force,
        torque,
        overlap,
    })
}
