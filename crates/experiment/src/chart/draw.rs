//! Drawing a [`Chart`] as SVG and PNG with the embedded DejaVu Sans (no
//! system font libraries).

use std::path::Path;

use plotters::prelude::*;
use plotters::style::FontStyle;

use super::{Chart, panel};
use crate::error::Error;

/// The embedded font (DejaVu Sans, Bitstream Vera license: see
/// `crates/experiment/assets/DejaVuSans-LICENSE.txt`).
static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Registers the embedded font as "sans-serif" (once per process).
pub fn register_font() -> Result<(), String> {
    static DONE: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .map_err(|_| "the embedded font does not parse".to_string())
    })
    .clone()
}

/// The data range of the chart on one axis, padded (geometrically on a
/// log axis).
fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return if log { (0.1, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        let (a, b) = (lo.log10(), hi.log10());
        let pad = ((b - a) * 0.06).max(0.1);
        (10f64.powf(a - pad), 10f64.powf(b + pad))
    } else {
        // One value (or all equal): half its size either side, so that the
        // ticks are distinct numbers; a pad of rounding size would label
        // every tick with the same value.
        let size = hi.abs().max(lo.abs());
        let scale = if size > 0.0 { size } else { 1.0 };
        let span = hi - lo;
        let pad = if span > 1e-9 * scale {
            span * 0.06
        } else {
            0.5 * scale
        };
        (lo - pad, hi + pad)
    }
}

/// A tick label on an axis spanning `decades`, the one labeller of every
/// chart: on a log axis each power of ten once (`0.001` … `1000` written
/// out, `1e-5` beyond) and the other ticks blank, or, on an axis spanning
/// under two decades, 1, 2 and 5 times each power of ten; on a linear axis
/// up to four decimals.
pub(super) fn tick_over(v: f64, log: bool, decades: f64) -> String {
    if log {
        let e = v.log10().floor();
        let mantissa = v / 10f64.powf(e);
        let allowed: &[f64] = if decades < 2.0 {
            &[1.0, 2.0, 5.0, 10.0]
        } else {
            &[1.0, 10.0]
        };
        let Some(m) = allowed.iter().find(|m| (mantissa - **m).abs() < 1e-6 * **m) else {
            return String::new();
        };
        let x = m * 10f64.powf(e);
        let k = x.log10().floor() as i32;
        if (-3..=3).contains(&k) {
            let digits = (-k).max(0) as usize;
            format!("{x:.digits$}")
        } else {
            format!("{}e{k}", (x / 10f64.powi(k)).round())
        }
    } else if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e5) {
        format!("{v:.2e}")
    } else {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" { "0".into() } else { s.to_string() }
    }
}

/// The ticks of a log axis over `[lo, hi]`: (those [`tick_over`] labels,
/// every other `m · 10^k` for integer `m` in 1–9), each inside the range.
fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let (mut bold, mut light) = (Vec::new(), Vec::new());
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return (bold, light);
    }
    let decades = (hi / lo).log10();
    for k in lo.log10().floor() as i32..=hi.log10().ceil() as i32 {
        for m in 1..=9 {
            // Written as m × 10^k from a decimal literal, so that 0.02 is the
            // same float a label parses back to.
            let v: f64 = format!("{m}e{k}").parse().unwrap_or(f64::NAN);
            if !(lo..=hi).contains(&v) {
                continue;
            }
            if tick_over(v, true, decades).is_empty() {
                light.push(v);
            } else {
                bold.push(v);
            }
        }
    }
    (bold, light)
}

/// Writes `stem.svg` and `stem.png`.
pub fn draw(chart: &Chart, stem: &Path) -> Result<(), Error> {
    draw_grid(std::slice::from_ref(chart), 1, stem)
}

/// Writes `charts` as panels, `columns` per row, into `stem.svg` and
/// `stem.png`, each drawn under a temporary name and renamed into place.
pub fn draw_grid(charts: &[Chart], columns: usize, stem: &Path) -> Result<(), Error> {
    let name = stem
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = |ext: &str| stem.with_file_name(format!(".{name}.tmp-{}.{ext}", std::process::id()));
    let (svg, png) = (tmp("svg"), tmp("png"));
    if let Some(dir) = stem.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::Draw(format!("{}: {e}", dir.display())))?;
    }
    let drawn = grid(charts, columns, &svg, &png).map_err(Error::Draw);
    let moved = drawn.and_then(|()| {
        for (from, ext) in [(&svg, "svg"), (&png, "png")] {
            let to = stem.with_extension(ext);
            std::fs::rename(from, &to)
                .map_err(|e| Error::Draw(format!("{}: {e}", to.display())))?;
        }
        Ok(())
    });
    if moved.is_err() {
        let _ = std::fs::remove_file(&svg);
        let _ = std::fs::remove_file(&png);
    }
    moved
}

fn grid(charts: &[Chart], columns: usize, svg: &Path, png: &Path) -> Result<(), String> {
    register_font()?;
    let columns = columns.clamp(1, charts.len().max(1));
    let rows = charts.len().div_ceil(columns).max(1);
    let size = (
        900 * columns as u32 * 3 / (2 + columns as u32),
        640 * rows as u32 * 3 / (2 + rows as u32),
    );
    {
        let root = SVGBackend::new(svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| format!("{e:?}"))?;
        for (area, chart) in root.split_evenly((rows, columns)).into_iter().zip(charts) {
            on(area, chart)?;
        }
        root.present().map_err(|e| format!("{e:?}"))?;
    }
    {
        let root = BitMapBackend::new(png, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| format!("{e:?}"))?;
        for (area, chart) in root.split_evenly((rows, columns)).into_iter().zip(charts) {
            on(area, chart)?;
        }
        root.present().map_err(|e| format!("{e:?}"))?;
    }
    Ok(())
}

