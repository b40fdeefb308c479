//! The time loop: velocity Verlet over particles, walls and periodic axes.

use std::ops::ControlFlow;
use std::time::{Duration, Instant};

use contact_laws::{ContactLaw, Space};

use crate::active::ActiveRegion;
use crate::domain::Domain;
use crate::error::{DemError, check_positive, invalid};
use crate::forces::{OverlapPeak, Periods, State, pair_pass};
use crate::integrator::{drift_pass, kick_pass};
use crate::neighbor::NeighborList;
use crate::parallel::Parallelism;
use crate::particles::Particles;

/// Integration and neighbour-search settings.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Config<S: Space> {
    /// Time step (> 0). Choose it as a fraction of the binary contact time
    /// (`t_c/50` resolves restitution and force histories well).
    pub dt: f64,
    /// Gravitational acceleration (any finite vector).
    pub gravity: S::Vector,
    /// Verlet skin (> 0): pairs closer than `r_i + r_j + skin` are listed;
    /// the list is rebuilt once some particle has moved more than `skin/2`.
    pub skin: f64,
    /// Stability limit: the run stops with [`DemError::Unstable`] when an
    /// overlap exceeds this fraction of the smaller diameter of the pair (> 0).
    pub max_overlap_ratio: f64,
    /// Background drag rate `γ_b ≥ 0` (1/time): every step multiplies all
    /// velocities and spins by `exp(−γ_b dt)`, as a viscous medium would. Zero
    /// (the default) for physics; bed preparation uses it to settle fast.
    pub drag: f64,
    /// Threads used (results do not depend on it).
    pub parallelism: Parallelism,
}

impl<S: Space> Config<S> {
    /// `dt` given; no gravity, skin 0.2, overlap limit 0.5, all cores.
    pub fn new(dt: f64) -> Self {
        Self {
            dt,
            gravity: S::zero(),
            skin: 0.2,
            max_overlap_ratio: 0.5,
            drag: 0.0,
            parallelism: Parallelism::default(),
        }
    }

    /// With gravity `g` (a vector).
    pub fn with_gravity(mut self, gravity: S::Vector) -> Self {
        self.gravity = gravity;
        self
    }

    /// With a Verlet skin.
    pub fn with_skin(mut self, skin: f64) -> Self {
        self.skin = skin;
        self
    }

    /// With a background drag rate (see [`Config::drag`]).
    pub fn with_drag(mut self, drag: f64) -> Self {
        self.drag = drag;
        self
    }

    /// With a thread setting.
    pub fn with_parallelism(mut self, parallelism: Parallelism) -> Self {
        self.parallelism = parallelism;
        self
    }

    fn validate(&self) -> Result<(), DemError> {
        check_positive("dt", self.dt)?;
        check_positive("skin", self.skin)?;
        check_positive("max_overlap_ratio", self.max_overlap_ratio)?;
        if !(self.drag.is_finite() && self.drag >= 0.0) {
            return Err(invalid("drag", self.drag, "finite and >= 0"));
        }
        if !S::is_finite(&self.gravity) {
            return Err(invalid("gravity", format!("{:?}", self.gravity), "finite"));
        }
        Ok(())
    }
}

/// Counters of a simulation.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Stats {
    /// Steps taken.
    pub steps: u64,
    /// Neighbour-list rebuilds (including the first).
    pub rebuilds: u64,
    /// Pairs in the current list.
    pub listed_pairs: usize,
    /// Largest overlap / smaller diameter in the last force evaluation.
    pub max_overlap_ratio: f64,
    /// Wall-clock time spent in each phase of the step since the start.
    pub times: PhaseTimes,
}

/// Wall-clock time per phase of [`Simulation::step`], summed over the run
/// (measured with `Instant`, a few tens of ns per step; for benchmarks, not
/// part of the physics).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct PhaseTimes {
    /// Neighbour-list rebuilds (binning, sorting, pair search, history carry-over).
    pub neighbor: Duration,
    /// The force pass: contact forces of each owner and their reactions.
    pub pair: Duration,
    /// The closing pass: new forces into place, closing half kick.
    pub kick: Duration,
    /// The opening half kick and drift, with the displacement check.
    pub drift: Duration,
}

impl PhaseTimes {
    /// Sum of the phases.
    pub fn total(&self) -> Duration {
        self.neighbor + self.pair + self.kick + self.drift
    }
}

