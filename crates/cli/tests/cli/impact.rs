//! `impact`: its outputs and snapshots.

use crate::*;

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
    // The run's own wall time (not 0).
    assert!(summary["wall_seconds"].as_f64().unwrap() > 0.0, "{summary}");
    assert!(
        !t.contains("warning"),
        "the default scene is in the envelope: {t}"
    );

    // A step beyond the tested t_c/20 runs, with a warning naming the bound.
    let coarse = dir.join("coarse.toml");
    let text_scene = std::fs::read_to_string(&scene).unwrap();
    assert!(text_scene.contains("dt_fraction = 0.02\n"), "{text_scene}");
    std::fs::write(
        &coarse,
        text_scene.replacen("dt_fraction = 0.02\n", "dt_fraction = 0.06\n", 1),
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
        t.contains("warning: outside the tested envelope: dt_fraction = 6.0"),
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
    assert!(t.contains("remedy: a smaller `dt_fraction`"), "{t}");
    let csv = std::fs::read_to_string(dir.join("bad/timeseries.csv")).unwrap();
    assert!(csv.contains("# INCOMPLETE: "), "{csv}");
    assert!(
        csv.lines().count() > 4,
        "the steps before the blow-up are kept"
    );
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

/// The output explains itself: the table's columns and units, every file
/// written, the plot command; a closed pipe ends quietly; `plot` draws the
/// trace.
#[test]
fn impact_output_names_its_columns_and_files_and_survives_a_closed_pipe() {
    let dir = tmp("explain");
    let scene = small_scene(&dir);
    let out_dir = dir.join("out");
    let run = |extra: &[&str]| {
        let mut c = bin();
        c.args(["impact", "--scene", scene.to_str().unwrap(), "--out"])
            .arg(&out_dir)
            .args(extra)
            .env("GRANIMPACT_CACHE", dir.join("cache"));
        c
    };
    let out = run(&["--snapshots", "0,1e9"]).output().unwrap();
    assert!(out.status.success(), "{}", text(&out));
    let t = text(&out);
    for f in ["timeseries.csv", "summary.json", "snapshot_000.vtk"] {
        assert!(
            t.contains(&format!("wrote {}", out_dir.join(f).display())),
            "{f}: {t}"
        );
    }
    assert!(t.contains("no snapshot at t = 1e9"), "{t}");
    assert!(t.contains("plot it: granimpact plot"), "{t}");
    assert!(
        !t.contains("Some(") && !t.contains("Relaxed") && !t.contains("Depth"),
        "no Rust debug text: {t}"
    );
    let csv = std::fs::read_to_string(out_dir.join("timeseries.csv")).unwrap();
    assert!(
        csv.contains("# units:") && csv.contains("# force_vertical: "),
        "{csv}"
    );
    assert!(
        csv.lines().any(|l| l.starts_with("time,force_vertical,")),
        "{csv}"
    );
    // `plot` draws the trace beside the files.
    let plot = bin().args(["plot"]).arg(&out_dir).output().unwrap();
    assert!(plot.status.success(), "{}", text(&plot));
    assert!(
        out_dir
            .join("trace.png")
            .metadata()
            .is_ok_and(|m| m.len() > 0)
    );
    // A closed pipe: the run ends without a panic (exit 0, as `head` expects).
    let mut child = run(&[])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away before anything is printed
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!String::from_utf8_lossy(&o.stderr).contains("panicked"));
    let _ = std::fs::remove_dir_all(dir);
}
