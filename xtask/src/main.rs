//! Project tasks.
//!
//! `cargo xtask figures [--quick] [--only fig3a,…]` regenerates every figure
//! and `figures/REPORT.md` (see [`figures`]).
//!
//! `cargo xtask lammps-laws` runs each row of the LAMMPS table of
//! `contact_laws::lammps` in LAMMPS itself (needs `lmp`; see [`lammps_laws`]).
//!
//! `cargo xtask beds [--quick] [--only NAME,…] [--compare-derived [--only frictionless-2d,frictionless-3d,tiled,history]] [--no-write]`
//! makes every figure's bed with its cost and metrics (see [`beds`]).
//!
//! `cargo xtask bench [--quick] [--threads 1,2] [--scenes a,b,c,d] [--grains-3d N] [--tiled-3d] [--vs-lammps] [--no-scaling] [--no-write]`
//! runs the standard benchmark scenes, each in a fresh process (so peak
//! memory is per scene), at each thread count, and prints ns per
//! particle-step with the split neighbour / pair / kick / drift / other
//! and the peak resident memory per particle. A full run (not `--quick`)
//! rewrites the `cargo xtask bench` section of `BENCHMARKS.md`.
//!
//! Scenes:
//! - (a) 2D 10,000-disk impact, Hookean, μ = 0: the paper's Fig. 3a scene at
//!   v0/v_b = 0.1;
//! - (b) the same with μ = 0.5 and α = 1.5;
//! - (c) 3D 100,000-sphere Hertz impact, μ = 0.5, v0/v_b = 0.1, D = 10 d;
//! - (d) settling of the 3D bed (the first steps of its protocol).
//!
//! Impacts run a fixed number of steps from launch (`stop.max_steps`), so
//! every thread count times the same work. Beds come from the bed cache
//! (`$GRANIMPACT_CACHE`), made on first use. `--quick` shrinks every scene to
//! a few hundred or thousand grains and steps (what CI runs).
//!
//! `--vs-lammps` (needs `lmp` on the PATH) runs scene (c) in LAMMPS too; see
//! [`lammps`]. `--laws [--repeats R]` runs scene (c) under each contact law
//! instead (see [`laws`]).

mod active;
mod beds;
mod figures;
mod lammps;
mod lammps_laws;
mod laws;
mod scenes;
mod tradeoff;

use std::path::Path;
use std::process::{Command, ExitCode};

use serde::{Deserialize, Serialize};

use crate::scenes::Scene;

/// One measured run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Measurement {
    scene: String,
    threads: usize,
    bodies: usize,
    steps: u64,
    rebuilds: u64,
    listed_pairs: usize,
    wall: f64,
    neighbor: f64,
    pair: f64,
    kick: f64,
    drift: f64,
    /// Time step.
    dt: f64,
    /// Peak resident memory of the process (bytes), if the OS tells.
    peak_rss: Option<u64>,
    /// Resident memory when the child started, before any bed or body
    /// (the binary's pages, the runtime): the fixed part of `peak_rss`.
    #[serde(default)]
    start_rss: Option<u64>,
    /// Heap bytes the engine held at the end of the run (`dem_core::Memory`:
    /// bodies, list, history, scratch).
    #[serde(default)]
    held: Option<[u64; 4]>,
    /// Raw peak force on the intruder and its time after first contact.
    f_max_raw: Option<f64>,
    t_max_raw: Option<f64>,
    /// Grain force on the intruder at every step (scene (c) only, for the
    /// side-by-side comparison of F(t) with LAMMPS).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    force_series: Vec<f64>,
}

impl Measurement {
    /// A measurement of `wall` seconds from the engine's counters `e`.
    fn new(
        scene: String,
        threads: usize,
        bodies: usize,
        wall: f64,
        e: &dem_core::Stats,
        dt: f64,
    ) -> Self {
        Self {
            scene,
            threads,
            bodies,
            steps: e.steps,
            rebuilds: e.rebuilds,
            listed_pairs: e.listed_pairs,
            wall,
            neighbor: e.times.neighbor.as_secs_f64(),
            pair: e.times.pair.as_secs_f64(),
            kick: e.times.kick.as_secs_f64(),
            drift: e.times.drift.as_secs_f64(),
            dt,
            peak_rss: None,
            start_rss: None,
            held: Some(
                [
                    e.memory.bodies,
                    e.memory.list,
                    e.memory.history,
                    e.memory.scratch,
                ]
                .map(|b| b as u64),
            ),
            f_max_raw: None,
            t_max_raw: None,
            force_series: Vec::new(),
        }
    }

