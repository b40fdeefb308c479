//! The simulation domain: plane walls and periodic axes.

use contact_laws::{Kind, Space};

use crate::error::{DemError, invalid};

/// A fixed plane wall: the half-space `(x − point) · normal ≥ 0` is inside.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Wall<S: Space> {
    /// A point on the plane.
    pub point: S::Vector,
    /// Unit normal pointing into the domain.
    pub normal: S::Vector,
    /// The wall's kind, for laws that tell kinds apart ([`Kind::GRAIN`]
    /// unless set: a body's wall contact then takes its grain law).
    pub kind: Kind,
}

impl<S: Space> Wall<S> {
    /// A wall through `point` with inward normal `normal` (normalised here;
    /// must be finite and non-zero).
    pub fn new(point: S::Vector, normal: S::Vector) -> Result<Self, DemError> {
        let n2 = S::norm_squared(&normal);
        if !(n2.is_finite() && n2 > 0.0 && S::is_finite(&point)) {
            return Err(invalid(
                "wall",
                format!("{point:?}, {normal:?}"),
                "a finite point and a finite non-zero normal",
            ));
        }
        Ok(Self {
            point,
            normal: normal * (1.0 / n2.sqrt()),
            kind: Kind::GRAIN,
        })
    }

    /// The same wall, of kind `kind`.
    pub fn with_kind(self, kind: Kind) -> Self {
        Self { kind, ..self }
    }

    /// The wall `x_axis = value` with normal `+e_axis` (`upward = true`) or `−e_axis`.
    pub fn axis(axis: usize, value: f64, upward: bool) -> Result<Self, DemError> {
        if axis >= S::DIM {
            return Err(invalid("wall axis", axis, "< the number of dimensions"));
        }
        let point = S::from_fn(|k| if k == axis { value } else { 0.0 });
        let sign = if upward { 1.0 } else { -1.0 };
        Self::new(point, S::from_fn(|k| if k == axis { sign } else { 0.0 }))
    }

    /// Signed distance of `x` from the plane (positive inside).
    #[inline(always)]
    pub fn distance(&self, x: &S::Vector) -> f64 {
        S::dot(&(*x - self.point), &self.normal)
    }
}

/// Boundaries of a simulation: any number of plane walls plus periodic axes.
/// Non-periodic directions are unbounded unless a wall closes them.
#[derive(Clone, Debug, PartialEq)]
pub struct Domain<S: Space> {
    pub(crate) walls: Vec<Wall<S>>,
    /// `(lower, upper)` for each periodic axis.
    pub(crate) periodic: [Option<(f64, f64)>; 3],
}

impl<S: Space> Default for Domain<S> {
    fn default() -> Self {
        Self::open()
    }
}

impl<S: Space> Domain<S> {
    /// No walls, no periodic axes.
    pub fn open() -> Self {
        Self {
            walls: Vec::new(),
            periodic: [None; 3],
        }
    }

    /// A container: a bottom wall at `lower[last]` and, in each horizontal
    /// axis, side walls at `lower[k]`, `upper[k]` or (if `periodic_sides`)
    /// a periodic axis over `[lower[k], upper[k])`. The top is open.
    ///
    /// ```
    /// use dem_core::Domain;
    /// use contact_laws::{Dim3, Vec3};
    /// let d = Domain::<Dim3>::container(Vec3::zeros(), Vec3::new(20.0, 20.0, 40.0), true)?;
    /// assert_eq!(d.walls().len(), 1);
    /// assert!(d.is_periodic(0) && d.is_periodic(1) && !d.is_periodic(2));
    /// # Ok::<(), dem_core::DemError>(())
    /// ```
    pub fn container(
        lower: S::Vector,
        upper: S::Vector,
        periodic_sides: bool,
    ) -> Result<Self, DemError> {
        let up = S::DIM - 1;
        let mut d = Self::open().with_wall(Wall::axis(up, S::component(&lower, up), true)?);
        for k in 0..up {
            let (lo, hi) = (S::component(&lower, k), S::component(&upper, k));
            if periodic_sides {
                d = d.with_periodic(k, lo, hi)?;
            } else {
                if !(lo.is_finite() && hi.is_finite() && hi > lo) {
                    return Err(invalid("container width", hi - lo, "finite and > 0"));
                }
                d = d
                    .with_wall(Wall::axis(k, lo, true)?)
                    .with_wall(Wall::axis(k, hi, false)?);
            }
        }
        Ok(d)
    }

