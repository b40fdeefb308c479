//! One function per kind of figure ([`crate::study::Plot`]), each filling
//! a [`Chart`] from the study's results and fits.

use super::figures::{View, added_mass, anchor, curve, fit_window, trace_panels};
use super::{Chart, Curve, Slope};
use crate::Results;
use crate::store::RunSummary;
use crate::study::{Model, Plot};

/// Every finished run of series `k`, as `(x, y)`.
fn runs_of(results: &Results, k: usize, xy: impl Fn(&RunSummary) -> (f64, f64)) -> Vec<(f64, f64)> {
    results
        .get(k)
        .map(|done| done.iter().filter_map(|o| o.finished()).map(&xy).collect())
        .unwrap_or_default()
}

/// Shades the fit window.
fn shade(c: &mut Chart, fits: &[scaling_fit::protocol::SeriesFit]) {
    if let Some((a, b)) = fit_window(fits) {
        c.band = Some((a, b, "fit window: the speeds the fits use".into()));
    }
}

pub(super) fn force(c: &mut Chart, v: &View<'_>) {
    let View {
        figure,
        study,
        results,
        fits,
        force_label,
        ..
    } = *v;
    c.x_label = "v0 / v_b".into();
    c.y_label = force_label.to_string();
    c.log_x = true;
    c.log_y = true;
    let weights: Vec<f64> = fits
        .iter()
        .filter_map(|f| f.points.first().map(|p| p.weight))
        .collect();
    let differ = weights.windows(2).any(|w| (w[0] / w[1] - 1.0).abs() > 1e-9);
    for (i, f) in fits.iter().enumerate() {
        let mut k = curve(
            &f.series,
            f.points
                .iter()
                .map(|p| (p.speed_ratio, p.force_mean, p.force_sd)),
            runs_of(results, i, |s| (s.speed_ratio, s.force)),
        );
        // Each series' own plateau M g (dotted, its colour) when
        // the series differ in it.
        if differ {
            k.plateau = f.points.first().map(|p| p.weight);
        }
        c.curves.push(k);
    }
    shade(c, fits);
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

pub(super) fn si(c: &mut Chart, v: &View<'_>) {
    let View {
        figure,
        study,
        results,
        fits,
        ..
    } = *v;
    let force = figure.plot == Plot::ForceSi;
    c.x_label = "v0 (m/s)".into();
    c.y_label = if force { "F_max (N)" } else { "t_max (s)" }.into();
    c.log_x = true;
    c.log_y = true;
    let mut through = None;
    for (i, (f, series)) in fits.iter().zip(&study.series).enumerate() {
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
            runs_of(results, i, |s| {
                let y = if force { s.f_max_raw } else { s.t_max_raw };
                (s.speed_ratio * g.vb, y)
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

pub(super) fn time(c: &mut Chart, v: &View<'_>) {
    let View { results, fits, .. } = *v;
    c.x_label = "v0 / v_b".into();
    c.y_label = "t_max v_b / D".into();
    c.log_x = true;
    c.log_y = true;
    for (i, f) in fits.iter().enumerate() {
        c.curves.push(curve(
            &f.series,
            f.points
                .iter()
                .map(|p| (p.speed_ratio, p.time_mean, p.time_sd)),
            runs_of(results, i, |s| (s.speed_ratio, s.time)),
        ));
    }
    shade(c, fits);
    c.slopes.push(Slope {
        label: "paper: −2/3".into(),
        slope: -2.0 / 3.0,
        through: anchor(fits, false),
        colour: 0,
    });
}

pub(super) fn force_vs_density(c: &mut Chart, v: &View<'_>) {
    let View {
        study,
        results,
        force_label,
        dim,
        ..
    } = *v;
    c.x_label = "σ_i / σ_g".into();
    c.y_label = format!("{force_label} at the top speed");
    c.log_x = true;
    c.log_y = true;
    let mut pts = Vec::new();
    let mut runs = Vec::new();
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
        runs.extend(f.iter().map(|y| (density, *y)));
        let (mean, sd) = scaling_fit::protocol::mean_sd(&f);
        pts.push((density, mean, sd));
    }
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    c.curves.push(curve(
        &format!("{dim}, at each series' top speed"),
        pts.into_iter(),
        runs,
    ));
}

/// `F_max/unit` at the speed nearest `v0/v_b = 0.1` (in log, within a
/// factor 2) against D/d, one curve per label prefix (up to the first
/// comma), every run shown.
pub(super) fn force_vs_size(c: &mut Chart, v: &View<'_>) {
    let View {
        study,
        results,
        force_label,
        ..
    } = *v;
    c.x_label = "D/d (intruder over smallest grain diameter)".into();
    c.y_label = format!("{force_label} at v0/v_b nearest 0.1 (×/÷ 2)");
    c.log_x = true;
    c.log_y = true;
    // Per label prefix: (D/d, mean, sd) points and every run's (D/d, F).
    type Group = (String, Vec<(f64, f64, f64)>, Vec<(f64, f64)>);
    let mut groups: Vec<Group> = Vec::new();
    for (series, done) in study.series.iter().zip(results) {
        let ok: Vec<_> = done
            .iter()
            .filter_map(|d| d.summary.as_ref().filter(|_| d.failure.is_none()))
            .collect();
        let distance = |s: f64| (s / 0.1).ln().abs();
        // A series with no run within a factor 2 of 0.1 (say only its
        // plateau speeds made yet) has no point here.
        let Some(at) = ok
            .iter()
            .map(|s| s.speed_ratio)
            .filter(|&s| distance(s) <= 2f64.ln() * (1.0 + 1e-9))
            .min_by(|a, b| distance(*a).total_cmp(&distance(*b)))
        else {
            continue;
        };
        let f: Vec<f64> = ok
            .iter()
            .filter(|s| s.speed_ratio == at)
            .map(|s| s.force)
            .collect();
        let scene = &series.scenes[0];
        let size = scene.intruder.diameter / scene.bed.sizes.smallest();
        let (mean, sd) = scaling_fit::protocol::mean_sd(&f);
        let prefix = series.label.split(',').next().unwrap_or("").to_string();
        let g = match groups.iter_mut().find(|g| g.0 == prefix) {
            Some(g) => g,
            None => {
                groups.push((prefix, Vec::new(), Vec::new()));
                groups.last_mut().expect("pushed")
            }
        };
        g.1.push((size, mean, sd));
        g.2.extend(f.iter().map(|y| (size, *y)));
    }
    for (label, mut pts, runs) in groups {
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        c.curves.push(curve(&label, pts.into_iter(), runs));
    }
}

pub(super) fn running(c: &mut Chart, v: &View<'_>) {
    let View { study, fits, .. } = *v;
    c.x_label = "v0 / v_b (window centre)".into();
    c.y_label = "local exponent d ln F_max / d ln v0 (and of t_max)".into();
    // A window of three single runs has one degree of freedom (t =
    // 12.7): the range is fixed so that the exponents stay readable.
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

pub(super) fn raw_over_smoothed(c: &mut Chart, v: &View<'_>) {
    let View { study, results, .. } = *v;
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

pub(super) fn exponent_map(c: &mut Chart, v: &View<'_>) {
    c.x_label = "bed prestress ρ_g g d / E*".into();
    exponent_against(c, v, |s| s.bed.density * s.bed.gravity / s.bed.law.modulus);
}

/// The fitted F_max exponent against D/d (the smallest grain diameter).
pub(super) fn exponent_vs_size(c: &mut Chart, v: &View<'_>) {
    c.x_label = "D/d (intruder over smallest grain diameter)".into();
    exponent_against(c, v, |s| s.intruder.diameter / s.bed.sizes.smallest());
}

/// The fitted F_max exponent with its interval against `x` of each
/// series' first scene, one curve per label prefix (up to the first comma),
/// with the paper's 4/3 and the shock and Poncelet slopes.
fn exponent_against(c: &mut Chart, v: &View<'_>, x: impl Fn(&intruder::ImpactSpec) -> f64) {
    let View { study, fits, .. } = *v;
    c.y_label = "fitted F_max exponent (95 % CI)".into();
    c.log_x = true;
    let mut forms: Vec<(String, Curve)> = Vec::new();
    for (series, f) in study.series.iter().zip(fits) {
        let (Some(ff), Some(scene)) = (&f.force, series.scenes.first()) else {
            continue;
        };
        let prestress = x(scene);
        let form = series.label.split(',').next().unwrap_or("").to_string();
        let entry = match forms.iter_mut().find(|x| x.0 == form) {
            Some(e) => e,
            None => {
                forms.push((
                    form.clone(),
                    Curve {
                        label: form.clone(),
                        style: Some(super::style_of(&form)),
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
    // Shock theory's slope for each force exponent drawn.
    let mut alphas: Vec<f64> = study
        .series
        .iter()
        .filter_map(|s| s.scenes.first().map(|x| x.bed.law.alpha))
        .collect();
    alphas.sort_by(f64::total_cmp);
    alphas.dedup();
    for a in alphas {
        let slope = 2.0 * a / (a + 1.0);
        c.hlines
            .push((slope, format!("shock, α = {a}: 2α/(α+1) = {slope:.3}")));
    }
    c.hlines.push((2.0, "Poncelet: 2".into()));
}

pub(super) fn boundary(c: &mut Chart, v: &View<'_>) {
    let View { study, results, .. } = *v;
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
        let stats = scaling_fit::protocol::mean_sd;
        let Some(reference) = by.last().map(|x| stats(&x.1).0) else {
            continue;
        };
        let runs = by
            .iter()
            .flat_map(|(w, f)| f.iter().map(move |y| (*w, y / reference)))
            .collect();
        c.curves.push(curve(
            &series.label,
            by.iter().map(|(w, f)| {
                let (m, sd) = stats(f);
                (*w, m / reference, sd / reference)
            }),
            runs,
        ));
    }
    c.hlines.push((1.0, "no dependence on the bed".into()));
}

/// Drawn as panels by `trace_panels`; as one chart: every trace.
pub(super) fn traces(c: &mut Chart, v: &View<'_>) {
    let View { study, results, .. } = *v;
    *c = trace_panels(study, results)
        .into_iter()
        .next()
        .unwrap_or_default();
}
