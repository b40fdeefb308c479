//! A simulation resumed from its checkpoint continues bit for bit, and a
//! checkpoint that cannot be resumed is refused with a reason.

use crate::common;

use std::ops::ControlFlow;

use common::{lattice_pack, state_bits};
use contact_laws::{Contact, CundallStrack, Frictionless, Hertzian, Hookean, Viscous};
use dem_core::{
    ActiveRegion, Config, ContactLaw, DemError, Dim2, Dim3, Domain, Parallelism, Simulation, Space,
    Wall,
};

/// A lattice falling onto a floor, periodic sideways: rebuilds, new and
/// broken contacts and (for frictional laws) springs all along the run.
fn falling<S: Space, L: ContactLaw<S>>(law: L, per_row: usize, rows: usize) -> Simulation<S, L> {
    let p = lattice_pack::<S>(per_row, rows, 1.45, 0.8, 0.5, 5);
    let up = S::DIM - 1;
    let mut d = Domain::<S>::open().with_wall(Wall::axis(up, 0.0, true).unwrap());
    for a in 0..up {
        d = d.with_periodic(a, 0.0, per_row as f64 * 1.45).unwrap();
    }
    let g = S::from_fn(|k| if k == up { -1.0 } else { 0.0 });
    let cfg = Config::<S>::new(2e-3)
        .with_gravity(g)
        .with_skin(0.1)
        .with_parallelism(Parallelism::Threads(1));
    Simulation::new(p, law, d, cfg).unwrap()
}

fn go<S: Space, L: ContactLaw<S>>(sim: &mut Simulation<S, L>, steps: u64) {
    sim.run(steps, |_| ControlFlow::Continue(())).unwrap();
}

/// Positions, velocities, forces and springs, by id, as bits.
fn bits<S: Space, L: ContactLaw<S>>(sim: &Simulation<S, L>) -> Vec<u64> {
    let p = sim.particles();
    let mut out = state_bits(p);
    let mut by_id: Vec<_> = p.ids().iter().zip(p.forces()).collect();
    by_id.sort_by_key(|(id, _)| **id);
    for (_, f) in by_id {
        out.extend((0..S::DIM).map(|k| S::component(f, k).to_bits()));
    }
    let h = sim.saved_history();
    out.extend(h.pairs.iter().flat_map(|[a, b]| [*a as u64, *b as u64]));
    out.extend(h.values.iter().map(|v| v.to_bits()));
    out.push(sim.step_count());
    out.push(sim.time().to_bits());
    out.push(sim.stats().rebuilds);
    out
}

/// The whole run against runs stopped at each of `at`, checkpointed,
/// resumed on two threads and taken to the same end.
fn resumes_bit_for_bit<S: Space, L: ContactLaw<S> + Copy>(law: L, per_row: usize, rows: usize) {
    let end = 1500;
    let mut whole = falling::<S, L>(law, per_row, rows);
    // The drag and gravity set along the way (as a bed's preparation does)
    // are part of the state.
    go(&mut whole, 400);
    whole.set_drag(0.7).unwrap();
    whole
        .set_gravity(S::from_fn(|k| if k + 1 == S::DIM { -0.6 } else { 0.0 }))
        .unwrap();
    go(&mut whole, end - 400);
    let rebuilds = whole.stats().rebuilds;
    assert!(rebuilds > 5, "the run should cross rebuilds ({rebuilds})");
    let expected = bits(&whole);
    for at in [401, 777, 1234] {
        let mut part = falling::<S, L>(law, per_row, rows);
        go(&mut part, 400);
        part.set_drag(0.7).unwrap();
        part.set_gravity(S::from_fn(|k| if k + 1 == S::DIM { -0.6 } else { 0.0 }))
            .unwrap();
        go(&mut part, at - 400);
        let saved = part.checkpoint().unwrap();
        drop(part);
        let mut resumed = Simulation::resume(&saved, law, Parallelism::Threads(2)).unwrap();
        assert_eq!(resumed.step_count(), at);
        go(&mut resumed, end - at);
        assert!(
            bits(&resumed) == expected,
            "resumed at step {at}: the state differs from the whole run's"
        );
    }
}

#[test]
fn a_frictional_3d_run_resumes_bit_for_bit() {
    let law = Contact::new(
        Hertzian::new(1.0e4).unwrap(),
        Viscous::new(5.0).unwrap(),
        CundallStrack::new(0.5).unwrap(),
    );
    resumes_bit_for_bit::<Dim3, _>(law, 6, 5);
}

#[test]
fn a_frictionless_2d_run_resumes_bit_for_bit() {
    let law = Contact::new(
        Hookean::new(785.0).unwrap(),
        Viscous::new(5.0).unwrap(),
        Frictionless,
    );
    resumes_bit_for_bit::<Dim2, _>(law, 20, 10);
}

#[test]
fn a_checkpoint_that_cannot_be_resumed_is_refused() {
    let smooth = Contact::new(
        Hookean::new(785.0).unwrap(),
        Viscous::new(5.0).unwrap(),
        Frictionless,
    );
    let rough = Contact::new(
        Hookean::new(785.0).unwrap(),
        Viscous::new(5.0).unwrap(),
        CundallStrack::new(0.5).unwrap(),
    );
    let mut sim = falling::<Dim2, _>(smooth, 8, 4);
    go(&mut sim, 50);
    let saved = sim.checkpoint().unwrap();
    let one = Parallelism::Threads(1);
    let reason = |r: Result<Simulation<Dim2, _>, DemError>| match r {
        Err(DemError::Checkpoint { reason }) => reason,
        other => panic!("expected a refused checkpoint, got {:?}", other.map(|_| ())),
    };
    let mut flipped = saved.clone();
    flipped[100] ^= 1;
    assert!(reason(Simulation::resume(&flipped, smooth, one)).contains("checksum"));
    let short = &saved[..saved.len() - 9];
    assert!(reason(Simulation::resume(short, smooth, one)).contains("checksum"));
    assert!(reason(Simulation::resume(b"not one", smooth, one)).contains("first bytes"));
    match Simulation::<Dim2, _>::resume(&saved, rough, one) {
        Err(DemError::Checkpoint { reason }) => assert!(reason.contains("history")),
        other => panic!(
            "a frictionless checkpoint resumed frictional: {:?}",
            other.map(|_| ())
        ),
    }
    let law3 = Contact::new(
        Hookean::new(785.0).unwrap(),
        Viscous::new(5.0).unwrap(),
        Frictionless,
    );
    match Simulation::<Dim3, _>::resume(&saved, law3, one) {
        Err(DemError::Checkpoint { reason }) => assert!(reason.contains("space")),
        other => panic!("a 2D checkpoint resumed in 3D: {:?}", other.map(|_| ())),
    }
    // The active region's state is not saved: no checkpoint while it is on.
    let ids: Vec<u32> = sim.particles().ids().to_vec();
    sim.set_active_region(ActiveRegion::new(1e-3).unwrap(), &ids)
        .unwrap();
    let e = sim.checkpoint().unwrap_err().to_string();
    assert!(e.contains("active region"), "{e}");
}
