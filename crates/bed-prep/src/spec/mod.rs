//! [`BedSpec`]: everything that determines a bed, as plain serialisable
//! data. Two equal specifications give bitwise-identical beds, so the
//! specification (with the bed-format version) is the cache key.

use contact_laws::LawSpec;
use serde::{Deserialize, Serialize};

/// Grain diameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SizeDistribution {
    /// `round(N · small_fraction)` grains of `diameter`, the rest of
    /// `ratio · diameter`, in random order (default: half d, half 1.4 d).
    Bidisperse {
        /// Small diameter (> 0).
        diameter: f64,
        /// Large/small diameter ratio (≥ 1).
        ratio: f64,
        /// Fraction of small grains by number, in [0, 1].
        small_fraction: f64,
    },
    /// Uniform in `[d (1 − spread), d (1 + spread)]`.
    Spread {
        /// Mean diameter (> 0).
        diameter: f64,
        /// Relative half-width, in [0, 1).
        spread: f64,
    },
    /// Exactly these diameters, cycled if fewer than the grains.
    List {
        /// Diameters (each > 0, at least one).
        diameters: Vec<f64>,
    },
}

impl Default for SizeDistribution {
    fn default() -> Self {
        SizeDistribution::Bidisperse {
            diameter: 1.0,
            ratio: 1.4,
            small_fraction: 0.5,
        }
    }
}

impl SizeDistribution {
    /// The smallest diameter it can give, `d` of the groups (`D/d`, the
    /// overlap in units of `d`).
    ///
    /// ```
    /// use bed_prep::SizeDistribution;
    /// assert_eq!(SizeDistribution::default().smallest(), 1.0);
    /// let spread = SizeDistribution::Spread { diameter: 2.0, spread: 0.25 };
    /// assert_eq!(spread.smallest(), 1.5);
    /// ```
    pub fn smallest(&self) -> f64 {
        match self {
            SizeDistribution::Bidisperse {
                diameter, ratio, ..
            } => diameter * ratio.min(1.0),
            SizeDistribution::Spread { diameter, spread } => diameter * (1.0 - spread),
            SizeDistribution::List { diameters } => {
                diameters.iter().copied().fold(f64::INFINITY, f64::min)
            }
        }
    }
}

/// How the container is closed sideways (the bottom is always a wall).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sides {
    /// Plane side walls, with the grains' contact law.
    Walls,
    /// Periodic horizontal axes.
    #[default]
    Periodic,
}

/// The loose initial placement, before settling.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Placement {
    /// A square/cubic lattice of spacing 1.05 × largest diameter, each grain
    /// jittered inside its site.
    #[default]
    Lattice,
    /// Random sequential addition without overlap in a column at packing
    /// fraction 0.35 (2D) or 0.25 (3D).
    Random,
}

