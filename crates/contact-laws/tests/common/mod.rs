//! Helpers shared by the property tests.

use contact_laws::*;

/// The force scale against which a pair's identities (third law, symmetry,
/// invariance) are held: the larger of the net force and the force at the
/// same overlap and spring with both bodies at rest.
///
/// Why not the net force alone: a dashpot can nearly cancel the elastic
/// force (net 4e-4 against an elastic term of order 1 was seen), and the
/// rounding of each term (≈ 1 ulp of the *largest* term) is then many ulps
/// of the net. The identities can only hold to rounding of the largest
/// term, so that term sets the scale.
#[allow(dead_code)] // not every test file uses every helper
pub fn force_scale<S: Space, L: ContactLaw<S>>(
    law: &L,
    p: &PairState<S>,
    dt: f64,
    history: &L::History,
    net: &S::Vector,
) -> f64 {
    let at_rest = PairState::<S> {
        velocities: [S::zero(), S::zero()],
        angular_velocities: [S::zero_angular(), S::zero_angular()],
        ..*p
    };
    let mut h = *history;
    let elastic = pair_forces::<S, L>(law, &at_rest, dt, &mut h)
        .map(|f| S::norm_squared(&f.force).sqrt())
        .unwrap_or(0.0);
    S::norm_squared(net).sqrt().max(elastic).max(1e-300)
}

/// The Hertz (α = 3/2) restitution dashpot for `e`, calibrated once per
/// test process: a calibration bisects over ~30 RK4 collisions (about
/// 0.1 s), and a property over fixed `e` needs the same β in every case.
#[allow(dead_code)] // not every test file uses every helper
pub fn hertz_dashpot(e: f64) -> RestitutionDashpot {
    use std::sync::Mutex;
    static CALIBRATED: Mutex<Vec<(u64, RestitutionDashpot)>> = Mutex::new(Vec::new());
    let mut known = CALIBRATED.lock().unwrap_or_else(|p| p.into_inner());
    if let Some((_, d)) = known.iter().find(|(bits, _)| *bits == e.to_bits()) {
        return *d;
    }
    let d = RestitutionDashpot::from_restitution(1.5, e).unwrap();
    known.push((e.to_bits(), d));
    d
}
