//! Our laws as LAMMPS commands: the `pair_style` / `pair_coeff` lines that
//! give the same forces (LAMMPS GRANULAR package, 2021 and later).
//!
//! With `kn` LAMMPS's normal stiffness, `a = sqrt(δ R_eff)` the contact
//! radius, `x_γt` LAMMPS's tangential dashpot as a multiple of the normal
//! one, and our fields as in [`LawSpec`]:
//!
//! | our law | LAMMPS | mapping |
//! |---|---|---|
//! | 2D Hookean, `viscous`, `μ = 0` | `pair_style gran/hooke K NULL γ_n 0 0 0` | `kn = K` |
//! | 2D Hookean, `viscous`, `linear` | `pair_style gran/hooke/history K κK γ_n γ_t μ 1` | `kt = κ kn` |
//! | 3D Hertz, `hertz-viscous`, `linear` or `μ = 0` | `pair_style gran/hertz/history 2E* 2κE* γ_n γ_t μ 1` | `kn = 2E*` (`f = kn a δ`) |
//! | 3D Hertz, `viscous` | `pair_coeff * * hertz 2E* γ_n damping mass_velocity tangential …` | `η_n = γ_n m_eff` |
//! | 3D Hertz, `restitution` | `pair_coeff * * hertz 2E* e_L damping tsuji tangential …` | `e_L` with LAMMPS's polynomial `β(e_L)` = our `β(e)` ([`RestitutionDashpot::lammps_tsuji`]) |
//! | 2D Hookean, `restitution` | `pair_coeff * * hooke K e_L damping tsuji tangential …` | as above |
//! | `linear` with Hertz (`pair granular`) | `tangential mindlin 2κE* x_γt μ` | `k_t a = κ f_el/δ`; `x_γt = γ_t/γ_n` |
//! | `linear` with Hookean (`pair granular`) | `tangential linear_history κK x_γt μ` | `x_γt = γ_t/γ_n` |
//! | `mindlin` | `tangential mindlin 8G* x_γt μ` | `G*` of [`crate::Mindlin`], `x_γt` = our `tangential_damping`; on sliding exact with `convention = "lammps"` |
//! | `μ = 0`, no rolling (`pair granular`) | `tangential linear_nohistory 0 0` | — |
//! | `rolling = { stiffness, damping, mu }` | `rolling sds k_r γ_r μ_r` | number for number |
//!
//! `pair granular` needs `comm_modify vel yes`. The rows are checked
//! numerically in `tests/lammps_table.rs`: a pair at a fixed overlap and
//! velocity, first step of its history, gives the force LAMMPS's formulas
//! give, to rounding. `cargo xtask lammps-laws` runs the same pairs in
//! LAMMPS itself (29 Sep 2021, Debian's build): on 2026-12-16 every row's
//! force agreed to 1.3e-15 relative, and so did the torques of the
//! `pair granular` rows (rolling included).
//!
//! **No LAMMPS equivalent** ([`lammps_pair`] refuses with the reason):
//! - `α` other than 1 and 3/2 (LAMMPS has no power-law normal model);
//! - 3D Hookean (our spring `E* d_ij` depends on the pair; LAMMPS's `kn`
//!   does not) and 2D Hertz (`K d (δ/d)^{3/2}`, likewise) — exact only for
//!   one pair diameter, which [`lammps_pair`] does not assume;
//! - a tangential dashpot with no normal dashpot to be a multiple of
//!   (`γ_t > 0` with `γ_n = 0`), or `γ_t > 0` with the restitution dashpot.
//!
//! **Where the forms differ, and the check avoids it.** LAMMPS caps friction
//! at `μ |f_n|`, we at `μ max(f_n, 0)` (they differ only while a damped
//! contact is attractive); on sliding LAMMPS sets the spring so that
//! `k_t ξ + η_t v_t` is the capped force, we scale force and spring by one
//! factor; LAMMPS brings a body's spin into `v_t` at its full radius `r`, we
//! at the contact point `r − δ/2` ([`crate::Convention`]). A `mindlin` law
//! with `convention = "lammps"` takes all three of LAMMPS's choices, so its
//! sliding and spinning contacts match too (`cargo xtask lammps-laws` checks
//! a spinning pair under both conventions). The torque's lever arm is
//! `r − δ/2` in `pair granular` and ours, `r` in the `gran/*` styles (their
//! torques differ by `δ/2r`, 1 % in the check).

use crate::damping::RestitutionDashpot;
use crate::error::ParameterError;
use crate::spec::{DampingForm, LawSpec, NormalKind, TangentialForm};
use crate::tangential::Mindlin;

/// The LAMMPS commands of a law.
#[derive(Clone, Debug, PartialEq)]
pub struct LammpsPair {
    /// The `pair_style` line.
    pub pair_style: String,
    /// The `pair_coeff` line.
    pub pair_coeff: String,
}

