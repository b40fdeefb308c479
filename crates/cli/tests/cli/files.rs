//! Beds from LAMMPS data files.

use crate::*;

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

/// A bed from another code, moving: refused as not static by default, run
/// as it is with `check = "as-is"` and a warning giving its numbers.
#[test]
fn a_moving_data_file_bed_runs_as_it_is_when_asked() {
    let dir = tmp("as-is");
    let scene = small_scene(&dir);
    let data = dir.join("bed.data");
    let out = bin()
        .args(["bed", "--scene", scene.to_str().unwrap(), "--lammps"])
        .arg(&data)
        .env("GRANIMPACT_CACHE", dir.join("cache"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out));
    // Every atom moving: its velocity columns (the last three) set.
    let text_in = std::fs::read_to_string(&data).unwrap();
    let (head, rest) = text_in.split_at(text_in.find("Velocities").unwrap());
    let mut moved = String::from(head);
    for line in rest.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        if w.len() == 7 && w[0].parse::<u64>().is_ok() {
            moved.push_str(&format!("{} 0.05 0.02 0 0 0 0\n", w[0]));
        } else {
            moved.push_str(line);
            moved.push('\n');
        }
    }
    std::fs::write(&data, moved).unwrap();
    let mut table: toml::Table = toml::from_str(&std::fs::read_to_string(&scene).unwrap()).unwrap();
    let bed = table["bed"].as_table_mut().unwrap();
    for generator_field in ["grains", "width", "seed", "placement", "sizes"] {
        bed.remove(generator_field);
    }
    bed.insert("file".into(), "bed.data".into());
    let path = dir.join("moving.toml");
    std::fs::write(&path, toml::to_string(&table).unwrap()).unwrap();
    let run = |p: &std::path::Path| {
        bin()
            .args(["impact", "--scene", p.to_str().unwrap(), "--out"])
            .arg(dir.join("out"))
            .env("GRANIMPACT_CACHE", dir.join("cache"))
            .output()
            .unwrap()
    };
    let refused = run(&path);
    assert!(!refused.status.success());
    assert!(text(&refused).contains("not static"), "{}", text(&refused));
    table["bed"]
        .as_table_mut()
        .unwrap()
        .insert("check".into(), "as-is".into());
    std::fs::write(&path, toml::to_string(&table).unwrap()).unwrap();
    let out = run(&path);
    assert!(out.status.success(), "{}", text(&out));
    let t = text(&out);
    assert!(
        t.contains("warning: the bed from")
            && t.contains("taken as it is")
            && t.contains("not static"),
        "{t}"
    );
    let _ = std::fs::remove_dir_all(dir);
}
