//! Models to compare the DEM against: added mass, shock theory, Poncelet.

/// Added-mass model: the intruder (mass `M`, speed `v`, downward positive)
/// drags along a growing mass `m_a(t)` of grains,
/// $$\frac{d}{dt}\big[(M + m_a)\,v\big] = M g, \qquad
/// m_a = c\,t^2 \ (2D), \quad m_a = c\,t^3 \ (3D),$$
/// with `c = π σ_g v_f²/2` (a half disk of radius `v_f t`) in 2D and
/// `c = 2π ρ_g v_f³/3` (a half sphere) in 3D. Gravity acts on the intruder
/// only. The grain force on the intruder (upward positive) is
/// `F = M g − M dv/dt`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct AddedMass {
    /// 2 or 3.
    pub dimension: u8,
    /// Intruder mass `M`.
    pub mass: f64,
    /// Growth coefficient `c`.
    pub c: f64,
    /// Gravity `g` (0 for none).
    pub gravity: f64,
}

/// Peak of a model force history.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Peak {
    /// Largest grain force.
    pub force: f64,
    /// Time of it.
    pub time: f64,
}

impl AddedMass {
    /// `c` from the grain density and the front speed `v_f`.
    pub fn new(dimension: u8, mass: f64, density: f64, front_speed: f64, gravity: f64) -> Self {
        let c = if dimension == 2 {
            std::f64::consts::PI * density * front_speed.powi(2) / 2.0
        } else {
            2.0 * std::f64::consts::PI * density * front_speed.powi(3) / 3.0
        };
        Self {
            dimension,
            mass,
            c,
            gravity,
        }
    }

    fn added(&self, t: f64) -> (f64, f64) {
        if self.dimension == 2 {
            (self.c * t * t, 2.0 * self.c * t)
        } else {
            (self.c * t * t * t, 3.0 * self.c * t * t)
        }
    }

    /// `dv/dt = (M g − m_a' v)/(M + m_a)`.
    fn acceleration(&self, t: f64, v: f64) -> f64 {
        let (ma, dma) = self.added(t);
        (self.mass * self.gravity - dma * v) / (self.mass + ma)
    }

    /// Grain force at time `t` and speed `v`.
    pub fn force(&self, t: f64, v: f64) -> f64 {
        self.mass * self.gravity - self.mass * self.acceleration(t, v)
    }

    /// Integrates from `v(0) = v0` with classical RK4 (`steps` steps up to
    /// `t_end`) and returns the largest force, refined by a parabola through
    /// the three samples around the discrete maximum.
    pub fn solve(&self, v0: f64, t_end: f64, steps: usize) -> Peak {
        let h = t_end / steps as f64;
        let (mut t, mut v) = (0.0, v0);
        let mut samples = Vec::with_capacity(steps + 1);
        samples.push(self.force(t, v));
        for _ in 0..steps {
            let k1 = self.acceleration(t, v);
            let k2 = self.acceleration(t + 0.5 * h, v + 0.5 * h * k1);
            let k3 = self.acceleration(t + 0.5 * h, v + 0.5 * h * k2);
            let k4 = self.acceleration(t + h, v + h * k3);
            v += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            t += h;
            samples.push(self.force(t, v));
        }
        let (k, &f) = samples
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .expect("at least one sample");
        if k == 0 || k + 1 == samples.len() {
            return Peak {
                force: f,
                time: k as f64 * h,
            };
        }
        let (a, b, c) = (samples[k - 1], f, samples[k + 1]);
        let denom = a - 2.0 * b + c;
        let s = if denom != 0.0 {
            0.5 * (a - c) / denom
        } else {
            0.0
        };
        Peak {
            force: b - 0.25 * (a - c) * s,
            time: (k as f64 + s) * h,
        }
    }