    fn ns_per_particle_step(&self, seconds: f64) -> f64 {
        seconds * 1e9 / (self.bodies as f64 * self.steps as f64)
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("bench") => bench(&args[1..]),
        Some("bench-one") => bench_one(&args[1..]),
        Some("lammps-laws") => lammps_laws::check().map(|r| println!("{r}")),
        Some("beds") => beds_command(&args[1..]),
        Some("figures") => figures_command(&args[1..]),
        Some("tradeoff") => tradeoff_command(&args[1..]),
        Some("active") => active_command(&args[1..]),
        Some("beds-one") => {
            let quick = args.iter().any(|a| a == "--quick");
            match args.get(1) {
                Some(name) => beds::make_one(name, quick).and_then(|r| {
                    println!("{}", serde_json::to_string(&r).map_err(|e| e.to_string())?);
                    Ok(())
                }),
                None => Err("beds-one needs a bed name".into()),
            }
        }
        _ => Err(
            "usage: cargo xtask figures [--quick] [--only fig3a,…] [--out DIR] [--threads N] [--code-version V] | tradeoff [--quick] [--out DIR] [--threads N] [--code-version V] | active [--quick] [--only 2d10k,3d20k,3d100k] [--speeds 0.1,…] [--out DIR] [--threads N] | beds [--quick] [--only …] [--compare-derived] | lammps-laws | bench [--quick] [--threads 1,2] [--scenes a,b,c,d] [--grains-3d N] [--tiled-3d] [--vs-lammps] [--no-scaling] [--no-write] [--laws [--repeats R]]".into(),
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}

struct Options {
    /// The command line, for the record.
    args: String,
    quick: bool,
    threads: Vec<usize>,
    vs_lammps: bool,
    scaling: bool,
    write: bool,
    scenes: Vec<Scene>,
    /// `--laws`: scene (c) under each contact law instead of the scenes.
    laws: bool,
    repeats: usize,
}

fn parse(args: &[String]) -> Result<Options, String> {
    let mut o = Options {
        args: args.join(" "),
        quick: false,
        threads: vec![1, 2],
        vs_lammps: false,
        scaling: true,
        write: true,
        scenes: Scene::ALL.to_vec(),
        laws: false,
        repeats: 3,
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--quick" => o.quick = true,
            "--vs-lammps" => o.vs_lammps = true,
            "--no-write" => o.write = false,
            "--no-scaling" => o.scaling = false,
            "--laws" => o.laws = true,
            "--tiled-3d" => {
                let _ = scenes::TILED_3D.set(true);
            }
            "--repeats" => {
                let v = it.next().ok_or("`--repeats` needs a number")?;
                o.repeats = match v.parse::<usize>() {
                    Ok(n) if n >= 1 => n,
                    _ => {
                        return Err(format!(
                            "invalid `--repeats` = {v:?}: must be an integer >= 1"
                        ));
                    }
                };
            }
            "--grains-3d" => {
                let v = it.next().ok_or("`--grains-3d` needs a number")?;
                match v.parse::<usize>() {
                    Ok(n) if n >= 1 => {
                        let _ = scenes::GRAINS_3D.set(n);
                    }
                    _ => {
                        return Err(format!(
                            "invalid `--grains-3d` = {v:?}: must be an integer >= 1"
                        ));
                    }
                }
            }
            "--threads" => {
                let v = it.next().ok_or("`--threads` needs a list, e.g. 1,2")?;
                o.threads = v
                    .split(',')
                    .map(|t| match t.parse::<usize>() {
                        Ok(n) if n >= 1 => Ok(n),
                        _ => Err(format!(
                            "invalid `--threads` = {v:?}: must be a list of integers >= 1"
                        )),
                    })
                    .collect::<Result<_, _>>()?;
            }
            "--scenes" => {
                let v = it.next().ok_or("`--scenes` needs a list, e.g. a,c")?;
                o.scenes = v.split(',').map(Scene::parse).collect::<Result<_, _>>()?;
            }
            other => return Err(format!("unknown option {other:?}")),
        }
    }
    Ok(o)
}

/// Runs `bench-one` in a child process and reads its JSON line.
fn measure(scene: Scene, threads: usize, quick: bool) -> Result<Measurement, String> {
    measure_named(scene.key(), threads, quick)
}

fn measure_named(scene: &str, threads: usize, quick: bool) -> Result<Measurement, String> {
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let mut cmd = Command::new(exe);
    cmd.arg("bench-one").arg(scene).arg(threads.to_string());
    if let Some(n) = scenes::GRAINS_3D.get() {
        cmd.arg("--grains-3d").arg(n.to_string());
    }
    if scenes::tiled_3d() {
        cmd.arg("--tiled-3d");
    }
    if quick {
        cmd.arg("--quick");
    }
    let out = cmd.output().map_err(|e| e.to_string())?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        return Err(format!(
            "scene {scene} at {threads} thread(s) failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let line = stdout.lines().last().ok_or("bench-one printed nothing")?;
    serde_json::from_str(line).map_err(|e| format!("bench-one output {line:?}: {e}"))
}

fn bench(args: &[String]) -> Result<(), String> {
    let o = parse(args)?;
    if o.laws {
        return bench_laws(&o);
    }
    let mut rows = Vec::new();
    for &scene in &o.scenes {
        for &t in &o.threads {
            eprintln!(
                "bench: scene {} ({}) at {t} thread(s)…",
                scene.key(),
                scene.title(o.quick)
            );
            let m = measure(scene, t, o.quick)?;
            eprintln!(
                "  {:.1} ns/particle-step ({} bodies × {} steps in {:.2} s)",
                m.ns_per_particle_step(m.wall),
                m.bodies,
                m.steps,
                m.wall
            );
            rows.push(m);
        }
    }
    let mut report = table(&rows, &o);
    if o.scaling {
        let sizes: &[usize] = if o.quick {
            &[1_000, 10_000]
        } else {
            &scenes::SCALING_SIZES
        };
        let mut srows = Vec::new();
        for &n in sizes {
            for &t in &o.threads {
                eprintln!("bench: scaling, {n} spheres at {t} thread(s)…");
                srows.push(measure_named(&format!("lattice:{n}"), t, o.quick)?);
            }
        }
        report.push_str(
            "\n### Cost against size (3D, O(N) check)\n\nA cubic lattice of unit spheres at spacing 0.998 d (6 touching neighbours each), periodic sides, floor, gravity, Hertz μ = 0.5 (see `xtask/src/scenes.rs`).\n\n",
        );
        report.push_str(&table_rows(&srows));
    }
    if o.vs_lammps {
        report.push_str(&lammps::compare(o.quick, o.repeats)?);
    }
    println!("{report}");
    if o.write && !o.quick {
        let mut key: Vec<&str> = o.scenes.iter().map(|x| x.key()).collect();
        key.sort_unstable();
        let mut key = key.join(",");
        if o.scaling {
            key.push_str(" + scaling");
        }
        if o.vs_lammps {
            key.push_str(" + LAMMPS");
        }
        if let Some(n) = scenes::GRAINS_3D.get() {
            key.push_str(&format!(", 3D scenes at {n} grains"));
        }
        if scenes::tiled_3d() {
            key.push_str(" (tiled 3D bed)");
        }
        write_section(Path::new("BENCHMARKS.md"), &key, &report)?;
        eprintln!("bench: BENCHMARKS.md updated");
    }
    Ok(())
}

/// `cargo xtask beds`.
fn figures_command(args: &[String]) -> Result<(), String> {
    let mut opts = figures::Options {
        quick: false,
        only: None,
        out: None,
        threads: 2,
        code_version: None,
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--quick" => opts.quick = true,
            "--only" => {
                let v = it.next().ok_or("`--only` needs a list of figure ids")?;
                opts.only = Some(v.split(',').map(String::from).collect());
            }
            "--out" => {
                let v = it.next().ok_or("`--out` needs a folder")?;
                opts.out = Some(v.into());
            }
            "--threads" => opts.threads = threads_arg(it.next())?,
            "--code-version" => {
                let v = it.next().ok_or("`--code-version` needs a version")?;
                opts.code_version = Some(v.clone());
            }
            other => return Err(format!("unknown option {other:?} for figures")),
        }
    }
    // The workspace root: xtask's manifest folder's parent.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .ok_or("no workspace root")?;
    figures::run(root, &opts)
}

/// The value of `--threads` (≥ 1).
fn threads_arg(v: Option<&String>) -> Result<usize, String> {
    let v = v.ok_or("`--threads` needs a number")?;
    match v.parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!("invalid `--threads` = {v:?}: must be >= 1")),
    }
}

