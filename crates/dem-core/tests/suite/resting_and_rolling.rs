//! A grain resting on a wall, and a grain sliding into rolling.

use std::f64::consts::PI;
use std::ops::ControlFlow;

use contact_laws::{Contact, CundallStrack, Frictionless, Hertzian, Hookean, Viscous};
use dem_core::{Config, Dim2, Dim3, Domain, Parallelism, Particles, Simulation, Space, Wall};

fn floor<S: Space>() -> Domain<S> {
    Domain::open().with_wall(Wall::axis(S::DIM - 1, 0.0, true).unwrap())
}

fn up<S: Space>(x: f64) -> S::Vector {
    S::from_fn(|k| if k == S::DIM - 1 { x } else { 0.0 })
}

fn along_x<S: Space>(x: f64) -> S::Vector {
    S::from_fn(|k| if k == 0 { x } else { 0.0 })
}

#[test]
fn grain_on_a_wall_settles_to_mg_over_k() {
    // 2D Hookean: δ = m g/K. The dashpot removes the bounce; after 40 damped
    // periods the residual oscillation is e^{-40π·0.2} ≈ 1e-11 of the drop.
    let (k, r, m, g) = (785.0, 0.5, PI / 4.0, 0.1);
    let mut p = Particles::<Dim2>::new();
    p.push(up::<Dim2>(r + 0.01), Dim2::zero(), r, m).unwrap();
    let t_c = PI * (m / k).sqrt();
    let damping = Viscous::from_restitution_linear(0.5, k, m).unwrap();
    let law = Contact::new(Hookean::new(k).unwrap(), damping, Frictionless);
    let cfg = Config::new(t_c / 50.0)
        .with_gravity(up::<Dim2>(-g))
        .with_parallelism(Parallelism::Sequential);
    let mut sim = Simulation::new(p, law, floor(), cfg).unwrap();
    sim.run(50 * 80, |_| ControlFlow::Continue(())).unwrap();
    let overlap = r - sim.particles().positions()[0].y;
    let expected = m * g / k;
    assert!(
        (overlap / expected - 1.0).abs() < 1e-6,
        "{overlap} vs {expected}"
    );
    // The recorded contact force balances the weight.
    assert!((sim.particles().forces()[0].y / (m * g) - 1.0).abs() < 1e-6);
}

#[test]
fn sphere_on_a_wall_settles_to_the_hertz_overlap() {
    // 3D Hertz against a wall (pair diameter 2d):
    // m g = E* d_w² (δ/d_w)^{3/2} ⇒ δ = d_w (m g/(E* d_w²))^{2/3}.
    let (e_star, r, m, g): (f64, f64, f64, f64) = (1.0e4, 0.5, PI / 6.0, 1.0);
    let d_w = 4.0 * r;
    let expected = d_w * (m * g / (e_star * d_w * d_w)).powf(2.0 / 3.0);
    let mut p = Particles::<Dim3>::new();
    p.push(up::<Dim3>(r + 0.01), Dim3::zero(), r, m).unwrap();
    // Hertz stiffness at the final overlap sets the period: k = 1.5 m g/δ.
    let omega = (1.5 * g / expected).sqrt();
    let law = Contact::new(
        Hertzian::new(e_star).unwrap(),
        Viscous::new(0.5 * omega).unwrap(),
        Frictionless,
    );
    let cfg = Config::new(PI / omega / 50.0)
        .with_gravity(up::<Dim3>(-g))
        .with_parallelism(Parallelism::Sequential);
    let mut sim = Simulation::new(p, law, floor(), cfg).unwrap();
    sim.run(50 * 200, |_| ControlFlow::Continue(())).unwrap();
    let overlap = r - sim.particles().positions()[0].z;
    assert!(
        (overlap / expected - 1.0).abs() < 1e-6,
        "{overlap} vs {expected}"
    );
}

/// A grain launched sliding at `v0` with no spin on a frictional floor.
/// Returns (v, ω r) averaged over the last second of a 3 s run.
fn slide_then_roll<S: Space>() -> (f64, f64, f64) {
    let (k, r, m, g, mu, v0) = (1.0e4, 0.5, 1.0, 1.0, 0.5, 0.5);
    let wall_k = if S::DIM == 2 {
        k
    } else {
        k * 4.0 * r /* wall pair diameter 2d */
    };
    let delta = m * g / wall_k;
    let mut p = Particles::<S>::new();
    p.push(up::<S>(r - delta), along_x::<S>(v0), r, m).unwrap();
    let t_c = PI * (m / wall_k).sqrt();
    let dt = t_c / 50.0;
    // Normal dashpot at e = 0.5; a tangential dashpot damps the stick-slip
    // ringing of the tangential spring once rolling starts (it acts on the
    // slip velocity only, so it does not brake pure rolling).
    let damping = Viscous::from_restitution_linear(0.5, wall_k, m).unwrap();
    let law = Contact::new(
        Hookean::new(k).unwrap(),
        damping,
        CundallStrack::with_parameters(mu, 2.0 / 7.0, damping.gamma_n).unwrap(),
    );
    let cfg = Config::new(dt)
        .with_gravity(up::<S>(-g))
        .with_parallelism(Parallelism::Sequential);
    let mut sim = Simulation::new(p, law, floor(), cfg).unwrap();
    let total = (3.0 / dt) as u64;
    let (mut v_sum, mut w_sum, mut n) = (0.0, 0.0, 0.0);
    sim.run(total, |s| {
        if s.step_count() > total * 2 / 3 {
            let p = s.particles();
            v_sum += S::component(&p.velocities()[0], 0);
            // Spin about the axis that rolls along +x: −ω_z in 2D, ω_y in 3D.
            let w = p.angular_velocities()[0];
            w_sum += spin_along_x::<S>(&w) * r;
            n += 1.0;
        }
        ControlFlow::Continue(())
    })
    .unwrap();
    (v_sum / n, w_sum / n, v0)
}

fn spin_along_x<S: Space>(w: &S::Angular) -> f64 {
    // The contact point at −r·up moves at v + ω × (−r up) = v − r (ω × up):
    // rolling along +x means r (ω × up)_x = v.
    let v = S::spin_velocity(w, &up::<S>(1.0));
    S::component(&v, 0)
}

#[test]
fn disk_reaches_rolling_at_two_thirds_v0() {
    // Sliding friction μ m g decelerates the centre and spins the disk up
    // (I = ½ m r²) until v = ω r = v0/(1 + m r²/I) = 2/3 v0. Momentum of the
    // contact point is exchanged through the tangential spring, so the end
    // state has a small elastic ringing; averaged over 1 s it is < 0.1 %.
    let (v, wr, v0) = slide_then_roll::<Dim2>();
    assert!((v / (2.0 / 3.0 * v0) - 1.0).abs() < 5e-3, "v = {v}");
    assert!((wr / v - 1.0).abs() < 5e-3, "ω r = {wr}, v = {v}");
}

#[test]
fn sphere_reaches_rolling_at_five_sevenths_v0() {
    // I = ⅖ m r² ⇒ v = v0/(1 + m r²/I) = v0/(1 + 5/2) = 5/7 v0.
    let (v, wr, v0) = slide_then_roll::<Dim3>();
    assert!((v / (5.0 / 7.0 * v0) - 1.0).abs() < 5e-3, "v = {v}");
    assert!((wr / v - 1.0).abs() < 5e-3, "ω r = {wr}, v = {v}");
}
