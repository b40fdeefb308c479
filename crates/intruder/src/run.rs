//! Running one impact.
//!
//! Stop rule (see [`crate::StopRule`]): after first contact the run ends at
//! the first of
//! - the end of the early stage ([`crate::early`]): *depth* (the intruder
//!   has sunk `stop.early_depth · D` below its first-contact height) or
//!   *relaxed* (the force averaged over two grain contact times has stayed
//!   below `relax_fraction` × its running maximum for `hold_factor` × the
//!   time to that maximum, once that maximum has reached `M g`); with
//!   `stop.after_early` the run goes on past a depth end, to record the
//!   later force;
//! - *stopped*: the intruder no longer moves down (`v ≥ 0`), once the
//!   averaged force has reached `M g`;
//! - *cap*: `cap_factor · min(D/v0, sqrt(D/g))` has passed since contact
//!   (also counted from launch if contact never happens).

use std::ops::ControlFlow;

use bed_prep::Bed;
use dem_core::{Dim2, Dim3, Engine, Parallelism, Space};

use crate::early::EarlyRule;
use crate::error::ImpactError;
use crate::extract::extract;
use crate::record::{ImpactRecord, StopReason};
use crate::sample::Sample;
use crate::scene::ImpactSpec;
use crate::setup::{Setup, setup};
use crate::stability::step_limit;
use crate::watch::{EnergyWatch, StopWatch};

/// Places the intruder of `spec` above `bed`, runs the impact and extracts
/// the peak. Deterministic whatever `parallelism`.
pub fn run_impact<S: Space>(
    spec: &ImpactSpec,
    bed: &Bed<S>,
    parallelism: Parallelism,
) -> Result<ImpactRecord, ImpactError> {
    run_impact_with(spec, bed, parallelism, None)
}

/// [`run_impact`] on a bed given by value: the run takes the bed's grains
/// and springs instead of copying them, so a single impact on a freshly
/// loaded bed holds one bed in memory instead of two. Bitwise the same
/// record as [`run_impact`].
pub fn run_impact_owned<S: Space>(
    spec: &ImpactSpec,
    mut bed: Bed<S>,
    parallelism: Parallelism,
) -> Result<ImpactRecord, ImpactError> {
    // Checked before the bed is taken apart (the check reads its grains).
    spec.validate()?;
    check_bed::<S>(spec, &bed)?;
    let owned = (
        std::mem::take(&mut bed.particles),
        std::mem::take(&mut bed.history),
    );
    visit(spec, &bed, Some(owned), parallelism, None)
}

/// Where and when to write VTK snapshots during a run.
#[derive(Copy, Clone, Debug)]
pub struct Snapshots<'a> {
    /// Times since launch (ascending); each snapshot is written at the first
    /// step at or after its time.
    pub times: &'a [f64],
    /// Folder for `snapshot_000.vtk`, `snapshot_001.vtk`, ….
    pub dir: &'a std::path::Path,
}

/// [`run_impact`], also writing VTK snapshots (particles with velocity,
/// force and per-grain stress; see `dem_core::snapshot`).
pub fn run_impact_with<S: Space>(
    spec: &ImpactSpec,
    bed: &Bed<S>,
    parallelism: Parallelism,
    snapshots: Option<Snapshots<'_>>,
) -> Result<ImpactRecord, ImpactError> {
    spec.validate()?;
    check_bed::<S>(spec, bed)?;
    visit(spec, bed, None, parallelism, snapshots)
}

/// The bed's grains and springs, lent to a run instead of copied.
type Owned<S> = Option<(dem_core::Particles<S>, dem_core::SavedHistory)>;

/// Runs the impact (checked scene and bed) on the concrete space, so that
/// the impact loop is compiled here once, not again in every crate that
/// calls [`run_impact`] (see [`dem_core::concrete`]); the engines of the
/// laws are compiled in bed-prep ([`bed_prep::engine::scene_engine`]).
fn visit<S: Space>(
    spec: &ImpactSpec,
    bed: &Bed<S>,
    owned: Owned<S>,
    parallelism: Parallelism,
    snapshots: Option<Snapshots<'_>>,
) -> Result<ImpactRecord, ImpactError> {
    use dem_core::concrete::cast;
    let any: &dyn std::any::Any = bed;
    let same = "the grains are of the bed's space";
    if let Some(bed) = any.downcast_ref() {
        let owned = cast(owned).unwrap_or_else(|_| unreachable!("{same}"));
        return visit_2d(spec, bed, owned, parallelism, snapshots);
    }
    if let Some(bed) = any.downcast_ref() {
        let owned = cast(owned).unwrap_or_else(|_| unreachable!("{same}"));
        return visit_3d(spec, bed, owned, parallelism, snapshots);
    }
    Err(crate::error::invalid(
        "bed.dimension",
        S::DIM,
        "a space of the engine (Dim2 or Dim3)",
    ))
}

