//! Sweeps: resumed, killed and resumed, fitted.

use crate::*;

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
