//! The space a simulation lives in: 2D (disks) or 3D (spheres).
//!
//! Every algorithm in this workspace is written once, generic over [`Space`],
//! and monomorphized for [`Dim2`] and [`Dim3`]. The vertical axis is the last
//! one: `y` in 2D, `z` in 3D.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// Arithmetic every vector-like quantity (positions, forces, angular
/// velocities) must offer.
pub trait Linear:
    Copy
    + Debug
    + PartialEq
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign<f64>
{
}

impl<T> Linear for T where
    T: Copy
        + Debug
        + PartialEq
        + Send
        + Sync
        + 'static
        + Add<Output = T>
        + Sub<Output = T>
        + Neg<Output = T>
        + Mul<f64, Output = T>
        + AddAssign
        + SubAssign
        + MulAssign<f64>
{
}

/// A spatial dimension: the vector type, the angular type (a scalar in 2D, a
/// vector in 3D) and the few geometric operations the physics needs.
pub trait Space: Copy + Debug + Default + PartialEq + Send + Sync + 'static {
    /// Number of spatial dimensions (2 or 3).
    const DIM: usize;
    /// Moment of inertia of a uniform ball about its centre, as a fraction of
    /// `m r²`: 1/2 for a disk, 2/5 for a sphere.
    const INERTIA_FACTOR: f64;
    /// Position, velocity and force vectors.
    type Vector: Linear;
    /// Angular velocity and torque: `f64` in 2D (about the out-of-plane axis),
    /// a 3-vector in 3D.
    type Angular: Linear;

    /// The zero vector.
    fn zero() -> Self::Vector;
    /// The zero angular quantity.
    fn zero_angular() -> Self::Angular;
    /// Builds a vector from its components, `f(0)`, `f(1)`, ….
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self::Vector;
    /// Component `k` of `v`.
    fn component(v: &Self::Vector, k: usize) -> f64;
    /// Sets component `k` of `v`.
    fn set_component(v: &mut Self::Vector, k: usize, value: f64);
    /// Scalar product `a · b`.
    fn dot(a: &Self::Vector, b: &Self::Vector) -> f64;
    /// Squared Euclidean norm `|v|²`.
    #[inline(always)]
    fn norm_squared(v: &Self::Vector) -> f64 {
        Self::dot(v, v)
    }
    /// Number of components of an angular quantity: 1 in 2D, 3 in 3D.
    const ANGULAR_DIM: usize;
    /// Component `k` of an angular quantity (2D: `k = 0` is ω_z).
    fn angular_component(w: &Self::Angular, k: usize) -> f64;
    /// Builds an angular quantity from its components.
    fn angular_from_fn(f: impl FnMut(usize) -> f64) -> Self::Angular;
    /// `ω · ω` for an angular quantity (for rotational kinetic energy).
    fn angular_norm_squared(w: &Self::Angular) -> f64;
    /// Velocity of a point at offset `r` on a body spinning at `ω`: `ω × r`.
    fn spin_velocity(w: &Self::Angular, r: &Self::Vector) -> Self::Vector;
    /// Moment of force `f` applied at offset `r`: `r × f`.
    fn moment(r: &Self::Vector, f: &Self::Vector) -> Self::Angular;
    /// Whether every component of `v` is finite.
    fn is_finite(v: &Self::Vector) -> bool;
    /// Whether every component of `w` is finite.
    fn angular_is_finite(w: &Self::Angular) -> bool;
    /// Area (2D) or volume (3D) of a ball of diameter `d`:
    /// `π d²/4` or `π d³/6`.
    fn ball_measure(diameter: f64) -> f64;
}

/// Two dimensions: disks in the `x`–`y` plane, gravity along `−y`.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Dim2;

/// Three dimensions: spheres, gravity along `−z`.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Dim3;

/// A 2D vector.
pub type Vec2 = nalgebra::Vector2<f64>;
/// A 3D vector.
pub type Vec3 = nalgebra::Vector3<f64>;
/// The vector type of space `S`.
pub type Vector<S> = <S as Space>::Vector;
/// The angular type of space `S`.
pub type Angular<S> = <S as Space>::Angular;

impl Space for Dim2 {
    const DIM: usize = 2;
    const INERTIA_FACTOR: f64 = 0.5;
    type Vector = Vec2;
    type Angular = f64;