// One non-generic function per space: being non-generic is what keeps the
// instances in this crate, so the two stay two plain functions.
#[inline(never)]
fn visit_2d(
    spec: &ImpactSpec,
    bed: &Bed<Dim2>,
    owned: Owned<Dim2>,
    parallelism: Parallelism,
    snapshots: Option<Snapshots<'_>>,
) -> Result<ImpactRecord, ImpactError> {
    visit_in(spec, bed, owned, parallelism, snapshots)
}

#[inline(never)]
fn visit_3d(
    spec: &ImpactSpec,
    bed: &Bed<Dim3>,
    owned: Owned<Dim3>,
    parallelism: Parallelism,
    snapshots: Option<Snapshots<'_>>,
) -> Result<ImpactRecord, ImpactError> {
    visit_in(spec, bed, owned, parallelism, snapshots)
}

/// Runs the impact under the scene's kind table: one law per kind pair, the
/// intruder's contacts under the intruder law (the grain law when the scene
/// gives none), whatever its size.
fn visit_in<S: Space>(
    spec: &ImpactSpec,
    bed: &Bed<S>,
    owned: Owned<S>,
    parallelism: Parallelism,
    snapshots: Option<Snapshots<'_>>,
) -> Result<ImpactRecord, ImpactError> {
    impact(spec, bed, owned, parallelism, snapshots)
}

/// The scene, the bed and the space must agree: the dimension, and the box
/// the intruder is placed in (the law may differ: one bed serves several
/// laws).
fn check_bed<S: Space>(spec: &ImpactSpec, bed: &Bed<S>) -> Result<(), ImpactError> {
    use crate::error::invalid;
    if spec.bed.dimension as usize != S::DIM {
        return Err(invalid(
            "bed.dimension",
            spec.bed.dimension,
            "the dimension of the space the impact runs in (run_impact::<Dim2> or ::<Dim3>)",
        ));
    }
    if bed.spec.dimension as usize != S::DIM {
        return Err(invalid(
            "bed.dimension",
            bed.spec.dimension,
            "the dimension of the bed given (its spec disagrees with its space)",
        ));
    }
    if spec.bed.horizontal()[..S::DIM - 1] != bed.spec.horizontal()[..S::DIM - 1]
        || spec.bed.sides != bed.spec.sides
    {
        return Err(invalid(
            "bed.width",
            spec.bed.width,
            "the box of the bed given (width, depth and sides as the bed was made)",
        ));
    }
    Ok(())
}

/// Where the intruder of `spec` starts above `bed`: at its lateral position,
/// as high as needed to clear every grain under it, plus `gap` mean grain
/// diameters.
pub fn launch_position<S: Space>(spec: &ImpactSpec, bed: &Bed<S>) -> S::Vector {
    crate::setup::launch_above(spec, &bed.particles, &bed.domain)
}

/// The intruder's sample now.
fn sample<S: Space>(s: &dyn Engine<S>, id: u32, mass: f64, g: f64) -> Sample {
    let up = S::DIM - 1;
    let p = s.particles();
    let i = p.index_of(id).expect("intruder present");
    let f = p.forces()[i];
    let lateral = [
        S::component(&f, 0),
        if S::DIM == 3 {
            S::component(&f, 1)
        } else {
            0.0
        },
    ];
    Sample {
        time: s.time(),
        force: S::component(&f, up),
        lateral_force: lateral,
        height: S::component(&p.positions()[i], up),
        velocity: S::component(&p.velocities()[i], up),
        acceleration: S::component(&f, up) / mass - g,
        contacts: s.contacts_of(i) as u32,
    }
}

/// What the step loop saw.
struct Seen {
    samples: Vec<Sample>,
    reason: StopReason,
    peak_overlap: f64,
    moving_steps: u64,
    energy_error: Option<dem_core::DemError>,
    snapshot_error: Option<dem_core::DemError>,
}

