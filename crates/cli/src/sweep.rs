//! Sweeps: a base scene and lists of parameters, run resumably.
//!
//! A sweep file:
//!
//! ```toml
//! # Optional: the scene to start from, relative to this file (default: the
//! # embedded default scene, as `granimpact scene --print-default` prints it).
//! # scene = "scene.toml"
//! # Optional: fields of that scene to change; only those given are changed.
//! # [base.intruder]
//! # diameter = 14.0
//! [speed_ratio]           # v0/v_b, log-spaced
//! from = 1e-3
//! to = 1.0
//! count = 8
//! # Optional lists (each combination is run):
//! positions = [0.5]       # lateral positions (fractions of the width)
//! mu = [0.0]
//! alpha = [1.0]
//! intruder_density = [4.0]
//! gravity = [0.1]
//!
//! # Optional: lists of any scene field, by its dotted path in the scene
//! # (as printed by `scene --print-default`); every combination is run.
//! [vary]
//! "bed.law.gamma_n" = [0.5, 1.0]
//! "intruder.diameter" = [5.0, 7.0]
//! ```
//!
//! Runs that differ in anything but the speed and the lateral position form
//! a *series*; the table labels each row with its series (the fields that
//! differ from the base, e.g. `bed.law.mu=0.5`), and `fit` fits each series
//! on its own.
//!
//! Each finished run is written atomically to `<out>/runs/<scene hash>.json`
//! and skipped when the sweep is started again (a file from another code
//! version or with another scene is never reused). The table
//! `<out>/results.csv` is rebuilt from the run files at the end.

use std::fmt::Write as _;
use std::io::IsTerminal as _;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use bed_prep::file::write_atomic;
use dem_core::Parallelism;
use intruder::ImpactSpec;
use serde::Deserialize;

use intruder::experiment::{RunStore, SpeedRange, Sweep, series_label};

use crate::output::{CODE_VERSION, Summary, summary};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Range {
    from: f64,
    to: f64,
    count: usize,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    /// A scene file to start from (relative to the sweep file).
    scene: Option<String>,
    /// Fields to change in that scene (or in the default one).
    base: Option<toml::Table>,
    speed_ratio: Range,
    #[serde(default)]
    positions: Vec<f64>,
    #[serde(default)]
    mu: Vec<f64>,
    #[serde(default)]
    alpha: Vec<f64>,
    #[serde(default)]
    intruder_density: Vec<f64>,
    #[serde(default)]
    gravity: Vec<f64>,
    #[serde(default)]
    vary: toml::Table,
}

/// Parses and expands a sweep file's text (for tests and fuzzing).
#[cfg(test)]
pub fn parse_sweep(text: &str) -> Result<Vec<ImpactSpec>, String> {
    let path = Path::new("sweep.toml");
    let file: SweepFile = crate::scene_file::parse(text, path)?;
    let base = base_scene(&file, text, path)?;
    scenes(&file, &base)
}

/// `over` laid onto `into`: tables merge field by field, anything else
/// replaces.
fn merge(into: &mut toml::Table, over: &toml::Table) {
    for (k, v) in over {
        match (into.get_mut(k), v) {
            (Some(toml::Value::Table(a)), toml::Value::Table(b)) => merge(a, b),
            _ => {
                into.insert(k.clone(), v.clone());
            }
        }
    }
}

/// The sweep's base scene: its `scene` file (or the embedded default) with
/// the `[base]` fields laid over it, checked. `text` and `path` are the
/// sweep file's, for the error lines.
fn base_scene(file: &SweepFile, text: &str, path: &Path) -> Result<ImpactSpec, String> {
    let mut start = match &file.scene {
        Some(name) => {
            let at = path.parent().unwrap_or(Path::new(".")).join(name);
            let scene_text = std::fs::read_to_string(&at).map_err(|e| {
                format!(
                    "{}: `scene` = {name:?}: {}: {e}",
                    path.display(),
                    at.display()
                )
            })?;
            // Parsed as a scene first, for its own errors with its lines.
            let scene: ImpactSpec = crate::scene_file::parse(&scene_text, &at)?;
            toml::Table::try_from(scene).expect("a scene always encodes")
        }
        None => toml::Table::try_from(crate::default_scene()).expect("a scene always encodes"),
    };
    if let Some(base) = &file.base {
        merge(&mut start, base);
    }
    let spec: ImpactSpec = toml::Value::Table(start)
        .try_into()
        .map_err(|e: toml::de::Error| {
            let message = e.message().trim().replace('\n', " ");
            format!(
                "{}: [base]: {message}{}",
                path.display(),
                crate::scene_file::hint(&message)
            )
        })?;
    spec.validate()
        .map_err(|e| crate::scene_file::scene_error(text, path, "base", &e))?;
    Ok(spec)
}

