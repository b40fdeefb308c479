//! Fig. 1 (ours): synthetic photoelastic images of the 2D bed at six times
//! around `t_max`, with the force trace below and the six times marked.
//!
//! Each grain is drawn with the dark-field intensity of a circular
//! polariscope, `I = sin²(c (σ1 − σ2))`, where `σ1 − σ2 =
//! sqrt((σxx − σyy)² + 4 σxy²)` is its principal stress difference from
//! the contact forces (`dem_core::snapshot::particle_stress`) and
//! `c = π / (2 Δσ_ref)` with `Δσ_ref` the 95th percentile of `σ1 − σ2`
//! among the grains in view at `t_max`: grains at that stress are
//! brightest, twice it dark again (the first fringe). The stresses come
//! from VTK snapshots the library writes during a second, identical run
//! (runs are bitwise reproducible).

use std::path::Path;

use bed_prep::BedCache;
use dem_core::Parallelism;
use experiment::chart::{Chart, Curve, draw as plot};
use experiment::{run_scene, run_scene_with};
use intruder::ImpactSpec;
use plotters::prelude::*;

/// One parsed snapshot: position, radius, kind and `σ1 − σ2` per body.
struct Frame {
    x: Vec<[f64; 2]>,
    r: Vec<f64>,
    kind: Vec<u32>,
    dsigma: Vec<f64>,
}

/// Reads what the figure needs from a legacy VTK file written by
/// `dem_core::snapshot::write_vtk`.
fn read_vtk(path: &Path) -> Result<Frame, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let lines: Vec<&str> = text.lines().collect();
    let find = |head: &str| {
        lines
            .iter()
            .position(|l| l.starts_with(head))
            .ok_or_else(|| format!("{}: no {head:?} section", path.display()))
    };
    let num = |s: &str| {
        s.parse::<f64>()
            .map_err(|e| format!("{}: {s:?}: {e}", path.display()))
    };
    let p = find("POINTS")?;
    let n: usize = lines[p]
        .split_whitespace()
        .nth(1)
        .and_then(|v| v.parse().ok())
        .ok_or("bad POINTS line")?;
    let mut x = Vec::with_capacity(n);
    for l in &lines[p + 1..p + 1 + n] {
        let v: Vec<&str> = l.split_whitespace().collect();
        x.push([num(v[0])?, num(v[1])?]);
    }
    let scalars = |name: &str| -> Result<Vec<f64>, String> {
        let k = find(&format!("SCALARS {name}"))? + 2;
        lines[k..k + n].iter().map(|l| num(l.trim())).collect()
    };
    let r = scalars("radius")?;
    let kind = scalars("kind")?.into_iter().map(|k| k as u32).collect();
    let t = find("TENSORS stress")? + 1;
    let mut dsigma = Vec::with_capacity(n);
    for i in 0..n {
        let row = |k: usize| -> Result<Vec<f64>, String> {
            lines[t + 3 * i + k].split_whitespace().map(num).collect()
        };
        let (a, b) = (row(0)?, row(1)?);
        let (sxx, sxy, syy) = (a[0], 0.5 * (a[1] + b[0]), b[1]);
        dsigma.push(((sxx - syy).powi(2) + 4.0 * sxy * sxy).sqrt());
    }
    Ok(Frame { x, r, kind, dsigma })
}

