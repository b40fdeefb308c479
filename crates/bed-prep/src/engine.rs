//! The engine of a scene: a bed's grains (and whatever bodies were added to
//! them) under a grain law and an intruder law, behind [`Engine`].
//!
//! This crate instantiates the engine of every built-in law for settling;
//! building a scene's engine here too lets a crate that runs scenes (the
//! impacts) drive it through `dyn Engine` without compiling every law's
//! engine a second time.

use contact_laws::{ContactLaw, HistoryValues, LawSpec, LawVisitor, Space};
use dem_core::{Config, DemError, Dim2, Dim3, Domain, Engine, Particles, SavedHistory, Simulation};

use crate::error::BedError;

/// The engine of `particles` in `domain` under the two-kind table of
/// `grains` (grain–grain and grain–wall contacts) and `intruder` (every
/// contact of a [`contact_laws::Kind::INTRUDER`] body), started with the
/// springs `history` when they fit the law (a bed saved under a law with
/// another history layout, e.g. a frictionless bed under a frictional
/// scene, has none that applies: it starts from zero).
///
/// ```
/// use bed_prep::{BedSpec, engine, settle};
/// use dem_core::{Config, Dim2, Parallelism};
/// let spec = BedSpec { width: 8.0, ..BedSpec::paper_2d(40) };
/// let bed = settle::<Dim2>(&spec, Parallelism::Threads(1), |_| {})?;
/// let cfg = Config::new(1e-3).with_parallelism(Parallelism::Threads(1));
/// let mut e = engine::scene_engine(
///     &spec.law,
///     &spec.law,
///     bed.particles.clone(),
///     bed.domain.clone(),
///     cfg,
///     &bed.history,
/// )?;
/// e.run_observed(10, &mut |_| std::ops::ControlFlow::Continue(()))?;
/// assert_eq!(e.step_count(), 10);
/// # Ok::<(), bed_prep::BedError>(())
/// ```
pub fn scene_engine<S: Space>(
    grains: &LawSpec,
    intruder: &LawSpec,
    particles: Particles<S>,
    domain: Domain<S>,
    config: Config<S>,
    history: &SavedHistory,
) -> Result<Box<dyn Engine<S>>, BedError> {
    use dem_core::concrete::cast;
    let same = "an engine of the parts' space";
    let parts = Parts {
        particles,
        domain,
        config,
    };
    let parts = match cast::<_, Parts<Dim2>>(parts) {
        Ok(parts) => {
            let e = engine_2d(grains, intruder, parts, history)?;
            return Ok(cast(e).unwrap_or_else(|_| unreachable!("{same}")));
        }
        Err(parts) => parts,
    };
    match cast::<_, Parts<Dim3>>(parts) {
        Ok(parts) => {
            let e = engine_3d(grains, intruder, parts, history)?;
            Ok(cast(e).unwrap_or_else(|_| unreachable!("{same}")))
        }
        Err(_) => Err(crate::error::invalid(
            "dimension",
            S::DIM,
            "a space of the engine (Dim2 or Dim3)",
        )),
    }
}

// One non-generic function per space: the engines are compiled here, where
// settling compiles them too (see `intruder::run::visit_2d`).
#[inline(never)]
fn engine_2d(
    grains: &LawSpec,
    intruder: &LawSpec,
    parts: Parts<Dim2>,
    history: &SavedHistory,
) -> Result<Box<dyn Engine<Dim2>>, BedError> {
    Ok(grains.visit_table::<Dim2, _>(intruder, Build { parts, history })??)
}

#[inline(never)]
fn engine_3d(
    grains: &LawSpec,
    intruder: &LawSpec,
    parts: Parts<Dim3>,
    history: &SavedHistory,
) -> Result<Box<dyn Engine<Dim3>>, BedError> {
    Ok(grains.visit_table::<Dim3, _>(intruder, Build { parts, history })??)
}

struct Parts<S: Space> {
    particles: Particles<S>,
    domain: Domain<S>,
    config: Config<S>,
}

struct Build<'a, S: Space> {
    parts: Parts<S>,
    history: &'a SavedHistory,
}

impl<S: Space> LawVisitor<S> for Build<'_, S> {
    type Output = Result<Box<dyn Engine<S>>, DemError>;
    fn visit<L: ContactLaw<S> + Copy + core::fmt::Debug + 'static>(self, law: L) -> Self::Output {
        let empty = SavedHistory::default();
        let history = if self.history.len == <L::History as HistoryValues>::LEN {
            self.history
        } else {
            &empty
        };
        let Parts {
            particles,
            domain,
            config,
        } = self.parts;
        let sim = Simulation::with_history(particles, law, domain, config, history)?;
        Ok(Box::new(sim))
    }
}
