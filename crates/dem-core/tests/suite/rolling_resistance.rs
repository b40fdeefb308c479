//! Rolling resistance against its closed form: a ball rolling without slip
//! on a floor, held back by the rolling slider's torque `μ_r f_n R` (R = r
//! against a wall), decelerates uniformly at
//! `a = μ_r g r² m/(I + m r²)`: `μ_r g/1.4` for a sphere, `μ_r g/1.5` for a
//! disk; and without rolling resistance it keeps its speed.

use std::ops::ControlFlow;

use contact_laws::{Contact, CundallStrack, Hertzian, RollingResistance, Viscous, WithRolling};
use dem_core::{Config, Dim2, Dim3, Domain, Parallelism, Particles, Simulation, Space, Wall};

/// Rolls a ball of radius 0.5 (density 1) at speed `v0` on a floor under
/// g = 1 and returns its speed every step until `t_end`, after the first
/// `skip` time units (the normal and tangential springs settle in).
fn roll<S: Space>(mu_r: f64, v0: f64, t_end: f64) -> Vec<(f64, f64)> {
    let (r, g, e_star) = (0.5, 1.0, 1.0e4);
    let m = S::ball_measure(2.0 * r);
    // Resting overlap against the wall (pair diameter 4r), so the ball
    // starts with its weight carried.
    let d_w = 4.0 * r;
    let scale = if S::DIM == 3 { d_w * d_w } else { d_w };
    let delta = d_w * (m * g / (e_star * scale)).powf(2.0 / 3.0);
    let mut p = Particles::<S>::new();
    let x0 = S::from_fn(|k| if k == S::DIM - 1 { r - delta } else { 0.0 });
    p.push(x0, S::from_fn(|k| if k == 0 { v0 } else { 0.0 }), r, m)
        .unwrap();
    // Spin for rolling without slip along +x: ω × (−r n) = −v.
    let spin = S::angular_from_fn(|k| {
        if S::DIM == 3 {
            if k == 1 { v0 / r } else { 0.0 }
        } else {
            -v0 / r
        }
    });
    p.angular_velocities_mut()[0] = spin;
    let omega_n = (1.5 * g / delta).sqrt();
    let law = WithRolling::new(
        Contact::new(
            Hertzian::new(e_star).unwrap(),
            Viscous::new(omega_n).unwrap(),
            CundallStrack::with_parameters(0.5, 2.0 / 7.0, omega_n).unwrap(),
        ),
        RollingResistance::new(100.0, 1.0, mu_r).unwrap(),
    );
    let dt = 0.02 / omega_n;
    let cfg = Config::<S>::new(dt)
        .with_gravity(S::from_fn(|k| if k == S::DIM - 1 { -g } else { 0.0 }))
        .with_parallelism(Parallelism::Sequential);
    let floor = Domain::open().with_wall(Wall::axis(S::DIM - 1, 0.0, true).unwrap());
    let mut sim = Simulation::new(p, law, floor, cfg).unwrap();
    let mut out = Vec::new();
    sim.run(u64::MAX, |s| {
        out.push((s.time(), S::component(&s.particles().velocities()[0], 0)));
        if s.time() < t_end {
            ControlFlow::Continue(())
        } else {
            ControlFlow::Break(())
        }
    })
    .unwrap();
    out
}

/// Least-squares slope of `v(t)` over `t ∈ [from, to]`.
fn slope(samples: &[(f64, f64)], from: f64, to: f64) -> f64 {
    let s: Vec<_> = samples
        .iter()
        .filter(|(t, _)| *t >= from && *t <= to)
        .collect();
    let n = s.len() as f64;
    let (mt, mv) = (
        s.iter().map(|x| x.0).sum::<f64>() / n,
        s.iter().map(|x| x.1).sum::<f64>() / n,
    );
    let cov: f64 = s.iter().map(|x| (x.0 - mt) * (x.1 - mv)).sum();
    let var: f64 = s.iter().map(|x| (x.0 - mt) * (x.0 - mt)).sum();
    cov / var
}

#[test]
fn rolling_slider_decelerates_a_ball_at_the_closed_form_rate() {
    // Tolerance 2 %: the rolling torque follows the total normal force,
    // which rings around m g at the contact's (damped) frequency; the fit
    // over many periods averages it out to well below that.
    let (mu_r, v0) = (0.1, 0.5);
    for (dim, expected) in [(3, mu_r / 1.4), (2, mu_r / 1.5)] {
        let stop = v0 / expected;
        let v = if dim == 3 {
            roll::<Dim3>(mu_r, v0, 0.6 * stop)
        } else {
            roll::<Dim2>(mu_r, v0, 0.6 * stop)
        };
        let a = -slope(&v, 0.1 * stop, 0.5 * stop);
        eprintln!("{dim}D: deceleration {a:.6} (closed form {expected:.6})");
        assert!(
            (a / expected - 1.0).abs() < 2e-2,
            "{dim}D: deceleration {a} vs μ_r g/(1 + I/mr²) = {expected}"
        );
    }
}

#[test]
fn without_rolling_resistance_a_ball_keeps_rolling() {
    let v = roll::<Dim3>(0.0, 0.5, 10.0);
    let a = slope(&v, 1.0, 10.0);
    eprintln!("no rolling resistance: dv/dt = {a:.2e}");
    // Below 1 % of the rate μ_r = 0.1 would give.
    assert!(a.abs() < 1e-2 * 0.1 / 1.4, "drift {a}");
}
