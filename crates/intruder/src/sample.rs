//! [`Sample`]: what is recorded of the intruder at each step.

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
