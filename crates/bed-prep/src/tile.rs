//! Lateral tiling: a wide bed made from copies of a settled narrower one.
//!
//! A bed with periodic sides is, by construction, already the infinite
//! lateral repetition of its box. Placing `n` copies side by side along
//! each horizontal axis (offsets `i · w/n`, `j · d/n`) in a box `n` times
//! wider therefore gives every grain exactly the neighbours it had: the
//! overlaps, hence the normal forces, are those of the settled parent (up to
//! the rounding of the offsets, ~1e-16 of the box), and the tiled bed is
//! as static as the parent was. The parent's contact history (tangential and
//! rolling springs) is copied with it, each seam pair to the partner's copy
//! across the seam, so a frictional tiled bed is in force balance too. It is
//! then verified under the bed's law like any other bed: the static
//! criterion of [`crate::Protocol`] must hold at `verify_checks` consecutive
//! checks, 50 steps apart, without drag; if it does not within 20 checks,
//! the bed is relaxed by the damp, release and verify phases (the steps
//! counted in its metrics).
//!
//! The cost is the parent's: settling cost grows faster than the number of
//! grains (a wider bed needs more steps to stop rearranging), so a 2 × 2
//! tiling of a 25,000-sphere bed is much cheaper than settling 100,000
//! directly. The price is a lateral period of `w/n` in the bed's structure
//! instead of `w`: an intruder much narrower than the copy sees a bed like
//! a directly settled one (`cargo xtask beds --compare-derived` measures
//! that), one as wide as the copy sees its own image.
//!
//! ```
//! use bed_prep::{BedSpec, tile};
//! let mut spec = BedSpec::paper_3d(400);
//! spec.protocol.tile = 2;
//! spec.validate()?;
//! let parent = tile::parent_spec(&spec).expect("a tiled bed has a parent");
//! assert_eq!(parent.grains, 100);
//! assert_eq!(parent.width, spec.width / 2.0);
//! assert_eq!(parent.protocol.tile, 1);
//! # Ok::<(), bed_prep::BedError>(())
//! ```

use dem_core::{Domain, Parallelism, Particles, SavedHistory, Space};

use crate::error::{BedError, invalid};
use crate::finish::{Start, finish_with};
use crate::progress::Progress;
use crate::resume::Resuming;
use crate::spec::BedSpec;
use crate::{Bed, generate::container};

/// The spec of the bed a tiled spec copies (`None` for `tile = 1`): the
/// same spec with `grains / tile^(D−1)` grains in `width / tile` (and
/// `depth / tile`), not tiled.
pub fn parent_spec(spec: &BedSpec) -> Option<BedSpec> {
    let n = spec.protocol.tile;
    if n <= 1 {
        return None;
    }
    let copies = (n as usize).pow(spec.dimension as u32 - 1);
    let mut parent = spec.clone();
    parent.grains = spec.grains / copies;
    parent.width = spec.width / n as f64;
    if spec.dimension == 3 {
        parent.depth = spec.depth / n as f64;
    }
    parent.protocol.tile = 1;
    Some(parent)
}

/// The copies of `parent`'s grains, side by side, in `spec`'s box (copy
/// `c` of the parent's grain of id `a` gets id `c · n + a`, whatever the
/// parent's storage order: a parent read from the cache and one just
/// settled give the same bed).
fn copies<S: Space>(parent: &Bed<S>, spec: &BedSpec) -> Result<Particles<S>, BedError> {
    let n = spec.protocol.tile as usize;
    let horizontal = S::DIM - 1;
    let extent = spec.horizontal();
    let step: Vec<f64> = parent.spec.horizontal();
    let p = &parent.particles;
    let mut out = Particles::<S>::new();
    for copy in 0..n.pow(horizontal as u32) {
        // Copy index → offsets (i along x, j along y).
        let index = [copy % n, copy / n];
        for a in 0..p.len() as u32 {
            let g = p.index_of(a).expect("dense ids");
            let mut x = p.positions()[g];
            for k in 0..horizontal {
                let v = S::component(&x, k) + index[k] as f64 * step[k];
                // Offsets rounded past the box's end wrap to its start.
                let v = v.rem_euclid(extent[k]);
                S::set_component(&mut x, k, if v >= extent[k] { 0.0 } else { v });
            }
            out.push(x, p.velocities()[g], p.radii()[g], p.masses()[g])?;
            let last = out.len() - 1;
            out.angular_velocities_mut()[last] = p.angular_velocities()[g];
        }
    }
    Ok(out)
}

