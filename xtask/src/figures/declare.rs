//! Every figure's runs, declared as data: one place lists each study's
//! series and scenes, and which figures are drawn from it.

use bed_prep::BedSpec;
use contact_laws::{Dim2, LawSpec, Space};
use intruder::ImpactSpec;

/// What a figure shows.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Plot {
    /// `F_max/unit` against `v0/v_b`, every series, with the paper's 4/3.
    Force,
    /// `t_max v_b/D` against `v0/v_b`, with −2/3.
    Time,
    /// `F_max/unit` against `ρ_i/ρ_g` at the top speed.
    ForceVsDensity,
    /// The running exponent of `F_max` and `t_max` against `v0/v_b`.
    Running,
    /// Raw over smoothed `F_max` against `v0/v_b`.
    RawOverSmoothed,
    /// `F(t)` of each run, early-stage and global maxima marked.
    Traces,
    /// The fitted `F_max` exponent with its CI against the bed's
    /// prestress `ρ_g g d/E*`, one curve per damping form.
    ExponentMap,
    /// `F_max/unit` against the bed's width over `D`, one curve per speed.
    Boundary,
    /// `F_max` (SI: N) against `v0` (m/s), each series' `M g` dotted.
    ForceSi,
    /// `t_max` (s) against `v0` (m/s).
    TimeSi,
}

/// A figure: its file name, title and what it shows.
#[derive(Clone, Debug)]
pub struct Figure {
    /// File stem in `figures/` and the `--only` name.
    pub id: &'static str,
    /// Title.
    pub title: String,
    /// What it shows.
    pub plot: Plot,
}

/// A legend entry and its scenes (speeds × positions).
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend entry.
    pub label: String,
    /// Its runs.
    pub scenes: Vec<ImpactSpec>,
}

/// Runs shared by one or more figures.
#[derive(Clone, Debug)]
pub struct Study {
    /// Name (for progress and the report).
    pub name: &'static str,
    /// What it tests, in a sentence (for the report).
    pub claim: &'static str,
    /// The series.
    pub series: Vec<Series>,
    /// The figures drawn from it.
    pub figures: Vec<Figure>,
    /// Keep each run's `F(t)` (for [`Plot::Traces`]).
    pub traces: bool,
    /// Its series are speed sweeps, fitted by the protocol (not for
    /// traces or studies at fixed speeds).
    pub fitted: bool,
}

/// Speeds `v0/v_b`: log-spaced from `from` to 1, `count` of them.
fn speeds(from: f64, count: usize) -> Vec<f64> {
    let (a, b) = (from.log10(), 0.0);
    (0..count)
        .map(|k| 10f64.powf(a + (b - a) * k as f64 / (count - 1).max(1) as f64))
        .collect()
}

/// The scale of a study: full (the paper's beds) or quick (CI).
#[derive(Copy, Clone, Debug)]
pub struct Scale {
    /// CI scale.
    pub quick: bool,
}

impl Scale {
    fn speeds_2d(&self) -> Vec<f64> {
        if self.quick {
            speeds(0.03, 5)
        } else {
            speeds(1e-3, 12)
        }
    }
    fn speeds_3d(&self) -> Vec<f64> {
        if self.quick {
            speeds(0.05, 3)
        } else {
            speeds(1e-2, 7)
        }
    }
    fn positions_2d(&self) -> Vec<f64> {
        if self.quick {
            vec![0.35, 0.65]
        } else {
            vec![0.3, 0.5, 0.7]
        }
    }
}

/// The paper's 2D bed (Fig. 3a grains) with friction `mu`, exponent
/// `alpha`, stiffness `modulus` and gravity `gravity`: damping for
/// restitution 0.5 of two small grains at relative speed 1, as every
/// figure bed (`cargo xtask beds`).
pub fn bed_2d(
    mu: f64,
    alpha: f64,
    modulus: f64,
    gravity: f64,
    quick: bool,
) -> Result<BedSpec, String> {
    let n = if quick { 400 } else { 10_000 };
    let mut s = BedSpec::paper_2d(n);
    let m = <Dim2 as Space>::ball_measure(1.0);
    s.law = LawSpec::from_restitution::<Dim2>(modulus, alpha, 0.5, mu, 1.0, 0.5 * m, 1.0)
        .map_err(|e| e.to_string())?;
    s.gravity = gravity;
    Ok(s)
}

