//! Parameter errors.

/// A contact-law parameter outside its allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid `{field}` = {value}: must be {allowed}")]
pub struct ParameterError {
    /// The parameter's name, as in the constructor's documentation.
    pub field: &'static str,
    /// The value that was given.
    pub value: f64,
    /// The allowed range, in words (e.g. "finite and > 0").
    pub allowed: &'static str,
}

/// Checks `value` is finite and strictly positive.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64, ParameterError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ParameterError {
            field,
            value,
            allowed: "finite and > 0",
        })
    }
}

/// Checks `value` is finite and non-negative.
pub(crate) fn non_negative(field: &'static str, value: f64) -> Result<f64, ParameterError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ParameterError {
            field,
            value,
            allowed: "finite and >= 0",
        })
    }
}
