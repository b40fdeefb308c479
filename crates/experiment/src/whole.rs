//! A study end to end: its scenes through the batch runner, the results
//! table, the fits, and the files (`results.csv`, `results.json`,
//! `fits.json`, each figure as SVG and PNG, `REPORT.md`).

use std::path::{Path, PathBuf};
use std::time::Instant;

use bed_prep::BedCache;
use scaling_fit::protocol::SeriesFit;

use crate::Results;
use crate::batch::{Batch, Progress, Shard};
use crate::chart::{self, figures};
use crate::error::Error;
use crate::fit::{Extraction, fit_all};
use crate::report::{self, Section};
use crate::store::RunStore;
use crate::study::{Plot, Study};
use crate::table::{self, Row};

/// How to run a study.
#[derive(Clone, Debug)]
pub struct Options {
    /// Runs at a time.
    pub jobs: usize,
    /// Threads in all.
    pub threads: usize,
    /// Only this shard's missing runs are run.
    pub shard: Shard,
    /// Beds from here.
    pub cache: BedCache,
    /// Runs of this code version (default: this build's).
    pub version: Option<String>,
    /// Run what the store lacks (default); `false` reads back only.
    pub run_missing: bool,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            jobs: 1,
            threads: dem_core::Parallelism::default().threads(),
            shard: Shard::default(),
            cache: crate::bed_cache(),
            version: None,
            run_missing: true,
        }
    }
}

/// A study run (or read back): its outcomes, table and fits.
#[derive(Clone, Debug)]
pub struct Done {
    /// The study.
    pub study: Study,
    /// Per series, per scene.
    pub results: Results,
    /// The finished runs.
    pub rows: Vec<Row>,
    /// The fits of the raw peak, one per series (in the study's order).
    pub fits: Vec<SeriesFit>,
    /// The fits of the smoothed peak.
    pub smoothed: Vec<SeriesFit>,
    /// The code version of the runs.
    pub version: String,
    /// Wall time of this call (s).
    pub seconds: f64,
}

impl Done {
    /// Runs neither finished nor failed: another shard's, still to do.
    pub fn missing(&self) -> usize {
        self.results.iter().flatten().filter(|o| o.skipped).count()
    }

    /// The report section of this study.
    pub fn section(&self) -> Section {
        Section {
            study: self.study.clone(),
            results: self.results.clone(),
            fits: self.fits.clone(),
            figures: self.study.figures.clone(),
        }
    }
}

/// Runs (the shard of) `study` into `store` and fits what is there.
pub fn run_study(
    study: &Study,
    store: &RunStore,
    opts: &Options,
    progress: impl Fn(&Progress<'_>) + Sync,
) -> Result<Done, Error> {
    run_study_with_beds(study, store, opts, &|_| {}, progress)
}

/// [`run_study`], with `beds` called while a missing bed is made.
pub fn run_study_with_beds(
    study: &Study,
    store: &RunStore,
    opts: &Options,
    beds: &(dyn Fn(&bed_prep::Progress) + Sync),
    progress: impl Fn(&Progress<'_>) + Sync,
) -> Result<Done, Error> {
    let started = Instant::now();
    let mut batch = Batch::new(store)
        .with_bed_progress(beds)
        .with_jobs(opts.jobs)
        .with_threads(opts.threads)
        .with_shard(opts.shard)
        .with_run_missing(opts.run_missing)
        .with_cache(opts.cache.clone());
    if let Some(v) = &opts.version {
        batch = batch.with_version(v.clone());
    }
    let scenes: Vec<_> = study.scenes().cloned().collect();
    let mut all = batch.run(&scenes, study.traces, progress).into_iter();
    let results: Results = study
        .series
        .iter()
        .map(|s| all.by_ref().take(s.scenes.len()).collect())
        .collect();
    let rows: Vec<Row> = study
        .series
        .iter()
        .zip(&results)
        .flat_map(|(s, done)| {
            done.iter()
                .filter_map(|o| o.finished())
                .map(|r| Row::of(&s.label, r))
        })
        .collect();
    let fit = |e| {
        let mut by_label = fit_all(&rows, &study.rules, e);
        // One fit per series, in the study's order, also for a series with
        // no finished run yet.
        study
            .series
            .iter()
            .map(
                |s| match by_label.iter().position(|f| f.series == s.label) {
                    Some(k) => by_label.swap_remove(k),
                    None => scaling_fit::protocol::fit_series(&s.label, &[], &study.rules),
                },
            )
            .collect::<Vec<_>>()
    };
    Ok(Done {
        fits: fit(Extraction::Raw),
        smoothed: fit(Extraction::Smoothed),
        study: study.clone(),
        results,
        rows,
        version: batch.version().to_string(),
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// Writes the study's files into `out`: `results.csv`, `results.json`,
/// `fits.json` (raw and smoothed), each figure as `<id>.svg` and `.png`,
/// and `REPORT.md`. Returns the paths written.
pub fn write_study(done: &Done, out: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut written = Vec::new();
    let mut put = |name: &str, bytes: &[u8]| -> Result<(), Error> {
        let p = out.join(name);
        crate::error::write(&p, bytes)?;
        written.push(p);
        Ok(())
    };
    put("results.csv", table::to_csv(&done.rows).as_bytes())?;
    put("results.json", table::to_json(&done.rows).as_bytes())?;
    let fits = serde_json::json!({ "raw": done.fits, "smoothed": done.smoothed });
    put(
        "fits.json",
        &serde_json::to_vec_pretty(&fits).expect("fits encode"),
    )?;
    for f in draw_figures(done, out)? {
        written.push(f);
    }
    let sec = done.section();
    let text = format!(
        "# {}\n\nGenerated by `granimpact study` with engine code `{}`. Every number below comes from the runs listed; nothing here is edited by hand.\n\n{}\n{}\n{}\n{}",
        done.study.title,
        done.version,
        report::cost(std::slice::from_ref(&sec), done.seconds),
        report::protocol(&done.study.rules),
        if done.study.fitted {
            report::exponents(std::slice::from_ref(&sec))
                + "\n"
                + &report::sensitivity(std::slice::from_ref(&sec))
        } else {
            String::new()
        },
        report::section(&sec)
    );
    let p = out.join("REPORT.md");
    crate::error::write(&p, text.as_bytes())?;
    written.push(p);
    Ok(written)
}

/// Draws every figure of the study into `out`; returns the files.
pub fn draw_figures(done: &Done, out: &Path) -> Result<Vec<PathBuf>, Error> {
    chart::start_styles(done.study.series.iter().map(|s| s.label.as_str()));
    let mut written = Vec::new();
    for figure in &done.study.figures {
        let stem = out.join(&figure.id);
        if figure.plot == Plot::Traces {
            let panels = figures::trace_panels(&done.study, &done.results);
            chart::draw_grid(&panels, 2, &stem)?;
        } else {
            let c = figures::chart(figure, &done.study, &done.results, &done.fits);
            chart::draw(&c, &stem)?;
        }
        written.push(stem.with_extension("svg"));
        written.push(stem.with_extension("png"));
    }
    Ok(written)
}
