//! Accuracy presets: a time step chosen from the measured speed–accuracy
//! trade (`cargo xtask tradeoff`, `figures/TRADEOFF.md`).
//!
//! The step is a fraction of the grain–grain contact time *at the impact
//! speed* ([`ImpactSpec::dt_fraction`]): a Hertzian contact time shrinks as
//! `t_c ∝ v^{-1/5}`, so a fast impact gets a proportionally shorter step.
//! Each preset is held to the rule stated in `xtask/src/tradeoff.rs`: the
//! largest measured fraction whose raw-F_max error against the converged
//! `t_c/800` run stays within its bound at v0/v_b = 0.1 and 1 (the plateau
//! speeds left out: there the raw peak is a spike of contact chatter that
//! does not converge with dt), on the 2D Fig. 3a scene (10,000 disks) and a
//! 3D frictional Hertz scene (5,000 spheres). `cargo xtask tradeoff` writes
//! the rule's pick beside each preset in `figures/TRADEOFF.md`. The bed,
//! the skin and the stop rule are not touched: the skin changes no force
//! (measured: bitwise or to 1e-7 %) and the bed is the user's choice (its
//! error is measured beside the step's).
//!
//! Measured (2-core machine, 2026-12-16; errors are the worst over those
//! four scenes, cost relative to `precise`):
//!
//! | preset | bound on F_max | dt | worst F_max error | speed vs precise |
//! |---|---|---|---|---|
//! | `fast` | 5 % | t_c/20 | 4.8 % (3D at v_b; ≤ 0.31 % in the other three) | 20× |
//! | `balanced` | 1 % | t_c/100 | 0.50 % | 4× |
//! | `precise` | 0.1 % (not met) | t_c/400, the finest measured | 0.14 % | 1× |
//!
//! The scene default, t_c/50, lies between `fast` and `balanced`: 2.5 %
//! in 3D at v_b, ≤ 0.28 % elsewhere.
//!
//! Every preset also switches the **active region** on
//! ([`ImpactSpec::active_region`], ε = 1e-2), by the rule stated in
//! `xtask/src/active.rs` (the largest measured ε whose worst F_max error off
//! the plateau is at most a tenth of the preset's bound), measured by
//! `cargo xtask active` (`figures/ACTIVE.md`, 2-core machine, 2026-12-16):
//! off the plateau (v0/v_b = 0.1 and 1 on the 2D 10k, 3D 20k and 3D 100k
//! beds) its F_max error is ≤ 1.8e-5 and t_max is unchanged, for 6.7–145×
//! fewer particle-steps (1.6–3.6× less wall time: the neighbour rebuilds
//! still cover every grain). It does so only for
//! [`ACTIVE_SPAN`] (0.1 ≤ v0/v_b ≤ 1), the speeds it was measured at; elsewhere
//! every grain is integrated.
//!
//! **What a preset promises on the plateau** (F_max < 3 M g, v0/v_b ≲ 0.01):
//! nothing. There a single run's raw peak is a spike of contact chatter:
//! changing only the step (t_c/10 … t_c/400) moved it by 0.2–39 % against
//! t_c/800, not falling as the step shrinks (`figures/TRADEOFF.md`, 2D at
//! 1e-3), and the active region by 2.1 % at ε = 1e-2 and 21 % at ε = 1e-4
//! (`figures/ACTIVE.md`), a smaller ε moving it more, not less. No step makes one run converge, and
//! the error of the mean over lateral positions under a preset has not been
//! measured, so no bound is claimed; average over positions and report their
//! scatter.
//!
//! ```
//! use intruder::{ImpactSpec, accuracy::Accuracy};
//! let mut spec = ImpactSpec::paper_fig3a(10_000, 0.1);
//! "precise".parse::<Accuracy>().unwrap().apply(&mut spec);
//! assert_eq!(spec.dt_fraction, 1.0 / 400.0);
//! assert_eq!(spec.active_region, Some(1e-2));
//! // On the plateau the preset leaves every grain integrated.
//! let mut slow = ImpactSpec::paper_fig3a(10_000, 1e-3);
//! "fast".parse::<Accuracy>().unwrap().apply(&mut slow);
//! assert_eq!(slow.active_region, None);
//! assert!("exact".parse::<Accuracy>().is_err());
//! ```

