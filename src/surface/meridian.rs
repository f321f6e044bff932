//! The meridian `(ρ(v), h(v))` of each kind of body in closed form, and its
//! derivatives (docs/MATH.md §6 "Surfaces of revolution").
//!
//! Closed bodies use a latitude-like parameter `v ∈ [−π/2, π/2]` from the
//! south tip to the north tip, extended to all of ℝ by reflection through
//! the tips (`(u, π/2 + t) ≡ (u + π, π/2 − t)`, docs/MATH.md §3), so that the
//! flows stay exact across the poles. Cylinders and cones are open patches.

use super::spline::PolarSpline;
use crate::jet::Real;
use crate::numeric::{powi, sin_cos};

/// Meridian value and first three derivatives in the profile parameter:
/// `rho = [ρ, ρ′, ρ″, ρ‴]`, `h = [h, h′, h″, h‴]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Meridian {
    /// `ρ` and its derivatives.
    pub rho: [f64; 4],
    /// `h` and its derivatives.
    pub h: [f64; 4],
}

impl Meridian {
    /// `L = √(ρ′² + h′²)`, speed of the meridian.
    pub fn speed(&self) -> f64 {
        // Not `hypot`: the terms are O(size), and hypot costs ~4× more in the
        // planner's inner loop.
        (self.rho[1] * self.rho[1] + self.h[1] * self.h[1]).sqrt()
    }
    /// `τ = −ρ′/L`: `ψ̇ = τ u̇` along `g₁` (the geodesic curvature of the
    /// latitude circle times `ρ`).
    pub fn tau(&self) -> f64 {
        -self.rho[1] / self.speed()
    }
    /// Normal curvature along the meridian, `κ = (ρ′h″ − h′ρ″)/L³`.
    pub fn kappa(&self) -> f64 {
        (self.rho[1] * self.h[2] - self.h[1] * self.rho[2]) / powi(self.speed(), 3)
    }
    /// `k = (ρ′/L)′ = −h′κ` (so `τ′ = −k`); `g₃ = k ∂_ψ`.
    pub fn k(&self) -> f64 {
        -self.h[1] * self.kappa()
    }
    /// `L′ = (ρ′ρ″ + h′h″)/L`.
    pub fn speed_prime(&self) -> f64 {
        (self.rho[1] * self.rho[2] + self.h[1] * self.h[2]) / self.speed()
    }
}

/// Which profile, with validated parameters.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Profile {
    /// `ρ = a cos β`, `h = c sin β` (the sphere has `a = c`).
    Spheroid { a: f64, c: f64 },
    /// `ρ = a cos t (1 + e sin t)`, `h = c sin t`.
    Egg { a: f64, c: f64, e: f64 },
    /// `ρ = r(θ) cos θ`, `h = r(θ) sin θ` with the spline `r`.
    Polar(PolarSpline),
    /// `ρ = r`, `h = half · v` on `v ∈ [−1, 1]`.
    Cylinder { r: f64, half: f64 },
    /// `ρ = r (1 − v)`, `h = height · v` on `v ∈ [0, 1]`.
    Cone { r: f64, height: f64 },
}

impl Profile {
    /// `(ρ(v), h(v))` in any [`Real`] (jets give exact derivatives).
    pub(super) fn eval<T: Real>(&self, v: T) -> (T, T) {
        match self {
            Profile::Spheroid { a, c } => (v.cos().scale(*a), v.sin().scale(*c)),
            Profile::Egg { a, c, e } => {
                let (s, co) = (v.sin(), v.cos());
                ((co + s * co * T::constant(*e)).scale(*a), s.scale(*c))
            }
            Profile::Polar(spline) => {
                let r = spline.radius_in(v);
                (r * v.cos(), r * v.sin())
            }
            Profile::Cylinder { r, half } => (T::constant(*r), v.scale(*half)),
            Profile::Cone { r, height } => ((T::constant(1.0) - v).scale(*r), v.scale(*height)),
        }
    }

    /// Meridian and its first three derivatives at `v` (closed forms).
    pub(super) fn meridian(&self, v: f64) -> Meridian {
        match self {
            Profile::Spheroid { a, c } => {
                let (s, co) = sin_cos(v);
                Meridian {
                    rho: [a * co, -a * s, -a * co, a * s],
                    h: [c * s, c * co, -c * s, -c * co],
                }
            }
            Profile::Egg { a, c, e } => {
                let (s, co) = sin_cos(v);
                let (s2, c2) = (2.0 * s * co, co * co - s * s);
                Meridian {
                    rho: [
                        a * (co + 0.5 * e * s2),
                        a * (-s + e * c2),
                        a * (-co - 2.0 * e * s2),
                        a * (s - 4.0 * e * c2),
                    ],
                    h: [c * s, c * co, -c * s, -c * co],
                }
            }
            Profile::Polar(spline) => {
                let [r0, r1, r2, r3] = spline.radius(v);
                let (s, c) = sin_cos(v);
                Meridian {
                    rho: [
                        r0 * c,
                        r1 * c - r0 * s,
                        r2 * c - 2.0 * r1 * s - r0 * c,
                        r3 * c - 3.0 * r2 * s - 3.0 * r1 * c + r0 * s,
                    ],
                    h: [
                        r0 * s,
                        r1 * s + r0 * c,
                        r2 * s + 2.0 * r1 * c - r0 * s,
                        r3 * s + 3.0 * r2 * c - 3.0 * r1 * s - r0 * c,
                    ],
                }
            }
            Profile::Cylinder { r, half } => Meridian {
                rho: [*r, 0.0, 0.0, 0.0],
                h: [half * v, *half, 0.0, 0.0],
            },
            Profile::Cone { r, height } => Meridian {
                rho: [r * (1.0 - v), -r, 0.0, 0.0],
                h: [height * v, *height, 0.0, 0.0],
            },
        }
    }
}
