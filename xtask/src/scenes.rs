//! The standard benchmark scenes.

use bed_prep::{BedCache, BedError, BedSpec, Progress, settle};
use contact_laws::{Dim2, Dim3, LawSpec, Space};
use dem_core::Parallelism;
use intruder::{ImpactSpec, run_impact_owned};

use crate::Measurement;

/// A standard scene.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Scene {
    /// (a) 2D Fig. 3a impact, Hookean, μ = 0.
    Impact2d,
    /// (b) the same with μ = 0.5, α = 1.5.
    Impact2dFrictional,
    /// (c) 3D Hertz impact, μ = 0.5, D = 10 d.
    Impact3d,
    /// (d) settling of the 3D bed.
    Settle3d,
}

impl Scene {
    pub const ALL: [Scene; 4] = [
        Scene::Impact2d,
        Scene::Impact2dFrictional,
        Scene::Impact3d,
        Scene::Settle3d,
    ];

    pub fn key(self) -> &'static str {
        match self {
            Scene::Impact2d => "a",
            Scene::Impact2dFrictional => "b",
            Scene::Impact3d => "c",
            Scene::Settle3d => "d",
        }
    }

    pub fn parse(s: &str) -> Result<Scene, String> {
        Scene::ALL
            .into_iter()
            .find(|x| x.key() == s)
            .ok_or_else(|| format!("unknown scene {s:?}: must be one of a, b, c, d"))
    }

    pub fn title(self, quick: bool) -> String {
        let (n2, n3) = sizes(quick);
        match self {
            Scene::Impact2d => format!("(a) 2D {n2}-disk impact, Hookean, μ = 0, v0/v_b = 0.1"),
            Scene::Impact2dFrictional => {
                format!("(b) 2D {n2}-disk impact, α = 1.5, μ = 0.5, v0/v_b = 0.1")
            }
            Scene::Impact3d => {
                format!("(c) 3D {n3}-sphere Hertz impact, μ = 0.5, D = 10 d, v0/v_b = 0.1")
            }
            Scene::Settle3d => format!("(d) 3D {n3}-sphere bed settling (first steps)"),
        }
    }

    /// Steps each run times.
    pub fn steps(self, quick: bool) -> u64 {
        match (self, quick) {
            (Scene::Impact2d | Scene::Impact2dFrictional, false) => 20_000,
            (Scene::Impact3d, false) => 2_000,
            (Scene::Settle3d, false) => 4_000,
            (Scene::Settle3d, true) => 2_000,
            (_, true) => 300,
        }
    }

    pub fn run(self, threads: usize, quick: bool) -> Result<Measurement, String> {
        let par = Parallelism::Threads(threads);
        let steps = self.steps(quick);
        match self {
            Scene::Settle3d => {
                let (_, n3) = sizes(quick);
                let mut spec = BedSpec::paper_3d(n3);
                spec.protocol.max_steps = steps;
                let mut last: Option<Progress> = None;
                let start = std::time::Instant::now();
                let made = settle::<Dim3>(&spec, par, |p| last = Some(*p));
                let wall = start.elapsed().as_secs_f64();
                match made {
                    Err(BedError::NotSettled(_)) | Ok(_) => {}
                    Err(e) => return Err(e.to_string()),
                }
                let p = last.ok_or("the settling protocol reported no progress")?;
                // The timers cover the steps up to the last report; scale
                // the wall time to the same steps.
                let e = p.engine;
                Ok(Measurement::new(
                    self.title(quick),
                    threads,
                    n3,
                    wall * e.steps as f64 / steps.max(1) as f64,
                    &e,
                    0.0,
                ))
            }
            _ => {
                let spec = impact_scene(self, quick);
                if spec.bed.dimension == 2 {
                    impact::<Dim2>(self, &spec, par, quick)
                } else {
                    impact::<Dim3>(self, &spec, par, quick)
                }
            }
        }
    }
}

/// Bed sizes: (2D, 3D).
fn sizes(quick: bool) -> (usize, usize) {
    let (n2, n3) = if quick {
        (500, 2500)
    } else {
        (10_000, 100_000)
    };
    (n2, GRAINS_3D.get().copied().unwrap_or(n3))
}

/// `--grains-3d N`: another size for the 3D scenes (c) and (d).
pub static GRAINS_3D: std::sync::OnceLock<usize> = std::sync::OnceLock::new();

