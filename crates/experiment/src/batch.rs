//! The one batch runner: scenes run (or read back from a [`RunStore`]) by a
//! pool of jobs, with a progress callback; a [`Shard`] takes every n-th
//! scene, so a batch array on a cluster fills one shared store.
//!
//! ```no_run
//! use experiment::{Batch, RunStore, Shard};
//! use experiment::study::{Scale, Study};
//!
//! let study = Study::read("studies/fig3a.toml".as_ref(), Scale::Full)?;
//! let store = RunStore::new("runs");
//! let batch = Batch::new(&store).with_jobs(2).with_shard(Shard::parse("1/4")?);
//! let scenes: Vec<_> = study.scenes().cloned().collect();
//! let outcomes = batch.run(&scenes, false, |p| eprintln!("{}/{} done", p.done, p.total));
//! # Ok::<(), experiment::Error>(())
//! ```

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use bed_prep::BedCache;
use dem_core::Parallelism;
use intruder::{ImpactError, ImpactSpec};

use crate::error::{Error, invalid};
use crate::store::{RunStore, RunSummary, Trace};

/// Shard `k` of `n`: the scenes whose index `i` has `i mod n = k − 1`.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which (1..=n).
    pub k: usize,
    /// Of how many.
    pub n: usize,
}

impl Default for Shard {
    fn default() -> Self {
        Self { k: 1, n: 1 }
    }
}

impl Shard {
    /// `"k/n"` with `1 <= k <= n`.
    pub fn parse(s: &str) -> Result<Self, Error> {
        let bad = || invalid("--shard", format!("{s:?}: must be k/n with 1 <= k <= n"));
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if k == 0 || n == 0 || k > n {
            return Err(bad());
        }
        Ok(Self { k, n })
    }

    /// Whether the scene at `index` is this shard's.
    pub fn owns(&self, index: usize) -> bool {
        index % self.n == self.k - 1
    }
}

/// How one scene ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Its numbers (`None` if it failed before any contact); for an
    /// unstable run, those of the part recorded.
    pub summary: Option<RunSummary>,
    /// Its `F(t)` (when traces are kept).
    pub trace: Option<Trace>,
    /// Why it failed, if it did.
    pub failure: Option<String>,
    /// Read back from the store rather than run now.
    pub reused: bool,
    /// Not this shard's and not in the store: not run.
    pub skipped: bool,
}

impl Outcome {
    /// The summary of a finished run (not of a failed one).
    pub fn finished(&self) -> Option<&RunSummary> {
        self.summary.as_ref().filter(|_| self.failure.is_none())
    }
}

/// What the progress callback sees after each run.
#[derive(Debug)]
pub struct Progress<'a> {
    /// Runs finished (run now) so far.
    pub done: usize,
    /// Runs to do now.
    pub total: usize,
    /// The scene just finished.
    pub scene: &'a ImpactSpec,
    /// How it ended.
    pub outcome: &'a Outcome,
    /// Its wall time (s).
    pub seconds: f64,
    /// Wall time since the batch started (s).
    pub elapsed: f64,
}

/// The batch runner (see the module docs).
#[derive(Clone)]
pub struct Batch<'a> {
    store: &'a RunStore,
    cache: BedCache,
    version: String,
    jobs: usize,
    threads: usize,
    shard: Shard,
    run_missing: bool,
    bed_progress: Option<&'a (dyn Fn(&bed_prep::Progress) + Sync)>,
}

impl<'a> Batch<'a> {
    /// A batch into `store` under this build's [`crate::CODE_VERSION`], one
    /// job on every core, beds from the default cache.
    pub fn new(store: &'a RunStore) -> Self {
        Self {
            store,
            cache: crate::bed_cache(),
            version: crate::CODE_VERSION.into(),
            jobs: 1,
            threads: Parallelism::default().threads(),
            shard: Shard::default(),
            run_missing: true,
            bed_progress: None,
        }
    }

    /// Called while a missing bed is made (settling steps).
    pub fn with_bed_progress(mut self, progress: &'a (dyn Fn(&bed_prep::Progress) + Sync)) -> Self {
        self.bed_progress = Some(progress);
        self
    }

    /// Runs at a time (≥ 1; the threads are shared among them).
    pub fn with_jobs(mut self, jobs: usize) -> Self {
        self.jobs = jobs.max(1);
        self
    }

    /// Threads in all (≥ 1).
    pub fn with_threads(mut self, threads: usize) -> Self {
        self.threads = threads.max(1);
        self
    }

    /// Only this shard's scenes are run.
    pub fn with_shard(mut self, shard: Shard) -> Self {
        self.shard = shard;
        self
    }