/// Steps `sim` until the stop watch ends the run, an instability stops it
/// or the engine's step budget runs out, recording every step.
fn step_loop<S: Space>(
    sim: &mut dyn Engine<S>,
    set: (u32, f64, u64),
    mut watch: StopWatch,
    snapshots: Option<Snapshots<'_>>,
) -> (Result<(), dem_core::DemError>, Seen) {
    let (id, mass, max_steps) = set;
    let g = -S::component(&sim.config().gravity, S::DIM - 1);
    let v0 = sim.particles().index_of(id).map_or(0.0, |i| {
        S::component(&sim.particles().velocities()[i], S::DIM - 1)
    });
    let energy = EnergyWatch {
        start: sim.total_energy(),
        input: 0.5 * mass * v0 * v0,
    };
    let mut seen = Seen {
        samples: Vec::new(),
        reason: StopReason::Cap,
        peak_overlap: 0.0,
        moving_steps: 0,
        energy_error: None,
        snapshot_error: None,
    };
    let mut next_snapshot = 0usize;
    let run = sim.run_observed(max_steps, &mut |s| {
        if let Some(snap) = snapshots
            && let Some(&when) = snap.times.get(next_snapshot)
            && s.time() >= when
        {
            let path = snap.dir.join(format!("snapshot_{next_snapshot:03}.vtk"));
            let title = format!("granimpact impact t = {:e}", s.time());
            if let Err(e) = s.write_vtk(&path, &title) {
                seen.snapshot_error = Some(e);
                return ControlFlow::Break(());
            }
            next_snapshot += 1;
        }
        // An O(N) sum every 100 steps: well under 1 % of the run.
        if s.step_count().is_multiple_of(100) {
            let excess = energy.excess(s.total_energy());
            if EnergyWatch::runaway(excess) {
                seen.energy_error = Some(dem_core::DemError::Unstable {
                    step: s.step_count(),
                    time: s.time(),
                    quantity: "total energy above its start, / the intruder's input kinetic energy",
                    value: excess,
                    limit: crate::watch::ENERGY_LIMIT,
                    ids: vec![id],
                });
                return ControlFlow::Break(());
            }
        }
        seen.peak_overlap = seen.peak_overlap.max(s.max_overlap_ratio());
        seen.moving_steps += s.moving_count() as u64;
        let x = sample(s, id, mass, g);
        seen.samples.push(x);
        match watch.push(&x) {
            Some(reason) => {
                seen.reason = reason;
                ControlFlow::Break(())
            }
            None => ControlFlow::Continue(()),
        }
    });
    (run.map(|_| ()), seen)
}

/// An instability with the step beyond the stability bound of the contacts
/// at that moment is named as such (see `crate::stability`).
fn name_step_limit<S: Space>(
    e: dem_core::DemError,
    sim: &dyn Engine<S>,
    spec: &ImpactSpec,
    dt: f64,
) -> dem_core::DemError {
    let intruder_law = spec.intruder.law.as_ref().unwrap_or(&spec.bed.law);
    match (&e, step_limit(sim, &spec.bed.law, intruder_law)) {
        (dem_core::DemError::Unstable { step, time, .. }, Some(l)) if dt > l.limit() => {
            dem_core::DemError::Unstable {
                step: *step,
                time: *time,
                quantity: "time step too large for the stiffest contacts (limit ≈ min(sqrt(2 m/Σk), m/Ση) over the bodies, Gershgorin): dt",
                value: dt,
                limit: l.limit(),
                ids: vec![l.id],
            }
        }
        _ => e,
    }
}

fn impact<S: Space>(
    spec: &ImpactSpec,
    bed: &Bed<S>,
    owned: Owned<S>,
    parallelism: Parallelism,
    snapshots: Option<Snapshots<'_>>,
) -> Result<ImpactRecord, ImpactError> {
    let started = std::time::Instant::now();
    let Setup {
        mut sim,
        id,
        mass,
        contact_time: t_c,
        dt,
        d_mean,
    } = setup(spec, bed, owned, parallelism)?;
    let (d, v0, g) = (
        spec.intruder.diameter,
        spec.intruder.speed,
        spec.bed.gravity,
    );
    let cap = spec.stop.cap_factor * (d / v0).min((d / g).sqrt());
    let expected_contact = (spec.intruder.gap * d_mean + d_mean) / v0;
    let max_steps = ((cap + expected_contact + cap) / dt).ceil() as u64 + 10;
    let early_rule = EarlyRule {
        depth: spec.stop.early_depth * d,
        relax_fraction: spec.stop.relax_fraction,
        hold_factor: spec.stop.hold_factor,
        window: ((2.0 * t_c / dt).round() as usize).max(1),
        weight: mass * g,
    };
    let watch = StopWatch::new(spec.stop.clone(), early_rule, cap, expected_contact);
    let (run, seen) = step_loop(sim.as_mut(), (id, mass, max_steps), watch, snapshots);
    let failure = match run {
        Err(e @ dem_core::DemError::Unstable { .. }) => Some(e),
        Err(e) => return Err(e.into()),
        Ok(()) => seen.energy_error,
    };
    let failure = failure.map(|e| name_step_limit(e, sim.as_ref(), spec, dt));
    if let Some(e) = seen.snapshot_error {
        return Err(e.into());
    }
    let peak = extract(&seen.samples, dt, 2.0 * t_c, early_rule);
    let record = ImpactRecord {
        spec: spec.clone(),
        dt,
        vb: spec.vb(),
        mass,
        weight: mass * g,
        contact_time: t_c,
        stop: seen.reason,
        samples: seen.samples,
        peak,
        engine: sim.stats(),
        bodies: sim.particles().len(),
        max_overlap: seen.peak_overlap,
        moving_steps: spec.active_region.map(|_| seen.moving_steps),
        incomplete: None,
        wall_seconds: started.elapsed().as_secs_f64(),
    };
    match failure {
        None => Ok(record),
        Some(diagnostic) => Err(ImpactError::Unstable {
            partial: Box::new(ImpactRecord {
                stop: StopReason::Unstable,
                incomplete: Some(diagnostic.to_string()),
                ..record
            }),
            diagnostic,
        }),
    }
}
