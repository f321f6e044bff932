//! Surfaces of revolution rolling on a plane (docs/MATH.md §6); the sphere
//! is one.
//!
//! A body is given by its meridian `(ρ(v), h(v))` in body coordinates with
//! the symmetry axis along body `z`: `f(u, v) = (ρ cos u, ρ sin u, h)`. From
//! it follow the metric `M = diag(ρ, L)`, `L = √(ρ′² + h′²)`, the curvature
//! `K = diag(h′/(ρL), κ)`, `κ = (ρ′h″ − h′ρ″)/L³`, the torsion
//! `T = [−ρ′/(ρL), 0]`, the turning rate `τ = −ρ′/L` of the triangular field
//! `g₁`, and `k = (ρ′/L)′ = −h′κ`, whose zeros are the singular set of
//! Proposition 2.
//!
//! Closed bodies (sphere, spheroids, egg, user profile) use a latitude-like
//! parameter `v ∈ [−π/2, π/2]` from tip to tip, extended to ℝ by reflection
//! (see `meridian`). Cylinders and cones are open patches, kept for the
//! controllability analysis: their `κ ≡ 0`, so they cannot be planned for.

mod arc_table;
mod cache;
mod meridian;
mod spline;

pub use cache::{analysable_surface, shared_surface};
pub use meridian::Meridian;

use crate::chart::ChartPoint;
use crate::config::Configuration;
use crate::jet::Real;
use crate::numeric::{atan2, gauss_legendre16, hypot, increasing_root, sin_cos};
use crate::shape::{Shape, ShapeError, MIN_RELATIVE_CURVATURE};
use arc_table::ArcTable;
use meridian::Profile;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector2, Vector3};
use spline::PolarSpline;
use std::f64::consts::{FRAC_PI_2, PI};

/// Where a body between the plates is, at one configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyPose {
    /// Contact coordinates `(u, v, ψ)` of the orientation.
    pub chart: ChartPoint,
    /// Body point touching the lower plate, body coordinates.
    pub contact: Vector3<f64>,
    /// World position of the body origin (the centre of a spheroid).
    pub centre: Vector3<f64>,
    /// Body point touching the upper plate, body coordinates: the point
    /// whose normal is `+e_z` in the world.
    pub top: Vector3<f64>,
    /// World position of the upper contact; its `z` is the plate height.
    pub top_world: Vector3<f64>,
}

/// A validated surface of revolution with its arc-length table.
///
/// ```
/// use plateball::{Shape, Surface};
/// let s = Surface::new(&Shape::Spheroid { equatorial: 1.0, polar: 2.0 }).unwrap();
/// assert_eq!(s.size, 1.0); // the largest ρ: the unit of its tolerances
/// // A meridian of a prolate spheroid is longer than the sphere's π·a.
/// assert!(s.meridian_half_length() > std::f64::consts::PI);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    /// The shape it was built from.
    pub shape: Shape,
    profile: Profile,
    /// Largest `ρ` (equatorial radius of spheroids): the length unit of
    /// tolerances.
    pub size: f64,
    arc: Option<ArcTable>,
    curvature_bound: f64,
}

impl Surface {
    /// A surface the planner can use: closed and strictly convex. Cylinders
    /// and cones are rejected with [`ShapeError::NotControllable`].
    pub fn new(shape: &Shape) -> Result<Self, ShapeError> {
        let mut s = Self::analysable(shape)?;
        match shape {
            Shape::Cylinder { .. } | Shape::Cone { .. } => Err(ShapeError::NotControllable {
                kind: shape.kind().name(),
            }),
            _ => {
                s.check_convex()?;
                let panels = match &s.profile {
                    Profile::Polar(sp) => sp.samples() - 1,
                    _ => 16,
                };
                s.arc = Some(ArcTable::build(
                    |v| s.meridian(v).speed(),
                    |v| {
                        let m = s.meridian(v);
                        (m.speed(), m.speed_prime())
                    },
                    panels,
                ));
                Ok(s)
            }
        }
    }

    /// The sphere of radius `r`.
    pub fn sphere(r: f64) -> Result<Self, ShapeError> {
        Self::new(&Shape::Sphere { radius: r })
    }

