//! Log–log power-law fits (faer QR), bootstrap intervals, plateau exclusion,
//! robust reweighting and the collapse score.

use faer::Mat;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

use crate::FitError;

/// Options of [`fit_power_law`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FitOptions {
    /// Exclude points with `y < plateau_factor · plateau` (e.g. `F_max`
    /// within a factor 3 of `M g`), where `plateau` is given per point by
    /// [`fit_power_law_excluding`]. Ignored by [`fit_power_law`].
    pub plateau_factor: f64,
    /// Bootstrap resamples (0 for none).
    pub bootstrap: usize,
    /// Seed of the bootstrap's PCG-64.
    pub seed: u64,
    /// Huber reweighting of outliers (tuning constant 1.345 on a MAD scale).
    pub robust: bool,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            plateau_factor: 3.0,
            bootstrap: 2000,
            seed: 1,
            robust: false,
        }
    }
}

/// A fitted power law `y = prefactor · x^exponent`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PowerLawFit {
    /// `b`.
    pub exponent: f64,
    /// Standard error of `b` (from the residual variance, n − 2 dof).
    pub exponent_se: f64,
    /// Bootstrap 95 % percentile interval of `b` (NaN without bootstrap).
    pub exponent_ci95: [f64; 2],
    /// `A`.
    pub prefactor: f64,
    /// Standard error of `ln A`.
    pub log_prefactor_se: f64,
    /// Points used.
    pub used: usize,
    /// Indices of points excluded (plateau).
    pub excluded: Vec<usize>,
    /// RMS residual in `ln y`.
    pub rms_log_residual: f64,
}

fn check(x: &[f64], y: &[f64]) -> Result<(), FitError> {
    if x.len() != y.len() {
        return Err(FitError::Length {
            x: x.len(),
            y: y.len(),
        });
    }
    for (name, v) in [("x", x), ("y", y)] {
        if let Some((index, &value)) = v
            .iter()
            .enumerate()
            .find(|(_, v)| !(v.is_finite() && **v > 0.0))
        {
            return Err(FitError::NotPositive { name, index, value });
        }
    }
    Ok(())
}

