//! The lab's view of an impact: a high-speed camera that tracks the
//! intruder's height at its frame rate, and the force read from that
//! trajectory through a low-pass differentiating filter, as Krizou & Clark
//! obtain `v(t)` and `−M a(t)` (their Fig. 2a).
//!
//! Heights are read at the frame times `t_k = t_start + k/f` (linear
//! interpolation between the engine's steps, which are far finer than a
//! frame). Velocity and acceleration at frame `k` come from the
//! least-squares quadratic through the `N = 2m + 1` frames around it
//! (Savitzky–Golay): with `j = −m … m`, `S₂ = Σ j²`, `S₄ = Σ j⁴`,
//!
//! $$ \dot h_k = \frac{\sum_j j\, h_{k+j}}{S_2\, \Delta t}, \qquad
//!    \ddot h_k = \frac{2 \sum_j (j^2 - S_2/N)\, h_{k+j}}{(S_4 - S_2^2/N)\, \Delta t^2}, $$
//!
//! exact for a quadratic trajectory (free fall, constant force) and a
//! low-pass filter above it: a component at the Nyquist frequency `f/2`
//! reaches `ḧ` attenuated by `π² (S₄ − S₂²/N) / (2 |Σ_j (−1)^j (j² − S₂/N)|)`
//! (212× for `N = 11`). The first and last `m` frames get no derivative.
//! The force from tracking is `F = M (ḧ + g)`: the grains' upward force,
//! from Newton's law with gravity `g` (the paper's `F = −M a + M g`, `a`
//! positive downward).
//!
//! ```
//! use experiment::camera::Camera;
//! // A free fall at g = 9.81 from 1 m/s downward, sampled every 10 µs.
//! let time: Vec<f64> = (0..2000).map(|k| k as f64 * 1e-5).collect();
//! let height: Vec<f64> = time.iter().map(|t| -t - 0.5 * 9.81 * t * t).collect();
//! let cam = Camera::new(10_000.0, 11)?;
//! let seen = cam.track(&time, &height)?;
//! let force = seen.force(0.5, 9.81); // M = 0.5 kg: no grain force
//! // 200 frames, the first and last 5 without a derivative (NaN).
//! assert_eq!(force.iter().filter(|f| f.is_finite()).count(), 190);
//! assert!(force.iter().filter(|f| f.is_finite()).all(|f| f.abs() < 1e-6));
//! # Ok::<(), experiment::camera::CameraError>(())
//! ```

/// A bad camera or trajectory.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CameraError {
    /// A parameter out of its range.
    #[error("camera: `{field}` = {value} must be {range}")]
    Parameter {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The allowed range.
        range: &'static str,
    },
    /// The trajectory's times and heights differ in length, are not
    /// increasing, or are not finite.
    #[error("camera: the trajectory {0}")]
    Trajectory(&'static str),
    /// Fewer frames than the filter window.
    #[error("camera: the trajectory spans {frames} frames, fewer than the window of {window}")]
    TooShort {
        /// Frames the trajectory spans.
        frames: usize,
        /// The window.
        window: usize,
    },
}

/// A camera: frame rate and the filter's window (frames, odd, ≥ 5).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Camera {
    /// Frames per second (> 0).
    pub frame_rate: f64,
    /// Frames in the differentiating filter's window (odd, ≥ 5).
    pub window: usize,
}

/// What the camera saw: per frame, the time and height, and where the
/// window fits (all but the first and last `m` frames) the velocity and
/// acceleration (`NaN` elsewhere).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tracked {
    /// Frame times.
    pub time: Vec<f64>,
    /// Heights at the frames.
    pub height: Vec<f64>,
    /// `dh/dt` (negative while sinking).
    pub velocity: Vec<f64>,
    /// `d²h/dt²`.
    pub acceleration: Vec<f64>,
}

