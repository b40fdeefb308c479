//! `cargo xtask figures [--quick] [--only fig3a,…] [--out DIR]`: every
//! figure of the paper and ours, from the study files in `studies/`
//! through the `experiment` crate (the runner, the store, the fits, the
//! charts and the report's text), and `figures/REPORT.md` assembled from
//! them.
//!
//! - Finished runs are kept in `<out>/runs/` (`figures/runs/`, committed),
//!   keyed by scene hash and code version, so a second call redoes only
//!   what is missing and `--stored-only` redraws from them alone.
//! - `--quick` runs each study's `[quick]` variant (400 disks, 1,500
//!   spheres, few speeds) in a few minutes: what CI runs, checking that
//!   every figure file appears and every fit is finite.

mod photoelastic;
mod trajectory;

use std::path::{Path, PathBuf};
use std::time::Instant;

use experiment::report::{self, Extra, Section};
use experiment::study::{Scale, Study};
use experiment::{Options as RunOptions, RunStore};

/// Options of `cargo xtask figures`.
#[derive(Clone, Debug)]
pub struct Options {
    /// Small scale (CI).
    pub quick: bool,
    /// Only these figure ids (their studies run whole).
    pub only: Option<Vec<String>>,
    /// Output folder (default `figures/`, or `target/figures-quick/`).
    pub out: Option<PathBuf>,
    /// Threads per run.
    pub threads: usize,
    /// Redraw from the runs stored under this code version.
    pub code_version: Option<String>,
    /// Run nothing (no run, no bed, no Fig. 1 or 2a): report what the store
    /// holds.
    pub stored_only: bool,
}

/// The studies in the order they run: the paper's main figure first, then
/// the traces and the 3D set (a long full run stopped early has the most
/// telling studies done); files not listed run after these, by name.
const ORDER: [&str; 9] = [
    "fig3a", "traces", "fig4cd", "fig4ab", "fig3cd", "map3d", "boundary", "virtual", "size",
];

/// Every study file of `root/studies`, in run order.
pub fn studies(root: &Path, scale: Scale) -> Result<Vec<Study>, String> {
    let dir = root.join("studies");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort_by_key(|p| {
        let stem = p.file_stem().map(|s| s.to_string_lossy().into_owned());
        let at = stem
            .as_deref()
            .and_then(|s| ORDER.iter().position(|n| *n == s));
        (at.unwrap_or(ORDER.len()), stem)
    });
    files
        .iter()
        .map(|p| Study::read(p, scale).map_err(|e| e.to_string()))
        .collect()
}

/// Where finished runs are kept: `<out>/runs` (for the full set
/// `figures/runs/<code version>/`, committed with the figures, so that the
/// report can be redrawn, checked or extended without running anything
/// again; shared by `figures` and `tradeoff`).
pub fn run_store(out: &Path, _quick: bool) -> RunStore {
    RunStore::new(out.join("runs"))
}

/// Keeps only the studies and figures `--only` names.
fn select(studies: &mut Vec<Study>, only: &[String]) -> Result<(), String> {
    let mut known: Vec<&str> = studies
        .iter()
        .flat_map(|s| s.figures.iter().map(|f| f.id.as_str()))
        .collect();
    known.push("fig1");
    known.push("fig2a");
    if let Some(bad) = only.iter().find(|o| !known.contains(&o.as_str())) {
        return Err(format!(
            "unknown figure `{bad}` in --only: must be one of {}",
            known.join(", ")
        ));
    }
    studies.retain(|s| s.figures.iter().any(|f| only.contains(&f.id)));
    for s in studies.iter_mut() {
        s.figures.retain(|f| only.contains(&f.id));
    }
    Ok(())
}

