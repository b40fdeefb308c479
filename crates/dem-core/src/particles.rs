//! Struct-of-arrays particle storage with stable ids.

use contact_laws::{Kind, Space};

use crate::error::{DemError, check_positive, invalid};

/// Particles stored as parallel arrays (one per quantity), in an order the
/// engine may change at any neighbour-list rebuild (it sorts them spatially).
/// Each particle keeps a stable `id` (its insertion number) across re-sorts;
/// use [`Particles::index_of`] to find where a particle is now.
///
/// ```
/// use dem_core::Particles;
/// use contact_laws::{Dim2, Vec2};
/// let mut p = Particles::<Dim2>::new();
/// let a = p.push(Vec2::new(0.0, 1.0), Vec2::zeros(), 0.5, 1.0)?;
/// assert_eq!(p.len(), 1);
/// assert_eq!(p.positions()[p.index_of(a).unwrap()], Vec2::new(0.0, 1.0));
/// assert!(p.push(Vec2::zeros(), Vec2::zeros(), -1.0, 1.0).is_err());
/// # Ok::<(), dem_core::DemError>(())
/// ```
#[derive(Clone, Debug)]
pub struct Particles<S: Space> {
    pub(crate) id: Vec<u32>,
    pub(crate) position: Vec<S::Vector>,
    pub(crate) velocity: Vec<S::Vector>,
    pub(crate) angular_velocity: Vec<S::Angular>,
    pub(crate) force: Vec<S::Vector>,
    pub(crate) torque: Vec<S::Angular>,
    pub(crate) radius: Vec<f64>,
    pub(crate) mass: Vec<f64>,
    pub(crate) inv_mass: Vec<f64>,
    pub(crate) inv_inertia: Vec<f64>,
    /// What each body is (grain, intruder, …): sets its neighbour reach
    /// and, for laws that tell kinds apart, its contact law.
    pub(crate) kind: Vec<Kind>,
    /// `index[id]` = current position in the arrays.
    pub(crate) index: Vec<u32>,
    /// The active region's per-body state (empty when it is off; see
    /// [`crate::active`]): mobility, disturbed flag, force at rest.
    pub(crate) mobility: Vec<u8>,
    pub(crate) disturbed: Vec<u8>,
    pub(crate) rest_force: Vec<S::Vector>,
}

impl<S: Space> Default for Particles<S> {
    fn default() -> Self {
        Self::new()
    }
}

impl<S: Space> Particles<S> {
    /// No particles.
    pub fn new() -> Self {
        Self {
            id: Vec::new(),
            position: Vec::new(),
            velocity: Vec::new(),
            angular_velocity: Vec::new(),
            force: Vec::new(),
            torque: Vec::new(),
            radius: Vec::new(),
            mass: Vec::new(),
            inv_mass: Vec::new(),
            inv_inertia: Vec::new(),
            kind: Vec::new(),
            index: Vec::new(),
            mobility: Vec::new(),
            disturbed: Vec::new(),
            rest_force: Vec::new(),
        }
    }

    /// No particles, with room for `n` without reallocating (a loaded bed
    /// is built at its exact size).
    pub fn with_capacity(n: usize) -> Self {
        let mut p = Self::new();
        p.reserve_exact(n);
        p
    }

    /// Room for exactly `additional` more particles in every array (as
    /// [`Vec::reserve_exact`]); e.g. before adding one intruder to a bed
    /// loaded at exact size, which would otherwise double every array.
    /// The active region's arrays grow only when it is on.
    pub fn reserve_exact(&mut self, additional: usize) {
        self.id.reserve_exact(additional);
        self.position.reserve_exact(additional);
        self.velocity.reserve_exact(additional);
        self.angular_velocity.reserve_exact(additional);
        self.force.reserve_exact(additional);
        self.torque.reserve_exact(additional);
        self.radius.reserve_exact(additional);
        self.mass.reserve_exact(additional);
        self.inv_mass.reserve_exact(additional);
        self.inv_inertia.reserve_exact(additional);
        self.kind.reserve_exact(additional);
        self.index.reserve_exact(additional);
        if !self.mobility.is_empty() {
            self.mobility.reserve_exact(additional);
            self.disturbed.reserve_exact(additional);
            self.rest_force.reserve_exact(additional);
        }
    }

    /// Adds a grain (radius and mass finite and > 0, finite position and
    /// velocity); returns its stable id. Its moment of inertia is that of a
    /// uniform disk (2D) or sphere (3D).
    pub fn push(
        &mut self,
        position: S::Vector,
        velocity: S::Vector,
        radius: f64,
        mass: f64,
    ) -> Result<u32, DemError> {
        self.push_kind(position, velocity, radius, mass, Kind::GRAIN)
    }

    /// [`Particles::push`] for a body of kind `kind`. Every body that is not
    /// a [`Kind::GRAIN`] scans its neighbours by its own reach (the cell
    /// grid is sized for the grains), whatever its size.
    pub fn push_kind(
        &mut self,
        position: S::Vector,
        velocity: S::Vector,
        radius: f64,
        mass: f64,
        kind: Kind,
    ) -> Result<u32, DemError> {
        check_positive("radius", radius)?;
        check_positive("mass", mass)?;
        if !S::is_finite(&position) {
            return Err(invalid("position", format!("{position:?}"), "finite"));
        }
        if !S::is_finite(&velocity) {
            return Err(invalid("velocity", format!("{velocity:?}"), "finite"));
        }
        let id = u32::try_from(self.id.len())
            .map_err(|_| invalid("particle count", self.id.len(), "< 2^32"))?;
        self.index.push(id);
        self.id.push(id);
        self.position.push(position);
        self.velocity.push(velocity);
        self.angular_velocity.push(S::zero_angular());
        self.force.push(S::zero());
        self.torque.push(S::zero_angular());
        self.radius.push(radius);
        self.mass.push(mass);
        self.inv_mass.push(1.0 / mass);
        self.inv_inertia
            .push(1.0 / (S::INERTIA_FACTOR * mass * radius * radius));
        self.kind.push(kind);
        if !self.mobility.is_empty() {
            // A body added while the active region is on moves.
            self.mobility.push(crate::active::ACTIVE);
            self.disturbed.push(0);
            self.rest_force.push(S::zero());
        }
        Ok(id)
    }

