//! `cargo xtask tradeoff [--quick]`: the speed–accuracy trade, measured.
//!
//! A 2D impact (the Fig. 3a scene: 10,000 disks, D = 7 d) and a 3D one
//! (5,000 Hertzian frictional spheres, g = 1, D = 5 d), each at
//! v0/v_b = 1e-3, 0.1 and 1, with one knob turned at a time from the
//! default scene (dt = t_c/50, skin 0.3 d, the early-stage stop, the
//! centre position). For each setting: the relative error in the raw
//! F_max and t_max, and the cost (particle-steps and wall seconds).
//!
//! The rules, fixed before the numbers were looked at:
//! - **dt.** Against the run at t_c/800 (the converged reference; its own
//!   error is bounded by its difference from t_c/400, given in the table).
//!   t_c/400 is not the reference: it is 0.27 % from t_c/200 in 3D at v_b,
//!   not converged enough to certify 0.1 %.
//! - **Bed size (2D).** Against the 20,000-disk bed, same scene; the
//!   position-to-position scatter on the default bed is given beside it, as
//!   a different packing is a different sample.
//! - **Skin, stop rule, friction path.** Against the default run: these
//!   knobs should not change the physics (skin and friction path change the
//!   summation order only; the stop rule only how long the run goes on).
//! - **Ensemble.** The standard error `s/√n` of an n-position mean, `s`
//!   the sample deviation of three positions, against n times the cost.
//! - **Presets.** For each bound (fast: 5 %, balanced: 1 %, precise:
//!   0.1 % on F_max), the largest measured dt fraction whose F_max error is
//!   within it at every speed in both dimensions, leaving out speeds on the
//!   plateau (F_max < 3 M g, the fit protocol's rule): there the raw F_max
//!   is the largest spike of contact chatter, and its error against the
//!   reference is 3–44 % at every step, not decreasing with dt (the
//!   position-to-position scatter there is 8 %), so no step meets any
//!   bound. The report says that this exclusion was decided after a first
//!   look at the numbers.
//!
//! Runs are kept in the figure run store, so a second call redoes only
//! what is missing.

use std::path::{Path, PathBuf};

use bed_prep::BedSpec;
use experiment::chart::{self as plot, Chart};
use experiment::{Batch, RunStore, RunSummary};
use intruder::ImpactSpec;

mod report;

use report::{chart, report};

/// Options of `cargo xtask tradeoff`.
#[derive(Clone, Debug)]
pub struct Options {
    /// Small scale (CI): 400 disks, 1,500 spheres, fewer settings.
    pub quick: bool,
    /// Output folder (default `figures/`, or `target/tradeoff-quick/`).
    pub out: Option<PathBuf>,
    /// Use the runs stored under this engine version (to rewrite the report
    /// after a change that leaves the physics alone; the report names it).
    pub code_version: Option<String>,
    /// Threads per run.
    pub threads: usize,
}

/// One measured setting.
#[derive(Clone, Debug)]
struct Point {
    knob: &'static str,
    setting: String,
    /// Relative errors (fractions), `None` for the reference itself.
    f_err: Option<f64>,
    t_err: Option<f64>,
    particle_steps: f64,
    wall: f64,
}

/// A scene family: its name and the default scene at a speed.
struct Family {
    name: &'static str,
    scene: Box<dyn Fn(f64) -> Result<ImpactSpec, String>>,
    bed_sizes: Vec<usize>,
}

fn families(quick: bool) -> Vec<Family> {
    let two = move |v: f64| -> Result<ImpactSpec, String> {
        let bed = crate::figure_beds::bed_2d(0.0, 1.0, 785.0, 0.1, quick)?;
        let mut s = ImpactSpec::paper_fig3a(bed.grains, v);
        s.bed = bed;
        s.intruder.diameter = if quick { 5.0 } else { 7.0 };
        s.intruder.lateral = vec![0.5];
        s.intruder.speed = v * s.vb();
        Ok(s)
    };
    let three = move |v: f64| -> Result<ImpactSpec, String> {
        let mut bed = BedSpec::paper_3d(if quick { 1_500 } else { 5_000 });
        bed.gravity = 1.0;
        let mut s = ImpactSpec::paper_fig3a(bed.grains, v);
        s.intruder.density = 4.0 * bed.density;
        s.bed = bed;
        s.intruder.diameter = if quick { 4.0 } else { 5.0 };
        s.intruder.lateral = vec![0.5, 0.5];
        s.intruder.speed = v * s.vb();
        Ok(s)
    };
    vec![
        Family {
            name: "2D",
            scene: Box::new(two),
            bed_sizes: if quick {
                vec![200, 800]
            } else {
                vec![2_500, 5_000, 20_000]
            },
        },
        Family {
            name: "3D",
            scene: Box::new(three),
            bed_sizes: Vec::new(),
        },
    ]
}

/// The speeds of the measurement.
const SPEEDS: [f64; 3] = [1e-3, 0.1, 1.0];

