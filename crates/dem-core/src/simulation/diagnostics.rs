//! Diagnostics of the current state: energies, contact counts and the
//! contacts themselves. Every walk over the contacts goes through one
//! iterator of the touching pairs and walls ([`Simulation::touching`]). None
//! is part of the step, but the intruder record asks
//! [`Simulation::contacts_of`] once a step: it stays cheap for wide bodies.

use contact_laws::{
    ContactLaw, Kind, PairState, Space, WallState, effective_mass, pair_forces, wall_forces,
};

use super::Simulation;

/// A touching contact of the neighbour list, at the current positions.
#[derive(Copy, Clone, Debug)]
pub(crate) enum Touch<S: Space> {
    /// Owner `i` and partner `j` (array indices), list slot `slot`, and the
    /// minimum-image separation `x_i − x_j`.
    Pair {
        i: usize,
        j: usize,
        slot: usize,
        separation: S::Vector,
    },
    /// Body `i` against wall `wall`, wall-list slot `slot`, at signed
    /// distance `distance` from the plane.
    Wall {
        i: usize,
        wall: usize,
        slot: usize,
        distance: f64,
    },
}

impl<S: Space, L: ContactLaw<S>> Simulation<S, L> {
    /// Every touching listed pair (`|x_i − x_j| < r_i + r_j`) and touching
    /// wall (`distance < r_i`) of the owners `owners`, in list order.
    pub(crate) fn touching_of<'a, I>(&'a self, owners: I) -> impl Iterator<Item = Touch<S>> + 'a
    where
        I: IntoIterator<Item = usize>,
        I::IntoIter: 'a,
    {
        let p = &self.particles;
        let l = &self.list;
        owners.into_iter().flat_map(move |i| {
            let pairs = (l.offsets[i] as usize..l.offsets[i + 1] as usize).filter_map(move |k| {
                let j = l.partners[k] as usize;
                let d = self.domain.separation(&p.position[i], &p.position[j]);
                let s = p.radius[i] + p.radius[j];
                (S::norm_squared(&d) < s * s).then_some(Touch::Pair {
                    i,
                    j,
                    slot: k,
                    separation: d,
                })
            });
            let walls =
                (l.wall_offsets[i] as usize..l.wall_offsets[i + 1] as usize).filter_map(move |k| {
                    let w = l.wall_ids[k] as usize;
                    let distance = self.domain.walls[w].distance(&p.position[i]);
                    (distance < p.radius[i]).then_some(Touch::Wall {
                        i,
                        wall: w,
                        slot: k,
                        distance,
                    })
                });
            pairs.chain(walls)
        })
    }

    /// Every touching contact, owner by owner.
    pub(crate) fn touching(&self) -> impl Iterator<Item = Touch<S>> + '_ {
        self.touching_of(0..self.particles.len())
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
        for t in self.touching() {
            match t {
                Touch::Pair {
                    i,
                    j,
                    slot,
                    separation,
                } => {
                    let overlap = p.radius[i] + p.radius[j] - S::norm_squared(&separation).sqrt();
                    if overlap > 0.0 {
                        e += self.law.elastic_energy_between(
                            overlap,
                            [p.radius[i], p.radius[j]],
                            [p.kind[i], p.kind[j]],
                            &l.history[slot],
                        );
                    }
                }
                Touch::Wall {
                    i,
                    wall,
                    slot,
                    distance,
                } => {
                    e += self.law.elastic_energy_between(
                        p.radius[i] - distance,
                        [p.radius[i], f64::INFINITY],
                        [p.kind[i], self.domain.walls[wall].kind],
                        &l.wall_history[slot],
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

    /// Number of touching contacts (pairs and walls) at the current positions.
    pub fn contact_count(&self) -> usize {
        self.touching().count()
    }

    /// Number of bodies (particles and walls) touching each particle, in
    /// index order: [`Simulation::contacts_of`] for all particles in one
    /// pass over the neighbour list (O(N), for diagnostics such as the bed
    /// preparation's rattler test).
    pub fn contacts_per_particle(&self) -> Vec<u32> {
        let mut count = vec![0u32; self.particles.len()];
        for t in self.touching() {
            match t {
                Touch::Pair { i, j, .. } => {
                    count[i] += 1;
                    count[j] += 1;
                }
                Touch::Wall { i, .. } => count[i] += 1,
            }
        }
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
        let p = &self.particles;
        let l = &self.list;
        let dt = self.config.dt;
        let mut out = Vec::new();
        for t in self.touching() {
            match t {
                Touch::Pair {
                    i,
                    j,
                    slot,
                    separation,
                } => {
                    let state = PairState {
                        separation,
                        radii: [p.radius[i], p.radius[j]],
                        velocities: [p.velocity[i], p.velocity[j]],
                        angular_velocities: [p.angular_velocity[i], p.angular_velocity[j]],
                        effective_mass: effective_mass(p.mass[i], p.mass[j]),
                        kinds: [p.kind[i], p.kind[j]],
                    };
                    let mut h = l.history[slot];
                    if let Some(f) = pair_forces(&self.law, &state, dt, &mut h) {
                        let dist = S::norm_squared(&separation).sqrt();
                        out.push(ContactRecord {
                            i,
                            partner: Partner::Particle(j),
                            force: f.force,
                            overlap: f.overlap,
                            normal: separation * (1.0 / dist),
                        });
                    }
                }
                Touch::Wall {
                    i,
                    wall: w,
                    slot,
                    distance,
                } => {
                    let wall = &self.domain.walls[w];
                    let mut h = l.wall_history[slot];
                    let contact = WallState {
                        normal: wall.normal,
                        distance,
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
        }
        out
    }

    /// Number of bodies (particles and walls) touching particle `index`:
    /// its own pairs and walls, and the pairs it is the partner of, found
    /// among the only owners that can list it (the slabs next to its own).
    pub fn contacts_of(&self, index: usize) -> usize {
        let l = &self.list;
        let own = self.touching_of([index]).count();
        // A wide body owns its pairs with grains (`crate::neighbor`), so only
        // the other wide bodies — all serial owners — can list it: an
        // intruder's count costs its own list, not three slabs' worth.
        let as_partner = if self.particles.kind[index] != Kind::GRAIN {
            self.partner_count(index, l.serial.iter().map(|&o| o as usize))
        } else {
            let owners =
                crate::colour::owners_reaching(&l.slab_bounds, l.slab_cyclic, &l.serial, index);
            self.partner_count(index, owners)
        };
        own + as_partner
    }

    /// Touching pairs listed by `owners` (other than `index`) with `index`
    /// as the partner.
    fn partner_count(&self, index: usize, owners: impl Iterator<Item = usize>) -> usize {
        self.touching_of(owners.filter(|&o| o != index))
            .filter(|t| matches!(*t, Touch::Pair { j, .. } if j == index))
            .count()
    }
}

/// What a particle touches.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Partner {
    /// Another particle, by current array index.
    Particle(usize),
    /// A wall, by its index in [`crate::Domain::walls`].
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
