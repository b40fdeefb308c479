//! Verdicts computed from the fitted 95 % intervals, never written in
//! advance: whether a study's series share one exponent, which series are
//! the same runs (counted once), and where the study and the paper differ.
//!
//! **Rules** (fixed before any exponent is read):
//! - Series *share* an exponent when one value lies in every series' 95 %
//!   interval, i.e. the largest lower bound is at most the smallest upper
//!   bound; otherwise the two series holding those bounds are named, their
//!   intervals being disjoint.
//! - The paper's value *agrees* with a series when it lies in that series'
//!   interval. A difference in the F_max exponent *holds under every rule*
//!   when the paper's value lies outside the interval of every fit rule of
//!   [`crate::sensitivity`] that gives one; otherwise the rules under which
//!   it lies inside are named.
//! - Two series are *the same* when their scenes hash alike (the same runs);
//!   such series are counted once, under the first study that has them.

use std::fmt::Write as _;

use scaling_fit::PowerLawFit;
use scaling_fit::protocol::SeriesFit;

use crate::report::Section;
use crate::sensitivity::{Sensitivity, series_sensitivity};

/// Where `paper` lies against `ci`.
pub fn side(ci: [f64; 2], paper: f64) -> &'static str {
    if !(ci[0].is_finite() && ci[1].is_finite()) {
        "no interval"
    } else if paper < ci[0] {
        "below the interval"
    } else if paper > ci[1] {
        "above the interval"
    } else {
        "inside"
    }
}

fn ci(f: &PowerLawFit) -> String {
    format!(
        "{:.3} [{:.3}, {:.3}]",
        f.exponent, f.exponent_ci95[0], f.exponent_ci95[1]
    )
}

/// Whether the labelled fits share one exponent (see the module's rules),
/// in a sentence, with how many intervals hold `paper`.
pub fn shared_exponent(fits: &[(&str, &PowerLawFit)], what: &str, paper: &str, p: f64) -> String {
    let fits: Vec<&(&str, &PowerLawFit)> = fits
        .iter()
        .filter(|(_, f)| f.exponent_ci95.iter().all(|x| x.is_finite()))
        .collect();
    let holding = fits
        .iter()
        .filter(|(_, f)| side(f.exponent_ci95, p) == "inside")
        .count();
    let tally = format!("{paper} lies in {holding} of {} intervals", fits.len());
    match fits.as_slice() {
        [] => format!("{what}: no series has an interval."),
        [(label, f)] => format!("{what}: one series, {label} {}; {tally}.", ci(f)),
        _ => {
            // The series with the largest lower bound and the one with the
            // smallest upper bound: disjoint exactly when lo > hi.
            let upper = fits
                .iter()
                .max_by(|a, b| a.1.exponent_ci95[0].total_cmp(&b.1.exponent_ci95[0]))
                .expect("non-empty");
            let lower = fits
                .iter()
                .min_by(|a, b| a.1.exponent_ci95[1].total_cmp(&b.1.exponent_ci95[1]))
                .expect("non-empty");
            let (lo, hi) = (upper.1.exponent_ci95[0], lower.1.exponent_ci95[1]);
            let range = fits
                .iter()
                .map(|x| x.1.exponent)
                .fold([f64::INFINITY, f64::NEG_INFINITY], |r, e| {
                    [r[0].min(e), r[1].max(e)]
                });
            if lo <= hi {
                format!(
                    "{what}: no difference resolved — every one of the {} intervals holds [{lo:.3}, {hi:.3}] (exponents {:.3} … {:.3}); {tally}.",
                    fits.len(),
                    range[0],
                    range[1]
                )
            } else {
                format!(
                    "{what}: the series differ — {} {} and {} {} have disjoint intervals (exponents {:.3} … {:.3} over {} series); {tally}.",
                    lower.0,
                    ci(lower.1),
                    upper.0,
                    ci(upper.1),
                    range[0],
                    range[1],
                    fits.len()
                )
            }
        }
    }
}

