//! Bed quality metrics.

use contact_laws::ContactLaw;
use dem_core::{Partner, Simulation, Space};
use serde::{Deserialize, Serialize};

use crate::spec::{BedSpec, Sides};

/// Kinetic energy per grain in `m̄ g d̄`, largest speed in `sqrt(g d̄)`, and
/// the force-balance residual `Σ|F_i + m_i g| / Σ m_i g`.
pub fn static_numbers<S: Space, L: ContactLaw<S>>(
    sim: &Simulation<S, L>,
    g: f64,
    m_mean: f64,
    d_mean: f64,
) -> (f64, f64, f64) {
    let p = sim.particles();
    let n = p.len() as f64;
    let gv = S::from_fn(|k| if k + 1 == S::DIM { -g } else { 0.0 });
    let mut max_v2: f64 = 0.0;
    let (mut unbalanced, mut weight) = (0.0, 0.0);
    for i in 0..p.len() {
        max_v2 = max_v2.max(S::norm_squared(&p.velocities()[i]));
        let m = p.masses()[i];
        unbalanced += S::norm_squared(&(p.forces()[i] + gv * m)).sqrt();
        weight += m * g;
    }
    (
        sim.kinetic_energy() / n / (m_mean * g * d_mean),
        max_v2.sqrt() / (g * d_mean).sqrt(),
        unbalanced / weight,
    )
}

/// Largest speed of the load-bearing grains (touching at least D bodies)
/// and of the rattlers (fewer than D contacts), both in `sqrt(g d̄)`, and
/// the number of rattlers.
///
/// A grain on fewer than D contacts cannot hold its weight in static
/// equilibrium, so it carries no load; one resting on two neighbours in 3D
/// can roll along the groove between them, where neither dashpot acts
/// (rolling leaves no relative velocity at the contacts) and only the
/// background drag stops it. The static criterion therefore bounds the two
/// groups separately ([`crate::Protocol`]).
pub fn speeds_by_load<S: Space, L: ContactLaw<S>>(
    sim: &Simulation<S, L>,
    g: f64,
    d_mean: f64,
) -> (f64, f64, usize) {
    let p = sim.particles();
    let counts = sim.contacts_per_particle();
    let (mut bearing, mut rattling, mut rattlers) = (0.0f64, 0.0f64, 0usize);
    for (v, &c) in p.velocities().iter().zip(&counts) {
        let v2 = S::norm_squared(v);
        if (c as usize) < S::DIM {
            rattlers += 1;
            rattling = rattling.max(v2);
        } else {
            bearing = bearing.max(v2);
        }
    }
    let unit = (g * d_mean).sqrt();
    (bearing.sqrt() / unit, rattling.sqrt() / unit, rattlers)
}

/// Where the motion is: the fraction of grains faster than `speed_limit`
/// (in `sqrt(g d̄)`), the height of the fastest grain's centre and of the
/// highest centre above the floor, both in `d̄`, and the number of bodies
/// the fastest grain touches. Tells a creeping bulk (many slow grains,
/// fastest deep down) from a few grains rolling on fewer than D contacts.
pub fn motion_numbers<S: Space, L: ContactLaw<S>>(
    sim: &Simulation<S, L>,
    g: f64,
    d_mean: f64,
    speed_limit: f64,
) -> (f64, f64, f64, usize) {
    let p = sim.particles();
    let limit_sq = speed_limit * speed_limit * g * d_mean;
    let (mut moving, mut fastest, mut max_v2, mut top) = (0usize, 0.0, -1.0, f64::NEG_INFINITY);
    let mut which = 0;
    for (i, (x, v)) in p.positions().iter().zip(p.velocities()).enumerate() {
        let v2 = S::norm_squared(v);
        let z = S::component(x, S::DIM - 1);
        if v2 > limit_sq {
            moving += 1;
        }
        if v2 > max_v2 {
            max_v2 = v2;
            fastest = z;
            which = i;
        }
        top = top.max(z);
    }
    (
        moving as f64 / p.len().max(1) as f64,
        fastest / d_mean,
        top / d_mean,
        if p.is_empty() {
            0
        } else {
            sim.contacts_of(which)
        },
    )
}

