//! Output files: every file carries the scene, seed, code version and scene hash.

use std::fmt::Write as _;
use std::path::Path;

use bed_prep::Bed;
use bed_prep::file::write_atomic;
use bed_prep::lammps::DataFile;
use dem_core::Space;
use intruder::ImpactRecord;

use experiment::{CODE_VERSION, RunSummary as Summary, scene_hash};

/// The summary of a record (`None` if the intruder never touched), with
/// this binary's code version.
pub fn summary(rec: &ImpactRecord) -> Option<Summary> {
    Summary::of(rec, CODE_VERSION)
}

pub fn print_summary(rec: &ImpactRecord) {
    let secs = rec.wall_seconds;
    let Some(s) = summary(rec) else {
        println!(
            "the intruder never touched the bed ({} steps)",
            rec.samples.len()
        );
        return;
    };
    let (fu, tu) = (
        scaling_fit::Groups::force_unit_name(rec.spec.bed.dimension),
        scaling_fit::Groups::TIME_UNIT_NAME,
    );
    println!(
        "v0/v_b = {:.4e} (v0 = {:.4e}), M g = {:.4e}, {} steps at dt = {:.3e}, stopped: {}, {:.1} s",
        s.speed_ratio, rec.spec.intruder.speed, s.weight, s.steps, s.dt, s.stop, secs
    );
    if let Some(moving) = rec.moving_steps {
        let all = rec.bodies as f64 * rec.samples.len() as f64;
        println!(
            "active region: {moving} moving particle-steps of {all:.0} ({:.2}× fewer)",
            all / moving.max(1) as f64
        );
    }
    println!(
        "F_max (early stage, raw)      = {:.5e}  = {:.5e} {fu}  = {:.3} M g",
        s.f_max_raw,
        s.f_max_raw / s.force_unit,
        s.f_max_raw / s.weight
    );
    println!(
        "t_max (early stage, raw)      = {:.5e}  = {:.5e} {tu}",
        s.t_max_raw,
        s.t_max_raw / s.time_unit
    );
    println!(
        "F_max (smoothed over {:.3e}) = {:.5e}  = {:.5e} {fu}  (raw / smoothed = {:.3})",
        s.smoothing,
        s.f_max_smooth,
        s.f_max_smooth / s.force_unit,
        s.f_max_raw / s.f_max_smooth
    );
    println!(
        "t_max (smoothed)              = {:.5e}  = {:.5e} {tu}",
        s.t_max_smooth,
        s.t_max_smooth / s.time_unit
    );
    println!(
        "early stage ended at {:.4e} {tu} after contact ({}); largest force of the whole run {:.5e} {fu} at {:.4e} {tu}",
        s.early_end / s.time_unit,
        rec.peak.map_or("no contact".to_string(), |p| p
            .early_end_by
            .name()
            .to_string()),
        s.f_max_global / s.force_unit,
        s.t_max_global / s.time_unit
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
    if let Some(s) = summary(rec) {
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
