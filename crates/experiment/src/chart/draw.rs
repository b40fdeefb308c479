//! Drawing a [`Chart`] as SVG and PNG with the embedded DejaVu Sans (no
//! system font libraries).

use std::path::Path;

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;
use plotters::style::FontStyle;

use super::{Chart, Corner};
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

const DATA: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
    RGBColor(80, 80, 80),
    RGBColor(240, 228, 66),
];
const REFERENCE: [RGBColor; 4] = [
    RGBColor(0, 0, 0),
    RGBColor(200, 0, 0),
    RGBColor(120, 120, 120),
    RGBColor(150, 0, 150),
];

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
        let pad = ((hi - lo) * 0.06).max(1e-12 * hi.abs().max(1.0));
        (lo - pad, hi + pad)
    }
}

/// A tick label: on a log axis only 1, 2 and 5 times a power of ten
/// (`0.002` … `5000` written out, `1e-5` beyond), others left blank; on a
/// linear axis up to four decimals.
fn tick(v: f64, log: bool) -> String {
    if log {
        // Label 1, 2 and 5 times each decade; leave the others blank.
        let e = v.log10().floor();
        let mantissa = v / 10f64.powf(e);
        let m = [1.0, 2.0, 5.0, 10.0]
            .into_iter()
            .find(|m| (mantissa - m).abs() < 1e-6 * m);
        let Some(m) = m else {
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
    match (c.log_x, c.log_y) {
        (true, true) => body(
            root,
            c,
            (x0..x1).log_scale(),
            (y0..y1).log_scale(),
            (x0, x1),
            (y0, y1),
        ),
        (true, false) => body(root, c, (x0..x1).log_scale(), y0..y1, (x0, x1), (y0, y1)),
        (false, true) => body(root, c, x0..x1, (y0..y1).log_scale(), (x0, x1), (y0, y1)),
        (false, false) => body(root, c, x0..x1, y0..y1, (x0, x1), (y0, y1)),
    }
}

// One function on purpose: plotters' chart context is generic over the
// backend and both coordinate types, and every element is drawn into it in
// legend order.
fn body<DB, X, Y>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    c: &Chart,
    x: X,
    y: Y,
    (x0, x1): (f64, f64),
    y_range: (f64, f64),
) -> Result<(), String>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let err = |e: &dyn std::fmt::Debug| format!("drawing {:?}: {e:?}", c.title);
    let mut chart = ChartBuilder::on(&root)
        .caption(&c.title, ("sans-serif", 22))
        .margin(14)
        .x_label_area_size(52)
        .y_label_area_size(80)
        .build_cartesian_2d(x, y)
        .map_err(|e| err(&e))?;
    let log_x = c.log_x;
    let log_y = c.log_y;
    let fx = move |v: &f64| tick(*v, log_x);
    let fy = move |v: &f64| tick(*v, log_y);
    chart
        .configure_mesh()
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .x_desc(&c.x_label)
        .y_desc(&c.y_label)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 18))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| err(&e))?;
    for (k, curve) in c.curves.iter().enumerate() {
        let colour = DATA[k % DATA.len()];
        let style = ShapeStyle::from(&colour).filled();
        if curve.line {
            chart
                .draw_series(LineSeries::new(
                    curve.points.iter().copied(),
                    colour.stroke_width(2),
                ))
                .map_err(|e| err(&e))?
                .label(&curve.label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
            continue;
        }
        if !curve.errors.is_empty() {
            chart
                .draw_series(curve.points.iter().zip(&curve.errors).map(|(p, e)| {
                    ErrorBar::new_vertical(p.0, e.0, p.1, e.1, colour.stroke_width(1), 8)
                }))
                .map_err(|e| err(&e))?;
        }
        if let Some(yv) = curve.plateau {
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(x0, yv), (x1, yv)],
                    2,
                    5,
                    colour.stroke_width(1),
                ))
                .map_err(|e| err(&e))?;
        }
        let shape = k / DATA.len() % 3;
        let pts = curve.points.clone();
        let series = chart
            .draw_series(
                pts.into_iter()
                    .map(move |p| -> DynElement<'static, DB, (f64, f64)> {
                        match shape {
                            0 => Circle::new(p, 5, style).into_dyn(),
                            1 => TriangleMarker::new(p, 6, style).into_dyn(),
                            _ => Cross::new(p, 5, colour.stroke_width(2)).into_dyn(),
                        }
                    }),
            )
            .map_err(|e| err(&e))?;
        series
            .label(&curve.label)
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, style));
    }
    for s in &c.slopes {
        let colour = REFERENCE[s.colour % REFERENCE.len()];
        let n = 40;
        let pts: Vec<(f64, f64)> = (0..=n)
            .map(|i| {
                let xv = if c.log_x {
                    x0 * (x1 / x0).powf(i as f64 / n as f64)
                } else {
                    x0 + (x1 - x0) * i as f64 / n as f64
                };
                (xv, s.through.1 * (xv / s.through.0).powf(s.slope))
            })
            // Only inside the plotted range (plotters would clamp the rest
            // onto the frame).
            .filter(|p| p.1 >= y_range.0 && p.1 <= y_range.1)
            .collect();
        chart
            .draw_series(DashedLineSeries::new(pts, 8, 5, colour.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label(&s.label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
    }
    for (k, (yv, label)) in c.hlines.iter().enumerate() {
        let colour = REFERENCE[k % REFERENCE.len()];
        chart
            .draw_series(DashedLineSeries::new(
                vec![(x0, *yv), (x1, *yv)],
                3,
                4,
                colour.stroke_width(1),
            ))
            .map_err(|e| err(&e))?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(1))
            });
    }
    let (ylo, yhi) = y_range;
    for (k, (xv, label)) in c.vlines.iter().enumerate() {
        let colour = REFERENCE[(k + 2) % REFERENCE.len()];
        chart
            .draw_series(DashedLineSeries::new(
                vec![(*xv, ylo), (*xv, yhi)],
                6,
                4,
                colour.stroke_width(2),
            ))
            .map_err(|e| err(&e))?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
    }
    let mut seen: Vec<&str> = Vec::new();
    for m in &c.marks {
        let colour = REFERENCE[if m.filled { 1 } else { 0 }];
        let style = if m.filled {
            ShapeStyle::from(&colour).filled()
        } else {
            colour.stroke_width(2)
        };
        let series = chart
            .draw_series(std::iter::once(Circle::new(m.at, 7, style)))
            .map_err(|e| err(&e))?;
        if !seen.contains(&m.label.as_str()) {
            seen.push(&m.label);
            series
                .label(&m.label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 6, style));
        }
    }
    chart
        .configure_series_labels()
        .position(match c.legend {
            Corner::UpperLeft => SeriesLabelPosition::UpperLeft,
            Corner::LowerLeft => SeriesLabelPosition::LowerLeft,
            Corner::UpperRight => SeriesLabelPosition::UpperRight,
            Corner::LowerRight => SeriesLabelPosition::LowerRight,
        })
        .label_font(("sans-serif", 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|e| err(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_ticks_label_one_two_five_per_decade() {
        assert_eq!(tick(0.001, true), "0.001");
        assert_eq!(tick(0.02, true), "0.02");
        assert_eq!(tick(500.0, true), "500");
        assert_eq!(tick(2e-5, true), "2e-5");
        assert_eq!(tick(1e4, true), "1e4");
        assert_eq!(tick(3.0, true), "", "only 1, 2 and 5 times a power of ten");
        assert_eq!(tick(0.25, false), "0.25");
        assert_eq!(tick(-0.0, false), "0");
        assert_eq!(tick(1.5e-4, false), "1.50e-4");
    }

    #[test]
    fn ranges_pad_the_data_and_survive_no_data() {
        let (a, b) = range([1.0, 10.0].into_iter(), true);
        assert!(a < 1.0 && b > 10.0);
        assert_eq!(range(std::iter::empty(), true), (0.1, 10.0));
        // Non-positive values are left out on a log axis.
        let (a, _) = range([-1.0, 0.0, 2.0, 4.0].into_iter(), true);
        assert!(a > 1.0 && a < 2.0);
    }
}
