//! Charts: one chart type (points with error bars, lines, reference slopes
//! and markers, on log or linear axes), drawn by [`draw()`] as SVG and PNG;
//! [`figures`] turns a study's results into its charts.

pub mod draw;
pub mod figures;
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
    /// series' `M g`), without a legend entry.
    pub plateau: Option<f64>,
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
    /// Where the legend goes.
    pub legend: Corner,
    /// A fixed y range (error bars beyond it are cut at the frame).
    pub y_range: Option<(f64, f64)>,
}

/// A legend position.
#[derive(Copy, Clone, Debug, Default)]
pub enum Corner {
    /// Upper left (the default: rising data).
    #[default]
    UpperLeft,
    /// Lower left (falling data).
    LowerLeft,
    /// Upper right.
    UpperRight,
    /// Lower right.
    LowerRight,
}
