//! One scene, as data, run in its own dimension on its bed.
//!
//! [`run_scene`] dispatches on `bed.dimension`, takes the bed from the cache
//! (made there once) or from a LAMMPS data file, checks the scene against
//! it, and runs the impact ([`intruder::run_impact_with`]). It is the only
//! place a scene turns into a record, so the CLI, the batch runner and the
//! xtask tools all run a scene the same way, and this file is part of the
//! code version ([`crate::CODE_VERSION`]).

use bed_prep::{Bed, BedCache, BedError, BedMetrics, BedSpec, Origin, Progress};
use dem_core::{Dim2, Dim3, Parallelism, Space};
use intruder::{ImpactError, ImpactRecord, ImpactSpec, Snapshots, run_impact_with};

/// 16 hex digits of FNV-1a-64 over the scene's JSON encoding: the key of a
/// run in a [`crate::RunStore`].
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

/// Makes (or finds) the bed of `spec` in `cache`, in its own dimension,
/// without running anything: how it was had, and its metrics.
pub fn prepare_bed(
    spec: &ImpactSpec,
    cache: &BedCache,
    parallelism: Parallelism,
    progress: impl FnMut(&Progress),
) -> Result<(Origin, BedMetrics), BedError> {
    if spec.bed.dimension == 2 {
        bed_of::<Dim2>(spec, cache, parallelism, progress).map(|(b, o)| (o, b.metrics))
    } else {
        bed_of::<Dim3>(spec, cache, parallelism, progress).map(|(b, o)| (o, b.metrics))
    }
}

/// The warning a bed taken as it is (`[bed] check = "as-is"`) runs with:
/// its static numbers against the protocol's limits. `None` for any other
/// bed.
pub fn as_is_warning(bed: &BedSpec, m: &BedMetrics) -> Option<String> {
    if bed.check.is_static() {
        return None;
    }
    let p = &bed.protocol;
    let static_now = m.kinetic_per_grain < p.kinetic_threshold
        && m.max_speed < p.rattler_speed_threshold
        && m.force_residual < p.force_threshold;
    Some(format!(
        "the bed from {} is taken as it is (`check = \"as-is\"`: positions and velocities as in the file, no relax): kinetic energy {:.2e} m g d per grain (static limit {:.0e}), max speed {:.2e} sqrt(g d) ({:.0e}), force residual {:.2e} ({:.0e}); {}",
        bed.file.as_deref().unwrap_or("?"),
        m.kinetic_per_grain,
        p.kinetic_threshold,
        m.max_speed,
        p.rattler_speed_threshold,
        m.force_residual,
        p.force_threshold,
        if static_now {
            "static by the protocol's criterion"
        } else {
            "not static by the protocol's criterion: the impact starts from a moving bed"
        }
    ))
}

/// Runs `spec` in its own dimension, on its bed (see [`bed_of`]). A file
/// bed's spec (its count, box and checksum) replaces the scene's, so the
/// record names the exact bed.
///
/// ```no_run
/// use bed_prep::BedCache;
/// use dem_core::Parallelism;
/// use intruder::ImpactSpec;
///
/// let spec = ImpactSpec::paper_fig3a(10_000, 0.1);
/// let rec = experiment::run_scene(&spec, &BedCache::default_location(), Parallelism::Threads(2), |_| {})?;
/// println!("F_max = {:?}", rec.peak.map(|p| p.f_max_raw));
/// # Ok::<(), intruder::ImpactError>(())
/// ```
pub fn run_scene(
    spec: &ImpactSpec,
    cache: &BedCache,
    parallelism: Parallelism,
    progress: impl FnMut(&Progress),
) -> Result<ImpactRecord, ImpactError> {
    run_scene_with(spec, cache, parallelism, None, progress)
}

/// `spec` run on the bed of another scene, `bed_scene` (the same box and
/// dimension): a law change for the impact only, the bed settled under its
/// own law.
pub fn run_scene_on(
    spec: &ImpactSpec,
    bed_scene: &ImpactSpec,
    cache: &BedCache,
    parallelism: Parallelism,
) -> Result<ImpactRecord, ImpactError> {
    spec.validate()?;
    fn go<S: Space>(
        spec: &ImpactSpec,
        bed_scene: &ImpactSpec,
        cache: &BedCache,
        par: Parallelism,
    ) -> Result<ImpactRecord, ImpactError> {
        let (bed, _) = bed_of::<S>(bed_scene, cache, par, |_| {})?;
        run_impact_with(spec, &bed, par, None)
    }
    if spec.bed.dimension == 2 {
        go::<Dim2>(spec, bed_scene, cache, parallelism)
    } else {
        go::<Dim3>(spec, bed_scene, cache, parallelism)
    }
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
