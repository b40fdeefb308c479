//! From a study's results to its charts.

use scaling_fit::Groups;
use scaling_fit::protocol::SeriesFit;

use super::plots;
use super::{Chart, Curve, Mark};
use crate::Results;
use crate::store::{RunSummary, Trace};
use crate::study::{Figure, Plot, Study};

fn unit_names(study: &Study) -> (String, &'static str) {
    let dim = if study.three_d() { 3 } else { 2 };
    (
        format!("F_max / ({})", Groups::force_unit_name(dim)),
        if dim == 3 { "3D" } else { "2D" },
    )
}

/// A series' points `(x, mean, sd)` with bars: the range of its `runs`
/// at each `x` when given (every run also drawn, small), else the log-safe
/// interval `mean / (1 + sd/mean) … mean (1 + sd/mean)`; a point of one run
/// has no bar. Its style is its label's, the same in every chart.
pub(super) fn curve(
    label: &str,
    pts: impl Iterator<Item = (f64, f64, f64)>,
    runs: Vec<(f64, f64)>,
) -> Curve {
    let mut c = Curve {
        label: label.to_string(),
        style: Some(super::style_of(label)),
        ..Curve::default()
    };
    for (x, y, sd) in pts {
        c.points.push((x, y));
        let here: Vec<f64> = runs
            .iter()
            .filter(|r| (r.0 / x - 1.0).abs() < 1e-9)
            .map(|r| r.1)
            .collect();
        let bar = if here.len() > 1 {
            let lo = here.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = here.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (lo, hi)
        } else if here.is_empty() && sd.is_finite() && y > 0.0 {
            let r = 1.0 + sd / y;
            (y / r, y * r)
        } else {
            (y, y)
        };
        c.errors.push(bar);
    }
    c.runs = runs;
    c
}

/// The x range of the points the fits used (every series), if any.
pub(super) fn fit_window(fits: &[SeriesFit]) -> Option<(f64, f64)> {
    let used = fits
        .iter()
        .filter(|f| f.force.is_some())
        .flat_map(|f| f.points.iter().filter(|p| !p.plateau && !p.above_range))
        .map(|p| p.speed_ratio);
    let (lo, hi) = used.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    (lo.is_finite() && hi > lo).then_some((lo, hi))
}

/// Where a reference slope is anchored: at the middle (geometric) of the
/// fit window, on the first fitted series' power law there, so that the
/// paper's slope and the data are compared across the window, not at one
/// end of it.
pub(super) fn anchor(fits: &[SeriesFit], force: bool) -> (f64, f64) {
    let Some((lo, hi)) = fit_window(fits) else {
        return fits
            .iter()
            .flat_map(|f| f.points.first())
            .map(|p| {
                (
                    p.speed_ratio,
                    if force { p.force_mean } else { p.time_mean },
                )
            })
            .next()
            .unwrap_or((0.1, 0.01));
    };
    let x = (lo * hi).sqrt();
    let fit = fits.iter().find_map(|f| {
        if force {
            f.force.as_ref()
        } else {
            f.time.as_ref()
        }
    });
    match fit {
        Some(p) => (x, p.prefactor * x.powf(p.exponent)),
        None => (x, 1.0),
    }
}

/// The chart of `figure` (not [`Plot::Traces`]: see [`trace_panels`]),
/// from the study's results and the fits of its series, both in the
/// study's series order.
pub fn chart(figure: &Figure, study: &Study, results: &Results, fits: &[SeriesFit]) -> Chart {
    let shown = |label: &str| {
        figure
            .series
            .as_ref()
            .is_none_or(|l| l.iter().any(|x| x == label))
    };
    let of_dimension = |k: usize| {
        figure.dimension.is_none_or(|d| {
            study.series[k]
                .scenes
                .first()
                .is_some_and(|s| s.bed.dimension == d)
        })
    };
    let picked: Vec<usize> = (0..study.series.len())
        .filter(|&k| shown(&study.series[k].label) && of_dimension(k))
        .collect();
    let fits: Vec<SeriesFit> = picked
        .iter()
        .filter_map(|&k| fits.get(k).cloned())
        .collect();
    let study = &Study {
        series: picked.iter().map(|&k| study.series[k].clone()).collect(),
        ..study.clone()
    };
    let results: &Results = &picked.iter().map(|&k| results[k].clone()).collect();
    let fits = &fits[..];
    let (force_label, dim) = unit_names(study);
    let mut c = Chart {
        title: figure.title.clone(),
        ..Chart::default()
    };
    let view = View {
        figure,
        study,
        results,
        fits,
        force_label: &force_label,
        dim,
    };
    match figure.plot {
        Plot::Force => plots::force(&mut c, &view),
        Plot::ForceSi | Plot::TimeSi => plots::si(&mut c, &view),
        Plot::Time => plots::time(&mut c, &view),
        Plot::ForceVsDensity => plots::force_vs_density(&mut c, &view),
        Plot::Running => plots::running(&mut c, &view),
        Plot::RawOverSmoothed => plots::raw_over_smoothed(&mut c, &view),
        Plot::ExponentMap => plots::exponent_map(&mut c, &view),
        Plot::ExponentVsSize => plots::exponent_vs_size(&mut c, &view),
        Plot::ForceVsSize => plots::force_vs_size(&mut c, &view),
        Plot::Plateau => super::plateau::plateau(&mut c, &view),
        Plot::Boundary => plots::boundary(&mut c, &view),
        Plot::Traces => plots::traces(&mut c, &view),
    }
    c
}

