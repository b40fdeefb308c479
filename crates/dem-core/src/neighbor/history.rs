//! Contact history carried across rebuilds.
//!
//! A pair's history (the tangential spring, say) belongs to the pair of
//! bodies, not to a slot of the list: at a rebuild each new pair looks its
//! entry up in its owner's old row by the partner's index before the
//! re-sort (`order[j]`, new index → old), and each wall entry by the wall's
//! index; a pair not listed before starts from the default. Between two
//! rebuilds bodies are only appended, never removed or reordered, so an
//! old index names one body, as its stable id would, without a lookup
//! through the id table. Each entry is a lookup, so the result does not
//! depend on how the work is split.

use rayon::prelude::*;

use super::NeighborList;
use super::search::Found;
use super::spare::{Spare, recycled};
use crate::parallel::CHUNK;

/// The lists of the last rebuild, kept to carry their history: partners by
/// their index before the re-sort.
pub(super) struct OldLists<H> {
    partners: Vec<u32>,
    offsets: Vec<u32>,
    history: Vec<H>,
    wall_offsets: Vec<u32>,
    wall_ids: Vec<u32>,
    wall_history: Vec<H>,
}

impl<H> OldLists<H> {
    /// The old partners, by index before the re-sort.
    pub fn partners(&self) -> &[u32] {
        &self.partners
    }

    /// The old rows: owner `o`'s are `offsets[o]..offsets[o + 1]`.
    pub fn offsets(&self) -> &[u32] {
        &self.offsets
    }
}

impl<H: Copy + Default + PartialEq + Send + Sync> OldLists<H> {
    /// Takes the lists out of `list` before the bodies are re-sorted.
    ///
    /// With `set_only`, each row keeps only its entries whose history is
    /// set (`!= H::default()`: in practice the touching pairs, since a
    /// separated pair's history is reset), in their order, and the full
    /// lists are freed before the new ones are built: the carry gives an
    /// entry it does not find the default, which is what the dropped
    /// entries held. The rows a rebuild keeps need the full old rows.
    pub fn take(list: &mut NeighborList<H>, set_only: bool) -> Self {
        let mut old = Self {
            partners: std::mem::take(&mut list.partners),
            offsets: std::mem::take(&mut list.offsets),
            history: std::mem::take(&mut list.history),
            wall_offsets: std::mem::take(&mut list.wall_offsets),
            wall_ids: std::mem::take(&mut list.wall_ids),
            wall_history: std::mem::take(&mut list.wall_history),
        };
        if set_only {
            // The full old arrays are freed before the new lists are built,
            // not kept as a spare: a spare's springs would be resident
            // beside the search's per-chunk lists, the rebuild's peak.
            list.spare = Spare::default();
            (old.offsets, old.partners, old.history) =
                set_entries(&old.offsets, &old.partners, &old.history);
            (old.wall_offsets, old.wall_ids, old.wall_history) =
                set_entries(&old.wall_offsets, &old.wall_ids, &old.wall_history);
        }
        old
    }

    /// The arrays, for the next lists to be written in.
    pub fn into_spare(self) -> Spare<H> {
        Spare {
            offsets: self.offsets,
            partners: self.partners,
            history: self.history,
            wall_offsets: self.wall_offsets,
            wall_ids: self.wall_ids,
            wall_history: self.wall_history,
        }
    }
}

/// The rows `offsets`/`ids`/`history` with only the entries whose history
/// is not the default, in their order.
fn set_entries<H: Copy + Default + PartialEq>(
    offsets: &[u32],
    ids: &[u32],
    history: &[H],
) -> (Vec<u32>, Vec<u32>, Vec<H>) {
    let unset = H::default();
    let set = history.iter().filter(|h| **h != unset).count();
    let (mut o, mut p, mut h) = (
        Vec::with_capacity(offsets.len()),
        Vec::with_capacity(set),
        Vec::with_capacity(set),
    );
    o.push(0);
    for w in offsets.windows(2) {
        for k in w[0] as usize..w[1] as usize {
            if history[k] != unset {
                p.push(ids[k]);
                h.push(history[k]);
            }
        }
        o.push(p.len() as u32);
    }
    (o, p, h)
}

