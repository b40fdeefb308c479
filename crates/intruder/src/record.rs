//! What one impact leaves: its [`ImpactRecord`] and why it ended
//! ([`StopReason`]).

use serde::{Deserialize, Serialize};

use crate::extract::Extraction;
use crate::sample::Sample;
use crate::scene::ImpactSpec;

/// Why a run ended.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The force relaxed well below its peak for long enough.
    Relaxed,
    /// The intruder sank `stop.early_depth · D` past first contact: the
    /// early stage is over.
    Depth,
    /// The intruder stopped sinking.
    Stopped,
    /// The time cap was reached.
    Cap,
    /// The step cap (`stop.max_steps`) was reached.
    Steps,
    /// The run went unstable (see [`ImpactRecord::incomplete`]).
    Unstable,
}

impl StopReason {
    /// Its one spelling, on screen, in JSON and in CSV.
    pub fn name(self) -> &'static str {
        match self {
            StopReason::Relaxed => "relaxed",
            StopReason::Depth => "depth",
            StopReason::Stopped => "stopped",
            StopReason::Cap => "cap",
            StopReason::Steps => "steps",
            StopReason::Unstable => "unstable",
        }
    }
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The result of one impact.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImpactRecord {
    /// The scene.
    pub spec: ImpactSpec,
    /// Time step used.
    pub dt: f64,
    /// `v_b`.
    pub vb: f64,
    /// Intruder mass `M`.
    pub mass: f64,
    /// `M g`.
    pub weight: f64,
    /// Grain–grain contact time at `v0` (sets `dt` and the smoothing window).
    pub contact_time: f64,
    /// Why the run ended.
    pub stop: StopReason,
    /// Every step.
    pub samples: Vec<Sample>,
    /// The extracted peak (`None` if the intruder never touched a grain).
    pub peak: Option<Extraction>,
    /// Engine counters at the end (steps, rebuilds, time per phase); not
    /// stored in files.
    #[serde(skip)]
    pub engine: dem_core::Stats,
    /// Wall-clock seconds of the run, from placing the intruder to the
    /// stop (the bed's making or loading excluded); not stored in files.
    #[serde(skip)]
    pub wall_seconds: f64,
    /// Number of bodies simulated (grains + intruder).
    #[serde(default)]
    pub bodies: usize,
    /// Largest overlap / smaller diameter of any pair during the run (the
    /// stability limit `max_overlap` stops a run above it).
    #[serde(default)]
    pub max_overlap: f64,
    /// With the active region on: the moving bodies summed over the steps
    /// (the particle-steps integrated; the full run's are `bodies × steps`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moving_steps: Option<u64>,
    /// `Some(diagnostic)` if the run stopped on an instability: the samples
    /// are those before it, and the peak (if any) is only that of the part
    /// recorded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub incomplete: Option<String>,
}

impl ImpactRecord {
    /// Momentum check: `M (v_end − v_0) − ∫ (F − M g) dt` (trapezoid rule,
    /// which is what velocity Verlet integrates), relative to `M v0`.
    pub fn momentum_residual(&self) -> f64 {
        let s = &self.samples;
        let v0 = -self.spec.intruder.speed;
        let mut impulse = 0.0;
        // At launch the intruder touches nothing: F(0) = 0.
        let mut prev = (0.0, 0.0);
        for x in s {
            impulse += 0.5 * (prev.1 + x.force - 2.0 * self.weight) * (x.time - prev.0);
            prev = (x.time, x.force);
        }
        let dv = s.last().map_or(0.0, |x| x.velocity) - v0;
        (self.mass * dv - impulse) / (self.mass * self.spec.intruder.speed)
    }
}
