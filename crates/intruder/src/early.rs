//! The early stage of an impact and the rule that ends it.
//!
//! The paper's `F_max` is the peak of the *early-stage* force: the build-up
//! as the intruder meets the bed, before the force relaxes (or, in a 3D bed
//! at low prestress, before it rises again as the intruder keeps ploughing
//! and the drag of a deepening cavity takes over). The rule below was fixed
//! before any exponent was looked at and is not tuned afterwards.
//!
//! After first contact `t0`, the early stage ends at the first sample where
//! either
//! - **depth**: the intruder has sunk `early_depth · D` below its height at
//!   `t0` (default `D/2`: by then its equator is at the surface, the whole
//!   lower half is immersed and the contact area no longer grows; the
//!   paper's scaling puts the peak far shallower, at a depth
//!   `v0 t_max ∝ D (v0/v_b)^{1/3}`), or
//! - **relaxed**: the force averaged over the trailing window (two grain
//!   contact times) has stayed below `relax_fraction` × its running maximum
//!   for `hold_factor` × (time from `t0` to that maximum), once that
//!   maximum has reached the intruder's weight `M g` (before that a slow
//!   intruder has only brushed a grain or two; its peak, near `M g`, is
//!   still to come).
//!
//! If neither happens the early stage is the whole recorded run. The online
//! form ([`EarlyStage::push`]) is what the run's stop rule uses, and
//! [`crate::extract()`] replays the same detector over the samples, so the
//! rule has one definition.

use serde::{Deserialize, Serialize};

use crate::sample::Sample;

/// What ended the early stage.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EarlyEnd {
    /// The intruder sank `early_depth · D` below its height at first contact.
    Depth,
    /// The averaged force relaxed below its running maximum.
    Relaxed,
    /// The recorded run ended first (the early stage is the whole run).
    RunEnd,
}

impl EarlyEnd {
    /// Its one spelling, on screen and in files.
    pub fn name(self) -> &'static str {
        match self {
            EarlyEnd::Depth => "depth",
            EarlyEnd::Relaxed => "relaxed",
            EarlyEnd::RunEnd => "run end",
        }
    }
}

/// Parameters of the early-stage rule (see the module docs).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct EarlyRule {
    /// Sinking below the first-contact height that ends the early stage
    /// (a length: `early_depth · D`).
    pub depth: f64,
    /// Relaxed below this fraction of the running maximum, in (0, 1).
    pub relax_fraction: f64,
    /// … for this multiple of the time from `t0` to that maximum (> 0).
    pub hold_factor: f64,
    /// Trailing averaging window, in samples (≥ 1).
    pub window: usize,
    /// `M g`: the running maximum must reach it before a relaxation counts.
    pub weight: f64,
}

/// The online detector: feed every sample in order.
#[derive(Clone, Debug)]
pub struct EarlyStage {
    rule: EarlyRule,
    recent: std::collections::VecDeque<f64>,
    trailing: f64,
    contact: Option<(f64, f64)>,
    running: (f64, f64),
    below_since: Option<f64>,
    ended: Option<EarlyEnd>,
}

impl EarlyStage {
    /// A detector for `rule`.
    pub fn new(rule: EarlyRule) -> Self {
        let window = rule.window.max(1);
        Self {
            rule: EarlyRule { window, ..rule },
            recent: std::collections::VecDeque::with_capacity(window + 1),
            trailing: 0.0,
            contact: None,
            running: (0.0, 0.0),
            below_since: None,
            ended: None,
        }
    }

    /// The trailing average of the force over the last `window` samples.
    pub fn smoothed(&self) -> f64 {
        self.trailing / self.recent.len().max(1) as f64
    }

    /// The largest trailing average so far.
    pub fn running_max(&self) -> f64 {
        self.running.0
    }

    /// Whether the running maximum has reached the weight.
    pub fn engaged(&self) -> bool {
        self.running.0 >= self.rule.weight
    }

    /// First-contact time, once it has happened.
    pub fn t0(&self) -> Option<f64> {
        self.contact.map(|c| c.0)
    }

