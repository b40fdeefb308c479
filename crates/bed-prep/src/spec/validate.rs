//! [`BedSpec::validate`]: every field in its range, the error naming it.

use contact_laws::LawSpec;

use super::{BedSpec, Placement, Sides, SizeDistribution};
use crate::error::{BedError, invalid};

fn positive(field: &'static str, v: f64) -> Result<(), BedError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, "finite and > 0"))
    }
}

/// A law parameter error, named by its path in a bed specification; a
/// choice or a missing value is written out, not as a number.
pub(crate) fn law_error(e: &contact_laws::ParameterError, law: &LawSpec) -> BedError {
    let field = law_field_path(e.field);
    let value = match e.field {
        // The names a bed file uses, not Rust's.
        "damping" => serde_json::to_string(&law.damping).unwrap_or_default(),
        "tangential" => serde_json::to_string(&law.tangential).unwrap_or_default(),
        _ if e.value.is_nan() => "(missing)".to_string(),
        _ => e.value.to_string(),
    };
    invalid(field, value, e.allowed)
}

/// `law.<field>` for every field a [`LawSpec`] error can name.
pub(crate) fn law_field_path(field: &str) -> &'static str {
    match field {
        "modulus" => "law.modulus",
        "alpha" => "law.alpha",
        "damping" => "law.damping",
        "gamma_n" => "law.gamma_n",
        "restitution" => "law.restitution",
        "mu" => "law.mu",
        "tangential" => "law.tangential",
        "stiffness_ratio" => "law.stiffness_ratio",
        "gamma_t" => "law.gamma_t",
        "poisson" => "law.poisson",
        "tangential_damping" => "law.tangential_damping",
        "convention" => "law.convention",
        "rolling.stiffness" => "law.rolling.stiffness",
        "rolling.damping" => "law.rolling.damping",
        "rolling.mu" => "law.rolling.mu",
        _ => "law",
    }
}

impl BedSpec {
    /// Checks every field; the error names the field and its allowed range.
    pub fn validate(&self) -> Result<(), BedError> {
        if self.dimension != 2 && self.dimension != 3 {
            return Err(invalid("dimension", self.dimension, "2 or 3"));
        }
        self.validate_source()?;
        positive("density", self.density)?;
        positive("gravity", self.gravity)?;
        self.law.validate().map_err(|e| law_error(&e, &self.law))?;
        self.law
            .check_dimension(self.dimension.into())
            .map_err(|e| law_error(&e, &self.law))?;
        self.validate_sizes()?;
        self.validate_protocol()
    }

    /// The fields of a file bed, or of a generated one.
    fn validate_source(&self) -> Result<(), BedError> {
        if self.file.is_some() {
            if self.relax && !self.check.is_static() {
                return Err(invalid(
                    "relax",
                    "true",
                    "absent with `check = \"as-is\"` (a bed taken as it is is not relaxed)",
                ));
            }
            // The grains and the box come from the file; what is given here
            // must match it (checked when it is read).
            if self.sizes != SizeDistribution::default() {
                return Err(invalid(
                    "sizes",
                    "(given)",
                    "absent with `file` (the file has the sizes)",
                ));
            }
            if self.placement != Placement::default() {
                return Err(invalid(
                    "placement",
                    "(given)",
                    "absent with `file` (the file has the positions)",
                ));
            }
            if let Some(f) = self.floor
                && !f.is_finite()
            {
                return Err(invalid("floor", f, "finite"));
            }
        } else {
            if self.grains == 0 || self.grains > 100_000_000 {
                return Err(invalid("grains", self.grains, "in 1..=100000000"));
            }
            positive("width", self.width)?;
            if self.dimension == 3 {
                positive("depth", self.depth)?;
            } else if self.depth != 0.0 {
                // Accepted, it would only change the bed's cache key.
                return Err(invalid(
                    "depth",
                    self.depth,
                    "absent in 2D (a 2D bed has no depth)",
                ));
            }
            if let Some(f) = self.floor {
                return Err(invalid("floor", f, "absent unless `file` is given"));
            }
            if self.relax {
                return Err(invalid("relax", "true", "absent unless `file` is given"));
            }
            if !self.check.is_static() {
                return Err(invalid(
                    "check",
                    "\"as-is\"",
                    "absent unless `file` is given",
                ));
            }
            if self.file_fnv.is_some() {
                return Err(invalid(
                    "file_fnv",
                    "(given)",
                    "absent unless `file` is given",
                ));
            }
        }
        Ok(())
    }

