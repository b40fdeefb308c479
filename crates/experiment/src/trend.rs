//! How the exponent moves with the intruder's size `D/d`, in sentences
//! computed from the 95 % intervals (the D/d study's answer).
//!
//! **Rules** (fixed before any exponent of the D/d study was read):
//! - A *family* is the series whose labels share the text before the first
//!   comma (`"prestress fixed, D = 14 d"` → `"prestress fixed"`), ordered by
//!   `D/d` (intruder diameter over the smallest grain diameter).
//! - A *step* from one size to the next *rises* (or *falls*) when the two
//!   intervals are disjoint, the larger size's above (below); otherwise no
//!   change is resolved.
//! - At the largest size the exponent *passes* the paper's value when the
//!   whole interval lies above it, *stays below* it when below, and
//!   *reaches* it when the interval holds it. It *keeps growing* when the
//!   last step rises.
//! - The exponent *no longer moves* from the smallest size `s` such that
//!   the intervals of `s` and of every larger size share one value (the
//!   largest lower bound is at most the smallest upper bound), with at
//!   least two sizes in that tail; otherwise no such size was reached.
//! - Each family is read twice: the primary fit and the local exponent
//!   nearest `v0/v_b = 0.1` (rule (c) of [`crate::sensitivity`]).
//! - The α dependence at a size: the series of one dimension and gravity
//!   at that size with different force exponents α *differ* when their
//!   intervals share no value. It is a *small-D effect* when it is
//!   resolved at the smallest such size and not at the largest.

use std::fmt::Write as _;

use crate::report::Section;
use crate::sensitivity::series_sensitivity;

/// One exponent at one size.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Point {
    /// `D/d`.
    pub size: f64,
    /// The exponent.
    pub exponent: f64,
    /// Its 95 % interval.
    pub ci95: [f64; 2],
}

/// A step from one size to the next.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Step {
    /// Disjoint intervals, the larger size's above.
    Rises,
    /// Disjoint intervals, the larger size's below.
    Falls,
    /// The intervals overlap.
    Unresolved,
}

/// The step from `a` to `b`.
pub fn step(a: &Point, b: &Point) -> Step {
    if b.ci95[0] > a.ci95[1] {
        Step::Rises
    } else if b.ci95[1] < a.ci95[0] {
        Step::Falls
    } else {
        Step::Unresolved
    }
}

/// Whether the intervals share one value.
pub fn share(cis: &[[f64; 2]]) -> bool {
    let lo = cis.iter().map(|c| c[0]).fold(f64::NEG_INFINITY, f64::max);
    let hi = cis.iter().map(|c| c[1]).fold(f64::INFINITY, f64::min);
    lo <= hi
}

/// The smallest size from which every interval shares one value, with at
/// least two sizes in that tail (`points` ordered by size).
pub fn settled_from(points: &[Point]) -> Option<f64> {
    let n = points.len();
    (0..n.saturating_sub(1))
        .find(|&k| share(&points[k..].iter().map(|p| p.ci95).collect::<Vec<_>>()))
        .map(|k| points[k].size)
}

fn size(x: f64) -> String {
    format!("{}", (x * 100.0).round() / 100.0)
}

/// The sentence for one family (`points` with finite intervals, ordered by
/// size) against the paper's value `paper` (named `paper_name`).
pub fn family_sentence(
    label: &str,
    what: &str,
    points: &[Point],
    paper_name: &str,
    paper: f64,
) -> String {
    let Some(last) = points.last() else {
        return format!("{label}, {what}: no size has an interval.");
    };
    let values: Vec<String> = points
        .iter()
        .map(|p| {
            format!(
                "{:.3} [{:.3}, {:.3}] at D/d = {}",
                p.exponent,
                p.ci95[0],
                p.ci95[1],
                size(p.size)
            )
        })
        .collect();
    let at_last = if last.ci95[0] > paper {
        format!("passes {paper_name}")
    } else if last.ci95[1] < paper {
        format!("stays below {paper_name}")
    } else {
        format!("reaches {paper_name} (inside the interval)")
    };
    let steps: Vec<String> = points
        .windows(2)
        .map(|w| {
            let word = match step(&w[0], &w[1]) {
                Step::Rises => "rises",
                Step::Falls => "falls",
                Step::Unresolved => "no change resolved",
            };
            format!("{} → {}: {word}", size(w[0].size), size(w[1].size))
        })
        .collect();
    let growing = points
        .windows(2)
        .last()
        .is_some_and(|w| step(&w[0], &w[1]) == Step::Rises);
    let settled = match settled_from(points) {
        Some(s) => format!(
            "it no longer moves within the intervals from D/d = {}",
            size(s)
        ),
        None if points.len() < 2 => "one size only: no trend".to_string(),
        None => "no D/d was reached beyond which it stops moving".to_string(),
    };
    format!(
        "{label}, {what}: {}; at the largest D/d = {} it {at_last}{}; steps {}; {settled}.",
        values.join(", "),
        size(last.size),
        if growing { " and keeps growing" } else { "" },
        if steps.is_empty() {
            "none".to_string()
        } else {
            steps.join(", ")
        },
    )
}

