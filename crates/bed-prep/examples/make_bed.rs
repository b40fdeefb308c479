//! Makes (or reads from the cache) the paper-style bed of the given
//! dimension and size and prints its cost and metrics.
//!
//! `cargo run --release -p bed-prep --example make_bed -- 2 10000`
//! `cargo run --release -p bed-prep --example make_bed -- 3 100000`
//!
//! Set `GRANIMPACT_CACHE` to choose the cache folder.

use std::time::Instant;

use bed_prep::{Bed, BedCache, BedError, BedSpec};
use dem_core::{Dim2, Dim3, Parallelism, Space};

fn report<S: Space>(bed: &Bed<S>, cached: bool, secs: f64, path: &std::path::Path) {
    let m = &bed.metrics;
    println!(
        "bed: {} grains, {}D, file {}",
        bed.particles.len(),
        S::DIM,
        path.display()
    );
    println!(
        "  {} in {secs:.1} s wall, {} steps at dt = {:.4e}",
        if cached { "read from cache" } else { "made" },
        m.steps,
        m.dt
    );
    println!(
        "  packing fraction (bulk) {:.4}, coordination {:.3}, rattlers {:.3}",
        m.packing_fraction, m.coordination, m.rattler_fraction
    );
    println!(
        "  surface height {:.3}, roughness {:.3}",
        m.surface_height, m.roughness
    );
    println!(
        "  residual kinetic energy {:.2e} m g d per grain, max speed {:.2e} sqrt(g d), force residual {:.2e}, max overlap {:.2e} d",
        m.kinetic_per_grain, m.max_speed, m.force_residual, m.max_overlap
    );
    println!(
        "  max speed of load-bearing grains {:.2e}, of the {} rattlers {:.2e} sqrt(g d)",
        m.load_bearing_max_speed, m.rattlers, m.rattler_max_speed
    );
    println!("  prestress {:.3e}", m.prestress);
    println!("  depth   contact-pressure   weight-pressure   ratio");
    for s in m
        .stress_profile
        .iter()
        .rev()
        .step_by((m.stress_profile.len() / 8).max(1))
    {
        println!(
            "  {:6.2} {:18.5e} {:17.5e} {:7.4}",
            s.depth,
            s.contact_pressure,
            s.weight_pressure,
            s.contact_pressure / s.weight_pressure
        );
    }
}

fn main() -> Result<(), BedError> {
    let args: Vec<String> = std::env::args().collect();
    let dim: u8 = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(2);
    let n: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(1000);
    let cache = BedCache::default_location();
    let start = Instant::now();
    let progress = |p: &bed_prep::Progress| {
        if p.step.is_multiple_of(10_000) {
            eprintln!(
                "  {:?} step {} KE {:.2e} vmax {:.2e} (load-bearing {:.2e}, {} rattlers {:.2e}) residual {:.2e} moving {:.2e} fastest at z {:.1} (top {:.1}) on {} contacts {:.0} s",
                p.phase,
                p.step,
                p.kinetic,
                p.max_speed,
                p.load_bearing_speed,
                p.rattlers,
                p.rattler_speed,
                p.residual,
                p.moving_fraction,
                p.fastest_height,
                p.top_height,
                p.fastest_contacts,
                start.elapsed().as_secs_f64()
            );
        }
    };
    if dim == 2 {
        let spec = BedSpec::paper_2d(n);
        let (bed, cached) = cache.get_or_make::<Dim2>(&spec, Parallelism::default(), progress)?;
        report(
            &bed,
            cached.cached(),
            start.elapsed().as_secs_f64(),
            &cache.path(&spec),
        );
    } else {
        let spec = BedSpec::paper_3d(n);
        let (bed, cached) = cache.get_or_make::<Dim3>(&spec, Parallelism::default(), progress)?;
        report(
            &bed,
            cached.cached(),
            start.elapsed().as_secs_f64(),
            &cache.path(&spec),
        );
    }
    Ok(())
}
