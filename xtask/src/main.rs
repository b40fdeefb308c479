//! Project tasks: clap over the figures, the measurements and the
//! benchmarks (`cargo xtask --help`, `cargo xtask <task> --help`).
//!
//! - `figures`: every figure of the paper and ours from `studies/*.toml`,
//!   and `figures/REPORT.md` ([`figures`]);
//! - `tradeoff`: the speed–accuracy trade ([`tradeoff`]);
//! - `active`: the active region's saving and error ([`active`]);
//! - `beds`: every figure bed with its cost and metrics ([`beds`]);
//! - `bench`: the standard benchmark scenes ([`mod@bench`]);
//! - `lammps-laws`: the LAMMPS law table checked in LAMMPS ([`lammps_laws`]);
//! - `lammps-impact`: one bed impacted in both codes ([`lammps_impact`]).

mod active;
mod answer;
mod beds;
mod bench;
mod figure_beds;
mod figures;
mod lammps;
mod lammps_2d;
mod lammps_impact;
mod lammps_laws;
mod laws;
mod scenes;
mod tradeoff;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub use bench::Measurement;

/// Project tasks.
#[derive(Parser)]
#[command(name = "cargo xtask", about)]
struct Cli {
    #[command(subcommand)]
    task: Task,
}

#[derive(Subcommand)]
enum Task {
    /// Every figure and `figures/REPORT.md`, from the study files in
    /// `studies/` (finished runs are kept and reused).
    Figures {
        /// Each study's `[quick]` variant (small beds; what CI runs).
        #[arg(long)]
        quick: bool,
        /// Only these figure ids (their studies run whole), e.g. `fig3a,fig3b`.
        #[arg(long, value_delimiter = ',')]
        only: Option<Vec<String>>,
        /// Output folder (default `figures/`, or `target/figures-quick/`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Threads per run (≥ 1).
        #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u64).range(1..))]
        threads: u64,
        /// Redraw from the runs stored under this code version.
        #[arg(long)]
        code_version: Option<String>,
        /// Run nothing: report and draw what the store holds, naming the
        /// runs not made yet.
        #[arg(long)]
        stored_only: bool,
    },
    /// The speed–accuracy trade: `figures/TRADEOFF.md` and `tradeoff.png`.
    Tradeoff {
        /// 400 disks, 1,500 spheres, fewer settings (CI).
        #[arg(long)]
        quick: bool,
        /// Output folder (default `figures/`, or `target/tradeoff-quick/`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Threads per run (≥ 1).
        #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u64).range(1..))]
        threads: u64,
        /// Use the runs stored under this code version.
        #[arg(long)]
        code_version: Option<String>,
    },
    /// The active region against the full runs: `figures/ACTIVE.md`.
    Active {
        /// Small beds (CI).
        #[arg(long)]
        quick: bool,
        /// Only these scenes: `2d10k`, `3d20k`, `3d100k`.
        #[arg(long, value_delimiter = ',')]
        only: Option<Vec<String>>,
        /// Speeds v0/v_b, e.g. `0.1,1`.
        #[arg(long, value_delimiter = ',')]
        speeds: Option<Vec<f64>>,
        /// Output folder.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Threads per run (≥ 1).
        #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u64).range(1..))]
        threads: u64,
    },
    /// Every figure bed, made (or read from the cache) with its cost and
    /// metrics, into `BENCHMARKS.md`.
    Beds {
        /// A few hundred grains each (nothing written).
        #[arg(long)]
        quick: bool,
        /// Only these beds, e.g. `2d:mu=0:alpha=1,3d20k:direct`.
        #[arg(long, value_delimiter = ',')]
        only: Option<Vec<String>>,
        /// Impacts on derived beds (frictionless-prepared, tiled) against
        /// directly settled ones instead.
        #[arg(long)]
        compare_derived: bool,
        /// Do not rewrite BENCHMARKS.md.
        #[arg(long)]
        no_write: bool,
    },
    /// The standard benchmark scenes (ns per particle-step, memory).
    Bench(bench::BenchArgs),
    /// Each row of `contact_laws::lammps` run in LAMMPS itself (needs `lmp`).
    LammpsLaws,
    /// Fig. 4c/d's Hertz–Mindlin impacts in LAMMPS and in ours, run by run:
    /// ΔF_max and Δt_max under both conventions (needs `lmp`; skipped
    /// without it).
    LammpsImpact {
        /// The 1,500-sphere bed (D = 4 d) instead of 20,000 (D = 10 d).
        #[arg(long)]
        quick: bool,
        /// Speeds v0/v_b.
        #[arg(long, value_delimiter = ',', default_values_t = [0.1, 0.3, 1.0])]
        speeds: Vec<f64>,
        /// Threads of our runs (≥ 1).
        #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u64).range(1..))]
        threads: u64,
        /// Replace the law's μ in both codes (a diagnostic: 0 takes friction
        /// out of the comparison).
        #[arg(long)]
        mu: Option<f64>,
        /// Replace the scene's dt as a fraction of the contact time (a
        /// diagnostic; both codes run our dt).
        #[arg(long)]
        dt_fraction: Option<f64>,
    },
    /// One benchmark scene in this process (used by `bench`).
    #[command(hide = true)]
    BenchOne {
        /// The scene and its arguments.
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<String>,
    },
    /// One bed in this process (used by `beds`).
    #[command(hide = true)]
    BedsOne {
        /// The bed's name.
        name: String,
        /// Quick scale.
        #[arg(long)]
        quick: bool,
    },
}

