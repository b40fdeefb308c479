//! [`LawSpec::visit`] and [`LawSpec::visit_table`]: the data to a
//! concrete, monomorphized law type.

use super::*;

impl LawSpec {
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
        self.check_for::<S>()?;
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
        self.check_for::<S>()?;
        intruder.validate()?;
        intruder.check_for::<S>()?;
        self.same_type_as(intruder)?;
        let frictional = self.needs_spin() || intruder.needs_spin();
        self.build(Table { visitor }, Some((intruder, frictional)))
    }

    fn check_for<S: Space>(&self) -> Result<(), ParameterError> {
        self.validate()?;
        self.check_dimension(S::DIM)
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
                        // Refused below 3D by `check_dimension`, which ran
                        // first; the inline const keeps the 2D engines of
                        // the Mindlin laws from being compiled at all.
                        TangentialForm::Mindlin if const { S::DIM != 3 } => {
                            Err(mindlin_below_3d(S::DIM))
                        }
                        TangentialForm::Mindlin => {
                            let t = |l: &LawSpec| {
                                Mindlin::new(
                                    l.mu,
                                    l.modulus,
                                    l.poisson.unwrap_or(0.3),
                                    l.tangential_damping.unwrap_or(0.0),
                                )
                                .map(|t| t.with_convention(l.convention.unwrap_or_default()))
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
