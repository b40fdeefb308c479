//! `cargo xtask figures [--quick] [--only fig3a,…] [--out DIR]`: every
//! figure of the paper and ours, from nothing (beds from the cache, made on
//! first use), through the library's experiment layer
//! (`intruder::experiment`) and fit protocol (`scaling_fit::protocol`).
//!
//! - The runs are declared as data in [`declare`]: each study's series and
//!   scenes, and the figures drawn from it.
//! - Finished runs are kept in `$GRANIMPACT_CACHE/../figure-runs/` (or
//!   `<out>/runs` with `--quick`), keyed by scene hash and the engine's code
//!   version, so a second call redoes only what is missing.
//! - Every figure is written as `<out>/<id>.svg` and `.png`, and
//!   `<out>/REPORT.md` embeds them with the runs behind them, the fitted
//!   exponents with their 95 % intervals beside the paper's, and the
//!   measurement protocol.
//! - `--quick` runs the same studies on small beds (400 disks, 1,500
//!   spheres) and few speeds, in a few minutes: what CI runs, checking that
//!   every figure file appears and every fit is finite.

mod charts;
mod declare;
mod photoelastic;
pub(crate) mod plot;
mod report;
mod runs;
mod virtual_lab;

use std::path::{Path, PathBuf};
use std::time::Instant;

use dem_core::Parallelism;
use intruder::experiment::RunStore;
use scaling_fit::protocol::Rules;

pub use declare::bed_2d;
pub use runs::code_version;

/// Options of `cargo xtask figures`.
#[derive(Clone, Debug)]
pub struct Options {
    /// Small scale (CI).
    pub quick: bool,
    /// Only these figure ids (their studies run whole).
    pub only: Option<Vec<String>>,
    /// Output folder (default `figures/`, or `target/figures-quick/` with
    /// `--quick`).
    pub out: Option<PathBuf>,
    /// Threads per run.
    pub threads: usize,
    /// Use the runs stored under this engine version instead of the
    /// present one (to redraw from runs made before a change; the report
    /// names the version the runs came from).
    pub code_version: Option<String>,
}

/// Where finished runs are kept: `<out>/runs` at quick scale, else
/// `figure-runs/` beside the bed cache (shared by `figures` and `tradeoff`).
pub fn run_store(out: &Path, quick: bool) -> RunStore {
    let beds = bed_prep::BedCache::default_location();
    match beds.dir().parent() {
        Some(p) if !quick => RunStore::new(p.join("figure-runs")),
        _ => RunStore::new(out.join("runs")),
    }
}

