//! The colouring: the only place that knows the slabs.
//!
//! The bodies, sorted by cell, are cut into *slabs*: runs of whole cell
//! layers across the grid's slab axis (its slowest cell index: the axis
//! with the most cells, see [`crate::neighbor`]'s grid). A grain's partners
//! lie in its own slab or the next one either side, so slabs three apart
//! never touch the same body: the force pass runs the slabs in three
//! colours, each colour in parallel, adding every reaction straight onto
//! the partner through a [`Window`]. Owners whose partners reach further
//! (wide bodies) are listed apart and run last, one at a time. Each body's
//! force is so summed in one fixed order whatever the thread count.

use crate::neighbor::grid::Grid;

/// The slabs of one rebuild.
pub(crate) struct Slabs {
    /// Slab `s` holds the bodies `bounds[s]..bounds[s + 1]`.
    pub bounds: Vec<u32>,
    /// Whether the first and last slabs are neighbours (a periodic slab axis
    /// with at least three layers; the number of slabs is then a multiple
    /// of 3, so that the wrap-around keeps slabs of one colour apart).
    pub cyclic: bool,
    slab_of_layer: Vec<u32>,
    layer_cells: usize,
}

impl Slabs {
    /// As many slabs as there are cell layers across the slab axis (a
    /// multiple of 3 if that axis is periodic); `start` is the first body
    /// of each cell (`n` bodies in all).
    pub fn new(grid: &Grid, dim: usize, start: &[u32], n: usize) -> Self {
        let axis = grid.slab_axis(dim);
        let layer_cells: usize = (0..dim).filter(|&k| k != axis).map(|k| grid.n[k]).product();
        let layers = grid.n[axis];
        let cyclic = grid.periodic[axis] && layers >= 3;
        let slabs = if cyclic { 3 * (layers / 3) } else { layers };
        let slab_of_layer: Vec<u32> = (0..layers).map(|l| (l * slabs / layers) as u32).collect();
        let mut bounds = Vec::with_capacity(slabs + 1);
        for s in 0..slabs {
            // First layer of slab s: the least l with l·slabs/layers = s.
            let l = (s * layers).div_ceil(slabs);
            bounds.push(start[l * layer_cells]);
        }
        bounds.push(n as u32);
        Self {
            bounds,
            cyclic,
            slab_of_layer,
            layer_cells,
        }
    }

    /// Slab of the bodies of cell `cell`.
    #[inline(always)]
    pub fn of_cell(&self, cell: u32) -> u32 {
        self.slab_of_layer[cell as usize / self.layer_cells]
    }

    /// Whether slabs `a` and `b` are the same or next to each other.
    #[inline(always)]
    pub fn adjacent(&self, a: u32, b: u32) -> bool {
        let d = a.abs_diff(b);
        d <= 1 || (self.cyclic && d == (self.bounds.len() - 1) as u32 - 1)
    }
}

/// The only owners whose lists can hold body `index` as a partner: the
/// bodies of its own and the adjacent slabs, then the serial owners outside
/// them (`bounds`, `cyclic` and `serial` as stored with the list).
pub(crate) fn owners_reaching<'a>(
    bounds: &'a [u32],
    cyclic: bool,
    serial: &'a [u32],
    index: usize,
) -> impl Iterator<Item = usize> + 'a {
    let slabs = bounds.len() - 1;
    let s = bounds.partition_point(|&x| x as usize <= index) - 1;
    let mut near: Vec<usize> = vec![s];
    if s > 0 {
        near.push(s - 1);
    } else if cyclic {
        near.push(slabs - 1);
    }
    if s + 1 < slabs {
        near.push(s + 1);
    } else if cyclic {
        near.push(0);
    }
    near.sort_unstable();
    near.dedup();
    let in_near = {
        let near = near.clone();
        move |o: usize| {
            near.iter()
                .any(|&t| (bounds[t] as usize..bounds[t + 1] as usize).contains(&o))
        }
    };
    near.into_iter()
        .flat_map(move |t| bounds[t] as usize..bounds[t + 1] as usize)
        .chain(
            serial
                .iter()
                .map(|&o| o as usize)
                .filter(move |&o| !in_near(o)),
        )
}