    /// The size distribution.
    fn validate_sizes(&self) -> Result<(), BedError> {
        match &self.sizes {
            SizeDistribution::Bidisperse {
                diameter,
                ratio,
                small_fraction,
            } => {
                positive("sizes.diameter", *diameter)?;
                if !(ratio.is_finite() && *ratio >= 1.0) {
                    return Err(invalid("sizes.ratio", ratio, "finite and >= 1"));
                }
                if !(0.0..=1.0).contains(small_fraction) {
                    return Err(invalid("sizes.small_fraction", small_fraction, "in [0, 1]"));
                }
            }
            SizeDistribution::Spread { diameter, spread } => {
                positive("sizes.diameter", *diameter)?;
                if !(0.0..1.0).contains(spread) {
                    return Err(invalid("sizes.spread", spread, "in [0, 1)"));
                }
            }
            SizeDistribution::List { diameters } => {
                if diameters.is_empty() {
                    return Err(invalid("sizes.diameters", "[]", "at least one diameter"));
                }
                for &d in diameters {
                    positive("sizes.diameters", d)?;
                }
            }
        }
        Ok(())
    }

    /// The settling protocol.
    fn validate_protocol(&self) -> Result<(), BedError> {
        let p = &self.protocol;
        if !(p.dt_fraction.is_finite() && p.dt_fraction > 0.0 && p.dt_fraction <= 0.2) {
            return Err(invalid(
                "protocol.dt_fraction",
                p.dt_fraction,
                "in (0, 0.2]",
            ));
        }
        if let Some(g) = p.prep_gravity {
            positive("protocol.prep_gravity", g)?;
        }
        positive("protocol.ramp_time", p.ramp_time)?;
        positive("protocol.drag", p.drag)?;
        if !(p.damp_factor.is_finite() && p.damp_factor >= 1.0) {
            return Err(invalid(
                "protocol.damp_factor",
                p.damp_factor,
                "finite and >= 1",
            ));
        }
        positive("protocol.kinetic_threshold", p.kinetic_threshold)?;
        positive("protocol.speed_threshold", p.speed_threshold)?;
        if !(p.rattler_speed_threshold.is_finite()
            && p.rattler_speed_threshold >= p.speed_threshold)
        {
            return Err(invalid(
                "protocol.rattler_speed_threshold",
                p.rattler_speed_threshold,
                "finite and >= protocol.speed_threshold",
            ));
        }
        positive("protocol.force_threshold", p.force_threshold)?;
        if p.verify_checks == 0 {
            return Err(invalid("protocol.verify_checks", 0, ">= 1"));
        }
        if p.max_steps == 0 {
            return Err(invalid("protocol.max_steps", 0, ">= 1"));
        }
        if p.tile == 0 || p.tile > 64 {
            return Err(invalid("protocol.tile", p.tile, "in 1..=64"));
        }
        if p.tile > 1 {
            if self.file.is_some() {
                return Err(invalid(
                    "protocol.tile",
                    p.tile,
                    "1 with `file` (a file bed is taken as it is)",
                ));
            }
            if self.sides != Sides::Periodic {
                return Err(invalid(
                    "protocol.tile",
                    p.tile,
                    "1 unless sides = \"periodic\" (a copy is seamless only across periodic sides)",
                ));
            }
            let copies = (p.tile as usize).pow(self.dimension as u32 - 1);
            if !self.grains.is_multiple_of(copies) {
                return Err(invalid(
                    "protocol.tile",
                    p.tile,
                    "a tiling whose tile^(D−1) copies divide `grains` evenly",
                ));
            }
        }
        Ok(())
    }
}