/// Why a law has no LAMMPS equivalent.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum NoLammpsEquivalent {
    /// The spec itself is invalid.
    #[error(transparent)]
    Invalid(#[from] ParameterError),
    /// The law is valid but LAMMPS cannot give its forces.
    #[error("no LAMMPS equivalent: {0}")]
    Unmatched(&'static str),
}

/// LAMMPS's `e` whose `damping tsuji` polynomial gives `beta` (bisection on
/// `[0, 1]`, where the polynomial falls from 1.2728 to ~0).
pub fn lammps_tsuji_restitution(beta: f64) -> f64 {
    let poly = |e: f64| RestitutionDashpot::lammps_tsuji(e.max(1e-300)).map_or(0.0, |d| d.beta);
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if poly(mid) > beta {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The LAMMPS commands for `spec` in `dimension` (2 or 3), or why there are
/// none.
///
/// ```
/// use contact_laws::LawSpec;
/// use contact_laws::lammps::lammps_pair;
/// let hm = LawSpec::hertz_mindlin(1.0e4, 0.6, 0.5, 0.3);
/// let l = lammps_pair(&hm, 3)?;
/// assert_eq!(l.pair_style, "pair_style granular");
/// assert!(l.pair_coeff.starts_with("pair_coeff * * hertz 20000 "));
/// assert!(l.pair_coeff.contains("damping tsuji tangential mindlin"));
/// # Ok::<(), contact_laws::lammps::NoLammpsEquivalent>(())
/// ```
pub fn lammps_pair(spec: &LawSpec, dimension: usize) -> Result<LammpsPair, NoLammpsEquivalent> {
    use NoLammpsEquivalent::Unmatched;
    spec.validate()?;
    let kind = spec.normal_kind();
    let kn = match (kind, dimension) {
        (NormalKind::Hookean, 2) => spec.modulus,
        (NormalKind::Hertzian, 3) => 2.0 * spec.modulus,
        (NormalKind::PowerLaw, _) => {
            return Err(Unmatched(
                "LAMMPS has no power-law normal model (alpha must be 1 or 1.5)",
            ));
        }
        (NormalKind::Hookean, _) => {
            return Err(Unmatched(
                "a 3D Hookean spring E* d_ij depends on the pair; LAMMPS's kn does not",
            ));
        }
        (NormalKind::Hertzian, _) => {
            return Err(Unmatched(
                "a 2D Hertz law K d (d/d_ij)^1.5 depends on the pair; LAMMPS's kn does not",
            ));
        }
    };
    let hertz = kind == NormalKind::Hertzian;
    let frictional = spec.mu > 0.0;
    let rolling = spec.rolling;
    let linear = spec.tangential == TangentialForm::Linear;
    // The hard-wired styles first: they are what LAMMPS runs fastest.
    if rolling.is_none() && (linear || !frictional) {
        let kt = spec.stiffness_ratio * kn;
        let (g, gt, mu) = (spec.gamma_n, spec.gamma_t, spec.mu);
        let style = match (kind, spec.damping) {
            (NormalKind::Hookean, DampingForm::Viscous) if !frictional => {
                Some(format!("pair_style gran/hooke {kn} NULL {g} 0 0 0"))
            }
            (NormalKind::Hookean, DampingForm::Viscous) => Some(format!(
                "pair_style gran/hooke/history {kn} {kt} {g} {gt} {mu} 1"
            )),
            (NormalKind::Hertzian, DampingForm::HertzViscous) => Some(format!(
                "pair_style gran/hertz/history {kn} {kt} {g} {gt} {mu} 1"
            )),
            _ => None,
        };
        if let Some(pair_style) = style {
            return Ok(LammpsPair {
                pair_style,
                pair_coeff: "pair_coeff * *".into(),
            });
        }
    }
    let normal = if hertz { "hertz" } else { "hooke" };
    let (damp_coeff, damping) = match spec.damping {
        DampingForm::Viscous => (spec.gamma_n, "mass_velocity"),
        DampingForm::HertzViscous => (spec.gamma_n, "viscoelastic"),
        DampingForm::Restitution => (
            lammps_tsuji_restitution(spec.restitution_dashpot()?.beta),
            "tsuji",
        ),
    };
    // x_γt: the tangential dashpot as a multiple of the normal one.
    let ratio_of_gamma_t = || -> Result<f64, NoLammpsEquivalent> {
        if spec.gamma_t == 0.0 {
            Ok(0.0)
        } else if spec.damping == DampingForm::Restitution {
            Err(Unmatched(
                "gamma_t > 0 with the restitution dashpot (LAMMPS's tangential dashpot is a multiple of the normal one)",
            ))
        } else if spec.gamma_n == 0.0 {
            Err(Unmatched(
                "gamma_t > 0 with gamma_n = 0 (nothing to be a multiple of)",
            ))
        } else {
            Ok(spec.gamma_t / spec.gamma_n)
        }
    };
    let tangential = if !frictional && rolling.is_none() {
        "tangential linear_nohistory 0 0".to_string()
    } else {
        match spec.tangential {
            TangentialForm::Linear if hertz => format!(
                "tangential mindlin {} {} {}",
                spec.stiffness_ratio * kn,
                ratio_of_gamma_t()?,
                spec.mu
            ),
            TangentialForm::Linear => format!(
                "tangential linear_history {} {} {}",
                spec.stiffness_ratio * kn,
                ratio_of_gamma_t()?,
                spec.mu
            ),
            TangentialForm::Mindlin => {
                let g = Mindlin::shear_modulus_of(spec.modulus, spec.poisson.unwrap_or(0.3));
                format!(
                    "tangential mindlin {} {} {}",
                    8.0 * g,
                    spec.tangential_damping.unwrap_or(0.0),
                    spec.mu
                )
            }
        }
    };
    let rolling = rolling.map_or(String::new(), |r| {
        format!(" rolling sds {} {} {}", r.stiffness, r.damping, r.mu)
    });
    Ok(LammpsPair {
        pair_style: "pair_style granular".into(),
        pair_coeff: format!(
            "pair_coeff * * {normal} {kn} {damp_coeff} damping {damping} {tangential}{rolling}"
        ),
    })
}
