//! The linked-cell grid: cells at least one grain diameter plus the skin
//! wide, and the counting sort that orders the bodies cell by cell.
//!
//! The cells are numbered with one axis slowest, the *slab axis*
//! ([`crate::colour`] cuts the bodies into slabs of whole cell layers
//! across it): the axis with the most cells, so that a wide, shallow bed
//! is cut into many slabs of equal work rather than a few layers of
//! unequal depth (ties: the last axis, z in 3D, y in 2D).

use contact_laws::Space;

use crate::domain::Domain;
use crate::error::{DemError, invalid};

/// The cell grid of one rebuild.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Grid {
    pub origin: [f64; 3],
    pub inv_width: [f64; 3],
    pub n: [usize; 3],
    pub periodic: [bool; 3],
    /// The axes from the fastest-varying cell index to the slowest (the
    /// slab axis, `order[2]` in 3D, `order[1]` in 2D).
    pub order: [usize; 3],
}

impl Grid {
    /// One cell at the origin (width unset), no axis periodic: the start
    /// that [`Grid::new`] and a checkpoint's reader fill in.
    pub fn unit() -> Self {
        Grid {
            origin: [0.0; 3],
            inv_width: [0.0; 3],
            n: [1; 3],
            periodic: [false; 3],
            order: [0, 1, 2],
        }
    }

    /// Cells at least `cutoff` wide covering the particles (non-periodic
    /// axes: their bounding box at this rebuild; periodic axes: the period).
    pub fn new<S: Space>(
        positions: &[S::Vector],
        domain: &Domain<S>,
        cutoff: f64,
    ) -> Result<Self, DemError> {
        let mut g = Grid::unit();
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
                // The slab axis: most cells, ties to the last.
                let dim = S::DIM;
                let slab = (0..dim).max_by_key(|&k| (g.n[k], k)).unwrap_or(dim - 1);
                let mut order = [0, 1, 2];
                let mut rest = (0..dim).filter(|&k| k != slab);
                for o in order.iter_mut().take(dim - 1) {
                    *o = rest.next().unwrap_or(0);
                }
                order[dim - 1] = slab;
                g.order = order;
                return Ok(g);
            }
            // A few particles far apart: coarser cells keep memory O(N).
            width *= 2.0;
        }
    }

    pub fn total(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }

    #[inline(always)]
    pub fn coords<S: Space>(&self, x: &S::Vector) -> [usize; 3] {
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

    /// The cell's index: `order[0]` fastest, `order[2]` slowest.
    #[inline(always)]
    pub fn linear(&self, c: [usize; 3]) -> usize {
        let [a, b, z] = self.order;
        (c[z] * self.n[b] + c[b]) * self.n[a] + c[a]
    }

    /// The slab axis (slowest cell index) in `dim` dimensions.
    pub fn slab_axis(&self, dim: usize) -> usize {
        self.order[dim - 1]
    }

    /// Linear indices of the cells within `reach` cells of `c` along each
    /// axis (3^D cells for `reach = 1`), including `c`, without repeats, each
    /// with the periods it was reached across along each axis (−1, 0 or 1;
    /// meaningful for `reach = 1`, where no cell repeats since periodic axes
    /// have at least 3 cells).
    pub fn neighbours<S: Space>(&self, c: [usize; 3], reach: i64, out: &mut Vec<(usize, [i8; 3])>) {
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
    pub fn period(&self, k: usize) -> f64 {
        if self.periodic[k] {
            self.n[k] as f64 / self.inv_width[k]
        } else {
            0.0
        }
    }

    /// The narrowest cell width actually used (≥ the cutoff).
    pub fn min_width(&self, dim: usize) -> f64 {
        (0..dim)
            .map(|k| 1.0 / self.inv_width[k])
            .fold(f64::INFINITY, f64::min)
    }

    /// Sorts `positions` by cell (a stable counting sort, so ties keep their
    /// order).
    pub fn bin<S: Space>(&self, positions: &[S::Vector]) -> Binned {
        let cell: Vec<u32> = positions
            .iter()
            .map(|x| self.linear(self.coords::<S>(x)) as u32)
            .collect();
        let mut start = vec![0u32; self.total() + 1];
        for &c in &cell {
            start[c as usize + 1] += 1;
        }
        for c in 0..self.total() {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut order = vec![0u32; positions.len()];
        for (i, &c) in cell.iter().enumerate() {
            order[fill[c as usize] as usize] = i as u32;
            fill[c as usize] += 1;
        }
        let sorted_cell = order.iter().map(|&o| cell[o as usize]).collect();
        Binned {
            start,
            order,
            sorted_cell,
        }
    }
}

/// The bodies sorted by cell.
pub(crate) struct Binned {
    /// The bodies of cell `c` are `start[c]..start[c + 1]` in the new order.
    pub start: Vec<u32>,
    /// New index → old index.
    pub order: Vec<u32>,
    /// Cell of each body, in the new order.
    pub sorted_cell: Vec<u32>,
}
