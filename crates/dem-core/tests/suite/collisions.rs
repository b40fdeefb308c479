//! Binary collisions against their closed forms.

use std::f64::consts::PI;
use std::ops::ControlFlow;

use contact_laws::{
    Contact, Frictionless, HertzViscous, Hertzian, Hookean, NormalDamping, NormalLaw, PowerLaw,
    RestitutionDashpot, Undamped, Viscous, binary_collision, pair_diameter,
};
use dem_core::{Config, ContactLaw, Dim2, Dim3, Domain, Parallelism, Particles, Simulation, Space};

struct Collision {
    contact_time: f64,
    restitution: f64,
    max_overlap: f64,
}

/// Two grains of radius `r`, mass `m`, touching at t = 0 and approaching at
/// relative speed `v0` along x. The contact time is found by linear
/// interpolation of the overlap at its end (start is exact: δ(0) = 0), the
/// restitution from the velocities after separation.
fn collide<S: Space, L: ContactLaw<S>>(law: L, r: f64, m: f64, v0: f64, dt: f64) -> Collision {
    let mut p = Particles::<S>::new();
    let e0 = S::from_fn(|k| if k == 0 { 1.0 } else { 0.0 });
    p.push(S::zero(), e0 * (0.5 * v0), r, m).unwrap();
    p.push(e0 * (2.0 * r), e0 * (-0.5 * v0), r, m).unwrap();
    let mut cfg = Config::<S>::new(dt)
        .with_skin(0.2 * r)
        .with_parallelism(Parallelism::Sequential);
    // Collisions at v ≈ v_b overlap by more than half a diameter.
    cfg.max_overlap_ratio = 2.0;
    let mut sim = Simulation::new(p, law, Domain::open(), cfg).unwrap();
    let overlap = |s: &Simulation<S, L>| {
        let x = s.particles().positions();
        2.0 * r - S::norm_squared(&(x[0] - x[1])).sqrt()
    };
    let mut last = (0.0, 0.0); // (time, overlap) of the last in-contact step
    let mut max_overlap: f64 = 0.0;
    let mut end = None;
    sim.run(1_000_000, |s| {
        let d = overlap(s);
        if d > 0.0 {
            last = (s.time(), d);
            max_overlap = max_overlap.max(d);
            ControlFlow::Continue(())
        } else {
            // Interpolate the zero crossing between the last two samples.
            let (t1, d1) = last;
            end = Some(t1 + (s.time() - t1) * d1 / (d1 - d));
            ControlFlow::Break(())
        }
    })
    .unwrap();
    let ids = sim.particles().ids().to_vec();
    let v = sim.particles().velocities();
    let (a, b) = if ids[0] == 0 { (0, 1) } else { (1, 0) };
    let v_rel = S::component(&v[a], 0) - S::component(&v[b], 0);
    Collision {
        contact_time: end.unwrap(),
        restitution: -v_rel / v0,
        max_overlap,
    }
}

#[test]
fn hookean_undamped_contact_time_is_pi_sqrt_m_over_k() {
    // 2D and 3D: t_c = π sqrt(m_eff/k), e = 1. At dt = t_c/50 velocity
    // Verlet's phase error is (ω dt)²/24 ≈ 2e-4 relative: 0.5 % is ample.
    let (r, m, k): (f64, f64, f64) = (0.5, 0.785, 785.0);
    let t_c = PI * (0.5 * m / k).sqrt();
    let c = collide::<Dim2, _>(
        Contact::new(Hookean::new(k).unwrap(), Undamped, Frictionless),
        r,
        m,
        0.1,
        t_c / 50.0,
    );
    assert!(
        (c.contact_time / t_c - 1.0).abs() < 5e-3,
        "2D t_c: {} vs {t_c}",
        c.contact_time
    );
    assert!(
        (c.restitution - 1.0).abs() < 5e-3,
        "2D e: {}",
        c.restitution
    );
    // 3D Hookean: k = E* d_ij.
    let k3 = 785.0 * pair_diameter(r, r);
    let t3 = PI * (0.5 * m / k3).sqrt();
    let c = collide::<Dim3, _>(
        Contact::new(Hookean::new(785.0).unwrap(), Undamped, Frictionless),
        r,
        m,
        0.1,
        t3 / 50.0,
    );
    assert!(
        (c.contact_time / t3 - 1.0).abs() < 5e-3,
        "3D t_c: {} vs {t3}",
        c.contact_time
    );
    assert!(
        (c.restitution - 1.0).abs() < 5e-3,
        "3D e: {}",
        c.restitution
    );
}

