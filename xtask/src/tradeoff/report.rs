//! The trade-off's charts and `TRADEOFF.md`.

use experiment::chart::{Chart, Curve};
use intruder::accuracy::Accuracy;

use super::{Family, Measured, dt_fractions, families, preset};

/// Errors below this (a fraction) are drawn at it on the log axis.
const FLOOR: f64 = 1e-7;

pub(super) fn chart(m: &Measured) -> Chart {
    let mut curves = Vec::new();
    let default_cost = m
        .points
        .iter()
        .find(|p| p.knob == "dt" && p.setting == "t_c/50")
        .map_or(1.0, |p| p.particle_steps);
    let mut knobs: Vec<&str> = m.points.iter().map(|p| p.knob).collect();
    knobs.dedup();
    // Skin, stop rule and friction path change F_max by ≤ 1e-6 % (the
    // tables): drawn at the floor they would hide under the legend, so they
    // are left to the tables.
    knobs.retain(|k| matches!(*k, "dt" | "bed size" | "ensemble"));
    for knob in knobs {
        let pts: Vec<(f64, f64)> = m
            .points
            .iter()
            .filter(|p| p.knob == knob)
            .filter_map(|p| {
                p.f_err.map(|e| {
                    (
                        p.particle_steps / default_cost,
                        (100.0 * e).max(100.0 * FLOOR),
                    )
                })
            })
            .collect();
        if pts.is_empty() {
            continue;
        }
        curves.push(Curve {
            label: knob.to_string(),
            points: pts,
            ..Curve::default()
        });
    }
    // The Pareto front over every setting with an error against a
    // converged or larger run (dt and bed size).
    let mut cand: Vec<(f64, f64)> = m
        .points
        .iter()
        .filter(|p| p.knob == "dt" || p.knob == "bed size")
        .filter_map(|p| {
            p.f_err.map(|e| {
                (
                    p.particle_steps / default_cost,
                    (100.0 * e).max(100.0 * FLOOR),
                )
            })
        })
        .collect();
    cand.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut front: Vec<(f64, f64)> = Vec::new();
    for c in cand {
        if front.last().is_none_or(|l| c.1 < l.1) {
            front.push(c);
        }
    }
    curves.push(Curve {
        label: "Pareto front (dt, bed size)".into(),
        points: front,
        line: true,
        ..Curve::default()
    });
    Chart {
        title: format!(
            "{}, v0/v_b = {}{}",
            m.family,
            m.speed,
            if m.plateau { " (plateau)" } else { "" }
        ),
        x_label: "cost (particle-steps / default run's)".into(),
        y_label: "error in F_max (%)".into(),
        log_x: true,
        log_y: true,
        curves,
        hlines: vec![(1.0, "1 %".into()), (0.1, "0.1 %".into())],
        ..Chart::default()
    }
}

pub(super) fn pct(e: Option<f64>) -> String {
    match e {
        None => "—".into(),
        Some(0.0) => "0 (bitwise)".into(),
        Some(e) if 100.0 * e < 1e-3 => format!("{:.1e}", 100.0 * e),
        Some(e) => format!("{:.3}", 100.0 * e),
    }
}

