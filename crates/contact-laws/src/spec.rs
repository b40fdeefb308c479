//! [`LawSpec`]: a contact law as plain, serialisable data, and the dispatch
//! from that data to a concrete, monomorphized law type.
//!
//! Scenes are read from files, so the law is only known at run time; the
//! engine, however, wants the law as a type. [`LawSpec::visit`] bridges the
//! two: it picks the concrete type from the data (Hookean when `α = 1`,
//! Hertzian when `α = 3/2`, the general power law otherwise; frictionless
//! when `μ = 0`, Cundall–Strack otherwise) and hands it to a
//! [`LawVisitor`], whose generic `visit` is compiled once per type — so the
//! hot loop is still monomorphized.

use serde::{Deserialize, Serialize};

use crate::composite::Contact;
use crate::damping::Viscous;
use crate::error::{ParameterError, non_negative, positive};
use crate::law::ContactLaw;
use crate::normal::{Hertzian, Hookean, PowerLaw};
use crate::space::Space;
use crate::split::BySize;
use crate::tangential::{CundallStrack, Frictionless};

/// A contact law described by its parameters.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LawSpec {
    /// `K` (2D, force per length) or `E*` (3D, force per area); > 0.
    pub modulus: f64,
    /// Force exponent `α > 0` (1: Hookean, 1.5: Hertzian).
    pub alpha: f64,
    /// Viscous normal damping rate `γ_n ≥ 0` (see [`Viscous`]).
    pub gamma_n: f64,
    /// Friction coefficient `μ ≥ 0`; 0 selects the frictionless fast path.
    #[serde(default)]
    pub mu: f64,
    /// `k_t/k_n ≥ 0` for the tangential spring.
    #[serde(default = "default_stiffness_ratio")]
    pub stiffness_ratio: f64,
    /// Tangential damping rate `γ_t ≥ 0`.
    #[serde(default)]
    pub gamma_t: f64,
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

impl LawSpec {
    /// A law whose normal damping gives restitution `e` to a collision of two
    /// reference grains (pair diameter `d_ref`, effective mass `m_ref`) at
    /// relative speed `v_ref` (the speed only matters when `α ≠ 1`, see
    /// [`Viscous::from_restitution`]).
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
            modulus: positive("modulus", modulus)?,
            alpha: positive("alpha", alpha)?,
            gamma_n: 0.0,
            mu: non_negative("mu", mu)?,
            stiffness_ratio: default_stiffness_ratio(),
            gamma_t: 0.0,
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

