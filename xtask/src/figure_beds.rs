//! The beds of the figure set by name, for the tools that make or time
//! them (`cargo xtask beds`, `active`, `tradeoff`); the study files in
//! `studies/` hold the same beds as data, and a test checks that they
//! agree.

use bed_prep::{BedSpec, Preparation};
use contact_laws::{Dim2, LawSpec, Space};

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

/// The spec of bed `name` (`quick`: a few hundred grains).
pub fn spec(name: &str, quick: bool) -> Result<BedSpec, String> {
    let parts: Vec<&str> = name.split(':').collect();
    match parts.as_slice() {
        ["2d", mu, alpha] => {
            let mu: f64 = mu.trim_start_matches("mu=").parse().map_err(|_| "bad mu")?;
            let alpha: f64 = alpha
                .trim_start_matches("alpha=")
                .parse()
                .map_err(|_| "bad alpha")?;
            bed_2d(mu, alpha, 785.0, 0.1, quick)
        }
        [size, how] => {
            let n = match (*size, quick) {
                (_, true) => 1_500,
                ("3d20k", false) => 20_000,
                ("3d100k", false) => 100_000,
                _ => return Err(format!("unknown bed {name:?}")),
            };
            let mut s = BedSpec::paper_3d(n);
            match *how {
                "direct" => {}
                "frictionless" => s.protocol.prepare = Preparation::Frictionless,
                // 2 × 2 copies of a bed a quarter the size (`protocol.tile`),
                // in the same box.
                "tiled" if s.grains.is_multiple_of(4) => s.protocol.tile = 2,
                _ => return Err(format!("unknown preparation in {name:?}")),
            }
            Ok(s)
        }
        _ => Err(format!("unknown bed {name:?}")),
    }
}
