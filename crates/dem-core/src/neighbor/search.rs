//! The pair search: every owner's partners within reach (sum of radii plus
//! the skin) in the cells around it, and its wall candidates.
//!
//! Each pair is stored once, under its *owner*: the wide body of a pair of
//! one wide body and one grain, else the body with the lower stable id.
//! Grains scan the 3^D cells around their own; a wide body scans as many
//! cells as its own reach needs. Owners with a partner outside their own and
//! the adjacent slabs are listed as *serial* (see [`crate::colour`]).

use contact_laws::{Kind, Space};
use rayon::prelude::*;

use super::grid::{Binned, Grid};
use super::spare::{Spare, recycled};
use crate::colour::Slabs;
use crate::domain::Domain;
use crate::parallel::CHUNK;
use crate::particles::Particles;

/// The lists one search finds (history aside).
pub(super) struct Found {
    pub offsets: Vec<u32>,
    pub partners: Vec<u32>,
    pub wall_offsets: Vec<u32>,
    pub wall_ids: Vec<u32>,
    pub serial: Vec<u32>,
    /// Rows kept from the last rebuild instead of searched.
    pub kept: usize,
}

/// What a rebuild may take from the last one instead of searching: a grain
/// that has not moved since (`unmoved`, in the new order), in a cell whose
/// 3^D neighbourhood holds no moved body (`near_moved` false), with every old
/// partner unmoved too (`unmoved_old`, by old index), has exactly the
/// partners it had (the same bodies at the same places in the same cells of
/// the same grid): its old row (`old_partners`, `old_offsets`, by old index
/// `order[i]`), mapped to the new indices (`new_of_old`), is what the search
/// would find. The map keeps the row sorted: the counting sort is stable,
/// and unmoved bodies stay in their cells, so their order is kept. Such an
/// owner runs apart exactly when it did before (`old_serial`, by old
/// index): its partners are in the same cells, and on the same grid the
/// same cells are in the same slabs.
pub(super) struct Reuse<'a> {
    pub old_serial: &'a [u32],
    pub unmoved: &'a [bool],
    pub unmoved_old: &'a [bool],
    pub near_moved: &'a [bool],
    pub order: &'a [u32],
    pub new_of_old: &'a [u32],
    pub old_partners: &'a [u32],
    pub old_offsets: &'a [u32],
}

/// Finds every owner's partners and wall candidates, in parallel over fixed
/// chunks of owners (the result does not depend on the thread count).
/// `particles` are sorted by cell as `binned` says; `r_max` is the largest
/// radius. With `reuse`, unmoved grains in unmoved neighbourhoods take
/// their old rows instead of a search (the same rows, see [`Reuse`]). The
/// lists are written in the spare's arrays.
#[allow(clippy::too_many_arguments)]
pub(super) fn find_pairs<S: Space, H>(
    particles: &Particles<S>,
    grid: &Grid,
    binned: &Binned,
    slabs: &Slabs,
    domain: &Domain<S>,
    skin: f64,
    r_max: f64,
    reuse: Option<&Reuse<'_>>,
    spare: &mut Spare<H>,
    pool: &rayon::ThreadPool,
) -> Found {
    let n = particles.len();
    let (start, sorted_cell) = (&binned.start, &binned.sorted_cell);
    let pos = &particles.position;
    let rad = &particles.radius;
    let ids = &particles.id;
    let large: Vec<bool> = particles.kind.iter().map(|&k| k != Kind::GRAIN).collect();
    let large = &large;
    // Cell width actually used (≥ cutoff), for the reach of large bodies.
    let min_width = grid.min_width(S::DIM);
    let chunks = n.div_ceil(CHUNK);
    let walls = &domain.walls;
    // Positions were just wrapped into the box.
    let periods = domain.periods();
    let image = |d: S::Vector| periods.image::<S>(d);
    type Built = (Vec<u32>, Vec<u32>, Vec<u32>, Vec<u32>, Vec<u32>, usize);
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
                let mut kept_rows = 0;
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
                    let (li, ri, idi) = (large[i], rad[i] + skin, ids[i]);
                    // A kept row needs no stencil: only searched rows
                    // build one.
                    let kept = match reuse {
                        Some(r)
                            if !li && r.unmoved[i] && !r.near_moved[sorted_cell[i] as usize] =>
                        {
                            let o = r.order[i] as usize;
                            let row = &r.old_partners
                                [r.old_offsets[o] as usize..r.old_offsets[o + 1] as usize];
                            let all_unmoved = row.iter().all(|&j| r.unmoved_old[j as usize]);
                            if all_unmoved {
                                let base = partners.len();
                                partners.extend(row.iter().map(|&j| r.new_of_old[j as usize]));
                                debug_assert!(partners[base..].is_sorted());
                            }
                            all_unmoved
                        }
                        _ => false,
                    };
                    kept_rows += usize::from(kept);
                    if !kept {
                        let c = grid.coords::<S>(&xi);
                        debug_assert_eq!(grid.linear(c) as u32, sorted_cell[i]);
                        let reach = if li {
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
                    }
                    for &(ca, cb, wrap) in if kept { &[][..] } else { &runs[..] } {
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
                    if !kept {
                        partners[first..].sort_unstable();
                    }
                    counts.push((partners.len() - first) as u32);
                    let runs_apart = match reuse {
                        Some(r) if kept => r.old_serial.binary_search(&r.order[i]).is_ok(),
                        _ => {
                            let si = slabs.of_cell(sorted_cell[i]);
                            large[i]
                                || partners[first..].iter().any(|&j| {
                                    !slabs.adjacent(si, slabs.of_cell(sorted_cell[j as usize]))
                                })
                        }
                    };
                    if runs_apart {
                        serial.push(i as u32);
                    }
                }
                (counts, partners, wall_counts, wall_ids, serial, kept_rows)
            })
            .collect()
    });
    // Gathered at exact capacity (the list is the largest array a
    // rebuild makes, and growing by doubling would hold up to twice it).
    let total = |f: fn(&Built) -> usize| built.iter().map(f).sum::<usize>();
    let take = std::mem::take::<Vec<u32>>;
    let mut offsets = recycled(take(&mut spare.offsets), n + 1);
    offsets.push(0u32);
    let mut partners = recycled(take(&mut spare.partners), total(|c| c.1.len()));
    let mut wall_offsets = recycled(take(&mut spare.wall_offsets), n + 1);
    wall_offsets.push(0u32);
    let mut wall_ids = recycled(take(&mut spare.wall_ids), total(|c| c.3.len()));
    let mut serial = Vec::with_capacity(total(|c| c.4.len()));
    let kept = total(|c| c.5);
    let (mut end, mut wall_end) = (0u32, 0u32);
    for (counts, p, wcounts, w, ser, _) in built {
        serial.extend_from_slice(&ser);
        offsets.extend(counts.iter().map(|&cnt| {
            end += cnt;
            end
        }));
        partners.extend_from_slice(&p);
        wall_offsets.extend(wcounts.iter().map(|&cnt| {
            wall_end += cnt;
            wall_end
        }));
        wall_ids.extend_from_slice(&w);
    }
    Found {
        offsets,
        partners,
        wall_offsets,
        wall_ids,
        serial,
        kept,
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
