//! The active region in an impact (`ImpactSpec::active_region`): on a
//! settled 300-disk bed, the early-stage peak agrees with the full run, the
//! run integrates fewer particle-steps, and a bad setting is refused.

use bed_prep::{BedSpec, settle};
use dem_core::{Dim2, Parallelism};
use intruder::{ImpactError, ImpactSpec, run_impact};

fn scene() -> ImpactSpec {
    let mut spec = ImpactSpec::paper_fig3a(300, 0.3);
    spec.bed = BedSpec {
        width: 20.0,
        ..BedSpec::paper_2d(300)
    };
    spec.intruder.diameter = 4.0;
    spec.intruder.speed = 0.3 * spec.vb();
    spec
}

#[test]
fn the_peak_agrees_with_the_full_run_at_a_fraction_of_the_particle_steps() {
    let par = Parallelism::Threads(2);
    let spec = scene();
    let bed = settle::<Dim2>(&spec.bed, par, |_| {}).expect("the bed settles");
    let full = run_impact::<Dim2>(&spec, &bed, par).unwrap();
    let mut a = spec.clone();
    a.active_region = Some(1e-4);
    let act = run_impact::<Dim2>(&a, &bed, par).unwrap();
    let (pf, pa) = (full.peak.unwrap(), act.peak.unwrap());
    // The bound: the bed's residual motion, frozen outside the region, and
    // the wake's two-step lag are the only differences; on the 3D beds of
    // `figures/ACTIVE.md` they move F_max by ≤ 2e-5 at ε = 1e-4. 1e-3 is
    // far above that and far below the position scatter (~10 %).
    let err = ((pa.f_max_raw - pf.f_max_raw) / pf.f_max_raw).abs();
    assert!(err < 1e-3, "F_max {} vs {}", pa.f_max_raw, pf.f_max_raw);
    let moving = act.moving_steps.expect("counted") as f64;
    let all = (act.bodies * act.samples.len()) as f64;
    assert!(moving < 0.9 * all, "moving {moving} of {all}");
    assert!(full.moving_steps.is_none());
}

#[test]
fn a_tolerance_outside_its_range_is_refused() {
    let bed = BedSpec::paper_2d(300);
    let mut spec = scene();
    spec.bed = bed;
    for bad in [0.0, -1e-3, 2.0, f64::NAN] {
        spec.active_region = Some(bad);
        match spec.validate() {
            Err(ImpactError::InvalidParameter { field, .. }) => assert_eq!(field, "active_region"),
            other => panic!("{bad}: {other:?}"),
        }
    }
}
