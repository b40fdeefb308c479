//! Beds read from LAMMPS data files (`atom_style sphere`) instead of
//! generated: a scene's `[bed] file = "bed.data"`.
//!
//! What comes from where:
//! - **the file**: the grains (diameters, positions, velocities, spins) and
//!   the box: its horizontal bounds become the bed's width (and depth), the
//!   grains are shifted so that the box starts at 0;
//! - **the spec**: the floor's height in the file's coordinates (`floor`,
//!   default the box's lower vertical bound; the grains are shifted so the
//!   floor is at 0), whether the sides are walls or periodic (`sides`: data
//!   files do not say), the law, the gravity and the density;
//! - **masses**: the file's, by the convention of [`crate::lammps`]
//!   (`mass = density column · π d³/6`, in 2D as in 3D); they must be those
//!   of the spec's `density` (`σ_g π d²/4` in 2D, `ρ_g π d³/6` in 3D) to
//!   1e-9, else the file is refused naming the first atom that differs.
//!
//! The bed is then measured under the spec's law and gravity
//! ([`crate::BedMetrics`]): overlaps above `max_overlap` (of the smaller
//! diameter) are refused, naming the pair; a bed that does not meet the
//! static criterion of [`crate::Protocol`] is refused with its numbers
//! ([`BedError::NotStatic`]), or relaxed (damped, the drag released, then
//! verified) when the spec says `relax = true`.
//!
//! **Beds from other codes, taken as they are.** With `check = "as-is"`
//! ([`FileCheck::AsIs`]) the bed is neither relaxed nor refused when it is
//! not static: its positions and velocities are used exactly as the file
//! holds them (only overlaps above `max_overlap` are still refused), so an
//! impact can be compared number for number with the code that wrote the
//! file. Its static numbers are in its metrics, for the caller to show.
//!
//! **Frictional beds.** Data files carry no tangential contact history, so
//! the springs of a frictional bed start at zero: grains a friction force
//! held in place are out of balance at the first step, the force residual
//! shows it, and the bed is refused unless relaxed. The relax is short for
//! a bed that was static under friction elsewhere.
//!
//! The spec of the returned bed has the file's count and box filled in and
//! the file's FNV-1a-64 recorded (`file_fnv`), so results name the exact
//! file; a spec that already gives `file_fnv` refuses a file that changed.

use std::path::Path;

use dem_core::{Parallelism, Space};
use serde::{Deserialize, Serialize};

use crate::error::{BedError, file_error, invalid, io_error};
use crate::finish::{Start, finish_with};
use crate::generate::container;
use crate::lammps::DataFile;
use crate::progress::Progress;
use crate::spec::BedSpec;
use crate::{Bed, fnv1a64};

/// How a file bed is checked (`[bed] check`).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FileCheck {
    /// Static by the protocol's criterion, else refused (or relaxed with
    /// `relax = true`).
    #[default]
    Static,
    /// Taken as the file holds it: positions and velocities, no relax, not
    /// refused for motion (the caller warns with its static numbers).
    AsIs,
}

impl FileCheck {
    /// Whether it is the default, [`FileCheck::Static`].
    pub fn is_static(&self) -> bool {
        *self == FileCheck::Static
    }
}

/// Reads the bed of `spec` (whose `file` names it) from the data file at
/// `path` (the caller resolves `spec.file`, e.g. against the scene's
/// folder), checks it and measures it under the spec's law; see the module
/// docs. `progress` is called during a relax.
pub fn read_lammps_bed<S: Space>(
    spec: &BedSpec,
    path: &Path,
    max_overlap: f64,
    parallelism: Parallelism,
    mut progress: impl FnMut(&Progress),
) -> Result<Bed<S>, BedError> {
    spec.validate()?;
    if spec.file.is_none() {
        return Err(invalid("file", "(absent)", "the data file to read"));
    }
    if spec.dimension as usize != S::DIM {
        return Err(invalid(
            "dimension",
            spec.dimension,
            "the dimension of the space asked for",
        ));
    }
    if !(max_overlap.is_finite() && max_overlap > 0.0) {
        return Err(invalid("max_overlap", max_overlap, "finite and > 0"));
    }
    let bytes = std::fs::read(path).map_err(|e| io_error(path, e))?;
    let fnv = format!("{:016x}", fnv1a64(&bytes));
    if let Some(want) = &spec.file_fnv
        && *want != fnv
    {
        return Err(file_error(
            path,
            format!("the file has changed: its FNV-1a-64 is {fnv}, the scene recorded {want}"),
        ));
    }
    let text = String::from_utf8(bytes).map_err(|_| file_error(path, "not a text file"))?;
    let data = DataFile::parse(&text, path)?;
    let (particles, filled) = place::<S>(spec, &data, path, fnv)?;
    let domain = container::<S>(&filled)?;
    finish_with::<S>(
        &filled,
        Start::Given {
            particles,
            domain,
            max_overlap,
            relax: spec.relax,
            as_is: !spec.check.is_static(),
        },
        parallelism,
        &mut progress,
        None,
    )
}