/// The answer line of a fitted study: [`shared_exponent`] for F_max and
/// for t_max over its series.
pub fn answer(fits: &[SeriesFit]) -> String {
    let force: Vec<(&str, &PowerLawFit)> = fits
        .iter()
        .filter_map(|f| f.force.as_ref().map(|x| (f.series.as_str(), x)))
        .collect();
    let time: Vec<(&str, &PowerLawFit)> = fits
        .iter()
        .filter_map(|f| f.time.as_ref().map(|x| (f.series.as_str(), x)))
        .collect();
    format!(
        "{} {}",
        shared_exponent(&force, "F_max exponent", "4/3", 4.0 / 3.0),
        shared_exponent(&time, "t_max exponent", "−2/3", -2.0 / 3.0)
    )
}

/// One series counted once: where it is first reported, its fit, and the
/// other studies' labels for the same runs.
pub struct Distinct<'a> {
    /// The study that reports it.
    pub study: &'a str,
    /// Its label there.
    pub series: &'a str,
    /// Its fit.
    pub fit: &'a SeriesFit,
    /// `(study, label)` of the series with the same runs.
    pub also: Vec<(&'a str, &'a str)>,
    /// The section and series index it came from.
    pub at: (usize, usize),
}

/// The fitted series of `sections`, each set of runs once (in order of
/// first appearance).
pub fn distinct(sections: &[Section]) -> Vec<Distinct<'_>> {
    let mut out: Vec<(Vec<String>, Distinct<'_>)> = Vec::new();
    for (k, sec) in sections.iter().enumerate() {
        if !sec.study.fitted {
            continue;
        }
        for (j, series) in sec.study.series.iter().enumerate() {
            let Some(fit) = sec.fits.iter().find(|f| f.series == series.label) else {
                continue;
            };
            let mut key: Vec<String> = series.scenes.iter().map(crate::run::scene_hash).collect();
            key.sort();
            match out.iter_mut().find(|(k, _)| *k == key) {
                Some((_, d)) => d.also.push((&sec.study.name, &series.label)),
                None => out.push((
                    key,
                    Distinct {
                        study: &sec.study.name,
                        series: &series.label,
                        fit,
                        also: Vec::new(),
                        at: (k, j),
                    },
                )),
            }
        }
    }
    out.into_iter().map(|(_, d)| d).collect()
}

/// The sensitivity of a distinct series (its study's rows and rules).
fn sensitivity_of(sections: &[Section], d: &Distinct<'_>) -> Sensitivity {
    let sec = &sections[d.at.0];
    let rows: Vec<crate::table::Row> = sec
        .study
        .series
        .iter()
        .zip(&sec.results)
        .filter(|(s, _)| s.label == d.series)
        .flat_map(|(s, done)| {
            done.iter()
                .filter_map(|o| o.finished())
                .map(|r| crate::table::Row::of(&s.label, r))
        })
        .collect();
    series_sensitivity(&rows, d.series, &sec.study.rules)
}

/// The fit rules whose interval holds `x` (primary, (a), (b), (c)).
pub fn rules_holding(s: &Sensitivity, x: f64) -> Vec<&'static str> {
    [
        ("primary", s.primary.map(|e| e.ci95)),
        ("(a)", s.overlap_cut.map(|e| e.ci95)),
        ("(b)", s.fixed_window.map(|e| e.ci95)),
        ("(c)", s.local.map(|l| l.1.ci95)),
    ]
    .into_iter()
    .filter_map(|(name, c)| c.filter(|c| side(*c, x) == "inside").map(|_| name))
    .collect()
}

