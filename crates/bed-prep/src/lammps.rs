//! LAMMPS data files, `atom_style sphere`.
//!
//! Columns of the `Atoms` section: `id type diameter density x y z`; of the
//! `Velocities` section: `id vx vy vz wx wy wz`. Convention for masses (as
//! LAMMPS 2021 itself writes them, also for `dimension 2`): the density
//! column is a 3D-equivalent density, `mass = density · π d³/6`, in 2D as
//! in 3D. A 2D bed's mass per area σ therefore round-trips exactly, and a
//! LAMMPS 2D file is read with the masses LAMMPS used.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

use dem_core::{Particles, Space};

use crate::error::{BedError, file_error, io_error};

/// Section names LAMMPS writes in data files.
const SECTIONS: [&str; 17] = [
    "Atoms",
    "Velocities",
    "Masses",
    "Ellipsoids",
    "Lines",
    "Triangles",
    "Bodies",
    "Bonds",
    "Angles",
    "Dihedrals",
    "Impropers",
    "Pair Coeffs",
    "PairIJ Coeffs",
    "Bond Coeffs",
    "Angle Coeffs",
    "Dihedral Coeffs",
    "Improper Coeffs",
];

/// One atom of a data file.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Atom {
    /// LAMMPS atom id (≥ 1).
    pub id: u64,
    /// Atom type (≥ 1).
    pub kind: u32,
    /// Diameter.
    pub diameter: f64,
    /// Density column (see the module docs).
    pub density: f64,
    /// Position.
    pub x: [f64; 3],
    /// Velocity.
    pub v: [f64; 3],
    /// Angular velocity.
    pub w: [f64; 3],
}

/// The contents of a data file.
#[derive(Clone, Debug, PartialEq)]
pub struct DataFile {
    /// `[lo, hi]` for x, y, z.
    pub bounds: [[f64; 2]; 3],
    /// Atoms, in file order.
    pub atoms: Vec<Atom>,
}

impl DataFile {
    /// From particles (ids become `id + 1`, all of type 1) and box bounds.
    pub fn from_particles<S: Space>(p: &Particles<S>, bounds: [[f64; 2]; 3]) -> Self {
        let mut atoms: Vec<Atom> = (0..p.len())
            .map(|i| {
                let d = 2.0 * p.radii()[i];
                let c = |v: &S::Vector, k: usize| if k < S::DIM { S::component(v, k) } else { 0.0 };
                let w = p.angular_velocities()[i];
                let spin = if S::DIM == 2 {
                    [0.0, 0.0, S::angular_component(&w, 0)]
                } else {
                    [
                        S::angular_component(&w, 0),
                        S::angular_component(&w, 1),
                        S::angular_component(&w, 2),
                    ]
                };
                Atom {
                    id: p.ids()[i] as u64 + 1,
                    kind: 1,
                    diameter: d,
                    density: p.masses()[i] / (PI * d * d * d / 6.0),
                    x: [0, 1, 2].map(|k| c(&p.positions()[i], k)),
                    v: [0, 1, 2].map(|k| c(&p.velocities()[i], k)),
                    w: spin,
                }
            })
            .collect();
        atoms.sort_by_key(|a| a.id);
        Self { bounds, atoms }
    }

    /// Particles in increasing atom-id order (so ids become 0, 1, …).
    pub fn to_particles<S: Space>(&self) -> Result<Particles<S>, BedError> {
        let mut atoms = self.atoms.clone();
        atoms.sort_by_key(|a| a.id);
        let mut p = Particles::<S>::new();
        for a in &atoms {
            let mass = a.density * PI * a.diameter.powi(3) / 6.0;
            let i = p.push(
                S::from_fn(|k| a.x[k]),
                S::from_fn(|k| a.v[k]),
                0.5 * a.diameter,
                mass,
            )?;
            p.angular_velocities_mut()[i as usize] = if S::DIM == 2 {
                S::angular_from_fn(|_| a.w[2])
            } else {
                S::angular_from_fn(|k| a.w[k])
            };
        }
        Ok(p)
    }

