//! The static criterion's split into load-bearing grains (at least D
//! contacts) and rattlers, on a hand-made 3D scene whose contacts are known.

use bed_prep::metrics::speeds_by_load;
use contact_laws::{Contact, Frictionless, Hertzian, Viscous};
use dem_core::{Config, Dim3, Domain, Particles, Simulation, Space, Vec3, Wall};

#[test]
fn a_pyramid_bears_load_and_a_lone_sphere_on_the_floor_rattles() {
    // Unit spheres (d = 1), overlaps 0.01: three on the floor in a
    // triangle of side 0.99, one on top at distance 0.99 from each, and one
    // alone on the floor far away. Contacts: base 4 (floor, two base, top),
    // top 3, lone 1 (floor) — so the lone sphere is the only rattler.
    let (r, s, z) = (0.5, 0.99, 0.49);
    let circum = s / 3f64.sqrt();
    let top_z = z + (s * s - circum * circum).sqrt();
    let mut p = Particles::<Dim3>::new();
    let m = Dim3::ball_measure(1.0);
    let speeds = [0.0, 0.0, 0.0, 2e-3, 1e-2];
    let centres = [
        Vec3::new(10.0 + circum, 10.0, z),
        Vec3::new(10.0 - 0.5 * circum, 10.0 + 0.5 * s, z),
        Vec3::new(10.0 - 0.5 * circum, 10.0 - 0.5 * s, z),
        Vec3::new(10.0, 10.0, top_z),
        Vec3::new(15.0, 10.0, z),
    ];
    for (x, v) in centres.iter().zip(speeds) {
        p.push(*x, Vec3::new(v, 0.0, 0.0), r, m).unwrap();
    }
    let domain = Domain::open().with_wall(Wall::axis(2, 0.0, true).unwrap());
    let law = Contact::new(
        Hertzian::new(1e4).unwrap(),
        Viscous::new(0.0).unwrap(),
        Frictionless,
    );
    let cfg = Config::<Dim3>::new(1e-4).with_gravity(Vec3::new(0.0, 0.0, -1.0));
    let sim = Simulation::new(p, law, domain, cfg).unwrap();
    assert_eq!(sim.contacts_per_particle(), vec![4, 4, 4, 3, 1]);
    // g = 1 and d̄ = 1, so speeds are already in sqrt(g d̄); the only
    // arithmetic is sqrt(v²) and a division by sqrt(1), exact to an ulp
    // (1e-15 is a few ulps at these magnitudes).
    let (bearing, rattling, rattlers) = speeds_by_load(&sim, 1.0, 1.0);
    assert_eq!(rattlers, 1);
    assert!((bearing - 2e-3).abs() < 1e-15, "{bearing}");
    assert!((rattling - 1e-2).abs() < 1e-15, "{rattling}");
}
