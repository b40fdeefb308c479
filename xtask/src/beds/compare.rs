//! `cargo xtask beds --compare-derived`: impacts on derived beds
//! (frictionless-prepared, tiled) against directly settled ones, and the
//! contact history's effect.

use std::fmt::Write as _;

use bed_prep::{BedCache, BedSpec, Preparation};
use contact_laws::{Dim2, Dim3};
use dem_core::Parallelism;

use crate::figure_beds::spec;

/// A comparison: its label, the direct bed and the derived one (each with
/// its label), the intruder diameter and the lateral positions.
type Pair = (&'static str, [(String, BedSpec); 2], f64, Vec<Vec<f64>>);

/// Impacts on directly settled beds against the same beds prepared
/// frictionless (settled at μ = 0, then verified under μ = 0.5): the 2D
/// 10,000-disk μ = 0.5 bed (D = 7) and a 3D 1,500-sphere μ = 0.5 bed
/// (D = 4; the 20,000-sphere frictionless preparation did not settle in
/// 520,000 steps), v0/v_b = 0.1, three lateral positions each; F_max and
/// t_max (raw, early stage) with their means and position-to-position
/// scatter. `quick`: the 2D pair at 400 disks.
// One function on purpose: the pairs, their runs and the report's table
// are declared together so the table reads against the list above it.
pub fn compare_derived(quick: bool, only: Option<&[String]>) -> Result<String, String> {
    let wanted = |key: &str| only.is_none_or(|o| o.iter().any(|x| x == key));
    let mut s = String::new();
    let _ = writeln!(
        s,
        "F_max and t_max are the raw early-stage peak; positions are lateral fractions of the box.\n"
    );
    let _ = writeln!(
        s,
        "| pair | bed | position | F_max / unit | t_max v_b/D | bed steps |\n|---|---|---|---:|---:|---:|"
    );
    let mut summary = Vec::new();
    let cache = BedCache::default_location();
    let par = Parallelism::Threads(2);
    let mut pairs: Vec<Pair> = Vec::new();
    let mut keys: Vec<&str> = Vec::new();
    let frictionless = |s: &BedSpec| {
        let mut b = s.clone();
        b.protocol.prepare = Preparation::Frictionless;
        b
    };
    let direct_2d = spec("2d:mu=0.5:alpha=1", quick)?;
    keys.push("frictionless-2d");
    pairs.push((
        "2D, μ = 0.5",
        [
            ("Direct".into(), direct_2d.clone()),
            ("Frictionless".into(), frictionless(&direct_2d)),
        ],
        if quick { 5.0 } else { 7.0 },
        vec![vec![0.3], vec![0.5], vec![0.7]],
    ));
    let direct_3d = spec("3d20k:direct", true)?;
    keys.push("frictionless-3d");
    pairs.push((
        "3D, μ = 0.5",
        [
            ("Direct".into(), direct_3d.clone()),
            ("Frictionless".into(), frictionless(&direct_3d)),
        ],
        4.0,
        vec![vec![0.3, 0.3], vec![0.5, 0.5], vec![0.7, 0.6]],
    ));
    // Tiling (`protocol.tile`): the figure set's 20,000-sphere bed against
    // four copies of a 5,000-sphere one (quick: 1,600 against 4 × 400), at
    // the figure set's D = 5 d.
    let (direct_t, tiled_t) = if quick {
        let mut a = BedSpec::paper_3d(1_600);
        a.width = 12.0;
        a.depth = 12.0;
        let mut b = a.clone();
        b.protocol.tile = 2;
        (a, b)
    } else {
        (spec("3d20k:direct", false)?, spec("3d20k:tiled", false)?)
    };
    keys.push("tiled");
    pairs.push((
        "3D, μ = 0.5, tiled",
        [("Direct".into(), direct_t), ("Tiled 2 × 2".into(), tiled_t)],
        if quick { 4.0 } else { 5.0 },
        vec![vec![0.5, 0.5], vec![0.3, 0.3], vec![0.7, 0.6]],
    ));
    let pairs: Vec<_> = pairs
        .into_iter()
        .zip(keys)
        .filter(|(_, k)| wanted(k))
        .map(|(p, _)| p)
        .collect();
    for (pair, beds, d, positions) in pairs {
        for (how, bed) in beds {
            let mut f = Vec::new();
            let mut t = Vec::new();
            for pos in &positions {
                let mut scene = intruder::ImpactSpec::paper_fig3a(bed.grains, 0.1);
                scene.bed = bed.clone();
                scene.intruder.diameter = d;
                if bed.dimension == 3 {
                    scene.intruder.density = 4.0 * bed.density;
                }
                scene.intruder.lateral = pos.clone();
                scene.intruder.speed = 0.1 * scene.vb();
                let rec = experiment::run_scene(&scene, &cache, par, |_| {})
                    .map_err(|e| e.to_string())?;
                let g = scene.groups();
                let p = rec.peak.ok_or("no contact")?;
                let steps = if bed.dimension == 2 {
                    cache
                        .get::<Dim2>(&bed)
                        .ok()
                        .flatten()
                        .map(|b| b.metrics.steps)
                } else {
                    cache
                        .get::<Dim3>(&bed)
                        .ok()
                        .flatten()
                        .map(|b| b.metrics.steps)
                };
                let _ = writeln!(
                    s,
                    "| {pair} | {how} | {pos:?} | {:.5e} | {:.4e} | {} |",
                    g.force(p.f_max_raw),
                    g.time(p.t_max_raw),
                    steps.map_or("?".into(), |n| n.to_string())
                );
                f.push(g.force(p.f_max_raw));
                t.push(g.time(p.t_max_raw));
            }
            let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
            let sd = |v: &[f64]| {
                let m = mean(v);
                (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
            };
            summary.push((pair, how, mean(&f), sd(&f), mean(&t), sd(&t)));
        }
    }
    let _ = writeln!(
        s,
        "\n| pair | bed | mean F_max / unit | position scatter (sd) | mean t_max v_b/D | position scatter (sd) |\n|---|---|---:|---:|---:|---:|"
    );
    for (pair, how, fm, fs, tm, ts) in &summary {
        let _ = writeln!(
            s,
            "| {pair} | {how} | {fm:.5e} | {fs:.2e} | {tm:.4e} | {ts:.2e} |"
        );
    }
    for w in summary.chunks(2) {
        let (a, b) = (&w[0], &w[1]);
        let _ = writeln!(
            s,
            "\n{}: difference of the means ({} − direct): F_max {:+.2e} ({:+.1} %), against position scatters {:.2e} and {:.2e}; t_max {:+.2e} ({:+.1} %), against {:.2e} and {:.2e}.",
            a.0,
            b.1,
            b.2 - a.2,
            100.0 * (b.2 / a.2 - 1.0),
            a.3,
            b.3,
            b.4 - a.4,
            100.0 * (b.4 / a.4 - 1.0),
            a.5,
            b.5
        );
    }
    if wanted("history") {
        s.push_str(&history_effect(quick)?);
    }
    Ok(s)
}

/// Impacts on the same settled bed started with its stored contact history
/// and without it (every tangential spring at zero, what every run did
/// before bed files carried the history): the 2D 10,000-disk μ = 0.5 bed
/// (D = 7) and the 3D 20,000-sphere bed (D = 5), v0/v_b = 0.01 and 0.1,
/// three positions each (quick: the small beds, one position).
fn history_effect(quick: bool) -> Result<String, String> {
    let cache = BedCache::default_location();
    let par = Parallelism::Threads(2);
    let mut s = String::from(
        "\n### Starting from the stored springs, against starting from zero\n\n| bed | v0/v_b | position | F_max / unit, with history | without | change | t_max v_b/D, with | without |\n|---|---:|---|---:|---:|---:|---:|---:|\n",
    );
    let beds = [
        (
            "2D 10k, μ = 0.5",
            spec("2d:mu=0.5:alpha=1", quick)?,
            if quick { 5.0 } else { 7.0 },
        ),
        (
            "3D 20k, μ = 0.5",
            spec("3d20k:direct", quick)?,
            if quick { 4.0 } else { 5.0 },
        ),
    ];
    let positions: Vec<f64> = if quick {
        vec![0.5]
    } else {
        vec![0.5, 0.3, 0.7]
    };
    for (label, bed, d) in beds {
        for v in [0.01, 0.1] {
            for &x in &positions {
                let mut scene = intruder::ImpactSpec::paper_fig3a(bed.grains, v);
                scene.bed = bed.clone();
                scene.intruder.diameter = d;
                if bed.dimension == 3 {
                    scene.intruder.density = 4.0 * bed.density;
                    scene.intruder.lateral = vec![x, x];
                } else {
                    scene.intruder.lateral = vec![x];
                }
                scene.intruder.speed = v * scene.vb();
                let g = scene.groups();
                let pair = if bed.dimension == 2 {
                    both::<Dim2>(&scene, &cache, par)?
                } else {
                    both::<Dim3>(&scene, &cache, par)?
                };
                let [(fa, ta), (fb, tb)] = pair;
                let _ = writeln!(
                    s,
                    "| {label} | {v} | {x} | {:.5e} | {:.5e} | {:+.2} % | {:.4} | {:.4} |",
                    g.force(fa),
                    g.force(fb),
                    100.0 * (fb / fa - 1.0),
                    g.time(ta),
                    g.time(tb)
                );
            }
        }
    }
    Ok(s)
}

/// (F_max, t_max) raw, with the bed's history and with none.
fn both<S: dem_core::Space>(
    scene: &intruder::ImpactSpec,
    cache: &BedCache,
    par: Parallelism,
) -> Result<[(f64, f64); 2], String> {
    let (bed, _) = experiment::bed_of::<S>(scene, cache, par, |_| {}).map_err(|e| e.to_string())?;
    let mut bare = bed.clone();
    bare.history = dem_core::SavedHistory::default();
    let mut out = [(0.0, 0.0); 2];
    for (k, b) in [&bed, &bare].into_iter().enumerate() {
        let rec = intruder::run_impact::<S>(scene, b, par).map_err(|e| e.to_string())?;
        let p = rec.peak.ok_or("no contact")?;
        out[k] = (p.f_max_raw, p.t_max_raw);
    }
    Ok(out)
}
