//! A simulation's whole state as bytes, and a simulation resumed from them:
//! the run continues bit for bit as if it had never stopped.
//!
//! A step depends on more than the bodies: the neighbour list of the last
//! rebuild (its pairs, their order and their springs), the positions at
//! that rebuild (which decide the next one) and the forces of the last
//! evaluation (the next opening half kick uses them). A restart from the
//! bodies alone rebuilds the list at another step and re-evaluates the
//! forces, which changes the bits. So a checkpoint holds all of it; only
//! the law (which the caller names, as it names its type) and the thread
//! count (which cannot change the result) are given again.
//!
//! The active region's state is not saved: a checkpoint of a run with the
//! region on is refused.

use contact_laws::{ContactLaw, HistoryValues, Kind, Space};

use super::{PhaseTimes, Simulation};
use crate::active::Movers;
use crate::domain::{Domain, Wall};
use crate::error::{DemError, invalid};
use crate::neighbor::NeighborList;
use crate::neighbor::grid::Grid;
use crate::parallel::Parallelism;
use crate::particles::Particles;
use crate::simulation::Config;

/// The first bytes of a checkpoint, and its layout's version.
const MAGIC: &[u8; 8] = b"DEMCKPT\0";
const LAYOUT: u32 = 1;

impl<S: Space, L: ContactLaw<S>> Simulation<S, L> {
    /// The whole state at this step boundary, ending in an FNV-1a-64
    /// checksum: the bodies, the neighbour list of the last rebuild (pairs,
    /// order, springs), the positions at that rebuild, the last forces,
    /// gravity, drag, time step and domain. [`Simulation::resume`] takes the
    /// run up bit for bit, on any thread count. Refused while the active
    /// region is on (its state is not saved).
    ///
    /// ```
    /// use contact_laws::{Contact, Dim2, Frictionless, Hookean, Viscous, Vec2};
    /// use dem_core::{Config, Domain, Parallelism, Particles, Simulation};
    /// let law = Contact::new(Hookean::new(1e3)?, Viscous::new(1.0)?, Frictionless);
    /// let mut p = Particles::<Dim2>::new();
    /// p.push(Vec2::new(0.0, 0.0), Vec2::new(0.3, 0.0), 0.5, 1.0)?;
    /// p.push(Vec2::new(1.02, 0.0), Vec2::zeros(), 0.5, 1.0)?;
    /// let cfg = Config::new(1e-3).with_skin(0.05);
    /// let mut whole = Simulation::new(p, law, Domain::open(), cfg)?;
    /// whole.run(300, |_| std::ops::ControlFlow::Continue(()))?;
    /// let saved = whole.checkpoint()?;
    /// let mut resumed = Simulation::<Dim2, _>::resume(&saved, law, Parallelism::Threads(1))?;
    /// whole.run(700, |_| std::ops::ControlFlow::Continue(()))?;
    /// resumed.run(700, |_| std::ops::ControlFlow::Continue(()))?;
    /// assert_eq!(whole.particles().positions(), resumed.particles().positions());
    /// # Ok::<(), dem_core::DemError>(())
    /// ```
    pub fn checkpoint(&self) -> Result<Vec<u8>, DemError> {
        if self.active.is_some() {
            return Err(invalid(
                "active region",
                "on",
                "off for a checkpoint (its state is not saved)",
            ));
        }
        let mut w = Writer::default();
        w.bytes.extend_from_slice(MAGIC);
        for n in [LAYOUT, S::DIM as u32, S::ANGULAR_DIM as u32] {
            w.u32(n);
        }
        w.u64(<L::History as HistoryValues>::LEN as u64);
        w.u64(self.step);
        w.f64(self.time);
        w.f64(self.max_overlap_ratio);
        w.u8(self.stale as u8);
        let c = &self.config;
        w.f64(c.dt);
        w.vector::<S>(&c.gravity);
        w.f64(c.skin);
        w.f64(c.max_overlap_ratio);
        w.f64(c.drag);
        w.u64(self.domain.walls.len() as u64);
        for wall in &self.domain.walls {
            w.vector::<S>(&wall.point);
            w.vector::<S>(&wall.normal);
            w.u8(wall.kind.0);
        }
        for axis in self.domain.periodic {
            w.u8(axis.is_some() as u8);
            let (lo, hi) = axis.unwrap_or((0.0, 0.0));
            w.f64(lo);
            w.f64(hi);
        }
        let p = &self.particles;
        w.u32s(&p.id);
        w.vectors::<S>(&p.position);
        w.vectors::<S>(&p.velocity);
        w.angulars::<S>(&p.angular_velocity);
        w.vectors::<S>(&p.force);
        w.angulars::<S>(&p.torque);
        for v in [&p.radius, &p.mass, &p.inv_mass, &p.inv_inertia] {
            w.f64s(v);
        }
        w.u8s(&p.kind.iter().map(|k| k.0).collect::<Vec<_>>());
        w.u32s(&p.index);
        w.u8s(&p.mobility);
        w.u8s(&p.disturbed);
        w.vectors::<S>(&p.rest_force);
        let l = &self.list;
        w.u32s(&l.offsets);
        w.u32s(&l.partners);
        w.histories(&l.history);
        w.u32s(&l.slab_bounds);
        w.u8(l.slab_cyclic as u8);
        w.u32s(&l.serial);
        w.u32s(&l.wall_offsets);
        w.u32s(&l.wall_ids);
        w.histories(&l.wall_history);
        w.u64(l.rebuilds);
        w.u64(l.kept_rows);
        w.u8(l.last_grid.is_some() as u8);
        if let Some(g) = &l.last_grid {
            for k in 0..3 {
                w.f64(g.origin[k]);
                w.f64(g.inv_width[k]);
                w.u64(g.n[k] as u64);
                w.u8(g.periodic[k] as u8);
                w.u64(g.order[k] as u64);
            }
        }
        w.vectors::<S>(&self.reference);
        w.vectors::<S>(&self.wall_reference);
        w.vectors::<S>(&self.new_force);
        w.angulars::<S>(&self.new_torque);
        let sum = crate::io::fnv1a64(&w.bytes);
        w.u64(sum);
        Ok(w.bytes)
    }

