//! The stability monitor and input validation.

use std::ops::ControlFlow;

use contact_laws::{Contact, Frictionless, Hookean, Undamped};
use dem_core::{Config, DemError, Dim2, Domain, Parallelism, Particles, Simulation, Vec2};

type Law = Contact<Hookean, Undamped, Frictionless>;

fn law() -> Law {
    Contact::new(Hookean::new(100.0).unwrap(), Undamped, Frictionless)
}

fn pair(gap: f64, speed: f64) -> Particles<Dim2> {
    let mut p = Particles::new();
    p.push(Vec2::new(0.0, 0.0), Vec2::new(speed, 0.0), 0.5, 1.0)
        .unwrap();
    p.push(Vec2::new(1.0 + gap, 0.0), Vec2::new(-speed, 0.0), 0.5, 1.0)
        .unwrap();
    p
}

#[test]
fn excessive_initial_overlap_is_reported_with_ids() {
    let err = Simulation::new(pair(-0.6, 0.0), law(), Domain::open(), Config::new(1e-3))
        .err()
        .unwrap();
    match err {
        DemError::Unstable {
            step,
            quantity,
            value,
            ids,
            ..
        } => {
            assert_eq!(step, 0);
            assert!(quantity.contains("overlap"));
            assert!((value - 0.6).abs() < 1e-12);
            assert_eq!(ids, vec![0, 1]);
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn a_timestep_far_too_large_stops_the_run_instead_of_exploding() {
    // A compressed periodic chain of 10 grains (spacing 0.95 d, so every
    // grain touches both neighbours) with slightly perturbed velocities. The
    // chain's fastest mode has ω = 2 sqrt(k/m) = 20; dt = 0.2 gives ω dt = 4,
    // past velocity Verlet's stability limit of 2, so the perturbation grows
    // exponentially. The monitor must stop the run at the step where an
    // overlap passes half a diameter, with that step's finite state in place.
    let mut p = Particles::<Dim2>::new();
    for k in 0..10u32 {
        let v = if k.is_multiple_of(2) { 1e-3 } else { -1e-3 };
        p.push(Vec2::new(0.95 * k as f64, 0.0), Vec2::new(v, 0.0), 0.5, 1.0)
            .unwrap();
    }
    let domain = Domain::open().with_periodic(0, 0.0, 9.5).unwrap();
    let cfg = Config::new(0.2).with_parallelism(Parallelism::Sequential);
    let mut sim = Simulation::new(p, law(), domain, cfg).unwrap();
    let err = sim.run(1000, |_| ControlFlow::Continue(())).unwrap_err();
    let DemError::Unstable {
        step, value, limit, ..
    } = err
    else {
        panic!("{err:?}")
    };
    assert!(value > limit);
    assert_eq!(sim.step_count(), step);
    assert!(
        sim.particles()
            .positions()
            .iter()
            .all(|x| x.iter().all(|c| c.is_finite()))
    );
    assert!(err_message_is_readable(&DemError::Unstable {
        step,
        time: 0.0,
        quantity: "q",
        value,
        limit,
        ids: vec![1]
    }));
}

fn err_message_is_readable(e: &DemError) -> bool {
    let s = e.to_string();
    s.contains("step") && s.contains("particle id")
}

#[test]
fn non_finite_state_is_reported() {
    let cfg = Config::new(1e-3).with_parallelism(Parallelism::Sequential);
    let mut sim = Simulation::new(pair(0.5, 0.0), law(), Domain::open(), cfg).unwrap();
    {
        let mut p = sim.particles_mut();
        let i = p.index_of(1).unwrap();
        p.velocities_mut()[i] = Vec2::new(f64::NAN, 0.0);
    }
    let err = sim.step().unwrap_err();
    let DemError::Unstable { ids, quantity, .. } = err else {
        panic!("{err:?}")
    };
    assert_eq!(ids, vec![1]);
    assert!(quantity.contains("finite"));
}

#[test]
fn bad_configuration_is_rejected_with_the_field_name() {
    let cases: [(Config<Dim2>, &str); 4] = [
        (Config::new(0.0), "dt"),
        (Config::new(f64::NAN), "dt"),
        (Config::new(1e-3).with_skin(-1.0), "skin"),
        (
            Config::new(1e-3).with_gravity(Vec2::new(0.0, f64::INFINITY)),
            "gravity",
        ),
    ];
    for (cfg, field) in cases {
        let err = Simulation::new(pair(0.5, 0.0), law(), Domain::open(), cfg)
            .err()
            .unwrap();
        match err {
            DemError::InvalidParameter { field: f, .. } => assert_eq!(f, field),
            other => panic!("{other:?}"),
        }
    }
    let small_box = Domain::<Dim2>::open().with_periodic(0, 0.0, 2.0).unwrap();
    let err = Simulation::new(pair(0.5, 0.0), law(), small_box, Config::new(1e-3))
        .err()
        .unwrap();
    assert!(err.to_string().contains("periodic length"), "{err}");
    assert!(Domain::<Dim2>::open().with_periodic(0, 1.0, 1.0).is_err());
    assert!(Domain::<Dim2>::open().with_periodic(5, 0.0, 1.0).is_err());
    let mut p = Particles::<Dim2>::new();
    assert!(matches!(
        p.push(Vec2::zeros(), Vec2::zeros(), 0.5, 0.0),
        Err(DemError::InvalidParameter { field: "mass", .. })
    ));
    assert!(matches!(
        p.push(Vec2::new(f64::NAN, 0.0), Vec2::zeros(), 0.5, 1.0),
        Err(DemError::InvalidParameter {
            field: "position",
            ..
        })
    ));
}

#[test]
fn vtk_snapshots_hold_every_particle_and_a_balanced_stress() {
    // Two grains pressed together: each carries the stress of one contact,
    // σ = r ⊗ f / V with r along −n for the first grain, so σ_xx < 0
    // (compression) and the tensor is symmetric for central forces.
    let mut p = pair(-0.02, 0.0);
    p.push(Vec2::new(5.0, 5.0), Vec2::zeros(), 0.5, 1.0)
        .unwrap();
    let sim = Simulation::new(p, law(), Domain::open(), Config::new(1e-3)).unwrap();
    let stress = dem_core::snapshot::particle_stress(&sim);
    let i = sim.particles().index_of(0).unwrap();
    let f = 100.0 * 0.02;
    let expected = -(0.5 - 0.01) * f / (std::f64::consts::PI * 0.25);
    assert!((stress[i][0] - expected).abs() < 1e-12, "{:?}", stress[i]);
    assert!(stress[i][1].abs() < 1e-12 && stress[i][3].abs() < 1e-12);
    assert_eq!(stress[sim.particles().index_of(2).unwrap()], [0.0; 9]);
    let dir = std::env::temp_dir().join(format!("dem-core-vtk-{}", std::process::id()));
    let path = dir.join("snap.vtk");
    dem_core::snapshot::write_vtk(&sim, &path, "test").unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("# vtk DataFile Version 3.0"));
    assert!(
        text.contains("POINTS 3 double")
            && text.contains("TENSORS stress double")
            && text.contains("VECTORS force double")
    );
    std::fs::remove_dir_all(dir).unwrap();
}
