//! Generic entry points that run on the two concrete spaces.
//!
//! Optimised builds do not share generic instances between crates: a crate
//! that calls a generic entry point such as `run_impact::<Dim2>` compiles
//! the whole engine again, once per law type. An entry point that moves its
//! arguments to [`Dim2`](crate::Dim2) or [`Dim3`](crate::Dim3) with
//! [`cast`] and calls a non-generic function keeps those instances in the
//! crate that defines it, compiled once.

use std::any::Any;

/// `value` as a `U` when `T` and `U` are the same type, else `value` back.
///
/// ```
/// use dem_core::{Dim2, Dim3, Particles, concrete::cast};
/// let p = Particles::<Dim2>::default();
/// let p: Particles<Dim2> = cast(p).unwrap();
/// assert!(cast::<_, Particles<Dim3>>(p).is_err());
/// ```
pub fn cast<T: 'static, U: 'static>(value: T) -> Result<U, T> {
    let mut slot = Some(value);
    match (&mut slot as &mut dyn Any).downcast_mut::<Option<U>>() {
        Some(u) => Ok(u.take().expect("filled above")),
        None => Err(slot.expect("left as it was")),
    }
}
