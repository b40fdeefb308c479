//! The plateau figure: `F_max/(M g)` against `v0/v_b`, the early-stage
//! peak of each series, and beside it the global maximum of its runs where
//! a run went past the early stage (`[stop] after_early`; otherwise the run
//! ends there and the two are one number), with the paper's plateau
//! `F_max = M g` and the fit rule's cut.

use super::figures::{View, curve};
use super::{Chart, Curve};

/// `(v0/v_b, mean, sd)` at each speed, and every run as `(v0/v_b, y)`.
type BySpeed = (Vec<(f64, f64, f64)>, Vec<(f64, f64)>);

/// [`BySpeed`] of `ratio` over `runs`.
fn by_speed(
    runs: &[&crate::store::RunSummary],
    ratio: impl Fn(&crate::store::RunSummary) -> f64,
) -> BySpeed {
    let mut speeds: Vec<f64> = runs.iter().map(|r| r.speed_ratio).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    let points = speeds
        .iter()
        .map(|&v| {
            let y: Vec<f64> = runs
                .iter()
                .filter(|r| r.speed_ratio == v)
                .map(|r| ratio(r))
                .collect();
            let (mean, sd) = scaling_fit::protocol::mean_sd(&y);
            (v, mean, sd)
        })
        .collect();
    let every = runs.iter().map(|r| (r.speed_ratio, ratio(r))).collect();
    (points, every)
}

pub(super) fn plateau(c: &mut Chart, v: &View<'_>) {
    let View { study, results, .. } = *v;
    c.x_label = "v0 / v_b".into();
    c.y_label = "F_max / (M g), early-stage peak".into();
    c.log_x = true;
    c.log_y = true;
    let mut curves: Vec<Curve> = Vec::new();
    for (series, done) in study.series.iter().zip(results) {
        let runs: Vec<&crate::store::RunSummary> = done
            .iter()
            .filter(|d| d.failure.is_none())
            .filter_map(|d| d.summary.as_ref())
            .collect();
        if runs.is_empty() {
            continue;
        }
        let (early, early_runs) = by_speed(&runs, |r| r.f_max_raw / r.weight);
        curves.push(curve(&series.label, early.into_iter(), early_runs));
        if runs
            .iter()
            .any(|r| r.f_max_global > r.f_max_raw * (1.0 + 1e-9))
        {
            let (global, global_runs) = by_speed(&runs, |r| r.f_max_global / r.weight);
            curves.push(curve(
                &format!("{}: global maximum", series.label),
                global.into_iter(),
                global_runs,
            ));
        }
    }
    if curves.iter().any(|k| k.label.ends_with(": global maximum")) {
        c.y_label = "F / (M g): early-stage peak and global maximum".into();
    }
    c.curves = curves;
    c.hlines
        .push((1.0, "F_max = M g (the paper's plateau)".into()));
    c.hlines.push((
        study.rules.plateau_factor,
        format!(
            "{} M g: below it a point is on the plateau (fit rule)",
            study.rules.plateau_factor
        ),
    ));
}
