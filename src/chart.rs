//! Contact coordinates `(u, v, ψ)` of the ball's orientation and the rotated
//! charts that keep a planner away from the chart poles (docs/MATH.md §3).
//!
//! `(u, v)` are longitude and latitude of the contact point on the ball,
//! `ψ` is the heading of the body's `e_u` direction at the contact. A chart is
//! a constant body rotation `Q`: `chart_Q(R) = chart(R Q)`. Its poles are the
//! body directions `±Q e_z`, where only `ψ ∓ u` is defined and the triangular
//! form (paper eq. 12) degenerates (`det[g₁…g₅] = r² cos⁴ v`).

use crate::numeric::{atan2, cos, hypot, sin, sin_cos};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

/// Contact coordinates of an orientation in some chart: the one type for
/// `(u, v, ψ)` everywhere (the ball's rotated charts, a body's chart, the
/// controllability analysis). Serialises as `[u, v, psi]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChartPoint {
    /// Longitude of the contact point (rad).
    pub u: f64,
    /// Latitude of the contact point (rad), `|v| < π/2` off the poles.
    pub v: f64,
    /// Heading: clockwise angle, seen from above, from `e_x` to `R e_u` (rad).
    pub psi: f64,
}

impl ChartPoint {
    /// The point `(u, v, ψ)`.
    pub fn new(u: f64, v: f64, psi: f64) -> Self {
        Self { u, v, psi }
    }
}

impl serde::Serialize for ChartPoint {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        [self.u, self.v, self.psi].serialize(s)
    }
}

/// A chart of SO(3) by contact coordinates, rotated by a body rotation `Q`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chart {
    /// Body rotation of the chart: `chart_Q(R) = chart(R Q)`.
    pub q: Matrix3<f64>,
}

impl Chart {
    /// The standard chart, poles at body `±e_z`.
    pub fn standard() -> Self {
        Self {
            q: Matrix3::identity(),
        }
    }

    /// The chart whose north pole is the body direction `pole` (normalised
    /// here); `reference` fixes the zero of longitude and must not be parallel
    /// to `pole` (another axis is used if it is).
    pub fn with_pole(pole: Vector3<f64>, reference: Vector3<f64>) -> Self {
        let p = pole.normalize();
        let mut a = reference - p * reference.dot(&p);
        if a.norm() < 1e-6 {
            let other = if p.x.abs() < 0.9 {
                Vector3::x()
            } else {
                Vector3::y()
            };
            a = other - p * other.dot(&p);
        }
        let a = a.normalize();
        Self {
            q: Matrix3::from_columns(&[a, p.cross(&a), p]),
        }
    }

    /// Body direction of the north pole, `Q e_z`.
    pub fn pole(&self) -> Vector3<f64> {
        self.q.column(2).into()
    }

    /// Contact coordinates of the orientation `r` (body → world).
    ///
    /// Defined everywhere; at a pole `u` is taken as `atan2(0, 0) = 0`, and
    /// [`Chart::rotation`] still returns `r`.
    pub fn coords(&self, r: &Matrix3<f64>) -> ChartPoint {
        let rc = r * self.q;
        let n = contact_of(&rc);
        let u = atan2(n.y, n.x);
        let v = atan2(n.z, hypot(n.x, n.y));
        let a = rc * Vector3::new(-sin(u), cos(u), 0.0);
        let psi = atan2(-a.y, a.x);
        ChartPoint { u, v, psi }
    }

    /// Contact coordinates of a unit quaternion.
    pub fn coords_of(&self, q: &UnitQuaternion<f64>) -> ChartPoint {
        self.coords(q.to_rotation_matrix().matrix())
    }

    /// The orientation with these contact coordinates: `R = W(ψ) B(u,v)ᵀ Qᵀ`.
    pub fn rotation(&self, p: &ChartPoint) -> Matrix3<f64> {
        let (su, cu) = sin_cos(p.u);
        let (sv, cv) = sin_cos(p.v);
        let (sp, cp) = sin_cos(p.psi);
        // Rows of Bᵀ are e_u, e_v, n (body); W(ψ) mixes the first two.
        let bt = Matrix3::new(
            -su,
            cu,
            0.0, //
            -sv * cu,
            -sv * su,
            cv, //
            cv * cu,
            cv * su,
            sv,
        );
        let w = Matrix3::new(cp, -sp, 0.0, -sp, -cp, 0.0, 0.0, 0.0, -1.0);
        w * bt * self.q.transpose()
    }

