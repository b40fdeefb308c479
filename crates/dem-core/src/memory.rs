//! [`Memory`]: heap bytes by part, and how a vector's are counted (the
//! storage modules below the simulation count their own).

/// Heap bytes a [`crate::Simulation`] holds, by part, counted from its arrays'
/// capacities (what is allocated, which may exceed what is in use).
///
/// This is the engine's own account. A process's resident peak is larger:
/// it also holds the binary, the thread stacks, whatever the caller keeps
/// (a loaded bed, a record), the old and the new neighbour list during a
/// rebuild, and freed blocks the allocator has not returned to the system.
///
/// ```
/// use contact_laws::{Contact, Dim3, Frictionless, Hookean, Undamped, Vec3};
/// use dem_core::{Config, Domain, Particles, Simulation};
/// let mut p = Particles::<Dim3>::new();
/// for i in 0..10 {
///     p.push(Vec3::new(0.9 * i as f64, 0.0, 0.0), Vec3::zeros(), 0.5, 1.0)?;
/// }
/// let law = Contact::new(Hookean::new(1.0e3)?, Undamped, Frictionless);
/// let sim = Simulation::new(p, law, Domain::open(), Config::new(1e-3))?;
/// let m = sim.memory();
/// // Ten bodies hold at least their positions, velocities and forces.
/// assert!(m.bodies >= 10 * 3 * 3 * 8);
/// // Neighbours in a row: the list holds at least their nine pairs.
/// assert!(m.list >= 9 * 4);
/// // A frictionless law stores no springs.
/// assert_eq!(m.history, 0);
/// assert_eq!(m.total(), m.bodies + m.list + m.history + m.scratch);
/// # Ok::<(), dem_core::DemError>(())
/// ```
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct Memory {
    /// The bodies' arrays ([`crate::Particles`]: state, properties, ids).
    pub bodies: usize,
    /// The neighbour list: offsets, partners, slab bounds, wall lists (and
    /// the last list's arrays, kept for the next rebuild to write over,
    /// when the active region keeps rows).
    pub list: usize,
    /// The contact springs of listed pairs and wall contacts (and the last
    /// list's, likewise).
    pub history: usize,
    /// Per-step work arrays: reference positions for the skin check, the
    /// new forces and torques of the predicted-velocity kick, wake marks.
    pub scratch: usize,
}

impl Memory {
    /// All parts together.
    pub fn total(&self) -> usize {
        self.bodies + self.list + self.history + self.scratch
    }

    /// All parts together per body (0 for no bodies).
    pub fn per_body(&self, bodies: usize) -> f64 {
        if bodies == 0 {
            0.0
        } else {
            self.total() as f64 / bodies as f64
        }
    }
}

/// Bytes allocated by a vector.
pub(crate) fn bytes<T>(v: &Vec<T>) -> usize {
    v.capacity() * core::mem::size_of::<T>()
}
