//! The report's text (Markdown): each figure embedded, the runs behind it,
//! the fitted exponents with 95 % intervals beside the paper's, and plain
//! sentences generated from those numbers (never edited by hand).

use std::fmt::Write as _;

use scaling_fit::PowerLawFit;
use scaling_fit::protocol::{Rules, SeriesFit};

use crate::Results;
use crate::study::{Figure, Study};

/// One study's part of the report.
pub struct Section {
    /// The study.
    pub study: Study,
    /// Its runs.
    pub results: Results,
    /// Its fits, one per series.
    pub fits: Vec<SeriesFit>,
    /// The figures drawn.
    pub figures: Vec<Figure>,
}

impl Section {
    /// The results-table rows of its finished runs, labelled by series.
    pub fn rows(&self) -> Vec<crate::table::Row> {
        self.study
            .series
            .iter()
            .zip(&self.results)
            .flat_map(|(series, done)| {
                done.iter()
                    .filter_map(|o| o.finished())
                    .map(|r| crate::table::Row::of(&series.label, r))
            })
            .collect()
    }
}

fn ci(f: &PowerLawFit) -> String {
    format!(
        "{:.3} ± {:.3} [{:.3}, {:.3}]",
        f.exponent, f.exponent_se, f.exponent_ci95[0], f.exponent_ci95[1]
    )
}

/// Where `paper` lies against the interval of `f`, in words
/// ([`crate::verdict::side`]).
fn verdict(f: &PowerLawFit, paper: f64) -> &'static str {
    match crate::verdict::side(f.exponent_ci95, paper) {
        "below the interval" => "paper's value below the CI",
        "above the interval" => "paper's value above the CI",
        other => other,
    }
}

/// A figure outside the studies, with its own description.
pub struct Extra {
    /// File stem.
    pub id: String,
    /// Title.
    pub title: String,
    /// What produced it.
    pub text: String,
}

/// What the runs cost: their own wall times (a run read back from the
/// store keeps the time it took when it was made), with this call's.
pub fn cost(sections: &[Section], seconds: f64) -> String {
    let (mut w2, mut w3, mut n2, mut n3) = (0.0, 0.0, 0usize, 0usize);
    for sec in sections {
        for done in &sec.results {
            for r in done.iter().filter_map(|d| d.summary.as_ref()) {
                if r.scene.bed.dimension == 2 {
                    w2 += r.wall_seconds;
                    n2 += 1;
                } else {
                    w3 += r.wall_seconds;
                    n3 += 1;
                }
            }
        }
    }
    format!(
        "**Cost.** The {n2} 2D runs took {w2:.0} s and the {n3} 3D runs {w3:.0} s of wall time when they were made (the beds' making not included); this call took {seconds:.0} s, reading finished runs back from the store.\n"
    )
}

/// The measurement protocol, from the rules in force.
pub fn protocol(rules: &Rules) -> String {
    format!(
        "## Measurement protocol (fixed before any exponent was looked at)\n\n- **F_max** is the largest raw grain force on the intruder in the early stage: from first contact until the intruder has sunk D/2 below its first-contact height, or until the force averaged over two grain contact times has stayed below half its running maximum for twice the time to that maximum (once that maximum has reached M g), whichever comes first (`intruder::early`). **t_max** is its time after first contact. The run ends there; the largest force of the whole run (the global maximum) is reported beside it.\n- The smoothed peak (centred moving average over two grain contact times) is reported beside the raw one; the raw/smoothed figure shows where smoothing would bias fast impacts.\n- **Fits** (`scaling_fit::protocol`): runs at one speed (lateral positions) are averaged, with their sample sd as the error bar; points with mean {} (the plateau) and with v0/v_b > {} are excluded; F_max/unit and t_max v_b/D are fitted by least squares on the logs of the means, with a seeded pairs-bootstrap 95 % interval ({} resamples). The running exponent is the least-squares slope over every {} adjacent speeds (all runs, plateau included), with a t-interval.\n- Time step: the scene's `dt_fraction` of the grain contact time at v0 (1/50 unless a study sets it); stability: a run stops as unstable on an overlap above one smaller diameter (a pass-through), a non-finite value, or an energy rise above 10 % of the input.\n",
        crate::fit::plateau_rule(rules),
        rules.upper_speed,
        rules.bootstrap,
        rules.window
    ) + &format!(
        "- **Alternative fit rules**, declared before they were run, to show which conclusions depend on the rule (`experiment::sensitivity`): (a) only runs whose largest overlap stayed below {} d and whose F_max is above {} M g; (b) the fixed window {} ≤ v0/v_b ≤ {}, no plateau rule; (c) the local exponent of the running fit nearest v0/v_b = {}; (d) the primary fit again without each of its speeds in turn, giving the range of the exponent.\n",
        crate::sensitivity::OVERLAP_CUT,
        crate::sensitivity::WEIGHT_CUT,
        crate::sensitivity::WINDOW.0,
        crate::sensitivity::WINDOW.1,
        crate::sensitivity::LOCAL_AT,
    )
}

