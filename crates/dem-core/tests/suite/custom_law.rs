//! The `custom_law` example really defines a working law from outside.

#[path = "../../examples/custom_law.rs"]
mod example;

use example::{CohesiveSpring, sticking_overlap};

#[test]
fn a_user_defined_cohesive_law_sticks_at_its_equilibrium_overlap() {
    let law = CohesiveSpring {
        stiffness: 1.0e3,
        cohesion: 5.0,
        gamma: 20.0,
    };
    let overlap = sticking_overlap(law).unwrap();
    // Damped for 50 time units at rate γ/2 = 10: the residual oscillation is
    // e^{-500} of the approach; only rounding remains.
    assert!(
        (overlap / (law.cohesion / law.stiffness) - 1.0).abs() < 1e-9,
        "{overlap}"
    );
}
