//! The study file (TOML).
//!
//! ```toml
//! name = "fig3a"                 # optional (default: the file's stem)
//! title = "…"                    # optional: the report's heading
//! question = "…"                 # optional: the report's heading, a question
//!                                # its answer line is computed from the fits
//! claim = "…"                    # optional: what the paper claims
//! scene = "scene.toml"           # optional: the scene to start from,
//!                                # relative to this file (default: the
//!                                # embedded default scene)
//! [base.intruder]                # optional: fields of that scene to change
//! diameter = 7.0
//!
//! [speed_ratio]                  # v0/v_b: log-spaced, or `list = [...]`
//! from = 1e-3                    # (or `[v0]`: speeds in scene units)
//! to = 1.0
//! count = 12
//!
//! positions = [0.3, 0.5, 0.7]    # lateral fractions (3D: [[0.5, 0.5], …])
//! mu = [0.0, 0.5]                # shortcut lists: mu, alpha,
//!                                # intruder_density, gravity
//! [vary]                         # any scene field by dotted path
//! "bed.law.gamma_n" = [0.5, 1.0]
//!
//! [[series]]                     # explicit series (each also × vary)
//! label = "μ = 0.1"
//! scene.bed.law.mu = 0.1         # fields of the base to change
//!
//! [fit]                          # optional: the protocol's rules
//! plateau_factor = 3.0           # (scaling_fit::protocol::Rules)
//!
//! [[figure]]                     # optional (default: force, time and
//! id = "fig3a"                   # running exponent)
//! title = "…"
//! plot = "force"                 # see experiment::study::Plot
//! models = ["shock", "poncelet"] # optional
//!
//! [quick]                        # optional: what `--quick` changes:
//! base.bed.grains = 400          # base (laid over [base]), speed_ratio,
//!                                # v0, positions, series (replace)
//! ```

use std::path::Path;

use scaling_fit::protocol::Rules;
use serde::{Deserialize, Serialize};

use super::expand::{Plan, axes, count, default_figures, expand, speeds_of};
use super::grid::Speeds;
use super::{Figure, MAX_RUNS, Plot, Scale, Series, Study};
use crate::error::{Error, invalid};
use crate::input::{default_scene, merge, scene_over, toml_file};

/// A lateral position: one fraction (the first horizontal axis; the others
/// stay) or one per horizontal axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Position {
    /// Along the first horizontal axis.
    First(f64),
    /// Along every horizontal axis.
    Every(Vec<f64>),
}

/// An explicit series.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeriesFile {
    /// Its legend entry.
    pub label: String,
    /// Fields of the study's base scene to change.
    #[serde(default, skip_serializing_if = "toml::Table::is_empty")]
    pub scene: toml::Table,
    /// Its own speeds as `v0/v_b` (instead of the study's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_ratio: Option<Speeds>,
    /// Its own speeds in scene units.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v0: Option<Speeds>,
    /// Its own lateral positions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub positions: Option<Vec<Position>>,
    /// Fields varied *within* the series (outside the speeds and
    /// positions), by dotted path: lists of equal length, taken together
    /// (the k-th run of each list with the k-th of the others), e.g. the
    /// bed's size in a boundary check.
    #[serde(default, skip_serializing_if = "toml::Table::is_empty")]
    pub within: toml::Table,
}

/// What `--quick` changes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Quick {
    /// Laid over `[base]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<toml::Table>,
    /// Replaces `speed_ratio`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_ratio: Option<Speeds>,
    /// Replaces `v0`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v0: Option<Speeds>,
    /// Replaces `positions`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub positions: Option<Vec<Position>>,
    /// Replaces the series.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub series: Option<Vec<SeriesFile>>,
    /// Replaces the figures' titles, by id.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub titles: Option<toml::Table>,
}

