//! Checkpoints of a bed's preparation, so that one that outlasts a process
//! (a session, a job's wall-time limit) goes on where it stopped.
//!
//! While a protocol runs, its whole state is written every
//! [`Checkpoints::every`] of wall time (checked every 50 steps) to
//! `<dir>/<key>.resume`, `<key>` being the [`crate::cache_key`] of the spec
//! being settled: the engine's state ([`dem_core::Simulation::checkpoint`])
//! and the protocol's place in it (its phase, the steps into the phase, the
//! gravity ramp's count, the drag left, the verify streak). A preparation
//! that finds such a file for its spec and its tag resumes from it, and the
//! bed it gives is bit for bit the bed an uninterrupted preparation gives:
//! when the checkpoints are written does not matter.
//!
//! The tag names what made the file (give the engine version): a file of
//! another tag, another spec or another layout is not resumed; the
//! preparation starts over and replaces it. A protocol that ends writes a
//! last checkpoint of its end, so that a stage of a longer preparation (a
//! frictionless settling before the frictional check) is not run twice;
//! the files are removed once the bed is made.

use std::cell::{Cell, RefCell};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use contact_laws::ContactLaw;
use dem_core::{Parallelism, Simulation, Space};

use crate::error::BedError;
use crate::spec::BedSpec;

/// Where and how often a preparation writes its checkpoints (see the
/// [module docs](self)).
///
/// ```
/// use std::time::Duration;
/// use bed_prep::resume::Checkpoints;
/// let c = Checkpoints::new("/tmp/beds", "engine 1").every(Duration::from_secs(600));
/// assert_eq!(c.interval(), Duration::from_secs(600));
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Checkpoints {
    dir: PathBuf,
    tag: String,
    every: Duration,
    every_steps: u64,
    stop_after: Option<u64>,
}

impl Checkpoints {
    /// Checkpoints in `dir` tagged `tag`, every 10 minutes of wall time.
    pub fn new(dir: impl Into<PathBuf>, tag: impl Into<String>) -> Self {
        Self {
            dir: dir.into(),
            tag: tag.into(),
            every: Duration::from_secs(600),
            every_steps: u64::MAX,
            stop_after: None,
        }
    }

    /// Stops the preparation once it has taken `steps` steps in this call
    /// (at the next multiple of 50), with a checkpoint written and
    /// [`BedError::Stopped`]: a job that must end within a wall-time limit
    /// stops cleanly, and the next call goes on from there.
    pub fn stop_after(mut self, steps: u64) -> Self {
        self.stop_after = Some(steps);
        self
    }

    /// Every `interval` of wall time.
    pub fn every(mut self, interval: Duration) -> Self {
        self.every = interval;
        self
    }

    /// Also every `steps` steps (rounded up to a multiple of 50): a
    /// schedule that does not depend on the machine, for tests.
    pub fn every_steps(mut self, steps: u64) -> Self {
        self.every_steps = steps.max(1);
        self
    }

    /// The wall-time interval.
    pub fn interval(&self) -> Duration {
        self.every
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Where the checkpoint of `spec`'s protocol is written.
    pub fn path(&self, spec: &BedSpec) -> PathBuf {
        self.dir.join(format!("{}.resume", crate::cache_key(spec)))
    }
}

/// What one call's protocol runs share: the checkpoints written (removed
/// once the bed is made) and the steps taken (for
/// [`Checkpoints::stop_after`]).
#[derive(Default)]
pub(crate) struct Session {
    pub written: RefCell<Vec<PathBuf>>,
    pub steps: Cell<u64>,
}

impl Session {
    /// Removes the checkpoints written (the bed they led to is made).
    pub fn remove_all(&self) {
        for p in self.written.borrow_mut().drain(..) {
            let _ = std::fs::remove_file(p);
        }
    }

