//! The settings of a simulation and its counters.

use std::time::Duration;

use contact_laws::Space;

use crate::error::{DemError, check_positive, invalid};
use crate::parallel::Parallelism;

/// Integration and neighbour-search settings.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Config<S: Space> {
    /// Time step (> 0). Choose it as a fraction of the binary contact time
    /// (`t_c/50` resolves restitution and force histories well).
    pub dt: f64,
    /// Gravitational acceleration (any finite vector).
    pub gravity: S::Vector,
    /// Verlet skin (> 0): pairs closer than `r_i + r_j + skin` are listed;
    /// the list is rebuilt once some particle has moved more than `skin/2`.
    pub skin: f64,
    /// Stability limit: the run stops with [`DemError::Unstable`] when an
    /// overlap exceeds this fraction of the smaller diameter of the pair (> 0).
    pub max_overlap_ratio: f64,
    /// Background drag rate `γ_b ≥ 0` (1/time): every step multiplies all
    /// velocities and spins by `exp(−γ_b dt)`, as a viscous medium would. Zero
    /// (the default) for physics; bed preparation uses it to settle fast.
    pub drag: f64,
    /// Threads used (results do not depend on it).
    pub parallelism: Parallelism,
}

impl<S: Space> Config<S> {
    /// `dt` given; no gravity, skin 0.2, overlap limit 0.5, all cores.
    pub fn new(dt: f64) -> Self {
        Self {
            dt,
            gravity: S::zero(),
            skin: 0.2,
            max_overlap_ratio: 0.5,
            drag: 0.0,
            parallelism: Parallelism::default(),
        }
    }

    /// With gravity `g` (a vector).
    pub fn with_gravity(mut self, gravity: S::Vector) -> Self {
        self.gravity = gravity;
        self
    }

    /// With a Verlet skin.
    pub fn with_skin(mut self, skin: f64) -> Self {
        self.skin = skin;
        self
    }

    /// With a background drag rate (see [`Config::drag`]).
    pub fn with_drag(mut self, drag: f64) -> Self {
        self.drag = drag;
        self
    }

    /// With a thread setting.
    pub fn with_parallelism(mut self, parallelism: Parallelism) -> Self {
        self.parallelism = parallelism;
        self
    }

    pub(super) fn validate(&self) -> Result<(), DemError> {
        check_positive("dt", self.dt)?;
        check_positive("skin", self.skin)?;
        check_positive("max_overlap_ratio", self.max_overlap_ratio)?;
        if !(self.drag.is_finite() && self.drag >= 0.0) {
            return Err(invalid("drag", self.drag, "finite and >= 0"));
        }
        if !S::is_finite(&self.gravity) {
            return Err(invalid("gravity", format!("{:?}", self.gravity), "finite"));
        }
        Ok(())
    }
}

/// Counters of a simulation.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Stats {
    /// Steps taken.
    pub steps: u64,
    /// Neighbour-list rebuilds (including the first).
    pub rebuilds: u64,
    /// Owners' rows kept by a rebuild without a search, over all rebuilds
    /// (bodies of the active region's frozen part, `crate::active`).
    pub kept_rows: u64,
    /// Pairs in the current list.
    pub listed_pairs: usize,
    /// Largest overlap / smaller diameter in the last force evaluation.
    pub max_overlap_ratio: f64,
    /// Wall-clock time spent in each phase of the step since the start.
    pub times: PhaseTimes,
    /// Heap bytes the simulation held when the counters were read.
    pub memory: crate::Memory,
}

/// Wall-clock time per phase of [`Simulation::step`](super::Simulation::step), summed over the run
/// (for benchmarks, not part of the physics). Measured only with the
/// `phase-timers` feature (five `Instant::now()` calls a step, a few tens
/// of ns); without it every phase reads zero and the step reads no clock.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct PhaseTimes {
    /// Neighbour-list rebuilds (binning, sorting, pair search, history carry-over).
    pub neighbor: Duration,
    /// The force pass: contact forces of each owner and their reactions.
    pub pair: Duration,
    /// The closing pass: new forces into place, closing half kick.
    pub kick: Duration,
    /// The opening half kick and drift, with the displacement check.
    pub drift: Duration,
}

impl PhaseTimes {
    /// Sum of the phases.
    pub fn total(&self) -> Duration {
        self.neighbor + self.pair + self.kick + self.drift
    }
}
