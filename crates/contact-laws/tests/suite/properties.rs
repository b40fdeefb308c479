//! Property tests of the contact laws (proptest).
//!
//! Tolerances: force laws are compared with their closed forms (written with
//! `powf`) to 1e-12 relative — a few ulps of a handful of operations; vector
//! identities (third law, symmetries) hold to 1e-12 of the force scale since
//! they mix O(10) rounded products. The force scale is the largest force
//! term, not the net force, which a dashpot can nearly cancel
//! (`common::force_scale`).

use contact_laws::*;
use nalgebra::{Matrix3, Rotation2, Rotation3};
use proptest::prelude::*;

use crate::common;

const REL: f64 = 1e-12;

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= REL * scale.max(f64::MIN_POSITIVE)
}

fn vec3() -> impl Strategy<Value = Vec3> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn vec2() -> impl Strategy<Value = Vec2> {
    (-1.0..1.0f64, -1.0..1.0f64).prop_map(|(x, y)| Vec2::new(x, y))
}

/// A touching 3D pair: direction, radii, overlap fraction, speeds.
fn pair3() -> impl Strategy<Value = PairState<Dim3>> {
    (
        vec3(),
        0.2..2.0f64,
        0.2..2.0f64,
        0.0001..0.99f64,
        vec3(),
        vec3(),
        vec3(),
        vec3(),
        0.1..5.0f64,
    )
        .prop_filter("non-degenerate direction", |t| t.0.norm() > 1e-3)
        .prop_map(|(dir, ri, rj, frac, vi, vj, wi, wj, m)| {
            let n = dir.normalize();
            // Overlap up to 99 % of the smaller radius.
            let overlap = frac * ri.min(rj);
            PairState {
                separation: n * (ri + rj - overlap),
                radii: [ri, rj],
                velocities: [vi * 3.0, vj * 3.0],
                angular_velocities: [wi * 3.0, wj * 3.0],
                effective_mass: m,
                kinds: [Kind::GRAIN; 2],
            }
        })
}

fn pair2() -> impl Strategy<Value = PairState<Dim2>> {
    (
        vec2(),
        0.2..2.0f64,
        0.2..2.0f64,
        0.0001..0.99f64,
        vec2(),
        vec2(),
        -3.0..3.0f64,
        -3.0..3.0f64,
        0.1..5.0f64,
    )
        .prop_filter("non-degenerate direction", |t| t.0.norm() > 1e-3)
        .prop_map(|(dir, ri, rj, frac, vi, vj, wi, wj, m)| {
            let n = dir.normalize();
            let overlap = frac * ri.min(rj);
            PairState {
                separation: n * (ri + rj - overlap),
                radii: [ri, rj],
                velocities: [vi * 3.0, vj * 3.0],
                angular_velocities: [wi, wj],
                effective_mass: m,
                kinds: [Kind::GRAIN; 2],
            }
        })
}

fn frictional(mu: f64, gamma: f64) -> Contact<Hertzian, Viscous, CundallStrack> {
    Contact::new(
        Hertzian::new(1.0e3).unwrap(),
        Viscous::new(gamma).unwrap(),
        CundallStrack::with_parameters(mu, 2.0 / 7.0, 0.3 * gamma).unwrap(),
    )
}

fn hooke_frictional(mu: f64, gamma: f64) -> Contact<Hookean, Viscous, CundallStrack> {
    Contact::new(
        Hookean::new(785.0).unwrap(),
        Viscous::new(gamma).unwrap(),
        CundallStrack::with_parameters(mu, 2.0 / 7.0, 0.3 * gamma).unwrap(),
    )
}

