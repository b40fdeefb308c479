//! Errors of bed preparation and bed files.

use dem_core::DemError;

/// What went wrong making, reading or writing a bed.
#[derive(Debug, thiserror::Error)]
pub enum BedError {
    /// A specification field outside its allowed range.
    #[error("invalid bed parameter `{field}` = {value}: must be {allowed}")]
    InvalidParameter {
        /// The field, as written in a specification file.
        field: &'static str,
        /// The value given.
        value: String,
        /// The allowed range.
        allowed: &'static str,
    },
    /// The engine failed (unstable run, bad law parameter, …).
    #[error(transparent)]
    Engine(#[from] DemError),
    /// The contact law is invalid.
    #[error(transparent)]
    Law(#[from] contact_laws::ParameterError),
    /// Settling did not reach the static criterion within the step budget.
    #[error("bed not static after {0}")]
    NotSettled(StaticNumbers),
    /// A bed read from a file is not static under the scene's law (and the
    /// scene did not ask for it to be relaxed).
    #[error(
        "the bed file is not static under the scene's law: {0}; set `bed.relax = true` to relax it first (data files carry no tangential history, so a frictional bed needs it)"
    )]
    NotStatic(StaticNumbers),
    /// A value the bed cannot take, with a reason worked out from the bed
    /// (e.g. an overlap above the scene's limit).
    #[error("invalid bed parameter `{field}` = {value}: must be {allowed}")]
    Refused {
        /// The field, as written in a specification file.
        field: &'static str,
        /// The value given.
        value: String,
        /// Why, and the range it must be in.
        allowed: String,
    },
    /// A bed or data file is malformed.
    #[error("{path}: {reason}")]
    File {
        /// The file.
        path: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The preparation stopped where [`crate::Checkpoints::stop_after`]
    /// asked, its checkpoint written: the same call resumes it.
    #[error(
        "bed preparation stopped as asked at step {step} ({phase:?} phase); its checkpoint {path} resumes it"
    )]
    Stopped {
        /// The protocol run's step.
        step: u64,
        /// Its phase.
        phase: crate::Phase,
        /// The checkpoint.
        path: String,
    },
    /// An I/O error.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The OS error.
        source: std::io::Error,
    },
}

pub(crate) fn invalid(
    field: &'static str,
    value: impl ToString,
    allowed: &'static str,
) -> BedError {
    BedError::InvalidParameter {
        field,
        value: value.to_string(),
        allowed,
    }
}

/// How far a bed is from the static criterion ([`crate::Protocol`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticNumbers {
    /// Steps taken.
    pub steps: u64,
    /// Kinetic energy per grain reached, in units of `m̄ g d̄`.
    pub kinetic: f64,
    /// Its limit.
    pub kinetic_limit: f64,
    /// Largest speed of a load-bearing grain (at least D contacts), in
    /// units of `sqrt(g d̄)`.
    pub speed: f64,
    /// Its limit.
    pub speed_limit: f64,
    /// Largest speed of a rattler (fewer than D contacts), in units of
    /// `sqrt(g d̄)`.
    pub rattler_speed: f64,
    /// Its limit.
    pub rattler_speed_limit: f64,
    /// Force-balance residual reached.
    pub residual: f64,
    /// Its limit.
    pub residual_limit: f64,
}

impl std::fmt::Display for StaticNumbers {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} steps: kinetic energy per grain {:.3e} m g d (limit {:.1e}), max load-bearing speed {:.3e} sqrt(g d) (limit {:.1e}), max rattler speed {:.3e} sqrt(g d) (limit {:.1e}), force residual {:.3e} (limit {:.1e})",
            self.steps,
            self.kinetic,
            self.kinetic_limit,
            self.speed,
            self.speed_limit,
            self.rattler_speed,
            self.rattler_speed_limit,
            self.residual,
            self.residual_limit
        )
    }
}

/// [`invalid`] with an explanation made at run time.
pub(crate) fn invalid_owned(field: &'static str, value: String, allowed: String) -> BedError {
    BedError::Refused {
        field,
        value,
        allowed,
    }
}

pub(crate) fn file_error(path: &std::path::Path, reason: impl Into<String>) -> BedError {
    BedError::File {
        path: path.display().to_string(),
        reason: reason.into(),
    }
}

pub(crate) fn io_error(path: &std::path::Path, source: std::io::Error) -> BedError {
    BedError::Io {
        path: path.display().to_string(),
        source,
    }
}
