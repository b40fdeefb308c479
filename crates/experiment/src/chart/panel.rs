//! One chart panel: the data area and, beside it (never over the data), the
//! legend, whose entries are drawn in the style of what they name (a dashed
//! reference as a dashed line, a marker as that marker).

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

use super::draw::tick_over;
use super::{Chart, Curve};

/// The data colours (seven of Okabe–Ito, colour-blind safe, its black as a
/// dark grey; its yellow, too pale on white, replaced by a violet).
pub(super) const DATA: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
    RGBColor(80, 80, 80),
    RGBColor(117, 112, 179),
];

/// The reference colours (slopes, lines, marks).
pub(super) const REFERENCE: [RGBColor; 6] = [
    RGBColor(0, 0, 0),
    RGBColor(200, 0, 0),
    RGBColor(120, 120, 120),
    RGBColor(150, 0, 150),
    RGBColor(0, 120, 120),
    RGBColor(130, 80, 10),
];

/// How a curve looks: its colour and marker (see [`marker`]), from its own
/// style index or its place in the chart. Colour and marker both change
/// from one index to the next (8 colours and 5 markers, coprime: 40
/// distinct pairs), so two series never differ by a shade alone.
pub(super) fn look(k: usize, curve: &Curve) -> (RGBColor, usize) {
    let s = curve.style.unwrap_or(k);
    (DATA[s % DATA.len()], s % 5)
}

/// A line pattern: solid, dashed or dotted.
#[derive(Copy, Clone, PartialEq)]
pub(super) enum Pattern {
    Solid,
    Dashed,
    Dotted,
}

/// What a legend entry shows.
pub(super) enum Key {
    Marker(RGBColor, usize, bool),
    Line(RGBColor, Pattern, u32),
    Band,
}

/// A marker at `at` (data or pixel coordinates): shape 0 a disk, 1 a
/// triangle, 2 a cross, 3 a ring, 4 a larger hollow triangle; `hollow`
/// draws the outline of a disk or triangle. A hollow triangle is two
/// elements, the outline and a white inside (plotters' `TriangleMarker`
/// fills whatever its style), so this returns one or two.
fn marker<DB: DrawingBackend, C: Clone + 'static>(
    at: C,
    colour: RGBColor,
    shape: usize,
    size: i32,
    hollow: bool,
) -> Vec<DynElement<'static, DB, C>> {
    let outline = hollow || shape == 3;
    let style = if outline {
        colour.stroke_width(2)
    } else {
        ShapeStyle::from(&colour).filled()
    };
    let filled = ShapeStyle::from(&colour).filled();
    let inside = ShapeStyle::from(&WHITE).filled();
    // Circumradius minus what leaves a line about 1.5 px wide: the inradius
    // is half the circumradius, so the inner triangle is 3 px smaller.
    let hollow_triangle = |r: i32| {
        vec![
            TriangleMarker::new(at.clone(), r, filled).into_dyn(),
            TriangleMarker::new(at.clone(), r - 3, inside).into_dyn(),
        ]
    };
    match shape {
        1 if outline => hollow_triangle(size + 1),
        1 => vec![TriangleMarker::new(at, size + 1, style).into_dyn()],
        2 => vec![Cross::new(at, size, colour.stroke_width(2)).into_dyn()],
        // Larger, so that it reads as hollow beside shape 1.
        4 => hollow_triangle(size + 3),
        _ => vec![Circle::new(at, size, style).into_dyn()],
    }
}

/// Draws the legend's entries down `area`.
pub(super) fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, Key)],
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Debug| format!("legend: {e:?}");
    let (w, _) = area.dim_in_pixel();
    let font = ("sans-serif", 13).into_font();
    // Labels wrap at the panel's width (about 7 px a character).
    let chars = ((w as i32 - 46) / 7).max(12) as usize;
    let mut y = 40;
    for (label, key) in entries {
        let x = 8;
        match key {
            Key::Marker(c, shape, hollow) => {
                marker::<DB, _>((x + 12, y), *c, *shape, 5, *hollow)
                    .iter()
                    .try_for_each(|m| area.draw(m))
                    .map_err(|e| err(&e))?;
            }
            Key::Line(c, pattern, width) => {
                let style = c.stroke_width(*width);
                let segments: Vec<(i32, i32)> = match pattern {
                    Pattern::Solid => vec![(0, 24)],
                    Pattern::Dashed => vec![(0, 7), (10, 17), (20, 24)],
                    Pattern::Dotted => vec![(0, 2), (5, 7), (10, 12), (15, 17), (20, 22)],
                };
                for (a, b) in segments {
                    area.draw(&PathElement::new(vec![(x + a, y), (x + b, y)], style))
                        .map_err(|e| err(&e))?;
                }
            }
            Key::Band => {
                area.draw(&Rectangle::new(
                    [(x, y - 6), (x + 24, y + 6)],
                    RGBColor(225, 225, 225).filled(),
                ))
                .map_err(|e| err(&e))?;
            }
        }
        for (k, line) in wrap(label, chars).iter().enumerate() {
            area.draw(&Text::new(
                line.clone(),
                (x + 32, y - 7 + 15 * k as i32),
                font.clone(),
            ))
            .map_err(|e| err(&e))?;
            if k > 0 {
                y += 15;
            }
        }
        y += 22;
    }
    Ok(())
}

