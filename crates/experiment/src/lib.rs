//! Studies as data: what turns scenes into results, in one library, so a
//! study is a file a user can write, run, shard and report.
//!
//! | stage | module |
//! |---|---|
//! | a scene file, laid over the embedded default | [`input`] |
//! | a study file: series × speeds × positions, fit rules, figures | [`study`] |
//! | one scene run on its bed (the only place a scene becomes a record) | [`run`] |
//! | finished runs kept by scene hash and code version | [`store`] |
//! | the one batch runner: jobs, shards, progress | [`batch`] |
//! | the results table, typed, CSV and JSON | [`table`] |
//! | the fits, by `scaling_fit::protocol` | [`fit`] |
//! | the exponent under alternative fit rules | [`sensitivity`] |
//! | how the exponent moves with D/d | [`trend`] |
//! | charts (SVG and PNG) and the report's text | [`chart`], [`report`] |
//! | the lab's camera: a tracked trajectory's velocity and force | [`camera`] |
//! | a study end to end: run, table, fits, figures, report | [`run_study`] |
//!
//! A user's study (see `studies/*.toml` in the repository for the paper's):
//!
//! ```no_run
//! use experiment::{RunStore, study::{Scale, Study}};
//!
//! let study = Study::read("my_study.toml".as_ref(), Scale::Full)?;
//! let store = RunStore::new("my-study/runs");
//! let done = experiment::run_study(&study, &store, &experiment::Options::default(), |p| {
//!     eprintln!("[{}/{}] F_max/unit = {:?}", p.done, p.total, p.outcome.summary.as_ref().map(|s| s.force));
//! })?;
//! experiment::write_study(&done, "my-study".as_ref())?;
//! # Ok::<(), experiment::Error>(())
//! ```
//!
//! The code version ([`CODE_VERSION`]) is a hash of the sources that make a
//! run's physics: runs of one version are reused by every tool, runs of
//! another are never mixed in.

pub mod allocator;
pub mod batch;
pub mod camera;
pub mod carry;
pub mod chart;
pub mod error;
pub mod fit;
pub mod input;
pub mod phases;
pub mod report;
pub mod run;
pub mod sensitivity;
pub mod store;
pub mod study;
pub mod table;
pub mod trend;
pub mod verdict;
mod whole;

pub use batch::{Batch, Outcome, Progress, Shard};
pub use error::Error;
pub use run::{
    as_is_warning, bed_of, prepare_bed, run_scene, run_scene_on, run_scene_with, scene_hash,
};
pub use store::{RunStore, RunSummary, Trace};
pub use whole::{Done, Options, draw_figures, run_study, run_study_with_beds, write_study};

/// The code version of the physics: the crate version and a hash of the
/// sources that can change a stored run's numbers (the engine crates, the
/// dimensionless groups, this crate's runner and run summary, and
/// `Cargo.lock`), computed when the crate is built.
pub const CODE_VERSION: &str = env!("GRANIMPACT_ENGINE");

/// How often a bed's preparation writes a checkpoint ([`bed_cache`]).
pub const CHECKPOINT_EVERY: std::time::Duration = std::time::Duration::from_secs(600);

/// The default bed cache ([`bed_prep::BedCache::default_location`]), whose
/// preparations write a checkpoint every [`CHECKPOINT_EVERY`], tagged with
/// [`CODE_VERSION`], and resume from one a stopped process left: a bed
/// that takes hours is made across several processes, bit for bit the bed
/// one process makes ([`bed_prep::resume`]).
pub fn bed_cache() -> bed_prep::BedCache {
    bed_prep::BedCache::default_location().with_checkpoints(CODE_VERSION, CHECKPOINT_EVERY)
}

/// A study's outcomes: per series, per scene, in the study's order.
pub type Results = Vec<Vec<Outcome>>;
