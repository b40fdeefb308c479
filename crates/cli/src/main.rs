//! `granimpact`: beds, impacts, studies and fits from the command line.
//! Clap and printing over the `experiment` crate.

/// `println!` that ends the program quietly on a closed pipe
/// ([`output::say`]).
macro_rules! say {
    ($($t:tt)*) => {
        $crate::output::say(format_args!($($t)*))
    };
}

mod beds;
mod carry;
mod output;
mod plot;
mod study;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use bed_prep::{Bed, BedCache, BedSpec};
use clap::{Parser, Subcommand};
use dem_core::{Dim2, Dim3, Parallelism, Space};
use intruder::ImpactSpec;

/// Fast DEM for high-speed intruder impact into granular beds.
#[derive(Parser)]
#[command(name = "granimpact", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Threads per run (default: all cores). Results do not depend on it.
    #[arg(long, global = true)]
    threads: Option<usize>,
}

#[derive(Subcommand)]
enum Command {
    /// Make (or read from the cache) the bed of a scene and print its metrics.
    Bed {
        /// Scene file (TOML); default: the embedded default scene.
        #[arg(long)]
        scene: Option<PathBuf>,
        /// Read the bed from this LAMMPS data file instead (the scene gives
        /// the law, gravity, density and sides), check it and print its
        /// metrics.
        #[arg(long)]
        from: Option<PathBuf>,
        /// Also write the bed as a LAMMPS data file here.
        #[arg(long)]
        lammps: Option<PathBuf>,
    },
    /// Run one impact and print F_max and t_max.
    Impact {
        /// Scene file (TOML); default: the paper's Fig. 3a scene at v0/v_b = 0.1.
        #[arg(long)]
        scene: Option<PathBuf>,
        /// Override the impact speed as v0/v_b.
        #[arg(long, allow_negative_numbers = true)]
        speed_ratio: Option<f64>,
        /// Output folder for the time series (CSV) and summary (JSON).
        #[arg(long, default_value = "granimpact-out")]
        out: PathBuf,
        /// Write VTK snapshots (velocity, force, per-grain stress) at these
        /// times since launch, comma separated, into the output folder.
        #[arg(long, value_delimiter = ',')]
        snapshots: Vec<f64>,
        /// Accuracy preset: the time step, measured in figures/TRADEOFF.md at
        /// v0/v_b = 0.1 and 1: fast (t_c/20, F_max within 5 %), balanced
        /// (t_c/100, 1 %), precise (t_c/400, 0.14 %); at 0.1 ≤ v0/v_b ≤ 1
        /// also the active region at ε = 1e-2 (figures/ACTIVE.md). On the
        /// plateau (F_max < 3 M g) a preset promises nothing: one run's raw
        /// peak moves by up to 39 % with the step alone; average over
        /// positions. The default step is t_c/50, every grain integrated.
        #[arg(long)]
        accuracy: Option<intruder::accuracy::Accuracy>,
        /// Active region: freeze every grain until a moving neighbour's
        /// force has changed by more than this fraction of the bed's mean
        /// contact force, in (0, 1] (saving and error in figures/ACTIVE.md).
        #[arg(long)]
        active_region: Option<f64>,
    },
    /// Run a study file: its runs (resumable), the results table, the fits
    /// with 95 % intervals, the figures (SVG and PNG) and a Markdown report.
    Study {
        /// Study file (TOML; see `studies/` for the paper's).
        spec: PathBuf,
        #[command(flatten)]
        batch: study::BatchArgs,
        /// Run the study's `[quick]` variant (small beds, few speeds).
        #[arg(long)]
        quick: bool,
    },
    /// Run a study file's runs and write only the results table
    /// (`<out>/results.csv`), without fits, figures or report.
    Sweep {
        /// Study (sweep) file (TOML).
        spec: PathBuf,
        #[command(flatten)]
        batch: study::BatchArgs,
    },
    /// Fit the scaling laws to a results table written by `study` or `sweep`.
    Fit {
        /// Results table (CSV).
        table: PathBuf,
        /// Also write the fit as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
    },
    /// Draw an output folder's charts: `F(t)` of an `impact` folder, or
    /// `F_max`, `t_max` and the running exponents of a `study`/`sweep`
    /// folder, as SVG and PNG beside its files.
    Plot {
        /// The folder.
        dir: PathBuf,
    },
    /// Carry a run store's runs of an earlier code version over to this
    /// build's, if re-runs of a sample (the cheapest run of each series
    /// whose bed is cached, and the smallest bed of each dimension made
    /// from nothing) match the stored runs bit for bit; otherwise nothing
    /// is carried and the first difference is named.
    Carry {
        /// The earlier code version (a folder name under the store).
        #[arg(long)]
        from: String,
        /// The run store.
        #[arg(long, default_value = "granimpact-study/runs")]
        store: PathBuf,
        /// Re-runs at a time (threads are shared among them).
        #[arg(long, default_value_t = 1)]
        jobs: usize,
        /// Print the sample and run nothing.
        #[arg(long)]
        plan: bool,
    },
    /// Scene files.
    Scene {
        /// Print the full default scene as TOML.
        #[arg(long)]
        print_default: bool,
    },
}

