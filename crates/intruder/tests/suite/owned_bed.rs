//! `run_impact_owned` (the bed given by value, its grains and springs lent
//! to the run instead of copied) gives bitwise the record of `run_impact`,
//! on a frictional bed whose springs matter.

use bed_prep::{BedSpec, settle};
use contact_laws::LawSpec;
use dem_core::{Dim2, Parallelism, Space};
use intruder::{ImpactSpec, run_impact, run_impact_owned};

#[test]
fn an_owned_bed_gives_the_same_record() {
    let par = Parallelism::Threads(2);
    let mut spec = ImpactSpec::paper_fig3a(300, 0.3);
    let m = <Dim2 as Space>::ball_measure(1.0);
    spec.bed = BedSpec {
        width: 20.0,
        law: LawSpec::from_restitution::<Dim2>(785.0, 1.5, 0.5, 0.5, 1.0, 0.5 * m, 1.0)
            .expect("valid constants"),
        ..BedSpec::paper_2d(300)
    };
    spec.intruder.diameter = 4.0;
    spec.intruder.speed = 0.3 * spec.vb();
    let bed = settle::<Dim2>(&spec.bed, par, |_| {}).expect("the bed settles");
    assert!(
        !bed.history.pairs.is_empty(),
        "a frictional bed keeps its springs"
    );
    let borrowed = run_impact::<Dim2>(&spec, &bed, par).unwrap();
    let owned = run_impact_owned::<Dim2>(&spec, bed, par).unwrap();
    let (a, b) = (borrowed.peak.unwrap(), owned.peak.unwrap());
    assert_eq!(a.f_max_raw.to_bits(), b.f_max_raw.to_bits());
    assert_eq!(a.t_max_raw.to_bits(), b.t_max_raw.to_bits());
    assert_eq!(borrowed.samples.len(), owned.samples.len());
    for (x, y) in borrowed.samples.iter().zip(&owned.samples) {
        assert_eq!(x.force.to_bits(), y.force.to_bits());
    }
}
