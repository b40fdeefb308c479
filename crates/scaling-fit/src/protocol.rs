//! The fit protocol, on named rows. Fixed before any exponent was looked at
//! and not tuned afterwards:
//!
//! 1. **Ensembles.** Runs of one series at the same `v0/v_b` (several
//!    lateral positions) are one point: the mean of `F̂ = F_max/unit` and
//!    `t̂ = t_max v_b/D`, with their sample standard deviation (the
//!    position-to-position scatter) and count.
//! 2. **Plateau.** A point whose mean `F̂` is below `plateau_factor · M g`
//!    (in the same unit; default 3) is on the slow-impact plateau
//!    `F_max ≈ M g` and is left out of the fits.
//! 3. **Upper end.** Points with `v0/v_b > upper_speed` (default 1: `v_b`,
//!    the top of the paper's range) are left out of the fits.
//! 4. **Fits.** `F̂ = A (v0/v_b)^b` and `t̂ = B (v0/v_b)^c` by least squares
//!    on the logs of the means of the points left, the same points for both,
//!    with standard errors and a seeded pairs-bootstrap 95 % interval
//!    ([`crate::fit_power_law`]).
//! 5. **Running exponent.** For every `window` adjacent speeds (default 3),
//!    all the runs in them (not the means), plateau and upper end included,
//!    are fitted alone: the local slope `d ln F̂ / d ln(v0/v_b)` and
//!    `d ln t̂ / d ln(v0/v_b)` at the geometric mean of those speeds, with a
//!    95 % interval `b ± t_{0.975, n−2} · se`. This is where the reader sees
//!    over which speeds `4/3` holds.
//!
//! ```
//! use scaling_fit::protocol::{Rules, Run, fit_series};
//! // Two positions per speed on F̂ = 0.5 v^{4/3}, t̂ = 0.3 v^{−2/3}, with a
//! // ±2 % scatter between positions, and M g/unit = 1e-4.
//! let mut runs = Vec::new();
//! for k in 0..8 {
//!     let v = 10f64.powf(-2.0 + 0.25 * k as f64);
//!     for s in [0.98, 1.02] {
//!         runs.push(Run { series: "a".into(), speed_ratio: v, force: s * 0.5 * v.powf(4.0 / 3.0),
//!                         time: s * 0.3 * v.powf(-2.0 / 3.0), weight: 1e-4 });
//!     }
//! }
//! let fit = fit_series("a", &runs, &Rules::default());
//! let f = fit.force.unwrap();
//! assert!((f.exponent - 4.0 / 3.0).abs() < 1e-9);
//! assert_eq!(fit.running.len(), 6);
//! # Ok::<(), scaling_fit::FitError>(())
//! ```

use serde::{Deserialize, Serialize};

use crate::{FitOptions, PowerLawFit, fit_power_law};

/// One impact in dimensionless groups.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Run {
    /// The series it belongs to (a figure's legend entry).
    pub series: String,
    /// `v0/v_b`.
    pub speed_ratio: f64,
    /// `F_max` / force unit (`K D` or `E* D²`).
    pub force: f64,
    /// `t_max v_b/D`.
    pub time: f64,
    /// `M g` / force unit.
    pub weight: f64,
}

/// The protocol's parameters (see the module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Rules {
    /// Points with mean `F̂ < plateau_factor · M g` are on the plateau.
    pub plateau_factor: f64,
    /// Points with `v0/v_b` above this are beyond the fitted range.
    pub upper_speed: f64,
    /// Adjacent speeds per running-exponent fit (≥ 2).
    pub window: usize,
    /// Bootstrap resamples of the fits (0 for none).
    pub bootstrap: usize,
    /// Bootstrap seed.
    pub seed: u64,
}

impl Default for Rules {
    fn default() -> Self {
        Self {
            plateau_factor: crate::FitOptions::default().plateau_factor,
            upper_speed: 1.0,
            window: 3,
            bootstrap: 2000,
            seed: 1,
        }
    }
}

/// One speed of a series: the ensemble of its runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// `v0/v_b`.
    pub speed_ratio: f64,
    /// Runs (positions) at this speed.
    pub runs: usize,
    /// Mean `F̂`.
    pub force_mean: f64,
    /// Its sample standard deviation (NaN for one run).
    pub force_sd: f64,
    /// Mean `t̂`.
    pub time_mean: f64,
    /// Its sample standard deviation (NaN for one run).
    pub time_sd: f64,
    /// `M g` / force unit.
    pub weight: f64,
    /// Left out as on the plateau.
    pub plateau: bool,
    /// Left out as above `upper_speed`.
    pub above_range: bool,
}

/// A local exponent over a window of adjacent speeds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LocalSlope {
    /// Geometric mean of the window's speeds.
    pub speed_ratio: f64,
    /// Runs in the window.
    pub runs: usize,
    /// `d ln F̂ / d ln(v0/v_b)`.
    pub force_exponent: f64,
    /// Its 95 % interval.
    pub force_ci95: [f64; 2],
    /// `d ln t̂ / d ln(v0/v_b)`.
    pub time_exponent: f64,
    /// Its 95 % interval.
    pub time_ci95: [f64; 2],
}

