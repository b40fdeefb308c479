//! `cargo xtask bench --time-to-answer`: the wall time to F_max, ours with
//! the active region against LAMMPS running the whole bed.
//!
//! The scene is the 100,000-sphere bed of `figures/ACTIVE.md` (tiled 2 × 2,
//! α = 1.5, μ = 0.5; D = 10 d, σ_i = 4 σ_g, at the centre), at v0/v_b = 0.1
//! and 1. The rules, fixed before the numbers were looked at:
//! - **Our answer** is the active-region run at ε = 1e-2, the tolerance
//!   every preset picks off the plateau (`figures/ACTIVE.md`), one thread.
//!   It counts only if its raw F_max is within 1e-4 of the full run's (the
//!   issue's accuracy), which is run once first, also on one thread.
//! - **LAMMPS** runs `gran/hertz/history` on one core, the law matched as
//!   in [`crate::lammps`], on the same bed and intruder, with our dt, for as
//!   many steps as our full run took: the same impact over the same
//!   simulated time.
//! - **Times** are whole: ours from the scene to the record (the bed loaded
//!   from the cache included), LAMMPS's its process (reading the data
//!   included). Repeats alternate ours and LAMMPS's; the ratio is the
//!   median of the per-pair ratios.

use std::fmt::Write as _;
use std::time::Instant;

use bed_prep::BedCache;
use contact_laws::Dim3;
use dem_core::Parallelism;
use experiment::run_scene;
use intruder::ImpactRecord;

use crate::lammps::{HertzHistory, parse_log, peak, read_forces, run_lmp};

/// The accuracy the answer must have: |ΔF_max| / F_max of the full run.
const ACCURACY: f64 = 1e-4;
/// The wake tolerance of the answer runs.
const EPSILON: f64 = 1e-2;

/// One alternating pair.
struct Pair {
    ours: f64,
    lammps: f64,
    lammps_loop: f64,
    f_err: f64,
    moving_steps: Option<u64>,
    phases: String,
}

fn f_max(r: &ImpactRecord) -> Result<f64, String> {
    r.peak
        .as_ref()
        .map(|p| p.f_max_raw)
        .ok_or_else(|| "the intruder never touched a grain".to_string())
}

/// The engine's phase split of a run, and the rest of its wall time.
fn phases(r: &ImpactRecord) -> String {
    experiment::phases::split(r).unwrap_or_else(|| "no phase timers built in".into())
}

fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(f64::total_cmp);
    x[x.len() / 2]
}

