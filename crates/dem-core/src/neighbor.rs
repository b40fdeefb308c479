//! Neighbour search: a linked-cell grid feeding a half Verlet list with a
//! skin, particles re-sorted by cell at every rebuild, and per-pair contact
//! history carried across rebuilds by particle id.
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
//! along the slowest grid axis (z in 3D, y in 2D). A grain's partners lie in
//! its own slab or the next one either side, so slabs three apart never
//! touch the same particle: the force pass runs the slabs in three colours,
//! each colour in parallel, adding every reaction straight onto the partner.
//! Owners whose partners reach further (large bodies) are listed apart and
//! run last, one at a time. Each particle's force is thus summed in one fixed
//! order whatever the thread count, with no per-pair reaction buffer.

use contact_laws::{Kind, Space};
use rayon::prelude::*;

use crate::domain::Domain;
use crate::error::{DemError, invalid};
use crate::parallel::CHUNK;
use crate::particles::Particles;

/// The cell grid of one rebuild.
#[derive(Clone, Debug)]
pub(crate) struct Grid {
    origin: [f64; 3],
    inv_width: [f64; 3],
    n: [usize; 3],
    periodic: [bool; 3],
}

impl Grid {
    /// Cells at least `cutoff` wide covering the particles (non-periodic
    /// axes: their bounding box at this rebuild; periodic axes: the period).
    fn new<S: Space>(
        positions: &[S::Vector],
        domain: &Domain<S>,
        cutoff: f64,
    ) -> Result<Self, DemError> {
        let mut g = Grid {
            origin: [0.0; 3],
            inv_width: [0.0; 3],
            n: [1; 3],
            periodic: [false; 3],
        };
        let mut width = cutoff;
        let limit = (8 * positions.len()).max(1024);
        loop {
            let mut total = 1usize;
            for k in 0..S::DIM {
                if let Some((lo, hi)) = domain.periodic_bounds(k) {
                    let n = ((hi - lo) / width).floor() as usize;
                    if n < 3 {
                        if width == cutoff {
                            return Err(invalid(
                                "periodic length",
                                hi - lo,
                                ">= 3 × (largest diameter + skin)",
                            ));
                        }
                        // Coarsening to bound memory made the grid too small: use 3.
                        g.n[k] = 3;
                    } else {
                        g.n[k] = n;
                    }
                    g.origin[k] = lo;
                    g.inv_width[k] = g.n[k] as f64 / (hi - lo);
                    g.periodic[k] = true;
                } else {
                    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
                    for x in positions {
                        let v = S::component(x, k);
                        lo = lo.min(v);
                        hi = hi.max(v);
                    }
                    if positions.is_empty() {
                        (lo, hi) = (0.0, 0.0);
                    }
                    let n = (((hi - lo) / width).floor() as usize).max(1);
                    g.n[k] = n;
                    g.origin[k] = lo;
                    g.inv_width[k] = 1.0 / width;
                }
                total = total.saturating_mul(g.n[k]);
            }
            if total <= limit {
                return Ok(g);
            }
            // A few particles far apart: coarser cells keep memory O(N).
            width *= 2.0;
        }
    }

    fn total(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }

    #[inline(always)]
    fn coords<S: Space>(&self, x: &S::Vector) -> [usize; 3] {
        let mut c = [0usize; 3];
        for (k, ck) in c.iter_mut().enumerate().take(S::DIM) {
            let f = ((S::component(x, k) - self.origin[k]) * self.inv_width[k]).floor();
            *ck = if f <= 0.0 {
                0
            } else {
                (f as usize).min(self.n[k] - 1)
            };
        }
        c
    }

    #[inline(always)]
    fn linear(&self, c: [usize; 3]) -> usize {
        (c[2] * self.n[1] + c[1]) * self.n[0] + c[0]
    }

