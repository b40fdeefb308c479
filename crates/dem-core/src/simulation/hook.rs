//! The drive hook: user code between the drift and the force pass, for
//! driven bodies and moving walls (in the spirit of rapier's physics hooks
//! and lumol's controls).
//!
//! [`Simulation::step_with`] calls the hook once per step, after the
//! positions have drifted to \(x(t + \Delta t)\) and the velocities have
//! taken their opening half kick to \(v(t + \Delta t/2)\) — the state the force
//! pass reads. Whatever the hook sets is what the forces see: a body driven
//! along \(x_d(t)\) at velocity \(u(t)\) gets `set_position(i, x_d(t + Δt))`
//! and `set_velocity(i, u)`; a wall moved with `move_wall`. The closing half
//! kick then adds the contact forces as for any body, and the next step's
//! hook overrides them again.
//!
//! The neighbour list stays valid: a body moved by the hook is checked
//! against the half-skin displacement rule like any drifted body, and a wall
//! moved more than half the skin along its normal since the last rebuild
//! (its candidates were taken within \(r + s\) of the plane) triggers a
//! rebuild before the force pass. [`Simulation::step`] is `step_with` and an
//! empty hook, which compiles to nothing.

use contact_laws::Space;

use crate::domain::Wall;
use crate::particles::Particles;

/// What a drive hook may read and change, between the drift and the force
/// pass of [`Simulation::step_with`](super::Simulation::step_with).
pub struct Drive<'a, S: Space> {
    pub(super) particles: &'a mut Particles<S>,
    pub(super) reference: &'a [S::Vector],
    pub(super) walls: &'a mut [Wall<S>],
    pub(super) wall_reference: &'a [S::Vector],
    pub(super) half_skin: f64,
    pub(super) stale: &'a mut bool,
    pub(super) time: f64,
    pub(super) dt: f64,
}

impl<S: Space> Drive<'_, S> {
    /// The time the force pass is evaluated at, `t + Δt`.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The time step.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The particles (read only; change them through the setters below).
    pub fn particles(&self) -> &Particles<S> {
        self.particles
    }

    /// Array index of the body with stable id `id`.
    pub fn index_of(&self, id: u32) -> Option<usize> {
        self.particles.index_of(id)
    }

    /// Puts body `index` at `x` (for the force pass of this step).
    pub fn set_position(&mut self, index: usize, x: S::Vector) {
        self.particles.position[index] = x;
        let moved = S::norm_squared(&(x - self.reference[index]));
        // A NaN also forces the rebuild, which reports it.
        if moved.is_nan() || moved > self.half_skin * self.half_skin {
            *self.stale = true;
        }
    }

    /// Sets body `index`'s (half-step) velocity.
    pub fn set_velocity(&mut self, index: usize, v: S::Vector) {
        self.particles.velocity[index] = v;
    }

    /// Sets body `index`'s (half-step) angular velocity.
    pub fn set_angular_velocity(&mut self, index: usize, w: S::Angular) {
        self.particles.angular_velocity[index] = w;
    }

    /// The walls.
    pub fn walls(&self) -> &[Wall<S>] {
        self.walls
    }

    /// Moves wall `index` so that its plane passes through `point` (its
    /// normal and kind are kept).
    pub fn move_wall(&mut self, index: usize, point: S::Vector) {
        let wall = &mut self.walls[index];
        wall.point = point;
        let along = S::dot(&(point - self.wall_reference[index]), &wall.normal);
        if along.is_nan() || along.abs() > self.half_skin {
            *self.stale = true;
        }
    }
}
