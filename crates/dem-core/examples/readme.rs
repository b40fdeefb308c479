//! The README's library example, as it is printed there (a test checks that
//! the two are the same text): a contact law defined outside the library and
//! run by the engine. Its only dependency is `dem-core` (which re-exports
//! `contact-laws`); run it with `cargo run -p dem-core --example readme`.
use std::ops::ControlFlow;

use dem_core::contact_laws::{ContactForce, ContactInput, ContactLaw, Space};
use dem_core::{Config, DemError, Dim2, Domain, Particles, Simulation, Vec2};

/// A linear spring with a constant cohesive pull and a viscous dashpot.
#[derive(Clone, Copy, Debug)]
struct CohesiveSpring {
    stiffness: f64,
    cohesion: f64,
    gamma: f64,
}

impl<S: Space> ContactLaw<S> for CohesiveSpring {
    type History = (); // no per-contact memory
    const TANGENTIAL: bool = false; // the engine skips spin and torques
    fn force(&self, c: &ContactInput<S>, _: &mut ()) -> ContactForce<S> {
        let v_n = S::dot(&c.relative_velocity, &c.normal);
        let f = self.stiffness * c.overlap - self.cohesion - self.gamma * c.effective_mass * v_n;
        ContactForce::new(f, S::zero())
    }
    fn elastic_energy(&self, overlap: f64, _: f64, _: &()) -> f64 {
        0.5 * self.stiffness * overlap * overlap - self.cohesion * overlap
    }
}

fn main() -> Result<(), DemError> {
    let law = CohesiveSpring {
        stiffness: 1.0e3,
        cohesion: 5.0,
        gamma: 20.0,
    };
    // Two grains meet slowly and stick where the spring balances the pull.
    let mut p = Particles::<Dim2>::new();
    p.push(Vec2::new(0.0, 0.0), Vec2::new(0.01, 0.0), 0.5, 1.0)?;
    p.push(Vec2::new(1.0, 0.0), Vec2::new(-0.01, 0.0), 0.5, 1.0)?;
    let mut sim = Simulation::new(p, law, Domain::open(), Config::new(1e-3))?;
    sim.run(50_000, |_| ControlFlow::Continue(()))?;
    let x = sim.particles().positions();
    println!(
        "overlap {:.4e}, expected f_c/K = {:.4e}",
        1.0 - (x[0] - x[1]).norm(),
        5.0 / 1.0e3
    );
    Ok(())
}
