//! The integration tests of `dem-core`, in one binary (one link instead of
//! one per file).

mod common;
mod suite;
