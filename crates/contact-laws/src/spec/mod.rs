//! [`LawSpec`]: a contact law as plain, serialisable data, and the dispatch
//! from that data to a concrete, monomorphized law type.
//!
//! Scenes are read from files, so the law is only known at run time; the
//! engine, however, wants the law as a type. [`LawSpec::visit`] bridges the
//! two: it picks the concrete type from the data and hands it to a
//! [`LawVisitor`], whose generic `visit` is compiled once per type — so the
//! hot loop is still monomorphized. The choices:
//!
//! | field | values | selects |
//! |---|---|---|
//! | `alpha` | 1, 1.5, other | [`Hookean`], [`Hertzian`], [`PowerLaw`] |
//! | `damping` | `"viscous"` (default), `"hertz-viscous"` (α = 1.5 only), `"restitution"` | [`Viscous`] (`gamma_n`), [`HertzViscous`] (`gamma_n`), [`RestitutionDashpot`] (`restitution`) |
//! | `mu` | 0, > 0 | [`Frictionless`] (no history, no spin), a spring law |
//! | `tangential` | `"linear"` (default), `"mindlin"` (3D, α = 1.5 only) | [`CundallStrack`] (`stiffness_ratio`, `gamma_t`), [`Mindlin`] (`poisson`, `tangential_damping`, `convention`: `"ours"` (default) or `"lammps"`, a [`Convention`]) |
//! | `rolling` | absent (default), `{ stiffness, damping, mu }` | [`WithRolling`] around the law (spin on even at `mu = 0`) |
//!
//! A field that belongs to another choice (say `gamma_t` with `tangential =
//! "mindlin"`) is refused with its name, never silently ignored.
//!
//! **What gets compiled.** Each choice is a type, so every combination the
//! data can select is its own monomorphized engine: 27 per dimension in 3D
//! (Hookean and power law: 2 dashpots × {frictionless, linear, linear +
//! rolling}; Hertz: 3 dashpots × {frictionless, linear, Mindlin, and the two
//! with rolling}), 21 in 2D (no Mindlin). The combinations that make no
//! sense are refused instead of compiled (`hertz-viscous` needs α = 3/2;
//! Mindlin needs α = 3/2 and 3D; rolling always takes a spring law, with
//! `μ = 0` if friction is off). [`LawSpec::visit_table`] compiles the same set
//! inside a two-kind [`PairTable`]. `bed-prep` and `intruder` instantiate
//! their entry points once in debug builds, so test binaries share that
//! code instead of compiling it again.

use serde::{Deserialize, Serialize};

use crate::composite::Contact;
use crate::damping::{
    CollisionOutcome, HertzViscous, NormalDamping, RestitutionDashpot, Undamped, Viscous,
    binary_collision,
};
use crate::error::{ParameterError, non_negative, positive};
use crate::kind::Kind;
use crate::law::ContactLaw;
use crate::normal::{Hertzian, Hookean, NormalLaw, PowerLaw};
use crate::rolling::{RollingResistance, WithRolling};
use crate::space::Space;
use crate::table::PairTable;
use crate::tangential::{Convention, CundallStrack, Frictionless, Mindlin};

mod contact;
mod validate;
mod visit;

/// The normal dashpot a [`LawSpec`] selects.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DampingForm {
    /// [`Viscous`]: `η_n = γ_n m_eff`.
    #[default]
    Viscous,
    /// [`HertzViscous`]: `η_n = γ_n m_eff sqrt(δ R_eff)` (LAMMPS `gran/hertz/history`).
    HertzViscous,
    /// [`RestitutionDashpot`]: `η_n = β sqrt(m_eff k_n)`, `β` from `restitution`.
    Restitution,
}

/// The tangential spring a frictional [`LawSpec`] selects.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TangentialForm {
    /// [`CundallStrack`]: `k_t = κ k_n`.
    #[default]
    Linear,
    /// [`Mindlin`]: `k_t = 8 G* sqrt(δ R_eff)`.
    Mindlin,
}

