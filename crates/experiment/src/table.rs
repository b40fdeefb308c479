//! The results table: one typed [`Row`] per finished run, written as CSV
//! (`results.csv`) or JSON, and read back by column name.
//!
//! The columns are declared once, with their meaning and unit, in the
//! [`Row`] struct; the CSV header is its field names, in order. Numbers are
//! written in Rust's shortest round-trip form, so a table read back gives
//! the same `f64`s.
//!
//! ```
//! use experiment::table::Row;
//! let row = Row { series: "base".into(), speed_ratio: 0.1, f_max_raw: 42.5, ..Row::default() };
//! let csv = experiment::table::to_csv(std::slice::from_ref(&row));
//! assert!(csv.starts_with("series,scene_hash,"));
//! let back = experiment::table::from_csv(&csv, "results.csv")?;
//! assert_eq!(back, vec![row]);
//! # Ok::<(), experiment::Error>(())
//! ```

use serde::{Deserialize, Serialize};

use crate::error::Error;
use crate::store::RunSummary;

/// Declares [`Row`] and its column list from one field list.
macro_rules! columns {
    ($(#[doc = $doc:literal] $name:ident: $ty:ty,)*) => {
        /// One finished run (see the module docs).
        #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
        pub struct Row {
            $(#[doc = $doc] pub $name: $ty,)*
        }

        /// The column names, in order.
        pub const COLUMNS: &[&str] = &[$(stringify!($name)),*];

        impl Row {
            fn cells(&self) -> Vec<String> {
                vec![$(Cell::write(&self.$name)),*]
            }

            fn from_cells(get: impl Fn(&str) -> Option<String>) -> Result<Self, String> {
                Ok(Self {
                    $($name: match get(stringify!($name)) {
                        Some(s) => Cell::read(&s).ok_or_else(|| format!("bad value {s:?} in column {}", stringify!($name)))?,
                        None => Default::default(),
                    },)*
                })
            }
        }
    };
}

columns! {
    /// The series (legend entry).
    series: String,
    /// Scene hash (the run's key in the store).
    scene_hash: String,
    /// Code version of the physics.
    code_version: String,
    /// Bed seed.
    seed: u64,
    /// 2 or 3.
    dimension: u8,
    /// `v0/v_b`.
    speed_ratio: f64,
    /// `v0` (scene units).
    v0: f64,
    /// Lateral position along the first horizontal axis (fraction).
    lateral: f64,
    /// Intruder diameter `D`.
    diameter: f64,
    /// `K` (2D) or `E*` (3D).
    modulus: f64,
    /// `σ_g` or `ρ_g`.
    density: f64,
    /// `σ_i` or `ρ_i`.
    intruder_density: f64,
    /// Grain friction μ.
    mu: f64,
    /// Force exponent α.
    alpha: f64,
    /// Gravity `g`.
    gravity: f64,
    /// `M g`.
    weight: f64,
    /// `K D` (2D) or `E* D²` (3D).
    force_unit: f64,
    /// `D/v_b`.
    time_unit: f64,
    /// Early-stage raw peak `F_max` (the primary observable).
    f_max_raw: f64,
    /// Its time after first contact.
    t_max_raw: f64,
    /// Early-stage smoothed peak.
    f_max_smooth: f64,
    /// Its time.
    t_max_smooth: f64,
    /// Largest raw force of the whole run.
    f_max_global: f64,
    /// Its time.
    t_max_global: f64,
    /// `F_max` / force unit.
    force: f64,
    /// `t_max` / time unit.
    time: f64,
    /// End of the early stage after first contact.
    early_end: f64,
    /// Largest overlap / smaller diameter.
    max_overlap: f64,
    /// Smoothing window.
    smoothing: f64,
    /// Why the run ended (`relaxed`, `depth`, `stopped`, `cap`, `steps`).
    stop: String,
    /// Steps.
    steps: usize,
    /// Time step.
    dt: f64,
    /// Bodies simulated.
    bodies: usize,
    /// Wall-clock seconds.
    wall_seconds: f64,
}

/// A value in a CSV cell.
trait Cell: Sized {
    fn write(&self) -> String;
    fn read(s: &str) -> Option<Self>;
}

impl Cell for String {
    fn write(&self) -> String {
        // A label never holds a comma or a quote: `series_label` replaces
        // commas, and explicit labels are checked when a table is written.
        self.replace([',', '"', '\n'], " ")
    }
    fn read(s: &str) -> Option<Self> {
        Some(s.to_string())
    }
}

macro_rules! numeric_cell {
    ($($t:ty),*) => {$(
        impl Cell for $t {
            fn write(&self) -> String {
                self.to_string()
            }
            fn read(s: &str) -> Option<Self> {
                s.trim().parse().ok()
            }
        }
    )*};
}
numeric_cell!(f64, u64, u8, usize);

impl Row {
    /// The row of a finished run of series `series`.
    pub fn of(series: &str, s: &RunSummary) -> Self {
        let sc = &s.scene;
        Self {
            series: series.to_string(),
            scene_hash: s.scene_hash.clone(),
            code_version: s.code_version.clone(),
            seed: s.seed,
            dimension: sc.bed.dimension,
            speed_ratio: s.speed_ratio,
            v0: sc.intruder.speed,
            lateral: sc.intruder.lateral_fraction(0),
            diameter: sc.intruder.diameter,
            modulus: sc.bed.law.modulus,
            density: sc.bed.density,
            intruder_density: sc.intruder.density,
            mu: sc.bed.law.mu,
            alpha: sc.bed.law.alpha,
            gravity: sc.bed.gravity,
            weight: s.weight,
            force_unit: s.force_unit,
            time_unit: s.time_unit,
            f_max_raw: s.f_max_raw,
            t_max_raw: s.t_max_raw,
            f_max_smooth: s.f_max_smooth,
            t_max_smooth: s.t_max_smooth,
            f_max_global: s.f_max_global,
            t_max_global: s.t_max_global,
            force: s.force,
            time: s.time,
            early_end: s.early_end,
            max_overlap: s.max_overlap,
            smoothing: s.smoothing,
            stop: s.stop.name().to_string(),
            steps: s.steps,
            dt: s.dt,
            bodies: s.bodies,
            wall_seconds: s.wall_seconds,
        }
    }
}

/// The rows as CSV (a header of [`COLUMNS`], then one line per row).
pub fn to_csv(rows: &[Row]) -> String {
    let mut s = COLUMNS.join(",");
    s.push('\n');
    for r in rows {
        s.push_str(&r.cells().join(","));
        s.push('\n');
    }
    s
}

/// The rows as pretty JSON (a list of objects).
pub fn to_json(rows: &[Row]) -> String {
    serde_json::to_string_pretty(rows).expect("rows encode")
}

/// Rows read back from CSV `text` by column name (`name` names the file in
/// errors). A column the table lacks reads as its default; a table without
/// a `series` column is one series, `base`.
pub fn from_csv(text: &str, name: &str) -> Result<Vec<Row>, Error> {
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| Error::Input(format!("{name}: empty table")))?
        .split(',')
        .collect();
    for need in [
        "speed_ratio",
        "f_max_raw",
        "t_max_raw",
        "force_unit",
        "time_unit",
        "weight",
    ] {
        if !header.contains(&need) {
            return Err(Error::Input(format!("{name}: no column {need:?}")));
        }
    }
    let mut rows = Vec::new();
    for (k, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let cells: Vec<&str> = line.split(',').collect();
        let get = |col: &str| {
            header
                .iter()
                .position(|h| *h == col)
                .and_then(|i| cells.get(i))
                .map(|s| s.to_string())
        };
        let mut row = Row::from_cells(get)
            .map_err(|e| Error::Input(format!("{name}: line {}: {e}", k + 2)))?;
        if row.series.is_empty() {
            row.series = "base".into();
        }
        if row.force == 0.0 && row.force_unit > 0.0 {
            row.force = row.f_max_raw / row.force_unit;
        }
        if row.time == 0.0 && row.time_unit > 0.0 {
            row.time = row.t_max_raw / row.time_unit;
        }
        rows.push(row);
    }
    Ok(rows)
}
