//! Each row of the LAMMPS table (`contact_laws::lammps`) checked numerically:
//! the commands [`lammps_pair`] writes are parsed back, LAMMPS's force
//! formulas (as its `pair gran` and `pair granular` documentation states
//! them, written out here independently of the library) are evaluated at a
//! fixed contact — first step of its history — and compared with our
//! `pair_forces` to 1e-12 relative (a few roundings of ~20 operations).
//!
//! The contacts are chosen where the documented forms agree: the normal
//! force is repulsive and the tangential force below its Coulomb cap (so
//! the sliding rescale, which differs, is not exercised); no spin except
//! in the rolling row, where the two spheres roll without slip.

use contact_laws::lammps::{NoLammpsEquivalent, lammps_pair};
use contact_laws::*;

/// One contact: body `i` at the origin + `n (r_i + r_j − δ)` from `j`.
struct Case<S: Space> {
    n: S::Vector,
    radii: [f64; 2],
    masses: [f64; 2],
    overlap: f64,
    v: [S::Vector; 2],
    w: [S::Angular; 2],
    dt: f64,
}

/// What LAMMPS computes for body `i`.
struct Lammps<S: Space> {
    force: S::Vector,
    torque: S::Angular,
    cap_bites: bool,
}

fn numbers(tokens: &[&str]) -> Vec<f64> {
    tokens.iter().map(|t| t.parse::<f64>().unwrap()).collect()
}

/// LAMMPS's force on `i` for `pair_style`/`pair_coeff` lines.
fn lammps_force<S: Space>(style: &str, coeff: &str, c: &Case<S>) -> Lammps<S> {
    let [ri, rj] = c.radii;
    let meff = c.masses[0] * c.masses[1] / (c.masses[0] + c.masses[1]);
    let n = c.n;
    let delta = c.overlap;
    let reff = ri * rj / (ri + rj);
    let a = (delta * reff).sqrt();
    let vr = c.v[0] - c.v[1];
    let vn = S::dot(&vr, &n);
    let vt = vr - n * vn;
    // Pure rolling of equal spheres: no slip from spin (checked by the caller).
    let style: Vec<&str> = style.split_whitespace().collect();
    let mut torque = S::zero_angular();
    let (fn_total, ft) = if style[1].starts_with("gran/") {
        // pair_style gran/<x> kn kt gamman gammat xmu dampflag
        let p = numbers(
            &style[2..]
                .iter()
                .map(|t| if *t == "NULL" { "0" } else { t })
                .collect::<Vec<_>>(),
        );
        let (kn, kt, gn, gt, mu, dampflag) = (p[0], p[1], p[2], p[3], p[4], p[5]);
        let gt = if dampflag == 0.0 { 0.0 } else { gt };
        let poly = if style[1] == "gran/hertz/history" {
            a
        } else {
            1.0
        };
        let fnv = (kn * delta - meff * gn * vn) * poly;
        let shear = if style[1] == "gran/hooke" {
            S::zero()
        } else {
            vt * c.dt
        };
        let ft = -(shear * kt + vt * (meff * gt)) * poly;
        let cap = mu * fnv.abs();
        (fnv, (ft, cap))
    } else {
        assert_eq!(style[1], "granular");
        let t: Vec<&str> = coeff.split_whitespace().collect();
        assert_eq!(&t[..3], &["pair_coeff", "*", "*"]);
        let (normal, kn, eta0) = (
            t[3],
            t[4].parse::<f64>().unwrap(),
            t[5].parse::<f64>().unwrap(),
        );
        let knfac = if normal == "hertz" { kn * a } else { kn };
        let mut k = 6;
        let mut eta = 0.0;
        let mut ft = S::zero();
        let mut cap = 0.0;
        let mut fne = 0.0;
        while k < t.len() {
            match t[k] {
                "damping" => {
                    eta = match t[k + 1] {
                        "mass_velocity" => eta0 * meff,
                        "viscoelastic" => eta0 * a * meff,
                        "tsuji" => {
                            let e = eta0;
                            let beta = 1.2728 - 4.2783 * e + 11.087 * e.powi(2)
                                - 22.348 * e.powi(3)
                                + 27.467 * e.powi(4)
                                - 18.022 * e.powi(5)
                                + 4.8218 * e.powi(6);
                            beta * (meff * knfac).sqrt()
                        }
                        other => panic!("damping {other}"),
                    };
                    fne = knfac * delta - eta * vn;
                    k += 2;
                }
                "tangential" => {
                    let p = numbers(
                        &t[k + 2..k + 2 + if t[k + 1] == "linear_nohistory" { 2 } else { 3 }],
                    );
                    ft = match t[k + 1] {
                        "linear_nohistory" => {
                            cap = p[1] * fne.abs();
                            -(vt * (p[0] * eta))
                        }
                        "linear_history" => {
                            cap = p[2] * fne.abs();
                            -(vt * c.dt * p[0]) - vt * (p[1] * eta)
                        }
                        "mindlin" => {
                            cap = p[2] * fne.abs();
                            -(vt * c.dt * (p[0] * a)) - vt * (p[1] * eta)
                        }
                        other => panic!("tangential {other}"),
                    };
                    k += if t[k + 1] == "linear_nohistory" { 4 } else { 5 };
                }
                "rolling" => {
                    assert_eq!(t[k + 1], "sds");
                    let p = numbers(&t[k + 2..k + 5]);
                    let vroll = S::spin_velocity(&(c.w[0] - c.w[1]), &n) * reff;
                    let fr = -(vroll * c.dt * p[0]) - vroll * p[1];
                    assert!(
                        S::norm_squared(&fr).sqrt() <= p[2] * fne.abs(),
                        "rolling slides"
                    );
                    torque = S::moment(&n, &fr) * reff;
                    k += 5;
                }
                other => panic!("keyword {other}"),
            }
        }
        (fne, (ft, cap))
    };
    let (ft, cap) = ft;
    Lammps {
        force: n * fn_total + ft,
        torque,
        cap_bites: S::norm_squared(&ft).sqrt() > cap,
    }
}