/// `cargo xtask tradeoff`.
fn tradeoff_command(args: &[String]) -> Result<(), String> {
    let mut opts = tradeoff::Options {
        quick: false,
        out: None,
        code_version: None,
        threads: 2,
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--quick" => opts.quick = true,
            "--out" => {
                let v = it.next().ok_or("`--out` needs a folder")?;
                opts.out = Some(v.into());
            }
            "--threads" => opts.threads = threads_arg(it.next())?,
            "--code-version" => {
                let v = it.next().ok_or("`--code-version` needs a version")?;
                opts.code_version = Some(v.clone());
            }
            other => return Err(format!("unknown option {other:?} for tradeoff")),
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .ok_or("no workspace root")?;
    tradeoff::run(root, &opts)
}

/// `cargo xtask active`.
fn active_command(args: &[String]) -> Result<(), String> {
    let mut opts = active::Options {
        quick: false,
        only: None,
        speeds: None,
        out: None,
        threads: 2,
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--quick" => opts.quick = true,
            "--only" => {
                let v = it.next().ok_or("`--only` needs a list")?;
                opts.only = Some(v.split(',').map(str::to_string).collect());
            }
            "--speeds" => {
                let v = it.next().ok_or("`--speeds` needs a list")?;
                let speeds: Result<Vec<f64>, _> = v.split(',').map(str::parse).collect();
                opts.speeds = Some(speeds.map_err(|_| format!("bad --speeds {v:?}"))?);
            }
            "--out" => {
                let v = it.next().ok_or("`--out` needs a folder")?;
                opts.out = Some(v.into());
            }
            "--threads" => opts.threads = threads_arg(it.next())?,
            other => return Err(format!("unknown option {other:?} for active")),
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .ok_or("no workspace root")?;
    active::run(root, &opts)
}

fn beds_command(args: &[String]) -> Result<(), String> {
    let quick = args.iter().any(|a| a == "--quick");
    let write = !args.iter().any(|a| a == "--no-write") && !quick;
    let only: Option<Vec<String>> = args
        .iter()
        .position(|a| a == "--only")
        .map(|k| {
            args.get(k + 1)
                .map(|v| v.split(',').map(String::from).collect())
                .ok_or_else(|| "`--only` needs a list of bed names".to_string())
        })
        .transpose()?;
    for a in args {
        if a.starts_with("--")
            && !["--quick", "--no-write", "--only", "--compare-derived"].contains(&a.as_str())
        {
            return Err(format!("unknown option {a:?}"));
        }
    }
    let mut report = String::new();
    let _ = std::fmt::Write::write_fmt(
        &mut report,
        format_args!(
            "- **Date:** {}\n- **Machine:** {}\n- **Command:** `cargo xtask beds {}`\n- Each bed made in a fresh process at 2 threads; `(cached)`: read from the cache, its cost is the steps recorded when it was made.\n\n",
            date(),
            machine(),
            args.join(" ")
        ),
    );
    if args.iter().any(|a| a == "--compare-derived") {
        report.push_str(&beds::compare_derived(quick, only.as_deref())?);
        println!("{report}");
        if write {
            let key = match &only {
                Some(o) => format!("beds: derived against direct: {}", o.join(",")),
                None => "beds: derived against direct".to_string(),
            };
            write_section(Path::new("BENCHMARKS.md"), &key, &report)?;
        }
        return Ok(());
    }
    report.push_str(&beds::make_all(quick, only.as_deref())?);
    println!("{report}");
    if write {
        let key = match &only {
            Some(o) => format!("beds: {}", o.join(",")),
            None => "beds".to_string(),
        };
        write_section(Path::new("BENCHMARKS.md"), &key, &report)?;
    }
    Ok(())
}

/// `--laws`: scene (c) under each law, alternating, `--repeats` rounds,
/// at the first thread count given.
fn bench_laws(o: &Options) -> Result<(), String> {
    let threads = o.threads[0];
    let mut rounds = Vec::new();
    for round in 0..o.repeats {
        let mut row = Vec::new();
        for name in laws::LAWS {
            eprintln!(
                "bench: scene (c) under `{name}`, round {}/{}…",
                round + 1,
                o.repeats
            );
            let m = measure_named(&format!("law:{name}"), threads, o.quick)?;
            eprintln!("  {:.1} ns/particle-step", m.ns_per_particle_step(m.wall));
            row.push(m);
        }
        rounds.push(row);
    }
    let mut report = table(&[], o);
    report.push_str(&laws::report(&rounds, threads));
    println!("{report}");
    if o.write && !o.quick {
        let mut key = String::from("c by contact law");
        if let Some(n) = scenes::GRAINS_3D.get() {
            key.push_str(&format!(", 3D scenes at {n} grains"));
        }
        if scenes::tiled_3d() {
            key.push_str(" (tiled 3D bed)");
        }
        write_section(Path::new("BENCHMARKS.md"), &key, &report)?;
        eprintln!("bench: BENCHMARKS.md updated");
    }
    Ok(())
}

fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!("{cores}-core VM, {cpu}")
}

fn date() -> String {
    Command::new("date")
        .arg("-u")
        .arg("+%Y-%m-%d %H:%M UTC")
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown date".into())
}

fn table(rows: &[Measurement], o: &Options) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(s, "- **Date:** {}", date());
    let _ = writeln!(s, "- **Machine:** {}", machine());
    let _ = writeln!(
        s,
        "- **Command:** `cargo xtask bench{}{}`",
        if o.args.is_empty() { "" } else { " " },
        o.args
    );
    let _ = writeln!(
        s,
        "- Each scene ran in a fresh process. ns/particle-step = wall time of the run / (bodies × steps); the split is the engine's own phase timers (`dem_core::PhaseTimes`: neighbour-list rebuilds, the force pass, the closing kick, the drift), \"other\" is the rest of the run (setup, recording the intruder, stop rule). Peak memory is the process's peak resident set (`VmHWM`, including the loaded bed) per body; \"above start\" subtracts the resident set the child had before it read anything (the binary's pages and the runtime, a fixed ~MB that dominates small scenes). \"Engine holds\" is the simulation's own heap at the end of the run (`dem_core::Memory`, from its arrays' capacities: bodies / neighbour list / contact springs / step scratch), per body; the resident peak also holds the rebuild's old and new lists at once, the caller's bed and record, and freed blocks the allocator keeps.\n"
    );
    if !rows.is_empty() {
        s.push_str(&table_rows(rows));
    }
    s
}

