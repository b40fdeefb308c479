//! Intruder impacts into settled granular beds (Krizou & Clark's
//! experiment in silico): an [`ImpactSpec`] puts an intruder of diameter `D`
//! and density `σ_i`/`ρ_i` just above the surface of a [`bed_prep::Bed`] with
//! downward speed `v0`; [`run_impact`] records the grain force on it every
//! step, ends the run by a stated [`StopRule`], and extracts the early-stage
//! peak force `F_max` and its time `t_max` after first contact by a stated
//! rule ([`early`], [`extract()`]). [`models`] holds the added-mass, shock-theory and
//! Poncelet predictions the paper compares against. Running scenes from
//! files, stores of runs and fits are the `experiment` crate's.

pub mod accuracy;
pub mod early;
pub mod envelope;
pub mod error;
pub mod extract;
pub mod models;
pub mod record;
pub mod run;
pub mod sample;
pub mod scene;
mod setup;
pub mod stability;
pub mod watch;

pub use early::{EarlyEnd, EarlyRule, EarlyStage};
pub use error::ImpactError;
pub use extract::{Extraction, extract};
pub use record::{ImpactRecord, StopReason};
pub use run::{Snapshots, launch_position, run_impact, run_impact_owned, run_impact_with};
pub use sample::Sample;
pub use scene::{ImpactSpec, IntruderSpec, StopRule};
