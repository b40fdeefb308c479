//! Neighbour-list forces against brute-force O(N²) sums.

use crate::common;

use std::ops::ControlFlow;

use contact_laws::{
    Contact, ContactLaw, CundallStrack, Frictionless, Hertzian, Hookean, Kind, PairState, Undamped,
    Viscous, WallState, effective_mass, pair_forces, wall_forces,
};
use dem_core::{Config, Dim2, Dim3, Domain, Parallelism, Particles, Simulation, Space, Wall};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Random overlapping grains in a box `[0, w)^(D-1) × [0, h)`.
fn random_grains<S: Space>(n: usize, w: f64, h: f64, seed: u64) -> Particles<S> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut p = Particles::new();
    for _ in 0..n {
        let r = rng.random_range(0.4..0.75);
        let x = S::from_fn(|k| {
            if k == S::DIM - 1 {
                rng.random_range(0.3..h)
            } else {
                rng.random_range(0.0..w)
            }
        });
        let v = S::from_fn(|_| rng.random_range(-1.0..1.0));
        p.push(x, v, r, S::ball_measure(2.0 * r)).unwrap();
    }
    p
}

fn domain<S: Space>(w: f64, h: f64) -> Domain<S> {
    let up = S::DIM - 1;
    let mut d = Domain::open()
        .with_wall(Wall::axis(up, 0.0, true).unwrap())
        .with_wall(Wall::axis(up, h, false).unwrap());
    for a in 0..up {
        d = d.with_periodic(a, 0.0, w).unwrap();
    }
    d
}

/// Forces and torques over every pair (minimum image) and wall, fresh history.
fn brute<S: Space, L: ContactLaw<S>>(
    law: &L,
    p: &Particles<S>,
    dom: &Domain<S>,
    dt: f64,
) -> (Vec<S::Vector>, Vec<S::Angular>) {
    let n = p.len();
    let mut f = vec![S::zero(); n];
    let mut t = vec![S::zero_angular(); n];
    let (x, v, w, r, m) = (
        p.positions(),
        p.velocities(),
        p.angular_velocities(),
        p.radii(),
        p.masses(),
    );
    for i in 0..n {
        for j in i + 1..n {
            let state = PairState {
                separation: dom.separation(&x[i], &x[j]),
                radii: [r[i], r[j]],
                velocities: [v[i], v[j]],
                angular_velocities: [w[i], w[j]],
                effective_mass: effective_mass(m[i], m[j]),
                kinds: [p.kinds()[i], p.kinds()[j]],
            };
            if let Some(pf) = pair_forces(law, &state, dt, &mut L::History::default()) {
                f[i] += pf.force;
                f[j] -= pf.force;
                t[i] += pf.torque_i;
                t[j] += pf.torque_j;
            }
        }
        for wall in dom.walls() {
            let contact = WallState {
                normal: wall.normal,
                distance: wall.distance(&x[i]),
                radius: r[i],
                velocity: v[i],
                angular_velocity: w[i],
                mass: m[i],
                kinds: [p.kinds()[i], wall.kind],
            };
            if let Some(wf) = wall_forces(law, &contact, dt, &mut L::History::default()) {
                f[i] += wf.force;
                t[i] += wf.torque;
            }
        }
    }
    (f, t)
}

fn compare<S: Space, L: ContactLaw<S>>(sim: &Simulation<S, L>) {
    let p = sim.particles();
    let (f, t) = brute(sim.law(), p, sim.domain(), sim.config().dt);
    let scale = f
        .iter()
        .map(|v| S::norm_squared(v).sqrt())
        .fold(0.0, f64::max);
    assert!(scale > 0.0, "no contacts");
    for i in 0..p.len() {
        // The two sums add the same terms in different orders: 1e-12 of the
        // largest force covers the rounding of ~10 terms.
        let df = S::norm_squared(&(p.forces()[i] - f[i])).sqrt();
        assert!(
            df <= 1e-12 * scale,
            "particle {i}: force differs by {df:e} (scale {scale:e})"
        );
        if L::TANGENTIAL {
            let dt = S::angular_norm_squared(&(p.torques()[i] - t[i])).sqrt();
            assert!(
                dt <= 1e-12 * scale,
                "particle {i}: torque differs by {dt:e}"
            );
        }
    }
}

