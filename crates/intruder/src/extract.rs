//! Peak extraction from a force time series.
//!
//! Rule (fixed before looking at any data):
//! - `t0` is the time of the first sample with a positive grain force on
//!   the intruder (first contact);
//! - the **raw peak** is the largest upward grain force `F` of all samples
//!   after `t0` (the observation window is the whole run, which the stop
//!   rule ends; at slow impacts the running maximum keeps growing with the
//!   window, so reports give the window too);
//! - the **smoothed peak** is the largest value of the centred moving
//!   average of `F` over a window of `smoothing` time (default: two
//!   grain–grain contact times, which removes single-contact chatter but
//!   not the collective rise);
//! - `t_max = t(peak) − t0` for each.

use serde::{Deserialize, Serialize};

/// One recorded step.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Time since launch.
    pub time: f64,
    /// Grain force on the intruder, upward component (gravity excluded).
    pub force: f64,
    /// Horizontal component(s) of the grain force (x; and y in 3D).
    pub lateral_force: [f64; 2],
    /// Height of the intruder's centre.
    pub height: f64,
    /// Vertical velocity (negative while sinking).
    pub velocity: f64,
    /// Vertical acceleration, `F/M − g`.
    pub acceleration: f64,
    /// Number of grains (and walls) touching the intruder.
    pub contacts: u32,
}

/// The extracted peak.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Extraction {
    /// First-contact time.
    pub t0: f64,
    /// Largest raw force.
    pub f_max_raw: f64,
    /// Its time after `t0`.
    pub t_max_raw: f64,
    /// Largest smoothed force.
    pub f_max_smooth: f64,
    /// Its time after `t0`.
    pub t_max_smooth: f64,
    /// Smoothing window used (time).
    pub smoothing: f64,
    /// Observation window: time from `t0` to the last sample.
    pub window: f64,
}

/// Extracts the peak of `samples` (uniformly spaced by `dt`) with a moving
/// average over `smoothing` time; `None` if the intruder never touched.
pub fn extract(samples: &[Sample], dt: f64, smoothing: f64) -> Option<Extraction> {
    let first = samples.iter().position(|s| s.force > 0.0)?;
    let t0 = samples[first].time;
    let after = &samples[first..];
    let (k_raw, raw) = after
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.force.total_cmp(&b.1.force))?;
    let half = (0.5 * smoothing / dt).round() as usize;
    let n = after.len();
    // Prefix sums for the centred average (truncated at the ends).
    let mut prefix = Vec::with_capacity(n + 1);
    prefix.push(0.0);
    for s in after {
        prefix.push(prefix.last().copied().unwrap_or(0.0) + s.force);
    }
    let (mut k_s, mut best) = (0, f64::NEG_INFINITY);
    for k in 0..n {
        let (a, b) = (k.saturating_sub(half), (k + half + 1).min(n));
        let avg = (prefix[b] - prefix[a]) / (b - a) as f64;
        if avg > best {
            best = avg;
            k_s = k;
        }
    }
    Some(Extraction {
        t0,
        f_max_raw: raw.force,
        t_max_raw: after[k_raw].time - t0,
        f_max_smooth: best,
        t_max_smooth: after[k_s].time - t0,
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
        let e = extract(&s, 1e-3, 0.01).unwrap();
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
        let e = extract(&s, 1e-3, 0.02).unwrap();
        assert_eq!(e.f_max_raw, 10.0);
        assert!(e.f_max_smooth < 2.0);
    }

    #[test]
    fn no_contact_no_peak() {
        assert!(extract(&series(|_| 0.0, 1e-3, 100), 1e-3, 0.01).is_none());
    }
}