/// Runs the figure set and writes the figures and the report.
pub fn run(root: &Path, opts: &Options) -> Result<(), String> {
    let scale = if opts.quick {
        Scale::Quick
    } else {
        Scale::Full
    };
    let out = opts.out.clone().unwrap_or_else(|| {
        root.join(if opts.quick {
            "target/figures-quick"
        } else {
            "figures"
        })
    });
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let store = run_store(&out, opts.quick);
    let version = opts
        .code_version
        .clone()
        .unwrap_or_else(|| experiment::CODE_VERSION.to_string());
    if version != experiment::CODE_VERSION {
        eprintln!(
            "figures: using runs of engine {version} (the present engine is {})",
            experiment::CODE_VERSION
        );
    }
    let mut studies = studies(root, scale)?;
    if let Some(only) = &opts.only {
        select(&mut studies, only)?;
    }
    let total: usize = studies.iter().map(Study::len).sum();
    eprintln!(
        "figures: {} studies, {total} runs (code {version}); runs kept in {}",
        studies.len(),
        store.dir().display()
    );
    let started = Instant::now();
    let run_opts = RunOptions {
        jobs: 1,
        threads: opts.threads,
        version: Some(version.clone()),
        run_missing: !opts.stored_only,
        ..RunOptions::default()
    };
    let mut sections = Vec::new();
    let mut problems = Vec::new();
    let mut unmade: Vec<String> = Vec::new();
    for study in &studies {
        let name = study.name.clone();
        let progress = |p: &experiment::Progress<'_>| {
            let v = p.scene.intruder.speed / p.scene.vb();
            let what = match (&p.outcome.failure, p.outcome.finished()) {
                (Some(f), _) => format!("FAILED ({f})"),
                (None, Some(s)) => {
                    format!("F_max/unit {:.3e}, {} steps, {}", s.force, s.steps, s.stop)
                }
                _ => "no result".into(),
            };
            eprintln!(
                "[{}/{}] {name} · v0/v_b = {v:.3e}: {what} in {:.1} s (elapsed {:.0} s)",
                p.done,
                p.total,
                p.seconds,
                started.elapsed().as_secs_f64()
            );
        };
        // With `--stored-only`, a series is reported only once every one of
        // its runs is made (finished, or failed and kept): a part of a
        // series lacks speeds its fit and its local exponent at 0.1 v_b
        // need. The others are left out of the tables and charts (a study
        // with none left is not run), and the report names them with how
        // far they are.
        let mut kept = study.clone();
        if opts.stored_only {
            let made_run = |sc: &intruder::ImpactSpec| {
                store.path(sc, &version).exists() || store.incomplete_path(sc, &version).exists()
            };
            let (made, unmade_here): (Vec<_>, Vec<_>) = study
                .series
                .iter()
                .cloned()
                .partition(|se| se.scenes.iter().all(made_run));
            if made.is_empty() {
                unmade.push(format!(
                    "`studies/{name}.toml` ({} of {} runs made)",
                    study.scenes().filter(|sc| made_run(sc)).count(),
                    study.scenes().count()
                ));
                continue;
            }
            for se in unmade_here {
                let n = se.scenes.iter().filter(|sc| made_run(sc)).count();
                unmade.push(format!(
                    "`studies/{name}.toml` \"{}\" ({n} of {} runs made)",
                    se.label,
                    se.scenes.len()
                ));
            }
            kept.series = made;
        }
        let done =
            experiment::run_study(&kept, &store, &run_opts, progress).map_err(|e| e.to_string())?;
        for f in experiment::draw_figures(&done, &out).map_err(|e| e.to_string())? {
            if !f.metadata().is_ok_and(|m| m.len() > 0) {
                problems.push(format!("{} is missing", f.display()));
            }
        }
        problems.extend(check_fits(&done, opts.quick));
        sections.push(done.section());
    }
    let mut extra = Vec::new();
    let wanted = |id: &str| opts.only.as_ref().is_none_or(|o| o.iter().any(|x| x == id));
    if wanted("fig1") {
        extra.extend(made_or_kept(&out, "fig1", opts.stored_only, || {
            fig1(root, &out, opts.quick)
        })?);
    }
    if wanted("fig2a") {
        extra.extend(made_or_kept(&out, "fig2a", opts.stored_only, || {
            fig2a(root, &out, opts.quick, opts.threads)
        })?);
    }
    let mut text = assemble(
        &sections,
        &extra,
        &version,
        opts.quick,
        started.elapsed().as_secs_f64(),
    );
    if let Some(c) = experiment::carry::carried(&store, &version) {
        // After the title and the "Generated by" paragraph.
        let at = text
            .match_indices("\n\n")
            .nth(1)
            .map_or(text.len(), |(k, _)| k + 2);
        text.insert_str(at, &format!("{}\n\n", c.sentence()));
    }
    if !unmade.is_empty() {
        text.push_str(&format!(
            "\n## Not made yet under this engine\n\nThese studies or series are not all in the store yet, so they are neither drawn, fitted nor counted above: {}. `cargo xtask figures` makes them (and anything else missing); the report is then written again.\n",
            unmade.join(", ")
        ));
    }
    bed_prep::file::write_atomic(&out.join("REPORT.md"), text.as_bytes())
        .map_err(|e| e.to_string())?;
    eprintln!("wrote {}", out.join("REPORT.md").display());
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems.join("; "))
    }
}

/// A figure outside the studies, `id`: made now (its text kept beside it
/// as `<id>.json`), or with `stored_only` the one made before, read back
/// (`None` if there is none).
fn made_or_kept(
    out: &Path,
    id: &str,
    stored_only: bool,
    make: impl FnOnce() -> Result<Extra, String>,
) -> Result<Option<Extra>, String> {
    let kept = out.join(format!("{id}.json"));
    if stored_only {
        let read = std::fs::read_to_string(&kept)
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
        let field = |v: &serde_json::Value, k: &str| v[k].as_str().map(str::to_string);
        return Ok(read.and_then(|v| {
            Some(Extra {
                id: id.to_string(),
                title: field(&v, "title")?,
                text: field(&v, "text")?,
            })
        }));
    }
    let e = make()?;
    let json = serde_json::json!({ "title": e.title, "text": e.text });
    bed_prep::file::write_atomic(&kept, json.to_string().as_bytes()).map_err(|e| e.to_string())?;
    Ok(Some(e))
}

