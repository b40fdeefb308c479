//! Parallelism as an explicit parameter.

use crate::error::{DemError, invalid};

/// How many threads a simulation uses. Results are bitwise identical for
/// every choice: work is split into fixed chunks whose boundaries do not
/// depend on the thread count, and every sum is taken in a fixed order.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Parallelism {
    /// One thread.
    Sequential,
    /// A private rayon pool of this many threads (≥ 1).
    Threads(usize),
}

impl Default for Parallelism {
    /// All available cores.
    fn default() -> Self {
        Parallelism::Threads(std::thread::available_parallelism().map_or(1, |n| n.get()))
    }
}

impl Parallelism {
    /// Number of threads.
    pub fn threads(&self) -> usize {
        match *self {
            Parallelism::Sequential => 1,
            Parallelism::Threads(n) => n,
        }
    }

    pub(crate) fn pool(&self) -> Result<rayon::ThreadPool, DemError> {
        let n = self.threads();
        if n == 0 {
            return Err(invalid("threads", n, ">= 1"));
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .thread_name(|i| format!("dem-core-{i}"))
            .build()
            .map_err(|e| DemError::ThreadPool {
                threads: n,
                reason: e.to_string(),
            })
    }
}

/// Particles per work chunk. Fixed, so chunk boundaries (and hence every
/// floating-point result) never depend on the number of threads.
pub(crate) const CHUNK: usize = 512;
