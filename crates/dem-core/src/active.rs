//! The active region: bodies a disturbance has not reached are neither
//! integrated nor force-computed.
//!
//! A settled bed is static to its residual: before an impact's stress front
//! arrives, a grain's contact forces are those of the bed at rest. With the
//! active region on, every body starts **frozen** except a given set. A
//! frozen body keeps its position and velocity; a pair of two frozen bodies
//! is skipped by the force pass (its spring history kept as it was), and a
//! frozen body's walls too. A pair with one moving member is computed as
//! usual, so the reaction on a frozen body is summed, but not applied.
//!
//! **Wake rule.** A moving body is *disturbed* once its total force differs
//! from its force at rest (when the region was switched on) by more than
//! the force tolerance `f_tol`:
//! $$|\mathbf F_i(t) - \mathbf F_i(0)| > f_\mathrm{tol}.$$
//! Every frozen body listed with a disturbed body then wakes. Waking takes
//! two steps: marked in force pass `n`, the body stays where it is through
//! drift `n+1`, is force-computed with all its pairs in pass `n+1` and, at
//! rest with that force, is integrated from drift `n+2` on. A woken body
//! never freezes again.
//!
//! **What it costs in accuracy.** A frozen body ignores the change in its
//! active partners' forces until one of them is disturbed beyond `f_tol`
//! (and for the two steps of waking), and the bed's residual motion
//! (kinetic energy ~1e-8 m g d per grain in a bed that passes the static
//! criterion) is dropped outside the region. Both vanish with `f_tol → 0`
//! and a bed settled to rest; the error against the full run is measured,
//! not assumed (`cargo xtask tradeoff`).
//!
//! Forces reported for frozen bodies are the partial sums of their moving
//! partners' reactions, not their total force.

use contact_laws::Space;

use crate::error::{DemError, check_positive};
use crate::parallel::CHUNK;

/// Not integrated; its pairs with frozen partners are skipped.
pub(crate) const FROZEN: u8 = 0;
/// Marked to wake: force-computed in full, not yet integrated.
pub(crate) const WOKEN: u8 = 1;
/// Integrated as usual.
pub(crate) const ACTIVE: u8 = 2;

/// The active region's setting.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ActiveRegion {
    /// `f_tol`: a moving body whose force has changed by more than this
    /// since the region was switched on wakes its frozen neighbours
    /// (finite, > 0; in force units).
    pub force_tolerance: f64,
}

impl ActiveRegion {
    /// An active region with wake tolerance `force_tolerance` (finite, > 0).
    pub fn new(force_tolerance: f64) -> Result<Self, DemError> {
        Ok(Self {
            force_tolerance: check_positive("active region force tolerance", force_tolerance)?,
        })
    }
}

/// The moving bodies (woken or active) by local index, in increasing
/// order, cut at the boundaries of the fixed chunks of [`CHUNK`] bodies:
/// the per-step passes visit these and nothing else, so their cost follows
/// the active region, not the bed.
#[derive(Clone, Debug, Default)]
pub(crate) struct Movers {
    /// Local indices of the moving bodies, increasing.
    pub index: Vec<u32>,
    /// The moving bodies of chunk `c` are `index[spans[c]..spans[c + 1]]`.
    spans: Vec<u32>,
}

impl Movers {
    /// The bodies whose mobility is not frozen (an O(N) scan: at a rebuild,
    /// which re-sorts the bodies, and when the region is switched on).
    pub fn from_mobility(mobility: &[u8]) -> Self {
        let index = (0..mobility.len() as u32)
            .filter(|&i| mobility[i as usize] != FROZEN)
            .collect();
        let mut m = Self {
            index,
            spans: Vec::new(),
        };
        m.cut(mobility.len());
        m
    }

    fn cut(&mut self, n: usize) {
        let chunks = n.div_ceil(CHUNK);
        self.spans.clear();
        self.spans.reserve(chunks + 1);
        let mut k = 0usize;
        for c in 0..chunks {
            self.spans.push(k as u32);
            let end = ((c + 1) * CHUNK) as u32;
            while k < self.index.len() && self.index[k] < end {
                k += 1;
            }
        }
        self.spans.push(k as u32);
    }

    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        crate::memory::bytes(&self.index) + crate::memory::bytes(&self.spans)
    }

    /// The moving bodies of chunk `c` as indices local to the chunk.
    #[inline(always)]
    pub fn in_chunk(&self, c: usize) -> impl Iterator<Item = usize> + '_ {
        let (a, b) = (self.spans[c] as usize, self.spans[c + 1] as usize);
        self.index[a..b]
            .iter()
            .map(move |&i| i as usize - c * CHUNK)
    }

    /// Whether a body of `range` moves.
    pub fn any_in(&self, range: std::ops::Range<u32>) -> bool {
        let k = self.index.partition_point(|&i| i < range.start);
        k < self.index.len() && self.index[k] < range.end
    }

    /// Adds the bodies `woken` (increasing, none already listed) of `n`.
    fn merge(&mut self, woken: &[u32], n: usize) {
        if woken.is_empty() {
            return;
        }
        let old = std::mem::take(&mut self.index);
        let mut index = Vec::with_capacity(old.len() + woken.len());
        let (mut a, mut b) = (0, 0);
        while a < old.len() || b < woken.len() {
            if b == woken.len() || (a < old.len() && old[a] < woken[b]) {
                index.push(old[a]);
                a += 1;
            } else {
                index.push(woken[b]);
                b += 1;
            }
        }
        self.index = index;
        self.cut(n);
    }
}

