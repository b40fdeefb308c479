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

use bed_prep::{Bed, contact_time};
use contact_laws::{ContactLaw, LawVisitor};
use dem_core::{Config, Parallelism, Simulation, Space};
use serde::{Deserialize, Serialize};

use crate::early::{EarlyEnd, EarlyRule, EarlyStage};
use crate::error::ImpactError;
use crate::extract::{Extraction, extract};
use crate::sample::Sample;
use crate::scene::ImpactSpec;
use crate::stability::step_limit;

/// Why a run ended.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The force relaxed well below its peak for long enough.
    Relaxed,
    /// The intruder sank `stop.early_depth · D` past first contact: the
    /// early stage is over.
    Depth,
    /// The intruder stopped sinking.
    Stopped,
    /// The time cap was reached.
    Cap,
    /// The step cap (`stop.max_steps`) was reached.
    Steps,
    /// The run went unstable (see [`ImpactRecord::incomplete`]).
    Unstable,
}

impl StopReason {
    /// Its one spelling, on screen, in JSON and in CSV.
    pub fn name(self) -> &'static str {
        match self {
            StopReason::Relaxed => "relaxed",
            StopReason::Depth => "depth",
            StopReason::Stopped => "stopped",
            StopReason::Cap => "cap",
            StopReason::Steps => "steps",
            StopReason::Unstable => "unstable",
        }
    }
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The result of one impact.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImpactRecord {
    /// The scene.
    pub spec: ImpactSpec,
    /// Time step used.
    pub dt: f64,
    /// `v_b`.
    pub vb: f64,
    /// Intruder mass `M`.
    pub mass: f64,
    /// `M g`.
    pub weight: f64,
    /// Grain–grain contact time at `v0` (sets `dt` and the smoothing window).
    pub contact_time: f64,
    /// Why the run ended.
    pub stop: StopReason,
    /// Every step.
    pub samples: Vec<Sample>,
    /// The extracted peak (`None` if the intruder never touched a grain).
    pub peak: Option<Extraction>,
    /// Engine counters at the end (steps, rebuilds, time per phase); not
    /// stored in files.
    #[serde(skip)]
    pub engine: dem_core::Stats,
    /// Wall-clock seconds of the run, from placing the intruder to the
    /// stop (the bed's making or loading excluded); not stored in files.
    #[serde(skip)]
    pub wall_seconds: f64,
    /// Number of bodies simulated (grains + intruder).
    #[serde(default)]
    pub bodies: usize,
    /// Largest overlap / smaller diameter of any pair during the run (the
    /// stability limit `max_overlap` stops a run above it).
    #[serde(default)]
    pub max_overlap: f64,
    /// With the active region on: the moving bodies summed over the steps
    /// (the particle-steps integrated; the full run's are `bodies × steps`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moving_steps: Option<u64>,
    /// `Some(diagnostic)` if the run stopped on an instability: the samples
    /// are those before it, and the peak (if any) is only that of the part
    /// recorded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub incomplete: Option<String>,
}

impl ImpactRecord {
    /// Momentum check: `M (v_end − v_0) − ∫ (F − M g) dt` (trapezoid rule,
    /// which is what velocity Verlet integrates), relative to `M v0`.
    pub fn momentum_residual(&self) -> f64 {
        let s = &self.samples;
        let v0 = -self.spec.intruder.speed;
        let mut impulse = 0.0;
        // At launch the intruder touches nothing: F(0) = 0.
        let mut prev = (0.0, 0.0);
        for x in s {
            impulse += 0.5 * (prev.1 + x.force - 2.0 * self.weight) * (x.time - prev.0);
            prev = (x.time, x.force);
        }
        let dv = s.last().map_or(0.0, |x| x.velocity) - v0;
        (self.mass * dv - impulse) / (self.mass * self.spec.intruder.speed)
    }
}

/// Largest allowed rise of the total energy above its start, in units of
/// the intruder's input kinetic energy (see the energy watch in `impact`).
const ENERGY_LIMIT: f64 = 0.1;

/// Rise of the total energy above its start, per unit input energy.
fn energy_excess(now: f64, start: f64, input: f64) -> f64 {
    (now - start) / input
}

/// Whether an energy rise (or a non-finite energy) marks a run unstable.
fn energy_runaway(excess: f64) -> bool {
    !excess.is_finite() || excess > ENERGY_LIMIT
}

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

