//! Errors of the engine.

use contact_laws::ParameterError;

/// What went wrong in building or running a simulation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DemError {
    /// A parameter outside its allowed range.
    #[error("invalid `{field}` = {value}: must be {allowed}")]
    InvalidParameter {
        /// The parameter's name.
        field: &'static str,
        /// The value given, formatted.
        value: String,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// A contact-law parameter outside its allowed range.
    #[error(transparent)]
    Law(#[from] ParameterError),
    /// The run became numerically unstable and was stopped; the state is
    /// left as it was at the end of the offending step.
    #[error(
        "unstable at step {step} (t = {time:e}): {quantity} = {value:e} exceeds {limit:e} \
         for particle id(s) {ids:?}"
    )]
    Unstable {
        /// Step number at which it was detected.
        step: u64,
        /// Simulated time at that step.
        time: f64,
        /// The quantity that went wrong.
        quantity: &'static str,
        /// Its value (NaN for non-finite state).
        value: f64,
        /// The limit it crossed.
        limit: f64,
        /// Stable ids of the particle(s) involved.
        ids: Vec<u32>,
    },
    /// A checkpoint that cannot be resumed ([`crate::Simulation::resume`]).
    #[error("checkpoint cannot be resumed: {reason}")]
    Checkpoint {
        /// What is wrong with it.
        reason: String,
    },
    /// The rayon thread pool could not be built.
    #[error("could not build a thread pool of {threads} threads: {reason}")]
    ThreadPool {
        /// Threads asked for.
        threads: usize,
        /// rayon's message.
        reason: String,
    },
}

pub(crate) fn invalid(
    field: &'static str,
    value: impl ToString,
    allowed: &'static str,
) -> DemError {
    DemError::InvalidParameter {
        field,
        value: value.to_string(),
        allowed,
    }
}

pub(crate) fn check_positive(field: &'static str, value: f64) -> Result<f64, DemError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(invalid(field, value, "finite and > 0"))
    }
}