fn table_rows(rows: &[Measurement]) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| scene | bodies | steps | threads | ns / particle-step | neighbour | pair | kick | drift | other | 2-thread speed-up | rebuilds | listed pairs / body | peak memory / body | above start / body | engine holds / body (bodies / list / history / scratch) |"
    );
    let _ = writeln!(
        s,
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    for (k, r) in rows.iter().enumerate() {
        let ns = |x: f64| r.ns_per_particle_step(x);
        let other = (r.wall - r.neighbor - r.pair - r.kick - r.drift).max(0.0);
        let speedup = if r.threads > 1 {
            rows[..k]
                .iter()
                .rev()
                .find(|b| b.scene == r.scene && b.threads == 1)
                .map(|b| format!("{:.2}", b.wall / r.wall))
                .unwrap_or_default()
        } else {
            String::new()
        };
        let mem = r
            .peak_rss
            .map(|b| format!("{:.0} B", b as f64 / r.bodies as f64))
            .unwrap_or_else(|| "n/a".into());
        let above = match (r.peak_rss, r.start_rss) {
            (Some(p), Some(s0)) => {
                format!("{:.0} B", p.saturating_sub(s0) as f64 / r.bodies as f64)
            }
            _ => "n/a".into(),
        };
        let held = match r.held {
            Some(h) => {
                let per = |b: u64| b as f64 / r.bodies as f64;
                format!(
                    "{:.0} B ({:.0} / {:.0} / {:.0} / {:.0})",
                    per(h.iter().sum()),
                    per(h[0]),
                    per(h[1]),
                    per(h[2]),
                    per(h[3])
                )
            }
            None => "n/a".into(),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {} | {} | {:.2} | {} | {} | {} |",
            r.scene,
            r.bodies,
            r.steps,
            r.threads,
            ns(r.wall),
            ns(r.neighbor),
            ns(r.pair),
            ns(r.kick),
            ns(r.drift),
            ns(other),
            speedup,
            r.rebuilds,
            r.listed_pairs as f64 / r.bodies as f64,
            mem,
            above,
            held
        );
    }
    s
}