/// Runs the impact under the scene's kind table (checked scene and bed;
/// `owned`: the bed's grains and springs, lent instead of copied).
fn visit<S: Space>(
    spec: &ImpactSpec,
    bed: &Bed<S>,
    owned: Option<(dem_core::Particles<S>, dem_core::SavedHistory)>,
    parallelism: Parallelism,
    snapshots: Option<Snapshots<'_>>,
) -> Result<ImpactRecord, ImpactError> {
    let runner = Runner {
        spec,
        bed,
        owned,
        parallelism,
        snapshots,
    };
    // One law per kind pair: the intruder's contacts take the intruder law
    // (the grain law when the scene gives none), whatever its size.
    let intruder_law = spec.intruder.law.as_ref().unwrap_or(&spec.bed.law);
    spec.bed.law.visit_table::<S, _>(intruder_law, runner)?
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

struct Runner<'a, S: Space> {
    spec: &'a ImpactSpec,
    bed: &'a Bed<S>,
    owned: Option<(dem_core::Particles<S>, dem_core::SavedHistory)>,
    parallelism: Parallelism,
    snapshots: Option<Snapshots<'a>>,
}

impl<S: Space> LawVisitor<S> for Runner<'_, S> {
    type Output = Result<ImpactRecord, ImpactError>;
    fn visit<L: ContactLaw<S> + Copy + core::fmt::Debug + 'static>(self, law: L) -> Self::Output {
        impact::<S, L>(
            self.spec,
            self.bed,
            self.owned,
            law,
            self.parallelism,
            self.snapshots,
        )
    }
}

/// Where the intruder of `spec` starts above `bed`: at its lateral position,
/// as high as needed to clear every grain under it, plus `gap` mean grain
/// diameters.
pub fn launch_position<S: Space>(spec: &ImpactSpec, bed: &Bed<S>) -> S::Vector {
    launch_above(spec, &bed.particles, &bed.domain)
}

fn launch_above<S: Space>(
    spec: &ImpactSpec,
    particles: &dem_core::Particles<S>,
    domain: &dem_core::Domain<S>,
) -> S::Vector {
    let up = S::DIM - 1;
    let n = particles.len();
    let d_mean = 2.0 * particles.radii().iter().sum::<f64>() / n.max(1) as f64;
    let big_r = 0.5 * spec.intruder.diameter;
    let h = spec.bed.horizontal();
    let centre = S::from_fn(|k| {
        if k < up {
            spec.intruder.lateral_fraction(k) * h[k]
        } else {
            0.0
        }
    });
    // Highest point the intruder can sit at without touching: for every grain
    // within reach horizontally, the centre must clear it by R + r.
    let mut z = big_r;
    for i in 0..n {
        let mut sep = domain.separation(&particles.positions()[i], &centre);
        S::set_component(&mut sep, up, 0.0);
        let rho2 = S::norm_squared(&sep);
        let reach = big_r + particles.radii()[i];
        if rho2 < reach * reach {
            let zi = S::component(&particles.positions()[i], up);
            z = z.max(zi + (reach * reach - rho2).sqrt());
        }
    }
    z += spec.intruder.gap * d_mean;
    S::from_fn(|k| if k == up { z } else { S::component(&centre, k) })
}