    /// A surface for the controllability analysis: dimensions are checked,
    /// convexity is not (a non-convex profile is allowed here).
    pub fn analysable(shape: &Shape) -> Result<Self, ShapeError> {
        shape.validate()?;
        let profile = match shape {
            Shape::Sphere { radius } => Profile::Spheroid {
                a: *radius,
                c: *radius,
            },
            Shape::Spheroid { equatorial, polar } => Profile::Spheroid {
                a: *equatorial,
                c: *polar,
            },
            Shape::Egg {
                equatorial,
                polar,
                taper,
            } => Profile::Egg {
                a: *equatorial,
                c: *polar,
                e: *taper,
            },
            Shape::Cylinder { radius, height } => Profile::Cylinder {
                r: *radius,
                half: 0.5 * height,
            },
            Shape::Cone { radius, height } => Profile::Cone {
                r: *radius,
                height: *height,
            },
            Shape::Profile { radii } => Profile::Polar(PolarSpline::new(radii)),
        };
        let mut s = Self {
            shape: shape.clone(),
            profile,
            size: 1.0,
            arc: None,
            curvature_bound: 0.0,
        };
        s.size = s.largest_rho();
        s.curvature_bound = s.largest_curvature();
        // The arc-length table is built by `new` (the planner needs it, the
        // controllability analysis does not).
        Ok(s)
    }

    /// Whether it was built for planning ([`Surface::new`]: strictly convex,
    /// with its arc-length table), not only for the analysis.
    pub fn is_plannable(&self) -> bool {
        self.arc.is_some()
    }

    /// Whether this is a closed body (tips at `v = ±π/2`), as opposed to a
    /// lateral patch (cylinder, cone).
    pub fn is_closed(&self) -> bool {
        !matches!(
            self.profile,
            Profile::Cylinder { .. } | Profile::Cone { .. }
        )
    }

    /// Whether the body is symmetric through its origin (spheroids): then
    /// the two contacts are opposite and the upper plate moves at twice the
    /// centre's velocity.
    pub fn is_centrally_symmetric(&self) -> bool {
        matches!(self.profile, Profile::Spheroid { .. })
    }

    /// Whether this is a sphere, for which the planner has a faster path.
    pub fn sphere_radius(&self) -> Option<f64> {
        match self.profile {
            Profile::Spheroid { a, c } if a == c => Some(a),
            _ => None,
        }
    }

    /// The parameter range of the patch (`[−π/2, π/2]` for closed bodies).
    pub fn parameter_range(&self) -> (f64, f64) {
        match self.profile {
            Profile::Cylinder { .. } => (-1.0, 1.0),
            Profile::Cone { .. } => (0.0, 1.0),
            _ => (-FRAC_PI_2, FRAC_PI_2),
        }
    }

    fn largest_rho(&self) -> f64 {
        match &self.profile {
            Profile::Spheroid { a, .. } => *a,
            Profile::Cylinder { r, .. } | Profile::Cone { r, .. } => *r,
            _ => (0..=512)
                .map(|i| self.meridian(-FRAC_PI_2 + PI * i as f64 / 512.0).rho[0])
                .fold(0.0, f64::max),
        }
    }

    /// `(ρ(v), h(v))` in any [`Real`] (jets give exact derivatives).
    pub fn meridian_in<T: Real>(&self, v: T) -> (T, T) {
        self.profile.eval(v)
    }

    /// Meridian and its first three derivatives at `v` (closed forms).
    pub fn meridian(&self, v: f64) -> Meridian {
        self.profile.meridian(v)
    }

    /// Strict convexity on the closed meridian: `κ > 0`, `ρ > 0` inside and
    /// `h′ > 0` inside (a simple meridian), checked on a fine grid.
    fn check_convex(&self) -> Result<(), ShapeError> {
        let n = match &self.profile {
            Profile::Polar(sp) => 48 * (sp.samples() - 1),
            _ => 2048,
        };
        for i in 0..=n {
            let v = -FRAC_PI_2 + PI * i as f64 / n as f64;
            let m = self.meridian(v);
            let kappa = m.kappa() * self.size;
            let inside = i > 0 && i < n;
            let simple = !inside || (m.rho[0] > 0.0 && m.h[1] > 0.0);
            if !(kappa > MIN_RELATIVE_CURVATURE && simple) {
                return Err(ShapeError::NotConvex {
                    latitude_deg: (v.to_degrees() * 10.0).round() / 10.0,
                    curvature: kappa,
                });
            }
        }
        Ok(())
    }

    /// Elevation of the outward normal at `v`: `atan2(−ρ′, h′)`.
    pub fn normal_elevation(&self, v: f64) -> f64 {
        let m = self.meridian(v);
        atan2(-m.rho[1], m.h[1])
    }