/// The part of an accumulator array one slab may add into: its own
/// particles and those of the adjacent slabs (`main`, contiguous), plus the
/// slab across the periodic wrap when there is one (`extra`). Windows of the
/// slabs of one colour are disjoint, so they are handed out as plain `&mut`
/// slices and the parallel force pass needs no locks and no `unsafe`.
pub(crate) struct Window<'a, T> {
    main_start: usize,
    main: &'a mut [T],
    extra_start: usize,
    extra: &'a mut [T],
}

impl<'a, T: Copy + core::ops::AddAssign> Window<'a, T> {
    /// All of `v`.
    pub fn whole(v: &'a mut [T]) -> Self {
        Self {
            main_start: 0,
            main: v,
            extra_start: 0,
            extra: &mut [],
        }
    }

    /// `v[i]` (panics if `i` is outside the window).
    #[inline(always)]
    pub fn get(&self, i: usize) -> T {
        let k = i.wrapping_sub(self.main_start);
        if k < self.main.len() {
            self.main[k]
        } else {
            self.extra[i - self.extra_start]
        }
    }

    /// `v[i] += x` (panics if `i` is outside the window: a broken colouring
    /// can never race, only stop).
    #[inline(always)]
    pub fn add(&mut self, i: usize, x: T) {
        let k = i.wrapping_sub(self.main_start);
        if k < self.main.len() {
            self.main[k] += x;
        } else {
            self.extra[i - self.extra_start] += x;
        }
    }
}

/// Splits `v` into the windows of the slabs `colour, colour + 3, …`, in
/// order; `bounds` are the slab boundaries, `cyclic` whether the first and
/// last slab are neighbours. An empty `v` (no spin) gives empty windows.
pub(crate) fn windows<'a, T>(
    v: &'a mut [T],
    bounds: &[u32],
    colour: usize,
    cyclic: bool,
) -> Vec<Window<'a, T>> {
    let slabs = bounds.len() - 1;
    let at = |s: usize| bounds[s] as usize;
    let members: Vec<usize> = (colour..slabs).step_by(3).collect();
    if v.is_empty() {
        return members
            .iter()
            .map(|_| Window {
                main_start: 0,
                main: &mut [],
                extra_start: 0,
                extra: &mut [],
            })
            .collect();
    }
    let mut rest = v;
    let mut rest_start = 0;
    // The wrapped slab of the first or the last window, split off first.
    let mut head: &mut [T] = &mut [];
    let mut tail: &mut [T] = &mut [];
    if cyclic && slabs >= 3 {
        if members.first() == Some(&0) {
            let (r, t) = rest.split_at_mut(at(slabs - 1));
            (rest, tail) = (r, t);
        }
        if members.last() == Some(&(slabs - 1)) {
            let (h, r) = rest.split_at_mut(at(1));
            (head, rest) = (h, r);
            rest_start = at(1);
        }
    }
    let mut out = Vec::with_capacity(members.len());
    for &s in &members {
        let lo = at(s.saturating_sub(1));
        let hi = at((s + 2).min(slabs));
        let hi = hi.min(rest_start + rest.len());
        let (_, r) = std::mem::take(&mut rest).split_at_mut(lo - rest_start);
        let (main, r) = r.split_at_mut(hi - lo);
        rest = r;
        rest_start = hi;
        let (extra_start, extra) = if cyclic && slabs >= 3 && s == 0 {
            (at(slabs - 1), std::mem::take(&mut tail))
        } else if cyclic && slabs >= 3 && s == slabs - 1 {
            (0, std::mem::take(&mut head))
        } else {
            (0, &mut [][..])
        };
        out.push(Window {
            main_start: lo,
            main,
            extra_start,
            extra,
        });
    }
    out
}