/// The closed form `E d^(D-1) (δ/d)^α` with `powf`.
fn closed_form(dim: usize, modulus: f64, alpha: f64, overlap: f64, d: f64) -> f64 {
    modulus * d.powi(dim as i32 - 1) * (overlap / d).powf(alpha)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn no_force_without_overlap(gap in 0.0..2.0f64, mut p in pair3(), wall_gap in 0.0..1.0f64) {
        let law = frictional(0.5, 1.0);
        let dist = p.radii[0] + p.radii[1] + gap;
        p.separation = p.separation.normalize() * dist;
        let mut h = TangentialSpring::default();
        prop_assert!(pair_forces::<Dim3, _>(&law, &p, 1e-3, &mut h).is_none());
        prop_assert_eq!(h, TangentialSpring::default());
        let r = p.radii[0];
        let ws = WallState { normal: Vec3::z(), distance: r + wall_gap, radius: r, velocity: p.velocities[0],
            angular_velocity: p.angular_velocities[0], mass: 1.0, kinds: [Kind::GRAIN; 2] };
        let w = wall_forces(&law, &ws, 1e-3, &mut h);
        prop_assert!(w.is_none());
    }

    #[test]
    fn elastic_force_matches_closed_form(overlap in 1e-9..1.0f64, d in 0.1..3.0f64, alpha in 0.5..2.5f64, e in 1.0..1e6f64) {
        let delta = overlap * d; // up to the pair diameter
        let laws: [(f64, f64, f64, f64); 3] = [
            (Hookean::new(e).unwrap().force::<Dim2>(delta, d), 1.0, Hookean::new(e).unwrap().force::<Dim3>(delta, d), 1.0),
            (Hertzian::new(e).unwrap().force::<Dim2>(delta, d), 1.5, Hertzian::new(e).unwrap().force::<Dim3>(delta, d), 1.5),
            (PowerLaw::new(e, alpha).unwrap().force::<Dim2>(delta, d), alpha, PowerLaw::new(e, alpha).unwrap().force::<Dim3>(delta, d), alpha),
        ];
        for (f2, a, f3, _) in laws {
            let c2 = closed_form(2, e, a, delta, d);
            let c3 = closed_form(3, e, a, delta, d);
            prop_assert!(close(f2, c2, c2), "2D α={a}: {f2} vs {c2}");
            prop_assert!(close(f3, c3, c3), "3D α={a}: {f3} vs {c3}");
        }
        // The 2D Hookean force is exactly K δ: the pair diameter drops out.
        prop_assert!(close(Hookean::new(e).unwrap().force::<Dim2>(delta, d), e * delta, e * delta));
    }

    #[test]
    fn elastic_force_non_decreasing_and_continuous(a in 1e-9..1.0f64, b in 1e-9..1.0f64, alpha in 0.5..2.5f64) {
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        let law = PowerLaw::new(100.0, alpha).unwrap();
        prop_assert!(law.force::<Dim3>(hi, 1.0) >= law.force::<Dim3>(lo, 1.0));
        prop_assert!(Hertzian::new(100.0).unwrap().force::<Dim3>(hi, 1.0) >= Hertzian::new(100.0).unwrap().force::<Dim3>(lo, 1.0));
        // Continuity: a relative step of 1e-9 in δ changes f by about α·1e-9.
        let f = law.force::<Dim2>(lo, 1.0);
        let g = law.force::<Dim2>(lo * (1.0 + 1e-9), 1.0);
        prop_assert!((g - f).abs() <= 3.0e-9 * f + 1e-300);
        // And f → 0 as δ → 0 (no jump at contact).
        prop_assert!(law.force::<Dim2>(1e-12 * lo, 1.0) <= f);
    }

    #[test]
    fn energy_is_the_integral_of_force(delta in 1e-3..0.5f64, alpha in 0.5..2.5f64) {
        // dE/dδ = f: central difference with h = 1e-4 δ has truncation error
        // ~ (h/δ)² α²/6 ≈ 1e-8 and rounding error ~ 1e-12, so 1e-6 is ample.
        let law = PowerLaw::new(10.0, alpha).unwrap();
        let h = 1e-4 * delta;
        let de = (law.energy::<Dim3>(delta + h, 1.0) - law.energy::<Dim3>(delta - h, 1.0)) / (2.0 * h);
        let f = law.force::<Dim3>(delta, 1.0);
        prop_assert!((de - f).abs() <= 1e-6 * f, "{de} vs {f}");
        let hz = Hertzian::new(10.0).unwrap();
        let de = (hz.energy::<Dim2>(delta + h, 1.0) - hz.energy::<Dim2>(delta - h, 1.0)) / (2.0 * h);
        prop_assert!((de - hz.force::<Dim2>(delta, 1.0)).abs() <= 1e-6 * de);
    }

    #[test]
    fn third_law_and_angular_momentum_3d(p in pair3(), mu in 0.0..1.0f64, gamma in 0.0..5.0f64) {
        let law = frictional(mu, gamma);
        let mut h = TangentialSpring::default();
        let f = pair_forces::<Dim3, _>(&law, &p, 1e-3, &mut h).unwrap();
        // Angular momentum about any point: τ_i + τ_j + (x_i − x_j) × F_i = 0.
        let l = f.torque_i + f.torque_j + p.separation.cross(&f.force);
        let fs = common::force_scale(&law, &p, 1e-3, &TangentialSpring::default(), &f.force);
        let scale = fs * (p.radii[0] + p.radii[1]);
        prop_assert!(l.norm() <= REL * scale, "{l:?}");
        // Swapping the roles gives the opposite force and the same torques.
        let q = PairState {
            separation: -p.separation,
            radii: [p.radii[1], p.radii[0]],
            velocities: [p.velocities[1], p.velocities[0]],
            angular_velocities: [p.angular_velocities[1], p.angular_velocities[0]],
            effective_mass: p.effective_mass,
            kinds: p.kinds,
        };
        let mut h2 = TangentialSpring::default();
        let g = pair_forces::<Dim3, _>(&law, &q, 1e-3, &mut h2).unwrap();
        prop_assert!((g.force + f.force).norm() <= REL * fs);
        prop_assert!((g.torque_i - f.torque_j).norm() <= REL * scale);
    }

    #[test]
    fn third_law_2d(p in pair2(), mu in 0.0..1.0f64, gamma in 0.0..5.0f64) {
        let law = hooke_frictional(mu, gamma);
        let mut h = TangentialSpring::default();
        let f = pair_forces::<Dim2, _>(&law, &p, 1e-3, &mut h).unwrap();
        let l = f.torque_i + f.torque_j + Dim2::moment(&p.separation, &f.force);
        let fs = common::force_scale(&law, &p, 1e-3, &TangentialSpring::default(), &f.force);
        prop_assert!(l.abs() <= REL * fs * (p.radii[0] + p.radii[1]));
    }

    #[test]
    fn invariant_under_rigid_motions_3d(p in pair3(), axis in vec3(), angle in -3.0..3.0f64, shift in vec3(), reflect in any::<bool>()) {
        let xi_dir = shift;
        let law = frictional(0.4, 2.0);
        let r = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis + Vec3::new(0.0, 0.0, 1e-3)), angle).into_inner();
        let m: Matrix3<f64> = if reflect { r * Matrix3::from_diagonal(&Vec3::new(-1.0, 1.0, 1.0)) } else { r };
        let det = m.determinant().signum();
        // Positions x_i, x_j move rigidly; the separation transforms as a vector,
        // angular velocity as a pseudovector (× det).
        let xj = shift * 10.0;
        let xi = xj + p.separation;
        let q = PairState {
            separation: (m * xi + shift) - (m * xj + shift),
            radii: p.radii,
            velocities: [m * p.velocities[0], m * p.velocities[1]],
            angular_velocities: [m * p.angular_velocities[0] * det, m * p.angular_velocities[1] * det],
            effective_mass: p.effective_mass,
            kinds: p.kinds,
        };
        let h0 = TangentialSpring { displacement: xi_dir * 1e-3 };
        let mut h1 = h0;
        let mut h2 = TangentialSpring { displacement: m * xi_dir * 1e-3 };
        let f = pair_forces::<Dim3, _>(&law, &p, 1e-3, &mut h1).unwrap();
        let g = pair_forces::<Dim3, _>(&law, &q, 1e-3, &mut h2).unwrap();
        // Tolerances. The moved separation is rounded to ε|x| (|x| up to
        // ~17 here), which the overlap δ = r_i + r_j − |x_i − x_j| carries
        // as a relative error of ε|x|/δ: hence the factor 1 + |x|/δ. The
        // scale is the largest force term (`common::force_scale`); a
        // sliding spring is set by the capped (net) normal force, so it
        // inherits that force's cancellation: the factor scale/|F|.
        let overlap = p.radii[0] + p.radii[1] - p.separation.norm();
        let amplify = 1.0 + (m * xi + shift).norm().max(xi.norm()) / overlap;
        let fs = common::force_scale(&law, &p, 1e-3, &h0, &f.force);
        prop_assert!((m * f.force - g.force).norm() <= 1e-11 * amplify * fs, "{:?} vs {:?}", m * f.force, g.force);
        let tscale = fs * (p.radii[0] + p.radii[1]);
        prop_assert!((m * f.torque_i * det - g.torque_i).norm() <= 1e-11 * amplify * tscale);
        let cancel = fs / f.force.norm().max(1e-300);
        prop_assert!((m * h1.displacement - h2.displacement).norm() <= 1e-11 * amplify * cancel * h1.displacement.norm().max(1e-300));
    }

    #[test]
    fn invariant_under_rigid_motions_2d(p in pair2(), angle in -3.0..3.0f64, reflect in any::<bool>()) {
        let law = hooke_frictional(0.4, 2.0);
        let r = Rotation2::new(angle).into_inner();
        let m = if reflect { r * nalgebra::Matrix2::new(-1.0, 0.0, 0.0, 1.0) } else { r };
        let det = m.determinant().signum();
        let q = PairState::<Dim2> {
            separation: m * p.separation,
            radii: p.radii,
            velocities: [m * p.velocities[0], m * p.velocities[1]],
            angular_velocities: [p.angular_velocities[0] * det, p.angular_velocities[1] * det],
            effective_mass: p.effective_mass,
            kinds: p.kinds,
        };
        let mut h1 = TangentialSpring::default();
        let mut h2 = TangentialSpring::default();
        let f = pair_forces::<Dim2, _>(&law, &p, 1e-3, &mut h1).unwrap();
        let g = pair_forces::<Dim2, _>(&law, &q, 1e-3, &mut h2).unwrap();
        let scale = common::force_scale(&law, &p, 1e-3, &TangentialSpring::default(), &f.force);
        prop_assert!((m * f.force - g.force).norm() <= 1e-11 * scale);
        prop_assert!((f.torque_i * det - g.torque_i).abs() <= 1e-11 * scale * (p.radii[0] + p.radii[1]));
    }

    #[test]
    fn coulomb_cap_holds(p in pair3(), mu in 0.0..1.5f64, gamma in 0.0..20.0f64, xi in vec3(), steps in 1usize..20) {
        let law = frictional(mu, gamma);
        let mut h = TangentialSpring { displacement: xi * 0.1 };
        let n = p.separation.normalize();
        for _ in 0..steps {
            let f = pair_forces::<Dim3, _>(&law, &p, 1e-2, &mut h).unwrap();
            let fn_ = f.force.dot(&n);
            let ft = f.force - n * fn_;
            // Slack: splitting the total force back into n and t parts rounds at
            // ~1e-16 |F|.
            prop_assert!(ft.norm() <= mu * fn_.max(0.0) * (1.0 + 1e-12) + 1e-13 * f.force.norm(), "|f_t| = {} > μ f_n = {}", ft.norm(), mu * fn_);
            // The spring stays in the tangent plane.
            prop_assert!(h.displacement.dot(&n).abs() <= 1e-12 * h.displacement.norm().max(1e-300));
        }
    }

    #[test]
    fn dissipation_never_injects_energy(v_n in -100.0..100.0f64, m in 0.01..10.0f64, gamma in 0.0..100.0f64,
                                         p in pair3(), xi in vec3(), mu in 0.0..1.0f64) {
        // Normal dashpot: f_d v_n ≤ 0.
        let d = Viscous::new(gamma).unwrap();
        let input = DampingInput { overlap: 0.01, pair_diameter: 1.0, effective_mass: m, stiffness: 50.0 };
        prop_assert!(d.force(v_n, &input) * v_n <= 0.0);
        // Tangential: the spring energy after a step never exceeds that of the
        // uncapped update R(ξ) + v_t dt (the cap only removes energy), and the
        // rotation R keeps |ξ|.
        let n = p.separation.normalize();
        let tl = CundallStrack::with_parameters(mu, 2.0 / 7.0, gamma).unwrap();
        let v = p.velocities[0] - p.velocities[1];
        let vt = v - n * v.dot(&n);
        let xi0 = xi * 0.1;
        let mut h = TangentialSpring { displacement: xi0 };
        let rotated = {
            let t = xi0 - n * xi0.dot(&n);
            if t.norm() > 0.0 { t * (xi0.norm() / t.norm()) } else { t }
        };
        let predicted = rotated + vt * 1e-2;
        let input = TangentialInput::<Dim3> {
            normal: n, relative_velocity: v, normal_force: 10.0, normal_stiffness: 50.0,
            normal_damping: 0.0, damping_scale: 1.0, overlap: 0.01, pair_diameter: 1.0,
            effective_mass: m, dt: 1e-2,
        };
        let ft = TangentialLaw::<Dim3>::force(&tl, &input, &mut h);
        prop_assert!(h.displacement.norm() <= predicted.norm() * (1.0 + 1e-12) + 1e-300);
        // The dashpot part of f_t opposes v_t: (f_t + k_t ξ) · v_t ≤ 0.
        let dashpot = ft + h.displacement * (2.0 / 7.0 * 50.0);
        prop_assert!(dashpot.dot(&vt) <= 1e-12 * (dashpot.norm() * vt.norm()).max(1e-300));
    }

    #[test]
    fn finite_up_to_full_overlap_and_fast_impacts(frac in 1e-12..1.0f64, speed in 0.0..10.0f64, dir in vec3(), alpha in 0.5..2.5f64) {
        // vb = sqrt(E*/ρ) with E* = 1e3, ρ = 1: relative speeds up to 10 vb.
        let vb = (1.0e3f64).sqrt();
        let v = dir * (speed * vb);
        let law = Contact::new(PowerLaw::new(1.0e3, alpha).unwrap(), Viscous::new(5.0).unwrap(), CundallStrack::new(0.5).unwrap());
        for (ri, rj) in [(0.5, 0.5), (0.5, 5.0), (0.35, 0.5)] {
            let d = pair_diameter(ri, rj);
            let overlap = frac * d.min(ri + rj);
            let p = PairState::<Dim3> {
                separation: Vec3::new(0.0, 0.0, (ri + rj - overlap).max(0.0)),
                radii: [ri, rj],
                velocities: [v, -v],
                angular_velocities: [v, v * 0.5],
                effective_mass: 0.3,
                kinds: [Kind::GRAIN; 2],
            };
            let mut h = TangentialSpring::default();
            if let Some(f) = pair_forces::<Dim3, _>(&law, &p, 1e-3, &mut h) {
                prop_assert!(f.force.iter().all(|x| x.is_finite()));
                prop_assert!(f.torque_i.iter().all(|x| x.is_finite()) && f.torque_j.iter().all(|x| x.is_finite()));
                prop_assert!(h.displacement.iter().all(|x| x.is_finite()));
                prop_assert!(law.elastic_energy(f.overlap, d, &h).is_finite());
            }
        }
    }
}