    /// The simulation `bytes` ([`Simulation::checkpoint`]) hold, under
    /// `law` (the checkpointed run's, which the bytes cannot name) on
    /// `parallelism`'s threads: its next step is the one the checkpointed
    /// run would have taken. Bytes of another space, of a law with another
    /// history layout, or damaged, are refused.
    pub fn resume(bytes: &[u8], law: L, parallelism: Parallelism) -> Result<Self, DemError> {
        let bad = |reason: &str| DemError::Checkpoint {
            reason: reason.to_string(),
        };
        if bytes.len() < MAGIC.len() + 8 || &bytes[..MAGIC.len()] != MAGIC {
            return Err(bad("not a dem-core checkpoint (its first bytes)"));
        }
        let (body, tail) = bytes.split_at(bytes.len() - 8);
        let sum = u64::from_le_bytes(tail.try_into().unwrap_or([0; 8]));
        if crate::io::fnv1a64(body) != sum {
            return Err(bad("its checksum does not match (damaged or truncated)"));
        }
        let mut r = Reader {
            bytes: body,
            at: MAGIC.len(),
        };
        if r.u32()? != LAYOUT {
            return Err(bad("written by another layout version"));
        }
        if r.u32()? as usize != S::DIM || r.u32()? as usize != S::ANGULAR_DIM {
            return Err(bad("of another space (2D against 3D)"));
        }
        if r.u64()? as usize != <L::History as HistoryValues>::LEN {
            return Err(bad("of a law with another contact-history layout"));
        }
        let step = r.u64()?;
        let time = r.f64()?;
        let max_overlap_ratio = r.f64()?;
        let stale = r.u8()? != 0;
        let config = Config::<S> {
            dt: r.f64()?,
            gravity: r.vector::<S>()?,
            skin: r.f64()?,
            max_overlap_ratio: r.f64()?,
            drag: r.f64()?,
            parallelism,
        };
        let mut domain = Domain::<S>::open();
        for _ in 0..r.len()? {
            domain.walls.push(Wall {
                point: r.vector::<S>()?,
                normal: r.vector::<S>()?,
                kind: Kind(r.u8()?),
            });
        }
        for k in 0..3 {
            let on = r.u8()? != 0;
            let (lo, hi) = (r.f64()?, r.f64()?);
            domain.periodic[k] = on.then_some((lo, hi));
        }
        let mut particles = Particles::<S>::new();
        particles.id = r.u32s()?;
        particles.position = r.vectors::<S>()?;
        particles.velocity = r.vectors::<S>()?;
        particles.angular_velocity = r.angulars::<S>()?;
        particles.force = r.vectors::<S>()?;
        particles.torque = r.angulars::<S>()?;
        particles.radius = r.f64s()?;
        particles.mass = r.f64s()?;
        particles.inv_mass = r.f64s()?;
        particles.inv_inertia = r.f64s()?;
        particles.kind = r.u8s()?.into_iter().map(Kind).collect();
        particles.index = r.u32s()?;
        particles.mobility = r.u8s()?;
        particles.disturbed = r.u8s()?;
        particles.rest_force = r.vectors::<S>()?;
        let mut list = NeighborList::<L::History>::empty();
        list.offsets = r.u32s()?;
        list.partners = r.u32s()?;
        list.history = r.histories()?;
        list.slab_bounds = r.u32s()?;
        list.slab_cyclic = r.u8()? != 0;
        list.serial = r.u32s()?;
        list.wall_offsets = r.u32s()?;
        list.wall_ids = r.u32s()?;
        list.wall_history = r.histories()?;
        list.rebuilds = r.u64()?;
        list.kept_rows = r.u64()?;
        if r.u8()? != 0 {
            let mut g = Grid::unit();
            for k in 0..3 {
                g.origin[k] = r.f64()?;
                g.inv_width[k] = r.f64()?;
                g.n[k] = r.u64()? as usize;
                g.periodic[k] = r.u8()? != 0;
                g.order[k] = r.u64()? as usize;
            }
            list.last_grid = Some(g);
        }
        let reference = r.vectors::<S>()?;
        let wall_reference = r.vectors::<S>()?;
        let new_force = r.vectors::<S>()?;
        let new_torque = r.angulars::<S>()?;
        if r.at != r.bytes.len() {
            return Err(bad("longer than its layout"));
        }
        let n = particles.id.len();
        let consistent = [
            particles.position.len(),
            particles.velocity.len(),
            particles.force.len(),
            particles.radius.len(),
            particles.mass.len(),
            particles.inv_mass.len(),
            particles.inv_inertia.len(),
            particles.kind.len(),
            reference.len(),
        ]
        .iter()
        .all(|&m| m == n)
            && list.offsets.len() == n + 1
            && list.history.len() == list.partners.len()
            && list.wall_history.len() == list.wall_ids.len()
            && list
                .offsets
                .last()
                .is_some_and(|&e| e as usize == list.partners.len())
            && list.partners.iter().all(|&j| (j as usize) < n)
            && particles.id.iter().all(|&id| {
                particles
                    .index
                    .get(id as usize)
                    .is_some_and(|&i| (i as usize) < n)
            });
        if !consistent {
            return Err(bad(
                "its arrays disagree in length (not written by this engine)",
            ));
        }
        config.validate()?;
        let pool = config.parallelism.pool()?;
        let periods = domain.periods();
        Ok(Self {
            particles,
            law,
            domain,
            config,
            pool,
            list,
            reference,
            wall_reference,
            periods,
            step,
            time,
            max_overlap_ratio,
            stale,
            new_force,
            new_torque,
            times: PhaseTimes::default(),
            active: None,
            wake: Vec::new(),
            movers: Movers::default(),
        })
    }
}

