//! How much the fitted exponent depends on the fit rule: each series under
//! the primary protocol and under four alternatives, declared (in the
//! report's protocol section and here) before they were run:
//!
//! - **(a) overlap cut:** only runs whose largest overlap stayed below
//!   `0.3 d` and whose `F_max` is above `10 M g` (no plateau rule beyond
//!   that), then the protocol's fit;
//! - **(b) fixed window:** only speeds `0.02 ≤ v0/v_b ≤ 0.3`, no plateau
//!   rule;
//! - **(c) local exponent at `v0/v_b = 0.1`:** the protocol's running
//!   exponent in the window whose centre is nearest 0.1 (in log);
//! - **(d) leave one speed out:** the protocol's fit again without each of
//!   the speeds it used, one at a time; the range of the exponents.
//!
//! A conclusion that holds under every rule is robust to the choice of
//! rule; one that holds under the primary only is reported as such.

use scaling_fit::protocol::{Rules, SeriesFit, fit_series};
use serde::{Deserialize, Serialize};

use crate::fit::{Extraction, runs};
use crate::table::Row;

/// The largest overlap (of the smaller diameter) rule (a) keeps.
pub const OVERLAP_CUT: f64 = 0.3;
/// The `F_max/(M g)` rule (a) requires.
pub const WEIGHT_CUT: f64 = 10.0;
/// Rule (b)'s window of `v0/v_b`.
pub const WINDOW: (f64, f64) = (0.02, 0.3);
/// Rule (c)'s speed.
pub const LOCAL_AT: f64 = 0.1;

/// An exponent and its 95 % interval (NaN where there is none).
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Exponent {
    /// The exponent.
    pub value: f64,
    /// Its 95 % interval.
    pub ci95: [f64; 2],
    /// Points (or runs, for a local exponent) it rests on.
    pub used: usize,
}

/// One series' `F_max` exponent under each rule.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sensitivity {
    /// The series.
    pub series: String,
    /// The primary protocol.
    pub primary: Option<Exponent>,
    /// (a) the overlap and weight cut.
    pub overlap_cut: Option<Exponent>,
    /// (b) the fixed window.
    pub fixed_window: Option<Exponent>,
    /// (c) the local exponent nearest `v0/v_b = 0.1`, with its window's
    /// centre.
    pub local: Option<(f64, Exponent)>,
    /// (d) the smallest and largest exponent leaving one speed out.
    pub leave_one_out: Option<[f64; 2]>,
}

fn of(fit: &SeriesFit) -> Option<Exponent> {
    fit.force.as_ref().map(|f| Exponent {
        value: f.exponent,
        ci95: f.exponent_ci95,
        used: f.used,
    })
}

/// The sensitivity of series `series` of `rows` (its rows only are used).
pub fn series_sensitivity(rows: &[Row], series: &str, rules: &Rules) -> Sensitivity {
    let mine: Vec<Row> = rows
        .iter()
        .filter(|r| r.series == series)
        .cloned()
        .collect();
    let fit = |rows: &[Row], rules: &Rules| fit_series(series, &runs(rows, Extraction::Raw), rules);
    let primary_fit = fit(&mine, rules);
    let no_plateau = Rules {
        plateau_factor: 0.0,
        ..rules.clone()
    };
    let cut: Vec<Row> = mine
        .iter()
        .filter(|r| r.max_overlap < OVERLAP_CUT && r.f_max_raw > WEIGHT_CUT * r.weight)
        .cloned()
        .collect();
    let window: Vec<Row> = mine
        .iter()
        .filter(|r| {
            r.speed_ratio >= WINDOW.0 * (1.0 - 1e-9) && r.speed_ratio <= WINDOW.1 * (1.0 + 1e-9)
        })
        .cloned()
        .collect();
    let local = primary_fit
        .running
        .iter()
        .min_by(|a, b| {
            let d = |s: f64| (s / LOCAL_AT).ln().abs();
            d(a.speed_ratio).total_cmp(&d(b.speed_ratio))
        })
        .map(|l| {
            (
                l.speed_ratio,
                Exponent {
                    value: l.force_exponent,
                    ci95: l.force_ci95,
                    used: l.runs,
                },
            )
        });
    let quick = Rules {
        bootstrap: 0,
        ..rules.clone()
    };
    let used: Vec<f64> = primary_fit
        .points
        .iter()
        .filter(|p| !p.plateau && !p.above_range)
        .map(|p| p.speed_ratio)
        .collect();
    let loo: Vec<f64> = used
        .iter()
        .filter_map(|v| {
            let without: Vec<Row> = mine
                .iter()
                .filter(|r| r.speed_ratio != *v)
                .cloned()
                .collect();
            fit(&without, &quick).force.map(|f| f.exponent)
        })
        .collect();
    Sensitivity {
        series: series.to_string(),
        primary: of(&primary_fit),
        overlap_cut: of(&fit(&cut, &no_plateau)),
        fixed_window: of(&fit(&window, &no_plateau)),
        local,
        leave_one_out: (loo.len() == used.len() && !loo.is_empty()).then(|| {
            [
                loo.iter().copied().fold(f64::INFINITY, f64::min),
                loo.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ]
        }),
    }
}

