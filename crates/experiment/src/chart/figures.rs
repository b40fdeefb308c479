//! From a study's results to its charts.

use scaling_fit::Groups;
use scaling_fit::protocol::SeriesFit;

use super::{Chart, Corner, Curve, Mark, Slope};
use crate::Results;
use crate::study::{Figure, Model, Plot, Study};

fn unit_names(study: &Study) -> (String, &'static str) {
    let dim = if study.three_d() { 3 } else { 2 };
    (
        format!("F_max / ({})", Groups::force_unit_name(dim)),
        if dim == 3 { "3D" } else { "2D" },
    )
}

/// Points with ± sd bars (only where an ensemble gives an sd).
fn curve(label: &str, pts: impl Iterator<Item = (f64, f64, f64)>) -> Curve {
    let mut c = Curve {
        label: label.to_string(),
        ..Curve::default()
    };
    let mut errs = Vec::new();
    for (x, y, sd) in pts {
        c.points.push((x, y));
        errs.push(if sd.is_finite() && sd < y {
            (y - sd, y + sd)
        } else {
            (y, y)
        });
    }
    c.errors = errs;
    c
}

/// A reference slope through the middle of the fitted points of the first
/// series that has them.
fn anchor(fits: &[SeriesFit], force: bool) -> (f64, f64) {
    for f in fits {
        let used: Vec<_> = f
            .points
            .iter()
            .filter(|p| !p.plateau && !p.above_range)
            .collect();
        if let Some(p) = used.get(used.len() / 2) {
            return (
                p.speed_ratio,
                if force { p.force_mean } else { p.time_mean },
            );
        }
    }
    (0.1, 0.01)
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
    let picked: Vec<usize> = (0..study.series.len())
        .filter(|&k| shown(&study.series[k].label))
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
    match figure.plot {
        Plot::Force => {
            c.x_label = "v0 / v_b".into();
            c.y_label = force_label.clone();
            c.log_x = true;
            c.log_y = true;
            let weights: Vec<f64> = fits
                .iter()
                .filter_map(|f| f.points.first().map(|p| p.weight))
                .collect();
            let differ = weights.windows(2).any(|w| (w[0] / w[1] - 1.0).abs() > 1e-9);
            for f in fits {
                let mut k = curve(
                    &f.series,
                    f.points
                        .iter()
                        .map(|p| (p.speed_ratio, p.force_mean, p.force_sd)),
                );
                // Each series' own plateau M g (dotted, its colour) when
                // the series differ in it.
                if differ {
                    k.plateau = f.points.first().map(|p| p.weight);
                }
                c.curves.push(k);
            }
            let through = anchor(fits, true);
            c.slopes.push(Slope {
                label: "paper: 4/3".into(),
                slope: 4.0 / 3.0,
                through,
                colour: 0,
            });
            if figure.models.contains(&Model::Shock) {
                c.slopes.push(Slope {
                    label: "shock (α = 1): slope 1".into(),
                    slope: 1.0,
                    through,
                    colour: 1,
                });
            }
            if figure.models.contains(&Model::Poncelet) {
                c.slopes.push(Slope {
                    label: "Poncelet: slope 2".into(),
                    slope: 2.0,
                    through,
                    colour: 3,
                });
            }
            if differ {
                c.title.push_str(" (dotted: each series' M g)");
            } else if let Some(p) = fits.first().and_then(|f| f.points.first()) {
                c.hlines.push((p.weight, "M g".into()));
            }
            if figure.models.contains(&Model::AddedMass)
                && let Some(model) = added_mass(study)
            {
                c.curves.push(model);
            }
        }
        Plot::ForceSi | Plot::TimeSi => {
            let force = figure.plot == Plot::ForceSi;
            c.x_label = "v0 (m/s)".into();
            c.y_label = if force { "F_max (N)" } else { "t_max (s)" }.into();
            c.log_x = true;
            c.log_y = true;
            if !force {
                c.legend = Corner::LowerLeft;
            }
            let mut through = None;
            for (f, series) in fits.iter().zip(&study.series) {
                let Some(scene) = series.scenes.first() else {
                    continue;
                };
                let g = scene.groups();
                let unit = if force { g.force_unit } else { g.time_unit };
                let mut k = curve(
                    &f.series,
                    f.points.iter().map(|p| {
                        let (m, sd) = if force {
                            (p.force_mean, p.force_sd)
                        } else {
                            (p.time_mean, p.time_sd)
                        };
                        (p.speed_ratio * g.vb, m * unit, sd * unit)
                    }),
                );
                if force {
                    k.plateau = f.points.first().map(|p| p.weight * unit);
                }
                if through.is_none() {
                    through = f.points.iter().rev().find(|p| !p.plateau).map(|p| {
                        let y = if force { p.force_mean } else { p.time_mean };
                        (p.speed_ratio * g.vb, y * unit)
                    });
                }
                c.curves.push(k);
            }
            c.slopes.push(Slope {
                label: if force { "paper: 4/3" } else { "paper: −2/3" }.into(),
                slope: if force { 4.0 / 3.0 } else { -2.0 / 3.0 },
                through: through.unwrap_or((1.0, 1.0)),
                colour: 0,
            });
        }
        Plot::Time => {
            c.x_label = "v0 / v_b".into();
            c.y_label = "t_max v_b / D".into();
            c.log_x = true;
            c.log_y = true;
            c.legend = Corner::LowerLeft;
            for f in fits {
                c.curves.push(curve(
                    &f.series,
                    f.points
                        .iter()
                        .map(|p| (p.speed_ratio, p.time_mean, p.time_sd)),
                ));
            }
            c.slopes.push(Slope {
                label: "paper: −2/3".into(),
                slope: -2.0 / 3.0,
                through: anchor(fits, false),
                colour: 0,
            });
        }
        Plot::ForceVsDensity => {
            c.x_label = "σ_i / σ_g".into();
            c.y_label = format!("{force_label} at the top speed");
            c.log_x = true;
            c.log_y = true;
            let mut pts = Vec::new();
            for (series, done) in study.series.iter().zip(results) {
                let Some(top) = done
                    .iter()
                    .filter_map(|d| d.summary.as_ref().filter(|_| d.failure.is_none()))
                    .map(|s| s.speed_ratio)
                    .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))))
                else {
                    continue;
                };
                let f: Vec<f64> = done
                    .iter()
                    .filter_map(|d| d.summary.as_ref().filter(|_| d.failure.is_none()))
                    .filter(|s| s.speed_ratio == top)
                    .map(|s| s.force)
                    .collect();
                let density = series.scenes[0].intruder.density / series.scenes[0].bed.density;
                let n = f.len() as f64;
                let mean = f.iter().sum::<f64>() / n;
                let sd = if f.len() > 1 {
                    (f.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
                } else {
                    f64::NAN
                };
                pts.push((density, mean, sd));
            }
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            c.curves.push(curve(
                &format!("{dim}, at each series' top speed"),
                pts.into_iter(),
            ));
        }
        Plot::Running => {
            c.x_label = "v0 / v_b (window centre)".into();
            c.y_label = "local exponent d ln F_max / d ln v0 (and of t_max)".into();
            // A window of three single runs has one degree of freedom (t =
            // 12.7): the range is fixed so that the exponents stay readable.
            c.legend = Corner::LowerRight;
            c.y_range = Some((-3.0, 3.5));
            c.log_x = true;
            for f in fits {
                c.curves.push(Curve {
                    label: format!("F: {}", f.series),
                    points: f
                        .running
                        .iter()
                        .map(|r| (r.speed_ratio, r.force_exponent))
                        .collect(),
                    errors: f
                        .running
                        .iter()
                        .map(|r| (r.force_ci95[0], r.force_ci95[1]))
                        .collect(),
                    ..Curve::default()
                });
            }
            if let Some(f) = fits.first() {
                c.curves.push(Curve {
                    label: format!("t: {}", f.series),
                    points: f
                        .running
                        .iter()
                        .map(|r| (r.speed_ratio, r.time_exponent))
                        .collect(),
                    errors: f
                        .running
                        .iter()
                        .map(|r| (r.time_ci95[0], r.time_ci95[1]))
                        .collect(),
                    ..Curve::default()
                });
            }
            c.hlines.push((4.0 / 3.0, "paper: 4/3".into()));
            c.hlines.push((-2.0 / 3.0, "paper: −2/3".into()));
            let alpha = study
                .series
                .first()
                .and_then(|s| s.scenes.first())
                .map_or(1.0, |s| s.bed.law.alpha);
            c.hlines.push((
                2.0 * alpha / (alpha + 1.0),
                format!("shock: 2α/(α+1), α = {alpha}"),
            ));
            c.hlines.push((0.0, "plateau: 0".into()));
        }
        Plot::RawOverSmoothed => {
            c.x_label = "v0 / v_b".into();
            c.y_label = "raw F_max / smoothed F_max".into();
            c.log_x = true;
            for (series, done) in study.series.iter().zip(results) {
                let pts: Vec<(f64, f64)> = done
                    .iter()
                    .filter_map(|d| d.summary.as_ref().filter(|_| d.failure.is_none()))
                    .map(|s| (s.speed_ratio, s.f_max_raw / s.f_max_smooth))
                    .collect();
                c.curves.push(Curve {
                    label: series.label.clone(),
                    points: pts,
                    ..Curve::default()
                });
            }
            c.hlines.push((1.0, "no bias: 1".into()));
        }
        Plot::ExponentMap => {
            c.x_label = "bed prestress ρ_g g d / E*".into();
            c.y_label = "fitted F_max exponent (95 % CI)".into();
            c.log_x = true;
            // One curve per damping form: the series' label up to its comma.
            let mut forms: Vec<(String, Curve)> = Vec::new();
            for (series, f) in study.series.iter().zip(fits) {
                let (Some(ff), Some(scene)) = (&f.force, series.scenes.first()) else {
                    continue;
                };
                let b = &scene.bed;
                let prestress = b.density * b.gravity / b.law.modulus;
                let form = series.label.split(',').next().unwrap_or("").to_string();
                let entry = match forms.iter_mut().find(|x| x.0 == form) {
                    Some(e) => e,
                    None => {
                        forms.push((
                            form.clone(),
                            Curve {
                                label: form.clone(),
                                ..Curve::default()
                            },
                        ));
                        forms.last_mut().expect("pushed")
                    }
                };
                entry.1.points.push((prestress, ff.exponent));
                let [lo, hi] = ff.exponent_ci95;
                entry.1.errors.push(if lo.is_finite() && hi.is_finite() {
                    (lo, hi)
                } else {
                    (ff.exponent, ff.exponent)
                });
            }
            c.curves = forms.into_iter().map(|f| f.1).collect();
            c.hlines.push((4.0 / 3.0, "paper: 4/3".into()));
            c.hlines.push((1.2, "shock: 2α/(α+1) = 6/5".into()));
            c.hlines.push((2.0, "Poncelet: 2".into()));
        }
        Plot::Boundary => {
            // Each speed relative to its own value on the widest bed, so
            // that a dependence on the bed shows as a departure from 1.
            c.x_label = "bed width / D (depth grows with it)".into();
            c.y_label = "F_max / F_max on the widest bed".into();
            c.log_x = true;
            for (series, done) in study.series.iter().zip(results) {
                let mut by: Vec<(f64, Vec<f64>)> = Vec::new();
                for (d, sc) in done.iter().zip(&series.scenes) {
                    let Some(s) = d.summary.as_ref().filter(|_| d.failure.is_none()) else {
                        continue;
                    };
                    let w = sc.bed.width / sc.intruder.diameter;
                    match by.iter_mut().find(|x| x.0 == w) {
                        Some(x) => x.1.push(s.force),
                        None => by.push((w, vec![s.force])),
                    }
                }
                by.sort_by(|a, b| a.0.total_cmp(&b.0));
                let stats = |f: &[f64]| {
                    let n = f.len() as f64;
                    let m = f.iter().sum::<f64>() / n;
                    let sd = if f.len() > 1 {
                        (f.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
                    } else {
                        f64::NAN
                    };
                    (m, sd)
                };
                let Some(reference) = by.last().map(|x| stats(&x.1).0) else {
                    continue;
                };
                c.curves.push(curve(
                    &series.label,
                    by.iter().map(|(w, f)| {
                        let (m, sd) = stats(f);
                        (*w, m / reference, sd / reference)
                    }),
                ));
            }
            c.hlines.push((1.0, "no dependence on the bed".into()));
            c.legend = Corner::LowerLeft;
        }
        // Drawn as panels by `trace_panels`; as one chart: every trace.
        Plot::Traces => {
            c = trace_panels(study, results)
                .into_iter()
                .next()
                .unwrap_or_default();
        }
    }
    c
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
        let scale = s.force_unit / s.f_max_raw;
        let mut c = Chart {
            title: format!("{} (ended: {})", series.label, s.stop.name()),
            x_label: "(t − t0) v_b / D".into(),
            y_label: "F / F_max".into(),
            legend: Corner::UpperRight,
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
        out.push(c);
    }
    out
}

/// The added-mass model's `F_max = A v0` (`intruder::models::AddedMass`,
/// a half disk growing at `v_f = v_b`, without gravity: the closed form)
/// for the first series' scene, in the same groups, over its speeds.
fn added_mass(study: &Study) -> Option<Curve> {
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
        ..Curve::default()
    })
}
