//! Surfaces of revolution rolling on a plane (MATH.md §6); the sphere is one.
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
//! parameter `v ∈ [−π/2, π/2]` from the south tip to the north tip, extended
//! to all of ℝ by reflection through the tips (`(u, π/2 + t) ≡ (u + π, π/2 − t)`,
//! MATH.md §3), so that the flows stay exact across the poles. Cylinders and
//! cones are open patches, kept for the controllability analysis: their
//! `κ ≡ 0`, so they cannot be planned for.

use crate::config::{MAX_RADIUS, MIN_RADIUS};
use crate::jet::Real;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use thiserror::Error;

/// A body shape as JSON, `{"kind": …, …}`; lengths in world units.
///
/// Read through a flat struct ([`ShapeDoc`]): serde's internally tagged
/// enums buffer their input and cost ~25 KB of wasm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", try_from = "ShapeDoc")]
pub enum Shape {
    /// A ball of radius `radius`.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// An ellipsoid of revolution: semi-axes `equatorial` (x, y) and
    /// `polar` (the symmetry axis); prolate if `polar > equatorial`.
    /// Meridian in the parametric latitude `β`: `ρ = a cos β`, `h = c sin β`.
    Spheroid {
        /// Equatorial semi-axis `a`.
        equatorial: f64,
        /// Polar semi-axis `c`.
        polar: f64,
    },
    /// An egg: `ρ = a cos t (1 + e sin t)`, `h = c sin t`, blunt end up for
    /// `taper = e > 0`. Strict convexity is checked.
    Egg {
        /// Equatorial scale `a`.
        equatorial: f64,
        /// Polar semi-axis `c`.
        polar: f64,
        /// Taper `e` in `[0, 0.45]`.
        taper: f64,
    },
    /// A right circular cylinder; only its lateral surface is modelled.
    /// Not controllable (`κ ≡ 0`).
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length along the axis.
        height: f64,
    },
    /// A right circular cone, base `radius`, apex `height` above the base;
    /// only its lateral surface is modelled. Not controllable (`κ ≡ 0`).
    Cone {
        /// Base radius.
        radius: f64,
        /// Height of the apex above the base.
        height: f64,
    },
    /// A user meridian: distances `r(θ)` from the body origin at equally
    /// spaced polar angles `θ` from −90° (south tip) to +90° (north tip),
    /// joined by the C² cubic spline in `θ` with `r′ = 0` at both tips (so
    /// that the surface is smooth there). `ρ = r cos θ`, `h = r sin θ`;
    /// `ρ′`, `ρ″`, `ρ‴` are the spline's exact derivatives.
    Profile {
        /// At least 3 and at most [`MAX_PROFILE_SAMPLES`] radii `> 0`.
        radii: Vec<f64>,
    },
}

/// The JSON form of a [`Shape`] as read: `kind` plus the fields of that
/// kind; a field another kind uses, or an unknown one, is an error.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShapeDoc {
    kind: String,
    radius: Option<f64>,
    equatorial: Option<f64>,
    polar: Option<f64>,
    taper: Option<f64>,
    height: Option<f64>,
    radii: Option<Vec<f64>>,
}

impl TryFrom<ShapeDoc> for Shape {
    type Error = String;

    fn try_from(d: ShapeDoc) -> Result<Self, String> {
        let given = [
            ("radius", d.radius.is_some()),
            ("equatorial", d.equatorial.is_some()),
            ("polar", d.polar.is_some()),
            ("taper", d.taper.is_some()),
            ("height", d.height.is_some()),
            ("radii", d.radii.is_some()),
        ];
        let wants: &[&str] = match d.kind.as_str() {
            "sphere" => &["radius"],
            "spheroid" => &["equatorial", "polar"],
            "egg" => &["equatorial", "polar", "taper"],
            "cylinder" | "cone" => &["radius", "height"],
            "profile" => &["radii"],
            other => {
                return Err(format!(
                "unknown kind {other:?}, expected sphere, spheroid, egg, cylinder, cone or profile"
            ))
            }
        };
        let a = if d.kind == "egg" { "an" } else { "a" };
        for (name, present) in given {
            if present != wants.contains(&name) {
                let need = wants.join(", ");
                return Err(if present {
                    format!("{a} {} has no field `{name}` (its fields: {need})", d.kind)
                } else {
                    format!("{a} {} needs `{name}` (its fields: {need})", d.kind)
                });
            }
        }
        let v = |x: Option<f64>| x.unwrap_or(f64::NAN);
        Ok(match d.kind.as_str() {
            "sphere" => Shape::Sphere {
                radius: v(d.radius),
            },
            "spheroid" => Shape::Spheroid {
                equatorial: v(d.equatorial),
                polar: v(d.polar),
            },
            "egg" => Shape::Egg {
                equatorial: v(d.equatorial),
                polar: v(d.polar),
                taper: v(d.taper),
            },
            "cylinder" => Shape::Cylinder {
                radius: v(d.radius),
                height: v(d.height),
            },
            "cone" => Shape::Cone {
                radius: v(d.radius),
                height: v(d.height),
            },
            _ => Shape::Profile {
                radii: d.radii.unwrap_or_default(),
            },
        })
    }
}