/// Comments after the law's choice fields of a printed scene, naming the
/// alternatives and the fields each takes (TOML comments: the file still
/// reads back to the same scene).
fn annotate_law_choices(toml: &str) -> String {
    const NOTES: [(&str, &str); 4] = [
        (
            "speed = ",
            "# speed: v0 in scene units (the default is 0.1 v_b); or give `speed_ratio = v0/v_b` instead",
        ),
        (
            "damping = ",
            "# damping: \"viscous\" (gamma_n, rate) | \"hertz-viscous\" (gamma_n; alpha = 1.5, LAMMPS \
             gran/hertz/history) | \"restitution\" (restitution = e, the same e at every speed)",
        ),
        (
            "tangential = ",
            "# tangential (used when mu > 0 or with rolling): \"linear\" (stiffness_ratio, gamma_t) | \
             \"mindlin\" (poisson, tangential_damping, convention = \"ours\" | \"lammps\"; 3D, \
             alpha = 1.5)",
        ),
        (
            "gamma_t = ",
            "# rolling resistance, off unless given: [bed.law.rolling] with stiffness, damping, mu \
             (LAMMPS rolling sds)",
        ),
    ];
    let mut out = String::with_capacity(toml.len() + 512);
    for line in toml.lines() {
        out.push_str(line);
        out.push('\n');
        for (key, note) in NOTES {
            if line.starts_with(key) {
                out.push_str(note);
                out.push('\n');
            }
        }
    }
    out
}

fn read_scene(path: Option<&Path>) -> Result<ImpactSpec, String> {
    experiment::input::read_scene(path).map_err(|e| e.to_string())
}

fn parallelism(threads: Option<usize>) -> Result<Parallelism, String> {
    match threads {
        None => Ok(Parallelism::default()),
        Some(0) => Err("invalid `--threads` = 0: must be >= 1".into()),
        Some(n) => Ok(Parallelism::Threads(n)),
    }
}

fn bed_for<S: Space>(scene: &ImpactSpec, par: Parallelism) -> Result<Bed<S>, bed_prep::BedError> {
    let spec = &scene.bed;
    let cache = experiment::bed_cache();
    let start = Instant::now();
    beds::announce(scene);
    let settling = beds::Settling::new(scene);
    let (bed, origin) =
        cache.get_or_load::<S>(spec, scene.max_overlap, par, |p| settling.report(p))?;
    if let Some(line) = beds::ready(origin, &bed.metrics, start.elapsed().as_secs_f64()) {
        eprintln!("{line}");
    }
    Ok(bed)
}