/// Runs the scene twice (once to find `t0` and `t_max`, once writing six
/// snapshots around `t_max`) and draws `<stem>.svg`/`.png`.
pub fn make(spec: &ImpactSpec, stem: &Path, tmp: &Path) -> Result<String, String> {
    let cache = BedCache::default_location();
    let par = Parallelism::Threads(2);
    let rec = run_scene(spec, &cache, par, |_| {}).map_err(|e| e.to_string())?;
    let peak = rec.peak.ok_or("the intruder never touched the bed")?;
    let fractions = [0.25, 0.5, 0.75, 1.0, 1.5, 2.5];
    let times: Vec<f64> = fractions
        .iter()
        .map(|f| peak.t0 + f * peak.t_max_raw)
        .collect();
    std::fs::create_dir_all(tmp).map_err(|e| e.to_string())?;
    let snaps = intruder::Snapshots {
        times: &times,
        dir: tmp,
    };
    run_scene_with(spec, &cache, par, Some(snaps), |_| {}).map_err(|e| e.to_string())?;
    let frames: Vec<Frame> = (0..times.len())
        .map(|k| read_vtk(&tmp.join(format!("snapshot_{k:03}.vtk"))))
        .collect::<Result<_, _>>()?;
    let g = spec.groups();
    let d = spec.intruder.diameter;
    let first = rec
        .samples
        .iter()
        .position(|s| s.time >= peak.t0)
        .unwrap_or(0);
    let h0 = rec.samples[first].height;
    let xc = spec.intruder.lateral_fraction(0) * spec.bed.width;
    let (xr, yr) = ((xc - 3.0 * d, xc + 3.0 * d), (h0 - 3.5 * d, h0 + 0.9 * d));
    let in_view = |x: &[f64; 2]| x[0] >= xr.0 && x[0] <= xr.1 && x[1] >= yr.0 && x[1] <= yr.1;
    // Δσ_ref from the t_max frame (index 3).
    let mut at_peak: Vec<f64> = frames[3]
        .x
        .iter()
        .zip(&frames[3].dsigma)
        .zip(&frames[3].kind)
        .filter(|((x, _), k)| **k == 0 && in_view(x))
        .map(|((_, s), _)| *s)
        .collect();
    at_peak.sort_by(f64::total_cmp);
    let reference = at_peak
        .get((0.95 * at_peak.len() as f64) as usize)
        .copied()
        .filter(|v| *v > 0.0)
        .ok_or("no stressed grain in view")?;
    let c = std::f64::consts::PI / (2.0 * reference);
    // The trace below, with the six times.
    let trace = Chart {
        title: format!(
            "Grain force on the intruder, v0/v_b = {:.2}: the six frames above",
            g.speed(spec.intruder.speed)
        ),
        x_label: "(t − t0) v_b / D".into(),
        y_label: "F / F_max".into(),
        curves: vec![Curve {
            label: "F(t)".into(),
            points: rec
                .samples
                .iter()
                .filter(|s| s.time >= peak.t0 && s.time <= peak.t0 + 3.0 * peak.t_max_raw)
                .map(|s| (g.time(s.time - peak.t0), s.force / peak.f_max_raw))
                .collect(),
            line: true,
            ..Curve::default()
        }],
        vlines: fractions
            .iter()
            .enumerate()
            .map(|(k, f)| {
                (
                    g.time(f * peak.t_max_raw),
                    format!("frame {}: {f} t_max", k + 1),
                )
            })
            .collect(),
        ..Chart::default()
    };
    plot::register_font()?;
    let view = View {
        frames: &frames,
        fractions: &fractions,
        xr,
        yr,
        c,
        trace: &trace,
    };
    view.render(SVGBackend::new(&stem.with_extension("svg"), (1500, 1100)).into_drawing_area())?;
    view.render(BitMapBackend::new(&stem.with_extension("png"), (1500, 1100)).into_drawing_area())?;
    let _ = std::fs::remove_dir_all(tmp);
    Ok(format!(
        "Scene `{}` (2D, D = {d} d, v0/v_b = {:.2}): F_max/(K D) = {:.4e}, t_max v_b/D = {:.4e}; intensity I = sin²(c (σ1 − σ2)) with c = π/(2 × {reference:.3e}), the 95th percentile of σ1 − σ2 among the grains in view at t_max.",
        experiment::scene_hash(spec),
        g.speed(spec.intruder.speed),
        g.force(peak.f_max_raw),
        g.time(peak.t_max_raw)
    ))
}

/// What one drawing of the figure needs.
struct View<'a> {
    frames: &'a [Frame],
    fractions: &'a [f64],
    xr: (f64, f64),
    yr: (f64, f64),
    c: f64,
    trace: &'a Chart,
}

impl View<'_> {
    fn render<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), String> {
        let (xr, yr) = (self.xr, self.yr);
        let in_view = |x: &[f64; 2]| x[0] >= xr.0 && x[0] <= xr.1 && x[1] >= yr.0 && x[1] <= yr.1;
        root.fill(&WHITE).map_err(|e| format!("{e:?}"))?;
        let (top, bottom) = root.split_vertically((root.dim_in_pixel().1 as f64 * 0.68) as u32);
        for (k, area) in top.split_evenly((2, 3)).into_iter().enumerate() {
            let Some(f) = self.frames.get(k) else { break };
            let mut chart = ChartBuilder::on(&area)
                .caption(
                    format!("{}: t − t0 = {} t_max", k + 1, self.fractions[k]),
                    ("sans-serif", 16),
                )
                .margin(6)
                .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
                .map_err(|e| format!("{e:?}"))?;
            let (px, _) = chart.plotting_area().dim_in_pixel();
            let scale = px as f64 / (xr.1 - xr.0);
            chart
                .plotting_area()
                .fill(&BLACK)
                .map_err(|e| format!("{e:?}"))?;
            let c = self.c;
            let circles = (0..f.x.len()).filter(|&i| in_view(&f.x[i])).map(|i| {
                let rp = (f.r[i] * scale).max(1.0) as i32;
                let colour = if f.kind[i] == 0 {
                    let v = (c * f.dsigma[i]).sin().powi(2);
                    let l = (255.0 * v) as u8;
                    RGBColor(l, l, (0.85 * l as f64) as u8).filled()
                } else {
                    RGBColor(150, 110, 60).filled()
                };
                Circle::new((f.x[i][0], f.x[i][1]), rp, colour)
            });
            chart.draw_series(circles).map_err(|e| format!("{e:?}"))?;
        }
        plot::on(bottom, self.trace)?;
        root.present().map_err(|e| format!("{e:?}"))?;
        Ok(())
    }
}