impl Tracked {
    /// The force from tracking, `M (ḧ + g)`, per frame (`NaN` where the
    /// acceleration is).
    pub fn force(&self, mass: f64, gravity: f64) -> Vec<f64> {
        self.acceleration
            .iter()
            .map(|a| mass * (a + gravity))
            .collect()
    }
}

impl Camera {
    /// A camera of `frame_rate` frames per second and a filter window of
    /// `window` frames.
    pub fn new(frame_rate: f64, window: usize) -> Result<Self, CameraError> {
        if !(frame_rate.is_finite() && frame_rate > 0.0) {
            return Err(CameraError::Parameter {
                field: "frame_rate",
                value: frame_rate,
                range: "finite and > 0",
            });
        }
        if window < 5 || window.is_multiple_of(2) {
            return Err(CameraError::Parameter {
                field: "window",
                value: window as f64,
                range: "an odd number of frames ≥ 5",
            });
        }
        Ok(Self { frame_rate, window })
    }

    /// The frame interval.
    pub fn interval(&self) -> f64 {
        1.0 / self.frame_rate
    }

    /// Tracks the trajectory `height(time)` (times increasing).
    pub fn track(&self, time: &[f64], height: &[f64]) -> Result<Tracked, CameraError> {
        if time.len() != height.len() || time.len() < 2 {
            return Err(CameraError::Trajectory(
                "needs as many heights as times, at least two",
            ));
        }
        if time.iter().chain(height).any(|v| !v.is_finite()) {
            return Err(CameraError::Trajectory("holds a non-finite value"));
        }
        if time.windows(2).any(|w| w[1] <= w[0]) {
            return Err(CameraError::Trajectory("has times that do not increase"));
        }
        let dt = self.interval();
        let (t0, t1) = (time[0], time[time.len() - 1]);
        let frames = ((t1 - t0) / dt).floor() as usize + 1;
        if frames < self.window {
            return Err(CameraError::TooShort {
                frames,
                window: self.window,
            });
        }
        let times: Vec<f64> = (0..frames).map(|k| t0 + k as f64 * dt).collect();
        let heights = interpolate(time, height, &times);
        let (velocity, acceleration) = differentiate(&heights, dt, self.window);
        Ok(Tracked {
            time: times,
            height: heights,
            velocity,
            acceleration,
        })
    }
}

/// `values(time)` read at each of `at` (increasing, inside the range) by
/// linear interpolation.
pub fn interpolate(time: &[f64], values: &[f64], at: &[f64]) -> Vec<f64> {
    let mut i = 0;
    at.iter()
        .map(|&t| {
            while i + 2 < time.len() && time[i + 1] < t {
                i += 1;
            }
            let (ta, tb) = (time[i], time[i + 1]);
            let w = ((t - ta) / (tb - ta)).clamp(0.0, 1.0);
            values[i] + w * (values[i + 1] - values[i])
        })
        .collect()
}