    /// Adds a wall.
    pub fn with_wall(mut self, wall: Wall<S>) -> Self {
        self.walls.push(wall);
        self
    }

    /// Makes `axis` periodic over `[lower, upper)`.
    pub fn with_periodic(mut self, axis: usize, lower: f64, upper: f64) -> Result<Self, DemError> {
        if axis >= S::DIM {
            return Err(invalid("periodic axis", axis, "< the number of dimensions"));
        }
        if !(lower.is_finite() && upper.is_finite() && upper > lower) {
            return Err(invalid("periodic length", upper - lower, "finite and > 0"));
        }
        self.periodic[axis] = Some((lower, upper));
        Ok(self)
    }

    /// The walls.
    pub fn walls(&self) -> &[Wall<S>] {
        &self.walls
    }

    /// Whether `axis` is periodic.
    pub fn is_periodic(&self, axis: usize) -> bool {
        self.periodic.get(axis).copied().flatten().is_some()
    }

    /// The periodic interval of `axis`, if any.
    pub fn periodic_bounds(&self, axis: usize) -> Option<(f64, f64)> {
        self.periodic.get(axis).copied().flatten()
    }

    pub(crate) fn any_periodic(&self) -> bool {
        (0..S::DIM).any(|k| self.is_periodic(k))
    }

    /// The periods, for the minimum image.
    pub(crate) fn periods(&self) -> Periods {
        let mut p = Periods {
            length: [0.0; 3],
            active: [false; 3],
        };
        for k in 0..S::DIM {
            if let Some((lo, hi)) = self.periodic[k] {
                p.length[k] = hi - lo;
                p.active[k] = true;
            }
        }
        p
    }

    /// Minimum-image separation `a − b`.
    #[inline(always)]
    pub fn separation(&self, a: &S::Vector, b: &S::Vector) -> S::Vector {
        self.periods().image_any::<S>(*a - *b)
    }

    /// Maps `x` into the periodic intervals.
    pub(crate) fn wrap(&self, x: &mut S::Vector) {
        for k in 0..S::DIM {
            if let Some((lo, hi)) = self.periodic[k] {
                let l = hi - lo;
                let mut v = lo + (S::component(x, k) - lo).rem_euclid(l);
                if v >= hi {
                    v = lo;
                }
                S::set_component(x, k, v);
            }
        }
    }
}

/// The minimum image: the one place that knows how a separation wraps
/// across the periodic axes.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) struct Periods {
    pub length: [f64; 3],
    pub active: [bool; 3],
}

impl Periods {
    /// Minimum image of a separation within one and a half periods along
    /// each periodic axis (the case of bodies wrapped at the last rebuild
    /// and moved less than the skin since): two compares per axis instead
    /// of a division and a `round`.
    #[inline(always)]
    pub fn image<S: Space>(&self, mut d: S::Vector) -> S::Vector {
        for k in 0..S::DIM {
            if self.active[k] {
                let l = self.length[k];
                let x = S::component(&d, k);
                if x > 0.5 * l {
                    S::set_component(&mut d, k, x - l);
                } else if x < -0.5 * l {
                    S::set_component(&mut d, k, x + l);
                }
            }
        }
        d
    }

    /// Minimum image of any separation: \(d_k - L_k\,\mathrm{round}(d_k / L_k)\).
    #[inline(always)]
    pub fn image_any<S: Space>(&self, mut d: S::Vector) -> S::Vector {
        for k in 0..S::DIM {
            if self.active[k] {
                let l = self.length[k];
                let x = S::component(&d, k);
                S::set_component(&mut d, k, x - l * (x / l).round());
            }
        }
        d
    }
}