/// Whether `x` lies in every interval given (a verdict that holds under
/// every rule that has one); `None` if no rule gave an interval.
pub fn inside_every(s: &Sensitivity, x: f64) -> Option<bool> {
    let intervals: Vec<[f64; 2]> = [s.primary, s.overlap_cut, s.fixed_window]
        .into_iter()
        .flatten()
        .map(|e| e.ci95)
        .chain(s.local.map(|l| l.1.ci95))
        .filter(|c| c[0].is_finite() && c[1].is_finite())
        .collect();
    (!intervals.is_empty()).then(|| intervals.iter().all(|c| c[0] <= x && x <= c[1]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rows on `F̂ = 0.5 v^{4/3}` over 1e-3 … 1, two positions each, with
    /// a plateau below v = 0.01 and large overlaps above v = 0.5.
    fn rows() -> Vec<Row> {
        let mut v = Vec::new();
        for k in 0..13 {
            let s = 10f64.powf(-3.0 + 0.25 * k as f64);
            for w in [0.98, 1.02] {
                let f = w * 0.5 * s.powf(4.0 / 3.0);
                v.push(Row {
                    series: "a".into(),
                    speed_ratio: s,
                    force_unit: 1.0,
                    time_unit: 1.0,
                    f_max_raw: f,
                    force: f,
                    t_max_raw: w * s.powf(-2.0 / 3.0),
                    time: w * s.powf(-2.0 / 3.0),
                    weight: 1e-4,
                    max_overlap: if s > 0.5 { 0.8 } else { 0.05 },
                    ..Row::default()
                });
            }
        }
        v
    }

    #[test]
    fn every_rule_recovers_a_clean_power_law() {
        let s = series_sensitivity(&rows(), "a", &Rules::default());
        for e in [s.primary, s.overlap_cut, s.fixed_window] {
            let e = e.expect("a fit");
            assert!((e.value - 4.0 / 3.0).abs() < 0.02, "{e:?}");
        }
        let (at, local) = s.local.unwrap();
        assert!((at / 0.1).ln().abs() < 0.5, "{at}");
        assert!((local.value - 4.0 / 3.0).abs() < 0.05, "{local:?}");
        let [lo, hi] = s.leave_one_out.unwrap();
        assert!(lo <= hi && (lo - 4.0 / 3.0).abs() < 0.02 && (hi - 4.0 / 3.0).abs() < 0.02);
        // (a) leaves out the large overlaps and the runs under 10 M g.
        assert!(s.overlap_cut.unwrap().used < s.primary.unwrap().used);
        assert_eq!(inside_every(&s, 4.0 / 3.0), Some(true));
        assert_eq!(inside_every(&s, 1.0), Some(false));
    }
}