/// The scenes of a sweep file, in a fixed order (the library's [`Sweep`]).
fn scenes(file: &SweepFile, base: &ImpactSpec) -> Result<Vec<ImpactSpec>, String> {
    let mut vary = Vec::new();
    for (path, values) in &file.vary {
        let list = values
            .as_array()
            .ok_or_else(|| format!("`vary.\"{path}\"`: must be a list of values"))?;
        let list = list
            .iter()
            .map(|v| serde_json::to_value(v).map_err(|e| format!("`vary.\"{path}\"`: {e}")))
            .collect::<Result<Vec<_>, _>>()?;
        vary.push((path.clone(), list));
    }
    let sweep = Sweep {
        base: base.clone(),
        speed_ratio: SpeedRange {
            from: file.speed_ratio.from,
            to: file.speed_ratio.to,
            count: file.speed_ratio.count,
        },
        positions: file.positions.clone(),
        mu: file.mu.clone(),
        alpha: file.alpha.clone(),
        intruder_density: file.intruder_density.clone(),
        gravity: file.gravity.clone(),
        vary,
    };
    sweep.scenes().map_err(|e| e.to_string())
}

fn parse_shard(shard: Option<&str>) -> Result<(usize, usize), String> {
    let Some(s) = shard else { return Ok((1, 1)) };
    let bad = || format!("invalid `--shard` = {s:?}: must be k/n with 1 <= k <= n");
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (k.parse().map_err(|_| bad())?, n.parse().map_err(|_| bad())?);
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// Runs (the shard of) a sweep.
pub fn run(
    spec: &Path,
    out: &Path,
    shard: Option<&str>,
    jobs: usize,
    par: Parallelism,
) -> Result<(), String> {
    let text = std::fs::read_to_string(spec).map_err(|e| format!("{}: {e}", spec.display()))?;
    let file: SweepFile = crate::scene_file::parse(&text, spec)?;
    let base = base_scene(&file, &text, spec)?;
    let all = scenes(&file, &base).map_err(|e| {
        // Point at the sweep field the message names, if any.
        let field = ["speed_ratio", "vary"]
            .into_iter()
            .find(|f| e.contains(&format!("`{f}")));
        match field {
            Some(f) => crate::scene_file::at_field(&text, spec, f, &e),
            None => format!("{}: {e}", spec.display()),
        }
    })?;
    // Each bound of the tested envelope the sweep crosses, once, with how
    // many of its scenes cross it.
    let mut crossed: Vec<(&'static str, String, usize)> = Vec::new();
    for w in all.iter().flat_map(intruder::envelope::check) {
        match crossed.iter_mut().find(|(f, _, _)| *f == w.field) {
            Some(c) => c.2 += 1,
            None => crossed.push((w.field, w.to_string(), 1)),
        }
    }
    for (_, w, count) in &crossed {
        eprintln!("granimpact: warning: {count} scene(s) {w}");
    }
    let (k, n) = parse_shard(shard)?;
    if jobs == 0 {
        return Err("invalid `--jobs` = 0: must be >= 1".into());
    }
    let runs = out.join("runs");
    let store = RunStore::new(&runs);
    let mine: Vec<&ImpactSpec> = all
        .iter()
        .enumerate()
        .filter(|(i, _)| i % n == k - 1)
        .map(|(_, s)| s)
        .collect();
    let todo: Vec<&ImpactSpec> = mine
        .iter()
        .copied()
        .filter(|s| load_run(&runs, s).is_none())
        .collect();
    eprintln!(
        "sweep: {} runs in all, {} in this shard, {} already done",
        all.len(),
        mine.len(),
        mine.len() - todo.len()
    );
    let threads = (par.threads() / jobs).max(1);
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let failures = Mutex::new(Vec::new());
    let start = Instant::now();
    let tty = std::io::stderr().is_terminal();
    std::thread::scope(|scope| {
        for _ in 0..jobs.min(todo.len().max(1)) {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    let Some(s) = todo.get(i) else { break };
                    let t = Instant::now();
                    match crate::run_one(s, Parallelism::Threads(threads)) {
                        Ok(rec) => {
                            let secs = t.elapsed().as_secs_f64();
                            if let Some(sum) = summary(&rec) {
                                if let Err(e) = store.save(&sum) {
                                    failures.lock().expect("lock").push(e.to_string());
                                }
                            } else {
                                failures.lock().expect("lock").push(format!(
                                    "v0/v_b = {}: no contact",
                                    s.intruder.speed / s.vb()
                                ));
                            }
                            let d = done.fetch_add(1, Ordering::SeqCst) + 1;
                            let what = format!(
                                "v0/v_b = {:.3e} in {secs:.1} s",
                                s.intruder.speed / s.vb()
                            );
                            report_progress(
                                tty,
                                d,
                                todo.len(),
                                start.elapsed().as_secs_f64(),
                                &what,
                            );
                        }
                        Err(e) => {
                            // An unstable run keeps its partial summary
                            // beside the finished ones, under a name that
                            // is never read as finished.
                            if let intruder::ImpactError::Unstable { partial, .. } = &e
                                && let Some(sum) = summary(partial)
                            {
                                let _ = store.save(&sum);
                            }
                            failures
                                .lock()
                                .expect("lock")
                                .push(format!("v0/v_b = {}: {e}", s.intruder.speed / s.vb()))
                        }
                    }
                }
            });
        }
    });
    if tty && !todo.is_empty() {
        eprintln!();
    }
    // The table, from every run file of the whole sweep present here.
    let rows: Vec<Summary> = all.iter().filter_map(|s| load_run(&runs, s)).collect();
    write_table(&rows, &base, &out.join("results.csv"))?;
    eprintln!(
        "{} of {} runs in {}",
        rows.len(),
        all.len(),
        out.join("results.csv").display()
    );
    let failures = failures.into_inner().expect("lock");
    if failures.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{} run(s) failed: {}",
            failures.len(),
            failures.join("; ")
        ))
    }
}

