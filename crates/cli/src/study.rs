//! `study`, `sweep` and `fit`: printing around the `experiment` crate.

use std::io::IsTerminal as _;
use std::path::{Path, PathBuf};

use dem_core::Parallelism;
use experiment::study::{Scale, Study};
use experiment::{Options, Progress, RunStore, Shard};
use scaling_fit::protocol::{Rules, SeriesFit};

/// Where a study's runs go and how they are shared out.
#[derive(clap::Args, Debug)]
pub struct BatchArgs {
    /// Output folder (the table, fits, figures and report).
    #[arg(long, default_value = "granimpact-study")]
    out: PathBuf,
    /// Run store (default: `<out>/runs`); shards of one study share it.
    #[arg(long)]
    store: Option<PathBuf>,
    /// Run only shard k of n (k in 1..=n), e.g. `--shard 2/8` for a batch
    /// array; a call without it runs what is missing, then draws and reports.
    #[arg(long)]
    shard: Option<String>,
    /// Runs at a time (threads are shared among them).
    #[arg(long, default_value_t = 1)]
    jobs: usize,
}

impl BatchArgs {
    fn options(&self, par: Parallelism) -> Result<(Options, RunStore, bool), String> {
        if self.jobs == 0 {
            return Err("invalid `--jobs` = 0: must be >= 1".into());
        }
        let shard = match &self.shard {
            Some(s) => Shard::parse(s).map_err(|e| e.to_string())?,
            None => Shard::default(),
        };
        let store = RunStore::new(self.store.clone().unwrap_or_else(|| self.out.join("runs")));
        let opts = Options {
            jobs: self.jobs,
            threads: par.threads(),
            shard,
            ..Options::default()
        };
        Ok((opts, store, self.shard.is_some()))
    }
}

/// Progress after each run: on a terminal one bar redrawn in place,
/// otherwise one plain line per run (for logs and batch systems). The ETA
/// is the mean wall time of the runs made so far times the runs left,
/// over the runs at a time: the beds' making, which the elapsed time
/// includes, does not enter it.
fn report_progress(p: &Progress<'_>, run_seconds: &std::sync::Mutex<f64>, jobs: usize) {
    let v = p.scene.intruder.speed / p.scene.vb();
    let what = match (&p.outcome.failure, p.outcome.finished()) {
        (Some(f), _) => format!("v0/v_b = {v:.3e} FAILED ({f})"),
        (None, Some(s)) => format!(
            "v0/v_b = {v:.3e}: F_max/unit {:.3e} in {:.1} s",
            s.force, p.seconds
        ),
        _ => format!("v0/v_b = {v:.3e}"),
    };
    let spent = {
        let mut sum = run_seconds.lock().unwrap_or_else(|e| e.into_inner());
        *sum += p.seconds;
        *sum
    };
    let eta = spent / p.done.max(1) as f64 * (p.total - p.done) as f64 / jobs.max(1) as f64;
    if std::io::stderr().is_terminal() {
        const WIDTH: usize = 30;
        let filled = p.done * WIDTH / p.total.max(1);
        eprint!(
            "\r[{}{}] {}/{} elapsed {:.0} s, ETA {eta:.0} s (last: {what})\x1b[K",
            "#".repeat(filled),
            "-".repeat(WIDTH - filled),
            p.done,
            p.total,
            p.elapsed
        );
        if p.done == p.total {
            eprintln!();
        }
    } else {
        eprintln!(
            "[{}/{}] {what}; elapsed {:.0} s, ETA {eta:.0} s",
            p.done, p.total, p.elapsed
        );
    }
}