/// Most samples of a [`Shape::Profile`].
pub const MAX_PROFILE_SAMPLES: usize = 257;
/// Largest axis ratio of spheroids and eggs (either way).
pub const MAX_ASPECT: f64 = 10.0;
/// Largest egg taper.
pub const MAX_TAPER: f64 = 0.45;
/// Smallest relative curvature `κ·size` a plannable body must keep.
pub const MIN_RELATIVE_CURVATURE: f64 = 1e-6;

/// Why a shape cannot be used.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ShapeError {
    /// A length is not a finite number in the accepted range.
    #[error("shape.{field}: must be a finite number in [{MIN_RADIUS}, {MAX_RADIUS}], got {value}")]
    Length {
        /// Field name.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// The axis ratio is too extreme.
    #[error("shape: axis ratio {ratio} is outside [1/{MAX_ASPECT}, {MAX_ASPECT}]")]
    Aspect {
        /// `polar / equatorial`.
        ratio: f64,
    },
    /// The egg's taper is out of range.
    #[error("shape.taper: must be in [0, {MAX_TAPER}], got {value}")]
    Taper {
        /// The value given.
        value: f64,
    },
    /// A profile has too few or too many samples.
    #[error("shape.radii: needs 3 to {MAX_PROFILE_SAMPLES} samples, got {count}")]
    SampleCount {
        /// Samples given.
        count: usize,
    },
    /// The profile is not strictly convex (or not a simple meridian) near a
    /// latitude: the planner needs `κ > 0`; `plateball lie` accepts it.
    #[error(
        "shape: the meridian is not strictly convex near latitude {latitude_deg}° \
         (relative curvature {curvature}); planning needs κ > 0 everywhere, \
         the controllability analysis accepts it"
    )]
    NotConvex {
        /// Where, in degrees of the profile parameter.
        latitude_deg: f64,
        /// `κ · size` there.
        curvature: f64,
    },
    /// A developable body (cylinder, cone): Proposition 1's feedback needs
    /// an invertible curvature form, and `[g₁, g₂] ≡ 0`.
    #[error(
        "shape: a {kind} cannot be steered: its curvature form is singular (κ = 0 along \
         its generators), so [g1, g2] = 0, the growth vector is [2, 2] and the reachable \
         set is two-dimensional"
    )]
    NotControllable {
        /// `cylinder` or `cone`.
        kind: &'static str,
    },
}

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
        (self.rho[1] * self.h[2] - self.h[1] * self.rho[2]) / self.speed().powi(3)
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
enum Profile {
    Spheroid { a: f64, c: f64 },
    Egg { a: f64, c: f64, e: f64 },
    Polar(PolarSpline),
    Cylinder { r: f64, half: f64 },
    Cone { r: f64, height: f64 },
}

/// A validated surface of revolution with its arc-length table.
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

fn length(field: &'static str, value: f64) -> Result<f64, ShapeError> {
    if value.is_finite() && (MIN_RADIUS..=MAX_RADIUS).contains(&value) {
        Ok(value)
    } else {
        Err(ShapeError::Length { field, value })
    }
}

fn aspect(a: f64, c: f64) -> Result<(), ShapeError> {
    let ratio = c / a;
    // A few ulps of slack: `0.1 * a` as the polar axis must pass.
    let slack = 1.0 + 1e-12;
    if (1.0 / (MAX_ASPECT * slack)..=MAX_ASPECT * slack).contains(&ratio) {
        Ok(())
    } else {
        Err(ShapeError::Aspect { ratio })
    }
}

