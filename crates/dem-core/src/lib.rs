//! A discrete-element (DEM) engine for granular media, written once for 2D
//! (disks) and 3D (spheres) through the [`Space`] trait.
//!
//! The modules follow the stages of a step ([`Simulation::step`]):
//!
//! | stage | module |
//! |---|---|
//! | opening half kick and drift, closing half kick (velocity Verlet) | [`integrator`] |
//! | drive hook: driven bodies, moving walls ([`Drive`]) | `simulation::hook` |
//! | neighbour list: cell grid, pair search, history carry-over | `neighbor::{grid, search, history}` |
//! | the slabs and their three colours (the only code that knows them) | `colour` |
//! | the force pass, owner by owner | `forces` |
//! | the active region (frozen bodies far from the impact) | [`active`] |
//! | the step itself, in that order | `simulation::step` |
//! | energies and contacts, on one touching-pairs iterator | `simulation::diagnostics` |
//! | heap bytes held, by part ([`Memory`]) | `memory`, `simulation::memory` |
//!
//! The minimum image across periodic axes is written once
//! (`domain::Periods`). The phase timers ([`PhaseTimes`]) are measured only
//! with the `phase-timers` feature; without it the step reads no clock.
//!
//! - [`Particles`]: struct-of-arrays storage with stable ids, re-sorted
//!   spatially (by cell) at every neighbour-list rebuild for cache locality;
//! - neighbour search: linked cells feeding a half Verlet list with a skin,
//!   rebuilt only when some particle has moved more than half the skin, with
//!   contact history carried across rebuilds by particle id;
//! - [`Simulation`]: velocity Verlet with spin and torques only when the law
//!   has tangential forces, plane [`Wall`]s and periodic axes ([`Domain`]),
//!   gravity, a per-step observer, and a stability monitor that stops the run
//!   with [`DemError::Unstable`] instead of continuing on NaN or runaway
//!   overlaps;
//! - forces computed in parallel with rayon ([`Parallelism`]), bitwise
//!   independent of the thread count.
//!
//! The engine is generic over any [`contact_laws::ContactLaw`], so each law
//! gets its own monomorphized hot loop.
//!
//! ```
//! use contact_laws::{Contact, Dim2, Frictionless, Hookean, Viscous, Vec2};
//! use dem_core::{Config, Domain, Particles, Simulation};
//! // A grain dropped on the floor comes to rest at overlap m g / K.
//! let (k, m, g) = (1.0e4, 1.0, 1.0);
//! let mut p = Particles::<Dim2>::new();
//! p.push(Vec2::new(0.0, 0.6), Vec2::zeros(), 0.5, m)?;
//! let law = Contact::new(Hookean::new(k)?, Viscous::new(20.0)?, Frictionless);
//! let domain = Domain::open().with_wall(dem_core::Wall::axis(1, 0.0, true)?);
//! let cfg = Config::new(1e-3).with_gravity(Vec2::new(0.0, -g));
//! let mut sim = Simulation::new(p, law, domain, cfg)?;
//! sim.run(20_000, |_| std::ops::ControlFlow::Continue(()))?;
//! let y = sim.particles().positions()[0].y;
//! assert!(((0.5 - y) - m * g / k).abs() < 1e-6);
//! # Ok::<(), dem_core::DemError>(())
//! ```

pub mod active;
mod colour;
pub mod concrete;
pub mod domain;
pub mod engine;
pub mod error;
mod forces;
pub mod history;
pub mod integrator;
pub mod io;
pub mod memory;
mod neighbor;
mod pair_batch;
pub mod parallel;
pub mod particles;
mod permutation;
pub mod simulation;
pub mod snapshot;

pub use active::ActiveRegion;
pub use contact_laws::{self, Angular, ContactLaw, Dim2, Dim3, Space, Vec2, Vec3, Vector};
pub use domain::{Domain, Wall};
pub use engine::Engine;
pub use error::DemError;
pub use history::SavedHistory;
pub use memory::Memory;
pub use parallel::Parallelism;
pub use particles::Particles;
pub use simulation::{
    Config, ContactRecord, Drive, ParticlesGuard, Partner, PhaseTimes, Simulation, Stats,
};