/// The protocol's result for one series.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SeriesFit {
    /// The series.
    pub series: String,
    /// Its points, by speed.
    pub points: Vec<Point>,
    /// The `F̂` fit (`None` with the reason in `error` if too few points).
    pub force: Option<PowerLawFit>,
    /// The `t̂` fit over the same points.
    pub time: Option<PowerLawFit>,
    /// Why a fit is missing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// The running exponent.
    pub running: Vec<LocalSlope>,
}

/// Mean and sample standard deviation of `v` (sd NaN for one value).
pub fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let sd = if v.len() > 1 {
        (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        f64::NAN
    };
    (mean, sd)
}

/// Two-sided 95 % quantile of Student's t with `dof` degrees of freedom.
pub fn t_975(dof: usize) -> f64 {
    const T: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    match dof {
        0 => f64::INFINITY,
        1..=30 => T[dof - 1],
        31..=60 => 2.042 - (dof - 30) as f64 * (2.042 - 2.000) / 30.0,
        _ => 1.96,
    }
}

/// The runs of `series` grouped by speed (ascending), with the plateau and
/// range flags of `rules`.
pub fn points(series: &str, runs: &[Run], rules: &Rules) -> Vec<Point> {
    let mut by_speed: Vec<(f64, Vec<&Run>)> = Vec::new();
    for r in runs.iter().filter(|r| r.series == series) {
        match by_speed.iter_mut().find(|g| g.0 == r.speed_ratio) {
            Some(g) => g.1.push(r),
            None => by_speed.push((r.speed_ratio, vec![r])),
        }
    }
    by_speed.sort_by(|a, b| a.0.total_cmp(&b.0));
    by_speed
        .into_iter()
        .map(|(v, rs)| {
            let f: Vec<f64> = rs.iter().map(|r| r.force).collect();
            let t: Vec<f64> = rs.iter().map(|r| r.time).collect();
            let ((fm, fs), (tm, ts)) = (mean_sd(&f), mean_sd(&t));
            let weight = rs[0].weight;
            Point {
                speed_ratio: v,
                runs: rs.len(),
                force_mean: fm,
                force_sd: fs,
                time_mean: tm,
                time_sd: ts,
                weight,
                plateau: fm < rules.plateau_factor * weight,
                above_range: v > rules.upper_speed,
            }
        })
        .collect()
}

/// The protocol on the runs of `series` (others in `runs` are ignored).
pub fn fit_series(series: &str, runs: &[Run], rules: &Rules) -> SeriesFit {
    let pts = points(series, runs, rules);
    let opts = FitOptions {
        bootstrap: rules.bootstrap,
        seed: rules.seed,
        ..FitOptions::default()
    };
    let used: Vec<&Point> = pts
        .iter()
        .filter(|p| !p.plateau && !p.above_range)
        .collect();
    let x: Vec<f64> = used.iter().map(|p| p.speed_ratio).collect();
    let fy: Vec<f64> = used.iter().map(|p| p.force_mean).collect();
    let ty: Vec<f64> = used.iter().map(|p| p.time_mean).collect();
    let (force, time, error) = match (fit_power_law(&x, &fy, &opts), fit_power_law(&x, &ty, &opts))
    {
        (Ok(f), Ok(t)) => (Some(f), Some(t), None),
        (Err(e), _) => (None, None, Some(format!("F_max fit: {e}"))),
        (_, Err(e)) => (None, None, Some(format!("t_max fit: {e}"))),
    };
    let mine: Vec<&Run> = runs.iter().filter(|r| r.series == series).collect();
    let running = running_exponent(&pts, &mine, rules.window.max(2));
    SeriesFit {
        series: series.to_string(),
        points: pts,
        force,
        time,
        error,
        running,
    }
}

/// The protocol on every series of `runs`, in order of first appearance.
pub fn fit_all(runs: &[Run], rules: &Rules) -> Vec<SeriesFit> {
    let mut names: Vec<&str> = Vec::new();
    for r in runs {
        if !names.contains(&r.series.as_str()) {
            names.push(&r.series);
        }
    }
    names.iter().map(|s| fit_series(s, runs, rules)).collect()
}

