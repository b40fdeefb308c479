//! Carrying a store to a new code version: only when the sample's re-runs
//! give the same bits, and then every file.

use std::path::Path;

use bed_prep::{BedCache, BedSpec};
use dem_core::Parallelism;
use experiment::carry::{self, CARRIED};
use experiment::{Error, RunStore, RunSummary, Trace, run_scene};
use intruder::ImpactSpec;

fn scene(diameter: f64, ratio: f64, lateral: f64) -> ImpactSpec {
    let mut spec = ImpactSpec::paper_fig3a(300, ratio);
    spec.bed = BedSpec {
        width: 20.0,
        ..BedSpec::paper_2d(300)
    };
    spec.intruder.diameter = diameter;
    spec.intruder.speed = ratio * spec.vb();
    spec.intruder.lateral = vec![lateral];
    spec
}

fn setup<'a>(cache: &'a BedCache, to: &'a str, scratch: &'a Path, jobs: usize) -> carry::Setup<'a> {
    carry::Setup {
        to,
        cache,
        scratch,
        jobs,
    }
}

/// Runs `spec` for real and keeps it under `version` with its trace, as a
/// study does.
fn keep(store: &RunStore, cache: &BedCache, spec: &ImpactSpec, version: &str) -> RunSummary {
    let rec = run_scene(spec, cache, Parallelism::Threads(1), |_| {}).unwrap();
    let s = RunSummary::of(&rec, version).unwrap();
    store.save(&s).unwrap();
    store.save_trace(spec, version, &Trace::of(&rec)).unwrap();
    s
}

/// Two series (D = 4 and 5) × two speeds under version "old": four real
/// runs on one 300-disk bed.
fn old_store(name: &str) -> (std::path::PathBuf, RunStore, BedCache, Vec<ImpactSpec>) {
    let dir = super::tmp(name);
    let store = RunStore::new(dir.join("runs"));
    let cache = BedCache::new(dir.join("beds"));
    let scenes = vec![
        scene(4.0, 0.3, 0.5),
        scene(4.0, 0.6, 0.4),
        scene(5.0, 0.3, 0.5),
        scene(5.0, 0.6, 0.4),
    ];
    for s in &scenes {
        keep(&store, &cache, s, "old");
    }
    (dir, store, cache, scenes)
}