/// Draws `c` on `root` (one panel).
pub fn on<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    c: &Chart,
) -> Result<(), String> {
    let xs = || {
        c.curves
            .iter()
            .flat_map(|k| k.points.iter().map(|p| p.0))
            .chain(c.marks.iter().map(|m| m.at.0))
            .chain(c.vlines.iter().map(|v| v.0))
    };
    let ys = || {
        c.curves
            .iter()
            .flat_map(|k| {
                k.points
                    .iter()
                    .map(|p| p.1)
                    .chain(k.errors.iter().flat_map(|e| [e.0, e.1]))
            })
            .chain(c.marks.iter().map(|m| m.at.1))
            .chain(c.hlines.iter().map(|h| h.0))
            .chain(c.curves.iter().filter_map(|k| k.plateau))
    };
    // A log axis over less than a decade gets no tick marks from plotters
    // (Fig. 3d had a bare y axis): such an axis is drawn linear.
    let narrow = |(a, b): (f64, f64)| b / a < 10.0;
    if (c.log_x && narrow(range(xs(), true)))
        || (c.log_y && c.y_range.is_none() && narrow(range(ys(), true)))
    {
        let mut linear = c.clone();
        linear.log_x = c.log_x && !narrow(range(xs(), true));
        linear.log_y = c.log_y && !(c.y_range.is_none() && narrow(range(ys(), true)));
        return on(root, &linear);
    }
    let (x0, x1) = range(xs(), c.log_x);
    let (y0, y1) = c.y_range.unwrap_or_else(|| range(ys(), c.log_y));
    // Plotters' own log ticks start at the first power of ten inside the
    // range (an axis from 0.02 to 0.6 had no tick below 0.1): the ticks are
    // given, the labelled ones bold.
    let log = |a: f64, b: f64| {
        let (bold, light) = log_ticks(a, b);
        (a..b)
            .log_scale()
            .with_key_points(bold)
            .with_light_points(light)
    };
    match (c.log_x, c.log_y) {
        (true, true) => panel::body(root, c, log(x0, x1), log(y0, y1), (x0, x1), (y0, y1)),
        (true, false) => panel::body(root, c, log(x0, x1), y0..y1, (x0, x1), (y0, y1)),
        (false, true) => panel::body(root, c, x0..x1, log(y0, y1), (x0, x1), (y0, y1)),
        (false, false) => panel::body(root, c, x0..x1, y0..y1, (x0, x1), (y0, y1)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On an axis of many decades.
    fn tick(v: f64, log: bool) -> String {
        tick_over(v, log, f64::INFINITY)
    }

    #[test]
    fn log_ticks_label_each_decade_once() {
        assert_eq!(tick(0.001, true), "0.001");
        assert_eq!(tick(1.0, true), "1");
        assert_eq!(tick(1000.0, true), "1000");
        assert_eq!(tick(1e-5, true), "1e-5");
        assert_eq!(tick(1e4, true), "1e4");
        for between in [0.02, 2.0, 3.0, 5.0, 500.0] {
            assert_eq!(tick(between, true), "", "{between}: only powers of ten");
        }
        // Under two decades: 1, 2 and 5 of each.
        assert_eq!(tick_over(0.02, true, 1.5), "0.02");
        assert_eq!(tick_over(5.0, true, 1.5), "5");
        assert_eq!(tick_over(3.0, true, 1.5), "");
        assert_eq!(tick(0.25, false), "0.25");
        assert_eq!(tick(-0.0, false), "0");
        assert_eq!(tick(1.5e-4, false), "1.50e-4");
    }

    #[test]
    fn log_ticks_cover_the_range_below_its_first_power_of_ten() {
        // Under two decades: 1, 2 and 5 of each, also before 0.1.
        let (bold, light) = log_ticks(0.015, 0.6);
        assert_eq!(bold, [0.02, 0.05, 0.1, 0.2, 0.5]);
        assert!(light.contains(&0.03) && light.contains(&0.09) && light.contains(&0.4));
        assert!(light.iter().chain(&bold).all(|v| (0.015..=0.6).contains(v)));
        // Over many decades: each power of ten once, labelled.
        let (bold, light) = log_ticks(8.5e-4, 1.2);
        assert_eq!(bold, [1e-3, 1e-2, 0.1, 1.0]);
        assert_eq!(light.len(), 1 + 3 * 8, "9e-4, then 2–9 of three decades");
        for v in &bold {
            assert!(!tick_over(*v, true, (1.2f64 / 8.5e-4).log10()).is_empty());
        }
        assert_eq!(log_ticks(1.0, 0.5), (vec![], vec![]));
    }

    #[test]
    fn ranges_pad_the_data_and_survive_no_data() {
        let (a, b) = range([1.0, 10.0].into_iter(), true);
        assert!(a < 1.0 && b > 10.0);
        assert_eq!(range(std::iter::empty(), true), (0.1, 10.0));
        // Non-positive values are left out on a log axis.
        let (a, _) = range([-1.0, 0.0, 2.0, 4.0].into_iter(), true);
        assert!(a > 1.0 && a < 2.0);
        // One value on a linear axis: a range a tick labeller can tell apart.
        let (a, b) = range([5.0, 5.0].into_iter(), false);
        assert!(a <= 2.5 && b >= 7.5, "{a} … {b}");
        // … of its own size, not of 1: a small positive value stays positive.
        let (a, b) = range([0.03, 0.03].into_iter(), false);
        assert!(a > 0.0 && a <= 0.015 && b >= 0.045, "{a} … {b}");
    }
}
