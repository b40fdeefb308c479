//! Stability at the extremes: small systems, seconds
//! each. Every run must end by its stop rule (not as unstable), with finite
//! samples and the intruder's momentum balanced by the recorded forces to
//! rounding (velocity Verlet's trapezoid rule), which a silently broken
//! integration would not give.
//!
//! The envelope these establish, on 300 Fig.-3a disks (D = 4 d), each case
//! at dt = t_c/50, and for α ≤ 1.5 also at t_c/20 (the coarsest preset's
//! step):
//! v0/v_b from 1e-4 to 1; an intruder 1e4 times stiffer than the grains;
//! α = 2.5; μ = 10; normal damping from none (γ_n = 0) to critical
//! (ζ = 1). Beyond (ζ = 4.3) the explicit dashpot goes unstable at
//! dt = t_c/50: the run stops on the energy watch, named as a time step
//! beyond the contacts' stability bound.
//!
//! The envelope is written down in `intruder::envelope`, which warns about a
//! scene outside it.

use bed_prep::{Bed, BedSpec, settle};

use contact_laws::LawSpec;
use dem_core::{Dim2, Parallelism};
use intruder::{ImpactRecord, ImpactSpec, StopReason, run_impact};

fn bed_spec(law: LawSpec) -> BedSpec {
    BedSpec {
        width: 20.0,
        law,
        ..BedSpec::paper_2d(300)
    }
}

fn scene(bed: &BedSpec, speed_ratio: f64) -> ImpactSpec {
    let mut spec = ImpactSpec::paper_fig3a(300, speed_ratio);
    spec.bed = bed.clone();
    spec.intruder.diameter = 4.0;
    spec.intruder.speed = speed_ratio * spec.vb();
    spec
}

/// The steps every extreme case runs at: the default t_c/50 and, for
/// α ≤ 1.5, the coarsest preset's (`--accuracy fast`, t_c/20), so that no
/// preset steps outside the envelope these tests establish. (At α = 2.5,
/// t_c/20 is unstable: the contact time at the impact speed is far longer
/// than that of the bed's resting, deeper contacts.)
fn steps(alpha: f64) -> &'static [f64] {
    if alpha <= 1.5 {
        &[1.0 / 50.0, 1.0 / 20.0]
    } else {
        &[1.0 / 50.0]
    }
}

/// Runs `spec` at each of [`steps`] and checks it.
fn at_each_step(spec: &ImpactSpec, bed: &Bed<Dim2>, what: &str) {
    for &dt in steps(spec.bed.law.alpha) {
        let s = ImpactSpec {
            dt_fraction: dt,
            ..spec.clone()
        };
        let rec = run_impact(&s, bed, Parallelism::Threads(2)).unwrap();
        sound(&rec, &format!("{what}, dt = t_c/{:.0}", 1.0 / dt));
    }
}

fn make(bed: &BedSpec) -> Bed<Dim2> {
    settle::<Dim2>(bed, Parallelism::Threads(2), |_| {}).expect("the bed settles")
}

/// The checks every extreme run must pass.
fn sound(rec: &ImpactRecord, what: &str) {
    assert_ne!(rec.stop, StopReason::Unstable, "{what}");
    assert!(rec.incomplete.is_none(), "{what}: {:?}", rec.incomplete);
    assert!(
        rec.samples
            .iter()
            .all(|s| s.force.is_finite() && s.height.is_finite() && s.velocity.is_finite()),
        "{what}: non-finite sample"
    );
    let m = rec.momentum_residual();
    assert!(m.abs() < 1e-9, "{what}: momentum residual {m:e}");
    assert!(rec.max_overlap < 1.0, "{what}: overlap {}", rec.max_overlap);
    let p = rec.peak.expect("contact");
    eprintln!(
        "{what}: stop {:?}, {} steps, F_max/(M g) = {:.3}, largest overlap {:.3} d",
        rec.stop,
        rec.samples.len(),
        p.f_max_raw / rec.weight,
        rec.max_overlap
    );
}

