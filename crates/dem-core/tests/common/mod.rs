//! Shared set-ups for the integration tests.
#![allow(dead_code)]

use dem_core::{Particles, Space};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Bidisperse grains (half d = 1, half 1.4 by number) on a jittered square
/// lattice of spacing `spacing` (≥ 1.4 for no initial overlap), `per_row`
/// grains per row in each horizontal direction, `rows` layers, lowest
/// centre at `z0`, random velocities of size up to `speed`. Density 1.
pub fn lattice_pack<S: Space>(
    per_row: usize,
    rows: usize,
    spacing: f64,
    z0: f64,
    speed: f64,
    seed: u64,
) -> Particles<S> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut p = Particles::<S>::new();
    let horizontal = S::DIM - 1;
    let count = per_row.pow(horizontal as u32) * rows;
    for k in 0..count {
        let mut rest = k;
        let mut cell = [0usize; 3];
        for (a, c) in cell.iter_mut().enumerate().take(S::DIM) {
            if a < horizontal {
                *c = rest % per_row;
                rest /= per_row;
            } else {
                *c = rest;
            }
        }
        let d = if rng.random::<bool>() { 1.0 } else { 1.4 };
        let jitter = 0.5 * (spacing - d).max(0.0);
        let x = S::from_fn(|a| {
            let base = if a == S::DIM - 1 { z0 } else { 0.5 * spacing };
            base + cell[a] as f64 * spacing + jitter * (2.0 * rng.random::<f64>() - 1.0)
        });
        let v = S::from_fn(|_| speed * (2.0 * rng.random::<f64>() - 1.0));
        let m = S::ball_measure(d);
        p.push(x, v, 0.5 * d, m).unwrap();
    }
    p
}

/// Positions and velocities keyed by id, as bit patterns.
pub fn state_bits<S: Space>(p: &Particles<S>) -> Vec<u64> {
    let mut out = vec![0u64; p.len() * 2 * S::DIM];
    for (i, &id) in p.ids().iter().enumerate() {
        for k in 0..S::DIM {
            out[(id as usize * 2) * S::DIM + k] = S::component(&p.positions()[i], k).to_bits();
            out[(id as usize * 2 + 1) * S::DIM + k] = S::component(&p.velocities()[i], k).to_bits();
        }
    }
    out
}