    /// `false`: nothing is run, only what the store holds is read back (the
    /// rest is skipped), e.g. to report a study while its runs go on.
    pub fn with_run_missing(mut self, run: bool) -> Self {
        self.run_missing = run;
        self
    }

    /// Beds from `cache`.
    pub fn with_cache(mut self, cache: BedCache) -> Self {
        self.cache = cache;
        self
    }

    /// Runs stored under `version` instead of this build's (to redraw from
    /// runs of an earlier engine; nothing missing is run under another
    /// version's name).
    pub fn with_version(mut self, version: impl Into<String>) -> Self {
        self.version = version.into();
        self
    }

    /// The code version runs are stored and looked up under.
    pub fn version(&self) -> &str {
        &self.version
    }

    /// Every scene's outcome, in order: read back from the store when
    /// finished there, else run now if it is this shard's (and the version
    /// is this build's), else skipped. `traces` keeps each run's `F(t)`
    /// (a stored run without its trace is run again).
    pub fn run(
        &self,
        scenes: &[ImpactSpec],
        traces: bool,
        progress: impl Fn(&Progress<'_>) + Sync,
    ) -> Vec<Outcome> {
        let mut out: Vec<Option<Outcome>> = scenes.iter().map(|s| self.stored(s, traces)).collect();
        let own = self.version == crate::CODE_VERSION;
        let todo: Vec<usize> = (0..scenes.len())
            .filter(|&i| out[i].is_none() && own && self.run_missing && self.shard.owns(i))
            .collect();
        // Each missing bed first, once, on every thread (jobs sharing a bed
        // would otherwise each make it). A bed that cannot be made fails
        // each of its runs with the reason, without being tried again: a
        // settling is deterministic, and a deep bed's takes hours.
        let mut beds: Vec<&ImpactSpec> = Vec::new();
        for &i in &todo {
            if !beds.iter().any(|b| b.bed == scenes[i].bed) {
                beds.push(&scenes[i]);
            }
        }
        let mut bed_failures: Vec<(&bed_prep::BedSpec, String)> = Vec::new();
        for scene in beds {
            if scene.bed.file.is_none() && self.cache.path(&scene.bed).exists() {
                continue;
            }
            let par = Parallelism::Threads(self.threads);
            let made = crate::run::prepare_bed(scene, &self.cache, par, |p| {
                if let Some(f) = self.bed_progress {
                    f(p)
                }
            });
            if let Err(e) = made {
                let runs = todo.iter().filter(|&&i| scenes[i].bed == scene.bed).count();
                bed_failures.push((
                    &scene.bed,
                    format!("its bed could not be made (tried once for its {runs} runs): {e}"),
                ));
            }
        }
        let bed_failure = |spec: &ImpactSpec| {
            bed_failures
                .iter()
                .find(|(b, _)| **b == spec.bed)
                .map(|(_, why)| why.clone())
        };
        let threads = (self.threads / self.jobs).max(1);
        let next = AtomicUsize::new(0);
        let done = AtomicUsize::new(0);
        let results = Mutex::new(Vec::new());
        let start = Instant::now();
        std::thread::scope(|scope| {
            for _ in 0..self.jobs.min(todo.len()) {
                scope.spawn(|| {
                    loop {
                        let k = next.fetch_add(1, Ordering::SeqCst);
                        let Some(&i) = todo.get(k) else { break };
                        let t = Instant::now();
                        // Another process on the same store (an unsharded
                        // call beside this one) may have made it since.
                        let outcome =
                            match (self.stored(&scenes[i], traces), bed_failure(&scenes[i])) {
                                (Some(o), _) => o,
                                (None, Some(why)) => Outcome {
                                    summary: None,
                                    trace: None,
                                    failure: Some(why),
                                    reused: false,
                                    skipped: false,
                                },
                                (None, None) => self.run_one(&scenes[i], None, traces, threads),
                            };
                        let p = Progress {
                            done: done.fetch_add(1, Ordering::SeqCst) + 1,
                            total: todo.len(),
                            scene: &scenes[i],
                            outcome: &outcome,
                            seconds: t.elapsed().as_secs_f64(),
                            elapsed: start.elapsed().as_secs_f64(),
                        };
                        progress(&p);
                        results.lock().expect("no job panics").push((i, outcome));
                    }
                });
            }
        });
        for (i, o) in results.into_inner().expect("no job panics") {
            out[i] = Some(o);
        }
        if !self.run_missing {
            // Read back only: a run that was made and failed (kept as
            // `<hash>.incomplete.json`) is reported as that failure.
            for (i, o) in out.iter_mut().enumerate() {
                if o.is_none() {
                    *o = self.stored_failure(&scenes[i]);
                }
            }
        }
        out.into_iter()
            .map(|o| {
                o.unwrap_or(Outcome {
                    summary: None,
                    trace: None,
                    failure: None,
                    reused: false,
                    skipped: true,
                })
            })
            .collect()
    }

    /// The stored outcome of `spec`, if finished (with its trace when
    /// traces are kept).
    fn stored(&self, spec: &ImpactSpec, traces: bool) -> Option<Outcome> {
        let summary = self.store.load(spec, &self.version)?;
        let trace = if traces {
            Some(self.store.load_trace(spec, &self.version)?)
        } else {
            None
        };
        Some(Outcome {
            summary: Some(summary),
            trace,
            failure: None,
            reused: true,
            skipped: false,
        })
    }

    /// The kept partial summary of a run of `spec` that failed, as its
    /// outcome (the failure is the summary's `incomplete` diagnostic).
    fn stored_failure(&self, spec: &ImpactSpec) -> Option<Outcome> {
        let path = self.store.incomplete_path(spec, &self.version);
        let s: RunSummary = serde_json::from_slice(&std::fs::read(path).ok()?).ok()?;
        (&s.scene == spec && s.code_version == self.version).then(|| Outcome {
            failure: Some(format!(
                "unstable: {}",
                s.incomplete.clone().unwrap_or_default()
            )),
            summary: Some(s),
            trace: None,
            reused: true,
            skipped: false,
        })
    }

    /// The finished run of `spec`: from the store, or run now on every
    /// thread (and kept); a failure is an error naming why.
    pub fn summary(&self, spec: &ImpactSpec) -> Result<RunSummary, Error> {
        self.summary_on(spec, None)
    }

    /// [`Batch::summary`] of `spec` run on the bed of `bed_scene` (see
    /// [`crate::run::run_scene_on`]).
    pub fn summary_on(
        &self,
        spec: &ImpactSpec,
        bed_scene: Option<&ImpactSpec>,
    ) -> Result<RunSummary, Error> {
        if let Some(s) = self.store.load(spec, &self.version) {
            return Ok(s);
        }
        if self.version != crate::CODE_VERSION {
            return Err(invalid(
                "code version",
                format!(
                    "the run is not stored under {} and cannot be run under that name",
                    self.version
                ),
            ));
        }
        let o = self.run_one(spec, bed_scene, false, self.threads);
        match (o.failure, o.summary) {
            (None, Some(s)) => Ok(s),
            (Some(f), _) => Err(Error::Run(f)),
            (None, None) => Err(Error::Run("no result".into())),
        }
    }

    /// Runs `spec` (on the bed of `bed_scene`, if given) and keeps what it
    /// gives (a failed run's partial summary under a name never read back
    /// as finished).
    fn run_one(
        &self,
        spec: &ImpactSpec,
        bed_scene: Option<&ImpactSpec>,
        traces: bool,
        threads: usize,
    ) -> Outcome {
        let par = Parallelism::Threads(threads);
        let mut outcome = Outcome {
            summary: None,
            trace: None,
            failure: None,
            reused: false,
            skipped: false,
        };
        let keep = |s: &RunSummary, failure: &mut Option<String>| {
            if let Err(e) = self.store.save(s) {
                failure.get_or_insert(format!("could not keep the run: {e}"));
            }
        };
        let result = match bed_scene {
            Some(b) => crate::run::run_scene_on(spec, b, &self.cache, par),
            None => crate::run::run_scene(spec, &self.cache, par, |_| {}),
        };
        match result {
            Ok(rec) => match RunSummary::of(&rec, &self.version) {
                Some(s) => {
                    if traces {
                        let trace = Trace::of(&rec);
                        if let Err(e) = self.store.save_trace(spec, &self.version, &trace) {
                            outcome.failure = Some(format!("could not keep the trace: {e}"));
                        }
                        outcome.trace = Some(trace);
                    }
                    keep(&s, &mut outcome.failure);
                    outcome.summary = Some(s);
                }
                None => outcome.failure = Some("the intruder never touched the bed".into()),
            },
            Err(ImpactError::Unstable {
                partial,
                diagnostic,
            }) => {
                outcome.failure = Some(format!("unstable: {diagnostic}"));
                if let Some(s) = RunSummary::of(&partial, &self.version) {
                    keep(&s, &mut None);
                    outcome.summary = Some(s);
                }
            }
            Err(e) => outcome.failure = Some(e.to_string()),
        }
        outcome
    }
}
