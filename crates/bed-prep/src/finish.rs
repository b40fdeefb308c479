//! The settling protocol run from a starting state ([`Start`]): fall,
//! damp, ramp, release and verify (see [`crate::Protocol`]), or the checks
//! of a bed given from elsewhere.
//!
//! About 470 lines, kept in one file: the starts, the concrete-space
//! dispatch and the phases are one sequence read from top to bottom.

use std::ops::ControlFlow;

use contact_laws::{ContactLaw, LawVisitor};
use dem_core::{
    Config, Dim2, Dim3, Domain, Parallelism, Particles, SavedHistory, Simulation, Space,
};

use crate::Bed;
use crate::error::BedError;
use crate::metrics::{BedMetrics, motion_numbers, speeds_by_load, static_numbers};
use crate::progress::{Phase, Progress};
use crate::resume::{Cursor, Entry, Resuming, Stage, Writer};
use crate::spec::BedSpec;

/// Where the protocol starts.
pub(crate) enum Start<S: Space> {
    /// Loose generated grains: fall, damp, ramp, release, verify.
    Generated {
        particles: Particles<S>,
        domain: Domain<S>,
    },
    /// Grains read from elsewhere, meant to be at rest under the spec's
    /// gravity: overlaps above `max_overlap` (of the smaller diameter) are
    /// refused; then, if they are not static, damped, released and verified
    /// when `relax`, else refused with their numbers; `as_is` takes them
    /// as they are, moving or not.
    Given {
        particles: Particles<S>,
        domain: Domain<S>,
        max_overlap: f64,
        relax: bool,
        as_is: bool,
    },
    /// Copies of a settled periodic bed ([`crate::tile`]): verified at once
    /// (the static criterion at `verify_checks` consecutive checks within
    /// 20), else relaxed from the damp phase on.
    Tiled {
        particles: Particles<S>,
        domain: Domain<S>,
        history: SavedHistory,
    },
}

/// Runs the protocol from `start` under the spec's law, on the concrete
/// space: the engine's instances are compiled here once (the progress
/// callback behind a reference), not again in every crate that makes a bed
/// (see [`dem_core::concrete`]). With `resuming`, it writes checkpoints and
/// resumes from one ([`crate::resume`]).
pub(crate) fn finish_with<S: Space>(
    spec: &BedSpec,
    start: Start<S>,
    parallelism: Parallelism,
    progress: &mut dyn FnMut(&Progress),
    resuming: Resuming<'_>,
) -> Result<Bed<S>, BedError> {
    use dem_core::concrete::cast;
    let same = "a bed of the start's space";
    let start = match cast::<_, Start<Dim2>>(start) {
        Ok(start) => {
            let bed = finish_2d(spec, start, parallelism, progress, resuming)?;
            return Ok(cast(bed).unwrap_or_else(|_| unreachable!("{same}")));
        }
        Err(start) => start,
    };
    match cast::<_, Start<Dim3>>(start) {
        Ok(start) => {
            let bed = finish_3d(spec, start, parallelism, progress, resuming)?;
            Ok(cast(bed).unwrap_or_else(|_| unreachable!("{same}")))
        }
        Err(_) => Err(crate::error::invalid(
            "dimension",
            S::DIM,
            "a space of the engine (Dim2 or Dim3)",
        )),
    }
}

// One non-generic function per space (see `intruder::run::visit_2d`).
#[inline(never)]
fn finish_2d(
    spec: &BedSpec,
    start: Start<Dim2>,
    parallelism: Parallelism,
    progress: &mut dyn FnMut(&Progress),
    resuming: Resuming<'_>,
) -> Result<Bed<Dim2>, BedError> {
    finish_in(spec, start, parallelism, progress, resuming)
}

#[inline(never)]
fn finish_3d(
    spec: &BedSpec,
    start: Start<Dim3>,
    parallelism: Parallelism,
    progress: &mut dyn FnMut(&Progress),
    resuming: Resuming<'_>,
) -> Result<Bed<Dim3>, BedError> {
    finish_in(spec, start, parallelism, progress, resuming)
}