#[test]
fn the_paper_bed_law_from_v0_1e_4_to_v_b() {
    let bed_spec = bed_spec(BedSpec::paper_2d(300).law);
    let bed = make(&bed_spec);
    for v in [1e-4, 1.0] {
        at_each_step(&scene(&bed_spec, v), &bed, &format!("v0/v_b = {v}"));
        let rec = run_impact(&scene(&bed_spec, v), &bed, Parallelism::Threads(2)).unwrap();
        if v < 1e-3 {
            // The slow impact is the plateau: the bed holds the intruder's
            // weight (the raw peak carries the contact chatter above it:
            // Fig. 3a has it at 1–3 M g at v0/v_b = 1e-3).
            let f = rec.peak.unwrap().f_max_raw / rec.weight;
            assert!((0.8..6.0).contains(&f), "F_max = {f} M g");
        }
    }
}

#[test]
fn contrasts_and_exponents_at_the_edges() {
    // An intruder 1e4 times stiffer than the grains: dt follows the stiffer
    // contact.
    let base = BedSpec::paper_2d(300).law;
    let default_bed = bed_spec(base);
    let bed = make(&default_bed);
    let mut stiff = scene(&default_bed, 0.1);
    stiff.intruder.law = Some(LawSpec {
        modulus: 1e4 * base.modulus,
        ..base
    });
    at_each_step(&stiff, &bed, "intruder 1e4 stiffer");

    // α = 2.5 and μ = 10, each on its own bed.
    for (label, law) in [
        ("α = 2.5", LawSpec { alpha: 2.5, ..base }),
        ("μ = 10", LawSpec { mu: 10.0, ..base }),
    ] {
        let bs = bed_spec(law);
        let bed = match settle::<Dim2>(&bs, Parallelism::Threads(2), |_| {}) {
            Ok(b) => b,
            Err(e) => panic!("{label}: the bed does not settle: {e}"),
        };
        for v in [0.01, 1.0] {
            at_each_step(&scene(&bs, v), &bed, &format!("{label}, v0/v_b = {v}"));
        }
    }

    // Normal damping from none to critical, on the default bed (a bed
    // serves any law; the impact takes the scene's). The default γ_n gives
    // e = 0.5 (damping ratio ζ = 0.215); 4.65 × that is ζ = 1, critical,
    // e → 0. With γ_n = 0 the energy watch must not mistake elastic
    // ringing for a runaway.
    for (label, gamma_n) in [
        ("γ_n = 0", 0.0),
        ("γ_n critical (ζ = 1)", 4.65 * base.gamma_n),
    ] {
        for v in [0.01, 1.0] {
            let mut spec = scene(&default_bed, v);
            spec.bed.law.gamma_n = gamma_n;
            at_each_step(&spec, &bed, &format!("{label}, v0/v_b = {v}"));
        }
    }

    // Far beyond critical (ζ = 4.3), the explicit dashpot of a grain with
    // several contacts is unstable at dt = t_c/50 (its force flips sign
    // every step): the run must stop with the energy diagnostic and keep
    // what it recorded, not return garbage.
    let mut spec = scene(&default_bed, 0.01);
    spec.bed.law.gamma_n = 20.0 * base.gamma_n;
    match run_impact(&spec, &bed, Parallelism::Threads(2)) {
        Err(intruder::ImpactError::Unstable {
            diagnostic,
            partial,
        }) => {
            let d = diagnostic.to_string();
            // Named as a step beyond the dashpots' stability bound (here
            // dt = 1.41e-3 against 9.7e-4: a grain with several contacts).
            assert!(d.contains("time step too large"), "{d}");
            assert!(!partial.samples.is_empty());
            eprintln!("ζ = 4.3: {d}");
        }
        Ok(rec) => sound(&rec, "ζ = 4.3"),
        Err(e) => panic!("ζ = 4.3: {e}"),
    }
}