/// Progress after `done` of `total` runs: on a terminal one bar redrawn in
/// place, otherwise one plain line per run (for logs and batch systems).
fn report_progress(tty: bool, done: usize, total: usize, elapsed: f64, last: &str) {
    let eta = elapsed / done as f64 * (total - done) as f64;
    if tty {
        const WIDTH: usize = 30;
        let filled = done * WIDTH / total.max(1);
        eprint!(
            "\r[{}{}] {done}/{total} {:3.0}% elapsed {elapsed:.0} s, ETA {eta:.0} s (last: {last})\x1b[K",
            "#".repeat(filled),
            "-".repeat(WIDTH - filled),
            100.0 * done as f64 / total.max(1) as f64,
        );
    } else {
        eprintln!("[{done}/{total}] {last}; elapsed {elapsed:.0} s, ETA {eta:.0} s");
    }
}

/// A finished run of `spec` from this code version, if stored.
fn load_run(runs: &Path, spec: &ImpactSpec) -> Option<Summary> {
    RunStore::new(runs).load(spec, CODE_VERSION)
}

const HEADER: &str = "series,scene_hash,code_version,seed,dimension,speed_ratio,v0,diameter,modulus,density,intruder_density,mu,alpha,gravity,weight,force_unit,time_unit,f_max_smooth,t_max_smooth,f_max_raw,t_max_raw,smoothing,window,stop,steps,dt";

fn write_table(rows: &[Summary], base: &ImpactSpec, path: &Path) -> Result<(), String> {
    let mut s = String::new();
    let _ = writeln!(s, "{HEADER}");
    for r in rows {
        let sc = &r.scene;
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:?},{},{}",
            series_label(base, sc),
            r.scene_hash,
            r.code_version,
            r.seed,
            sc.bed.dimension,
            r.speed_ratio,
            sc.intruder.speed,
            sc.intruder.diameter,
            sc.bed.law.modulus,
            sc.bed.density,
            sc.intruder.density,
            sc.bed.law.mu,
            sc.bed.law.alpha,
            sc.bed.gravity,
            r.weight,
            r.force_unit,
            r.time_unit,
            r.f_max_smooth,
            r.t_max_smooth,
            r.f_max_raw,
            r.t_max_raw,
            r.smoothing,
            r.window,
            r.stop,
            r.steps,
            r.dt
        );
    }
    write_atomic(path, s.as_bytes()).map_err(|e| e.to_string())
}

