//! The `granimpact` binary, as a user runs it.

use std::path::PathBuf;
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_granimpact"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("granimpact-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// A small scene: 300 disks 20 d wide, D = 4.
fn small_scene(dir: &std::path::Path) -> PathBuf {
    let out = bin().args(["scene", "--print-default"]).output().unwrap();
    let mut scene: toml::Table = toml::from_str(&String::from_utf8(out.stdout).unwrap()).unwrap();
    let bed = scene["bed"].as_table_mut().unwrap();
    bed.insert("grains".into(), 300.into());
    bed.insert("width".into(), 20.0.into());
    scene["intruder"]
        .as_table_mut()
        .unwrap()
        .insert("diameter".into(), 4.0.into());
    let path = dir.join("small.toml");
    std::fs::write(&path, toml::to_string(&scene).unwrap()).unwrap();
    path
}

/// The small scene as a sweep file's `[base]`, with `count` speeds from
/// v0/v_b = 0.05 to 0.2; returns the file's path.
fn small_sweep(dir: &std::path::Path, count: usize) -> PathBuf {
    let base = std::fs::read_to_string(small_scene(dir)).unwrap();
    let mut sweep = String::from("[base]\n");
    for line in base.lines() {
        match line.strip_prefix('[') {
            Some(rest) => sweep.push_str(&format!("\n[base.{rest}\n")),
            None => {
                sweep.push_str(line);
                sweep.push('\n');
            }
        }
    }
    sweep.push_str(&format!(
        "\n[speed_ratio]\nfrom = 0.05\nto = 0.2\ncount = {count}\n"
    ));
    let path = dir.join("sweep.toml");
    std::fs::write(&path, sweep).unwrap();
    path
}

/// `granimpact sweep SPEC --out DIR/OUT --threads T`, with the test's bed cache.
fn sweep_command(
    dir: &std::path::Path,
    spec: &std::path::Path,
    out: &str,
    threads: u32,
) -> Command {
    let mut c = bin();
    c.args([
        "sweep",
        spec.to_str().unwrap(),
        "--out",
        dir.join(out).to_str().unwrap(),
        "--threads",
        &threads.to_string(),
    ])
    .env("GRANIMPACT_CACHE", dir.join("cache"));
    c
}

#[test]
fn the_default_scene_round_trips_through_toml() {
    let out = bin().args(["scene", "--print-default"]).output().unwrap();
    assert!(out.status.success());
    let scene: intruder::ImpactSpec =
        toml::from_str(&String::from_utf8(out.stdout).unwrap()).unwrap();
    assert_eq!(scene, intruder::ImpactSpec::paper_fig3a(10_000, 0.1));
}

