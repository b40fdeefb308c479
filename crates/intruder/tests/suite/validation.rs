//! Scene validation names the field and its range.

use intruder::{ImpactError, ImpactSpec};

fn field(spec: ImpactSpec) -> String {
    match spec.validate() {
        Err(ImpactError::InvalidParameter { field, .. }) => field.to_string(),
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_scenes_name_the_field() {
    let s = ImpactSpec::paper_fig3a(1000, 0.1);
    s.validate().unwrap();
    let mut t = s.clone();
    t.intruder.speed = 0.0;
    assert_eq!(field(t), "intruder.speed");
    let mut t = s.clone();
    t.intruder.diameter = -1.0;
    assert_eq!(field(t), "intruder.diameter");
    // An intruder smaller than the grains is fine: it is the intruder by
    // kind, not by size.
    let mut t = s.clone();
    t.intruder.diameter = 1.0;
    t.validate().unwrap();
    let mut t = s.clone();
    t.intruder.density = f64::NAN;
    assert_eq!(field(t), "intruder.density");
    let mut t = s.clone();
    t.intruder.lateral = vec![1.5];
    assert_eq!(field(t), "intruder.lateral");
    // One entry per horizontal axis: a 2D scene with three is refused, not
    // read as its first; absent means the centre.
    let mut t = s.clone();
    t.intruder.lateral = vec![0.5, 0.5, 0.5];
    assert_eq!(field(t), "intruder.lateral");
    let mut t = s.clone();
    t.intruder.lateral = vec![0.5, 0.5];
    assert_eq!(field(t), "intruder.lateral");
    let mut t = s.clone();
    t.intruder.lateral = vec![];
    t.validate().unwrap();
    assert_eq!(
        s.intruder.lateral,
        vec![0.5],
        "the 2D default has one entry"
    );
    let mut t = s.clone();
    t.intruder.gap = -0.1;
    assert_eq!(field(t), "intruder.gap");
    let mut t = s.clone();
    t.dt_fraction = 0.5;
    assert_eq!(field(t), "dt_fraction");
    let mut t = s.clone();
    t.max_overlap = 0.0;
    assert_eq!(field(t), "max_overlap");
    let mut t = s.clone();
    t.skin = 2.5;
    assert_eq!(field(t), "skin");
    let mut t = s.clone();
    t.skin = f64::NAN;
    assert_eq!(field(t), "skin");
    let mut t = s.clone();
    t.stop.relax_fraction = 1.0;
    assert_eq!(field(t), "stop.relax_fraction");
    let mut t = s.clone();
    t.stop.cap_factor = -1.0;
    assert_eq!(field(t), "stop.cap_factor");
    let mut t = s.clone();
    t.intruder.law = Some(contact_laws::LawSpec {
        modulus: -1.0,
        ..s.bed.law
    });
    assert_eq!(field(t), "intruder.law.modulus");
    let mut t = s.clone();
    t.intruder.law = Some(contact_laws::LawSpec {
        alpha: 1.5,
        ..s.bed.law
    });
    assert_eq!(field(t), "intruder.law.alpha");
    let mut t = s.clone();
    t.intruder.law = Some(s.bed.law);
    t.intruder.diameter = 1.4; // as large as the big grains: still the intruder
    t.validate().unwrap();
    // One law type per scene: the damping and tangential forms must match.
    let mut t = s.clone();
    t.intruder.law = Some(contact_laws::LawSpec::with_restitution(785.0, 1.0, 0.5));
    assert_eq!(field(t), "intruder.law.damping");
    let mut t = s.clone();
    t.intruder.law = Some(contact_laws::LawSpec {
        restitution: Some(0.5),
        ..s.bed.law
    });
    assert_eq!(field(t), "intruder.law.restitution");
    // Mindlin friction is a 3D law.
    let mut t = s.clone();
    t.bed.law = contact_laws::LawSpec {
        alpha: 1.5,
        ..contact_laws::LawSpec::hertz_mindlin(785.0, 0.5, 0.5, 0.3)
    };
    assert_eq!(field(t), "bed.law.tangential");
}

#[test]
fn the_scene_the_bed_and_the_space_must_agree() {
    // Regression: `run_impact::<Dim3>` on a 2D scene panicked in
    // `launch_position`; a scene whose box is not the bed's placed the
    // intruder off the bed. Both are refused with the field named.
    use dem_core::{Dim2, Dim3, Parallelism};
    let par = Parallelism::Threads(1);
    let mut spec = ImpactSpec::paper_fig3a(60, 0.1);
    spec.bed.width = 8.0;
    spec.intruder.diameter = 2.0;
    let bed2 = bed_prep::settle::<Dim2>(&spec.bed, par, |_| {}).unwrap();
    let mut spec3 = ImpactSpec {
        bed: bed_prep::BedSpec::paper_3d(30),
        ..spec.clone()
    };
    spec3.intruder.lateral = vec![0.5, 0.5];
    let bed3 = bed_prep::settle::<Dim3>(&spec3.bed, par, |_| {}).unwrap();
    let field_of = |r: Result<intruder::ImpactRecord, ImpactError>| match r {
        Err(ImpactError::InvalidParameter { field, .. }) => field,
        other => panic!("{:?}", other.map(|r| r.stop)),
    };
    assert_eq!(
        field_of(intruder::run_impact::<Dim3>(&spec, &bed3, par)),
        "bed.dimension"
    );
    assert_eq!(
        field_of(intruder::run_impact::<Dim2>(&spec3, &bed2, par)),
        "bed.dimension"
    );
    let mut wider = spec.clone();
    wider.bed.width = 10.0;
    assert_eq!(
        field_of(intruder::run_impact::<Dim2>(&wider, &bed2, par)),
        "bed.width"
    );
    // The matching pair runs.
    intruder::run_impact::<Dim2>(&spec, &bed2, par).unwrap();
}
