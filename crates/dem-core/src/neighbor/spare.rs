//! The arrays of an earlier list, kept to be written over by the next
//! rebuild instead of freed.
//!
//! Large blocks come from the system (`mmap`) and go back to it when freed
//! (the allocator setting a run starts with), so a list built in a fresh
//! array takes a page fault and a page of zeros from the kernel for every
//! 4 KiB it writes: a large share of each rebuild of an active-region
//! impact at high speed, which rebuilds every few steps. Written over, the
//! same pages stay resident. The values a rebuild writes do not depend on
//! where it writes them.
//!
//! Only a rebuild that keeps rows (the active region's) hands a spare on:
//! it reads the full old lists while it writes the new, so it holds both
//! anyway, and their arrays become the next one's spare when it ends. An
//! active-region run thus holds two lists between rebuilds (counted in
//! [`crate::Memory`]). A full rebuild frees the old lists before it
//! searches and keeps no spare: a spare's springs, resident, would sit
//! beside the search's per-chunk lists at the rebuild's memory peak.

/// Emptied arrays for the next rebuild's lists (each empty when there is
/// none to hand on).
#[derive(Clone, Debug, Default)]
pub(super) struct Spare<H> {
    pub offsets: Vec<u32>,
    pub partners: Vec<u32>,
    pub history: Vec<H>,
    pub wall_offsets: Vec<u32>,
    pub wall_ids: Vec<u32>,
    pub wall_history: Vec<H>,
}

impl<H> Spare<H> {
    /// Heap bytes held: (the lists, the springs).
    pub fn heap_bytes(&self) -> (usize, usize) {
        use crate::memory::bytes;
        (
            bytes(&self.offsets)
                + bytes(&self.partners)
                + bytes(&self.wall_offsets)
                + bytes(&self.wall_ids),
            bytes(&self.history) + bytes(&self.wall_history),
        )
    }
}

/// `v` emptied, with room for exactly `n` elements: the pages it keeps are
/// resident (written before), so any excess would be held as memory.
pub(super) fn recycled<T>(mut v: Vec<T>, n: usize) -> Vec<T> {
    v.clear();
    v.shrink_to(n);
    v.reserve_exact(n);
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Room for exactly `n` (no doubling, no excess kept).
    #[test]
    fn recycled_holds_room_for_n() {
        for (len, n) in [(100, 80), (1000, 100), (10, 100), (0, 0), (5, 0)] {
            let v = recycled(vec![1u32; len], n);
            assert!(v.is_empty());
            assert_eq!(v.capacity(), n, "from {len} to {n}");
        }
    }
}
