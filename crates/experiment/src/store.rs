//! Finished runs: their numbers ([`RunSummary`]), their force traces
//! ([`Trace`]) and a folder of them ([`RunStore`]), keyed by scene hash and
//! code version.

use std::path::{Path, PathBuf};

use bed_prep::cache_key;
use intruder::{ImpactRecord, ImpactSpec, StopReason};
use serde::{Deserialize, Serialize};

use crate::error::Error;
use crate::run::scene_hash;

/// One run's numbers: the early-stage peak (raw, the primary observable;
/// smoothed beside it), the global maximum, and all of them in the
/// dimensionless groups.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Code version (whatever the caller names: a crate version and commit).
    pub code_version: String,
    /// Scene hash ([`scene_hash`]).
    pub scene_hash: String,
    /// Bed seed.
    pub seed: u64,
    /// Bed cache key.
    pub bed_key: String,
    /// `v0/v_b`.
    pub speed_ratio: f64,
    /// `M g`.
    pub weight: f64,
    /// `F_max`: the largest raw force in the early stage.
    pub f_max_raw: f64,
    /// Its time after first contact.
    pub t_max_raw: f64,
    /// The largest smoothed force in the early stage.
    pub f_max_smooth: f64,
    /// Its time after first contact.
    pub t_max_smooth: f64,
    /// Largest raw force of the whole recorded run.
    #[serde(default)]
    pub f_max_global: f64,
    /// Its time after first contact.
    #[serde(default)]
    pub t_max_global: f64,
    /// End of the early stage after first contact.
    #[serde(default)]
    pub early_end: f64,
    /// Force unit: `K D` (2D) or `E* D²` (3D).
    pub force_unit: f64,
    /// Time unit `D/v_b`.
    pub time_unit: f64,
    /// `F_max` / force unit.
    #[serde(default)]
    pub force: f64,
    /// `t_max` / time unit.
    #[serde(default)]
    pub time: f64,
    /// Largest overlap / smaller diameter during the run.
    #[serde(default)]
    pub max_overlap: f64,
    /// Smoothing window (time).
    pub smoothing: f64,
    /// Observation window after first contact (time).
    pub window: f64,
    /// Why the run ended.
    pub stop: StopReason,
    /// Steps taken.
    pub steps: usize,
    /// Time step.
    pub dt: f64,
    /// Bodies simulated.
    #[serde(default)]
    pub bodies: usize,
    /// Wall-clock seconds (not part of the physics).
    pub wall_seconds: f64,
    /// The scene.
    pub scene: ImpactSpec,
    /// `Some(diagnostic)` if the run stopped on an instability (the numbers
    /// are those of the part recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub incomplete: Option<String>,
}

impl RunSummary {
    /// Whether the run's raw F_max is on the plateau, under the fit
    /// protocol's rule (`F_max < plateau_factor · M g`,
    /// [`scaling_fit::protocol::Rules`]).
    pub fn on_plateau(&self) -> bool {
        self.f_max_raw < scaling_fit::protocol::Rules::default().plateau_factor * self.weight
    }

    /// The summary of `rec` (`None` if the intruder never touched).
    pub fn of(rec: &ImpactRecord, code_version: &str) -> Option<Self> {
        let p = rec.peak?;
        let s = &rec.spec;
        let g = s.groups();
        Some(Self {
            code_version: code_version.into(),
            scene_hash: scene_hash(s),
            seed: s.bed.seed,
            bed_key: cache_key(&s.bed),
            speed_ratio: g.speed(s.intruder.speed),
            weight: rec.weight,
            f_max_raw: p.f_max_raw,
            t_max_raw: p.t_max_raw,
            f_max_smooth: p.f_max_smooth,
            t_max_smooth: p.t_max_smooth,
            f_max_global: p.f_max_global,
            t_max_global: p.t_max_global,
            early_end: p.early_end,
            force_unit: g.force_unit,
            time_unit: g.time_unit,
            force: g.force(p.f_max_raw),
            time: g.time(p.t_max_raw),
            max_overlap: rec.max_overlap,
            smoothing: p.smoothing,
            window: p.window,
            stop: rec.stop,
            steps: rec.samples.len(),
            dt: rec.dt,
            bodies: rec.bodies,
            wall_seconds: rec.wall_seconds,
            scene: s.clone(),
            incomplete: rec.incomplete.clone(),
        })
    }
}