/// Calls `f` with the chunk-local index of every body of chunk `c` (`len`
/// bodies) that the pass visits: all of them without an active region, else
/// the moving ones.
#[inline(always)]
pub(crate) fn each_in_chunk(
    movers: Option<&Movers>,
    c: usize,
    len: usize,
    mut f: impl FnMut(usize),
) {
    match movers {
        None => (0..len).for_each(f),
        Some(m) => m.in_chunk(c).for_each(&mut f),
    }
}

/// After the kick: woken bodies become active, the bodies marked in the
/// force pass (`marked`, frozen, each once) wake (their summed partial
/// reactions in `new_force` and `new_torque` cleared, so that their first
/// full pass starts from zero), and every moving body's disturbed flag is
/// set from its new force. Visits the moving and the marked bodies only.
/// Returns how many bodies move (woken or active).
#[allow(clippy::too_many_arguments)]
pub(crate) fn update<S: Space>(
    movers: &mut Movers,
    mut marked: Vec<u32>,
    mobility: &mut [u8],
    disturbed: &mut [u8],
    wake: &mut [u32],
    new_force: &mut [S::Vector],
    new_torque: &mut [S::Angular],
    force: &[S::Vector],
    rest_force: &[S::Vector],
    tolerance: f64,
) -> usize {
    let tol_sq = tolerance * tolerance;
    for &i in &movers.index {
        let i = i as usize;
        mobility[i] = ACTIVE;
        disturbed[i] = u8::from(S::norm_squared(&(force[i] - rest_force[i])) > tol_sq);
    }
    marked.sort_unstable();
    marked.dedup();
    for &i in &marked {
        let i = i as usize;
        wake[i] = 0;
        debug_assert_eq!(mobility[i], FROZEN);
        // A body woken just now has only a partial force: it is judged
        // after its first full pass.
        mobility[i] = WOKEN;
        disturbed[i] = 0;
        new_force[i] = S::zero();
        if !new_torque.is_empty() {
            new_torque[i] = S::zero_angular();
        }
    }
    movers.merge(&marked, mobility.len());
    movers.index.len()
}

impl<S: Space, L: contact_laws::ContactLaw<S>> crate::Simulation<S, L> {
    /// Switches the active region on: the bodies with ids in `moving` move,
    /// every other body is frozen at its present state, and the present
    /// forces become the forces at rest of the wake rule. Refused while the
    /// region is already on (the frozen bodies' forces are then partial),
    /// or for an unknown id.
    ///
    /// ```
    /// use contact_laws::{Contact, Dim2, Frictionless, Hookean, Viscous, Vec2};
    /// use dem_core::{ActiveRegion, Config, Domain, Particles, Simulation};
    /// // A row of grains just touching, at rest; the first is pushed.
    /// let mut p = Particles::<Dim2>::new();
    /// for k in 0..20 {
    ///     p.push(Vec2::new(k as f64, 0.0), Vec2::zeros(), 0.5, 1.0)?;
    /// }
    /// let law = Contact::new(Hookean::new(1e4)?, Viscous::new(1.0)?, Frictionless);
    /// let mut sim = Simulation::new(p, law, Domain::open(), Config::new(1e-3))?;
    /// sim.set_active_region(ActiveRegion::new(1e-3)?, &[0])?;
    /// assert_eq!(sim.moving_count(), 1);
    /// sim.particles_mut().velocities_mut()[0] = Vec2::new(0.1, 0.0);
    /// // The signal speed is d sqrt(K/m) = 100: five grains in 0.05.
    /// sim.run(50, |_| std::ops::ControlFlow::Continue(()))?;
    /// // The push has travelled some grains down the row, not all of it.
    /// assert!(sim.moving_count() > 1 && sim.moving_count() < 20);
    /// # Ok::<(), dem_core::DemError>(())
    /// ```
    pub fn set_active_region(
        &mut self,
        region: ActiveRegion,
        moving: &[u32],
    ) -> Result<(), DemError> {
        ActiveRegion::new(region.force_tolerance)?;
        if self.active.is_some() {
            return Err(crate::error::invalid(
                "active region",
                "on",
                "off before it is switched on",
            ));
        }
        let p = &mut self.particles;
        let n = p.len();
        let mut mobility = vec![FROZEN; n];
        for &id in moving {
            let i = p
                .index_of(id)
                .ok_or_else(|| crate::error::invalid("moving body id", id, "an existing id"))?;
            mobility[i] = ACTIVE;
        }
        p.mobility = mobility;
        p.disturbed = vec![0; n];
        p.rest_force = p.force.clone();
        self.movers = Movers::from_mobility(&p.mobility);
        self.active = Some(region);
        Ok(())
    }

    /// Switches the active region off: every body moves again. The frozen
    /// bodies' forces are partial until the next step's force pass.
    pub fn clear_active_region(&mut self) {
        let p = &mut self.particles;
        p.mobility = Vec::new();
        p.disturbed = Vec::new();
        p.rest_force = Vec::new();
        self.movers = Movers::default();
        self.active = None;
    }

    /// The active region's setting, if it is on.
    pub fn active_region(&self) -> Option<ActiveRegion> {
        self.active
    }

    /// How many bodies move: all of them with the region off.
    pub fn moving_count(&self) -> usize {
        if self.active.is_some() {
            self.movers.index.len()
        } else {
            self.particles.len()
        }
    }

    /// Whether body `index` (a local index) moves.
    pub fn is_moving(&self, index: usize) -> bool {
        self.particles
            .mobility
            .get(index)
            .is_none_or(|&m| m != FROZEN)
    }
}