/// "Where this study and the paper differ": each distinct series whose
/// interval leaves out the paper's exponent, with whether the difference
/// survives every fit rule, then the plateau against `F_max ≈ M g`
/// (`plateau`: `(label, F_max/(M g))` at each series' slowest speed).
pub fn differences(sections: &[Section], plateau: &[(String, f64)]) -> String {
    let mut s = String::from("## Where this study and the paper differ\n\n");
    let series = distinct(sections);
    let mut lines = Vec::new();
    for d in &series {
        let name = format!("{} / {}", d.study, d.series);
        if let Some(f) = &d.fit.force {
            let where_ = side(f.exponent_ci95, 4.0 / 3.0);
            if where_ != "inside" && where_ != "no interval" {
                let holding = rules_holding(&sensitivity_of(sections, d), 4.0 / 3.0);
                let robust = if holding.is_empty() {
                    "outside the interval of every fit rule: the difference holds under every rule"
                        .to_string()
                } else {
                    format!(
                        "inside the interval under {}: the difference depends on the fit rule",
                        holding.join(", ")
                    )
                };
                lines.push(format!(
                    "- **{name}**: F_max exponent {}, 4/3 lies {where_}; 4/3 is {robust}.",
                    ci(f)
                ));
            }
        }
        if let Some(t) = &d.fit.time {
            let where_ = side(t.exponent_ci95, -2.0 / 3.0);
            if where_ != "inside" && where_ != "no interval" {
                lines.push(format!(
                    "- **{name}**: t_max exponent {}, −2/3 lies {where_} (primary rule).",
                    ci(t)
                ));
            }
        }
    }
    if lines.is_empty() {
        let _ = writeln!(
            s,
            "- No series' interval leaves out 4/3 (F_max) or −2/3 (t_max)."
        );
    }
    for l in &lines {
        let _ = writeln!(s, "{l}");
    }
    if !plateau.is_empty() {
        let within = plateau
            .iter()
            .filter(|(_, r)| (0.5..=2.0).contains(r))
            .count();
        let (lo, hi) = plateau
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (_, r)| {
                (a.min(*r), b.max(*r))
            });
        let _ = writeln!(
            s,
            "- **The plateau** (the paper: F_max ≈ M g at the slowest speeds): F_max/(M g) at each series' slowest speed runs from {lo:.2} to {hi:.2}; within a factor 2 of M g for {within} of {} series.",
            plateau.len()
        );
    }
    let _ = writeln!(
        s,
        "\nCounted once: {} distinct fitted series ({} labels name runs another study reports too). Checked before a difference is reported: its robustness to the fit rule (above, from the sensitivity table), the bed's size (the boundary study), the time step (`TRADEOFF.md`), and the engine against LAMMPS on one bed (`cargo xtask lammps-impact`, `cargo xtask bench --vs-lammps`).",
        series.len(),
        series.iter().map(|d| d.also.len()).sum::<usize>()
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fit(e: f64, lo: f64, hi: f64) -> PowerLawFit {
        PowerLawFit {
            exponent: e,
            exponent_se: 0.0,
            exponent_ci95: [lo, hi],
            prefactor: 1.0,
            log_prefactor_se: 0.0,
            used: 5,
            excluded: Vec::new(),
            rms_log_residual: 0.0,
        }
    }

    #[test]
    fn overlapping_intervals_share_an_exponent() {
        let (a, b) = (fit(1.2, 1.1, 1.3), fit(1.28, 1.25, 1.4));
        let s = shared_exponent(&[("a", &a), ("b", &b)], "F", "4/3", 4.0 / 3.0);
        assert!(s.contains("no difference resolved"), "{s}");
        assert!(s.contains("[1.250, 1.300]"), "{s}");
        assert!(s.contains("4/3 lies in 1 of 2 intervals"), "{s}");
    }

    #[test]
    fn disjoint_intervals_name_the_two_series() {
        let (a, b, c) = (
            fit(1.15, 1.06, 1.24),
            fit(1.41, 1.30, 1.57),
            fit(1.2, 1.1, 1.45),
        );
        let s = shared_exponent(&[("a", &a), ("b", &b), ("c", &c)], "F", "4/3", 4.0 / 3.0);
        assert!(s.contains("the series differ"), "{s}");
        assert!(s.contains("a 1.150 [1.060, 1.240] and b 1.410"), "{s}");
        assert!(s.contains("2 of 3"), "{s}");
    }

    #[test]
    fn sides_of_an_interval() {
        assert_eq!(side([1.0, 2.0], 0.5), "below the interval");
        assert_eq!(side([1.0, 2.0], 2.5), "above the interval");
        assert_eq!(side([1.0, 2.0], 1.0), "inside");
        assert_eq!(side([f64::NAN, 2.0], 1.0), "no interval");
    }
}