/// Pressure across a horizontal plane, from contacts and from the weight above.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StressSample {
    /// Height of the plane.
    pub height: f64,
    /// Depth below the mean surface.
    pub depth: f64,
    /// Vertical force transmitted by grain–grain contacts crossing the plane
    /// (grain above, grain below), per unit area (per unit length in 2D).
    pub contact_pressure: f64,
    /// Weight of the grains whose centres lie above the plane, per unit area:
    /// the hydrostatic value `ρ_b g depth` in integrated form.
    pub weight_pressure: f64,
}

/// Quality numbers of a finished bed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BedMetrics {
    /// Steps taken by the preparation.
    pub steps: u64,
    /// Time step used.
    pub dt: f64,
    /// Packing fraction of the bulk: sampled on a lattice of points (spacing
    /// d_min/8 in 2D, d_min/5 in 3D) in the region more than 2 d̄ from the
    /// floor, the side walls (if any) and 3 d̄ below the lowest surface bin.
    pub packing_fraction: f64,
    /// Mean number of contacts (grains and walls) of grains in that region.
    pub coordination: f64,
    /// Fraction of grains in that region with fewer than D contacts (rattlers
    /// in a static bed: they carry no load).
    pub rattler_fraction: f64,
    /// Mean surface height: average over bins of width 2 d̄ of the highest
    /// grain top `z + r` in the bin.
    pub surface_height: f64,
    /// Standard deviation of the bin heights.
    pub roughness: f64,
    /// The bin heights (2D: along x; 3D: row-major over x then y).
    pub surface_profile: Vec<f64>,
    /// Kinetic energy per grain reached, in `m̄ g d̄`.
    pub kinetic_per_grain: f64,
    /// Largest grain speed reached, in `sqrt(g d̄)`, over all grains.
    pub max_speed: f64,
    /// Largest speed of the load-bearing grains (at least D contacts), in
    /// `sqrt(g d̄)` ([`speeds_by_load`]).
    pub load_bearing_max_speed: f64,
    /// Largest speed of the rattlers (fewer than D contacts, anywhere in
    /// the bed), in `sqrt(g d̄)`.
    pub rattler_max_speed: f64,
    /// Number of rattlers anywhere in the bed (the boundary layers too).
    pub rattlers: usize,
    /// Force-balance residual reached.
    pub force_residual: f64,
    /// Largest overlap / smaller diameter.
    pub max_overlap: f64,
    /// Prestress `σ_g g d̄/K` (2D) or `ρ_g g d̄/E*` (3D).
    pub prestress: f64,
    /// Vertical stress profile (planes every 2 d̄).
    pub stress_profile: Vec<StressSample>,
}