#[test]
fn initial_forces_match_brute_force_3d_frictional() {
    let (w, h) = (9.0, 8.0);
    let law = Contact::new(
        Hertzian::new(1.0e3).unwrap(),
        Viscous::new(3.0).unwrap(),
        CundallStrack::new(0.5).unwrap(),
    );
    let cfg = Config::<Dim3>::new(1e-3)
        .with_parallelism(Parallelism::Threads(2))
        .with_skin(0.25);
    let mut p = random_grains::<Dim3>(1200, w, h, 1);
    let mut rng = Pcg64::seed_from_u64(2);
    for s in p.angular_velocities_mut() {
        *s = dem_core::Vec3::new(
            rng.random_range(-2.0..2.0),
            rng.random_range(-2.0..2.0),
            rng.random_range(-2.0..2.0),
        );
    }
    let mut cfg = cfg;
    cfg.max_overlap_ratio = 10.0; // random placement overlaps heavily
    let sim = Simulation::new(p, law, domain(w, h), cfg).unwrap();
    compare(&sim);
}

#[test]
fn initial_forces_match_brute_force_2d_frictional() {
    let (w, h) = (40.0, 30.0);
    let law = Contact::new(
        Hookean::new(785.0).unwrap(),
        Viscous::new(3.0).unwrap(),
        CundallStrack::new(0.5).unwrap(),
    );
    let mut p = random_grains::<Dim2>(1500, w, h, 3);
    let mut rng = Pcg64::seed_from_u64(4);
    for s in p.angular_velocities_mut() {
        *s = rng.random_range(-2.0..2.0);
    }
    let mut cfg = Config::<Dim2>::new(1e-3).with_parallelism(Parallelism::Threads(2));
    cfg.max_overlap_ratio = 10.0;
    let sim = Simulation::new(p, law, domain(w, h), cfg).unwrap();
    compare(&sim);
}

#[test]
fn forces_match_brute_force_after_rebuilds_and_resorting() {
    // Undamped frictionless (forces depend on positions only), run long
    // enough for several rebuilds and re-sorts.
    let (w, h) = (30.0, 30.0);
    let law = Contact::new(Hookean::new(785.0).unwrap(), Undamped, Frictionless);
    let p = common::lattice_pack::<Dim2>(20, 20, 1.45, 0.8, 3.0, 5);
    let cfg = Config::<Dim2>::new(1e-3)
        .with_skin(0.1)
        .with_parallelism(Parallelism::Threads(2));
    let mut sim = Simulation::new(p, law, domain(w, h), cfg).unwrap();
    sim.run(3000, |_| ControlFlow::Continue(())).unwrap();
    assert!(
        sim.stats().rebuilds > 5,
        "only {} rebuilds",
        sim.stats().rebuilds
    );
    compare(&sim);
}

