//! The drive hook between the drift and the force pass
//! (`Simulation::step_with`): driven bodies and moving walls keep the
//! neighbour list valid, and an empty hook changes nothing.

use std::ops::ControlFlow;

use contact_laws::{Contact, Dim2, Frictionless, Hookean, Undamped, Vec2};
use dem_core::{Config, Domain, Particles, Simulation};

fn two_disks(gap: f64) -> Simulation<Dim2, Contact<Hookean, Undamped, Frictionless>> {
    let mut p = Particles::<Dim2>::new();
    // Body 0: the piston, driven; body 1: a free disk `gap` ahead of it.
    p.push(Vec2::new(0.0, 0.0), Vec2::zeros(), 0.5, 1.0)
        .unwrap();
    p.push(Vec2::new(1.0 + gap, 0.0), Vec2::zeros(), 0.5, 1.0)
        .unwrap();
    let law = Contact::new(Hookean::new(1.0e3).unwrap(), Undamped, Frictionless);
    let config = Config::new(1e-3).with_skin(0.1);
    Simulation::new(p, law, Domain::open(), config).unwrap()
}

/// A piston moved by its position alone (velocity zero, so the drift never
/// moves it) must still be re-listed as it closes the gap: it pushes the
/// disk ahead, and the driven body follows its path exactly.
#[test]
fn a_body_driven_by_position_is_relisted_and_pushes() {
    let gap = 2.0; // 20 skins: the pair is not listed at the start.
    let mut sim = two_disks(gap);
    let u = 1.0;
    let rebuilds = sim.stats().rebuilds;
    for _ in 0..3000 {
        sim.step_with(|d| {
            let i = d.index_of(0).unwrap();
            d.set_position(i, Vec2::new(u * d.time(), 0.0));
            d.set_velocity(i, Vec2::zeros());
        })
        .unwrap();
    }
    let p = sim.particles();
    let (piston, disk) = (p.index_of(0).unwrap(), p.index_of(1).unwrap());
    assert!(
        (p.positions()[piston].x - u * sim.time()).abs() < 1e-9,
        "the driven body follows its path"
    );
    // The piston reached the disk after 2 time units and pushed it: an
    // undamped contact with a body held to speed u sends the disk off
    // at up to 2u (a wall-like elastic bounce), never below u once it is
    // ahead.
    let v = p.velocities()[disk].x;
    assert!(v > 0.9 * u && v < 2.1 * u, "disk speed {v}");
    assert!(
        sim.stats().rebuilds > rebuilds,
        "the moves rebuilt the list"
    );
}

/// An empty hook is the plain step, bitwise.
#[test]
fn an_empty_hook_is_the_plain_step() {
    let (mut a, mut b) = (two_disks(0.05), two_disks(0.05));
    for sim in [&mut a, &mut b] {
        let i = sim.particles().index_of(1).unwrap();
        sim.particles_mut().velocities_mut()[i] = Vec2::new(-1.0, 0.3);
    }
    a.run(500, |_| ControlFlow::Continue(())).unwrap();
    for _ in 0..500 {
        b.step_with(|_| {}).unwrap();
    }
    assert_eq!(a.particles().positions(), b.particles().positions());
    assert_eq!(a.particles().velocities(), b.particles().velocities());
}

/// A body put by the hook into contact from far away (a jump of many skins
/// in one step) feels the contact in that very step's force pass.
#[test]
fn a_jump_into_contact_is_felt_in_the_same_step() {
    let mut sim = two_disks(2.0);
    sim.step().unwrap();
    let overlap = 0.01;
    sim.step_with(|d| {
        let i = d.index_of(0).unwrap();
        d.set_position(i, Vec2::new(2.0 + overlap, 0.0));
    })
    .unwrap();
    let p = sim.particles();
    let disk = p.index_of(1).unwrap();
    // Hookean K = 1e3: the disk is pushed with K δ = 10 (to the drift of
    // one step of the disk, at rest before).
    let f = p.forces()[disk].x;
    assert!((f - 1.0e3 * overlap).abs() < 1e-6, "force {f}");
}
