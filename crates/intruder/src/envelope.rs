//! The tested envelope: the scene parameters the extreme-case tests
//! (`tests/suite/extremes.rs`) have shown to integrate soundly, and a
//! check that names each bound a scene crosses.
//!
//! A scene outside the envelope is not refused (it may well be fine); it is
//! warned about, because nothing here has shown that it is. The bounds:
//!
//! | quantity | tested range | what was checked there |
//! |---|---|---|
//! | `v0/v_b` | 1e-4 … 1 | M g plateau; overlaps < d, no pass-through |
//! | intruder/grain modulus | 1 … 1e4 | dt follows the stiffer contact |
//! | `α` | 1 … 2.5 | finite, momentum balanced |
//! | `μ` | 0 … 10 | finite, momentum balanced |
//! | damping ratio ζ (viscous, α = 1) | 0 … 1.002 | undamped to critical; ζ = 4.3 unstable at t_c/50 |
//! | `dt_fraction` | ≤ 1/20 for α ≤ 1.5, ≤ 1/50 above | every extreme case ran at t_c/50, and those with α ≤ 1.5 at t_c/20 (the coarsest preset's step); at α = 2.5, t_c/20 is unstable |
//!
//! With `f = -γ_n m_eff v_n` and `k = E* d^{DIM-2}` for α = 1, the damping
//! ratio of two small grains is $\zeta = \gamma_n / (2\sqrt{k/m_{\rm eff}})$,
//! $m_{\rm eff} = m/2$.

use contact_laws::{DampingForm, LawSpec};

use crate::scene::ImpactSpec;

/// The largest damping ratio the extreme tests ran: 4.65 × the default
/// γ_n (ζ = 0.21545, e = 0.5), just past critical.
const ZETA_TESTED: f64 = 1.002;

/// One bound of the tested envelope that a scene crosses.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvelopeWarning {
    /// The scene field (or derived group) that crosses it.
    pub field: &'static str,
    /// Its value in the scene.
    pub value: f64,
    /// The tested range, as text.
    pub tested: &'static str,
}

impl std::fmt::Display for EnvelopeWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "outside the tested envelope: {} = {:.4e}, tested {} (crates/intruder/tests/suite/extremes.rs; results there are unverified)",
            self.field, self.value, self.tested
        )
    }
}

/// The smallest grain diameter the bed's size distribution allows.
fn smallest_grain_diameter(spec: &ImpactSpec) -> f64 {
    match &spec.bed.sizes {
        bed_prep::SizeDistribution::Bidisperse {
            diameter, ratio, ..
        } => diameter * ratio.min(1.0),
        bed_prep::SizeDistribution::Spread { diameter, spread } => diameter * (1.0 - spread),
        bed_prep::SizeDistribution::List { diameters } => {
            diameters.iter().copied().fold(f64::INFINITY, f64::min)
        }
    }
}

/// ζ of two small grains under a viscous, α = 1 law (`None` otherwise:
/// the extreme tests varied damping only there).
fn damping_ratio(spec: &ImpactSpec, law: &LawSpec) -> Option<f64> {
    if law.damping != DampingForm::Viscous || law.alpha != 1.0 {
        return None;
    }
    let d = smallest_grain_diameter(spec);
    let dim = spec.bed.dimension as i32;
    let m = spec.bed.density
        * if dim == 2 {
            std::f64::consts::PI * d * d / 4.0
        } else {
            std::f64::consts::PI * d * d * d / 6.0
        };
    // ζ = η / (2 sqrt(k m_eff)), with the spring and the dashpot as the law
    // gives them (for α = 1 and a viscous dashpot, at any overlap).
    let (m_eff, overlap) = (0.5 * m, 1e-3 * d);
    let (k, eta) = if dim == 2 {
        (
            law.normal_stiffness::<contact_laws::Dim2>(overlap, d),
            law.normal_dashpot::<contact_laws::Dim2>(overlap, d, m_eff),
        )
    } else {
        (
            law.normal_stiffness::<contact_laws::Dim3>(overlap, d),
            law.normal_dashpot::<contact_laws::Dim3>(overlap, d, m_eff),
        )
    };
    Some(eta / (2.0 * (k * m_eff).sqrt()))
}

