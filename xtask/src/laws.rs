//! `cargo xtask bench --laws`: the cost of each contact law on scene (c),
//! the 3D Hertz impact, beside the present one.
//!
//! Every law runs on the same bed (scene (c)'s, settled under the present
//! law) for the same number of steps from launch, each in a fresh process;
//! the laws alternate within each of `--repeats` rounds (paired repeats on
//! a noisy machine), and the table gives the median ns/particle-step and
//! its ratio to the present law's in the same round. The beds are static
//! under the Hertz normal force whatever the dashpot and the tangential
//! spring (frictional ones start with no tangential history and creep a
//! little), so the step's work is the same scene's.

use bed_prep::{BedCache, BedSpec};
use contact_laws::{DampingForm, Dim3, HertzViscous, Hertzian, LawSpec, RollingResistance, Space};
use dem_core::Parallelism;

use crate::Measurement;
use crate::scenes::{Scene, impact_scene};

/// The laws compared, by name.
pub const LAWS: [&str; 6] = [
    "present",
    "hertz-viscous",
    "restitution",
    "hertz-mindlin",
    "hertz-mindlin-rolling",
    "restitution-frictionless",
];

/// What each name means, for the report.
pub fn describe(name: &str) -> &'static str {
    match name {
        "present" => {
            "viscous (γ_n for e = 0.5 at v = 1), linear friction κ = 2/7, γ_t = γ_n/2 (the scene's law)"
        }
        "hertz-viscous" => {
            "LAMMPS-Hertz dashpot (γ_n for e = 0.5 at v = 1), linear friction, γ_t = γ_n/2 (gran/hertz/history)"
        }
        "restitution" => "restitution dashpot e = 0.5, linear friction κ = 2/7, γ_t = 0",
        "hertz-mindlin" => "restitution dashpot e = 0.5, Mindlin ν = 0.3, x_γt = 0.5",
        "hertz-mindlin-rolling" => {
            "as hertz-mindlin, with rolling resistance k_r = 0.1 E* d, γ_r = 0, μ_r = 0.1"
        }
        "restitution-frictionless" => "restitution dashpot e = 0.5, μ = 0 (no spin, no history)",
        _ => "?",
    }
}

/// The law `name` for scene (c)'s bed.
pub fn law(name: &str, bed: &BedSpec) -> Result<LawSpec, String> {
    let present = bed.law;
    let (e_star, mu) = (present.modulus, present.mu);
    let m_eff = 0.5 * <Dim3 as Space>::ball_measure(1.0);
    Ok(match name {
        "present" => present,
        "hertz-viscous" => {
            let g = HertzViscous::from_restitution::<Dim3, _>(
                &Hertzian { modulus: e_star },
                0.5,
                1.0,
                m_eff,
                1.0,
            )
            .map_err(|e| e.to_string())?
            .gamma_n;
            LawSpec {
                damping: DampingForm::HertzViscous,
                gamma_n: g,
                gamma_t: 0.5 * g,
                ..present
            }
        }
        "restitution" => LawSpec {
            mu,
            ..LawSpec::with_restitution(e_star, 1.5, 0.5)
        },
        "hertz-mindlin" => LawSpec {
            tangential_damping: Some(0.5),
            ..LawSpec::hertz_mindlin(e_star, 0.5, mu, 0.3)
        },
        "hertz-mindlin-rolling" => LawSpec {
            // A rolling spring as stiff as the tangential one at a typical
            // bed overlap (k_t ~ 8 G* sqrt(δ R) with δ ~ 1e-3 d: ~0.1 E* d),
            // slider μ_r = 0.1.
            rolling: Some(
                RollingResistance::new(0.1 * e_star, 0.0, 0.1).map_err(|e| e.to_string())?,
            ),
            ..law("hertz-mindlin", bed)?
        },
        "restitution-frictionless" => LawSpec::with_restitution(e_star, 1.5, 0.5),
        other => return Err(format!("unknown law {other:?}: one of {LAWS:?}")),
    })
}

/// Runs scene (c) under the law `name` (in the `bench-one` child). With
/// `from_rest` the bed starts with no tangential springs and the force
/// series is kept: the start and the record of a LAMMPS run from a data
/// file, which carries no contact history.
pub fn run(
    name: &str,
    threads: usize,
    quick: bool,
    from_rest: bool,
) -> Result<Measurement, String> {
    let mut spec = impact_scene(Scene::Impact3d, quick);
    let cache = BedCache::default_location();
    let par = Parallelism::Threads(threads);
    let (mut bed, _) = cache
        .get_or_make::<Dim3>(&spec.bed, par, |_| {})
        .map_err(|e| e.to_string())?;
    spec.bed.law = law(name, &spec.bed)?;
    if from_rest {
        bed.history = Default::default();
    }
    let mut m = crate::scenes::time_impact(Scene::Impact3d, &spec, bed, par, quick)?;
    if from_rest {
        m.scene = format!("(c) under `{name}`, no tangential springs at the start");
    } else {
        m.scene = format!("(c) under `{name}`");
        m.force_series.clear();
    }
    Ok(m)
}

/// The report: median ns/particle-step of each law over the rounds, and
/// the median over rounds of its ratio to the present law's.
pub fn report(rounds: &[Vec<Measurement>], threads: usize) -> String {
    use std::fmt::Write as _;
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        let n = v.len();
        if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        }
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| law | what | ns / particle-step (median) | pair pass ns / particle-step | ratio to present (median of rounds) | steps | largest F in the run |"
    );
    let _ = writeln!(s, "|---|---|---:|---:|---:|---:|---:|");
    for (k, name) in LAWS.iter().enumerate() {
        let ns: Vec<f64> = rounds
            .iter()
            .map(|r| r[k].ns_per_particle_step(r[k].wall))
            .collect();
        let pair: Vec<f64> = rounds
            .iter()
            .map(|r| r[k].ns_per_particle_step(r[k].pair))
            .collect();
        // Per particle-step: a run may stop before the step cap.
        let ratio: Vec<f64> = rounds
            .iter()
            .map(|r| r[k].ns_per_particle_step(r[k].wall) / r[0].ns_per_particle_step(r[0].wall))
            .collect();
        let f = rounds[0][k]
            .f_max_raw
            .map_or("n/a".into(), |f| format!("{f:.4e}"));
        let _ = writeln!(
            s,
            "| `{name}` | {} | {:.1} | {:.1} | {:.3} | {} | {f} |",
            describe(name),
            median(ns),
            median(pair),
            median(ratio),
            rounds[0][k].steps
        );
    }
    let _ = writeln!(
        s,
        "\n{} rounds at {threads} thread(s); {} bodies, at most {} steps from launch (a run ends earlier if its stop rule says so). The largest force is the raw maximum within the run, not the early-stage peak of a full impact.",
        rounds.len(),
        rounds[0][0].bodies,
        rounds[0][0].steps
    );
    s
}
