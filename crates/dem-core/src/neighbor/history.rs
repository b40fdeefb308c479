//! Contact history carried across rebuilds.
//!
//! A pair's history (the tangential spring, say) belongs to the pair of
//! bodies, not to a slot of the list: at a rebuild each new pair looks its
//! entry up in its owner's old row by the partner's stable id, and each
//! wall entry by the wall's index; a pair not listed before starts from the
//! default. Each entry is a lookup, so the result does not depend on how the
//! work is split.

use rayon::prelude::*;

use super::NeighborList;
use super::search::Found;
use crate::parallel::CHUNK;
use crate::particles::Particles;

/// The lists of the last rebuild, kept to carry their history.
pub(super) struct OldLists<H> {
    /// Partners by id, so that the carry-over compares ids in one
    /// contiguous row instead of chasing an index per comparison.
    partner_ids: Vec<u32>,
    local_of_id: Vec<u32>,
    offsets: Vec<u32>,
    history: Vec<H>,
    wall_offsets: Vec<u32>,
    wall_ids: Vec<u32>,
    wall_history: Vec<H>,
}

impl<H> OldLists<H> {
    /// The old partners, by id.
    pub fn partner_ids(&self) -> &[u32] {
        &self.partner_ids
    }

    /// The old rows: owner `o`'s are `offsets[o]..offsets[o + 1]`.
    pub fn offsets(&self) -> &[u32] {
        &self.offsets
    }
}

impl<H: Copy + Default + Send + Sync> OldLists<H> {
    /// Takes the lists out of `list` before `particles` are re-sorted.
    pub fn take<S: contact_laws::Space>(
        list: &mut NeighborList<H>,
        particles: &Particles<S>,
        pool: &rayon::ThreadPool,
    ) -> Self {
        let ids = &particles.id;
        // Turned into ids in place: no second partner array at the peak.
        let mut partner_ids = std::mem::take(&mut list.partners);
        pool.install(|| {
            partner_ids
                .par_iter_mut()
                .for_each(|j| *j = ids[*j as usize])
        });
        Self {
            partner_ids,
            local_of_id: particles.index.clone(),
            offsets: std::mem::take(&mut list.offsets),
            history: std::mem::take(&mut list.history),
            wall_offsets: std::mem::take(&mut list.wall_offsets),
            wall_ids: std::mem::take(&mut list.wall_ids),
            wall_history: std::mem::take(&mut list.wall_history),
        }
    }
}

/// The history of every pair and wall entry of `found` (bodies with ids
/// `ids`, in the new order): carried from `old` by (owner id, partner id)
/// and (id, wall), else the default.
pub(super) fn carry<H: Copy + Default + Send + Sync>(
    old: Option<&OldLists<H>>,
    found: &Found,
    ids: &[u32],
    pool: &rayon::ThreadPool,
) -> (Vec<H>, Vec<H>) {
    let n = ids.len();
    let chunks = n.div_ceil(CHUNK);
    let npairs = found.partners.len();
    let Some(old) = old else {
        return (
            vec![H::default(); npairs],
            vec![H::default(); found.wall_ids.len()],
        );
    };
    let (offsets, partners) = (&found.offsets, &found.partners);
    let (wall_offsets, wall_ids) = (&found.wall_offsets, &found.wall_ids);
    // Written in place, each chunk into its own slice of the result (no
    // per-chunk copy to gather: one history less at the rebuild's peak).
    let mut history = vec![H::default(); npairs];
    let mut wall_history = vec![H::default(); wall_ids.len()];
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
                let old_i = old
                    .local_of_id
                    .get(ids[i] as usize)
                    .map(|&o| o as usize)
                    // A particle added since the last rebuild has no old
                    // list: its entries keep the default.
                    .filter(|&o| o + 1 < old.offsets.len());
                let Some(old_i) = old_i else { continue };
                let (oa, ob) = (old.offsets[old_i] as usize, old.offsets[old_i + 1] as usize);
                for k in offsets[i] as usize..offsets[i + 1] as usize {
                    let pid = ids[partners[k] as usize];
                    if let Some(m) = (oa..ob).find(|&m| old.partner_ids[m] == pid) {
                        h[k - base] = old.history[m];
                    }
                }
                let (wa, wb) = (
                    old.wall_offsets[old_i] as usize,
                    old.wall_offsets[old_i + 1] as usize,
                );
                for k in wall_offsets[i] as usize..wall_offsets[i + 1] as usize {
                    if let Some(m) = (wa..wb).find(|&m| old.wall_ids[m] == wall_ids[k]) {
                        wh[k - wbase] = old.wall_history[m];
                    }
                }
            }
        })
    });
    (history, wall_history)
}
