//! Output files: every file carries the scene, seed, code version and scene hash.

use std::fmt::Write as _;
use std::path::Path;

use bed_prep::file::write_atomic;
use bed_prep::lammps::DataFile;
use bed_prep::{Bed, cache_key};
use dem_core::Space;
use intruder::{ImpactRecord, ImpactSpec};
use serde::{Deserialize, Serialize};

/// The code version written into outputs: crate version + git commit.
pub const CODE_VERSION: &str = env!("GRANIMPACT_VERSION");

/// 16 hex digits of FNV-1a-64 over the scene's JSON encoding.
pub fn scene_hash(spec: &ImpactSpec) -> String {
    let json = serde_json::to_string(spec).expect("a scene always encodes");
    format!("{:016x}", bed_prep::fnv1a64(json.as_bytes()))
}

/// Peak numbers in scene and dimensionless units.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Code version.
    pub code_version: String,
    /// Scene hash.
    pub scene_hash: String,
    /// Bed seed.
    pub seed: u64,
    /// Bed cache key.
    pub bed_key: String,
    /// `v0/v_b`.
    pub speed_ratio: f64,
    /// `M g`.
    pub weight: f64,
    /// Raw peak force.
    pub f_max_raw: f64,
    /// Its time after first contact.
    pub t_max_raw: f64,
    /// Smoothed peak force.
    pub f_max_smooth: f64,
    /// Its time after first contact.
    pub t_max_smooth: f64,
    /// Force unit: `K D` (2D) or `E* D²` (3D).
    pub force_unit: f64,
    /// Time unit `D/v_b`.
    pub time_unit: f64,
    /// Smoothing window (time).
    pub smoothing: f64,
    /// Observation window after first contact (time).
    pub window: f64,
    /// Why the run ended.
    pub stop: intruder::StopReason,
    /// Steps taken.
    pub steps: usize,
    /// Time step.
    pub dt: f64,
    /// Wall-clock seconds (not part of the physics).
    pub wall_seconds: f64,
    /// The scene.
    pub scene: ImpactSpec,
    /// `Some(diagnostic)` if the run stopped on an instability (the numbers
    /// are those of the part recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub incomplete: Option<String>,
}

/// The summary of a record (`None` if the intruder never touched).
pub fn summary(rec: &ImpactRecord, secs: f64) -> Option<Summary> {
    let p = rec.peak?;
    let s = &rec.spec;
    let d = s.intruder.diameter;
    let force_unit = if s.bed.dimension == 2 {
        s.bed.law.modulus * d
    } else {
        s.bed.law.modulus * d * d
    };
    Some(Summary {
        code_version: CODE_VERSION.into(),
        scene_hash: scene_hash(s),
        seed: s.bed.seed,
        bed_key: cache_key(&s.bed),
        speed_ratio: s.intruder.speed / rec.vb,
        weight: rec.weight,
        f_max_raw: p.f_max_raw,
        t_max_raw: p.t_max_raw,
        f_max_smooth: p.f_max_smooth,
        t_max_smooth: p.t_max_smooth,
        force_unit,
        time_unit: d / rec.vb,
        smoothing: p.smoothing,
        window: p.window,
        stop: rec.stop,
        steps: rec.samples.len(),
        dt: rec.dt,
        wall_seconds: secs,
        scene: s.clone(),
        incomplete: rec.incomplete.clone(),
    })
}

pub fn print_summary(rec: &ImpactRecord, secs: f64) {
    let Some(s) = summary(rec, secs) else {
        println!(
            "the intruder never touched the bed ({} steps)",
            rec.samples.len()
        );
        return;
    };
    let (fu, tu) = if rec.spec.bed.dimension == 2 {
        ("K D", "D/v_b")
    } else {
        ("E* D²", "D/v_b")
    };
    println!(
        "v0/v_b = {:.4e} (v0 = {:.4e}), M g = {:.4e}, {} steps at dt = {:.3e}, stopped: {:?}, {:.1} s",
        s.speed_ratio, rec.spec.intruder.speed, s.weight, s.steps, s.dt, s.stop, secs
    );
    println!(
        "F_max (smoothed over {:.3e}) = {:.5e}  = {:.5e} {fu}  = {:.3} M g",
        s.smoothing,
        s.f_max_smooth,
        s.f_max_smooth / s.force_unit,
        s.f_max_smooth / s.weight
    );
    println!(
        "t_max (smoothed)              = {:.5e}  = {:.5e} {tu}",
        s.t_max_smooth,
        s.t_max_smooth / s.time_unit
    );
    println!(
        "F_max (raw)                   = {:.5e}  = {:.5e} {fu}",
        s.f_max_raw,
        s.f_max_raw / s.force_unit
    );
    println!(
        "t_max (raw)                   = {:.5e}  = {:.5e} {tu}",
        s.t_max_raw,
        s.t_max_raw / s.time_unit
    );
}

/// Writes `timeseries.csv` and `summary.json` into `out` (atomically).
pub fn write_impact(rec: &ImpactRecord, out: &Path) -> Result<(), String> {
    let hash = scene_hash(&rec.spec);
    let mut csv = String::new();
    let scene = serde_json::to_string(&rec.spec).map_err(|e| e.to_string())?;
    let _ = writeln!(
        csv,
        "# granimpact {CODE_VERSION} scene_hash={hash} seed={} dt={:e}",
        rec.spec.bed.seed, rec.dt
    );
    let _ = writeln!(csv, "# scene={scene}");
    if let Some(why) = &rec.incomplete {
        let _ = writeln!(csv, "# INCOMPLETE: {why}");
    }
    let _ = writeln!(
        csv,
        "time,force,force_x,force_y,height,velocity,acceleration,contacts"
    );
    for s in &rec.samples {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{}",
            s.time,
            s.force,
            s.lateral_force[0],
            s.lateral_force[1],
            s.height,
            s.velocity,
            s.acceleration,
            s.contacts
        );
    }
    let err = |e: bed_prep::BedError| e.to_string();
    write_atomic(&out.join("timeseries.csv"), csv.as_bytes()).map_err(err)?;
    if let Some(s) = summary(rec, rec.wall_seconds) {
        let json = serde_json::to_vec_pretty(&s).map_err(|e| e.to_string())?;
        write_atomic(&out.join("summary.json"), &json).map_err(err)?;
    }
    println!(
        "wrote {} and {}",
        out.join("timeseries.csv").display(),
        out.join("summary.json").display()
    );
    Ok(())
}

pub fn write_lammps<S: Space>(bed: &Bed<S>, path: &Path) -> Result<(), String> {
    let top = bed
        .particles
        .positions()
        .iter()
        .map(|x| S::component(x, S::DIM - 1))
        .fold(0.0, f64::max)
        + 1.0;
    let h = bed.spec.horizontal();
    let bounds = if S::DIM == 2 {
        [[0.0, h[0]], [0.0, top], [-0.5, 0.5]]
    } else {
        [[0.0, h[0]], [0.0, h[1]], [0.0, top]]
    };
    DataFile::from_particles(&bed.particles, bounds)
        .write(path)
        .map_err(|e| e.to_string())?;
    println!("wrote {}", path.display());
    Ok(())
}