/// What a chart of one figure draws from.
#[derive(Copy, Clone)]
pub(super) struct View<'a> {
    pub figure: &'a Figure,
    pub study: &'a Study,
    pub results: &'a Results,
    pub fits: &'a [SeriesFit],
    pub force_label: &'a str,
    pub dim: &'static str,
}

/// One panel per traced run: `F/F_max` against `(t − t0) v_b/D`, the
/// early-stage peak, the global maximum and the end of the early stage
/// marked.
pub fn trace_panels(study: &Study, results: &Results) -> Vec<Chart> {
    let mut out = Vec::new();
    for (series, done) in study.series.iter().zip(results) {
        let Some(d) = done.first() else { continue };
        let (Some(s), Some(tr)) = (&d.summary, &d.trace) else {
            continue;
        };
        out.push(trace_chart(&series.label, s, tr));
    }
    out
}

/// One run's `F/F_max` against `(t − t0) v_b/D`, with the early-stage peak,
/// the global maximum and the end of the early stage marked.
pub fn trace_chart(title: &str, s: &RunSummary, tr: &Trace) -> Chart {
    let scale = s.force_unit / s.f_max_raw;
    let mut c = Chart {
        title: format!("{title} (ended: {})", s.stop.name()),
        x_label: "(t − t0) v_b / D".into(),
        y_label: "F / F_max".into(),
        ..Chart::default()
    };
    c.curves.push(Curve {
        label: "grain force on the intruder".into(),
        points: tr
            .time
            .iter()
            .zip(&tr.force)
            .map(|(t, f)| (*t, f * scale))
            .collect(),
        line: true,
        ..Curve::default()
    });
    c.marks.push(Mark {
        at: (s.time, 1.0),
        label: "early-stage peak (F_max, t_max)".into(),
        filled: false,
    });
    c.marks.push(Mark {
        at: (s.t_max_global / s.time_unit, s.f_max_global / s.f_max_raw),
        label: "global maximum".into(),
        filled: true,
    });
    c.vlines
        .push((s.early_end / s.time_unit, "end of the early stage".into()));
    c
}

/// A chart of fits alone (no study around them: a results table read
/// back, of `dimension` and force exponent `alpha`): [`Plot::Force`],
/// [`Plot::Time`] or [`Plot::Running`]; `None` for the kinds that need the
/// runs themselves.
pub fn fit_chart(figure: &Figure, fits: &[SeriesFit], dimension: u8, alpha: f64) -> Option<Chart> {
    if !matches!(figure.plot, Plot::Force | Plot::Time | Plot::Running) {
        return None;
    }
    let three_d = dimension == 3;
    let force_label = format!("F_max / ({})", Groups::force_unit_name(dimension));
    // What the charts read of a study: the dimension and α.
    let mut scene = crate::input::default_scene();
    scene.bed.dimension = dimension;
    scene.bed.law.alpha = alpha;
    let study = Study {
        name: String::new(),
        title: figure.title.clone(),
        question: String::new(),
        claim: String::new(),
        series: vec![crate::study::Series {
            label: String::new(),
            scenes: vec![scene],
        }],
        figures: Vec::new(),
        traces: false,
        fitted: true,
        rules: Default::default(),
    };
    let mut c = Chart {
        title: figure.title.clone(),
        ..Chart::default()
    };
    let view = View {
        figure,
        study: &study,
        results: &Vec::new(),
        fits,
        force_label: &force_label,
        dim: if three_d { "3D" } else { "2D" },
    };
    match figure.plot {
        Plot::Force => plots::force(&mut c, &view),
        Plot::Time => plots::time(&mut c, &view),
        _ => plots::running(&mut c, &view),
    }
    Some(c)
}

/// The added-mass model's `F_max = A v0` (`intruder::models::AddedMass`,
/// a half disk growing at `v_f = v_b`, without gravity: the closed form)
/// for the first series' scene, in the same groups, over its speeds.
pub(super) fn added_mass(study: &Study) -> Option<Curve> {
    let series = study.series.first()?;
    let scene = series.scenes.first()?;
    let g = scene.groups();
    let model = intruder::models::AddedMass::new(
        scene.bed.dimension,
        scene.intruder_mass(),
        scene.bed.density,
        g.vb,
        0.0,
    );
    let mut speeds: Vec<f64> = series.scenes.iter().map(|s| s.intruder.speed).collect();
    speeds.dedup();
    Some(Curve {
        label: format!("added-mass model, v_f = v_b ({})", series.label),
        points: speeds
            .iter()
            .map(|v| (g.speed(*v), g.force(model.closed_form(*v).force)))
            .collect(),
        line: true,
        // In its series' colour: a model line never takes another series'.
        style: Some(super::style_of(&series.label)),
        ..Curve::default()
    })
}
