//! Regression: an impact at `v0 = v_b`, the top of the paper's
//! speed range, stopped on the old 0.5 d overlap limit. Under the default
//! stability monitor it must run to the end of its early stage, with
//! finite samples, momentum balanced and energy bounded by the input.
//!
//! The default scene's physics (the paper's Fig. 3a: K = 785, σ_g = 1,
//! D = 7, σ_i = 4, g = 0.1, μ = 0, α = 1) on a 600-disk bed instead of
//! 10,000, so that it takes seconds: the overlaps at the intruder are set by
//! `v0/v_b` and the grains next to it, not by the bed's size.

use bed_prep::{BedCache, BedSpec};
use dem_core::{Dim2, Parallelism};
use intruder::{ImpactError, ImpactSpec, StopReason, run_impact};

#[test]
fn an_impact_at_v0_equal_to_vb_completes_under_the_default_limits() {
    let bed_spec = BedSpec {
        width: 28.0,
        ..BedSpec::paper_2d(600)
    };
    let dir = std::env::temp_dir().join(format!("intruder-fast-{}", std::process::id()));
    let cache = BedCache::new(&dir);
    let (bed, _) = cache
        .get_or_make::<Dim2>(&bed_spec, Parallelism::Threads(2), |_| {})
        .unwrap();
    let mut spec = ImpactSpec::paper_fig3a(600, 1.0);
    spec.bed = bed_spec;
    let rec = run_impact(&spec, &bed, Parallelism::Threads(2)).unwrap();
    let peak = rec.peak.expect("the intruder touches the bed");
    eprintln!(
        "v0 = v_b: stop {:?}, {} steps, largest overlap {:.3} d, F_max/(K D) = {:.4}, raw/smoothed {:.3}, t_max v_b/D = {:.4}, early end {:?}",
        rec.stop,
        rec.samples.len(),
        rec.max_overlap,
        peak.f_max_raw / (785.0 * 7.0),
        peak.f_max_raw / peak.f_max_smooth,
        peak.t_max_raw * rec.vb / 7.0,
        peak.early_end_by
    );
    assert!(matches!(rec.stop, StopReason::Depth | StopReason::Relaxed));
    assert!(
        rec.samples
            .iter()
            .all(|s| s.force.is_finite() && s.height.is_finite() && s.velocity.is_finite())
    );
    // The paper: overlaps approach a grain size near v_b, so they pass the
    // old 0.5 limit but stay below a pass-through (1).
    assert!(rec.max_overlap > 0.0 && rec.max_overlap < 1.0);
    // Momentum: the trapezoid balance of velocity Verlet, to rounding.
    assert!(rec.momentum_residual().abs() < 1e-9);
    // The intruder has lost speed to the grains: kinetic energy below input.
    let v_end = rec.samples.last().unwrap().velocity;
    assert!(v_end.abs() < spec.intruder.speed);

    // The same run under the old limit stops as unstable on the overlap,
    // keeping what it recorded: the limit, not the physics, ended it.
    if rec.max_overlap > 0.5 {
        let mut old = spec.clone();
        old.max_overlap = 0.5;
        match run_impact(&old, &bed, Parallelism::Threads(2)) {
            Err(ImpactError::Unstable { partial, .. }) => {
                assert!(!partial.samples.is_empty());
                assert!(partial.samples.len() < rec.samples.len());
            }
            other => panic!("expected the 0.5 limit to stop the run: {other:?}"),
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