impl Surface {
    /// A surface the planner can use: closed and strictly convex. Cylinders
    /// and cones are rejected with [`ShapeError::NotControllable`].
    pub fn new(shape: &Shape) -> Result<Self, ShapeError> {
        let mut s = Self::analysable(shape)?;
        match shape {
            Shape::Cylinder { .. } => Err(ShapeError::NotControllable { kind: "cylinder" }),
            Shape::Cone { .. } => Err(ShapeError::NotControllable { kind: "cone" }),
            _ => {
                s.check_convex()?;
                s.arc = Some(ArcTable::build(&s));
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
        let profile = match shape {
            Shape::Sphere { radius } => {
                let r = length("radius", *radius)?;
                Profile::Spheroid { a: r, c: r }
            }
            Shape::Spheroid { equatorial, polar } => {
                let (a, c) = (length("equatorial", *equatorial)?, length("polar", *polar)?);
                aspect(a, c)?;
                Profile::Spheroid { a, c }
            }
            Shape::Egg {
                equatorial,
                polar,
                taper,
            } => {
                let (a, c) = (length("equatorial", *equatorial)?, length("polar", *polar)?);
                aspect(a, c)?;
                if !(taper.is_finite() && (0.0..=MAX_TAPER).contains(taper)) {
                    return Err(ShapeError::Taper { value: *taper });
                }
                Profile::Egg { a, c, e: *taper }
            }
            Shape::Cylinder { radius, height } => Profile::Cylinder {
                r: length("radius", *radius)?,
                half: 0.5 * length("height", *height)?,
            },
            Shape::Cone { radius, height } => Profile::Cone {
                r: length("radius", *radius)?,
                height: length("height", *height)?,
            },
            Shape::Profile { radii } => {
                if !(3..=MAX_PROFILE_SAMPLES).contains(&radii.len()) {
                    return Err(ShapeError::SampleCount { count: radii.len() });
                }
                for &r in radii {
                    length("radii", r)?;
                }
                let largest = radii.iter().fold(0.0f64, |m, &r| m.max(r));
                let smallest = radii.iter().fold(f64::INFINITY, |m, &r| m.min(r));
                aspect(largest, smallest)?;
                Profile::Polar(PolarSpline::new(radii))
            }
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
        match &self.profile {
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
    pub fn meridian(&self, v: f64) -> Meridian {
        match &self.profile {
            Profile::Spheroid { a, c } => {
                let (s, co) = v.sin_cos();
                Meridian {
                    rho: [a * co, -a * s, -a * co, a * s],
                    h: [c * s, c * co, -c * s, -c * co],
                }
            }
            Profile::Egg { a, c, e } => {
                let (s, co) = v.sin_cos();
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
                let (s, c) = v.sin_cos();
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
        (-m.rho[1]).atan2(m.h[1])
    }

    /// The parameter `v ∈ [−π/2, π/2]` whose normal has elevation `el`
    /// (the inverse Gauss map of a closed strictly convex body; the normal
    /// elevation grows with `v` at rate `κL > 0`).
    pub fn latitude_of_elevation(&self, el: f64) -> f64 {
        let el = el.clamp(-FRAC_PI_2, FRAC_PI_2);
        if let Profile::Spheroid { a, c } = self.profile {
            // tan el = (a/c) tan β (MATH.md §6).
            let (s, co) = el.sin_cos();
            return (c * s).atan2(a * co);
        }
        let (mut lo, mut hi) = (-FRAC_PI_2, FRAC_PI_2);
        let mut v = el;
        for _ in 0..100 {
            let m = self.meridian(v);
            let f = (-m.rho[1]).atan2(m.h[1]) - el;
            if f.abs() < 1e-15 {
                break;
            }
            if f > 0.0 {
                hi = v;
            } else {
                lo = v;
            }
            let slope = m.kappa() * m.speed();
            let next = v - f / slope;
            v = if next > lo && next < hi && slope > 0.0 {
                next
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo < 1e-15 {
                break;
            }
        }
        v
    }

    /// Body point `f(u, v)`.
    pub fn point(&self, u: f64, v: f64) -> Vector3<f64> {
        let (rho, h) = self.meridian_in(v);
        let (su, cu) = u.sin_cos();
        Vector3::new(rho * cu, rho * su, h)
    }

    /// Outward unit normal at `(u, v)`.
    pub fn normal(&self, u: f64, v: f64) -> Vector3<f64> {
        let m = self.meridian(v);
        let l = m.speed();
        let (su, cu) = u.sin_cos();
        Vector3::new(m.h[1] * cu, m.h[1] * su, -m.rho[1]) / l
    }

    /// The Gauss frame `[x_o, y_o, n]` (columns) at `(u, v)`.
    pub fn frame(&self, u: f64, v: f64) -> Matrix3<f64> {
        let m = self.meridian(v);
        let l = m.speed();
        let (su, cu) = u.sin_cos();
        let xo = Vector3::new(-su, cu, 0.0);
        let yo = Vector3::new(m.rho[1] * cu, m.rho[1] * su, m.h[1]) / l;
        let n = Vector3::new(m.h[1] * cu, m.h[1] * su, -m.rho[1]) / l;
        Matrix3::from_columns(&[xo, yo, n])
    }

    /// Contact coordinates `(u, v, ψ)` of orientation `r` (body → world):
    /// the contact is the body point whose normal is `−Rᵀe_z`, and `ψ` is
    /// the clockwise heading of `R x_o` (MATH.md §3, §6). At a tip `u = 0`.
    pub fn chart_of(&self, r: &Matrix3<f64>) -> (f64, f64, f64) {
        let n = -r.row(2).transpose();
        let horizontal = n.x.hypot(n.y);
        let u = if horizontal > 0.0 {
            n.y.atan2(n.x)
        } else {
            0.0
        };
        let v = self.latitude_of_elevation(n.z.atan2(horizontal));
        let (su, cu) = u.sin_cos();
        let a = r * Vector3::new(-su, cu, 0.0);
        (u, v, (-a.y).atan2(a.x))
    }

    /// Orientation of chart point `(u, v, ψ)`: `R = W(ψ) [x_o y_o n]ᵀ`.
    pub fn rotation_of(&self, u: f64, v: f64, psi: f64) -> Matrix3<f64> {
        let (sp, cp) = psi.sin_cos();
        let w = Matrix3::new(cp, -sp, 0.0, -sp, -cp, 0.0, 0.0, 0.0, -1.0);
        w * self.frame(u, v).transpose()
    }

    /// The unit quaternion of chart point `(u, v, ψ)`. Closed-form
    /// (Shepperd) conversion: nalgebra's `UnitQuaternion::from_matrix` is
    /// iterative from the identity and returns the identity for half turns
    /// (regression: a spheroid rolled off its tip stayed on it).
    pub fn quaternion_of(&self, u: f64, v: f64, psi: f64) -> UnitQuaternion<f64> {
        let r = Rotation3::from_matrix_unchecked(self.rotation_of(u, v, psi));
        UnitQuaternion::from_rotation_matrix(&r)
    }

    /// Signed meridian length `∫_{v₀}^{v₁} L dv`.
    pub fn meridian_length(&self, v0: f64, v1: f64) -> f64 {
        match (&self.arc, &self.profile) {
            (_, Profile::Cylinder { half, .. }) => half * (v1 - v0),
            (_, Profile::Cone { r, height }) => r.hypot(*height) * (v1 - v0),
            (Some(arc), _) => arc.length_to(v1) - arc.length_to(v0),
            // A surface built for analysis only: direct quadrature.
            (None, _) => {
                let n = ((v1 - v0).abs() / 0.05).ceil().max(1.0) as usize;
                let w = (v1 - v0) / n as f64;
                let speed = |v: f64| self.meridian(v).speed();
                (0..n)
                    .map(|i| gauss_legendre(speed, v0 + i as f64 * w, v0 + (i + 1) as f64 * w))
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
        let mut v = 0.5 * (lo + hi);
        for _ in 0..200 {
            let fv = f(v);
            if fv == 0.0 {
                return v;
            }
            if fv < 0.0 {
                lo = v;
            } else {
                hi = v;
            }
            let next = v - fv / self.meridian(v).speed();
            let next = if next > lo && next < hi {
                next
            } else {
                0.5 * (lo + hi)
            };
            if (next - v).abs() <= 4.0 * f64::EPSILON * (1.0 + v.abs())
                || hi - lo <= 4.0 * f64::EPSILON * (1.0 + v.abs())
            {
                return next;
            }
            v = next;
        }
        v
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

/// The clamped C² cubic spline `r(θ)` of a user profile.
#[derive(Debug, Clone, PartialEq)]
struct PolarSpline {
    radii: Vec<f64>,
    /// Second derivatives at the knots.
    second: Vec<f64>,
    step: f64,
}

impl PolarSpline {
    fn new(radii: &[f64]) -> Self {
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

    fn samples(&self) -> usize {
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
    fn radius(&self, v: f64) -> [f64; 4] {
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
    fn radius_in<T: Real>(&self, v: T) -> T {
        let (theta, sign) = reflect(v.value());
        let (i, t0) = self.locate(theta);
        let [c0, c1, c2, c3] = self.coefficients(i);
        // Local offset as a jet: t = t₀ + sign·(v − v₀).
        let t = (v - T::constant(v.value())).scale(sign) + T::constant(t0);
        T::constant(c0) + t * (T::constant(c1) + t * (T::constant(c2) + t.scale(c3)))
    }
}

/// Meridian arc length `S(v) = ∫_{−π/2}^{v} L` on `[−π/2, π/2]`, as quintic
/// Hermite pieces (`S`, `S′ = L`, `S″ = L′` at each node) on equal panels,
/// doubled until every panel matches 16-point Gauss–Legendre to ~1e-15 of
/// the body size (equal panels: a lookup is one division, no search). For a
/// user profile the panels subdivide the spline intervals, where `L″` jumps.
#[derive(Debug, Clone, PartialEq)]
struct ArcTable {
    nodes: Vec<[f64; 4]>,
    /// Panel width.
    width: f64,
    half: f64,
}

/// Nodes `±x` and weights of 16-point Gauss–Legendre on `[−1, 1]`.
pub(crate) const GL16: [(f64, f64); 8] = [
    (0.095_012_509_837_637_44, 0.189_450_610_455_068_5),
    (0.281_603_550_779_258_9, 0.182_603_415_044_923_6),
    (0.458_016_777_657_227_4, 0.169_156_519_395_002_5),
    (0.617_876_244_402_643_7, 0.149_595_988_816_576_7),
    (0.755_404_408_355_003, 0.124_628_971_255_533_9),
    (0.865_631_202_387_831_7, 0.095_158_511_682_492_78),
    (0.944_575_023_073_232_6, 0.062_253_523_938_647_89),
    (0.989_400_934_991_649_9, 0.027_152_459_411_754_1),
];

fn gauss_legendre(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    GL16.iter()
        .map(|&(x, w)| w * (f(mid - half * x) + f(mid + half * x)))
        .sum::<f64>()
        * half
}

/// Quintic Hermite interpolation on `[a, b]` from `(S, S′, S″)` at both ends.
fn hermite(a: &[f64; 4], b: &[f64; 4], v: f64) -> f64 {
    let h = b[0] - a[0];
    let t = (v - a[0]) / h;
    let (t2, t3) = (t * t, t * t * t);
    let (t4, t5) = (t3 * t, t3 * t2);
    let h0 = 1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5;
    let h1 = t - 6.0 * t3 + 8.0 * t4 - 3.0 * t5;
    let h2 = 0.5 * (t2 - 3.0 * t3 + 3.0 * t4 - t5);
    let h3 = 0.5 * (t3 - 2.0 * t4 + t5);
    let h4 = -4.0 * t3 + 7.0 * t4 - 3.0 * t5;
    let h5 = 10.0 * t3 - 15.0 * t4 + 6.0 * t5;
    h0 * a[1] + h * (h1 * a[2] + h4 * b[2]) + h * h * (h2 * a[3] + h3 * b[3]) + h5 * b[1]
}

impl ArcTable {
    fn build(s: &Surface) -> Self {
        let speed = |v: f64| s.meridian(v).speed();
        let node = |v: f64, length: f64| {
            let m = s.meridian(v);
            [v, length, m.speed(), m.speed_prime()]
        };
        // Spline knots must fall on panel edges: start from their count.
        let mut panels = match &s.profile {
            Profile::Polar(sp) => sp.samples() - 1,
            _ => 16,
        };
        // ~20 ulps of the meridian's length: the floor that rounding in the
        // sums themselves sets.
        let rough = gauss_legendre(speed, -FRAC_PI_2, 0.0) + gauss_legendre(speed, 0.0, FRAC_PI_2);
        let tolerance = 4e-15 * rough.max(1e-300);
        loop {
            let width = PI / panels as f64;
            let mut nodes = Vec::with_capacity(panels + 1);
            nodes.push(node(-FRAC_PI_2, 0.0));
            let mut worst: f64 = 0.0;
            for i in 0..panels {
                let (a, b) = (
                    -FRAC_PI_2 + i as f64 * width,
                    -FRAC_PI_2 + (i + 1) as f64 * width,
                );
                let last = nodes[i];
                let mid = 0.5 * (a + b);
                let (left, right) = (gauss_legendre(speed, a, mid), gauss_legendre(speed, mid, b));
                let whole = gauss_legendre(speed, a, b);
                let end = node(b, last[1] + left + right);
                let guess = hermite(&last, &end, mid) - last[1];
                worst = worst
                    .max((guess - left).abs())
                    .max((whole - left - right).abs());
                nodes.push(end);
            }
            if worst <= tolerance || panels >= 1 << 12 {
                let half = nodes[panels][1];
                return Self { nodes, width, half };
            }
            panels *= 2;
        }
    }

    /// `S(v)` on `[−π/2, π/2]`.
    fn base(&self, v: f64) -> f64 {
        let last = self.nodes.len() - 2;
        let i = (((v + FRAC_PI_2) / self.width).floor().max(0.0) as usize).min(last);
        hermite(&self.nodes[i], &self.nodes[i + 1], v)
    }

    /// `S(v)` for any real `v`: period `2π` adds two meridians; beyond a tip
    /// the meridian is run back on the other side.
    fn length_to(&self, v: f64) -> f64 {
        let periods = ((v + FRAC_PI_2) / TAU).floor();
        let w = v - periods * TAU;
        let within = if w <= FRAC_PI_2 {
            self.base(w)
        } else {
            2.0 * self.half - self.base(PI - w)
        };
        periods * 2.0 * self.half + within
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn shapes() -> Vec<Shape> {
        vec![
            Shape::Sphere { radius: 0.7 },
            Shape::Spheroid {
                equatorial: 1.0,
                polar: 2.0,
            },
            Shape::Spheroid {
                equatorial: 1.0,
                polar: 0.5,
            },
            Shape::Egg {
                equatorial: 1.0,
                polar: 1.3,
                taper: 0.2,
            },
            Shape::Profile {
                radii: vec![1.2, 1.1, 1.0, 0.95, 1.0, 1.1, 1.3],
            },
        ]
    }

    #[test]
    fn sphere_forms_match_math_md() {
        // MATH.md §6, sphere: L = r, τ = sin v, κ = 1/r, k = −cos v.
        let s = Surface::sphere(2.0).unwrap();
        let m = s.meridian(0.3);
        assert_relative_eq!(m.speed(), 2.0, epsilon = 1e-15);
        assert_relative_eq!(m.tau(), 0.3f64.sin(), epsilon = 1e-15);
        assert_relative_eq!(m.kappa(), 0.5, epsilon = 1e-15);
        assert_relative_eq!(m.k(), -0.3f64.cos(), epsilon = 1e-15);
    }

    #[test]
    fn spheroid_forms_match_math_md() {
        // MATH.md §6, parametric latitude: L = √(a²S² + c²C²), κ = ac/L³,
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
                let r = s.rotation_of(u, v, psi);
                assert!((r * r.transpose() - Matrix3::identity()).norm() < 1e-14);
                assert_relative_eq!(r.determinant(), 1.0, epsilon = 1e-14);
                // The contact normal points down.
                let n = r * s.normal(u, v);
                assert_relative_eq!(n, -Vector3::z(), epsilon = 1e-14);
                let (u2, v2, p2) = s.chart_of(&r);
                assert_relative_eq!(u2, u, epsilon = 1e-12);
                assert_relative_eq!(v2, v, epsilon = 1e-12);
                assert_relative_eq!(p2, psi, epsilon = 1e-12);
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
                                gauss_legendre(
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

    #[test]
    fn shape_json_is_tagged_by_kind() {
        let s: Shape =
            serde_json::from_str(r#"{"kind":"spheroid","equatorial":1,"polar":2}"#).unwrap();
        assert_eq!(
            s,
            Shape::Spheroid {
                equatorial: 1.0,
                polar: 2.0
            }
        );
        let e = serde_json::from_str::<Shape>(r#"{"kind":"sphere","radius":1,"r":2}"#);
        assert!(e.is_err());
    }
}
#[cfg(test)]
mod table_size {
    /// Regression: a tolerance below the rounding floor refined the table
    /// to its cap (16k panels, 18 ms to build, cache misses in the solver).
    #[test]
    fn arc_tables_stay_small() {
        for (a, c) in [(1.0, 2.0), (1.0, 0.5), (1.0, 1.0), (1.0, 10.0), (1.0, 0.1)] {
            let shape = super::Shape::Spheroid {
                equatorial: a,
                polar: c,
            };
            let surf = super::Surface::new(&shape).unwrap();
            let panels = surf.arc.as_ref().unwrap().nodes.len() - 1;
            assert!(panels <= 1024, "{c}: {panels} panels");
        }
    }
}