/// The parent's contact history for every copy: a pair keeps its owner in
/// copy `c` and takes its partner from the copy that is its nearest image
/// in the tiled box (the next copy across a seam); walls keep their index
/// (the tiled box is built the same way, floor first).
fn copied_history<S: Space>(
    parent: &Bed<S>,
    tiled: &Particles<S>,
    domain: &Domain<S>,
    copies: usize,
) -> Result<SavedHistory, BedError> {
    let h = &parent.history;
    let p = &parent.particles;
    let n = p.len() as u32;
    let unknown = |id: u32| invalid("history id", id, "a grain id of the parent bed");
    let mut out = SavedHistory {
        len: h.len,
        ..Default::default()
    };
    let mut wall_values = Vec::new();
    for c in 0..copies as u32 {
        for (r, &[a, b]) in h.pairs.iter().enumerate() {
            if a >= n || b >= n {
                return Err(unknown(a.max(b)));
            }
            let owner = c * n + a;
            let xa = tiled.positions()[tiled.index_of(owner).expect("dense ids")];
            let partner = (0..copies as u32)
                .map(|k| k * n + b)
                .min_by(|&u, &v| {
                    let d = |id: u32| {
                        let x = tiled.positions()[tiled.index_of(id).expect("dense ids")];
                        S::norm_squared(&domain.separation(&xa, &x))
                    };
                    d(u).total_cmp(&d(v))
                })
                .expect("at least one copy");
            out.pairs.push([owner, partner]);
            out.values.extend_from_slice(h.pair_values(r));
        }
        for (r, &[a, w]) in h.walls.iter().enumerate() {
            if a >= n {
                return Err(unknown(a));
            }
            out.walls.push([c * n + a, w]);
            wall_values.extend_from_slice(h.wall_values(r));
        }
    }
    out.values.extend(wall_values);
    Ok(out)
}

/// The tiled bed of `spec` from its settled `parent` (the bed of
/// [`parent_spec`]), verified under `spec`'s law (see the module docs).
/// Its metrics count the parent's steps and the verification's.
pub fn tile_bed<S: Space>(
    parent: &Bed<S>,
    spec: &BedSpec,
    parallelism: Parallelism,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Bed<S>, BedError> {
    tile_bed_with(parent, spec, parallelism, progress, None)
}

/// [`tile_bed`], writing and resuming checkpoints when `resuming` says so.
pub(crate) fn tile_bed_with<S: Space>(
    parent: &Bed<S>,
    spec: &BedSpec,
    parallelism: Parallelism,
    progress: &mut dyn FnMut(&Progress),
    resuming: Resuming<'_>,
) -> Result<Bed<S>, BedError> {
    spec.validate()?;
    if parent_spec(spec).as_ref() != Some(&parent.spec) {
        return Err(invalid(
            "protocol.tile",
            spec.protocol.tile,
            "a tiling whose parent is the bed given",
        ));
    }
    let particles = copies(parent, spec)?;
    let domain = container::<S>(spec)?;
    let count = (spec.protocol.tile as usize).pow(S::DIM as u32 - 1);
    let history = copied_history(parent, &particles, &domain, count)?;
    let mut bed = finish_with::<S>(
        spec,
        Start::Tiled {
            particles,
            domain,
            history,
        },
        parallelism,
        progress,
        resuming,
    )?;
    bed.metrics.steps += parent.metrics.steps;
    Ok(bed)
}
