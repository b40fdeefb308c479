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
    /// The engine stopped (e.g. an instability).
    #[error(transparent)]
    Engine(#[from] dem_core::DemError),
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