/// A 2D scene on `bed`: intruder of diameter `d` and density `sigma_i`.
fn scene_2d(bed: &BedSpec, d: f64, sigma_i: f64, speed_ratio: f64, position: f64) -> ImpactSpec {
    let mut s = ImpactSpec::paper_fig3a(bed.grains, speed_ratio);
    s.bed = bed.clone();
    s.intruder.diameter = d;
    s.intruder.density = sigma_i;
    s.intruder.lateral = vec![position];
    s.intruder.speed = speed_ratio * s.vb();
    s
}

fn series_2d(label: String, bed: &BedSpec, d: f64, sigma_i: f64, scale: Scale) -> Series {
    let mut scenes = Vec::new();
    for v in scale.speeds_2d() {
        for p in scale.positions_2d() {
            scenes.push(scene_2d(bed, d, sigma_i, v, p));
        }
    }
    Series { label, scenes }
}

/// Lateral positions of the 3D runs: three (quick: the centre only).
fn positions_3d(quick: bool) -> Vec<Vec<f64>> {
    if quick {
        vec![vec![0.5, 0.5]]
    } else {
        vec![vec![0.5, 0.5], vec![0.3, 0.3], vec![0.7, 0.6]]
    }
}

/// A 3D speed sweep on `bed`: intruder of diameter `d` and density
/// `4 ρ_g`, every speed at every position of [`positions_3d`].
fn scenes_3d(bed: &BedSpec, d: f64, scale: Scale) -> Vec<ImpactSpec> {
    let mut scenes = Vec::new();
    for v in scale.speeds_3d() {
        let mut s = ImpactSpec::paper_fig3a(bed.grains, v);
        s.bed = bed.clone();
        s.intruder.diameter = d;
        s.intruder.density = 4.0 * bed.density;
        s.intruder.speed = v * s.vb();
        for p in positions_3d(scale.quick) {
            let mut s = s.clone();
            s.intruder.lateral = p;
            scenes.push(s);
        }
    }
    scenes
}

fn fig(id: &'static str, title: &str, plot: Plot) -> Figure {
    Figure {
        id,
        title: title.to_string(),
        plot,
    }
}