/// The F_max exponent of every fitted series under the primary rule and
/// each alternative (see [`crate::sensitivity`]), with whether 4/3 lies in
/// every interval.
pub fn sensitivity(sections: &[Section]) -> String {
    use crate::sensitivity::{Exponent, inside_every, series_sensitivity};
    let mut s = String::from(
        "## How the exponent depends on the fit rule\n\n| study | series | primary | (a) overlap < 0.3 d, F_max > 10 M g | (b) 0.02–0.3 v_b | (c) local, nearest 0.1 v_b | (d) leave one speed out | 4/3 in every interval |\n|---|---|---|---|---|---|---|---|\n",
    );
    let cell = |e: &Option<Exponent>| match e {
        Some(e) if e.ci95[0].is_finite() => {
            format!(
                "{:.3} [{:.3}, {:.3}] ({})",
                e.value, e.ci95[0], e.ci95[1], e.used
            )
        }
        Some(e) => format!("{:.3} ({})", e.value, e.used),
        None => "no fit".into(),
    };
    for sec in sections.iter().filter(|x| x.study.fitted) {
        let rows = sec.rows();
        for series in &sec.study.series {
            let x = series_sensitivity(&rows, &series.label, &sec.study.rules);
            let local = x
                .local
                .map(|(at, e)| format!("{} at {at:.3}", cell(&Some(e))))
                .unwrap_or_else(|| "none".into());
            let loo = x
                .leave_one_out
                .map(|[a, b]| format!("{a:.3} … {b:.3}"))
                .unwrap_or_else(|| "–".into());
            let every = match inside_every(&x, 4.0 / 3.0) {
                Some(true) => "yes",
                Some(false) => "no",
                None => "no interval",
            };
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {local} | {loo} | {every} |",
                sec.study.name,
                series.label,
                cell(&x.primary),
                cell(&x.overlap_cut),
                cell(&x.fixed_window),
            );
        }
    }
    s.push_str("\nIn brackets the 95 % interval, in parentheses the points (or, for (c), the runs) behind it.\n");
    s
}