    /// The parameter `v ∈ [−π/2, π/2]` whose normal has elevation `el`
    /// (the inverse Gauss map of a closed strictly convex body; the normal
    /// elevation grows with `v` at rate `κL > 0`).
    pub fn latitude_of_elevation(&self, el: f64) -> f64 {
        let el = el.clamp(-FRAC_PI_2, FRAC_PI_2);
        if let Profile::Spheroid { a, c } = self.profile {
            // tan el = (a/c) tan β (docs/MATH.md §6).
            let (s, co) = sin_cos(el);
            return atan2(c * s, a * co);
        }
        // The normal elevation grows with v at the rate κL > 0 (strictly
        // convex), so the root is unique in [−π/2, π/2].
        let elevation = |v: f64| {
            let m = self.meridian(v);
            (atan2(-m.rho[1], m.h[1]) - el, m.kappa() * m.speed())
        };
        increasing_root(elevation, -FRAC_PI_2, FRAC_PI_2, el, 1e-15)
    }

    /// Body point `f(u, v)`.
    pub fn point(&self, u: f64, v: f64) -> Vector3<f64> {
        let (rho, h) = self.meridian_in(v);
        let (su, cu) = sin_cos(u);
        Vector3::new(rho * cu, rho * su, h)
    }

    /// Outward unit normal at `(u, v)`.
    pub fn normal(&self, u: f64, v: f64) -> Vector3<f64> {
        let m = self.meridian(v);
        let l = m.speed();
        let (su, cu) = sin_cos(u);
        Vector3::new(m.h[1] * cu, m.h[1] * su, -m.rho[1]) / l
    }

    /// The Gauss frame `[x_o, y_o, n]` (columns) at `(u, v)`.
    pub fn frame(&self, u: f64, v: f64) -> Matrix3<f64> {
        let m = self.meridian(v);
        let l = m.speed();
        let (su, cu) = sin_cos(u);
        let xo = Vector3::new(-su, cu, 0.0);
        let yo = Vector3::new(m.rho[1] * cu, m.rho[1] * su, m.h[1]) / l;
        let n = Vector3::new(m.h[1] * cu, m.h[1] * su, -m.rho[1]) / l;
        Matrix3::from_columns(&[xo, yo, n])
    }

    /// Contact coordinates `(u, v, ψ)` of orientation `r` (body → world):
    /// the contact is the body point whose normal is `−Rᵀe_z`, and `ψ` is
    /// the clockwise heading of `R x_o` (docs/MATH.md §3, §6). At a tip `u = 0`.
    pub fn chart_of(&self, r: &Matrix3<f64>) -> ChartPoint {
        let n = -r.row(2).transpose();
        let horizontal = hypot(n.x, n.y);
        let u = if horizontal > 0.0 {
            atan2(n.y, n.x)
        } else {
            0.0
        };
        let v = self.latitude_of_elevation(atan2(n.z, horizontal));
        let (su, cu) = sin_cos(u);
        let a = r * Vector3::new(-su, cu, 0.0);
        ChartPoint {
            u,
            v,
            psi: atan2(-a.y, a.x),
        }
    }

    /// Orientation of chart point `(u, v, ψ)`: `R = W(ψ) [x_o y_o n]ᵀ`.
    pub fn rotation_of(&self, p: &ChartPoint) -> Matrix3<f64> {
        let (sp, cp) = sin_cos(p.psi);
        let w = Matrix3::new(cp, -sp, 0.0, -sp, -cp, 0.0, 0.0, 0.0, -1.0);
        w * self.frame(p.u, p.v).transpose()
    }

    /// The unit quaternion of chart point `(u, v, ψ)`. Closed-form
    /// (Shepperd) conversion: nalgebra's `UnitQuaternion::from_matrix` is
    /// iterative from the identity and returns the identity for half turns
    /// (regression: a spheroid rolled off its tip stayed on it).
    pub fn quaternion_of(&self, p: &ChartPoint) -> UnitQuaternion<f64> {
        let r = Rotation3::from_matrix_unchecked(self.rotation_of(p));
        UnitQuaternion::from_rotation_matrix(&r)
    }