#[test]
fn hookean_damped_contact_time_and_restitution() {
    // Damped: t_c = π/ω, ω = sqrt(k/m_eff − γ²/4), e = exp(−γ t_c/2).
    //
    // Contact time: velocity Verlet with the predicted velocity in the
    // dashpot is second order, so at dt = t_c/50 the error is ~1e-4; 0.5 %
    // is the requirement.
    //
    // Restitution tolerance. The contact ends while the dashpot pulls
    // (f = −γ m v at δ = 0) and the step that straddles δ = 0 applies that
    // force for the wrong fraction of a step: the exit velocity is off by at
    // most one step of it, |Δe|/e ≤ γ dt, with a sign and size that depend on
    // where δ = 0 falls inside the step. At dt = t_c/50 that bound is 0.4 %
    // for e = 0.9, 1.4 % for e = 0.7 and 2.8 % for e = 0.5. We assert the
    // bound (+0.1 % for the O(dt²) part) and report the measured error.
    let (r, m, k): (f64, f64, f64) = (0.5, 0.785, 785.0);
    let m_eff = 0.5 * m;
    for e in [0.9, 0.7, 0.5] {
        let damping = Viscous::from_restitution_linear(e, k, m_eff).unwrap();
        let g = damping.gamma_n;
        let omega = (k / m_eff - 0.25 * g * g).sqrt();
        let t_c = PI / omega;
        let dt = t_c / 50.0;
        let c = collide::<Dim2, _>(
            Contact::new(Hookean::new(k).unwrap(), damping, Frictionless),
            r,
            m,
            0.1,
            dt,
        );
        let t_err = c.contact_time / t_c - 1.0;
        let err = (c.restitution / e - 1.0).abs();
        let bound = g * dt + 1e-3;
        eprintln!(
            "e = {e}: contact-time error {t_err:.2e}, restitution error {err:.2e} (bound γ dt + 1e-3 = {bound:.2e})"
        );
        assert!(
            t_err.abs() < 5e-3,
            "e = {e}: t_c {} vs {t_c}",
            c.contact_time
        );
        assert!(err < bound, "e = {e}: measured {}", c.restitution);
    }
}

#[test]
fn hertzian_contact_time_is_2_943_delta_max_over_v() {
    // f = E* sqrt(d) δ^{3/2}: energy balance ½ m v² = (2/5) E* sqrt(d) δ_max^{5/2},
    // and t_c = 2 δ_max/v ∫₀¹ dx/sqrt(1 − x^{5/2}) = 2.9432 δ_max/v.
    // Step: a fiftieth of the expected contact time.
    let (r, m, e_star): (f64, f64, f64) = (0.5, 0.52, 1.0e4);
    let d = pair_diameter(r, r);
    for v in [0.01, 0.3, 3.0] {
        let m_eff = 0.5 * m;
        let delta_max = (1.25 * m_eff * v * v / (e_star * d.sqrt())).powf(0.4);
        let t_c = 2.9432 * delta_max / v;
        let c = collide::<Dim3, _>(
            Contact::new(Hertzian::new(e_star).unwrap(), Undamped, Frictionless),
            r,
            m,
            v,
            t_c / 50.0,
        );
        assert!(
            (c.contact_time / t_c - 1.0).abs() < 1e-2,
            "v = {v}: {} vs {t_c}",
            c.contact_time
        );
        // The sampled peak lies within (ω dt)² of δ_max.
        assert!((c.max_overlap / delta_max - 1.0).abs() < 5e-3);
        assert!((c.restitution - 1.0).abs() < 5e-3);
    }
}

