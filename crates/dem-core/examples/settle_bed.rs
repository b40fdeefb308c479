//! A small 2D bed settling under gravity: the README's first command until
//! the `granimpact` CLI lands.
//!
//! 2,000 bidisperse frictionless Hookean disks (half d = 1, half 1.4, σ_g = 1,
//! K = 785, e_n = 0.5, g = 0.1: the paper's 2D grain parameters) fall from a
//! loose jittered lattice into a box with a floor and side walls. Every
//! 5,000 steps it prints the kinetic, elastic and gravitational energies and
//! the number of contacts, until the kinetic energy per grain is below
//! 1e-5 m g d.
//!
//! `cargo run --release -p dem-core --example settle_bed`

use std::f64::consts::PI;
use std::ops::ControlFlow;
use std::time::Instant;

use dem_core::contact_laws::{Contact, Frictionless, Hookean, Viscous};
use dem_core::{Config, DemError, Dim2, Domain, Particles, Simulation, Space, Vec2};

fn main() -> Result<(), DemError> {
    let (k, sigma, g) = (785.0, 1.0, 0.1);
    let (per_row, rows, spacing) = (50usize, 40usize, 1.5);
    let mut p = Particles::<Dim2>::new();
    // A portable LCG so the example needs no RNG crate.
    let mut seed = 2026u64;
    let mut uniform = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for row in 0..rows {
        for col in 0..per_row {
            let d = if uniform() < 0.5 { 1.0 } else { 1.4 };
            let jitter = 0.5 * (spacing - d);
            let x = 0.5 * spacing + col as f64 * spacing + jitter * (2.0 * uniform() - 1.0);
            let y = 0.8 + row as f64 * spacing;
            p.push(
                Vec2::new(x, y),
                Vec2::zeros(),
                0.5 * d,
                sigma * Dim2::ball_measure(d),
            )?;
        }
    }
    let n = p.len();
    let width = per_row as f64 * spacing;
    let hooke = Hookean::new(k)?;
    let m_small = sigma * Dim2::ball_measure(1.0);
    let damping = Viscous::from_restitution_hookean::<Dim2>(&hooke, 0.5, 1.0, 0.5 * m_small)?;
    let law = Contact::new(hooke, damping, Frictionless);
    let t_c = PI * (0.5 * m_small / k).sqrt();
    let domain = Domain::container(Vec2::new(0.0, 0.0), Vec2::new(width, 1.0e3), false)?;
    let cfg = Config::new(t_c / 50.0).with_gravity(Vec2::new(0.0, -g));
    let mut sim = Simulation::new(p, law, domain, cfg)?;
    println!(
        "{n} disks, dt = t_c/50 = {:.4e}, {} threads",
        t_c / 50.0,
        sim.config().parallelism.threads()
    );
    println!(
        "{:>8} {:>10} {:>12} {:>12} {:>14} {:>9}",
        "step", "time", "kinetic", "elastic", "gravitational", "contacts"
    );
    let threshold = 1e-5 * m_small * g * 1.0 * n as f64;
    let start = Instant::now();
    let mut settled = false;
    sim.run(400_000, |s| {
        if s.step_count().is_multiple_of(5000) {
            let ke = s.kinetic_energy();
            println!(
                "{:>8} {:>10.2} {:>12.4e} {:>12.4e} {:>14.6e} {:>9}",
                s.step_count(),
                s.time(),
                ke,
                s.elastic_energy(),
                s.gravitational_energy(),
                s.contact_count()
            );
            if ke < threshold {
                settled = true;
                return ControlFlow::Break(());
            }
        }
        ControlFlow::Continue(())
    })?;
    let secs = start.elapsed().as_secs_f64();
    let steps = sim.step_count();
    println!(
        "{} after {steps} steps in {secs:.1} s ({:.0} ns per particle-step, {} rebuilds)",
        if settled { "settled" } else { "not settled" },
        secs * 1e9 / (steps as f64 * n as f64),
        sim.stats().rebuilds
    );
    Ok(())
}