/// `s` in lines of at most `n` characters, broken at spaces.
fn wrap(s: &str, n: usize) -> Vec<String> {
    let mut out = vec![String::new()];
    for word in s.split(' ') {
        let last = out.last_mut().expect("one line");
        if !last.is_empty() && last.chars().count() + 1 + word.chars().count() > n {
            out.push(word.to_string());
        } else {
            if !last.is_empty() {
                last.push(' ');
            }
            last.push_str(word);
        }
    }
    out
}

/// The legend's entries for `c`, in drawing order.
pub(super) fn entries(c: &Chart) -> Vec<(String, Key)> {
    let mut v = Vec::new();
    for (k, curve) in c.curves.iter().enumerate() {
        let (colour, shape) = look(k, curve);
        let key = if curve.line {
            Key::Line(colour, Pattern::Solid, 2)
        } else {
            Key::Marker(colour, shape, false)
        };
        v.push((curve.label.clone(), key));
    }
    if c.curves.iter().any(|k| !k.runs.is_empty()) {
        v.push((
            "small hollow marks: each run; bars: the runs' range".into(),
            Key::Marker(REFERENCE[2], 0, true),
        ));
    }
    if c.curves.iter().any(|k| k.plateau.is_some()) {
        v.push((
            "dotted, in a series' colour: its M g".into(),
            Key::Line(REFERENCE[2], Pattern::Dotted, 1),
        ));
    }
    for s in &c.slopes {
        let colour = REFERENCE[s.colour % REFERENCE.len()];
        v.push((s.label.clone(), Key::Line(colour, Pattern::Dashed, 2)));
    }
    for (k, (_, label)) in c.hlines.iter().enumerate() {
        let colour = REFERENCE[k % REFERENCE.len()];
        v.push((label.clone(), Key::Line(colour, Pattern::Dotted, 1)));
    }
    for (k, (_, label)) in c.vlines.iter().enumerate() {
        let colour = REFERENCE[(k + 2) % REFERENCE.len()];
        v.push((label.clone(), Key::Line(colour, Pattern::Dashed, 2)));
    }
    let mut seen: Vec<&str> = Vec::new();
    for m in &c.marks {
        if !seen.contains(&m.label.as_str()) {
            seen.push(&m.label);
            let colour = REFERENCE[if m.filled { 1 } else { 0 }];
            v.push((m.label.clone(), Key::Marker(colour, 0, !m.filled)));
        }
    }
    if let Some(b) = &c.band {
        v.push((b.2.clone(), Key::Band));
    }
    v
}

/// Points of a dashed or dotted line across `[x0, x1]` at height `y`.
fn across(x0: f64, x1: f64, y: f64) -> Vec<(f64, f64)> {
    vec![(x0, y), (x1, y)]
}

