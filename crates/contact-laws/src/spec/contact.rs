//! What a law knows of one contact: the head-on collision (and from it the
//! contact time), the normal stiffness and the dashpot. The time step, the
//! stability bound and the envelope ask these instead of recomputing them.

use super::*;

impl LawSpec {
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

    /// The contact time of a head-on collision of two grains of diameter
    /// `d` and mass `m` (effective mass `m/2`) at relative speed `v`,
    /// numerically for any α with the law's own dashpot; a collision the
    /// dashpot captures (the grains never separate) takes its undamped
    /// contact time. NaN if the law or the arguments are invalid.
    ///
    /// ```
    /// use contact_laws::{Dim2, LawSpec};
    /// // Hookean, undamped: t_c = π sqrt(m_eff/K).
    /// let law = LawSpec::viscous(785.0, 1.0, 0.0);
    /// let t = law.contact_time::<Dim2>(1.0, 2.0, 1.0);
    /// // Numerically (RK4, 4000 steps per δ_max/v): to far below 1e-9.
    /// assert!((t - std::f64::consts::PI * (1.0f64 / 785.0).sqrt()).abs() < 1e-9 * t);
    /// ```
    pub fn contact_time<S: Space>(&self, d: f64, m: f64, v: f64) -> f64 {
        let m_eff = 0.5 * m;
        let damped = self
            .binary_collision::<S>(d, m_eff, v, false)
            .map_or(f64::NAN, |c| c.duration);
        if damped.is_finite() {
            damped
        } else {
            self.binary_collision::<S>(d, m_eff, v, true)
                .map_or(f64::NAN, |c| c.duration)
        }
    }

    /// The tangent normal stiffness `k = df_el/dδ = α f_el/δ` of a contact
    /// at overlap `δ > 0` and pair diameter `d` (the spring a stability
    /// bound takes).
    pub fn normal_stiffness<S: Space>(&self, overlap: f64, pair_diameter: f64) -> f64 {
        self.alpha * self.secant_stiffness::<S>(overlap, pair_diameter)
    }

    /// The secant normal stiffness `f_el/δ` of the law's normal force.
    fn secant_stiffness<S: Space>(&self, overlap: f64, pair_diameter: f64) -> f64 {
        let m = self.modulus;
        match self.normal_kind() {
            NormalKind::Hookean => {
                Hookean { modulus: m }.secant_stiffness::<S>(overlap, pair_diameter)
            }
            NormalKind::Hertzian => {
                Hertzian { modulus: m }.secant_stiffness::<S>(overlap, pair_diameter)
            }
            NormalKind::PowerLaw => PowerLaw {
                modulus: m,
                alpha: self.alpha,
            }
            .secant_stiffness::<S>(overlap, pair_diameter),
        }
    }

    /// The normal dashpot `η_n` (force per unit normal velocity) of a
    /// contact at overlap `δ`, pair diameter `d` and effective mass `m`,
    /// from the law's damping form ([`NormalDamping::coefficient`]).
    pub fn normal_dashpot<S: Space>(
        &self,
        overlap: f64,
        pair_diameter: f64,
        effective_mass: f64,
    ) -> f64 {
        let input = crate::damping::DampingInput {
            overlap,
            pair_diameter,
            effective_mass,
            stiffness: self.secant_stiffness::<S>(overlap, pair_diameter),
        };
        match self.damping {
            DampingForm::Viscous => Viscous {
                gamma_n: self.gamma_n,
            }
            .coefficient(&input),
            DampingForm::HertzViscous => HertzViscous {
                gamma_n: self.gamma_n,
            }
            .coefficient(&input),
            DampingForm::Restitution => self
                .restitution_dashpot()
                .map_or(0.0, |d| d.coefficient(&input)),
        }
    }
}
