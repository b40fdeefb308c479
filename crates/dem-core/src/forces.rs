//! The force pass (the time stepping around it: [`crate::integrator`]).
//!
//! The force pass walks the half list by owner, slab by slab in three
//! colours (see [`NeighborList`]): each owner adds its pair and wall forces
//! onto itself and the reactions straight onto its partners. Slabs of one
//! colour run in parallel and never touch the same particle; owners reaching
//! beyond the adjacent slabs run last, alone. Every particle's force is so
//! summed in one fixed order, whatever the thread count, without a buffer
//! per pair.

use contact_laws::{
    ContactLaw, Kind, PairForces, PairState, Space, WallState, effective_mass, pair_contact,
    pair_forces, wall_forces,
};
use rayon::prelude::*;

use crate::active::{FROZEN, Movers};
use crate::colour::{Window, windows};
use crate::domain::{Periods, Wall};
use crate::neighbor::NeighborList;
use crate::pair_batch::PairBatch;

/// Largest overlap relative to the smaller diameter in a pass.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) struct OverlapPeak {
    pub ratio: f64,
    /// Local indices (`j = None` for a wall).
    pub i: usize,
    pub j: Option<usize>,
}

impl OverlapPeak {
    const NONE: OverlapPeak = OverlapPeak {
        ratio: 0.0,
        i: 0,
        j: None,
    };
    fn max(self, other: OverlapPeak) -> OverlapPeak {
        if other.ratio > self.ratio {
            other
        } else {
            self
        }
    }
}

/// Read-only particle data for the force pass.
pub(crate) struct State<'a, S: Space> {
    pub position: &'a [S::Vector],
    pub velocity: &'a [S::Vector],
    pub angular_velocity: &'a [S::Angular],
    pub radius: &'a [f64],
    pub mass: &'a [f64],
    pub kind: &'a [Kind],
    /// The active region's mobility and disturbed flags (read only by the
    /// `ACTIVE` pass; see [`crate::active`]).
    pub mobility: &'a [u8],
    pub disturbed: &'a [u8],
}

/// The history of the owners `owners`, with the index of their first pair
/// and first wall entry.
struct Chunk<'a, H> {
    slab: usize,
    owners: std::ops::Range<usize>,
    pair_start: usize,
    wall_start: usize,
    history: &'a mut [H],
    wall_history: &'a mut [H],
}

/// What every owner's pass reads: the law, the particles and the lists.
struct Owners<'a, S: Space, L> {
    law: &'a L,
    state: &'a State<'a, S>,
    offsets: &'a [u32],
    partners: &'a [u32],
    wall_offsets: &'a [u32],
    wall_ids: &'a [u32],
    walls: &'a [Wall<S>],
    periods: Periods,
    dt: f64,
}

impl<S: Space, L: ContactLaw<S>> Owners<'_, S, L> {
    /// Adds the contact forces of every pair and wall owned by `i` to `i`
    /// and (reactions) to its partners, all of which lie in the windows.
    /// `history` and `wall_history` hold the entries from pair `pair_base`
    /// and wall entry `wall_base` on.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn run<const PERIODIC: bool, const ACTIVE: bool>(
        &self,
        i: usize,
        history: &mut [L::History],
        pair_base: usize,
        wall_history: &mut [L::History],
        wall_base: usize,
        force: &mut Window<'_, S::Vector>,
        torque: &mut Window<'_, S::Angular>,
        wake: &mut Marks<'_, '_>,
        peak: &mut OverlapPeak,
    ) {
        let pairs = self.offsets[i] as usize..self.offsets[i + 1] as usize;
        let walls = self.wall_offsets[i] as usize..self.wall_offsets[i + 1] as usize;
        owner_pass::<S, L, PERIODIC, ACTIVE>(
            self.law,
            self.state,
            i,
            &self.partners[pairs.clone()],
            &mut history[pairs.start - pair_base..pairs.end - pair_base],
            &self.wall_ids[walls.clone()],
            &mut wall_history[walls.start - wall_base..walls.end - wall_base],
            self.walls,
            self.periods,
            self.dt,
            force,
            torque,
            wake,
            peak,
        );
    }
}

