//! Scene (a) side by side with LAMMPS (`cargo xtask bench --scenes a
//! --vs-lammps`): the 2D Fig. 3a impact, frictionless Hookean with the
//! viscous dashpot, against `pair_style gran/hooke`.
//!
//! The law needs no calibration: LAMMPS's `gran/hooke` normal force is
//! `k_n δ − m_eff γ_n v_n`, ours is `K δ − γ_n m_eff v_n` in 2D (the spring
//! per unit length of the disks, [`contact_laws::Hookean`], is the same for
//! every pair), so `k_n = K` and LAMMPS's `γ_n` is ours; `k_t = γ_t = μ = 0`.
//! The floor is `fix wall/gran hooke` with the same numbers (`m_eff = m_i`
//! in both codes). LAMMPS runs the disks as spheres held in the plane
//! (`dimension 2`, `fix enforce2d`); the data file's density column gives
//! them our masses per area (`bed_prep::lammps`).

use std::path::Path;

use bed_prep::BedCache;
use contact_laws::Dim2;
use dem_core::Parallelism;

use crate::lammps::{LammpsRun, input_head, write_impact_data};
use crate::scenes::{Scene, impact_scene};

/// The LAMMPS input for scene (a): the bed and intruder of `bed.data`, the
/// law of the module's doc, `steps` steps of `dt`, the intruder's `f_y`
/// recorded each step to `force.txt`.
fn input(spec: &intruder::ImpactSpec, atom_id: u64, dt: f64, steps: u64) -> String {
    let law = spec.bed.law;
    let args = format!("{} 0.0 {} 0.0 0.0 0", law.modulus, law.gamma_n);
    format!(
        "{head}pair_style gran/hooke {args}
pair_coeff * *
neigh_modify delay 0 every 1 check yes
fix integrate all nve/sphere
fix plane all enforce2d
fix weight all gravity {g} vector 0 -1 0
fix floor all wall/gran hooke {args} yplane 0.0 NULL
timestep {dt}
variable fy equal fy[{atom_id}]
fix record all print 1 \"${{fy}}\" file force.txt screen no
thermo 1000
run {steps}
",
        head = input_head(
            "scene (a), written by `cargo xtask bench --vs-lammps`",
            spec.skin,
            2
        ),
        g = spec.bed.gravity,
    )
}

/// One pair for scene (a): our run at 1 thread, then LAMMPS's on the same
/// bed with our dt and steps; with the notes on the law for the report.
pub(crate) fn run_pair(
    quick: bool,
    dir: &Path,
) -> Result<(LammpsRun, crate::Measurement, String), String> {
    let spec = impact_scene(Scene::Impact2d, quick);
    if spec.bed.law.mu != 0.0 || spec.bed.law.alpha != 1.0 {
        return Err("scene (a) must be frictionless Hookean for `gran/hooke`".into());
    }
    let cache = BedCache::default_location();
    let (bed, _) = cache
        .get_or_make::<Dim2>(&spec.bed, Parallelism::default(), |_| {})
        .map_err(|e| e.to_string())?;
    let ours = crate::bench::measure(Scene::Impact2d, 1, quick)?;
    let (dt, steps) = (ours.dt, ours.steps);
    let atom_id = write_impact_data(&spec, &bed, dir)?;
    std::fs::write(dir.join("in.impact"), input(&spec, atom_id, dt, steps))
        .map_err(|e| e.to_string())?;
    let run = LammpsRun::run(dir, spec.intruder_mass() * spec.bed.gravity, dt)?;
    let notes = format!(
        "- LAMMPS `pair_style gran/hooke {} 0 {} 0 0 0` and the floor as `fix wall/gran hooke` with the same numbers (k_n = K, γ_n ours, no friction: the law is the same, not calibrated), `dimension 2` with `fix enforce2d`, the same dt = {dt:.4e} and {steps} steps; input written to `{}`.\n",
        spec.bed.law.modulus,
        spec.bed.law.gamma_n,
        dir.join("in.impact").display()
    );
    Ok((run, ours, notes))
}
