//! What a settling run reports as it goes: its [`Phase`] and [`Progress`].

/// Phases of the protocol, for progress reports.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Free fall of the loose column.
    Fall,
    /// Background drag on.
    Damp,
    /// Gravity moving to the bed's value.
    Ramp,
    /// Drag being removed.
    Release,
    /// No drag: checking the static criterion.
    Verify,
}

/// A progress report, sent every few thousand steps.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Progress {
    /// Current phase.
    pub phase: Phase,
    /// Steps so far.
    pub step: u64,
    /// Kinetic energy per grain in `m̄ g d̄`.
    pub kinetic: f64,
    /// Largest speed in `sqrt(g d̄)`, over all grains.
    pub max_speed: f64,
    /// Largest speed of a load-bearing grain (at least D contacts).
    pub load_bearing_speed: f64,
    /// Largest speed of a rattler (fewer than D contacts).
    pub rattler_speed: f64,
    /// Number of rattlers.
    pub rattlers: usize,
    /// Force-balance residual.
    pub residual: f64,
    /// Fraction of grains faster than the protocol's `speed_threshold`.
    pub moving_fraction: f64,
    /// Height of the fastest grain's centre above the floor, in `d̄`.
    pub fastest_height: f64,
    /// Height of the highest grain centre above the floor, in `d̄`.
    pub top_height: f64,
    /// Bodies (grains and walls) touching the fastest grain.
    pub fastest_contacts: usize,
    /// Engine counters (steps, rebuilds, wall time per phase).
    pub engine: dem_core::Stats,
    /// The step this protocol run resumed from a checkpoint at, if it did
    /// ([`crate::resume`]).
    pub resumed_from: Option<u64>,
}
