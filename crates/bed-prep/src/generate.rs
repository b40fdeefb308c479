//! Grain sizes and the loose initial placement.

use dem_core::{Domain, Particles, Space};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

use crate::error::{BedError, invalid};
use crate::spec::{BedSpec, Placement, Sides, SizeDistribution};

/// The portable RNG of a bed: PCG-64 (`rand_pcg::Pcg64`, the XSL-RR 128/64
/// generator) seeded with `seed` through `SeedableRng::seed_from_u64`. Its
/// output is specified bit for bit, so a seed gives the same bed on every
/// platform.
pub fn rng(seed: u64) -> Pcg64 {
    Pcg64::seed_from_u64(seed)
}

/// The `n` diameters of `sizes`, in random order.
pub fn diameters(sizes: &SizeDistribution, n: usize, rng: &mut Pcg64) -> Vec<f64> {
    let mut d = match sizes {
        SizeDistribution::Bidisperse {
            diameter,
            ratio,
            small_fraction,
        } => {
            let small = (n as f64 * small_fraction).round() as usize;
            (0..n)
                .map(|k| {
                    if k < small {
                        *diameter
                    } else {
                        diameter * ratio
                    }
                })
                .collect::<Vec<_>>()
        }
        SizeDistribution::Spread { diameter, spread } => (0..n)
            .map(|_| diameter * (1.0 + spread * (2.0 * rng.random::<f64>() - 1.0)))
            .collect(),
        SizeDistribution::List { diameters } => {
            (0..n).map(|k| diameters[k % diameters.len()]).collect()
        }
    };
    d.shuffle(rng);
    d
}

/// The container of a spec: bottom wall at 0 and side walls or periodic
/// axes on `[0, extent)` horizontally; open top.
pub fn container<S: Space>(spec: &BedSpec) -> Result<Domain<S>, BedError> {
    let h = spec.horizontal();
    let upper = S::from_fn(|k| if k + 1 < S::DIM { h[k] } else { 1.0 });
    Ok(Domain::container(
        S::zero(),
        upper,
        spec.sides == Sides::Periodic,
    )?)
}

/// Loose, non-overlapping grains for `spec` (sizes and placement from the
/// seeded RNG), at rest.
pub fn initial_grains<S: Space>(spec: &BedSpec) -> Result<Particles<S>, BedError> {
    if spec.dimension as usize != S::DIM {
        return Err(invalid(
            "dimension",
            spec.dimension,
            "the dimension of the space asked for",
        ));
    }
    spec.validate()?;
    let mut rng = rng(spec.seed);
    let d = diameters(&spec.sizes, spec.grains, &mut rng);
    let d_max = d.iter().copied().fold(0.0, f64::max);
    let h = spec.horizontal();
    // With side walls keep the grains off them; periodic sides need no margin.
    let margin = if spec.sides == Sides::Walls {
        0.5 * d_max
    } else {
        0.0
    };
    let mut p = Particles::<S>::new();
    match spec.placement {
        Placement::Lattice => {
            let spacing = 1.05 * d_max;
            let per: Vec<usize> = h
                .iter()
                .map(|w| (((w - 2.0 * margin) / spacing).floor() as usize).max(1))
                .collect();
            let per_layer: usize = per.iter().product();
            for (k, &dk) in d.iter().enumerate() {
                let (mut rest, layer) = (k % per_layer, k / per_layer);
                let jitter = 0.5 * (spacing - dk);
                let x = S::from_fn(|a| {
                    let base = if a + 1 == S::DIM {
                        0.5 * d_max + layer as f64 * spacing
                    } else {
                        let c = rest % per[a];
                        rest /= per[a];
                        margin + (c as f64 + 0.5) * spacing
                    };
                    base + jitter * (2.0 * rng.random::<f64>() - 1.0)
                });
                p.push(x, S::zero(), 0.5 * dk, spec.density * S::ball_measure(dk))?;
            }
        }
        Placement::Random => random_sequential::<S>(spec, &d, margin, &mut rng, &mut p)?,
    }
    Ok(p)
}