/// Our force and torque on `i`.
fn ours<S: Space>(spec: &LawSpec, c: &Case<S>) -> (S::Vector, S::Angular) {
    struct Eval<'a, S: Space>(&'a Case<S>);
    impl<S: Space> LawVisitor<S> for Eval<'_, S> {
        type Output = (S::Vector, S::Angular);
        fn visit<L: ContactLaw<S> + Copy + std::fmt::Debug + 'static>(
            self,
            law: L,
        ) -> Self::Output {
            let c = self.0;
            let state = PairState {
                separation: c.n * (c.radii[0] + c.radii[1] - c.overlap),
                radii: c.radii,
                velocities: c.v,
                angular_velocities: c.w,
                effective_mass: effective_mass(c.masses[0], c.masses[1]),
                kinds: [Kind::GRAIN; 2],
            };
            let f = pair_forces(&law, &state, c.dt, &mut L::History::default()).unwrap();
            (f.force, f.torque_i)
        }
    }
    spec.visit::<S, _>(Eval(c)).unwrap()
}

fn check<S: Space>(spec: &LawSpec, c: &Case<S>) -> String {
    let l = lammps_pair(spec, S::DIM).unwrap();
    let lf = lammps_force(&l.pair_style, &l.pair_coeff, c);
    assert!(
        !lf.cap_bites,
        "the check must stay below the Coulomb cap: {l:?}"
    );
    let (f, t) = ours(spec, c);
    let scale = S::norm_squared(&lf.force).sqrt();
    let err = S::norm_squared(&(f - lf.force)).sqrt();
    assert!(
        err <= 1e-12 * scale,
        "{l:?}: force {f:?} vs LAMMPS {:?}",
        lf.force
    );
    let tscale = scale * c.radii[0];
    let terr = S::angular_norm_squared(&(t - lf.torque)).sqrt();
    if S::angular_norm_squared(&lf.torque) > 0.0 {
        assert!(
            terr <= 1e-12 * tscale,
            "{l:?}: torque {t:?} vs LAMMPS {:?}",
            lf.torque
        );
    }
    // Friction really acts in the frictional rows (the check is not vacuous).
    let tangential = f - c.n * S::dot(&f, &c.n);
    if spec.mu > 0.0 && spec.rolling.is_none() {
        assert!(S::norm_squared(&tangential).sqrt() > 1e-6 * scale, "{l:?}");
    }
    format!("{}\n{}", l.pair_style, l.pair_coeff)
}

fn case3() -> Case<Dim3> {
    Case {
        n: Vec3::new(1.0, 2.0, 2.0) / 3.0,
        radii: [0.5, 0.7],
        masses: [0.52, 1.44],
        overlap: 0.01,
        // Approaching (v_n < 0) with some sliding velocity.
        v: [Vec3::new(-0.3, -0.2, 0.1), Vec3::new(0.1, 0.05, 0.2)],
        w: [Vec3::zeros(); 2],
        dt: 1e-3,
    }
}

fn case2() -> Case<Dim2> {
    Case {
        n: Vec2::new(0.6, 0.8),
        radii: [0.5, 0.7],
        masses: [0.79, 1.54],
        overlap: 0.01,
        v: [Vec2::new(-0.3, -0.2), Vec2::new(0.1, 0.25)],
        w: [0.0; 2],
        dt: 1e-3,
    }
}

