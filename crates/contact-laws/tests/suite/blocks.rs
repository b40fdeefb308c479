//! The building blocks added for the 3D law granular users run — the
//! LAMMPS-Hertz and restitution dashpots, Mindlin friction, rolling
//! resistance, the kind table — each with proptest properties (symmetry,
//! zero force at zero overlap, no energy from a dashpot, the Coulomb cap)
//! and an analytic check.
//!
//! Tolerances: identities of a few rounded operations hold to 1e-12 of the
//! force scale; restitutions from the RK4 collision solver are good to
//! ~1e-6 (its step is 1/4000 of δ_max/v; `tests/restitution.rs` checks it
//! against the linear closed form).

use contact_laws::*;
use proptest::prelude::*;

use crate::common;

const REL: f64 = 1e-12;

fn vec3() -> impl Strategy<Value = Vec3> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// A touching 3D pair with spins.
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

fn swapped(p: &PairState<Dim3>) -> PairState<Dim3> {
    PairState {
        separation: -p.separation,
        radii: [p.radii[1], p.radii[0]],
        velocities: [p.velocities[1], p.velocities[0]],
        angular_velocities: [p.angular_velocities[1], p.angular_velocities[0]],
        effective_mass: p.effective_mass,
        kinds: [p.kinds[1], p.kinds[0]],
    }
}

type HertzMindlinRolling = WithRolling<Contact<Hertzian, RestitutionDashpot, Mindlin>>;

fn hertz_mindlin(
    dashpot: RestitutionDashpot,
    mu: f64,
    x: f64,
    rolling: RollingResistance,
) -> HertzMindlinRolling {
    WithRolling::new(
        Contact::new(
            Hertzian::new(1.0e3).unwrap(),
            dashpot,
            Mindlin::new(mu, 1.0e3, 0.3, x).unwrap(),
        ),
        rolling,
    )
}

fn lammps_hertz(gamma: f64, mu: f64) -> Contact<Hertzian, HertzViscous, CundallStrack> {
    Contact::new(
        Hertzian::new(1.0e3).unwrap(),
        HertzViscous::new(gamma).unwrap(),
        CundallStrack::with_parameters(mu, 2.0 / 7.0, 0.5 * gamma).unwrap(),
    )
}