/// A DEM simulation of particles under a contact law `L` in space `S`.
///
/// ```
/// use contact_laws::{Contact, Dim2, Frictionless, Hookean, Undamped, Vec2};
/// use dem_core::{Config, Domain, Particles, Simulation};
/// let mut p = Particles::<Dim2>::new();
/// p.push(Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), 0.5, 1.0)?;
/// p.push(Vec2::new(1.5, 0.0), Vec2::new(-1.0, 0.0), 0.5, 1.0)?;
/// let law = Contact::new(Hookean::new(1.0e3)?, Undamped, Frictionless);
/// let mut sim = Simulation::new(p, law, Domain::open(), Config::new(1e-3))?;
/// sim.run(2000, |_| std::ops::ControlFlow::Continue(()))?;
/// // An elastic head-on collision swaps the velocities.
/// let v = sim.particles().velocities()[sim.particles().index_of(0).unwrap()];
/// assert!((v.x + 1.0).abs() < 1e-2);
/// # Ok::<(), dem_core::DemError>(())
/// ```
pub struct Simulation<S: Space, L: ContactLaw<S>> {
    pub(crate) particles: Particles<S>,
    law: L,
    domain: Domain<S>,
    config: Config<S>,
    pub(crate) pool: rayon::ThreadPool,
    list: NeighborList<L::History>,
    reference: Vec<S::Vector>,
    periods: Periods,
    step: u64,
    time: f64,
    max_overlap_ratio: f64,
    /// Set when the list must be rebuilt before the next force evaluation.
    stale: bool,
    /// Owner-summed forces and torques of the force pass (scratch).
    new_force: Vec<S::Vector>,
    new_torque: Vec<S::Angular>,
    times: PhaseTimes,
    /// The active region, when on (`crate::active`), its wake marks
    /// (scratch) and the number of moving bodies.
    pub(crate) active: Option<ActiveRegion>,
    pub(crate) wake: Vec<u32>,
    pub(crate) moving: usize,
}

impl<S: Space, L: ContactLaw<S>> Simulation<S, L> {
    /// Sets up a simulation and evaluates the initial forces (every contact
    /// history at its default; see [`Simulation::with_history`] to restart
    /// with saved springs).
    pub fn new(
        particles: Particles<S>,
        law: L,
        domain: Domain<S>,
        config: Config<S>,
    ) -> Result<Self, DemError> {
        Self::build(particles, law, domain, config, |_| Ok(()))
    }

    /// Sets up a simulation, runs `before` once the neighbour list is built,
    /// then evaluates the initial forces.
    pub(crate) fn build(
        particles: Particles<S>,
        law: L,
        domain: Domain<S>,
        config: Config<S>,
        before: impl FnOnce(&mut Self) -> Result<(), DemError>,
    ) -> Result<Self, DemError> {
        config.validate()?;
        let pool = config.parallelism.pool()?;
        let mut periods = Periods {
            length: [0.0; 3],
            active: [false; 3],
        };
        for k in 0..S::DIM {
            if let Some((lo, hi)) = domain.periodic_bounds(k) {
                periods.length[k] = hi - lo;
                periods.active[k] = true;
            }
        }
        let mut sim = Self {
            particles,
            law,
            domain,
            config,
            pool,
            list: NeighborList::empty(),
            reference: Vec::new(),
            periods,
            step: 0,
            time: 0.0,
            max_overlap_ratio: 0.0,
            stale: false,
            new_force: Vec::new(),
            new_torque: Vec::new(),
            times: PhaseTimes::default(),
            active: None,
            wake: Vec::new(),
            moving: 0,
        };
        sim.rebuild()?;
        before(&mut sim)?;
        sim.evaluate_forces(false)?;
        Ok(sim)
    }

    pub(crate) fn list(&self) -> &NeighborList<L::History> {
        &self.list
    }

    pub(crate) fn particles_and_list(&mut self) -> (&Particles<S>, &mut NeighborList<L::History>) {
        (&self.particles, &mut self.list)
    }

    /// The particles (array order may change at every rebuild; use ids).
    pub fn particles(&self) -> &Particles<S> {
        &self.particles
    }

