//! Beds read from LAMMPS data files (`bed_prep::read_lammps_bed`): a bed
//! written and read back is the same bed and static; the box, the floor and
//! the masses follow the documented rules; bad files get one clear line;
//! a bed that is not static is refused with its numbers, or relaxed.

use std::path::{Path, PathBuf};

use bed_prep::lammps::{Atom, DataFile};
use bed_prep::{Bed, BedError, BedSpec, read_lammps_bed, settle};
use dem_core::{Dim2, Dim3, Parallelism, Space};

const PAR: Parallelism = Parallelism::Threads(1);

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bed-prep-file-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn settled_2d() -> Bed<Dim2> {
    let spec = BedSpec {
        seed: 31,
        width: 8.0,
        ..BedSpec::paper_2d(60)
    };
    settle(&spec, PAR, |_| {}).unwrap()
}

fn top<S: Space>(bed: &Bed<S>) -> f64 {
    bed.particles
        .positions()
        .iter()
        .map(|x| S::component(x, S::DIM - 1))
        .fold(0.0, f64::max)
        + 2.0
}

/// The data file of `bed`, shifted by `offset` (the box moves with it).
fn data_of<S: Space>(bed: &Bed<S>, offset: [f64; 3]) -> DataFile {
    let h = bed.spec.horizontal();
    let mut bounds = if S::DIM == 2 {
        [[0.0, h[0]], [0.0, top(bed)], [-0.5, 0.5]]
    } else {
        [[0.0, h[0]], [0.0, h[1]], [0.0, top(bed)]]
    };
    for k in 0..S::DIM {
        bounds[k][0] += offset[k];
        bounds[k][1] += offset[k];
    }
    let mut d = DataFile::from_particles(&bed.particles, bounds);
    for a in &mut d.atoms {
        for k in 0..S::DIM {
            a.x[k] += offset[k];
        }
    }
    d
}

/// The scene's side of a file bed: `bed`'s law, gravity, density and sides.
fn file_spec(bed: &BedSpec, file: &Path) -> BedSpec {
    BedSpec {
        grains: 0,
        width: 0.0,
        depth: 0.0,
        seed: 1,
        sizes: Default::default(),
        placement: Default::default(),
        file: Some(file.display().to_string()),
        ..bed.clone()
    }
}

fn read<S: Space>(spec: &BedSpec, path: &Path) -> Result<Bed<S>, BedError> {
    read_lammps_bed::<S>(spec, path, 0.5, PAR, |_| {})
}