/// The Savitzky–Golay quadratic's first and second derivatives of equally
/// spaced `h` (spacing `dt`, window `n` odd); `NaN` where it does not fit.
fn differentiate(h: &[f64], dt: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
    let m = (n / 2) as i64;
    let js = || -m..=m;
    let s2: f64 = js().map(|j| (j * j) as f64).sum();
    let s4: f64 = js().map(|j| (j * j * j * j) as f64).sum();
    let centre = s2 / n as f64;
    let norm2 = s4 - s2 * centre;
    let mut v = vec![f64::NAN; h.len()];
    let mut a = vec![f64::NAN; h.len()];
    let m = m as usize;
    for k in m..h.len().saturating_sub(m) {
        let (mut d1, mut d2) = (0.0, 0.0);
        for j in js() {
            let y = h[(k as i64 + j) as usize];
            d1 += j as f64 * y;
            d2 += ((j * j) as f64 - centre) * y;
        }
        v[k] = d1 / (s2 * dt);
        a[k] = 2.0 * d2 / (norm2 * dt * dt);
    }
    (v, a)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steps(n: usize, dt: f64) -> Vec<f64> {
        (0..n).map(|k| k as f64 * dt).collect()
    }

    #[test]
    fn a_quadratic_trajectory_gives_its_velocity_and_acceleration() {
        // Constant force: the quadratic fit is exact (rounding only).
        let t = steps(5000, 2e-6);
        let (h0, v0, acc) = (0.3, -1.2, 35.0);
        let h: Vec<f64> = t.iter().map(|t| h0 + v0 * t + 0.5 * acc * t * t).collect();
        let seen = Camera::new(25_000.0, 11).unwrap().track(&t, &h).unwrap();
        assert_eq!(seen.time.len(), (t[4999] * 25_000.0).floor() as usize + 1);
        let inside: Vec<usize> = (5..seen.time.len() - 5).collect();
        assert!(!inside.is_empty());
        for &k in &inside {
            let tk = seen.time[k];
            assert!((seen.velocity[k] - (v0 + acc * tk)).abs() < 1e-8, "{k}");
            assert!((seen.acceleration[k] - acc).abs() < 1e-4, "{k}");
        }
        // No derivative where the window does not fit.
        assert!(seen.velocity[..5].iter().all(|v| v.is_nan()));
        assert!(
            seen.acceleration[seen.time.len() - 5..]
                .iter()
                .all(|v| v.is_nan())
        );
        let f = seen.force(0.258, 9.81);
        assert!((f[inside[0]] - 0.258 * (acc + 9.81)).abs() < 1e-4);
    }

    #[test]
    fn a_component_at_the_nyquist_frequency_is_filtered_out() {
        // h = ε cos(π f t): its true ḧ has amplitude ε (π f)², the filter's
        // 212 times less for N = 11 (module docs), so the tracked force
        // misses such a component, as the paper says of hard grains.
        let f = 10_000.0;
        let t = steps(20_001, 1.0 / (20.0 * f));
        let eps = 1e-6;
        let w = std::f64::consts::PI * f;
        let h: Vec<f64> = t.iter().map(|t| eps * (w * t).cos()).collect();
        let seen = Camera::new(f, 11).unwrap().track(&t, &h).unwrap();
        let peak = seen
            .acceleration
            .iter()
            .filter(|a| a.is_finite())
            .fold(0.0f64, |m, a| m.max(a.abs()));
        let truth = eps * w * w;
        let expected = truth / 212.0;
        assert!(peak > 0.0);
        assert!(
            (peak / expected - 1.0).abs() < 0.01,
            "attenuation {} instead of 212",
            truth / peak
        );
    }

    #[test]
    fn interpolation_reads_between_the_steps() {
        let t = [0.0, 1.0, 3.0];
        let y = [0.0, 2.0, 0.0];
        assert_eq!(
            interpolate(&t, &y, &[0.0, 0.5, 1.0, 2.0, 3.0]),
            vec![0.0, 1.0, 2.0, 1.0, 0.0]
        );
    }

    #[test]
    fn bad_cameras_and_trajectories_are_named() {
        for (rate, window, field) in [
            (0.0, 11, "frame_rate"),
            (f64::NAN, 11, "frame_rate"),
            (1e4, 10, "window"),
            (1e4, 3, "window"),
        ] {
            let e = Camera::new(rate, window).unwrap_err();
            assert!(e.to_string().contains(field), "{e}");
        }
        let cam = Camera::new(1e4, 11).unwrap();
        let t = steps(100, 1e-5);
        assert!(matches!(
            cam.track(&t, &t[..50]),
            Err(CameraError::Trajectory(_))
        ));
        let mut back = t.clone();
        back[10] = back[9];
        assert!(matches!(
            cam.track(&back, &t),
            Err(CameraError::Trajectory(_))
        ));
        // 100 samples 10 µs apart span 10 frames at 10 kHz: fewer than 11.
        assert_eq!(
            cam.track(&t, &t),
            Err(CameraError::TooShort {
                frames: 10,
                window: 11
            })
        );
    }
}