/// Each bound of the tested envelope that `spec` crosses (none for the
/// paper's scenes). Call after [`ImpactSpec::validate`].
///
/// ```
/// use intruder::{ImpactSpec, envelope::check};
/// let mut spec = ImpactSpec::paper_fig3a(10_000, 0.1);
/// assert!(check(&spec).is_empty());
/// spec.bed.law.alpha = 3.0;
/// let w = check(&spec);
/// assert_eq!(w[0].field, "bed.law.alpha");
/// ```
pub fn check(spec: &ImpactSpec) -> Vec<EnvelopeWarning> {
    let mut out = Vec::new();
    let mut outside = |field, value: f64, lo: f64, hi: f64, tested| {
        // A relative slack of 1e-9 keeps the tested end points inside.
        if value < lo * (1.0 - 1e-9) || value > hi * (1.0 + 1e-9) {
            out.push(EnvelopeWarning {
                field,
                value,
                tested,
            });
        }
    };
    let grains = &spec.bed.law;
    if spec.active_region.is_some() {
        outside(
            "v0/v_b with the active region",
            spec.intruder.speed / spec.vb(),
            0.1,
            f64::INFINITY,
            "≥ 0.1 (figures/ACTIVE.md; slower, on the plateau, F_max moved by up to 21 %)",
        );
    }
    outside(
        "v0/v_b",
        spec.intruder.speed / spec.vb(),
        1e-4,
        1.0,
        "1e-4 … 1",
    );
    outside("bed.law.alpha", grains.alpha, 1.0, 2.5, "1 … 2.5");
    outside("bed.law.mu", grains.mu, 0.0, 10.0, "0 … 10");
    let alpha = spec
        .intruder
        .law
        .as_ref()
        .map_or(grains.alpha, |l| l.alpha.max(grains.alpha));
    if alpha <= 1.5 {
        outside(
            "dt_fraction",
            spec.dt_fraction,
            0.0,
            1.0 / 20.0,
            "≤ 0.05 (α ≤ 1.5)",
        );
    } else {
        outside(
            "dt_fraction",
            spec.dt_fraction,
            0.0,
            1.0 / 50.0,
            "≤ 0.02 (α > 1.5; t_c/20 was unstable at α = 2.5)",
        );
    }
    if let Some(z) = damping_ratio(spec, grains) {
        outside(
            "bed.law damping ratio ζ",
            z,
            0.0,
            ZETA_TESTED,
            "0 … 1.002 (critical)",
        );
    }
    if let Some(law) = &spec.intruder.law {
        outside(
            "intruder.law.modulus / bed.law.modulus",
            law.modulus / grains.modulus,
            1.0,
            1e4,
            "1 … 1e4",
        );
        outside("intruder.law.alpha", law.alpha, 1.0, 2.5, "1 … 2.5");
        outside("intruder.law.mu", law.mu, 0.0, 10.0, "0 … 10");
        if let Some(z) = damping_ratio(spec, law) {
            outside(
                "intruder.law damping ratio ζ",
                z,
                0.0,
                ZETA_TESTED,
                "0 … 1.002 (critical)",
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_scenes_are_inside_and_each_bound_is_named() {
        let base = ImpactSpec::paper_fig3a(10_000, 0.1);
        assert!(check(&base).is_empty());
        // The default damping (e = 0.5) is ζ = 0.215 (extremes.rs).
        let z = damping_ratio(&base, &base.bed.law).unwrap();
        assert!((z - 0.215).abs() < 0.001, "ζ = {z}");
        for v in [1e-4, 1.0] {
            let mut s = base.clone();
            s.intruder.speed = v * s.vb();
            assert!(check(&s).is_empty(), "{v}: {:?}", check(&s));
        }
        type Change = Box<dyn Fn(&mut ImpactSpec)>;
        let cases: Vec<(&str, Change)> = vec![
            ("v0/v_b", Box::new(|s| s.intruder.speed = 2.0 * s.vb())),
            ("v0/v_b", Box::new(|s| s.intruder.speed = 1e-5 * s.vb())),
            ("bed.law.alpha", Box::new(|s| s.bed.law.alpha = 3.0)),
            ("bed.law.mu", Box::new(|s| s.bed.law.mu = 20.0)),
            ("dt_fraction", Box::new(|s| s.dt_fraction = 0.1)),
            (
                "dt_fraction",
                Box::new(|s| {
                    s.bed.law.alpha = 2.0;
                    s.dt_fraction = 0.05
                }),
            ),
            (
                "bed.law damping ratio ζ",
                Box::new(|s| s.bed.law.gamma_n *= 5.0),
            ),
            (
                "intruder.law.modulus / bed.law.modulus",
                Box::new(|s| {
                    s.intruder.law = Some(LawSpec {
                        modulus: 1e5 * s.bed.law.modulus,
                        ..s.bed.law
                    })
                }),
            ),
        ];
        for (field, change) in cases {
            let mut s = base.clone();
            change(&mut s);
            let w = check(&s);
            assert_eq!(w.len(), 1, "{field}: {w:?}");
            assert_eq!(w[0].field, field);
            assert!(w[0].to_string().contains(field));
        }
        // Every preset is inside on the paper's scene.
        for a in crate::accuracy::Accuracy::ALL {
            let mut s = base.clone();
            a.apply(&mut s);
            s.active_region = None;
            assert!(check(&s).is_empty(), "{a}: {:?}", check(&s));
        }
        // Critical damping (4.65 × the default, extremes.rs) is inside.
        let mut s = base.clone();
        s.bed.law.gamma_n *= 4.65;
        assert!(check(&s).is_empty(), "{:?}", check(&s));
    }
}
