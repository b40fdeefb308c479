//! The study file (TOML).
//!
//! ```toml
//! name = "fig3a"                 # optional (default: the file's stem)
//! title = "…"                    # optional: the report's heading
//! claim = "…"                    # optional: the question, for the report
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

use intruder::ImpactSpec;
use scaling_fit::protocol::Rules;
use serde::{Deserialize, Serialize};

use super::grid::{Speeds, series_label, set_path};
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
    /// The question.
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

/// The shortcut lists and `vary` as (dotted path, values).
fn axes(file: &StudyFile) -> Result<Vec<(String, Vec<serde_json::Value>)>, Error> {
    let mut out = Vec::new();
    for (path, values) in &file.vary {
        let field = format!("vary.\"{path}\"");
        let list = values
            .as_array()
            .ok_or_else(|| invalid(&field, "must be a list of values"))?;
        if list.is_empty() {
            return Err(invalid(&field, "the list is empty"));
        }
        let list = list
            .iter()
            .map(|v| serde_json::to_value(v).map_err(|e| invalid(&field, e.to_string())))
            .collect::<Result<Vec<_>, _>>()?;
        out.push((path.clone(), list));
    }
    for (path, list) in [
        ("bed.gravity", &file.gravity),
        ("bed.law.mu", &file.mu),
        ("bed.law.alpha", &file.alpha),
        ("intruder.density", &file.intruder_density),
    ] {
        if !list.is_empty() {
            out.push((path.into(), list.iter().map(|&v| v.into()).collect()));
        }
    }
    Ok(out)
}

/// Every combination of `axes` applied to `scene` (the last axis fastest).
fn variants(
    scene: &ImpactSpec,
    axes: &[(String, Vec<serde_json::Value>)],
) -> Result<Vec<ImpactSpec>, Error> {
    let mut all = vec![serde_json::to_value(scene).expect("a scene always encodes")];
    for (path, list) in axes {
        let field = format!("vary.\"{path}\"");
        let mut next = Vec::with_capacity(all.len() * list.len());
        for s in &all {
            for v in list {
                let mut s = s.clone();
                set_path(&mut s, path, v.clone()).map_err(|m| invalid(&field, m))?;
                next.push(s);
            }
        }
        all = next;
    }
    all.into_iter()
        .map(|v| serde_json::from_value(v).map_err(|e| invalid("vary", e.to_string())))
        .collect()
}

/// Speeds from a `speed_ratio` or a `v0` table: the values and whether they
/// are absolute; neither: the scene's own speed.
fn speeds_of(
    ratio: Option<&Speeds>,
    v0: Option<&Speeds>,
    scene: &ImpactSpec,
) -> Result<(Vec<f64>, bool), Error> {
    match (ratio, v0) {
        (Some(r), None) => Ok((r.values("speed_ratio")?, false)),
        (None, Some(v)) => Ok((v.values("v0")?, true)),
        (None, None) => Ok((vec![scene.intruder.speed], true)),
        (Some(_), Some(_)) => Err(invalid(
            "speed_ratio",
            "give `speed_ratio` or `v0`, not both",
        )),
    }
}

/// The `within` lists of a series as scenes' JSON edits, one per run
/// position within the series (one empty edit without lists).
fn within_of(s: &SeriesFile) -> Result<Vec<Vec<(String, serde_json::Value)>>, Error> {
    let mut len = None;
    let mut lists = Vec::new();
    for (path, values) in &s.within {
        let field = format!("series.within.\"{path}\"");
        let list = values
            .as_array()
            .ok_or_else(|| invalid(&field, "must be a list of values"))?;
        if *len.get_or_insert(list.len()) != list.len() || list.is_empty() {
            return Err(invalid(
                field,
                "the lists must be non-empty and of one length",
            ));
        }
        let list = list
            .iter()
            .map(|v| serde_json::to_value(v).map_err(|e| invalid(&field, e.to_string())))
            .collect::<Result<Vec<_>, _>>()?;
        lists.push((path.clone(), list));
    }
    Ok((0..len.unwrap_or(1))
        .map(|k| {
            lists
                .iter()
                .map(|(p, l)| (p.clone(), l[k].clone()))
                .collect()
        })
        .collect())
}

/// The study's shared parts at one scale, for [`expand`].
struct Plan<'a> {
    base: ImpactSpec,
    speeds: (Vec<f64>, bool),
    positions: &'a [Position],
    axes: Vec<(String, Vec<serde_json::Value>)>,
}

