//! `cargo xtask lammps-laws`: each row of the LAMMPS table in
//! `contact_laws::lammps`, run in LAMMPS itself.
//!
//! For every law, two atoms at a fixed overlap and velocity (and spin, for
//! rolling), the commands `contact_laws::lammps::lammps_pair` writes, and
//! `run 1` with no time integrator: LAMMPS evaluates the forces once at
//! setup (history not advanced) and once at step 1 with the history
//! advanced by one step, `ξ = v_t dt`, at unchanged positions and
//! velocities. The step-1 force and torque on atom 1 are compared with our
//! `pair_forces` on the same pair, first step of its history. The library's
//! `tests/lammps_table.rs` makes the same check against LAMMPS's documented
//! formulas; this one needs `lmp` on the PATH and checks those formulas too.

use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

use contact_laws::lammps::lammps_pair;
use contact_laws::{
    ContactLaw, Convention, DampingForm, Dim2, Dim3, Kind, LawSpec, LawVisitor, PairState,
    RollingResistance, Space, effective_mass, pair_forces,
};

/// One contact: atom 1 (our `i`) and atom 2 (`j`).
struct Pair<S: Space> {
    x: [S::Vector; 2],
    radii: [f64; 2],
    masses: [f64; 2],
    v: [S::Vector; 2],
    w: [S::Angular; 2],
    dt: f64,
}

fn ours<S: Space>(spec: &LawSpec, p: &Pair<S>) -> Result<(S::Vector, S::Angular), String> {
    struct Eval<'a, S: Space>(&'a Pair<S>);
    impl<S: Space> LawVisitor<S> for Eval<'_, S> {
        type Output = Option<(S::Vector, S::Angular)>;
        fn visit<L: ContactLaw<S> + Copy + std::fmt::Debug + 'static>(
            self,
            law: L,
        ) -> Self::Output {
            let p = self.0;
            let state = PairState {
                separation: p.x[0] - p.x[1],
                radii: p.radii,
                velocities: p.v,
                angular_velocities: p.w,
                effective_mass: effective_mass(p.masses[0], p.masses[1]),
                kinds: [Kind::GRAIN; 2],
            };
            pair_forces(&law, &state, p.dt, &mut L::History::default())
                .map(|f| (f.force, f.torque_i))
        }
    }
    spec.visit::<S, _>(Eval(p))
        .map_err(|e| e.to_string())?
        .ok_or_else(|| "the pair does not touch".to_string())
}

fn comps<S: Space>(v: &S::Vector) -> [f64; 3] {
    let mut c = [0.0; 3];
    for (k, x) in c.iter_mut().enumerate().take(S::DIM) {
        *x = S::component(v, k);
    }
    c
}

fn spin<S: Space>(w: &S::Angular) -> [f64; 3] {
    if S::DIM == 2 {
        [0.0, 0.0, S::angular_component(w, 0)]
    } else {
        [
            S::angular_component(w, 0),
            S::angular_component(w, 1),
            S::angular_component(w, 2),
        ]
    }
}

/// Runs LAMMPS on the pair; returns the force and torque on atom 1.
fn lammps<S: Space>(
    spec: &LawSpec,
    p: &Pair<S>,
    dir: &Path,
    name: &str,
) -> Result<([f64; 3], [f64; 3]), String> {
    let l = lammps_pair(spec, S::DIM).map_err(|e| e.to_string())?;
    let mut s = String::new();
    let _ = writeln!(s, "units lj\natom_style sphere\ndimension {}", S::DIM);
    let _ = writeln!(
        s,
        "boundary f f {}\ncomm_modify vel yes",
        if S::DIM == 2 { "p" } else { "f" }
    );
    let zlo = if S::DIM == 2 { "-0.5 0.5" } else { "-5 5" };
    let _ = writeln!(s, "region box block -5 5 -5 5 {zlo}\ncreate_box 1 box");
    for k in 0..2 {
        let x = comps::<S>(&p.x[k]);
        let _ = writeln!(
            s,
            "create_atoms 1 single {:.17e} {:.17e} {:.17e}",
            x[0], x[1], x[2]
        );
    }
    for k in 0..2 {
        let (v, w) = (comps::<S>(&p.v[k]), spin::<S>(&p.w[k]));
        let id = k + 1;
        let _ = writeln!(
            s,
            "set atom {id} diameter {:.17e}\nset atom {id} mass {:.17e}\nset atom {id} omega {:.17e} {:.17e} {:.17e}",
            2.0 * p.radii[k],
            p.masses[k],
            w[0],
            w[1],
            w[2]
        );
        let _ = writeln!(
            s,
            "group a{id} id {id}\nvelocity a{id} set {:.17e} {:.17e} {:.17e}",
            v[0], v[1], v[2]
        );
    }
    let _ = writeln!(s, "{}\n{}", l.pair_style, l.pair_coeff);
    let _ = writeln!(s, "neighbor 1.0 bin\ntimestep {:.17e}", p.dt);
    let _ = writeln!(
        s,
        "dump d all custom 1 {name}.dump id fx fy fz tqx tqy tqz\ndump_modify d format float %.17g sort id"
    );
    let _ = writeln!(s, "run 1");
    let input = dir.join(format!("{name}.in"));
    std::fs::write(&input, s).map_err(|e| e.to_string())?;
    let out = Command::new("lmp")
        .current_dir(dir)
        .args([
            "-in",
            input.to_str().unwrap(),
            "-log",
            &format!("{name}.log"),
            "-screen",
            "none",
        ])
        .output()
        .map_err(|e| format!("could not run lmp: {e}"))?;
    if !out.status.success() {
        let log = std::fs::read_to_string(dir.join(format!("{name}.log"))).unwrap_or_default();
        return Err(format!(
            "lmp failed on {name}: {}",
            log.lines().rev().take(3).collect::<Vec<_>>().join(" / ")
        ));
    }
    let dump =
        std::fs::read_to_string(dir.join(format!("{name}.dump"))).map_err(|e| e.to_string())?;
    // The last snapshot (step 1); atom 1's line.
    let last = dump.rsplit("ITEM: ATOMS").next().unwrap_or("");
    let line = last
        .lines()
        .skip(1)
        .find(|l| l.split_whitespace().next() == Some("1"))
        .ok_or("no atom 1 in the dump")?;
    let v: Vec<f64> = line
        .split_whitespace()
        .skip(1)
        .map(|t| t.parse::<f64>().unwrap_or(f64::NAN))
        .collect();
    Ok(([v[0], v[1], v[2]], [v[3], v[4], v[5]]))
}