/// `F(t)` of a run after first contact, in the scene's groups, thinned to
/// at most [`Trace::POINTS`] samples.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Trace {
    /// Time after first contact, in `D/v_b`.
    pub time: Vec<f64>,
    /// Force in the force unit.
    pub force: Vec<f64>,
}

impl Trace {
    /// The most samples a trace keeps.
    pub const POINTS: usize = 4000;

    /// The trace of `rec`: every k-th sample after first contact.
    pub fn of(rec: &ImpactRecord) -> Self {
        let g = rec.spec.groups();
        let t0 = rec.peak.map_or(0.0, |p| p.t0);
        let first = rec.samples.iter().position(|s| s.time >= t0).unwrap_or(0);
        let after = &rec.samples[first..];
        let step = after.len().div_ceil(Self::POINTS).max(1);
        let (mut time, mut force) = (Vec::new(), Vec::new());
        for s in after.iter().step_by(step) {
            time.push(g.time(s.time - t0));
            force.push(g.force(s.force));
        }
        Self { time, force }
    }
}

/// Finished runs in a folder: `<dir>/<code version>/<scene hash>.json`, so
/// that runs of several code versions live side by side and every tool that
/// names the same version (the CLI, xtask) shares them. Every file is
/// written atomically (a temporary file renamed into place), so several
/// processes can fill one store at once: a reader sees a whole file or none.
#[derive(Clone, Debug)]
pub struct RunStore {
    dir: PathBuf,
}

/// A code version as a folder name: letters, digits, `.`, `-`, `_` kept,
/// anything else `_`.
fn folder(version: &str) -> String {
    version
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

impl RunStore {
    /// A store in `dir` (created on the first save).
    pub fn new(dir: impl AsRef<Path>) -> Self {
        Self {
            dir: dir.as_ref().to_path_buf(),
        }
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The folder of one code version's runs.
    pub fn version_dir(&self, version: &str) -> PathBuf {
        self.dir.join(folder(version))
    }

    /// Where the finished run of `spec` under `version` is kept.
    pub fn path(&self, spec: &ImpactSpec, version: &str) -> PathBuf {
        self.version_dir(version)
            .join(format!("{}.json", scene_hash(spec)))
    }

    /// Where a run of `spec` under `version` that failed is kept, with what
    /// it recorded (see [`RunStore::save`]).
    pub fn incomplete_path(&self, spec: &ImpactSpec, version: &str) -> PathBuf {
        self.version_dir(version)
            .join(format!("{}.incomplete.json", scene_hash(spec)))
    }

    /// The finished run of `spec`, if its file exists, parses, is complete
    /// and matches the scene and `version`.
    pub fn load(&self, spec: &ImpactSpec, version: &str) -> Option<RunSummary> {
        let hash = scene_hash(spec);
        let bytes = std::fs::read(self.path(spec, version)).ok()?;
        let s: RunSummary = serde_json::from_slice(&bytes).ok()?;
        (s.scene_hash == hash
            && s.code_version == version
            && &s.scene == spec
            && s.incomplete.is_none())
        .then_some(s)
    }

    /// Writes `summary` atomically under its code version: as
    /// `<hash>.json` when complete, as `<hash>.incomplete.json` (never read
    /// back as finished) when not.
    pub fn save(&self, summary: &RunSummary) -> Result<PathBuf, Error> {
        let name = if summary.incomplete.is_some() {
            format!("{}.incomplete.json", summary.scene_hash)
        } else {
            format!("{}.json", summary.scene_hash)
        };
        let path = self.version_dir(&summary.code_version).join(name);
        let json = serde_json::to_vec_pretty(summary).expect("summaries encode");
        crate::error::write(&path, &json)?;
        Ok(path)
    }

    /// Where the trace of `spec` under `version` is kept.
    fn trace_path(&self, spec: &ImpactSpec, version: &str) -> PathBuf {
        self.version_dir(version)
            .join(format!("{}.trace.json", scene_hash(spec)))
    }

    /// The stored trace of `spec`, if any.
    pub fn load_trace(&self, spec: &ImpactSpec, version: &str) -> Option<Trace> {
        let bytes = std::fs::read(self.trace_path(spec, version)).ok()?;
        serde_json::from_slice(&bytes).ok()
    }

    /// Keeps the trace of `spec` (atomically).
    pub fn save_trace(&self, spec: &ImpactSpec, version: &str, trace: &Trace) -> Result<(), Error> {
        let json = serde_json::to_vec(trace).expect("traces encode");
        crate::error::write(&self.trace_path(spec, version), &json)
    }
}