/// Reads the study and warns once per envelope bound its scenes cross.
fn read(spec: &Path, scale: Scale) -> Result<Study, String> {
    let study = Study::read(spec, scale).map_err(|e| e.to_string())?;
    let mut crossed: Vec<(&'static str, String, usize)> = Vec::new();
    for w in study.scenes().flat_map(intruder::envelope::check) {
        match crossed.iter_mut().find(|(f, _, _)| *f == w.field) {
            Some(c) => c.2 += 1,
            None => crossed.push((w.field, w.to_string(), 1)),
        }
    }
    for (_, w, count) in &crossed {
        eprintln!("granimpact: warning: {count} scene(s) {w}");
    }
    Ok(study)
}

/// Runs (the shard of) a study; returns what was done and whether every
/// run is in.
fn run(
    spec: &Path,
    args: &BatchArgs,
    scale: Scale,
    par: Parallelism,
) -> Result<(experiment::Done, bool), String> {
    let study = read(spec, scale)?;
    let (opts, store, sharded) = args.options(par)?;
    let mine = (0..study.len()).filter(|&i| opts.shard.owns(i)).count();
    let done_before = study
        .scenes()
        .enumerate()
        .filter(|(i, s)| opts.shard.owns(*i) && store.load(s, experiment::CODE_VERSION).is_some())
        .count();
    eprintln!(
        "study {}: {} runs in all, {mine} in this shard, {done_before} already done; runs kept in {}",
        study.name,
        study.len(),
        store.dir().display()
    );
    let settling = study.scenes().next().map(crate::beds::Settling::new);
    let progress = |p: &bed_prep::Progress| {
        if let Some(s) = &settling {
            s.report(p)
        }
    };
    let run_seconds = std::sync::Mutex::new(0.0);
    let report = |p: &Progress<'_>| report_progress(p, &run_seconds, opts.jobs);
    let done = experiment::run_study_with_beds(&study, &store, &opts, &progress, report)
        .map_err(|e| e.to_string())?;
    let failures: Vec<String> = done
        .results
        .iter()
        .flatten()
        .zip(study.scenes())
        .filter_map(|(o, s)| {
            o.failure
                .as_ref()
                .map(|f| format!("v0/v_b = {:.4e}: {f}", s.intruder.speed / s.vb()))
        })
        .collect();
    if !failures.is_empty() {
        eprintln!(
            "granimpact: {} run(s) failed: {}",
            failures.len(),
            failures.join("; ")
        );
    }
    let complete = done.missing() == 0;
    if !complete && !sharded {
        return Err(format!("{} run(s) could not be run", done.missing()));
    }
    Ok((done, complete))
}

/// `granimpact study`.
pub fn study(spec: &Path, args: &BatchArgs, quick: bool, par: Parallelism) -> Result<(), String> {
    let scale = if quick { Scale::Quick } else { Scale::Full };
    let (done, complete) = run(spec, args, scale, par)?;
    if !complete {
        eprintln!(
            "{} of {} runs were done as this call saw the store (read when it started, plus its own); the other shards' may still be to come: a call without --shard counts again, then draws and reports",
            done.rows.len(),
            done.study.len()
        );
        return Ok(());
    }
    let written = experiment::write_study(&done, &args.out).map_err(|e| e.to_string())?;
    print_fits(&done.fits, &done.study.rules);
    for p in written {
        say!("wrote {}", p.display());
    }
    Ok(())
}

/// `granimpact sweep`: the runs and the table only.
pub fn sweep(spec: &Path, args: &BatchArgs, par: Parallelism) -> Result<(), String> {
    let (done, _) = run(spec, args, Scale::Full, par)?;
    let path = args.out.join("results.csv");
    bed_prep::file::write_atomic(&path, experiment::table::to_csv(&done.rows).as_bytes())
        .map_err(|e| e.to_string())?;
    eprintln!(
        "{} of {} runs in {}",
        done.rows.len(),
        done.study.len(),
        path.display()
    );
    Ok(())
}

/// Prints each series' points and fitted exponents.
fn print_fits(fits: &[SeriesFit], rules: &Rules) {
    for fit in fits {
        if fits.len() > 1 {
            say!("series {}:", fit.series);
        }
        print_fit("raw", fit, rules);
    }
}

fn print_fit(label: &str, fit: &SeriesFit, rules: &Rules) {
    say!(
        "{:>12} {:>5} {:>24} {:>24}",
        "v0/v_b",
        "runs",
        "F_max/unit (mean ± sd)",
        "t_max/unit (mean ± sd)"
    );
    let spread = |m: f64, sd: f64, n: usize| {
        if n > 1 {
            format!("{m:>13.4e} ± {sd:<9.2e}")
        } else {
            format!("{m:>13.4e} (1 run)   ")
        }
    };
    for p in &fit.points {
        say!(
            "{:>12.4e} {:>5} {} {}{}",
            p.speed_ratio,
            p.runs,
            spread(p.force_mean, p.force_sd, p.runs),
            spread(p.time_mean, p.time_sd, p.runs),
            if p.plateau {
                "  (plateau)"
            } else if p.above_range {
                "  (above v_b)"
            } else {
                ""
            }
        );
    }
    let (Some(ff), Some(tf)) = (&fit.force, &fit.time) else {
        say!(
            "{label:>9}: no fit ({})",
            fit.error.as_deref().unwrap_or("no points")
        );
        return;
    };
    say!(
        "{label:>9}: F_max/unit ∝ (v0/v_b)^{:.3} ± {:.3} (95% CI {:.3}..{:.3}), t_max/unit ∝ (v0/v_b)^{:.3} ± {:.3} (95% CI {:.3}..{:.3}); {} points used, {} on the plateau ({}) and {} above v_b excluded; paper: 4/3 and −2/3",
        ff.exponent,
        ff.exponent_se,
        ff.exponent_ci95[0],
        ff.exponent_ci95[1],
        tf.exponent,
        tf.exponent_se,
        tf.exponent_ci95[0],
        tf.exponent_ci95[1],
        ff.used,
        fit.points.iter().filter(|p| p.plateau).count(),
        experiment::fit::plateau_rule(rules),
        fit.points
            .iter()
            .filter(|p| p.above_range && !p.plateau)
            .count(),
    );
}

/// `granimpact fit`: the protocol's fits of a results table, for the raw
/// (primary) and the smoothed extraction, printed and optionally as JSON.
pub fn fit(table: &Path, json: Option<&Path>) -> Result<(), String> {
    use experiment::fit::{Extraction, fit_all};
    let text = std::fs::read_to_string(table).map_err(|e| format!("{}: {e}", table.display()))?;
    let rows = experiment::table::from_csv(&text, &table.display().to_string())
        .map_err(|e| e.to_string())?;
    let rules = Rules::default();
    let raw = fit_all(&rows, &rules, Extraction::Raw);
    let smoothed = fit_all(&rows, &rules, Extraction::Smoothed);
    let mut reports = serde_json::Map::new();
    for (r, s) in raw.iter().zip(&smoothed) {
        if raw.len() > 1 {
            say!("series {}:", r.series);
        }
        print_fit("raw", r, &rules);
        let (Some(_), Some(_)) = (&r.force, &r.time) else {
            return Err(format!("raw: {}", r.error.as_deref().unwrap_or("no fit")));
        };
        print_fit_line("smoothed", s, &rules);
        reports.insert(
            r.series.clone(),
            serde_json::json!({ "raw": r, "smoothed": s }),
        );
    }
    // One series: the report itself; several: one report per series label.
    let report = if reports.len() == 1 {
        reports
            .into_iter()
            .next()
            .map(|(_, r)| r)
            .unwrap_or_default()
    } else {
        serde_json::Value::Object(reports)
    };
    if let Some(path) = json {
        let bytes = serde_json::to_vec_pretty(&report).map_err(|e| e.to_string())?;
        bed_prep::file::write_atomic(path, &bytes).map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The exponents line of a fit only.
fn print_fit_line(label: &str, fit: &SeriesFit, rules: &Rules) {
    match (&fit.force, &fit.time) {
        (Some(ff), Some(tf)) => say!(
            "{label:>9}: F_max/unit ∝ (v0/v_b)^{:.3} ± {:.3} (95% CI {:.3}..{:.3}), t_max/unit ∝ (v0/v_b)^{:.3} ± {:.3} (95% CI {:.3}..{:.3}); {} points used ({} excluded)",
            ff.exponent,
            ff.exponent_se,
            ff.exponent_ci95[0],
            ff.exponent_ci95[1],
            tf.exponent,
            tf.exponent_se,
            tf.exponent_ci95[0],
            tf.exponent_ci95[1],
            ff.used,
            experiment::fit::plateau_rule(rules),
        ),
        _ => say!(
            "{label:>9}: no fit ({})",
            fit.error.as_deref().unwrap_or("no points")
        ),
    }
}