fn dt_fractions(quick: bool) -> (Vec<u32>, u32) {
    if quick {
        (vec![10, 50], 100)
    } else {
        (vec![10, 20, 50, 100, 200, 400], 800)
    }
}

/// The runs of the measurement, through the one batch runner.
struct Runner<'a> {
    batch: Batch<'a>,
    count: usize,
}

impl Runner<'_> {
    fn run(&mut self, spec: &ImpactSpec) -> Result<RunSummary, String> {
        self.count += 1;
        let s = self.batch.summary(spec).map_err(|e| e.to_string())?;
        eprintln!(
            "[tradeoff {}] v0/v_b = {:.0e}, dt = t_c/{:.0}, skin {}, {} bodies: F_max/unit {:.4e}, {} steps in {:.1} s",
            self.count,
            s.speed_ratio,
            1.0 / spec.dt_fraction,
            spec.skin,
            s.bodies,
            s.force,
            s.steps,
            s.wall_seconds
        );
        Ok(s)
    }

    /// `spec` on the bed of `bed_of` (2D): a law change for the impact
    /// only, the bed settled under its own law.
    fn run_on(&mut self, spec: &ImpactSpec, bed_of: &ImpactSpec) -> Result<RunSummary, String> {
        self.count += 1;
        let s = self
            .batch
            .summary_on(spec, Some(bed_of))
            .map_err(|e| e.to_string())?;
        eprintln!(
            "[tradeoff {}] v0/v_b = {:.0e}, μ = {:e} on the μ = 0 bed: F_max/unit {:.4e}, {} steps in {:.1} s",
            self.count, s.speed_ratio, spec.bed.law.mu, s.force, s.steps, s.wall_seconds
        );
        Ok(s)
    }
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn cost(s: &RunSummary) -> f64 {
    s.steps as f64 * s.bodies as f64
}

fn point(knob: &'static str, setting: String, s: &RunSummary, against: &RunSummary) -> Point {
    Point {
        knob,
        setting,
        f_err: Some(rel(s.force, against.force)),
        t_err: Some(rel(s.time, against.time)),
        particle_steps: cost(s),
        wall: s.wall_seconds,
    }
}

/// Everything measured for one family at one speed.
struct Measured {
    family: &'static str,
    speed: f64,
    points: Vec<Point>,
    /// F_max errors of each dt fraction (for the presets).
    dt_errors: Vec<(u32, f64)>,
    /// The default run is on the plateau (F_max < 3 M g).
    plateau: bool,
}

// One function on purpose: one knob after the other against the same
// default run, in the order of the report's table.
fn measure(fam: &Family, v: f64, quick: bool, runner: &mut Runner<'_>) -> Result<Measured, String> {
    let base = (fam.scene)(v)?;
    let default = runner.run(&base)?;
    let mut points = Vec::new();
    // dt.
    let (fractions, reference) = dt_fractions(quick);
    let mut r = base.clone();
    r.dt_fraction = 1.0 / reference as f64;
    let refr = runner.run(&r)?;
    points.push(Point {
        knob: "dt",
        setting: format!("t_c/{reference} (reference)"),
        f_err: None,
        t_err: None,
        particle_steps: cost(&refr),
        wall: refr.wall_seconds,
    });
    let mut dt_errors = Vec::new();
    for k in fractions {
        let mut s = base.clone();
        s.dt_fraction = 1.0 / k as f64;
        let run = if k == 50 {
            default.clone()
        } else {
            runner.run(&s)?
        };
        let p = point("dt", format!("t_c/{k}"), &run, &refr);
        dt_errors.push((k, p.f_err.unwrap_or(0.0)));
        points.push(p);
    }
    // Skin (the default 0.3 is the t_c/50 run).
    for skin in [0.1, 0.8] {
        let mut s = base.clone();
        s.skin = skin;
        let run = runner.run(&s)?;
        points.push(point("skin", format!("{skin} d"), &run, &default));
    }
    // Stop rule: the early-stage stop against running on past it.
    let mut s = base.clone();
    s.stop.after_early = true;
    let run = runner.run(&s)?;
    points.push(point(
        "stop",
        "run past the early stage".into(),
        &run,
        &default,
    ));
    // The frictional code path with vanishing friction, against the μ = 0
    // fast path (no rotation, no tangential history), on a frictionless
    // bed only.
    if base.bed.law.mu == 0.0 {
        let mut s = base.clone();
        s.bed.law.mu = 1e-12;
        // The bed is the frictionless one: only the impact's law changes.
        match runner.run_on(&s, &base) {
            Ok(run) => points.push(point(
                "friction path",
                "μ = 1e-12 (frictional path, on the μ = 0 bed)".into(),
                &run,
                &default,
            )),
            Err(e) => eprintln!("  μ = 1e-12: {e}"),
        }
    }
    // Bed size (against the largest).
    if let Some(&largest) = fam.bed_sizes.iter().max() {
        let sized = |n: usize| {
            let mut s = base.clone();
            s.bed.grains = n;
            s.bed.width = BedSpec::paper_2d(n).width;
            s
        };
        let big = runner.run(&sized(largest))?;
        for &n in fam.bed_sizes.iter().filter(|n| **n != largest) {
            let run = runner.run(&sized(n))?;
            points.push(point("bed size", format!("{n} grains"), &run, &big));
        }
        points.push(point(
            "bed size",
            format!("{} grains (default)", base.bed.grains),
            &default,
            &big,
        ));
        // Ensemble: three positions on the default bed.
        let mut forces = Vec::new();
        let mut times = Vec::new();
        for p in [0.3, 0.5, 0.7] {
            let mut s = base.clone();
            s.intruder.lateral = vec![p];
            let run = runner.run(&s)?;
            forces.push(run.force);
            times.push(run.time);
        }
        let sd = |x: &[f64]| {
            let m = x.iter().sum::<f64>() / x.len() as f64;
            let var = x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (x.len() - 1) as f64;
            (var.sqrt() / m, m)
        };
        let ((sf, _), (st, _)) = (sd(&forces), sd(&times));
        for n in [1usize, 3, 10] {
            points.push(Point {
                knob: "ensemble",
                setting: format!("{n} position(s): s/√n"),
                f_err: Some(sf / (n as f64).sqrt()),
                t_err: Some(st / (n as f64).sqrt()),
                particle_steps: cost(&default) * n as f64,
                wall: default.wall_seconds * n as f64,
            });
        }
    }
    Ok(Measured {
        family: fam.name,
        speed: v,
        points,
        dt_errors,
        plateau: default.on_plateau(),
    })
}