/// The wake marks a slab's owners make: a count per body in the slab's
/// window, and each body marked for the first time in `marked`, so that the
/// wake-up visits the marked bodies only.
pub(crate) struct Marks<'w, 'v> {
    count: Window<'w, u32>,
    marked: &'v mut Vec<u32>,
}

impl Marks<'_, '_> {
    #[inline(always)]
    fn mark(&mut self, i: usize) {
        if self.count.get(i) == 0 {
            self.marked.push(i as u32);
        }
        self.count.add(i, 1);
    }
}

/// Adds the contact forces of owner `i`'s pairs (`partners`, `history`) and
/// walls (`wall_ids`, `wall_history`) to `i` and (reactions) to its
/// partners, all of which lie in the windows. With `ACTIVE` (the active
/// region, [`crate::active`]), pairs of two frozen bodies are skipped, and a
/// disturbed moving member marks its frozen partner in `wake`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn owner_pass<S: Space, L: ContactLaw<S>, const PERIODIC: bool, const ACTIVE: bool>(
    law: &L,
    state: &State<'_, S>,
    i: usize,
    partners: &[u32],
    history: &mut [L::History],
    wall_ids: &[u32],
    wall_history: &mut [L::History],
    walls: &[Wall<S>],
    periods: Periods,
    dt: f64,
    force: &mut Window<'_, S::Vector>,
    torque: &mut Window<'_, S::Angular>,
    wake: &mut Marks<'_, '_>,
    peak: &mut OverlapPeak,
) {
    let rot = L::TANGENTIAL;
    let moving_i = !ACTIVE || state.mobility[i] != FROZEN;
    if ACTIVE
        && !moving_i
        && partners
            .iter()
            .all(|&j| state.mobility[j as usize] == FROZEN)
    {
        // At rest among bodies at rest: nothing changes.
        return;
    }
    let xi = state.position[i];
    let vi = state.velocity[i];
    let wi = state.angular_velocity[i];
    let ri = state.radius[i];
    let mi = state.mass[i];
    // Kinds are read only by laws that tell them apart.
    let ki = if L::KINDS > 1 {
        state.kind[i]
    } else {
        Kind::GRAIN
    };
    let mut fi = S::zero();
    let mut ti = S::zero_angular();
    // Adds one pair's forces: onto `i`, the reaction onto `j`, and the
    // overlap into the peak.
    let mut add = |j: usize, p: PairForces<S>| {
        fi += p.force;
        force.add(j, -p.force);
        if rot {
            ti += p.torque_i;
            torque.add(j, p.torque_j);
        }
        let ratio = p.overlap / (2.0 * ri.min(state.radius[j]));
        if ratio > peak.ratio {
            *peak = OverlapPeak {
                ratio,
                i,
                j: Some(j),
            };
        }
    };
    // A law evaluated in lanes: touching pairs wait in `batch`, and their
    // forces are added in list order all the same.
    let mut batch = PairBatch::<S, L>::new();
    for (k, &j) in partners.iter().enumerate() {
        let j = j as usize;
        if ACTIVE {
            let moving_j = state.mobility[j] != FROZEN;
            if !moving_i {
                if !moving_j {
                    // Both at rest: the pair is as it was (history kept).
                    continue;
                }
                if state.disturbed[j] != 0 {
                    wake.mark(i);
                }
            } else if !moving_j && state.disturbed[i] != 0 {
                wake.mark(j);
            }
        }
        let mut d = xi - state.position[j];
        if PERIODIC {
            d = periods.image::<S>(d);
        }
        let rj = state.radius[j];
        // Listed but not touching (about half the list with a 0.3 d skin):
        // settle it on the position alone, before loading the partner's
        // velocity, spin and mass (the pass waits on those loads).
        let reach = ri + rj;
        if S::norm_squared(&d) >= reach * reach {
            history[k] = L::History::default();
            continue;
        }
        let pair = PairState {
            separation: d,
            radii: [ri, rj],
            velocities: [vi, state.velocity[j]],
            angular_velocities: if rot {
                [wi, state.angular_velocity[j]]
            } else {
                [S::zero_angular(); 2]
            },
            effective_mass: effective_mass(mi, state.mass[j]),
            kinds: [
                ki,
                if L::KINDS > 1 {
                    state.kind[j]
                } else {
                    Kind::GRAIN
                },
            ],
        };
        if L::BATCHED {
            match pair_contact(law, &pair, dt) {
                Some(c) => {
                    if batch.push(k, j, &c, history[k]) {
                        batch.flush(law, history, &mut add);
                    }
                }
                None => history[k] = L::History::default(),
            }
        } else {
            match pair_forces(law, &pair, dt, &mut history[k]) {
                Some(p) => add(j, p),
                None => history[k] = L::History::default(),
            }
        }
    }
    if L::BATCHED {
        batch.flush(law, history, &mut add);
    }
    // A frozen body's walls are as they were.
    let wall_ids = if moving_i { wall_ids } else { &[] };
    for (h, &w) in wall_history.iter_mut().zip(wall_ids) {
        let wall = &walls[w as usize];
        let contact = WallState {
            normal: wall.normal,
            distance: wall.distance(&xi),
            radius: ri,
            velocity: vi,
            angular_velocity: wi,
            mass: mi,
            kinds: [ki, if L::KINDS > 1 { wall.kind } else { Kind::GRAIN }],
        };
        match wall_forces(law, &contact, dt, h) {
            Some(w) => {
                fi += w.force;
                if rot {
                    ti += w.torque;
                }
                let ratio = w.overlap / (2.0 * ri);
                if ratio > peak.ratio {
                    *peak = OverlapPeak { ratio, i, j: None };
                }
            }
            None => *h = L::History::default(),
        }
    }
    force.add(i, fi);
    if rot {
        torque.add(i, ti);
    }
}