// One function on purpose: plotters' chart context is generic over the
// backend and both coordinate types, and every element is drawn into it in
// the legend's order.
pub(super) fn body<DB, X, Y>(
    root: DrawingArea<DB, Shift>,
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
    let ylo_hi = y_range;
    let (w, _) = root.dim_in_pixel();
    let (plot, side) = root.split_horizontally((w as f64 * 0.70) as u32);
    // A long title shrinks until it fits over the plot (centred, it would
    // otherwise be cut at both ends).
    let plot_w = plot.dim_in_pixel().0;
    let title_size = (12..=19)
        .rev()
        .find(|&s| {
            plot.estimate_text_size(&c.title, &("sans-serif", s).into_text_style(&plot))
                .is_ok_and(|(tw, _)| tw + 8 <= plot_w)
        })
        .unwrap_or(12);
    let mut chart = ChartBuilder::on(&plot)
        .caption(&c.title, ("sans-serif", title_size))
        .margin(12)
        .x_label_area_size(52)
        .y_label_area_size(80)
        .build_cartesian_2d(x, y)
        .map_err(|e| err(&e))?;
    let (log_x, log_y) = (c.log_x, c.log_y);
    let decades = |a: f64, b: f64| (b / a).abs().log10();
    let (dx, dy) = (decades(x0, x1), decades(ylo_hi.0, ylo_hi.1));
    let fx = move |v: &f64| tick_over(*v, log_x, dx);
    let fy = move |v: &f64| tick_over(*v, log_y, dy);
    chart
        .configure_mesh()
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .x_desc(&c.x_label)
        .y_desc(&c.y_label)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .light_line_style(RGBColor(238, 238, 238))
        .draw()
        .map_err(|e| err(&e))?;
    let (ylo, yhi) = y_range;
    if let Some((a, b, _)) = c.band {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(a, ylo), (b, yhi)],
                RGBColor(225, 225, 225).mix(0.6).filled(),
            )))
            .map_err(|e| err(&e))?;
    }
    for (k, curve) in c.curves.iter().enumerate() {
        let (colour, shape) = look(k, curve);
        if curve.line {
            chart
                .draw_series(LineSeries::new(
                    curve.points.iter().copied(),
                    colour.stroke_width(2),
                ))
                .map_err(|e| err(&e))?;
            continue;
        }
        if let Some(yv) = curve.plateau {
            chart
                .draw_series(DashedLineSeries::new(
                    across(x0, x1, yv),
                    2,
                    5,
                    colour.stroke_width(1),
                ))
                .map_err(|e| err(&e))?;
        }
        chart
            .draw_series(
                curve
                    .runs
                    .iter()
                    .map(|&p| Circle::new(p, 2, colour.stroke_width(1))),
            )
            .map_err(|e| err(&e))?;
        chart
            .draw_series(curve.points.iter().zip(&curve.errors).map(|(p, e)| {
                ErrorBar::new_vertical(p.0, e.0, p.1, e.1, colour.stroke_width(1), 8)
            }))
            .map_err(|e| err(&e))?;
        chart
            .draw_series(
                curve
                    .points
                    .iter()
                    .flat_map(|&p| marker::<DB, _>(p, colour, shape, 5, false)),
            )
            .map_err(|e| err(&e))?;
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
            .filter(|p| p.1 >= ylo && p.1 <= yhi)
            .collect();
        chart
            .draw_series(DashedLineSeries::new(pts, 8, 5, colour.stroke_width(2)))
            .map_err(|e| err(&e))?;
    }
    for (k, (yv, _)) in c.hlines.iter().enumerate() {
        let colour = REFERENCE[k % REFERENCE.len()];
        chart
            .draw_series(DashedLineSeries::new(
                across(x0, x1, *yv),
                2,
                4,
                colour.stroke_width(1),
            ))
            .map_err(|e| err(&e))?;
    }
    for (k, (xv, _)) in c.vlines.iter().enumerate() {
        let colour = REFERENCE[(k + 2) % REFERENCE.len()];
        chart
            .draw_series(DashedLineSeries::new(
                vec![(*xv, ylo), (*xv, yhi)],
                7,
                4,
                colour.stroke_width(2),
            ))
            .map_err(|e| err(&e))?;
    }
    for m in &c.marks {
        let colour = REFERENCE[if m.filled { 1 } else { 0 }];
        chart
            .draw_series(marker::<DB, _>(m.at, colour, 0, 7, !m.filled))
            .map_err(|e| err(&e))?;
    }
    legend(&side, &entries(c))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_forty_styles_are_distinct_and_neighbours_differ_twice() {
        let styled = |s: usize| {
            look(
                0,
                &Curve {
                    style: Some(s),
                    ..Curve::default()
                },
            )
        };
        let looks: Vec<_> = (0..40).map(styled).collect();
        for (i, a) in looks.iter().enumerate() {
            for b in &looks[i + 1..] {
                assert!(a != b, "style {i} repeats");
            }
        }
        for w in looks.windows(2) {
            assert!(w[0].0 != w[1].0 && w[0].1 != w[1].1);
        }
    }

    /// A hollow triangle is white inside and its colour on its edge; a
    /// filled one is its colour at its centre (plotters' own triangle
    /// fills whatever its style, which drew every hollow triangle filled).
    #[test]
    fn a_hollow_triangle_is_white_inside() {
        let (w, h) = (40u32, 40u32);
        let draw = |shape: usize| -> Vec<u8> {
            let mut buf = vec![255u8; (w * h * 3) as usize];
            {
                let area = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
                for m in marker::<BitMapBackend<'_>, _>((20, 20), DATA[1], shape, 5, false) {
                    area.draw(&m).unwrap();
                }
                area.present().unwrap();
            }
            buf
        };
        let px = |buf: &[u8], x: u32, y: u32| {
            let k = ((y * w + x) * 3) as usize;
            (buf[k], buf[k + 1], buf[k + 2])
        };
        let colour = (DATA[1].0, DATA[1].1, DATA[1].2);
        let hollow = draw(4);
        assert_eq!(px(&hollow, 20, 20), (255, 255, 255));
        assert!((0..h).any(|y| px(&hollow, 20, y) == colour));
        let filled = draw(1);
        assert_eq!(px(&filled, 20, 20), colour);
    }
}