    fn note(&self, path: &Path) {
        let mut written = self.written.borrow_mut();
        if !written.iter().any(|p| p == path) {
            written.push(path.to_path_buf());
        }
    }
}

/// Checkpoints to write and resume, with the call's [`Session`]; `None`
/// for a preparation that writes none.
pub(crate) type Resuming<'a> = Option<(&'a Checkpoints, &'a Session)>;

/// The protocol's stages in the order they run ([`crate::Protocol`]).
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Stage {
    Start = 0,
    Fall = 1,
    TiledVerify = 2,
    Damp = 3,
    Ramp = 4,
    Hold = 5,
    Release = 6,
    Verify = 7,
    Done = 8,
}

impl Stage {
    fn from_u8(v: u8) -> Option<Self> {
        use Stage::*;
        [
            Start,
            Fall,
            TiledVerify,
            Damp,
            Ramp,
            Hold,
            Release,
            Verify,
            Done,
        ]
        .get(v as usize)
        .copied()
    }
}

/// How a stage is entered.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum Entry {
    /// From its start.
    Fresh,
    /// From a checkpoint inside it: its counters are the cursor's.
    Resumed,
    /// Passed before the checkpoint.
    Skip,
}

/// The protocol's place: the stage, the steps taken when it began, and the
/// counters the stages keep (each stage reads only its own).
#[derive(Debug)]
pub(crate) struct Cursor {
    pub stage: Cell<Stage>,
    pub stage_start: Cell<u64>,
    pub ramp_count: Cell<u64>,
    pub drag: Cell<f64>,
    pub streak: Cell<u32>,
    pub checks: Cell<u32>,
}

impl Cursor {
    pub fn start() -> Self {
        Self {
            stage: Cell::new(Stage::Start),
            stage_start: Cell::new(0),
            ramp_count: Cell::new(0),
            drag: Cell::new(0.0),
            streak: Cell::new(0),
            checks: Cell::new(0),
        }
    }

    /// Enters `stage` at `steps` unless the cursor is already in it or past
    /// it.
    pub fn enter(&self, stage: Stage, steps: u64) -> Entry {
        use std::cmp::Ordering::*;
        match self.stage.get().cmp(&stage) {
            Less => {
                self.stage.set(stage);
                self.stage_start.set(steps);
                self.streak.set(0);
                self.checks.set(0);
                Entry::Fresh
            }
            Equal => Entry::Resumed,
            Greater => Entry::Skip,
        }
    }
}

/// A protocol run taken up from its checkpoint: its place and its engine.
pub(crate) type Resumed<S, L> = (Cursor, Simulation<S, L>);

/// The checkpoints of one protocol run: where, when the last was written,
/// and the files written (removed when the bed is made).
pub(crate) struct Writer<'a> {
    pub config: &'a Checkpoints,
    pub path: PathBuf,
    last: Cell<Instant>,
    last_step: Cell<u64>,
    session: &'a Session,
}

const MAGIC: &[u8; 8] = b"BEDCKPT\0";
const LAYOUT: u32 = 2;

impl<'a> Writer<'a> {
    pub fn new(config: &'a Checkpoints, spec: &BedSpec, session: &'a Session) -> Self {
        Self {
            config,
            path: config.path(spec),
            last: Cell::new(Instant::now()),
            last_step: Cell::new(0),
            session,
        }
    }

    /// Counts a step taken; whether the call must stop after it (at a
    /// multiple of 50, [`Checkpoints::stop_after`]).
    pub fn count_step(&self, step: u64) -> bool {
        let taken = self.session.steps.get() + 1;
        self.session.steps.set(taken);
        step.is_multiple_of(50) && self.config.stop_after.is_some_and(|n| taken >= n)
    }

    /// Whether a checkpoint is due after `step` (a multiple of 50).
    pub fn due(&self, step: u64) -> bool {
        let by_steps = step.saturating_sub(self.last_step.get()) >= self.config.every_steps;
        by_steps || self.last.get().elapsed() >= self.config.every
    }

    /// The checkpoint's path, for messages.
    pub fn path_text(&self) -> String {
        self.path.display().to_string()
    }

