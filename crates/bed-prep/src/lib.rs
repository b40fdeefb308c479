//! Gravitationally settled granular beds for DEM impact simulations, in 2D
//! (disks) and 3D (spheres): generated from a [`BedSpec`], settled until a
//! documented static criterion holds ([`Protocol`]), measured
//! ([`BedMetrics`]), stored in versioned checksummed files with a JSON
//! sidecar, cached by a hash of the spec ([`BedCache`]), and exchanged with
//! LAMMPS ([`lammps::DataFile`]; a bed read from a data file, checked and
//! measured under a scene's law: [`read_lammps_bed`]).
//!
//! ```no_run
//! use bed_prep::{BedCache, BedSpec};
//! use dem_core::{Dim2, Parallelism};
//! // The paper's 10,000-disk bed, made once and then read from the cache.
//! let spec = BedSpec::paper_2d(10_000);
//! let (bed, origin) = BedCache::default_location()
//!     .get_or_make::<Dim2>(&spec, Parallelism::default(), |p| eprintln!("{p:?}"))?;
//! println!("φ = {:.3}, Z = {:.2}, cached: {}", bed.metrics.packing_fraction, bed.metrics.coordination, origin.cached());
//! # Ok::<(), bed_prep::BedError>(())
//! ```

pub mod cache;
pub mod engine;
pub mod error;
pub mod file;
mod finish;
pub mod from_file;
pub mod generate;
pub mod lammps;
pub mod metrics;
pub mod progress;
pub mod resume;
pub mod settle;
pub mod spec;
pub mod tile;

use dem_core::{Domain, Particles, SavedHistory, Space};

pub use cache::{BedCache, Origin, cache_key, fnv1a64};
pub use error::BedError;
pub use file::{FORMAT_VERSION, Metadata};
pub use from_file::{FileCheck, read_lammps_bed};
pub use metrics::{BedMetrics, StressSample};
pub use progress::{Phase, Progress};
pub use resume::Checkpoints;
pub use settle::{settle, settle_resumable};
pub use spec::{BedSpec, Placement, Preparation, Protocol, Sides, SizeDistribution};

/// A settled bed: its spec, the grains, the container and the metrics.
#[derive(Clone, Debug)]
pub struct Bed<S: Space> {
    /// What made it.
    pub spec: BedSpec,
    /// The grains, at rest.
    pub particles: Particles<S>,
    /// The container (floor, side walls or periodic axes).
    pub domain: Domain<S>,
    /// Quality numbers.
    pub metrics: BedMetrics,
    /// The contact history of the settled grains (tangential and rolling
    /// springs, by grain id; empty for frictionless laws and for beds read
    /// from LAMMPS data files, which carry none). Start a run on the bed
    /// with [`dem_core::Simulation::with_history`].
    pub history: SavedHistory,
}
