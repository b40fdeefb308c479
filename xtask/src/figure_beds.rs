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

#[cfg(test)]
mod tests {
    use super::*;
    use experiment::study::{Scale, Study};

    fn study(name: &str, scale: Scale) -> Study {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        Study::read(&root.join(format!("studies/{name}.toml")), scale).unwrap()
    }

    /// The named beds are the beds the study files run on, at both scales
    /// (one fact in two forms: a change to either shows here).
    #[test]
    fn the_named_beds_are_the_study_files_beds() {
        for (scale, quick) in [(Scale::Full, false), (Scale::Quick, true)] {
            let fig3a = study("fig3a", scale);
            let pairs = [
                (0.0, 1.0),
                (0.1, 1.0),
                (0.5, 1.0),
                (1.0, 1.0),
                (0.0, 1.5),
                (0.0, 2.0),
            ];
            for (series, (mu, alpha)) in fig3a.series.iter().zip(pairs) {
                let name = format!("2d:mu={mu}:alpha={alpha}");
                assert_eq!(series.scenes[0].bed, spec(&name, quick).unwrap(), "{name}");
            }
            let fig4cd = study("fig4cd", scale);
            assert_eq!(
                fig4cd.series[0].scenes[0].bed,
                spec("3d20k:direct", quick).unwrap()
            );
            let fig4ab = study("fig4ab", scale);
            for series in &fig4ab.series {
                let b = &series.scenes[0].bed;
                assert_eq!(*b, bed_2d(0.0, 1.0, b.law.modulus, 0.1, quick).unwrap());
            }
        }
    }

    #[test]
    fn bed_names_are_checked() {
        assert!(
            spec("3d20k:sideways", false)
                .unwrap_err()
                .contains("unknown preparation")
        );
        assert!(spec("4d", false).unwrap_err().contains("unknown bed"));
        assert!(spec("2d:mu=x:alpha=1", false).is_err());
    }
}
