//! The virtual experiment: 2D runs in SI units with the paper's lab grains
//! and intruders (`../shared/DESIGN.md` §4, the paper's experimental
//! section), F_max and t_max against v0 in m/s, then collapsed.
//!
//! Lab values (the paper): photoelastic disks of thickness w = 3 mm and
//! bulk density ρ_g = 1100 kg/m³ obeying `f = E* w d (δ/d)^α`, α = 1.4,
//! with E* = 3 (soft), 23 (medium) and 360 MPa (hard); bidisperse, d = 6 and
//! 9 mm (soft, medium) or 4.3 and 6 mm (hard); bronze intruders D = 6.35,
//! 12.7 and 20.32 cm of M = 0.062, 0.258 and 0.671 kg; g = 9.81 m/s²;
//! v0 = 0.3 … 6 m/s.
//!
//! What the paper leaves open, chosen here and written down: half the
//! grains small by number; friction μ = 0.5; the normal dashpot gives
//! restitution e = 0.5 to two small grains meeting at 1 m/s (the lab's
//! impact speeds); 10,000 grains, periodic sides, as the other 2D beds (a
//! bed 114 small diameters wide: 3.4 D for the largest intruder, where the
//! lab's walls lie further out; the hard grains' bed tiled 4× from a
//! 2,500-grain parent, to settle in minutes); three lateral positions per
//! speed.

use bed_prep::BedSpec;
use contact_laws::{Dim2, LawSpec, Space};
use intruder::ImpactSpec;

use super::declare::{Figure, Plot, Series, Study};

/// One grain material of the lab.
struct Material {
    name: &'static str,
    /// E* (Pa).
    modulus: f64,
    /// Small and large diameters (m).
    small: f64,
    large: f64,
}

const MATERIALS: [Material; 3] = [
    Material {
        name: "soft",
        modulus: 3e6,
        small: 0.006,
        large: 0.009,
    },
    Material {
        name: "medium",
        modulus: 23e6,
        small: 0.006,
        large: 0.009,
    },
    Material {
        name: "hard",
        modulus: 360e6,
        small: 0.0043,
        large: 0.006,
    },
];

/// Bronze intruders: diameter (m), mass (kg).
const INTRUDERS: [(f64, f64); 3] = [(0.0635, 0.062), (0.127, 0.258), (0.2032, 0.671)];

/// Particle thickness w (m), bulk density ρ_g (kg/m³), g (m/s²).
const THICKNESS: f64 = 0.003;
const DENSITY: f64 = 1100.0;
const GRAVITY: f64 = 9.81;

/// The bed of a material, in SI units: `K = E* w` (N/m), `σ_g = ρ_g w`
/// (kg/m²).
fn bed(m: &Material, quick: bool) -> Result<BedSpec, String> {
    let n = if quick { 400 } else { 10_000 };
    let sigma = DENSITY * THICKNESS;
    let mass_small = sigma * <Dim2 as Space>::ball_measure(m.small);
    let law = LawSpec::from_restitution::<Dim2>(
        m.modulus * THICKNESS,
        1.4,
        0.5,
        0.5,
        m.small,
        0.5 * mass_small,
        1.0,
    )
    .map_err(|e| e.to_string())?;
    let mut s = BedSpec::paper_2d(n);
    s.width *= m.small;
    s.sizes = bed_prep::SizeDistribution::Bidisperse {
        diameter: m.small,
        ratio: m.large / m.small,
        small_fraction: 0.5,
    };
    s.density = sigma;
    s.law = law;
    s.gravity = GRAVITY;
    // The hard grains' prestress ρ_g g d/E* = 1.3e-7 (soft: 2.2e-5) makes
    // their bed ~13× as many steps to settle as the soft one (~50 minutes
    // on two cores): it is tiled from 4 copies of a 2,500-grain parent
    // (`protocol.tile`), 4× fewer bodies per step.
    if m.name == "hard" && !quick {
        s.protocol.tile = 4;
    }
    Ok(s)
}

/// Impact speeds (m/s): five log-spaced over 0.3 … 6 (quick: four over
/// 1 … 6, so that three lie off the small bed's plateau for a fit).
fn speeds(quick: bool) -> Vec<f64> {
    let (lo, k): (f64, usize) = if quick { (1.0, 4) } else { (0.3, 5) };
    (0..k)
        .map(|i| lo * (6.0 / lo).powf(i as f64 / (k - 1) as f64))
        .collect()
}

/// The study: one series per material and intruder.
pub fn study(quick: bool) -> Result<Study, String> {
    let mut series = Vec::new();
    let positions: &[f64] = if quick { &[0.5] } else { &[0.3, 0.5, 0.7] };
    // The hard grains are declared but not in the default set: their bed
    // (prestress 1.3e-7) and their slow impacts (v0/v_b down to 5e-4) were
    // more than the session that added this study could run beside its
    // other work; `GRANIMPACT_VIRTUAL_HARD=1` brings them in.
    let materials: &[Material] = if quick {
        &MATERIALS[..1]
    } else if std::env::var_os("GRANIMPACT_VIRTUAL_HARD").is_some() {
        &MATERIALS
    } else {
        &MATERIALS[..2]
    };
    let intruders: &[(f64, f64)] = if quick { &INTRUDERS[..1] } else { &INTRUDERS };
    for m in materials {
        let b = bed(m, quick)?;
        for &(lab, mass) in intruders {
            // The quick bed (400 grains, 23 small diameters wide) takes the
            // smallest intruder at a third of its size (the lab's σ_i).
            let d = if quick { lab / 3.0 } else { lab };
            let mut scenes = Vec::new();
            for v in speeds(quick) {
                for &p in positions {
                    let mut s = ImpactSpec::paper_fig3a(b.grains, 0.1);
                    s.bed = b.clone();
                    s.intruder.diameter = d;
                    s.intruder.density = 4.0 * mass / (std::f64::consts::PI * lab * lab);
                    s.intruder.speed = v;
                    s.intruder.lateral = vec![p];
                    scenes.push(s);
                }
            }
            series.push(Series {
                label: format!("{}, D = {:.2} cm", m.name, 100.0 * d),
                scenes,
            });
        }
    }
    let fig = |id, title: &str, plot| Figure {
        id,
        title: title.to_string(),
        plot,
    };
    Ok(Study {
        name: "virtual",
        claim: "the lab's grains and intruders in SI units (2D, α = 1.4, μ = 0.5, 0.3–6 m/s) collapse on F_max/(K D), t_max v_b/D against v0/v_b",
        series,
        figures: vec![
            fig(
                "virtual_force_si",
                "Virtual experiment: F_max against v0 (SI; lab grains and bronze intruders)",
                Plot::ForceSi,
            ),
            fig(
                "virtual_time_si",
                "Virtual experiment: t_max against v0 (SI)",
                Plot::TimeSi,
            ),
            fig(
                "virtual_force",
                "Virtual experiment, collapsed: F_max/(K D) against v0/v_b",
                Plot::Force,
            ),
            fig(
                "virtual_time",
                "Virtual experiment, collapsed: t_max v_b/D against v0/v_b",
                Plot::Time,
            ),
        ],
        traces: false,
        fitted: true,
    })
}
