//! Neighbour search: a linked-cell grid feeding a half Verlet list with a
//! skin, particles re-sorted by cell at every rebuild, and per-pair contact
//! history carried across rebuilds pair by pair.
//!
//! Each pair is stored once, under its *owner*: the wide body of a pair of
//! one wide body (any body that is not a [`Kind::GRAIN`], e.g. the
//! intruder) and one grain, else the particle with the lower stable id. A
//! pair thus keeps its orientation — and its history — however the
//! particles are re-sorted. Cells are sized for the grains; a wide body
//! scans as many cells as its own reach needs, so an intruder ten grains
//! wide does not make every grain's neighbourhood a hundred times larger.
//! Which bodies are wide is the bodies' kind, never a guess from their size.
//!
//! The sorted particles are also cut into *slabs*: runs of whole cell layers
//! across the grid's slowest axis (the one with the most cells: many slabs
//! of equal work across a wide, shallow bed). A grain's partners lie in
//! its own slab or the next one either side, so slabs three apart never
//! touch the same particle: the force pass runs the slabs in three colours,
//! each colour in parallel, adding every reaction straight onto the partner.
//! Owners whose partners reach further (large bodies) are listed apart and
//! run last, one at a time. Each particle's force is thus summed in one fixed
//! order whatever the thread count, with no per-pair reaction buffer.
//!
//! With the active region on ([`crate::active`]), a rebuild the step asks
//! for keeps the row of every grain that is frozen and still where it was
//! at the last rebuild, when no body in its 3^D cells has moved, all its old
//! partners are unmoved and the grid is the last one: that row is what a
//! search would find (the same bodies at the same places in the same
//! cells), so it is copied, mapped to the new order, instead of searched.
//! The bodies' order, the rows and their history are a full rebuild's.

pub(crate) mod grid;
mod history;
mod search;
mod spare;

use contact_laws::{Kind, Space};

use crate::colour::Slabs;
use crate::domain::Domain;
use crate::error::{DemError, invalid};
use crate::particles::Particles;
use grid::Grid;
use history::{OldLists, carry as carry_history};
use search::{Reuse, find_pairs};
use spare::Spare;

/// The half neighbour list with its history, its slabs and the wall list.
#[derive(Clone, Debug)]
pub(crate) struct NeighborList<H> {
    /// Pairs of owner `i` are `offsets[i]..offsets[i+1]`.
    pub offsets: Vec<u32>,
    /// Partner index of each pair.
    pub partners: Vec<u32>,
    /// Contact history of each pair (oriented owner → partner).
    pub history: Vec<H>,
    /// Slab `s` holds the particles `slab_bounds[s]..slab_bounds[s + 1]`.
    pub slab_bounds: Vec<u32>,
    /// Whether the first and last slabs are neighbours (a periodic slab axis
    /// with at least three slabs; their number is then a multiple of 3).
    pub slab_cyclic: bool,
    /// Owners with a partner outside their own and the adjacent slabs, in
    /// increasing order: run one at a time after the slabs.
    pub serial: Vec<u32>,
    /// Wall candidates of particle `i`: `wall_ids[wall_offsets[i]..]`.
    pub wall_offsets: Vec<u32>,
    pub wall_ids: Vec<u32>,
    pub wall_history: Vec<H>,
    /// Number of rebuilds so far.
    pub rebuilds: u64,
    /// Rows kept without a search, over all rebuilds.
    pub kept_rows: u64,
    /// The grid of the last rebuild (a row may be kept only on the same grid).
    pub last_grid: Option<Grid>,
    /// Arrays of an earlier list that the next rebuild writes over.
    spare: Spare<H>,
}

impl<H: Copy + Default + PartialEq + Send + Sync> NeighborList<H> {
    pub fn empty() -> Self {
        Self {
            offsets: vec![0],
            partners: Vec::new(),
            history: Vec::new(),
            slab_bounds: vec![0, 0],
            slab_cyclic: false,
            serial: Vec::new(),
            wall_offsets: vec![0],
            wall_ids: Vec::new(),
            wall_history: Vec::new(),
            rebuilds: 0,
            kept_rows: 0,
            last_grid: None,
            spare: Spare::default(),
        }
    }

    /// Heap bytes held: (the lists, the springs), spare arrays included.
    pub fn heap_bytes(&self) -> (usize, usize) {
        use crate::memory::bytes;
        let (spare_list, spare_springs) = self.spare.heap_bytes();
        (
            bytes(&self.offsets)
                + bytes(&self.partners)
                + bytes(&self.slab_bounds)
                + bytes(&self.serial)
                + bytes(&self.wall_offsets)
                + bytes(&self.wall_ids)
                + spare_list,
            bytes(&self.history) + bytes(&self.wall_history) + spare_springs,
        )
    }

