//! `granimpact plot DIR`: the charts of an output folder, drawn with the
//! figures' chart code (`experiment::chart`).
//!
//! - `impact`'s folder (`timeseries.csv`, `summary.json`): `F(t)` after
//!   first contact, with `F_max`, `t_max`, the global maximum and the end of
//!   the early stage marked → `trace.svg`, `trace.png`;
//! - a `study` or `sweep` folder (`results.csv`): `F_max` and `t_max`
//!   against `v0/v_b` with each series' fit, and the running exponents →
//!   `fit_force`, `fit_time`, `fit_running` (`.svg`, `.png`).

use std::path::{Path, PathBuf};

use experiment::chart::{self, figures};
use experiment::fit::{Extraction, fit_all};
use experiment::study::{Figure, Plot};
use experiment::{RunSummary, Trace};
use scaling_fit::protocol::Rules;

/// Draws the charts of `dir`; returns the files written.
pub fn plot(dir: &Path) -> Result<Vec<PathBuf>, String> {
    if dir.join("results.csv").exists() {
        return table(dir);
    }
    if dir.join("timeseries.csv").exists() {
        return trace(dir);
    }
    Err(format!(
        "{}: neither `timeseries.csv` (from `granimpact impact`) nor `results.csv` (from `study` or `sweep`) is there",
        dir.display()
    ))
}

fn read(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))
}

/// `F(t)` of one run.
fn trace(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let s: RunSummary = serde_json::from_str(&read(&dir.join("summary.json"))?)
        .map_err(|e| format!("{}: {e}", dir.join("summary.json").display()))?;
    let csv_path = dir.join("timeseries.csv");
    let text = read(&csv_path)?;
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |names: &[&str]| header.iter().position(|h| names.contains(h));
    let (Some(it), Some(iforce)) = (col(&["time"]), col(&["force_vertical", "force"])) else {
        return Err(format!(
            "{}: no `time` and `force_vertical` columns",
            csv_path.display()
        ));
    };
    let mut samples = Vec::new();
    for (k, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        let num = |i: usize| cells.get(i).and_then(|c| c.parse::<f64>().ok());
        match (num(it), num(iforce)) {
            (Some(t), Some(f)) => samples.push((t, f)),
            _ => {
                return Err(format!(
                    "{}: line {}: bad number",
                    csv_path.display(),
                    k + 2
                ));
            }
        }
    }
    // First contact: the first sample with a positive grain force (the
    // extraction's rule, `intruder::extract`).
    let t0 = samples
        .iter()
        .find(|(_, f)| *f > 0.0)
        .map(|(t, _)| *t)
        .ok_or_else(|| format!("{}: the intruder never touched the bed", csv_path.display()))?;
    let after: Vec<&(f64, f64)> = samples.iter().filter(|(t, _)| *t >= t0).collect();
    let step = after.len().div_ceil(Trace::POINTS).max(1);
    let tr = Trace {
        time: after
            .iter()
            .step_by(step)
            .map(|(t, _)| (t - t0) / s.time_unit)
            .collect(),
        force: after
            .iter()
            .step_by(step)
            .map(|(_, f)| f / s.force_unit)
            .collect(),
    };
    let title = format!(
        "v0/v_b = {:.3e}, F_max = {:.4e} of the force unit",
        s.speed_ratio, s.force
    );
    let stem = dir.join("trace");
    chart::draw(&figures::trace_chart(&title, &s, &tr), &stem).map_err(|e| e.to_string())?;
    Ok(vec![stem.with_extension("svg"), stem.with_extension("png")])
}

/// `F_max`, `t_max` and the running exponents of a results table.
fn table(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let path = dir.join("results.csv");
    let rows = experiment::table::from_csv(&read(&path)?, &path.display().to_string())
        .map_err(|e| e.to_string())?;
    let Some(first) = rows.first() else {
        return Err(format!("{}: no runs", path.display()));
    };
    let fits = fit_all(&rows, &Rules::default(), Extraction::Raw);
    let mut written = Vec::new();
    for (id, title, plot) in [
        ("fit_force", "F_max against v0/v_b", Plot::Force),
        ("fit_time", "t_max against v0/v_b", Plot::Time),
        ("fit_running", "Running exponents", Plot::Running),
    ] {
        let figure = Figure {
            id: id.into(),
            title: format!("{title} ({})", dir.display()),
            plot,
            models: Vec::new(),
            series: None,
            dimension: None,
        };
        let c = figures::fit_chart(&figure, &fits, first.dimension, first.alpha)
            .expect("force, time and running charts need only fits");
        let stem = dir.join(id);
        chart::draw(&c, &stem).map_err(|e| e.to_string())?;
        written.push(stem.with_extension("svg"));
        written.push(stem.with_extension("png"));
    }
    Ok(written)
}
