//! The lane form of every built-in law against its scalar form (proptest).
//!
//! No tolerance: a lane form does the scalar form's operations in the
//! scalar form's order (`contact_laws::lanes`), so forces and histories
//! must agree bit for bit. Each case fills 1 to 4 lanes, so that padding
//! lanes are exercised too, and runs two steps, the second with turned
//! normals, so that the springs carry a history from the first into the
//! second and are turned into the new tangent plane.

use contact_laws::*;
use proptest::prelude::*;

/// The README's custom law (crate `dem-core`, "A contact law of your own"):
/// a law that gives only `force` must work through the default lane form.
#[derive(Clone, Copy, Debug)]
struct CohesiveSpring {
    stiffness: f64,
    cohesion: f64,
    gamma: f64,
}

impl<S: Space> ContactLaw<S> for CohesiveSpring {
    type History = ();
    const TANGENTIAL: bool = false;
    fn force(&self, c: &ContactInput<S>, _: &mut ()) -> ContactForce<S> {
        let v_n = S::dot(&c.relative_velocity, &c.normal);
        let f = self.stiffness * c.overlap - self.cohesion - self.gamma * c.effective_mass * v_n;
        ContactForce::new(f, S::zero())
    }
    fn elastic_energy(&self, overlap: f64, _: f64, _: &()) -> f64 {
        0.5 * self.stiffness * overlap * overlap - self.cohesion * overlap
    }
}

/// One touching contact in `S`: overlap up to half the smaller radius,
/// a unit normal, velocities and spins up to 3, masses 0.1 to 5.
fn contact<S: Space>() -> impl Strategy<Value = ContactInput<S>> {
    (
        proptest::collection::vec(-1.0..1.0f64, 3),
        proptest::collection::vec(-3.0..3.0f64, 3),
        0.2..2.0f64,
        0.2..2.0f64,
        1e-6..0.5f64,
        0.1..5.0f64,
        1e-4..1e-2f64,
    )
        .prop_filter("a direction", |t| {
            t.0.iter().map(|x| x * x).sum::<f64>() > 1e-4
        })
        .prop_map(|(dir, v, ri, rj, frac, m, dt)| {
            let len = dir[..S::DIM].iter().map(|x| x * x).sum::<f64>().sqrt();
            let normal = S::from_fn(|k| dir[k] / len.max(1e-3));
            let mut c = ContactInput::<S>::at_rest(frac * ri.min(rj), normal, [ri, rj], m);
            c.relative_velocity = S::from_fn(|k| v[k]);
            c.dt = dt;
            c
        })
}

fn batch<S: Space>() -> impl Strategy<Value = Vec<ContactInput<S>>> {
    proptest::collection::vec(contact::<S>(), 1..=LANES)
}

/// Two steps of `contacts` through `force_lanes` and through `force`: the
/// forces and the histories, compared as bits.
fn same_bits<S: Space, L: ContactLaw<S>>(
    law: &L,
    contacts: &[ContactInput<S>],
) -> Result<(), TestCaseError> {
    // The second step turns each normal a little, so that the springs are
    // turned into the new tangent plane.
    let turned: Vec<ContactInput<S>> = contacts
        .iter()
        .map(|c| {
            let n = c.normal + S::from_fn(|k| if k == 0 { 0.2 } else { 0.0 });
            ContactInput {
                normal: n * (1.0 / S::norm_squared(&n).sqrt()),
                ..*c
            }
        })
        .collect();
    let mut lane_history = [L::History::default(); LANES];
    let mut scalar_history = [L::History::default(); LANES];
    for (step, contacts) in [contacts, &turned[..]].into_iter().enumerate() {
        let mut lanes = ContactLanes::<S>::new();
        for c in contacts {
            prop_assert!(lanes.push(c));
        }
        let got = law.force_lanes(&lanes, &mut lane_history);
        for l in 0..LANES {
            let want = if l < contacts.len() {
                law.force(&contacts[l], &mut scalar_history[l])
            } else {
                ContactForce::new(0.0, S::zero())
            };
            let f = got.get(l);
            prop_assert_eq!(
                f.normal.to_bits(),
                want.normal.to_bits(),
                "step {} lane {}",
                step,
                l
            );
            for k in 0..S::DIM {
                prop_assert_eq!(
                    S::component(&f.tangential, k).to_bits(),
                    S::component(&want.tangential, k).to_bits(),
                    "step {} lane {} axis {}",
                    step,
                    l,
                    k
                );
            }
            prop_assert_eq!(
                format!("{:?}", lane_history[l]),
                format!("{:?}", scalar_history[l]),
                "history, step {} lane {}",
                step,
                l
            );
        }
    }
    Ok(())
}

