//! Extending the engine from outside: a new contact law in a user crate.
//!
//! This file uses only the public APIs of `contact-laws` and `dem-core`, as
//! another project would. The law is a linear spring with a constant
//! cohesive pull, `f_n = K δ − f_c` while the grains overlap, plus a viscous
//! dashpot: two grains brought into contact stick together at the overlap
//! where the spring balances the pull, `δ* = f_c/K`.
//!
//! Run it with `cargo run --release -p dem-core --example custom_law`.

use std::ops::ControlFlow;

use dem_core::contact_laws::{ContactForce, ContactInput, ContactLaw, Space};
use dem_core::{Config, DemError, Dim2, Domain, Particles, Simulation, Vec2};

/// Linear spring with constant cohesion and a normal dashpot; no friction.
#[derive(Copy, Clone, Debug)]
pub struct CohesiveSpring {
    /// Spring constant `K` (force per length).
    pub stiffness: f64,
    /// Cohesive pull `f_c` (force), active while the grains overlap.
    pub cohesion: f64,
    /// Dashpot rate `γ` (1/time), as `f = −γ m_eff v_n`.
    pub gamma: f64,
}

impl<S: Space> ContactLaw<S> for CohesiveSpring {
    // No per-contact memory: zero bytes per contact.
    type History = ();
    // No tangential force: the engine skips spin and torques entirely.
    const TANGENTIAL: bool = false;

    fn force(&self, c: &ContactInput<S>, _: &mut ()) -> ContactForce<S> {
        let v_n = S::dot(&c.relative_velocity, &c.normal);
        let normal =
            self.stiffness * c.overlap - self.cohesion - self.gamma * c.effective_mass * v_n;
        ContactForce::new(normal, S::zero())
    }

    fn elastic_energy(&self, overlap: f64, _pair_diameter: f64, _: &()) -> f64 {
        // ∫ (K δ − f_c) dδ
        0.5 * self.stiffness * overlap * overlap - self.cohesion * overlap
    }
}

/// Brings two grains together at a small speed and returns their final
/// overlap once the dashpot has damped the motion.
pub fn sticking_overlap(law: CohesiveSpring) -> Result<f64, DemError> {
    let mut p = Particles::<Dim2>::new();
    p.push(Vec2::new(0.0, 0.0), Vec2::new(0.01, 0.0), 0.5, 1.0)?;
    p.push(Vec2::new(1.0, 0.0), Vec2::new(-0.01, 0.0), 0.5, 1.0)?;
    let mut sim = Simulation::new(p, law, Domain::open(), Config::new(1e-3))?;
    sim.run(50_000, |_| ControlFlow::Continue(()))?;
    let x = sim.particles().positions();
    Ok(1.0 - (x[0] - x[1]).norm())
}

#[allow(dead_code)]
fn main() -> Result<(), DemError> {
    let law = CohesiveSpring {
        stiffness: 1.0e3,
        cohesion: 5.0,
        gamma: 20.0,
    };
    let overlap = sticking_overlap(law)?;
    println!(
        "final overlap {overlap:.6e}, expected f_c/K = {:.6e}",
        law.cohesion / law.stiffness
    );
    Ok(())
}