/// Random sequential addition: each grain at a uniform random position in a
/// column tall enough for the target packing fraction, retried until it
/// overlaps no earlier grain.
fn random_sequential<S: Space>(
    spec: &BedSpec,
    d: &[f64],
    margin: f64,
    rng: &mut Pcg64,
    p: &mut Particles<S>,
) -> Result<(), BedError> {
    let phi = if S::DIM == 2 { 0.35 } else { 0.25 };
    let h = spec.horizontal();
    let area: f64 = h.iter().map(|w| w - 2.0 * margin).product();
    let volume: f64 = d.iter().map(|&x| S::ball_measure(x)).sum();
    let d_max = d.iter().copied().fold(0.0, f64::max);
    let height = volume / (phi * area) + d_max;
    // A cell grid of side d_max over the column for the overlap tests.
    let dims: Vec<usize> = (0..S::DIM)
        .map(|a| {
            let ext = if a + 1 == S::DIM { height } else { h[a] };
            ((ext / d_max).floor() as usize).max(1)
        })
        .collect();
    let total: usize = dims.iter().product();
    let mut cells: Vec<Vec<usize>> = vec![Vec::new(); total];
    let mut placed: Vec<(S::Vector, f64)> = Vec::with_capacity(d.len());
    let cell_of = |x: &S::Vector| -> [usize; 3] {
        let mut c = [0usize; 3];
        for a in 0..S::DIM {
            let ext = if a + 1 == S::DIM { height } else { h[a] };
            c[a] = (((S::component(x, a) / ext) * dims[a] as f64) as usize).min(dims[a] - 1);
        }
        c
    };
    let linear = |c: [usize; 3]| (c[2] * dims.get(1).copied().unwrap_or(1) + c[1]) * dims[0] + c[0];
    let periodic = spec.sides == Sides::Periodic;
    for &dk in d {
        let r = 0.5 * dk;
        let mut tries = 0u32;
        loop {
            tries += 1;
            if tries > 100_000 {
                return Err(invalid(
                    "placement",
                    "random",
                    "a column loose enough for random addition",
                ));
            }
            let x = S::from_fn(|a| {
                if a + 1 == S::DIM {
                    r + rng.random::<f64>() * (height - 2.0 * r)
                } else if periodic {
                    rng.random::<f64>() * h[a]
                } else {
                    margin + r + rng.random::<f64>() * (h[a] - 2.0 * margin - 2.0 * r)
                }
            });
            let c = cell_of(&x);
            let mut ok = true;
            let zr = if S::DIM == 3 { -1i64..=1 } else { 0..=0 };
            'search: for dz in zr {
                for dy in -1i64..=1 {
                    for dx in -1i64..=1 {
                        let off = [dx, dy, dz];
                        let mut nc = [0usize; 3];
                        let mut inside = true;
                        for a in 0..S::DIM {
                            let n = dims[a] as i64;
                            let v = c[a] as i64 + off[a];
                            if periodic && a + 1 < S::DIM {
                                nc[a] = v.rem_euclid(n) as usize;
                            } else if v < 0 || v >= n {
                                inside = false;
                            } else {
                                nc[a] = v as usize;
                            }
                        }
                        if !inside {
                            continue;
                        }
                        for &q in &cells[linear(nc)] {
                            let (y, rq) = placed[q];
                            let mut sep = x - y;
                            if periodic {
                                for a in 0..S::DIM - 1 {
                                    let s = S::component(&sep, a);
                                    S::set_component(&mut sep, a, s - h[a] * (s / h[a]).round());
                                }
                            }
                            if S::norm_squared(&sep) < (r + rq) * (r + rq) {
                                ok = false;
                                break 'search;
                            }
                        }
                    }
                }
            }
            if ok {
                cells[linear(c)].push(placed.len());
                placed.push((x, r));
                p.push(x, S::zero(), r, spec.density * S::ball_measure(dk))?;
                break;
            }
        }
    }
    Ok(())
}