/// The exponent table of the fitted studies and the sentences derived from
/// it: how many intervals hold the paper's values, each series that
/// disagrees, the plateau, and the runs that failed.
pub fn exponents(sections: &[Section]) -> String {
    let mut s = String::new();
    // The exponent table.
    let _ = writeln!(s, "## Fitted exponents against the paper's\n");
    let _ = writeln!(
        s,
        "| study | series | points used | F_max exponent ± se [95 % CI] | paper's 4/3 | t_max exponent ± se [95 % CI] | paper's −2/3 |\n|---|---|---:|---|---|---|---|"
    );
    let mut sentences = Vec::new();
    let distinct = crate::verdict::distinct(sections);
    // A label naming runs another study reports: the first one's.
    let same_as = |study: &str, series: &str| {
        distinct
            .iter()
            .find(|d| d.also.contains(&(study, series)))
            .map(|d| format!("{} / {}", d.study, d.series))
    };
    for sec in sections.iter().filter(|x| x.study.fitted) {
        for f in &sec.fits {
            if let Some(first) = same_as(&sec.study.name, &f.series) {
                let _ = writeln!(
                    s,
                    "| {} | {} | | the same runs as {first} (counted there) | | | |",
                    sec.study.name, f.series
                );
                continue;
            }
            match (&f.force, &f.time) {
                (Some(ff), Some(tf)) => {
                    let _ = writeln!(
                        s,
                        "| {} | {} | {} | {} | {} | {} | {} |",
                        sec.study.name,
                        f.series,
                        ff.used,
                        ci(ff),
                        verdict(ff, 4.0 / 3.0),
                        ci(tf),
                        verdict(tf, -2.0 / 3.0)
                    );
                    sentences.push((
                        sec.study.name.clone(),
                        f.series.clone(),
                        ff.exponent,
                        verdict(ff, 4.0 / 3.0),
                        tf.exponent,
                        verdict(tf, -2.0 / 3.0),
                    ));
                }
                _ => {
                    let _ = writeln!(
                        s,
                        "| {} | {} | – | no fit: {} | | | |",
                        sec.study.name,
                        f.series,
                        f.error.as_deref().unwrap_or("?")
                    );
                }
            }
        }
    }
    let _ = writeln!(s, "\n## What agrees and what does not\n");
    let inside_f = sentences.iter().filter(|x| x.3 == "inside").count();
    let inside_t = sentences.iter().filter(|x| x.5 == "inside").count();
    let _ = writeln!(
        s,
        "- 4/3 lies inside the 95 % interval of the F_max exponent for {inside_f} of {} distinct series, and −2/3 inside that of t_max for {inside_t} of {} (a series whose runs another study reports too is counted once).",
        sentences.len(),
        sentences.len()
    );
    for (study, series, fe, fv, te, tv) in &sentences {
        if *fv != "inside" || *tv != "inside" {
            let _ = writeln!(
                s,
                "- {study} / {series}: F_max exponent {fe:.3} (4/3: {fv}), t_max exponent {te:.3} (−2/3: {tv})."
            );
        }
    }
    s.push_str(&plateau(sections));
    s.push_str(&failures(sections));
    s
}

/// `(study / series, F_max/(M g))` at each distinct fitted series' slowest
/// speed (the paper: F_max ≈ M g there), each set of runs once.
pub fn plateau_ratios(sections: &[Section]) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    for d in crate::verdict::distinct(sections) {
        let done = &sections[d.at.0].results[d.at.1];
        let runs: Vec<_> = done
            .iter()
            .filter(|d| d.failure.is_none())
            .filter_map(|d| d.summary.as_ref())
            .collect();
        let Some(slowest) = runs.iter().map(|r| r.speed_ratio).reduce(f64::min) else {
            continue;
        };
        let at: Vec<f64> = runs
            .iter()
            .filter(|r| r.speed_ratio <= slowest * (1.0 + 1e-9))
            .map(|r| r.f_max_raw / r.weight)
            .collect();
        let mean = at.iter().sum::<f64>() / at.len() as f64;
        out.push((format!("{} / {}", d.study, d.series), mean));
    }
    out
}

/// [`plateau_ratios`] as one sentence.
fn plateau(sections: &[Section]) -> String {
    let plateau: Vec<String> = plateau_ratios(sections)
        .iter()
        .map(|(name, r)| format!("{name} {r:.2}"))
        .collect();
    if plateau.is_empty() {
        return String::new();
    }
    format!(
        "- F_max/(M g) at each series' slowest speed (the paper's plateau is F_max ≈ M g): {}.\n",
        plateau.join("; ")
    )
}

/// The runs that failed, each with its reason.
fn failures(sections: &[Section]) -> String {
    let mut s = String::new();
    let failures: Vec<String> = sections
        .iter()
        .flat_map(|sec| {
            sec.study
                .series
                .iter()
                .zip(&sec.results)
                .flat_map(move |(series, done)| {
                    done.iter().zip(&series.scenes).filter_map(move |(d, sc)| {
                        d.failure.as_ref().map(|f| {
                            format!(
                                "{} / {} at v0/v_b = {:.3e}: {f}",
                                sec.study.name,
                                series.label,
                                sc.intruder.speed / sc.vb()
                            )
                        })
                    })
                })
        })
        .collect();
    let skipped: Vec<String> = sections
        .iter()
        .filter_map(|sec| {
            let n = sec.results.iter().flatten().filter(|o| o.skipped).count();
            (n > 0).then(|| format!("{n} runs of `{}`", sec.study.name))
        })
        .collect();
    if !skipped.is_empty() {
        let _ = writeln!(
            s,
            "- Not made yet, and left out of every fit and figure (not in the store when this report was written): {}.",
            skipped.join(", ")
        );
    }
    if failures.is_empty() {
        let _ = writeln!(
            s,
            "- Every run {}completed.",
            if skipped.is_empty() { "" } else { "made " }
        );
    } else {
        let _ = writeln!(s, "- {} run(s) failed and are left out:", failures.len());
        for f in &failures {
            let _ = writeln!(s, "  - {f}");
        }
    }
    s
}

