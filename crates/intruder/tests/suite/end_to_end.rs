//! A small 2D impact end to end: physical sense of the recorded force.

use bed_prep::{BedCache, BedSpec};
use dem_core::{Dim2, Parallelism};
use intruder::{ImpactSpec, StopReason, run_impact};

#[test]
fn small_2d_impact_makes_physical_sense() {
    // The paper's Fig. 3a grains and intruder on a 600-disk bed (28 d wide,
    // ~21 d deep) at v0/v_b = 0.1.
    let bed_spec = BedSpec {
        width: 28.0,
        ..BedSpec::paper_2d(600)
    };
    let dir = std::env::temp_dir().join(format!("intruder-e2e-{}", std::process::id()));
    let cache = BedCache::new(&dir);
    let (bed, _) = cache
        .get_or_make::<Dim2>(&bed_spec, Parallelism::Threads(2), |_| {})
        .unwrap();
    let mut spec = ImpactSpec::paper_fig3a(600, 0.1);
    spec.bed = bed_spec;
    let rec = run_impact(&spec, &bed, Parallelism::Threads(2)).unwrap();
    let peak = rec.peak.expect("the intruder must touch the bed");
    eprintln!(
        "F_max = {:.4} (raw) {:.4} (smoothed), Mg = {:.4}, t_max = {:.4} / {:.4}, stop {:?}, {} steps, momentum residual {:.2e}",
        peak.f_max_raw,
        peak.f_max_smooth,
        rec.weight,
        peak.t_max_raw,
        peak.t_max_smooth,
        rec.stop,
        rec.samples.len(),
        rec.momentum_residual()
    );
    // Velocity Verlet integrates the intruder's momentum with the trapezoid
    // rule over the recorded forces: the balance holds to rounding.
    assert!(
        rec.momentum_residual().abs() < 1e-9,
        "{}",
        rec.momentum_residual()
    );
    // At v0/v_b = 0.1 the peak force is far above the weight: here
    // M g/(K D) = 2.8e-3, while the paper's Fig. 3a has F_max/(K D) ≈ 0.03 at
    // this speed, an order of magnitude above its M g plateau.
    assert!(
        peak.f_max_raw > 5.0 * rec.weight,
        "F_max {} vs Mg {}",
        peak.f_max_raw,
        rec.weight
    );
    assert!(peak.f_max_smooth > 5.0 * rec.weight);
    assert!(peak.t_max_raw > 0.0 && peak.t_max_smooth > 0.0);
    assert!(peak.f_max_smooth <= peak.f_max_raw);
    assert_ne!(
        rec.stop,
        StopReason::Cap,
        "the peak should be resolved before the cap"
    );
    // Bitwise reproducible at another thread count.
    let again = run_impact(&spec, &bed, Parallelism::Threads(1)).unwrap();
    assert!(again.samples == rec.samples);

    // A separate intruder law equal to the grains' changes nothing (the
    // grain–intruder contact time is longer than the grain–grain one, so
    // dt stays), bitwise.
    let mut same = spec.clone();
    same.intruder.law = Some(spec.bed.law);
    let split = run_impact(&same, &bed, Parallelism::Threads(2)).unwrap();
    assert_eq!(split.dt, rec.dt);
    assert!(split.samples == rec.samples);
    // A 10× stiffer intruder: the grain–intruder contact, m_eff ≈ m and
    // stiffness 10 K, is now the shortest, t_c = π sqrt(m_eff/(10 K)) vs
    // π sqrt((m/2)/K) between grains: dt shrinks by sqrt(2 m_eff/(10 m)).
    let mut stiff = spec.clone();
    stiff.intruder.law = Some(contact_laws::LawSpec {
        modulus: 10.0 * spec.bed.law.modulus,
        ..spec.bed.law
    });
    let hard = run_impact(&stiff, &bed, Parallelism::Threads(2)).unwrap();
    let m = bed
        .particles
        .masses()
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let big = spec.intruder_mass();
    let expected = (2.0 * (m * big / (m + big)) / (10.0 * m)).sqrt();
    // Damping stretches both contact times by nearly the same factor (the
    // dashpot is per unit effective mass): 2 % covers the difference.
    assert!(
        (hard.dt / rec.dt / expected - 1.0).abs() < 0.02,
        "dt ratio {} vs {expected}",
        hard.dt / rec.dt
    );
    assert!(hard.momentum_residual().abs() < 1e-9);
    assert!(hard.samples != rec.samples);
    let _ = std::fs::remove_dir_all(dir);
}
