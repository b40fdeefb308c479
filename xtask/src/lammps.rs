//! Scene (c) side by side with LAMMPS (`cargo xtask bench --vs-lammps`;
//! scene (a), the 2D one, is in [`crate::lammps_2d`]).
//!
//! The same bed (exported as a LAMMPS data file, the intruder as atom type
//! 2 at the same launch position and speed), the same time step and number
//! of steps, run by `lmp` on one core with `pair_style gran/hertz/history`
//! (LAMMPS's fastest style with Hertz normal forces, tangential history and
//! friction) and by us at 1 thread. The law is matched as follows.
//!
//! - Normal elastic force: LAMMPS's `sqrt(δ R_eff) k_n δ` with
//!   `R_eff = R_i R_j/(R_i + R_j) = d_ij/4` equals ours,
//!   `E* d_ij² (δ/d_ij)^{3/2}`, for `k_n = 2 E*` (walls: `R_eff = R_i` and our
//!   pair diameter `2 d_i`, again `k_n = 2 E*`).
//! - Tangential spring: ours is `κ` times the secant normal stiffness,
//!   `κ E* sqrt(d_ij δ) = 2 κ E* sqrt(R_eff δ)`, i.e. LAMMPS's
//!   `k_t sqrt(R_eff δ)` with `k_t = 2 κ E*`; the Coulomb cap is `μ` times
//!   the normal force in both.
//! - **Damping differs in form**: LAMMPS's Hertz styles scale the dashpot by
//!   `sqrt(δ R_eff)`, ours is a constant rate per effective mass. LAMMPS's
//!   `γ_n` is calibrated here so that two small grains at relative speed 1
//!   have the same restitution as ours (0.5); `γ_t = γ_n/2` in both. At other
//!   speeds the two restitutions differ (ours is speed-dependent in the
//!   other direction), which is the main physical difference between the
//!   two runs.
//! - Neighbours: the scene's skin (0.3 d by default) with `neighbor … multi` and
//!   `comm_modify mode multi`, as LAMMPS needs for a 10:1 size ratio.

use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

use bed_prep::BedCache;
use bed_prep::lammps::DataFile;
use contact_laws::{Dim3, Space};
use dem_core::Parallelism;
use intruder::launch_position;

use crate::scenes::{Scene, impact_scene};

/// Restitution of a head-on collision of two grains (diameter `d`, mass `m`)
/// at speed `v` under LAMMPS's Hertz law with damping `gamma` (RK4).
fn lammps_restitution(kn: f64, gamma: f64, d: f64, m: f64, v: f64) -> f64 {
    let (m_eff, r_eff) = (0.5 * m, 0.25 * d);
    let accel = |x: f64, u: f64| {
        let x = x.max(0.0);
        -(x * r_eff).sqrt() * (kn * x + m_eff * gamma * u) / m_eff
    };
    // Time scale of the contact, for the step.
    let delta_max = (1.25 * m_eff * v * v / (kn * r_eff.sqrt())).powf(0.4);
    let h = delta_max / v / 4000.0;
    let (mut x, mut u) = (0.0f64, v);
    for _ in 0..10_000_000 {
        let k1 = (u, accel(x, u));
        let k2 = (
            u + 0.5 * h * k1.1,
            accel(x + 0.5 * h * k1.0, u + 0.5 * h * k1.1),
        );
        let k3 = (
            u + 0.5 * h * k2.1,
            accel(x + 0.5 * h * k2.0, u + 0.5 * h * k2.1),
        );
        let k4 = (u + h * k3.1, accel(x + h * k3.0, u + h * k3.1));
        x += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        u += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        if x <= 0.0 {
            return -u / v;
        }
    }
    0.0
}