/// Fits `F_max/unit` and `t_max/unit` against `v0/v_b` by the fit protocol
/// of `scaling_fit::protocol` (ensembles averaged, the plateau
/// `F_max < 3 M g` and speeds above `v_b` excluded, the running exponent),
/// for the raw (primary) and the smoothed extraction.
pub fn fit(table: &Path, json: Option<&Path>) -> Result<(), String> {
    let text = std::fs::read_to_string(table).map_err(|e| format!("{}: {e}", table.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| format!("{}: empty table", table.display()))?
        .split(',')
        .collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| format!("{}: no column {name:?}", table.display()))
    };
    let (ci_v, ci_w, ci_fu, ci_tu) = (
        col("speed_ratio")?,
        col("weight")?,
        col("force_unit")?,
        col("time_unit")?,
    );
    let (ci_fs, ci_ts, ci_fr, ci_tr) = (
        col("f_max_smooth")?,
        col("t_max_smooth")?,
        col("f_max_raw")?,
        col("t_max_raw")?,
    );
    // Tables without a series column (older ones) are one series.
    let ci_series = header.iter().position(|h| *h == "series");
    let mut series: Vec<(String, Vec<[f64; 8]>)> = Vec::new();
    for (k, line) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        let num = |i: usize| -> Result<f64, String> {
            f.get(i).and_then(|s| s.parse().ok()).ok_or_else(|| {
                format!(
                    "{}: line {}: bad number in column {}",
                    table.display(),
                    k + 2,
                    header[i]
                )
            })
        };
        let row = [
            num(ci_v)?,
            num(ci_w)?,
            num(ci_fu)?,
            num(ci_tu)?,
            num(ci_fs)?,
            num(ci_ts)?,
            num(ci_fr)?,
            num(ci_tr)?,
        ];
        let label = ci_series
            .and_then(|i| f.get(i))
            .map_or("base", |s| *s)
            .to_string();
        match series.iter_mut().find(|s| s.0 == label) {
            Some(s) => s.1.push(row),
            None => series.push((label, vec![row])),
        }
    }
    let mut reports = serde_json::Map::new();
    for (label, rows) in &series {
        if series.len() > 1 {
            println!("series {label}:");
        }
        reports.insert(label.clone(), fit_series(rows)?);
    }
    // One series: the report itself; several: one report per series label.
    let report = if series.len() == 1 {
        reports
            .into_iter()
            .next()
            .map(|(_, r)| r)
            .unwrap_or_default()
    } else {
        serde_json::Value::Object(reports)
    };
    if let Some(path) = json {
        let bytes = serde_json::to_vec_pretty(&report).map_err(|e| e.to_string())?;
        write_atomic(path, &bytes).map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The fit of one series (rows: v0/v_b, M g, force unit, time unit, then
/// smoothed and raw F_max, t_max) by `scaling_fit::protocol`: the raw
/// early-stage peak is the primary observable, the smoothed one is fitted
/// beside it.
fn fit_series(rows: &[[f64; 8]]) -> Result<serde_json::Value, String> {
    use scaling_fit::protocol::{Rules, Run, fit_series as protocol_fit};
    let rules = Rules::default();
    let runs = |fi: usize, ti: usize| -> Vec<Run> {
        rows.iter()
            .map(|r| Run {
                series: String::new(),
                speed_ratio: r[0],
                force: r[fi] / r[2],
                time: r[ti] / r[3],
                weight: r[1] / r[2],
            })
            .collect()
    };
    let mut report = serde_json::Map::new();
    for (label, fi, ti) in [("raw", 6, 7), ("smoothed", 4, 5)] {
        let fit = protocol_fit("", &runs(fi, ti), &rules);
        if label == "raw" {
            println!(
                "{:>12} {:>5} {:>24} {:>24}",
                "v0/v_b", "runs", "F_max/unit (mean ± sd)", "t_max/unit (mean ± sd)"
            );
            for p in &fit.points {
                println!(
                    "{:>12.4e} {:>5} {:>13.4e} ± {:<9.2e} {:>13.4e} ± {:<9.2e}{}",
                    p.speed_ratio,
                    p.runs,
                    p.force_mean,
                    p.force_sd,
                    p.time_mean,
                    p.time_sd,
                    if p.plateau {
                        "  (plateau)"
                    } else if p.above_range {
                        "  (above v_b)"
                    } else {
                        ""
                    }
                );
            }
        }
        let (Some(ff), Some(tf)) = (&fit.force, &fit.time) else {
            return Err(format!(
                "{label}: {}",
                fit.error.as_deref().unwrap_or("no fit")
            ));
        };
        println!(
            "{label:>9}: F_max/unit ∝ (v0/v_b)^{:.3} ± {:.3} (95% CI {:.3}..{:.3}), t_max/unit ∝ (v0/v_b)^{:.3} ± {:.3} (95% CI {:.3}..{:.3}); {} points used, {} on the plateau (F_max < {} M g) and {} above v_b excluded; paper: 4/3 and −2/3",
            ff.exponent,
            ff.exponent_se,
            ff.exponent_ci95[0],
            ff.exponent_ci95[1],
            tf.exponent,
            tf.exponent_se,
            tf.exponent_ci95[0],
            tf.exponent_ci95[1],
            ff.used,
            fit.points.iter().filter(|p| p.plateau).count(),
            rules.plateau_factor,
            fit.points
                .iter()
                .filter(|p| p.above_range && !p.plateau)
                .count(),
        );
        report.insert(
            label.into(),
            serde_json::to_value(&fit).map_err(|e| e.to_string())?,
        );
    }
    Ok(serde_json::Value::Object(report))
}

#[cfg(test)]
mod tests {
    use super::*;

    const ONE_SPEED: &str = "[speed_ratio]\nfrom = 0.1\nto = 0.1\ncount = 1\n";

    #[test]
    fn a_base_changes_only_the_fields_it_gives() {
        // Issue 13: `[base]` had to repeat the whole scene ("missing field
        // `bed`"); now it starts from the embedded default.
        let text = format!("[base.intruder]\ndiameter = 14.0\n\n{ONE_SPEED}");
        let scenes = parse_sweep(&text).unwrap();
        let mut expected = crate::default_scene();
        expected.intruder.diameter = 14.0;
        expected.intruder.speed = 0.1 * expected.vb();
        assert_eq!(scenes, vec![expected]);
        // No base at all: the default scene.
        let scenes = parse_sweep(ONE_SPEED).unwrap();
        assert_eq!(
            scenes[0].intruder.diameter,
            crate::default_scene().intruder.diameter
        );
        // A typo in a base field: one line with a hint.
        let e =
            parse_sweep(&format!("[base.intruder]\ndiamter = 14.0\n\n{ONE_SPEED}")).unwrap_err();
        assert!(
            e.contains("[base]") && e.contains("(did you mean `diameter`?)"),
            "{e}"
        );
        assert!(!e.contains('\n'), "{e}");
        // A range error in a base field names it.
        let e =
            parse_sweep(&format!("[base.intruder]\ndiameter = -1.0\n\n{ONE_SPEED}")).unwrap_err();
        assert!(e.contains("intruder.diameter"), "{e}");
    }

    #[test]
    fn a_base_can_start_from_a_scene_file() {
        let dir =
            std::env::temp_dir().join(format!("granimpact-sweep-scene-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut scene = crate::default_scene();
        scene.bed.grains = 300;
        scene.bed.width = 20.0;
        std::fs::write(dir.join("small.toml"), toml::to_string(&scene).unwrap()).unwrap();
        let path = dir.join("sweep.toml");
        let text =
            format!("scene = \"small.toml\"\n[base.intruder]\ndiameter = 4.0\n\n{ONE_SPEED}");
        let file: SweepFile = crate::scene_file::parse(&text, &path).unwrap();
        let base = base_scene(&file, &text, &path).unwrap();
        assert_eq!(
            (base.bed.grains, base.bed.width, base.intruder.diameter),
            (300, 20.0, 4.0)
        );
        let missing = "scene = \"nowhere.toml\"\n".to_string() + ONE_SPEED;
        let file: SweepFile = crate::scene_file::parse(&missing, &path).unwrap();
        let e = base_scene(&file, &missing, &path).unwrap_err();
        assert!(e.contains("nowhere.toml"), "{e}");
        let _ = std::fs::remove_dir_all(dir);
    }
}
