//! Cost of one full step (neighbour rebuilds amortised + forces +
//! integration) on dense packs:
//!
//! - 2D, 10,000 bidisperse disks, Hookean (K = 785, σ_g = 1, g = 0.1: the
//!   paper's 2D grains), μ = 0 and μ = 0.5;
//! - 3D, 100,000 bidisperse spheres, Hertz (E* = 1e4, ρ_g = 1, g = 1, so the
//!   prestress ρ g d/E* = 1e-4 is close to the 2D scene's 1.3e-4), μ = 0.5;
//!
//! each at 1 and 2 threads. The packs are made by letting a jittered lattice
//! fall under gravity with a background drag until it is dense (it need not
//! be perfectly static to time a step); the mean number of contacts per
//! particle is printed so the figure can be compared with other codes.
//! Criterion reports time per step; divide by N for ns per particle-step
//! (`Throughput::Elements(N)` prints particle-steps per second).
//!
//! `cargo bench -p dem-core --bench step`
#![allow(missing_docs)]

use std::f64::consts::PI;
use std::ops::ControlFlow;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use dem_core::contact_laws::{
    Contact, ContactLaw, CundallStrack, Frictionless, Hertzian, Hookean, Viscous,
};
use dem_core::{Config, Dim2, Dim3, Domain, Parallelism, Particles, Simulation, Space};

fn lattice<S: Space>(per_row: usize, rows: usize, spacing: f64) -> Particles<S> {
    let mut p = Particles::<S>::new();
    let mut seed = 99u64;
    let mut u = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let horizontal = S::DIM - 1;
    let count = per_row.pow(horizontal as u32) * rows;
    for k in 0..count {
        let (mut rest, mut cell) = (k, [0usize; 3]);
        for a in 0..S::DIM {
            if a < horizontal {
                cell[a] = rest % per_row;
                rest /= per_row;
            } else {
                cell[a] = rest;
            }
        }
        let d = if u() < 0.5 { 1.0 } else { 1.4 };
        let j = 0.5 * (spacing - d).abs();
        let x = S::from_fn(|a| {
            let base = if a == S::DIM - 1 { 0.8 } else { 0.5 * spacing };
            base + cell[a] as f64 * spacing + j * (2.0 * u() - 1.0)
        });
        p.push(x, S::zero(), 0.5 * d, S::ball_measure(d)).unwrap();
    }
    p
}

/// A dense pack in a box periodic in the horizontal directions: a jittered
/// lattice at `spacing` (chosen for the packing fraction wanted, so large
/// neighbours start overlapping), relaxed for `relax` steps with a
/// background drag and no gravity, then handed over with gravity `g` on and
/// no drag.
#[allow(clippy::too_many_arguments)]
fn pack<S: Space, L: ContactLaw<S>>(
    law: L,
    per_row: usize,
    rows: usize,
    spacing: f64,
    g: f64,
    dt: f64,
    relax: u64,
    threads: usize,
) -> Simulation<S, L> {
    let p = lattice::<S>(per_row, rows, spacing);
    let width = per_row as f64 * spacing;
    let domain = Domain::container(S::zero(), S::from_fn(|_| width), true).unwrap();
    let cfg = Config::<S>::new(dt)
        .with_skin(0.15)
        .with_drag(5.0)
        .with_parallelism(Parallelism::Threads(threads));
    let mut sim = Simulation::new(p, law, domain, cfg).unwrap();
    sim.run(relax, |_| ControlFlow::Continue(())).unwrap();
    sim.set_drag(0.0).unwrap();
    sim.set_gravity(S::from_fn(|k| if k == S::DIM - 1 { -g } else { 0.0 }))
        .unwrap();
    let n = sim.particles().len();
    eprintln!(
        "pack: {n} particles, {:.2} contacts per particle, max overlap {:.3} d, {} rebuilds during {relax} relaxation steps",
        sim.contact_count() as f64 / n as f64,
        sim.stats().max_overlap_ratio,
        sim.stats().rebuilds
    );
    sim
}

fn bench_one<S: Space, L: ContactLaw<S>>(c: &mut Criterion, name: &str, mut sim: Simulation<S, L>) {
    let n = sim.particles().len();
    let mut group = c.benchmark_group(name);
    group.throughput(Throughput::Elements(n as u64));
    group.sample_size(10);
    let threads = sim.config().parallelism.threads();
    let before = sim.stats();
    group.bench_function(format!("{threads}-thread"), |b| {
        b.iter(|| sim.step().unwrap())
    });
    let after = sim.stats();
    eprintln!(
        "{name} {threads}-thread: {} rebuilds in {} timed steps",
        after.rebuilds - before.rebuilds,
        after.steps - before.steps
    );
    group.finish();
}

/// Square-lattice spacing for a 2D packing fraction of 0.82 (mean disk area
/// π/4 · (1 + 1.96)/2 = 1.162).
const SPACING_2D: f64 = 1.19;
/// Cubic-lattice spacing for a 3D packing fraction of 0.62 (mean sphere
/// volume π/6 · (1 + 2.744)/2 = 0.980).
const SPACING_3D: f64 = 1.165;

fn two_d(c: &mut Criterion) {
    let k = 785.0;
    let m = Dim2::ball_measure(1.0);
    let hooke = Hookean::new(k).unwrap();
    let damping = Viscous::from_restitution_hookean::<Dim2>(&hooke, 0.5, 1.0, 0.5 * m).unwrap();
    let dt = PI * (0.5 * m / k).sqrt() / 50.0;
    for threads in [1, 2] {
        let law = Contact::new(hooke, damping, Frictionless);
        bench_one(
            c,
            "2d_10k_hookean_mu0",
            pack::<Dim2, _>(law, 100, 100, SPACING_2D, 0.1, dt, 3_000, threads),
        );
        let law = Contact::new(hooke, damping, CundallStrack::new(0.5).unwrap());
        bench_one(
            c,
            "2d_10k_hookean_mu0.5",
            pack::<Dim2, _>(law, 100, 100, SPACING_2D, 0.1, dt, 3_000, threads),
        );
    }
}

fn three_d(c: &mut Criterion) {
    let e = 1.0e4;
    let hertz = Hertzian::new(e).unwrap();
    let m = Dim3::ball_measure(1.0);
    // Damping for e_n = 0.5 at a collision speed of 1 (the fall speed here).
    let damping = Viscous::from_restitution::<Dim3, _>(&hertz, 0.5, 1.0, 0.5 * m, 1.0).unwrap();
    let dt = 2e-3;
    let law = Contact::new(hertz, damping, CundallStrack::new(0.5).unwrap());
    // Settle once at 2 threads, then time the same state at 1 and 2 threads.
    let settled = pack::<Dim3, _>(law, 46, 47, SPACING_3D, 1.0, dt, 2_000, 2);
    for threads in [1, 2] {
        let particles = settled.particles().clone();
        let cfg = settled
            .config()
            .with_parallelism(Parallelism::Threads(threads));
        let sim = Simulation::new(particles, law, settled.domain().clone(), cfg).unwrap();
        bench_one(c, "3d_100k_hertz_mu0.5", sim);
    }
}

criterion_group!(benches, two_d, three_d);
criterion_main!(benches);
