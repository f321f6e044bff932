//! Rotations as exponentials: `exp` and `log` of SO(3), and the left
//! Jacobian that maps a rate of change of the exponent to the world-frame
//! angular velocity it causes. Shared numerics of rotations; no rolling.
//!
//! Conventions (docs/MATH.md §0): `[w]×` is the skew matrix of `w`, and for
//! `R = exp([w]×)` a change `δw` of the exponent moves `R` by
//! `δR = [J_l(w) δw]× R`, with
//! `J_l(w) = I + (1 − cos θ)/θ² [w]× + (θ − sin θ)/θ³ [w]×²`, `θ = |w|`.

use crate::numeric::{atan2, sin_cos};
use nalgebra::{Matrix3, Vector3};

/// The skew matrix `[w]×` (`[w]× v = w × v`).
pub fn skew(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// `exp([w]×)` and `J_l(w)` together, from one sine and cosine of the half
/// angle: `sin θ = 2 sin(θ/2) cos(θ/2)` and `1 − cos θ = 2 sin²(θ/2)`, which
/// does not cancel. Below `θ = 10⁻³` the coefficients come from their
/// series (error below θ⁴/720).
pub fn exp_and_left_jacobian(w: &Vector3<f64>) -> (Matrix3<f64>, Matrix3<f64>) {
    let theta = w.norm();
    let k = skew(w);
    let k2 = k * k;
    let (a, b, sinc) = if theta < 1e-3 {
        let t2 = theta * theta;
        (0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0, 1.0 - t2 / 6.0)
    } else {
        let t2 = theta * theta;
        let (hs, hc) = sin_cos(0.5 * theta);
        let s = 2.0 * hs * hc;
        (2.0 * hs * hs / t2, (theta - s) / (t2 * theta), s / theta)
    };
    (
        Matrix3::identity() + k * sinc + k2 * a,
        Matrix3::identity() + k * a + k2 * b,
    )
}

/// `J_l(w)⁻¹ = I − ½[w]× + (1/θ² − (1 + cos θ)/(2θ sin θ)) [w]×²`, defined
/// for `θ < π` (the coefficient tends to 1/12 at 0).
pub fn left_jacobian_inverse(w: &Vector3<f64>) -> Matrix3<f64> {
    let theta = w.norm();
    let k = skew(w);
    let c = if theta < 1e-3 {
        1.0 / 12.0 + theta * theta / 720.0
    } else {
        let (s, co) = sin_cos(theta);
        1.0 / (theta * theta) - (1.0 + co) / (2.0 * theta * s)
    };
    Matrix3::identity() - k * 0.5 + k * k * c
}

/// The exponent `w` (`|w| ≤ π`) with `exp([w]×) = r`, for a rotation `r`.
pub fn log(r: &Matrix3<f64>) -> Vector3<f64> {
    let skew_part = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    let cos = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    let sin = 0.5 * skew_part.norm();
    let theta = atan2(sin, cos);
    if theta < 1e-6 {
        // sin θ ≈ θ: the skew part is 2θ·axis to second order.
        return skew_part * (0.5 * (1.0 + theta * theta / 6.0));
    }
    if cos > -0.9 {
        return skew_part * (theta / (2.0 * sin));
    }
    // Near a half turn the skew part vanishes: the axis from the symmetric
    // part, (R + Rᵀ)/2 − cos θ I = (1 − cos θ) a aᵀ, its sign from the skew part.
    let m = (r + r.transpose()) * 0.5 - Matrix3::identity() * cos;
    let col = (0..3)
        .max_by(|&i, &j| m[(i, i)].total_cmp(&m[(j, j)]))
        .unwrap_or(0);
    let mut axis: Vector3<f64> = m.column(col).into();
    axis /= axis.norm().max(1e-300);
    if axis.dot(&skew_part) < 0.0 {
        axis = -axis;
    }
    axis * theta
}

#[cfg(test)]
// Reference values from the platform's own libm: a second implementation.
#[allow(clippy::disallowed_methods)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, UnitQuaternion};

    fn exp(w: &Vector3<f64>) -> Matrix3<f64> {
        exp_and_left_jacobian(w).0
    }

    fn left_jacobian(w: &Vector3<f64>) -> Matrix3<f64> {
        exp_and_left_jacobian(w).1
    }

    #[test]
    fn exp_and_log_agree_with_nalgebra() {
        for w in [
            Vector3::new(0.3, -0.2, 1.1),
            Vector3::new(1e-9, 2e-9, -1e-9),
            Vector3::new(0.0, 3.1, 0.0),
            Vector3::new(1.8, 1.8, -0.2),
            Vector3::new(0.0, 0.0, std::f64::consts::PI - 1e-9),
        ] {
            let want = *Rotation3::from_scaled_axis(w).matrix();
            assert!((exp(&w) - want).norm() < 1e-14, "{w}");
            let back = log(&want);
            let q = UnitQuaternion::from_scaled_axis(back);
            assert!(
                q.angle_to(&UnitQuaternion::from_scaled_axis(w)) < 1e-12,
                "{w}: {back}"
            );
        }
    }

    #[test]
    fn left_jacobian_is_the_derivative_of_exp() {
        let w = Vector3::new(0.7, -0.4, 1.9);
        let dw = Vector3::new(0.2, 0.5, -0.3);
        let h = 1e-6;
        let d = (exp(&(w + dw * h)) - exp(&(w - dw * h))) / (2.0 * h);
        let want = skew(&(left_jacobian(&w) * dw)) * exp(&w);
        assert!((d - want).norm() < 1e-8);
        assert!(
            (left_jacobian(&w) * left_jacobian_inverse(&w) - Matrix3::identity()).norm() < 1e-13
        );
    }
}