/// How many runs the series would give, counted before any is built.
fn count(plan: &Plan<'_>, declared: &[SeriesFile]) -> Result<u128, Error> {
    let mut total = 0u128;
    for s in declared {
        let speeds = match (&s.speed_ratio, &s.v0) {
            (None, None) => plan.speeds.0.len(),
            (r, v) => speeds_of(r.as_ref(), v.as_ref(), &plan.base)?.0.len(),
        };
        let positions = s
            .positions
            .as_deref()
            .unwrap_or(plan.positions)
            .len()
            .max(1);
        let within = s
            .within
            .values()
            .next()
            .and_then(|v| v.as_array())
            .map_or(1, Vec::len);
        let one = (speeds * positions * within.max(1)) as u128;
        total = total.saturating_add(
            plan.axes
                .iter()
                .fold(one, |n, a| n.saturating_mul(a.1.len() as u128)),
        );
    }
    Ok(total)
}

/// The series `s` declares, each of its `vary` variants one series.
fn expand(
    plan: &Plan<'_>,
    s: &SeriesFile,
    (text, path): (&str, &Path),
) -> Result<Vec<Series>, Error> {
    let scene = scene_over(&plan.base, &s.scene, text, path, "series")?;
    let own;
    let (speeds, absolute) = match (&s.speed_ratio, &s.v0) {
        (None, None) => (&plan.speeds.0, plan.speeds.1),
        (r, v) => {
            own = speeds_of(r.as_ref(), v.as_ref(), &scene)?;
            (&own.0, own.1)
        }
    };
    let positions = positions_or_base(s.positions.as_deref().unwrap_or(plan.positions), &scene);
    let within = within_of(s)?;
    let at_series = |e: Error| match e {
        Error::Invalid { field, message } => {
            invalid(field, format!("series {:?}: {message}", s.label))
        }
        other => other,
    };
    let mut out = Vec::new();
    for variant in variants(&scene, &plan.axes).map_err(at_series)? {
        let diff = series_label(&scene, &variant);
        let label = match (s.label.as_str(), diff.as_str()) {
            ("", d) => d.to_string(),
            (l, "base") => l.to_string(),
            (l, d) => format!("{l}; {d}"),
        };
        let mut scenes = Vec::new();
        for edits in &within {
            let mut json = serde_json::to_value(&variant).expect("a scene always encodes");
            for (p, v) in edits {
                set_path(&mut json, p, v.clone()).map_err(|m| invalid("series.within", m))?;
            }
            let inner: ImpactSpec = serde_json::from_value(json)
                .map_err(|e| invalid("series.within", e.to_string()))?;
            for &v in speeds {
                for p in &positions {
                    let mut sc = inner.clone();
                    set_position(&mut sc, p);
                    sc.intruder.speed = if absolute { v } else { v * sc.vb() };
                    sc.validate().map_err(|e| {
                        let unit = if absolute { "v0" } else { "v0/v_b" };
                        invalid("series", format!("{label:?} at {unit} = {v}: {e}"))
                    })?;
                    scenes.push(sc);
                }
            }
        }
        out.push(Series { label, scenes });
    }
    Ok(out)
}

impl StudyFile {
    /// The study this file describes at `scale`; `text` and `path` are the
    /// file's, for the error lines and to find a `scene` file.
    pub fn study(&self, text: &str, path: &Path, scale: Scale) -> Result<Study, Error> {
        let quick = match scale {
            Scale::Quick => self.quick.clone().unwrap_or_default(),
            Scale::Full => Quick::default(),
        };
        let start = match &self.scene {
            Some(name) => {
                let at = path.parent().unwrap_or(Path::new(".")).join(name);
                crate::input::read_scene(Some(&at)).map_err(|e| {
                    Error::Input(format!("{}: `scene` = {name:?}: {e}", path.display()))
                })?
            }
            None => default_scene(),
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

/// The positions to run: the list, or the scene's own.
fn positions_or_base(list: &[Position], scene: &ImpactSpec) -> Vec<Position> {
    if list.is_empty() {
        vec![Position::Every(scene.intruder.lateral.clone())]
    } else {
        list.to_vec()
    }
}

/// Sets the scene's lateral position (a single fraction sets the first
/// axis; the others stay, centred if absent).
fn set_position(s: &mut ImpactSpec, p: &Position) {
    match p {
        Position::Every(v) => s.intruder.lateral = v.clone(),
        Position::First(x) => {
            if s.intruder.lateral.is_empty() {
                s.intruder.lateral = vec![0.5; s.bed.dimension as usize - 1];
            }
            s.intruder.lateral[0] = *x;
        }
    }
}

/// A study's figures when its file names none.
fn default_figures(name: &str, fitted: bool) -> Vec<Figure> {
    let fig = |suffix: &str, title: &str, plot| Figure {
        id: format!("{name}_{suffix}"),
        title: format!("{name}: {title}"),
        plot,
        models: Vec::new(),
        series: None,
    };
    let mut v = vec![
        fig("force", "F_max against v0/v_b", Plot::Force),
        fig("time", "t_max against v0/v_b", Plot::Time),
    ];
    if fitted {
        v.push(fig("running", "running exponents", Plot::Running));
    }
    v
}