    /// Linear indices of the cells within `reach` cells of `c` along each
    /// axis (3^D cells for `reach = 1`), including `c`, without repeats, each
    /// with the periods it was reached across along each axis (−1, 0 or 1;
    /// meaningful for `reach = 1`, where no cell repeats since periodic axes
    /// have at least 3 cells).
    fn neighbours<S: Space>(&self, c: [usize; 3], reach: i64, out: &mut Vec<(usize, [i8; 3])>) {
        out.clear();
        let range = |k: usize| -> std::ops::RangeInclusive<i64> {
            if k < S::DIM { -reach..=reach } else { 0..=0 }
        };
        for dz in range(2) {
            for dy in range(1) {
                for dx in range(0) {
                    let mut nc = [0usize; 3];
                    let mut wrap = [0i8; 3];
                    let mut ok = true;
                    for (k, d) in [dx, dy, dz].into_iter().enumerate() {
                        let v = c[k] as i64 + d;
                        let n = self.n[k] as i64;
                        if self.periodic[k] {
                            nc[k] = v.rem_euclid(n) as usize;
                            wrap[k] = v.div_euclid(n).clamp(-1, 1) as i8;
                        } else if v < 0 || v >= n {
                            ok = false;
                        } else {
                            nc[k] = v as usize;
                        }
                    }
                    if ok {
                        out.push((self.linear(nc), wrap));
                    }
                }
            }
        }
        out.sort_unstable_by_key(|&(cell, _)| cell);
        if reach > 1 {
            // A wide reach can wrap onto the same periodic cell twice.
            out.dedup_by_key(|&mut (cell, _)| cell);
        }
    }

