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

/// `law` with [`ContactLaw::BATCHED`] set, whatever the build's target: the
/// force pass then evaluates touching pairs in lanes.
#[derive(Clone, Copy, Debug)]
struct Batched<L>(L);

impl<S: Space, L: ContactLaw<S>> ContactLaw<S> for Batched<L> {
    type History = L::History;
    const TANGENTIAL: bool = L::TANGENTIAL;
    const BATCHED: bool = true;
    fn force(
        &self,
        c: &contact_laws::ContactInput<S>,
        h: &mut L::History,
    ) -> contact_laws::ContactForce<S> {
        self.0.force(c, h)
    }
    fn force_lanes(
        &self,
        c: &contact_laws::ContactLanes<S>,
        h: &mut [L::History; contact_laws::LANES],
    ) -> contact_laws::ForceLanes<S> {
        self.0.force_lanes(c, h)
    }
    fn spin_lever(&self, radius: f64, overlap: f64, kinds: [contact_laws::Kind; 2]) -> f64 {
        self.0.spin_lever(radius, overlap, kinds)
    }
    fn elastic_energy(&self, overlap: f64, pair_diameter: f64, h: &L::History) -> f64 {
        self.0.elastic_energy(overlap, pair_diameter, h)
    }
}

#[test]
fn pairs_in_lanes_give_the_bits_of_one_pair_at_a_time() {
    // A frictional 3D pack and a frictionless 2D one, settled under gravity
    // (the lattice falls its own height, so owners have several touching
    // pairs and the order of their sums matters), each run with its law as
    // is and batched into lanes: the same positions, velocities and forces
    // bit for bit, at 1 and 2 threads.
    let law3 = Contact::new(
        Hertzian::new(1.0e4).unwrap(),
        Viscous::new(5.0).unwrap(),
        CundallStrack::with_parameters(0.5, 2.0 / 7.0, 2.0).unwrap(),
    );
    let law2 = Contact::new(
        Hookean::new(785.0).unwrap(),
        Viscous::new(5.0).unwrap(),
        Frictionless,
    );
    for threads in [1, 2] {
        let plain = run::<Dim3, _>(law3, threads, 8, 6, 3000);
        let lanes = run::<Dim3, _>(Batched(law3), threads, 8, 6, 3000);
        assert_eq!(plain, lanes, "3D at {threads} thread(s)");
        let plain = run::<Dim2, _>(law2, threads, 24, 12, 3000);
        let lanes = run::<Dim2, _>(Batched(law2), threads, 24, 12, 3000);
        assert_eq!(plain, lanes, "2D at {threads} thread(s)");
    }
}
