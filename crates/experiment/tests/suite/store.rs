//! A scene run from data, its summary in the paper's groups, and the run
//! store's resume rules.

use bed_prep::{BedCache, BedSpec};
use dem_core::Parallelism;
use experiment::{RunStore, RunSummary, run_scene, scene_hash};
use intruder::ImpactSpec;

fn small_scene() -> ImpactSpec {
    let mut spec = ImpactSpec::paper_fig3a(300, 0.3);
    spec.bed = BedSpec {
        width: 20.0,
        ..BedSpec::paper_2d(300)
    };
    spec.intruder.diameter = 4.0;
    spec.intruder.speed = 0.3 * spec.vb();
    spec
}

/// Regression: the first run after a bed was made in the process, and a
/// run on the same bed read back from the cache, are the same run (they
/// differed in the 15th digit while the first one used the bed as settled,
/// not as its file holds it).
#[test]
fn a_freshly_made_bed_and_its_cached_file_give_the_same_run() {
    let dir = super::tmp("fresh-bed");
    let cache = BedCache::new(dir.join("beds"));
    let spec = small_scene();
    let first = run_scene(&spec, &cache, Parallelism::Threads(2), |_| {}).unwrap();
    let again = run_scene(&spec, &cache, Parallelism::Threads(2), |_| {}).unwrap();
    let k = first
        .samples
        .iter()
        .zip(&again.samples)
        .position(|(a, b)| a != b);
    assert!(
        k.is_none() && first.samples.len() == again.samples.len(),
        "the runs differ from step {k:?}"
    );
    assert_eq!(first.peak, again.peak);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_scene_runs_from_data_and_its_store_resumes_only_the_same_run() {
    let dir = super::tmp("store");
    let cache = BedCache::new(dir.join("beds"));
    let spec = small_scene();
    let rec = run_scene(&spec, &cache, Parallelism::Threads(2), |_| {}).unwrap();
    let s = RunSummary::of(&rec, "v1").expect("contact");
    // The groups: F/(K D), t v_b/D, v0/v_b (to rounding: the library
    // divides by the unit, this test multiplies by its inverse).
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * b.abs();
    let vb = 785f64.sqrt();
    assert!(close(s.speed_ratio, 0.3));
    assert!(close(s.force, rec.peak.unwrap().f_max_raw / (785.0 * 4.0)));
    assert!(close(s.time, rec.peak.unwrap().t_max_raw * vb / 4.0));
    assert_eq!(s.scene_hash, scene_hash(&spec));
    // The global maximum is never below the early-stage one.
    assert!(s.f_max_global >= s.f_max_raw);

    let store = RunStore::new(dir.join("runs"));
    assert!(store.load(&spec, "v1").is_none());
    store.save(&s).unwrap();
    assert_eq!(store.load(&spec, "v1").as_ref(), Some(&s));
    // Another code version, or another scene, is never reused; both
    // versions' runs live side by side.
    assert!(store.load(&spec, "v2").is_none());
    let mut s2 = s.clone();
    s2.code_version = "v2".into();
    store.save(&s2).unwrap();
    assert_eq!(store.load(&spec, "v1").as_ref(), Some(&s));
    assert_eq!(store.load(&spec, "v2").as_ref(), Some(&s2));
    let mut other = spec.clone();
    other.intruder.gap = 0.02;
    assert!(store.load(&other, "v1").is_none());
    // An incomplete run is kept apart and never read as finished.
    let mut partial = s.clone();
    partial.incomplete = Some("unstable".into());
    let mut p2 = spec.clone();
    p2.intruder.density = 5.0;
    partial.scene = p2.clone();
    partial.scene_hash = scene_hash(&p2);
    let path = store.save(&partial).unwrap();
    assert!(path.to_string_lossy().ends_with(".incomplete.json"));
    assert!(store.load(&p2, "v1").is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Regression: a bed that cannot be made used to be settled again for each
/// of its runs (on a 161,280-disk bed, ten minutes per run, each failing
/// the same way); it is tried once and each run fails with its reason.
#[test]
fn a_bed_that_cannot_be_made_fails_its_runs_once_with_the_reason() {
    let dir = super::tmp("bed-fails");
    let store = RunStore::new(dir.join("runs"));
    let mut spec = small_scene();
    spec.bed.protocol.max_steps = 10; // far from settled
    let mut faster = spec.clone();
    faster.intruder.speed *= 2.0;
    let batch = experiment::Batch::new(&store)
        .with_cache(BedCache::new(dir.join("beds")))
        .with_threads(1);
    let out = batch.run(&[spec, faster], false, |_| {});
    for o in &out {
        let why = o.failure.as_deref().expect("the run fails");
        assert!(
            why.starts_with(
                "its bed could not be made (tried once for its 2 runs): bed not static"
            ),
            "{why}"
        );
        assert!(o.summary.is_none() && !o.reused && !o.skipped);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