/// `--tiled-3d`: the 3D scenes' bed tiled 2 × 2 from a bed a quarter the
/// size (`protocol.tile`, the paper-scale bed the figures use; cached in
/// minutes where the direct 100,000-sphere bed takes half an hour).
pub static TILED_3D: std::sync::OnceLock<bool> = std::sync::OnceLock::new();

pub fn tiled_3d() -> bool {
    TILED_3D.get().copied().unwrap_or(false)
}

/// The impact scene of (a), (b) or (c), capped at the scene's steps.
pub fn impact_scene(scene: Scene, quick: bool) -> ImpactSpec {
    let (n2, n3) = sizes(quick);
    let mut spec = ImpactSpec::paper_fig3a(n2, 0.1);
    match scene {
        Scene::Impact2dFrictional => {
            let m = <Dim2 as Space>::ball_measure(1.0);
            spec.bed.law =
                LawSpec::from_restitution::<Dim2>(785.0, 1.5, 0.5, 0.5, 1.0, 0.5 * m, 1.0)
                    .expect("valid constants");
        }
        Scene::Impact3d => {
            spec.bed = BedSpec::paper_3d(n3);
            if tiled_3d() && !quick && n3.is_multiple_of(4) {
                spec.bed.protocol.tile = 2;
            }
            if quick {
                // Wide enough for the D = 10 intruder (and its neighbour
                // reach) across the periodic sides; ~8 d deep.
                spec.bed.width = 24.0;
                spec.bed.depth = 24.0;
            }
            spec.intruder.diameter = 10.0;
            spec.intruder.density = 4.0;
            spec.intruder.lateral = vec![0.5, 0.5];
        }
        _ => {}
    }
    spec.intruder.speed = 0.1 * spec.vb();
    spec.stop.max_steps = Some(scene.steps(quick));
    spec
}

fn impact<S: Space>(
    scene: Scene,
    spec: &ImpactSpec,
    par: Parallelism,
    quick: bool,
) -> Result<Measurement, String> {
    let cache = BedCache::default_location();
    if scene == Scene::Impact2dFrictional {
        // Scene (a)'s settled bed under the (b) law: a frictional 2D bed of
        // 10,000 disks did not reach the static criterion within 10 minutes
        // (frictional grains here have no rolling resistance), and (b)
        // times the step, not the physics. The
        // grains start slightly out of balance (α = 1.5 forces at Hookean
        // overlaps) and compact a little during the run.
        let a = impact_scene(Scene::Impact2d, quick);
        let (mut bed, _) = cache
            .get_or_make::<S>(&a.bed, par, |_| {})
            .map_err(|e| e.to_string())?;
        bed.spec = spec.bed.clone();
        return time_impact(scene, spec, bed, par, quick);
    }
    if !cache.path(&spec.bed).exists() {
        eprintln!(
            "bench: settling the bed of scene {} first (cached in {})",
            scene.key(),
            cache.path(&spec.bed).display()
        );
    }
    let (bed, _) = cache
        .get_or_make::<S>(&spec.bed, par, |_| {})
        .map_err(|e| e.to_string())?;
    time_impact(scene, spec, bed, par, quick)
}

pub fn time_impact<S: Space>(
    scene: Scene,
    spec: &ImpactSpec,
    bed: bed_prep::Bed<S>,
    par: Parallelism,
    quick: bool,
) -> Result<Measurement, String> {
    // The bed by value: the run takes its grains instead of a copy (peak
    // memory is one bed, not two).
    let start = std::time::Instant::now();
    let rec = run_impact_owned(spec, bed, par).map_err(|e| e.to_string())?;
    let wall = start.elapsed().as_secs_f64();
    let e = rec.engine;
    let threads = match par {
        Parallelism::Threads(n) => n,
        _ => 1,
    };
    let mut m = Measurement::new(scene.title(quick), threads, rec.bodies, wall, &e, rec.dt);
    m.f_max_raw = rec.peak.map(|p| p.f_max_raw);
    m.t_max_raw = rec.peak.map(|p| p.t_max_raw);
    if matches!(scene, Scene::Impact2d | Scene::Impact3d) {
        m.force_series = rec.samples.iter().map(|s| s.force).collect();
    }
    Ok(m)
}

