//! Reordering arrays in place by the cycles of a permutation.
//!
//! A rebuild re-sorts the bodies by cell. Between two rebuilds few bodies
//! cross a cell boundary, and with the active region on most bodies do not
//! move at all, so most of the new order is the old one: a body keeps its
//! index unless a body before it changed cells. Gathering every array into
//! a fresh copy (`new[k] = old[order[k]]`) allocates and writes the whole
//! bed once per array per rebuild; following the permutation's cycles moves
//! only the bodies whose index changes, in place, with no allocation per
//! array. The result is the gather's, element for element.

/// The non-trivial cycles of a permutation `order` (new index `k` holds
/// old index `order[k]`).
pub(crate) struct Cycles {
    /// Every index that changes, cycle after cycle, each cycle listed as
    /// `c_0, c_1 = order[c_0], c_2 = order[c_1], …`.
    elements: Vec<u32>,
    /// Cycle `m` is `elements[ends[m - 1]..ends[m]]` (`ends[-1]` = 0).
    ends: Vec<u32>,
}

impl Cycles {
    /// The cycles of `order`, which must be a permutation of `0..order.len()`.
    pub fn of(order: &[u32]) -> Self {
        let n = order.len();
        let mut seen = vec![0u64; n.div_ceil(64)];
        let (mut elements, mut ends) = (Vec::new(), Vec::new());
        for k in 0..n {
            if order[k] as usize == k || seen[k / 64] & (1 << (k % 64)) != 0 {
                continue;
            }
            let mut j = k;
            loop {
                seen[j / 64] |= 1 << (j % 64);
                elements.push(j as u32);
                j = order[j] as usize;
                if j == k {
                    break;
                }
            }
            ends.push(elements.len() as u32);
        }
        Self { elements, ends }
    }

    /// The indices that change, in cycle order.
    pub fn moved(&self) -> &[u32] {
        &self.elements
    }

    /// Reorders `v` so that `v[k]` becomes the old `v[order[k]]`; an empty
    /// `v` (an array not in use) stays empty.
    pub fn apply<T: Copy>(&self, v: &mut [T]) {
        if v.is_empty() {
            return;
        }
        let mut from = 0;
        for &end in &self.ends {
            let cycle = &self.elements[from..end as usize];
            // new[c_i] = old[c_{i+1}], and the last takes the first's.
            let first = v[cycle[0] as usize];
            for w in cycle.windows(2) {
                v[w[0] as usize] = v[w[1] as usize];
            }
            v[cycle[cycle.len() - 1] as usize] = first;
            from = end as usize;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Cycles;
    use proptest::prelude::*;

    fn gathered(v: &[u64], order: &[u32]) -> Vec<u64> {
        order.iter().map(|&o| v[o as usize]).collect()
    }

    /// A permutation of `0..n` from a seed: a shuffle of `swaps` random
    /// transpositions (few: nearly the identity, as after a quiet step;
    /// many: a full shuffle).
    fn permutation(n: usize, swaps: usize, mut seed: u64) -> Vec<u32> {
        let mut p: Vec<u32> = (0..n as u32).collect();
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) as usize
        };
        for _ in 0..swaps {
            let (a, b) = (next() % n, next() % n);
            p.swap(a, b);
        }
        p
    }

    #[test]
    fn identity_has_no_cycles_and_a_shift_has_one() {
        let id: Vec<u32> = (0..10).collect();
        assert!(Cycles::of(&id).moved().is_empty());
        // A body that moves from index 2 to 6 shifts 3..=6 down by one.
        let order = [0, 1, 3, 4, 5, 6, 2, 7, 8, 9];
        let c = Cycles::of(&order);
        assert_eq!(c.moved(), &[2, 3, 4, 5, 6]);
        let mut v: Vec<u64> = (100..110).collect();
        c.apply(&mut v);
        assert_eq!(v, gathered(&(100..110).collect::<Vec<_>>(), &order));
        let mut empty: Vec<u64> = Vec::new();
        c.apply(&mut empty);
        assert!(empty.is_empty());
    }

    proptest! {
        #[test]
        fn cycles_reorder_as_the_gather_does(
            n in 1usize..300,
            swaps in 0usize..400,
            seed in any::<u64>(),
        ) {
            let order = permutation(n, swaps, seed);
            let v: Vec<u64> = (0..n as u64).map(|x| x * 7919 + 3).collect();
            let c = Cycles::of(&order);
            let mut w = v.clone();
            c.apply(&mut w);
            prop_assert_eq!(&w, &gathered(&v, &order));
            // Exactly the indices that change are listed, each once.
            let mut moved: Vec<u32> = c.moved().to_vec();
            moved.sort_unstable();
            let changed: Vec<u32> = (0..n as u32).filter(|&k| order[k as usize] != k).collect();
            prop_assert_eq!(moved, changed);
        }
    }
}