    /// Closed form without gravity: 2D `t_max = sqrt(M/3c)`,
    /// `F_max = (3√3/8) v0 sqrt(c M)`; 3D `t_max = (M/2c)^{1/3}`,
    /// `F_max = (4/3) 2^{−2/3} v0 c^{1/3} M^{2/3}`. So `F_max ∝ v0` and
    /// `t_max` does not depend on `v0`.
    pub fn closed_form(&self, v0: f64) -> Peak {
        let (m, c) = (self.mass, self.c);
        if self.dimension == 2 {
            Peak {
                force: 3.0 * 3f64.sqrt() / 8.0 * v0 * (c * m).sqrt(),
                time: (m / (3.0 * c)).sqrt(),
            }
        } else {
            Peak {
                force: 4.0 / 3.0 * 2f64.powf(-2.0 / 3.0) * v0 * c.cbrt() * m.powf(2.0 / 3.0),
                time: (m / (2.0 * c)).cbrt(),
            }
        }
    }
}

/// Granular shock theory: the front speed scales as
/// `v_f/v_b ∝ (v0/v_b)^{(α−1)/(α+1)}` and the peak pressure as
/// `P_max ∝ v0^{2α/(α+1)}` (6/5 for α = 3/2, 7/6 for α = 1.4; 1 for α = 1).
pub fn shock_pressure_exponent(alpha: f64) -> f64 {
    2.0 * alpha / (alpha + 1.0)
}

/// Front-speed exponent `(α − 1)/(α + 1)` of shock theory.
pub fn shock_front_exponent(alpha: f64) -> f64 {
    (alpha - 1.0) / (alpha + 1.0)
}

/// Poncelet drag `F(v) = M g + k v²` (for reference: it predicts a peak at
/// impact, `F_max = M g + k v0²`, i.e. `F_max − M g ∝ v0²`).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Poncelet {
    /// Weight-like constant term `M g`.
    pub static_force: f64,
    /// Inertial drag coefficient `k`.
    pub drag: f64,
}

impl Poncelet {
    /// The force at speed `v`.
    pub fn force(&self, v: f64) -> f64 {
        self.static_force + self.drag * v * v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn added_mass_ode_matches_closed_forms() {
        // RK4 with 200k steps over 5 t_max: the ODE error is ~(h/t)^4 ≈ 1e-14,
        // the parabolic refinement of the peak leaves O(h²/t²·f'') ≈ 1e-9.
        for (dim, m, rho, vf) in [
            (2u8, 4.0 * 38.48, 1.0, 28.0),
            (2, 1.0, 2.0, 0.5),
            (3, 179.6, 1.0, 100.0),
            (3, 2.0, 1.0, 0.3),
        ] {
            let model = AddedMass::new(dim, m, rho, vf, 0.0);
            for v0 in [0.01, 1.0, 30.0] {
                let exact = model.closed_form(v0);
                let got = model.solve(v0, 5.0 * exact.time, 200_000);
                assert!(
                    (got.force / exact.force - 1.0).abs() < 1e-6,
                    "{dim}D F: {} vs {}",
                    got.force,
                    exact.force
                );
                assert!(
                    (got.time / exact.time - 1.0).abs() < 1e-6,
                    "{dim}D t: {} vs {}",
                    got.time,
                    exact.time
                );
            }
            // F_max ∝ v0 and t_max independent of v0.
            let a = model.closed_form(1.0);
            let b = model.closed_form(3.0);
            assert!((b.force / a.force - 3.0).abs() < 1e-12 && (b.time - a.time).abs() < 1e-12);
        }
    }

    #[test]
    fn gravity_raises_the_added_mass_force() {
        let free = AddedMass::new(2, 10.0, 1.0, 5.0, 0.0);
        let heavy = AddedMass {
            gravity: 1.0,
            ..free
        };
        let t = 5.0 * free.closed_form(1.0).time;
        assert!(heavy.solve(1.0, t, 100_000).force > free.solve(1.0, t, 100_000).force);
    }

    #[test]
    fn shock_exponents() {
        assert!((shock_pressure_exponent(1.5) - 1.2).abs() < 1e-15);
        assert!((shock_pressure_exponent(1.4) - 7.0 / 6.0).abs() < 1e-15);
        assert_eq!(shock_front_exponent(1.0), 0.0);
    }
}