/// A contact law described by its parameters.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LawSpec {
    /// `K` (2D, force per length) or `E*` (3D, force per area); > 0.
    pub modulus: f64,
    /// Force exponent `α > 0` (1: Hookean, 1.5: Hertzian).
    pub alpha: f64,
    /// The normal dashpot's form.
    #[serde(default)]
    pub damping: DampingForm,
    /// Damping rate `γ_n ≥ 0` of the `viscous` and `hertz-viscous` forms.
    #[serde(default)]
    pub gamma_n: f64,
    /// Restitution `e ∈ (0, 1]` of the `restitution` form (required there,
    /// refused elsewhere).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub restitution: Option<f64>,
    /// Friction coefficient `μ ≥ 0`; 0 selects the frictionless fast path.
    #[serde(default)]
    pub mu: f64,
    /// The tangential spring's form (used when `μ > 0` or with rolling).
    #[serde(default)]
    pub tangential: TangentialForm,
    /// `k_t/k_n ≥ 0` of the `linear` spring.
    #[serde(default = "default_stiffness_ratio")]
    pub stiffness_ratio: f64,
    /// Tangential damping rate `γ_t ≥ 0` of the `linear` spring.
    #[serde(default)]
    pub gamma_t: f64,
    /// Poisson ratio `ν ∈ [0, 0.5]` of the `mindlin` spring (required there).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poisson: Option<f64>,
    /// `x_γt ≥ 0` of the `mindlin` spring: its dashpot as a multiple of the
    /// normal one (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tangential_damping: Option<f64>,
    /// The `mindlin` spring's spin lever and sliding rule (default
    /// [`Convention::Ours`]; [`Convention::Lammps`] matches LAMMPS's
    /// `tangential mindlin`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub convention: Option<Convention>,
    /// Rolling resistance (off when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rolling: Option<RollingResistance>,
}

fn default_stiffness_ratio() -> f64 {
    CundallStrack::DEFAULT_STIFFNESS_RATIO
}

/// The normal-law family a [`LawSpec`] selects.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum NormalKind {
    /// `α = 1`.
    Hookean,
    /// `α = 3/2`.
    Hertzian,
    /// Any other `α` (uses `powf`).
    PowerLaw,
}

/// Receives the concrete law chosen by [`LawSpec::visit`].
pub trait LawVisitor<S: Space> {
    /// What the visit returns.
    type Output;
    /// Called once with the concrete law.
    fn visit<L: ContactLaw<S> + Copy + core::fmt::Debug + 'static>(self, law: L) -> Self::Output;
}

fn mindlin_below_3d(dimension: usize) -> ParameterError {
    refused(
        "tangential",
        dimension as f64,
        "\"linear\" in 2D (\"mindlin\" needs a sphere contact, dimension 3)",
    )
}

fn refused(field: &'static str, value: f64, allowed: &'static str) -> ParameterError {
    ParameterError {
        field,
        value,
        allowed,
    }
}

impl LawSpec {
    /// A law with viscous damping `gamma_n`, no friction, and every other
    /// field at its default.
    pub fn viscous(modulus: f64, alpha: f64, gamma_n: f64) -> Self {
        Self {
            modulus,
            alpha,
            damping: DampingForm::Viscous,
            gamma_n,
            restitution: None,
            mu: 0.0,
            tangential: TangentialForm::Linear,
            stiffness_ratio: default_stiffness_ratio(),
            gamma_t: 0.0,
            poisson: None,
            tangential_damping: None,
            convention: None,
            rolling: None,
        }
    }

    /// A law with the speed-independent restitution dashpot of restitution
    /// `e`, no friction, every other field at its default.
    pub fn with_restitution(modulus: f64, alpha: f64, restitution: f64) -> Self {
        Self {
            damping: DampingForm::Restitution,
            restitution: Some(restitution),
            ..Self::viscous(modulus, alpha, 0.0)
        }
    }