#[test]
fn frictionless_has_no_history() {
    assert_eq!(
        std::mem::size_of::<<HookeanFrictionless as ContactLaw<Dim3>>::History>(),
        0
    );
    const { assert!(!<HookeanFrictionless as ContactLaw<Dim2>>::TANGENTIAL) };
    const { assert!(<HertzianFrictional as ContactLaw<Dim3>>::TANGENTIAL) };
}

#[test]
fn parameters_are_validated() {
    let e = Hookean::new(-1.0).unwrap_err();
    assert_eq!(e.field, "modulus");
    assert!(e.to_string().contains("> 0"));
    assert!(Hookean::new(f64::NAN).is_err());
    assert_eq!(PowerLaw::new(1.0, 0.0).unwrap_err().field, "alpha");
    assert_eq!(CundallStrack::new(-0.1).unwrap_err().field, "mu");
    assert_eq!(Viscous::new(f64::INFINITY).unwrap_err().field, "gamma_n");
    assert_eq!(
        Viscous::from_restitution_linear(0.0, 1.0, 1.0)
            .unwrap_err()
            .field,
        "restitution"
    );
    assert_eq!(
        Viscous::from_restitution_linear(1.5, 1.0, 1.0)
            .unwrap_err()
            .field,
        "restitution"
    );
}

