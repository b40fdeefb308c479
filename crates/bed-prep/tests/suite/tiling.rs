//! Tiled beds (`protocol.tile`): copies of a settled periodic bed side by
//! side. By periodicity every copied grain keeps its neighbours, so the
//! tiled bed must have its parent's packing fraction and coordination and
//! pass the same static criterion; its grains are the parent's, shifted by
//! whole copy widths.

use crate::common;

use bed_prep::{Bed, BedCache, BedSpec, Sides, settle, tile};
use common::check_static;
use dem_core::{Dim2, Dim3, Parallelism, Space};

/// The tiled bed against its parent: same structure numbers, and every
/// copied grain within `moved` of its parent grain shifted by whole copy
/// widths (the verification runs a few hundred steps of a static bed).
fn compare<S: Space>(parent: &Bed<S>, tiled: &Bed<S>, copies: usize, moved: f64) {
    let (p, t) = (&parent.metrics, &tiled.metrics);
    eprintln!(
        "parent: φ {:.5} Z {:.4} steps {}; tiled: φ {:.5} Z {:.4} steps {}",
        p.packing_fraction, p.coordination, p.steps, t.packing_fraction, t.coordination, t.steps
    );
    assert_eq!(tiled.particles.len(), copies * parent.particles.len());
    // Same grains in a box `copies` times larger: φ is the parent's up to
    // the metric's sampling (a lattice of points over the measured region,
    // which falls differently on a wider box: ~1e-3 here); contacts are
    // the parent's, so Z can change only if a contact at the threshold
    // opens or closes while verifying or relaxing. A frictional copy loses
    // its tangential history and relaxes (module docs): that may re-form a
    // few contacts, but must not rebuild the packing — Z within 1 %.
    assert!((t.packing_fraction - p.packing_fraction).abs() < 2e-3, "φ");
    assert!(
        (t.coordination - p.coordination).abs() < 0.01 * p.coordination,
        "Z"
    );
    assert!(
        t.steps > p.steps,
        "the metrics count the parent's steps too"
    );
    let w = parent.spec.horizontal();
    let n = parent.particles.len();
    for copy in 0..copies {
        let shift = [
            (copy % tiled.spec.protocol.tile as usize) as f64 * w[0],
            (copy / tiled.spec.protocol.tile as usize) as f64 * w.get(1).copied().unwrap_or(0.0),
        ];
        for g in 0..n {
            // Copy `copy` of the parent's grain of id g has id copy·n + g
            // (the engine keeps ids, not storage order).
            let a = parent.particles.positions()[parent.particles.index_of(g as u32).unwrap()];
            let at = tiled.particles.index_of((copy * n + g) as u32).unwrap();
            let b = tiled.particles.positions()[at];
            for k in 0..S::DIM {
                let want = S::component(&a, k) + if k + 1 < S::DIM { shift[k] } else { 0.0 };
                let got = S::component(&b, k);
                // Compare modulo the box for a grain that crossed a side.
                let l = if k + 1 < S::DIM {
                    tiled.spec.horizontal()[k]
                } else {
                    f64::INFINITY
                };
                let mut diff = (got - want).abs();
                if l.is_finite() {
                    diff = diff.min(l - diff);
                }
                assert!(
                    diff < moved,
                    "copy {copy} grain {g} axis {k}: {got} vs {want}"
                );
            }
        }
    }
}

#[test]
fn a_tiled_2d_bed_is_its_parent_repeated_and_static() {
    let spec = BedSpec {
        seed: 5,
        protocol: bed_prep::Protocol {
            tile: 3,
            ..Default::default()
        },
        ..BedSpec::paper_2d(360)
    };
    spec.validate().unwrap();
    let parent_spec = tile::parent_spec(&spec).unwrap();
    assert_eq!(parent_spec.grains, 120);
    let parent: Bed<Dim2> = settle(&parent_spec, Parallelism::Threads(2), |_| {}).unwrap();
    let tiled: Bed<Dim2> = settle(&spec, Parallelism::Threads(2), |_| {}).unwrap();
    check_static(&tiled.metrics, &spec);
    compare(&parent, &tiled, 3, 1e-3);
    // Thread count changes nothing.
    let one: Bed<Dim2> = settle(&spec, Parallelism::Threads(1), |_| {}).unwrap();
    assert_eq!(one.to_bytes().unwrap(), tiled.to_bytes().unwrap());
    // Nor does where the parent came from: just settled, or read back from
    // the cache (another storage order).
    let dir = std::env::temp_dir().join(format!("granimpact-tiling2d-{}", std::process::id()));
    let cache = BedCache::new(&dir);
    let (first, _) = cache
        .get_or_make::<Dim2>(&spec, Parallelism::Threads(2), |_| {})
        .unwrap();
    std::fs::remove_file(cache.path(&spec)).unwrap();
    let (second, _) = cache
        .get_or_make::<Dim2>(&spec, Parallelism::Threads(2), |_| {})
        .unwrap();
    assert_eq!(first.to_bytes().unwrap(), tiled.to_bytes().unwrap());
    assert_eq!(second.to_bytes().unwrap(), tiled.to_bytes().unwrap());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_tiled_3d_frictional_bed_is_its_parent_repeated_and_static() {
    let spec = BedSpec {
        seed: 2,
        width: 12.0,
        depth: 12.0,
        protocol: bed_prep::Protocol {
            tile: 2,
            ..Default::default()
        },
        ..BedSpec::paper_3d(1_000)
    };
    // Through the cache: the parent is cached beside the tiled bed.
    let dir = std::env::temp_dir().join(format!("granimpact-tiling-{}", std::process::id()));
    let cache = BedCache::new(&dir);
    let (tiled, origin) = cache
        .get_or_make::<Dim3>(&spec, Parallelism::Threads(2), |_| {})
        .unwrap();
    assert!(!origin.cached());
    let parent_spec = tile::parent_spec(&spec).unwrap();
    let parent = cache
        .get::<Dim3>(&parent_spec)
        .unwrap()
        .expect("parent cached");
    check_static(&tiled.metrics, &spec);
    compare(&parent, &tiled, 4, 1e-3);
    assert!(cache.get::<Dim3>(&spec).unwrap().is_some());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn tiling_is_refused_where_it_cannot_be_seamless() {
    let mut walls = BedSpec::paper_2d(200);
    walls.sides = Sides::Walls;
    walls.protocol.tile = 2;
    let e = walls.validate().unwrap_err().to_string();
    assert!(e.contains("protocol.tile") && e.contains("periodic"), "{e}");

    let mut odd = BedSpec::paper_3d(1_001);
    odd.protocol.tile = 2;
    let e = odd.validate().unwrap_err().to_string();
    assert!(e.contains("protocol.tile") && e.contains("divide"), "{e}");

    let mut zero = BedSpec::paper_2d(200);
    zero.protocol.tile = 0;
    assert!(
        zero.validate()
            .unwrap_err()
            .to_string()
            .contains("protocol.tile")
    );

    // The default (no tiling) leaves the cache key as it was: the field is
    // not written when it is 1.
    let json = serde_json::to_string(&BedSpec::paper_2d(200)).unwrap();
    assert!(!json.contains("tile"));
}