    /// The Hertz–Mindlin law users of LAMMPS, LIGGGHTS and EDEM run:
    /// Hertz (α = 3/2), restitution dashpot `e`, Mindlin friction `μ` with
    /// Poisson ratio `ν` (no tangential dashpot, no rolling resistance).
    pub fn hertz_mindlin(modulus: f64, restitution: f64, mu: f64, poisson: f64) -> Self {
        Self {
            mu,
            tangential: TangentialForm::Mindlin,
            poisson: Some(poisson),
            ..Self::with_restitution(modulus, 1.5, restitution)
        }
    }

    /// A law whose viscous normal damping gives restitution `e` to a
    /// collision of two reference grains (pair diameter `d_ref`, effective
    /// mass `m_ref`) at relative speed `v_ref` (the speed only matters when
    /// `α ≠ 1`, see [`Viscous::from_restitution`]).
    #[allow(clippy::too_many_arguments)]
    pub fn from_restitution<S: Space>(
        modulus: f64,
        alpha: f64,
        restitution: f64,
        mu: f64,
        d_ref: f64,
        m_ref: f64,
        v_ref: f64,
    ) -> Result<Self, ParameterError> {
        let spec = Self {
            mu: non_negative("mu", mu)?,
            ..Self::viscous(
                positive("modulus", modulus)?,
                positive("alpha", alpha)?,
                0.0,
            )
        };
        let damping = match spec.normal_kind() {
            NormalKind::Hookean => Viscous::from_restitution_hookean::<S>(
                &Hookean { modulus },
                restitution,
                d_ref,
                m_ref,
            )?,
            NormalKind::Hertzian => Viscous::from_restitution::<S, _>(
                &Hertzian { modulus },
                restitution,
                d_ref,
                m_ref,
                v_ref,
            )?,
            NormalKind::PowerLaw => Viscous::from_restitution::<S, _>(
                &PowerLaw { modulus, alpha },
                restitution,
                d_ref,
                m_ref,
                v_ref,
            )?,
        };
        Ok(Self {
            gamma_n: damping.gamma_n,
            ..spec
        })
    }

    /// The normal-law family selected by `alpha`.
    pub fn normal_kind(&self) -> NormalKind {
        if self.alpha == 1.0 {
            NormalKind::Hookean
        } else if self.alpha == 1.5 {
            NormalKind::Hertzian
        } else {
            NormalKind::PowerLaw
        }
    }

    /// Whether the law needs spin and a tangential history (friction or
    /// rolling resistance).
    pub fn needs_spin(&self) -> bool {
        self.mu > 0.0 || self.rolling.is_some()
    }

    /// Refuses a law that a space of `dimension` cannot run: Mindlin's
    /// tangential stiffness is that of a sphere contact, so `"mindlin"` with
    /// friction or rolling needs dimension 3.
    ///
    /// ```
    /// use contact_laws::{LawSpec, TangentialForm};
    /// let mut law = LawSpec::viscous(1e4, 1.5, 0.0);
    /// law.mu = 0.5;
    /// law.tangential = TangentialForm::Mindlin;
    /// assert!(law.check_dimension(3).is_ok());
    /// assert_eq!(law.check_dimension(2).unwrap_err().field, "tangential");
    /// ```
    pub fn check_dimension(&self, dimension: usize) -> Result<(), ParameterError> {
        if dimension != 3 && self.tangential == TangentialForm::Mindlin && self.needs_spin() {
            return Err(mindlin_below_3d(dimension));
        }
        Ok(())
    }

    /// The restitution dashpot's `β` (exact calibration for `alpha`).
    pub fn restitution_dashpot(&self) -> Result<RestitutionDashpot, ParameterError> {
        RestitutionDashpot::from_restitution(self.alpha, self.restitution.unwrap_or(1.0))
    }
}
