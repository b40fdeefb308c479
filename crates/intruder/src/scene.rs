//! [`ImpactSpec`]: an impact scene as plain data.

use bed_prep::BedSpec;
use contact_laws::LawSpec;
use serde::{Deserialize, Serialize};

use crate::error::{ImpactError, invalid};

/// The intruder.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntruderSpec {
    /// Diameter `D` (≥ the largest grain diameter).
    pub diameter: f64,
    /// Mass per area σ_i (2D) or per volume ρ_i (3D) (> 0):
    /// `M = σ_i π D²/4` or `ρ_i π D³/6`.
    pub density: f64,
    /// Impact speed `v0` (> 0), downward.
    pub speed: f64,
    /// Lateral position as fractions of the bed's width (and depth in 3D),
    /// each in [0, 1]: one entry in 2D, two in 3D; absent (empty): the
    /// centre.
    #[serde(default)]
    pub lateral: Vec<f64>,
    /// Gap between the intruder and the highest grain under it at launch, in
    /// mean grain diameters (≥ 0, default 0.01: ≪ d, so the intruder
    /// arrives at `v0` up to `2 g gap`).
    #[serde(default = "default_gap")]
    pub gap: f64,
    /// Contact law between the intruder and the grains (and walls); absent:
    /// the grains' law. It must have the grains' `alpha`; its other
    /// parameters are free (a stiffer, smoother or more dissipative
    /// intruder). Needs `diameter` > the largest grain diameter, which is
    /// how contacts are told apart.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub law: Option<LawSpec>,
}

fn default_gap() -> f64 {
    0.01
}

/// When a run ends (see the crate docs for the rule).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StopRule {
    /// The force counts as relaxed below this fraction of its running
    /// maximum, in (0, 1).
    pub relax_fraction: f64,
    /// … and must stay relaxed for this multiple of the time to the running
    /// maximum (> 0).
    pub hold_factor: f64,
    /// Hard cap on the time after first contact, in units of
    /// `min(D/v0, sqrt(D/g))` (> 0).
    pub cap_factor: f64,
    /// Optional hard cap on the number of steps (≥ 1), for benchmarks and
    /// quick looks; the run then ends as `steps`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_steps: Option<u64>,
    /// The early stage ends once the intruder has sunk this many diameters
    /// `D` below its first-contact height (> 0; default 0.5: see
    /// [`crate::early`]).
    pub early_depth: f64,
    /// Keep running past a depth end of the early stage (to a relaxation, a
    /// stop or the cap), to record the later force; `F_max` is still the
    /// early-stage peak, and the global maximum is reported beside it.
    pub after_early: bool,
}

impl Default for StopRule {
    fn default() -> Self {
        Self {
            relax_fraction: 0.5,
            hold_factor: 2.0,
            cap_factor: 10.0,
            max_steps: None,
            early_depth: 0.5,
            after_early: false,
        }
    }
}

/// An impact: a bed, an intruder, and numerics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImpactSpec {
    /// The bed (made or read from the cache).
    pub bed: BedSpec,
    /// The intruder. It interacts with the grains through the bed's law
    /// (same modulus, exponent, γ_n and friction; with γ_n fixed per unit
    /// effective mass, the heavier grain–intruder pairs are more damped than
    /// grain–grain pairs).
    pub intruder: IntruderSpec,
    /// Time step as a fraction of the grain–grain contact time at `v0`
    /// (the accuracy knob), in (0, 0.2].
    #[serde(default = "default_dt_fraction")]
    pub dt_fraction: f64,
    /// Stability limit: the run stops with an error once an overlap exceeds
    /// this fraction of the smaller diameter of the pair, in (0, 2]. The
    /// default 1 is a pass-through: the smaller body wholly inside the
    /// other's surface (a grain through the intruder, or two grains through
    /// each other). Near `v0 ≈ v_b` overlaps approach half a grain size,
    /// as the paper describes, and must not stop the run; the energy watch
    /// and the non-finite checks catch the other failures.
    #[serde(default = "default_max_overlap")]
    pub max_overlap: f64,
    /// Verlet skin in units of the smallest grain diameter, in (0, 2]: pairs
    /// closer than `r_i + r_j + skin` are listed, and the list is rebuilt
    /// once a body has moved half of it. A speed knob only: the forces do
    /// not depend on it (the summation order does, so results agree to the
    /// last bits, not bitwise). The default 0.3 was the fastest of 0.1–0.8
    /// on the 3D impact benchmark (`BENCHMARKS.md`); beyond 2 the list holds
    /// a second shell of neighbours and its memory grows as the skin cubed.
    #[serde(default = "default_skin")]
    pub skin: f64,
    /// Stop rule.
    #[serde(default)]
    pub stop: StopRule,
    /// The active region (`dem_core::active`), a speed knob: `Some(ε)`
    /// freezes every grain until a moving neighbour's force has changed by
    /// more than `ε f̄_c` (`f̄_c`: the bed's mean normal contact force at
    /// the start), in (0, 1]; `None`, the default, integrates every grain.
    /// Its error against the full run is measured in `figures/TRADEOFF.md`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub active_region: Option<f64>,
}

fn default_max_overlap() -> f64 {
    1.0
}

fn default_skin() -> f64 {
    0.3
}

fn default_dt_fraction() -> f64 {
    1.0 / 50.0
}

fn positive(field: &'static str, v: f64) -> Result<(), ImpactError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, "finite and > 0"))
    }
}

