//! The fits of a results table: each series by the protocol of
//! [`scaling_fit::protocol`] (ensembles averaged, the plateau
//! `F_max < plateau_factor · M g` and speeds above `upper_speed` left out,
//! the running exponent beside the single one), for the raw early-stage
//! peak (the primary observable) and, beside it, the smoothed one.

use scaling_fit::protocol::{Rules, Run, SeriesFit, fit_series};
use serde::{Deserialize, Serialize};

use crate::table::Row;

/// Which extraction a fit is of.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Extraction {
    /// The raw early-stage peak.
    Raw,
    /// The smoothed early-stage peak.
    Smoothed,
}

/// The series labels of `rows`, in order of first appearance.
pub fn series_of(rows: &[Row]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for r in rows {
        if !out.contains(&r.series) {
            out.push(r.series.clone());
        }
    }
    out
}

/// The rows as the protocol's runs, in the groups.
pub fn runs(rows: &[Row], extraction: Extraction) -> Vec<Run> {
    rows.iter()
        .map(|r| {
            let (f, t) = match extraction {
                Extraction::Raw => (r.f_max_raw, r.t_max_raw),
                Extraction::Smoothed => (r.f_max_smooth, r.t_max_smooth),
            };
            Run {
                series: r.series.clone(),
                speed_ratio: r.speed_ratio,
                force: if extraction == Extraction::Raw {
                    r.force
                } else {
                    f / r.force_unit
                },
                time: if extraction == Extraction::Raw {
                    r.time
                } else {
                    t / r.time_unit
                },
                weight: r.weight / r.force_unit,
            }
        })
        .collect()
}

/// The fit of every series of `rows` (in order of first appearance).
pub fn fit_all(rows: &[Row], rules: &Rules, extraction: Extraction) -> Vec<SeriesFit> {
    let runs = runs(rows, extraction);
    series_of(rows)
        .iter()
        .map(|s| fit_series(s, &runs, rules))
        .collect()
}

/// The plateau rule in words, from the rules (the one place it is said).
pub fn plateau_rule(rules: &Rules) -> String {
    format!("F_max < {} M g", rules.plateau_factor)
}
