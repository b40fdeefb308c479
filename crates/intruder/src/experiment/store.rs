//! Finished runs: their numbers ([`RunSummary`]) and a folder of them
//! ([`RunStore`]).

use std::path::{Path, PathBuf};

use bed_prep::file::write_atomic;
use bed_prep::{BedError, cache_key};
use serde::{Deserialize, Serialize};

use super::scene_hash;
use crate::run::{ImpactRecord, StopReason};
use crate::scene::ImpactSpec;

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

/// Finished runs in a folder, one JSON file per scene hash.
#[derive(Clone, Debug)]
pub struct RunStore {
    dir: PathBuf,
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

    /// Where the finished run of `spec` is kept.
    pub fn path(&self, spec: &ImpactSpec) -> PathBuf {
        self.dir.join(format!("{}.json", scene_hash(spec)))
    }

    /// The finished run of `spec`, if its file exists, parses, is complete
    /// and matches the scene and `code_version`.
    pub fn load(&self, spec: &ImpactSpec, code_version: &str) -> Option<RunSummary> {
        let hash = scene_hash(spec);
        let bytes = std::fs::read(self.dir.join(format!("{hash}.json"))).ok()?;
        let s: RunSummary = serde_json::from_slice(&bytes).ok()?;
        (s.scene_hash == hash
            && s.code_version == code_version
            && &s.scene == spec
            && s.incomplete.is_none())
        .then_some(s)
    }

    /// Writes `summary` atomically: as `<hash>.json` when complete, as
    /// `<hash>.incomplete.json` (never read back as finished) when not.
    pub fn save(&self, summary: &RunSummary) -> Result<PathBuf, BedError> {
        let name = if summary.incomplete.is_some() {
            format!("{}.incomplete.json", summary.scene_hash)
        } else {
            format!("{}.json", summary.scene_hash)
        };
        let path = self.dir.join(name);
        let json = serde_json::to_vec_pretty(summary).expect("summaries encode");
        write_atomic(&path, &json)?;
        Ok(path)
    }
}