    /// [`Chart::rotation`] as a unit quaternion.
    pub fn quaternion(&self, p: &ChartPoint) -> UnitQuaternion<f64> {
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(self.rotation(p)))
    }
}

/// Body direction of the contact point of orientation `r`:
/// `n_b = −Rᵀ e_z`, minus the third row (docs/MATH.md §3).
pub fn contact_of(r: &Matrix3<f64>) -> Vector3<f64> {
    -Vector3::new(r[(2, 0)], r[(2, 1)], r[(2, 2)])
}

/// The three axis charts of docs/MATH.md §3: poles at body `e_z`, `e_x`, `e_y`.
pub fn axis_charts() -> [Chart; 3] {
    [
        Chart::standard(),
        Chart {
            q: Matrix3::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0),
        },
        Chart {
            q: Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0),
        },
    ]
}

/// Among the axis charts, the one that keeps both contact directions
/// `n_s`, `n_g` (body) farthest from its poles: by pigeonhole both
/// latitudes are then at most π/4 (docs/MATH.md §3).
pub fn pair_chart(n_s: &Vector3<f64>, n_g: &Vector3<f64>) -> Chart {
    let charts = axis_charts();
    let worst = |c: &Chart| {
        let p = c.pole();
        n_s.dot(&p).abs().max(n_g.dot(&p).abs())
    };
    let mut best = charts[0];
    for c in &charts[1..] {
        if worst(c) < worst(&best) {
            best = *c;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn rot(axis: Vector3<f64>, angle: f64) -> Matrix3<f64> {
        *Rotation3::from_scaled_axis(axis.normalize() * angle).matrix()
    }

    #[test]
    fn round_trip_in_every_axis_chart() {
        let r = rot(Vector3::new(0.3, -0.8, 0.5), 2.1);
        for c in axis_charts() {
            let p = c.coords(&r);
            assert_relative_eq!(c.rotation(&p), r, epsilon = 1e-13);
            let q = c.quaternion(&p);
            assert_relative_eq!(*q.to_rotation_matrix().matrix(), r, epsilon = 1e-13);
        }
    }

    #[test]
    fn round_trip_at_and_near_the_poles() {
        // The identity has its contact point at body −e_z: the standard chart's
        // south pole. u is arbitrary there; the rotation must still come back.
        for tilt in [0.0, 1e-9, 1e-5] {
            let r = rot(Vector3::new(1.0, 0.2, 0.0), tilt) * rot(Vector3::z(), 0.7);
            let c = Chart::standard();
            let p = c.coords(&r);
            assert_relative_eq!(c.rotation(&p), r, epsilon = 1e-12);
            assert!((p.v + std::f64::consts::FRAC_PI_2).abs() < 1e-4);
        }
    }

    #[test]
    fn equivalent_coordinates_give_the_same_rotation() {
        use std::f64::consts::PI;
        let c = Chart::with_pole(Vector3::new(1.0, 2.0, 3.0), Vector3::x());
        let p = ChartPoint {
            u: 0.4,
            v: 0.3,
            psi: -1.2,
        };
        let flipped = ChartPoint {
            u: p.u + PI,
            v: PI - p.v,
            psi: p.psi + PI,
        };
        assert_relative_eq!(c.rotation(&p), c.rotation(&flipped), epsilon = 1e-14);
    }

    #[test]
    fn pole_of_with_pole_chart_and_pair_chart_bound() {
        let p = Vector3::new(0.0, 1.0, 1.0);
        let c = Chart::with_pole(p, Vector3::z());
        assert_relative_eq!(c.pole(), p.normalize(), epsilon = 1e-15);
        let q = c.q;
        assert_relative_eq!(q.transpose() * q, Matrix3::identity(), epsilon = 1e-15);
        assert_relative_eq!(q.determinant(), 1.0, epsilon = 1e-15);
        let (ns, ng) = (Vector3::new(0.0, 0.0, -1.0), Vector3::new(1.0, 0.0, 0.0));
        let ch = pair_chart(&ns, &ng);
        let bound = std::f64::consts::FRAC_1_SQRT_2 + 1e-12;
        assert!(ch.pole().dot(&ns).abs() <= bound && ch.pole().dot(&ng).abs() <= bound);
    }
}
