//! The paper's dimensionless groups: the one definition.
//!
//! With grain modulus `E*` (2D: the stiffness per length `K = E* w`) and
//! grain density `ρ_g` (2D: mass per area `σ_g = ρ_g w`), the bulk speed is
//! `v_b = sqrt(E*/ρ_g)` (2D: `sqrt(K/σ_g)`), and for an intruder of
//! diameter `D`:
//!
//! $$ \hat F = \frac{F}{K D}\ (2D), \quad \hat F = \frac{F}{E^* D^2}\ (3D),
//! \quad \hat t = \frac{t\, v_b}{D}, \quad \hat v = \frac{v_0}{v_b}. $$
//!
//! ```
//! use scaling_fit::Groups;
//! // The paper's Fig. 3a scene: K = 785, σ_g = 1, D = 7.
//! let g = Groups::new(2, 785.0, 1.0, 7.0);
//! assert!((g.vb - 785f64.sqrt()).abs() < 1e-12);
//! assert!((g.force(785.0 * 7.0) - 1.0).abs() < 1e-12);
//! ```

use serde::{Deserialize, Serialize};

/// The units of one scene.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Groups {
    /// `v_b = sqrt(E*/ρ_g)`.
    pub vb: f64,
    /// `K D` (2D) or `E* D²` (3D).
    pub force_unit: f64,
    /// `D/v_b`.
    pub time_unit: f64,
}

impl Groups {
    /// The groups of a scene of `dimension` (2 or 3; anything else is taken
    /// as 3) with grain `modulus` (`K` or `E*`), grain `density` (`σ_g` or
    /// `ρ_g`) and intruder `diameter` `D`.
    pub fn new(dimension: u8, modulus: f64, density: f64, diameter: f64) -> Self {
        let vb = Self::bulk_speed(modulus, density);
        let force_unit = if dimension == 2 {
            modulus * diameter
        } else {
            modulus * diameter * diameter
        };
        Self {
            vb,
            force_unit,
            time_unit: diameter / vb,
        }
    }

    /// `v_b = sqrt(modulus/density)`: `sqrt(K/σ_g)` in 2D, `sqrt(E*/ρ_g)`
    /// in 3D.
    pub fn bulk_speed(modulus: f64, density: f64) -> f64 {
        (modulus / density).sqrt()
    }

    /// The force unit's name: `K D` (2D) or `E* D²` (3D).
    pub fn force_unit_name(dimension: u8) -> &'static str {
        if dimension == 2 { "K D" } else { "E* D²" }
    }

    /// The time unit's name.
    pub const TIME_UNIT_NAME: &'static str = "D/v_b";

    /// `F` in units of the force unit.
    pub fn force(&self, f: f64) -> f64 {
        f / self.force_unit
    }

    /// `t` in units of `D/v_b`.
    pub fn time(&self, t: f64) -> f64 {
        t / self.time_unit
    }

    /// `v0/v_b`.
    pub fn speed(&self, v: f64) -> f64 {
        v / self.vb
    }
}

/// 2D: `(F/(K D), t v_b/D, v0/v_b)` with `v_b = sqrt(K/σ_g)`.
pub fn dimensionless_2d(
    force: f64,
    time: f64,
    v0: f64,
    d: f64,
    k: f64,
    sigma: f64,
) -> (f64, f64, f64) {
    let g = Groups::new(2, k, sigma, d);
    (g.force(force), g.time(time), g.speed(v0))
}

/// 3D: `(F/(E* D²), t v_b/D, v0/v_b)` with `v_b = sqrt(E*/ρ_g)`.
pub fn dimensionless_3d(
    force: f64,
    time: f64,
    v0: f64,
    d: f64,
    e_star: f64,
    rho: f64,
) -> (f64, f64, f64) {
    let g = Groups::new(3, e_star, rho, d);
    (g.force(force), g.time(time), g.speed(v0))
}
