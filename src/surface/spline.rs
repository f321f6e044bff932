//! The clamped C² cubic spline `r(θ)` of a user profile
//! ([`crate::Shape::Profile`]): radii at equally spaced polar angles from the
//! south tip (`θ = −π/2`) to the north tip, with `r′ = 0` at both tips so
//! that the surface of revolution is smooth there.

use crate::jet::Real;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// The clamped C² cubic spline `r(θ)` of a user profile.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct PolarSpline {
    radii: Vec<f64>,
    /// Second derivatives at the knots.
    second: Vec<f64>,
    step: f64,
}

impl PolarSpline {
    pub(super) fn new(radii: &[f64]) -> Self {
        let n = radii.len();
        let step = PI / (n - 1) as f64;
        // Clamped spline (r′ = 0 at both ends): tridiagonal system for the
        // knot second derivatives, solved by the Thomas algorithm.
        let mut diag = vec![0.0; n];
        let mut upper = vec![0.0; n];
        let mut rhs = vec![0.0; n];
        let lower = step / 6.0;
        for i in 0..n {
            diag[i] = if i == 0 || i == n - 1 {
                step / 3.0
            } else {
                2.0 * step / 3.0
            };
            upper[i] = step / 6.0;
            let left = if i > 0 {
                (radii[i] - radii[i - 1]) / step
            } else {
                0.0
            };
            let right = if i + 1 < n {
                (radii[i + 1] - radii[i]) / step
            } else {
                0.0
            };
            rhs[i] = right - left;
        }
        for i in 1..n {
            let w = lower / diag[i - 1];
            diag[i] -= w * upper[i - 1];
            rhs[i] -= w * rhs[i - 1];
        }
        let mut second = vec![0.0; n];
        second[n - 1] = rhs[n - 1] / diag[n - 1];
        for i in (0..n - 1).rev() {
            second[i] = (rhs[i] - upper[i] * second[i + 1]) / diag[i];
        }
        Self {
            radii: radii.to_vec(),
            second,
            step,
        }
    }

    pub(super) fn samples(&self) -> usize {
        self.radii.len()
    }

    /// Interval index and local offset of `θ ∈ [−π/2, π/2]`.
    fn locate(&self, theta: f64) -> (usize, f64) {
        let x = (theta + FRAC_PI_2) / self.step;
        let i = (x.floor().max(0.0) as usize).min(self.radii.len() - 2);
        (i, theta + FRAC_PI_2 - i as f64 * self.step)
    }

    /// Cubic coefficients of interval `i` in the local offset `t`.
    fn coefficients(&self, i: usize) -> [f64; 4] {
        let (y0, y1) = (self.radii[i], self.radii[i + 1]);
        let (m0, m1) = (self.second[i], self.second[i + 1]);
        let h = self.step;
        [
            y0,
            (y1 - y0) / h - h * (2.0 * m0 + m1) / 6.0,
            0.5 * m0,
            (m1 - m0) / (6.0 * h),
        ]
    }

    /// `[r, r′, r″, r‴]` at `v` (any real, by reflection).
    pub(super) fn radius(&self, v: f64) -> [f64; 4] {
        let (theta, sign) = reflect(v);
        let (i, t) = self.locate(theta);
        let [c0, c1, c2, c3] = self.coefficients(i);
        [
            c0 + t * (c1 + t * (c2 + t * c3)),
            sign * (c1 + t * (2.0 * c2 + 3.0 * t * c3)),
            2.0 * c2 + 6.0 * t * c3,
            sign * 6.0 * c3,
        ]
    }

    /// `r(v)` in any [`Real`] (the polynomial piece containing `v`).
    pub(super) fn radius_in<T: Real>(&self, v: T) -> T {
        let (theta, sign) = reflect(v.value());
        let (i, t0) = self.locate(theta);
        let [c0, c1, c2, c3] = self.coefficients(i);
        // Local offset as a jet: t = t₀ + sign·(v − v₀).
        let t = (v - T::constant(v.value())).scale(sign) + T::constant(t0);
        T::constant(c0) + t * (T::constant(c1) + t * (T::constant(c2) + t.scale(c3)))
    }
}

/// Reduces `v` to the fundamental half-period `[−π/2, π/2]` by the tip
/// reflections: returns `(θ, sign of dθ/dv)`.
fn reflect(v: f64) -> (f64, f64) {
    let w = v - TAU * (v / TAU).round();
    if w > FRAC_PI_2 {
        (PI - w, -1.0)
    } else if w < -FRAC_PI_2 {
        (-PI - w, -1.0)
    } else {
        (w, 1.0)
    }
}
