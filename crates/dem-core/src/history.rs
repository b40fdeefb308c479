//! Contact history saved by particle id, and a simulation started from it:
//! how a settled frictional packing is stored and restarted with its
//! tangential (and rolling) springs instead of with them at zero (see
//! [`contact_laws::history`] for why that matters).
//!
//! ```
//! use dem_core::{Config, ContactLaw, Dim2, Domain, Particles, Simulation, Vec2};
//! use dem_core::contact_laws::{Contact, CundallStrack, Hookean, Viscous};
//! let law = Contact::new(Hookean::new(1e3)?, Viscous::new(0.0)?, CundallStrack::new(0.5)?);
//! let mut p = Particles::<Dim2>::new();
//! p.push(Vec2::new(0.0, 0.0), Vec2::new(0.0, 0.1), 0.5, 1.0)?;
//! p.push(Vec2::new(0.99, 0.0), Vec2::zeros(), 0.5, 1.0)?;
//! let mut sim = Simulation::new(p, law, Domain::open(), Config::new(1e-3))?;
//! sim.run(10, |_| std::ops::ControlFlow::Continue(()))?;
//! let saved = sim.saved_history();
//! assert_eq!(saved.pairs, vec![[0, 1]]); // one sheared contact, owner first
//! let again = Simulation::with_history(
//!     sim.particles().clone(), law, Domain::open(), Config::new(1e-3), &saved)?;
//! assert_eq!(again.saved_history().pairs, saved.pairs);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use contact_laws::{ContactLaw, HistoryValues, Space};

use crate::domain::Domain;
use crate::error::{DemError, invalid};
use crate::particles::Particles;
use crate::simulation::{Config, Simulation};

/// The non-default contact histories of a simulation, by particle id.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SavedHistory {
    /// Numbers per contact ([`HistoryValues::LEN`] of the law's history).
    pub len: usize,
    /// Pair contacts: (owner id, partner id), the order the history is
    /// oriented in.
    pub pairs: Vec<[u32; 2]>,
    /// Wall contacts: (particle id, wall index in [`Domain::walls`]).
    pub walls: Vec<[u32; 2]>,
    /// `len` numbers per pair, then `len` per wall contact.
    pub values: Vec<f64>,
}

impl SavedHistory {
    /// Whether nothing is saved.
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty() && self.walls.is_empty()
    }

    /// The numbers of pair `k`.
    pub fn pair_values(&self, k: usize) -> &[f64] {
        &self.values[k * self.len..(k + 1) * self.len]
    }

    /// The numbers of wall contact `k`.
    pub fn wall_values(&self, k: usize) -> &[f64] {
        let o = self.pairs.len() * self.len;
        &self.values[o + k * self.len..o + (k + 1) * self.len]
    }
}

impl<S: Space, L: ContactLaw<S>> Simulation<S, L> {
    /// Every contact history that is not the default (contacts that carry
    /// a spring), by particle id.
    pub fn saved_history(&self) -> SavedHistory {
        let (p, l) = (self.particles(), self.list());
        let default = L::History::default();
        let mut out = SavedHistory {
            len: L::History::LEN,
            ..Default::default()
        };
        if L::History::LEN == 0 {
            return out;
        }
        let mut wall_values = Vec::new();
        for i in 0..p.len() {
            for k in l.offsets[i] as usize..l.offsets[i + 1] as usize {
                if l.history[k] != default {
                    out.pairs
                        .push([p.ids()[i], p.ids()[l.partners[k] as usize]]);
                    l.history[k].to_values(&mut out.values);
                }
            }
            for k in l.wall_offsets[i] as usize..l.wall_offsets[i + 1] as usize {
                if l.wall_history[k] != default {
                    out.walls.push([p.ids()[i], l.wall_ids[k]]);
                    l.wall_history[k].to_values(&mut wall_values);
                }
            }
        }
        out.values.extend(wall_values);
        out
    }

    /// [`Simulation::new`] with the contact history `history` installed
    /// before the initial forces are evaluated: the restart of a run whose
    /// [`Simulation::saved_history`] this is. A pair saved under the other
    /// body is installed [`HistoryValues::reversed`]. Errors name a record
    /// whose ids are unknown or whose bodies are not neighbours here.
    pub fn with_history(
        particles: Particles<S>,
        law: L,
        domain: Domain<S>,
        config: Config<S>,
        history: &SavedHistory,
    ) -> Result<Self, DemError> {
        Self::build(particles, law, domain, config, |sim| sim.install(history))
    }

    fn install(&mut self, h: &SavedHistory) -> Result<(), DemError> {
        if h.is_empty() {
            return Ok(());
        }
        if h.len != L::History::LEN {
            return Err(invalid(
                "history.len",
                h.len,
                "the law's history size (HistoryValues::LEN)",
            ));
        }
        if h.values.len() != (h.pairs.len() + h.walls.len()) * h.len {
            return Err(invalid(
                "history.values",
                h.values.len(),
                "len × (pairs + walls) numbers",
            ));
        }
        let (p, l) = self.particles_and_list();
        let index = |id: u32| {
            p.index_of(id)
                .ok_or_else(|| invalid("history id", id, "a particle id of this simulation"))
        };
        for (r, &[a, b]) in h.pairs.iter().enumerate() {
            let (ia, ib) = (index(a)?, index(b)?);
            let values = L::History::from_values(h.pair_values(r));
            let find = |o: usize, t: usize| {
                (l.offsets[o] as usize..l.offsets[o + 1] as usize)
                    .find(|&k| l.partners[k] as usize == t)
            };
            if let Some(k) = find(ia, ib) {
                l.history[k] = values;
            } else if let Some(k) = find(ib, ia) {
                l.history[k] = values.reversed();
            } else {
                return Err(invalid(
                    "history pair",
                    format!("({a}, {b})"),
                    "two particles within the neighbour list's reach",
                ));
            }
        }
        for (r, &[a, w]) in h.walls.iter().enumerate() {
            let ia = index(a)?;
            let k = (l.wall_offsets[ia] as usize..l.wall_offsets[ia + 1] as usize)
                .find(|&k| l.wall_ids[k] == w)
                .ok_or_else(|| {
                    invalid(
                        "history wall contact",
                        format!("({a}, wall {w})"),
                        "a particle within reach of that wall",
                    )
                })?;
            l.wall_history[k] = L::History::from_values(h.wall_values(r));
        }
        Ok(())
    }
}
