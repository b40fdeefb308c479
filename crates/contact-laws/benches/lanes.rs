//! ns per contact of each built-in law: [`ContactLaw::force`] one contact
//! at a time against [`ContactLaw::force_lanes`] four at a time, on the
//! same 4,096 touching contacts (random directions, overlaps up to 5 % of
//! the smaller radius, speeds up to 1), each with its own history, which
//! both forms update as a run would.
//!
//! `cargo bench -p contact-laws --bench lanes`
#![allow(missing_docs)]

use std::hint::black_box;

use contact_laws::*;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

const CONTACTS: usize = 4096;

fn contacts<S: Space>() -> Vec<ContactInput<S>> {
    let mut seed = 7u64;
    let mut u = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..CONTACTS)
        .map(|_| {
            let dir = S::from_fn(|_| u() - 0.5);
            let normal = dir * (1.0 / S::norm_squared(&dir).sqrt());
            let (ri, rj) = (0.5 + 0.2 * u(), 0.5 + 0.2 * u());
            let mut c =
                ContactInput::<S>::at_rest(0.05 * u() * ri.min(rj), normal, [ri, rj], 0.3 + u());
            c.relative_velocity = S::from_fn(|_| 2.0 * u() - 1.0);
            c.dt = 1e-3;
            c
        })
        .collect()
}

fn bench_law<S: Space, L: ContactLaw<S>>(c: &mut Criterion, name: &str, law: L) {
    let inputs = contacts::<S>();
    let batches: Vec<ContactLanes<S>> = inputs
        .chunks(LANES)
        .map(|chunk| {
            let mut lanes = ContactLanes::new();
            for x in chunk {
                lanes.push(x);
            }
            lanes
        })
        .collect();
    let mut group = c.benchmark_group(name);
    group.throughput(Throughput::Elements(CONTACTS as u64));
    let mut history: Vec<L::History> =
        std::iter::repeat_n(L::History::default(), CONTACTS).collect();
    group.bench_function("scalar", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for (x, h) in inputs.iter().zip(history.iter_mut()) {
                sum += law.force(black_box(x), h).normal;
            }
            sum
        })
    });
    let mut lane_history = vec![[L::History::default(); LANES]; batches.len()];
    group.bench_function("lanes", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for (x, h) in batches.iter().zip(lane_history.iter_mut()) {
                let f = law.force_lanes(black_box(x), h);
                sum += f.normal.iter().sum::<f64>();
            }
            sum
        })
    });
    group.finish();
}

fn laws(c: &mut Criterion) {
    let hookean = Hookean::new(785.0).unwrap();
    let hertz = Hertzian::new(1e4).unwrap();
    let viscous = Viscous::new(19.3).unwrap();
    bench_law::<Dim2, _>(
        c,
        "hookean-viscous-frictionless-2d",
        Contact::new(hookean, viscous, Frictionless),
    );
    bench_law::<Dim2, _>(
        c,
        "hookean-viscous-cundall-2d",
        Contact::new(hookean, viscous, CundallStrack::new(0.5).unwrap()),
    );
    bench_law::<Dim3, _>(
        c,
        "hertz-viscous-cundall-3d",
        Contact::new(
            hertz,
            Viscous::new(24.2).unwrap(),
            CundallStrack::new(0.5).unwrap(),
        ),
    );
    bench_law::<Dim3, _>(
        c,
        "hertz-lammps-dashpot-cundall-3d",
        Contact::new(
            hertz,
            HertzViscous::new(24.2).unwrap(),
            CundallStrack::new(0.5).unwrap(),
        ),
    );
    bench_law::<Dim3, _>(
        c,
        "hertz-mindlin-restitution-3d",
        Contact::new(
            hertz,
            RestitutionDashpot::new(0.6).unwrap(),
            Mindlin::new(0.5, 1e4, 0.3, 0.5).unwrap(),
        ),
    );
    bench_law::<Dim3, _>(
        c,
        "hertz-restitution-frictionless-3d",
        Contact::new(hertz, RestitutionDashpot::new(0.6).unwrap(), Frictionless),
    );
}

criterion_group!(benches, laws);
criterion_main!(benches);
