//! Restitution: the closed form for linear pairs and the numerical
//! calibration for non-linear ones.

use contact_laws::*;

#[test]
fn linear_closed_form_round_trips() {
    for e in [0.05, 0.3, 0.5, 0.9, 0.99, 1.0] {
        let d = Viscous::from_restitution_linear(e, 785.0, 0.39).unwrap();
        let back = d.restitution_linear(785.0, 0.39);
        assert!((back - e).abs() < 1e-12, "{e} -> {back}");
    }
}

#[test]
fn linear_closed_form_matches_the_ode() {
    // The RK4 collision solver (4000 steps per δ_max/v) against the closed
    // form: agreement to 1e-6 is the solver's own accuracy at that step.
    let law = Hookean::new(785.0).unwrap();
    let m = 0.5 * Dim2::ball_measure(1.0);
    for e in [0.2, 0.5, 0.9] {
        let damping = Viscous::from_restitution_hookean::<Dim2>(&law, e, 1.0, m).unwrap();
        for v in [1e-3, 0.1, 10.0] {
            let got = collision_restitution::<Dim2, _>(&law, &damping, 1.0, m, v);
            assert!((got - e).abs() < 1e-6, "e = {e}, v = {v}: ODE gives {got}");
        }
    }
}

#[test]
fn hertz_restitution_is_calibrated_at_the_reference_speed_and_falls_with_speed() {
    let law = Hertzian::new(1.0e4).unwrap();
    let m = 0.5 * Dim3::ball_measure(1.0);
    let v_ref = 0.5;
    let damping = Viscous::from_restitution::<Dim3, _>(&law, 0.5, 1.0, m, v_ref).unwrap();
    let at_ref = collision_restitution::<Dim3, _>(&law, &damping, 1.0, m, v_ref);
    assert!((at_ref - 0.5).abs() < 1e-6, "{at_ref}");
    // Constant γ_n with a Hertz law: longer (slower) contacts are damped more.
    let slow = collision_restitution::<Dim3, _>(&law, &damping, 1.0, m, 0.05);
    let fast = collision_restitution::<Dim3, _>(&law, &damping, 1.0, m, 5.0);
    assert!(slow < at_ref && at_ref < fast, "{slow} {at_ref} {fast}");
}

#[test]
fn undamped_collision_is_elastic() {
    let law = PowerLaw::new(100.0, 1.7).unwrap();
    let e = collision_restitution::<Dim2, _>(&law, &Undamped, 1.0, 1.0, 0.3);
    assert!((e - 1.0).abs() < 1e-6, "{e}");
}