/// Replaces the section of `path` marked for this selection of scenes
/// (`key`, e.g. `a,b,c,d + scaling`), or appends it, atomically: runs of
/// different selections keep their own sections.
fn write_section(path: &Path, key: &str, report: &str) -> Result<(), String> {
    let begin = format!("<!-- cargo xtask bench [{key}]: begin -->");
    let end = format!("<!-- cargo xtask bench [{key}]: end -->");
    let old = std::fs::read_to_string(path).unwrap_or_default();
    let section =
        format!("{begin}\n## Standard scenes (`cargo xtask bench`: {key})\n\n{report}\n{end}");
    let new = match (old.find(&begin), old.find(&end)) {
        (Some(a), Some(b)) if b > a => {
            format!("{}{}{}", &old[..a], section, &old[b + end.len()..])
        }
        _ => format!("{}\n\n{section}\n", old.trim_end()),
    };
    dem_core::io::write_atomic(path, new.as_bytes()).map_err(|e| e.to_string())
}

/// Peak resident set of this process, from `/proc/self/status` (Linux).
fn peak_rss() -> Option<u64> {
    proc_status_bytes("VmHWM:")
}

/// A `/proc/self/status` memory line in bytes (Linux).
fn proc_status_bytes(key: &str) -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with(key))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