fn hookean() -> Hookean {
    Hookean::new(785.0).unwrap()
}

fn hertzian() -> Hertzian {
    Hertzian::new(1e4).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn hookean_lanes_match_scalar_2d(c in batch::<Dim2>(), gamma in 0.0..30.0f64, mu in 0.0..1.0f64) {
        same_bits(&Contact::new(hookean(), Viscous::new(gamma).unwrap(), Frictionless), &c)?;
        same_bits(&Contact::new(hookean(), Undamped, Frictionless), &c)?;
        same_bits(&Contact::new(hookean(), Viscous::new(gamma).unwrap(), CundallStrack::new(mu).unwrap()), &c)?;
    }

    #[test]
    fn hertzian_lanes_match_scalar_3d(c in batch::<Dim3>(), gamma in 0.0..30.0f64, mu in 0.0..1.0f64) {
        let friction = CundallStrack::with_parameters(mu, 2.0 / 7.0, 0.5 * gamma).unwrap();
        same_bits(&Contact::new(hertzian(), Viscous::new(gamma).unwrap(), friction), &c)?;
        same_bits(&Contact::new(hertzian(), HertzViscous::new(gamma).unwrap(), friction), &c)?;
        same_bits(&Contact::new(hookean(), Viscous::new(gamma).unwrap(), Frictionless), &c)?;
        same_bits(&Contact::new(hertzian(), Undamped, Frictionless), &c)?;
    }

    #[test]
    fn hertz_mindlin_lanes_match_scalar(c in batch::<Dim3>(), beta in 0.0..1.5f64, mu in 0.0..1.0f64) {
        let mindlin = Mindlin::new(mu, 1e4, 0.3, 0.5).unwrap();
        let law = Contact::new(hertzian(), RestitutionDashpot::new(beta).unwrap(), mindlin);
        same_bits(&law, &c)?;
        same_bits(&Contact::new(hertzian(), RestitutionDashpot::new(beta).unwrap(), mindlin.with_convention(Convention::Lammps)), &c)?;
    }

    #[test]
    fn pair_tables_match_scalar_with_mixed_kinds(c in batch::<Dim3>(), kinds in proptest::collection::vec((0u8..2, 0u8..2), LANES), mu in 0.0..1.0f64) {
        // Two entries that differ; lanes of one kind pair take the entry's
        // lane form, mixed lanes go one at a time.
        let grain = Contact::new(hertzian(), Viscous::new(5.0).unwrap(), CundallStrack::new(mu).unwrap());
        let intruder = Contact::new(Hertzian::new(3e4).unwrap(), Viscous::new(1.0).unwrap(), CundallStrack::new(0.5 * mu).unwrap());
        let table = PairTable::<_, 2>::uniform(grain).with(Kind(0), Kind(1), intruder).unwrap();
        let mixed: Vec<ContactInput<Dim3>> = c.iter().zip(&kinds).map(|(x, &(a, b))| ContactInput { kinds: [Kind(a), Kind(b)], ..*x }).collect();
        same_bits(&table, &mixed)?;
        let uniform: Vec<ContactInput<Dim3>> = c.iter().map(|x| ContactInput { kinds: [Kind(0), Kind(1)], ..*x }).collect();
        same_bits(&table, &uniform)?;
    }

    #[test]
    fn laws_without_lane_forms_run_lane_by_lane(c2 in batch::<Dim2>(), c3 in batch::<Dim3>(), alpha in 1.0..2.5f64) {
        // The power law (powf) and a user's law take the default.
        let power = Contact::new(PowerLaw::new(785.0, alpha).unwrap(), Viscous::new(3.0).unwrap(), Frictionless);
        same_bits(&power, &c2)?;
        let cohesive = CohesiveSpring { stiffness: 1e3, cohesion: 5.0, gamma: 20.0 };
        same_bits(&cohesive, &c2)?;
        same_bits(&cohesive, &c3)?;
    }
}