/// One study's part: its heading and question, its figures, and the runs
/// behind them.
pub fn section(sec: &Section) -> String {
    let mut s = String::new();
    {
        if sec.study.question.is_empty() {
            let _ = writeln!(s, "\n## {}: {}\n", sec.study.name, sec.study.title);
        } else {
            let _ = writeln!(s, "\n## {}\n", sec.study.question);
            let _ = writeln!(
                s,
                "*{}* (`studies/{}.toml`)\n",
                sec.study.title, sec.study.name
            );
        }
        if !sec.study.claim.is_empty() {
            let _ = writeln!(s, "*The paper's claim:* {}\n", sec.study.claim);
        }
        if sec.study.fitted && !sec.fits.is_empty() {
            let _ = writeln!(
                s,
                "**Answer** (computed from the 95 % intervals, `experiment::verdict`): {}\n",
                crate::verdict::answer(&sec.fits)
            );
        }
        if sec.study.fitted && sec.fits.len() > 1 {
            let _ = writeln!(s, "{}\n", collapse(&sec.fits, force_unit(&sec.study)));
        }
        if sec.study.fitted
            && sec
                .study
                .figures
                .iter()
                .any(|f| f.plot == crate::study::Plot::ExponentVsSize)
        {
            let _ = writeln!(s, "{}", crate::trend::size_answer(sec));
        }
        for fig in &sec.figures {
            let _ = writeln!(
                s,
                "![{}]({}.png)\n\n*{}* ([SVG]({}.svg))\n",
                fig.title, fig.id, fig.title, fig.id
            );
        }
        let n: usize = sec.results.iter().map(|r| r.len()).sum();
        let _ = writeln!(
            s,
            "<details><summary>The {n} runs behind these figures</summary>\n"
        );
        let _ = writeln!(
            s,
            "| series | v0/v_b | lateral | scene hash | F_max/unit | t_max v_b/D | raw/smoothed | global/early | early stage ended (D/v_b) | stop | steps | max overlap (d) | wall (s) |\n|---|---:|---|---|---:|---:|---:|---:|---:|---|---:|---:|---:|"
        );
        for (series, done) in sec.study.series.iter().zip(&sec.results) {
            for (d, sc) in done.iter().zip(&series.scenes) {
                match &d.summary {
                    Some(r) => {
                        let _ = writeln!(
                            s,
                            "| {} | {:.3e} | {:?} | `{}` | {:.4e} | {:.4e} | {:.3} | {:.3} | {:.3e} | {}{} | {} | {:.3} | {:.1} |",
                            series.label,
                            r.speed_ratio,
                            sc.intruder.lateral,
                            r.scene_hash,
                            r.force,
                            r.time,
                            r.f_max_raw / r.f_max_smooth,
                            r.f_max_global / r.f_max_raw,
                            r.early_end / r.time_unit,
                            r.stop.name(),
                            if d.failure.is_some() { " (failed)" } else { "" },
                            r.steps,
                            r.max_overlap,
                            r.wall_seconds
                        );
                    }
                    None => {
                        let what = match (&d.failure, d.skipped) {
                            (Some(f), _) => format!("failed: {f}"),
                            (None, true) => "not made yet".to_string(),
                            (None, false) => "no result".to_string(),
                        };
                        let _ = writeln!(
                            s,
                            "| {} | {:.3e} | {:?} | `{}` | {what} | | | | | | | | |",
                            series.label,
                            sc.intruder.speed / sc.vb(),
                            sc.intruder.lateral,
                            crate::run::scene_hash(sc),
                        );
                    }
                }
            }
        }
        let _ = writeln!(s, "\n</details>");
    }
    s
}

