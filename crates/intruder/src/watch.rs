//! When a run ends, and when it has gone unstable.
//!
//! [`StopWatch`] applies the stop rule to each new sample (see
//! [`crate::run`] for the rule); [`EnergyWatch`] stops a run whose total
//! energy rises: with dissipative contacts and conservative gravity it can
//! only fall, and velocity Verlet's bounded error at these steps is ~1e-4 of
//! the contact energy (dem-core's energy tests), so a rise of 10 % of the
//! intruder's input kinetic energy is an instability, not integration error.

use crate::early::{EarlyEnd, EarlyRule, EarlyStage};
use crate::record::StopReason;
use crate::sample::Sample;
use crate::scene::StopRule;

/// Largest allowed rise of the total energy above its start, in units of
/// the intruder's input kinetic energy.
pub const ENERGY_LIMIT: f64 = 0.1;

/// The energy watch (see the module docs).
#[derive(Copy, Clone, Debug)]
pub struct EnergyWatch {
    /// Total energy at the start.
    pub start: f64,
    /// The intruder's input kinetic energy `M v0²/2`.
    pub input: f64,
}

impl EnergyWatch {
    /// Rise of the total energy `now` above its start, per unit input.
    pub fn excess(&self, now: f64) -> f64 {
        (now - self.start) / self.input
    }

    /// Whether a rise (or a non-finite energy) marks the run unstable.
    pub fn runaway(excess: f64) -> bool {
        !excess.is_finite() || excess > ENERGY_LIMIT
    }
}

/// The stop rule applied sample by sample.
#[derive(Clone, Debug)]
pub struct StopWatch {
    early: EarlyStage,
    /// The relaxation rule alone, from the start: what ends a run that goes
    /// on past a depth end (`after_early`).
    late: EarlyStage,
    rule: StopRule,
    /// Time cap after first contact.
    cap: f64,
    /// Expected time from launch to first contact.
    expected_contact: f64,
    samples: u64,
}

impl StopWatch {
    /// The watch for `rule`, with the early-stage rule `early`, the time cap
    /// `cap` after contact and the expected time to first contact.
    pub fn new(rule: StopRule, early: EarlyRule, cap: f64, expected_contact: f64) -> Self {
        Self {
            early: EarlyStage::new(early),
            late: EarlyStage::new(EarlyRule {
                depth: f64::INFINITY,
                ..early
            }),
            rule,
            cap,
            expected_contact,
            samples: 0,
        }
    }

    /// Takes the next sample: `Some(reason)` if the run ends with it.
    pub fn push(&mut self, x: &Sample) -> Option<StopReason> {
        self.samples += 1;
        let steps_done = self.rule.max_steps.is_some_and(|m| self.samples >= m);
        let t = x.time;
        let ended = self.early.push(x);
        let late_end = self.late.push(x);
        let Some(start) = self.early.t0() else {
            // No contact yet: the step cap, or the time cap from launch.
            if steps_done {
                return Some(StopReason::Steps);
            }
            return (t > self.cap + 10.0 * self.expected_contact).then_some(StopReason::Cap);
        };
        match ended {
            Some(EarlyEnd::Relaxed) => return Some(StopReason::Relaxed),
            Some(EarlyEnd::Depth) if !self.rule.after_early => return Some(StopReason::Depth),
            _ => {}
        }
        // Past a depth end (`after_early`), a relaxation still ends the run.
        if late_end == Some(EarlyEnd::Relaxed) {
            return Some(StopReason::Relaxed);
        }
        // The bed must have held the intruder's weight at least once before
        // a stop can end the run: a slow intruder first brushes a grain or
        // two, and its real peak (≈ M g, the plateau) comes later, once
        // gravity has pushed it into the bed.
        if self.early.engaged() && x.velocity >= 0.0 {
            return Some(StopReason::Stopped);
        }
        if t - start > self.cap {
            return Some(StopReason::Cap);
        }
        steps_done.then_some(StopReason::Steps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_energy_watch_trips_on_a_rise_or_a_non_finite_energy() {
        let w = EnergyWatch {
            start: 100.0,
            input: 10.0,
        };
        // Energy falling (dissipation) or rising by integration error: fine.
        assert!(!EnergyWatch::runaway(w.excess(90.0)));
        assert!(!EnergyWatch::runaway(w.excess(100.5)));
        // A rise of 20 % of the input, NaN or ∞: unstable.
        assert!(EnergyWatch::runaway(w.excess(102.0)));
        assert!(EnergyWatch::runaway(w.excess(f64::NAN)));
        assert!(EnergyWatch::runaway(w.excess(f64::INFINITY)));
    }

    fn sample(time: f64, force: f64, height: f64, velocity: f64) -> Sample {
        Sample {
            time,
            force,
            lateral_force: [0.0; 2],
            height,
            velocity,
            acceleration: 0.0,
            contacts: u32::from(force > 0.0),
        }
    }

    #[test]
    fn a_run_without_contact_ends_at_the_cap_or_the_step_limit() {
        let early = EarlyRule {
            depth: 1.0,
            relax_fraction: 0.5,
            hold_factor: 2.0,
            window: 1,
            weight: 1.0,
        };
        let mut w = StopWatch::new(StopRule::default(), early, 1.0, 0.1);
        assert_eq!(w.push(&sample(1.5, 0.0, 5.0, -1.0)), None);
        assert_eq!(w.push(&sample(2.1, 0.0, 5.0, -1.0)), Some(StopReason::Cap));
        let rule = StopRule {
            max_steps: Some(2),
            ..StopRule::default()
        };
        let mut w = StopWatch::new(rule, early, 1.0, 0.1);
        assert_eq!(w.push(&sample(0.1, 0.0, 5.0, -1.0)), None);
        assert_eq!(
            w.push(&sample(0.2, 0.0, 5.0, -1.0)),
            Some(StopReason::Steps)
        );
    }
}