    /// Mutable access to the particles; the neighbour list is rebuilt when
    /// the returned guard is dropped (see [`ParticlesGuard`]).
    pub fn particles_mut(&mut self) -> ParticlesGuard<'_, S, L> {
        ParticlesGuard { sim: self }
    }

    /// The contact law.
    pub fn law(&self) -> &L {
        &self.law
    }

    /// The domain.
    pub fn domain(&self) -> &Domain<S> {
        &self.domain
    }

    /// The configuration.
    pub fn config(&self) -> &Config<S> {
        &self.config
    }

    /// Simulated time.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn step_count(&self) -> u64 {
        self.step
    }

    /// Counters.
    pub fn stats(&self) -> Stats {
        Stats {
            steps: self.step,
            rebuilds: self.list.rebuilds,
            listed_pairs: self.list.partners.len(),
            max_overlap_ratio: self.max_overlap_ratio,
            times: self.times,
        }
    }

    /// Sets gravity (e.g. to ramp it during preparation).
    pub fn set_gravity(&mut self, gravity: S::Vector) -> Result<(), DemError> {
        if !S::is_finite(&gravity) {
            return Err(invalid("gravity", format!("{gravity:?}"), "finite"));
        }
        self.config.gravity = gravity;
        Ok(())
    }

    /// Sets the background drag rate (finite, ≥ 0).
    pub fn set_drag(&mut self, drag: f64) -> Result<(), DemError> {
        if !(drag.is_finite() && drag >= 0.0) {
            return Err(invalid("drag", drag, "finite and >= 0"));
        }
        self.config.drag = drag;
        Ok(())
    }

    /// Sets the time step (> 0).
    pub fn set_dt(&mut self, dt: f64) -> Result<(), DemError> {
        self.config.dt = check_positive("dt", dt)?;
        Ok(())
    }

    /// Replaces the contact law's parameters (same type, so same history).
    pub fn set_law(&mut self, law: L) {
        self.law = law;
    }

    fn rebuild(&mut self) -> Result<(), DemError> {
        let start = Instant::now();
        let built = self.rebuild_list();
        self.times.neighbor += start.elapsed();
        built
    }

    fn rebuild_list(&mut self) -> Result<(), DemError> {
        if L::KINDS > 1 {
            self.check_kinds()?;
        }
        self.list.rebuild(
            &mut self.particles,
            &self.domain,
            self.config.skin,
            &self.pool,
        )?;
        self.reference.clone_from(&self.particles.position);
        if self.active.is_some() {
            // Frozen bodies' partial sums stay in the scratch between passes
            // (`crate::active`); the rebuild reorders the bodies under them.
            self.new_force.fill(S::zero());
            self.new_torque.fill(S::zero_angular());
        }
        self.stale = false;
        Ok(())
    }

    /// Every body's and wall's kind must have a law (`< L::KINDS`).
    fn check_kinds(&self) -> Result<(), DemError> {
        let bad_body = self.particles.kind.iter().find(|k| k.index() >= L::KINDS);
        let bad_wall = self
            .domain
            .walls
            .iter()
            .map(|w| &w.kind)
            .find(|k| k.index() >= L::KINDS);
        match (bad_body, bad_wall) {
            (Some(k), _) => Err(invalid("body kind", k.0, "below the law's number of kinds")),
            (None, Some(k)) => Err(invalid("wall kind", k.0, "below the law's number of kinds")),
            (None, None) => Ok(()),
        }
    }

    /// Contact forces at the current positions, then (if `kick`) the closing
    /// half kick.
    fn evaluate_forces(&mut self, kick: bool) -> Result<(), DemError> {
        let p = &mut self.particles;
        self.new_force.resize(p.len(), S::zero());
        self.new_torque
            .resize(if L::TANGENTIAL { p.len() } else { 0 }, S::zero_angular());
        let state = State {
            position: &p.position,
            velocity: &p.velocity,
            angular_velocity: &p.angular_velocity,
            radius: &p.radius,
            mass: &p.mass,
            kind: &p.kind,
            mobility: &p.mobility,
            disturbed: &p.disturbed,
        };
        let start = Instant::now();
        let active = self.active.is_some();
        self.wake.resize(if active { p.len() } else { 0 }, 0);
        macro_rules! pass {
            ($periodic:literal, $active:literal) => {
                pair_pass::<S, L, $periodic, $active>(
                    &self.law,
                    &state,
                    &mut self.new_force,
                    &mut self.new_torque,
                    &mut self.wake,
                    &mut self.list,
                    &self.domain.walls,
                    self.periods,
                    self.config.dt,
                    &self.pool,
                )
            };
        }
        let peak = match (self.domain.any_periodic(), active) {
            (true, false) => pass!(true, false),
            (false, false) => pass!(false, false),
            (true, true) => pass!(true, true),
            (false, true) => pass!(false, true),
        };
        let paired = Instant::now();
        self.times.pair += paired - start;
        let bad = kick_pass::<S>(
            L::TANGENTIAL,
            &p.mobility,
            &mut self.new_force,
            &mut self.new_torque,
            &mut p.force,
            &mut p.torque,
            &mut p.velocity,
            &mut p.angular_velocity,
            &p.inv_mass,
            &p.inv_inertia,
            0.5 * self.config.dt,
            kick,
            &self.pool,
        );
        if let Some(region) = self.active {
            self.moving = crate::active::update::<S>(
                &mut p.mobility,
                &mut p.disturbed,
                &mut self.wake,
                &mut self.new_force,
                &mut self.new_torque,
                &p.force,
                &p.rest_force,
                region.force_tolerance,
                &self.pool,
            );
        }
        self.times.kick += paired.elapsed();
        self.max_overlap_ratio = peak.ratio;
        if let Some(i) = bad {
            return Err(DemError::Unstable {
                step: self.step,
                time: self.time,
                quantity: "force or velocity (not finite)",
                value: f64::NAN,
                limit: f64::MAX,
                ids: vec![self.particles.id[i]],
            });
        }
        if peak.ratio > self.config.max_overlap_ratio {
            return Err(self.overlap_error(peak));
        }
        Ok(())
    }

    fn overlap_error(&self, peak: OverlapPeak) -> DemError {
        let mut ids = vec![self.particles.id[peak.i]];
        if let Some(j) = peak.j {
            ids.push(self.particles.id[j]);
        }
        DemError::Unstable {
            step: self.step,
            time: self.time,
            quantity: "overlap / smaller diameter",
            value: peak.ratio,
            limit: self.config.max_overlap_ratio,
            ids,
        }
    }

    /// One velocity-Verlet step.
    pub fn step(&mut self) -> Result<(), DemError> {
        let dt = self.config.dt;
        let start = Instant::now();
        let p = &mut self.particles;
        let max_sq = drift_pass::<S>(
            L::TANGENTIAL,
            &p.mobility,
            &mut p.position,
            &mut p.velocity,
            &mut p.angular_velocity,
            &p.force,
            &p.torque,
            &self.reference,
            &p.inv_mass,
            &p.inv_inertia,
            self.config.gravity,
            dt,
            (-self.config.drag * dt).exp(),
            &self.pool,
        );
        self.times.drift += start.elapsed();
        let half_skin = 0.5 * self.config.skin;
        if self.stale || max_sq.is_nan() || max_sq > half_skin * half_skin {
            self.rebuild()?;
        }
        self.step += 1;
        self.time += dt;
        self.evaluate_forces(true)
    }

    /// Runs up to `steps` steps, calling `observer` after each; the observer
    /// may stop the run early with `ControlFlow::Break`. Returns the number
    /// of steps taken; an instability stops the run with an error, leaving
    /// the state of the failing step in place for inspection.
    pub fn run(
        &mut self,
        steps: u64,
        mut observer: impl FnMut(&Self) -> ControlFlow<()>,
    ) -> Result<u64, DemError> {
        for k in 0..steps {
            self.step()?;
            if observer(self).is_break() {
                return Ok(k + 1);
            }
        }
        Ok(steps)
    }

    /// Translational plus rotational kinetic energy.
    pub fn kinetic_energy(&self) -> f64 {
        let p = &self.particles;
        let mut e = 0.0;
        for i in 0..p.len() {
            e += 0.5 * p.mass[i] * S::norm_squared(&p.velocity[i]);
            if L::TANGENTIAL {
                e += 0.5 * S::angular_norm_squared(&p.angular_velocity[i]) / p.inv_inertia[i];
            }
        }
        e
    }

    /// Gravitational potential energy `−Σ m g·x`.
    pub fn gravitational_energy(&self) -> f64 {
        let p = &self.particles;
        let g = self.config.gravity;
        p.position
            .iter()
            .zip(&p.mass)
            .map(|(x, m)| -m * S::dot(&g, x))
            .sum()
    }

    /// Elastic energy stored in all contacts (pairs and walls).
    pub fn elastic_energy(&self) -> f64 {
        let p = &self.particles;
        let l = &self.list;
        let mut e = 0.0;
        for i in 0..p.len() {
            for k in l.offsets[i] as usize..l.offsets[i + 1] as usize {
                let j = l.partners[k] as usize;
                let d = self.domain.separation(&p.position[i], &p.position[j]);
                let overlap = p.radius[i] + p.radius[j] - S::norm_squared(&d).sqrt();
                if overlap > 0.0 {
                    e += self.law.elastic_energy_between(
                        overlap,
                        [p.radius[i], p.radius[j]],
                        [p.kind[i], p.kind[j]],
                        &l.history[k],
                    );
                }
            }
            for k in l.wall_offsets[i] as usize..l.wall_offsets[i + 1] as usize {
                let wall = &self.domain.walls[l.wall_ids[k] as usize];
                let overlap = p.radius[i] - wall.distance(&p.position[i]);
                if overlap > 0.0 {
                    e += self.law.elastic_energy_between(
                        overlap,
                        [p.radius[i], f64::INFINITY],
                        [p.kind[i], wall.kind],
                        &l.wall_history[k],
                    );
                }
            }
        }
        e
    }

    /// Kinetic + gravitational + elastic energy.
    pub fn total_energy(&self) -> f64 {
        self.kinetic_energy() + self.gravitational_energy() + self.elastic_energy()
    }

    /// Calls `visit(i, Some(j))` for every touching listed pair and
    /// `visit(i, None)` for every touching wall, at the current positions.
    fn for_each_touching(&self, mut visit: impl FnMut(usize, Option<usize>)) {
        let p = &self.particles;
        let l = &self.list;
        for i in 0..p.len() {
            for k in l.offsets[i] as usize..l.offsets[i + 1] as usize {
                let j = l.partners[k] as usize;
                let d = self.domain.separation(&p.position[i], &p.position[j]);
                let s = p.radius[i] + p.radius[j];
                if S::norm_squared(&d) < s * s {
                    visit(i, Some(j));
                }
            }
            for k in l.wall_offsets[i] as usize..l.wall_offsets[i + 1] as usize {
                let wall = &self.domain.walls[l.wall_ids[k] as usize];
                if wall.distance(&p.position[i]) < p.radius[i] {
                    visit(i, None);
                }
            }
        }
    }

    /// Number of touching contacts (pairs and walls) at the current positions.
    pub fn contact_count(&self) -> usize {
        let mut c = 0;
        self.for_each_touching(|_, _| c += 1);
        c
    }

    /// Number of bodies (particles and walls) touching each particle, in
    /// index order: [`Simulation::contacts_of`] for all particles in one
    /// pass over the neighbour list (O(N), for diagnostics such as the bed
    /// preparation's rattler test).
    pub fn contacts_per_particle(&self) -> Vec<u32> {
        let mut count = vec![0u32; self.particles.len()];
        self.for_each_touching(|i, j| {
            count[i] += 1;
            if let Some(j) = j {
                count[j] += 1;
            }
        });
        count
    }

    /// Every touching contact at the current state, with the force on `i`.
    ///
    /// Forces are recomputed from the current positions and velocities with
    /// a *copy* of each contact's history (the history is not advanced), so
    /// they equal the forces of the last step up to the last `v_t dt` of the
    /// tangential springs. Meant for diagnostics (stress, coordination,
    /// snapshots), not for the time loop.
    pub fn contacts(&self) -> Vec<ContactRecord<S>> {
        use contact_laws::{PairState, WallState, effective_mass, pair_forces, wall_forces};
        let p = &self.particles;
        let l = &self.list;
        let dt = self.config.dt;
        let mut out = Vec::new();
        for i in 0..p.len() {
            for k in l.offsets[i] as usize..l.offsets[i + 1] as usize {
                let j = l.partners[k] as usize;
                let state = PairState {
                    separation: self.domain.separation(&p.position[i], &p.position[j]),
                    radii: [p.radius[i], p.radius[j]],
                    velocities: [p.velocity[i], p.velocity[j]],
                    angular_velocities: [p.angular_velocity[i], p.angular_velocity[j]],
                    effective_mass: effective_mass(p.mass[i], p.mass[j]),
                    kinds: [p.kind[i], p.kind[j]],
                };
                let mut h = l.history[k];
                if let Some(f) = pair_forces(&self.law, &state, dt, &mut h) {
                    let dist = S::norm_squared(&state.separation).sqrt();
                    out.push(ContactRecord {
                        i,
                        partner: Partner::Particle(j),
                        force: f.force,
                        overlap: f.overlap,
                        normal: state.separation * (1.0 / dist),
                    });
                }
            }
            for k in l.wall_offsets[i] as usize..l.wall_offsets[i + 1] as usize {
                let w = l.wall_ids[k] as usize;
                let wall = &self.domain.walls[w];
                let mut h = l.wall_history[k];
                let contact = WallState {
                    normal: wall.normal,
                    distance: wall.distance(&p.position[i]),
                    radius: p.radius[i],
                    velocity: p.velocity[i],
                    angular_velocity: p.angular_velocity[i],
                    mass: p.mass[i],
                    kinds: [p.kind[i], wall.kind],
                };
                if let Some(f) = wall_forces(&self.law, &contact, dt, &mut h) {
                    out.push(ContactRecord {
                        i,
                        partner: Partner::Wall(w),
                        force: f.force,
                        overlap: f.overlap,
                        normal: wall.normal,
                    });
                }
            }
        }
        out
    }

    /// Number of bodies (particles and walls) touching particle `index`.
    pub fn contacts_of(&self, index: usize) -> usize {
        let p = &self.particles;
        let l = &self.list;
        let touching = |i: usize, j: usize| {
            let d = self.domain.separation(&p.position[i], &p.position[j]);
            let s = p.radius[i] + p.radius[j];
            S::norm_squared(&d) < s * s
        };
        let mut c = 0;
        for k in l.offsets[index] as usize..l.offsets[index + 1] as usize {
            c += touching(index, l.partners[k] as usize) as usize;
        }
        // Owners of pairs with partner `index`: in its own or an adjacent
        // slab, or among the serial owners.
        let b = &l.slab_bounds;
        let slabs = b.len() - 1;
        let s = b.partition_point(|&x| x as usize <= index) - 1;
        let mut near: Vec<usize> = vec![s];
        if s > 0 {
            near.push(s - 1);
        } else if l.slab_cyclic {
            near.push(slabs - 1);
        }
        if s + 1 < slabs {
            near.push(s + 1);
        } else if l.slab_cyclic {
            near.push(0);
        }
        near.sort_unstable();
        near.dedup();
        let in_near = |o: usize| {
            near.iter()
                .any(|&t| (b[t] as usize..b[t + 1] as usize).contains(&o))
        };
        let owners = near
            .iter()
            .flat_map(|&t| b[t] as usize..b[t + 1] as usize)
            .chain(
                l.serial
                    .iter()
                    .map(|&o| o as usize)
                    .filter(|&o| !in_near(o)),
            );
        for owner in owners {
            for k in l.offsets[owner] as usize..l.offsets[owner + 1] as usize {
                if l.partners[k] as usize == index {
                    c += touching(index, owner) as usize;
                }
            }
        }
        for k in l.wall_offsets[index] as usize..l.wall_offsets[index + 1] as usize {
            let wall = &self.domain.walls[l.wall_ids[k] as usize];
            c += (wall.distance(&p.position[index]) < p.radius[index]) as usize;
        }
        c
    }

    /// Takes the particles back out.
    pub fn into_particles(self) -> Particles<S> {
        self.particles
    }
}