    /// Writes the state of `sim` at `cursor` (atomically).
    pub fn write<S: Space, L: ContactLaw<S>>(
        &self,
        spec: &BedSpec,
        cursor: &Cursor,
        sim: &Simulation<S, L>,
    ) -> Result<(), BedError> {
        let engine = sim.checkpoint()?;
        let mut b = Vec::with_capacity(engine.len() + 256);
        b.extend_from_slice(MAGIC);
        b.extend_from_slice(&LAYOUT.to_le_bytes());
        for text in [self.config.tag.as_bytes(), spec_json(spec).as_bytes()] {
            b.extend_from_slice(&(text.len() as u64).to_le_bytes());
            b.extend_from_slice(text);
        }
        b.push(cursor.stage.get() as u8);
        for v in [
            cursor.stage_start.get(),
            cursor.ramp_count.get(),
            cursor.drag.get().to_bits(),
            cursor.streak.get() as u64,
            cursor.checks.get() as u64,
        ] {
            b.extend_from_slice(&v.to_le_bytes());
        }
        b.extend_from_slice(&engine);
        dem_core::io::write_atomic(&self.path, &b)
            .map_err(|e| crate::error::io_error(&self.path, e))?;
        self.last.set(Instant::now());
        self.last_step.set(sim.step_count());
        self.session.note(&self.path);
        Ok(())
    }

    /// The checkpoint of `spec` under this tag, resumed under `law`, if
    /// there is one; `None` for none, or one of another tag, spec or
    /// layout. A file of this tag and spec that cannot be read is an error
    /// (it names the file: remove it to start over).
    pub fn read<S: Space, L: ContactLaw<S>>(
        &self,
        spec: &BedSpec,
        law: L,
        parallelism: Parallelism,
    ) -> Result<Option<Resumed<S, L>>, BedError> {
        let Ok(bytes) = std::fs::read(&self.path) else {
            return Ok(None);
        };
        let mut at = 0usize;
        let mut take = |n: usize| -> Option<&[u8]> {
            let s = bytes.get(at..at.checked_add(n)?)?;
            at += n;
            Some(s)
        };
        let u64_of = |s: &[u8]| u64::from_le_bytes(s.try_into().unwrap_or([0; 8]));
        if take(8) != Some(&MAGIC[..])
            || take(4).map(|s| u32::from_le_bytes(s.try_into().unwrap_or([0; 4]))) != Some(LAYOUT)
        {
            return Ok(None);
        }
        let mut texts = Vec::new();
        for _ in 0..2 {
            let Some(n) = take(8).map(u64_of) else {
                return Ok(None);
            };
            let Some(text) = usize::try_from(n).ok().and_then(&mut take) else {
                return Ok(None);
            };
            texts.push(text.to_vec());
        }
        if texts[0] != self.config.tag.as_bytes() || texts[1] != spec_json(spec).as_bytes() {
            return Ok(None);
        }
        let unreadable = |reason: String| {
            crate::error::file_error(
                &self.path,
                format!("checkpoint cannot be resumed: {reason}"),
            )
        };
        let stage = take(1)
            .and_then(|s| Stage::from_u8(s[0]))
            .ok_or_else(|| unreadable("its stage".into()))?;
        let mut n = [0u64; 5];
        for v in &mut n {
            *v = take(8)
                .map(u64_of)
                .ok_or_else(|| unreadable("shorter than its layout".into()))?;
        }
        let engine = &bytes[at..];
        let sim =
            Simulation::resume(engine, law, parallelism).map_err(|e| unreadable(e.to_string()))?;
        let cursor = Cursor {
            stage: Cell::new(stage),
            stage_start: Cell::new(n[0]),
            ramp_count: Cell::new(n[1]),
            drag: Cell::new(f64::from_bits(n[2])),
            streak: Cell::new(n[3] as u32),
            checks: Cell::new(n[4] as u32),
        };
        self.last_step.set(sim.step_count());
        self.session.note(&self.path);
        Ok(Some((cursor, sim)))
    }
}

fn spec_json(spec: &BedSpec) -> String {
    serde_json::to_string(spec).expect("a spec always encodes")
}