/// Bodies in the O(N) scaling scenes (3D cubic lattices).
pub const SCALING_SIZES: [usize; 4] = [1_000, 10_000, 100_000, 1_000_000];

/// Steps each scaling run times.
pub fn scaling_steps(n: usize) -> u64 {
    if n >= 1_000_000 { 100 } else { 300 }
}

/// Cost per particle-step against size: a 3D cubic lattice of about `n`
/// unit spheres (twice as wide as deep, periodic sides, floor, gravity), at
/// spacing 0.998 d so every face neighbour touches (6 contacts per grain,
/// close to a settled bed's 5.4), under the scene-(c) Hertz law (μ = 0.5).
/// A lattice, not a settled bed: a million-grain bed cannot be settled on
/// this machine, and the cost per contact is what is being compared.
pub fn run_lattice(n: usize, threads: usize) -> Result<Measurement, String> {
    run_lattice_as(n, threads, false)
}

/// [`run_lattice`], with the law inside a uniform two-kind
/// [`contact_laws::PairTable`] when `table` (what impacts run: it measures
/// the cost of the kind lookup).
pub fn run_lattice_as(n: usize, threads: usize, table: bool) -> Result<Measurement, String> {
    use contact_laws::{Contact, CundallStrack, Hertzian, PairTable, Viscous};
    let law = BedSpec::paper_3d(1000).law;
    let contact = Contact::new(
        Hertzian {
            modulus: law.modulus,
        },
        Viscous {
            gamma_n: law.gamma_n,
        },
        CundallStrack {
            mu: law.mu,
            stiffness_ratio: law.stiffness_ratio,
            gamma_t: law.gamma_t,
        },
    );
    if table {
        lattice_with(
            n,
            threads,
            PairTable::<_, 2>::uniform(contact),
            &law,
            "kind table",
        )
    } else {
        lattice_with(n, threads, contact, &law, "plain")
    }
}

fn lattice_with<L: contact_laws::ContactLaw<Dim3>>(
    n: usize,
    threads: usize,
    contact: L,
    law: &LawSpec,
    how: &str,
) -> Result<Measurement, String> {
    use dem_core::{Config, Domain, Particles, Simulation};
    // per_row² × rows ≈ n with rows ≈ per_row / 2.
    let per_row = ((2 * n) as f64).cbrt().round() as usize;
    let rows = (n as f64 / (per_row * per_row) as f64).round().max(1.0) as usize;
    let spacing = 0.998;
    let mut p = Particles::<Dim3>::new();
    let mass = <Dim3 as Space>::ball_measure(1.0);
    let mut seed = 7u64;
    let mut jitter = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        1e-4 * ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
    };
    for c in 0..rows {
        for b in 0..per_row {
            for a in 0..per_row {
                let x = contact_laws::Vec3::new(
                    (a as f64 + 0.5) * spacing + jitter(),
                    (b as f64 + 0.5) * spacing + jitter(),
                    0.5 * spacing + c as f64 * spacing + jitter(),
                );
                p.push(x, contact_laws::Vec3::zeros(), 0.5, mass)
                    .map_err(|e| e.to_string())?;
            }
        }
    }
    let bodies = p.len();
    let width = per_row as f64 * spacing;
    let domain = Domain::container(
        contact_laws::Vec3::zeros(),
        contact_laws::Vec3::new(width, width, rows as f64 * spacing + 10.0),
        true,
    )
    .map_err(|e| e.to_string())?;
    let t_c = law.contact_time::<Dim3>(1.0, mass, 1.0);
    let dt = t_c / 50.0;
    let cfg = Config::<Dim3>::new(dt)
        .with_gravity(contact_laws::Vec3::new(0.0, 0.0, -1.0))
        .with_skin(0.1)
        .with_parallelism(Parallelism::Threads(threads));
    let steps = scaling_steps(n);
    let start = std::time::Instant::now();
    let mut sim = Simulation::new(p, contact, domain, cfg).map_err(|e| e.to_string())?;
    sim.run(steps, |_| std::ops::ControlFlow::Continue(()))
        .map_err(|e| e.to_string())?;
    let wall = start.elapsed().as_secs_f64();
    let e = sim.stats();
    Ok(Measurement::new(
        format!("3D cubic lattice, {bodies} spheres, Hertz μ = 0.5 ({how})"),
        threads,
        bodies,
        wall,
        &e,
        dt,
    ))
}
