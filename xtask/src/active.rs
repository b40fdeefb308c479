//! `cargo xtask active [--quick] [--only 2d10k,3d20k,3d100k]`: the active
//! region's saving and error, measured.
//!
//! For each scene and speed, the full run (every grain integrated) and the
//! same run with the active region at wake tolerances ε = 1e-2, 1e-3 and
//! 1e-4 (times the bed's mean normal contact force), same bed, same dt,
//! same stop rule. The rules, fixed before the numbers were looked at:
//! - **Errors** against the full run: the relative change of the raw
//!   early-stage F_max and of t_max, and the largest |ΔF(t)| over the
//!   samples both runs have, over the full run's F_max.
//! - **Saving**: the full run's particle-steps (bodies × steps) over the
//!   active run's moving particle-steps, and the wall-time ratio of the two
//!   runs, made one after the other in the same process.
//!
//! - **Presets** (`intruder::accuracy`): a preset turns the active region
//!   on at the largest measured ε whose worst F_max error over every
//!   measured scene and speed (plateau speeds, F_max < 3 M g, left out as
//!   for the step) is at most a tenth of the preset's bound, so that the
//!   region's error stays small beside the step's; at none if no ε is.
//!
//! The goal: on the paper-scale 3D bed at v0/v_b = 0.1, ≥ 5× less
//! cost with F_max within 0.1 %.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use bed_prep::BedCache;
use dem_core::Parallelism;
use experiment::run_scene;
use intruder::{ImpactRecord, ImpactSpec};

/// Options of `cargo xtask active`.
#[derive(Clone, Debug)]
pub struct Options {
    /// Small scale (CI): small beds, one tolerance.
    pub quick: bool,
    /// Scenes to run (default all).
    pub only: Option<Vec<String>>,
    /// Speeds to run (default each scene's three).
    pub speeds: Option<Vec<f64>>,
    /// Output folder (default `figures/`).
    pub out: Option<PathBuf>,
    /// Threads per run.
    pub threads: usize,
}

/// One measured pair of runs.
struct Row {
    scene: String,
    speed: f64,
    eps: f64,
    f_err: f64,
    t_err: f64,
    trace_err: f64,
    /// Time of the largest |ΔF(t)| after first contact, over t_max.
    trace_at: f64,
    /// The full run's F_max over M g (plateau below 3).
    over_weight: f64,
    cost_saving: f64,
    wall_saving: f64,
    bodies: usize,
    wall_full: f64,
    wall_active: f64,
}

/// A scene: name, intruder diameter, speeds, and the scene at a speed.
struct Scene {
    name: &'static str,
    speeds: Vec<f64>,
    make: Box<dyn Fn(f64) -> Result<ImpactSpec, String>>,
}

fn scenes(quick: bool) -> Vec<Scene> {
    let two = move |v: f64| -> Result<ImpactSpec, String> {
        let bed = crate::figure_beds::bed_2d(0.0, 1.0, 785.0, 0.1, quick)?;
        let mut s = ImpactSpec::paper_fig3a(bed.grains, v);
        s.bed = bed;
        s.intruder.diameter = if quick { 5.0 } else { 7.0 };
        s.intruder.speed = v * s.vb();
        Ok(s)
    };
    let three = move |bed: &'static str, d: f64| move |v: f64| scene_3d(bed, d, quick, v);
    let speeds_2d = if quick {
        vec![0.1, 1.0]
    } else {
        vec![1e-3, 0.1, 1.0]
    };
    let speeds_3d = if quick {
        vec![0.1, 1.0]
    } else {
        vec![1e-2, 0.1, 1.0]
    };
    vec![
        Scene {
            name: "2d10k",
            speeds: speeds_2d,
            make: Box::new(two),
        },
        Scene {
            name: "3d20k",
            speeds: speeds_3d.clone(),
            make: Box::new(three("3d20k:direct", 5.0)),
        },
        Scene {
            name: "3d100k",
            speeds: speeds_3d,
            make: Box::new(three("3d100k:tiled", 10.0)),
        },
    ]
}

