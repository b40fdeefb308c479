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
use rayon::prelude::*;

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

/// After the kick: woken bodies become active, marked frozen bodies wake
/// (their summed partial reactions in `new_force` and `new_torque` cleared,
/// so that their first full pass starts from zero), and every moving body's
/// disturbed flag is set from its new force. Returns how many bodies move
/// (woken or active).
#[allow(clippy::too_many_arguments)]
pub(crate) fn update<S: Space>(
    mobility: &mut [u8],
    disturbed: &mut [u8],
    wake: &mut [u32],
    new_force: &mut [S::Vector],
    new_torque: &mut [S::Angular],
    force: &[S::Vector],
    rest_force: &[S::Vector],
    tolerance: f64,
    pool: &rayon::ThreadPool,
) -> usize {
    let tol_sq = tolerance * tolerance;
    pool.install(|| {
        let moving = mobility
            .par_chunks_mut(CHUNK)
            .zip(disturbed.par_chunks_mut(CHUNK))
            .zip(wake.par_chunks_mut(CHUNK))
            .zip(new_force.par_chunks_mut(CHUNK))
            .enumerate()
            .map(|(c, (((m, dist), w), nf))| {
                let base = c * CHUNK;
                let mut moving = 0;
                for li in 0..m.len() {
                    let i = base + li;
                    let marked = w[li] > 0;
                    if marked {
                        w[li] = 0;
                    }
                    m[li] = match m[li] {
                        FROZEN if marked => {
                            nf[li] = S::zero();
                            WOKEN
                        }
                        FROZEN => FROZEN,
                        _ => ACTIVE,
                    };
                    // A body woken just now has only a partial force: it is
                    // judged after its first full pass.
                    dist[li] = u8::from(
                        m[li] == ACTIVE && S::norm_squared(&(force[i] - rest_force[i])) > tol_sq,
                    );
                    moving += usize::from(m[li] != FROZEN);
                }
                moving
            })
            .sum::<usize>();
        // After the pass, `WOKEN` marks exactly the bodies woken just now.
        if !new_torque.is_empty() {
            new_torque
                .par_chunks_mut(CHUNK)
                .zip(mobility.par_chunks(CHUNK))
                .for_each(|(t, m)| {
                    for (t, &m) in t.iter_mut().zip(m) {
                        if m == WOKEN {
                            *t = S::zero_angular();
                        }
                    }
                });
        }
        moving
    })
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
        self.moving = moving.len();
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
        self.active = None;
    }

    /// The active region's setting, if it is on.
    pub fn active_region(&self) -> Option<ActiveRegion> {
        self.active
    }

    /// How many bodies move: all of them with the region off.
    pub fn moving_count(&self) -> usize {
        if self.active.is_some() {
            self.moving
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