/// Runs the protocol from `start` under the spec's law.
fn finish_in<S: Space>(
    spec: &BedSpec,
    start: Start<S>,
    parallelism: Parallelism,
    progress: &mut dyn FnMut(&Progress),
    resuming: Resuming<'_>,
) -> Result<Bed<S>, BedError> {
    // Through the same two-kind table the impacts use (every entry the grain
    // law here): one set of engine instances serves both, so each law is
    // compiled once, not twice; the lookup costs nothing measurable
    // (BENCHMARKS.md, "kind table").
    spec.law.visit_table::<S, _>(
        &spec.law,
        Settler {
            spec,
            start,
            parallelism,
            progress,
            resuming,
        },
    )?
}

struct Settler<'a, S: Space, F> {
    spec: &'a BedSpec,
    start: Start<S>,
    parallelism: Parallelism,
    progress: F,
    resuming: Resuming<'a>,
}

impl<S: Space, F: FnMut(&Progress)> LawVisitor<S> for Settler<'_, S, F> {
    type Output = Result<Bed<S>, BedError>;
    fn visit<L: ContactLaw<S> + Copy + core::fmt::Debug + 'static>(self, law: L) -> Self::Output {
        let writer = self
            .resuming
            .map(|(config, session)| Writer::new(config, self.spec, session));
        run_protocol::<S, L, F>(
            self.spec,
            law,
            self.start,
            self.parallelism,
            self.progress,
            writer.as_ref(),
        )
    }
}

/// Refuses overlaps above `max_overlap` of the smaller diameter, naming the
/// pair (walls count with the body's own diameter).
fn check_overlaps<S: Space, L: ContactLaw<S>>(
    sim: &Simulation<S, L>,
    max_overlap: f64,
) -> Result<(), BedError> {
    let p = sim.particles();
    let r = p.radii();
    let mut worst: Option<(f64, u32, Option<u32>)> = None;
    for c in sim.contacts() {
        let (d_min, j) = match c.partner {
            dem_core::Partner::Particle(j) => (2.0 * r[c.i].min(r[j]), Some(p.ids()[j])),
            dem_core::Partner::Wall(_) => (2.0 * r[c.i], None),
        };
        let ratio = c.overlap / d_min;
        if worst.is_none_or(|w| ratio > w.0) {
            worst = Some((ratio, p.ids()[c.i], j));
        }
    }
    match worst {
        Some((ratio, i, j)) if ratio > max_overlap => {
            let between = match j {
                Some(j) => format!("grains {i} and {j}"),
                None => format!("grain {i} and a wall"),
            };
            Err(crate::error::invalid_owned(
                "max_overlap",
                format!("{max_overlap}"),
                format!(
                    "above the bed's largest overlap, {ratio:.4} of the smaller diameter, between {between} (counted from 0 in increasing atom-id order)"
                ),
            ))
        }
        _ => Ok(()),
    }
}

fn down<S: Space>(g: f64) -> S::Vector {
    S::from_fn(|k| if k + 1 == S::DIM { -g } else { 0.0 })
}

