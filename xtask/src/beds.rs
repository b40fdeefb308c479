//! `cargo xtask beds`: every figure's bed, made (or read from the cache)
//! with its cost and metrics recorded in `BENCHMARKS.md`; and
//! `cargo xtask beds --compare-derived`: impacts on derived beds
//! (frictionless-prepared: 2D 10,000 disks, 3D 1,500 spheres; tiled 2 × 2:
//! 3D 20,000 spheres) against impacts on directly settled ones.
//!
//! The beds:
//! - 2D, 10,000 disks (the paper's Fig. 3a bed): μ ∈ {0, 0.1, 0.5, 1} at
//!   α = 1 and α ∈ {1.5, 2} at μ = 0, restitution 0.5 for two small
//!   grains at relative speed 1 (`LawSpec::from_restitution`);
//! - 3D, 20,000 spheres (α = 1.5, μ = 0.5), directly settled (the
//!   frictionless-prepared one, `Protocol::prepare`, is `--only
//!   3d20k:frictionless`: it did not settle in 520,000 steps);
//! - 3D, 20,000 spheres tiled: 2 × 2 copies of a settled 5,000-sphere bed
//!   a quarter the area (`protocol.tile`, with its contact history);
//! - 3D, 100,000 spheres (α = 1.5, μ = 0.5): tiled from a 25,000-sphere
//!   bed, and directly settled (the frictionless preparation takes more
//!   steps: see `--compare-derived`).
//!
//! Each bed is made in a fresh process (`beds-one`), so its wall time is its
//! own; a bed already in the cache is reported as cached with the cost
//! recorded in its metrics (steps), not timed again.

use std::fmt::Write as _;
use std::process::Command;

use bed_prep::{BedCache, BedSpec, Preparation};

use contact_laws::{Dim2, Dim3};
use dem_core::Parallelism;
use serde::{Deserialize, Serialize};

use crate::figure_beds::spec;

/// One bed of the set.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BedRow {
    name: String,
    grains: usize,
    cached: bool,
    wall: f64,
    steps: u64,
    packing_fraction: f64,
    coordination: f64,
    rattler_fraction: f64,
    kinetic_per_grain: f64,
    max_speed: f64,
    force_residual: f64,
    prestress: f64,
    key: String,
}

/// The names of the beds, in order.
pub fn names(quick: bool) -> Vec<String> {
    let mut v: Vec<String> = [
        (0.0, 1.0),
        (0.1, 1.0),
        (0.5, 1.0),
        (1.0, 1.0),
        (0.0, 1.5),
        (0.0, 2.0),
    ]
    .iter()
    .map(|(mu, a)| format!("2d:mu={mu}:alpha={a}"))
    .collect();
    v.push("3d20k:direct".into());
    // Not "3d20k:frictionless": its damp phase at μ = 0 had not settled
    // after 520,000 steps (14 minutes), against 78,700 steps directly; it
    // can still be made with `--only 3d20k:frictionless`.
    v.push("3d20k:tiled".into());
    if !quick {
        v.push("3d100k:tiled".into());
        v.push("3d100k:direct".into());
    }
    v
}

/// Makes bed `name` in this process (the `beds-one` child).
pub fn make_one(name: &str, quick: bool) -> Result<BedRow, String> {
    let spec = spec(name, quick)?;
    let cache = BedCache::default_location();
    let start = std::time::Instant::now();
    let par = Parallelism::Threads(2);
    let progress = |p: &bed_prep::Progress| {
        if p.step.is_multiple_of(20_000) {
            eprintln!(
                "  {name}: {:?} step {} kinetic {:.2e}",
                p.phase, p.step, p.kinetic
            );
        }
    };
    let (metrics, cached, grains) = if spec.dimension == 2 {
        let (b, o) = cache
            .get_or_make::<Dim2>(&spec, par, progress)
            .map_err(|e| e.to_string())?;
        (b.metrics, o.cached(), b.particles.len())
    } else {
        let (b, o) = cache
            .get_or_make::<Dim3>(&spec, par, progress)
            .map_err(|e| e.to_string())?;
        (b.metrics, o.cached(), b.particles.len())
    };
    Ok(BedRow {
        name: name.to_string(),
        grains,
        cached,
        wall: start.elapsed().as_secs_f64(),
        steps: metrics.steps,
        packing_fraction: metrics.packing_fraction,
        coordination: metrics.coordination,
        rattler_fraction: metrics.rattler_fraction,
        kinetic_per_grain: metrics.kinetic_per_grain,
        max_speed: metrics.max_speed,
        force_residual: metrics.force_residual,
        prestress: metrics.prestress,
        key: bed_prep::cache_key(&spec),
    })
}

