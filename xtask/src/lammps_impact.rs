//! `cargo xtask lammps-impact`: one bed impacted in both codes under one
//! law, run by run (needs LAMMPS's `lmp`; skipped with a message without it).
//!
//! The scene is Fig. 4c/d's Hertz–Mindlin series (`studies/fig4cd.toml`:
//! the 20,000-sphere bed, D = 10 d, restitution 0.5, μ = 0.5, ν = 0.3,
//! tangential dashpot 0.5 of the normal one; `--quick` takes its 1,500-sphere
//! variant), at each of its lateral positions and each `--speeds` v0/v_b.
//! LAMMPS runs `pair_style granular` with the row of `contact_laws::lammps`
//! for that law (`hertz … damping tsuji tangential mindlin …`), the floor as
//! `fix wall/gran granular` with the same model, on one core; we run the
//! same bed, the same dt and as many steps as our run's early stage lasts.
//!
//! - **Same start.** Both codes start from the bed's positions and
//!   velocities with no tangential springs: a LAMMPS data file carries no
//!   contact history, so ours is cleared too (the settled bed's springs would
//!   otherwise hold forces LAMMPS's bed lacks).
//! - **Same extraction.** `F_max` is the largest upward grain force on the
//!   intruder over the run, `t_max` its time after the first step with a
//!   grain force, both from each code's per-step record.
//! - **Both conventions.** Ours runs twice: under our default convention
//!   and under `convention = "lammps"` (`contact_laws::Convention`: LAMMPS's
//!   spin lever, Coulomb cap and sliding rule); the second is the
//!   number-for-number comparison.

use std::fmt::Write as _;
use std::path::Path;

use bed_prep::{Bed, BedCache};
use contact_laws::{Convention, Dim3, lammps::lammps_pair};
use dem_core::Parallelism;
use experiment::study::{Scale, Study};
use intruder::{ImpactSpec, run_impact};

use crate::lammps::{LammpsRun, input_head, lmp_found, write_impact_data};

/// Options of `cargo xtask lammps-impact`.
#[derive(Clone, Debug)]
pub struct Options {
    /// The study's 1,500-sphere variant.
    pub quick: bool,
    /// v0/v_b of the runs.
    pub speeds: Vec<f64>,
    /// Threads of our runs (results do not depend on it).
    pub threads: usize,
    /// Replaces the law's μ in the impact (both codes; the bed is the
    /// same): a diagnostic, e.g. 0 to take friction out of the comparison.
    pub mu: Option<f64>,
    /// Replaces the scene's time step as a fraction of the contact time
    /// (both codes run our dt): a diagnostic of discretisation differences.
    pub dt_fraction: Option<f64>,
}

/// Largest value of `force` and its time after the first sample above
/// `threshold`, at `dt` per sample.
fn peak(force: &[f64], threshold: f64, dt: f64) -> Option<(f64, f64)> {
    let first = force.iter().position(|&f| f > threshold)?;
    let (k, &f) = force.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1))?;
    Some((f, (k as f64 - first as f64) * dt))
}

/// The scene: the Hertz–Mindlin series of Fig. 4c/d, one scene per lateral
/// position.
fn scenes(root: &Path, quick: bool) -> Result<Vec<ImpactSpec>, String> {
    let scale = if quick { Scale::Quick } else { Scale::Full };
    let study = Study::read(&root.join("studies/fig4cd.toml"), scale).map_err(|e| e.to_string())?;
    let series = study
        .series
        .iter()
        .find(|s| s.label.contains("Hertz–Mindlin"))
        .ok_or("studies/fig4cd.toml has no Hertz–Mindlin series")?;
    let mut out: Vec<ImpactSpec> = Vec::new();
    for s in &series.scenes {
        if !out.iter().any(|t| t.intruder.lateral == s.intruder.lateral) {
            out.push(s.clone());
        }
    }
    Ok(out)
}

/// Writes `dir/bed.data` and `dir/in.impact`: `spec` on `bed` for `steps`
/// steps of `dt` under `pair granular` with the row of
/// `contact_laws::lammps` for `spec`'s law (the floor as `fix wall/gran
/// granular` with the same model), the intruder's `f_z` recorded each step
/// to `force.txt`. `what` heads the input.
pub(crate) fn write_input(
    what: &str,
    spec: &ImpactSpec,
    bed: &Bed<Dim3>,
    dt: f64,
    steps: usize,
    dir: &Path,
) -> Result<(), String> {
    let pair = lammps_pair(&spec.bed.law, 3).map_err(|e| e.to_string())?;
    let model = pair
        .pair_coeff
        .strip_prefix("pair_coeff * * ")
        .ok_or("unexpected pair_coeff line")?;
    let atom_id = write_impact_data(spec, bed, dir)?;
    let input = format!(
        "{head}{style}
{coeff}
neigh_modify delay 0 every 1 check yes
fix integrate all nve/sphere
fix weight all gravity {g} vector 0 0 -1
fix floor all wall/gran granular {model} zplane 0.0 NULL
timestep {dt}
variable fz equal fz[{atom_id}]
fix record all print 1 \"${{fz}}\" file force.txt screen no
thermo 1000
run {steps}
",
        head = input_head(what, spec.skin, 3),
        style = pair.pair_style,
        coeff = pair.pair_coeff,
        g = spec.bed.gravity,
    );
    std::fs::write(dir.join("in.impact"), &input).map_err(|e| e.to_string())
}

