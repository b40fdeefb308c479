//! The crate's error: one line a person can act on, naming the file, the
//! field or the run it is about.

use std::path::Path;

/// What went wrong.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// An input file that cannot be used: `path[:line]: what is wrong`.
    #[error("{0}")]
    Input(String),
    /// A field outside its allowed range, or a combination that is not a
    /// valid scene.
    #[error("invalid `{field}`: {message}")]
    Invalid {
        /// The field (`speed_ratio.count`, `vary."bed.law.mu"`, `--shard`, …).
        field: String,
        /// What is wrong, and what is allowed.
        message: String,
    },
    /// A file that could not be written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// A bed that could not be made or read.
    #[error(transparent)]
    Bed(#[from] bed_prep::BedError),
    /// An impact that could not run.
    #[error(transparent)]
    Impact(#[from] intruder::ImpactError),
    /// A run that failed (unstable, no contact, not kept).
    #[error("{0}")]
    Run(String),
    /// A chart that could not be drawn.
    #[error("drawing {0}")]
    Draw(String),
}

/// [`Error::Invalid`] for `field`.
pub(crate) fn invalid(field: impl Into<String>, message: impl Into<String>) -> Error {
    Error::Invalid {
        field: field.into(),
        message: message.into(),
    }
}

/// Writes `bytes` to `path` atomically (`dem_core::io::write_atomic`).
pub(crate) fn write(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    dem_core::io::write_atomic(path, bytes).map_err(|source| Error::Io {
        path: path.display().to_string(),
        source,
    })
}
