//! The allocator setting of a process that runs impacts: large blocks go
//! back to the system when freed.
//!
//! glibc's `malloc` serves a block above its *mmap threshold* (128 KiB at
//! start) with `mmap` and unmaps it when freed. But after the first such
//! free it raises the threshold to that block's size, up to 32 MiB, so the
//! lists a neighbour rebuild allocates and frees (megabytes each, every
//! rebuild) then come from the heap, whose freed space stays resident. A
//! threshold set explicitly stays where it is set. Measured on the
//! 100,000-sphere impact (scene (c), `BENCHMARKS.md`): resident peak 916 →
//! 685 B/body, the same wall time, the same bits.
//!
//! This is the workspace's one `unsafe` block: a call to a C function that
//! takes two integers and touches nothing of ours.
#![allow(unsafe_code)]

/// Fixes glibc's mmap threshold at 128 KiB (its initial value), which also
/// stops it rising. Call it once, at the start of `main`. Returns whether
/// the setting took: `false` off glibc, where it does nothing.
///
/// ```
/// let set = experiment::allocator::return_large_blocks();
/// assert_eq!(set, cfg!(all(target_os = "linux", target_env = "gnu")));
/// ```
pub fn return_large_blocks() -> bool {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        /// `M_MMAP_THRESHOLD` in glibc's `malloc.h`.
        const M_MMAP_THRESHOLD: i32 = -3;
        unsafe extern "C" {
            /// glibc's `int mallopt(int param, int value)`; 1 on success.
            fn mallopt(param: i32, value: i32) -> i32;
        }
        // SAFETY: `mallopt` is thread-safe, reads only its two integer
        // arguments, and M_MMAP_THRESHOLD = 128 KiB is within its range
        // (0 to 32 MiB on 64-bit systems).
        unsafe { mallopt(M_MMAP_THRESHOLD, 128 * 1024) == 1 }
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    {
        false
    }
}
