//! Small beds: the static criterion, the metrics, and determinism.
//!
//! Ranges are physical, not fitted to these runs: 2D bidisperse
//! frictionless disks jam at φ ≈ 0.84 (random close packing), with
//! coordination Z ≈ 4 (isostatic, 2D) for load-bearing grains; 3D
//! frictionless spheres jam near φ ≈ 0.64 with Z ≈ 6, frictional ones
//! (μ = 0.5) looser, φ ≈ 0.58–0.63 with Z between 4 and 6. Small beds
//! have boundary layers, so the bands are a few percent wide.

use crate::common;

use bed_prep::{Bed, BedSpec, Sides, settle};
use common::check_static;
use contact_laws::LawSpec;
use dem_core::{Dim2, Dim3, Parallelism};

#[test]
fn frictionless_2d_bed_is_static_dense_and_hydrostatic() {
    let spec = BedSpec {
        seed: 3,
        ..BedSpec::paper_2d(300)
    };
    let mut reports = Vec::new();
    let bed: Bed<Dim2> = settle(&spec, Parallelism::Threads(2), |p| reports.push(*p)).unwrap();
    let m = &bed.metrics;
    eprintln!("{m:#?}");
    check_static(m, &spec);
    // Progress says where the motion is: early on the column falls, every
    // grain far faster than the speed threshold except those of the bottom
    // row that the floor has stopped (one row of ~14 in this 300-grain,
    // 20 d wide lattice: 5 %); the fastest grain is never above the highest
    // one, nor below the floor.
    assert!(reports.len() > 3);
    assert_eq!(reports[0].phase, bed_prep::Phase::Fall);
    assert!(reports[0].moving_fraction > 0.9, "{:?}", reports[0]);
    for r in &reports {
        assert!((0.0..=1.0).contains(&r.moving_fraction), "{r:?}");
        assert!(
            r.fastest_height >= 0.0 && r.fastest_height <= r.top_height,
            "{r:?}"
        );
        // Bidisperse disks touch at most about 7 others (a small disk among
        // large ones fewer); more would mean a miscount.
        assert!(r.fastest_contacts <= 8, "{r:?}");
        // The fastest grain is a rattler or a load-bearing one, so one of
        // the two groups' maxima is the overall maximum; the rattlers are
        // some of the 300 grains.
        assert_eq!(
            r.max_speed,
            r.load_bearing_speed.max(r.rattler_speed),
            "{r:?}"
        );
        assert!(r.rattlers <= 300, "{r:?}");
    }
    assert!(
        (0.80..0.88).contains(&m.packing_fraction),
        "φ = {}",
        m.packing_fraction
    );
    assert!(
        (3.5..4.6).contains(&m.coordination),
        "Z = {}",
        m.coordination
    );
    assert!(m.max_overlap < 0.02, "max overlap {}", m.max_overlap);
    assert!(m.roughness < 1.0, "roughness {}", m.roughness);
    // Periodic sides: nothing but contacts holds the grains up, so the
    // pressure through each plane equals the weight above it, up to the
    // force-balance residual (< 1e-3).
    assert!(!m.stress_profile.is_empty());
    for s in &m.stress_profile {
        assert!(
            (s.contact_pressure / s.weight_pressure - 1.0).abs() < 2e-3,
            "{s:?}"
        );
    }
    // And the weight pressure is the hydrostatic ρ_b g depth with the bulk
    // packing fraction: within the boundary layers' effect (10 %).
    let deep = m.stress_profile[0];
    let hydro = m.packing_fraction * spec.density * spec.gravity * deep.depth;
    assert!(
        (deep.weight_pressure / hydro - 1.0).abs() < 0.1,
        "{} vs {hydro}",
        deep.weight_pressure
    );
}

#[test]
fn frictional_2d_bed_with_walls_shows_janssen_screening() {
    // μ = 0.5 grains between side walls of the same law: the walls carry
    // part of the weight by friction, so the contact pressure at depth falls
    // below the weight above (Janssen), and friction packs looser.
    let base = BedSpec::paper_2d(300);
    let law = LawSpec {
        mu: 0.5,
        ..base.law
    };
    let spec = BedSpec {
        law,
        sides: Sides::Walls,
        width: 14.0,
        seed: 5,
        ..base
    };
    let bed: Bed<Dim2> = settle(&spec, Parallelism::Threads(2), |_| {}).unwrap();
    let m = &bed.metrics;
    eprintln!("{m:#?}");
    check_static(m, &spec);
    assert!(
        (0.74..0.86).contains(&m.packing_fraction),
        "φ = {}",
        m.packing_fraction
    );
    let deep = m.stress_profile[0];
    assert!(
        deep.contact_pressure < 0.99 * deep.weight_pressure,
        "{deep:?}"
    );
    assert!(
        deep.contact_pressure > 0.3 * deep.weight_pressure,
        "{deep:?}"
    );
}