fn pair3() -> Pair<Dim3> {
    let n = contact_laws::Vec3::new(1.0, 2.0, 2.0) / 3.0;
    Pair {
        x: [n * (0.5 + 0.7 - 0.01), contact_laws::Vec3::zeros()],
        radii: [0.5, 0.7],
        masses: [0.52, 1.44],
        v: [
            contact_laws::Vec3::new(-0.3, -0.2, 0.1),
            contact_laws::Vec3::new(0.1, 0.05, 0.2),
        ],
        w: [contact_laws::Vec3::zeros(); 2],
        dt: 1e-3,
    }
}

fn pair2() -> Pair<Dim2> {
    let n = contact_laws::Vec2::new(0.6, 0.8);
    Pair {
        x: [n * (0.5 + 0.7 - 0.01), contact_laws::Vec2::zeros()],
        radii: [0.5, 0.7],
        masses: [0.79, 1.54],
        v: [
            contact_laws::Vec2::new(-0.3, -0.2),
            contact_laws::Vec2::new(0.1, 0.25),
        ],
        w: [0.0; 2],
        dt: 1e-3,
    }
}

/// Relative difference of two 3-vectors, against the larger's norm.
fn rel(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
        .sqrt()
        .max((b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt());
    if n == 0.0 { 0.0 } else { d / n }
}

/// Runs every row; returns the report (markdown) or the first failure.
pub fn check() -> Result<String, String> {
    let dir = std::env::temp_dir().join(format!("granimpact-lammps-laws-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let e = 1.0e4;
    let hm = LawSpec {
        tangential_damping: Some(0.5),
        ..LawSpec::hertz_mindlin(e, 0.6, 0.5, 0.3)
    };
    let rows3: Vec<(&str, LawSpec)> = vec![
        (
            "3D Hertz, hertz-viscous, linear",
            LawSpec {
                damping: DampingForm::HertzViscous,
                mu: 0.5,
                gamma_t: 3.0,
                ..LawSpec::viscous(e, 1.5, 6.0)
            },
        ),
        (
            "3D Hertz, viscous, linear",
            LawSpec {
                mu: 0.5,
                gamma_t: 1.0,
                ..LawSpec::viscous(e, 1.5, 4.0)
            },
        ),
        ("3D Hertz, restitution, mindlin", hm),
        (
            "3D Hertz, hertz-viscous, mindlin",
            LawSpec {
                damping: DampingForm::HertzViscous,
                gamma_n: 6.0,
                restitution: None,
                ..hm
            },
        ),
        (
            "3D Hertz, restitution, μ = 0",
            LawSpec::with_restitution(e, 1.5, 0.3),
        ),
    ];
    let rows2: Vec<(&str, LawSpec)> = vec![
        (
            "2D Hookean, viscous, μ = 0",
            LawSpec::viscous(785.0, 1.0, 2.0),
        ),
        (
            "2D Hookean, viscous, linear",
            LawSpec {
                mu: 0.5,
                gamma_t: 1.0,
                ..LawSpec::viscous(785.0, 1.0, 2.0)
            },
        ),
        (
            "2D Hookean, restitution, linear",
            LawSpec {
                mu: 0.5,
                ..LawSpec::with_restitution(785.0, 1.0, 0.5)
            },
        ),
    ];
    let mut report = String::from(
        "| law | LAMMPS commands | force: relative difference | torque: relative difference |\n|---|---|---:|---:|\n",
    );
    let mut worst: f64 = 0.0;
    // `expected`: a row whose difference is known and stated (not counted).
    let mut add = |name: &str,
                   spec: &LawSpec,
                   f: ([f64; 3], [f64; 3]),
                   g: ([f64; 3], [f64; 3]),
                   expected: Option<&str>| {
        let l = lammps_pair(spec, if name.starts_with("2D") { 2 } else { 3 }).unwrap();
        // `pair granular` puts the torque's lever arm at r − δ/2, as we
        // do; the `gran/*` styles at r, a relative difference of δ/2r.
        let torque = l.pair_style == "pair_style granular";
        let df = rel(f.0, g.0);
        let dt = rel(f.1, g.1);
        if expected.is_none() {
            worst = worst.max(df);
            if torque {
                worst = worst.max(dt);
            }
        }
        let note = |x: f64, counted: bool| match expected {
            Some(why) => format!("{x:.1e} ({why})"),
            None if counted => format!("{x:.1e}"),
            None => format!("{x:.1e} (`gran/*`: lever arm r, not r − δ/2)"),
        };
        let _ = writeln!(
            report,
            "| {name} | `{}` / `{}` | {} | {} |",
            l.pair_style,
            l.pair_coeff,
            note(df, true),
            note(dt, torque)
        );
    };
    for (k, (name, spec)) in rows3.iter().enumerate() {
        let p = pair3();
        let (f, t) = ours::<Dim3>(spec, &p)?;
        let theirs = lammps::<Dim3>(spec, &p, &dir, &format!("r3_{k}"))?;
        add(
            name,
            spec,
            (comps::<Dim3>(&f), spin::<Dim3>(&t)),
            theirs,
            None,
        );
    }
    // A spinning pair (spins whose contact-point velocities do not cancel):
    // LAMMPS takes the spin at the full radius, ours at the contact point
    // unless the law follows LAMMPS's convention.
    let mut spinning = pair3();
    spinning.w = [
        contact_laws::Vec3::new(0.4, -1.0, 0.7),
        contact_laws::Vec3::new(-0.2, 0.3, 0.5),
    ];
    let lammps_convention = LawSpec {
        convention: Some(Convention::Lammps),
        ..hm
    };
    for (k, (name, spec, expected)) in [
        (
            "3D Hertz, restitution, mindlin, spinning, convention = lammps",
            lammps_convention,
            None,
        ),
        (
            "3D Hertz, restitution, mindlin, spinning, convention = ours",
            hm,
            Some("ours: spin lever r − δ/2, LAMMPS's r"),
        ),
    ]
    .into_iter()
    .enumerate()
    {
        let (f, t) = ours::<Dim3>(&spec, &spinning)?;
        let theirs = lammps::<Dim3>(&spec, &spinning, &dir, &format!("spin_{k}"))?;
        add(
            name,
            &spec,
            (comps::<Dim3>(&f), spin::<Dim3>(&t)),
            theirs,
            expected,
        );
    }
    for (k, (name, spec)) in rows2.iter().enumerate() {
        let p = pair2();
        let (f, t) = ours::<Dim2>(spec, &p)?;
        let theirs = lammps::<Dim2>(spec, &p, &dir, &format!("r2_{k}"))?;
        add(
            name,
            spec,
            (comps::<Dim2>(&f), spin::<Dim2>(&t)),
            theirs,
            None,
        );
    }
    // Rolling: equal spheres rolling on each other without slip.
    let rolling = LawSpec {
        rolling: Some(RollingResistance::new(200.0, 0.5, 0.2).map_err(|e| e.to_string())?),
        ..LawSpec::hertz_mindlin(e, 0.6, 0.5, 0.3)
    };
    let w = contact_laws::Vec3::new(0.4, -1.0, 0.7);
    let n = contact_laws::Vec3::new(1.0, 2.0, 2.0) / 3.0;
    let p = Pair::<Dim3> {
        x: [n * (1.0 - 0.01), contact_laws::Vec3::zeros()],
        radii: [0.5, 0.5],
        masses: [0.52, 0.52],
        v: [n * -0.3, contact_laws::Vec3::zeros()],
        w: [w, -w],
        dt: 1e-3,
    };
    let (f, t) = ours::<Dim3>(&rolling, &p)?;
    let theirs = lammps::<Dim3>(&rolling, &p, &dir, "roll")?;
    add(
        "3D Hertz, restitution, mindlin, rolling sds",
        &rolling,
        (comps::<Dim3>(&f), spin::<Dim3>(&t)),
        theirs,
        None,
    );
    let _ = std::fs::remove_dir_all(&dir);
    let version = Command::new("lmp")
        .arg("-h")
        .output()
        .ok()
        .and_then(|o| {
            String::from_utf8_lossy(&o.stdout)
                .lines()
                .find(|l| l.contains("Large-scale"))
                .map(|l| l.trim().to_string())
        })
        .unwrap_or_default();
    report.push_str(&format!(
        "\nLAMMPS: {version}. Largest relative difference: {worst:.1e}.\n"
    ));
    if worst > 1e-9 {
        return Err(format!("a row disagrees with LAMMPS:\n{report}"));
    }
    Ok(report)
}
