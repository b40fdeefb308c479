//! The time loop: velocity Verlet over particles, walls and periodic axes.

use contact_laws::{ContactLaw, Space};

use crate::active::{ActiveRegion, Movers};
use crate::domain::{Domain, Periods};
use crate::error::{DemError, check_positive, invalid};
use crate::neighbor::NeighborList;
use crate::particles::Particles;

mod checkpoint;
mod clock;
mod config;
mod diagnostics;
mod hook;
mod memory;
mod step;

pub use config::{Config, PhaseTimes, Stats};
pub use diagnostics::{ContactRecord, Partner};
pub use hook::Drive;

/// A DEM simulation of particles under a contact law `L` in space `S`.
///
/// ```
/// use contact_laws::{Contact, Dim2, Frictionless, Hookean, Undamped, Vec2};
/// use dem_core::{Config, Domain, Particles, Simulation};
/// let mut p = Particles::<Dim2>::new();
/// p.push(Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), 0.5, 1.0)?;
/// p.push(Vec2::new(1.5, 0.0), Vec2::new(-1.0, 0.0), 0.5, 1.0)?;
/// let law = Contact::new(Hookean::new(1.0e3)?, Undamped, Frictionless);
/// let mut sim = Simulation::new(p, law, Domain::open(), Config::new(1e-3))?;
/// sim.run(2000, |_| std::ops::ControlFlow::Continue(()))?;
/// // An elastic head-on collision swaps the velocities.
/// let v = sim.particles().velocities()[sim.particles().index_of(0).unwrap()];
/// assert!((v.x + 1.0).abs() < 1e-2);
/// # Ok::<(), dem_core::DemError>(())
/// ```
pub struct Simulation<S: Space, L: ContactLaw<S>> {
    pub(crate) particles: Particles<S>,
    law: L,
    domain: Domain<S>,
    config: Config<S>,
    pub(crate) pool: rayon::ThreadPool,
    list: NeighborList<L::History>,
    reference: Vec<S::Vector>,
    /// Wall points at the last rebuild (for walls moved by a drive hook).
    wall_reference: Vec<S::Vector>,
    periods: Periods,
    step: u64,
    time: f64,
    max_overlap_ratio: f64,
    /// Set when the list must be rebuilt before the next force evaluation.
    stale: bool,
    /// Owner-summed forces and torques of the force pass (scratch).
    new_force: Vec<S::Vector>,
    new_torque: Vec<S::Angular>,
    times: PhaseTimes,
    /// The active region, when on (`crate::active`), its wake marks
    /// (scratch) and the moving bodies.
    pub(crate) active: Option<ActiveRegion>,
    pub(crate) wake: Vec<u32>,
    pub(crate) movers: Movers,
}

impl<S: Space, L: ContactLaw<S>> Simulation<S, L> {
    /// Sets up a simulation and evaluates the initial forces (every contact
    /// history at its default; see [`Simulation::with_history`] to restart
    /// with saved springs).
    pub fn new(
        particles: Particles<S>,
        law: L,
        domain: Domain<S>,
        config: Config<S>,
    ) -> Result<Self, DemError> {
        Self::build(particles, law, domain, config, |_| Ok(()))
    }

    /// Sets up a simulation, runs `before` once the neighbour list is built,
    /// then evaluates the initial forces.
    pub(crate) fn build(
        particles: Particles<S>,
        law: L,
        domain: Domain<S>,
        config: Config<S>,
        before: impl FnOnce(&mut Self) -> Result<(), DemError>,
    ) -> Result<Self, DemError> {
        config.validate()?;
        let pool = config.parallelism.pool()?;
        let periods = domain.periods();
        let mut sim = Self {
            particles,
            law,
            domain,
            config,
            pool,
            list: NeighborList::empty(),
            reference: Vec::new(),
            wall_reference: Vec::new(),
            periods,
            step: 0,
            time: 0.0,
            max_overlap_ratio: 0.0,
            stale: false,
            new_force: Vec::new(),
            new_torque: Vec::new(),
            times: PhaseTimes::default(),
            active: None,
            wake: Vec::new(),
            movers: Movers::default(),
        };
        sim.rebuild()?;
        before(&mut sim)?;
        sim.evaluate_forces(false)?;
        Ok(sim)
    }