/// A study file (see the module docs).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// Name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Title.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub title: Option<String>,
    /// The question the study answers (the report's heading).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub question: Option<String>,
    /// What the paper claims.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub claim: Option<String>,
    /// A scene file to start from (relative to the study file).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scene: Option<String>,
    /// Fields of that scene (or of the default one) to change.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<toml::Table>,
    /// Speeds as `v0/v_b`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_ratio: Option<Speeds>,
    /// Speeds in scene units.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v0: Option<Speeds>,
    /// Lateral positions.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub positions: Vec<Position>,
    /// Grain friction values.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub mu: Vec<f64>,
    /// Force exponents.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub alpha: Vec<f64>,
    /// Intruder densities.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub intruder_density: Vec<f64>,
    /// Gravities.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub gravity: Vec<f64>,
    /// Any scene field by dotted path, with its values.
    #[serde(default, skip_serializing_if = "toml::Table::is_empty")]
    pub vary: toml::Table,
    /// Explicit series.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub series: Vec<SeriesFile>,
    /// The fit rules.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fit: Option<Rules>,
    /// Keep each run's `F(t)`.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub traces: bool,
    /// Fit the series (default: true).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fitted: Option<bool>,
    /// The figures.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub figure: Vec<Figure>,
    /// What `--quick` changes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quick: Option<Quick>,
}

impl StudyFile {
    /// The study this file describes at `scale`; `text` and `path` are the
    /// file's, for the error lines and to find a `scene` file.
    pub fn study(&self, text: &str, path: &Path, scale: Scale) -> Result<Study, Error> {
        let quick = match scale {
            Scale::Quick => self.quick.clone().unwrap_or_default(),
            Scale::Full => Quick::default(),
        };
        let (start, preset) = match &self.scene {
            Some(name) => {
                let at = path.parent().unwrap_or(Path::new(".")).join(name);
                crate::input::read_scene_and_preset(Some(&at)).map_err(|e| {
                    Error::Input(format!("{}: `scene` = {name:?}: {e}", path.display()))
                })?
            }
            None => (default_scene(), None),
        };
        let mut over = self.base.clone().unwrap_or_default();
        if let Some(q) = &quick.base {
            merge(&mut over, q);
        }
        let base = scene_over(&start, &over, text, path, "base")?;
        base.validate()
            .map_err(|e| Error::Input(toml_file::scene_error(text, path, "base", &e)))?;
        let speeds = speeds_of(
            quick.speed_ratio.as_ref().or(self.speed_ratio.as_ref()),
            quick.v0.as_ref().or(self.v0.as_ref()),
            &base,
        )?;
        let plan = Plan {
            base,
            preset,
            speeds,
            positions: quick.positions.as_deref().unwrap_or(&self.positions),
            axes: axes(self)?,
        };
        let plain = [SeriesFile::default()];
        let declared = quick.series.as_deref().unwrap_or(&self.series);
        let declared: &[SeriesFile] = if declared.is_empty() {
            &plain
        } else {
            declared
        };
        let total = count(&plan, declared)?;
        if total > MAX_RUNS as u128 {
            return Err(invalid(
                "speed_ratio",
                format!(
                    "the study has {total} runs (series × speeds × positions × every list): at most {MAX_RUNS}; split it into several studies"
                ),
            ));
        }
        let mut series = Vec::new();
        for s in declared {
            series.extend(expand(&plan, s, (text, path))?);
        }
        self.finish(series, &quick, path)
    }

    /// The study's name, figures and rules around its series.
    fn finish(&self, series: Vec<Series>, quick: &Quick, path: &Path) -> Result<Study, Error> {
        let name = self.name.clone().unwrap_or_else(|| {
            path.file_stem()
                .map_or("study".into(), |s| s.to_string_lossy().into_owned())
        });
        let fitted = self.fitted.unwrap_or(true);
        let mut figures = if self.figure.is_empty() {
            default_figures(&name, fitted)
        } else {
            self.figure.clone()
        };
        if let Some(titles) = &quick.titles {
            for f in &mut figures {
                if let Some(t) = titles.get(&f.id).and_then(|t| t.as_str()) {
                    f.title = t.to_string();
                }
            }
        }
        if let Some(f) = figures
            .iter()
            .find(|f| f.plot == Plot::Traces && !self.traces)
        {
            return Err(invalid(
                "figure",
                format!("`{}` draws traces: the study needs `traces = true`", f.id),
            ));
        }
        Ok(Study {
            title: self.title.clone().unwrap_or_else(|| name.clone()),
            question: self.question.clone().unwrap_or_default(),
            claim: self.claim.clone().unwrap_or_default(),
            name,
            series,
            figures,
            traces: self.traces,
            fitted,
            rules: self.fit.clone().unwrap_or_default(),
        })
    }
}