    /// Length of periodic axis `k` (the grid spans exactly one period).
    fn period(&self, k: usize) -> f64 {
        if self.periodic[k] {
            self.n[k] as f64 / self.inv_width[k]
        } else {
            0.0
        }
    }
}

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
        }
    }

    /// Re-sorts `particles` by cell and rebuilds every list, carrying the
    /// history of pairs that persist.
    pub fn rebuild<S: Space>(
        &mut self,
        particles: &mut Particles<S>,
        domain: &Domain<S>,
        skin: f64,
        pool: &rayon::ThreadPool,
    ) -> Result<(), DemError> {
        let n = particles.len();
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

        // Counting sort by cell (stable, so ties keep their order).
        let cell: Vec<u32> = particles
            .position
            .iter()
            .map(|x| grid.linear(grid.coords::<S>(x)) as u32)
            .collect();
        let mut start = vec![0u32; grid.total() + 1];
        for &c in &cell {
            start[c as usize + 1] += 1;
        }
        for c in 0..grid.total() {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut order = vec![0u32; n];
        for (i, &c) in cell.iter().enumerate() {
            order[fill[c as usize] as usize] = i as u32;
            fill[c as usize] += 1;
        }
        // Keep what is needed to carry history (nothing for zero-size history).
        let carry = std::mem::size_of::<H>() > 0;
        let old = carry.then(|| OldLists {
            // Partners by id, so that the carry-over compares ids in one
            // contiguous row instead of chasing an index per comparison.
            partner_ids: {
                let ids = &particles.id;
                pool.install(|| self.partners.par_iter().map(|&j| ids[j as usize]).collect())
            },
            local_of_id: particles.index.clone(),
            offsets: std::mem::take(&mut self.offsets),
            history: std::mem::take(&mut self.history),
            wall_offsets: std::mem::take(&mut self.wall_offsets),
            wall_ids: std::mem::take(&mut self.wall_ids),
            wall_history: std::mem::take(&mut self.wall_history),
        });
        particles.permute(&order);
        let sorted_cell: Vec<u32> = order.iter().map(|&o| cell[o as usize]).collect();

        // Slabs: whole cell layers along the slowest axis, as many as there
        // are layers (a multiple of 3 if that axis is periodic, so that the
        // wrap-around keeps slabs of one colour apart).
        let axis = S::DIM - 1;
        let layer_cells: usize = grid.n[..axis].iter().product();
        let layers = grid.n[axis];
        let slab_cyclic = grid.periodic[axis] && layers >= 3;
        let slabs = if slab_cyclic {
            3 * (layers / 3)
        } else {
            layers
        };
        let slab_of_layer: Vec<u32> = (0..layers).map(|l| (l * slabs / layers) as u32).collect();
        let mut slab_bounds = Vec::with_capacity(slabs + 1);
        for s in 0..slabs {
            // First layer of slab s: the least l with l·slabs/layers = s.
            let l = (s * layers).div_ceil(slabs);
            slab_bounds.push(start[l * layer_cells]);
        }
        slab_bounds.push(n as u32);
        let slab_of = |i: usize| slab_of_layer[sorted_cell[i] as usize / layer_cells];
        let adjacent = |a: u32, b: u32| {
            let d = a.abs_diff(b);
            d <= 1 || (slab_cyclic && d == slabs as u32 - 1)
        };

        // Pairs, owner = lower id, found in parallel over fixed chunks.
        let pos = &particles.position;
        let rad = &particles.radius;
        let ids = &particles.id;
        let large: Vec<bool> = particles.kind.iter().map(|&k| k != Kind::GRAIN).collect();
        let large = &large;
        // Cell width actually used (≥ cutoff), for the reach of large bodies.
        let min_width = (0..S::DIM)
            .map(|k| 1.0 / grid.inv_width[k])
            .fold(f64::INFINITY, f64::min);
        let chunks = n.div_ceil(CHUNK);
        let walls = &domain.walls;
        // Minimum image for positions just wrapped into the box (so each
        // component of a difference is within one period): two compares
        // per periodic axis instead of a division and a `round` call.
        let periods: Vec<(usize, f64)> = (0..S::DIM)
            .filter_map(|k| domain.periodic_bounds(k).map(|(lo, hi)| (k, hi - lo)))
            .collect();
        let image = |mut d: S::Vector| {
            for &(k, l) in &periods {
                let x = S::component(&d, k);
                if x > 0.5 * l {
                    S::set_component(&mut d, k, x - l);
                } else if x < -0.5 * l {
                    S::set_component(&mut d, k, x + l);
                }
            }
            d
        };
        type Built = (Vec<u32>, Vec<u32>, Vec<u32>, Vec<u32>, Vec<u32>);
        let built: Vec<Built> = pool.install(|| {
            (0..chunks)
                .into_par_iter()
                .map(|c| {
                    let (a, b) = (c * CHUNK, ((c + 1) * CHUNK).min(n));
                    let mut counts = Vec::with_capacity(b - a);
                    let mut partners = Vec::with_capacity(8 * (b - a));
                    let mut around = Vec::with_capacity(27);
                    let mut stencil_of: Option<(u32, i64)> = None;
                    let mut runs: Vec<(usize, usize, [i8; 3])> = Vec::with_capacity(27);
                    let mut wall_counts = Vec::with_capacity(b - a);
                    let mut wall_ids = Vec::new();
                    let mut serial = Vec::new();
                    for i in a..b {
                        // Walls: candidates within r + skin of the plane.
                        let before = wall_ids.len();
                        for (w, wall) in walls.iter().enumerate() {
                            if wall.distance(&pos[i]) < rad[i] + skin {
                                wall_ids.push(w as u32);
                            }
                        }
                        wall_counts.push((wall_ids.len() - before) as u32);
                        let first = partners.len();
                        let xi = pos[i];
                        let c = grid.coords::<S>(&xi);
                        debug_assert_eq!(grid.linear(c) as u32, sorted_cell[i]);
                        let reach = if large[i] {
                            ((rad[i] + r_max + skin) / min_width).ceil() as i64
                        } else {
                            1
                        };
                        // Grains of one cell share a stencil (particles are
                        // sorted by cell): build it once per cell.
                        // Cells adjacent in memory (a row along x) merge
                        // into one run of particles: fewer, longer loops.
                        let key = (sorted_cell[i], reach);
                        if stencil_of != Some(key) {
                            grid.neighbours::<S>(c, reach, &mut around);
                            runs.clear();
                            for &(nc, wrap) in &around {
                                match runs.last_mut() {
                                    Some((_, end, w)) if *end == nc && *w == wrap => *end = nc + 1,
                                    _ => runs.push((nc, nc + 1, wrap)),
                                }
                            }
                            stencil_of = Some(key);
                        }
                        let (li, ri, idi) = (large[i], rad[i] + skin, ids[i]);
                        for &(ca, cb, wrap) in &runs {
                            let (ja, jb) = (start[ca] as usize, start[cb] as usize);
                            let base = partners.len();
                            partners.resize(base + (jb - ja), 0);
                            let out = &mut partners[base..];
                            // A grain's run is one image of its cells: shift
                            // the grain instead of imaging every candidate.
                            // A large body's wide reach can meet a cell
                            // twice, so it takes the minimum image per pair.
                            let listed = if li {
                                candidates::<S>(
                                    xi,
                                    ri,
                                    idi,
                                    li,
                                    ja..jb,
                                    pos,
                                    rad,
                                    ids,
                                    large,
                                    image,
                                    out,
                                )
                            } else {
                                let shifted = xi - S::from_fn(|k| wrap[k] as f64 * grid.period(k));
                                candidates::<S>(
                                    shifted,
                                    ri,
                                    idi,
                                    li,
                                    ja..jb,
                                    pos,
                                    rad,
                                    ids,
                                    large,
                                    |d| d,
                                    out,
                                )
                            };
                            partners.truncate(base + listed);
                        }
                        partners[first..].sort_unstable();
                        counts.push((partners.len() - first) as u32);
                        let si = slab_of(i);
                        if large[i]
                            || partners[first..]
                                .iter()
                                .any(|&j| !adjacent(si, slab_of(j as usize)))
                        {
                            serial.push(i as u32);
                        }
                    }
                    (counts, partners, wall_counts, wall_ids, serial)
                })
                .collect()
        });
        let mut offsets = Vec::with_capacity(n + 1);
        offsets.push(0u32);
        let mut partners = Vec::new();
        let mut wall_offsets = Vec::with_capacity(n + 1);
        wall_offsets.push(0u32);
        let mut wall_ids = Vec::new();
        let mut serial = Vec::new();
        for (counts, p, wcounts, w, ser) in built {
            serial.extend_from_slice(&ser);
            for cnt in counts {
                offsets.push(offsets.last().copied().unwrap_or(0) + cnt);
            }
            partners.extend_from_slice(&p);
            for cnt in wcounts {
                wall_offsets.push(wall_offsets.last().copied().unwrap_or(0) + cnt);
            }
            wall_ids.extend_from_slice(&w);
        }
        let npairs = partners.len();

        // History carried by (owner id, partner id) and (id, wall), in
        // parallel over the same fixed chunks (each entry is a lookup, so
        // the result does not depend on the split).
        let (history, wall_history) = match &old {
            None => (
                vec![H::default(); npairs],
                vec![H::default(); wall_ids.len()],
            ),
            Some(old) => {
                let (offsets, partners) = (&offsets, &partners);
                let (wall_offsets, wall_ids) = (&wall_offsets, &wall_ids);
                let parts: Vec<(Vec<H>, Vec<H>)> = pool.install(|| {
                    (0..chunks)
                        .into_par_iter()
                        .map(|c| {
                            let (a, b) = (c * CHUNK, ((c + 1) * CHUNK).min(n));
                            let mut h = Vec::with_capacity((offsets[b] - offsets[a]) as usize);
                            let mut wh =
                                Vec::with_capacity((wall_offsets[b] - wall_offsets[a]) as usize);
                            for i in a..b {
                                let pairs = offsets[i] as usize..offsets[i + 1] as usize;
                                let wpairs = wall_offsets[i] as usize..wall_offsets[i + 1] as usize;
                                let old_i = old
                                    .local_of_id
                                    .get(ids[i] as usize)
                                    .map(|&o| o as usize)
                                    // A particle added since the last
                                    // rebuild has no old list.
                                    .filter(|&o| o + 1 < old.offsets.len());
                                let Some(old_i) = old_i else {
                                    h.extend(pairs.map(|_| H::default()));
                                    wh.extend(wpairs.map(|_| H::default()));
                                    continue;
                                };
                                let (oa, ob) =
                                    (old.offsets[old_i] as usize, old.offsets[old_i + 1] as usize);
                                for k in pairs {
                                    let pid = ids[partners[k] as usize];
                                    h.push(
                                        (oa..ob)
                                            .find(|&m| old.partner_ids[m] == pid)
                                            .map_or_else(H::default, |m| old.history[m]),
                                    );
                                }
                                let (wa, wb) = (
                                    old.wall_offsets[old_i] as usize,
                                    old.wall_offsets[old_i + 1] as usize,
                                );
                                for k in wpairs {
                                    wh.push(
                                        (wa..wb)
                                            .find(|&m| old.wall_ids[m] == wall_ids[k])
                                            .map_or_else(H::default, |m| old.wall_history[m]),
                                    );
                                }
                            }
                            (h, wh)
                        })
                        .collect()
                });
                let mut history = Vec::with_capacity(npairs);
                let mut wall_history = Vec::with_capacity(wall_ids.len());
                for (h, wh) in parts {
                    history.extend_from_slice(&h);
                    wall_history.extend_from_slice(&wh);
                }
                (history, wall_history)
            }
        };
        self.offsets = offsets;
        self.partners = partners;
        self.history = history;
        self.slab_bounds = slab_bounds;
        self.slab_cyclic = slab_cyclic;
        self.serial = serial;
        self.wall_offsets = wall_offsets;
        self.wall_ids = wall_ids;
        self.wall_history = wall_history;
        self.rebuilds += 1;
        Ok(())
    }
}

