//! The experiment layer: a scene, as data, to a result in the paper's
//! dimensionless groups, and a store of finished runs so that sweeps and
//! figure sets resume.
//!
//! - [`run_scene`]: dimension dispatch, the bed from the cache (made once)
//!   or from a LAMMPS data file, the scene checked against the bed, the
//!   impact run;
//! - [`RunSummary`]: the numbers of one run in scene units and in the
//!   groups of [`scaling_fit::groups`], with the scene, its hash, the seed
//!   and the code version;
//! - [`RunStore`]: finished runs as `<dir>/<scene hash>.json`, written
//!   atomically; a file is reused only for the same scene and code version;
//! - [`Sweep`]: a base scene and lists of parameters, expanded in a fixed
//!   order into scenes, each labelled with its series
//!   ([`series_label`]); with a [`RunStore`], the runs still to do.
//!
//! ```no_run
//! use bed_prep::BedCache;
//! use dem_core::Parallelism;
//! use intruder::ImpactSpec;
//! use intruder::experiment::{RunStore, RunSummary, run_scene};
//!
//! let spec = ImpactSpec::paper_fig3a(10_000, 0.1);
//! let store = RunStore::new("runs");
//! let version = "my-analysis-1";
//! let summary = match store.load(&spec, version) {
//!     Some(done) => done,
//!     None => {
//!         let rec = run_scene(&spec, &BedCache::default_location(), Parallelism::Threads(2), |_| {})?;
//!         let s = RunSummary::of(&rec, version).expect("the intruder touched the bed");
//!         store.save(&s)?;
//!         s
//!     }
//! };
//! println!("F_max/(K D) = {:.4}", summary.force);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod store;
mod sweep;

pub use store::{RunStore, RunSummary};
pub use sweep::{SpeedRange, Sweep, SweepError, series_label};

use bed_prep::{Bed, BedCache, BedError, Origin, Progress};
use dem_core::{Dim2, Dim3, Parallelism, Space};

use crate::error::ImpactError;
use crate::run::{ImpactRecord, Snapshots, run_impact_with};
use crate::scene::ImpactSpec;

/// 16 hex digits of FNV-1a-64 over the scene's JSON encoding.
pub fn scene_hash(spec: &ImpactSpec) -> String {
    let json = serde_json::to_string(spec).expect("a scene always encodes");
    format!("{:016x}", bed_prep::fnv1a64(json.as_bytes()))
}

/// The bed of `spec`: read from its LAMMPS data file (relaxed if the scene
/// asks) or from `cache`, made there first if missing.
pub fn bed_of<S: Space>(
    spec: &ImpactSpec,
    cache: &BedCache,
    parallelism: Parallelism,
    progress: impl FnMut(&Progress),
) -> Result<(Bed<S>, Origin), BedError> {
    cache.get_or_load::<S>(&spec.bed, spec.max_overlap, parallelism, progress)
}

/// Runs `spec` in its own dimension, on its bed (see [`bed_of`]). A file
/// bed's spec (its count, box and checksum) replaces the scene's, so the
/// record names the exact bed.
pub fn run_scene(
    spec: &ImpactSpec,
    cache: &BedCache,
    parallelism: Parallelism,
    progress: impl FnMut(&Progress),
) -> Result<ImpactRecord, ImpactError> {
    run_scene_with(spec, cache, parallelism, None, progress)
}

/// [`run_scene`], also writing VTK snapshots.
pub fn run_scene_with(
    spec: &ImpactSpec,
    cache: &BedCache,
    parallelism: Parallelism,
    snapshots: Option<Snapshots<'_>>,
    progress: impl FnMut(&Progress),
) -> Result<ImpactRecord, ImpactError> {
    spec.validate()?;
    fn go<S: Space>(
        spec: &ImpactSpec,
        cache: &BedCache,
        par: Parallelism,
        snapshots: Option<Snapshots<'_>>,
        progress: impl FnMut(&Progress),
    ) -> Result<ImpactRecord, ImpactError> {
        let (bed, _) = bed_of::<S>(spec, cache, par, progress)?;
        let mut spec = spec.clone();
        spec.bed = bed.spec.clone();
        run_impact_with(&spec, &bed, par, snapshots)
    }
    if spec.bed.dimension == 2 {
        go::<Dim2>(spec, cache, parallelism, snapshots, progress)
    } else {
        go::<Dim3>(spec, cache, parallelism, snapshots, progress)
    }
}