fn running_exponent(pts: &[Point], runs: &[&Run], window: usize) -> Vec<LocalSlope> {
    let no_boot = FitOptions {
        bootstrap: 0,
        ..FitOptions::default()
    };
    let mut out = Vec::new();
    if pts.len() < window {
        return out;
    }
    for w in pts.windows(window) {
        let speeds: Vec<f64> = w.iter().map(|p| p.speed_ratio).collect();
        let inside: Vec<&&Run> = runs
            .iter()
            .filter(|r| speeds.contains(&r.speed_ratio))
            .collect();
        let x: Vec<f64> = inside.iter().map(|r| r.speed_ratio).collect();
        let f: Vec<f64> = inside.iter().map(|r| r.force).collect();
        let t: Vec<f64> = inside.iter().map(|r| r.time).collect();
        let (Ok(ff), Ok(tf)) = (
            fit_power_law(&x, &f, &no_boot),
            fit_power_law(&x, &t, &no_boot),
        ) else {
            continue;
        };
        let q = t_975(x.len().saturating_sub(2));
        // A perfect fit has se = 0 (and NaN only for 2 points): the
        // interval is then the point itself, or unbounded.
        let ci = |b: f64, se: f64| {
            let h = if se.is_finite() {
                q * se
            } else {
                f64::INFINITY
            };
            [b - h, b + h]
        };
        let centre = (speeds.iter().map(|v| v.ln()).sum::<f64>() / speeds.len() as f64).exp();
        out.push(LocalSlope {
            speed_ratio: centre,
            runs: x.len(),
            force_exponent: ff.exponent,
            force_ci95: ci(ff.exponent, ff.exponent_se),
            time_exponent: tf.exponent,
            time_ci95: ci(tf.exponent, tf.exponent_se),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn runs(n_speeds: usize, positions: &[f64], weight: f64) -> Vec<Run> {
        let mut v = Vec::new();
        for k in 0..n_speeds {
            let s = 10f64.powf(-3.0 + 0.5 * k as f64);
            for p in positions {
                // A plateau at F̂ = weight for slow speeds, 4/3 above it.
                let f = (0.5 * s.powf(4.0 / 3.0)).max(weight) * p;
                v.push(Run {
                    series: "s".into(),
                    speed_ratio: s,
                    force: f,
                    time: 0.3 * s.powf(-2.0 / 3.0) * p,
                    weight,
                });
            }
        }
        v
    }

    #[test]
    fn the_plateau_and_the_upper_end_are_left_out() {
        // Speeds 1e-3 … 10^{1.5}; plateau where 0.5 v^{4/3} < 3 × 1e-3.
        let r = runs(10, &[1.0], 1e-3);
        let fit = fit_series("s", &r, &Rules::default());
        let plateau: Vec<bool> = fit.points.iter().map(|p| p.plateau).collect();
        let above: Vec<bool> = fit.points.iter().map(|p| p.above_range).collect();
        // 0.5 v^{4/3} ≥ 3e-3 ⇔ v ≥ 0.0215: 1e-3, 3.2e-3, 1e-2 are out.
        assert_eq!(&plateau[..4], &[true, true, true, false]);
        // v > 1: 10^{0.5}, 10, 10^{1.5}.
        assert_eq!(above.iter().filter(|a| **a).count(), 3);
        let f = fit.force.unwrap();
        assert_eq!(f.used, 4);
        assert!((f.exponent - 4.0 / 3.0).abs() < 1e-9);
        assert!((fit.time.unwrap().exponent + 2.0 / 3.0).abs() < 1e-9);
    }

    #[test]
    fn the_running_exponent_shows_the_plateau_and_the_law() {
        // Plateau F̂ = 3e-3 up to v ≈ 0.038: the first window (1e-3 … 1e-2)
        // lies wholly on it.
        let r = runs(10, &[0.97, 1.0, 1.03], 3e-3);
        let fit = fit_series("s", &r, &Rules::default());
        assert_eq!(fit.running.len(), 8);
        // Deep in the plateau the local slope is 0; on the law, 4/3, each
        // within its interval.
        let first = &fit.running[0];
        assert!(first.force_exponent.abs() < 1e-9);
        let last = fit.running.last().unwrap();
        assert!((last.force_exponent - 4.0 / 3.0).abs() < 1e-9);
        assert!(last.force_ci95[0] <= 4.0 / 3.0 && 4.0 / 3.0 <= last.force_ci95[1]);
        // The position scatter is the same at every speed, so it adds no
        // slope: the interval is tight but the points scatter, so nonzero.
        assert!(last.force_ci95[1] > last.force_ci95[0]);
    }

    #[test]
    fn ensembles_give_the_scatter() {
        let r = runs(6, &[0.9, 1.1], 1e-9);
        let p = points("s", &r, &Rules::default());
        assert_eq!(p.len(), 6);
        assert!(p.iter().all(|p| p.runs == 2));
        // sd of {0.9, 1.1} × f is 0.1414 f.
        let rel = p[3].force_sd / p[3].force_mean;
        assert!((rel - 0.02f64.sqrt()).abs() < 1e-12, "{rel}");
    }

    #[test]
    fn t_quantiles_fall_toward_the_normal_value() {
        assert!((t_975(1) - 12.706).abs() < 1e-9);
        assert!(t_975(10) > t_975(30) && t_975(30) > t_975(100));
        assert_eq!(t_975(1000), 1.96);
    }
}