#[test]
fn a_bed_written_and_read_back_is_the_same_static_bed() {
    let dir = tempdir("round-trip");
    let bed = settled_2d();
    // Moved by (5, 3) in the file, with the floor stated at 3.
    let path = dir.join("bed.data");
    data_of(&bed, [5.0, 3.0, 0.0]).write(&path).unwrap();
    let spec = BedSpec {
        floor: Some(3.0),
        ..file_spec(&bed.spec, &path)
    };
    let back = read::<Dim2>(&spec, &path).unwrap();
    assert_eq!(back.spec.grains, 60);
    assert_eq!(back.spec.width, 8.0);
    assert!(back.spec.file_fnv.is_some());
    assert_eq!(back.metrics.steps, 0, "static as read: no relax");
    let (a, b) = (&bed.particles, &back.particles);
    for id in 0..60u32 {
        let (i, j) = (a.index_of(id).unwrap(), b.index_of(id).unwrap());
        // Text round trip (17 significant digits) and the shift: a few ulps.
        assert!((a.positions()[i] - b.positions()[j]).norm() < 1e-12);
        assert_eq!(a.masses()[i], b.masses()[j]);
    }
    assert!((back.metrics.packing_fraction - bed.metrics.packing_fraction).abs() < 1e-9);
    assert!((back.metrics.coordination - bed.metrics.coordination).abs() < 1e-9);
    // The recorded checksum refuses a changed file.
    let mut changed = data_of(&bed, [5.0, 3.0, 0.0]);
    changed.atoms[0].v[0] = 1e-9;
    changed.write(&path).unwrap();
    let e = read::<Dim2>(&back.spec, &path).unwrap_err();
    assert!(e.to_string().contains("has changed"), "{e}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn bad_files_get_one_clear_line() {
    let dir = tempdir("bad");
    let bed = settled_2d();
    let path = dir.join("bed.data");
    let spec = file_spec(&bed.spec, &path);
    let good = data_of(&bed, [0.0; 3]);
    let check = |data: DataFile, spec: &BedSpec, expect: &str| {
        data.write(&path).unwrap();
        let e = read::<Dim2>(spec, &path).unwrap_err().to_string();
        assert!(e.contains(expect), "{expect:?} not in: {e}");
        assert!(!e.contains('\n'), "{e}");
    };
    // An atom outside the box.
    let mut d = good.clone();
    d.atoms[3].x[0] = 9.5;
    check(d, &spec, "outside the box");
    // A 3D file in a 2D scene.
    let mut d = good.clone();
    d.atoms[0].x[2] = 0.3;
    check(d, &spec, "a 3D file");
    // Masses of another density than the scene's.
    check(
        good.clone(),
        &BedSpec {
            density: 2.0,
            ..spec.clone()
        },
        "bed.density",
    );
    // An overlap above max_overlap: two grains put on top of each other.
    let mut d = good.clone();
    let x = d.atoms[1].x;
    d.atoms[2].x = [x[0] + 0.2, x[1], 0.0];
    check(d, &spec, "max_overlap");
    // A count or box that disagrees with the file.
    check(
        good.clone(),
        &BedSpec {
            grains: 61,
            ..spec.clone()
        },
        "file's count (60)",
    );
    check(
        good.clone(),
        &BedSpec {
            width: 9.0,
            ..spec.clone()
        },
        "width",
    );
    // Zero diameter and a missing Atoms section (the parser's own lines).
    let text = good.to_text();
    let mut d = good.clone();
    d.atoms[5].diameter = 0.0;
    d.write(&path).unwrap();
    let e = read::<Dim2>(&spec, &path).unwrap_err().to_string();
    assert!(
        e.contains("diameter and density must be finite and > 0"),
        "{e}"
    );
    std::fs::write(&path, text.replacen("Atoms", "Masses", 1)).unwrap();
    let e = read::<Dim2>(&spec, &path).unwrap_err().to_string();
    assert!(e.contains("Atoms"), "{e}");
    // A 2D file in a 3D scene.
    good.write(&path).unwrap();
    let spec3 = BedSpec {
        dimension: 3,
        ..file_spec(&BedSpec::paper_3d(100), &path)
    };
    let e = read::<Dim3>(&spec3, &path).unwrap_err().to_string();
    assert!(e.contains("a 2D file"), "{e}");
    // Fields of a generated bed are refused with `file`.
    let sized = BedSpec {
        sizes: bed_prep::SizeDistribution::Spread {
            diameter: 1.0,
            spread: 0.1,
        },
        ..spec.clone()
    };
    assert!(
        read::<Dim2>(&sized, &path)
            .unwrap_err()
            .to_string()
            .contains("`sizes`")
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_bed_that_is_not_static_is_refused_with_its_numbers_or_relaxed() {
    let dir = tempdir("static");
    let bed = settled_2d();
    let path = dir.join("bed.data");
    // Kick one grain: 0.1 sqrt(g d) is a hundred times the speed limit.
    let mut d = data_of(&bed, [0.0; 3]);
    let g: f64 = bed.spec.gravity;
    d.atoms[10].v[0] = 0.1 * g.sqrt();
    d.write(&path).unwrap();
    let spec = file_spec(&bed.spec, &path);
    match read::<Dim2>(&spec, &path) {
        Err(BedError::NotStatic(n)) => {
            assert!(n.speed > 10.0 * n.speed_limit || n.rattler_speed > n.rattler_speed_limit);
            let line = BedError::NotStatic(n).to_string();
            assert!(line.contains("relax = true"), "{line}");
        }
        other => panic!("{:?}", other.map(|b| b.metrics.steps)),
    }
    let relaxed = read::<Dim2>(
        &BedSpec {
            relax: true,
            ..spec
        },
        &path,
    )
    .unwrap();
    assert!(relaxed.metrics.steps > 0);
    assert!(relaxed.metrics.max_speed < bed.spec.protocol.rattler_speed_threshold);
    let _ = std::fs::remove_dir_all(dir);
}

/// A bed from another code, moving (every grain given a velocity), taken
/// as the file holds it: not refused, not relaxed, its velocities and
/// positions kept exactly, its motion in its metrics.
#[test]
fn a_moving_bed_is_taken_as_it_is_when_asked() {
    let dir = tempdir("as-is");
    let bed = settled_2d();
    let path = dir.join("bed.data");
    let mut d = data_of(&bed, [0.0; 3]);
    let g: f64 = bed.spec.gravity;
    for (k, a) in d.atoms.iter_mut().enumerate() {
        a.v[0] = 0.05 * g.sqrt() * ((k % 7) as f64 - 3.0);
        a.v[1] = 0.02 * g.sqrt();
    }
    d.write(&path).unwrap();
    let spec = file_spec(&bed.spec, &path);
    assert!(matches!(
        read::<Dim2>(&spec, &path),
        Err(BedError::NotStatic(_))
    ));
    let as_is = BedSpec {
        check: bed_prep::FileCheck::AsIs,
        ..spec.clone()
    };
    let taken = read::<Dim2>(&as_is, &path).unwrap();
    assert_eq!(taken.metrics.steps, 0, "no relax");
    assert!(taken.metrics.max_speed > 10.0 * bed.spec.protocol.speed_threshold);
    // Ids follow the file's atom ids (sorted), whatever order the engine
    // keeps the grains in.
    let mut atoms = DataFile::parse(&std::fs::read_to_string(&path).unwrap(), &path)
        .unwrap()
        .atoms;
    atoms.sort_by_key(|a| a.id);
    for (id, a) in atoms.iter().enumerate() {
        let i = taken.particles.index_of(id as u32).unwrap();
        let v = taken.particles.velocities()[i];
        assert_eq!(
            [Dim2::component(&v, 0), Dim2::component(&v, 1)],
            [a.v[0], a.v[1]]
        );
    }
    // `relax` and `as-is` contradict; `as-is` needs a file.
    let both = BedSpec {
        relax: true,
        ..as_is.clone()
    };
    assert!(
        read::<Dim2>(&both, &path)
            .unwrap_err()
            .to_string()
            .contains("as-is")
    );
    let generated = BedSpec {
        check: bed_prep::FileCheck::AsIs,
        ..bed.spec.clone()
    };
    assert!(
        generated
            .validate()
            .unwrap_err()
            .to_string()
            .contains("`check`")
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_frictional_3d_bed_needs_a_short_relax_after_reading() {
    // The tangential springs are lost in the file: report what that does.
    let dir = tempdir("frictional");
    let spec = BedSpec {
        seed: 3,
        ..BedSpec::paper_3d(200)
    };
    let bed: Bed<Dim3> = settle(&spec, Parallelism::Threads(2), |_| {}).unwrap();
    let path = dir.join("bed.data");
    data_of(&bed, [0.0; 3]).write(&path).unwrap();
    let file = file_spec(&bed.spec, &path);
    let as_read = read::<Dim3>(&file, &path);
    let relaxed = read::<Dim3>(
        &BedSpec {
            relax: true,
            ..file
        },
        &path,
    )
    .unwrap();
    eprintln!(
        "200-sphere μ = 0.5 bed: as read {}; relaxed in {} steps (settled in {})",
        match &as_read {
            Ok(_) => "static".to_string(),
            Err(e) => e.to_string(),
        },
        relaxed.metrics.steps,
        bed.metrics.steps
    );
    assert!(relaxed.metrics.steps < bed.metrics.steps);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn atom_struct_is_public_for_building_files() {
    // The reader's types are the writer's: a file built by hand reads.
    let dir = tempdir("by-hand");
    let path = dir.join("one.data");
    let atom = Atom {
        id: 1,
        kind: 1,
        diameter: 1.0,
        density: 1.5, // σ = ρ · 2d/3 = 1 (bed_prep::lammps)
        x: [2.0, 0.5, 0.0],
        v: [0.0; 3],
        w: [0.0; 3],
    };
    DataFile {
        bounds: [[0.0, 4.0], [0.0, 2.0], [-0.5, 0.5]],
        atoms: vec![atom],
    }
    .write(&path)
    .unwrap();
    let spec = file_spec(&BedSpec::paper_2d(1), &path);
    // One disk touching the floor exactly: no contact, no weight carried,
    // so the force residual is its whole weight — not static.
    assert!(matches!(
        read::<Dim2>(&spec, &path),
        Err(BedError::NotStatic(_))
    ));
    let _ = std::fs::remove_dir_all(dir);
}
