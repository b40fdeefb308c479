//! The integration tests of `bed-prep`, in one binary (one link instead of
//! one per file).

mod common;
mod suite;
