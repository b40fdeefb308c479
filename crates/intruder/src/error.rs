//! Errors of impact runs.

/// What went wrong setting up or running an impact.
#[derive(Debug, thiserror::Error)]
pub enum ImpactError {
    /// A scene field outside its allowed range.
    #[error("invalid scene parameter `{field}` = {value}: must be {allowed}")]
    InvalidParameter {
        /// The field's dotted path in a scene file (`intruder.speed`,
        /// `bed.law.modulus`, …).
        field: String,
        /// The value given.
        value: String,
        /// The allowed range.
        allowed: &'static str,
    },
    /// The bed could not be made or read.
    #[error(transparent)]
    Bed(#[from] bed_prep::BedError),
    /// The engine could not start (e.g. a thread pool or setup error).
    #[error(transparent)]
    Engine(#[from] dem_core::DemError),
    /// The run went unstable (non-finite state, overlap beyond the limit,
    /// energy growing beyond its input); `partial` holds the record up to
    /// the step before, marked incomplete.
    #[error("{diagnostic}; the run up to that point is kept, marked incomplete")]
    Unstable {
        /// What went wrong, where and when.
        diagnostic: dem_core::DemError,
        /// The record so far (`stop` = `unstable`, `incomplete` set).
        partial: Box<crate::ImpactRecord>,
    },
    /// The contact law is invalid.
    #[error(transparent)]
    Law(#[from] contact_laws::ParameterError),
}

pub(crate) fn invalid(
    field: &'static str,
    value: impl ToString,
    allowed: &'static str,
) -> ImpactError {
    ImpactError::InvalidParameter {
        field: field.to_string(),
        value: value.to_string(),
        allowed,
    }
}
