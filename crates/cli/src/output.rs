//! Output files: every file carries the scene, seed, code version and scene hash.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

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

/// Warns when a preset's run ended on the plateau (F_max below the fit
/// protocol's plateau rule), where the preset promises nothing.
pub fn preset_on_the_plateau(rec: &ImpactRecord, preset: intruder::accuracy::Accuracy) {
    let factor = scaling_fit::protocol::Rules::default().plateau_factor;
    if let Some(s) = summary(rec).filter(Summary::on_plateau) {
        eprintln!(
            "granimpact: warning: F_max = {:.2} M g < {factor} M g, the plateau: `--accuracy {preset}` \
             promises nothing there (one run's raw peak moved by up to 39 % with the step alone, \
             figures/TRADEOFF.md); average over lateral positions",
            s.f_max_raw / s.weight
        );
    }
}

pub fn print_summary(rec: &ImpactRecord) {
    let secs = rec.wall_seconds;
    let Some(s) = summary(rec) else {
        say!(
            "the intruder never touched the bed ({} steps)",
            rec.samples.len()
        );
        return;
    };
    let (fu, tu) = (
        scaling_fit::Groups::force_unit_name(rec.spec.bed.dimension),
        scaling_fit::Groups::TIME_UNIT_NAME,
    );
    say!(
        "v0/v_b = {:.4e} (v0 = {:.4e}), M g = {:.4e}, {} steps at dt = {:.3e}, stopped: {}, {:.1} s",
        s.speed_ratio,
        rec.spec.intruder.speed,
        s.weight,
        s.steps,
        s.dt,
        s.stop,
        secs
    );
    if let Some(moving) = rec.moving_steps {
        let all = rec.bodies as f64 * rec.samples.len() as f64;
        say!(
            "active region: {moving} moving particle-steps of {all:.0} ({:.2}× fewer)",
            all / moving.max(1) as f64
        );
    }
    // The step's phases, when the engine was built with its timers
    // (`dem-core/phase-timers`).
    if let Some(line) = experiment::phases::split(rec) {
        say!("step phases: {line}");
    }
    say!(
        "F_max (early stage, raw)      = {:.5e}  = {:.5e} {fu}  = {:.3} M g",
        s.f_max_raw,
        s.f_max_raw / s.force_unit,
        s.f_max_raw / s.weight
    );
    say!(
        "t_max (early stage, raw)      = {:.5e}  = {:.5e} {tu}",
        s.t_max_raw,
        s.t_max_raw / s.time_unit
    );
    say!(
        "F_max (smoothed over {:.3e}) = {:.5e}  = {:.5e} {fu}  (raw / smoothed = {:.3})",
        s.smoothing,
        s.f_max_smooth,
        s.f_max_smooth / s.force_unit,
        s.f_max_raw / s.f_max_smooth
    );
    say!(
        "t_max (smoothed)              = {:.5e}  = {:.5e} {tu}",
        s.t_max_smooth,
        s.t_max_smooth / s.time_unit
    );
    say!(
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

/// The columns of `timeseries.csv`, with their units (scene units: the
/// mean grain diameter is the length unit; SI for an SI scene).
const COLUMNS: [(&str, &str); 8] = [
    ("time", "time since launch"),
    (
        "force_vertical",
        "grain force on the intruder, vertical component, upward (decelerating) positive; gravity excluded",
    ),
    ("force_lateral_x", "grain force, first horizontal component"),
    (
        "force_lateral_y",
        "grain force, second horizontal component (0 in 2D)",
    ),
    ("height", "height of the intruder's centre above the floor"),
    (
        "velocity_vertical",
        "vertical velocity of the intruder (negative while sinking)",
    ),
    ("acceleration_vertical", "vertical acceleration F/M − g"),
    ("contacts", "grains (and walls) touching the intruder"),
];

/// Writes `timeseries.csv` (a `#` header naming the code, the scene, each
/// column and the units) and `summary.json` into `out`, atomically; returns
/// the files written.
pub fn write_impact(rec: &ImpactRecord, out: &Path) -> Result<Vec<PathBuf>, String> {
    let hash = scene_hash(&rec.spec);
    let mut csv = String::new();
    let scene = serde_json::to_string(&rec.spec).map_err(|e| e.to_string())?;
    let _ = writeln!(
        csv,
        "# granimpact {CODE_VERSION} scene_hash={hash} seed={} dt={:e}",
        rec.spec.bed.seed, rec.dt
    );
    let g = rec.spec.groups();
    let _ = writeln!(
        csv,
        "# units: the scene's (length: mean grain diameter d unless the scene is in SI); force unit {} = {:e}, time unit D/v_b = {:e}, v_b = {:e}",
        scaling_fit::Groups::force_unit_name(rec.spec.bed.dimension),
        g.force_unit,
        g.time_unit,
        g.vb
    );
    for (name, what) in COLUMNS {
        let _ = writeln!(csv, "# {name}: {what}");
    }
    let _ = writeln!(csv, "# scene={scene}");
    if let Some(why) = &rec.incomplete {
        let _ = writeln!(csv, "# INCOMPLETE: {why}");
    }
    let header: Vec<&str> = COLUMNS.iter().map(|c| c.0).collect();
    let _ = writeln!(csv, "{}", header.join(","));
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
    let mut written = vec![out.join("timeseries.csv")];
    write_atomic(&written[0], csv.as_bytes()).map_err(err)?;
    if let Some(s) = summary(rec) {
        let json = serde_json::to_vec_pretty(&s).map_err(|e| e.to_string())?;
        let p = out.join("summary.json");
        write_atomic(&p, &json).map_err(err)?;
        written.push(p);
    }
    Ok(written)
}

/// The VTK snapshots a run wrote (one per asked time within the run), with
/// a warning for each time past its end.
pub fn snapshots_written(rec: &ImpactRecord, times: &[f64], out: &Path) -> Vec<PathBuf> {
    let end = rec.samples.last().map_or(0.0, |s| s.time);
    let mut files = Vec::new();
    for (k, t) in times.iter().enumerate() {
        let p = out.join(format!("snapshot_{k:03}.vtk"));
        if *t <= end && p.exists() {
            files.push(p);
        } else {
            eprintln!(
                "granimpact: warning: no snapshot at t = {t:e}: the run ended at t = {end:e} ({})",
                rec.stop
            );
        }
    }
    files
}

/// Prints a line to stdout; a closed pipe (`granimpact … | head -1`) ends
/// the program quietly, as a Unix tool does, instead of a panic.
pub fn say(args: std::fmt::Arguments<'_>) {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    if let Err(e) = writeln!(out, "{args}")
        && e.kind() == std::io::ErrorKind::BrokenPipe
    {
        std::process::exit(0);
    }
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
    say(format_args!("wrote {}", path.display()));
    Ok(())
}