/// The settling protocol and its static criterion.
///
/// Units: `t_g = sqrt(d̄/g)`, with `d̄` the mean diameter and `g` the bed's
/// gravity (`prep_gravity` while it applies). Phases:
/// 1. *fall* under `prep_gravity` (or `gravity`) with no drag, for twice
///    the free-fall time of the top of the initial column;
/// 2. *damp*: background drag `drag / t_g` until the static criterion of
///    phase 5 holds with each of its three thresholds multiplied by
///    `damp_factor` — so the drag stays on until the column has stopped
///    rearranging, not merely slowed down (a deep frictional column released
///    while still creeping under drag speeds up again once the drag is gone);
/// 3. *ramp* (only if `prep_gravity` differs from `gravity`): gravity moves
///    linearly to `gravity` over `ramp_time` `t_g`, drag still on (a sudden
///    change releases stored elastic energy and can fluidise the bed), then
///    the drag `drag / t_g` at the bed's gravity is held until the damp
///    criterion holds again: the ramp leaves the column ringing in its
///    slowest mode, a velocity ∝ height that contact dashpots damp only
///    through the relative velocity of neighbours (a 240-row α = 2 column
///    released at once kept 1e-2 m̄ g d̄ per grain for 200,000 steps);
/// 4. *release*: the drag halves every 2 `t_g` down to 1/1000 and is then
///    switched off — or as soon as the static criterion holds under the
///    drag left (the drag force is then below the criterion's bound);
/// 5. *verify*: no drag; every 50 steps the static criterion is checked,
///    and it must hold at `verify_checks` consecutive checks (a bed that
///    passes once, by a margin of zero, as the 100,000-sphere bed of the
///    fourth session did, is not taken) —
///    kinetic energy per grain < `kinetic_threshold` · m̄ g d̄, largest speed
///    of the load-bearing grains (touching at least D bodies)
///    < `speed_threshold` · sqrt(g d̄), largest speed of the rattlers (fewer
///    than D contacts) < `rattler_speed_threshold` · sqrt(g d̄), and
///    force-balance residual Σ|F_i + m_i g| / Σ m_i g < `force_threshold`.
///
/// Why rattlers have a bound of their own: a grain on fewer than D contacts
/// carries no load, and one resting on two neighbours in 3D can roll along
/// the groove between them for a long time, since rolling leaves no
/// relative velocity at the contacts for the dashpots to damp and the model
/// has no rolling resistance (seen in the 20,000- and 100,000-sphere beds:
/// a static bulk, force residual below 1e-5, and one grain on 2 contacts
/// still moving at 1e-3 to 3e-3 sqrt(g d̄)). The
/// default rattler bound, 1e-2 sqrt(g d̄), keeps such a grain's
/// displacement before the force peak below the bed's overlaps: in the
/// paper's 3D scene (E* = 1e4 ρ_g g d̄, D = 10 d̄, v0/v_b = 0.1) t_max is
/// 0.15–0.28 sqrt(d̄/g), so a rattler moves < 3e-3 d̄, against Hertz
/// overlaps (ρ_g g h/E*)^(2/3) d̄ ≈ 2e-3 to 2e-2 d̄ at depths h of 1 to
/// 20 d̄; faster impacts peak sooner. The kinetic criterion still counts
/// every grain.
///
/// **Preparation** (`prepare`). `direct`: the phases above under the bed's
/// own law. `frictionless`: the phases above with friction (and rolling
/// resistance) off — no tangential springs to ring, no spin, about half the
/// cost of a frictional step — then the bed's law switched on and the
/// static criterion verified under it. A static frictionless packing stays
/// static under friction: the tangential springs start at zero and only a
/// slip would load them. It is a different packing, though (denser, more
/// contacts): the cache key holds the choice, and `xtask beds` measures
/// what it changes in an impact.
///
/// If `max_steps` run out first, preparation fails with the numbers reached.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Protocol {
    /// Time step as a fraction of the smallest binary contact time (0, 0.2].
    pub dt_fraction: f64,
    /// Gravity to settle under before ramping to the bed's gravity (> 0).
    pub prep_gravity: Option<f64>,
    /// Duration of the gravity ramp, in `t_g` (> 0).
    pub ramp_time: f64,
    /// Drag rate during the damp phase, in `1/t_g` (> 0).
    pub drag: f64,
    /// The damp phase ends when the static criterion holds with its
    /// thresholds multiplied by this (≥ 1).
    pub damp_factor: f64,
    /// Kinetic energy per grain, in `m̄ g d̄` (> 0).
    pub kinetic_threshold: f64,
    /// Largest speed of a load-bearing grain, in `sqrt(g d̄)` (> 0).
    pub speed_threshold: f64,
    /// Largest speed of a rattler, in `sqrt(g d̄)` (≥ `speed_threshold`).
    pub rattler_speed_threshold: f64,
    /// Force-balance residual (> 0).
    pub force_threshold: f64,
    /// Step budget (≥ 1).
    pub max_steps: u64,
    /// Consecutive checks (50 steps apart) the static criterion must hold
    /// at in the verify phase (≥ 1).
    pub verify_checks: u32,
    /// How the packing is made (see the type's docs).
    pub prepare: Preparation,
    /// Lateral tiling (≥ 1; default 1, no tiling): a bed of `grains` in
    /// `width × depth` made as `tile` (2D) or `tile × tile` (3D) copies of
    /// a settled periodic bed of `grains / tile^(D−1)` grains in
    /// `width/tile × depth/tile` with the same seed and protocol, then
    /// verified under the law. See [`crate::tile`]. Needs periodic sides.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub tile: u32,
}

fn one() -> u32 {
    1
}

fn is_one(v: &u32) -> bool {
    *v == 1
}

/// How a frictional bed's packing is made (see [`Protocol`]).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Preparation {
    /// Settled under the bed's own law.
    #[default]
    Direct,
    /// Settled without friction, then the bed's law switched on.
    Frictionless,
}

impl Default for Protocol {
    fn default() -> Self {
        Self {
            dt_fraction: 1.0 / 50.0,
            prep_gravity: None,
            ramp_time: 50.0,
            drag: 2.0,
            damp_factor: 1.0,
            kinetic_threshold: 1e-8,
            speed_threshold: 1e-3,
            rattler_speed_threshold: 1e-2,
            force_threshold: 1e-3,
            max_steps: 10_000_000,
            verify_checks: 3,
            prepare: Preparation::Direct,
            tile: 1,
        }
    }
}