/// The section for BENCHMARKS.md, with one `Time to answer` line per speed.
pub fn compare(quick: bool, repeats: usize) -> Result<String, String> {
    let dir = crate::lammps::scratch("time-to-answer")?;
    let cache = BedCache::default_location();
    let one = Parallelism::Threads(1);
    let mut s = String::new();
    for v in [0.1, 1.0] {
        let spec = crate::active::scene_3d("3d100k:tiled", 10.0, quick, v)?;
        let (bed, _) = cache
            .get_or_make::<Dim3>(&spec.bed, one, |_| {})
            .map_err(|e| e.to_string())?;
        let start = Instant::now();
        let full = run_scene(&spec, &cache, one, |_| {}).map_err(|e| e.to_string())?;
        let full_wall = start.elapsed().as_secs_f64();
        let f_full = f_max(&full)?;
        let steps = full.samples.len() as u64;
        eprintln!(
            "[answer] v0/v_b = {v}: full run {steps} steps, {full_wall:.1} s, F_max {f_full:.6e}"
        );
        eprintln!("[answer]   full: {}", phases(&full));
        let matched = HertzHistory::of(&spec);
        let mut active = spec.clone();
        active.active_region = Some(EPSILON);
        let mut pairs = Vec::new();
        for k in 0..repeats.max(1) {
            let start = Instant::now();
            let rec = run_scene(&active, &cache, one, |_| {}).map_err(|e| e.to_string())?;
            let ours = start.elapsed().as_secs_f64();
            let f_err = ((f_max(&rec)? - f_full) / f_full).abs();
            matched.write_impact(
                "time to answer, written by `cargo xtask bench --time-to-answer`",
                &spec,
                &bed,
                &dir,
                full.dt,
                steps,
            )?;
            let start = Instant::now();
            let log = run_lmp(&dir)?;
            let lammps = start.elapsed().as_secs_f64();
            let (lammps_loop, lsteps, _) =
                parse_log(&log).ok_or("no \"Loop time\" line in the LAMMPS log")?;
            if lsteps != steps {
                return Err(format!("LAMMPS ran {lsteps} steps, not {steps}"));
            }
            eprintln!(
                "[answer]   pair {}: ours {ours:.2} s (F_max error {f_err:.1e}), LAMMPS {lammps:.2} s (loop {lammps_loop:.2} s): {:.2}×",
                k + 1,
                lammps / ours
            );
            eprintln!("[answer]   active: {}", phases(&rec));
            pairs.push(Pair {
                ours,
                lammps,
                lammps_loop,
                f_err,
                moving_steps: rec.moving_steps,
                phases: phases(&rec),
            });
        }
        let forces = read_forces(&dir)?;
        let (f_lammps, _) = peak(&forces, spec.intruder_mass() * spec.bed.gravity, full.dt);
        let ratios: Vec<f64> = pairs.iter().map(|p| p.lammps / p.ours).collect();
        let listed: Vec<String> = ratios.iter().map(|r| format!("{r:.2}")).collect();
        let ratio = median(ratios);
        let full_ratio = median(pairs.iter().map(|p| p.lammps / full_wall).collect());
        let worst = pairs.iter().map(|p| p.f_err).fold(0.0, f64::max);
        let bodies = full.bodies as f64 * steps as f64;
        let saving = pairs
            .first()
            .and_then(|p| p.moving_steps)
            .map_or(f64::NAN, |m| bodies / m as f64);
        let wall_saving = full_wall / median(pairs.iter().map(|p| p.ours).collect());
        let split = format!(
            "- Phase split (`phase-timers`), full run: {}; active run (first pair): {}.",
            phases(&full),
            pairs.first().map_or(String::new(), |p| p.phases.clone())
        );
        let goal = if v < 0.5 { 10.0 } else { 50.0 };
        let verdict = |met: bool| if met { "met" } else { "not met" };
        let line = format!(
            "Time to answer (LAMMPS time / ours): {ratio:.2}× at v0/v_b = {v} (goal ≥ {goal}×: {})",
            verdict(ratio >= goal && worst <= ACCURACY)
        );
        let _ = writeln!(
            s,
            "\n**At v0/v_b = {v}** ({} bodies, {steps} steps of dt = {:.4e}):\n\n- {line}\n- Per-pair ratios {}. Medians: ours {:.2} s (active, ε = {EPSILON:e}), LAMMPS {:.2} s (its loop alone {:.2} s); our full run {full_wall:.2} s, so LAMMPS / our full run = {full_ratio:.2}×.\n- Accuracy: worst |ΔF_max|/F_max of the active runs {worst:.1e} against the full run (goal ≤ {ACCURACY:e}: {}). LAMMPS's raw F_max {:+.2} % from our full run's.\n- Active wall saving {wall_saving:.2}× against a particle-step saving of {saving:.2}× (goal: within 2×, i.e. ≥ {:.2}×: {}).",
            full.bodies,
            full.dt,
            listed.join(", "),
            median(pairs.iter().map(|p| p.ours).collect()),
            median(pairs.iter().map(|p| p.lammps).collect()),
            median(pairs.iter().map(|p| p.lammps_loop).collect()),
            verdict(worst <= ACCURACY),
            100.0 * (f_lammps / f_full - 1.0),
            saving / 2.0,
            verdict(wall_saving >= saving / 2.0),
        );
        let _ = writeln!(s, "{split}");
    }
    Ok(format!(
        "\n### Time to answer against LAMMPS\n\nRules in `xtask/src/answer.rs`: ours is the active-region run (ε = {EPSILON:e}, 1 thread) whose F_max is within {ACCURACY:e} of the full run; LAMMPS `gran/hertz/history` runs the whole bed on 1 core for the full run's steps at its dt; whole-process times, {} alternating pairs, median ratio.\n{s}",
        repeats.max(1)
    ))
}