fn impact<S: Space, L: ContactLaw<S>>(
    spec: &ImpactSpec,
    bed: &Bed<S>,
    owned: Option<(dem_core::Particles<S>, dem_core::SavedHistory)>,
    law: L,
    parallelism: Parallelism,
    snapshots: Option<Snapshots<'_>>,
) -> Result<ImpactRecord, ImpactError> {
    let started = std::time::Instant::now();
    let up = S::DIM - 1;
    // A bed given by value lends its grains and springs to the run instead
    // of a copy of them (one bed's memory less at the peak).
    let (mut particles, mut saved) = match owned {
        Some((p, h)) => (p, Some(h)),
        None => (bed.particles.clone(), None),
    };
    let n = particles.len();
    let radii = particles.radii();
    let d_mean = 2.0 * radii.iter().sum::<f64>() / n as f64;
    let d_min = 2.0 * radii.iter().copied().fold(f64::INFINITY, f64::min);
    let m_min = particles
        .masses()
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let big_r = 0.5 * spec.intruder.diameter;
    let x0 = launch_above(spec, &particles, &bed.domain);
    let mass = spec.intruder_mass();
    let v0 = spec.intruder.speed;
    // One more body without doubling the bed's exactly sized arrays.
    particles.reserve_exact(1);
    let id = particles.push_kind(
        x0,
        S::from_fn(|k| if k == up { -v0 } else { 0.0 }),
        big_r,
        mass,
        contact_laws::Kind::INTRUDER,
    )?;

    let g = spec.bed.gravity;
    let mut t_c = contact_time::<S>(&spec.bed.law, d_min, m_min, v0);
    if let Some(large) = &spec.intruder.law {
        // A grain on the intruder: pair diameter ≈ 2 d (D ≫ d), effective
        // mass ≈ m (M ≫ m); `contact_time` takes the pair's diameter and
        // twice its effective mass. A stiffer intruder law shortens t_c.
        let d_pair = contact_laws::pair_diameter(0.5 * d_min, big_r);
        t_c = t_c.min(contact_time::<S>(
            large,
            d_pair,
            2.0 * m_min * mass / (m_min + mass),
            v0,
        ));
    }
    let dt = spec.dt_fraction * t_c;
    let mut cfg = Config::<S>::new(dt)
        .with_gravity(S::from_fn(|k| if k == up { -g } else { 0.0 }))
        .with_skin(spec.skin * d_min)
        .with_parallelism(parallelism);
    cfg.max_overlap_ratio = spec.max_overlap;
    // The bed starts with its settled springs (a frictional packing without
    // them is out of force balance: `contact_laws::history`). A bed saved
    // under a law with another history layout (e.g. a frictionless bed
    // under a frictional scene) has none that applies: it starts from zero.
    let empty = dem_core::SavedHistory::default();
    let bed_history = saved.as_ref().unwrap_or(&bed.history);
    let history = if bed_history.len == <L::History as contact_laws::HistoryValues>::LEN {
        bed_history
    } else {
        &empty
    };
    let mut sim = Simulation::with_history(particles, law, bed.domain.clone(), cfg, history)?;
    // The springs now live in the neighbour list.
    saved.take();
    if let Some(eps) = spec.active_region {
        // Moving from the start: the intruder and the grains within two
        // grain diameters of its surface at launch (its first contacts,
        // which a wake would otherwise reach only after the impact).
        let reach = big_r + 2.0 * d_mean + spec.intruder.gap * d_mean;
        let p = sim.particles();
        let moving: Vec<u32> = p
            .positions()
            .iter()
            .zip(p.ids())
            .filter(|(x, _)| S::norm_squared(&(**x - x0)) < reach * reach)
            .map(|(_, &k)| k)
            .collect();
        let tolerance = eps * mean_contact_force(&sim);
        sim.set_active_region(dem_core::ActiveRegion::new(tolerance)?, &moving)?;
    }
    let mut moving_steps = 0u64;
    let d = spec.intruder.diameter;
    let cap = spec.stop.cap_factor * (d / v0).min((d / g).sqrt());
    let expected_contact = (spec.intruder.gap * d_mean + d_mean) / v0;
    let rule = spec.stop.clone();
    let weight = mass * g;
    let mut samples = Vec::new();
    let mut reason = StopReason::Cap;
    let sample = |s: &Simulation<S, L>| {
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
    };
    let max_steps = ((cap + expected_contact + cap) / dt).ceil() as u64 + 10;
    let window = ((2.0 * t_c / dt).round() as usize).max(1);
    let early_rule = EarlyRule {
        depth: rule.early_depth * d,
        relax_fraction: rule.relax_fraction,
        hold_factor: rule.hold_factor,
        window,
        weight,
    };
    let mut early = EarlyStage::new(early_rule);
    // The relaxation rule alone, from the start: what ends a run that goes
    // on past a depth end (`after_early`).
    let mut late = EarlyStage::new(EarlyRule {
        depth: f64::INFINITY,
        ..early_rule
    });
    // Energy watch: with dissipative contacts and conservative gravity the
    // total energy can only fall; velocity Verlet's bounded error at these
    // steps is ~1e-4 of the contact energy (see dem-core's energy tests),
    // so an excess of 10 % of the intruder's input kinetic energy is an
    // instability, not integration error. Checked every 100 steps (an O(N)
    // sum, well under 1 % of the run).
    let energy_start = sim.total_energy();
    let energy_input = 0.5 * mass * v0 * v0;
    let mut energy_error = None;
    let mut next_snapshot = 0usize;
    let mut peak_overlap = 0.0f64;
    let mut snapshot_error = None;
    let run = sim.run(max_steps, |s| {
        if let Some(snap) = snapshots
            && let Some(&when) = snap.times.get(next_snapshot)
            && s.time() >= when
        {
            let path = snap.dir.join(format!("snapshot_{next_snapshot:03}.vtk"));
            let title = format!("granimpact impact t = {:e}", s.time());
            if let Err(e) = dem_core::snapshot::write_vtk(s, &path, &title) {
                snapshot_error = Some(e);
                return ControlFlow::Break(());
            }
            next_snapshot += 1;
        }
        if s.step_count().is_multiple_of(100) {
            let excess = energy_excess(s.total_energy(), energy_start, energy_input);
            if energy_runaway(excess) {
                energy_error = Some(dem_core::DemError::Unstable {
                    step: s.step_count(),
                    time: s.time(),
                    quantity: "total energy above its start, / the intruder's input kinetic energy",
                    value: excess,
                    limit: ENERGY_LIMIT,
                    ids: vec![id],
                });
                return ControlFlow::Break(());
            }
        }
        peak_overlap = peak_overlap.max(s.max_overlap_ratio());
        moving_steps += s.moving_count() as u64;
        let x = sample(s);
        samples.push(x);
        let t = x.time;
        let ended = early.push(&x);
        let late_end = late.push(&x);
        let Some(start) = early.t0() else {
            if rule.max_steps.is_some_and(|m| samples.len() as u64 >= m) {
                reason = StopReason::Steps;
                return ControlFlow::Break(());
            }
            return if t > cap + 10.0 * expected_contact {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            };
        };
        match ended {
            Some(EarlyEnd::Relaxed) => {
                reason = StopReason::Relaxed;
                return ControlFlow::Break(());
            }
            Some(EarlyEnd::Depth) if !rule.after_early => {
                reason = StopReason::Depth;
                return ControlFlow::Break(());
            }
            _ => {}
        }
        // Past a depth end (`after_early`), a relaxation still ends the run.
        if late_end == Some(EarlyEnd::Relaxed) {
            reason = StopReason::Relaxed;
            return ControlFlow::Break(());
        }
        // The bed must have held the intruder's weight at least once before
        // a stop can end the run: a slow intruder first brushes a grain or
        // two, and its real peak (≈ M g, the plateau) comes later, once
        // gravity has pushed it into the bed.
        if early.engaged() && x.velocity >= 0.0 {
            reason = StopReason::Stopped;
            return ControlFlow::Break(());
        }
        if t - start > cap {
            reason = StopReason::Cap;
            return ControlFlow::Break(());
        }
        if rule.max_steps.is_some_and(|m| samples.len() as u64 >= m) {
            reason = StopReason::Steps;
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    });
    let failure = match run {
        Err(e @ dem_core::DemError::Unstable { .. }) => Some(e),
        Err(e) => return Err(e.into()),
        Ok(_) => energy_error,
    };
    // An instability with the step beyond the stability bound of the
    // contacts at that moment is named as such (see `crate::stability`).
    let failure = failure.map(|e| {
        let intruder_law = spec.intruder.law.as_ref().unwrap_or(&spec.bed.law);
        match (&e, step_limit(&sim, &spec.bed.law, intruder_law)) {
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
    });
    if let Some(e) = snapshot_error {
        return Err(e.into());
    }
    let peak = extract(&samples, dt, 2.0 * t_c, early_rule);
    let record = ImpactRecord {
        spec: spec.clone(),
        dt,
        vb: spec.vb(),
        mass,
        weight: mass * g,
        contact_time: t_c,
        stop: reason,
        samples,
        peak,
        engine: sim.stats(),
        bodies: sim.particles().len(),
        max_overlap: peak_overlap,
        moving_steps: spec.active_region.map(|_| moving_steps),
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

/// The mean normal contact force over the bed's contacts (the active
/// region's force scale); 0 with no contacts.
fn mean_contact_force<S: Space, L: ContactLaw<S>>(sim: &Simulation<S, L>) -> f64 {
    let contacts = sim.contacts();
    let total: f64 = contacts
        .iter()
        .map(|c| S::dot(&c.force, &c.normal).abs())
        .sum();
    total / contacts.len().max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_energy_watch_trips_on_a_rise_or_a_non_finite_energy() {
        // Energy falling (dissipation) or rising by integration error: fine.
        assert!(!energy_runaway(energy_excess(90.0, 100.0, 10.0)));
        assert!(!energy_runaway(energy_excess(100.5, 100.0, 10.0)));
        // A rise of 20 % of the input, NaN or ∞: unstable.
        assert!(energy_runaway(energy_excess(102.0, 100.0, 10.0)));
        assert!(energy_runaway(energy_excess(f64::NAN, 100.0, 10.0)));
        assert!(energy_runaway(energy_excess(f64::INFINITY, 100.0, 10.0)));
    }
}

/// The impact entry points instantiated here, once, for both spaces. With
/// shared generics (rustc's default at opt-level ≤ 1, as in this
/// workspace's dev and test profiles) every test binary and tool reuses
/// this code instead of compiling the engine again for each of the laws a
/// [`contact_laws::LawSpec`] can select.
///
/// Only in builds with debug assertions (dev and test profiles): release
/// builds share no generics, so each binary compiles its own copy anyway.
#[doc(hidden)]
#[cfg(debug_assertions)]
pub mod instances {
    use super::*;
    use dem_core::{Dim2, Dim3};

    type Entry<S> = fn(
        &ImpactSpec,
        &Bed<S>,
        Parallelism,
        Option<Snapshots<'_>>,
    ) -> Result<ImpactRecord, ImpactError>;

    /// `run_impact_with::<Dim2>`.
    pub static RUN_2D: Entry<Dim2> = run_impact_with::<Dim2>;
    /// `run_impact_with::<Dim3>`.
    pub static RUN_3D: Entry<Dim3> = run_impact_with::<Dim3>;
}