/// Weighted least squares of `ln y = a + b ln x` through faer's QR.
/// Returns `(a, b, cov)` with `cov` the unscaled `(AᵀWA)⁻¹`.
pub(crate) fn wls(
    lx: &[f64],
    ly: &[f64],
    w: &[f64],
) -> Result<(f64, f64, [[f64; 2]; 2]), FitError> {
    let n = lx.len();
    let a = Mat::<f64>::from_fn(n, 2, |i, j| w[i].sqrt() * if j == 0 { 1.0 } else { lx[i] });
    let b = Mat::<f64>::from_fn(n, 1, |i, _| w[i].sqrt() * ly[i]);
    let qr = a.qr();
    let r = qr.thin_R();
    let (r00, r01, r11) = (r[(0, 0)], r[(0, 1)], r[(1, 1)]);
    if r11.abs() <= 1e-12 * r00.abs().max(1.0) {
        return Err(FitError::Degenerate);
    }
    // Qᵀ b, then back substitution with R.
    let qtb = qr.compute_thin_Q().transpose() * &b;
    let coef_b = qtb[(1, 0)] / r11;
    let coef_a = (qtb[(0, 0)] - r01 * coef_b) / r00;
    // (AᵀA)⁻¹ = R⁻¹ R⁻ᵀ with R⁻¹ = [[1/r00, −r01/(r00 r11)], [0, 1/r11]].
    let (i00, i01, i11) = (1.0 / r00, -r01 / (r00 * r11), 1.0 / r11);
    let cov = [[i00 * i00 + i01 * i01, i01 * i11], [i01 * i11, i11 * i11]];
    Ok((coef_a, coef_b, cov))
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// `(a, b, unscaled covariance, weights)` of a fit on log data.
type LogFit = (f64, f64, [[f64; 2]; 2], Vec<f64>);

/// One fit (with robust reweighting if asked) on log data.
fn fit_logs(lx: &[f64], ly: &[f64], robust: bool) -> Result<LogFit, FitError> {
    let n = lx.len();
    let mut w = vec![1.0; n];
    let (mut a, mut b, mut cov) = wls(lx, ly, &w)?;
    if robust {
        // Huber IRLS: weights min(1, k s/|r|) with s = 1.4826 MAD.
        for _ in 0..50 {
            let r: Vec<f64> = (0..n).map(|i| ly[i] - a - b * lx[i]).collect();
            let mut abs: Vec<f64> = r.iter().map(|x| x.abs()).collect();
            let s = 1.4826 * median(&mut abs);
            if s <= 0.0 {
                break;
            }
            let k = 1.345 * s;
            let new: Vec<f64> = r
                .iter()
                .map(|x| if x.abs() <= k { 1.0 } else { k / x.abs() })
                .collect();
            let (na, nb, nc) = wls(lx, ly, &new)?;
            let done = (nb - b).abs() < 1e-12 * (1.0 + b.abs());
            (a, b, cov, w) = (na, nb, nc, new);
            if done {
                break;
            }
        }
    }
    Ok((a, b, cov, w))
}

/// Fits `y = A x^b` to all points.
pub fn fit_power_law(x: &[f64], y: &[f64], options: &FitOptions) -> Result<PowerLawFit, FitError> {
    fit_subset(x, y, (0..x.len()).collect(), Vec::new(), options)
}

/// Fits `y = A x^b` to the points with `y ≥ plateau_factor · plateau[i]`
/// (the `M g` plateau of slow impacts, where `F_max ≈ M g` and the power
/// law is cut off); the excluded indices are reported.
pub fn fit_power_law_excluding(
    x: &[f64],
    y: &[f64],
    plateau: &[f64],
    options: &FitOptions,
) -> Result<PowerLawFit, FitError> {
    check(x, y)?;
    if plateau.len() != y.len() {
        return Err(FitError::Length {
            x: plateau.len(),
            y: y.len(),
        });
    }
    if !(options.plateau_factor.is_finite() && options.plateau_factor >= 1.0) {
        return Err(FitError::InvalidOption {
            field: "plateau_factor",
            value: options.plateau_factor,
            allowed: "finite and >= 1",
        });
    }
    let (keep, drop): (Vec<usize>, Vec<usize>) =
        (0..y.len()).partition(|&i| y[i] >= options.plateau_factor * plateau[i]);
    fit_subset(x, y, keep, drop, options)
}

fn fit_subset(
    x: &[f64],
    y: &[f64],
    keep: Vec<usize>,
    excluded: Vec<usize>,
    options: &FitOptions,
) -> Result<PowerLawFit, FitError> {
    check(x, y)?;
    if keep.len() < 3 {
        return Err(FitError::TooFew(keep.len()));
    }
    let lx: Vec<f64> = keep.iter().map(|&i| x[i].ln()).collect();
    let ly: Vec<f64> = keep.iter().map(|&i| y[i].ln()).collect();
    let n = lx.len();
    let (a, b, cov, w) = fit_logs(&lx, &ly, options.robust)?;
    let rss: f64 = (0..n).map(|i| w[i] * (ly[i] - a - b * lx[i]).powi(2)).sum();
    let sigma2 = rss / (n as f64 - 2.0);
    let rms = ((0..n).map(|i| (ly[i] - a - b * lx[i]).powi(2)).sum::<f64>() / n as f64).sqrt();
    let mut ci = [f64::NAN, f64::NAN];
    if options.bootstrap > 0 {
        let mut rng = Pcg64::seed_from_u64(options.seed);
        let mut slopes = Vec::with_capacity(options.bootstrap);
        let (mut bx, mut by) = (vec![0.0; n], vec![0.0; n]);
        for _ in 0..options.bootstrap {
            for k in 0..n {
                let j = rng.random_range(0..n);
                bx[k] = lx[j];
                by[k] = ly[j];
            }
            // A resample with a single distinct x has no slope: skip it.
            if let Ok((_, s, _, _)) = fit_logs(&bx, &by, options.robust) {
                slopes.push(s);
            }
        }
        slopes.sort_by(f64::total_cmp);
        if !slopes.is_empty() {
            let q = |p: f64| {
                slopes[((p * (slopes.len() - 1) as f64).round() as usize).min(slopes.len() - 1)]
            };
            ci = [q(0.025), q(0.975)];
        }
    }
    Ok(PowerLawFit {
        exponent: b,
        exponent_se: (sigma2 * cov[1][1]).sqrt(),
        exponent_ci95: ci,
        prefactor: a.exp(),
        log_prefactor_se: (sigma2 * cov[0][0]).sqrt(),
        used: n,
        excluded,
        rms_log_residual: rms,
    })
}

/// Data-collapse quality of several series `(x, y)` (already in
/// dimensionless groups): one power law is fitted to all points pooled, and
/// the score is the RMS of `log10 y` about it (decades; 0 is a perfect
/// collapse). Also returns the RMS of each series about the master curve.
pub fn collapse_score(series: &[(Vec<f64>, Vec<f64>)]) -> Result<(f64, Vec<f64>), FitError> {
    let x: Vec<f64> = series.iter().flat_map(|s| s.0.iter().copied()).collect();
    let y: Vec<f64> = series.iter().flat_map(|s| s.1.iter().copied()).collect();
    let fit = fit_power_law(
        &x,
        &y,
        &FitOptions {
            bootstrap: 0,
            ..FitOptions::default()
        },
    )?;
    let dev = |xs: &[f64], ys: &[f64]| {
        let n = xs.len().max(1) as f64;
        (xs.iter()
            .zip(ys)
            .map(|(a, b)| (b.log10() - (fit.prefactor * a.powf(fit.exponent)).log10()).powi(2))
            .sum::<f64>()
            / n)
            .sqrt()
    };
    Ok((
        dev(&x, &y),
        series.iter().map(|s| dev(&s.0, &s.1)).collect(),
    ))
}