fn make_in_child(name: &str, quick: bool) -> Result<BedRow, String> {
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let mut cmd = Command::new(exe);
    cmd.arg("beds-one").arg(name);
    if quick {
        cmd.arg("--quick");
    }
    let out = cmd
        .stderr(std::process::Stdio::inherit())
        .output()
        .map_err(|e| e.to_string())?;
    if !out.status.success() {
        return Err(format!("bed {name} failed"));
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = stdout.lines().last().ok_or("beds-one printed nothing")?;
    serde_json::from_str(line).map_err(|e| format!("beds-one output {line:?}: {e}"))
}

/// Makes every bed and returns the report.
pub fn make_all(quick: bool, only: Option<&[String]>) -> Result<String, String> {
    let mut rows = Vec::new();
    for name in names(quick) {
        if only.is_some_and(|o| !o.contains(&name)) {
            continue;
        }
        eprintln!("beds: {name}…");
        let r = make_in_child(&name, quick)?;
        eprintln!(
            "  {} in {:.1} s, {} steps",
            if r.cached { "cached" } else { "made" },
            r.wall,
            r.steps
        );
        rows.push(r);
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| bed | grains | made in (wall, 2 threads) | steps | φ | Z | rattlers | kinetic / grain (m g d) | max speed (sqrt(g d)) | force residual | prestress | cache key |"
    );
    let _ = writeln!(
        s,
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"
    );
    for r in &rows {
        let _ = writeln!(
            s,
            "| `{}` | {} | {} | {} | {:.4} | {:.3} | {:.3} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | `{}` |",
            r.name,
            r.grains,
            if r.cached {
                "(cached)".to_string()
            } else {
                format!("{:.0} s", r.wall)
            },
            r.steps,
            r.packing_fraction,
            r.coordination,
            r.rattler_fraction,
            r.kinetic_per_grain,
            r.max_speed,
            r.force_residual,
            r.prestress,
            r.key
        );
    }
    Ok(s)
}

/// A comparison: its label, the direct bed and the derived one (each with
/// its label), the intruder diameter and the lateral positions.
type Pair = (&'static str, [(String, BedSpec); 2], f64, Vec<Vec<f64>>);

/// Impacts on directly settled beds against the same beds prepared
/// frictionless (settled at μ = 0, then verified under μ = 0.5): the 2D
/// 10,000-disk μ = 0.5 bed (D = 7) and a 3D 1,500-sphere μ = 0.5 bed
/// (D = 4; the 20,000-sphere frictionless preparation did not settle in
/// 520,000 steps), v0/v_b = 0.1, three lateral positions each; F_max and
/// t_max (raw, early stage) with their means and position-to-position
/// scatter. `quick`: the 2D pair at 400 disks.
pub fn compare_derived(quick: bool, only: Option<&[String]>) -> Result<String, String> {
    let wanted = |key: &str| only.is_none_or(|o| o.iter().any(|x| x == key));
    let mut s = String::new();
    let _ = writeln!(
        s,
        "F_max and t_max are the raw early-stage peak; positions are lateral fractions of the box.\n"
    );
    let _ = writeln!(
        s,
        "| pair | bed | position | F_max / unit | t_max v_b/D | bed steps |\n|---|---|---|---:|---:|---:|"
    );
    let mut summary = Vec::new();
    let cache = BedCache::default_location();
    let par = Parallelism::Threads(2);
    let mut pairs: Vec<Pair> = Vec::new();
    let mut keys: Vec<&str> = Vec::new();
    let frictionless = |s: &BedSpec| {
        let mut b = s.clone();
        b.protocol.prepare = Preparation::Frictionless;
        b
    };
    let direct_2d = spec("2d:mu=0.5:alpha=1", quick)?;
    keys.push("frictionless-2d");
    pairs.push((
        "2D, μ = 0.5",
        [
            ("Direct".into(), direct_2d.clone()),
            ("Frictionless".into(), frictionless(&direct_2d)),
        ],
        if quick { 5.0 } else { 7.0 },
        vec![vec![0.3], vec![0.5], vec![0.7]],
    ));
    let direct_3d = spec("3d20k:direct", true)?;
    keys.push("frictionless-3d");
    pairs.push((
        "3D, μ = 0.5",
        [
            ("Direct".into(), direct_3d.clone()),
            ("Frictionless".into(), frictionless(&direct_3d)),
        ],
        4.0,
        vec![vec![0.3, 0.3], vec![0.5, 0.5], vec![0.7, 0.6]],
    ));
    // Tiling (`protocol.tile`): the figure set's 20,000-sphere bed against
    // four copies of a 5,000-sphere one (quick: 1,600 against 4 × 400), at
    // the figure set's D = 5 d.
    let (direct_t, tiled_t) = if quick {
        let mut a = BedSpec::paper_3d(1_600);
        a.width = 12.0;
        a.depth = 12.0;
        let mut b = a.clone();
        b.protocol.tile = 2;
        (a, b)
    } else {
        (spec("3d20k:direct", false)?, spec("3d20k:tiled", false)?)
    };
    keys.push("tiled");
    pairs.push((
        "3D, μ = 0.5, tiled",
        [("Direct".into(), direct_t), ("Tiled 2 × 2".into(), tiled_t)],
        if quick { 4.0 } else { 5.0 },
        vec![vec![0.5, 0.5], vec![0.3, 0.3], vec![0.7, 0.6]],
    ));
    let pairs: Vec<_> = pairs
        .into_iter()
        .zip(keys)
        .filter(|(_, k)| wanted(k))
        .map(|(p, _)| p)
        .collect();
    for (pair, beds, d, positions) in pairs {
        for (how, bed) in beds {
            let mut f = Vec::new();
            let mut t = Vec::new();
            for pos in &positions {
                let mut scene = intruder::ImpactSpec::paper_fig3a(bed.grains, 0.1);
                scene.bed = bed.clone();
                scene.intruder.diameter = d;
                if bed.dimension == 3 {
                    scene.intruder.density = 4.0 * bed.density;
                }
                scene.intruder.lateral = pos.clone();
                scene.intruder.speed = 0.1 * scene.vb();
                let rec = experiment::run_scene(&scene, &cache, par, |_| {})
                    .map_err(|e| e.to_string())?;
                let g = scene.groups();
                let p = rec.peak.ok_or("no contact")?;
                let steps = if bed.dimension == 2 {
                    cache
                        .get::<Dim2>(&bed)
                        .ok()
                        .flatten()
                        .map(|b| b.metrics.steps)
                } else {
                    cache
                        .get::<Dim3>(&bed)
                        .ok()
                        .flatten()
                        .map(|b| b.metrics.steps)
                };
                let _ = writeln!(
                    s,
                    "| {pair} | {how} | {pos:?} | {:.5e} | {:.4e} | {} |",
                    g.force(p.f_max_raw),
                    g.time(p.t_max_raw),
                    steps.map_or("?".into(), |n| n.to_string())
                );
                f.push(g.force(p.f_max_raw));
                t.push(g.time(p.t_max_raw));
            }
            let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
            let sd = |v: &[f64]| {
                let m = mean(v);
                (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
            };
            summary.push((pair, how, mean(&f), sd(&f), mean(&t), sd(&t)));
        }
    }
    let _ = writeln!(
        s,
        "\n| pair | bed | mean F_max / unit | position scatter (sd) | mean t_max v_b/D | position scatter (sd) |\n|---|---|---:|---:|---:|---:|"
    );
    for (pair, how, fm, fs, tm, ts) in &summary {
        let _ = writeln!(
            s,
            "| {pair} | {how} | {fm:.5e} | {fs:.2e} | {tm:.4e} | {ts:.2e} |"
        );
    }
    for w in summary.chunks(2) {
        let (a, b) = (&w[0], &w[1]);
        let _ = writeln!(
            s,
            "\n{}: difference of the means ({} − direct): F_max {:+.2e} ({:+.1} %), against position scatters {:.2e} and {:.2e}; t_max {:+.2e} ({:+.1} %), against {:.2e} and {:.2e}.",
            a.0,
            b.1,
            b.2 - a.2,
            100.0 * (b.2 / a.2 - 1.0),
            a.3,
            b.3,
            b.4 - a.4,
            100.0 * (b.4 / a.4 - 1.0),
            a.5,
            b.5
        );
    }
    if wanted("history") {
        s.push_str(&history_effect(quick)?);
    }
    Ok(s)
}

/// Impacts on the same settled bed started with its stored contact history
/// and without it (every tangential spring at zero, what every run did
/// before bed files carried the history): the 2D 10,000-disk μ = 0.5 bed
/// (D = 7) and the 3D 20,000-sphere bed (D = 5), v0/v_b = 0.01 and 0.1,
/// three positions each (quick: the small beds, one position).
fn history_effect(quick: bool) -> Result<String, String> {
    let cache = BedCache::default_location();
    let par = Parallelism::Threads(2);
    let mut s = String::from(
        "\n### Starting from the stored springs, against starting from zero\n\n| bed | v0/v_b | position | F_max / unit, with history | without | change | t_max v_b/D, with | without |\n|---|---:|---|---:|---:|---:|---:|---:|\n",
    );
    let beds = [
        (
            "2D 10k, μ = 0.5",
            spec("2d:mu=0.5:alpha=1", quick)?,
            if quick { 5.0 } else { 7.0 },
        ),
        (
            "3D 20k, μ = 0.5",
            spec("3d20k:direct", quick)?,
            if quick { 4.0 } else { 5.0 },
        ),
    ];
    let positions: Vec<f64> = if quick {
        vec![0.5]
    } else {
        vec![0.5, 0.3, 0.7]
    };
    for (label, bed, d) in beds {
        for v in [0.01, 0.1] {
            for &x in &positions {
                let mut scene = intruder::ImpactSpec::paper_fig3a(bed.grains, v);
                scene.bed = bed.clone();
                scene.intruder.diameter = d;
                if bed.dimension == 3 {
                    scene.intruder.density = 4.0 * bed.density;
                    scene.intruder.lateral = vec![x, x];
                } else {
                    scene.intruder.lateral = vec![x];
                }
                scene.intruder.speed = v * scene.vb();
                let g = scene.groups();
                let pair = if bed.dimension == 2 {
                    both::<Dim2>(&scene, &cache, par)?
                } else {
                    both::<Dim3>(&scene, &cache, par)?
                };
                let [(fa, ta), (fb, tb)] = pair;
                let _ = writeln!(
                    s,
                    "| {label} | {v} | {x} | {:.5e} | {:.5e} | {:+.2} % | {:.4} | {:.4} |",
                    g.force(fa),
                    g.force(fb),
                    100.0 * (fb / fa - 1.0),
                    g.time(ta),
                    g.time(tb)
                );
            }
        }
    }
    Ok(s)
}

/// (F_max, t_max) raw, with the bed's history and with none.
fn both<S: dem_core::Space>(
    scene: &intruder::ImpactSpec,
    cache: &BedCache,
    par: Parallelism,
) -> Result<[(f64, f64); 2], String> {
    let (bed, _) = experiment::bed_of::<S>(scene, cache, par, |_| {}).map_err(|e| e.to_string())?;
    let mut bare = bed.clone();
    bare.history = dem_core::SavedHistory::default();
    let mut out = [(0.0, 0.0); 2];
    for (k, b) in [&bed, &bare].into_iter().enumerate() {
        let rec = intruder::run_impact::<S>(scene, b, par).map_err(|e| e.to_string())?;
        let p = rec.peak.ok_or("no contact")?;
        out[k] = (p.f_max_raw, p.t_max_raw);
    }
    Ok(out)
}

/// `cargo xtask beds`: the report of [`make_all`] or [`compare_derived`],
/// printed and (`write`) kept in `BENCHMARKS.md`.
pub fn command(
    quick: bool,
    only: Option<Vec<String>>,
    compare: bool,
    write: bool,
    line: &str,
) -> Result<(), String> {
    use crate::bench::{date, machine, write_section};
    use std::path::Path;
    let mut report = String::new();
    let _ = std::fmt::Write::write_fmt(
        &mut report,
        format_args!(
            "- **Date:** {}\n- **Machine:** {}\n- **Command:** `cargo xtask beds {}`\n- Each bed made in a fresh process at 2 threads; `(cached)`: read from the cache, its cost is the steps recorded when it was made.\n\n",
            date(),
            machine(),
            line.trim_start_matches("beds").trim()
        ),
    );
    if compare {
        report.push_str(&compare_derived(quick, only.as_deref())?);
        println!("{report}");
        if write {
            let key = match &only {
                Some(o) => format!("beds: derived against direct: {}", o.join(",")),
                None => "beds: derived against direct".to_string(),
            };
            write_section(Path::new("BENCHMARKS.md"), &key, &report)?;
        }
        return Ok(());
    }
    report.push_str(&make_all(quick, only.as_deref())?);
    println!("{report}");
    if write {
        let key = match &only {
            Some(o) => format!("beds: {}", o.join(",")),
            None => "beds".to_string(),
        };
        write_section(Path::new("BENCHMARKS.md"), &key, &report)?;
    }
    Ok(())
}