/// `D/d` of a scene.
fn size_of(s: &intruder::ImpactSpec) -> f64 {
    s.intruder.diameter / s.bed.sizes.smallest()
}

/// The D/d answer of a study (see the module's rules): each family under
/// the primary fit and the local exponent, then the α dependence per size.
pub fn size_answer(sec: &Section) -> String {
    let rows = sec.rows();
    // Per family: (label, primary points, local points).
    type Family = (String, Vec<Point>, Vec<Point>);
    let mut families: Vec<Family> = Vec::new();
    for (series, fit) in sec.study.series.iter().zip(&sec.fits) {
        let Some(scene) = series.scenes.first() else {
            continue;
        };
        let x = size_of(scene);
        let name = series.label.split(',').next().unwrap_or("").to_string();
        let k = match families.iter().position(|f| f.0 == name) {
            Some(k) => k,
            None => {
                families.push((name, Vec::new(), Vec::new()));
                families.len() - 1
            }
        };
        if let Some(f) = fit
            .force
            .as_ref()
            .filter(|f| f.exponent_ci95.iter().all(|c| c.is_finite()))
        {
            families[k].1.push(Point {
                size: x,
                exponent: f.exponent,
                ci95: f.exponent_ci95,
            });
        }
        let local = series_sensitivity(&rows, &series.label, &sec.study.rules).local;
        if let Some((_, e)) = local.filter(|(_, e)| e.ci95.iter().all(|c| c.is_finite())) {
            families[k].2.push(Point {
                size: x,
                exponent: e.value,
                ci95: e.ci95,
            });
        }
    }
    let mut s = String::from(
        "**How the exponent moves with D/d** (computed from the 95 % intervals, `experiment::trend`; rules in its docs):\n\n",
    );
    for (name, primary, local) in &mut families {
        for v in [&mut *primary, &mut *local] {
            v.sort_by(|a, b| a.size.total_cmp(&b.size));
        }
        let _ = writeln!(
            s,
            "- {}",
            family_sentence(name, "fitted F_max exponent", primary, "4/3", 4.0 / 3.0)
        );
        let _ = writeln!(
            s,
            "- {}",
            family_sentence(
                name,
                "local exponent nearest v0/v_b = 0.1",
                local,
                "4/3",
                4.0 / 3.0
            )
        );
    }
    s.push_str(&alpha_answer(sec));
    s
}