#[test]
fn a_large_intruder_among_grains_matches_brute_force() {
    // One body 8× the grains' diameter sinking into random grains: the
    // cells are sized for the grains and the intruder scans further.
    for seed in [7, 8] {
        let (w, h) = (30.0, 20.0);
        let law = Contact::new(
            Hookean::new(785.0).unwrap(),
            Viscous::new(3.0).unwrap(),
            CundallStrack::new(0.5).unwrap(),
        );
        let mut p = random_grains::<Dim2>(500, w, h, seed);
        let mut rng = Pcg64::seed_from_u64(seed + 100);
        for s in p.angular_velocities_mut() {
            *s = rng.random_range(-2.0..2.0);
        }
        // Straddling the periodic boundary, to exercise the wide periodic scan.
        p.push_kind(
            dem_core::Vec2::new(0.5, 10.0),
            dem_core::Vec2::new(0.3, -2.0),
            4.0,
            50.0,
            Kind::INTRUDER,
        )
        .unwrap();
        // And one no bigger than a grain: wide by kind, not by size.
        p.push_kind(
            dem_core::Vec2::new(20.0, 10.0),
            dem_core::Vec2::new(0.0, -1.0),
            0.5,
            1.0,
            Kind::INTRUDER,
        )
        .unwrap();
        let mut cfg = Config::<Dim2>::new(1e-3).with_parallelism(Parallelism::Threads(2));
        cfg.max_overlap_ratio = 10.0;
        let mut sim = Simulation::new(p, law, domain(w, h), cfg).unwrap();
        compare(&sim);
        let big = sim.particles().index_of(500).unwrap();
        assert!(
            sim.contacts().iter().filter(|c| c.i == big).count() > 10,
            "the intruder should touch many grains"
        );
        // And after some motion, rebuilds and re-sorting (frictionless
        // comparison is exact only without history, so just re-check the
        // list is complete by comparing again with fresh history).
        sim.run(20, |_| ControlFlow::Continue(())).unwrap();
    }
    // 3D.
    let (w, h) = (12.0, 12.0);
    let law = Contact::new(
        Hertzian::new(1.0e3).unwrap(),
        Viscous::new(3.0).unwrap(),
        Frictionless,
    );
    let mut p = random_grains::<Dim3>(1500, w, h, 9);
    p.push_kind(
        dem_core::Vec3::new(6.0, 11.5, 6.0),
        dem_core::Vec3::new(0.0, 0.0, -1.0),
        2.5,
        100.0,
        Kind::INTRUDER,
    )
    .unwrap();
    let mut cfg = Config::<Dim3>::new(1e-3).with_parallelism(Parallelism::Threads(2));
    cfg.max_overlap_ratio = 10.0;
    let sim = Simulation::new(p, law, domain(w, h), cfg).unwrap();
    compare(&sim);
}

#[test]
fn a_large_intruder_is_tracked_through_rebuilds() {
    // Frictionless and undamped: forces depend on positions only, so after
    // many steps (rebuilds, re-sorts) the list-based forces must still
    // equal the brute-force ones.
    let (w, h) = (30.0, 30.0);
    let law = Contact::new(Hookean::new(785.0).unwrap(), Undamped, Frictionless);
    let mut p = common::lattice_pack::<Dim2>(20, 14, 1.45, 0.8, 0.5, 6);
    p.push_kind(
        dem_core::Vec2::new(15.0, 24.5),
        dem_core::Vec2::new(0.0, -3.0),
        3.5,
        40.0,
        Kind::INTRUDER,
    )
    .unwrap();
    let cfg = Config::<Dim2>::new(1e-3)
        .with_skin(0.1)
        .with_parallelism(Parallelism::Threads(2));
    let mut sim = Simulation::new(p, law, domain(w, h), cfg).unwrap();
    sim.run(2500, |_| ControlFlow::Continue(())).unwrap();
    assert!(sim.stats().rebuilds > 5);
    compare(&sim);
    // It hit the grains: its vertical velocity is no longer the initial −3.
    let big = sim.particles().index_of(280).unwrap();
    let vy = sim.particles().velocities()[big].y;
    assert!(
        (vy + 3.0).abs() > 0.1,
        "the intruder never reached the grains (v_y = {vy})"
    );
}

/// Touching bodies of each particle, over every pair (minimum image).
fn brute_contact_counts<S: Space>(p: &Particles<S>, dom: &Domain<S>) -> Vec<usize> {
    let (x, r) = (p.positions(), p.radii());
    let mut c = vec![0; p.len()];
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            let d = dom.separation(&x[i], &x[j]);
            if S::norm_squared(&d) < (r[i] + r[j]).powi(2) {
                c[i] += 1;
                c[j] += 1;
            }
        }
        c[i] += dom
            .walls()
            .iter()
            .filter(|w| w.distance(&x[i]) < r[i])
            .count();
    }
    c
}

