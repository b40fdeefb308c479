//! Fig. 2a (ours): one impact per lab grain (soft, medium, hard) of the
//! virtual experiment, seen as the lab sees it, in SI units. Top row: the
//! intruder's downward speed `v(t)` from the camera and the engine's. Bottom
//! row: the force from tracking, `M (ḧ + g)` through the camera's filter
//! (`experiment::camera`), against the grain force on the intruder at each
//! frame (the engine's sum of contact forces: the counterpart of the
//! calibrated photoelastic signal). The paper's frame rates: 10,000, 25,000
//! and 40,000 frames/s; the filter's window is 11 frames for all three,
//! chosen before any run was looked at (the paper does not give its own).

use std::path::Path;

use bed_prep::BedCache;
use dem_core::Parallelism;
use experiment::camera::{Camera, interpolate};
use experiment::chart::{Chart, Curve, Mark, draw_grid};
use experiment::run_scene;
use experiment::study::Study;
use intruder::ImpactSpec;

/// The grain types with the paper's frame rates (frames per second).
const GRAINS: [(&str, f64); 3] = [("soft", 10_000.0), ("medium", 25_000.0), ("hard", 40_000.0)];

/// Frames in the differentiating filter's window.
const WINDOW: usize = 11;

/// The scene drawn for grain type `kind`: of the bronze series
/// `"<kind>, D = …"`, the middle one (D = 12.7 cm at full scale), at its
/// middle speed and middle lateral position.
fn scene_of(study: &Study, kind: &str) -> Option<ImpactSpec> {
    let prefix = format!("{kind}, D = ");
    let series: Vec<_> = study
        .series
        .iter()
        .filter(|s| s.label.starts_with(&prefix))
        .collect();
    let s = series.get(series.len() / 2)?;
    let mut speeds: Vec<f64> = s.scenes.iter().map(|c| c.intruder.speed).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    let v = *speeds.get(speeds.len() / 2)?;
    let at: Vec<&ImpactSpec> = s.scenes.iter().filter(|c| c.intruder.speed == v).collect();
    at.get(at.len() / 2).map(|c| (*c).clone())
}

