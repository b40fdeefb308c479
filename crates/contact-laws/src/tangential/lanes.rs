//! The tangential laws in lanes ([`crate::lanes`]): the inputs of a batch
//! field by field, and the capped spring–dashpot of [`super::capped_spring`]
//! evaluated in SIMD lanes with the scalar form's operations in its order.

use wide::f64x4;

use super::{TangentialInput, TangentialLaw, TangentialSpring};
use crate::lanes::{LANES, Lanes};
use crate::space::Space;

/// A batch's [`TangentialInput`]s, field by field (vector component `k` of
/// lane `l` at `[k][l]`); lanes `len..` are padding.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct TangentialLanes {
    /// Live lanes.
    pub len: usize,
    /// [`TangentialInput::normal`].
    pub normal: [Lanes; 3],
    /// [`TangentialInput::relative_velocity`].
    pub relative_velocity: [Lanes; 3],
    /// [`TangentialInput::normal_force`].
    pub normal_force: Lanes,
    /// [`TangentialInput::normal_stiffness`].
    pub normal_stiffness: Lanes,
    /// [`TangentialInput::normal_damping`].
    pub normal_damping: Lanes,
    /// [`TangentialInput::damping_scale`].
    pub damping_scale: Lanes,
    /// [`TangentialInput::overlap`].
    pub overlap: Lanes,
    /// [`TangentialInput::pair_diameter`].
    pub pair_diameter: Lanes,
    /// [`TangentialInput::effective_mass`].
    pub effective_mass: Lanes,
    /// [`TangentialInput::dt`].
    pub dt: Lanes,
}

impl TangentialLanes {
    /// Lane `lane`'s input (`lane` modulo [`LANES`]).
    #[inline(always)]
    pub fn input<S: Space>(&self, lane: usize) -> TangentialInput<S> {
        let l = lane % LANES;
        TangentialInput {
            normal: S::from_fn(|k| self.normal[k][l]),
            relative_velocity: S::from_fn(|k| self.relative_velocity[k][l]),
            normal_force: self.normal_force[l],
            normal_stiffness: self.normal_stiffness[l],
            normal_damping: self.normal_damping[l],
            damping_scale: self.damping_scale[l],
            overlap: self.overlap[l],
            pair_diameter: self.pair_diameter[l],
            effective_mass: self.effective_mass[l],
            dt: self.dt[l],
        }
    }
}

/// [`TangentialLaw::force_lanes`] through `force`, one live lane at a time.
#[inline(always)]
pub(crate) fn force_each_lane<S: Space, T: TangentialLaw<S>>(
    law: &T,
    c: &TangentialLanes,
    history: &mut [T::History; LANES],
) -> [Lanes; 3] {
    let mut out = [[0.0; LANES]; 3];
    for (l, h) in history.iter_mut().enumerate().take(c.len) {
        let f = law.force(&c.input::<S>(l), h);
        for (k, row) in out.iter_mut().enumerate().take(S::DIM) {
            row[l] = S::component(&f, k);
        }
    }
    out
}

/// The Coulomb cap `μ max(f_n, 0)` of each lane.
#[inline(always)]
pub(crate) fn coulomb_cap_lanes(mu: f64, normal_force: Lanes) -> f64x4 {
    f64x4::splat(mu) * f64x4::new(normal_force).max(f64x4::splat(0.0))
}

/// `Σ_k a_k b_k` over the first `dim` components, in the order of
/// [`Space::dot`].
#[inline(always)]
fn dot(a: &[f64x4; 3], b: &[f64x4; 3], dim: usize) -> f64x4 {
    let mut s = a[0] * b[0];
    for k in 1..dim {
        s += a[k] * b[k];
    }
    s
}

/// [`super::capped_spring`] in lanes: per lane, the stiffness, the damping
/// and the cap given; updates the springs of the live lanes and returns
/// the tangential force components (zero in padding lanes).
#[inline(always)]
pub(crate) fn capped_spring_lanes<S: Space>(
    c: &TangentialLanes,
    stiffness: f64x4,
    damping: f64x4,
    cap: f64x4,
    history: &mut [TangentialSpring<S>; LANES],
) -> [Lanes; 3] {
    let dim = S::DIM;
    let zero = f64x4::splat(0.0);
    let n = c.normal.map(f64x4::new);
    let v = c.relative_velocity.map(f64x4::new);
    let mut xi = [zero; 3];
    for k in 0..dim {
        xi[k] = f64x4::new(core::array::from_fn(|l| {
            S::component(&history[l].displacement, k)
        }));
    }
    // v_t = v − n (v·n)
    let v_n = dot(&v, &n, dim);
    let mut vt = [zero; 3];
    for k in 0..dim {
        vt[k] = v[k] - n[k] * v_n;
    }
    // The old spring turned into the tangent plane, its length kept.
    let old_sq = dot(&xi, &xi, dim);
    let xi_n = dot(&xi, &n, dim);
    let mut xi_t = [zero; 3];
    for k in 0..dim {
        xi_t[k] = xi[k] - n[k] * xi_n;
    }
    let new_sq = dot(&xi_t, &xi_t, dim);
    let turn = new_sq.simd_gt(zero) & new_sq.simd_ne(old_sq);
    // Lanes that do not turn get their spring unchanged; their ratio (0/0
    // possibly) is discarded.
    let ratio = turn.select(old_sq / new_sq, f64x4::splat(1.0)).sqrt();
    let dt = f64x4::new(c.dt);
    let mut ft = [zero; 3];
    for k in 0..dim {
        xi_t[k] = turn.select(xi_t[k] * ratio, xi_t[k]);
        xi_t[k] += vt[k] * dt;
        ft[k] = -(xi_t[k] * stiffness) - vt[k] * damping;
    }
    // Sliding: force and spring scaled together by cap/|f_t|.
    let ft_sq = dot(&ft, &ft, dim);
    let slide = ft_sq.simd_gt(cap * cap);
    let scale = cap / slide.select(ft_sq, f64x4::splat(1.0)).sqrt();
    let mut out = [[0.0; LANES]; 3];
    let mut xi_out = [[0.0; LANES]; 3];
    for k in 0..dim {
        out[k] = slide.select(ft[k] * scale, ft[k]).to_array();
        xi_out[k] = slide.select(xi_t[k] * scale, xi_t[k]).to_array();
    }
    for (l, h) in history.iter_mut().enumerate().take(c.len) {
        h.displacement = S::from_fn(|k| xi_out[k][l]);
    }
    for row in out.iter_mut().take(dim) {
        row[c.len..].fill(0.0);
    }
    out
}