    /// Re-sorts `particles` by cell and rebuilds every list, carrying the
    /// history of pairs that persist. `unmoved` (in the present order, when
    /// given) marks bodies that have not moved since the last rebuild: on
    /// the same grid, those whose neighbourhood has not moved either keep
    /// their rows without a search (the rows a search would find).
    pub fn rebuild<S: Space>(
        &mut self,
        particles: &mut Particles<S>,
        domain: &Domain<S>,
        skin: f64,
        unmoved: Option<&[bool]>,
        pool: &rayon::ThreadPool,
    ) -> Result<(), DemError> {
        let n = particles.len();
        // Taken first: a rebuild that fails leaves no grid to keep rows on.
        let last_grid = self.last_grid.take();
        for x in particles.position.iter_mut() {
            domain.wrap(x);
        }
        // Wide bodies (every kind but grains, e.g. an intruder) must not set
        // the cell size: cells fit the grains, and each wide body scans as
        // many cells as its own reach needs.
        let r_max = particles.radius.iter().copied().fold(0.0, f64::max);
        let wide: Vec<bool> = particles.kind.iter().map(|&k| k != Kind::GRAIN).collect();
        let r_grain = particles
            .radius
            .iter()
            .zip(&wide)
            .filter(|(_, w)| !**w)
            .map(|(&r, _)| r)
            .fold(0.0, f64::max);
        // With no grains at all, the bodies themselves size the cells.
        let r_small = if r_grain > 0.0 { r_grain } else { r_max };
        let cutoff = 2.0 * r_small + skin;
        for (&r, &w) in particles.radius.iter().zip(&wide) {
            if w {
                for a in 0..S::DIM {
                    if let Some((lo, hi)) = domain.periodic_bounds(a)
                        && hi - lo < 2.0 * (r + r_max + skin)
                    {
                        return Err(invalid(
                            "periodic length",
                            hi - lo,
                            "> 2 × (largest body's radius + largest radius + skin)",
                        ));
                    }
                }
            }
        }
        let grid = Grid::new::<S>(&particles.position, domain, cutoff)?;
        let binned = grid.bin::<S>(&particles.position);
        let unmoved = unmoved.filter(|u| {
            u.len() == n && last_grid.as_ref() == Some(&grid) && self.offsets.len() == n + 1
        });
        // In the new order, and whether each cell has a moved body in its
        // 3^D neighbourhood: marked from the moved bodies' cells outwards
        // (the neighbourhood relation is symmetric), so the cost follows
        // the moved bodies, not the cells.
        let reuse_flags = unmoved.map(|u| {
            let now: Vec<bool> = binned.order.iter().map(|&o| u[o as usize]).collect();
            let mut new_of_old = vec![0u32; n];
            for (k, &o) in binned.order.iter().enumerate() {
                new_of_old[o as usize] = k as u32;
            }
            let mut moved_cell = vec![false; grid.total()];
            let mut near_moved = vec![false; grid.total()];
            let mut around = Vec::with_capacity(27);
            for (k, &c) in binned.sorted_cell.iter().enumerate() {
                if !now[k] && !std::mem::replace(&mut moved_cell[c as usize], true) {
                    let x = particles.position[binned.order[k] as usize];
                    grid.neighbours::<S>(grid.coords::<S>(&x), 1, &mut around);
                    for &(nc, _) in &around {
                        near_moved[nc] = true;
                    }
                }
            }
            (u, now, near_moved, new_of_old)
        });
        // Keep what is needed to carry history (nothing for zero-size
        // history) or to keep rows.
        let carry = std::mem::size_of::<H>() > 0;
        let keeps_rows = reuse_flags.is_some();
        let old = if carry || keeps_rows {
            // Only the set springs when no row is kept: the old lists
            // are at the rebuild's memory peak beside the new ones.
            Some(OldLists::take(self, !keeps_rows))
        } else {
            // Nothing to carry: the old lists go before the new are built.
            self.partners = Vec::new();
            self.wall_ids = Vec::new();
            self.spare = Spare::default();
            None
        };
        particles.permute(&binned.order);
        let slabs = Slabs::new(&grid, S::DIM, &binned.start, n);
        let reuse = match (&reuse_flags, &old) {
            (Some((unmoved_old, unmoved, near_moved, new_of_old)), Some(old)) => Some(Reuse {
                old_serial: &self.serial,
                unmoved,
                unmoved_old,
                near_moved,
                order: &binned.order,
                new_of_old,
                old_partners: old.partners(),
                old_offsets: old.offsets(),
            }),
            _ => None,
        };
        let found = find_pairs(
            particles,
            &grid,
            &binned,
            &slabs,
            domain,
            skin,
            r_max,
            reuse.as_ref(),
            &mut self.spare,
            pool,
        );
        let found_kept = found.kept;
        let (history, wall_history) = carry_history(
            old.as_ref().filter(|_| carry),
            &found,
            &binned.order,
            &mut self.spare,
            pool,
        );
        // Full old lists (rows were kept from them) are the next rebuild's
        // spare; set-only ones are too small to be one.
        if keeps_rows && let Some(old) = old {
            self.spare = old.into_spare();
        }
        self.offsets = found.offsets;
        self.partners = found.partners;
        self.history = history;
        self.slab_bounds = slabs.bounds;
        self.slab_cyclic = slabs.cyclic;
        self.serial = found.serial;
        self.wall_offsets = found.wall_offsets;
        self.wall_ids = found.wall_ids;
        self.wall_history = wall_history;
        self.rebuilds += 1;
        self.kept_rows += found_kept as u64;
        self.last_grid = Some(grid);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::Wall;
    use crate::parallel::Parallelism;
    use contact_laws::{Dim3, Vec3};

    /// History entries follow their pair (by ids) through moves, re-sorts
    /// and rebuilds; new pairs start from the default.
    #[test]
    fn history_follows_pairs_across_rebuilds() {
        let pool = Parallelism::Threads(2).pool().unwrap();
        let mut p = Particles::<Dim3>::new();
        // A jittered 14³ lattice, spacing just above one diameter.
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for k in 0..14usize.pow(3) {
            let (a, b, c) = (k % 14, (k / 14) % 14, k / 196);
            let x = Vec3::new(
                a as f64 + 0.1 * rnd(),
                b as f64 + 0.1 * rnd(),
                c as f64 + 0.5 + 0.1 * rnd(),
            );
            p.push(x, Vec3::zeros(), 0.5, 1.0).unwrap();
        }
        let domain = Domain::open().with_wall(Wall::<Dim3>::axis(2, 0.0, true).unwrap());
        let mut list = NeighborList::<(u32, u32)>::empty();
        list.rebuild(&mut p, &domain, 0.3, None, &pool).unwrap();
        // Tag every pair and wall entry with its ids.
        let tag = |list: &mut NeighborList<(u32, u32)>, p: &Particles<Dim3>| {
            for i in 0..p.len() {
                for k in list.offsets[i] as usize..list.offsets[i + 1] as usize {
                    list.history[k] = (p.id[i], p.id[list.partners[k] as usize]);
                }
                for k in list.wall_offsets[i] as usize..list.wall_offsets[i + 1] as usize {
                    list.wall_history[k] = (p.id[i], 1000 + list.wall_ids[k]);
                }
            }
        };
        tag(&mut list, &p);
        let before = list.partners.len();
        for round in 0..3 {
            // Move every particle a little (a different cell order results).
            for x in p.position.iter_mut() {
                *x += Vec3::new(0.2 * rnd(), 0.2 * rnd(), 0.2 * rnd());
            }
            list.rebuild(&mut p, &domain, 0.3, None, &pool).unwrap();
            let (mut carried, mut fresh) = (0, 0);
            for i in 0..p.len() {
                assert!(list.offsets[i + 1] >= list.offsets[i]);
                for k in list.offsets[i] as usize..list.offsets[i + 1] as usize {
                    let j = list.partners[k] as usize;
                    assert!(
                        p.id[i] < p.id[j],
                        "owner must be the lower id (equal radii here)"
                    );
                    let h = list.history[k];
                    if h == (0, 0) {
                        fresh += 1;
                    } else {
                        assert_eq!(h, (p.id[i], p.id[j]), "round {round}");
                        carried += 1;
                    }
                }
                for k in list.wall_offsets[i] as usize..list.wall_offsets[i + 1] as usize {
                    let h = list.wall_history[k];
                    assert!(h == (0, 0) || h == (p.id[i], 1000 + list.wall_ids[k]));
                }
            }
            assert!(
                carried > before / 2,
                "round {round}: only {carried} carried"
            );
            assert!(
                fresh > 0,
                "round {round}: the moves should create new pairs"
            );
            tag(&mut list, &p);
        }
        // The slabs cover the particles in order, and every owner not run
        // apart has its partners in its own or an adjacent slab.
        let b = &list.slab_bounds;
        assert_eq!((b[0], *b.last().unwrap()), (0, p.len() as u32));
        assert!(b.windows(2).all(|w| w[0] <= w[1]));
        assert!(b.len() > 4, "{} slabs", b.len() - 1);
        let slab = |i: usize| b.partition_point(|&x| x as usize <= i) - 1;
        for i in 0..p.len() {
            if list.serial.binary_search(&(i as u32)).is_ok() {
                continue;
            }
            for k in list.offsets[i] as usize..list.offsets[i + 1] as usize {
                let j = list.partners[k] as usize;
                assert!(slab(i).abs_diff(slab(j)) <= 1, "{i} {j}");
            }
        }
        // Equal grains here: no owner needs to run apart.
        assert!(list.serial.is_empty());
        // Kept rows: move a third of the bodies; a rebuild that keeps the
        // rows of the others gives the lists a full rebuild gives.
        let mut q = p.clone();
        let mut fresh_list = list.clone();
        let reference = p.position.clone();
        let mut rnd_moves = Vec::new();
        for k in 0..p.len() {
            // Inside the bed: the bounding box, and so the grid, stays.
            let x = p.position[k];
            let inside = (2.0..11.0).contains(&x.x) && (2.0..11.0).contains(&x.y);
            let m = k % 3 == 0 && inside;
            let dx = if m {
                Vec3::new(0.2 * rnd(), 0.2 * rnd(), 0.0)
            } else {
                Vec3::zeros()
            };
            rnd_moves.push(dx);
        }
        for (k, dx) in rnd_moves.iter().enumerate() {
            p.position[k] += *dx;
            q.position[k] += *dx;
        }
        let unmoved: Vec<bool> = (0..p.len())
            .map(|k| p.position[k] == reference[k])
            .collect();
        list.rebuild(&mut p, &domain, 0.3, Some(&unmoved), &pool)
            .unwrap();
        fresh_list
            .rebuild(&mut q, &domain, 0.3, None, &pool)
            .unwrap();
        assert!(list.kept_rows > 0, "no row kept");
        assert_eq!(fresh_list.kept_rows, 0);
        assert_eq!(p.id, q.id);
        assert_eq!(list.offsets, fresh_list.offsets);
        assert_eq!(list.partners, fresh_list.partners);
        assert_eq!(list.history, fresh_list.history);
        assert_eq!(list.serial, fresh_list.serial);
        assert_eq!(list.wall_ids, fresh_list.wall_ids);
        assert_eq!(list.wall_history, fresh_list.wall_history);
        // Particles are sorted by cell: ids map back to indices.
        for (i, &id) in p.id.iter().enumerate() {
            assert_eq!(p.index[id as usize] as usize, i);
        }
        // A full rebuild holds no spare; one that kept rows keeps the old
        // lists as the spare.
        assert_eq!(fresh_list.spare.heap_bytes(), (0, 0));
        assert!(list.spare.heap_bytes().0 > 0 && list.spare.heap_bytes().1 > 0);
        // Written over the spare or in fresh arrays: the same lists.
        let mut cold = list.clone();
        cold.spare = Spare::default();
        let mut q = p.clone();
        let reference = p.position.clone();
        for k in (0..p.len()).step_by(5) {
            let x = p.position[k];
            if (2.0..11.0).contains(&x.x) && (2.0..11.0).contains(&x.y) {
                let dx = Vec3::new(0.1 * rnd(), 0.1 * rnd(), 0.0);
                p.position[k] += dx;
                q.position[k] += dx;
            }
        }
        let unmoved: Vec<bool> = (0..p.len())
            .map(|k| p.position[k] == reference[k])
            .collect();
        list.rebuild(&mut p, &domain, 0.3, Some(&unmoved), &pool)
            .unwrap();
        cold.rebuild(&mut q, &domain, 0.3, Some(&unmoved), &pool)
            .unwrap();
        assert_eq!(p.id, q.id);
        assert_eq!(list.offsets, cold.offsets);
        assert_eq!(list.partners, cold.partners);
        assert_eq!(list.history, cold.history);
        assert_eq!(list.wall_offsets, cold.wall_offsets);
        assert_eq!(list.wall_ids, cold.wall_ids);
        assert_eq!(list.wall_history, cold.wall_history);
        assert_eq!(list.serial, cold.serial);
    }
}
