//! Setting an impact up: the intruder placed above the bed, the time step
//! from the contact time, the engine with the bed's springs, and the active
//! region's first moving grains.

use bed_prep::{Bed, BedError};
use dem_core::{Config, Engine, Parallelism, Particles, SavedHistory, Space};

use crate::error::ImpactError;
use crate::scene::ImpactSpec;

/// An impact ready to run.
pub(crate) struct Setup<S: Space> {
    /// The engine, grains and intruder in place.
    pub sim: Box<dyn Engine<S>>,
    /// The intruder's stable id.
    pub id: u32,
    /// Its mass `M`.
    pub mass: f64,
    /// Grain–grain contact time at `v0` (the stiffer intruder contact's,
    /// if shorter).
    pub contact_time: f64,
    /// The time step.
    pub dt: f64,
    /// Mean grain diameter.
    pub d_mean: f64,
}

/// Where the intruder of `spec` starts above `particles`: at its lateral
/// position, as high as needed to clear every grain under it, plus `gap`
/// mean grain diameters.
pub(crate) fn launch_above<S: Space>(
    spec: &ImpactSpec,
    particles: &Particles<S>,
    domain: &dem_core::Domain<S>,
) -> S::Vector {
    let up = S::DIM - 1;
    let n = particles.len();
    let d_mean = 2.0 * particles.radii().iter().sum::<f64>() / n.max(1) as f64;
    let big_r = 0.5 * spec.intruder.diameter;
    let h = spec.bed.horizontal();
    let centre = S::from_fn(|k| {
        if k < up {
            spec.intruder.lateral_fraction(k) * h[k]
        } else {
            0.0
        }
    });
    // Highest point the intruder can sit at without touching: for every grain
    // within reach horizontally, the centre must clear it by R + r.
    let mut z = big_r;
    for i in 0..n {
        let mut sep = domain.separation(&particles.positions()[i], &centre);
        S::set_component(&mut sep, up, 0.0);
        let rho2 = S::norm_squared(&sep);
        let reach = big_r + particles.radii()[i];
        if rho2 < reach * reach {
            let zi = S::component(&particles.positions()[i], up);
            z = z.max(zi + (reach * reach - rho2).sqrt());
        }
    }
    z += spec.intruder.gap * d_mean;
    S::from_fn(|k| if k == up { z } else { S::component(&centre, k) })
}

/// Sets the impact of `spec` up on `bed` under its kind table (`owned`:
/// the bed's grains and springs, lent instead of copied).
pub(crate) fn setup<S: Space>(
    spec: &ImpactSpec,
    bed: &Bed<S>,
    owned: Option<(Particles<S>, SavedHistory)>,
    parallelism: Parallelism,
) -> Result<Setup<S>, ImpactError> {
    let up = S::DIM - 1;
    // A bed given by value lends its grains and springs to the run instead
    // of a copy of them (one bed's memory less at the peak).
    let (mut particles, saved) = match owned {
        Some((p, h)) => (p, Some(h)),
        None => (bed.particles.clone(), None),
    };
    let n = particles.len();
    let radii = particles.radii();
    let d_mean = 2.0 * radii.iter().sum::<f64>() / n as f64;
    let d_min = 2.0 * radii.iter().copied().fold(f64::INFINITY, f64::min);
    let m_min = particles
        .masses()
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let big_r = 0.5 * spec.intruder.diameter;
    let x0 = launch_above(spec, &particles, &bed.domain);
    let mass = spec.intruder_mass();
    let v0 = spec.intruder.speed;
    // One more body without doubling the bed's exactly sized arrays.
    particles.reserve_exact(1);
    let id = particles.push_kind(
        x0,
        S::from_fn(|k| if k == up { -v0 } else { 0.0 }),
        big_r,
        mass,
        contact_laws::Kind::INTRUDER,
    )?;
    let g = spec.bed.gravity;
    let mut t_c = spec.bed.law.contact_time::<S>(d_min, m_min, v0);
    if let Some(large) = &spec.intruder.law {
        // A grain on the intruder: pair diameter ≈ 2 d (D ≫ d), effective
        // mass ≈ m (M ≫ m); `contact_time` takes the pair's diameter and
        // twice its effective mass. A stiffer intruder law shortens t_c.
        let d_pair = contact_laws::pair_diameter(0.5 * d_min, big_r);
        t_c = t_c.min(large.contact_time::<S>(d_pair, 2.0 * m_min * mass / (m_min + mass), v0));
    }
    let dt = spec.dt_fraction * t_c;
    let mut cfg = Config::<S>::new(dt)
        .with_gravity(S::from_fn(|k| if k == up { -g } else { 0.0 }))
        .with_skin(spec.skin * d_min)
        .with_parallelism(parallelism);
    cfg.max_overlap_ratio = spec.max_overlap;
    // The bed starts with its settled springs (a frictional packing without
    // them is out of force balance: `contact_laws::history`), when they fit
    // the scene's law.
    let bed_history = saved.as_ref().unwrap_or(&bed.history);
    let intruder_law = spec.intruder.law.as_ref().unwrap_or(&spec.bed.law);
    let mut sim = bed_prep::engine::scene_engine(
        &spec.bed.law,
        intruder_law,
        particles,
        bed.domain.clone(),
        cfg,
        bed_history,
    )
    .map_err(|e| match e {
        BedError::Law(e) => ImpactError::Law(e),
        BedError::Engine(e) => ImpactError::Engine(e),
        e => ImpactError::Bed(e),
    })?;
    // The springs now live in the neighbour list.
    drop(saved);
    if let Some(eps) = spec.active_region {
        // Moving from the start: the intruder and the grains within two
        // grain diameters of its surface at launch (its first contacts,
        // which a wake would otherwise reach only after the impact).
        let reach = big_r + 2.0 * d_mean + spec.intruder.gap * d_mean;
        let p = sim.particles();
        let moving: Vec<u32> = p
            .positions()
            .iter()
            .zip(p.ids())
            .filter(|(x, _)| S::norm_squared(&(**x - x0)) < reach * reach)
            .map(|(_, &k)| k)
            .collect();
        let tolerance = eps * mean_contact_force(sim.as_ref());
        sim.set_active_region(dem_core::ActiveRegion::new(tolerance)?, &moving)?;
    }
    Ok(Setup {
        sim,
        id,
        mass,
        contact_time: t_c,
        dt,
        d_mean,
    })
}

/// The mean normal contact force over the bed's contacts (the active
/// region's force scale); 0 with no contacts.
fn mean_contact_force<S: Space>(sim: &dyn Engine<S>) -> f64 {
    let contacts = sim.contacts();
    let total: f64 = contacts
        .iter()
        .map(|c| S::dot(&c.force, &c.normal).abs())
        .sum();
    total / contacts.len().max(1) as f64
}
