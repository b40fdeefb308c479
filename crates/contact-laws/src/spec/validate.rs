//! [`LawSpec::validate`]: every field's range, and that each field belongs
//! to the choices made.

use super::*;

impl LawSpec {
    /// Checks every field's range and that each field belongs to the
    /// choices made (see the module docs).
    // A flat list of checks, one per field and choice, in the order of the
    // struct's fields (about 100 lines on purpose).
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
                if self.convention.is_some() {
                    return Err(refused(
                        "convention",
                        f64::NAN,
                        "absent unless tangential = \"mindlin\"",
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

    /// Whether `other` is a law of the same type (the same monomorphized
    /// engine: equal `alpha` and `damping`, and equal `tangential` when
    /// either has friction or rolling), as the laws of one scene's kinds
    /// must be; the error names `other`'s field that differs.
    pub fn same_type_as(&self, other: &LawSpec) -> Result<(), ParameterError> {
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
        same("alpha", other.alpha, other.alpha == self.alpha)?;
        same("damping", f64::NAN, other.damping == self.damping)?;
        let frictional = self.needs_spin() || other.needs_spin();
        same(
            "tangential",
            f64::NAN,
            !frictional || other.tangential == self.tangential,
        )
    }
}
