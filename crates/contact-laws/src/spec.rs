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
//! | `tangential` | `"linear"` (default), `"mindlin"` (3D, α = 1.5 only) | [`CundallStrack`] (`stiffness_ratio`, `gamma_t`), [`Mindlin`] (`poisson`, `tangential_damping`) |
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
use crate::kind::{Kind, PairTable};
use crate::law::ContactLaw;
use crate::normal::{Hertzian, Hookean, NormalLaw, PowerLaw};
use crate::rolling::{RollingResistance, WithRolling};
use crate::space::Space;
use crate::tangential::{CundallStrack, Frictionless, Mindlin};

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

    /// Checks every field's range and that each field belongs to the
    /// choices made (see the module docs).
    pub fn validate(&self) -> Result<(), ParameterError> {
        positive("modulus", self.modulus)?;
        positive("alpha", self.alpha)?;
        non_negative("gamma_n", self.gamma_n)?;
        non_negative("mu", self.mu)?;
        non_negative("stiffness_ratio", self.stiffness_ratio)?;
        non_negative("gamma_t", self.gamma_t)?;
        match self.damping {
            DampingForm::Viscous | DampingForm::HertzViscous => {
                if let Some(e) = self.restitution {
                    return Err(refused(
                        "restitution",
                        e,
                        "absent unless damping = \"restitution\" (viscous forms take gamma_n)",
                    ));
                }
                if self.damping == DampingForm::HertzViscous && self.alpha != 1.5 {
                    return Err(refused(
                        "alpha",
                        self.alpha,
                        "1.5 with damping = \"hertz-viscous\" (the LAMMPS Hertz dashpot)",
                    ));
                }
            }
            DampingForm::Restitution => {
                let Some(e) = self.restitution else {
                    return Err(refused(
                        "restitution",
                        f64::NAN,
                        "given (in (0, 1]) with damping = \"restitution\"",
                    ));
                };
                if !(e.is_finite() && e > 0.0 && e <= 1.0) {
                    return Err(refused("restitution", e, "finite and in (0, 1]"));
                }
                if self.gamma_n != 0.0 {
                    return Err(refused(
                        "gamma_n",
                        self.gamma_n,
                        "0 with damping = \"restitution\" (it takes restitution)",
                    ));
                }
            }
        }
        match self.tangential {
            TangentialForm::Linear => {
                if let Some(nu) = self.poisson {
                    return Err(refused(
                        "poisson",
                        nu,
                        "absent unless tangential = \"mindlin\"",
                    ));
                }
                if let Some(x) = self.tangential_damping {
                    return Err(refused(
                        "tangential_damping",
                        x,
                        "absent unless tangential = \"mindlin\" (linear takes gamma_t)",
                    ));
                }
            }
            TangentialForm::Mindlin => {
                let Some(nu) = self.poisson else {
                    return Err(refused(
                        "poisson",
                        f64::NAN,
                        "given (in [0, 0.5]) with tangential = \"mindlin\"",
                    ));
                };
                Mindlin::new(
                    self.mu,
                    self.modulus,
                    nu,
                    self.tangential_damping.unwrap_or(0.0),
                )?;
                if self.alpha != 1.5 {
                    return Err(refused(
                        "alpha",
                        self.alpha,
                        "1.5 with tangential = \"mindlin\" (a Hertz law)",
                    ));
                }
                if self.gamma_t != 0.0 {
                    return Err(refused(
                        "gamma_t",
                        self.gamma_t,
                        "0 with tangential = \"mindlin\" (it takes tangential_damping)",
                    ));
                }
                if self.stiffness_ratio != default_stiffness_ratio() {
                    return Err(refused(
                        "stiffness_ratio",
                        self.stiffness_ratio,
                        "the default with tangential = \"mindlin\" (k_t follows from poisson)",
                    ));
                }
            }
        }
        if let Some(r) = self.rolling {
            RollingResistance::new(r.stiffness, r.damping, r.mu)?;
        }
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

    /// Whether the law needs spin and a tangential history (friction or
    /// rolling resistance).
    pub fn needs_spin(&self) -> bool {
        self.mu > 0.0 || self.rolling.is_some()
    }

    /// The restitution dashpot's `β` (exact calibration for `alpha`).
    pub fn restitution_dashpot(&self) -> Result<RestitutionDashpot, ParameterError> {
        RestitutionDashpot::from_restitution(self.alpha, self.restitution.unwrap_or(1.0))
    }

    /// The head-on collision of two bodies (pair diameter `d`, effective
    /// mass `m_eff`, relative speed `v`) under this law's normal force and
    /// dashpot ([`binary_collision`]); `undamped` drops the dashpot.
    pub fn binary_collision<S: Space>(
        &self,
        pair_diameter: f64,
        effective_mass: f64,
        speed: f64,
        undamped: bool,
    ) -> Result<CollisionOutcome, ParameterError> {
        self.validate()?;
        positive("pair_diameter", pair_diameter)?;
        positive("effective_mass", effective_mass)?;
        positive("impact_speed", speed)?;
        fn with<S: Space, N: NormalLaw>(
            spec: &LawSpec,
            law: N,
            args: (f64, f64, f64, bool),
        ) -> Result<CollisionOutcome, ParameterError> {
            let (d, m, v, undamped) = args;
            fn run<S: Space, N: NormalLaw, D: NormalDamping>(
                law: &N,
                damping: D,
                (d, m, v): (f64, f64, f64),
            ) -> CollisionOutcome {
                binary_collision::<S, N>(law, &damping, d, m, v)
            }
            Ok(match (undamped, spec.damping) {
                (true, _) => run::<S, N, _>(&law, Undamped, (d, m, v)),
                (false, DampingForm::Viscous) => run::<S, N, _>(
                    &law,
                    Viscous {
                        gamma_n: spec.gamma_n,
                    },
                    (d, m, v),
                ),
                (false, DampingForm::HertzViscous) => run::<S, N, _>(
                    &law,
                    HertzViscous {
                        gamma_n: spec.gamma_n,
                    },
                    (d, m, v),
                ),
                (false, DampingForm::Restitution) => {
                    run::<S, N, _>(&law, spec.restitution_dashpot()?, (d, m, v))
                }
            })
        }
        let args = (pair_diameter, effective_mass, speed, undamped);
        let m = self.modulus;
        match self.normal_kind() {
            NormalKind::Hookean => with::<S, _>(self, Hookean { modulus: m }, args),
            NormalKind::Hertzian => with::<S, _>(self, Hertzian { modulus: m }, args),
            NormalKind::PowerLaw => with::<S, _>(
                self,
                PowerLaw {
                    modulus: m,
                    alpha: self.alpha,
                },
                args,
            ),
        }
    }

    /// Builds the concrete law and hands it to `visitor`.
    ///
    /// ```
    /// use contact_laws::{ContactLaw, Dim2, Dim3, LawSpec, LawVisitor, TangentialForm};
    /// struct Tangential;
    /// impl<S: contact_laws::Space> LawVisitor<S> for Tangential {
    ///     type Output = bool;
    ///     fn visit<L: ContactLaw<S> + Copy + std::fmt::Debug + 'static>(self, _: L) -> bool {
    ///         L::TANGENTIAL
    ///     }
    /// }
    /// let spec = LawSpec::viscous(785.0, 1.0, 1.0);
    /// assert!(!spec.visit::<Dim2, _>(Tangential)?);
    /// assert!(LawSpec { mu: 0.5, ..spec }.visit::<Dim2, _>(Tangential)?);
    /// // Hertz–Mindlin with a restitution dashpot: a 3D law.
    /// let hm = LawSpec::hertz_mindlin(1.0e4, 0.6, 0.5, 0.3);
    /// assert!(hm.visit::<Dim3, _>(Tangential)?);
    /// assert_eq!(hm.visit::<Dim2, _>(Tangential).unwrap_err().field, "tangential");
    /// # Ok::<(), contact_laws::ParameterError>(())
    /// ```
    pub fn visit<S: Space, V: LawVisitor<S>>(
        &self,
        visitor: V,
    ) -> Result<V::Output, ParameterError> {
        self.check_dimension::<S>()?;
        let plain = Plain { visitor };
        self.build(plain, None)
    }

    /// Builds a [`PairTable`] of two kinds — `self` between grains (and
    /// grain–wall), `intruder` for every contact of the intruder — and
    /// hands it to `visitor`.
    ///
    /// Both laws must belong to one type: the same `alpha`, `damping` and
    /// `tangential` choice. If either has friction (or rolling) both take
    /// the spring path (the one with `μ = 0` gives the same forces at the
    /// cost of the spin and history work); if either has rolling
    /// resistance, the other gets a zero one (no torque).
    ///
    /// ```
    /// use contact_laws::{ContactLaw, Dim2, LawSpec, LawVisitor};
    /// struct Kinds;
    /// impl LawVisitor<Dim2> for Kinds {
    ///     type Output = (bool, usize);
    ///     fn visit<L: ContactLaw<Dim2> + Copy + std::fmt::Debug + 'static>(self, _: L) -> (bool, usize) {
    ///         (L::TANGENTIAL, L::KINDS)
    ///     }
    /// }
    /// let grains = LawSpec::viscous(785.0, 1.0, 1.0);
    /// let rough = LawSpec { mu: 0.3, ..grains };
    /// assert_eq!(grains.visit_table::<Dim2, _>(&rough, Kinds)?, (true, 2));
    /// let hertz = LawSpec { alpha: 1.5, ..grains };
    /// assert_eq!(grains.visit_table::<Dim2, _>(&hertz, Kinds).unwrap_err().field, "alpha");
    /// # Ok::<(), contact_laws::ParameterError>(())
    /// ```
    pub fn visit_table<S: Space, V: LawVisitor<S>>(
        &self,
        intruder: &LawSpec,
        visitor: V,
    ) -> Result<V::Output, ParameterError> {
        self.check_dimension::<S>()?;
        intruder.validate()?;
        intruder.check_dimension::<S>()?;
        let same = |field: &'static str, value: f64, ok: bool| {
            if ok {
                Ok(())
            } else {
                Err(refused(
                    field,
                    value,
                    "the grain law's choice (one law type per scene: alpha, damping, tangential, rolling)",
                ))
            }
        };
        same("alpha", intruder.alpha, intruder.alpha == self.alpha)?;
        same("damping", f64::NAN, intruder.damping == self.damping)?;
        let frictional = self.needs_spin() || intruder.needs_spin();
        same(
            "tangential",
            f64::NAN,
            !frictional || intruder.tangential == self.tangential,
        )?;
        self.build(Table { visitor }, Some((intruder, frictional)))
    }

    fn check_dimension<S: Space>(&self) -> Result<(), ParameterError> {
        self.validate()?;
        if S::DIM != 3 && self.tangential == TangentialForm::Mindlin && self.needs_spin() {
            return Err(refused(
                "tangential",
                S::DIM as f64,
                "\"linear\" in 2D (\"mindlin\" needs a sphere contact, dimension 3)",
            ));
        }
        Ok(())
    }

    /// Dispatches on (normal, damping, tangential, rolling); `other` is the
    /// intruder's law for a table, with whether the table is frictional.
    fn build<S: Space, B: Builder<S>>(
        &self,
        builder: B,
        other: Option<(&LawSpec, bool)>,
    ) -> Result<B::Output, ParameterError> {
        let spin = other.map_or(self.needs_spin(), |(_, f)| f);
        let second = other.map(|(l, _)| l);
        macro_rules! with_tangential {
            ($normal:expr, $damping:expr) => {{
                let parts =
                    |l: &LawSpec| -> Result<_, ParameterError> { Ok(($normal(l), $damping(l)?)) };
                let (n, d) = parts(self)?;
                let o = second.map(|l| parts(l)).transpose()?;
                if !spin {
                    builder.finish(
                        Contact::new(n, d, Frictionless),
                        o.map(|(n2, d2)| Contact::new(n2, d2, Frictionless)),
                    )
                } else {
                    match self.tangential {
                        TangentialForm::Linear => {
                            let t = |l: &LawSpec| CundallStrack {
                                mu: l.mu,
                                stiffness_ratio: l.stiffness_ratio,
                                gamma_t: l.gamma_t,
                            };
                            let a = Contact::new(n, d, t(self));
                            let b = o.map(|(n2, d2)| Contact::new(n2, d2, t(second.unwrap())));
                            with_rolling(builder, self, second, a, b)
                        }
                        TangentialForm::Mindlin => {
                            let t = |l: &LawSpec| {
                                Mindlin::new(
                                    l.mu,
                                    l.modulus,
                                    l.poisson.unwrap_or(0.3),
                                    l.tangential_damping.unwrap_or(0.0),
                                )
                            };
                            let a = Contact::new(n, d, t(self)?);
                            let b = match o {
                                Some((n2, d2)) => Some(Contact::new(n2, d2, t(second.unwrap())?)),
                                None => None,
                            };
                            with_rolling(builder, self, second, a, b)
                        }
                    }
                }
            }};
        }
        macro_rules! with_damping {
            ($normal:expr) => {{
                match self.damping {
                    DampingForm::Viscous => {
                        with_tangential!($normal, |l: &LawSpec| Ok::<_, ParameterError>(Viscous {
                            gamma_n: l.gamma_n
                        }))
                    }
                    DampingForm::HertzViscous => {
                        with_tangential!($normal, |l: &LawSpec| Ok::<_, ParameterError>(
                            HertzViscous { gamma_n: l.gamma_n }
                        ))
                    }
                    DampingForm::Restitution => {
                        with_tangential!($normal, |l: &LawSpec| l.restitution_dashpot())
                    }
                }
            }};
        }
        match self.normal_kind() {
            NormalKind::Hookean => with_damping!(|l: &LawSpec| Hookean { modulus: l.modulus }),
            NormalKind::Hertzian => with_damping!(|l: &LawSpec| Hertzian { modulus: l.modulus }),
            NormalKind::PowerLaw => with_damping!(|l: &LawSpec| PowerLaw {
                modulus: l.modulus,
                alpha: l.alpha,
            }),
        }
    }
}

