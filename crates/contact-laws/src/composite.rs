//! [`Contact`]: a law composed as normal law × normal damping × tangential law.

use wide::f64x4;

use crate::damping::{DampingInput, NormalDamping};
use crate::lanes::{ContactLanes, ForceLanes, LANES};
use crate::law::{ContactForce, ContactInput, ContactLaw};
use crate::normal::NormalLaw;
use crate::space::Space;
use crate::tangential::{TangentialInput, TangentialLanes, TangentialLaw};

/// A contact law built from an elastic normal law `N`, a normal damping `D`
/// and a tangential law `T`:
/// `f_n = f_el(δ) − η_n v_n`, `f_t = T(ξ, v_t; μ f_n, k_n = f_el/δ, η_n)`.
///
/// ```
/// use contact_laws::{Contact, ContactInput, ContactLaw, CundallStrack, Dim2, Hookean, Vec2, Viscous};
/// let law = Contact::new(Hookean::new(785.0)?, Viscous::new(2.0)?, CundallStrack::new(0.5)?);
/// let mut input = ContactInput::<Dim2>::at_rest(0.01, Vec2::new(0.0, 1.0), [0.5, 0.5], 0.4);
/// input.relative_velocity = Vec2::new(0.1, -0.2);
/// let mut spring = Default::default();
/// let f = law.force(&input, &mut spring);
/// // f_n = K δ − γ m v_n = 7.85 + 0.16
/// assert!((f.normal - 8.01).abs() < 1e-12);
/// assert!(f.tangential.norm() <= 0.5 * f.normal);
/// # Ok::<(), contact_laws::ParameterError>(())
/// ```
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Contact<N, D, T> {
    /// Elastic normal force.
    pub normal: N,
    /// Normal damping.
    pub damping: D,
    /// Tangential force.
    pub tangential: T,
}

impl<N, D, T> Contact<N, D, T> {
    /// Composes the three parts.
    pub const fn new(normal: N, damping: D, tangential: T) -> Self {
        Self {
            normal,
            damping,
            tangential,
        }
    }
}

impl<S, N, D, T> ContactLaw<S> for Contact<N, D, T>
where
    S: Space,
    N: NormalLaw,
    D: NormalDamping,
    T: TangentialLaw<S>,
{
    type History = T::History;
    const TANGENTIAL: bool = T::ACTIVE;
    /// Not batched: in the force pass the batch's gather and scatter cost
    /// more than its lanes save (scene (c) 8 % slower on the default
    /// target, and an AVX2 build that batched was slower than the default
    /// build; `BENCHMARKS.md`, "Contact kernels in lanes").
    const BATCHED: bool = false;

    #[inline(always)]
    fn force(&self, c: &ContactInput<S>, history: &mut T::History) -> ContactForce<S> {
        let kn = self
            .normal
            .secant_stiffness::<S>(c.overlap, c.pair_diameter);
        let v_n = S::dot(&c.relative_velocity, &c.normal);
        let damping = DampingInput {
            overlap: c.overlap,
            pair_diameter: c.pair_diameter,
            effective_mass: c.effective_mass,
            stiffness: kn,
        };
        let eta = self.damping.coefficient(&damping);
        let f_n = kn * c.overlap + -eta * v_n;
        let tangential = if T::ACTIVE {
            let input = TangentialInput {
                normal: c.normal,
                relative_velocity: c.relative_velocity,
                normal_force: f_n,
                normal_stiffness: kn,
                normal_damping: eta,
                damping_scale: self.damping.tangential_scale(&damping),
                overlap: c.overlap,
                pair_diameter: c.pair_diameter,
                effective_mass: c.effective_mass,
                dt: c.dt,
            };
            self.tangential.force(&input, history)
        } else {
            S::zero()
        };
        ContactForce::new(f_n, tangential)
    }

    /// The normal law, the dashpot and the tangential law each in their
    /// lane forms (the same operations as [`ContactLaw::force`], in the
    /// same order).
    #[inline(always)]
    fn force_lanes(&self, c: &ContactLanes<S>, history: &mut [T::History; LANES]) -> ForceLanes<S> {
        let kn = self
            .normal
            .secant_stiffness_lanes::<S>(c.overlap, c.pair_diameter);
        let eta = self
            .damping
            .coefficient_lanes(c.overlap, c.pair_diameter, c.effective_mass, kn);
        // v_n = v · n, summed in the order of `Space::dot`.
        let term = |k: usize| f64x4::new(c.relative_velocity[k]) * f64x4::new(c.normal[k]);
        let mut v_n = term(0);
        for k in 1..S::DIM {
            v_n += term(k);
        }
        let f_n = f64x4::new(kn) * f64x4::new(c.overlap) + -f64x4::new(eta) * v_n;
        let f_n = f_n.to_array();
        let mut out = ForceLanes::default();
        out.normal[..c.len()].copy_from_slice(&f_n[..c.len()]);
        if T::ACTIVE {
            let input = TangentialLanes {
                len: c.len(),
                normal: c.normal,
                relative_velocity: c.relative_velocity,
                normal_force: f_n,
                normal_stiffness: kn,
                normal_damping: eta,
                damping_scale: self.damping.tangential_scale_lanes(
                    c.overlap,
                    c.pair_diameter,
                    c.effective_mass,
                    kn,
                ),
                overlap: c.overlap,
                pair_diameter: c.pair_diameter,
                effective_mass: c.effective_mass,
                dt: c.dt,
            };
            out.tangential = self.tangential.force_lanes(&input, history);
        }
        out
    }

    #[inline(always)]
    fn spin_lever(&self, radius: f64, overlap: f64, _: [crate::Kind; 2]) -> f64 {
        self.tangential.spin_lever(radius, overlap)
    }

    fn elastic_energy(&self, overlap: f64, pair_diameter: f64, history: &T::History) -> f64 {
        let normal = self.normal.energy::<S>(overlap, pair_diameter);
        if T::ACTIVE {
            let kn = self.normal.secant_stiffness::<S>(overlap, pair_diameter);
            normal + self.tangential.energy(overlap, pair_diameter, kn, history)
        } else {
            normal
        }
    }
}
