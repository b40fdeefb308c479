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
    #[error(
        "bed not static after {steps} steps: kinetic energy per grain {kinetic:.3e} m g d \
         (limit {kinetic_limit:.1e}), max load-bearing speed {speed:.3e} sqrt(g d) (limit \
         {speed_limit:.1e}), max rattler speed {rattler_speed:.3e} sqrt(g d) (limit \
         {rattler_speed_limit:.1e}), force residual {residual:.3e} (limit {residual_limit:.1e})"
    )]
    NotSettled {
        /// Steps taken.
        steps: u64,
        /// Kinetic energy per grain reached, in units of `m̄ g d̄`.
        kinetic: f64,
        /// Its limit.
        kinetic_limit: f64,
        /// Largest speed of a load-bearing grain (at least D contacts), in
        /// units of `sqrt(g d̄)`.
        speed: f64,
        /// Its limit.
        speed_limit: f64,
        /// Largest speed of a rattler (fewer than D contacts), in units of
        /// `sqrt(g d̄)`.
        rattler_speed: f64,
        /// Its limit.
        rattler_speed_limit: f64,
        /// Force-balance residual reached.
        residual: f64,
        /// Its limit.
        residual_limit: f64,
    },
    /// A bed or data file is malformed.
    #[error("{path}: {reason}")]
    File {
        /// The file.
        path: String,
        /// What is wrong with it.
        reason: String,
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