    #[inline(always)]
    fn zero() -> Vec2 {
        Vec2::zeros()
    }
    #[inline(always)]
    fn zero_angular() -> f64 {
        0.0
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Vec2 {
        Vec2::new(f(0), f(1))
    }
    #[inline(always)]
    fn component(v: &Vec2, k: usize) -> f64 {
        v[k]
    }
    #[inline(always)]
    fn set_component(v: &mut Vec2, k: usize, value: f64) {
        v[k] = value;
    }
    #[inline(always)]
    fn dot(a: &Vec2, b: &Vec2) -> f64 {
        a.x * b.x + a.y * b.y
    }
    const ANGULAR_DIM: usize = 1;
    #[inline(always)]
    fn angular_component(w: &f64, _k: usize) -> f64 {
        *w
    }
    #[inline(always)]
    fn angular_from_fn(mut f: impl FnMut(usize) -> f64) -> f64 {
        f(0)
    }
    #[inline(always)]
    fn angular_norm_squared(w: &f64) -> f64 {
        w * w
    }
    #[inline(always)]
    fn spin_velocity(w: &f64, r: &Vec2) -> Vec2 {
        Vec2::new(-w * r.y, w * r.x)
    }
    #[inline(always)]
    fn moment(r: &Vec2, f: &Vec2) -> f64 {
        r.x * f.y - r.y * f.x
    }
    #[inline(always)]
    fn is_finite(v: &Vec2) -> bool {
        v.x.is_finite() && v.y.is_finite()
    }
    #[inline(always)]
    fn angular_is_finite(w: &f64) -> bool {
        w.is_finite()
    }
    #[inline(always)]
    fn ball_measure(diameter: f64) -> f64 {
        core::f64::consts::PI * diameter * diameter / 4.0
    }
}

impl Space for Dim3 {
    const DIM: usize = 3;
    const INERTIA_FACTOR: f64 = 0.4;
    type Vector = Vec3;
    type Angular = Vec3;

    #[inline(always)]
    fn zero() -> Vec3 {
        Vec3::zeros()
    }
    #[inline(always)]
    fn zero_angular() -> Vec3 {
        Vec3::zeros()
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Vec3 {
        let x = f(0);
        let y = f(1);
        Vec3::new(x, y, f(2))
    }
    #[inline(always)]
    fn component(v: &Vec3, k: usize) -> f64 {
        v[k]
    }
    #[inline(always)]
    fn set_component(v: &mut Vec3, k: usize, value: f64) {
        v[k] = value;
    }
    #[inline(always)]
    fn dot(a: &Vec3, b: &Vec3) -> f64 {
        a.x * b.x + a.y * b.y + a.z * b.z
    }
    const ANGULAR_DIM: usize = 3;
    #[inline(always)]
    fn angular_component(w: &Vec3, k: usize) -> f64 {
        w[k]
    }
    #[inline(always)]
    fn angular_from_fn(f: impl FnMut(usize) -> f64) -> Vec3 {
        Self::from_fn(f)
    }
    #[inline(always)]
    fn angular_norm_squared(w: &Vec3) -> f64 {
        Self::dot(w, w)
    }
    #[inline(always)]
    fn spin_velocity(w: &Vec3, r: &Vec3) -> Vec3 {
        Vec3::new(
            w.y * r.z - w.z * r.y,
            w.z * r.x - w.x * r.z,
            w.x * r.y - w.y * r.x,
        )
    }
    #[inline(always)]
    fn moment(r: &Vec3, f: &Vec3) -> Vec3 {
        Self::spin_velocity(r, f)
    }
    #[inline(always)]
    fn is_finite(v: &Vec3) -> bool {
        v.x.is_finite() && v.y.is_finite() && v.z.is_finite()
    }
    #[inline(always)]
    fn angular_is_finite(w: &Vec3) -> bool {
        Self::is_finite(w)
    }
    #[inline(always)]
    fn ball_measure(diameter: f64) -> f64 {
        core::f64::consts::PI * diameter * diameter * diameter / 6.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cross_products_match_nalgebra() {
        let a = Vec3::new(0.3, -1.2, 2.0);
        let b = Vec3::new(-0.7, 0.4, 1.1);
        assert_eq!(Dim3::moment(&a, &b), a.cross(&b));
        // 2D: ω ẑ × r, and r × f as the z component of the 3D cross product.
        let r = Vec2::new(0.3, -1.2);
        let f = Vec2::new(-0.7, 0.4);
        let m3 = Vec3::new(r.x, r.y, 0.0).cross(&Vec3::new(f.x, f.y, 0.0));
        assert_eq!(Dim2::moment(&r, &f), m3.z);
        let v3 = Vec3::new(0.0, 0.0, 2.5).cross(&Vec3::new(r.x, r.y, 0.0));
        assert_eq!(Dim2::spin_velocity(&2.5, &r), Vec2::new(v3.x, v3.y));
    }
}
