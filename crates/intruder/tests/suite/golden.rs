//! Bitwise reproducibility: the same scene and seed give the same F(t) at
//! 1, 2 and 8 threads and across runs, and its digest matches the one
//! committed here.
//!
//! The digest covers the bed (settled from its seed) and the impact, so any
//! change to the physics or the order of floating-point operations changes
//! it. Such a change must be deliberate: update [`GOLDEN`] in the same
//! commit and say why in its message. The digest is of IEEE-754 results on
//! x86-64 with the code's own arithmetic (sqrt is exact; the only libm call
//! on this path is `exp` in the settling drag), so another platform's libm
//! could legitimately differ.

use bed_prep::{BedSpec, settle};
use dem_core::{Dim2, Parallelism};
use intruder::{ImpactRecord, ImpactSpec, run_impact};

/// FNV-1a-64 of every sample's fields, bit for bit.
fn digest(rec: &ImpactRecord) -> u64 {
    let mut bytes = Vec::with_capacity(rec.samples.len() * 64);
    for s in &rec.samples {
        for x in [
            s.time,
            s.force,
            s.lateral_force[0],
            s.lateral_force[1],
            s.height,
            s.velocity,
            s.acceleration,
        ] {
            bytes.extend_from_slice(&x.to_bits().to_le_bytes());
        }
        bytes.extend_from_slice(&s.contacts.to_le_bytes());
    }
    bed_prep::fnv1a64(&bytes)
}

/// The committed digest of the scene below (see the module docs).
const GOLDEN: u64 = 0xa4dfbc1094221a38;

#[test]
fn force_history_is_bitwise_identical_at_1_2_and_8_threads() {
    // 300 paper-Fig.-3a disks in a 20 d wide periodic bed, D = 4 intruder
    // at v0/v_b = 0.1.
    let bed_spec = BedSpec {
        width: 20.0,
        ..BedSpec::paper_2d(300)
    };
    let mut spec = ImpactSpec::paper_fig3a(300, 0.1);
    spec.bed = bed_spec.clone();
    spec.intruder.diameter = 4.0;
    // The bed's own thread independence is tested in bed-prep; here it is
    // settled once and its result is part of the digest.
    let bed = settle::<Dim2>(&bed_spec, Parallelism::Threads(2), |_| {}).unwrap();
    let mut digests = Vec::new();
    for threads in [1, 2, 8, 2] {
        let par = Parallelism::Threads(threads);
        let rec = run_impact(&spec, &bed, par).unwrap();
        assert!(rec.peak.is_some() && rec.samples.len() > 100);
        digests.push((threads, digest(&rec)));
    }
    let first = digests[0].1;
    for (threads, d) in &digests {
        assert_eq!(*d, first, "{threads} threads: {d:016x} vs {first:016x}");
    }
    assert_eq!(
        first, GOLDEN,
        "digest {first:#018x} differs from the committed one {GOLDEN:#018x}"
    );
}

/// The committed digests of the active-region scenes below (2D, 3D): the
/// active region must give the same bits however its passes are organised.
const GOLDEN_ACTIVE: [u64; 2] = [0xad9d3138011ce344, 0xa2c0e89b19672fe9];

#[test]
fn active_region_impacts_are_bitwise_their_committed_digests() {
    // 2D: the scene above at v0/v_b = 0.3, ε = 1e-4 (a wide wake).
    let bed_spec = BedSpec {
        width: 20.0,
        ..BedSpec::paper_2d(300)
    };
    let mut spec = ImpactSpec::paper_fig3a(300, 0.3);
    spec.bed = bed_spec.clone();
    spec.intruder.diameter = 4.0;
    spec.intruder.speed = 0.3 * spec.vb();
    spec.active_region = Some(1e-4);
    let bed = settle::<Dim2>(&bed_spec, Parallelism::Threads(2), |_| {}).unwrap();
    // 3D: 800 frictional Hertzian spheres (spin, tangential springs, the
    // floor), D = 3 d at v0/v_b = 0.1, ε = 1e-3.
    let bed3_spec = BedSpec::paper_3d(800);
    let mut spec3 = ImpactSpec::paper_fig3a(800, 0.1);
    spec3.bed = bed3_spec.clone();
    spec3.intruder.diameter = 3.0;
    spec3.intruder.density = 4.0;
    spec3.intruder.lateral = vec![0.5, 0.5];
    spec3.intruder.speed = 0.1 * spec3.vb();
    spec3.active_region = Some(1e-3);
    let bed3 = settle::<dem_core::Dim3>(&bed3_spec, Parallelism::Threads(2), |_| {}).unwrap();
    let mut found = [0u64; 2];
    for threads in [1, 2] {
        let par = Parallelism::Threads(threads);
        let two = run_impact(&spec, &bed, par).unwrap();
        let three = run_impact::<dem_core::Dim3>(&spec3, &bed3, par).unwrap();
        for (k, rec) in [two, three].iter().enumerate() {
            assert!(rec.peak.is_some() && rec.samples.len() > 100);
            let moving = rec.moving_steps.expect("counted") as f64;
            assert!(moving < 0.9 * (rec.bodies * rec.samples.len()) as f64);
            let d = digest(rec);
            if threads == 1 {
                found[k] = d;
            }
            assert_eq!(d, found[k], "scene {k}, {threads} threads");
        }
    }
    assert_eq!(
        found, GOLDEN_ACTIVE,
        "digests {:#018x} {:#018x} differ from the committed ones",
        found[0], found[1]
    );
}
