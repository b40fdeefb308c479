//! The active region (`dem_core::active`): exact where it must be, and
//! converging to the full run as the wake tolerance shrinks.

use crate::common;

use std::ops::ControlFlow;

use common::{lattice_pack, state_bits};
use contact_laws::{Contact, CundallStrack, Frictionless, Hookean, Viscous};
use dem_core::{
    ActiveRegion, Config, ContactLaw, DemError, Dim2, Domain, Parallelism, Particles, Simulation,
    Space, Vec2, Wall,
};

fn go<S: Space, L: ContactLaw<S>>(sim: &mut Simulation<S, L>, steps: u64) {
    sim.run(steps, |_| ControlFlow::Continue(())).unwrap();
}

/// A frictional pile dropped on a floor under gravity, as in the
/// determinism test.
fn pile(threads: usize) -> Simulation<Dim2, Contact<Hookean, Viscous, CundallStrack>> {
    let p = lattice_pack::<Dim2>(20, 8, 1.45, 0.8, 0.5, 11);
    let d = Domain::<Dim2>::open()
        .with_wall(Wall::axis(1, 0.0, true).unwrap())
        .with_periodic(0, 0.0, 20.0 * 1.45)
        .unwrap();
    let cfg = Config::<Dim2>::new(2e-3)
        .with_gravity(Vec2::new(0.0, -1.0))
        .with_skin(0.1)
        .with_parallelism(Parallelism::Threads(threads));
    let law = Contact::new(
        Hookean::new(2e3).unwrap(),
        Viscous::new(5.0).unwrap(),
        CundallStrack::new(0.5).unwrap(),
    );
    let mut sim = Simulation::new(p, law, d, cfg).unwrap();
    go(&mut sim, 300);
    sim
}

#[test]
fn a_region_where_every_body_moves_is_the_full_run_bitwise() {
    let mut full = pile(1);
    let mut all = pile(1);
    let ids = all.particles().ids().to_vec();
    all.set_active_region(ActiveRegion::new(1e-6).unwrap(), &ids)
        .unwrap();
    go(&mut full, 300);
    go(&mut all, 300);
    assert!(
        full.contact_count() > 20,
        "too few contacts to test anything"
    );
    assert_eq!(state_bits(full.particles()), state_bits(all.particles()));
    assert_eq!(all.moving_count(), ids.len());
}

#[test]
fn the_region_gives_the_same_bits_at_one_and_two_threads() {
    let bits = |threads| {
        let mut sim = pile(threads);
        // The top-left grains move; the rest wake as the pile goes on settling.
        let p = sim.particles();
        let moving: Vec<u32> = p
            .ids()
            .iter()
            .zip(p.positions())
            .filter(|(_, x)| x.x < 8.0)
            .map(|(&id, _)| id)
            .collect();
        sim.set_active_region(ActiveRegion::new(1e-2).unwrap(), &moving)
            .unwrap();
        go(&mut sim, 300);
        (state_bits(sim.particles()), sim.moving_count())
    };
    let (one, moving) = bits(1);
    assert!(moving > 0);
    assert_eq!(one, bits(2).0);
}

/// A square lattice of `cols × rows` grains of diameter 1, just touching
/// (no force), in free space; the left column is pushed to the right at
/// `push`.
fn lattice(cols: usize, rows: usize) -> Particles<Dim2> {
    let mut p = Particles::<Dim2>::new();
    for c in 0..cols {
        for r in 0..rows {
            p.push(Vec2::new(c as f64, r as f64), Vec2::zeros(), 0.5, 1.0)
                .unwrap();
        }
    }
    p
}

type Law = Contact<Hookean, Viscous, Frictionless>;

fn pushed(cols: usize, rows: usize, tolerance: Option<f64>, steps: u64) -> Simulation<Dim2, Law> {
    let mut p = lattice(cols, rows);
    for v in p.velocities_mut().iter_mut().take(rows) {
        *v = Vec2::new(0.05, 0.0);
    }
    let law = Contact::new(
        Hookean::new(1e4).unwrap(),
        Viscous::new(1.0).unwrap(),
        Frictionless,
    );
    let cfg = Config::<Dim2>::new(1e-3).with_skin(0.2);
    let mut sim = Simulation::new(p, law, Domain::open(), cfg).unwrap();
    if let Some(tol) = tolerance {
        let left: Vec<u32> = (0..rows as u32).collect();
        sim.set_active_region(ActiveRegion::new(tol).unwrap(), &left)
            .unwrap();
    }
    go(&mut sim, steps);
    sim
}

fn x_of(sim: &Simulation<Dim2, Law>, id: u32) -> f64 {
    let p = sim.particles();
    p.positions()[p.index_of(id).unwrap()].x
}

#[test]
fn frozen_grains_stay_where_they_were_and_the_front_moves_two_steps_a_layer_at_most() {
    let (cols, rows) = (40, 5);
    for steps in [10u64, 40, 120] {
        let sim = pushed(cols, rows, Some(1e-9), steps);
        let p = sim.particles();
        let mut furthest = 0usize;
        for (k, &id) in p.ids().iter().enumerate() {
            let col = id as usize / rows;
            if sim.is_moving(k) {
                furthest = furthest.max(col);
            } else {
                // Bitwise where it was placed, at rest.
                assert_eq!(p.positions()[k].x, col as f64, "grain {id}");
                assert_eq!(p.velocities()[k], Vec2::zeros(), "grain {id}");
            }
        }
        // A layer is disturbed at a kick, marks its neighbours in the next
        // pass, which are force-computed in the pass after: two steps.
        assert!(
            furthest as u64 <= steps / 2 + 1,
            "after {steps} steps column {furthest} moves"
        );
        assert!(furthest > 0, "the push woke nothing in {steps} steps");
        assert!(sim.moving_count() < cols * rows);
    }
}

#[test]
fn the_error_against_the_full_run_falls_with_the_tolerance() {
    // The signal speed d sqrt(K/m) = 100 carries the push ~15 columns in
    // 0.15: a column half way down the lattice has moved by then.
    let (cols, rows, steps) = (40, 5, 150);
    let full = pushed(cols, rows, None, steps);
    let probe = (8 * rows + 2) as u32;
    let moved = x_of(&full, probe) - 8.0;
    assert!(moved > 1e-4, "the probe did not move: {moved:e}");
    let error = |tol: f64| {
        let sim = pushed(cols, rows, Some(tol), steps);
        ((x_of(&sim, probe) - 8.0) - moved).abs() / moved
    };
    let errors: Vec<f64> = [1e-1, 1e-3, 1e-5].iter().map(|&t| error(t)).collect();
    assert!(
        errors[0] > errors[1] && errors[1] > errors[2],
        "errors {errors:?}"
    );
}

#[test]
fn bad_settings_are_refused_with_the_field_named() {
    let mut sim = pushed(3, 2, None, 1);
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = ActiveRegion::new(bad).unwrap_err().to_string();
        assert!(e.contains("active region force tolerance"), "{e}");
    }
    let e = sim
        .set_active_region(ActiveRegion::new(1e-3).unwrap(), &[99])
        .unwrap_err();
    assert!(matches!(e, DemError::InvalidParameter { .. }), "{e}");
    assert!(e.to_string().contains("moving body id"), "{e}");
    sim.set_active_region(ActiveRegion::new(1e-3).unwrap(), &[0])
        .unwrap();
    let e = sim
        .set_active_region(ActiveRegion::new(1e-3).unwrap(), &[0])
        .unwrap_err();
    assert!(e.to_string().contains("active region"), "{e}");
    sim.clear_active_region();
    assert_eq!(sim.moving_count(), 6);
}