/// Runs the scenes (not stored) and draws `<stem>.svg`/`.png`; the text
/// for the report.
pub fn make(study: &Study, stem: &Path, threads: usize) -> Result<String, String> {
    let cache = BedCache::default_location();
    let par = Parallelism::Threads(threads);
    let (mut top, mut bottom) = (Vec::new(), Vec::new());
    let mut rows = Vec::new();
    for (kind, rate) in GRAINS {
        let Some(spec) = scene_of(study, kind) else {
            continue;
        };
        let rec = run_scene(&spec, &cache, par, |_| {}).map_err(|e| format!("{kind}: {e}"))?;
        let seconds = rec.wall_seconds;
        let peak = rec
            .peak
            .ok_or_else(|| format!("{kind}: the intruder never touched the bed"))?;
        let cam = Camera::new(rate, WINDOW).map_err(|e| e.to_string())?;
        let time: Vec<f64> = rec.samples.iter().map(|s| s.time).collect();
        let height: Vec<f64> = rec.samples.iter().map(|s| s.height).collect();
        let seen = cam
            .track(&time, &height)
            .map_err(|e| format!("{kind}: {e}"))?;
        let tracked = seen.force(rec.mass, spec.bed.gravity);
        let force: Vec<f64> = rec.samples.iter().map(|s| s.force).collect();
        let grain = interpolate(&time, &force, &seen.time);
        let ms = |t: f64| 1e3 * (t - peak.t0);
        let shown = |k: usize| seen.time[k] >= peak.t0 - 2.0 * cam.interval();
        let frames: Vec<usize> = (0..seen.time.len()).filter(|&k| shown(k)).collect();
        let title = format!("{kind} (v_b = {:.0} m/s): speed", rec.vb);
        top.push(Chart {
            title: title.clone(),
            x_label: "t − t_contact (ms)".into(),
            y_label: "downward speed v (m/s)".into(),
            curves: vec![
                Curve {
                    label: "engine".into(),
                    points: rec
                        .samples
                        .iter()
                        .filter(|s| s.time >= peak.t0 - 2.0 * cam.interval())
                        .map(|s| (ms(s.time), -s.velocity))
                        .collect(),
                    line: true,
                    style: Some(1),
                    ..Curve::default()
                },
                Curve {
                    label: format!("camera, {:.0}k fps", rate / 1e3),
                    points: frames
                        .iter()
                        .filter(|&&k| seen.velocity[k].is_finite())
                        .map(|&k| (ms(seen.time[k]), -seen.velocity[k]))
                        .collect(),
                    line: true,
                    style: Some(0),
                    ..Curve::default()
                },
            ],
            ..Chart::default()
        });
        let tracked_peak = frames
            .iter()
            .filter(|&&k| tracked[k].is_finite())
            .map(|&k| (seen.time[k], tracked[k]))
            .fold(
                (f64::NAN, f64::NEG_INFINITY),
                |m, p| if p.1 > m.1 { p } else { m },
            );
        bottom.push(Chart {
            title: format!("{kind}: force on the intruder"),
            x_label: "t − t_contact (ms)".into(),
            y_label: "force (N)".into(),
            curves: vec![
                Curve {
                    label: "grain force".into(),
                    points: frames
                        .iter()
                        .map(|&k| (ms(seen.time[k]), grain[k]))
                        .collect(),
                    line: true,
                    style: Some(1),
                    ..Curve::default()
                },
                Curve {
                    label: "tracking".into(),
                    points: frames
                        .iter()
                        .filter(|&&k| tracked[k].is_finite())
                        .map(|&k| (ms(seen.time[k]), tracked[k]))
                        .collect(),
                    line: true,
                    style: Some(0),
                    ..Curve::default()
                },
            ],
            marks: vec![
                Mark {
                    at: (ms(peak.t0 + peak.t_max_raw), peak.f_max_raw),
                    label: "F_max (engine)".into(),
                    filled: false,
                },
                Mark {
                    at: (ms(tracked_peak.0), tracked_peak.1),
                    label: "tracked peak".into(),
                    filled: true,
                },
            ],
            hlines: vec![(rec.weight, "M g".into())],
            ..Chart::default()
        });
        rows.push(format!(
            "| {kind} | {:.0} | {:.2} | {:.2} | {:.3e} | {:.2} | {:.2} | {:.2} | {:.2} | {} | {:.0} |",
            rec.vb,
            100.0 * spec.intruder.diameter,
            spec.intruder.speed,
            spec.intruder.speed / rec.vb,
            peak.f_max_raw,
            tracked_peak.1,
            peak.f_max_raw / tracked_peak.1,
            1e3 * peak.t_max_raw,
            rec.samples.len(),
            seconds
        ));
    }
    if top.is_empty() {
        return Err("fig2a: the virtual study has no soft, medium or hard series".into());
    }
    let columns = top.len();
    let charts: Vec<Chart> = top.into_iter().chain(bottom).collect();
    draw_grid(&charts, columns, stem).map_err(|e| e.to_string())?;
    Ok(format!(
        "One run per grain type (the middle bronze intruder, D = 12.7 cm at full scale, at the middle speed and lateral position of the virtual study's series; bed as in `studies/virtual.toml`). Top: the intruder's downward speed, from the engine at every step and from the camera. Bottom: *grain force*, the engine's sum of contact forces on the intruder read at each frame (the counterpart of the calibrated photoelastic signal), and *tracking*, `M (ḧ + g)` from the camera's heights; the intruder was tracked by a camera at the paper's frame rate with an {WINDOW}-frame quadratic Savitzky–Golay filter (`experiment::camera`: exact for a constant force, a component at the Nyquist frequency attenuated 212×). `F_max` is the engine's early-stage peak of the grain force; the tracked peak is the largest `M (ḧ + g)` after contact.\n\n| grains | v_b (m/s) | D (cm) | v0 (m/s) | v0/v_b | F_max (N) | tracked peak (N) | F_max / tracked | t_max (ms) | steps | wall (s) |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n{}\n\nWall: the impact's own, on {threads} thread(s), the bed's making not included.\n",
        rows.join("\n")
    ))
}