    /// What ended the early stage, once it has ended.
    pub fn ended(&self) -> Option<EarlyEnd> {
        self.ended
    }

    /// Takes the next sample; returns `Some(reason)` at the sample that ends
    /// the early stage (once; later samples return `None`).
    pub fn push(&mut self, s: &Sample) -> Option<EarlyEnd> {
        self.recent.push_back(s.force);
        self.trailing += s.force;
        if self.recent.len() > self.rule.window {
            self.trailing -= self.recent.pop_front().unwrap_or(0.0);
        }
        if self.contact.is_none() && s.force > 0.0 {
            self.contact = Some((s.time, s.height));
        }
        let (t0, h0) = self.contact?;
        if self.ended.is_some() {
            return None;
        }
        let smoothed = self.smoothed();
        let mut end = None;
        if smoothed > self.running.0 {
            self.running = (smoothed, s.time);
            self.below_since = None;
        } else if smoothed < self.rule.relax_fraction * self.running.0 {
            let since = *self.below_since.get_or_insert(s.time);
            let hold = self.rule.hold_factor * (self.running.1 - t0);
            if self.engaged() && s.time - since >= hold && s.time > since {
                end = Some(EarlyEnd::Relaxed);
            }
        } else {
            self.below_since = None;
        }
        if end.is_none() && h0 - s.height >= self.rule.depth {
            end = Some(EarlyEnd::Depth);
        }
        self.ended = end;
        end
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(time: f64, force: f64, height: f64) -> Sample {
        Sample {
            time,
            force,
            lateral_force: [0.0; 2],
            height,
            velocity: -1.0,
            acceleration: 0.0,
            contacts: 1,
        }
    }

    fn rule() -> EarlyRule {
        EarlyRule {
            depth: 0.5,
            relax_fraction: 0.5,
            hold_factor: 2.0,
            window: 1,
            weight: 0.1,
        }
    }

    #[test]
    fn the_depth_ends_the_early_stage_even_while_the_force_rises() {
        // A force that only ever rises (ploughing), intruder sinking at 1:
        // the early stage ends once it is 0.5 below its contact height.
        let mut e = EarlyStage::new(rule());
        let mut end = None;
        for k in 0..1000 {
            let t = k as f64 * 1e-3;
            if let Some(r) = e.push(&sample(t, t, 1.0 - t)) {
                end = Some((t, r));
                break;
            }
        }
        let (t, r) = end.unwrap();
        assert_eq!(r, EarlyEnd::Depth);
        // Contact at the first positive force (t = 1e-3, height 0.999).
        assert!((t - 0.501).abs() < 1e-9, "{t}");
    }

    #[test]
    fn a_relaxation_after_the_weight_is_reached_ends_it() {
        // A bump peaking at t = 1 (force 1), then 0: the fall below 0.5
        // starts at t = 1 + √½ ≈ 1.71 and must hold 2 × (1 − t0) ≈ 2.
        let mut e = EarlyStage::new(rule());
        let mut end = None;
        for k in 0..10_000 {
            let t = k as f64 * 1e-3;
            let f = if t < 2.0 { t * (2.0 - t) } else { 0.0 };
            if let Some(r) = e.push(&sample(t, f, 1.0)) {
                end = Some((t, r));
                break;
            }
        }
        let (t, r) = end.unwrap();
        assert_eq!(r, EarlyEnd::Relaxed);
        assert!(t > 3.5 && t < 3.75, "{t}");
    }

    #[test]
    fn a_brush_below_the_weight_does_not_end_it() {
        // One small spike (0.05 < weight 0.1), then nothing: no end.
        let mut e = EarlyStage::new(rule());
        for k in 0..10_000 {
            let t = k as f64 * 1e-3;
            let f = if (0.1..0.2).contains(&t) { 0.05 } else { 0.0 };
            assert_eq!(e.push(&sample(t, f, 1.0)), None);
        }
        assert!(!e.engaged());
    }
}