/// Position of `target` in `row`, searched from `cursor` on and then from
/// the row's start: a row's partners are unique, so this is the one match a
/// search from the start finds, and a row whose partners kept their order
/// (every row of bodies that did not move) costs one comparison per entry.
#[inline(always)]
fn find_from(row: &[u32], cursor: usize, target: u32) -> Option<usize> {
    let cursor = cursor.min(row.len());
    row[cursor..]
        .iter()
        .position(|&p| p == target)
        .map(|m| m + cursor)
        .or_else(|| row[..cursor].iter().position(|&p| p == target))
}

/// The history of every pair and wall entry of `found` (bodies re-sorted
/// so that new index `i` was old index `order[i]`): carried from `old` by
/// (owner, partner) and (owner, wall), else the default; written in the
/// spare's springs.
pub(super) fn carry<H: Copy + Default + PartialEq + Send + Sync>(
    old: Option<&OldLists<H>>,
    found: &Found,
    order: &[u32],
    spare: &mut Spare<H>,
    pool: &rayon::ThreadPool,
) -> (Vec<H>, Vec<H>) {
    let n = order.len();
    let chunks = n.div_ceil(CHUNK);
    let (offsets, partners) = (&found.offsets, &found.partners);
    let (wall_offsets, wall_ids) = (&found.wall_offsets, &found.wall_ids);
    let defaults = |v: &mut Vec<H>, len: usize| {
        let mut v = recycled(std::mem::take(v), len);
        v.resize(len, H::default());
        v
    };
    // Written in place, each chunk into its own slice of the result (no
    // per-chunk copy to gather: one history less at the rebuild's peak).
    let mut history = defaults(&mut spare.history, partners.len());
    let mut wall_history = defaults(&mut spare.wall_history, wall_ids.len());
    let Some(old) = old else {
        return (history, wall_history);
    };
    let mut slices = Vec::with_capacity(chunks);
    {
        let (mut h, mut wh) = (history.as_mut_slice(), wall_history.as_mut_slice());
        for c in 0..chunks {
            let (a, b) = (c * CHUNK, ((c + 1) * CHUNK).min(n));
            let (h1, h2) = std::mem::take(&mut h).split_at_mut((offsets[b] - offsets[a]) as usize);
            let (w1, w2) =
                std::mem::take(&mut wh).split_at_mut((wall_offsets[b] - wall_offsets[a]) as usize);
            slices.push((a..b, h1, w1));
            (h, wh) = (h2, w2);
        }
    }
    pool.install(|| {
        slices.into_par_iter().for_each(|(owners, h, wh)| {
            let (base, wbase) = (
                offsets[owners.start] as usize,
                wall_offsets[owners.start] as usize,
            );
            for i in owners {
                // A body appended since the last rebuild has no old row:
                // its entries keep the default.
                let o = order[i] as usize;
                if o + 1 >= old.offsets.len() {
                    continue;
                }
                let row = &old.partners[old.offsets[o] as usize..old.offsets[o + 1] as usize];
                let hist = &old.history[old.offsets[o] as usize..old.offsets[o + 1] as usize];
                let mut cursor = 0;
                for k in offsets[i] as usize..offsets[i + 1] as usize {
                    if let Some(m) = find_from(row, cursor, order[partners[k] as usize]) {
                        h[k - base] = hist[m];
                        cursor = m + 1;
                    }
                }
                let (wa, wb) = (
                    old.wall_offsets[o] as usize,
                    old.wall_offsets[o + 1] as usize,
                );
                let (wrow, whist) = (&old.wall_ids[wa..wb], &old.wall_history[wa..wb]);
                for k in wall_offsets[i] as usize..wall_offsets[i + 1] as usize {
                    if let Some(m) = wrow.iter().position(|&w| w == wall_ids[k]) {
                        wh[k - wbase] = whist[m];
                    }
                }
            }
        })
    });
    (history, wall_history)
}
