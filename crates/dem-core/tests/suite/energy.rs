//! Energy conservation of undamped, frictionless systems.

use crate::common;

use std::f64::consts::PI;
use std::ops::ControlFlow;

use common::lattice_pack;
use contact_laws::{Contact, Frictionless, Hookean, Undamped};
use dem_core::{Config, Dim2, Dim3, Domain, Parallelism, Simulation, Space, Wall};

/// Largest |E(t) − E(0)|/E(0) over `steps` steps (sampled every 5), and the
/// number of contacts at the end (to show the run really collides).
fn drift<S: Space>(per_row: usize, rows: usize, k: f64, dt: f64, steps: u64) -> (f64, usize) {
    let spacing = 1.45;
    let p = lattice_pack::<S>(per_row, rows, spacing, 0.8, 1.0, 7);
    let up = S::DIM - 1;
    let width = per_row as f64 * spacing;
    let height = rows as f64 * spacing + 0.6;
    let mut domain = Domain::<S>::open()
        .with_wall(Wall::axis(up, 0.0, true).unwrap())
        .with_wall(Wall::axis(up, height, false).unwrap());
    for a in 0..up {
        domain = domain.with_periodic(a, 0.0, width).unwrap();
    }
    let law = Contact::new(Hookean::new(k).unwrap(), Undamped, Frictionless);
    let cfg = Config::<S>::new(dt)
        .with_skin(0.3)
        .with_parallelism(Parallelism::Threads(2));
    let mut sim = Simulation::new(p, law, domain, cfg).unwrap();
    let e0 = sim.total_energy();
    let mut worst: f64 = 0.0;
    sim.run(steps, |s| {
        if s.step_count().is_multiple_of(5) {
            worst = worst.max((s.total_energy() - e0).abs() / e0);
        }
        ControlFlow::Continue(())
    })
    .unwrap();
    (worst, sim.contact_count())
}

/// Contact time of the lightest Hookean pair (two small grains, d = 1).
fn t_c<S: Space>(k: f64) -> f64 {
    let m = S::ball_measure(1.0);
    let spring = if S::DIM == 2 { k } else { k * 1.0 };
    PI * (0.5 * m / spring).sqrt()
}

fn check<S: Space>(per_row: usize, rows: usize) {
    let k = 785.0;
    let dt = t_c::<S>(k) / 50.0;
    let (coarse, contacts) = drift::<S>(per_row, rows, k, dt, 10_000);
    let (fine, _) = drift::<S>(per_row, rows, k, 0.5 * dt, 20_000);
    let ratio = coarse / fine;
    eprintln!(
        "{}D: max relative energy error {coarse:.2e} at t_c/50, {fine:.2e} at t_c/100 (ratio {ratio:.2}), {contacts} contacts",
        S::DIM
    );
    // Verlet is second order: the energy error is O(dt²) …
    assert!(coarse < 1e-4, "energy error {coarse:e}");
    // … so halving dt divides it by about 4. A band of 3–5.5 leaves room for
    // the chaotic trajectories of the two runs differing.
    assert!((3.0..5.5).contains(&ratio), "ratio {ratio}");
    assert!(
        contacts > 100,
        "the gas hardly collides: {contacts} contacts"
    );
}

#[test]
fn energy_is_conserved_2d() {
    // 32 × 32 = 1024 disks, periodic in x, walls below and above.
    check::<Dim2>(32, 32);
}

#[test]
fn energy_is_conserved_3d() {
    // 10 × 10 × 10 = 1000 spheres, periodic in x and y. 3D Hookean: k = E* d_ij.
    check::<Dim3>(10, 10);
}
