//! Peak extraction from a force time series.
//!
//! Rule (fixed before looking at any data; see [`crate::early`] for the end
//! of the early stage):
//! - `t0` is the time of the first sample with a positive grain force on
//!   the intruder (first contact);
//! - the **peak** `F_max` (the primary observable, `f_max_raw`) is the
//!   largest upward grain force of the samples from `t0` to the end of the
//!   early stage, unsmoothed: a moving average as long as two grain contact
//!   times is as long as the whole rise at `v0 ≈ v_b` and would bias fast
//!   impacts low;
//! - the **smoothed peak** (`f_max_smooth`, reported beside it) is the
//!   largest centred moving average of `F` over `smoothing` time (two
//!   grain–grain contact times) in the same early stage; the ratio
//!   raw/smoothed shows where smoothing would matter;
//! - the **global peak** (`f_max_global`) is the largest raw force of the
//!   whole recorded run, reported so a late rise (3D ploughing) is visible;
//! - every `t_max` is the time of its peak after `t0`.

use serde::{Deserialize, Serialize};

use crate::early::{EarlyEnd, EarlyRule, EarlyStage};
use crate::sample::Sample;

/// The extracted peak (see the module docs for the rule).
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Extraction {
    /// First-contact time.
    pub t0: f64,
    /// `F_max`: the largest raw force in the early stage.
    pub f_max_raw: f64,
    /// Its time after `t0` (`t_max`).
    pub t_max_raw: f64,
    /// The largest smoothed force in the early stage.
    pub f_max_smooth: f64,
    /// Its time after `t0`.
    pub t_max_smooth: f64,
    /// The largest raw force of the whole recorded run.
    #[serde(default)]
    pub f_max_global: f64,
    /// Its time after `t0`.
    #[serde(default)]
    pub t_max_global: f64,
    /// End of the early stage, after `t0`.
    #[serde(default)]
    pub early_end: f64,
    /// What ended it.
    #[serde(default = "run_end")]
    pub early_end_by: EarlyEnd,
    /// Smoothing window used (time).
    pub smoothing: f64,
    /// Observation window: time from `t0` to the last sample.
    pub window: f64,
}

fn run_end() -> EarlyEnd {
    EarlyEnd::RunEnd
}