    /// Heap bytes held by the arrays (their capacities).
    pub(crate) fn heap_bytes(&self) -> usize {
        use crate::memory::bytes;
        bytes(&self.id)
            + bytes(&self.position)
            + bytes(&self.velocity)
            + bytes(&self.angular_velocity)
            + bytes(&self.force)
            + bytes(&self.torque)
            + bytes(&self.radius)
            + bytes(&self.mass)
            + bytes(&self.inv_mass)
            + bytes(&self.inv_inertia)
            + bytes(&self.kind)
            + bytes(&self.index)
            + bytes(&self.mobility)
            + bytes(&self.disturbed)
            + bytes(&self.rest_force)
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.id.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.id.is_empty()
    }

    /// Current array index of the particle with stable id `id`.
    pub fn index_of(&self, id: u32) -> Option<usize> {
        self.index.get(id as usize).map(|&i| i as usize)
    }

    /// Stable ids, in array order.
    pub fn ids(&self) -> &[u32] {
        &self.id
    }
    /// Positions of the centres.
    pub fn positions(&self) -> &[S::Vector] {
        &self.position
    }
    /// Velocities.
    pub fn velocities(&self) -> &[S::Vector] {
        &self.velocity
    }
    /// Angular velocities (stay zero under laws without tangential force).
    pub fn angular_velocities(&self) -> &[S::Angular] {
        &self.angular_velocity
    }
    /// Contact forces from the last force evaluation (gravity excluded).
    pub fn forces(&self) -> &[S::Vector] {
        &self.force
    }
    /// Contact torques from the last force evaluation.
    pub fn torques(&self) -> &[S::Angular] {
        &self.torque
    }
    /// Radii.
    pub fn radii(&self) -> &[f64] {
        &self.radius
    }
    /// Masses.
    pub fn masses(&self) -> &[f64] {
        &self.mass
    }
    /// Kinds.
    pub fn kinds(&self) -> &[Kind] {
        &self.kind
    }
    /// Moments of inertia about the centre (`½ m r²` disk, `⅖ m r²` sphere).
    pub fn inertia(&self, index: usize) -> f64 {
        1.0 / self.inv_inertia[index]
    }
    /// Mutable velocities.
    pub fn velocities_mut(&mut self) -> &mut [S::Vector] {
        &mut self.velocity
    }
    /// Mutable angular velocities.
    pub fn angular_velocities_mut(&mut self) -> &mut [S::Angular] {
        &mut self.angular_velocity
    }
    /// Mutable positions (a simulation owning these particles rebuilds its
    /// neighbour list after any change made through it).
    pub fn positions_mut(&mut self) -> &mut [S::Vector] {
        &mut self.position
    }

    /// Reorders every array so that new index `k` holds old index `order[k]`,
    /// in place: only the bodies whose index changes are moved
    /// ([`crate::permutation`]).
    pub(crate) fn permute(&mut self, order: &[u32]) {
        let cycles = crate::permutation::Cycles::of(order);
        cycles.apply(&mut self.id);
        cycles.apply(&mut self.position);
        cycles.apply(&mut self.velocity);
        cycles.apply(&mut self.angular_velocity);
        cycles.apply(&mut self.force);
        cycles.apply(&mut self.torque);
        cycles.apply(&mut self.radius);
        cycles.apply(&mut self.mass);
        cycles.apply(&mut self.inv_mass);
        cycles.apply(&mut self.inv_inertia);
        cycles.apply(&mut self.kind);
        cycles.apply(&mut self.mobility);
        cycles.apply(&mut self.disturbed);
        cycles.apply(&mut self.rest_force);
        for &k in cycles.moved() {
            self.index[self.id[k as usize] as usize] = k;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use contact_laws::{Dim3, Vec3};

    /// A bed built at exact size and one body added after
    /// `reserve_exact(1)` holds n + 1 bodies' bytes, not the 2n a doubling
    /// push would leave.
    #[test]
    fn exact_capacity_survives_one_more_body() {
        let per_body = Particles::<Dim3>::with_capacity(1).heap_bytes();
        assert!(per_body > 0);
        let n = 1000;
        let mut p = Particles::<Dim3>::with_capacity(n);
        for i in 0..n {
            p.push(Vec3::new(i as f64, 0.0, 0.0), Vec3::zeros(), 0.5, 1.0)
                .unwrap();
        }
        assert!(p.heap_bytes() <= n * per_body);
        p.reserve_exact(1);
        p.push(Vec3::new(-5.0, 0.0, 0.0), Vec3::zeros(), 2.0, 10.0)
            .unwrap();
        assert!(p.heap_bytes() <= (n + 1) * per_body, "{}", p.heap_bytes());
        // Without the reservation the push doubles every array.
        let mut q = Particles::<Dim3>::with_capacity(n);
        for i in 0..=n {
            q.push(Vec3::new(i as f64, 0.0, 0.0), Vec3::zeros(), 0.5, 1.0)
                .unwrap();
        }
        assert!(q.heap_bytes() >= 3 * n * per_body / 2);
    }
}
