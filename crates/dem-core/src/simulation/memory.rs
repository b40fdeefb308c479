//! [`Simulation::memory`]: what the engine holds on the heap, by part.

use contact_laws::{ContactLaw, Space};

use super::Simulation;
use crate::memory::{Memory, bytes};

impl<S: Space, L: ContactLaw<S>> Simulation<S, L> {
    /// The heap bytes this simulation holds, by part (see [`Memory`]).
    pub fn memory(&self) -> Memory {
        let (list, history) = self.list.heap_bytes();
        Memory {
            bodies: self.particles.heap_bytes(),
            list,
            history,
            scratch: bytes(&self.reference)
                + bytes(&self.wall_reference)
                + bytes(&self.new_force)
                + bytes(&self.new_torque)
                + bytes(&self.wake)
                + self.movers.heap_bytes(),
        }
    }
}