/// The force pass: adds every contact force into `force` and `torque`
/// (which must hold zeros), the slabs in three colours and then the serial
/// owners. With `ACTIVE`, only slabs next to a moving body (`movers`) are
/// visited. Returns the overlap peak and the bodies marked to wake (each
/// once, in no particular order).
#[allow(clippy::too_many_arguments)]
pub(crate) fn pair_pass<S: Space, L: ContactLaw<S>, const PERIODIC: bool, const ACTIVE: bool>(
    law: &L,
    state: &State<'_, S>,
    force: &mut [S::Vector],
    torque: &mut [S::Angular],
    wake: &mut [u32],
    movers: Option<&Movers>,
    list: &mut NeighborList<L::History>,
    walls: &[Wall<S>],
    periods: Periods,
    dt: f64,
    pool: &rayon::ThreadPool,
) -> (OverlapPeak, Vec<u32>) {
    let n = force.len();
    let bounds = &list.slab_bounds;
    let offsets = &list.offsets;
    let wall_offsets = &list.wall_offsets;
    let serial = &list.serial;
    let owners = Owners {
        law,
        state,
        offsets,
        partners: &list.partners,
        wall_offsets,
        wall_ids: &list.wall_ids,
        walls,
        periods,
        dt,
    };
    debug_assert_eq!(*bounds.last().unwrap_or(&0) as usize, n);
    let cyclic = list.slab_cyclic;
    // With the active region: whether a slab or one next to it (where a
    // non-serial owner's partners lie) holds a moving body; the others
    // have nothing to compute.
    let near_moving: Vec<bool> = if let (true, Some(movers)) = (ACTIVE, movers) {
        let moving: Vec<bool> = bounds
            .windows(2)
            .map(|w| movers.any_in(w[0]..w[1]))
            .collect();
        let slabs = moving.len();
        (0..slabs)
            .map(|s| {
                let below = if s > 0 {
                    moving[s - 1]
                } else {
                    cyclic && slabs >= 3 && moving[slabs - 1]
                };
                let above = if s + 1 < slabs {
                    moving[s + 1]
                } else {
                    cyclic && slabs >= 3 && moving[0]
                };
                below || moving[s] || above
            })
            .collect()
    } else {
        Vec::new()
    };
    // Each slab's history, split at the slab boundaries, sorted by colour.
    let mut colours: [Vec<Chunk<'_, L::History>>; 3] = Default::default();
    {
        let mut h = list.history.as_mut_slice();
        let mut wh = list.wall_history.as_mut_slice();
        for (s, w) in bounds.windows(2).enumerate() {
            let (a, b) = (w[0] as usize, w[1] as usize);
            let (pa, pb) = (offsets[a] as usize, offsets[b] as usize);
            let (wa, wb) = (wall_offsets[a] as usize, wall_offsets[b] as usize);
            let (h1, h2) = std::mem::take(&mut h).split_at_mut(pb - pa);
            let (wh1, wh2) = std::mem::take(&mut wh).split_at_mut(wb - wa);
            colours[s % 3].push(Chunk {
                slab: s,
                owners: a..b,
                pair_start: pa,
                wall_start: wa,
                history: h1,
                wall_history: wh1,
            });
            (h, wh) = (h2, wh2);
        }
    }
    // One `install` for the three colours: each would otherwise cost a
    // wake-up of the pool (measurable at one thread).
    let mut marked = Vec::new();
    let mut peak = pool.install(|| {
        let mut peak = OverlapPeak::NONE;
        for (colour, chunks) in colours.into_iter().enumerate() {
            let fw = windows(&mut *force, bounds, colour, cyclic);
            let tw = windows(&mut *torque, bounds, colour, cyclic);
            let ww = windows(&mut *wake, bounds, colour, cyclic);
            let p = chunks
                .into_par_iter()
                .zip(fw)
                .zip(tw)
                .zip(ww)
                .map(|(((c, mut fw), mut tw), ww)| {
                    let mut peak = OverlapPeak::NONE;
                    let mut marked = Vec::new();
                    if ACTIVE && !near_moving[c.slab] {
                        return (peak, marked);
                    }
                    let mut ww = Marks {
                        count: ww,
                        marked: &mut marked,
                    };
                    // Serial owners of this slab are skipped here.
                    let mut next = serial.partition_point(|&o| (o as usize) < c.owners.start);
                    for i in c.owners.clone() {
                        if serial.get(next) == Some(&(i as u32)) {
                            next += 1;
                            continue;
                        }
                        owners.run::<PERIODIC, ACTIVE>(
                            i,
                            c.history,
                            c.pair_start,
                            c.wall_history,
                            c.wall_start,
                            &mut fw,
                            &mut tw,
                            &mut ww,
                            &mut peak,
                        );
                    }
                    (peak, marked)
                })
                .collect::<Vec<_>>();
            for (p, m) in p {
                peak = peak.max(p);
                marked.extend_from_slice(&m);
            }
        }
        peak
    });
    // The serial owners, one at a time, in index order, over whole arrays.
    let (mut fw, mut tw) = (Window::whole(force), Window::whole(torque));
    let mut ww = Marks {
        count: Window::whole(wake),
        marked: &mut marked,
    };
    for &i in serial {
        owners.run::<PERIODIC, ACTIVE>(
            i as usize,
            &mut list.history,
            0,
            &mut list.wall_history,
            0,
            &mut fw,
            &mut tw,
            &mut ww,
            &mut peak,
        );
    }
    (peak, marked)
}