/// The α dependence at each size where series of one dimension and gravity
/// differ only in α.
fn alpha_answer(sec: &Section) -> String {
    // (dimension, size, gravity) → [(α, label, interval)].
    type Group = ((u8, f64, f64), Vec<(f64, String, [f64; 2])>);
    let mut groups: Vec<Group> = Vec::new();
    for (series, fit) in sec.study.series.iter().zip(&sec.fits) {
        let (Some(scene), Some(f)) = (series.scenes.first(), fit.force.as_ref()) else {
            continue;
        };
        if !f.exponent_ci95.iter().all(|c| c.is_finite()) {
            continue;
        }
        let key = (scene.bed.dimension, size_of(scene), scene.bed.gravity);
        let same = |k: &(u8, f64, f64)| {
            k.0 == key.0 && (k.1 / key.1 - 1.0).abs() < 1e-9 && (k.2 / key.2 - 1.0).abs() < 1e-9
        };
        let entry = (scene.bed.law.alpha, series.label.clone(), f.exponent_ci95);
        match groups.iter_mut().find(|g| same(&g.0)) {
            Some(g) => {
                if !g.1.iter().any(|x| x.0 == entry.0) {
                    g.1.push(entry);
                }
            }
            None => groups.push((key, vec![entry])),
        }
    }
    groups.retain(|g| g.1.len() >= 2);
    groups.sort_by(|a, b| a.0.1.total_cmp(&b.0.1));
    if groups.is_empty() {
        return String::new();
    }
    let mut s = String::new();
    let mut resolved = Vec::new();
    for ((_, x, _), members) in &groups {
        let cis: Vec<[f64; 2]> = members.iter().map(|m| m.2).collect();
        let differ = !share(&cis);
        resolved.push((*x, differ));
        let list: Vec<String> = members
            .iter()
            .map(|(a, _, c)| format!("α = {a}: [{:.3}, {:.3}]", c[0], c[1]))
            .collect();
        let _ = writeln!(
            s,
            "- α at D/d = {}: {} ({})",
            size(*x),
            if differ {
                "the α series differ (no value in every interval)"
            } else {
                "no α dependence resolved (one value lies in every interval)"
            },
            list.join("; ")
        );
    }
    let (first, last) = (resolved[0], resolved[resolved.len() - 1]);
    let verdict = if resolved.len() < 2 {
        "one size only: whether it is a small-D effect is not answered".to_string()
    } else if first.1 && !last.1 {
        format!(
            "the α dependence is a small-D effect within these intervals: resolved at D/d = {}, not at {}",
            size(first.0),
            size(last.0)
        )
    } else if last.1 {
        format!(
            "the α dependence is not a small-D effect here: it is still resolved at the largest D/d = {}",
            size(last.0)
        )
    } else {
        "no α dependence is resolved at the smallest D/d, so none to outgrow".to_string()
    };
    let _ = writeln!(s, "- Is the α dependence a small-D effect? {verdict}.");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(size: f64, e: f64, lo: f64, hi: f64) -> Point {
        Point {
            size,
            exponent: e,
            ci95: [lo, hi],
        }
    }

    #[test]
    fn a_rising_exponent_keeps_growing_and_never_settles() {
        let pts = [
            p(7.0, 1.15, 1.1, 1.2),
            p(14.0, 1.3, 1.25, 1.35),
            p(28.0, 1.5, 1.45, 1.55),
        ];
        let s = family_sentence("f", "fit", &pts, "4/3", 4.0 / 3.0);
        assert!(s.contains("passes 4/3 and keeps growing"), "{s}");
        assert!(s.contains("7 → 14: rises"), "{s}");
        assert!(s.contains("no D/d was reached"), "{s}");
        assert_eq!(settled_from(&pts), None);
    }

    #[test]
    fn an_exponent_that_levels_off_names_the_size() {
        let pts = [
            p(7.0, 1.15, 1.1, 1.2),
            p(14.0, 1.3, 1.25, 1.38),
            p(28.0, 1.34, 1.3, 1.4),
        ];
        assert_eq!(settled_from(&pts), Some(14.0));
        let s = family_sentence("f", "fit", &pts, "4/3", 4.0 / 3.0);
        assert!(s.contains("reaches 4/3"), "{s}");
        assert!(s.contains("14 → 28: no change resolved"), "{s}");
        assert!(s.contains("from D/d = 14"), "{s}");
        assert!(!s.contains("keeps growing"), "{s}");
    }

    #[test]
    fn steps_and_sharing_follow_the_intervals() {
        let (a, b) = (p(1.0, 1.0, 0.9, 1.1), p(2.0, 0.7, 0.6, 0.8));
        assert_eq!(step(&a, &b), Step::Falls);
        assert_eq!(step(&b, &a), Step::Rises);
        assert_eq!(step(&a, &a), Step::Unresolved);
        assert!(share(&[[0.0, 1.0], [1.0, 2.0]]));
        assert!(!share(&[[0.0, 1.0], [1.1, 2.0]]));
        let s = family_sentence("f", "fit", &[p(7.0, 1.2, 1.1, 1.25)], "4/3", 4.0 / 3.0);
        assert!(
            s.contains("stays below 4/3") && s.contains("one size only"),
            "{s}"
        );
    }
}
