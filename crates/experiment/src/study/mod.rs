//! A study: series of scenes (speeds × lateral positions), the fit rules,
//! and the figures drawn from them, read from a TOML file ([`mod@file`]).
//!
//! Runs that differ in anything but the speed and the lateral position form
//! a *series*; each series is one legend entry, one fit and one group of
//! the results table. The scenes of a study are in a fixed order: series
//! by series, speed by speed, position by position (the last fastest), so
//! that the `k`-th run of a study is the same run on every machine (see
//! [`crate::Shard`]).
//!
//! ```
//! use experiment::study::{Scale, Study};
//! let text = r#"
//! name = "mine"
//! positions = [0.3, 0.7]
//! mu = [0.0, 0.5]
//! [base.intruder]
//! diameter = 14.0
//! [speed_ratio]
//! from = 0.01
//! to = 1.0
//! count = 3
//! "#;
//! let study = Study::from_text(text, std::path::Path::new("mine.toml"), Scale::Full)?;
//! assert_eq!(study.series.len(), 2);
//! assert_eq!(study.series[1].label, "bed.law.mu=0.5");
//! assert_eq!(study.len(), 2 * 3 * 2);
//! let first = &study.series[0].scenes[0];
//! assert_eq!((first.intruder.diameter, first.intruder.lateral[0]), (14.0, 0.3));
//! # Ok::<(), experiment::Error>(())
//! ```

mod expand;
pub mod file;
pub mod grid;

use std::path::Path;

use intruder::ImpactSpec;
use scaling_fit::protocol::Rules;
use serde::{Deserialize, Serialize};

use crate::error::Error;

pub use file::StudyFile;
pub use grid::{Speeds, log_spaced, series_label, set_path};

/// The most runs one study may describe.
pub const MAX_RUNS: usize = 100_000;

/// Which variant of a study file to run: as written, or its `[quick]`
/// table laid over it (small beds and few speeds, for CI).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Scale {
    /// The study as written.
    Full,
    /// With its `[quick]` overrides.
    Quick,
}

/// What a figure shows.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Plot {
    /// `F_max/unit` against `v0/v_b`, every series, with the paper's 4/3.
    Force,
    /// `t_max v_b/D` against `v0/v_b`, with −2/3.
    Time,
    /// `F_max/unit` at each series' top speed against `ρ_i/ρ_g`.
    ForceVsDensity,
    /// The running exponent of `F_max` and `t_max` against `v0/v_b`.
    Running,
    /// Raw over smoothed `F_max` against `v0/v_b`.
    RawOverSmoothed,
    /// `F(t)` of each series' first run, early-stage and global maxima
    /// marked (needs `traces = true`).
    Traces,
    /// The fitted `F_max` exponent with its CI against the bed's prestress
    /// `ρ_g g d/E*`, one curve per label prefix (up to the first comma).
    ExponentMap,
    /// The fitted `F_max` exponent with its CI against `D/d`, one curve
    /// per label prefix (up to the first comma).
    ExponentVsSize,
    /// `F_max/unit` at the speed nearest `v0/v_b = 0.1` against `D/d`, one
    /// curve per label prefix.
    ForceVsSize,
    /// `F_max/(M g)` against `v0/v_b`: the early-stage peak and the run's
    /// global maximum, every series, with `F_max = M g`.
    Plateau,
    /// `F_max` relative to the widest bed against the bed's width over `D`.
    Boundary,
    /// `F_max` in scene units (SI for an SI scene) against `v0`.
    ForceSi,
    /// `t_max` in scene units against `v0`.
    TimeSi,
}

/// A model drawn beside the data of a [`Plot::Force`] figure.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Model {
    /// Shock theory for α = 1: slope 1.
    Shock,
    /// Poncelet drag: slope 2.
    Poncelet,
    /// The added-mass model's `F_max = A v0` for the first series' scene.
    AddedMass,
}

/// A figure of a study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Figure {
    /// File stem (`<id>.svg`, `<id>.png`) and the name `--only` takes.
    pub id: String,
    /// Title above the chart.
    pub title: String,
    /// What it shows.
    pub plot: Plot,
    /// Models drawn beside the data.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub models: Vec<Model>,
    /// Only these series (by label); absent: every series.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub series: Option<Vec<String>>,
    /// Only the series of this dimension (2 or 3; at every scale, unlike
    /// labels); absent: both.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dimension: Option<u8>,
}

/// A legend entry and its scenes (speeds × positions).
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend entry and results-table group.
    pub label: String,
    /// Its runs.
    pub scenes: Vec<ImpactSpec>,
}

/// A study (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Study {
    /// Name (progress lines, the report, the default figure ids).
    pub name: String,
    /// Title (the report's heading).
    pub title: String,
    /// The question it answers (the report's heading; empty: the title).
    pub question: String,
    /// What the paper claims, in a sentence (for the report).
    pub claim: String,
    /// The series.
    pub series: Vec<Series>,
    /// The figures drawn from it.
    pub figures: Vec<Figure>,
    /// Keep each run's `F(t)` (for [`Plot::Traces`]).
    pub traces: bool,
    /// Its series are speed sweeps fitted by the protocol.
    pub fitted: bool,
    /// The fit rules (the protocol's by default).
    pub rules: Rules,
}

impl Study {
    /// Reads a study file at `scale`.
    pub fn read(path: &Path, scale: Scale) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::Input(format!("{}: {e}", path.display())))?;
        Self::from_text(&text, path, scale)
    }

    /// A study from the text of the file at `path` (which names it in
    /// errors, and against which a `scene` file is found).
    pub fn from_text(text: &str, path: &Path, scale: Scale) -> Result<Self, Error> {
        let file: StudyFile = crate::input::toml_file::parse(text, path).map_err(Error::Input)?;
        file.study(text, path, scale)
    }

    /// Every scene, series by series.
    pub fn scenes(&self) -> impl Iterator<Item = &ImpactSpec> {
        self.series.iter().flat_map(|s| s.scenes.iter())
    }

    /// How many runs.
    pub fn len(&self) -> usize {
        self.series.iter().map(|s| s.scenes.len()).sum()
    }

    /// Whether it has no runs.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether its scenes are 3D.
    pub fn three_d(&self) -> bool {
        self.scenes().next().is_some_and(|s| s.bed.dimension == 3)
    }
}