/// What a particle touches.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Partner {
    /// Another particle, by current array index.
    Particle(usize),
    /// A wall, by its index in [`Domain::walls`].
    Wall(usize),
}

/// One touching contact (see [`Simulation::contacts`]).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ContactRecord<S: Space> {
    /// Array index of the first particle.
    pub i: usize,
    /// What it touches (a particle feels `−force`).
    pub partner: Partner,
    /// Force on `i`.
    pub force: S::Vector,
    /// Overlap `δ > 0`.
    pub overlap: f64,
    /// Unit normal pointing from the partner towards `i`.
    pub normal: S::Vector,
}

/// Mutable access to a simulation's particles; on drop the particles are
/// re-sorted and the neighbour list rebuilt. Forces are *not* re-evaluated
/// (that would advance the tangential springs a second time at the same
/// instant): the next step's opening half kick uses the forces of the last
/// evaluation.
pub struct ParticlesGuard<'a, S: Space, L: ContactLaw<S>> {
    sim: &'a mut Simulation<S, L>,
}

impl<S: Space, L: ContactLaw<S>> std::ops::Deref for ParticlesGuard<'_, S, L> {
    type Target = Particles<S>;
    fn deref(&self) -> &Particles<S> {
        &self.sim.particles
    }
}

impl<S: Space, L: ContactLaw<S>> std::ops::DerefMut for ParticlesGuard<'_, S, L> {
    fn deref_mut(&mut self) -> &mut Particles<S> {
        &mut self.sim.particles
    }
}

impl<S: Space, L: ContactLaw<S>> Drop for ParticlesGuard<'_, S, L> {
    fn drop(&mut self) {
        if self.sim.rebuild().is_err() {
            // Could not rebuild now (e.g. a periodic box too small): the
            // next step tries again and reports the error.
            self.sim.stale = true;
        }
    }
}