/// The 3D scene of the measurement on figure bed `bed` (`figure_beds`):
/// intruder diameter `d` (4 in the quick set), σ_i = 4 σ_g, at the bed's
/// centre, at `v` v_b.
pub(crate) fn scene_3d(bed: &str, d: f64, quick: bool, v: f64) -> Result<ImpactSpec, String> {
    let bed = crate::figure_beds::spec(bed, quick)?;
    let mut s = ImpactSpec::paper_fig3a(bed.grains, v);
    s.intruder.density = 4.0 * bed.density;
    s.bed = bed;
    s.intruder.diameter = if quick { 4.0 } else { d };
    s.intruder.lateral = vec![0.5, 0.5];
    s.intruder.speed = v * s.vb();
    Ok(s)
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn compare(scene: &str, full: &ImpactRecord, act: &ImpactRecord, eps: f64) -> Option<Row> {
    let (pf, pa) = (full.peak.as_ref()?, act.peak.as_ref()?);
    let (trace_at, trace_err) = full
        .samples
        .iter()
        .zip(&act.samples)
        .map(|(a, b)| (a.time, (a.force - b.force).abs()))
        .fold((0.0, 0.0), |m, x| if x.1 > m.1 { x } else { m });
    let trace_err = trace_err / pf.f_max_raw;
    let trace_at = (trace_at - pf.t0) / (pf.t_max_raw - pf.t0);
    let full_cost = full.bodies as f64 * full.samples.len() as f64;
    let act_cost = act.moving_steps? as f64;
    Some(Row {
        scene: scene.to_string(),
        speed: full.spec.intruder.speed / full.vb,
        eps,
        f_err: rel(pa.f_max_raw, pf.f_max_raw),
        t_err: rel(pa.t_max_raw - pa.t0, pf.t_max_raw - pf.t0),
        trace_err,
        trace_at,
        over_weight: pf.f_max_raw / full.weight,
        cost_saving: full_cost / act_cost,
        wall_saving: full.wall_seconds / act.wall_seconds,
        bodies: full.bodies,
        wall_full: full.wall_seconds,
        wall_active: act.wall_seconds,
    })
}

fn report(rows: &[Row], quick: bool, threads: usize) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# The active region: saving and error\n\n\
         Written by `cargo xtask active{}` ({} threads, release build) on the machine it ran on. \
         Generated; do not edit.\n\n\
         Each row: the full run and the active-region run (wake tolerance ε × the bed's mean \
         normal contact force), same scene, bed, dt and stop rule. Errors are relative to the \
         full run; the trace error is max |ΔF(t)| over the full run's F_max; the saving is the \
         full run's particle-steps over the active run's moving particle-steps, and the wall \
         ratio of the two runs (rules in `xtask/src/active.rs`).\n",
        if quick { " --quick" } else { "" },
        threads,
    );
    let _ = writeln!(
        s,
        "| scene | v0/v_b | F_max/(M g) | ε | F_max error | t_max error | F(t) error (at t/t_max) | particle-step saving | wall saving | wall full / active (s) |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} ({} bodies) | {:.0e} | {:.2}{} | {:.0e} | {:.2e} | {:.2e} | {:.2e} ({:.2}) | {:.2}× | {:.2}× | {:.1} / {:.1} |",
            r.scene,
            r.bodies,
            r.speed,
            r.over_weight,
            if r.over_weight < plateau() {
                " (plateau)"
            } else {
                ""
            },
            r.eps,
            r.f_err,
            r.t_err,
            r.trace_err,
            r.trace_at,
            r.cost_saving,
            r.wall_saving,
            r.wall_full,
            r.wall_active
        );
    }
    let _ = writeln!(
        s,
        "\n**Presets** (the rule in `xtask/src/active.rs`: the largest ε whose worst F_max error off \
         the plateau is at most a tenth of the preset's bound):\n"
    );
    for a in intruder::accuracy::Accuracy::ALL {
        let pick = preset(rows, a.bound() / 10.0);
        let _ = writeln!(
            s,
            "- `{}` (bound {} %): {}",
            a.name(),
            a.bound() * 100.0,
            match pick {
                Some((eps, worst)) =>
                    format!("ε = {eps:.0e} (worst error off the plateau {worst:.2e})"),
                None => "none (the region stays off)".into(),
            }
        );
    }
    let [lo, hi] = intruder::accuracy::ACTIVE_SPAN;
    let _ = writeln!(s, "\n{}", preset_span_note(lo, hi));
    s
}

