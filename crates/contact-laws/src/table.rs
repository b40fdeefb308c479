//! [`PairTable`]: one law per pair of body kinds.
//!
//! The table holds `N × N` laws of one type (so they share the history
//! type, and a contact never changes law while it lasts). The lookup is two
//! small indices into a table that stays in L1; the engine reads kinds only
//! for laws whose [`crate::ContactLaw::KINDS`] is above 1.

use crate::kind::Kind;
use crate::lanes::{ContactLanes, ForceLanes, LANES};
use crate::law::{ContactForce, ContactInput, ContactLaw};
use crate::space::Space;

/// A law for each unordered pair of kinds `0..N` (wall contacts use the
/// wall's kind, [`Kind::GRAIN`] by default).
///
/// ```
/// use contact_laws::*;
/// let soft = Contact::new(Hookean::new(785.0)?, Viscous::new(0.0)?, Frictionless);
/// let stiff = Contact::new(Hookean::new(7850.0)?, Viscous::new(0.0)?, Frictionless);
/// // Grains are soft; every contact of the intruder is stiff.
/// let law: PairTable<_, 2> = PairTable::uniform(soft)
///     .with(Kind::GRAIN, Kind::INTRUDER, stiff)?
///     .with(Kind::INTRUDER, Kind::INTRUDER, stiff)?;
/// let mut c = ContactInput::<Dim2>::at_rest(0.01, Vec2::new(0.0, 1.0), [0.5, 0.5], 0.4);
/// assert!((law.force(&c, &mut ()).normal - 7.85).abs() < 1e-12);
/// // The same radii, but one body is the intruder: the kind decides.
/// c.kinds = [Kind::GRAIN, Kind::INTRUDER];
/// assert!((law.force(&c, &mut ()).normal - 78.5).abs() < 1e-12);
/// # Ok::<(), contact_laws::ParameterError>(())
/// ```
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct PairTable<L, const N: usize> {
    /// `laws[a][b] = laws[b][a]`: the law between kinds `a` and `b`.
    laws: [[L; N]; N],
}

impl<L: Copy, const N: usize> PairTable<L, N> {
    /// Every pair of kinds under `law`.
    pub fn uniform(law: L) -> Self {
        Self {
            laws: [[law; N]; N],
        }
    }

    /// Sets the law between kinds `a` and `b` (both orders); a kind `>= N`
    /// is refused.
    pub fn with(mut self, a: Kind, b: Kind, law: L) -> Result<Self, crate::ParameterError> {
        for k in [a, b] {
            if k.index() >= N {
                return Err(crate::ParameterError {
                    field: "kind",
                    value: k.0 as f64,
                    allowed: "below the table's number of kinds",
                });
            }
        }
        self.laws[a.index()][b.index()] = law;
        self.laws[b.index()][a.index()] = law;
        Ok(self)
    }

    /// The law between kinds `a` and `b`.
    #[inline(always)]
    pub fn law(&self, a: Kind, b: Kind) -> &L {
        &self.laws[a.index()][b.index()]
    }
}

impl<S: Space, L: ContactLaw<S> + Copy, const N: usize> ContactLaw<S> for PairTable<L, N> {
    type History = L::History;
    const TANGENTIAL: bool = L::TANGENTIAL;
    const TORQUE: bool = L::TORQUE;
    const KINDS: usize = N;

    #[inline(always)]
    fn force(&self, contact: &ContactInput<S>, history: &mut Self::History) -> ContactForce<S> {
        let [a, b] = contact.kinds;
        self.law(a, b).force(contact, history)
    }

    const BATCHED: bool = L::BATCHED;

    /// The entry's lane form when every live lane has the first lane's
    /// kinds (one owner's row in the engine, nearly always), else lane by
    /// lane.
    #[inline(always)]
    fn force_lanes(
        &self,
        c: &ContactLanes<S>,
        history: &mut [Self::History; LANES],
    ) -> ForceLanes<S> {
        let (a, b) = (c.kinds[0][0], c.kinds[1][0]);
        if (1..c.len()).all(|l| c.kinds[0][l] == a && c.kinds[1][l] == b) {
            self.law(a, b).force_lanes(c, history)
        } else {
            crate::lanes::force_each_lane(self, c, history)
        }
    }

    #[inline(always)]
    fn spin_lever(&self, radius: f64, overlap: f64, kinds: [Kind; 2]) -> f64 {
        self.law(kinds[0], kinds[1])
            .spin_lever(radius, overlap, kinds)
    }

    /// Without the kinds the law is unknown: the grain law's energy. The
    /// engine calls [`ContactLaw::elastic_energy_between`] instead.
    fn elastic_energy(&self, overlap: f64, pair_diameter: f64, history: &Self::History) -> f64 {
        self.law(Kind::GRAIN, Kind::GRAIN)
            .elastic_energy(overlap, pair_diameter, history)
    }

    fn elastic_energy_between(
        &self,
        overlap: f64,
        radii: [f64; 2],
        kinds: [Kind; 2],
        history: &Self::History,
    ) -> f64 {
        self.law(kinds[0], kinds[1])
            .elastic_energy_between(overlap, radii, kinds, history)
    }
}
