//! Same scene ⇒ bitwise-identical results at 1, 2 and 4 threads.

use crate::common;

use std::ops::ControlFlow;

use common::{lattice_pack, state_bits};
use contact_laws::{Contact, CundallStrack, Frictionless, Hertzian, Hookean, Viscous};
use dem_core::{Config, ContactLaw, Dim2, Dim3, Domain, Parallelism, Simulation, Space, Wall};

fn run<S: Space, L: ContactLaw<S> + Clone>(
    law: L,
    threads: usize,
    per_row: usize,
    rows: usize,
    steps: u64,
) -> (Vec<u64>, u64) {
    let p = lattice_pack::<S>(per_row, rows, 1.45, 0.8, 0.5, 11);
    let up = S::DIM - 1;
    let w = per_row as f64 * 1.45;
    let mut d = Domain::<S>::open().with_wall(Wall::axis(up, 0.0, true).unwrap());
    for a in 0..up {
        d = d.with_periodic(a, 0.0, w).unwrap();
    }
    let g = S::from_fn(|k| if k == up { -1.0 } else { 0.0 });
    let cfg = Config::<S>::new(2e-3)
        .with_gravity(g)
        .with_skin(0.1)
        .with_parallelism(Parallelism::Threads(threads));
    let mut sim = Simulation::new(p, law, d, cfg).unwrap();
    sim.run(steps, |_| ControlFlow::Continue(())).unwrap();
    assert!(
        sim.contact_count() > per_row,
        "too few contacts to test anything"
    );
    let mut bits = state_bits(sim.particles());
    // Include spins and forces in the comparison.
    for f in sim.particles().forces() {
        for k in 0..S::DIM {
            bits.push(S::component(f, k).to_bits());
        }
    }
    (bits, sim.stats().rebuilds)
}

#[test]
fn frictional_3d_is_bitwise_identical_across_thread_counts() {
    let law = Contact::new(
        Hertzian::new(1.0e4).unwrap(),
        Viscous::new(5.0).unwrap(),
        CundallStrack::new(0.5).unwrap(),
    );
    // 12 × 12 × 14 = 2016 spheres: four chunks of work.
    let (one, rebuilds) = run::<Dim3, _>(law, 1, 12, 14, 400);
    assert!(rebuilds > 1, "the test should cross rebuilds");
    for threads in [2, 4] {
        let (other, _) = run::<Dim3, _>(law, threads, 12, 14, 400);
        assert!(one == other, "{threads} threads differ from 1");
    }
}

#[test]
fn frictionless_2d_is_bitwise_identical_across_thread_counts() {
    let law = Contact::new(
        Hookean::new(785.0).unwrap(),
        Viscous::new(5.0).unwrap(),
        Frictionless,
    );
    let (one, rebuilds) = run::<Dim2, _>(law, 1, 50, 50, 600);
    assert!(rebuilds > 1);
    for threads in [2, 4] {
        assert!(
            one == run::<Dim2, _>(law, threads, 50, 50, 600).0,
            "{threads} threads differ from 1"
        );
    }
}

#[test]
fn repeated_runs_are_identical() {
    let law = Contact::new(
        Hookean::new(785.0).unwrap(),
        Viscous::new(5.0).unwrap(),
        CundallStrack::new(0.3).unwrap(),
    );
    let a = run::<Dim2, _>(law, 2, 30, 30, 300).0;
    let b = run::<Dim2, _>(law, 2, 30, 30, 300).0;
    assert!(a == b);
}