/// Where the presets switch the region on, and what they promise elsewhere.
fn preset_span_note(lo: f64, hi: f64) -> String {
    format!(
        "A preset switches the region on only at {lo} ≤ v0/v_b ≤ {hi}, the speeds measured above \
         off the plateau; elsewhere every grain is integrated. On the plateau no ε gave a bound \
         (the raw peak moved by up to 21 %, more at a smaller ε), so a preset promises nothing \
         there for one run (`--accuracy` in `granimpact impact --help`)."
    )
}

/// The fit protocol's plateau factor (`scaling_fit::protocol::Rules`).
fn plateau() -> f64 {
    scaling_fit::protocol::Rules::default().plateau_factor
}

/// The largest ε whose worst F_max error off the plateau is within `bound`,
/// with that error.
fn preset(rows: &[Row], bound: f64) -> Option<(f64, f64)> {
    let mut eps: Vec<f64> = rows.iter().map(|r| r.eps).collect();
    eps.sort_by(|a, b| b.total_cmp(a));
    eps.dedup();
    eps.into_iter().find_map(|e| {
        let worst = rows
            .iter()
            .filter(|r| r.eps == e && r.over_weight >= plateau())
            .map(|r| r.f_err)
            .fold(0.0, f64::max);
        (worst <= bound).then_some((e, worst))
    })
}

/// Runs the measurement and writes `ACTIVE.md`.
pub fn run(root: &Path, opts: &Options) -> Result<(), String> {
    let out = opts.out.clone().unwrap_or_else(|| {
        if opts.quick {
            root.join("target/active-quick")
        } else {
            root.join("figures")
        }
    });
    std::fs::create_dir_all(&out).map_err(|e| e.to_string())?;
    let cache = BedCache::default_location();
    let par = Parallelism::Threads(opts.threads);
    let tolerances: &[f64] = if opts.quick {
        &[1e-3]
    } else {
        &[1e-2, 1e-3, 1e-4]
    };
    let mut rows = Vec::new();
    for sc in scenes(opts.quick) {
        if opts
            .only
            .as_ref()
            .is_some_and(|o| !o.iter().any(|n| n == sc.name))
        {
            continue;
        }
        for &v in &sc.speeds {
            if opts.speeds.as_ref().is_some_and(|o| !o.contains(&v)) {
                continue;
            }
            let spec = (sc.make)(v)?;
            let full = run_scene(&spec, &cache, par, |_| {}).map_err(|e| e.to_string())?;
            eprintln!(
                "[active] {} v0/v_b = {v:e}: full run {} steps in {:.1} s",
                sc.name,
                full.samples.len(),
                full.wall_seconds
            );
            let phases = |r: &ImpactRecord| {
                experiment::phases::split(r).unwrap_or_else(|| "no phase timers built in".into())
            };
            eprintln!("[active]   full: {}", phases(&full));
            for &eps in tolerances {
                let mut a = spec.clone();
                a.active_region = Some(eps);
                let act = run_scene(&a, &cache, par, |_| {}).map_err(|e| e.to_string())?;
                match compare(sc.name, &full, &act, eps) {
                    Some(r) => {
                        eprintln!(
                            "[active]   ε = {eps:e}: F_max error {:.2e}, t_max {:.2e}, F(t) {:.2e}, saving {:.2}× (wall {:.2}×, {:.1} s)",
                            r.f_err,
                            r.t_err,
                            r.trace_err,
                            r.cost_saving,
                            r.wall_saving,
                            r.wall_active
                        );
                        eprintln!("[active]     {}", phases(&act));
                        rows.push(r);
                    }
                    None => eprintln!("[active]   ε = {eps:e}: no peak in one of the runs"),
                }
            }
            let text = report(&rows, opts.quick, opts.threads);
            bed_prep::file::write_atomic(&out.join("ACTIVE.md"), text.as_bytes())
                .map_err(|e| e.to_string())?;
        }
    }
    if rows.is_empty() {
        return Err("no scene measured".into());
    }
    Ok(())
}
