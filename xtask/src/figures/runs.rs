//! Running a study: every scene through the library's experiment layer,
//! finished runs kept in a [`RunStore`] so a second call redoes only what is
//! missing, with one progress line per run.

use std::path::Path;
use std::time::Instant;

use bed_prep::BedCache;
use dem_core::Parallelism;
use intruder::experiment::{RunStore, RunSummary, run_scene, scene_hash};
use serde::{Deserialize, Serialize};

use super::declare::Study;

/// `F(t)` of a run, thinned to at most this many samples.
const TRACE_POINTS: usize = 4000;

/// A stored `F(t)`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Trace {
    /// Time after first contact, in `D/v_b`.
    pub time: Vec<f64>,
    /// Force in the force unit.
    pub force: Vec<f64>,
}

/// A finished (or failed) run.
#[derive(Clone, Debug)]
pub struct Done {
    /// Its numbers (`None` if it failed before any contact).
    pub summary: Option<RunSummary>,
    /// Its `F(t)` (studies with traces only).
    pub trace: Option<Trace>,
    /// Why it failed, if it did.
    pub failure: Option<String>,
}

/// Results of a study: per series, per scene.
pub type Results = Vec<Vec<Done>>;

fn trace_path(store: &RunStore, hash: &str) -> std::path::PathBuf {
    store.dir().join(format!("{hash}.trace.json"))
}

/// Runs (or reads back) every scene of `study`.
pub fn run_study(
    study: &Study,
    store: &RunStore,
    version: &str,
    par: Parallelism,
    counter: &mut (usize, usize),
    started: Instant,
) -> Results {
    let cache = BedCache::default_location();
    let mut out = Vec::new();
    for series in &study.series {
        let mut done = Vec::new();
        for spec in &series.scenes {
            counter.0 += 1;
            let hash = scene_hash(spec);
            let stored = store.load(spec, version);
            let trace_file = trace_path(store, &hash);
            let trace: Option<Trace> = if study.traces {
                std::fs::read(&trace_file)
                    .ok()
                    .and_then(|b| serde_json::from_slice(&b).ok())
            } else {
                None
            };
            if let Some(s) = stored
                && (!study.traces || trace.is_some())
            {
                done.push(Done {
                    summary: Some(s),
                    trace,
                    failure: None,
                });
                continue;
            }
            let t = Instant::now();
            let v = spec.intruder.speed / spec.vb();
            let result = run_scene(spec, &cache, par, |_| {});
            let (summary, trace, failure) = match result {
                Ok(rec) => {
                    let s = RunSummary::of(&rec, version);
                    let trace = study.traces.then(|| thin(&rec));
                    if let Some(tr) = &trace {
                        let json = serde_json::to_vec(tr).expect("traces encode");
                        if let Err(e) = bed_prep::file::write_atomic(&trace_file, &json) {
                            eprintln!("  could not keep the trace: {e}");
                        }
                    }
                    match &s {
                        Some(s) => {
                            if let Err(e) = store.save(s) {
                                eprintln!("  could not keep the run: {e}");
                            }
                            (Some(s.clone()), trace, None)
                        }
                        None => (
                            None,
                            None,
                            Some("the intruder never touched the bed".into()),
                        ),
                    }
                }
                Err(intruder::ImpactError::Unstable {
                    partial,
                    diagnostic,
                }) => {
                    let s = RunSummary::of(&partial, version);
                    if let Some(s) = &s {
                        let _ = store.save(s);
                    }
                    (s, None, Some(format!("unstable: {diagnostic}")))
                }
                Err(e) => (None, None, Some(e.to_string())),
            };
            eprintln!(
                "[{}/{}] {} · {} · v0/v_b = {v:.3e}: {} in {:.1} s (elapsed {:.0} s)",
                counter.0,
                counter.1,
                study.name,
                series.label,
                match (&failure, &summary) {
                    (Some(f), _) => format!("FAILED ({f})"),
                    (None, Some(s)) => format!(
                        "F_max/unit {:.3e}, {} steps, {:?}",
                        s.force, s.steps, s.stop
                    ),
                    _ => "no result".into(),
                },
                t.elapsed().as_secs_f64(),
                started.elapsed().as_secs_f64()
            );
            done.push(Done {
                summary,
                trace,
                failure,
            });
        }
        out.push(done);
    }
    out
}

/// `F(t)` after first contact in the scene's groups, every k-th sample.
fn thin(rec: &intruder::ImpactRecord) -> Trace {
    let g = rec.spec.groups();
    let t0 = rec.peak.map_or(0.0, |p| p.t0);
    let first = rec.samples.iter().position(|s| s.time >= t0).unwrap_or(0);
    let after = &rec.samples[first..];
    let step = after.len().div_ceil(TRACE_POINTS).max(1);
    let (mut time, mut force) = (Vec::new(), Vec::new());
    for s in after.iter().step_by(step) {
        time.push(g.time(s.time - t0));
        force.push(g.force(s.force));
    }
    Trace { time, force }
}

/// The library crates whose sources make a run's physics.
const ENGINE: [&str; 5] = [
    "crates/contact-laws/src",
    "crates/dem-core/src",
    "crates/bed-prep/src",
    "crates/intruder/src",
    "crates/scaling-fit/src",
];

/// The code version of the physics: the crate version and a hash of the
/// git trees of the library crates' sources ([`ENGINE`]), with `-dirty`
/// for uncommitted changes there or in `Cargo.lock`. Runs of different
/// engine code are never mixed, while a change to tests, the CLI or the
/// plotting (in `xtask`) reuses every run.
pub fn code_version(root: &Path) -> String {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .current_dir(root)
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let version = env!("CARGO_PKG_VERSION");
    let trees: Option<Vec<String>> = ENGINE
        .iter()
        .map(|p| git(&["rev-parse", &format!("HEAD:{p}")]))
        .collect();
    match trees {
        Some(trees) => {
            let hash = bed_prep::fnv1a64(trees.join(" ").as_bytes());
            let mut args = vec![
                "status",
                "--porcelain",
                "--untracked-files=no",
                "--",
                "Cargo.lock",
            ];
            args.extend(ENGINE);
            let dirty = git(&args).is_some_and(|s| !s.is_empty());
            format!(
                "{version}+engine:{:012x}{}",
                hash >> 16,
                if dirty { "-dirty" } else { "" }
            )
        }
        None => version.to_string(),
    }
}