/// Runs the figure set and writes the figures and the report.
pub fn run(root: &Path, opts: &Options) -> Result<(), String> {
    let scale = declare::Scale { quick: opts.quick };
    let out = opts.out.clone().unwrap_or_else(|| {
        if opts.quick {
            root.join("target/figures-quick")
        } else {
            root.join("figures")
        }
    });
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let store = run_store(&out, opts.quick);
    let present = runs::code_version(root);
    let version = opts.code_version.clone().unwrap_or_else(|| present.clone());
    if version != present {
        eprintln!("figures: using runs of engine {version} (the present engine is {present})");
    }
    let mut studies = declare::studies(scale)?;
    if let Some(only) = &opts.only {
        let mut known: Vec<&str> = studies
            .iter()
            .flat_map(|s| s.figures.iter().map(|f| f.id))
            .collect();
        known.push("fig1");
        if let Some(bad) = only.iter().find(|o| !known.contains(&o.as_str())) {
            return Err(format!(
                "unknown figure `{bad}` in --only: must be one of {}",
                known.join(", ")
            ));
        }
        studies.retain(|s| s.figures.iter().any(|f| only.iter().any(|o| o == f.id)));
        for s in &mut studies {
            s.figures.retain(|f| only.iter().any(|o| o == f.id));
        }
    }
    let total: usize = studies
        .iter()
        .map(|s| s.series.iter().map(|x| x.scenes.len()).sum::<usize>())
        .sum();
    eprintln!(
        "figures: {} studies, {total} runs (code {version}); runs kept in {}",
        studies.len(),
        store.dir().display()
    );
    let started = Instant::now();
    let mut counter = (0, total);
    let rules = Rules::default();
    let par = Parallelism::Threads(opts.threads);
    let mut sections = Vec::new();
    for study in &studies {
        let results = runs::run_study(study, &store, &version, par, &mut counter, started);
        let fits = charts::fits(study, &results, &rules);
        let mut drawn = Vec::new();
        for figure in &study.figures {
            if figure.plot == declare::Plot::Traces {
                let panels = charts::trace_panels(study, &results);
                plot::draw_grid(&panels, 2, &out.join(figure.id))?;
            } else {
                let chart = charts::chart(figure, study, &results, &fits);
                plot::draw(&chart, &out.join(figure.id))?;
            }
            eprintln!("  wrote {}.svg and .png", out.join(figure.id).display());
            drawn.push(figure.clone());
        }
        sections.push(report::Section {
            study: study.clone(),
            results,
            fits,
            figures: drawn,
        });
    }
    // Fig. 1: synthetic photoelastic frames (two short runs, not stored).
    let mut extra = Vec::new();
    if opts
        .only
        .as_ref()
        .is_none_or(|o| o.iter().any(|x| x == "fig1"))
    {
        let bed = declare::bed_2d(0.0, 1.0, 785.0, 0.1, opts.quick)?;
        let mut spec = intruder::ImpactSpec::paper_fig3a(bed.grains, 0.1);
        spec.bed = bed;
        spec.intruder.diameter = if opts.quick { 5.0 } else { 7.0 };
        spec.intruder.speed = 0.1 * spec.vb();
        let text = photoelastic::make(&spec, &out.join("fig1"), &out.join("fig1-snapshots"))?;
        eprintln!("  wrote {}.svg and .png", out.join("fig1").display());
        extra.push(report::Extra {
            id: "fig1",
            title: "Fig. 1 (ours): synthetic photoelastic frames around t_max, 2D".into(),
            text,
        });
    }
    let text = report::write(
        &sections,
        &extra,
        &version,
        opts.quick,
        &rules,
        started.elapsed().as_secs_f64(),
    );
    bed_prep::file::write_atomic(&out.join("REPORT.md"), text.as_bytes())
        .map_err(|e| e.to_string())?;
    eprintln!("wrote {}", out.join("REPORT.md").display());
    // What CI checks: every figure file is there and every fit is finite.
    let mut problems = Vec::new();
    for s in &sections {
        for f in &s.figures {
            for ext in ["svg", "png"] {
                let p = out.join(format!("{}.{ext}", f.id));
                if !p.metadata().is_ok_and(|m| m.len() > 0) {
                    problems.push(format!("{} is missing", p.display()));
                }
            }
        }
        if !s.study.fitted {
            continue;
        }
        for fit in &s.fits {
            match (&fit.force, &fit.time) {
                (Some(f), Some(t)) if f.exponent.is_finite() && t.exponent.is_finite() => {}
                // At full scale a series can lie on its plateau at almost
                // every speed (g = 1 in Fig. 3c): the report says so, and
                // only the quick set (CI) treats a missing fit as an error.
                _ if !opts.quick => eprintln!(
                    "figures: {} / {}: no fit ({}); the report says so",
                    s.study.name,
                    fit.series,
                    fit.error.as_deref().unwrap_or("non-finite exponent")
                ),
                _ => problems.push(format!(
                    "{} / {}: no finite fit ({})",
                    s.study.name,
                    fit.series,
                    fit.error.as_deref().unwrap_or("non-finite exponent")
                )),
            }
        }
    }
    for e in &extra {
        for ext in ["svg", "png"] {
            let p = out.join(format!("{}.{ext}", e.id));
            if !p.metadata().is_ok_and(|m| m.len() > 0) {
                problems.push(format!("{} is missing", p.display()));
            }
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems.join("; "))
    }
}
