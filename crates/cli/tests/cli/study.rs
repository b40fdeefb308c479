//! `granimpact study`: a user-written study file run whole, and run as two
//! shards at the same time into one store then a final call.

use crate::*;

/// A small study of the user's own: 300 disks, D = 4, two μ, three speeds
/// and two positions (12 runs).
fn small_study(dir: &std::path::Path) -> std::path::PathBuf {
    let path = dir.join("mine.toml");
    std::fs::write(
        &path,
        "name = \"mine\"\ntitle = \"My study\"\npositions = [0.3, 0.7]\nmu = [0.0, 0.5]\n\n[base.bed]\ngrains = 300\nwidth = 20.0\n\n[base.intruder]\ndiameter = 4.0\n\n[speed_ratio]\nfrom = 0.05\nto = 0.2\ncount = 3\n",
    )
    .unwrap();
    path
}

fn study(dir: &std::path::Path, spec: &std::path::Path, out: &str, extra: &[&str]) -> Command {
    let mut c = bin();
    c.args(["study", spec.to_str().unwrap(), "--out"])
        .arg(dir.join(out))
        .args(["--threads", "1"])
        .args(extra)
        .env("GRANIMPACT_CACHE", dir.join("cache"));
    c
}

/// The table without the runs' own wall times (the last column).
fn without_wall(t: &str) -> Vec<String> {
    t.lines()
        .map(|l| l.rsplit_once(',').map_or(l, |x| x.0).to_string())
        .collect()
}

#[test]
fn a_study_runs_whole_or_in_shards_to_the_same_table() {
    let dir = tmp("study");
    let spec = small_study(&dir);
    // Whole: runs, table, fits, figures and report.
    let out = study(&dir, &spec, "whole", &[]).output().unwrap();
    assert!(out.status.success(), "{}", text(&out));
    for f in [
        "results.csv",
        "results.json",
        "fits.json",
        "REPORT.md",
        "mine_force.png",
        "mine_force.svg",
        "mine_time.png",
        "mine_running.png",
    ] {
        assert!(
            dir.join("whole")
                .join(f)
                .metadata()
                .is_ok_and(|m| m.len() > 0),
            "{f} missing: {}",
            text(&out)
        );
    }
    let whole = std::fs::read_to_string(dir.join("whole/results.csv")).unwrap();
    assert_eq!(whole.lines().count(), 13, "{whole}");
    // `plot` draws a table's fits with the figures' chart code.
    let plot = bin()
        .args(["plot"])
        .arg(dir.join("whole"))
        .output()
        .unwrap();
    assert!(plot.status.success(), "{}", text(&plot));
    for f in ["fit_force.png", "fit_time.png", "fit_running.svg"] {
        assert!(dir.join("whole").join(f).exists(), "{f}");
    }
    let report = std::fs::read_to_string(dir.join("whole/REPORT.md")).unwrap();
    assert!(report.starts_with("# My study"), "{report}");
    assert!(report.contains("bed.law.mu=0.5"), "{report}");

    // Two shards at the same time into one store: each leaves the other's
    // half and draws nothing; a final call runs nothing and gives the same
    // table.
    let store = dir.join("shared-store");
    let store = store.to_str().unwrap();
    let shards: Vec<_> = ["1/2", "2/2"]
        .iter()
        .map(|k| {
            study(&dir, &spec, "sharded", &["--store", store, "--shard", k])
                .stdout(std::process::Stdio::piped())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    for child in shards {
        let o = child.wait_with_output().unwrap();
        assert!(o.status.success(), "{}", text(&o));
        assert!(text(&o).contains("may still be to come"), "{}", text(&o));
    }
    assert!(!dir.join("sharded/results.csv").exists());
    let last = study(&dir, &spec, "sharded", &["--store", store])
        .output()
        .unwrap();
    assert!(last.status.success(), "{}", text(&last));
    assert!(text(&last).contains("12 already done"), "{}", text(&last));
    let sharded = std::fs::read_to_string(dir.join("sharded/results.csv")).unwrap();
    assert_eq!(without_wall(&sharded), without_wall(&whole));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_bad_study_field_is_one_line() {
    let dir = tmp("study-bad");
    let spec = dir.join("bad.toml");
    std::fs::write(&spec, "[speed_ratio]\nfrom = 0.1\nto = 1.0\ncount = 0\n").unwrap();
    let out = study(&dir, &spec, "out", &[]).output().unwrap();
    assert!(!out.status.success());
    let t = text(&out);
    assert!(t.contains("`speed_ratio.count`"), "{t}");
    assert_eq!(t.trim().lines().count(), 1, "{t}");
    let out = study(&dir, &spec, "out", &["--shard", "3/2"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let _ = std::fs::remove_dir_all(dir);
}