impl IntruderSpec {
    /// The lateral fraction along horizontal axis `k` (0.5, the centre, when
    /// `lateral` is absent).
    pub fn lateral_fraction(&self, k: usize) -> f64 {
        self.lateral.get(k).copied().unwrap_or(0.5)
    }
}

impl ImpactSpec {
    /// The paper's Fig. 3a scene: 2D, D = 7, d = 1, σ_g = 1, K = 785,
    /// σ_i = 4, g = 0.1, μ = 0, α = 1, on a bed of `grains` disks, at
    /// `v0/v_b = speed_ratio`.
    pub fn paper_fig3a(grains: usize, speed_ratio: f64) -> Self {
        let bed = BedSpec::paper_2d(grains);
        let vb = scaling_fit::Groups::bulk_speed(bed.law.modulus, bed.density);
        Self {
            bed,
            intruder: IntruderSpec {
                diameter: 7.0,
                density: 4.0,
                speed: speed_ratio * vb,
                lateral: vec![0.5],
                gap: 0.01,
                law: None,
            },
            dt_fraction: default_dt_fraction(),
            max_overlap: default_max_overlap(),
            skin: default_skin(),
            stop: StopRule::default(),
            active_region: None,
        }
    }

    /// `v_b = sqrt(K/σ_g)` (2D) or `sqrt(E*/ρ_g)` (3D).
    pub fn vb(&self) -> f64 {
        self.groups().vb
    }

    /// The scene's dimensionless groups (`scaling_fit::groups`, the one
    /// definition).
    pub fn groups(&self) -> scaling_fit::Groups {
        scaling_fit::Groups::new(
            self.bed.dimension,
            self.bed.law.modulus,
            self.bed.density,
            self.intruder.diameter,
        )
    }

    /// Intruder mass.
    pub fn intruder_mass(&self) -> f64 {
        let d = self.intruder.diameter;
        if self.bed.dimension == 2 {
            self.intruder.density * std::f64::consts::PI * d * d / 4.0
        } else {
            self.intruder.density * std::f64::consts::PI * d * d * d / 6.0
        }
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), ImpactError> {
        self.bed.validate().map_err(|e| match e {
            bed_prep::BedError::InvalidParameter {
                field,
                value,
                allowed,
            } => ImpactError::InvalidParameter {
                field: format!("bed.{field}"),
                value,
                allowed,
            },
            other => other.into(),
        })?;
        let i = &self.intruder;
        positive("intruder.diameter", i.diameter)?;
        positive("intruder.density", i.density)?;
        positive("intruder.speed", i.speed)?;
        let need = self.bed.dimension as usize - 1;
        if !(i.lateral.is_empty() || i.lateral.len() == need)
            || i.lateral.iter().any(|x| !(0.0..=1.0).contains(x))
        {
            return Err(invalid(
                "intruder.lateral",
                format!("{:?}", i.lateral),
                "one fraction in [0, 1] per horizontal axis (1 in 2D, 2 in 3D), or absent for the centre",
            ));
        }
        if !(i.gap.is_finite() && i.gap >= 0.0) {
            return Err(invalid("intruder.gap", i.gap, "finite and >= 0"));
        }
        if !(self.dt_fraction.is_finite() && self.dt_fraction > 0.0 && self.dt_fraction <= 0.2) {
            return Err(invalid("dt_fraction", self.dt_fraction, "in (0, 0.2]"));
        }
        if !(self.max_overlap > 0.0 && self.max_overlap <= 2.0) {
            return Err(invalid("max_overlap", self.max_overlap, "in (0, 2]"));
        }
        if !(self.skin > 0.0 && self.skin <= 2.0) {
            return Err(invalid("skin", self.skin, "in (0, 2]"));
        }
        if let Some(eps) = self.active_region
            && !(eps > 0.0 && eps <= 1.0)
        {
            return Err(invalid("active_region", eps, "in (0, 1], or absent"));
        }
        let s = &self.stop;
        if !(s.relax_fraction > 0.0 && s.relax_fraction < 1.0) {
            return Err(invalid(
                "stop.relax_fraction",
                s.relax_fraction,
                "in (0, 1)",
            ));
        }
        positive("stop.hold_factor", s.hold_factor)?;
        positive("stop.cap_factor", s.cap_factor)?;
        positive("stop.early_depth", s.early_depth)?;
        if s.max_steps == Some(0) {
            return Err(invalid("stop.max_steps", 0, ">= 1"));
        }
        if let Some(law) = &self.intruder.law {
            law.validate().map_err(|e| intruder_law_error(&e, law))?;
            // One law type per scene (the kind table holds laws of one type).
            self.bed
                .law
                .same_type_as(law)
                .map_err(|e| intruder_law_error(&e, law))?;
            law.check_dimension(self.bed.dimension.into())
                .map_err(|e| intruder_law_error(&e, law))?;
        }
        Ok(())
    }
}

/// Names an intruder-law parameter error by its scene path.
fn intruder_law_error(
    e: &contact_laws::ParameterError,
    law: &contact_laws::LawSpec,
) -> ImpactError {
    let value = match e.field {
        // The names a scene file uses, not Rust's.
        "damping" => serde_json::to_string(&law.damping).unwrap_or_default(),
        "tangential" => serde_json::to_string(&law.tangential).unwrap_or_default(),
        _ if e.value.is_nan() => "(missing)".to_string(),
        _ => e.value.to_string(),
    };
    ImpactError::InvalidParameter {
        field: format!("intruder.law.{}", e.field),
        value,
        allowed: e.allowed,
    }
}
