//! Fits of synthetic data with known exponents.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scaling_fit::*;

/// Standard normal by Box–Muller.
fn normal(rng: &mut Pcg64) -> f64 {
    let (u, v): (f64, f64) = (rng.random::<f64>().max(1e-300), rng.random());
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

fn data(n: usize, b: f64, sigma: f64, rng: &mut Pcg64) -> (Vec<f64>, Vec<f64>) {
    let x: Vec<f64> = (0..n)
        .map(|k| 10f64.powf(-3.0 + 3.0 * k as f64 / (n - 1) as f64))
        .collect();
    let y = x
        .iter()
        .map(|v| 0.7 * v.powf(b) * (sigma * normal(rng)).exp())
        .collect();
    (x, y)
}

#[test]
fn recovers_exponents_from_noisy_data() {
    let mut rng = Pcg64::seed_from_u64(1);
    for b in [4.0 / 3.0, -2.0 / 3.0, 1.0] {
        let (x, y) = data(12, b, 0.05, &mut rng);
        let fit = fit_power_law(&x, &y, &FitOptions::default()).unwrap();
        // Within 4 standard errors (a 6e-5 chance to fail for a correct fit).
        assert!((fit.exponent - b).abs() < 4.0 * fit.exponent_se, "{fit:?}");
        assert!(fit.exponent_ci95[0] < fit.exponent && fit.exponent < fit.exponent_ci95[1]);
        assert!((fit.prefactor / 0.7 - 1.0).abs() < 0.2);
    }
}

#[test]
fn intervals_cover_the_truth_at_about_their_nominal_rate() {
    // 400 independent data sets; the 95 % intervals should cover the true
    // exponent in 95 % of them. With 400 trials the binomial standard error
    // is 1.1 %, so [0.90, 0.99] is a > 4σ band for a correct interval. The
    // percentile bootstrap with n = 15 is known to undercover slightly, so
    // it gets the lower end; the t-based SE interval must be close to 95 %.
    let mut rng = Pcg64::seed_from_u64(7);
    let b = 4.0 / 3.0;
    let (mut boot, mut se) = (0, 0);
    let trials = 400;
    for t in 0..trials {
        let (x, y) = data(15, b, 0.1, &mut rng);
        let fit = fit_power_law(
            &x,
            &y,
            &FitOptions {
                bootstrap: 400,
                seed: t,
                ..FitOptions::default()
            },
        )
        .unwrap();
        if fit.exponent_ci95[0] <= b && b <= fit.exponent_ci95[1] {
            boot += 1;
        }
        // t(13 dof) 97.5 % quantile = 2.160.
        if (fit.exponent - b).abs() <= 2.160 * fit.exponent_se {
            se += 1;
        }
    }
    let (boot, se) = (boot as f64 / trials as f64, se as f64 / trials as f64);
    eprintln!("coverage: bootstrap {boot:.3}, t interval {se:.3}");
    assert!((0.88..=0.99).contains(&boot), "bootstrap coverage {boot}");
    assert!((0.91..=0.99).contains(&se), "SE coverage {se}");
}

#[test]
fn robust_fit_resists_outliers() {
    let mut rng = Pcg64::seed_from_u64(3);
    let (x, mut y) = data(20, 4.0 / 3.0, 0.03, &mut rng);
    // Two wild points, a factor 5 off.
    y[3] *= 5.0;
    y[15] /= 5.0;
    let plain = fit_power_law(
        &x,
        &y,
        &FitOptions {
            bootstrap: 0,
            ..FitOptions::default()
        },
    )
    .unwrap();
    let robust = fit_power_law(
        &x,
        &y,
        &FitOptions {
            bootstrap: 0,
            robust: true,
            ..FitOptions::default()
        },
    )
    .unwrap();
    assert!(
        (robust.exponent - 4.0 / 3.0).abs() < 0.03,
        "robust {}",
        robust.exponent
    );
    assert!(
        (plain.exponent - 4.0 / 3.0).abs() > (robust.exponent - 4.0 / 3.0).abs(),
        "robust should beat plain"
    );
}

#[test]
fn the_mg_plateau_is_excluded() {
    // F = max(M g, A v^{4/3}): a plateau below v ≈ 0.03 (in these units).
    let mut rng = Pcg64::seed_from_u64(4);
    let (x, y0) = data(16, 4.0 / 3.0, 0.02, &mut rng);
    let mg = 0.7 * 0.03f64.powf(4.0 / 3.0);
    let y: Vec<f64> = y0.iter().map(|v| v.max(mg)).collect();
    let plateau = vec![mg; y.len()];
    let naive = fit_power_law(
        &x,
        &y,
        &FitOptions {
            bootstrap: 0,
            ..FitOptions::default()
        },
    )
    .unwrap();
    let fit = fit_power_law_excluding(
        &x,
        &y,
        &plateau,
        &FitOptions {
            bootstrap: 0,
            ..FitOptions::default()
        },
    )
    .unwrap();
    assert!(!fit.excluded.is_empty());
    assert!(fit.excluded.iter().all(|&i| y[i] < 3.0 * mg));
    assert!((fit.exponent - 4.0 / 3.0).abs() < 0.05, "{}", fit.exponent);
    assert!(
        naive.exponent < fit.exponent - 0.1,
        "the plateau should bias a naive fit low"
    );
}

#[test]
fn collapse_scores_rank_collapses() {
    let mut rng = Pcg64::seed_from_u64(5);
    let a = data(10, 4.0 / 3.0, 0.02, &mut rng);
    let b = data(10, 4.0 / 3.0, 0.02, &mut rng);
    let (good, _) = collapse_score(&[a.clone(), b.clone()]).unwrap();
    let shifted = (b.0.clone(), b.1.iter().map(|v| 2.0 * v).collect());
    let (bad, per) = collapse_score(&[a, shifted]).unwrap();
    assert!(good < 0.02 && bad > 0.1, "{good} {bad}");
    assert_eq!(per.len(), 2);
}

#[test]
fn bad_inputs_are_named() {
    let o = FitOptions::default();
    assert!(matches!(
        fit_power_law(&[1.0, 2.0], &[1.0], &o),
        Err(FitError::Length { .. })
    ));
    assert!(matches!(
        fit_power_law(&[1.0, 2.0, 3.0], &[1.0, -1.0, 2.0], &o),
        Err(FitError::NotPositive {
            name: "y",
            index: 1,
            ..
        })
    ));
    assert!(matches!(
        fit_power_law(&[1.0, f64::NAN, 3.0], &[1.0, 1.0, 2.0], &o),
        Err(FitError::NotPositive { name: "x", .. })
    ));
    assert!(matches!(
        fit_power_law(&[1.0, 2.0], &[1.0, 2.0], &o),
        Err(FitError::TooFew(2))
    ));
    assert!(matches!(
        fit_power_law(&[2.0, 2.0, 2.0], &[1.0, 2.0, 3.0], &o),
        Err(FitError::Degenerate)
    ));
    let msg = fit_power_law(&[1.0, 2.0, 3.0], &[1.0, 0.0, 2.0], &o)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("y[1]") && msg.contains("> 0"));
}

#[test]
fn groups_are_the_papers() {
    // 2D: K = 785, σ = 1 ⇒ v_b = 28.02; D = 7.
    let (f, t, v) = groups::dimensionless_2d(54.95, 1.0, 2.802, 7.0, 785.0, 1.0);
    assert!(
        (f - 0.01).abs() < 1e-12
            && (t - 785f64.sqrt() / 7.0).abs() < 1e-12
            && (v - 2.802 / 785f64.sqrt()).abs() < 1e-12
    );
    let (f, _, v) = groups::dimensionless_3d(1.0e4, 1.0, 10.0, 1.0, 1.0e4, 1.0);
    assert!((f - 1.0).abs() < 1e-12 && (v - 0.1).abs() < 1e-12);
}