impl BedMetrics {
    /// Measures a settled simulation of `spec`.
    pub fn measure<S: Space, L: ContactLaw<S>>(
        sim: &Simulation<S, L>,
        spec: &BedSpec,
        steps: u64,
        dt: f64,
    ) -> Self {
        let p = sim.particles();
        let n = p.len();
        let up = S::DIM - 1;
        let z = |i: usize| S::component(&p.positions()[i], up);
        let d_mean = 2.0 * p.radii().iter().sum::<f64>() / n as f64;
        let d_min = 2.0 * p.radii().iter().copied().fold(f64::INFINITY, f64::min);
        let m_mean = p.masses().iter().sum::<f64>() / n as f64;
        let h = spec.horizontal();
        let area: f64 = h.iter().product();
        let (kinetic, max_speed, residual) = static_numbers(sim, spec.gravity, m_mean, d_mean);
        let (load_bearing_max_speed, rattler_max_speed, rattler_count) =
            speeds_by_load(sim, spec.gravity, d_mean);

        // Surface profile.
        let bins: Vec<usize> = h
            .iter()
            .map(|w| ((w / (2.0 * d_mean)).floor() as usize).max(1))
            .collect();
        let nbins: usize = bins.iter().product();
        let mut top = vec![f64::NEG_INFINITY; nbins];
        let wrap = |x: f64, w: f64| x.rem_euclid(w);
        for i in 0..n {
            let x = p.positions()[i];
            let mut b = 0usize;
            let mut stride = 1usize;
            for a in 0..up {
                let c = ((wrap(S::component(&x, a), h[a]) / h[a] * bins[a] as f64) as usize)
                    .min(bins[a] - 1);
                b += c * stride;
                stride *= bins[a];
            }
            top[b] = top[b].max(z(i) + p.radii()[i]);
        }
        let filled: Vec<f64> = top.iter().copied().filter(|t| t.is_finite()).collect();
        let surface = filled.iter().sum::<f64>() / filled.len().max(1) as f64;
        let roughness = (filled.iter().map(|t| (t - surface).powi(2)).sum::<f64>()
            / filled.len().max(1) as f64)
            .sqrt();
        let lowest = filled.iter().copied().fold(f64::INFINITY, f64::min);

        // Bulk region.
        let side = if spec.sides == Sides::Walls {
            2.0 * d_mean
        } else {
            0.0
        };
        let (z_lo, z_hi) = (2.0 * d_mean, lowest - 3.0 * d_mean);
        let in_bulk = |x: &S::Vector| {
            let zz = S::component(x, up);
            if zz < z_lo || zz > z_hi {
                return false;
            }
            (0..up).all(|a| {
                let v = wrap(S::component(x, a), h[a]);
                v >= side && v <= h[a] - side
            })
        };

        // Contacts: coordination and the stress profile.
        let contacts = sim.contacts();
        let mut count = vec![0usize; n];
        let mut max_overlap: f64 = 0.0;
        for c in &contacts {
            count[c.i] += 1;
            let dmin = match c.partner {
                Partner::Particle(j) => {
                    count[j] += 1;
                    2.0 * p.radii()[c.i].min(p.radii()[j])
                }
                Partner::Wall(_) => 2.0 * p.radii()[c.i],
            };
            max_overlap = max_overlap.max(c.overlap / dmin);
        }
        let bulk: Vec<usize> = (0..n).filter(|&i| in_bulk(&p.positions()[i])).collect();
        let coordination =
            bulk.iter().map(|&i| count[i] as f64).sum::<f64>() / bulk.len().max(1) as f64;
        let rattlers =
            bulk.iter().filter(|&&i| count[i] < S::DIM).count() as f64 / bulk.len().max(1) as f64;

        let mut stress_profile = Vec::new();
        let mut plane = 2.0 * d_mean;
        while plane < surface - d_mean {
            let mut contact = 0.0;
            for c in &contacts {
                if let Partner::Particle(j) = c.partner {
                    let (zi, zj) = (z(c.i), z(j));
                    // Force on the grain above from the grain below.
                    if zi > plane && zj <= plane {
                        contact += S::component(&c.force, up);
                    } else if zj > plane && zi <= plane {
                        contact -= S::component(&c.force, up);
                    }
                }
            }
            let weight: f64 = (0..n)
                .filter(|&i| z(i) > plane)
                .map(|i| p.masses()[i] * spec.gravity)
                .sum();
            stress_profile.push(StressSample {
                height: plane,
                depth: surface - plane,
                contact_pressure: contact / area,
                weight_pressure: weight / area,
            });
            plane += 2.0 * d_mean;
        }

        let packing_fraction = packing_fraction::<S, L>(
            sim,
            &h,
            side,
            z_lo,
            z_hi,
            d_min,
            spec.sides == Sides::Periodic,
        );
        BedMetrics {
            steps,
            dt,
            packing_fraction,
            coordination,
            rattler_fraction: rattlers,
            surface_height: surface,
            roughness,
            surface_profile: top
                .iter()
                .map(|t| if t.is_finite() { *t } else { 0.0 })
                .collect(),
            kinetic_per_grain: kinetic,
            max_speed,
            load_bearing_max_speed,
            rattler_max_speed,
            rattlers: rattler_count,
            force_residual: residual,
            max_overlap,
            prestress: spec.density * spec.gravity * d_mean / spec.law.modulus,
            stress_profile,
        }
    }
}

