//! The integration tests of `contact-laws`, in one binary (one link instead of
//! one per file).

mod common;
mod suite;