/// Everything that determines a bed.
///
/// ```
/// use bed_prep::BedSpec;
/// let spec = BedSpec::paper_2d(400);
/// spec.validate()?;
/// assert_eq!(spec.dimension, 2);
/// # Ok::<(), bed_prep::BedError>(())
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BedSpec {
    /// 2 (disks) or 3 (spheres).
    pub dimension: u8,
    /// Number of grains (≥ 1). For a bed read from a `file`: absent (0), or
    /// the file's count.
    #[serde(default)]
    pub grains: usize,
    /// Horizontal extent along x (> 0). For a `file` bed: absent (0), or the
    /// file's box.
    #[serde(default)]
    pub width: f64,
    /// Horizontal extent along y in 3D (> 0; ignored in 2D).
    #[serde(default)]
    pub depth: f64,
    /// Side walls or periodic sides.
    #[serde(default)]
    pub sides: Sides,
    /// Grain diameters.
    #[serde(default)]
    pub sizes: SizeDistribution,
    /// Mass per area σ_g (2D) or per volume ρ_g (3D) (> 0).
    pub density: f64,
    /// Grain–grain (and grain–wall) contact law.
    pub law: LawSpec,
    /// Gravitational acceleration of the finished bed (> 0), along −y (2D)
    /// or −z (3D).
    pub gravity: f64,
    /// Seed of the portable RNG (PCG-64) used for sizes and placement
    /// (default 1).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Initial placement.
    #[serde(default)]
    pub placement: Placement,
    /// Settling protocol.
    #[serde(default)]
    pub protocol: Protocol,
    /// A LAMMPS data file to take the grains from instead of generating
    /// them (see [`crate::from_file`]; a relative path is resolved by the
    /// caller, e.g. against the scene file's folder).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// The floor's height in the file's coordinates (`file` beds only;
    /// default: the box's lower vertical bound).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floor: Option<f64>,
    /// Relax a `file` bed that is not static under this law (damped, then
    /// verified with the protocol's static criterion) instead of refusing it.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub relax: bool,
    /// How a `file` bed is checked before an impact
    /// ([`crate::from_file::FileCheck`]): static by the protocol's
    /// criterion (the default), or taken as it is.
    #[serde(
        default,
        skip_serializing_if = "crate::from_file::FileCheck::is_static"
    )]
    pub check: crate::from_file::FileCheck,
    /// FNV-1a-64 of the `file`'s bytes, recorded when it is read; a spec
    /// that gives one refuses a file that has changed since.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file_fnv: Option<String>,
}

fn default_seed() -> u64 {
    1
}

mod validate;

impl BedSpec {
    /// The paper's 2D bed: `n` bidisperse disks (d = 1, 1.4), σ_g = 1,
    /// K = 785, frictionless Hookean, e_n = 0.5 for two small grains,
    /// g = 0.1, periodic sides, width chosen for a bed about as deep as wide
    /// (√(1.3 n) for the 10,000-disk bed: 114 d).
    pub fn paper_2d(n: usize) -> Self {
        let m = <contact_laws::Dim2 as contact_laws::Space>::ball_measure(1.0);
        let law = LawSpec::from_restitution::<contact_laws::Dim2>(
            785.0,
            1.0,
            0.5,
            0.0,
            1.0,
            0.5 * m,
            1.0,
        )
        .expect("valid constants");
        Self {
            dimension: 2,
            grains: n,
            width: (1.3 * n as f64).sqrt().round().max(8.0),
            depth: 0.0,
            sides: Sides::Periodic,
            sizes: SizeDistribution::default(),
            density: 1.0,
            law,
            gravity: 0.1,
            seed: 1,
            placement: Placement::Lattice,
            protocol: Protocol::default(),
            file: None,
            floor: None,
            relax: false,
            check: Default::default(),
            file_fnv: None,
        }
    }

    /// A 3D bed of `n` bidisperse spheres (d = 1, 1.4), ρ_g = 1, E* = 1e4,
    /// frictional (μ = 0.5) Hertzian, e_n = 0.5 for two small grains at
    /// speed 1, g = 1 (prestress ρ g d/E* = 1e-4, close to the 2D scene's),
    /// periodic sides, a square base about twice as wide as deep.
    ///
    /// The tangential dashpot is `γ_t = γ_n/2`, LAMMPS's value when its
    /// granular pair styles are given `gamma_t = NULL`. Without it the
    /// tangential springs of a deep frictional bed ring undamped and a
    /// 100,000-sphere bed never meets the static criterion (it lingered at
    /// a max speed of 4e-3 sqrt(g d) for 100,000 steps; see BENCHMARKS.md).
    pub fn paper_3d(n: usize) -> Self {
        let m = <contact_laws::Dim3 as contact_laws::Space>::ball_measure(1.0);
        let mut law = LawSpec::from_restitution::<contact_laws::Dim3>(
            1.0e4,
            1.5,
            0.5,
            0.5,
            1.0,
            0.5 * m,
            1.0,
        )
        .expect("valid constants");
        law.gamma_t = 0.5 * law.gamma_n;
        let width = (2.0 * n as f64).powf(1.0 / 3.0).round().max(8.0);
        Self {
            dimension: 3,
            grains: n,
            width,
            depth: width,
            sides: Sides::Periodic,
            sizes: SizeDistribution::default(),
            density: 1.0,
            law,
            gravity: 1.0,
            seed: 1,
            placement: Placement::Lattice,
            protocol: Protocol::default(),
            file: None,
            floor: None,
            relax: false,
            check: Default::default(),
            file_fnv: None,
        }
    }

    /// Horizontal extents: `[width]` (2D) or `[width, depth]` (3D).
    pub fn horizontal(&self) -> Vec<f64> {
        if self.dimension == 2 {
            vec![self.width]
        } else {
            vec![self.width, self.depth]
        }
    }
}