use serde::{Deserialize, Serialize};

use crate::scene::ImpactSpec;

/// The impact speeds `[lo, hi]` in `v0/v_b` at which a preset's active
/// region was measured (`figures/ACTIVE.md`), and so the only ones at which
/// a preset switches it on.
pub const ACTIVE_SPAN: [f64; 2] = [0.1, 1.0];

/// An accuracy preset.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Accuracy {
    /// F_max within 5 % of converged.
    Fast,
    /// F_max within 1 %.
    Balanced,
    /// The finest measured step (0.1 % was the aim; 0.14 % was measured).
    Precise,
}

impl Accuracy {
    /// Every preset, fastest first.
    pub const ALL: [Accuracy; 3] = [Accuracy::Fast, Accuracy::Balanced, Accuracy::Precise];

    /// Its name in a scene file and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Accuracy::Fast => "fast",
            Accuracy::Balanced => "balanced",
            Accuracy::Precise => "precise",
        }
    }

    /// The relative F_max error it was chosen to stay within.
    pub fn bound(self) -> f64 {
        match self {
            Accuracy::Fast => 0.05,
            Accuracy::Balanced => 0.01,
            Accuracy::Precise => 0.001,
        }
    }

    /// Its time step, as a fraction of the contact time at `v0`.
    pub fn dt_fraction(self) -> f64 {
        match self {
            Accuracy::Fast => 1.0 / 20.0,
            Accuracy::Balanced => 1.0 / 100.0,
            Accuracy::Precise => 1.0 / 400.0,
        }
    }

    /// Its active region's wake tolerance ε at the impact speed
    /// `v0/v_b = speed_ratio`: 1e-2 (the same for all three) inside
    /// [`ACTIVE_SPAN`], where it was measured; `None` (every grain
    /// integrated) outside it.
    pub fn active_region(self, speed_ratio: f64) -> Option<f64> {
        // A relative slack of 1e-9 keeps the measured end points inside
        // after the round trip v0/v_b → v0 → v0/v_b.
        let [lo, hi] = ACTIVE_SPAN;
        (lo * (1.0 - 1e-9)..=hi * (1.0 + 1e-9))
            .contains(&speed_ratio)
            .then_some(1e-2)
    }

    /// Sets the scene's step, and its active region for the scene's impact
    /// speed (so set the speed first).
    pub fn apply(self, spec: &mut ImpactSpec) {
        spec.dt_fraction = self.dt_fraction();
        self.follow_speed(spec);
    }

    /// Decides the active region again for the scene's impact speed, after
    /// the speed of a scene made under this preset has changed (the step,
    /// a fraction of the contact time at `v0`, follows by itself).
    pub fn follow_speed(self, spec: &mut ImpactSpec) {
        spec.active_region = self.active_region(spec.intruder.speed / spec.vb());
    }
}

impl std::str::FromStr for Accuracy {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Accuracy::ALL
            .into_iter()
            .find(|a| a.name() == s)
            .ok_or_else(|| format!("invalid `accuracy` = {s:?}: must be fast, balanced or precise"))
    }
}

impl std::fmt::Display for Accuracy {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_active_region_is_on_only_where_it_was_measured() {
        for a in Accuracy::ALL {
            for (ratio, on) in [
                (1e-3, false),
                (0.099, false),
                (0.1, true),
                (0.5, true),
                (1.0, true),
                (1.01, false),
            ] {
                let mut spec = ImpactSpec::paper_fig3a(100, ratio);
                spec.active_region = Some(0.5);
                a.apply(&mut spec);
                assert_eq!(spec.active_region.is_some(), on, "{a} at {ratio}");
                assert_eq!(spec.dt_fraction, a.dt_fraction());
            }
        }
    }
}