#[test]
fn the_sample_is_the_cheapest_run_of_each_series_and_the_smallest_bed_made_afresh() {
    let (dir, store, cache, scenes) = old_store("carry-plan");
    let plan = carry::plan(&store, "old", &cache).unwrap();
    assert_eq!((plan.runs, plan.groups), (4, 2));
    // Both series' beds are cached: both are checked, one of them (the
    // first group on the smallest bed) on a bed made from nothing.
    assert_eq!(plan.checks.len(), 2);
    assert_eq!(plan.checks.iter().filter(|c| c.fresh_bed).count(), 1);
    for c in &plan.checks {
        let group: Vec<RunSummary> = scenes
            .iter()
            .filter(|s| s.intruder.diameter == c.scene.as_ref().unwrap().intruder.diameter)
            .map(|s| store.load(s, "old").unwrap())
            .collect();
        let least = group
            .iter()
            .map(|s| s.wall_seconds)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(c.stored_wall_seconds, least);
    }
    // Without the bed in the cache, only the fresh one can be re-run.
    let empty = BedCache::new(dir.join("no-beds"));
    let plan = carry::plan(&store, "old", &empty).unwrap();
    assert_eq!(plan.checks.len(), 1);
    assert!(plan.checks[0].fresh_bed);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn identical_reruns_carry_every_file_and_record_the_check() {
    let (dir, store, cache, scenes) = old_store("carry-same");
    let plan = carry::plan(&store, "old", &cache).unwrap();
    // The real engine, re-run: the same scene gives the same bits.
    let rerun = carry::rerun_with("new", 1);
    let done = carry::carry(
        &store,
        &plan,
        &setup(&cache, "new", &dir.join("scratch"), 2),
        &rerun,
        |_, _, _, _| {},
    )
    .unwrap();
    assert_eq!(done.files, 8, "four summaries and four traces");
    assert_eq!((done.runs, done.groups, done.unchecked), (4, 2, 0));
    for s in &scenes {
        let old = store.load(s, "old").unwrap();
        let new = store.load(s, "new").expect("carried");
        assert_eq!(new.code_version, "new");
        assert_eq!(new.f_max_raw.to_bits(), old.f_max_raw.to_bits());
        assert_eq!(new.wall_seconds, old.wall_seconds);
        assert_eq!(store.load_trace(s, "new"), store.load_trace(s, "old"));
    }
    let record = carry::carried(&store, "new").expect("CARRIED.json");
    assert_eq!(record.from, "old");
    assert_eq!(record.checks.len(), 2);
    let line = record.sentence();
    assert!(
        line.contains("engine `old`")
            && line.contains("2 re-runs")
            && line.contains("of the store's 2 series"),
        "{line}"
    );
    assert!(store.version_dir("new").join(CARRIED).exists());
    assert!(
        !dir.join("scratch").exists(),
        "the scratch beds are removed"
    );
    // A second carry writes nothing new: the files are there.
    let again = carry::carry(
        &store,
        &plan,
        &setup(&cache, "new", &dir.join("scratch"), 1),
        &rerun,
        |_, _, _, _| {},
    )
    .unwrap();
    assert_eq!(again.files, 0);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The stored run of `spec` as a re-run would give it under "new", with
/// `change` applied: a fake re-run that differs only where told.
fn stored_as_new(
    store: &RunStore,
    spec: &ImpactSpec,
    change: impl Fn(&mut RunSummary, &mut Trace),
) -> Result<(RunSummary, Trace), Error> {
    let mut s = store.load(spec, "old").unwrap();
    s.code_version = "new".into();
    let mut t = store.load_trace(spec, "old").unwrap();
    change(&mut s, &mut t);
    Ok((s, t))
}

#[test]
fn one_bit_of_difference_carries_nothing_and_names_the_field() {
    let (dir, store, cache, scenes) = old_store("carry-differ");
    let plan = carry::plan(&store, "old", &cache).unwrap();
    let refused = |rerun: &carry::Rerun<'_>| {
        carry::carry(
            &store,
            &plan,
            &setup(&cache, "new", &dir.join("scratch"), 1),
            rerun,
            |_, _, _, _| {},
        )
        .unwrap_err()
        .to_string()
    };
    let bumped = |spec: &ImpactSpec, _: &BedCache| {
        stored_as_new(&store, spec, |s, _| {
            s.f_max_raw = f64::from_bits(s.f_max_raw.to_bits() + 1)
        })
    };
    let err = refused(&bumped);
    assert!(err.contains("`f_max_raw`"), "{err}");
    assert!(scenes.iter().all(|s| store.load(s, "new").is_none()));
    assert!(carry::carried(&store, "new").is_none());

    // A trace that moved is a difference too (1 + 1e-15 is 4 ulp above 1,
    // so the product differs in its last bits).
    let moved = |spec: &ImpactSpec, _: &BedCache| {
        stored_as_new(&store, spec, |_, t| t.force[3] *= 1.0 + 1e-15)
    };
    let err = refused(&moved);
    assert!(err.contains("`trace.force[3]`"), "{err}");
    assert!(scenes.iter().all(|s| store.load(s, "new").is_none()));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_version_with_no_runs_or_the_same_version_is_refused() {
    let dir = super::tmp("carry-refuse");
    let store = RunStore::new(dir.join("runs"));
    let cache = BedCache::new(dir.join("beds"));
    let err = carry::plan(&store, "nothing", &cache)
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("invalid `--from`"), "{err}");
    let s = scene(4.0, 0.3, 0.5);
    keep(&store, &cache, &s, "old");
    let plan = carry::plan(&store, "old", &cache).unwrap();
    let rerun = carry::rerun_with("old", 1);
    let err = carry::carry(
        &store,
        &plan,
        &setup(&cache, "old", &dir.join("s"), 1),
        &rerun,
        |_, _, _, _| {},
    )
    .unwrap_err()
    .to_string();
    assert!(err.starts_with("invalid `--from`"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