/// Wraps `a` (and `b`) with rolling resistance when the spec asks for it.
fn with_rolling<S: Space, B: Builder<S>, L: ContactLaw<S> + Copy + core::fmt::Debug + 'static>(
    builder: B,
    spec: &LawSpec,
    other: Option<&LawSpec>,
    a: L,
    b: Option<L>,
) -> Result<B::Output, ParameterError> {
    let none = RollingResistance {
        stiffness: 0.0,
        damping: 0.0,
        mu: 0.0,
    };
    match (spec.rolling, other.and_then(|l| l.rolling)) {
        (None, None) => builder.finish(a, b),
        (r, r2) => builder.finish(
            WithRolling::new(a, r.unwrap_or(none)),
            b.map(|b| WithRolling::new(b, r2.unwrap_or(none))),
        ),
    }
}

/// The last step of a dispatch: a plain law, or a table of two.
trait Builder<S: Space> {
    type Output;
    fn finish<L: ContactLaw<S> + Copy + core::fmt::Debug + 'static>(
        self,
        grains: L,
        intruder: Option<L>,
    ) -> Result<Self::Output, ParameterError>;
}

struct Plain<V> {
    visitor: V,
}

impl<S: Space, V: LawVisitor<S>> Builder<S> for Plain<V> {
    type Output = V::Output;
    fn finish<L: ContactLaw<S> + Copy + core::fmt::Debug + 'static>(
        self,
        grains: L,
        _: Option<L>,
    ) -> Result<V::Output, ParameterError> {
        Ok(self.visitor.visit(grains))
    }
}

struct Table<V> {
    visitor: V,
}

impl<S: Space, V: LawVisitor<S>> Builder<S> for Table<V> {
    type Output = V::Output;
    fn finish<L: ContactLaw<S> + Copy + core::fmt::Debug + 'static>(
        self,
        grains: L,
        intruder: Option<L>,
    ) -> Result<V::Output, ParameterError> {
        let intruder = intruder.unwrap_or(grains);
        let table = PairTable::<L, 2>::uniform(grains)
            .with(Kind::GRAIN, Kind::INTRUDER, intruder)?
            .with(Kind::INTRUDER, Kind::INTRUDER, intruder)?;
        Ok(self.visitor.visit(table))
    }
}
