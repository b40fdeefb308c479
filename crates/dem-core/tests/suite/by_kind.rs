//! One law per pair of body kinds ([`PairTable`]): a grain bouncing off the
//! intruder must follow the intruder law's closed form, two grains the grain
//! law's — and the kind decides, not the size: an intruder no bigger than a
//! grain is still the intruder, and a big grain is still a grain.

use std::f64::consts::PI;
use std::ops::ControlFlow;

use contact_laws::{Contact, Frictionless, Hookean, Kind, PairTable, Undamped};
use dem_core::{Config, ContactLaw, Dim2, Domain, Parallelism, Particles, Simulation, Space};

/// Head-on, undamped collision of bodies of radii `r`, masses `m` at relative
/// speed `v0`; returns the contact time (end interpolated at δ = 0).
fn contact_time<L: ContactLaw<Dim2>>(
    law: L,
    r: [f64; 2],
    m: [f64; 2],
    kinds: [Kind; 2],
    v0: f64,
    dt: f64,
) -> f64 {
    let mut p = Particles::<Dim2>::new();
    let e0 = <Dim2 as Space>::from_fn(|k| if k == 0 { 1.0 } else { 0.0 });
    let total = m[0] + m[1];
    p.push_kind(
        <Dim2 as Space>::zero(),
        e0 * (v0 * m[1] / total),
        r[0],
        m[0],
        kinds[0],
    )
    .unwrap();
    p.push_kind(
        e0 * (r[0] + r[1]),
        e0 * (-v0 * m[0] / total),
        r[1],
        m[1],
        kinds[1],
    )
    .unwrap();
    let cfg = Config::<Dim2>::new(dt)
        .with_skin(0.2 * r[0])
        .with_parallelism(Parallelism::Sequential);
    let mut sim = Simulation::new(p, law, Domain::open(), cfg).unwrap();
    let mut last = (0.0, 0.0);
    let mut end = None;
    sim.run(1_000_000, |s| {
        let x = s.particles().positions();
        let d = r[0] + r[1] - (x[0] - x[1]).norm();
        if d > 0.0 {
            last = (s.time(), d);
            ControlFlow::Continue(())
        } else {
            let (t1, d1) = last;
            end = Some(t1 + (s.time() - t1) * d1 / (d1 - d));
            ControlFlow::Break(())
        }
    })
    .unwrap();
    end.unwrap()
}

type Law = PairTable<Contact<Hookean, Undamped, Frictionless>, 2>;

fn soft_grains_stiff_intruder() -> Law {
    let soft = Contact::new(Hookean::new(785.0).unwrap(), Undamped, Frictionless);
    let stiff = Contact::new(Hookean::new(7850.0).unwrap(), Undamped, Frictionless);
    PairTable::uniform(soft)
        .with(Kind::GRAIN, Kind::INTRUDER, stiff)
        .unwrap()
        .with(Kind::INTRUDER, Kind::INTRUDER, stiff)
        .unwrap()
}

const GRAINS: [Kind; 2] = [Kind::GRAIN, Kind::GRAIN];
const WITH_INTRUDER: [Kind; 2] = [Kind::GRAIN, Kind::INTRUDER];

