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

use bed_prep::BedCache;

use contact_laws::{Dim2, Dim3};
use dem_core::Parallelism;
use serde::{Deserialize, Serialize};

use crate::figure_beds::spec;

mod compare;

pub use compare::compare_derived;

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