/// Little-endian numbers, each array after its length.
#[derive(Default)]
struct Writer {
    bytes: Vec<u8>,
}

impl Writer {
    fn u8(&mut self, v: u8) {
        self.bytes.push(v);
    }
    fn u32(&mut self, v: u32) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }
    fn u8s(&mut self, v: &[u8]) {
        self.u64(v.len() as u64);
        self.bytes.extend_from_slice(v);
    }
    fn u32s(&mut self, v: &[u32]) {
        self.u64(v.len() as u64);
        v.iter().for_each(|&x| self.u32(x));
    }
    fn f64s(&mut self, v: &[f64]) {
        self.u64(v.len() as u64);
        v.iter().for_each(|&x| self.f64(x));
    }
    fn vector<S: Space>(&mut self, v: &S::Vector) {
        (0..S::DIM).for_each(|k| self.f64(S::component(v, k)));
    }
    fn vectors<S: Space>(&mut self, v: &[S::Vector]) {
        self.u64(v.len() as u64);
        v.iter().for_each(|x| self.vector::<S>(x));
    }
    fn angulars<S: Space>(&mut self, v: &[S::Angular]) {
        self.u64(v.len() as u64);
        for w in v {
            (0..S::ANGULAR_DIM).for_each(|k| self.f64(S::angular_component(w, k)));
        }
    }
    fn histories<H: HistoryValues>(&mut self, v: &[H]) {
        let mut values = Vec::with_capacity(v.len() * H::LEN);
        v.iter().for_each(|h| h.to_values(&mut values));
        self.u64(v.len() as u64);
        values.iter().for_each(|&x| self.f64(x));
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], DemError> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| DemError::Checkpoint {
            reason: "shorter than its layout".to_string(),
        })?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn u8(&mut self) -> Result<u8, DemError> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, DemError> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().unwrap_or([0; 4]),
        ))
    }
    fn u64(&mut self) -> Result<u64, DemError> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().unwrap_or([0; 8]),
        ))
    }
    fn f64(&mut self) -> Result<f64, DemError> {
        Ok(f64::from_bits(self.u64()?))
    }
    /// An array's length, refused when the bytes left cannot hold its
    /// elements of `size` bytes each.
    fn len_of(&mut self, size: usize) -> Result<usize, DemError> {
        let n = self.u64()?;
        if n.saturating_mul(size as u64) > (self.bytes.len() - self.at) as u64 {
            return Err(DemError::Checkpoint {
                reason: "an array longer than the bytes left".to_string(),
            });
        }
        Ok(n as usize)
    }
    fn len(&mut self) -> Result<usize, DemError> {
        self.len_of(1)
    }
    fn u8s(&mut self) -> Result<Vec<u8>, DemError> {
        let n = self.len()?;
        Ok(self.take(n)?.to_vec())
    }
    fn u32s(&mut self) -> Result<Vec<u32>, DemError> {
        let n = self.len()?;
        (0..n).map(|_| self.u32()).collect()
    }
    fn f64s(&mut self) -> Result<Vec<f64>, DemError> {
        let n = self.len()?;
        (0..n).map(|_| self.f64()).collect()
    }
    fn vector<S: Space>(&mut self) -> Result<S::Vector, DemError> {
        let mut c = [0.0; 3];
        for x in c.iter_mut().take(S::DIM) {
            *x = self.f64()?;
        }
        Ok(S::from_fn(|k| c[k]))
    }
    fn vectors<S: Space>(&mut self) -> Result<Vec<S::Vector>, DemError> {
        let n = self.len()?;
        (0..n).map(|_| self.vector::<S>()).collect()
    }
    fn angulars<S: Space>(&mut self) -> Result<Vec<S::Angular>, DemError> {
        let n = self.len()?;
        (0..n)
            .map(|_| {
                let mut c = [0.0; 3];
                for x in c.iter_mut().take(S::ANGULAR_DIM) {
                    *x = self.f64()?;
                }
                Ok(S::angular_from_fn(|k| c[k]))
            })
            .collect()
    }
    fn histories<H: HistoryValues>(&mut self) -> Result<Vec<H>, DemError> {
        let n = self.len_of(8 * H::LEN)?;
        let values: Vec<f64> = (0..n * H::LEN)
            .map(|_| self.f64())
            .collect::<Result<_, _>>()?;
        Ok((0..n)
            .map(|i| H::from_values(&values[i * H::LEN..(i + 1) * H::LEN]))
            .collect())
    }
}