    /// Signed meridian length `∫_{v₀}^{v₁} L dv`.
    pub fn meridian_length(&self, v0: f64, v1: f64) -> f64 {
        match (&self.arc, &self.profile) {
            (_, Profile::Cylinder { half, .. }) => half * (v1 - v0),
            (_, Profile::Cone { r, height }) => hypot(*r, *height) * (v1 - v0),
            (Some(arc), _) => arc.length_to(v1) - arc.length_to(v0),
            // A surface built for analysis only: direct quadrature.
            (None, _) => {
                let n = ((v1 - v0).abs() / 0.05).ceil().max(1.0) as usize;
                let w = (v1 - v0) / n as f64;
                let speed = |v: f64| self.meridian(v).speed();
                (0..n)
                    .map(|i| gauss_legendre16(speed, v0 + i as f64 * w, v0 + (i + 1) as f64 * w))
                    .sum()
            }
        }
    }

    /// The parameter `v₁` with `meridian_length(v0, v₁) = s`: Newton on the
    /// increasing `S`, kept inside a bracket (bisection when a step leaves
    /// it), since `L` varies a lot on flat or slender bodies.
    pub fn advance_along_meridian(&self, v0: f64, s: f64) -> f64 {
        if s == 0.0 {
            return v0;
        }
        let f = |v: f64| self.meridian_length(v0, v) - s;
        // Bracket the root: S is increasing with slope L > 0.
        let guess = s / self.meridian(v0).speed();
        let (mut lo, mut hi) = if s > 0.0 {
            (v0, v0 + guess)
        } else {
            (v0 + guess, v0)
        };
        let mut width = (hi - lo).max(1e-3);
        while f(hi) < 0.0 {
            lo = hi;
            hi += width;
            width *= 2.0;
        }
        while f(lo) > 0.0 {
            hi = lo;
            lo -= width;
            width *= 2.0;
        }
        let length = |v: f64| (f(v), self.meridian(v).speed());
        let tol = 4.0 * f64::EPSILON * (1.0 + lo.abs().max(hi.abs()));
        increasing_root(length, lo, hi, 0.5 * (lo + hi), tol)
    }

    /// Length of one meridian from the south tip to the north tip.
    pub fn meridian_half_length(&self) -> f64 {
        let (a, b) = self.parameter_range();
        self.meridian_length(a, b)
    }

    /// Largest principal curvature over the body (bounds the rotation rate
    /// per unit contact speed).
    pub fn max_curvature(&self) -> f64 {
        self.curvature_bound
    }

    fn largest_curvature(&self) -> f64 {
        let (a, b) = self.parameter_range();
        (0..=256)
            .map(|i| {
                let v = a + (b - a) * (i as f64 + 0.5) / 257.0;
                let m = self.meridian(v);
                m.kappa().abs().max((m.h[1] / (m.rho[0] * m.speed())).abs())
            })
            .fold(0.0, f64::max)
    }