/// Fig. 1: synthetic photoelastic frames (two short runs, not stored) of
/// the first scene of `fig3a`'s first series at `v0/v_b = 0.1`.
fn fig1(root: &Path, out: &Path, quick: bool) -> Result<Extra, String> {
    let scale = if quick { Scale::Quick } else { Scale::Full };
    let study = Study::read(&root.join("studies/fig3a.toml"), scale).map_err(|e| e.to_string())?;
    let mut spec = study.series[0].scenes[0].clone();
    spec.intruder.lateral = vec![0.5];
    spec.intruder.speed = 0.1 * spec.vb();
    let text = photoelastic::make(&spec, &out.join("fig1"), &out.join("fig1-snapshots"))?;
    for ext in ["svg", "png"] {
        if !out
            .join(format!("fig1.{ext}"))
            .metadata()
            .is_ok_and(|m| m.len() > 0)
        {
            return Err(format!("fig1.{ext} is missing"));
        }
    }
    eprintln!("  wrote {}.svg and .png", out.join("fig1").display());
    Ok(Extra {
        id: "fig1".into(),
        title: "Fig. 1 (ours): synthetic photoelastic frames around t_max, 2D".into(),
        text,
    })
}

/// Fig. 2a (ours): `v(t)` and the force from tracking against the grain
/// force, one run per lab grain of the virtual study (not stored).
fn fig2a(root: &Path, out: &Path, quick: bool, threads: usize) -> Result<Extra, String> {
    let scale = if quick { Scale::Quick } else { Scale::Full };
    let study =
        Study::read(&root.join("studies/virtual.toml"), scale).map_err(|e| e.to_string())?;
    let stem = out.join("fig2a");
    let text = trajectory::make(&study, &stem, threads)?;
    for ext in ["svg", "png"] {
        if !stem
            .with_extension(ext)
            .metadata()
            .is_ok_and(|m| m.len() > 0)
        {
            return Err(format!("fig2a.{ext} is missing"));
        }
    }
    eprintln!("  wrote {}.svg and .png", stem.display());
    Ok(Extra {
        id: "fig2a".into(),
        title: "Fig. 2a (ours): v(t) and the force from tracking against the grain force, soft, medium and hard lab grains (SI)".into(),
        text,
    })
}

/// What CI checks of a study: every fit finite (at full scale a series can
/// lie on its plateau at almost every speed, g = 1 in Fig. 3c: the report
/// says so, and only the quick set treats a missing fit as an error).
fn check_fits(done: &experiment::Done, quick: bool) -> Vec<String> {
    if !done.study.fitted {
        return Vec::new();
    }
    let mut problems = Vec::new();
    for fit in &done.fits {
        match (&fit.force, &fit.time) {
            (Some(f), Some(t)) if f.exponent.is_finite() && t.exponent.is_finite() => {}
            _ => {
                let why = format!(
                    "{} / {}: no finite fit ({})",
                    done.study.name,
                    fit.series,
                    fit.error.as_deref().unwrap_or("non-finite exponent")
                );
                if quick {
                    problems.push(why);
                } else {
                    eprintln!("figures: {why}; the report says so");
                }
            }
        }
    }
    problems
}

/// `REPORT.md`: the header, the cost, the protocol, the exponents and what
/// they say, then each figure with the runs behind it.
fn assemble(
    sections: &[Section],
    extra: &[Extra],
    version: &str,
    quick: bool,
    seconds: f64,
) -> String {
    let mut s = format!(
        "# Figures: Krizou & Clark's scaling laws, regenerated\n\nGenerated by `cargo xtask figures{}` from the study files in `studies/` with engine code `{version}` in {seconds:.0} s. Every number below comes from the runs listed under each figure; nothing here is edited by hand.{}\n\n",
        if quick { " --quick" } else { "" },
        if quick {
            " **Quick scale** (400-disk and 1,500-sphere beds, few speeds and positions): a check that the pipeline runs, not the paper's numbers."
        } else {
            ""
        }
    );
    s.push_str(&report::cost(sections, seconds));
    s.push('\n');
    let rules = sections
        .first()
        .map(|x| x.study.rules.clone())
        .unwrap_or_default();
    s.push_str(&report::protocol(&rules));
    s.push('\n');
    let fitted: Vec<Section> = sections
        .iter()
        .filter(|x| x.study.fitted)
        .map(|x| Section {
            study: x.study.clone(),
            results: x.results.clone(),
            fits: x.fits.clone(),
            figures: x.figures.clone(),
        })
        .collect();
    s.push_str(&report::exponents(&fitted));
    s.push('\n');
    s.push_str(&report::sensitivity(&fitted));
    s.push('\n');
    s.push_str(&experiment::verdict::differences(
        &fitted,
        &report::plateau_ratios(&fitted),
    ));
    for e in extra {
        s.push_str(&format!(
            "\n## {}\n\n![{}]({}.png)\n\n{} ([SVG]({}.svg))\n\n",
            e.title, e.title, e.id, e.text, e.id
        ));
    }
    for sec in sections {
        s.push_str(&report::section(sec));
    }
    s
}