/// LAMMPS's `tangential mindlin` step as `pair granular` writes it (rotate
/// the spring into the tangent plane keeping its length, add `v_t dt`,
/// `f_s = −k ξ − η v_t`, cap `μ |f_n|`, on sliding
/// `ξ = −(F_c f_s/|f_s| + η v_t)/k`, or no force while `ξ = 0`).
fn lammps_mindlin_step(
    c: &TangentialInput<Dim3>,
    k: f64,
    eta: f64,
    mu: f64,
    xi: Vec3,
) -> (Vec3, Vec3) {
    let n = c.normal;
    let vt = c.relative_velocity - n * c.relative_velocity.dot(&n);
    let shrmag = xi.norm();
    let mut h = xi - n * xi.dot(&n);
    let prjmag = h.norm();
    if prjmag > 0.0 {
        h *= shrmag / prjmag;
    }
    h += vt * c.dt;
    let mut fs = -h * k - vt * eta;
    let fscrit = mu * c.normal_force.abs();
    let fsmag = fs.norm();
    if fsmag > fscrit {
        if h.norm() != 0.0 {
            h = -(fs * (fscrit / fsmag) + vt * eta) / k;
            fs *= fscrit / fsmag;
        } else {
            fs = Vec3::zeros();
        }
    }
    (fs, h)
}

