//! Power-law fits for the scaling laws of granular impact, on plain tables.
//!
//! - [`groups`]: the paper's dimensionless groups, 2D (`F/(K D)`, `t v_b/D`,
//!   `v0/v_b`) and 3D (`F/(E* D²)`, `t v_b/D`, `v0/v_b`): the one
//!   definition the other crates use (available without the `fit` feature,
//!   so a crate can take the groups without faer);
//! - [`fit_power_law`]: `y = A x^b` by least squares on `(ln x, ln y)`
//!   (QR from faer), with the standard error of `b` from the residual
//!   variance, a seeded pairs-bootstrap 95 % interval, optional exclusion of
//!   the `M g` plateau and optional robust (Huber) reweighting;
//! - [`collapse_score`]: how well several series fall on one master curve;
//! - [`protocol`]: the fit protocol on named rows (ensemble means, the
//!   plateau and upper-end rules, the fitted exponents and the running
//!   local exponent with confidence intervals).
//!
//! ```
//! use scaling_fit::{FitOptions, fit_power_law};
//! let x: Vec<f64> = (0..20).map(|k| 10f64.powf(-3.0 + 0.15 * k as f64)).collect();
//! let y: Vec<f64> = x.iter().map(|v| 0.7 * v.powf(4.0 / 3.0)).collect();
//! let fit = fit_power_law(&x, &y, &FitOptions::default())?;
//! assert!((fit.exponent - 4.0 / 3.0).abs() < 1e-9);
//! # Ok::<(), scaling_fit::FitError>(())
//! ```

#[cfg(feature = "fit")]
mod fit;
pub mod groups;
#[cfg(feature = "fit")]
pub mod protocol;

#[cfg(feature = "fit")]
pub use fit::{FitOptions, PowerLawFit, collapse_score, fit_power_law, fit_power_law_excluding};
pub use groups::Groups;

/// Fit errors.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Inputs of different lengths.
    #[error("x has {x} values but y has {y}")]
    Length {
        /// Length of x.
        x: usize,
        /// Length of y.
        y: usize,
    },
    /// A value that cannot enter a log-log fit.
    #[error("{name}[{index}] = {value}: a log-log fit needs finite values > 0")]
    NotPositive {
        /// "x" or "y".
        name: &'static str,
        /// Position.
        index: usize,
        /// The value.
        value: f64,
    },
    /// Too few points left (after exclusions) for a fit with an error bar.
    #[error("points remaining: {0}; a fit with a standard error needs at least 3")]
    TooFew(usize),
    /// All remaining x are equal.
    #[error("all x values are equal: the exponent is undetermined")]
    Degenerate,
    /// An option outside its range.
    #[error("invalid fit option `{field}` = {value}: must be {allowed}")]
    InvalidOption {
        /// The option.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The allowed range.
        allowed: &'static str,
    },
}
