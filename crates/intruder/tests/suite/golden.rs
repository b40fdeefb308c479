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