fn tangential_input() -> impl Strategy<Value = TangentialInput<Dim3>> {
    (
        vec3(),
        vec3(),
        -50.0..200.0f64,
        0.0..30.0f64,
        1e-5..0.3f64,
        0.3..3.0f64,
        1e-4..1e-2f64,
    )
        .prop_filter("non-degenerate normal", |t| t.0.norm() > 1e-3)
        .prop_map(|(n, v, f_n, eta_n, overlap, d, dt)| TangentialInput {
            normal: n.normalize(),
            relative_velocity: v * 5.0,
            normal_force: f_n,
            normal_stiffness: 1.0e3,
            normal_damping: eta_n,
            damping_scale: 1.0,
            overlap,
            pair_diameter: d,
            effective_mass: 0.5,
            dt,
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1024))]

    /// `convention = "lammps"`: the force and the spring are LAMMPS's, to
    /// rounding (1e-12 of the force scale: a dozen rounded products in a
    /// different order), sticking or sliding, attractive normal force
    /// included; on sliding spring plus dashpot give the capped force.
    #[test]
    fn lammps_convention_is_lammps_mindlin(c in tangential_input(), xi in vec3(), mu in 0.0..1.5f64, x in 0.0..2.0f64, zero_spring in any::<bool>()) {
        let law = Mindlin::new(mu, 1.0e4, 0.3, x).unwrap().with_convention(Convention::Lammps);
        let start = if zero_spring { Vec3::zeros() } else { xi * 1e-2 };
        let mut h = TangentialSpring { displacement: start };
        let f = TangentialLaw::<Dim3>::force(&law, &c, &mut h);
        let (k, eta) = (law.stiffness(c.overlap, c.pair_diameter), x * c.normal_damping);
        let (fs, spring) = lammps_mindlin_step(&c, k, eta, mu, start);
        let vt = c.relative_velocity - c.normal * c.relative_velocity.dot(&c.normal);
        let scale = (k * spring.norm()).max(eta * vt.norm()).max(mu * c.normal_force.abs()).max(1e-300);
        prop_assert!((f - fs).norm() <= 1e-12 * scale, "force {f:?} vs LAMMPS {fs:?}");
        prop_assert!((h.displacement - spring).norm() * k <= 1e-12 * scale, "spring {:?} vs {spring:?}", h.displacement);
        prop_assert!(f.norm() <= mu * c.normal_force.abs() * (1.0 + 1e-12) + 1e-14 * scale);
        if f.norm() > 0.0 && f.norm() >= mu * c.normal_force.abs() * (1.0 - 1e-12) && mu * c.normal_force.abs() > 0.0 {
            // Sliding: −k ξ − η v_t is the capped force.
            prop_assert!((-(h.displacement * k) - vt * eta - f).norm() <= 1e-12 * scale);
        }
    }

    /// Without a tangential dashpot and with a compressive normal force the
    /// two conventions slide alike (to rounding).
    #[test]
    fn conventions_slide_alike_without_a_dashpot(mut c in tangential_input(), xi in vec3(), mu in 0.0..1.5f64) {
        c.normal_force = c.normal_force.abs();
        let ours = Mindlin::new(mu, 1.0e4, 0.3, 0.0).unwrap();
        let theirs = ours.with_convention(Convention::Lammps);
        let (mut a, mut b) = (TangentialSpring { displacement: xi * 1e-2 }, TangentialSpring { displacement: xi * 1e-2 });
        let fa = TangentialLaw::<Dim3>::force(&ours, &c, &mut a);
        let fb = TangentialLaw::<Dim3>::force(&theirs, &c, &mut b);
        let k = ours.stiffness(c.overlap, c.pair_diameter);
        let scale = (k * a.displacement.norm()).max(mu * c.normal_force).max(1e-300);
        prop_assert!((fa - fb).norm() <= 1e-12 * scale);
        prop_assert!((a.displacement - b.displacement).norm() * k <= 1e-12 * scale);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// `convention = "lammps"` on a spinning pair, first step of its
    /// history: the tangential force is LAMMPS's with the spin taken at the
    /// full radii, `v_t` of `v_i − v_j − ω_i × r_i n − ω_j × r_j n` (1e-12
    /// of the force scale, as above).
    #[test]
    fn lammps_convention_takes_the_spin_at_the_full_radius(p in pair3(), mu in 0.0..1.5f64) {
        let law = Contact::new(
            Hertzian::new(1.0e4).unwrap(),
            Undamped,
            Mindlin::new(mu, 1.0e4, 0.3, 0.0).unwrap().with_convention(Convention::Lammps),
        );
        let dt = 1e-3;
        let mut h = TangentialSpring::default();
        let f = pair_forces::<Dim3, _>(&law, &p, dt, &mut h).unwrap();
        let n = p.separation.normalize();
        let f_n = f.force.dot(&n);
        let [ri, rj] = p.radii;
        let [wi, wj] = p.angular_velocities;
        let v = p.velocities[0] - p.velocities[1]
            - <Dim3 as Space>::spin_velocity(&wi, &n) * ri
            - <Dim3 as Space>::spin_velocity(&wj, &n) * rj;
        let c = TangentialInput::<Dim3> {
            normal: n,
            relative_velocity: v,
            normal_force: f_n,
            normal_stiffness: 0.0,
            normal_damping: 0.0,
            damping_scale: 0.0,
            overlap: f.overlap,
            pair_diameter: pair_diameter(ri, rj),
            effective_mass: p.effective_mass,
            dt,
        };
        let k = law.tangential.stiffness(f.overlap, c.pair_diameter);
        let (fs, _) = lammps_mindlin_step(&c, k, 0.0, mu, Vec3::zeros());
        let ft = f.force - n * f_n;
        let scale = f.force.norm().max(k * v.norm() * dt).max(1e-300);
        prop_assert!((ft - fs).norm() <= 1e-12 * scale, "{ft:?} vs LAMMPS {fs:?}");
    }
}
