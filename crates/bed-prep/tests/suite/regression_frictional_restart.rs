//! Regression: a settled frictional bed, stored and read back, used to
//! restart with every tangential spring at zero. A 3D μ = 0.5 packing
//! (Z ≈ 5.4, fewer contacts than the 6 a frictionless packing needs) is then
//! out of force balance: a 1,000-sphere bed moved at up to 0.4 sqrt(g d)
//! with a force residual of 0.78 of its weight in its first 1,000 steps.
//! Bed files now carry the contact history, and a run started on the bed
//! with it must meet the bed's own static criterion from its first steps.

use bed_prep::{Bed, BedSpec, settle};
use contact_laws::{LawSpec, LawVisitor};
use dem_core::{Config, ContactLaw, Dim3, Parallelism, Simulation, Space};

/// Kinetic energy per grain (in m̄ g d̄), largest speed (in sqrt(g d̄)) and
/// force residual Σ|F_i + m_i g| / Σ m_i g over `steps` steps of the bed,
/// restarted with or without its history: the worst of each.
struct Restart<'a> {
    bed: &'a Bed<Dim3>,
    with_history: bool,
    steps: u64,
}

impl LawVisitor<Dim3> for Restart<'_> {
    type Output = (f64, f64, f64);
    fn visit<L: ContactLaw<Dim3> + Copy + core::fmt::Debug + 'static>(
        self,
        law: L,
    ) -> Self::Output {
        let bed = self.bed;
        let g = bed.spec.gravity;
        let dt = bed.metrics.dt;
        let cfg = Config::<Dim3>::new(dt)
            .with_gravity(Dim3::from_fn(|k| if k == 2 { -g } else { 0.0 }))
            .with_parallelism(Parallelism::Threads(2));
        let empty = dem_core::SavedHistory::default();
        let h = if self.with_history {
            &bed.history
        } else {
            &empty
        };
        let mut sim =
            Simulation::with_history(bed.particles.clone(), law, bed.domain.clone(), cfg, h)
                .unwrap();
        let n = bed.particles.len() as f64;
        let m = bed.particles.masses().iter().sum::<f64>() / n;
        let d = 2.0 * bed.particles.radii().iter().sum::<f64>() / n;
        let mut worst = (0.0f64, 0.0f64, 0.0f64);
        sim.run(self.steps, |s| {
            // The bed's own numbers (bed_prep::metrics), every step.
            let (ke, v, residual) = bed_prep::metrics::static_numbers(s, g, m, d);
            worst = (worst.0.max(ke), worst.1.max(v), worst.2.max(residual));
            std::ops::ControlFlow::Continue(())
        })
        .unwrap();
        worst
    }
}

#[test]
fn a_stored_frictional_bed_restarts_static() {
    let spec = BedSpec {
        seed: 2,
        width: 8.0,
        depth: 8.0,
        ..BedSpec::paper_3d(500)
    };
    let made: Bed<Dim3> = settle(&spec, Parallelism::Threads(2), |_| {}).unwrap();
    assert!(
        !made.history.is_empty(),
        "a frictional bed has springs to store"
    );
    let bed =
        Bed::<Dim3>::from_bytes(&made.to_bytes().unwrap(), std::path::Path::new("mem")).unwrap();
    assert_eq!(
        bed.history, made.history,
        "the history survives the file exactly"
    );
    let law: LawSpec = spec.law;
    let run = |with_history| {
        law.visit_table::<Dim3, _>(
            &law,
            Restart {
                bed: &bed,
                with_history,
                steps: 500,
            },
        )
        .unwrap()
    };
    let (ke, v, r) = run(true);
    let (ke0, v0, r0) = run(false);
    eprintln!(
        "with history: KE {ke:.2e} v {v:.2e} residual {r:.2e}; without: KE {ke0:.2e} v {v0:.2e} residual {r0:.2e}"
    );
    let p = &spec.protocol;
    // The bed's own static criterion (KE, largest speed of any grain —
    // rattlers included, with their looser bound — and residual), held at
    // every one of the 500 steps, not only at the end.
    assert!(ke < p.kinetic_threshold, "KE {ke}");
    assert!(v < p.rattler_speed_threshold, "v {v}");
    assert!(r < p.force_threshold, "residual {r}");
    // And without the history it is not static: the defect this guards.
    assert!(
        r0 > 10.0 * p.force_threshold,
        "without history, residual {r0}"
    );
}
