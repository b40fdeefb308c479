//! When a run goes unstable: was the time step beyond the stability limit
//! of the stiffest contacts at that moment?
//!
//! Velocity Verlet is stable for a linear system while `ω_max dt < 2`, and
//! its explicit dashpot while `λ_max dt < 2`, with `ω²_max` and `λ_max` the
//! largest eigenvalues of `M⁻¹K` and `M⁻¹C`. Gershgorin's theorem bounds
//! both by twice the largest row sum, so with, for each body `i`,
//! `S_k(i) = Σ_c k_c/m_i` and `S_η(i) = Σ_c η_c/m_i` over its contacts,
//! $$ dt_{\rm spring} = \sqrt{2 / \max_i S_k(i)}, \qquad
//! dt_{\rm dashpot} = 1 / \max_i S_\eta(i) $$
//! are the step sizes below which the run is certainly stable (to the
//! linearisation). Contact `c` has the normal stiffness `k = α f_el/δ` of its
//! law at its present overlap and the dashpot `η` of its damping form, both
//! as the law gives them ([`LawSpec::normal_stiffness`],
//! [`LawSpec::normal_dashpot`]).

use contact_laws::{Kind, LawSpec, Space};
use dem_core::{Engine, Partner};

/// The stability bounds at one instant.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct StepLimit {
    /// `sqrt(2 / max S_k)`.
    pub spring: f64,
    /// `1 / max S_η` (∞ without damping).
    pub dashpot: f64,
    /// Stable id of the body with the tightest bound.
    pub id: u32,
}

impl StepLimit {
    /// The smaller of the two bounds.
    pub fn limit(&self) -> f64 {
        self.spring.min(self.dashpot)
    }
}

/// The bounds for the contacts of `sim` now, with `grains` the grain law
/// and `intruder` the law of contacts with an intruder; `None` without
/// contacts.
pub fn step_limit<S: Space>(
    sim: &dyn Engine<S>,
    grains: &LawSpec,
    intruder: &LawSpec,
) -> Option<StepLimit> {
    let p = sim.particles();
    let n = p.len();
    let (mut sk, mut se) = (vec![0.0f64; n], vec![0.0f64; n]);
    let mut any = false;
    for c in sim.contacts() {
        let i = c.i;
        let (j, rj, mj, kind_j) = match c.partner {
            Partner::Particle(j) => (Some(j), p.radii()[j], p.masses()[j], p.kinds()[j]),
            Partner::Wall(_) => (None, f64::INFINITY, f64::INFINITY, Kind::GRAIN),
        };
        let (ri, mi) = (p.radii()[i], p.masses()[i]);
        let with_intruder = p.kinds()[i] == Kind::INTRUDER || kind_j == Kind::INTRUDER;
        let law = if with_intruder { intruder } else { grains };
        let d = if rj.is_finite() {
            contact_laws::pair_diameter(ri, rj)
        } else {
            4.0 * ri
        };
        let m_eff = if mj.is_finite() {
            mi * mj / (mi + mj)
        } else {
            mi
        };
        let delta = c.overlap.max(1e-300);
        let k = law.normal_stiffness::<S>(delta, d);
        let eta = law.normal_dashpot::<S>(delta, d, m_eff);
        sk[i] += k / mi;
        se[i] += eta / mi;
        if let Some(j) = j {
            sk[j] += k / mj;
            se[j] += eta / mj;
        }
        any = true;
    }
    if !any {
        return None;
    }
    let (mut worst, mut limit) = (0, f64::INFINITY);
    let mut out = StepLimit {
        spring: f64::INFINITY,
        dashpot: f64::INFINITY,
        id: 0,
    };
    for b in 0..n {
        let spring = if sk[b] > 0.0 {
            (2.0 / sk[b]).sqrt()
        } else {
            f64::INFINITY
        };
        let dashpot = if se[b] > 0.0 {
            1.0 / se[b]
        } else {
            f64::INFINITY
        };
        out.spring = out.spring.min(spring);
        out.dashpot = out.dashpot.min(dashpot);
        if spring.min(dashpot) < limit {
            limit = spring.min(dashpot);
            worst = b;
        }
    }
    out.id = p.ids()[worst];
    Some(out)
}