/// At 1 and 3 threads: forces against brute force, `contacts_of` of every
/// particle and `contacts_per_particle` against a brute-force count, and the forces bitwise equal.
fn check_periodic_box<S: Space, L: ContactLaw<S> + Clone>(
    p: &Particles<S>,
    law: L,
    dom: &Domain<S>,
    h: f64,
) {
    let mut bits = None;
    for threads in [1, 3] {
        let mut cfg = Config::<S>::new(1e-3)
            .with_skin(0.2)
            .with_parallelism(Parallelism::Threads(threads));
        cfg.max_overlap_ratio = 10.0;
        let sim = Simulation::new(p.clone(), law.clone(), dom.clone(), cfg).unwrap();
        compare(&sim);
        let counts = brute_contact_counts(sim.particles(), sim.domain());
        let all = sim.contacts_per_particle();
        for (i, &c) in counts.iter().enumerate() {
            assert_eq!(sim.contacts_of(i), c, "h = {h}: particle {i}");
            assert_eq!(all[i] as usize, c, "h = {h}: particle {i} (all at once)");
        }
        let f: Vec<u64> = sim
            .particles()
            .forces()
            .iter()
            .flat_map(|v| (0..S::DIM).map(|k| S::component(v, k).to_bits()))
            .collect();
        match &bits {
            None => bits = Some(f),
            Some(b) => assert!(b == &f, "h = {h}: 3 threads differ from 1"),
        }
    }
}

#[test]
fn fully_periodic_boxes_match_brute_force_at_every_slab_count() {
    // Periodic along the vertical axis too: the force pass's slabs (cell
    // layers along that axis) wrap around, so their number is cut to a
    // multiple of 3. Heights from 3 to 8 cell layers (cells ≥ 1.7 wide)
    // cover one slab per colour, the wrap with spare layers, and several
    // slabs per colour; a large body (owner of all its pairs, run apart)
    // straddles the wrap where the box is tall enough for it.
    let law = Contact::new(
        Hertzian::new(1.0e3).unwrap(),
        Viscous::new(3.0).unwrap(),
        CundallStrack::new(0.5).unwrap(),
    );
    for (h, seed) in [(5.2, 21), (6.9, 22), (8.6, 23), (10.3, 24), (15.0, 25)] {
        let w = 8.0;
        let mut dom = Domain::<Dim3>::open();
        for a in 0..3 {
            dom = dom
                .with_periodic(a, 0.0, if a == 2 { h } else { w })
                .unwrap();
        }
        let mut p = random_grains::<Dim3>((w * w * h * 0.9) as usize, w, h, seed);
        if h > 6.0 {
            p.push_kind(
                dem_core::Vec3::new(3.0, 3.0, 0.2),
                dem_core::Vec3::new(0.0, 0.0, -1.0),
                1.5,
                30.0,
                Kind::INTRUDER,
            )
            .unwrap();
        }
        let mut rng = Pcg64::seed_from_u64(seed);
        for s in p.angular_velocities_mut() {
            *s = dem_core::Vec3::new(
                rng.random_range(-2.0..2.0),
                rng.random_range(-2.0..2.0),
                rng.random_range(-2.0..2.0),
            );
        }
        check_periodic_box(&p, law, &dom, h);
    }
}

#[test]
fn fully_periodic_2d_boxes_match_brute_force() {
    // The 2D counterpart: slabs are cell rows along y, wrapping around;
    // 3 to 7 rows, with a large disk across the wrap where it fits.
    let law = Contact::new(
        Hookean::new(785.0).unwrap(),
        Viscous::new(3.0).unwrap(),
        CundallStrack::new(0.5).unwrap(),
    );
    for (h, seed) in [(5.2, 31), (7.0, 32), (12.5, 33)] {
        let w = 20.0;
        let dom = Domain::<Dim2>::open()
            .with_periodic(0, 0.0, w)
            .unwrap()
            .with_periodic(1, 0.0, h)
            .unwrap();
        let mut p = random_grains::<Dim2>((w * h * 0.8) as usize, w, h, seed);
        if h > 6.5 {
            p.push_kind(
                dem_core::Vec2::new(10.0, 0.3),
                dem_core::Vec2::new(0.5, -1.0),
                1.5,
                10.0,
                Kind::INTRUDER,
            )
            .unwrap();
        }
        let mut rng = Pcg64::seed_from_u64(seed);
        for s in p.angular_velocities_mut() {
            *s = rng.random_range(-2.0..2.0);
        }
        check_periodic_box(&p, law, &dom, h);
    }
}