#[test]
fn hard_wired_gran_styles() {
    let hooke = LawSpec::viscous(785.0, 1.0, 2.0);
    assert!(check(&hooke, &case2()).contains("gran/hooke "));
    let hooke_history = LawSpec {
        mu: 0.5,
        gamma_t: 1.0,
        ..hooke
    };
    assert!(check(&hooke_history, &case2()).contains("gran/hooke/history"));
    let hertz = LawSpec {
        damping: DampingForm::HertzViscous,
        mu: 0.5,
        gamma_t: 3.0,
        ..LawSpec::viscous(1.0e4, 1.5, 6.0)
    };
    assert!(check(&hertz, &case3()).contains("gran/hertz/history"));
}

#[test]
fn pair_granular_rows() {
    let e = 1.0e4;
    // Hertz, constant-rate dashpot, linear (k_t ∝ a) friction with a dashpot.
    let viscous = LawSpec {
        mu: 0.5,
        gamma_t: 1.0,
        ..LawSpec::viscous(e, 1.5, 4.0)
    };
    assert!(check(&viscous, &case3()).contains("damping mass_velocity tangential mindlin"));
    // Hertz–Mindlin with the restitution dashpot and a tangential dashpot.
    let hm = LawSpec {
        tangential_damping: Some(0.5),
        ..LawSpec::hertz_mindlin(e, 0.6, 0.5, 0.3)
    };
    assert!(check(&hm, &case3()).contains("damping tsuji tangential mindlin"));
    // Hertz dashpot with Mindlin friction.
    let visco = LawSpec {
        damping: DampingForm::HertzViscous,
        gamma_n: 6.0,
        restitution: None,
        ..hm
    };
    assert!(check(&visco, &case3()).contains("damping viscoelastic tangential mindlin"));
    // Frictionless restitution dashpot.
    let smooth = LawSpec::with_restitution(e, 1.5, 0.3);
    assert!(check(&smooth, &case3()).contains("tangential linear_nohistory 0 0"));
    // 2D Hookean with the restitution dashpot and linear friction.
    let hooke = LawSpec {
        mu: 0.5,
        ..LawSpec::with_restitution(785.0, 1.0, 0.5)
    };
    assert!(check(&hooke, &case2()).contains("hooke 785 "));
}

#[test]
fn rolling_sds_row() {
    let spec = LawSpec {
        rolling: Some(RollingResistance::new(200.0, 0.5, 0.2).unwrap()),
        ..LawSpec::hertz_mindlin(1.0e4, 0.6, 0.5, 0.3)
    };
    // Equal spheres rolling on each other without slip: ω_j = −ω_i, no
    // translational sliding; only the rolling torque acts tangentially.
    let w = Vec3::new(0.4, -1.0, 0.7);
    let c = Case {
        radii: [0.5, 0.5],
        masses: [0.52, 0.52],
        v: [Vec3::new(-0.1, -0.2, -0.2), Vec3::zeros()],
        w: [w, -w],
        ..case3()
    };
    // v_i − v_j is along n: no translational slip.
    assert!((c.v[0] - c.n * c.v[0].dot(&c.n)).norm() < 1e-16);
    let lines = check(&spec, &c);
    assert!(lines.contains("rolling sds 200 0.5 0.2"), "{lines}");
    let (_, t) = ours(&spec, &c);
    assert!(t.norm() > 0.0);
}

#[test]
fn laws_without_an_equivalent_say_why() {
    let unmatched = |spec: LawSpec, dim: usize| match lammps_pair(&spec, dim) {
        Err(NoLammpsEquivalent::Unmatched(why)) => why,
        other => panic!("{other:?}"),
    };
    assert!(unmatched(LawSpec::viscous(1.0, 2.0, 0.0), 2).contains("power-law"));
    assert!(unmatched(LawSpec::viscous(1.0, 1.0, 0.0), 3).contains("depends on the pair"));
    assert!(unmatched(LawSpec::viscous(1.0, 1.5, 0.0), 2).contains("depends on the pair"));
    let dashpot_only_tangential = LawSpec {
        mu: 0.5,
        gamma_t: 1.0,
        ..LawSpec::with_restitution(1.0e4, 1.5, 0.5)
    };
    assert!(unmatched(dashpot_only_tangential, 3).contains("restitution"));
    assert!(matches!(
        lammps_pair(&LawSpec::viscous(-1.0, 1.0, 0.0), 2),
        Err(NoLammpsEquivalent::Invalid(_))
    ));
}