    /// Checks every field's range.
    pub fn validate(&self) -> Result<(), ParameterError> {
        positive("modulus", self.modulus)?;
        positive("alpha", self.alpha)?;
        non_negative("gamma_n", self.gamma_n)?;
        non_negative("mu", self.mu)?;
        non_negative("stiffness_ratio", self.stiffness_ratio)?;
        non_negative("gamma_t", self.gamma_t)?;
        Ok(())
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

    /// Builds the concrete law and hands it to `visitor`.
    ///
    /// ```
    /// use contact_laws::{ContactLaw, Dim2, LawSpec, LawVisitor};
    /// struct Tangential;
    /// impl LawVisitor<Dim2> for Tangential {
    ///     type Output = bool;
    ///     fn visit<L: ContactLaw<Dim2> + Copy + std::fmt::Debug + 'static>(self, _: L) -> bool {
    ///         L::TANGENTIAL
    ///     }
    /// }
    /// let spec = LawSpec { modulus: 785.0, alpha: 1.0, gamma_n: 1.0, mu: 0.0, stiffness_ratio: 2.0 / 7.0, gamma_t: 0.0 };
    /// assert!(!spec.visit::<Dim2, _>(Tangential)?);
    /// assert!(LawSpec { mu: 0.5, ..spec }.visit::<Dim2, _>(Tangential)?);
    /// # Ok::<(), contact_laws::ParameterError>(())
    /// ```
    pub fn visit<S: Space, V: LawVisitor<S>>(
        &self,
        visitor: V,
    ) -> Result<V::Output, ParameterError> {
        self.validate()?;
        let damping = Viscous {
            gamma_n: self.gamma_n,
        };
        let friction = (self.mu > 0.0).then_some(CundallStrack {
            mu: self.mu,
            stiffness_ratio: self.stiffness_ratio,
            gamma_t: self.gamma_t,
        });
        let m = self.modulus;
        Ok(match (self.normal_kind(), friction) {
            (NormalKind::Hookean, None) => {
                visitor.visit(Contact::new(Hookean { modulus: m }, damping, Frictionless))
            }
            (NormalKind::Hookean, Some(f)) => {
                visitor.visit(Contact::new(Hookean { modulus: m }, damping, f))
            }
            (NormalKind::Hertzian, None) => {
                visitor.visit(Contact::new(Hertzian { modulus: m }, damping, Frictionless))
            }
            (NormalKind::Hertzian, Some(f)) => {
                visitor.visit(Contact::new(Hertzian { modulus: m }, damping, f))
            }
            (NormalKind::PowerLaw, None) => visitor.visit(Contact::new(
                PowerLaw {
                    modulus: m,
                    alpha: self.alpha,
                },
                damping,
                Frictionless,
            )),
            (NormalKind::PowerLaw, Some(f)) => visitor.visit(Contact::new(
                PowerLaw {
                    modulus: m,
                    alpha: self.alpha,
                },
                damping,
                f,
            )),
        })
    }
}

impl LawSpec {
    /// Builds a [`BySize`] law — `self` between grains, `large` for every
    /// contact of a body of radius `> radius_above` — and hands it to
    /// `visitor`.
    ///
    /// Both laws must belong to one type, so `large.alpha` must equal
    /// `self.alpha`; if either has friction both get the Cundall–Strack
    /// path (the frictionless one with `μ = 0`, which gives the same forces
    /// at the cost of the spin and history work).
    ///
    /// ```
    /// use contact_laws::{ContactLaw, Dim2, LawSpec, LawVisitor};
    /// struct Tangential;
    /// impl LawVisitor<Dim2> for Tangential {
    ///     type Output = bool;
    ///     fn visit<L: ContactLaw<Dim2> + Copy + std::fmt::Debug + 'static>(self, _: L) -> bool {
    ///         L::TANGENTIAL
    ///     }
    /// }
    /// let grains = LawSpec { modulus: 785.0, alpha: 1.0, gamma_n: 1.0, mu: 0.0, stiffness_ratio: 2.0 / 7.0, gamma_t: 0.0 };
    /// let rough = LawSpec { mu: 0.3, ..grains };
    /// assert!(grains.visit_by_size::<Dim2, _>(&rough, 2.0, Tangential)?);
    /// let hertz = LawSpec { alpha: 1.5, ..grains };
    /// assert_eq!(grains.visit_by_size::<Dim2, _>(&hertz, 2.0, Tangential).unwrap_err().field, "alpha");
    /// # Ok::<(), contact_laws::ParameterError>(())
    /// ```
    pub fn visit_by_size<S: Space, V: LawVisitor<S>>(
        &self,
        large: &LawSpec,
        radius_above: f64,
        visitor: V,
    ) -> Result<V::Output, ParameterError> {
        self.validate()?;
        large.validate()?;
        if large.alpha != self.alpha {
            return Err(ParameterError {
                field: "alpha",
                value: large.alpha,
                allowed: "equal to the grain-grain law's alpha (one normal law per scene)",
            });
        }
        positive("radius_above", radius_above)?;
        let damping = |l: &LawSpec| Viscous { gamma_n: l.gamma_n };
        let friction = |l: &LawSpec| CundallStrack {
            mu: l.mu,
            stiffness_ratio: l.stiffness_ratio,
            gamma_t: l.gamma_t,
        };
        let frictional = self.mu > 0.0 || large.mu > 0.0;
        macro_rules! split {
            ($normal:expr) => {{
                let (a, b) = ($normal(self), $normal(large));
                if frictional {
                    let law = BySize {
                        grains: Contact::new(a, damping(self), friction(self)),
                        large: Contact::new(b, damping(large), friction(large)),
                        radius_above,
                    };
                    visitor.visit(law)
                } else {
                    let law = BySize {
                        grains: Contact::new(a, damping(self), Frictionless),
                        large: Contact::new(b, damping(large), Frictionless),
                        radius_above,
                    };
                    visitor.visit(law)
                }
            }};
        }
        Ok(match self.normal_kind() {
            NormalKind::Hookean => split!(|l: &LawSpec| Hookean { modulus: l.modulus }),
            NormalKind::Hertzian => split!(|l: &LawSpec| Hertzian { modulus: l.modulus }),
            NormalKind::PowerLaw => split!(|l: &LawSpec| PowerLaw {
                modulus: l.modulus,
                alpha: l.alpha,
            }),
        })
    }
}
