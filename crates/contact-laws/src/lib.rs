//! Contact force laws for discrete-element (DEM) simulations of granular
//! media, in 2D (disks) and 3D (spheres).
//!
//! The central piece is the [`ContactLaw`] trait: a plugin point that a user
//! crate can implement without touching this one, while the engine's hot loop
//! stays monomorphized over the law. Ready-made laws are composed as
//! *normal law × normal damping × tangential law* with [`Contact`], with
//! optional rolling resistance ([`WithRolling`]) and one law per pair of
//! body kinds ([`PairTable`]):
//!
//! | part | choices |
//! |---|---|
//! | elastic normal ([`NormalLaw`]) | [`Hookean`] (α = 1), [`Hertzian`] (α = 3/2), [`PowerLaw`] (any α) |
//! | normal damping ([`NormalDamping`]) | [`Undamped`], [`Viscous`] (`−γ_n m_eff v_n`, or from a restitution), [`HertzViscous`] (LAMMPS `gran/hertz/history`), [`RestitutionDashpot`] (Tsuji form, speed-independent `e`) |
//! | tangential ([`TangentialLaw`]) | [`Frictionless`] (no history, no spin), [`CundallStrack`] (`k_t = κ k_n`), [`Mindlin`] (`k_t = 8 G* a`) |
//! | rolling | [`WithRolling`] + [`RollingResistance`] (LAMMPS `rolling sds`), off by default |
//! | per kind pair | [`PairTable`] over [`Kind`]s (grain, intruder, …) |
//!
//! [`LawSpec`] is a law as data (a scene file's `[bed.law]`), dispatched to
//! the concrete type; [`lammps`] maps each law to the LAMMPS command that
//! gives the same forces.
//!
//! [`ContactLaw::force_lanes`] evaluates [`LANES`] contacts at once from
//! structure-of-arrays inputs ([`ContactLanes`]); the built-in parts give
//! SIMD lane forms with the same bits as their scalar forms, and a law that
//! gives only `force` gets a default that loops it ([`lanes`]).
//!
//! Force forms (DESIGN.md §3): with pair diameter `d = 2 d_i d_j/(d_i+d_j)`,
//! $f_n = K d (\delta/d)^\alpha$ in 2D and $f_n = E^* d^2 (\delta/d)^\alpha$ in 3D.
//!
//! ```
//! use contact_laws::*;
//! // The paper's 2D scene: K = 785, frictionless Hookean grains, e_n = 0.5
//! // for two grains of diameter 1 and areal density 1.
//! let hooke = Hookean::new(785.0)?;
//! let m = Dim2::ball_measure(1.0); // grain mass with σ_g = 1
//! let damping = Viscous::from_restitution_hookean::<Dim2>(&hooke, 0.5, 1.0, 0.5 * m)?;
//! let law = Contact::new(hooke, damping, Frictionless);
//! let f = pair_forces::<Dim2, _>(&law, &PairState {
//!     separation: Vec2::new(0.99, 0.0),
//!     radii: [0.5, 0.5],
//!     velocities: [Vec2::zeros(); 2],
//!     angular_velocities: [0.0; 2],
//!     effective_mass: 0.5 * m,
//!     kinds: [Kind::GRAIN; 2],
//! }, 1e-3, &mut ()).unwrap();
//! assert!((f.force.x - 7.85).abs() < 1e-9);
//! # Ok::<(), contact_laws::ParameterError>(())
//! ```

pub mod composite;
pub mod damping;
pub mod error;
pub mod history;
pub mod kind;
pub mod lammps;
pub mod lanes;
pub mod law;
pub mod normal;
pub mod pair;
pub mod rolling;
pub mod space;
pub mod spec;
pub mod table;
pub mod tangential;

pub use composite::Contact;
pub use damping::{
    CollisionOutcome, DampingInput, HertzViscous, NormalDamping, RestitutionDashpot, Undamped,
    Viscous, binary_collision, collision_restitution,
};
pub use error::ParameterError;
pub use history::HistoryValues;
pub use kind::Kind;
pub use lanes::{ContactLanes, ForceLanes, LANES};
pub use law::{ContactForce, ContactInput, ContactLaw};
pub use normal::{Hertzian, Hookean, NormalLaw, PowerLaw};
pub use pair::{
    PairContact, PairForces, PairState, WallForces, WallState, effective_mass, pair_contact,
    pair_diameter, pair_forces, wall_forces,
};
pub use rolling::{RollingHistory, RollingResistance, WithRolling};
pub use space::{Angular, Dim2, Dim3, Linear, Space, Vec2, Vec3, Vector};
pub use spec::{DampingForm, LawSpec, LawVisitor, NormalKind, TangentialForm};
pub use table::PairTable;
pub use tangential::{
    Convention, CundallStrack, Frictionless, Mindlin, TangentialInput, TangentialLanes,
    TangentialLaw, TangentialSpring,
};

/// Frictionless Hookean grains with viscous normal damping (the paper's 2D law).
pub type HookeanFrictionless = Contact<Hookean, Viscous, Frictionless>;
/// Frictional Hookean grains (Cundall–Strack), viscous normal damping.
pub type HookeanFrictional = Contact<Hookean, Viscous, CundallStrack>;
/// Frictional Hertzian grains (the paper's 3D law).
pub type HertzianFrictional = Contact<Hertzian, Viscous, CundallStrack>;
/// Hertz–Mindlin with the restitution dashpot: the 3D law of LAMMPS
/// `pair granular … damping tsuji tangential mindlin`, LIGGGHTS and EDEM.
pub type HertzMindlin = Contact<Hertzian, RestitutionDashpot, Mindlin>;