/// LAMMPS's `γ_n` giving restitution `e` at speed `v` (bisection).
fn calibrate_gamma(kn: f64, e: f64, d: f64, m: f64, v: f64) -> f64 {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    while lammps_restitution(kn, hi, d, m, v) > e {
        hi *= 2.0;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if lammps_restitution(kn, mid, d, m, v) > e {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Our restitution for the same pair (the closed comparison of the law).
fn our_restitution(law: &contact_laws::LawSpec, d: f64, m: f64, v: f64) -> f64 {
    let damping = contact_laws::Viscous {
        gamma_n: law.gamma_n,
    };
    contact_laws::binary_collision::<Dim3, _>(
        &contact_laws::Hertzian {
            modulus: law.modulus,
        },
        &damping,
        d,
        0.5 * m,
        v,
    )
    .restitution
}

pub(crate) struct LammpsRun {
    pub(crate) loop_seconds: f64,
    pub(crate) steps: u64,
    pub(crate) atoms: usize,
    pub(crate) f_max: f64,
    pub(crate) t_max: f64,
    /// Grain force on the intruder at every step.
    pub(crate) forces: Vec<f64>,
}

impl LammpsRun {
    /// Runs the input written in `dir` and reads back its loop time and the
    /// intruder's grain force `f + weight` at each step of `dt`.
    pub(crate) fn run(dir: &Path, weight: f64, dt: f64) -> Result<Self, String> {
        let log = run_lmp(dir)?;
        let (loop_seconds, steps, atoms) =
            parse_log(&log).ok_or("no \"Loop time\" line in the LAMMPS log")?;
        let forces = read_forces(dir)?;
        let (f_max, t_max) = peak(&forces, weight, dt);
        Ok(Self {
            loop_seconds,
            steps,
            atoms,
            f_max,
            t_max,
            forces: forces.iter().map(|f| f + weight).collect(),
        })
    }
}

/// How the two F(t) curves compare, each taken from its own first contact
/// (first step with F > 0), step by step: each code's force at the other's
/// peak time over its own peak (near 1 when a curve has a flat top or two
/// maxima of similar height, so that the peak times can differ much while
/// the curves do not), and the RMS difference over the common window
/// relative to the mean of the two peaks.
fn curve_comparison(ours: &[f64], theirs: &[f64], weight_scale: f64) -> Option<(f64, f64, f64)> {
    let from_contact = |f: &[f64]| -> Option<Vec<f64>> {
        let first = f.iter().position(|&x| x > 1e-12 * weight_scale)?;
        Some(f[first..].to_vec())
    };
    let (a, b) = (from_contact(ours)?, from_contact(theirs)?);
    let argmax = |f: &[f64]| {
        f.iter()
            .enumerate()
            .max_by(|x, y| x.1.total_cmp(y.1))
            .map(|(k, &v)| (k, v))
    };
    let ((ka, fa), (kb, fb)) = (argmax(&a)?, argmax(&b)?);
    let n = a.len().min(b.len());
    let at = |f: &[f64], k: usize| f.get(k).copied().unwrap_or(f64::NAN);
    let rms = (a[..n]
        .iter()
        .zip(&b[..n])
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        / n.max(1) as f64)
        .sqrt();
    Some((at(&a, kb) / fa, at(&b, ka) / fb, rms / (0.5 * (fa + fb))))
}

pub(crate) fn parse_log(log: &str) -> Option<(f64, u64, usize)> {
    // "Loop time of 12.3 on 1 procs for 2000 steps with 100001 atoms"
    let line = log.lines().rev().find(|l| l.starts_with("Loop time of"))?;
    let w: Vec<&str> = line.split_whitespace().collect();
    Some((
        w.get(3)?.parse().ok()?,
        w.get(8)?.parse().ok()?,
        w.get(11)?.parse().ok()?,
    ))
}

/// Raw peak of the grain force `F = f_z + M g` recorded each step, and its
/// time after the first step with `F > 0` (our raw extraction).
pub(crate) fn peak(forces: &[f64], weight: f64, dt: f64) -> (f64, f64) {
    let f: Vec<f64> = forces.iter().map(|x| x + weight).collect();
    let Some(first) = f.iter().position(|&x| x > 1e-12 * weight) else {
        return (0.0, 0.0);
    };
    let (k, &fmax) = f
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .expect("non-empty");
    (fmax, (k as f64 - first as f64) * dt)
}

/// LAMMPS's `gran/hertz/history` matched to the law of `spec`'s bed (the
/// rules in the module's doc): `k_n = 2E*`, `k_t = 2κE*`, and `γ_n`
/// calibrated so that two small grains meeting at speed 1 have our
/// restitution.
pub(crate) struct HertzHistory {
    kn: f64,
    kt: f64,
    gn: f64,
    gt: f64,
    mu: f64,
    /// Our restitution of two small grains at speed 1.
    e_ours: f64,
    /// Mass of a small grain.
    m_small: f64,
}

impl HertzHistory {
    pub(crate) fn of(spec: &intruder::ImpactSpec) -> Self {
        let law = spec.bed.law;
        let e_star = law.modulus;
        let kn = 2.0 * e_star;
        let kt = 2.0 * law.stiffness_ratio * e_star;
        let m_small = <Dim3 as Space>::ball_measure(1.0) * spec.bed.density;
        let e_ours = our_restitution(&law, 1.0, m_small, 1.0);
        let gn = calibrate_gamma(kn, e_ours, 1.0, m_small, 1.0);
        let gt = if law.gamma_n > 0.0 {
            gn * law.gamma_t / law.gamma_n
        } else {
            0.0
        };
        Self {
            kn,
            kt,
            gn,
            gt,
            mu: law.mu,
            e_ours,
            m_small,
        }
    }

    /// The pair style's arguments.
    fn args(&self) -> String {
        format!(
            "{} {} {} {} {} 1",
            self.kn, self.kt, self.gn, self.gt, self.mu
        )
    }

    /// Writes `dir/bed.data` (the bed and `spec`'s intruder) and
    /// `dir/in.impact` (the impact for `steps` steps of `dt`, the intruder's
    /// `f_z` recorded each step to `force.txt`); returns the intruder's atom
    /// id.
    pub(crate) fn write_impact(
        &self,
        what: &str,
        spec: &intruder::ImpactSpec,
        bed: &bed_prep::Bed<Dim3>,
        dir: &Path,
        dt: f64,
        steps: u64,
    ) -> Result<u64, String> {
        let atom_id = write_impact_data(spec, bed, dir)?;
        let args = self.args();
        let input = format!(
            "{head}pair_style gran/hertz/history {args}
pair_coeff * *
neigh_modify delay 0 every 1 check yes
fix integrate all nve/sphere
fix weight all gravity {g} vector 0 0 -1
fix floor all wall/gran hertz/history {args} zplane 0.0 NULL
timestep {dt}
variable fz equal fz[{atom_id}]
fix record all print 1 \"${{fz}}\" file force.txt screen no
thermo 500
run {steps}
",
            head = input_head(what, spec.skin, 3),
            g = spec.bed.gravity,
        );
        std::fs::write(dir.join("in.impact"), &input).map_err(|e| e.to_string())?;
        Ok(atom_id)
    }

    /// How the law was matched, as Markdown list items.
    fn notes(&self, dt: f64, steps: u64, dir: &Path) -> String {
        let mut notes = String::new();
        let (kn, gn, m) = (self.kn, self.gn, self.m_small);
        let _ = writeln!(
            notes,
            "- LAMMPS `pair_style gran/hertz/history {} {} {:.6} {:.6} {} 1` (k_n = 2E*, k_t = 2κE*, γ_n calibrated to our restitution {:.4} at v = 1 for two small grains; LAMMPS restitution there: {:.4}), the same dt = {dt:.4e} and {steps} steps; input written to `{}`.",
            self.kn,
            self.kt,
            self.gn,
            self.gt,
            self.mu,
            self.e_ours,
            lammps_restitution(kn, gn, 1.0, m, 1.0),
            dir.join("in.impact").display()
        );
        notes
    }

    /// Restitution at v = 0.1 and 10 in both codes, as a Markdown list item.
    fn restitution_note(&self, law: &contact_laws::LawSpec) -> String {
        let (kn, gn, m) = (self.kn, self.gn, self.m_small);
        format!(
            "- Restitution at v = 0.1 and 10 (two small grains): ours {:.3} / {:.3}, LAMMPS {:.3} / {:.3} — the dashpots differ in form (see `xtask/src/lammps.rs`).\n",
            our_restitution(law, 1.0, m, 0.1),
            our_restitution(law, 1.0, m, 10.0),
            lammps_restitution(kn, gn, 1.0, m, 0.1),
            lammps_restitution(kn, gn, 1.0, m, 10.0),
        )
    }
}

// One function on purpose: the LAMMPS input is written, run and read
// back in the order of the input file it builds.
fn run_lammps(quick: bool, dir: &Path) -> Result<(LammpsRun, crate::Measurement, String), String> {
    let spec = impact_scene(Scene::Impact3d, quick);
    let cache = BedCache::default_location();
    let (bed, _) = cache
        .get_or_make::<Dim3>(&spec.bed, Parallelism::default(), |_| {})
        .map_err(|e| e.to_string())?;
    let matched = HertzHistory::of(&spec);
    // The same dt as ours (scene (c) at 1 thread reports it).
    let ours = crate::bench::measure(Scene::Impact3d, 1, quick)?;
    let dt = ours.dt;
    let steps = ours.steps;
    matched.write_impact(
        "scene (c), written by `cargo xtask bench --vs-lammps`",
        &spec,
        &bed,
        dir,
        dt,
        steps,
    )?;
    let run = LammpsRun::run(dir, spec.intruder_mass() * spec.bed.gravity, dt)?;
    let mut notes = matched.notes(dt, steps, dir);
    notes.push_str(&matched.restitution_note(&spec.bed.law));
    Ok((run, ours, notes))
}

/// Writes `dir/bed.data`: the bed's grains and the intruder of `spec` (atom
/// type 2) at its launch position and speed, in the box LAMMPS runs it in
/// (the bed's periodic sides; z from −1 to a diameter above the top).
/// Returns the intruder's atom id.
pub(crate) fn write_impact_data<S: Space>(
    spec: &intruder::ImpactSpec,
    bed: &bed_prep::Bed<S>,
    dir: &Path,
) -> Result<u64, String> {
    let mut particles = bed.particles.clone();
    let x0 = launch_position(spec, bed);
    let v0 = spec.intruder.speed;
    let up = S::DIM - 1;
    let id = particles
        .push(
            x0,
            S::from_fn(|k| if k == up { -v0 } else { 0.0 }),
            0.5 * spec.intruder.diameter,
            spec.intruder_mass(),
        )
        .map_err(|e| e.to_string())?;
    let top = particles
        .positions()
        .iter()
        .map(|x| S::component(x, up))
        .fold(0.0, f64::max)
        + spec.intruder.diameter;
    let h = spec.bed.horizontal();
    // 2D: x across, y up, z the thin periodic axis LAMMPS needs.
    let bounds = if S::DIM == 2 {
        [[0.0, h[0]], [-1.0, top], [-0.5, 0.5]]
    } else {
        [[0.0, h[0]], [0.0, h[1]], [-1.0, top]]
    };
    let mut data = DataFile::from_particles(&particles, bounds);
    let atom_id = u64::from(id) + 1;
    for a in &mut data.atoms {
        if a.id == atom_id {
            a.kind = 2;
        }
    }
    std::fs::write(dir.join("bed.data"), data.to_text()).map_err(|e| e.to_string())?;
    Ok(atom_id)
}

/// The opening lines of an impact input in `dim` dimensions: a box with
/// periodic sides (2D: x across, y up, z the thin periodic axis LAMMPS
/// needs), the bed and intruder read from `bed.data`, neighbour lists for a
/// 10:1 size ratio with `skin`.
pub(crate) fn input_head(what: &str, skin: f64, dim: usize) -> String {
    let boundary = if dim == 2 { "p fm p" } else { "p p fm" };
    format!(
        "# granimpact {what}
units lj
atom_style sphere
dimension {dim}
boundary {boundary}
atom_modify map array
neighbor {skin} multi
comm_modify mode multi vel yes
read_data bed.data
"
    )
}

/// Runs `lmp -in in.impact` in `dir` on one core; returns its log.
pub(crate) fn run_lmp(dir: &Path) -> Result<String, String> {
    let out = Command::new("lmp")
        .args(["-in", "in.impact", "-log", "log.lammps", "-screen", "none"])
        .env("OMP_NUM_THREADS", "1")
        .current_dir(dir)
        .output()
        .map_err(|e| format!("running lmp: {e}"))?;
    let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default();
    if !out.status.success() {
        let tail: Vec<&str> = log.lines().rev().take(15).collect();
        return Err(format!(
            "lmp failed (input and log in {}): {}",
            dir.display(),
            tail.into_iter().rev().collect::<Vec<_>>().join("\n")
        ));
    }
    Ok(log)
}

/// The per-step `f_z` of the intruder that `fix print` wrote to
/// `dir/force.txt`.
pub(crate) fn read_forces(dir: &Path) -> Result<Vec<f64>, String> {
    Ok(std::fs::read_to_string(dir.join("force.txt"))
        .map_err(|e| e.to_string())?
        .lines()
        .filter(|l| !l.starts_with('#'))
        .filter_map(|l| l.trim().parse().ok())
        .collect())
}

/// Whether LAMMPS's `lmp` runs.
pub(crate) fn lmp_found() -> bool {
    Command::new("lmp")
        .arg("-h")
        .output()
        .is_ok_and(|o| o.status.success())
}

/// A scratch folder for `flag`'s LAMMPS runs, or why there cannot be one
/// (no `lmp` on the PATH).
pub(crate) fn scratch(flag: &str) -> Result<std::path::PathBuf, String> {
    if !lmp_found() {
        return Err(format!(
            "`--{flag}` needs LAMMPS's `lmp` on the PATH (Debian: apt-get install lammps)"
        ));
    }
    let dir = std::env::temp_dir().join(format!("granimpact-{flag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    Ok(dir)
}

/// A LAMMPS counterpart of a standard scene in `--vs-lammps`.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Counterpart {
    /// Scene (a) against `gran/hooke` ([`crate::lammps_2d`]).
    Hooke,
    /// Scene (c) against `gran/hertz/history`, the law matched as this
    /// module's doc says.
    HertzHistory,
    /// Scene (c)'s bed and impact under Hertz–Mindlin with the restitution
    /// dashpot (`bench --laws`'s `hertz-mindlin`: e = 0.5, ν = 0.3, μ = 0.5,
    /// x_γt = 0.5) against `pair granular … damping tsuji tangential
    /// mindlin`, the row of `contact_laws::lammps` for that law; both start
    /// with no tangential springs.
    Mindlin,
}

impl Counterpart {
    pub const ALL: [Counterpart; 3] = [
        Counterpart::Hooke,
        Counterpart::HertzHistory,
        Counterpart::Mindlin,
    ];

    /// The standard scene it runs.
    pub fn scene(self) -> Scene {
        match self {
            Counterpart::Hooke => Scene::Impact2d,
            _ => Scene::Impact3d,
        }
    }

    /// LAMMPS's style, the goal (per core) and the headline's name.
    fn style(self) -> (&'static str, f64, &'static str) {
        match self {
            Counterpart::Hooke => ("gran/hooke", 3.0, "2D speed ratio"),
            Counterpart::HertzHistory => ("gran/hertz/history", 2.0, "Speed ratio"),
            Counterpart::Mindlin => (
                "granular hertz … damping tsuji tangential mindlin",
                2.5,
                "Hertz–Mindlin speed ratio",
            ),
        }
    }

    /// The section's title.
    fn title(self) -> String {
        match self {
            Counterpart::Mindlin => {
                "Scene (c) under Hertz–Mindlin side by side with LAMMPS `pair granular`".into()
            }
            _ => format!("Scene ({}) side by side with LAMMPS", self.scene().key()),
        }
    }
}

/// Scene (c)'s bed and impact under Hertz–Mindlin, ours (one thread, in a
/// child) then LAMMPS's, the same dt and steps.
fn run_mindlin(quick: bool, dir: &Path) -> Result<(LammpsRun, crate::Measurement, String), String> {
    let mut spec = impact_scene(Scene::Impact3d, quick);
    let cache = BedCache::default_location();
    let (bed, _) = cache
        .get_or_make::<Dim3>(&spec.bed, Parallelism::default(), |_| {})
        .map_err(|e| e.to_string())?;
    spec.bed.law = crate::laws::law("hertz-mindlin", &spec.bed)?;
    let ours = crate::bench::measure_named("law-from-rest:hertz-mindlin", 1, quick)?;
    let (dt, steps) = (ours.dt, ours.steps);
    crate::lammps_impact::write_input(
        "scene (c) under Hertz–Mindlin, written by `cargo xtask bench --vs-lammps`",
        &spec,
        &bed,
        dt,
        steps as usize,
        dir,
    )?;
    let run = LammpsRun::run(dir, spec.intruder_mass() * spec.bed.gravity, dt)?;
    let pair = contact_laws::lammps::lammps_pair(&spec.bed.law, 3).map_err(|e| e.to_string())?;
    let notes = format!(
        "- Ours: scene (c)'s bed and impact under `{}` ({}); LAMMPS: `{}` with `{}` for pairs and the floor (`contact_laws::lammps`'s row for the law). Both start from the bed's positions and velocities with no tangential springs (a data file carries none); the same dt = {dt:.4e} and {steps} steps; input written to `{}`.\n",
        "hertz-mindlin",
        crate::laws::describe("hertz-mindlin"),
        pair.pair_style,
        pair.pair_coeff,
        dir.join("in.impact").display()
    );
    Ok((run, ours, notes))
}

/// The LAMMPS comparison `pair` as a Markdown section: alternating paired
/// repeats, the median pair's table and its speed ratio.
pub fn compare(pair: Counterpart, quick: bool, repeats: usize) -> Result<String, String> {
    let (style, goal, headline) = pair.style();
    let dir = scratch("vs-lammps")?;
    // Alternating paired repeats: each is our run, then LAMMPS's, on the
    // same bed; the ratio reported is the median of the per-pair ratios.
    let mut pairs = Vec::with_capacity(repeats.max(1));
    for _ in 0..repeats.max(1) {
        pairs.push(match pair {
            Counterpart::Hooke => crate::lammps_2d::run_pair(quick, &dir)?,
            Counterpart::HertzHistory => run_lammps(quick, &dir)?,
            Counterpart::Mindlin => run_mindlin(quick, &dir)?,
        });
    }
    let ns_of = |l: &LammpsRun, o: &crate::Measurement| {
        let ns_l = l.loop_seconds * 1e9 / (l.atoms as f64 * l.steps as f64);
        (ns_l, o.ns_per_particle_step(o.wall))
    };
    let ratios: Vec<f64> = pairs
        .iter()
        .map(|(l, o, _)| {
            let (ns_l, ns_o) = ns_of(l, o);
            ns_l / ns_o
        })
        .collect();
    let listed: Vec<String> = ratios.iter().map(|r| format!("{r:.2}")).collect();
    // The table shows the median pair.
    let mut by_ratio: Vec<usize> = (0..ratios.len()).collect();
    by_ratio.sort_by(|&a, &b| ratios[a].total_cmp(&ratios[b]));
    let (l, ours, mut s) = pairs.swap_remove(by_ratio[by_ratio.len() / 2]);
    let (ns_l, ns_o) = ns_of(&l, &ours);
    let (fo, to) = (
        ours.f_max_raw.unwrap_or(f64::NAN),
        ours.t_max_raw.unwrap_or(f64::NAN),
    );
    let _ = writeln!(
        s,
        "- {} alternating paired repeats (ours, then LAMMPS); per-pair speed ratios {}; the table is the median pair.",
        listed.len(),
        listed.join(", ")
    );
    let _ = writeln!(
        s,
        "\n| code | bodies | steps | ns / particle-step (1 core) | particle-steps / s | F_max (raw) | t_max (raw) |\n|---|---:|---:|---:|---:|---:|---:|"
    );
    let _ = writeln!(
        s,
        "| granimpact | {} | {} | {ns_o:.1} | {:.3e} | {fo:.4e} | {to:.4e} |",
        ours.bodies,
        ours.steps,
        1e9 / ns_o
    );
    let _ = writeln!(
        s,
        "| LAMMPS 29Sep2021 `{style}` | {} | {} | {ns_l:.1} | {:.3e} | {:.4e} | {:.4e} |",
        l.atoms,
        l.steps,
        1e9 / ns_l,
        l.f_max,
        l.t_max
    );
    let _ = writeln!(
        s,
        "\n**{headline} (LAMMPS time / ours): {:.2}×** (goal ≥ {goal}× per core). F_max differs by {:+.1} %, t_max by {:+.1} % (ours relative to LAMMPS). LAMMPS's time is its `Loop time` (setup excluded); ours is the whole run including setup ({:.2} s).",
        ns_l / ns_o,
        100.0 * (fo / l.f_max - 1.0),
        100.0 * (to / l.t_max - 1.0),
        ours.wall
    );
    if let Some((o_at_l, l_at_o, rms)) = curve_comparison(&ours.force_series, &l.forces, fo) {
        let _ = writeln!(
            s,
            "\nF(t) side by side, each from its own first contact: our force at LAMMPS's t_max is {:.3} of our F_max, LAMMPS's force at our t_max {:.3} of its F_max; RMS difference of the two curves over the run {:.3} of the mean peak.",
            o_at_l, l_at_o, rms
        );
    }
    Ok(format!("\n### {}\n\n{s}", pair.title()))
}

#[cfg(test)]
mod tests {
    use super::{Counterpart, curve_comparison};

    #[test]
    fn the_mindlin_counterpart_runs_scene_c_under_tsuji_and_mindlin() {
        assert_eq!(Counterpart::Mindlin.scene(), crate::scenes::Scene::Impact3d);
        let bed = bed_prep::BedSpec::paper_3d(1000);
        let law = crate::laws::law("hertz-mindlin", &bed).unwrap();
        let pair = contact_laws::lammps::lammps_pair(&law, 3).unwrap();
        assert_eq!(pair.pair_style, "pair_style granular");
        for part in ["hertz ", "damping tsuji", "tangential mindlin"] {
            assert!(pair.pair_coeff.contains(part), "{}", pair.pair_coeff);
        }
    }

    #[test]
    fn curve_comparison_of_equal_shifted_and_two_peaked_curves() {
        // The same pulse, starting at different steps: identical from first
        // contact on.
        let pulse: Vec<f64> = (0..50).map(|k| (k as f64 * 0.1).sin().max(0.0)).collect();
        let late: Vec<f64> = std::iter::repeat_n(0.0, 7).chain(pulse.clone()).collect();
        let (a, b, rms) = curve_comparison(&pulse, &late, 1.0).unwrap();
        assert_eq!((a, b, rms), (1.0, 1.0, 0.0));
        // Two maxima, the second 1 % higher in one curve and 1 % lower in
        // the other: far-apart peak times, yet each curve is within 1 % of
        // its own peak at the other's peak time.
        let two = |second: f64| -> Vec<f64> {
            (0..40)
                .map(|k| match k {
                    1..=9 => 1.0,
                    10 => 0.5,
                    11..=19 => second,
                    _ => 0.0,
                })
                .collect()
        };
        let (a, b, rms) = curve_comparison(&two(1.01), &two(0.99), 1.0).unwrap();
        // Ours peaks at the second maximum (1.01) and is 1.0 at theirs;
        // theirs peaks at the first (1.0) and is 0.99 at ours.
        assert!(
            (a - 1.0 / 1.01).abs() < 1e-12 && (b - 0.99).abs() < 1e-12,
            "{a} {b}"
        );
        assert!(rms < 0.02, "{rms}");
        // No contact at all: nothing to compare.
        assert!(curve_comparison(&[0.0; 5], &pulse, 1.0).is_none());
    }
}