fn damping_input(overlap: f64, d: f64, m: f64, k: f64) -> DampingInput {
    DampingInput {
        overlap,
        pair_diameter: d,
        effective_mass: m,
        stiffness: k,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn dashpots_never_inject_energy(v_n in -100.0..100.0f64, overlap in 0.0..1.0f64, d in 0.1..3.0f64,
                                    m in 0.01..10.0f64, k in 0.0..1e6f64, g in 0.0..100.0f64, e in 0.01..1.0f64) {
        let c = damping_input(overlap, d, m, k);
        let hv = HertzViscous::new(g).unwrap();
        prop_assert!(hv.force(v_n, &c) * v_n <= 0.0);
        prop_assert!(hv.coefficient(&c) >= 0.0);
        let rd = RestitutionDashpot::from_restitution(1.0, e).unwrap();
        prop_assert!(rd.force(v_n, &c) * v_n <= 0.0);
        // Zero overlap: both dashpots vanish (unlike the constant-rate one).
        let at_touch = damping_input(0.0, d, m, 0.0);
        prop_assert_eq!(hv.coefficient(&at_touch), 0.0);
        prop_assert_eq!(rd.coefficient(&at_touch), 0.0);
    }

    #[test]
    fn new_laws_have_no_force_without_overlap(gap in 0.0..2.0f64, mut p in pair3()) {
        let dist = p.radii[0] + p.radii[1] + gap;
        p.separation = p.separation.normalize() * dist;
        let law = hertz_mindlin(common::hertz_dashpot(0.5), 0.5, 1.0, RollingResistance::new(50.0, 1.0, 0.1).unwrap());
        let mut h = Default::default();
        prop_assert!(pair_forces::<Dim3, _>(&law, &p, 1e-3, &mut h).is_none());
        let mut h2 = Default::default();
        prop_assert!(pair_forces::<Dim3, _>(&lammps_hertz(1.0, 0.5), &p, 1e-3, &mut h2).is_none());
    }

    #[test]
    fn new_laws_are_symmetric(p in pair3(), mu in 0.0..1.0f64, beta in 0.0..3.0f64, kr in 0.0..100.0f64) {
        // Swapping i and j gives the opposite force and swapped torques; the
        // total angular momentum balance τ_i + τ_j + (x_i − x_j) × F = 0
        // holds with rolling torques too (they come in opposite pairs).
        // Any β ≥ 0 (β = 3 is e ≈ 0.03 for Hertz); the symmetry does not
        // depend on β being a calibrated one.
        let law = hertz_mindlin(RestitutionDashpot::new(beta).unwrap(), mu, 0.5, RollingResistance::new(kr, 0.3, 0.2).unwrap());
        let (mut h1, mut h2) = (Default::default(), Default::default());
        let f = pair_forces::<Dim3, _>(&law, &p, 1e-3, &mut h1).unwrap();
        let g = pair_forces::<Dim3, _>(&law, &swapped(&p), 1e-3, &mut h2).unwrap();
        // The largest force term sets the rounding (`common::force_scale`).
        let fs = common::force_scale(&law, &p, 1e-3, &Default::default(), &f.force);
        let scale = fs * (p.radii[0] + p.radii[1]);
        prop_assert!((f.force + g.force).norm() <= REL * fs);
        prop_assert!((f.torque_i - g.torque_j).norm() <= REL * scale);
        let l = f.torque_i + f.torque_j + p.separation.cross(&f.force);
        prop_assert!(l.norm() <= REL * scale, "{l:?}");
        let law = lammps_hertz(2.0, mu);
        let (mut h1, mut h2) = (Default::default(), Default::default());
        let f = pair_forces::<Dim3, _>(&law, &p, 1e-3, &mut h1).unwrap();
        let g = pair_forces::<Dim3, _>(&law, &swapped(&p), 1e-3, &mut h2).unwrap();
        let fs = common::force_scale(&law, &p, 1e-3, &Default::default(), &f.force);
        prop_assert!((f.force + g.force).norm() <= REL * fs);
    }

    #[test]
    fn mindlin_and_rolling_respect_their_caps(p in pair3(), mu in 0.0..1.5f64, mu_r in 0.0..0.5f64,
                                              x in 0.0..5.0f64, xi in vec3(), steps in 1usize..20) {
        let law = hertz_mindlin(common::hertz_dashpot(0.3), mu, x, RollingResistance::new(1.0e3, 5.0, mu_r).unwrap());
        let mut h = RollingHistory { inner: TangentialSpring { displacement: xi * 0.1 }, rolling: xi * 0.05 };
        let n = p.separation.normalize();
        for _ in 0..steps {
            let c = ContactInput::<Dim3> {
                overlap: p.radii[0] + p.radii[1] - p.separation.norm(),
                normal: n,
                relative_velocity: p.velocities[0] - p.velocities[1],
                relative_spin: p.angular_velocities[0] - p.angular_velocities[1],
                pair_diameter: pair_diameter(p.radii[0], p.radii[1]),
                effective_mass: p.effective_mass,
                radii: p.radii,
                kinds: p.kinds,
                dt: 1e-2,
            };
            let f = law.force(&c, &mut h);
            let cap = mu * f.normal.max(0.0);
            prop_assert!(f.tangential.norm() <= cap * (1.0 + 1e-12) + 1e-300);
            // The rolling torque is R n × f_r with |f_r| ≤ μ_r f_n.
            let r = 0.25 * c.pair_diameter;
            prop_assert!(f.torque.norm() <= r * mu_r * f.normal.max(0.0) * (1.0 + 1e-12) + 1e-300);
            prop_assert!(f.torque.dot(&n).abs() <= 1e-12 * f.torque.norm().max(1e-300));
            // Both springs stay in the tangent plane.
            prop_assert!(h.inner.displacement.dot(&n).abs() <= 1e-12 * h.inner.displacement.norm().max(1e-300));
            prop_assert!(h.rolling.dot(&n).abs() <= 1e-12 * h.rolling.norm().max(1e-300));
        }
    }

    #[test]
    fn rolling_dashpot_only_removes_energy(w in vec3(), psi in vec3(), gamma in 0.0..10.0f64) {
        // With the spring off (k_r = 0) the torque's power on the relative
        // spin, τ_i · (ω_i − ω_j) = f_r · v_r, is never positive.
        let law = WithRolling::new(
            Contact::new(Hertzian::new(1.0e3).unwrap(), Undamped, Frictionless),
            RollingResistance::new(0.0, gamma, 1.0).unwrap(),
        );
        let mut c = ContactInput::<Dim3>::at_rest(0.01, Vec3::z(), [0.5, 0.5], 0.3);
        c.relative_spin = w;
        let mut h = RollingHistory { inner: (), rolling: Vec3::new(psi.x, psi.y, 0.0) };
        let f = law.force(&c, &mut h);
        prop_assert!(f.torque.dot(&w) <= 1e-15 * (f.torque.norm() * w.norm()).max(1e-300));
    }

    #[test]
    fn the_kind_table_picks_by_kind(p in pair3(), a in 0u8..3, b in 0u8..3) {
        let law = |k: f64| Contact::new(Hookean::new(k).unwrap(), Undamped, Frictionless);
        let table = PairTable::<_, 3>::uniform(law(1.0))
            .with(Kind(0), Kind(1), law(2.0)).unwrap()
            .with(Kind(1), Kind(1), law(3.0)).unwrap()
            .with(Kind(2), Kind(0), law(5.0)).unwrap();
        let expected = match (a.min(b), a.max(b)) {
            (0, 1) => 2.0, (1, 1) => 3.0, (0, 2) => 5.0, _ => 1.0,
        };
        let q = PairState { kinds: [Kind(a), Kind(b)], ..p };
        let f = pair_forces::<Dim3, _>(&table, &q, 1e-3, &mut ()).unwrap();
        let direct = pair_forces::<Dim3, _>(&law(expected), &q, 1e-3, &mut ()).unwrap();
        prop_assert_eq!(f.force, direct.force);
    }
}

#[test]
fn lammps_hertz_dashpot_closed_form() {
    // f_n = E* sqrt(d) δ^{3/2} − γ m sqrt(δ d/4) v_n, and the tangential
    // spring and dashpot both scaled by sqrt(δ d/4) on the first step.
    let law = lammps_hertz(4.0, 10.0);
    let (delta, d, m, dt) = (0.02, 1.0, 0.3, 1e-3);
    let mut c = ContactInput::<Dim3>::at_rest(delta, Vec3::z(), [0.5, 0.5], m);
    c.relative_velocity = Vec3::new(0.2, 0.0, -0.5);
    c.dt = dt;
    let mut h = TangentialSpring::default();
    let f = law.force(&c, &mut h);
    let a = (delta * d / 4.0).sqrt();
    let fn_expected = 1.0e3 * d.sqrt() * delta.powf(1.5) + 4.0 * m * a * 0.5;
    assert!((f.normal - fn_expected).abs() < 1e-13 * fn_expected);
    let kt = 2.0 / 7.0 * 1.0e3 * (d * delta).sqrt();
    let ft_expected = -(kt * 0.2 * dt + 2.0 * m * a * 0.2);
    assert!((f.tangential.x - ft_expected).abs() < 1e-13 * ft_expected.abs());
}

#[test]
fn mindlin_stiffness_has_the_classical_ratio() {
    // k_t / (df_n/dδ) = 2(1 − ν)/(2 − ν) for Hertz–Mindlin.
    for nu in [0.0, 0.25, 0.3, 0.5] {
        let t = Mindlin::new(0.5, 1.0e4, nu, 0.0).unwrap();
        let hertz = Hertzian::new(1.0e4).unwrap();
        for (delta, d) in [(1e-4, 1.0), (0.03, 1.0), (0.01, 2.5)] {
            let h = 1e-6 * delta;
            let tangent =
                (hertz.force::<Dim3>(delta + h, d) - hertz.force::<Dim3>(delta - h, d)) / (2.0 * h);
            let ratio = t.stiffness(delta, d) / tangent;
            let classical = 2.0 * (1.0 - nu) / (2.0 - nu);
            // Central difference: relative truncation error ~ (h/δ)² ≈ 1e-12.
            assert!(
                (ratio - classical).abs() < 1e-8,
                "ν = {nu}: {ratio} vs {classical}"
            );
        }
    }
    assert_eq!(
        Mindlin::new(0.5, 1.0e4, 0.6, 0.0).unwrap_err().field,
        "poisson"
    );
}

#[test]
fn mindlin_first_step_and_sliding() {
    // Sticking: f_t = −k_t v_t dt − x η_n v_t. Sliding (μ small): |f_t| = μ f_n.
    let (delta, m, dt, x) = (0.01, 0.26, 1e-3, 0.7);
    let mut c = ContactInput::<Dim3>::at_rest(delta, Vec3::z(), [0.5, 0.5], m);
    c.relative_velocity = Vec3::new(0.0, 0.3, -0.1);
    c.dt = dt;
    let beta = RestitutionDashpot::from_restitution(1.5, 0.5).unwrap();
    let law = Contact::new(
        Hertzian::new(1.0e4).unwrap(),
        beta,
        Mindlin::new(10.0, 1.0e4, 0.3, x).unwrap(),
    );
    let mut h = TangentialSpring::default();
    let f = law.force(&c, &mut h);
    let k_sec = 1.0e4 * delta.sqrt();
    let eta = beta.beta * (m * k_sec).sqrt();
    let kt = 8.0 * Mindlin::shear_modulus_of(1.0e4, 0.3) * (delta / 4.0).sqrt();
    let expected = -(kt * 0.3 * dt) - x * eta * 0.3;
    assert!((f.tangential.y - expected).abs() < 1e-13 * expected.abs());
    assert!((f.normal - (k_sec * delta + eta * 0.1)).abs() < 1e-13 * f.normal);
    let sliding = Contact {
        tangential: Mindlin::new(0.01, 1.0e4, 0.3, x).unwrap(),
        ..law
    };
    let mut h = TangentialSpring::default();
    let f = sliding.force(&c, &mut h);
    assert!((f.tangential.norm() - 0.01 * f.normal).abs() < 1e-14 * f.normal);
}

#[test]
fn restitution_dashpot_gives_one_restitution_at_every_speed() {
    // The scaling argument in RestitutionDashpot's docs, checked on the ODE:
    // e within 1e-5 of its target over six decades of impact speed, for
    // Hookean, Hertz and two other exponents, and for other pairs.
    for alpha in [1.0, 1.25, 1.5, 2.0] {
        for e in [0.2, 0.5, 0.9] {
            let d = RestitutionDashpot::from_restitution(alpha, e).unwrap();
            let law = PowerLaw::new(1.0e4, alpha).unwrap();
            for v in [1e-4, 1e-2, 1.0, 1e2] {
                for (pd, m) in [(1.0, 0.26), (2.0, 4.0)] {
                    let got = collision_restitution::<Dim3, _>(&law, &d, pd, m, v);
                    assert!(
                        (got - e).abs() < 1e-5,
                        "α = {alpha}, e = {e}, v = {v}: {got}"
                    );
                }
            }
        }
    }
}

#[test]
fn restitution_dashpot_closed_form_for_hookean_is_the_viscous_one() {
    // For α = 1, β sqrt(m k) = γ_n m with γ_n from the linear closed form.
    for e in [0.1, 0.5, 0.95] {
        let beta = RestitutionDashpot::from_restitution(1.0, e).unwrap().beta;
        let (k, m) = (785.0, 0.39);
        let g = Viscous::from_restitution_linear(e, k, m).unwrap().gamma_n;
        assert!((beta * (m * k).sqrt() - g * m).abs() < 1e-12 * g * m);
    }
    assert_eq!(
        RestitutionDashpot::from_restitution(1.5, 1.0).unwrap().beta,
        0.0
    );
    assert_eq!(
        RestitutionDashpot::from_restitution(1.5, 0.0)
            .unwrap_err()
            .field,
        "restitution"
    );
}

#[test]
fn lammps_tsuji_polynomial_is_low_by_root_two() {
    // LAMMPS's fit for Hertz against the exact calibration: its β is the
    // exact one over √2 (a measurement: 1.414 at e = 0.5, up to 1.446 at e = 0.95), so
    // its restitution is well above the e asked for.
    for e in [0.05, 0.2, 0.5, 0.8, 0.95] {
        let exact = RestitutionDashpot::from_restitution(1.5, e).unwrap().beta;
        let poly = RestitutionDashpot::lammps_tsuji(e).unwrap();
        let ratio = exact / poly.beta;
        assert!(
            (ratio / 2f64.sqrt() - 1.0).abs() < 0.03,
            "e = {e}: ratio {ratio}"
        );
        assert!(poly.restitution(1.5) > e);
    }
}

#[test]
fn restitution_against_speed_for_each_dashpot() {
    // Calibrated to e = 0.5 at v = 0.1 v_b (two unit spheres, E* = ρ = 1e4,
    // 1): the constant-rate dashpot's e rises with speed under Hertz, the
    // LAMMPS-Hertz one's falls, the restitution dashpot's does not move.
    let law = Hertzian::new(1.0e4).unwrap();
    let (d, m) = (1.0, 0.5 * Dim3::ball_measure(1.0));
    let vb = 1.0e4f64.sqrt();
    let v_ref = 0.1 * vb;
    let viscous = Viscous::from_restitution::<Dim3, _>(&law, 0.5, d, m, v_ref).unwrap();
    let lammps = HertzViscous::from_restitution::<Dim3, _>(&law, 0.5, d, m, v_ref).unwrap();
    let tsuji = RestitutionDashpot::from_restitution(1.5, 0.5).unwrap();
    let e_of = |dp: &dyn Fn(f64) -> f64, ratio: f64| dp(ratio * vb);
    let ev = |v: f64| collision_restitution::<Dim3, _>(&law, &viscous, d, m, v);
    let el = |v: f64| collision_restitution::<Dim3, _>(&law, &lammps, d, m, v);
    let et = |v: f64| collision_restitution::<Dim3, _>(&law, &tsuji, d, m, v);
    assert!(e_of(&ev, 1e-3) < e_of(&ev, 0.1) && e_of(&ev, 0.1) < e_of(&ev, 1.0));
    assert!(e_of(&el, 1e-3) > e_of(&el, 0.1) && e_of(&el, 0.1) > e_of(&el, 1.0));
    for ratio in [1e-3, 1e-2, 0.1, 1.0] {
        assert!((e_of(&et, ratio) - 0.5).abs() < 1e-5);
    }
}

#[test]
fn rolling_slider_caps_the_torque_at_mu_r_f_n_r() {
    // Steady relative spin: ψ grows by v_r dt per step until |k_r ψ| meets
    // μ_r f_n; the torque then stays at μ_r f_n R.
    let law = WithRolling::new(
        Contact::new(Hertzian::new(1.0e4).unwrap(), Undamped, Frictionless),
        RollingResistance::new(1.0e3, 0.0, 0.1).unwrap(),
    );
    let mut c = ContactInput::<Dim3>::at_rest(0.01, Vec3::z(), [0.5, 0.5], 0.26);
    c.relative_spin = Vec3::new(0.0, 2.0, 0.0);
    let r = 0.25;
    let f_n = 1.0e4 * 0.01f64.powf(1.5);
    let mut h = RollingHistory::default();
    // v_r = R ω × n = R (2, 0, 0)·… : |v_r| = 0.5; the cap ψ* = μ_r f_n/k_r.
    let psi_cap = 0.1 * f_n / 1.0e3;
    let steps_to_cap = (psi_cap / (0.5 * c.dt)).ceil() as usize;
    for k in 1..=steps_to_cap + 5 {
        let f = law.force(&c, &mut h);
        let expected = if k < steps_to_cap {
            1.0e3 * 0.5 * c.dt * k as f64 * r
        } else {
            0.1 * f_n * r
        };
        assert!(
            (f.torque.norm() - expected).abs() < 1e-9 * expected,
            "step {k}: {} vs {expected}",
            f.torque.norm()
        );
        // It opposes the relative spin.
        assert!(f.torque.dot(&c.relative_spin) < 0.0);
    }
}

#[test]
fn the_convention_belongs_to_the_mindlin_spring() {
    let hm = LawSpec {
        convention: Some(Convention::Lammps),
        ..LawSpec::hertz_mindlin(1.0e4, 0.5, 0.5, 0.3)
    };
    assert!(hm.validate().is_ok());
    let linear = LawSpec {
        tangential: TangentialForm::Linear,
        poisson: None,
        ..hm
    };
    assert_eq!(linear.validate().unwrap_err().field, "convention");
    // Read from a file: kebab-case names, the default absent.
    let read: LawSpec = serde_json::from_str(
        r#"{"modulus": 1e4, "alpha": 1.5, "damping": "restitution", "restitution": 0.5,
            "mu": 0.5, "tangential": "mindlin", "poisson": 0.3, "convention": "lammps"}"#,
    )
    .unwrap();
    assert_eq!(read, hm);
    let default = LawSpec::hertz_mindlin(1.0e4, 0.5, 0.5, 0.3);
    assert!(
        !serde_json::to_string(&default)
            .unwrap()
            .contains("convention")
    );
}
