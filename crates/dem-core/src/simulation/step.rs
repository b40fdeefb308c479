//! The step: velocity Verlet around the force pass.
//!
//! One step is, in order (equations in [`crate::integrator`]):
//! 1. the opening half kick and the drift, with the displacement check
//!    ([`crate::integrator::drift_pass`]);
//! 2. the drive hook, if any ([`Drive`]);
//! 3. a neighbour-list rebuild when a body has moved more than half the
//!    skin since the last one ([`crate::neighbor`]);
//! 4. the force pass ([`crate::forces`]), slab by slab in three colours
//!    ([`crate::colour`]);
//! 5. the closing half kick ([`crate::integrator::kick_pass`]), and the
//!    active region's wake-up when it is on ([`crate::active`]).

use std::ops::ControlFlow;

use contact_laws::{ContactLaw, Space};

use super::clock::Clock;
use super::{Drive, Simulation};
use crate::active::{FROZEN, Movers};
use crate::error::{DemError, invalid};
use crate::forces::{OverlapPeak, State, pair_pass};
use crate::integrator::{drift_pass, kick_pass};

impl<S: Space, L: ContactLaw<S>> Simulation<S, L> {
    /// Rebuilds the list from scratch (the bodies may have been changed in
    /// any way).
    pub(super) fn rebuild(&mut self) -> Result<(), DemError> {
        self.timed_rebuild(false)
    }

    fn timed_rebuild(&mut self, in_step: bool) -> Result<(), DemError> {
        let mut clock = Clock::start();
        let built = self.rebuild_list(in_step);
        clock.lap(&mut self.times.neighbor);
        built
    }

    /// With `in_step` (a rebuild the step asks for: bodies moved only by
    /// the integrator and the drive hook) and the active region on, bodies
    /// still where they were at the last rebuild keep their rows where
    /// nothing around them moved (`crate::neighbor`).
    fn rebuild_list(&mut self, in_step: bool) -> Result<(), DemError> {
        if L::KINDS > 1 {
            self.check_kinds()?;
        }
        let p = &self.particles;
        let unmoved: Option<Vec<bool>> = (in_step
            && self.active.is_some()
            && self.reference.len() == p.len()
            && p.mobility.len() == p.len())
        .then(|| {
            (0..p.len())
                .map(|o| p.mobility[o] == FROZEN && p.position[o] == self.reference[o])
                .collect()
        });
        self.list.rebuild(
            &mut self.particles,
            &self.domain,
            self.config.skin,
            unmoved.as_deref(),
            &self.pool,
        )?;
        self.reference.clone_from(&self.particles.position);
        self.wall_reference.clear();
        self.wall_reference
            .extend(self.domain.walls.iter().map(|w| w.point));
        if self.active.is_some() {
            // Frozen bodies' partial sums stay in the scratch between passes
            // (`crate::active`); the rebuild reorders the bodies under them.
            self.new_force.fill(S::zero());
            self.new_torque.fill(S::zero_angular());
            self.movers = Movers::from_mobility(&self.particles.mobility);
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
    pub(super) fn evaluate_forces(&mut self, kick: bool) -> Result<(), DemError> {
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
        let mut clock = Clock::start();
        let active = self.active.is_some();
        self.wake.resize(if active { p.len() } else { 0 }, 0);
        let movers = active.then_some(&self.movers);
        macro_rules! pass {
            ($periodic:literal, $active:literal) => {
                pair_pass::<S, L, $periodic, $active>(
                    &self.law,
                    &state,
                    &mut self.new_force,
                    &mut self.new_torque,
                    &mut self.wake,
                    movers,
                    &mut self.list,
                    &self.domain.walls,
                    self.periods,
                    self.config.dt,
                    &self.pool,
                )
            };
        }
        let (peak, marked) = match (self.domain.any_periodic(), active) {
            (true, false) => pass!(true, false),
            (false, false) => pass!(false, false),
            (true, true) => pass!(true, true),
            (false, true) => pass!(false, true),
        };
        clock.lap(&mut self.times.pair);
        let bad = kick_pass::<S>(
            L::TANGENTIAL,
            movers,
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
            crate::active::update::<S>(
                &mut self.movers,
                marked,
                &mut p.mobility,
                &mut p.disturbed,
                &mut self.wake,
                &mut self.new_force,
                &mut self.new_torque,
                &p.force,
                &p.rest_force,
                region.force_tolerance,
            );
        }
        clock.lap(&mut self.times.kick);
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
        self.step_with(|_| {})
    }

    /// One velocity-Verlet step with a drive hook between the drift and the
    /// force pass, for driven bodies and moving walls ([`Drive`]).
    ///
    /// ```
    /// use contact_laws::{Contact, Dim2, Frictionless, Hookean, Undamped, Vec2};
    /// use dem_core::{Config, Domain, Partner, Particles, Simulation, Wall};
    /// let mut p = Particles::<Dim2>::new();
    /// p.push(Vec2::new(0.0, 0.5), Vec2::zeros(), 0.5, 1.0)?;
    /// let floor = Wall::axis(1, 0.0, true)?;
    /// let lid = Wall::axis(1, 3.0, false)?;
    /// let law = Contact::new(Hookean::new(1.0e3)?, Undamped, Frictionless);
    /// let domain = Domain::open().with_wall(floor).with_wall(lid);
    /// let mut sim = Simulation::new(p, law, domain, Config::new(1e-3))?;
    /// // Lower the lid at speed 1 until it squeezes the disk.
    /// for _ in 0..2100 {
    ///     sim.step_with(|d| {
    ///         let y = 3.0 - d.time();
    ///         d.move_wall(1, Vec2::new(0.0, y));
    ///     })?;
    /// }
    /// // The lid's candidates were re-listed as it came down: it presses.
    /// let lid = sim.contacts().into_iter().find(|c| c.partner == Partner::Wall(1));
    /// assert!(lid.unwrap().force.y < -10.0);
    /// # Ok::<(), dem_core::DemError>(())
    /// ```
    pub fn step_with(&mut self, mut hook: impl FnMut(&mut Drive<'_, S>)) -> Result<(), DemError> {
        let dt = self.config.dt;
        let mut clock = Clock::start();
        let p = &mut self.particles;
        let max_sq = drift_pass::<S>(
            L::TANGENTIAL,
            self.active.is_some().then_some(&self.movers),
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
        clock.lap(&mut self.times.drift);
        let half_skin = 0.5 * self.config.skin;
        hook(&mut Drive {
            particles: &mut self.particles,
            reference: &self.reference,
            walls: &mut self.domain.walls,
            wall_reference: &self.wall_reference,
            half_skin,
            stale: &mut self.stale,
            time: self.time + dt,
            dt,
        });
        if self.stale || max_sq.is_nan() || max_sq > half_skin * half_skin {
            self.timed_rebuild(true)?;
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
}
