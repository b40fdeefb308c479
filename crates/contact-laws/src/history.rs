//! A contact history as plain numbers, so that a settled packing can be
//! stored with its tangential (and rolling) springs and restarted as it was.
//!
//! Why it matters: a frictional packing is held up partly by its tangential
//! springs. Started again with them at zero, it is no longer in force
//! balance — a 3D μ = 0.5 packing at Z ≈ 5.4 has fewer contacts than the
//! six a frictionless one needs — and it slides until they reload (a
//! 1,000-sphere bed restarted without its springs moved at up to
//! 0.4 sqrt(g d) and had a force residual of 0.78 of its weight).

use crate::rolling::RollingHistory;
use crate::space::Space;
use crate::tangential::TangentialSpring;

/// A history type written as `LEN` numbers.
///
/// ```
/// use contact_laws::{Dim3, HistoryValues, TangentialSpring};
/// use nalgebra::Vector3;
/// let h = TangentialSpring::<Dim3> { displacement: Vector3::new(1e-3, -2e-3, 0.0) };
/// let mut v = Vec::new();
/// h.to_values(&mut v);
/// assert_eq!(v.len(), <TangentialSpring<Dim3> as HistoryValues>::LEN);
/// assert_eq!(TangentialSpring::<Dim3>::from_values(&v), h);
/// ```
pub trait HistoryValues: Sized {
    /// How many numbers one history takes (0: nothing to store).
    const LEN: usize;
    /// Appends the `LEN` numbers to `out`.
    fn to_values(&self, out: &mut Vec<f64>);
    /// The history from `LEN` numbers (`values.len() == LEN`).
    fn from_values(values: &[f64]) -> Self;
    /// The same contact's history seen from the other body (the pair
    /// stored under the other owner: normal, relative velocity and
    /// relative spin reversed).
    fn reversed(&self) -> Self;
}

impl HistoryValues for () {
    const LEN: usize = 0;
    fn to_values(&self, _: &mut Vec<f64>) {}
    fn from_values(_: &[f64]) -> Self {}
    fn reversed(&self) -> Self {}
}

impl<S: Space> HistoryValues for TangentialSpring<S> {
    const LEN: usize = S::DIM;
    fn to_values(&self, out: &mut Vec<f64>) {
        out.extend((0..S::DIM).map(|k| S::component(&self.displacement, k)));
    }
    fn from_values(values: &[f64]) -> Self {
        Self {
            displacement: S::from_fn(|k| values[k]),
        }
    }
    /// `ξ` is the displacement of one body relative to the other: it
    /// changes sign.
    fn reversed(&self) -> Self {
        Self {
            displacement: -self.displacement,
        }
    }
}

impl<H: HistoryValues, S: Space> HistoryValues for RollingHistory<H, S> {
    const LEN: usize = H::LEN + S::DIM;
    fn to_values(&self, out: &mut Vec<f64>) {
        self.inner.to_values(out);
        out.extend((0..S::DIM).map(|k| S::component(&self.rolling, k)));
    }
    fn from_values(values: &[f64]) -> Self {
        Self {
            inner: H::from_values(&values[..H::LEN]),
            rolling: S::from_fn(|k| values[H::LEN + k]),
        }
    }
    /// `ψ` grows by `((ω_i − ω_j) × n) r dt`: both factors change sign
    /// with the pair's order, so `ψ` does not.
    fn reversed(&self) -> Self {
        Self {
            inner: self.inner.reversed(),
            rolling: self.rolling,
        }
    }
}