// One function on purpose (about 250 lines): the phases share one
// simulation, one step budget and one set of thresholds, and run in a fixed
// order that a reader checks against `Protocol`'s docs from top to bottom.
// Each phase is entered through the cursor, so that a run resumed from a
// checkpoint skips the phases before it and takes up its counters.
fn run_protocol<S: Space, L: ContactLaw<S> + Copy, F: FnMut(&Progress)>(
    spec: &BedSpec,
    law: L,
    start: Start<S>,
    parallelism: Parallelism,
    mut progress: F,
    writer: Option<&Writer<'_>>,
) -> Result<Bed<S>, BedError> {
    let (particles, domain, given, history) = match start {
        Start::Generated { particles, domain } => (particles, domain, None, None),
        Start::Given {
            particles,
            domain,
            max_overlap,
            relax,
            as_is,
        } => (particles, domain, Some((max_overlap, relax, as_is)), None),
        // Tiled grains sit where a settled bed put them: as a given bed
        // whose overlaps are its parent's, with its springs.
        Start::Tiled {
            particles,
            domain,
            history,
        } => (particles, domain, Some((1.0, true, false)), Some(history)),
    };
    let tiled = history.is_some();
    let n = particles.len() as f64;
    let d_mean = particles.radii().iter().sum::<f64>() * 2.0 / n;
    let m_mean = particles.masses().iter().sum::<f64>() / n;
    let d_min = particles
        .radii()
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
        * 2.0;
    let m_min = particles
        .masses()
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let top = particles
        .positions()
        .iter()
        .map(|x| S::component(x, S::DIM - 1))
        .fold(0.0, f64::max);
    let p = &spec.protocol;
    // A given bed is already under the spec's gravity: no preparation one.
    let g_prep = if given.is_some() {
        spec.gravity
    } else {
        p.prep_gravity.unwrap_or(spec.gravity)
    };
    let g_max = g_prep.max(spec.gravity);
    // Time step from the fastest collision expected: grains falling from the
    // top of the column.
    let v_fall = (2.0 * g_max * top).sqrt().max(1e-6);
    let t_c = spec.law.contact_time::<S>(d_min, m_min, v_fall);
    if !t_c.is_finite() {
        return Err(crate::error::invalid(
            "law.gamma_n",
            spec.law.gamma_n,
            "small enough that two grains separate",
        ));
    }
    let dt = p.dt_fraction * t_c;
    let t_g = |g: f64| (d_mean / g).sqrt();
    let mut cfg = Config::<S>::new(dt)
        .with_gravity(down::<S>(g_prep))
        .with_skin(0.1 * d_min)
        .with_parallelism(parallelism);
    if let Some((max_overlap, _, _)) = given {
        // A given bed's overlaps are checked below, against the scene's
        // limit and with the pair named; the engine's own guard must not
        // stop it first.
        cfg.max_overlap_ratio = cfg.max_overlap_ratio.max(2.0 * max_overlap);
    }
    let resumed = match writer {
        Some(w) => w.read::<S, L>(spec, law, parallelism)?,
        None => None,
    };
    let resumed_from = resumed.as_ref().map(|(_, s)| s.step_count());
    let (cursor, mut sim) = match resumed {
        Some(r) => r,
        None => {
            let sim = match &history {
                Some(h) => Simulation::with_history(particles, law, domain, cfg, h)?,
                None => Simulation::new(particles, law, domain, cfg)?,
            };
            (Cursor::start(), sim)
        }
    };
    let mut run = Runner {
        progress: &mut progress,
        m_mean,
        d_mean,
        speed_limit: p.speed_threshold,
        steps: sim.step_count(),
        budget: p.max_steps,
        writer,
        cursor: &cursor,
        spec,
        resumed_from,
    };
    if cursor.stage.get() == Stage::Done {
        return Ok(finished(sim, spec, run.steps, dt));
    }

    // The static criterion under gravity `g`, thresholds times `factor`.
    // Rattlers are only told apart (one pass over the contacts) when some
    // grain is faster than the load-bearing limit.
    let holds = |s: &Simulation<S, L>, g: f64, factor: f64| {
        let (k, v, r) = static_numbers(s, g, m_mean, d_mean);
        k < factor * p.kinetic_threshold
            && r < factor * p.force_threshold
            && (v < factor * p.speed_threshold || {
                let (bearing, rattling, _) = speeds_by_load(s, g, d_mean);
                bearing < factor * p.speed_threshold
                    && rattling < factor * p.rattler_speed_threshold
            })
    };
    let not_settled = |s: &Simulation<S, L>, steps: u64, relaxed: bool| {
        let (kinetic, _, residual) = static_numbers(s, spec.gravity, m_mean, d_mean);
        let (speed, rattler_speed, _) = speeds_by_load(s, spec.gravity, d_mean);
        let numbers = crate::error::StaticNumbers {
            steps,
            kinetic,
            kinetic_limit: p.kinetic_threshold,
            speed,
            speed_limit: p.speed_threshold,
            rattler_speed,
            rattler_speed_limit: p.rattler_speed_threshold,
            residual,
            residual_limit: p.force_threshold,
        };
        if given.is_some() && !relaxed {
            BedError::NotStatic(numbers)
        } else {
            BedError::NotSettled(numbers)
        }
    };

    let streak = &cursor.streak;
    match given {
        // 1. Fall.
        None => {
            let fall_steps = (2.0 * (2.0 * top / g_prep).sqrt() / dt).ceil() as u64;
            if run.enter(Stage::Fall) != Entry::Skip {
                let left = fall_steps.saturating_sub(run.steps - cursor.stage_start.get());
                run.advance(&mut sim, Phase::Fall, left, g_prep, |_| false)?;
            }
        }
        // 0. A given bed: its overlaps, then static as it is, or relaxed.
        Some(_) if tiled => {
            // The verify phase, at once; a bed that does not pass within
            // 20 checks is relaxed below.
            let g = spec.gravity;
            if run.enter(Stage::TiledVerify) != Entry::Skip {
                let checks = &cursor.checks;
                let passed = run.advance(&mut sim, Phase::Verify, u64::MAX, g, |s| {
                    if !s.step_count().is_multiple_of(50) {
                        return false;
                    }
                    checks.set(checks.get() + 1);
                    streak.set(if holds(s, g, 1.0) {
                        streak.get() + 1
                    } else {
                        0
                    });
                    streak.get() >= p.verify_checks || checks.get() >= 20
                })? && streak.get() >= p.verify_checks;
                if passed {
                    return run.finish(sim, dt);
                }
            }
        }
        Some((max_overlap, relax, as_is)) => {
            if cursor.stage.get() == Stage::Start {
                check_overlaps(&sim, max_overlap)?;
                if as_is || holds(&sim, spec.gravity, 1.0) {
                    return Ok(finished(sim, spec, 0, dt));
                }
                if !relax {
                    return Err(not_settled(&sim, 0, false));
                }
            }
        }
    }

    // 2. Damp.
    if run.enter(Stage::Damp) != Entry::Skip {
        sim.set_drag(p.drag / t_g(g_prep))?;
        run.advance(&mut sim, Phase::Damp, u64::MAX, g_prep, |s| {
            s.step_count().is_multiple_of(50) && holds(s, g_prep, p.damp_factor)
        })?;
    }

    // 3. Ramp gravity.
    if g_prep != spec.gravity && run.enter(Stage::Ramp) != Entry::Skip {
        let ramp_steps = ((p.ramp_time * t_g(spec.gravity.min(g_prep))) / dt).ceil() as u64;
        let k = &cursor.ramp_count;
        while k.get() < ramp_steps && run.steps < run.budget {
            k.set(k.get() + 1);
            sim.set_gravity(down::<S>(
                g_prep + (spec.gravity - g_prep) * k.get() as f64 / ramp_steps as f64,
            ))?;
            run.advance(&mut sim, Phase::Ramp, 1, spec.gravity, |_| false)?;
        }
        sim.set_gravity(down::<S>(spec.gravity))?;
    }

    // 3b. Hold the drag, now `drag / t_g` at the bed's gravity, until the
    // damp criterion holds again. The ramp compresses the whole column,
    // and it leaves the column ringing in its slowest mode, velocity ∝
    // height; contact dashpots damp that only through the relative
    // velocity of neighbours, ~ v/H per grain, so a tall bed rings for
    // millions of steps once the drag is gone.
    if g_prep != spec.gravity && run.enter(Stage::Hold) != Entry::Skip {
        sim.set_drag(p.drag / t_g(spec.gravity))?;
        run.advance(&mut sim, Phase::Damp, u64::MAX, spec.gravity, |s| {
            s.step_count().is_multiple_of(50) && holds(s, spec.gravity, p.damp_factor)
        })?;
    }

    // 4. Release the drag, halving it every 2 t_g; once the bed meets the
    // static criterion (thresholds × 1) under the drag left, the drag force
    // m γ v is below the criterion's own bound and switching it off changes
    // nothing the verify phase would not see: the release ends there.
    let g = spec.gravity;
    let entry = run.enter(Stage::Release);
    if entry != Entry::Skip {
        let halving = (2.0 * t_g(g) / dt).ceil() as u64;
        let current = &cursor.drag;
        // A resumed release goes on with the halving it was in.
        let mut within = entry == Entry::Resumed;
        if !within {
            current.set(p.drag / t_g(g));
        }
        while (within || current.get() > 1e-3 * p.drag / t_g(g)) && run.steps < run.budget {
            if !within {
                current.set(current.get() * 0.5);
                sim.set_drag(current.get())?;
                cursor.stage_start.set(run.steps);
            }
            within = false;
            let left = halving.saturating_sub(run.steps - cursor.stage_start.get());
            let still = run.advance(&mut sim, Phase::Release, left, g, |s| {
                s.step_count().is_multiple_of(50) && holds(s, g, 1.0)
            })?;
            if still {
                break;
            }
        }
        sim.set_drag(0.0)?;
    }

    // 5. Verify the static criterion without drag, at `verify_checks`
    // consecutive checks 50 steps apart.
    let check = |s: &Simulation<S, L>| {
        streak.set(if holds(s, g, 1.0) {
            streak.get() + 1
        } else {
            0
        });
        streak.get() >= p.verify_checks
    };
    let entry = run.enter(Stage::Verify);
    let done = (entry == Entry::Fresh && check(&sim))
        || run.advance(&mut sim, Phase::Verify, u64::MAX, g, |s| {
            s.step_count().is_multiple_of(50) && check(s)
        })?;
    if !done {
        return Err(not_settled(&sim, run.steps, true));
    }
    run.finish(sim, dt)
}