fn bench_one(args: &[String]) -> Result<(), String> {
    let start_rss = proc_status_bytes("VmRSS:");
    let name = args.first().ok_or("bench-one needs a scene")?;
    let threads: usize = args
        .get(1)
        .and_then(|t| t.parse().ok())
        .ok_or("bench-one needs a thread count")?;
    let quick = args.iter().any(|a| a == "--quick");
    if let Some(k) = args.iter().position(|a| a == "--grains-3d") {
        let n = args
            .get(k + 1)
            .and_then(|v| v.parse().ok())
            .ok_or("bad --grains-3d")?;
        let _ = scenes::GRAINS_3D.set(n);
    }
    if args.iter().any(|a| a == "--tiled-3d") {
        let _ = scenes::TILED_3D.set(true);
    }
    let mut m = if let Some(n) = name.strip_prefix("lattice:") {
        scenes::run_lattice(n.parse().map_err(|_| "bad lattice size")?, threads)?
    } else if let Some(n) = name.strip_prefix("lattice-table:") {
        scenes::run_lattice_as(n.parse().map_err(|_| "bad lattice size")?, threads, true)?
    } else if let Some(law) = name.strip_prefix("law:") {
        laws::run(law, threads, quick)?
    } else {
        Scene::parse(name)?.run(threads, quick)?
    };
    m.peak_rss = peak_rss();
    m.start_rss = start_rss;
    println!("{}", serde_json::to_string(&m).map_err(|e| e.to_string())?);
    Ok(())
}