    /// The latitude of the widest circle (`ρ′ = 0`, where `g₁` runs straight).
    pub fn equator(&self) -> f64 {
        match self.profile {
            Profile::Spheroid { .. } => 0.0,
            _ => {
                // ρ′ decreases through its zero on a convex meridian (ρ″ < 0
                // there); bisection on the sign.
                let (mut lo, mut hi) = (-FRAC_PI_2 + 1e-9, FRAC_PI_2 - 1e-9);
                for _ in 0..80 {
                    let mid = 0.5 * (lo + hi);
                    if self.meridian(mid).rho[1] > 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                0.5 * (lo + hi)
            }
        }
    }

    /// The pose of the body at `config` (`config.position` is the contact
    /// point on the lower plate).
    pub fn pose(&self, config: &Configuration) -> BodyPose {
        let r = *config.orientation.to_rotation_matrix().matrix();
        let chart = self.chart_of(&r);
        let (u, v) = (chart.u, chart.v);
        let contact = self.point(u, v);
        let p = Vector3::new(config.position.x, config.position.y, 0.0);
        let centre = p - r * contact;
        let el = self.normal_elevation(v);
        let top = self.point(u + std::f64::consts::PI, self.latitude_of_elevation(-el));
        BodyPose {
            chart,
            contact,
            centre,
            top,
            top_world: centre + r * top,
        }
    }

    /// The principal curvatures at latitude `v`: along the parallel,
    /// `h′/(ρL)`, and along the meridian, `κ` (the diagonal of `K`,
    /// docs/MATH.md §6). At a tip (`ρ → 0`, `h′ → 0`) the first is taken as
    /// its limit `h″/(ρ′L)`, which equals `κ` there (a tip is an umbilic).
    pub fn principal_curvatures(&self, v: f64) -> (f64, f64) {
        let m = self.meridian(v);
        let l = m.speed();
        let parallel = if m.rho[0].abs() > 1e-4 * self.size {
            m.h[1] / (m.rho[0] * l)
        } else {
            m.h[2] / (m.rho[1] * l)
        };
        (parallel, m.kappa())
    }

    /// World angular velocity when the contact point moves at `pdot`
    /// (horizontal; no spin): `ω = e_z × K_w ṗ`, with `K_w = R_ψ K R_ψ`
    /// the curvature form in world axes (docs/MATH.md §6, Proposition 1).
    pub fn angular_velocity(&self, v: f64, psi: f64, pdot: Vector2<f64>) -> Vector3<f64> {
        let (k1, k2) = self.principal_curvatures(v);
        let (s, c) = sin_cos(psi);
        // R_ψ = [[c, −s], [−s, −c]] (symmetric, its own inverse).
        let a = Vector2::new(c * pdot.x - s * pdot.y, -s * pdot.x - c * pdot.y);
        let b = Vector2::new(k1 * a.x, k2 * a.y);
        let w = Vector2::new(c * b.x - s * b.y, -s * b.x - c * b.y);
        Vector3::new(-w.y, w.x, 0.0)
    }
}

#[cfg(test)]
// Reference values from the platform's own libm: a second implementation.
#[allow(clippy::disallowed_methods)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn shapes() -> Vec<Shape> {
        let mut shapes = vec![Shape::Sphere { radius: 0.7 }];
        shapes.extend(crate::shape::test_bodies());
        shapes.extend([Shape::Profile {
            radii: vec![1.2, 1.1, 1.0, 0.95, 1.0, 1.1, 1.3],
        }]);
        shapes
    }

    #[test]
    fn sphere_forms_match_math_md() {
        // docs/MATH.md §6, sphere: L = r, τ = sin v, κ = 1/r, k = −cos v.
        let s = Surface::sphere(2.0).unwrap();
        let m = s.meridian(0.3);
        assert_relative_eq!(m.speed(), 2.0, epsilon = 1e-15);
        assert_relative_eq!(m.tau(), 0.3f64.sin(), epsilon = 1e-15);
        assert_relative_eq!(m.kappa(), 0.5, epsilon = 1e-15);
        assert_relative_eq!(m.k(), -0.3f64.cos(), epsilon = 1e-15);
    }

    #[test]
    fn spheroid_forms_match_math_md() {
        // docs/MATH.md §6, parametric latitude: L = √(a²S² + c²C²), κ = ac/L³,
        // τ = aS/L, k = −ac²C/L³.
        let (a, c, b) = (1.0, 2.0, 0.4f64);
        let s = Surface::new(&Shape::Spheroid {
            equatorial: a,
            polar: c,
        })
        .unwrap();
        let m = s.meridian(b);
        let l = (a * a * b.sin().powi(2) + c * c * b.cos().powi(2)).sqrt();
        assert_relative_eq!(m.speed(), l, epsilon = 1e-15);
        assert_relative_eq!(m.kappa(), a * c / l.powi(3), epsilon = 1e-15);
        assert_relative_eq!(m.tau(), a * b.sin() / l, epsilon = 1e-15);
        assert_relative_eq!(m.k(), -a * c * c * b.cos() / l.powi(3), epsilon = 1e-14);
    }

    #[test]
    fn derivatives_match_central_differences() {
        for shape in shapes() {
            let s = Surface::new(&shape).unwrap();
            for v in [-1.3, -0.4, 0.05, 0.9, 2.1, -2.5] {
                let h = 1e-5;
                let (p, m) = (s.meridian(v + h), s.meridian(v - h));
                let c = s.meridian(v);
                for d in 0..3 {
                    let fd_rho = (p.rho[d] - m.rho[d]) / (2.0 * h);
                    let fd_h = (p.h[d] - m.h[d]) / (2.0 * h);
                    assert!(
                        (fd_rho - c.rho[d + 1]).abs() < 1e-6,
                        "{shape:?} v={v} rho{d}"
                    );
                    assert!((fd_h - c.h[d + 1]).abs() < 1e-6, "{shape:?} v={v} h{d}");
                }
                let (rho, h0) = s.meridian_in(v);
                assert_relative_eq!(rho, c.rho[0], epsilon = 1e-14);
                assert_relative_eq!(h0, c.h[0], epsilon = 1e-14);
            }
        }
    }

    #[test]
    fn chart_round_trips() {
        for shape in shapes() {
            let s = Surface::new(&shape).unwrap();
            for (u, v, psi) in [(0.3, 0.2, -1.0), (-2.0, -1.2, 2.5), (1.0, 1.4, 0.1)] {
                let r = s.rotation_of(&ChartPoint { u, v, psi });
                assert!((r * r.transpose() - Matrix3::identity()).norm() < 1e-14);
                assert_relative_eq!(r.determinant(), 1.0, epsilon = 1e-14);
                // The contact normal points down.
                let n = r * s.normal(u, v);
                assert_relative_eq!(n, -Vector3::z(), epsilon = 1e-14);
                let back = s.chart_of(&r);
                assert_relative_eq!(back.u, u, epsilon = 1e-12);
                assert_relative_eq!(back.v, v, epsilon = 1e-12);
                assert_relative_eq!(back.psi, psi, epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn arc_length_matches_direct_quadrature() {
        for shape in shapes() {
            let s = Surface::new(&shape).unwrap();
            let speed = |v: f64| s.meridian(v).speed();
            for (a, b) in [
                (-1.2, 0.7),
                (0.1, 0.1001),
                (-FRAC_PI_2, FRAC_PI_2),
                (0.3, 4.0),
            ] {
                // Reference: many panels, broken at every multiple of π/24
                // (the spline knots of the test profile), where L′ kinks.
                let mut cuts = vec![a, b];
                let k = PI / 24.0;
                cuts.extend(((a / k).ceil() as i64..=(b / k).floor() as i64).map(|i| i as f64 * k));
                cuts.sort_by(f64::total_cmp);
                let direct: f64 = cuts
                    .windows(2)
                    .map(|w| {
                        let n = 50;
                        let d = (w[1] - w[0]) / n as f64;
                        (0..n)
                            .map(|i| {
                                gauss_legendre16(
                                    speed,
                                    w[0] + i as f64 * d,
                                    w[0] + (i + 1) as f64 * d,
                                )
                            })
                            .sum::<f64>()
                    })
                    .sum();
                assert!(
                    (s.meridian_length(a, b) - direct).abs() < 1e-13 * s.size,
                    "{shape:?} [{a}, {b}]: {} vs {direct}",
                    s.meridian_length(a, b)
                );
            }
            let v1 = s.advance_along_meridian(0.2, 1.7);
            assert_relative_eq!(s.meridian_length(0.2, v1), 1.7, epsilon = 1e-13);
        }
    }

    #[test]
    fn sphere_meridian_is_pi_r() {
        let s = Surface::sphere(1.5).unwrap();
        assert_relative_eq!(s.meridian_half_length(), 1.5 * PI, epsilon = 1e-14);
        assert_relative_eq!(s.meridian_length(0.0, 10.0), 15.0, epsilon = 1e-13);
    }

    #[test]
    fn developable_and_nonconvex_shapes_are_rejected_for_planning() {
        let cyl = Shape::Cylinder {
            radius: 1.0,
            height: 2.0,
        };
        let e = Surface::new(&cyl).unwrap_err();
        assert!(e.to_string().contains("cannot be steered"), "{e}");
        assert!(Surface::analysable(&cyl).is_ok());
        // A dented profile: r dips sharply at the equator.
        let dent = Shape::Profile {
            radii: vec![1.0, 1.0, 1.0, 0.6, 1.0, 1.0, 1.0],
        };
        let e = Surface::new(&dent).unwrap_err();
        assert!(matches!(e, ShapeError::NotConvex { .. }), "{e}");
        assert!(Surface::analysable(&dent).is_ok());
        let flat = Shape::Spheroid {
            equatorial: 1.0,
            polar: 0.01,
        };
        assert!(matches!(
            Surface::new(&flat).unwrap_err(),
            ShapeError::Aspect { .. }
        ));
    }

    /// Regression: a tolerance below the rounding floor refined the table
    /// to its cap (16k panels, 18 ms to build, cache misses in the solver).
    #[test]
    fn arc_tables_stay_small() {
        for (a, c) in [(1.0, 2.0), (1.0, 0.5), (1.0, 1.0), (1.0, 10.0), (1.0, 0.1)] {
            let shape = Shape::Spheroid {
                equatorial: a,
                polar: c,
            };
            let surf = Surface::new(&shape).unwrap();
            let panels = surf.arc.as_ref().unwrap().nodes.len() - 1;
            assert!(panels <= 1024, "{c}: {panels} panels");
        }
    }
}
