//! The integration tests of `intruder`, in one binary (one link instead of
//! one per file).

mod suite;
