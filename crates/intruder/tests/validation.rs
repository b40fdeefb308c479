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
    t.intruder.diameter = 1.0; // smaller than the 1.4 d grains
    assert_eq!(field(t), "intruder.diameter");
    let mut t = s.clone();
    t.intruder.density = f64::NAN;
    assert_eq!(field(t), "intruder.density");
    let mut t = s.clone();
    t.intruder.lateral = vec![1.5];
    assert_eq!(field(t), "intruder.lateral");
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
    t.intruder.diameter = 1.4; // as large as the big grains: indistinguishable
    assert_eq!(field(t), "intruder.diameter");
}
