//! A separate law for the contacts of a large body ([`BySize`]): a grain
//! bouncing off a large disk must follow the large-body law's closed form,
//! and two grains the grain law's.

use std::f64::consts::PI;
use std::ops::ControlFlow;

use contact_laws::{BySize, Contact, Frictionless, Hookean, Undamped};
use dem_core::{Config, ContactLaw, Dim2, Domain, Parallelism, Particles, Simulation, Space};

/// Head-on, undamped collision of bodies of radii `r`, masses `m` at relative
/// speed `v0`; returns the contact time (end interpolated at δ = 0).
fn contact_time<L: ContactLaw<Dim2>>(law: L, r: [f64; 2], m: [f64; 2], v0: f64, dt: f64) -> f64 {
    let mut p = Particles::<Dim2>::new();
    let e0 = <Dim2 as Space>::from_fn(|k| if k == 0 { 1.0 } else { 0.0 });
    let total = m[0] + m[1];
    p.push(
        <Dim2 as Space>::zero(),
        e0 * (v0 * m[1] / total),
        r[0],
        m[0],
    )
    .unwrap();
    p.push(e0 * (r[0] + r[1]), e0 * (-v0 * m[0] / total), r[1], m[1])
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

#[test]
fn large_body_contacts_use_the_large_law() {
    let soft = Contact::new(Hookean::new(785.0).unwrap(), Undamped, Frictionless);
    let stiff = Contact::new(Hookean::new(7850.0).unwrap(), Undamped, Frictionless);
    let law = BySize::new(soft, stiff, 2.0).unwrap();
    let (r, m) = (0.5, PI * 0.25);
    let (big_r, big_m) = (3.5, 4.0 * PI * 3.5 * 3.5);
    // Grain on the large disk: t_c = π sqrt(m_eff/K_large). Velocity Verlet
    // at dt = t_c/50 has a phase error ≈ (ω dt)²/24 ≈ 2e-4: 0.5 % is ample,
    // and the grain law would be off by sqrt(10) ≈ 3.2×.
    let m_eff = m * big_m / (m + big_m);
    let t_large = PI * (m_eff / 7850.0).sqrt();
    let t = contact_time(law, [r, big_r], [m, big_m], 0.1, t_large / 50.0);
    assert!((t / t_large - 1.0).abs() < 5e-3, "{t} vs {t_large}");
    // Two grains: the grain law.
    let t_grain = PI * (0.5 * m / 785.0).sqrt();
    let t = contact_time(law, [r, r], [m, m], 0.1, t_grain / 50.0);
    assert!((t / t_grain - 1.0).abs() < 5e-3, "{t} vs {t_grain}");
}

#[test]
fn elastic_energy_follows_the_law_of_each_contact() {
    // A grain pressed into a large disk stores the large law's K δ²/2.
    let soft = Contact::new(Hookean::new(785.0).unwrap(), Undamped, Frictionless);
    let stiff = Contact::new(Hookean::new(7850.0).unwrap(), Undamped, Frictionless);
    let law = BySize::new(soft, stiff, 2.0).unwrap();
    let mut p = Particles::<Dim2>::new();
    let z = <Dim2 as Space>::zero();
    let e0 = <Dim2 as Space>::from_fn(|k| if k == 0 { 1.0 } else { 0.0 });
    let delta = 0.01;
    p.push(z, z, 0.5, 1.0).unwrap();
    p.push(e0 * (4.0 - delta), z, 3.5, 100.0).unwrap();
    let cfg = Config::<Dim2>::new(1e-4).with_parallelism(Parallelism::Sequential);
    let sim = Simulation::new(p, law, Domain::open(), cfg).unwrap();
    let expected = 0.5 * 7850.0 * delta * delta;
    assert!((sim.elastic_energy() / expected - 1.0).abs() < 1e-9);
}
