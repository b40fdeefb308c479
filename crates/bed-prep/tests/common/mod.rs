//! Helpers shared by the bed tests.

use bed_prep::{Bed, BedMetrics, BedSpec};
use dem_core::Space;

/// The bed meets every threshold of its spec's static criterion.
pub fn check_static(bed_metrics: &BedMetrics, spec: &BedSpec) {
    let p = &spec.protocol;
    assert!(
        bed_metrics.kinetic_per_grain < p.kinetic_threshold,
        "KE {}",
        bed_metrics.kinetic_per_grain
    );
    assert!(
        bed_metrics.load_bearing_max_speed < p.speed_threshold,
        "load-bearing v {}",
        bed_metrics.load_bearing_max_speed
    );
    assert!(
        bed_metrics.rattler_max_speed < p.rattler_speed_threshold,
        "rattler v {}",
        bed_metrics.rattler_max_speed
    );
    // The overall maximum is the larger of the two groups' maxima.
    assert_eq!(
        bed_metrics.max_speed,
        bed_metrics
            .load_bearing_max_speed
            .max(bed_metrics.rattler_max_speed)
    );
    assert!(
        bed_metrics.force_residual < p.force_threshold,
        "residual {}",
        bed_metrics.force_residual
    );
}

/// Every grain's position, velocity, radius and mass, by id, as bits.
pub fn grain_bits<S: Space>(b: &Bed<S>) -> Vec<u64> {
    let p = &b.particles;
    let mut out = Vec::new();
    for id in 0..p.len() as u32 {
        let i = p.index_of(id).unwrap();
        for k in 0..S::DIM {
            out.push(S::component(&p.positions()[i], k).to_bits());
            out.push(S::component(&p.velocities()[i], k).to_bits());
        }
        out.push(p.radii()[i].to_bits());
        out.push(p.masses()[i].to_bits());
    }
    out
}
