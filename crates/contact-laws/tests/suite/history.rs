//! `HistoryValues`: a history written as numbers reads back the same, and
//! `reversed` is the history of the same contact stored under the other
//! body — checked through the force, not against its own formula: the
//! swapped pair with the reversed history must feel the opposite force and
//! end with the reversed updated history.

use contact_laws::*;
use proptest::prelude::*;

use crate::common;

const REL: f64 = 1e-12;

fn vec3() -> impl Strategy<Value = Vec3> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

type Law = WithRolling<Contact<Hertzian, RestitutionDashpot, Mindlin>>;

fn law(mu: f64, kr: f64) -> Law {
    WithRolling::new(
        Contact::new(
            Hertzian::new(1.0e3).unwrap(),
            common::hertz_dashpot(0.5),
            Mindlin::new(mu, 1.0e3, 0.3, 0.5).unwrap(),
        ),
        RollingResistance::new(kr, 0.3, 0.2).unwrap(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn a_reversed_history_is_the_other_bodys_view(
        dir in vec3(), ri in 0.3..1.5f64, rj in 0.3..1.5f64, frac in 0.001..0.2f64,
        vi in vec3(), vj in vec3(), wi in vec3(), wj in vec3(),
        xi in vec3(), psi in vec3(), mu in 0.05..1.0f64, kr in 0.0..100.0f64,
    ) {
        prop_assume!(dir.norm() > 1e-3);
        let n = dir.normalize();
        let p = PairState::<Dim3> {
            separation: n * (ri + rj - frac * ri.min(rj)),
            radii: [ri, rj],
            velocities: [vi, vj],
            angular_velocities: [wi, wj],
            effective_mass: 1.0,
            kinds: [Kind::GRAIN; 2],
        };
        let q = PairState::<Dim3> {
            separation: -p.separation,
            radii: [rj, ri],
            velocities: [vj, vi],
            angular_velocities: [wj, wi],
            ..p
        };
        // Springs in the tangent plane, small enough to stick or slide.
        let tangent = |v: Vec3| (v - n * v.dot(&n)) * 1e-3;
        let h = RollingHistory::<TangentialSpring<Dim3>, Dim3> {
            inner: TangentialSpring { displacement: tangent(xi) },
            rolling: tangent(psi),
        };
        let law = law(mu, kr);
        let (mut a, mut b) = (h, h.reversed());
        let f = pair_forces::<Dim3, _>(&law, &p, 1e-4, &mut a).unwrap();
        let g = pair_forces::<Dim3, _>(&law, &q, 1e-4, &mut b).unwrap();
        // Held to the largest force term, not the net (a dashpot can nearly
        // cancel the spring: see `common::force_scale`).
        let scale = common::force_scale(&law, &p, 1e-4, &h, &f.force);
        prop_assert!((f.force + g.force).norm() <= REL * scale, "{:?} {:?}", f.force, g.force);
        prop_assert!((f.torque_i - g.torque_j).norm() <= REL * scale * (ri + rj));
        let r = a.reversed();
        prop_assert!((r.inner.displacement - b.inner.displacement).norm() <= REL * 1e-3);
        prop_assert!((r.rolling - b.rolling).norm() <= REL * 1e-3);
        // And the numbers read back bitwise.
        let mut v = Vec::new();
        a.to_values(&mut v);
        prop_assert_eq!(v.len(), <RollingHistory<TangentialSpring<Dim3>, Dim3> as HistoryValues>::LEN);
        prop_assert_eq!(RollingHistory::<TangentialSpring<Dim3>, Dim3>::from_values(&v), a);
    }
}
