//! [`BySize`]: one law between grains, another for the contacts of a large
//! body (an intruder).
//!
//! Grain–grain and intruder–grain contacts need not share their parameters:
//! an intruder may be stiffer, smoother or more dissipative than the grains.
//! `BySize` holds two laws of the same type and picks one per contact from
//! the radii the engine passes in [`ContactInput::radii`]; the branch is on
//! data that never changes for a given pair, so it predicts perfectly and the
//! hot loop stays monomorphized. Because both laws share one type, they share
//! the history type too, and a contact never changes law while it lasts.

use crate::error::{ParameterError, positive};
use crate::law::{ContactForce, ContactInput, ContactLaw};
use crate::space::Space;

/// `large` for every contact of a body of radius `> radius_above` (including
/// its wall contacts), `grains` for all others.
///
/// ```
/// use contact_laws::{BySize, ContactInput, ContactLaw, Dim2, HookeanFrictionless, Hookean, Vec2, Viscous, Frictionless, Contact};
/// let soft = Contact::new(Hookean::new(785.0)?, Viscous::new(0.0)?, Frictionless);
/// let stiff = Contact::new(Hookean::new(7850.0)?, Viscous::new(0.0)?, Frictionless);
/// let law: BySize<HookeanFrictionless> = BySize::new(soft, stiff, 2.0)?;
/// let mut c = ContactInput::<Dim2> {
///     overlap: 0.01,
///     normal: Vec2::new(0.0, 1.0),
///     relative_velocity: Vec2::zeros(),
///     pair_diameter: 1.0,
///     effective_mass: 0.4,
///     radii: [0.5, 0.5],
///     dt: 1e-3,
/// };
/// assert!((law.force(&c, &mut ()).normal - 7.85).abs() < 1e-12);
/// c.radii = [0.5, 3.5]; // a grain against the intruder
/// assert!((law.force(&c, &mut ()).normal - 78.5).abs() < 1e-12);
/// # Ok::<(), contact_laws::ParameterError>(())
/// ```
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct BySize<L> {
    /// The law between small bodies (and between a small body and a wall).
    pub grains: L,
    /// The law for any contact of a body larger than `radius_above`.
    pub large: L,
    /// The radius that separates the two classes (> 0).
    pub radius_above: f64,
}

impl<L> BySize<L> {
    /// Checks `radius_above` is finite and > 0.
    pub fn new(grains: L, large: L, radius_above: f64) -> Result<Self, ParameterError> {
        Ok(Self {
            grains,
            large,
            radius_above: positive("radius_above", radius_above)?,
        })
    }

    /// The law for a contact between bodies of radii `[r_i, r_j]`
    /// (`r_j = ∞` for a wall).
    #[inline(always)]
    pub fn law_for(&self, radii: [f64; 2]) -> &L {
        let large =
            radii[0] > self.radius_above || (radii[1] > self.radius_above && radii[1].is_finite());
        if large { &self.large } else { &self.grains }
    }
}

impl<S: Space, L: ContactLaw<S>> ContactLaw<S> for BySize<L> {
    type History = L::History;
    const TANGENTIAL: bool = L::TANGENTIAL;

    #[inline(always)]
    fn force(&self, contact: &ContactInput<S>, history: &mut Self::History) -> ContactForce<S> {
        self.law_for(contact.radii).force(contact, history)
    }

    /// Without the radii the class is unknown: the grain law's energy.
    /// The engine calls [`ContactLaw::elastic_energy_between`] instead.
    fn elastic_energy(&self, overlap: f64, pair_diameter: f64, history: &Self::History) -> f64 {
        self.grains.elastic_energy(overlap, pair_diameter, history)
    }

    fn elastic_energy_between(
        &self,
        overlap: f64,
        radii: [f64; 2],
        history: &Self::History,
    ) -> f64 {
        self.law_for(radii)
            .elastic_energy_between(overlap, radii, history)
    }
}
