//! Snapshots for looking at a run: legacy VTK files (ParaView, VisIt) of the
//! particles, written by hand.
//!
//! Each file is an `UNSTRUCTURED_GRID` of vertex cells, one per particle,
//! with point data: `id`, `kind` (0 grain, 1 intruder, …), `radius`, `velocity`, `force` (contact force),
//! `angular_velocity` and the per-particle stress tensor
//! $$\sigma_i = \frac{1}{V_i}\sum_{c} \mathbf r_{ic} \otimes \mathbf f_{c},$$
//! summed over the particle's contacts `c` (branch vector `r_ic` from the
//! centre to the contact point, `f_c` the contact force on the particle;
//! `V_i` its area in 2D, volume in 3D; compression is negative). In 2D the
//! third components are zero. Files are written atomically.

use std::fmt::Write as _;
use std::path::Path;

use contact_laws::{ContactLaw, Space};

use crate::error::DemError;
use crate::simulation::{Partner, Simulation};

/// Per-particle stress tensors `σ_i` (row-major 3 × 3) from the contacts.
pub fn particle_stress<S: Space, L: ContactLaw<S>>(sim: &Simulation<S, L>) -> Vec<[f64; 9]> {
    let p = sim.particles();
    let mut out = vec![[0.0; 9]; p.len()];
    let mut add = |i: usize, branch: S::Vector, f: S::Vector| {
        for a in 0..S::DIM {
            for b in 0..S::DIM {
                out[i][3 * a + b] += S::component(&branch, a) * S::component(&f, b);
            }
        }
    };
    for c in sim.contacts() {
        let ri = p.radii()[c.i] - 0.5 * c.overlap;
        add(c.i, c.normal * (-ri), c.force);
        if let Partner::Particle(j) = c.partner {
            let rj = p.radii()[j] - 0.5 * c.overlap;
            add(j, c.normal * rj, -c.force);
        }
    }
    for (i, s) in out.iter_mut().enumerate() {
        let v = S::ball_measure(2.0 * p.radii()[i]);
        for x in s.iter_mut() {
            *x /= v;
        }
    }
    out
}

/// Writes a legacy VTK snapshot of the current state to `path`.
pub fn write_vtk<S: Space, L: ContactLaw<S>>(
    sim: &Simulation<S, L>,
    path: &Path,
    title: &str,
) -> Result<(), DemError> {
    let p = sim.particles();
    let n = p.len();
    let c3 = |v: &S::Vector| [0, 1, 2].map(|k| if k < S::DIM { S::component(v, k) } else { 0.0 });
    let mut s = String::with_capacity(200 * n);
    let _ = writeln!(s, "# vtk DataFile Version 3.0");
    let _ = writeln!(s, "{}", title.replace('\n', " "));
    let _ = writeln!(s, "ASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS {n} double");
    for x in p.positions() {
        let [a, b, c] = c3(x);
        let _ = writeln!(s, "{a} {b} {c}");
    }
    let _ = writeln!(s, "CELLS {n} {}", 2 * n);
    for i in 0..n {
        let _ = writeln!(s, "1 {i}");
    }
    let _ = writeln!(s, "CELL_TYPES {n}");
    for _ in 0..n {
        let _ = writeln!(s, "1");
    }
    let _ = writeln!(s, "POINT_DATA {n}\nSCALARS id int 1\nLOOKUP_TABLE default");
    for id in p.ids() {
        let _ = writeln!(s, "{id}");
    }
    let _ = writeln!(s, "SCALARS kind int 1\nLOOKUP_TABLE default");
    for k in p.kinds() {
        let _ = writeln!(s, "{}", k.0);
    }
    let _ = writeln!(s, "SCALARS radius double 1\nLOOKUP_TABLE default");
    for r in p.radii() {
        let _ = writeln!(s, "{r}");
    }
    for (name, values) in [("velocity", p.velocities()), ("force", p.forces())] {
        let _ = writeln!(s, "VECTORS {name} double");
        for v in values {
            let [a, b, c] = c3(v);
            let _ = writeln!(s, "{a} {b} {c}");
        }
    }
    let _ = writeln!(s, "VECTORS angular_velocity double");
    for w in p.angular_velocities() {
        let comps: Vec<f64> = (0..S::ANGULAR_DIM)
            .map(|k| S::angular_component(w, k))
            .collect();
        let [a, b, c] = if S::ANGULAR_DIM == 1 {
            [0.0, 0.0, comps[0]]
        } else {
            [comps[0], comps[1], comps[2]]
        };
        let _ = writeln!(s, "{a} {b} {c}");
    }
    let _ = writeln!(s, "TENSORS stress double");
    for t in particle_stress(sim) {
        let _ = writeln!(
            s,
            "{} {} {}\n{} {} {}\n{} {} {}",
            t[0], t[1], t[2], t[3], t[4], t[5], t[6], t[7], t[8]
        );
    }
    write_atomic(path, s.as_bytes())
}

fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), DemError> {
    crate::io::write_atomic(path, bytes).map_err(|e| {
        crate::error::invalid(
            "snapshot path",
            format!("{}: {e}", path.display()),
            "a writable file",
        )
    })
}
