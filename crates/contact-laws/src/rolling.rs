//! Rolling resistance: [`RollingResistance`] and the [`WithRolling`]
//! wrapper that adds it to any law.
//!
//! The model is LAMMPS's `rolling sds` (spring–dashpot–slider; Luding 2008,
//! Wang et al. 2015): with `R = R_eff = d_ij/4` and the relative spin
//! `ω = ω_i − ω_j`, the rolling velocity and displacement are
//! $$\mathbf v_r = R\,\boldsymbol\omega\times\mathbf n, \qquad
//! \boldsymbol\psi \leftarrow R(\boldsymbol\psi) + \mathbf v_r\,dt,$$
//! (`R(ψ)` rotates the old `ψ` into the tangent plane, keeping its length),
//! the rolling force and the torque it exerts are
//! $$\mathbf f_r = -k_r\boldsymbol\psi - \gamma_r\mathbf v_r,\quad
//! |\mathbf f_r| \le \mu_r \max(f_n, 0), \qquad
//! \boldsymbol\tau_i = R\,\mathbf n\times\mathbf f_r = -\boldsymbol\tau_j,$$
//! with `ψ` rescaled with `f_r` when the cap bites. The torque does work
//! `τ_i·ω_i + τ_j·ω_j = f_r·v_r`: the spring stores energy `½ k_r ψ²`, the
//! dashpot and the slider only remove it. Twisting (spin about `n`) is not
//! resisted.
//!
//! Off by default. It is for preparing frictional beds (a sphere on two
//! neighbours can otherwise roll along their groove undamped) and for
//! scenes that need it; the paper's model has none.

use crate::error::{ParameterError, non_negative};
use crate::kind::Kind;
use crate::law::{ContactForce, ContactInput, ContactLaw};
use crate::space::Space;
use crate::tangential::rotate_into_plane;

/// The parameters of the rolling spring–dashpot–slider (LAMMPS `rolling sds
/// k_r γ_r μ_r`, number for number).
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RollingResistance {
    /// `k_r ≥ 0`, force per length.
    pub stiffness: f64,
    /// `γ_r ≥ 0`, force per velocity.
    pub damping: f64,
    /// `μ_r ≥ 0`, the rolling friction coefficient.
    pub mu: f64,
}

impl RollingResistance {
    /// Checks every field is finite and ≥ 0.
    pub fn new(stiffness: f64, damping: f64, mu: f64) -> Result<Self, ParameterError> {
        Ok(Self {
            stiffness: non_negative("rolling.stiffness", stiffness)?,
            damping: non_negative("rolling.damping", damping)?,
            mu: non_negative("rolling.mu", mu)?,
        })
    }
}

/// The history of a law with rolling resistance: the inner law's and the
/// rolling displacement `ψ`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct RollingHistory<H, S: Space> {
    /// The inner law's history.
    pub inner: H,
    /// `ψ`, in the tangent plane.
    pub rolling: S::Vector,
}

impl<H: Default, S: Space> Default for RollingHistory<H, S> {
    fn default() -> Self {
        Self {
            inner: H::default(),
            rolling: S::zero(),
        }
    }
}

/// Any law `L` with [`RollingResistance`] added.
///
/// ```
/// use contact_laws::*;
/// let inner = Contact::new(Hertzian::new(1.0e4)?, Viscous::new(0.0)?, CundallStrack::new(0.5)?);
/// let law = WithRolling::new(inner, RollingResistance::new(100.0, 0.0, 0.1)?);
/// // A sphere pair at rest, j spinning about x: i feels a torque resisting it.
/// let mut c = ContactInput::<Dim3>::at_rest(0.01, Vec3::z(), [0.5, 0.5], 0.26);
/// c.relative_spin = Vec3::new(-1.0, 0.0, 0.0);
/// let mut h = Default::default();
/// let f = law.force(&c, &mut h);
/// // v_r = R ω × n = 0.25 · (0, 1, 0); ψ = v_r dt; f_r = −k ψ; τ = R n × f_r.
/// let fr = -100.0 * 0.25e-3;
/// assert!((f.torque - Vec3::new(-0.25 * fr, 0.0, 0.0)).norm() < 1e-15);
/// # Ok::<(), contact_laws::ParameterError>(())
/// ```
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct WithRolling<L> {
    /// The law of the forces.
    pub law: L,
    /// The rolling resistance.
    pub rolling: RollingResistance,
}

impl<L> WithRolling<L> {
    /// `law` with rolling resistance.
    pub const fn new(law: L, rolling: RollingResistance) -> Self {
        Self { law, rolling }
    }
}

impl<S: Space, L: ContactLaw<S>> ContactLaw<S> for WithRolling<L> {
    type History = RollingHistory<L::History, S>;
    // Rolling needs the spin, whatever the inner law.
    const TANGENTIAL: bool = true;
    const TORQUE: bool = true;
    const KINDS: usize = L::KINDS;

    #[inline(always)]
    fn spin_lever(&self, radius: f64, overlap: f64, kinds: [crate::Kind; 2]) -> f64 {
        self.law.spin_lever(radius, overlap, kinds)
    }

    #[inline(always)]
    fn force(&self, c: &ContactInput<S>, h: &mut Self::History) -> ContactForce<S> {
        let mut f = self.law.force(c, &mut h.inner);
        let r = 0.25 * c.pair_diameter;
        let n = &c.normal;
        let vr = S::spin_velocity(&c.relative_spin, n) * r;
        let mut psi = rotate_into_plane::<S>(h.rolling, n) + vr * c.dt;
        let RollingResistance {
            stiffness,
            damping,
            mu,
        } = self.rolling;
        let mut fr = -(psi * stiffness) - vr * damping;
        let cap = mu * f.normal.max(0.0);
        let fr_sq = S::norm_squared(&fr);
        if fr_sq > cap * cap {
            let scale = cap / fr_sq.sqrt();
            fr *= scale;
            psi *= scale;
        }
        h.rolling = psi;
        let torque = S::moment(n, &fr) * r;
        if L::TORQUE {
            f.torque += torque;
        } else {
            f.torque = torque;
        }
        f
    }

    fn elastic_energy(&self, overlap: f64, pair_diameter: f64, h: &Self::History) -> f64 {
        self.law.elastic_energy(overlap, pair_diameter, &h.inner)
            + 0.5 * self.rolling.stiffness * S::norm_squared(&h.rolling)
    }

    fn elastic_energy_between(
        &self,
        overlap: f64,
        radii: [f64; 2],
        kinds: [Kind; 2],
        h: &Self::History,
    ) -> f64 {
        self.law
            .elastic_energy_between(overlap, radii, kinds, &h.inner)
            + 0.5 * self.rolling.stiffness * S::norm_squared(&h.rolling)
    }
}