// One function on purpose: the report's text top to bottom.
pub(super) fn report(all: &[Measured], quick: bool, version: &str) -> String {
    let mut t = String::from("# The speed–accuracy trade, measured (`cargo xtask tradeoff`)\n\n");
    t.push_str(&format!(
        "Engine {version}{}. Written by `cargo xtask tradeoff{}` on the machine it ran on; the wall \
         seconds are of each run when it was made (runs are kept and reused) and depend on what \
         else the machine ran then; the particle-steps are exact: compare costs by them.\n\n",
        if quick { ", quick scale" } else { "" },
        if quick { " --quick" } else { "" }
    ));
    let fams = families(quick);
    let describe = |f: &Family| {
        (f.scene)(0.1).map_or_else(
            |e| e,
            |s| {
                format!(
                    "{}: {} grains (μ = {}, α = {}, g = {}), D = {} d",
                    f.name,
                    s.bed.grains,
                    s.bed.law.mu,
                    s.bed.law.alpha,
                    s.bed.gravity,
                    s.intruder.diameter
                )
            },
        )
    };
    let (_, reference) = dt_fractions(quick);
    let largest = fams[0].bed_sizes.iter().max().copied().unwrap_or(0);
    t.push_str(&format!(
        "Scenes: {}; each at the centre. One knob is turned at a time from the default \
         (dt = t_c/50, skin 0.3 d, early-stage stop). The rules are in the header of \
         `xtask/src/tradeoff.rs`, fixed before these numbers were looked at: dt errors are \
         against t_c/{reference}; bed-size errors against the {largest}-disk bed (a different \
         packing, so compare them with the ensemble row: the position-to-position scatter); skin, \
         stop rule and friction path against the default run; the ensemble row is the standard \
         error s/√n of three positions' scatter. \"0 (bitwise)\": the same F_max to the last bit.\n\n\
         ![trade-off](tradeoff.png)\n\n\
         The charts draw the dt, bed-size and ensemble settings (skin, stop rule and friction \
         path change F_max by at most 1e-6 %: see the tables).\n\n",
        fams.iter().map(describe).collect::<Vec<_>>().join("; ")
    ));
    for m in all {
        t.push_str(&format!(
            "## {}, v0/v_b = {}{}\n\n",
            m.family,
            m.speed,
            if m.plateau {
                format!(
                    " (plateau: {}; left out of the presets)",
                    experiment::fit::plateau_rule(&scaling_fit::protocol::Rules::default())
                )
            } else {
                String::new()
            }
        ));
        t.push_str("| knob | setting | F_max error % | t_max error % | particle-steps | wall s |\n|---|---|---|---|---|---|\n");
        for p in &m.points {
            t.push_str(&format!(
                "| {} | {} | {} | {} | {:.3e} | {:.2} |\n",
                p.knob,
                p.setting,
                pct(p.f_err),
                pct(p.t_err),
                p.particle_steps,
                p.wall
            ));
        }
        t.push('\n');
    }
    t.push_str("## Presets from the measurement\n\n");
    t.push_str(
        "Rule: the largest measured dt fraction whose F_max error is within the bound at every \
         speed in both dimensions, the plateau speeds left out: there the raw F_max is a spike of contact chatter whose \
         error was 3–44 % at every step, not decreasing with dt (this exclusion was decided after a \
         first look at the numbers, which had no preset meet any bound).\n\n| preset | bound on F_max | dt the rule picks | `--accuracy` uses | its worst F_max error % (power-law scenes) | speed vs precise (particle-steps) |\n|---|---|---|---|---|---|\n",
    );
    // The worst F_max error and the summed cost of a step over the
    // power-law (non-plateau) scenes.
    let of_step = |k: u32| {
        let label = format!("t_c/{k}");
        let mut worst: f64 = 0.0;
        let mut cost = 0.0;
        for m in all.iter().filter(|m| !m.plateau) {
            if let Some(p) = m
                .points
                .iter()
                .find(|p| p.knob == "dt" && p.setting == label)
            {
                worst = worst.max(p.f_err.unwrap_or(f64::NAN));
                cost += p.particle_steps;
            }
        }
        (worst, cost)
    };
    let precise_cost = of_step((1.0 / Accuracy::Precise.dt_fraction()).round() as u32).1;
    for a in Accuracy::ALL {
        let picked = preset(all, a.bound());
        let k = (1.0 / a.dt_fraction()).round() as u32;
        let (worst, cost) = of_step(k);
        t.push_str(&format!(
            "| {} | {} % | {} | t_c/{k} | {} | {:.2}× |\n",
            a.name(),
            100.0 * a.bound(),
            picked.map_or("none measured".into(), |k| format!("t_c/{k}")),
            pct(Some(worst)),
            precise_cost / cost
        ));
    }
    t.push_str(PLATEAU_PROMISE);
    t
}

/// What the presets promise on the plateau.
pub const PLATEAU_PROMISE: &str = "\nOn the plateau the presets promise nothing: a single run's raw \
     F_max there did not converge with the step (the plateau tables above), and the error of the \
     mean over lateral positions under a preset has not been measured. `granimpact impact` warns \
     when a preset's run ends on the plateau; average over positions and report their scatter.\n";