/// Writes the candidates `js` that `i` (at `xi`, radius + skin `ri`, id
/// `idi`, large or not) owns and that lie within reach into `out`, in order;
/// returns how many. Every candidate is written and the count moves on only
/// for a listed pair, so there is no branch to mispredict (ownership is a coin
/// flip). Owner: the large body of a mixed pair, else the lower id.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn candidates<S: Space>(
    xi: S::Vector,
    ri: f64,
    idi: u32,
    li: bool,
    js: std::ops::Range<usize>,
    pos: &[S::Vector],
    rad: &[f64],
    ids: &[u32],
    large: &[bool],
    image: impl Fn(S::Vector) -> S::Vector,
    out: &mut [u32],
) -> usize {
    let mut listed = 0;
    for j in js {
        let lj = large[j];
        let owns = (li & !lj) | ((li == lj) & (idi < ids[j]));
        let reach = ri + rad[j];
        let d = image(xi - pos[j]);
        let near = S::norm_squared(&d) < reach * reach;
        out[listed] = j as u32;
        listed += (owns & near) as usize;
    }
    listed
}

/// Median of `v` (0 for an empty slice).
struct OldLists<H> {
    partner_ids: Vec<u32>,
    local_of_id: Vec<u32>,
    offsets: Vec<u32>,
    history: Vec<H>,
    wall_offsets: Vec<u32>,
    wall_ids: Vec<u32>,
    wall_history: Vec<H>,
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
        list.rebuild(&mut p, &domain, 0.3, &pool).unwrap();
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
            list.rebuild(&mut p, &domain, 0.3, &pool).unwrap();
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
        // Particles are sorted by cell: ids map back to indices.
        for (i, &id) in p.id.iter().enumerate() {
            assert_eq!(p.index[id as usize] as usize, i);
        }
    }
}