/// The force unit of a study's series: `F_max/(K D)` in 2D,
/// `F_max/(E* D²)` in 3D, both named when it has both.
fn force_unit(study: &crate::study::Study) -> &'static str {
    let dims = |d: u8| {
        study
            .series
            .iter()
            .filter_map(|s| s.scenes.first())
            .any(|sc| sc.bed.dimension == d)
    };
    match (dims(2), dims(3)) {
        (true, true) => "F_max/(K D) (2D) and F_max/(E* D²) (3D)",
        (false, true) => "F_max/(E* D²)",
        _ => "F_max/(K D)",
    }
}

/// The collapse score of the series' off-plateau means in `unit`
/// (`scaling_fit::collapse_score`: RMS of `log10 F̂` about one power law).
fn collapse(fits: &[SeriesFit], unit: &str) -> String {
    // A series with no point off the plateau is left out, with its label:
    // the scores come back in the order of the series given.
    type Points = (Vec<f64>, Vec<f64>);
    let (labels, series): (Vec<&str>, Vec<Points>) = fits
        .iter()
        .map(|f| {
            let used: Vec<_> = f
                .points
                .iter()
                .filter(|p| !p.plateau && !p.above_range)
                .collect();
            (
                f.series.as_str(),
                (
                    used.iter().map(|p| p.speed_ratio).collect::<Vec<f64>>(),
                    used.iter().map(|p| p.force_mean).collect::<Vec<f64>>(),
                ),
            )
        })
        .filter(|(_, s)| !s.0.is_empty())
        .unzip();
    match scaling_fit::collapse_score(&series) {
        Ok((all, each)) => {
            let parts: Vec<String> = labels
                .iter()
                .zip(&each)
                .map(|(l, e)| format!("{l} {e:.3}"))
                .collect();
            format!(
                "**Collapse** of {unit} against v0/v_b (points off the plateau, ≤ v_b): RMS of log10 F̂ about one power law fitted to all of them = {all:.3} decades ({:.0} %); per series: {}.",
                (10f64.powf(all) - 1.0) * 100.0,
                parts.join(", ")
            )
        }
        Err(e) => format!("**Collapse:** not computed ({e})."),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use scaling_fit::protocol::{Run, fit_series};

    fn fit(lo: f64, hi: f64) -> PowerLawFit {
        PowerLawFit {
            exponent: 0.5 * (lo + hi),
            exponent_se: 0.01,
            exponent_ci95: [lo, hi],
            prefactor: 1.0,
            log_prefactor_se: 0.0,
            used: 5,
            excluded: Vec::new(),
            rms_log_residual: 0.0,
        }
    }

    #[test]
    fn the_verdict_is_read_off_the_interval() {
        assert_eq!(verdict(&fit(1.2, 1.4), 4.0 / 3.0), "inside");
        assert_eq!(
            verdict(&fit(1.4, 1.6), 4.0 / 3.0),
            "paper's value below the CI"
        );
        assert_eq!(
            verdict(&fit(1.0, 1.2), 4.0 / 3.0),
            "paper's value above the CI"
        );
        assert_eq!(verdict(&fit(f64::NAN, 1.2), 4.0 / 3.0), "no interval");
        // The ends count as inside.
        assert_eq!(verdict(&fit(4.0 / 3.0, 1.5), 4.0 / 3.0), "inside");
    }

    /// A fitted study of two series, one on the paper's laws and one far
    /// from them: the sentences count one inside and name the other.
    /// Regression: a series with no point off the plateau, listed first,
    /// shifted every later series' collapse score onto its neighbour's
    /// label.
    #[test]
    fn a_series_all_on_the_plateau_does_not_shift_the_collapse_labels() {
        let mut runs = Vec::new();
        // "flat": every point on the plateau (weight far above the force);
        // "exact": on one power law; "noisy": off it by ±20 %.
        for k in 0..8 {
            let v = 10f64.powf(-2.0 + 0.25 * k as f64);
            let f = 0.5 * v.powf(4.0 / 3.0);
            for (series, force, weight) in [
                ("flat", f, 1e3),
                ("exact", f, 1e-9),
                ("noisy", f * if k % 2 == 0 { 1.2 } else { 1.0 / 1.2 }, 1e-9),
            ] {
                runs.push(Run {
                    series: series.into(),
                    speed_ratio: v,
                    force,
                    time: 0.3 * v.powf(-2.0 / 3.0),
                    weight,
                });
            }
        }
        let rules = Rules::default();
        let fits: Vec<SeriesFit> = ["flat", "exact", "noisy"]
            .iter()
            .map(|s| fit_series(s, &runs, &rules))
            .collect();
        let text = collapse(&fits, "F_max/(K D)");
        assert!(!text.contains("flat"), "{text}");
        let score = |label: &str| -> f64 {
            let at = text.find(&format!("{label} ")).expect(label) + label.len() + 1;
            text[at..]
                .split([',', '.'])
                .take(2)
                .collect::<Vec<_>>()
                .join(".")
                .parse()
                .unwrap()
        };
        // The exact series scatters less about the common law than the
        // noisy one. The noisy one is off its own law by ±log10 1.2 = 0.079
        // decades; the common law is fitted to both series, so its score
        // about that law is near 0.079, within the 0.03 the shared fit can
        // shift it.
        assert!(score("exact") < score("noisy"), "{text}");
        assert!((score("noisy") - 0.079).abs() < 0.03, "{text}");
    }

    #[test]
    fn the_agreement_sentences_follow_the_fits() {
        let mut runs = Vec::new();
        for (series, b) in [("on 4/3", 4.0 / 3.0), ("steep", 2.0)] {
            for k in 0..8 {
                let v = 10f64.powf(-2.0 + 0.25 * k as f64);
                for s in [0.99, 1.01] {
                    runs.push(Run {
                        series: series.into(),
                        speed_ratio: v,
                        force: s * 0.5 * v.powf(b),
                        time: s * 0.3 * v.powf(-2.0 / 3.0),
                        weight: 1e-6,
                    });
                }
            }
        }
        let rules = Rules::default();
        let fits = vec![
            fit_series("on 4/3", &runs, &rules),
            fit_series("steep", &runs, &rules),
        ];
        let study = crate::study::Study::from_text(
            "name = \"synthetic\"\n",
            std::path::Path::new("s.toml"),
            crate::study::Scale::Full,
        )
        .unwrap();
        let sec = Section {
            study,
            results: vec![Vec::new(), Vec::new()],
            fits,
            figures: Vec::new(),
        };
        let text = exponents(std::slice::from_ref(&sec));
        assert!(text.contains("for 1 of 2 distinct series"), "{text}");
        assert!(
            text.contains("steep: F_max exponent 2.000 (4/3: paper's value below the CI)"),
            "{text}"
        );
        assert!(!text.contains("on 4/3: F_max"), "{text}");
    }

    /// A series whose runs another study reports is listed once, as "the
    /// same runs", and left out of the counts and the differences.
    #[test]
    fn the_same_runs_are_counted_once() {
        let mut runs = Vec::new();
        for k in 0..8 {
            let v = 10f64.powf(-2.0 + 0.25 * k as f64);
            for s in [0.99, 1.01] {
                runs.push(Run {
                    series: "x".into(),
                    speed_ratio: v,
                    force: s * 0.5 * v.powf(1.1),
                    time: s * 0.3 * v.powf(-2.0 / 3.0),
                    weight: 1e-6,
                });
            }
        }
        let rules = Rules::default();
        let section = |name: &str| {
            let text = format!(
                "name = \"{name}\"\n[speed_ratio]\nlist = [0.1]\n[[series]]\nlabel = \"x\"\n"
            );
            let study = crate::study::Study::from_text(
                &text,
                std::path::Path::new("s.toml"),
                crate::study::Scale::Full,
            )
            .unwrap();
            Section {
                study,
                results: vec![Vec::new()],
                fits: vec![fit_series("x", &runs, &rules)],
                figures: Vec::new(),
            }
        };
        let sections = [section("first"), section("again")];
        let text = exponents(&sections);
        assert!(text.contains("for 0 of 1 distinct series"), "{text}");
        assert!(
            text.contains("| again | x | | the same runs as first / x (counted there) |"),
            "{text}"
        );
        let diff = crate::verdict::differences(&sections, &[]);
        assert_eq!(diff.matches("**first / x**").count(), 1, "{diff}");
        assert!(!diff.contains("again / x"), "{diff}");
        assert!(
            diff.contains("1 distinct fitted series (1 labels"),
            "{diff}"
        );
    }
}
