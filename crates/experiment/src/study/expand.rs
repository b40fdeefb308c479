//! A study file's series expanded into scenes: the shortcut lists and
//! `vary` as axes, the speeds, the positions, and the lists varied within a
//! series.

use std::path::Path;

use intruder::ImpactSpec;

use super::file::{Position, SeriesFile, StudyFile};
use super::grid::{Speeds, series_label, set_path};
use super::{Figure, Plot, Series};
use crate::error::{Error, invalid};
use crate::input::scene_over;

/// The shortcut lists and `vary` as (dotted path, values).
pub(super) fn axes(file: &StudyFile) -> Result<Vec<(String, Vec<serde_json::Value>)>, Error> {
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
pub(super) fn variants(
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
pub(super) fn speeds_of(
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
pub(super) fn within_of(s: &SeriesFile) -> Result<Vec<Vec<(String, serde_json::Value)>>, Error> {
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
pub(super) struct Plan<'a> {
    pub base: ImpactSpec,
    /// The scene file's accuracy preset, whose active region follows each
    /// run's speed.
    pub preset: Option<intruder::accuracy::Accuracy>,
    pub speeds: (Vec<f64>, bool),
    pub positions: &'a [Position],
    pub axes: Vec<(String, Vec<serde_json::Value>)>,
}

/// How many runs the series would give, counted before any is built.
pub(super) fn count(plan: &Plan<'_>, declared: &[SeriesFile]) -> Result<u128, Error> {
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
pub(super) fn expand(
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
                    // Unless the series set the active region itself.
                    if let Some(a) = plan.preset
                        && sc.active_region == plan.base.active_region
                    {
                        a.follow_speed(&mut sc);
                    }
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

/// The positions to run: the list, or the scene's own.
pub(super) fn positions_or_base(list: &[Position], scene: &ImpactSpec) -> Vec<Position> {
    if list.is_empty() {
        vec![Position::Every(scene.intruder.lateral.clone())]
    } else {
        list.to_vec()
    }
}

/// Sets the scene's lateral position (a single fraction sets the first
/// axis; the others stay, centred if absent).
pub(super) fn set_position(s: &mut ImpactSpec, p: &Position) {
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
pub(super) fn default_figures(name: &str, fitted: bool) -> Vec<Figure> {
    let fig = |suffix: &str, title: &str, plot| Figure {
        id: format!("{name}_{suffix}"),
        title: format!("{name}: {title}"),
        plot,
        models: Vec::new(),
        series: None,
        dimension: None,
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