/// Extracts the peak of `samples` (uniformly spaced by `dt`): the early
/// stage is found by replaying [`EarlyStage`] with `rule`, and the smoothed
/// peak uses a centred moving average over `smoothing` time; `None` if the
/// intruder never touched.
pub fn extract(samples: &[Sample], dt: f64, smoothing: f64, rule: EarlyRule) -> Option<Extraction> {
    let first = samples.iter().position(|s| s.force > 0.0)?;
    let t0 = samples[first].time;
    let mut stage = EarlyStage::new(rule);
    let mut end = (samples.len() - 1, EarlyEnd::RunEnd);
    for (k, s) in samples.iter().enumerate() {
        if let Some(by) = stage.push(s) {
            end = (k, by);
            break;
        }
    }
    let after = &samples[first..];
    let early = &samples[first..=end.0.max(first)];
    let largest = |v: &[Sample]| {
        v.iter()
            .enumerate()
            .max_by(|a, b| a.1.force.total_cmp(&b.1.force))
            .map(|(k, s)| (k, s.force))
    };
    let (k_raw, raw) = largest(early)?;
    let (k_glob, global) = largest(after)?;
    let half = (0.5 * smoothing / dt).round() as usize;
    let n = after.len();
    // Prefix sums over the whole run for the centred average, so a window
    // reaching back before contact averages in the (zero) force there; it
    // is truncated only at the run's ends.
    let all = samples.len();
    let mut prefix = Vec::with_capacity(all + 1);
    prefix.push(0.0);
    for s in samples {
        prefix.push(prefix.last().copied().unwrap_or(0.0) + s.force);
    }
    let (mut k_s, mut best) = (0, f64::NEG_INFINITY);
    for k in 0..early.len() {
        let c = first + k;
        let (a, b) = (c.saturating_sub(half), (c + half + 1).min(all));
        let avg = (prefix[b] - prefix[a]) / (b - a) as f64;
        if avg > best {
            best = avg;
            k_s = k;
        }
    }
    Some(Extraction {
        t0,
        f_max_raw: raw,
        t_max_raw: after[k_raw].time - t0,
        f_max_smooth: best,
        t_max_smooth: after[k_s].time - t0,
        f_max_global: global,
        t_max_global: after[k_glob].time - t0,
        early_end: samples[end.0].time - t0,
        early_end_by: end.1,
        smoothing,
        window: after[n - 1].time - t0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(f: impl Fn(f64) -> f64, dt: f64, n: usize) -> Vec<Sample> {
        (0..n)
            .map(|k| {
                let t = k as f64 * dt;
                Sample {
                    time: t,
                    force: f(t),
                    lateral_force: [0.0; 2],
                    height: 0.0,
                    velocity: -1.0,
                    acceleration: 0.0,
                    contacts: 1,
                }
            })
            .collect()
    }

    /// A rule whose early stage never ends: the whole run counts.
    fn whole_run() -> EarlyRule {
        EarlyRule {
            depth: f64::INFINITY,
            relax_fraction: 0.5,
            hold_factor: 2.0,
            window: 1,
            weight: f64::INFINITY,
        }
    }

    #[test]
    fn the_early_peak_is_not_a_later_larger_rise() {
        // A bump of height 1 at t = 1, a dip, then a larger ploughing rise
        // (height 1.4 at t = 6); the intruder sinks at speed 0.2 from
        // height 1, so it reaches depth 1 (the rule's D/2 for D = 2) at
        // t = 5, before the late rise peaks.
        let f = |t: f64| {
            let bump = t * (-(t - 1.0)).exp();
            let late = 1.4 * (-(t - 6.0) * (t - 6.0)).exp();
            bump.max(late)
        };
        let dt = 1e-3;
        let s: Vec<Sample> = series(f, dt, 10_000)
            .into_iter()
            .map(|x| Sample {
                height: 1.0 - 0.2 * x.time,
                ..x
            })
            .collect();
        let rule = EarlyRule {
            depth: 1.0,
            ..whole_run()
        };
        let e = extract(&s, dt, 0.01, rule).unwrap();
        assert_eq!(e.early_end_by, EarlyEnd::Depth);
        assert!((e.early_end - 5.0).abs() < 2e-3, "{}", e.early_end);
        assert!((e.f_max_raw - 1.0).abs() < 1e-6 && (e.t_max_raw - 1.0).abs() < 2e-3);
        assert!((e.f_max_global - 1.4).abs() < 1e-3 && (e.t_max_global - 6.0).abs() < 2e-3);
    }

    #[test]
    fn a_short_rise_is_biased_by_smoothing_but_not_by_the_raw_peak() {
        // A triangle rising in 0.02 and falling in 0.02: a window of 0.04
        // (as long as the rise and fall) halves the smoothed peak; the raw
        // peak is exact.
        let dt = 1e-4;
        let tri = |t: f64| (1.0 - (t - 0.1).abs() / 0.02).max(0.0);
        let s = series(tri, dt, 5000);
        let e = extract(&s, dt, 0.04, whole_run()).unwrap();
        assert!((e.f_max_raw - 1.0).abs() < 1e-9);
        assert!((e.f_max_smooth - 0.5).abs() < 0.01, "{}", e.f_max_smooth);
    }

    #[test]
    fn finds_a_known_peak() {
        // F = 0 before t = 1, then a bump (t−1) e^{−(t−1)}: peak 1/e at t0 + 1.
        let s = series(
            |t| {
                if t > 1.0 {
                    (t - 1.0) * (1.0 - t).exp()
                } else {
                    0.0
                }
            },
            1e-3,
            10_000,
        );
        let e = extract(&s, 1e-3, 0.01, whole_run()).unwrap();
        assert!((e.t0 - 1.001).abs() < 1e-9);
        assert!((e.f_max_raw - (-1f64).exp()).abs() < 1e-6);
        assert!((e.t_max_raw - 0.999).abs() < 2e-3);
        // A smooth peak is barely changed by a short moving average.
        assert!((e.f_max_smooth / e.f_max_raw - 1.0).abs() < 1e-4);
    }

    #[test]
    fn smoothing_removes_a_one_sample_spike() {
        let s = series(
            |t| {
                if (t - 0.5).abs() < 5e-4 {
                    10.0
                } else if t > 0.1 {
                    1.0
                } else {
                    0.0
                }
            },
            1e-3,
            2000,
        );
        let e = extract(&s, 1e-3, 0.02, whole_run()).unwrap();
        assert_eq!(e.f_max_raw, 10.0);
        assert!(e.f_max_smooth < 2.0);
    }

    #[test]
    fn no_contact_no_peak() {
        assert!(extract(&series(|_| 0.0, 1e-3, 100), 1e-3, 0.01, whole_run()).is_none());
    }
}
