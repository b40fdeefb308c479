//! A preparation stopped anywhere and resumed from its last checkpoint
//! gives the bed an uninterrupted one gives, bit for bit, in every stage of
//! the protocol: the fall, the damping, the gravity ramp, the release, the
//! verification, a tiled bed's check and a frictionless preparation's
//! frictional check.

use std::path::PathBuf;

use crate::common::grain_bits;

use bed_prep::{
    Bed, BedError, BedSpec, Checkpoints, Phase, Preparation, Protocol, settle, settle_resumable,
};
use dem_core::{Dim2, Parallelism, Space};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bed-resume-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The grains ([`grain_bits`]), springs and metrics, as bits.
fn bits<S: Space>(bed: &Bed<S>) -> Vec<u64> {
    let mut out = grain_bits(bed);
    out.extend(bed.history.values.iter().map(|v| v.to_bits()));
    out.extend(
        bed.history
            .pairs
            .iter()
            .flat_map(|[a, b]| [*a as u64, *b as u64]),
    );
    let m = &bed.metrics;
    out.extend([
        m.steps,
        m.packing_fraction.to_bits(),
        m.coordination.to_bits(),
    ]);
    out
}

/// Stops the preparation of `spec` after `at` steps (a checkpoint written,
/// [`BedError::Stopped`]), then resumes it: the bed must be the
/// uninterrupted one's, the resumed call must say it resumed, and no
/// checkpoint may be left. Returns the phases the stops fell in.
fn stop_and_resume(spec: &BedSpec, name: &str) -> Vec<Phase> {
    let one = Parallelism::Threads(1);
    let plain: Bed<Dim2> = settle(spec, one, |_| {}).unwrap();
    let expected = bits(&plain);
    let total = plain.metrics.steps;
    // Early, in the middle, and ever closer to the end, where the short
    // stages are (the release, the verification, a tiled bed's check).
    let mut stops: Vec<u64> = [
        1000,
        total / 6,
        total / 3,
        total / 2,
        2 * total / 3,
        total - 2000,
        total - 600,
        total - 150,
    ]
    .into_iter()
    .filter(|&s| s > 0 && s < total)
    .map(|s| s / 50 * 50)
    .collect();
    stops.dedup();
    let dir = scratch(name);
    let every = Checkpoints::new(&dir, "test").every_steps(1000);
    let mut phases = Vec::new();
    for at in stops {
        match settle_resumable::<Dim2>(spec, one, |_| {}, &every.clone().stop_after(at)) {
            Err(BedError::Stopped { phase, .. }) => phases.push(phase),
            other => panic!("{name}: not stopped at {at}: {:?}", other.map(|_| ())),
        }
        let mut resumed_from = None;
        let bed = settle_resumable::<Dim2>(
            spec,
            Parallelism::Threads(2),
            |p| resumed_from = resumed_from.or(p.resumed_from),
            &every,
        )
        .unwrap();
        assert!(
            bits(&bed) == expected,
            "{name}: stopped at {at}, resumed to another bed"
        );
        let left = std::fs::read_dir(&dir).map_or(0, |d| {
            d.filter_map(|e| e.ok())
                .filter(|e| e.file_name().to_string_lossy().ends_with(".resume"))
                .count()
        });
        assert_eq!(left, 0, "{name}: checkpoints left after the bed was made");
        // (A stop in a tiled bed's check resumes a finished parent: the
        // check's own run may then report nothing before it ends.)
        assert!(
            resumed_from.is_some() || at > total - 2000,
            "{name}: stopped at {at}, not resumed"
        );
    }
    eprintln!("{name}: {total} steps; stops fell in {phases:?}");
    let _ = std::fs::remove_dir_all(&dir);
    phases
}

fn small() -> BedSpec {
    BedSpec {
        width: 8.0,
        ..BedSpec::paper_2d(60)
    }
}

#[test]
fn a_stopped_preparation_resumes_to_the_same_bed() {
    // Settled under a fifth of the gravity, then ramped: every stage.
    let ramped = BedSpec {
        protocol: Protocol {
            prep_gravity: Some(0.02),
            ramp_time: 10.0,
            ..Protocol::default()
        },
        ..small()
    };
    let phases = stop_and_resume(&ramped, "ramped");
    for p in [Phase::Fall, Phase::Damp, Phase::Ramp] {
        assert!(
            phases.contains(&p),
            "no stop in the {p:?} phase: {phases:?}"
        );
    }
    assert!(
        phases.contains(&Phase::Release) || phases.contains(&Phase::Verify),
        "no stop in the last stages: {phases:?}"
    );
    // Stopped twice, then finished: the same bed.
    let dir = scratch("twice");
    let every = Checkpoints::new(&dir, "test").every_steps(1000);
    let one = Parallelism::Threads(1);
    for at in [3000, 5000] {
        let r = settle_resumable::<Dim2>(&ramped, one, |_| {}, &every.clone().stop_after(at));
        assert!(matches!(r, Err(BedError::Stopped { .. })));
    }
    let bed = settle_resumable::<Dim2>(&ramped, one, |_| {}, &every).unwrap();
    let plain: Bed<Dim2> = settle(&ramped, one, |_| {}).unwrap();
    assert!(bits(&bed) == bits(&plain), "stopped twice");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_stopped_tiled_or_frictional_preparation_resumes_to_the_same_bed() {
    let tiled = BedSpec {
        grains: 120,
        width: 16.0,
        protocol: Protocol {
            tile: 2,
            ..Protocol::default()
        },
        ..small()
    };
    let phases = stop_and_resume(&tiled, "tiled");
    assert!(
        phases.contains(&Phase::Verify),
        "no stop in the check: {phases:?}"
    );
    let mut rough = small();
    rough.law.mu = 0.5;
    rough.protocol.prepare = Preparation::Frictionless;
    stop_and_resume(&rough, "rough");
}

#[test]
fn a_checkpoint_of_another_tag_is_not_resumed_and_a_damaged_one_is_named() {
    let spec = small();
    let one = Parallelism::Threads(1);
    let dir = scratch("tags");
    let every = Checkpoints::new(&dir, "old engine").every_steps(1000);
    let stopped = settle_resumable::<Dim2>(&spec, one, |_| {}, &every.clone().stop_after(4000));
    assert!(matches!(stopped, Err(BedError::Stopped { .. })));
    let path = every.path(&spec);
    assert!(path.exists(), "a checkpoint was written before the stop");
    // Another tag: started over (no resume), the same bed.
    let other = Checkpoints::new(&dir, "new engine").every_steps(1000);
    let mut resumed = false;
    let bed = settle_resumable::<Dim2>(&spec, one, |p| resumed |= p.resumed_from.is_some(), &other)
        .unwrap();
    assert!(!resumed, "a checkpoint of another tag was resumed");
    let plain: Bed<Dim2> = settle(&spec, one, |_| {}).unwrap();
    assert!(bits(&bed) == bits(&plain));
    // The same tag, damaged: an error naming the file.
    let stopped = settle_resumable::<Dim2>(&spec, one, |_| {}, &every.clone().stop_after(4000));
    assert!(matches!(stopped, Err(BedError::Stopped { .. })));
    let mut bytes = std::fs::read(&path).unwrap();
    let last = bytes.len() - 20;
    bytes[last] ^= 0xff;
    std::fs::write(&path, &bytes).unwrap();
    let e = settle_resumable::<Dim2>(&spec, one, |_| {}, &every)
        .unwrap_err()
        .to_string();
    assert!(e.contains(".resume") && e.contains("checksum"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
