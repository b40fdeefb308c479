//! Charts: one chart type (points with error bars, lines, reference slopes
//! and markers, on log or linear axes, the legend beside the data), drawn
//! by [`draw()`] as SVG and PNG; [`figures`] turns a study's results into its
//! charts, each series in one colour and marker across every figure of its
//! study ([`style_of`], [`start_styles`]).

/// The labels given a style so far, in order: a label's index is its style.
static STYLES: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());

/// The style index of a series label: the same label gets the same colour
/// and marker in every chart drawn after it (first come, first served),
/// until [`start_styles`] starts afresh.
pub fn style_of(label: &str) -> usize {
    let mut styles = STYLES.lock().unwrap_or_else(|e| e.into_inner());
    match styles.iter().position(|l| l == label) {
        Some(k) => k,
        None => {
            styles.push(label.to_string());
            styles.len() - 1
        }
    }
}

/// Starts the styles afresh with `labels` first, in order (a study's
/// series): they get the first styles, all distinct (40 colour–marker
/// pairs), the same in every figure of the study however many labels
/// earlier studies used.
pub fn start_styles<'a>(labels: impl IntoIterator<Item = &'a str>) {
    STYLES.lock().unwrap_or_else(|e| e.into_inner()).clear();
    for l in labels {
        style_of(l);
    }
}

pub mod draw;
pub mod figures;
mod panel;
mod plateau;
mod plots;

pub use draw::{draw, draw_grid};

/// A series of points (with optional vertical error bars) or a line.
#[derive(Clone, Debug, Default)]
pub struct Curve {
    /// Legend entry.
    pub label: String,
    /// `(x, y)`.
    pub points: Vec<(f64, f64)>,
    /// Per point `(low, high)` (empty: none).
    pub errors: Vec<(f64, f64)>,
    /// Drawn as a line instead of markers.
    pub line: bool,
    /// A horizontal plateau drawn dotted in the curve's colour (e.g. its
    /// series' `M g`).
    pub plateau: Option<f64>,
    /// Each run behind the points, drawn as small hollow marks.
    pub runs: Vec<(f64, f64)>,
    /// Its colour and marker, the same wherever the series appears
    /// (`None`: by its place in the chart).
    pub style: Option<usize>,
}

/// A reference power law `y = y0 (x/x0)^slope`, dashed.
#[derive(Clone, Debug)]
pub struct Slope {
    /// Legend entry.
    pub label: String,
    /// The exponent.
    pub slope: f64,
    /// A point it passes through.
    pub through: (f64, f64),
    /// Colour index into the reference palette.
    pub colour: usize,
}

/// A labelled marker (e.g. a peak on a trace).
#[derive(Clone, Debug)]
pub struct Mark {
    /// Where.
    pub at: (f64, f64),
    /// Legend entry (marks with equal labels share one).
    pub label: String,
    /// Filled triangle (true) or hollow circle (false).
    pub filled: bool,
}

/// A chart.
#[derive(Clone, Debug, Default)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// Axis labels (with units or dimensionless groups).
    pub x_label: String,
    /// ….
    pub y_label: String,
    /// Log axes.
    pub log_x: bool,
    /// ….
    pub log_y: bool,
    /// Data.
    pub curves: Vec<Curve>,
    /// Reference slopes.
    pub slopes: Vec<Slope>,
    /// Markers.
    pub marks: Vec<Mark>,
    /// Horizontal reference lines `(y, label)`.
    pub hlines: Vec<(f64, String)>,
    /// Vertical reference lines `(x, label)`.
    pub vlines: Vec<(f64, String)>,
    /// A shaded x range `(from, to, legend entry)`, e.g. the fit window.
    pub band: Option<(f64, f64, String)>,
    /// A fixed y range (error bars beyond it are cut at the frame).
    pub y_range: Option<(f64, f64)>,
}