/// LAMMPS's run of `spec` on `bed` for `steps` steps of `dt`: the per-step
/// grain force on the intruder (`f_z + M g`) and the run's `Loop time` (s).
fn lammps_run(
    spec: &ImpactSpec,
    bed: &Bed<Dim3>,
    dt: f64,
    steps: usize,
    dir: &Path,
) -> Result<(Vec<f64>, f64), String> {
    write_input(
        "impact, written by `cargo xtask lammps-impact`",
        spec,
        bed,
        dt,
        steps,
        dir,
    )?;
    let run = LammpsRun::run(dir, spec.intruder_mass() * spec.bed.gravity, dt)?;
    Ok((run.forces, run.loop_seconds))
}

fn percent(ours: f64, theirs: f64) -> String {
    format!("{:+.2} %", 100.0 * (ours / theirs - 1.0))
}

/// Runs every scene in both codes and prints the comparison (Markdown).
pub fn run(root: &Path, o: &Options) -> Result<(), String> {
    if !lmp_found() {
        println!(
            "lammps-impact: skipped: LAMMPS's `lmp` is not on the PATH (Debian: apt-get install lammps)"
        );
        return Ok(());
    }
    let scenes = scenes(root, o.quick)?;
    let par = Parallelism::Threads(o.threads);
    let cache = BedCache::default_location();
    let (mut bed, _) = cache
        .get_or_make::<Dim3>(&scenes[0].bed, par, |_| {})
        .map_err(|e| e.to_string())?;
    bed.history = Default::default();
    let dir = std::env::temp_dir().join(format!("granimpact-lammps-impact-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let mut law = scenes[0].bed.law;
    law.mu = o.mu.unwrap_or(law.mu);
    let pair = lammps_pair(&law, 3).map_err(|e| e.to_string())?;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Impacts side by side with LAMMPS\n\n{} spheres, D = {} d; LAMMPS `{}` with `{}`; both codes from the same positions and velocities with no tangential springs, the same dt and steps (input in `{}`). Δ = ours/LAMMPS − 1.\n",
        bed.particles.len(),
        scenes[0].intruder.diameter,
        pair.pair_style,
        pair.pair_coeff,
        dir.display(),
    );
    let _ = writeln!(
        out,
        "| v0/v_b | lateral | steps | F_max LAMMPS | ΔF_max (ours) | ΔF_max (convention = lammps) | t_max LAMMPS | Δt_max (ours) | Δt_max (convention = lammps) | LAMMPS loop / our run (s) |\n|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    print!("{out}");
    let mut speed = Vec::new();
    for &ratio in &o.speeds {
        for scene in &scenes {
            let mut spec = scene.clone();
            spec.intruder.speed = ratio * spec.vb();
            if let Some(mu) = o.mu {
                spec.bed.law.mu = mu;
            }
            if let Some(f) = o.dt_fraction {
                spec.dt_fraction = f;
            }
            let ours = run_impact(&spec, &bed, par).map_err(|e| e.to_string())?;
            let mut lammps_form = spec.clone();
            lammps_form.bed.law.convention = Some(Convention::Lammps);
            let ours_l = run_impact(&lammps_form, &bed, par).map_err(|e| e.to_string())?;
            let (theirs, lammps_seconds) =
                lammps_run(&spec, &bed, ours.dt, ours.samples.len(), &dir)?;
            speed.push(lammps_seconds / ours.wall_seconds);
            let threshold = 1e-12 * ours.weight;
            let series = |r: &intruder::ImpactRecord| -> Vec<f64> {
                r.samples.iter().map(|s| s.force).collect()
            };
            let none = || "no grain force recorded".to_string();
            let (fa, ta) = peak(&series(&ours), threshold, ours.dt).ok_or_else(none)?;
            let (fb, tb) = peak(&series(&ours_l), threshold, ours.dt).ok_or_else(none)?;
            let (fl, tl) = peak(&theirs, threshold, ours.dt).ok_or_else(none)?;
            let row = format!(
                "| {ratio} | {:?} | {} | {fl:.5e} | {} | {} | {tl:.4e} | {} | {} | {lammps_seconds:.2} / {:.2} |",
                spec.intruder.lateral,
                ours.samples.len(),
                percent(fa, fl),
                percent(fb, fl),
                percent(ta, tl),
                percent(tb, tl),
                ours.wall_seconds,
            );
            println!("{row}");
        }
    }
    speed.sort_by(f64::total_cmp);
    if let Some(m) = speed.get(speed.len() / 2) {
        let listed: Vec<String> = speed.iter().map(|r| format!("{r:.2}")).collect();
        println!(
            "\nHertz–Mindlin speed ratio (LAMMPS `{}` loop time / our run, {} thread(s) against 1 core): {m:.2}× (median of the rows, sorted: {}; goal ≥ 2.5× per core). Our time is the run alone (the bed loaded before), LAMMPS's its `Loop time` (setup excluded); each pair ran ours first, then LAMMPS's.",
            pair.pair_style,
            o.threads,
            listed.join(", ")
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::peak;

    #[test]
    fn peak_is_timed_from_the_first_contact() {
        let f = [0.0, 0.0, 1.0, 3.0, 2.0];
        assert_eq!(peak(&f, 1e-12, 0.5), Some((3.0, 0.5)));
        assert_eq!(peak(&[0.0, 0.0], 1e-12, 0.5), None);
    }
}
