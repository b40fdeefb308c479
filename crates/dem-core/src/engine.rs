//! [`Engine`]: a simulation behind a trait object.
//!
//! The step is generic over the contact law, so every law is compiled into
//! its own hot loop. A crate that drives runs of many laws (an impact's
//! step loop, its records and checks) need not be generic too: it can take
//! a `&mut dyn Engine<S>` built by the one crate that instantiates the laws,
//! and the laws' engines are then compiled once, there. One virtual call a
//! step (the observer) costs nothing measurable against the step itself.
//!
//! ```
//! use contact_laws::{Contact, Dim2, Frictionless, Hookean, Undamped, Vec2};
//! use dem_core::{Config, Domain, Engine, Particles, Simulation};
//! let mut p = Particles::<Dim2>::new();
//! p.push(Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), 0.5, 1.0)?;
//! p.push(Vec2::new(1.5, 0.0), Vec2::new(-1.0, 0.0), 0.5, 1.0)?;
//! let law = Contact::new(Hookean::new(1.0e3)?, Undamped, Frictionless);
//! let sim = Simulation::new(p, law, Domain::open(), Config::new(1e-3))?;
//! let mut engine: Box<dyn Engine<Dim2>> = Box::new(sim);
//! let mut touching = 0;
//! engine.run_observed(2000, &mut |e| {
//!     touching = touching.max(e.contacts().len());
//!     std::ops::ControlFlow::Continue(())
//! })?;
//! assert_eq!((engine.step_count(), touching), (2000, 1));
//! # Ok::<(), dem_core::DemError>(())
//! ```

use std::ops::ControlFlow;
use std::path::Path;

use contact_laws::{ContactLaw, Space};

use crate::{
    ActiveRegion, Config, ContactRecord, DemError, Particles, Simulation, Stats, snapshot,
};

/// What a driver of runs needs of a [`Simulation`], whatever its law (each
/// method is the [`Simulation`] method of the same name).
pub trait Engine<S: Space>: Send {
    /// [`Simulation::particles`].
    fn particles(&self) -> &Particles<S>;
    /// [`Simulation::config`].
    fn config(&self) -> &Config<S>;
    /// [`Simulation::time`].
    fn time(&self) -> f64;
    /// [`Simulation::step_count`].
    fn step_count(&self) -> u64;
    /// [`Simulation::stats`].
    fn stats(&self) -> Stats;
    /// [`Simulation::max_overlap_ratio`].
    fn max_overlap_ratio(&self) -> f64;
    /// [`Simulation::moving_count`].
    fn moving_count(&self) -> usize;
    /// [`Simulation::total_energy`].
    fn total_energy(&self) -> f64;
    /// [`Simulation::contacts`].
    fn contacts(&self) -> Vec<ContactRecord<S>>;
    /// [`Simulation::contacts_of`].
    fn contacts_of(&self, index: usize) -> usize;
    /// [`Simulation::set_active_region`].
    fn set_active_region(&mut self, region: ActiveRegion, moving: &[u32]) -> Result<(), DemError>;
    /// [`Simulation::run`] with the observer as a trait object.
    fn run_observed(
        &mut self,
        steps: u64,
        observer: &mut dyn FnMut(&dyn Engine<S>) -> ControlFlow<()>,
    ) -> Result<u64, DemError>;
    /// [`snapshot::write_vtk`] of the present state.
    fn write_vtk(&self, path: &Path, title: &str) -> Result<(), DemError>;
}

impl<S: Space, L: ContactLaw<S>> Engine<S> for Simulation<S, L> {
    fn particles(&self) -> &Particles<S> {
        Simulation::particles(self)
    }
    fn config(&self) -> &Config<S> {
        Simulation::config(self)
    }
    fn time(&self) -> f64 {
        Simulation::time(self)
    }
    fn step_count(&self) -> u64 {
        Simulation::step_count(self)
    }
    fn stats(&self) -> Stats {
        Simulation::stats(self)
    }
    fn max_overlap_ratio(&self) -> f64 {
        Simulation::max_overlap_ratio(self)
    }
    fn moving_count(&self) -> usize {
        Simulation::moving_count(self)
    }
    fn total_energy(&self) -> f64 {
        Simulation::total_energy(self)
    }
    fn contacts(&self) -> Vec<ContactRecord<S>> {
        Simulation::contacts(self)
    }
    fn contacts_of(&self, index: usize) -> usize {
        Simulation::contacts_of(self, index)
    }
    fn set_active_region(&mut self, region: ActiveRegion, moving: &[u32]) -> Result<(), DemError> {
        Simulation::set_active_region(self, region, moving)
    }
    fn run_observed(
        &mut self,
        steps: u64,
        observer: &mut dyn FnMut(&dyn Engine<S>) -> ControlFlow<()>,
    ) -> Result<u64, DemError> {
        Simulation::run(self, steps, |s| observer(s))
    }
    fn write_vtk(&self, path: &Path, title: &str) -> Result<(), DemError> {
        snapshot::write_vtk(self, path, title)
    }
}