/// The spec of the bed `read_lammps_bed` would return (the file's count,
/// box and FNV filled in), after every check that needs only the file: the
/// cache key of a relaxed file bed.
pub fn file_bed_spec<S: Space>(spec: &BedSpec, path: &Path) -> Result<BedSpec, BedError> {
    let bytes = std::fs::read(path).map_err(|e| io_error(path, e))?;
    let fnv = format!("{:016x}", fnv1a64(&bytes));
    let text = String::from_utf8(bytes).map_err(|_| file_error(path, "not a text file"))?;
    let data = DataFile::parse(&text, path)?;
    Ok(place::<S>(spec, &data, path, fnv)?.1)
}

/// The grains of `data` in the bed's frame and the spec with the file's
/// count and box, after every check that needs only the file.
// One function on purpose: a flat list of the checks a file must pass,
// each naming its atom, in the order they are documented above.
fn place<S: Space>(
    spec: &BedSpec,
    data: &DataFile,
    path: &Path,
    fnv: String,
) -> Result<(dem_core::Particles<S>, BedSpec), BedError> {
    let up = S::DIM - 1;
    let n = data.atoms.len();
    if n == 0 {
        return Err(file_error(path, "no atoms"));
    }
    // A 2D file has every atom in the plane z = 0 (LAMMPS's `dimension 2`).
    let flat = data.atoms.iter().all(|a| a.x[2] == 0.0 && a.v[2] == 0.0);
    if S::DIM == 3 && flat {
        return Err(file_error(
            path,
            "a 2D file (every atom at z = 0) used in a 3D scene",
        ));
    }
    if S::DIM == 2
        && let Some(a) = data.atoms.iter().find(|a| a.x[2] != 0.0 || a.v[2] != 0.0)
    {
        return Err(file_error(
            path,
            format!(
                "a 3D file (atom {} at z = {}) used in a 2D scene",
                a.id, a.x[2]
            ),
        ));
    }
    let b = data.bounds;
    for (k, axis) in ["x", "y", "z"].iter().enumerate().take(S::DIM) {
        if !(b[k][0].is_finite() && b[k][1].is_finite() && b[k][1] > b[k][0]) {
            return Err(file_error(
                path,
                format!("the box's {axis} bounds {:?} are not an interval", b[k]),
            ));
        }
    }
    for a in &data.atoms {
        for (k, axis) in ["x", "y", "z"].iter().enumerate().take(S::DIM) {
            if !(a.x[k] >= b[k][0] && a.x[k] <= b[k][1]) {
                return Err(file_error(
                    path,
                    format!(
                        "atom {} is outside the box: {axis} = {} not in [{}, {}]",
                        a.id, a.x[k], b[k][0], b[k][1]
                    ),
                ));
            }
        }
        let ok = |v: &[f64; 3]| v.iter().all(|x| x.is_finite());
        if !(ok(&a.v) && ok(&a.w)) {
            return Err(file_error(
                path,
                format!("atom {} has a non-finite velocity or spin", a.id),
            ));
        }
        let from_file = a.density * std::f64::consts::PI * a.diameter.powi(3) / 6.0;
        let from_spec = spec.density * S::ball_measure(a.diameter);
        if (from_file / from_spec - 1.0).abs() > 1e-9 {
            return Err(file_error(
                path,
                format!(
                    "atom {}: mass {from_file:e} (density column {}, the convention of bed_prep::lammps) is not the scene's bed.density = {} (mass {from_spec:e})",
                    a.id, a.density, spec.density
                ),
            ));
        }
    }
    let floor = spec.floor.unwrap_or(b[up][0]);
    let width = b[0][1] - b[0][0];
    let depth = if S::DIM == 3 { b[1][1] - b[1][0] } else { 0.0 };
    let same = |given: f64, have: f64| given == 0.0 || (given - have).abs() <= 1e-9 * have;
    if spec.grains != 0 && spec.grains != n {
        return Err(invalid_count(spec.grains, n));
    }
    if !same(spec.width, width) {
        return Err(invalid(
            "width",
            spec.width,
            "absent with `file`, or the file's box width",
        ));
    }
    if S::DIM == 3 && !same(spec.depth, depth) {
        return Err(invalid(
            "depth",
            spec.depth,
            "absent with `file`, or the file's box depth",
        ));
    }
    let mut shifted = data.clone();
    for a in &mut shifted.atoms {
        for k in 0..up {
            a.x[k] -= b[k][0];
        }
        a.x[up] -= floor;
    }
    let particles = shifted.to_particles::<S>()?;
    let filled = BedSpec {
        grains: n,
        width,
        depth,
        file_fnv: Some(fnv),
        ..spec.clone()
    };
    Ok((particles, filled))
}

fn invalid_count(given: usize, have: usize) -> BedError {
    crate::error::invalid_owned(
        "grains",
        given.to_string(),
        format!("absent with `file`, or the file's count ({have})"),
    )
}