/// Every study, in the order they run.
pub fn studies(scale: Scale) -> Result<Vec<Study>, String> {
    let q = scale.quick;
    let mut out = Vec::new();

    // Fig. 3a/b: D = 7, σ_i = 4, g = 0.1; μ and α varied.
    let mut s3ab = Vec::new();
    for (mu, alpha) in [
        (0.0, 1.0),
        (0.1, 1.0),
        (0.5, 1.0),
        (1.0, 1.0),
        (0.0, 1.5),
        (0.0, 2.0),
    ] {
        let bed = bed_2d(mu, alpha, 785.0, 0.1, q)?;
        s3ab.push(series_2d(
            format!("μ = {mu}, α = {alpha}"),
            &bed,
            7.0,
            4.0,
            scale,
        ));
    }
    out.push(Study {
        name: "fig3ab",
        claim: "F_max/(K D) ∝ (v0/v_b)^{4/3} and t_max v_b/D ∝ (v0/v_b)^{−2/3} whatever μ and α (2D, D = 7 d)",
        series: s3ab,
        figures: vec![
            fig("fig3a", "Fig. 3a: 2D, D = 7 d, σ_i = 4 σ_g, g = 0.1; μ and α varied", Plot::Force),
            fig("fig3b", "Fig. 3b: 2D, D = 7 d; μ and α varied", Plot::Time),
            fig("running_2d", "Running exponent, 2D (D = 7 d; μ and α varied)", Plot::Running),
            fig("raw_over_smoothed", "Raw over smoothed F_max (smoothing: two grain contact times)", Plot::RawOverSmoothed),
        ],
        traces: false,
        fitted: true,
    });

    // Fig. 3c/d: D = 14, μ = 0, α = 1; g and σ_i varied (quick: D = 7, as
    // D = 14 does not fit the 23 d wide quick bed).
    let d3c = if q { 7.0 } else { 14.0 };
    let mut s3cd = Vec::new();
    for g in [0.01, 1.0] {
        let bed = bed_2d(0.0, 1.0, 785.0, g, q)?;
        s3cd.push(series_2d(
            format!("g = {g}, σ_i/σ_g = 4"),
            &bed,
            d3c,
            4.0,
            scale,
        ));
    }
    let bed = bed_2d(0.0, 1.0, 785.0, 0.1, q)?;
    for sigma in [1.0, 2.0, 4.0, 8.0, 16.0] {
        s3cd.push(series_2d(
            format!("g = 0.1, σ_i/σ_g = {sigma}"),
            &bed,
            d3c,
            sigma,
            scale,
        ));
    }
    out.push(Study {
        name: "fig3cd",
        claim: "the plateau is F_max ≈ M g, and the power law does not depend on g or on σ_i/σ_g (2D, D = 14 d; 7 d at quick scale)",
        series: s3cd,
        figures: vec![
            fig("fig3c", &format!("Fig. 3c: 2D, D = {d3c} d, μ = 0, α = 1; g and σ_i varied"), Plot::Force),
            fig("fig3d", "Fig. 3d: F_max at v0 = v_b against intruder density", Plot::ForceVsDensity),
        ],
        traces: false,
        fitted: true,
    });

    // Fig. 4a/b: frictionless Hookean runs, K over two decades and two D.
    let mut s4ab = Vec::new();
    let (small, large) = if q { (5.0, 7.0) } else { (7.0, 14.0) };
    for (k, d) in [
        (78.5, small),
        (785.0, small),
        (7850.0, small),
        (785.0, large),
    ] {
        let bed = bed_2d(0.0, 1.0, k, 0.1, q)?;
        s4ab.push(series_2d(
            format!("K = {k}, D = {d} d"),
            &bed,
            d,
            4.0,
            scale,
        ));
    }
    out.push(Study {
        name: "fig4ab",
        claim: "every 2D frictionless Hookean run collapses in F_max/(K D), t_max v_b/D against v0/v_b; Poncelet (2), added mass and shock (1 for α = 1) do not fit",
        series: s4ab,
        figures: vec![
            fig("fig4a", "Fig. 4a: 2D frictionless Hookean, K and D varied", Plot::Force),
            fig("fig4b", "Fig. 4b: 2D frictionless Hookean, K and D varied", Plot::Time),
        ],
        traces: false,
        fitted: true,
    });

    // Fig. 4c/d: 3D frictional Hertz (α = 1.5, μ = 0.5), D/d varied, under
    // the present law (constant-rate dashpot, linear friction) and under
    // Hertz–Mindlin with the restitution dashpot (e = 0.5, ν = 0.3) on its
    // own bed.
    let bed3 = crate::beds::spec("3d20k:direct", q)?;
    let mut mindlin = bed3.clone();
    // With the tangential dashpot (x_γt = 0.5, as LAMMPS's
    // `damping tsuji` applies it): without one a deep frictional bed rings.
    mindlin.law = contact_laws::LawSpec {
        tangential_damping: Some(0.5),
        ..contact_laws::LawSpec::hertz_mindlin(bed3.law.modulus, 0.5, 0.5, 0.3)
    };
    let mut s4cd = Vec::new();
    let sizes: &[(f64, bool)] = if q {
        &[(4.0, false), (4.0, true)]
    } else {
        &[(5.0, false), (10.0, false), (10.0, true)]
    };
    for &(d, hm) in sizes {
        let bed = if hm { &mindlin } else { &bed3 };
        let scenes = scenes_3d(bed, d, scale);
        s4cd.push(Series {
            label: format!(
                "3D, D = {d} d, {}",
                if hm {
                    "Hertz–Mindlin e = 0.5"
                } else {
                    "present law"
                }
            ),
            scenes,
        });
    }
    out.push(Study {
        name: "fig4cd",
        claim: "3D frictional Hertz runs: F_max/(E* D²) ∝ (v0/v_b)^{4/3}, t_max v_b/D ∝ (v0/v_b)^{−2/3}",
        series: s4cd,
        figures: vec![
            fig("fig4c", "Fig. 4c: 3D Hertz, μ = 0.5, D/d varied", Plot::Force),
            fig("fig4d", "Fig. 4d: 3D Hertz, μ = 0.5, D/d varied", Plot::Time),
            fig("running_3d", "Running exponent, 3D", Plot::Running),
        ],
        traces: false,
        fitted: true,
    });

    // D/d in 3D beyond the 20,000-sphere bed: D = 10 d and 20 d on the
    // 100,000-sphere bed (tiled 2 × 2 from a 25,000-sphere parent; quick:
    // the 1,500-sphere tiled bed, D = 4 d), the present law, three
    // positions. With D = 5 d and 10 d of Fig. 4c/d, D/d spans 4×, and
    // D = 10 d on both beds shows what the bed changes.
    let bed100 = crate::beds::spec("3d100k:tiled", q)?;
    let mut ssize = Vec::new();
    let big: &[f64] = if q { &[4.0] } else { &[10.0, 20.0] };
    for &d in big {
        let scenes = scenes_3d(&bed100, d, scale);
        ssize.push(Series {
            label: format!("3D, D = {d} d, {} spheres (tiled)", bed100.grains),
            scenes,
        });
    }
    out.push(Study {
        name: "size3d",
        claim: "the 3D exponents do not depend on D/d (D = 10 d and 20 d on the 100,000-sphere bed; 5 d and 10 d on the 20,000-sphere bed in Fig. 4c/d)",
        series: ssize,
        figures: vec![
            fig("size3d_force", "3D Hertz, μ = 0.5, on the 100,000-sphere bed: D = 10 d and 20 d", Plot::Force),
            fig("size3d_time", "3D Hertz, μ = 0.5, on the 100,000-sphere bed: D = 10 d and 20 d", Plot::Time),
        ],
        traces: false,
        fitted: true,
    });

    // The 3D exponent map: the F_max exponent against the bed's prestress
    // ρ_g g d/E* (g from 0.01 to 10: 1e-6 … 1e-3) under the present law,
    // and at g = 1 under the two other damping forms. 5,000-sphere beds
    // (quick: 1,500) and D = 5 d: each g is its own bed, settled in
    // minutes, where the 100,000-sphere bed takes half an hour.
    let n_map = if q { 1_500 } else { 5_000 };
    let d_map = if q { 4.0 } else { 5.0 };
    let gravities: &[f64] = if q {
        &[0.1, 1.0]
    } else {
        &[0.01, 0.1, 1.0, 10.0]
    };
    let mut smap = Vec::new();
    let base_map = BedSpec::paper_3d(n_map);
    let mut map_beds: Vec<(String, BedSpec)> = Vec::new();
    for &g in gravities {
        let mut b = base_map.clone();
        b.gravity = g;
        map_beds.push((format!("constant-rate, g = {g}"), b));
    }
    if !q {
        // Prestress 1e-7 (g = 0.001): settled directly, a 5,000-sphere bed
        // would take about three million steps (45 minutes); this one is
        // tiled 2 × 2 from a 1,250-sphere parent (`protocol.tile`, 4× fewer
        // bodies per step). A tiled bed is another packing: on the 20,000-
        // sphere bed tiling moved F_max by −17 % at v0/v_b = 0.1
        // (BENCHMARKS.md), so this point is marked as tiled.
        let mut b = base_map.clone();
        b.gravity = 0.001;
        b.protocol.tile = 2;
        map_beds.insert(0, ("constant-rate, g = 0.001 (tiled 2 × 2)".into(), b));
    }
    let mut hv = base_map.clone();
    hv.law.damping = contact_laws::DampingForm::HertzViscous;
    map_beds.push(("LAMMPS-Hertz (same γ_n), g = 1".into(), hv));
    let mut rest = base_map.clone();
    // The restitution dashpot with the present friction (linear spring and
    // its dashpot γ_t, without which a deep frictional bed rings).
    rest.law = contact_laws::LawSpec {
        mu: base_map.law.mu,
        tangential: base_map.law.tangential,
        stiffness_ratio: base_map.law.stiffness_ratio,
        gamma_t: base_map.law.gamma_t,
        ..contact_laws::LawSpec::with_restitution(base_map.law.modulus, 1.5, 0.5)
    };
    map_beds.push(("restitution e = 0.5, g = 1".into(), rest));
    for (label, bed) in map_beds {
        let scenes = scenes_3d(&bed, d_map, scale);
        smap.push(Series { label, scenes });
    }
    out.push(Study {
        name: "map3d",
        claim: "where the 4/3 law holds in 3D: the F_max exponent against the bed's prestress and the damping form",
        series: smap,
        figures: vec![fig(
            "map3d",
            "3D exponent map: F_max exponent against prestress ρ_g g d/E* and damping form",
            Plot::ExponentMap,
        )],
        traces: false,
        fitted: true,
    });

    // Boundary check: the same scene on beds of 2,500 … 20,000 disks (the
    // paper's aspect: width sqrt(1.3 N), depth about as much), at three
    // speeds (quick: 200 and 400 disks).
    let sizes: &[usize] = if q {
        &[200, 400]
    } else {
        &[2_500, 5_000, 10_000, 20_000]
    };
    let mut sb = Vec::new();
    for v in [0.01, 0.1, 1.0] {
        let mut scenes = Vec::new();
        for &n in sizes {
            let mut bed = bed_2d(0.0, 1.0, 785.0, 0.1, q)?;
            bed.grains = n;
            bed.width = BedSpec::paper_2d(n).width;
            for p in scale.positions_2d() {
                scenes.push(scene_2d(&bed, if q { 5.0 } else { 7.0 }, 4.0, v, p));
            }
        }
        sb.push(Series {
            label: format!("v0/v_b = {v}"),
            scenes,
        });
    }
    out.push(Study {
        name: "boundary",
        claim: "the result does not depend on the bed once it is wide and deep enough (2D, D = 7 d, μ = 0, α = 1)",
        series: sb,
        figures: vec![fig(
            "boundary",
            "Boundary check: F_max against bed width (2D, D = 7 d; depth grows with it)",
            Plot::Boundary,
        )],
        traces: false,
        fitted: false,
    });

    // F(t) with the early-stage and global maxima, past the early stage.
    let bed = bed_2d(0.0, 1.0, 785.0, 0.1, q)?;
    let mut traces = Vec::new();
    for v in [0.01, 0.1, 1.0] {
        let mut s = scene_2d(&bed, 7.0, 4.0, v, 0.5);
        s.stop.after_early = true;
        traces.push(Series {
            label: format!("2D, v0/v_b = {v}"),
            scenes: vec![s],
        });
    }
    let mut s = ImpactSpec::paper_fig3a(bed3.grains, 0.1);
    s.bed = bed3.clone();
    s.intruder.diameter = if q { 4.0 } else { 10.0 };
    s.intruder.density = 4.0 * bed3.density;
    s.intruder.lateral = vec![0.5, 0.5];
    s.intruder.speed = 0.1 * s.vb();
    s.stop.after_early = true;
    traces.push(Series {
        label: "3D, v0/v_b = 0.1".into(),
        scenes: vec![s],
    });
    out.push(Study {
        name: "traces",
        claim: "F_max is the early-stage peak (first contact to a sinking of D/2 or a relaxation); the global maximum is reported beside it",
        series: traces,
        figures: vec![fig("traces", "F(t) past the early stage: early-stage peak and global maximum", Plot::Traces)],
        traces: true,
        fitted: false,
    });
    out.push(super::virtual_lab::study(q)?);

    // Run order: the paper's main figure first, then the traces and the 3D
    // set, then the rest (a long full run that is stopped early has the
    // most telling studies done).
    const ORDER: [&str; 9] = [
        "fig3ab", "traces", "fig4cd", "fig4ab", "fig3cd", "map3d", "boundary", "size3d", "virtual",
    ];
    out.sort_by_key(|s| {
        ORDER
            .iter()
            .position(|n| *n == s.name)
            .unwrap_or(ORDER.len())
    });
    Ok(out)
}