    /// The text of the file.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "LAMMPS data file written by granimpact bed-prep {} (atom_style sphere; density = mass/(pi d^3/6) in 2D and 3D)\n",
            crate::file::CODE_VERSION
        );
        let _ = writeln!(s, "{} atoms", self.atoms.len());
        let types = self.atoms.iter().map(|a| a.kind).max().unwrap_or(1);
        let _ = writeln!(s, "{types} atom types\n");
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            let _ = writeln!(
                s,
                "{} {} {axis}lo {axis}hi",
                self.bounds[k][0], self.bounds[k][1]
            );
        }
        let _ = writeln!(s, "\nAtoms # sphere\n");
        // `{}` prints the shortest decimal that reads back to the same f64.
        for a in &self.atoms {
            let _ = writeln!(
                s,
                "{} {} {} {} {} {} {}",
                a.id, a.kind, a.diameter, a.density, a.x[0], a.x[1], a.x[2]
            );
        }
        let _ = writeln!(s, "\nVelocities\n");
        for a in &self.atoms {
            let _ = writeln!(
                s,
                "{} {} {} {} {} {} {}",
                a.id, a.v[0], a.v[1], a.v[2], a.w[0], a.w[1], a.w[2]
            );
        }
        s
    }

    /// Writes the file atomically.
    pub fn write(&self, path: &Path) -> Result<(), BedError> {
        crate::file::write_atomic(path, self.to_text().as_bytes())
    }

    /// Reads a file.
    pub fn read(path: &Path) -> Result<Self, BedError> {
        let text = std::fs::read_to_string(path).map_err(|e| io_error(path, e))?;
        Self::parse(&text, path)
    }

    /// Parses the text of a data file (`path` only labels errors). Accepts
    /// the header keywords LAMMPS writes; the `Atoms` section must be
    /// `sphere` style; `Velocities` is optional; other sections are skipped.
    pub fn parse(text: &str, path: &Path) -> Result<Self, BedError> {
        let err = |line: usize, msg: String| file_error(path, format!("line {line}: {msg}"));
        let lines: Vec<&str> = text.lines().collect();
        let mut n_atoms: Option<usize> = None;
        let mut bounds = [[0.0, 0.0]; 3];
        let mut k = 1; // the first line is a title
        // Header.
        while k < lines.len() {
            let line = lines[k].split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                k += 1;
                continue;
            }
            let words: Vec<&str> = line.split_whitespace().collect();
            let num = |w: &str| {
                w.parse::<f64>()
                    .map_err(|_| err(k + 1, format!("not a number: {w:?}")))
            };
            if words.len() == 2 && words[1] == "atoms" {
                let n: usize = words[0]
                    .parse()
                    .map_err(|_| err(k + 1, format!("bad atom count {:?}", words[0])))?;
                // Each atom needs a line of at least 14 bytes: refuse counts
                // the file cannot hold before allocating anything.
                if n > text.len() / 14 {
                    return Err(err(
                        k + 1,
                        format!(
                            "{n} atoms announced, but the file has only {} bytes",
                            text.len()
                        ),
                    ));
                }
                n_atoms = Some(n);
            } else if words.len() == 4 && words[2].ends_with("lo") && words[3].ends_with("hi") {
                let axis = match words[2] {
                    "xlo" => 0,
                    "ylo" => 1,
                    "zlo" => 2,
                    other => return Err(err(k + 1, format!("unknown bounds keyword {other:?}"))),
                };
                bounds[axis] = [num(words[0])?, num(words[1])?];
            } else if words.len() >= 2 && words[words.len() - 1] == "types" {
                // atom types, bond types, …: nothing to keep.
            } else if SECTIONS.contains(&line) {
                break;
            } else if words.len() == 6 && words[3..] == ["xy", "xz", "yz"] {
                return Err(err(k + 1, "triclinic boxes are not supported".into()));
            } else {
                return Err(err(k + 1, format!("unrecognised header line {line:?}")));
            }
            k += 1;
        }
        let n = n_atoms.ok_or_else(|| file_error(path, "no 'N atoms' line in the header"))?;
        let mut atoms: Vec<Atom> = Vec::with_capacity(n);
        let mut index_of = std::collections::HashMap::with_capacity(n);
        let mut have_velocities = false;
        // Sections.
        while k < lines.len() {
            let raw = lines[k];
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                k += 1;
                continue;
            }
            let section = line.to_string();
            let style = raw.split('#').nth(1).map(str::trim).unwrap_or("");
            k += 1;
            // Section bodies follow a blank line.
            while k < lines.len() && lines[k].trim().is_empty() {
                k += 1;
            }
            let body_start = k;
            let mut rows = Vec::new();
            while k < lines.len() && rows.len() < n {
                let l = lines[k].split('#').next().unwrap_or("").trim();
                if l.is_empty() {
                    break;
                }
                rows.push((k + 1, l));
                k += 1;
            }
            match section.as_str() {
                "Atoms" => {
                    if !style.is_empty() && style != "sphere" {
                        return Err(err(
                            body_start,
                            format!("atom style {style:?}; only 'sphere' is read"),
                        ));
                    }
                    if rows.len() != n {
                        return Err(err(
                            body_start,
                            format!("Atoms has {} rows, the header announces {n}", rows.len()),
                        ));
                    }
                    for (ln, l) in rows {
                        let w: Vec<&str> = l.split_whitespace().collect();
                        if w.len() < 7 {
                            return Err(err(
                                ln,
                                format!("expected 'id type diameter density x y z', got {l:?}"),
                            ));
                        }
                        let f = |s: &str| {
                            s.parse::<f64>()
                                .map_err(|_| err(ln, format!("not a number: {s:?}")))
                        };
                        let id: u64 = w[0]
                            .parse()
                            .map_err(|_| err(ln, format!("bad id {:?}", w[0])))?;
                        let kind: u32 = w[1]
                            .parse()
                            .map_err(|_| err(ln, format!("bad type {:?}", w[1])))?;
                        let (diameter, density) = (f(w[2])?, f(w[3])?);
                        if !(diameter.is_finite()
                            && diameter > 0.0
                            && density.is_finite()
                            && density > 0.0)
                        {
                            return Err(err(
                                ln,
                                "diameter and density must be finite and > 0".into(),
                            ));
                        }
                        if index_of.insert(id, atoms.len()).is_some() {
                            return Err(err(ln, format!("duplicate atom id {id}")));
                        }
                        atoms.push(Atom {
                            id,
                            kind,
                            diameter,
                            density,
                            x: [f(w[4])?, f(w[5])?, f(w[6])?],
                            v: [0.0; 3],
                            w: [0.0; 3],
                        });
                    }
                }
                "Velocities" => {
                    have_velocities = true;
                    for (ln, l) in rows {
                        let w: Vec<&str> = l.split_whitespace().collect();
                        if w.len() < 7 {
                            return Err(err(
                                ln,
                                format!("expected 'id vx vy vz wx wy wz', got {l:?}"),
                            ));
                        }
                        let f = |s: &str| {
                            s.parse::<f64>()
                                .map_err(|_| err(ln, format!("not a number: {s:?}")))
                        };
                        let id: u64 = w[0]
                            .parse()
                            .map_err(|_| err(ln, format!("bad id {:?}", w[0])))?;
                        let &i = index_of.get(&id).ok_or_else(|| {
                            err(
                                ln,
                                format!("velocity for unknown atom {id} (Atoms must come first)"),
                            )
                        })?;
                        atoms[i].v = [f(w[1])?, f(w[2])?, f(w[3])?];
                        atoms[i].w = [f(w[4])?, f(w[5])?, f(w[6])?];
                    }
                }
                s if SECTIONS.contains(&s) => {} // Masses, Pair Coeffs, …: nothing we use.
                other => {
                    return Err(err(
                        body_start.saturating_sub(2).max(1),
                        format!("unknown section {other:?}"),
                    ));
                }
            }
        }
        if atoms.len() != n {
            return Err(file_error(path, format!("no Atoms section with {n} rows")));
        }
        let _ = have_velocities;
        Ok(Self { bounds, atoms })
    }
}
