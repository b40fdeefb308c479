//! The experiment layer's tests, in one binary (one link).

mod suite;