/// The engine's restitution of two unit spheres (E* = 1e4, ρ = 1) at
/// relative speed `ratio · v_b`, at dt = 1/50 of the ODE's contact time,
/// with the ODE's restitution and the error bound of the engine's.
///
/// Bound: as for the Hookean dashpot above, the step that straddles the
/// exit applies the dashpot for the wrong fraction of a step, an error in
/// `e` of at most `(η/m_eff) dt` relative; we take `η` at the largest
/// overlap (the dashpot's largest rate) and add 1e-3 for the O(dt²) part.
/// Measured, the error is first order in dt (it halves with dt).
fn engine_restitution<N: NormalLaw, D: NormalDamping>(
    law: N,
    damping: D,
    ratio: f64,
) -> (f64, f64, f64) {
    let (r, m) = (0.5, Dim3::ball_measure(1.0));
    let m_eff = 0.5 * m;
    let v = ratio * 1.0e4f64.sqrt();
    let ode = binary_collision::<Dim3, _>(&law, &damping, 1.0, m_eff, v);
    let dt = ode.duration / 50.0;
    let at_max = contact_laws::DampingInput {
        overlap: ode.max_overlap,
        pair_diameter: 1.0,
        effective_mass: m_eff,
        stiffness: law.secant_stiffness::<Dim3>(ode.max_overlap, 1.0),
    };
    let bound = damping.coefficient(&at_max) / m_eff * dt + 1e-3;
    let got = collide::<Dim3, _>(Contact::new(law, damping, Frictionless), r, m, v, dt).restitution;
    (got, ode.restitution, bound)
}

#[test]
fn restitution_dashpot_holds_e_at_every_speed_in_the_engine() {
    // The Tsuji-form dashpot's restitution is independent of the impact
    // speed (the scaling argument in its docs). In the engine, from
    // v/v_b = 1e-3 to 1, for Hertz and for α = 1.25 and 2: the spread over
    // speeds is below 1 % (the requirement; measured ~1e-12: the
    // integrator at a fixed fraction of t_c is scale-invariant too), and
    // the offset from the calibrated e within the one-step bound.
    let ratios = [1e-3, 1e-2, 0.1, 1.0];
    for alpha in [1.5, 1.25, 2.0] {
        let e = 0.5;
        let d = RestitutionDashpot::from_restitution(alpha, e).unwrap();
        let runs: Vec<(f64, f64, f64)> = ratios
            .iter()
            .map(|&q| {
                if alpha == 1.5 {
                    engine_restitution(Hertzian::new(1.0e4).unwrap(), d, q)
                } else {
                    engine_restitution(PowerLaw::new(1.0e4, alpha).unwrap(), d, q)
                }
            })
            .collect();
        let got: Vec<f64> = runs.iter().map(|r| r.0).collect();
        eprintln!("α = {alpha}: e at v/v_b = {ratios:?}: {got:?}");
        let (lo, hi) = got
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &g| (a.min(g), b.max(g)));
        assert!(
            hi / lo - 1.0 < 1e-2,
            "α = {alpha}: e spreads over {lo} … {hi}"
        );
        for (q, &(g, ode, bound)) in ratios.iter().zip(&runs) {
            assert!((ode - e).abs() < 1e-5, "ODE at {q}: {ode}");
            assert!(
                (g / e - 1.0).abs() < bound,
                "α = {alpha}, v/v_b = {q}: e = {g}, bound {bound}"
            );
        }
    }
}

#[test]
fn the_other_dashpots_drift_with_speed_in_the_engine() {
    // Calibrated at v = 0.1 v_b to e = 0.5: under Hertz the constant-rate
    // dashpot's e rises with speed, the LAMMPS-Hertz one's falls; the
    // engine follows the ODE at each speed within the one-step bound.
    let law = Hertzian::new(1.0e4).unwrap();
    let m_eff = 0.5 * Dim3::ball_measure(1.0);
    let v_ref = 0.1 * 1.0e4f64.sqrt();
    let viscous = Viscous::from_restitution::<Dim3, _>(&law, 0.5, 1.0, m_eff, v_ref).unwrap();
    let lammps = HertzViscous::from_restitution::<Dim3, _>(&law, 0.5, 1.0, m_eff, v_ref).unwrap();
    let mut rows = Vec::new();
    for q in [1e-3, 0.1, 1.0] {
        let (ev, ode_v, bound_v) = engine_restitution(law, viscous, q);
        let (el, ode_l, bound_l) = engine_restitution(law, lammps, q);
        assert!(
            (ev / ode_v - 1.0).abs() < bound_v,
            "viscous at {q}: {ev} vs {ode_v}"
        );
        assert!(
            (el / ode_l - 1.0).abs() < bound_l,
            "hertz-viscous at {q}: {el} vs {ode_l}"
        );
        rows.push((q, ode_v, ode_l));
    }
    eprintln!("(v/v_b, e viscous, e hertz-viscous) from the ODE: {rows:?}");
    assert!(rows[0].1 < rows[1].1 && rows[1].1 < rows[2].1);
    assert!(rows[0].2 > rows[1].2 && rows[1].2 > rows[2].2);
}