/// The workspace root: xtask's manifest folder's parent.
fn root() -> Result<&'static Path, String> {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .ok_or_else(|| "no workspace root".to_string())
}

fn main() -> ExitCode {
    // Freed lists go back to the system: a resident set near the live heap.
    experiment::allocator::return_large_blocks();
    let line = std::env::args().skip(1).collect::<Vec<_>>().join(" ");
    let cli = Cli::parse();
    let result = match cli.task {
        Task::Figures {
            quick,
            only,
            out,
            threads,
            code_version,
            stored_only,
        } => root().and_then(|r| {
            figures::run(
                r,
                &figures::Options {
                    quick,
                    only,
                    out,
                    threads: threads as usize,
                    code_version,
                    stored_only,
                },
            )
        }),
        Task::Tradeoff {
            quick,
            out,
            threads,
            code_version,
        } => root().and_then(|r| {
            tradeoff::run(
                r,
                &tradeoff::Options {
                    quick,
                    out,
                    code_version,
                    threads: threads as usize,
                },
            )
        }),
        Task::Active {
            quick,
            only,
            speeds,
            out,
            threads,
        } => root().and_then(|r| {
            active::run(
                r,
                &active::Options {
                    quick,
                    only,
                    speeds,
                    out,
                    threads: threads as usize,
                },
            )
        }),
        Task::Beds {
            quick,
            only,
            compare_derived,
            no_write,
        } => beds::command(quick, only, compare_derived, !no_write && !quick, &line),
        Task::Bench(args) => {
            bench::bench(&args, line.trim_start_matches("bench").trim().to_string())
        }
        Task::LammpsLaws => lammps_laws::check().map(|r| println!("{r}")),
        Task::LammpsImpact {
            quick,
            speeds,
            threads,
            mu,
            dt_fraction,
        } => root().and_then(|r| {
            lammps_impact::run(
                r,
                &lammps_impact::Options {
                    quick,
                    speeds,
                    threads: threads as usize,
                    mu,
                    dt_fraction,
                },
            )
        }),
        Task::BenchOne { args } => bench::bench_one(&args),
        Task::BedsOne { name, quick } => beds::make_one(&name, quick).and_then(|r| {
            println!("{}", serde_json::to_string(&r).map_err(|e| e.to_string())?);
            Ok(())
        }),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    /// The README's library example is the example file that the tests
    /// compile, character for character.
    #[test]
    fn the_readme_example_is_the_compiled_example() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
        let from = readme.find("```rust\n").expect("a Rust block") + "```rust\n".len();
        let to = from + readme[from..].find("```").unwrap();
        let example =
            std::fs::read_to_string(root.join("crates/dem-core/examples/readme.rs")).unwrap();
        assert_eq!(&readme[from..to], example);
    }
}