    pub(crate) fn list(&self) -> &NeighborList<L::History> {
        &self.list
    }

    pub(crate) fn particles_and_list(&mut self) -> (&Particles<S>, &mut NeighborList<L::History>) {
        (&self.particles, &mut self.list)
    }

    /// The particles (array order may change at every rebuild; use ids).
    pub fn particles(&self) -> &Particles<S> {
        &self.particles
    }

    /// Mutable access to the particles; the neighbour list is rebuilt when
    /// the returned guard is dropped (see [`ParticlesGuard`]).
    pub fn particles_mut(&mut self) -> ParticlesGuard<'_, S, L> {
        ParticlesGuard { sim: self }
    }

    /// The contact law.
    pub fn law(&self) -> &L {
        &self.law
    }

    /// The domain.
    pub fn domain(&self) -> &Domain<S> {
        &self.domain
    }

    /// The configuration.
    pub fn config(&self) -> &Config<S> {
        &self.config
    }

    /// Simulated time.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn step_count(&self) -> u64 {
        self.step
    }

    /// Counters, with the heap bytes held now.
    pub fn stats(&self) -> Stats {
        Stats {
            steps: self.step,
            rebuilds: self.list.rebuilds,
            kept_rows: self.list.kept_rows,
            listed_pairs: self.list.partners.len(),
            max_overlap_ratio: self.max_overlap_ratio,
            times: self.times,
            memory: self.memory(),
        }
    }

    /// Largest overlap / smaller diameter in the last force evaluation
    /// (as in [`Stats`], without counting the memory).
    pub fn max_overlap_ratio(&self) -> f64 {
        self.max_overlap_ratio
    }

    /// Sets gravity (e.g. to ramp it during preparation).
    pub fn set_gravity(&mut self, gravity: S::Vector) -> Result<(), DemError> {
        if !S::is_finite(&gravity) {
            return Err(invalid("gravity", format!("{gravity:?}"), "finite"));
        }
        self.config.gravity = gravity;
        Ok(())
    }

    /// Sets the background drag rate (finite, ≥ 0).
    pub fn set_drag(&mut self, drag: f64) -> Result<(), DemError> {
        if !(drag.is_finite() && drag >= 0.0) {
            return Err(invalid("drag", drag, "finite and >= 0"));
        }
        self.config.drag = drag;
        Ok(())
    }

    /// Sets the time step (> 0).
    pub fn set_dt(&mut self, dt: f64) -> Result<(), DemError> {
        self.config.dt = check_positive("dt", dt)?;
        Ok(())
    }

    /// Replaces the contact law's parameters (same type, so same history).
    pub fn set_law(&mut self, law: L) {
        self.law = law;
    }

    /// Takes the particles back out.
    pub fn into_particles(self) -> Particles<S> {
        self.particles
    }
}

/// Mutable access to a simulation's particles; on drop the particles are
/// re-sorted and the neighbour list rebuilt. Forces are *not* re-evaluated
/// (that would advance the tangential springs a second time at the same
/// instant): the next step's opening half kick uses the forces of the last
/// evaluation.
pub struct ParticlesGuard<'a, S: Space, L: ContactLaw<S>> {
    sim: &'a mut Simulation<S, L>,
}

impl<S: Space, L: ContactLaw<S>> std::ops::Deref for ParticlesGuard<'_, S, L> {
    type Target = Particles<S>;
    fn deref(&self) -> &Particles<S> {
        &self.sim.particles
    }
}

impl<S: Space, L: ContactLaw<S>> std::ops::DerefMut for ParticlesGuard<'_, S, L> {
    fn deref_mut(&mut self) -> &mut Particles<S> {
        &mut self.sim.particles
    }
}

impl<S: Space, L: ContactLaw<S>> Drop for ParticlesGuard<'_, S, L> {
    fn drop(&mut self) {
        if self.sim.rebuild().is_err() {
            // Could not rebuild now (e.g. a periodic box too small): the
            // next step tries again and reports the error.
            self.sim.stale = true;
        }
    }
}