/// Fraction of lattice sample points in the region that lie inside a grain.
fn packing_fraction<S: Space, L: ContactLaw<S>>(
    sim: &Simulation<S, L>,
    h: &[f64],
    side: f64,
    z_lo: f64,
    z_hi: f64,
    d_min: f64,
    periodic: bool,
) -> f64 {
    if z_hi <= z_lo {
        return f64::NAN;
    }
    let p = sim.particles();
    let up = S::DIM - 1;
    let r_max = p.radii().iter().copied().fold(0.0, f64::max);
    // Grains binned in cells of side 2 r_max over the region (with margin).
    let cell = 2.0 * r_max;
    let lo: Vec<f64> = (0..S::DIM)
        .map(|a| if a == up { z_lo - cell } else { 0.0 })
        .collect();
    let ext: Vec<f64> = (0..S::DIM)
        .map(|a| {
            if a == up {
                z_hi - z_lo + 2.0 * cell
            } else {
                h[a]
            }
        })
        .collect();
    let nc: Vec<usize> = ext
        .iter()
        .map(|e| ((e / cell).floor() as usize).max(1))
        .collect();
    let total: usize = nc.iter().product();
    let mut cells: Vec<Vec<usize>> = vec![Vec::new(); total];
    let coord = |x: &S::Vector| -> Option<Vec<i64>> {
        let mut c = Vec::with_capacity(S::DIM);
        for a in 0..S::DIM {
            let mut v = S::component(x, a) - lo[a];
            if a != up && periodic {
                v = v.rem_euclid(ext[a]);
            }
            let k = (v / ext[a] * nc[a] as f64).floor() as i64;
            if a == up && (k < 0 || k >= nc[a] as i64) {
                return None;
            }
            c.push(k.clamp(0, nc[a] as i64 - 1));
        }
        Some(c)
    };
    let linear = |c: &[i64]| -> usize {
        let mut idx = 0usize;
        for a in (0..S::DIM).rev() {
            idx = idx * nc[a] + c[a] as usize;
        }
        idx
    };
    for i in 0..p.len() {
        if let Some(c) = coord(&p.positions()[i]) {
            cells[linear(&c)].push(i);
        }
    }
    let step = if S::DIM == 2 {
        d_min / 8.0
    } else {
        d_min / 5.0
    };
    let counts: Vec<usize> = (0..S::DIM)
        .map(|a| {
            let (a0, a1) = if a == up {
                (z_lo, z_hi)
            } else {
                (side, h[a] - side)
            };
            (((a1 - a0) / step).floor() as usize).max(1)
        })
        .collect();
    let total_points: usize = counts.iter().product();
    let mut inside = 0usize;
    let mut idx = vec![0usize; S::DIM];
    for _ in 0..total_points {
        let x = S::from_fn(|a| {
            let a0 = if a == up { z_lo } else { side };
            a0 + (idx[a] as f64 + 0.5) * step
        });
        if let Some(c) = coord(&x) {
            let mut hit = false;
            let range = |a: usize| -> Vec<i64> {
                (-1..=1)
                    .filter_map(|o| {
                        let v = c[a] + o;
                        let n = nc[a] as i64;
                        if a != up && periodic {
                            Some(v.rem_euclid(n))
                        } else if v < 0 || v >= n {
                            None
                        } else {
                            Some(v)
                        }
                    })
                    .collect()
            };
            let ranges: Vec<Vec<i64>> = (0..S::DIM).map(range).collect();
            let mut k = vec![0usize; S::DIM];
            'cells: loop {
                let cc: Vec<i64> = (0..S::DIM).map(|a| ranges[a][k[a]]).collect();
                for &i in &cells[linear(&cc)] {
                    let d = sim.domain().separation(&x, &p.positions()[i]);
                    let r = p.radii()[i];
                    if S::norm_squared(&d) < r * r {
                        hit = true;
                        break 'cells;
                    }
                }
                let mut a = 0;
                loop {
                    if a == S::DIM {
                        break 'cells;
                    }
                    k[a] += 1;
                    if k[a] < ranges[a].len() {
                        break;
                    }
                    k[a] = 0;
                    a += 1;
                }
            }
            if hit {
                inside += 1;
            }
        }
        for a in 0..S::DIM {
            idx[a] += 1;
            if idx[a] < counts[a] {
                break;
            }
            idx[a] = 0;
        }
    }
    inside as f64 / total_points as f64
}
