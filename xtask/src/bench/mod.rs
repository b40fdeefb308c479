//! `cargo xtask bench`: the standard benchmark scenes, each in a fresh
//! process (so peak memory is per scene), at each thread count: ns per
//! particle-step with the split neighbour / pair / kick / drift / other,
//! the peak resident memory per particle and the engine's held memory. A
//! full run (not `--quick`) rewrites its section of `BENCHMARKS.md`.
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
//! [`crate::lammps`]. `--laws [--repeats R]` runs scene (c) under each
//! contact law instead (see [`crate::laws`]).

use std::path::Path;
use std::process::Command;

use serde::{Deserialize, Serialize};

use crate::scenes::{self, Scene};
use crate::{lammps, laws};

mod table;

pub use table::{date, machine, write_section};
use table::{table, table_rows};

/// One measured run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Measurement {
    pub(crate) scene: String,
    pub(crate) threads: usize,
    pub(crate) bodies: usize,
    pub(crate) steps: u64,
    pub(crate) rebuilds: u64,
    pub(crate) listed_pairs: usize,
    pub(crate) wall: f64,
    pub(crate) neighbor: f64,
    pub(crate) pair: f64,
    pub(crate) kick: f64,
    pub(crate) drift: f64,
    /// Time step.
    pub(crate) dt: f64,
    /// Peak resident memory of the process (bytes), if the OS tells.
    pub(crate) peak_rss: Option<u64>,
    /// Resident memory when the child started, before any bed or body
    /// (the binary's pages, the runtime): the fixed part of `peak_rss`.
    #[serde(default)]
    pub(crate) start_rss: Option<u64>,
    /// Heap bytes the engine held at the end of the run (`dem_core::Memory`:
    /// bodies, list, history, scratch).
    #[serde(default)]
    pub(crate) held: Option<[u64; 4]>,
    /// Raw peak force on the intruder and its time after first contact.
    pub(crate) f_max_raw: Option<f64>,
    pub(crate) t_max_raw: Option<f64>,
    /// Grain force on the intruder at every step (scene (c) only, for the
    /// side-by-side comparison of F(t) with LAMMPS).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub(crate) force_series: Vec<f64>,
}

impl Measurement {
    /// A measurement of `wall` seconds from the engine's counters `e`.
    pub(crate) fn new(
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

    pub(crate) fn ns_per_particle_step(&self, seconds: f64) -> f64 {
        seconds * 1e9 / (self.bodies as f64 * self.steps as f64)
    }
}

/// `cargo xtask bench`'s options.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// Short scenes (what CI runs).
    #[arg(long)]
    quick: bool,
    /// Thread counts, e.g. `1,2`.
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    threads: Vec<usize>,
    /// Scenes, e.g. `a,c`.
    #[arg(long, value_delimiter = ',', default_value = "a,b,c,d")]
    scenes: Vec<String>,
    /// Grains of the 3D scenes.
    #[arg(long)]
    grains_3d: Option<usize>,
    /// The 3D scenes on the tiled bed.
    #[arg(long)]
    tiled_3d: bool,
    /// Run scenes (a) and (c), where chosen, in LAMMPS too (needs `lmp`);
    /// (c) twice: under its law and under Hertz–Mindlin.
    #[arg(long)]
    vs_lammps: bool,
    /// Time to F_max on the 100,000-sphere bed, ours with the active region
    /// against LAMMPS on the whole bed (needs `lmp`).
    #[arg(long)]
    time_to_answer: bool,
    /// Skip the O(N) scaling check.
    #[arg(long)]
    no_scaling: bool,
    /// Do not rewrite BENCHMARKS.md.
    #[arg(long)]
    no_write: bool,
    /// Scene (c) under each contact law instead.
    #[arg(long)]
    laws: bool,
    /// Repeats of paired measurements.
    #[arg(long, default_value_t = 3)]
    repeats: usize,
}

struct Options {
    /// The command line, for the record.
    args: String,
    quick: bool,
    threads: Vec<usize>,
    vs_lammps: bool,
    time_to_answer: bool,
    scaling: bool,
    write: bool,
    scenes: Vec<Scene>,
    /// `--laws`: scene (c) under each contact law instead of the scenes.
    laws: bool,
    repeats: usize,
}

impl BenchArgs {
    /// The options, checked; `line` is the command line, for the record.
    fn options(&self, line: String) -> Result<Options, String> {
        if let Some(bad) = self.threads.iter().find(|t| **t == 0) {
            return Err(format!(
                "invalid `--threads` = {bad}: must be a list of integers >= 1"
            ));
        }
        if self.repeats == 0 {
            return Err("invalid `--repeats` = 0: must be an integer >= 1".into());
        }
        if let Some(n) = self.grains_3d {
            if n == 0 {
                return Err("invalid `--grains-3d` = 0: must be an integer >= 1".into());
            }
            let _ = scenes::GRAINS_3D.set(n);
        }
        if self.tiled_3d {
            let _ = scenes::TILED_3D.set(true);
        }
        Ok(Options {
            args: line,
            quick: self.quick,
            threads: self.threads.clone(),
            vs_lammps: self.vs_lammps,
            time_to_answer: self.time_to_answer,
            scaling: !self.no_scaling,
            write: !self.no_write,
            scenes: self
                .scenes
                .iter()
                .map(|s| Scene::parse(s))
                .collect::<Result<_, _>>()?,
            laws: self.laws,
            repeats: self.repeats,
        })
    }
}

/// Runs `bench-one` in a child process and reads its JSON line.
pub fn measure(scene: Scene, threads: usize, quick: bool) -> Result<Measurement, String> {
    measure_named(scene.key(), threads, quick)
}

pub(crate) fn measure_named(
    scene: &str,
    threads: usize,
    quick: bool,
) -> Result<Measurement, String> {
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

/// `cargo xtask bench`.
pub fn bench(args: &BenchArgs, line: String) -> Result<(), String> {
    let o = args.options(line)?;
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
        // Each chosen scene's LAMMPS counterparts: (a) against `gran/hooke`;
        // (c) against `gran/hertz/history` and, under Hertz–Mindlin, against
        // `pair granular`.
        for pair in lammps::Counterpart::ALL {
            if o.scenes.contains(&pair.scene()) {
                report.push_str(&lammps::compare(pair, o.quick, o.repeats)?);
            }
        }
    }
    if o.time_to_answer {
        report.push_str(&crate::answer::compare(o.quick, o.repeats)?);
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
        if o.time_to_answer {
            key.push_str(" + time to answer");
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

/// `bench-one`: one scene in this process, its measurement as a JSON line.
pub fn bench_one(args: &[String]) -> Result<(), String> {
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
        laws::run(law, threads, quick, false)?
    } else if let Some(law) = name.strip_prefix("law-from-rest:") {
        laws::run(law, threads, quick, true)?
    } else {
        Scene::parse(name)?.run(threads, quick)?
    };
    m.peak_rss = peak_rss();
    m.start_rss = start_rss;
    println!("{}", serde_json::to_string(&m).map_err(|e| e.to_string())?);
    Ok(())
}
