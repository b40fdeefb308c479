//! The `granimpact` binary, as a user runs it (one test binary).

mod files;
mod impact;
mod inputs;
mod study;
mod sweeps;

use std::path::PathBuf;
use std::process::{Command, Output};

/// The binary under test.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_granimpact"))
}

/// A fresh folder for one test.
pub fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("granimpact-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// What a command printed, stdout then stderr.
pub fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// A small scene: 300 disks 20 d wide, D = 4.
pub fn small_scene(dir: &std::path::Path) -> PathBuf {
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
pub fn small_sweep(dir: &std::path::Path, count: usize) -> PathBuf {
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
pub fn sweep_command(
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