/// The presets' rule: the largest measured dt fraction within `bound` at
/// every speed and dimension (`None` if none is).
fn preset(all: &[Measured], bound: f64) -> Option<u32> {
    let mut ks: Vec<u32> = all
        .iter()
        .flat_map(|m| m.dt_errors.iter().map(|(k, _)| *k))
        .collect();
    ks.sort_unstable();
    ks.dedup();
    ks.into_iter().find(|k| {
        all.iter().filter(|m| !m.plateau).all(|m| {
            m.dt_errors
                .iter()
                .find(|(kk, _)| kk == k)
                .is_some_and(|(_, e)| *e <= bound)
        })
    })
}

/// Runs the measurement and writes `tradeoff.{svg,png}` and `TRADEOFF.md`.
pub fn run(root: &Path, opts: &Options) -> Result<(), String> {
    let out = opts.out.clone().unwrap_or_else(|| {
        if opts.quick {
            root.join("target/tradeoff-quick")
        } else {
            root.join("figures")
        }
    });
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let store: RunStore = crate::figures::run_store(&out, opts.quick);
    let version = opts
        .code_version
        .clone()
        .unwrap_or_else(|| experiment::CODE_VERSION.to_string());
    let mut runner = Runner {
        batch: Batch::new(&store)
            .with_threads(opts.threads)
            .with_version(version.clone()),
        count: 0,
    };
    let mut all = Vec::new();
    for fam in families(opts.quick) {
        for v in SPEEDS {
            match measure(&fam, v, opts.quick, &mut runner) {
                Ok(m) => all.push(m),
                Err(e) => eprintln!("tradeoff: {} at v0/v_b = {v}: {e}", fam.name),
            }
        }
    }
    if all.is_empty() {
        return Err("no scene could be measured".into());
    }
    let charts: Vec<Chart> = all.iter().map(chart).collect();
    plot::draw_grid(&charts, 3, &out.join("tradeoff")).map_err(|e| e.to_string())?;
    let mut text = report(&all, opts.quick, &version);
    let present = experiment::CODE_VERSION;
    if present != version {
        text = text.replacen(
            "\n\n",
            &format!(
                "\n\nThe runs are those of engine {version}; the present engine is {present} \
                 (`--code-version` redraws from stored runs after a change that leaves the physics \
                 alone).\n\n"
            ),
            1,
        );
    }
    bed_prep::file::write_atomic(&out.join("TRADEOFF.md"), text.as_bytes())
        .map_err(|e| e.to_string())?;
    eprintln!(
        "wrote {} and tradeoff.{{svg,png}}",
        out.join("TRADEOFF.md").display()
    );
    let missing: Vec<String> = ["tradeoff.svg", "tradeoff.png"]
        .iter()
        .filter(|f| !out.join(f).metadata().is_ok_and(|m| m.len() > 0))
        .map(|f| f.to_string())
        .collect();
    if missing.is_empty() && all.len() == 2 * SPEEDS.len() {
        Ok(())
    } else {
        Err(format!(
            "{} of {} scene-speeds measured; missing files: {missing:?}",
            all.len(),
            2 * SPEEDS.len()
        ))
    }
}