#[test]
fn frictional_3d_bed_is_static_with_a_sensible_packing() {
    let spec = BedSpec {
        seed: 2,
        width: 8.0,
        depth: 8.0,
        ..BedSpec::paper_3d(500)
    };
    let bed: Bed<Dim3> = settle(&spec, Parallelism::Threads(2), |_| {}).unwrap();
    let m = &bed.metrics;
    eprintln!("{m:#?}");
    check_static(m, &spec);
    assert!(
        (0.55..0.65).contains(&m.packing_fraction),
        "φ = {}",
        m.packing_fraction
    );
    assert!(
        (4.0..6.5).contains(&m.coordination),
        "Z = {}",
        m.coordination
    );
}

#[test]
fn beds_are_bitwise_identical_at_one_and_two_threads() {
    let spec = BedSpec {
        seed: 9,
        ..BedSpec::paper_2d(120)
    };
    let one: Bed<Dim2> = settle(&spec, Parallelism::Threads(1), |_| {}).unwrap();
    let two: Bed<Dim2> = settle(&spec, Parallelism::Threads(2), |_| {}).unwrap();
    assert_eq!(one.to_bytes().unwrap(), two.to_bytes().unwrap());
    let other: Bed<Dim2> = settle(
        &BedSpec { seed: 10, ..spec },
        Parallelism::Threads(2),
        |_| {},
    )
    .unwrap();
    assert_ne!(
        one.to_bytes().unwrap(),
        other.to_bytes().unwrap(),
        "the seed must matter"
    );
}

#[test]
fn random_placement_settles_too() {
    let spec = BedSpec {
        seed: 4,
        placement: bed_prep::Placement::Random,
        ..BedSpec::paper_2d(200)
    };
    let bed: Bed<Dim2> = settle(&spec, Parallelism::Threads(2), |_| {}).unwrap();
    check_static(&bed.metrics, &spec);
    assert_eq!(bed.particles.len(), 200);
}

#[test]
fn a_frictionless_prepared_bed_is_static_under_friction_and_denser() {
    // Protocol::prepare = frictionless: settled with μ = 0, then the μ = 0.5
    // law switched on and verified. It must meet the same static criterion
    // under friction, and be the denser, more coordinated packing that
    // frictionless settling makes (the physics of the bands above).
    let direct = BedSpec {
        seed: 2,
        width: 8.0,
        depth: 8.0,
        ..BedSpec::paper_3d(500)
    };
    let derived = BedSpec {
        protocol: bed_prep::Protocol {
            prepare: bed_prep::Preparation::Frictionless,
            ..direct.protocol.clone()
        },
        ..direct.clone()
    };
    assert_ne!(bed_prep::cache_key(&direct), bed_prep::cache_key(&derived));
    let a: Bed<Dim3> = settle(&direct, Parallelism::Threads(2), |_| {}).unwrap();
    let b: Bed<Dim3> = settle(&derived, Parallelism::Threads(2), |_| {}).unwrap();
    check_static(&b.metrics, &derived);
    assert_eq!(b.spec.law.mu, 0.5, "the bed carries the frictional law");
    eprintln!(
        "direct: φ {:.4} Z {:.3} in {} steps; frictionless-prepared: φ {:.4} Z {:.3} in {} steps",
        a.metrics.packing_fraction,
        a.metrics.coordination,
        a.metrics.steps,
        b.metrics.packing_fraction,
        b.metrics.coordination,
        b.metrics.steps
    );
    assert!(b.metrics.packing_fraction > a.metrics.packing_fraction);
    assert!(b.metrics.coordination > a.metrics.coordination);
}

#[test]
fn the_verify_phase_needs_its_consecutive_checks() {
    let mut spec = BedSpec::paper_2d(100);
    spec.protocol.verify_checks = 0;
    assert!(
        spec.validate()
            .unwrap_err()
            .to_string()
            .contains("protocol.verify_checks")
    );
}

#[test]
fn a_ramped_bed_is_held_under_drag_until_static() {
    // Settled under a fifth of its gravity, then ramped: the ramp
    // compresses the column, which then rings in its slowest mode, a
    // velocity ∝ height that the contact dashpots damp only through the
    // small relative velocity of neighbours. The drag must stay on until
    // that has died, so the release starts from a static bed.
    let spec = BedSpec {
        width: 8.0,
        protocol: bed_prep::Protocol {
            prep_gravity: Some(0.02),
            ramp_time: 2.0,
            ..bed_prep::Protocol::default()
        },
        ..BedSpec::paper_2d(400)
    };
    let mut reports = Vec::new();
    let bed: Bed<Dim2> = settle(&spec, Parallelism::Threads(1), |p| reports.push(*p)).unwrap();
    use bed_prep::Phase;
    let last_ramp = reports
        .iter()
        .rposition(|r| r.phase == Phase::Ramp)
        .expect("a report from the ramp");
    // The column still moves when the ramp ends (kinetic energy far above
    // the 1e-8 threshold), and the next reports are the drag's hold, not
    // the release.
    assert!(reports[last_ramp].kinetic > 1e3 * spec.protocol.kinetic_threshold);
    let after = &reports[last_ramp + 1..];
    assert!(
        after.first().is_some_and(|r| r.phase == Phase::Damp),
        "{:?}",
        after.first()
    );
    check_static(&bed.metrics, &spec);
}
