//! Restitution against impact speed for each normal dashpot, under Hertz:
//! two unit spheres (E* = 1e4, ρ = 1, so v_b = 100), each dashpot set to
//! e = 0.5 (the constant-rate and LAMMPS-Hertz ones at v = 0.1 v_b, where
//! their restitution depends on speed; the restitution dashpot at every
//! speed). Prints the 1D collision (RK4, `contact_laws::binary_collision`)
//! and the engine at dt = t_c/50 and t_c/200.
//!
//! `cargo run --release -p dem-core --example restitution_table`

use std::ops::ControlFlow;

use contact_laws::{
    Contact, Frictionless, HertzViscous, Hertzian, NormalDamping, RestitutionDashpot, Viscous,
    binary_collision,
};
use dem_core::{Config, Dim3, Domain, Parallelism, Particles, Simulation, Space};

fn engine<D: NormalDamping>(law: Hertzian, damping: D, v: f64, dt: f64) -> f64 {
    let (r, m) = (0.5, Dim3::ball_measure(1.0));
    let mut p = Particles::<Dim3>::new();
    let e0 = dem_core::Vec3::x();
    p.push(Dim3::zero(), e0 * (0.5 * v), r, m).unwrap();
    p.push(e0 * (2.0 * r), e0 * (-0.5 * v), r, m).unwrap();
    let mut cfg = Config::<Dim3>::new(dt).with_parallelism(Parallelism::Sequential);
    cfg.max_overlap_ratio = 2.0;
    let mut sim = Simulation::new(
        p,
        Contact::new(law, damping, Frictionless),
        Domain::open(),
        cfg,
    )
    .unwrap();
    sim.run(u64::MAX, |s| {
        let x = s.particles().positions();
        if (x[0] - x[1]).norm() < 2.0 * r {
            ControlFlow::Continue(())
        } else {
            ControlFlow::Break(())
        }
    })
    .unwrap();
    let v_now = s_velocity(&sim);
    -v_now / v
}

fn s_velocity<L: dem_core::ContactLaw<Dim3>>(sim: &Simulation<Dim3, L>) -> f64 {
    let p = sim.particles();
    let (a, b) = if p.ids()[0] == 0 { (0, 1) } else { (1, 0) };
    p.velocities()[a].x - p.velocities()[b].x
}

fn row<D: NormalDamping>(name: &str, law: Hertzian, damping: D) {
    let m_eff = 0.5 * Dim3::ball_measure(1.0);
    let mut cells = Vec::new();
    for ratio in [1e-3, 1e-2, 1e-1, 1.0] {
        let v = ratio * 100.0;
        let ode = binary_collision::<Dim3, _>(&law, &damping, 1.0, m_eff, v);
        let e50 = engine(law, damping, v, ode.duration / 50.0);
        let e200 = engine(law, damping, v, ode.duration / 200.0);
        cells.push(format!("{:.4} / {:.4} / {:.4}", ode.restitution, e50, e200));
    }
    println!("| {name} | {} |", cells.join(" | "));
}

fn main() {
    let law = Hertzian::new(1.0e4).unwrap();
    let m_eff = 0.5 * Dim3::ball_measure(1.0);
    let v_ref = 10.0;
    println!("e against v/v_b (ODE / engine at t_c/50 / engine at t_c/200):\n");
    println!("| dashpot | 1e-3 | 1e-2 | 1e-1 | 1 |");
    println!("|---|---|---|---|---|");
    row(
        "viscous (constant rate)",
        law,
        Viscous::from_restitution::<Dim3, _>(&law, 0.5, 1.0, m_eff, v_ref).unwrap(),
    );
    row(
        "hertz-viscous (LAMMPS gran/hertz/history)",
        law,
        HertzViscous::from_restitution::<Dim3, _>(&law, 0.5, 1.0, m_eff, v_ref).unwrap(),
    );
    row(
        "restitution (Tsuji form)",
        law,
        RestitutionDashpot::from_restitution(1.5, 0.5).unwrap(),
    );
    row(
        "LAMMPS damping tsuji 0.5 (its polynomial β)",
        law,
        RestitutionDashpot::lammps_tsuji(0.5).unwrap(),
    );
}
