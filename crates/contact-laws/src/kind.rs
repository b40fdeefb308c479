//! Body kinds (a [`crate::PairTable`] picks one law per pair of them).
//!
//! Every body (and every wall) carries a [`Kind`]: a grain, the intruder, or
//! any other class a scene defines. The kind is a fact stated when the body
//! is made, never a guess from its size, so an intruder no bigger than a
//! grain is still the intruder. Two things follow the kind:
//!
//! - the engine's neighbour search gives every body that is not a
//!   [`Kind::GRAIN`] its own reach (the cell grid is sized for grains);
//! - a [`crate::PairTable`] picks the law of each contact from the two
//!   kinds.

use serde::{Deserialize, Serialize};

/// The kind of a body or a wall.
#[derive(
    Copy, Clone, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize,
)]
pub struct Kind(pub u8);

impl Kind {
    /// A grain of the bed (the default: walls are grain-kind unless a scene
    /// says otherwise, so a wall contact takes the body's grain law).
    pub const GRAIN: Kind = Kind(0);
    /// The intruder.
    pub const INTRUDER: Kind = Kind(1);

    /// The kind as a table index.
    #[inline(always)]
    pub const fn index(self) -> usize {
        self.0 as usize
    }
}

impl core::fmt::Display for Kind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            Kind::GRAIN => write!(f, "grain"),
            Kind::INTRUDER => write!(f, "intruder"),
            Kind(k) => write!(f, "kind {k}"),
        }
    }
}