/// The bed as the simulation holds it: measured, with its contact history.
fn finished<S: Space, L: ContactLaw<S>>(
    sim: Simulation<S, L>,
    spec: &BedSpec,
    steps: u64,
    dt: f64,
) -> Bed<S> {
    let metrics = BedMetrics::measure(&sim, spec, steps, dt);
    let domain = sim.domain().clone();
    let history = sim.saved_history();
    Bed {
        spec: spec.clone(),
        particles: sim.into_particles(),
        domain,
        metrics,
        history,
    }
}

struct Runner<'a, F> {
    progress: &'a mut F,
    m_mean: f64,
    d_mean: f64,
    speed_limit: f64,
    steps: u64,
    budget: u64,
    writer: Option<&'a Writer<'a>>,
    cursor: &'a Cursor,
    spec: &'a BedSpec,
    resumed_from: Option<u64>,
}

impl<F: FnMut(&Progress)> Runner<'_, F> {
    /// Enters a stage at the steps taken so far.
    fn enter(&self, stage: Stage) -> Entry {
        self.cursor.enter(stage, self.steps)
    }

    /// The bed, after a last checkpoint of the protocol's end (so that a
    /// longer preparation resumed later does not run this one again).
    fn finish<S: Space, L: ContactLaw<S>>(
        &self,
        sim: Simulation<S, L>,
        dt: f64,
    ) -> Result<Bed<S>, BedError> {
        if let Some(w) = self.writer {
            self.cursor.stage.set(Stage::Done);
            w.write(self.spec, self.cursor, &sim)?;
        }
        Ok(finished(sim, self.spec, self.steps, dt))
    }

    /// Runs up to `count` steps (within the budget) or until `stop` holds;
    /// returns whether `stop` ended it.
    fn advance<S: Space, L: ContactLaw<S>>(
        &mut self,
        sim: &mut Simulation<S, L>,
        phase: Phase,
        count: u64,
        g: f64,
        mut stop: impl FnMut(&Simulation<S, L>) -> bool,
    ) -> Result<bool, BedError> {
        let mut stopped = false;
        let mut failed = None;
        let (m, d, limit) = (self.m_mean, self.d_mean, self.speed_limit);
        let (writer, cursor, spec, resumed_from) =
            (self.writer, self.cursor, self.spec, self.resumed_from);
        let progress = &mut *self.progress;
        let taken = sim.run(count.min(self.budget.saturating_sub(self.steps)), |s| {
            if s.step_count().is_multiple_of(2000) {
                let (kinetic, max_speed, residual) = static_numbers(s, g, m, d);
                let (moving_fraction, fastest_height, top_height, fastest_contacts) =
                    motion_numbers(s, g, d, limit);
                let (load_bearing_speed, rattler_speed, rattlers) = speeds_by_load(s, g, d);
                progress(&Progress {
                    phase,
                    step: s.step_count(),
                    kinetic,
                    max_speed,
                    load_bearing_speed,
                    rattler_speed,
                    rattlers,
                    residual,
                    moving_fraction,
                    fastest_height,
                    top_height,
                    fastest_contacts,
                    engine: s.stats(),
                    resumed_from,
                });
            }
            if stop(s) {
                stopped = true;
                return ControlFlow::Break(());
            }
            let Some(w) = writer else {
                return ControlFlow::Continue(());
            };
            let step = s.step_count();
            let stop_here = w.count_step(step);
            if stop_here || (step.is_multiple_of(50) && w.due(step)) {
                failed = match w.write(spec, cursor, s) {
                    Err(e) => Some(e),
                    Ok(()) if stop_here => Some(BedError::Stopped {
                        step,
                        phase,
                        path: w.path_text(),
                    }),
                    Ok(()) => return ControlFlow::Continue(()),
                };
                return ControlFlow::Break(());
            }
            ControlFlow::Continue(())
        })?;
        self.steps += taken;
        if let Some(e) = failed {
            return Err(e);
        }
        Ok(stopped)
    }
}