fn main() -> ExitCode {
    // Freed lists go back to the system: a resident set near the live heap.
    experiment::allocator::return_large_blocks();
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            // Every error at once, one line each.
            for line in msg.lines() {
                eprintln!("granimpact: {line}");
            }
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<(), String> {
    let par = parallelism(cli.threads)?;
    match cli.command {
        Command::Scene { print_default } => {
            if !print_default {
                return Err("nothing to do: use `granimpact scene --print-default`".into());
            }
            let text =
                toml::to_string(&experiment::input::default_scene()).map_err(|e| e.to_string())?;
            say!("{}", annotate_law_choices(&text).trim_end());
            Ok(())
        }
        Command::Bed {
            scene,
            from,
            lammps,
        } => bed(scene, from, lammps, par),
        Command::Impact {
            scene,
            speed_ratio,
            out,
            snapshots,
            accuracy,
            active_region,
        } => impact(
            scene,
            speed_ratio,
            &out,
            snapshots,
            (accuracy, active_region),
            par,
        ),
        Command::Study { spec, batch, quick } => study::study(&spec, &batch, quick, par),
        Command::Sweep { spec, batch } => study::sweep(&spec, &batch, par),
        Command::Carry {
            from,
            store,
            jobs,
            plan,
        } => carry::carry(&store, &from, jobs, par.threads(), plan),
        Command::Fit { table, json } => study::fit(&table, json.as_deref()),
        Command::Plot { dir } => {
            for p in plot::plot(&dir)? {
                say!("wrote {}", p.display());
            }
            Ok(())
        }
    }
}

/// `granimpact bed`.
fn bed(
    scene: Option<PathBuf>,
    from: Option<PathBuf>,
    lammps: Option<PathBuf>,
    par: Parallelism,
) -> Result<(), String> {
    let mut spec = read_scene(scene.as_deref())?;
    if let Some(file) = from {
        spec.bed = BedSpec {
            grains: 0,
            width: 0.0,
            depth: 0.0,
            sizes: Default::default(),
            placement: Default::default(),
            file: Some(file.display().to_string()),
            ..spec.bed
        };
    }
    let report = |m: &bed_prep::BedMetrics, n: usize| {
        say!(
            "{n} grains; packing fraction {:.4}; coordination {:.3}; rattlers {:.3}",
            m.packing_fraction,
            m.coordination,
            m.rattler_fraction
        );
        say!(
            "surface {:.3} ± {:.3}; residual kinetic energy {:.2e} m g d; max speed {:.2e} sqrt(g d); force residual {:.2e}; max overlap {:.2e} d; prestress {:.3e}",
            m.surface_height,
            m.roughness,
            m.kinetic_per_grain,
            m.max_speed,
            m.force_residual,
            m.max_overlap,
            m.prestress
        );
    };
    if spec.bed.dimension == 2 {
        let bed = bed_for::<Dim2>(&spec, par).map_err(|e| e.to_string())?;
        report(&bed.metrics, bed.particles.len());
        if let Some(path) = lammps {
            output::write_lammps(&bed, &path)?;
        }
    } else {
        let bed = bed_for::<Dim3>(&spec, par).map_err(|e| e.to_string())?;
        report(&bed.metrics, bed.particles.len());
        if let Some(path) = lammps {
            output::write_lammps(&bed, &path)?;
        }
    }
    if spec.bed.file.is_none() {
        say!(
            "cached at {}",
            BedCache::default_location().path(&spec.bed).display()
        );
    }
    Ok(())
}

/// `granimpact impact`.
fn impact(
    scene: Option<PathBuf>,
    speed_ratio: Option<f64>,
    out: &Path,
    snapshots: Vec<f64>,
    (accuracy, active_region): (Option<intruder::accuracy::Accuracy>, Option<f64>),
    par: Parallelism,
) -> Result<(), String> {
    let (mut spec, file_preset) =
        experiment::input::read_scene_and_preset(scene.as_deref()).map_err(|e| e.to_string())?;
    if let Some(r) = speed_ratio {
        if !(r.is_finite() && r > 0.0) {
            return Err(format!(
                "invalid `--speed-ratio` = {r}: must be finite and > 0"
            ));
        }
        spec.intruder.speed = r * spec.vb();
    }
    // After the speed: a preset's active region depends on it.
    if let Some(a) = accuracy {
        a.apply(&mut spec);
    } else if let Some(a) = file_preset {
        a.follow_speed(&mut spec);
    }
    if active_region.is_some() {
        spec.active_region = active_region;
    }
    for w in intruder::envelope::check(&spec) {
        eprintln!("granimpact: warning: {w}");
    }
    let mut times = snapshots;
    if let Some(bad) = times.iter().find(|t| !(t.is_finite() && **t >= 0.0)) {
        return Err(format!(
            "invalid `--snapshots` time {bad}: must be finite and >= 0"
        ));
    }
    times.sort_by(f64::total_cmp);
    let snaps = (!times.is_empty()).then_some(intruder::Snapshots {
        times: &times,
        dir: out,
    });
    beds::prepare(&spec, par)?;
    let cache = experiment::bed_cache();
    match experiment::run_scene_with(&spec, &cache, par, snaps, |_| {}) {
        Ok(rec) => {
            output::print_summary(&rec);
            if let Some(a) = accuracy.or(file_preset) {
                output::preset_on_the_plateau(&rec, a);
            }
            let mut written = output::write_impact(&rec, out)?;
            written.extend(output::snapshots_written(&rec, &times, out));
            for p in &written {
                output::say(format_args!("wrote {}", p.display()));
            }
            output::say(format_args!("plot it: granimpact plot {}", out.display()));
            Ok(())
        }
        // Keep what was recorded, marked incomplete, then fail.
        Err(intruder::ImpactError::Unstable {
            diagnostic,
            partial,
        }) => {
            output::write_impact(&partial, out)?;
            Err(format!(
                "run unstable: {diagnostic}; the {} steps before it are in {}, marked incomplete; remedy: a smaller `dt_fraction` (now {}) or `--accuracy balanced` or `precise`",
                partial.samples.len(),
                out.display(),
                spec.dt_fraction
            ))
        }
        Err(e) => Err(e.to_string()),
    }
}