#[test]
fn impact_runs_and_writes_its_outputs() {
    let dir = tmp("impact");
    let scene = small_scene(&dir);
    let out = bin()
        .args([
            "impact",
            "--scene",
            scene.to_str().unwrap(),
            "--out",
            dir.join("out").to_str().unwrap(),
            "--threads",
            "2",
        ])
        .env("GRANIMPACT_CACHE", dir.join("cache"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out));
    let t = text(&out);
    assert!(
        t.contains("F_max") && t.contains("K D") && t.contains("D/v_b"),
        "{t}"
    );
    let csv = std::fs::read_to_string(dir.join("out/timeseries.csv")).unwrap();
    assert!(
        csv.starts_with("# granimpact") && csv.contains("scene_hash=") && csv.contains("seed=")
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("out/summary.json")).unwrap()).unwrap();
    for key in [
        "code_version",
        "scene_hash",
        "seed",
        "scene",
        "f_max_smooth",
        "t_max_smooth",
    ] {
        assert!(summary.get(key).is_some(), "summary lacks {key}");
    }
    assert!(summary.get("incomplete").is_none());
    // The run's own wall time (issue 13: it was written as 0).
    assert!(summary["wall_seconds"].as_f64().unwrap() > 0.0, "{summary}");
    assert!(
        !t.contains("warning"),
        "the default scene is in the envelope: {t}"
    );

    // A step beyond the tested t_c/50 runs, with a warning naming the bound.
    let coarse = dir.join("coarse.toml");
    let text_scene = std::fs::read_to_string(&scene).unwrap();
    assert!(text_scene.contains("dt_fraction = 0.02\n"), "{text_scene}");
    std::fs::write(
        &coarse,
        text_scene.replacen("dt_fraction = 0.02\n", "dt_fraction = 0.025\n", 1),
    )
    .unwrap();
    let out = bin()
        .args(["impact", "--scene", coarse.to_str().unwrap()])
        .args(["--out", dir.join("coarse").to_str().unwrap()])
        .env("GRANIMPACT_CACHE", dir.join("cache"))
        .output()
        .unwrap();
    let t = text(&out);
    assert!(out.status.success(), "{t}");
    assert!(
        t.contains("warning: outside the tested envelope: dt_fraction = 2.5"),
        "{t}"
    );

    // An overlap limit of 2 % of a diameter at v0/v_b = 0.5 is crossed in
    // the first collisions: the run stops with a diagnostic, keeps its
    // samples on disk marked incomplete, and exits non-zero.
    let text_scene = std::fs::read_to_string(&scene)
        .unwrap()
        .replace("max_overlap = 1.0", "max_overlap = 0.02");
    let unstable = dir.join("unstable.toml");
    std::fs::write(&unstable, text_scene).unwrap();
    let out = bin()
        .args([
            "impact",
            "--scene",
            unstable.to_str().unwrap(),
            "--speed-ratio",
            "0.5",
            "--out",
            dir.join("bad").to_str().unwrap(),
        ])
        .env("GRANIMPACT_CACHE", dir.join("cache"))
        .output()
        .unwrap();
    let t = text(&out);
    assert!(!out.status.success(), "{t}");
    assert!(t.contains("unstable") && t.contains("overlap"), "{t}");
    assert!(t.contains("at step") && t.contains("particle id"), "{t}");
    let csv = std::fs::read_to_string(dir.join("bad/timeseries.csv")).unwrap();
    assert!(csv.contains("# INCOMPLETE: "), "{csv}");
    assert!(
        csv.lines().count() > 4,
        "the steps before the blow-up are kept"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn bad_input_gives_one_clear_line_and_a_failure_code() {
    let out = bin()
        .args(["impact", "--speed-ratio", "-1"])
        .output()
        .unwrap();
    // (clap accepts the negative number; the range check rejects it.)
    assert!(!out.status.success());
    let t = text(&out);
    assert!(t.contains("--speed-ratio") && t.contains("> 0"), "{t}");
    assert_eq!(t.trim().lines().count(), 1, "{t}");

    let out = bin()
        .args(["impact", "--accuracy", "exact"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let t = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(
        t.contains("--accuracy") && t.contains("fast, balanced or precise"),
        "{t}"
    );

    let dir = tmp("bad");
    let path = dir.join("bad.toml");
    let good = String::from_utf8(
        bin()
            .args(["scene", "--print-default"])
            .output()
            .unwrap()
            .stdout,
    )
    .unwrap();
    std::fs::write(&path, good.replace("gap = 0.01", "gapp = 0.01")).unwrap();
    let out = bin()
        .args(["impact", "--scene", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(text(&out).contains("gapp"), "{}", text(&out));
    assert!(
        text(&out).contains("(did you mean `gap`?)"),
        "{}",
        text(&out)
    );
    // Each range rule: one line naming the field, its value and range, at
    // the TOML line that sets it.
    let cases = [
        ("grains = 10000", "grains = 0", "bed.grains"),
        ("width = 114.0", "width = -1.0", "bed.width"),
        ("gravity = 0.1", "gravity = 0.0", "bed.gravity"),
        ("density = 1.0", "density = -1.0", "bed.density"),
        ("modulus = 785.0", "modulus = 0.0", "bed.law.modulus"),
        ("alpha = 1.0", "alpha = -1.0", "bed.law.alpha"),
        ("mu = 0.0", "mu = -0.5", "bed.law.mu"),
        ("ratio = 1.4", "ratio = 0.5", "bed.sizes.ratio"),
        (
            "kinetic_threshold = 0.00000001",
            "kinetic_threshold = 0.0",
            "bed.protocol.kinetic_threshold",
        ),
        ("density = 4.0", "density = 0.0", "intruder.density"),
        ("gap = 0.01", "gap = -1.0", "intruder.gap"),
        (
            "dt_fraction = 0.02\nmax",
            "dt_fraction = 0.5\nmax",
            "dt_fraction",
        ),
        ("max_overlap = 1.0", "max_overlap = 3.0", "max_overlap"),
        ("skin = 0.3", "skin = 0.0", "skin"),
        ("hold_factor = 2.0", "hold_factor = 0.0", "stop.hold_factor"),
    ];
    for (from, to, field) in cases {
        assert!(good.contains(from), "{from}");
        let bad = good.replacen(from, to, 1);
        let line = bad[..bad.find(to).unwrap()].matches('\n').count() + 1;
        std::fs::write(&path, &bad).unwrap();
        let out = bin()
            .args(["impact", "--scene", path.to_str().unwrap()])
            .output()
            .unwrap();
        let t = text(&out);
        assert!(!out.status.success(), "{field}: {t}");
        assert_eq!(t.trim().lines().count(), 1, "{t}");
        assert!(t.contains(&format!("`{field}`")), "{field}: {t}");
        assert!(
            t.contains(&format!("bad.toml:{line}:")),
            "{field} at line {line}: {t}"
        );
        assert!(t.contains("must be"), "{t}");
    }
    // A tiling that cannot divide the bed (10,000 disks into 3 copies).
    std::fs::write(
        &path,
        good.replacen(
            "kinetic_threshold = 0.00000001",
            "kinetic_threshold = 0.00000001\ntile = 3",
            1,
        ),
    )
    .unwrap();
    let out = bin()
        .args(["impact", "--scene", path.to_str().unwrap()])
        .output()
        .unwrap();
    let t = text(&out);
    assert!(!out.status.success(), "{t}");
    assert_eq!(t.trim().lines().count(), 1, "{t}");
    assert!(
        t.contains("`bed.protocol.tile`")
            && t.contains("divide `grains`")
            && t.contains("bad.toml:"),
        "{t}"
    );
    std::fs::write(&path, good.replace("diameter = 7.0", "diameter = -7.0")).unwrap();
    let out = bin()
        .args(["impact", "--scene", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(text(&out).contains("intruder.diameter"), "{}", text(&out));
    let out = bin()
        .args(["sweep", path.to_str().unwrap(), "--shard", "3/2"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn sweeps_resume_and_fits_read_tables() {
    let dir = tmp("sweep");
    let spec = small_sweep(&dir, 2);
    let run = || sweep_command(&dir, &spec, "out", 2).output().unwrap();
    let first = run();
    assert!(first.status.success(), "{}", text(&first));
    let table = std::fs::read_to_string(dir.join("out/results.csv")).unwrap();
    assert_eq!(table.lines().count(), 3, "{table}");
    let second = run();
    assert!(
        text(&second).contains("2 already done"),
        "{}",
        text(&second)
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("out/results.csv")).unwrap(),
        table
    );

    // Any scene field can be varied by its path; the run already made (gap
    // 0.01 at v0/v_b = 0.05) is found by its scene hash and not redone.
    let sweep = std::fs::read_to_string(&spec).unwrap();
    let varied =
        sweep.replace("count = 2", "count = 1") + "\n[vary]\n\"intruder.gap\" = [0.01, 0.02]\n";
    let vspec = dir.join("vary.toml");
    std::fs::write(&vspec, &varied).unwrap();
    let vrun = |spec: &std::path::Path| sweep_command(&dir, spec, "out", 2).output().unwrap();
    let out = vrun(&vspec);
    assert!(out.status.success(), "{}", text(&out));
    assert!(text(&out).contains("1 already done"), "{}", text(&out));
    let vtable = std::fs::read_to_string(dir.join("out/results.csv")).unwrap();
    assert!(vtable.starts_with("series,"), "{vtable}");
    assert!(vtable.contains("\nbase,"), "{vtable}");
    assert!(vtable.contains("\nintruder.gap=0.02,"), "{vtable}");
    // A mistyped path is refused with a hint, before anything runs.
    std::fs::write(&vspec, varied.replace("intruder.gap", "intruder.gpa")).unwrap();
    let out = vrun(&vspec);
    assert!(!out.status.success());
    assert!(text(&out).contains("did you mean `gap`"), "{}", text(&out));

    // A synthetic table with a known law: F/KD = 0.6 (v0/v_b)^{4/3}, t v_b/D = 0.9 (v0/v_b)^{-2/3}.
    let mut csv = String::from(
        "speed_ratio,weight,force_unit,time_unit,f_max_smooth,t_max_smooth,f_max_raw,t_max_raw\n",
    );
    for k in 0..8 {
        let v = 10f64.powf(-2.0 + 2.0 * k as f64 / 7.0);
        let (f, t) = (
            0.6 * v.powf(4.0 / 3.0) * 100.0,
            0.9 * v.powf(-2.0 / 3.0) * 0.5,
        );
        csv.push_str(&format!("{v},1e-9,100,0.5,{f},{t},{f},{t}\n"));
    }
    let table = dir.join("synthetic.csv");
    std::fs::write(&table, csv).unwrap();
    let out = bin()
        .args([
            "fit",
            table.to_str().unwrap(),
            "--json",
            dir.join("fit.json").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out));
    assert!(text(&out).contains("^1.333"), "{}", text(&out));
    assert!(text(&out).contains("^-0.667"), "{}", text(&out));
    assert!(dir.join("fit.json").exists());

    // Two series in one table are fitted apart: exponents 4/3 and 1.
    let mut csv = String::from(
        "series,speed_ratio,weight,force_unit,time_unit,f_max_smooth,t_max_smooth,f_max_raw,t_max_raw\n",
    );
    for (label, a) in [("bed.law.mu=0.5", 4.0 / 3.0), ("base", 1.0)] {
        for k in 0..8 {
            let v = 10f64.powf(-2.0 + 2.0 * k as f64 / 7.0);
            let (f, t) = (v.powf(a) * 100.0, 0.9 * v.powf(-2.0 / 3.0) * 0.5);
            csv.push_str(&format!("{label},{v},1e-9,100,0.5,{f},{t},{f},{t}\n"));
        }
    }
    std::fs::write(&table, csv).unwrap();
    let out = bin()
        .args([
            "fit",
            table.to_str().unwrap(),
            "--json",
            dir.join("fit2.json").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out));
    let o = text(&out);
    assert!(
        o.contains("series bed.law.mu=0.5") && o.contains("series base"),
        "{o}"
    );
    assert!(o.contains("^1.333") && o.contains("^1.000"), "{o}");
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("fit2.json")).unwrap()).unwrap();
    assert!(json.get("base").is_some() && json.get("bed.law.mu=0.5").is_some());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn impact_writes_vtk_snapshots_when_asked() {
    let dir = tmp("vtk");
    let scene = small_scene(&dir);
    let out = bin()
        .args([
            "impact",
            "--scene",
            scene.to_str().unwrap(),
            "--out",
            dir.join("out").to_str().unwrap(),
            "--snapshots",
            "0.05,0.2",
            "--threads",
            "2",
        ])
        .env("GRANIMPACT_CACHE", dir.join("cache"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out));
    for k in 0..2 {
        let vtk = std::fs::read_to_string(dir.join(format!("out/snapshot_{k:03}.vtk"))).unwrap();
        assert!(vtk.contains("POINTS 301 double") && vtk.contains("TENSORS stress double"));
        // The kinds: 300 grains (0) and one intruder (1).
        let kinds: Vec<&str> = vtk
            .split("SCALARS kind int 1\nLOOKUP_TABLE default\n")
            .nth(1)
            .unwrap()
            .lines()
            .take(301)
            .collect();
        assert_eq!(kinds.iter().filter(|&&k| k == "1").count(), 1);
        assert_eq!(kinds.iter().filter(|&&k| k == "0").count(), 300);
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// A sweep killed with SIGKILL mid-run and restarted ends with the same
/// results table as an uninterrupted one; a run file from another code
/// version is redone, not mixed in.
#[cfg(unix)]
#[test]
fn a_killed_sweep_resumes_to_the_same_table() {
    let dir = tmp("kill");
    let spec = small_sweep(&dir, 4);
    let command = |out: &str| sweep_command(&dir, &spec, out, 1);
    // Reference: uninterrupted (this also makes and caches the bed).
    let done = command("whole").output().unwrap();
    assert!(done.status.success(), "{}", text(&done));
    let reference = std::fs::read_to_string(dir.join("whole/results.csv")).unwrap();
    assert_eq!(reference.lines().count(), 5, "{reference}");

    // Killed as soon as its first run file lands.
    let mut child = command("killed")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // The store keeps each code version's runs in a folder of their own.
    let version_dir = |d: &std::path::Path| {
        std::fs::read_dir(d)
            .ok()
            .and_then(|mut r| r.find_map(|e| e.ok().map(|e| e.path()).filter(|p| p.is_dir())))
    };
    let runs = dir.join("killed/runs");
    let finished = |d: &std::path::Path| {
        let Some(d) = version_dir(d) else { return 0 };
        std::fs::read_dir(d).map_or(0, |r| {
            r.filter_map(Result::ok)
                .filter(|e| {
                    let n = e.file_name().to_string_lossy().into_owned();
                    n.ends_with(".json") && !n.starts_with('.')
                })
                .count()
        })
    };
    let start = std::time::Instant::now();
    while finished(&runs) == 0 {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before it could be killed"
        );
        assert!(start.elapsed().as_secs() < 600, "no run finished");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let kept = finished(&runs);
    assert!((1..4).contains(&kept), "{kept} runs kept");
    assert!(!dir.join("killed/results.csv").exists());

    // A run file from another code version must be redone, not reused.
    let first = std::fs::read_dir(version_dir(&runs).unwrap())
        .unwrap()
        .filter_map(Result::ok)
        .map(|e| e.path())
        .find(|p| p.extension().is_some_and(|x| x == "json"))
        .unwrap();
    let mut forged: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&first).unwrap()).unwrap();
    forged["code_version"] = "granimpact 0.0.0-other".into();
    forged["f_max_smooth"] = 123.0.into();
    std::fs::write(&first, serde_json::to_vec(&forged).unwrap()).unwrap();

    let resumed = command("killed").output().unwrap();
    assert!(resumed.status.success(), "{}", text(&resumed));
    assert!(
        text(&resumed).contains(&format!("{} already done", kept - 1)),
        "{}",
        text(&resumed)
    );
    // The same table, but for the runs' own wall times (the last column).
    let without_wall = |t: &str| {
        t.lines()
            .map(|l| l.rsplit_once(',').map_or(l, |x| x.0).to_string())
            .collect::<Vec<_>>()
    };
    assert!(reference.lines().next().unwrap().ends_with(",wall_seconds"));
    assert_eq!(
        without_wall(&std::fs::read_to_string(dir.join("killed/results.csv")).unwrap()),
        without_wall(&reference)
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_scene_file_chooses_each_law() {
    // A small 3D bed under the law LAMMPS/LIGGGHTS/EDEM users run —
    // Hertz, restitution dashpot, Mindlin friction — with rolling
    // resistance, chosen in the scene file alone; and a 2D scene with the
    // LAMMPS-Hertz dashpot refused for α = 1 with the field named.
    let dir = tmp("laws");
    let printed = String::from_utf8(
        bin()
            .args(["scene", "--print-default"])
            .output()
            .unwrap()
            .stdout,
    )
    .unwrap();
    // The printed scene names the choices and their alternatives.
    for s in [
        "damping = \"viscous\"",
        "\"hertz-viscous\"",
        "\"restitution\"",
        "tangential = \"linear\"",
        "\"mindlin\"",
        "[bed.law.rolling]",
    ] {
        assert!(printed.contains(s), "print-default lacks {s}");
    }
    let mut scene: toml::Table = toml::from_str(&printed).unwrap();
    let bed = scene["bed"].as_table_mut().unwrap();
    for (k, v) in [
        ("dimension", toml::Value::from(3)),
        ("grains", 500.into()),
        ("width", 8.0.into()),
        ("depth", 8.0.into()),
        ("gravity", 1.0.into()),
    ] {
        bed.insert(k.into(), v);
    }
    let law: toml::Table = toml::from_str(
        "modulus = 1.0e4\nalpha = 1.5\ndamping = \"restitution\"\nrestitution = 0.5\nmu = 0.5\n\
         tangential = \"mindlin\"\npoisson = 0.3\ntangential_damping = 0.5\n\
         [rolling]\nstiffness = 100.0\ndamping = 0.1\nmu = 0.05\n",
    )
    .unwrap();
    bed.insert("law".into(), law.into());
    let intruder = scene["intruder"].as_table_mut().unwrap();
    intruder.insert("diameter".into(), 3.0.into());
    intruder.insert("speed".into(), 10.0.into());
    intruder.insert(
        "lateral".into(),
        toml::Value::Array(vec![0.5.into(), 0.5.into()]),
    );
    let path = dir.join("hertz_mindlin.toml");
    std::fs::write(&path, toml::to_string(&scene).unwrap()).unwrap();
    let out = bin()
        .args([
            "impact",
            "--scene",
            path.to_str().unwrap(),
            "--out",
            dir.join("out").to_str().unwrap(),
        ])
        .env("GRANIMPACT_CACHE", dir.join("cache"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out));
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("out/summary.json")).unwrap()).unwrap();
    let law = &summary["scene"]["bed"]["law"];
    assert_eq!(law["damping"], "restitution");
    assert_eq!(law["tangential"], "mindlin");
    assert_eq!(law["rolling"]["mu"], 0.05);
    assert!(summary["f_max_raw"].as_f64().unwrap() > 0.0);

    let bad = |edits: &[(&str, &str)]| {
        let p = dir.join("bad.toml");
        let mut t = printed.clone();
        for (from, to) in edits {
            assert!(t.contains(from), "{from}");
            t = t.replacen(from, to, 1);
        }
        std::fs::write(&p, t).unwrap();
        let out = bin()
            .args(["impact", "--scene", p.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(!out.status.success());
        let t = text(&out);
        assert_eq!(t.trim().lines().count(), 1, "{t}");
        t
    };
    let t = bad(&[("damping = \"viscous\"", "damping = \"hertz-viscous\"")]);
    assert!(t.contains("`bed.law.alpha`") && t.contains("1.5"), "{t}");
    let t = bad(&[("damping = \"viscous\"", "damping = \"restitution\"")]);
    assert!(
        t.contains("`bed.law.restitution`") && t.contains("(missing)"),
        "{t}"
    );
    let t = bad(&[("damping = \"viscous\"", "damping = \"tsuji\"")]);
    assert!(
        t.contains("unknown variant `tsuji`") && t.contains("`restitution`"),
        "{t}"
    );
    // A field of another choice is refused, not ignored.
    let t = bad(&[("mu = 0.0", "mu = 0.5\npoisson = 0.3")]);
    assert!(t.contains("`bed.law.poisson`"), "{t}");
    // Mindlin friction needs a sphere contact: refused in a 2D scene.
    let t = bad(&[
        ("alpha = 1.0", "alpha = 1.5"),
        ("mu = 0.0", "mu = 0.5"),
        (
            "tangential = \"linear\"",
            "tangential = \"mindlin\"\npoisson = 0.3",
        ),
    ]);
    assert!(
        t.contains("`bed.law.tangential`") && t.contains("dimension 3"),
        "{t}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_scene_can_start_from_a_lammps_data_file() {
    let dir = tmp("from-file");
    let scene = small_scene(&dir);
    let data = dir.join("bed.data");
    let out = bin()
        .args([
            "bed",
            "--scene",
            scene.to_str().unwrap(),
            "--lammps",
            data.to_str().unwrap(),
        ])
        .env("GRANIMPACT_CACHE", dir.join("cache"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out));
    // The same scene, its bed named by file (relative to the scene file).
    let mut table: toml::Table = toml::from_str(&std::fs::read_to_string(&scene).unwrap()).unwrap();
    let bed = table["bed"].as_table_mut().unwrap();
    for generator_field in ["grains", "width", "seed", "placement", "sizes"] {
        bed.remove(generator_field);
    }
    bed.insert("file".into(), "bed.data".into());
    let from_file = dir.join("from_file.toml");
    std::fs::write(&from_file, toml::to_string(&table).unwrap()).unwrap();
    let out = bin()
        .args([
            "impact",
            "--scene",
            from_file.to_str().unwrap(),
            "--out",
            dir.join("out").to_str().unwrap(),
        ])
        .env("GRANIMPACT_CACHE", dir.join("cache"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out));
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("out/summary.json")).unwrap()).unwrap();
    let bed = &summary["scene"]["bed"];
    assert_eq!(bed["grains"], 300);
    assert_eq!(bed["width"], 20.0);
    assert!(
        bed["file_fnv"].as_str().is_some_and(|s| s.len() == 16),
        "{bed}"
    );
    // `bed --from` prints the metrics of the file's bed.
    let out = bin()
        .args([
            "bed",
            "--scene",
            scene.to_str().unwrap(),
            "--from",
            data.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out));
    assert!(
        text(&out).contains("300 grains; packing fraction"),
        "{}",
        text(&out)
    );
    // A bad file: one line naming what is wrong.
    let good = std::fs::read_to_string(&data).unwrap();
    let atoms = good.find("Atoms").unwrap();
    let line_start = atoms + good[atoms..].find("\n1 ").unwrap() + 1;
    let line_end = line_start + good[line_start..].find('\n').unwrap();
    let mut w: Vec<String> = good[line_start..line_end]
        .split_whitespace()
        .map(String::from)
        .collect();
    w[4] = "-3.0".into(); // x outside [0, 20]
    let bad = format!(
        "{}{}{}",
        &good[..line_start],
        w.join(" "),
        &good[line_end..]
    );
    std::fs::write(&data, bad).unwrap();
    let out = bin()
        .args([
            "impact",
            "--scene",
            from_file.to_str().unwrap(),
            "--out",
            dir.join("bad").to_str().unwrap(),
        ])
        .env("GRANIMPACT_CACHE", dir.join("cache"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let t = text(&out);
    assert!(t.contains("outside the box"), "{t}");
    assert_eq!(
        t.trim()
            .lines()
            .filter(|l| l.starts_with("granimpact:"))
            .count(),
        1,
        "{t}"
    );
    let _ = std::fs::remove_dir_all(dir);
}
