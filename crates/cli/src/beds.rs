//! What the CLI says about beds: where a run's bed comes from, the settling
//! progress (bounded, with the elapsed time), and a "bed ready" line.

use std::sync::Mutex;
use std::time::Instant;

use bed_prep::{BedCache, BedMetrics, Origin, Phase, Progress};
use dem_core::{Dim2, Dim3, Parallelism};
use intruder::ImpactSpec;

/// A phase's name on screen.
fn phase_name(p: Phase) -> &'static str {
    match p {
        Phase::Fall => "fall",
        Phase::Damp => "damp",
        Phase::Ramp => "gravity ramp",
        Phase::Release => "drag release",
        Phase::Verify => "verify",
    }
}

/// Prints settling progress at most every few seconds.
pub struct Settling {
    started: Instant,
    last: Mutex<Option<Instant>>,
    /// The protocol's step limit.
    limit: u64,
    /// The static criterion's kinetic-energy bound (m g d per grain).
    kinetic_limit: f64,
}

impl Settling {
    /// A printer for the bed of `scene`.
    pub fn new(scene: &ImpactSpec) -> Self {
        Self {
            started: Instant::now(),
            last: Mutex::new(None),
            limit: scene.bed.protocol.max_steps,
            kinetic_limit: scene.bed.protocol.kinetic_threshold,
        }
    }

    /// One progress report (printed if 5 s have passed since the last).
    pub fn report(&self, p: &Progress) {
        let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        if last.is_some_and(|t| t.elapsed().as_secs_f64() < 5.0) {
            return;
        }
        *last = Some(Instant::now());
        let elapsed = self.started.elapsed().as_secs_f64();
        // A resumed preparation's rate counts the steps made here.
        let here = p.step.saturating_sub(p.resumed_from.unwrap_or(0));
        let rate = here.max(1) as f64 / elapsed.max(1e-9);
        let resumed = match p.resumed_from {
            Some(at) => format!(", resumed from its checkpoint at step {at}"),
            None => String::new(),
        };
        eprintln!(
            "  settling, {} phase: step {}{resumed} of at most {} ({elapsed:.0} s; at this rate the limit is {:.0} s away); kinetic energy {:.2e} m g d per grain, static below {:.0e}",
            phase_name(p.phase),
            p.step,
            self.limit,
            (self.limit.saturating_sub(p.step)) as f64 / rate,
            p.kinetic,
            self.kinetic_limit,
        );
    }
}

/// Says, before a run, that its bed will be read from a file, made, or
/// remade (a cached one is read silently).
pub fn announce(scene: &ImpactSpec) {
    let spec = &scene.bed;
    let cache = BedCache::default_location();
    if let Some(file) = &spec.file {
        eprintln!("reading the bed from {file}…");
        return;
    }
    let path = cache.path(spec);
    let get = if spec.dimension == 2 {
        cache.get::<Dim2>(spec).map(|_| ())
    } else {
        cache.get::<Dim3>(spec).map(|_| ())
    };
    if !path.exists() {
        eprintln!(
            "making the bed ({} grains; cached at {} for next time)…",
            spec.grains,
            path.display()
        );
    } else if let Err(bed_prep::BedError::File { reason, .. }) = get {
        eprintln!(
            "the cached bed {} cannot be used ({reason}): moving it aside to {}.bad and making the bed again…",
            path.display(),
            path.display()
        );
    }
}

/// The "bed ready" line of a bed just made, relaxed or read.
pub fn ready(origin: Origin, m: &BedMetrics, seconds: f64) -> Option<String> {
    if origin.cached() {
        return None;
    }
    Some(format!(
        "bed ready in {seconds:.1} s ({} settling steps): packing fraction {:.4}, coordination {:.3}, kinetic energy {:.2e} m g d per grain",
        m.steps, m.packing_fraction, m.coordination, m.kinetic_per_grain
    ))
}

/// Makes (or finds) the bed of `scene` with progress, and says when it is
/// ready; a file bed taken as it is gets its warning.
pub fn prepare(scene: &ImpactSpec, par: Parallelism) -> Result<(), String> {
    announce(scene);
    let settling = Settling::new(scene);
    let start = Instant::now();
    let cache = experiment::bed_cache();
    let (origin, metrics) = experiment::prepare_bed(scene, &cache, par, |p| settling.report(p))
        .map_err(|e| match &scene.bed.file {
            Some(f) => format!("{e} (the bed of the scene's `bed.file` = {f:?})"),
            None => e.to_string(),
        })?;
    if let Some(line) = ready(origin, &metrics, start.elapsed().as_secs_f64()) {
        eprintln!("{line}");
    }
    if let Some(w) = experiment::as_is_warning(&scene.bed, &metrics) {
        eprintln!("granimpact: warning: {w}");
    }
    Ok(())
}