#[test]
fn intruder_contacts_use_the_intruder_law() {
    let law = soft_grains_stiff_intruder();
    let (r, m) = (0.5, PI * 0.25);
    let (big_r, big_m) = (3.5, 4.0 * PI * 3.5 * 3.5);
    // Grain on the large disk: t_c = π sqrt(m_eff/K_large). Velocity Verlet
    // at dt = t_c/50 has a phase error ≈ (ω dt)²/24 ≈ 2e-4: 0.5 % is ample,
    // and the grain law would be off by sqrt(10) ≈ 3.2×.
    let m_eff = m * big_m / (m + big_m);
    let t_large = PI * (m_eff / 7850.0).sqrt();
    let t = contact_time(
        law,
        [r, big_r],
        [m, big_m],
        WITH_INTRUDER,
        0.1,
        t_large / 50.0,
    );
    assert!((t / t_large - 1.0).abs() < 5e-3, "{t} vs {t_large}");
    // Two grains: the grain law.
    let t_grain = PI * (0.5 * m / 785.0).sqrt();
    let t = contact_time(law, [r, r], [m, m], GRAINS, 0.1, t_grain / 50.0);
    assert!((t / t_grain - 1.0).abs() < 5e-3, "{t} vs {t_grain}");
    // A big *grain* (7 times the radius) takes the grain law: size is not kind.
    let t_big = PI * (m_eff / 785.0).sqrt();
    let t = contact_time(law, [r, big_r], [m, big_m], GRAINS, 0.1, t_big / 50.0);
    assert!((t / t_big - 1.0).abs() < 5e-3, "{t} vs {t_big}");
}

#[test]
fn an_intruder_no_bigger_than_a_grain_is_still_the_intruder() {
    // BySize, which this replaces, could not tell these two apart.
    let law = soft_grains_stiff_intruder();
    let (r, m) = (0.5, PI * 0.25);
    let t_stiff = PI * (0.5 * m / 7850.0).sqrt();
    let t = contact_time(law, [r, r], [m, m], WITH_INTRUDER, 0.1, t_stiff / 50.0);
    assert!((t / t_stiff - 1.0).abs() < 5e-3, "{t} vs {t_stiff}");
    // Smaller than the grain, too.
    let (ri, mi) = (0.3, PI * 0.09);
    let m_eff = m * mi / (m + mi);
    let t_small = PI * (m_eff / 7850.0).sqrt();
    let t = contact_time(law, [r, ri], [m, mi], WITH_INTRUDER, 0.1, t_small / 50.0);
    assert!((t / t_small - 1.0).abs() < 5e-3, "{t} vs {t_small}");
}

#[test]
fn a_kind_without_a_law_is_refused() {
    let mut p = Particles::<Dim2>::new();
    let z = <Dim2 as Space>::zero();
    p.push(z, z, 0.5, 1.0).unwrap();
    p.push_kind(z + <Dim2 as Space>::from_fn(|_| 2.0), z, 0.5, 1.0, Kind(2))
        .unwrap();
    let cfg = Config::<Dim2>::new(1e-4).with_parallelism(Parallelism::Sequential);
    let err = Simulation::new(p, soft_grains_stiff_intruder(), Domain::open(), cfg)
        .err()
        .expect("kind 2 has no law in a 2-kind table");
    assert!(err.to_string().contains("body kind"), "{err}");
}

#[test]
fn elastic_energy_follows_the_law_of_each_contact() {
    // A grain pressed into a large disk stores the large law's K δ²/2.
    let soft = Contact::new(Hookean::new(785.0).unwrap(), Undamped, Frictionless);
    let stiff = Contact::new(Hookean::new(7850.0).unwrap(), Undamped, Frictionless);
    let law: Law = PairTable::uniform(soft)
        .with(Kind::GRAIN, Kind::INTRUDER, stiff)
        .unwrap();
    let mut p = Particles::<Dim2>::new();
    let z = <Dim2 as Space>::zero();
    let e0 = <Dim2 as Space>::from_fn(|k| if k == 0 { 1.0 } else { 0.0 });
    let delta = 0.01;
    p.push(z, z, 0.5, 1.0).unwrap();
    p.push_kind(e0 * (4.0 - delta), z, 3.5, 100.0, Kind::INTRUDER)
        .unwrap();
    let cfg = Config::<Dim2>::new(1e-4).with_parallelism(Parallelism::Sequential);
    let sim = Simulation::new(p, law, Domain::open(), cfg).unwrap();
    let expected = 0.5 * 7850.0 * delta * delta;
    assert!((sim.elastic_energy() / expected - 1.0).abs() < 1e-9);
}
