//! The phase timers, behind the `phase-timers` feature: with it off (the
//! default) a [`Clock`] is a zero-size type whose laps compile to nothing,
//! so the step loop reads no clock at all.

use std::time::Duration;

/// A stopwatch for one phase of the step.
#[derive(Copy, Clone, Debug)]
pub(crate) struct Clock {
    #[cfg(feature = "phase-timers")]
    start: std::time::Instant,
}

impl Clock {
    #[inline(always)]
    pub fn start() -> Self {
        Self {
            #[cfg(feature = "phase-timers")]
            start: std::time::Instant::now(),
        }
    }

    /// Adds the time since the start (or the last lap) to `total`.
    #[inline(always)]
    pub fn lap(&mut self, total: &mut Duration) {
        #[cfg(feature = "phase-timers")]
        {
            let now = std::time::Instant::now();
            *total += now - self.start;
            self.start = now;
        }
        #[cfg(not(feature = "phase-timers"))]
        let _ = total;
    }
}
