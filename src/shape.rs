//! The rolling body as its users describe it: [`Shape`], the JSON-facing
//! description with a `kind` and its dimensions, and the checks that its
//! numbers are in range. The geometry built from it is [`crate::Surface`].

use crate::config::{MAX_RADIUS, MIN_RADIUS};
use crate::numeric::Short;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A body shape as JSON, `{"kind": …, …}`; lengths in world units.
/// Written by serde; read (`str::parse`, or as a request's `shape`) by the
/// request reader, which names the field that is wrong.
///
/// ```
/// use plateball::{Shape, ShapeKind};
/// let s: Shape = r#"{"kind":"spheroid","equatorial":1,"polar":2}"#.parse().unwrap();
/// assert_eq!(s.kind(), ShapeKind::Spheroid);
/// assert!(s.validate().is_ok());
/// assert_eq!(serde_json::to_string(&s).unwrap(), r#"{"kind":"spheroid","equatorial":1.0,"polar":2.0}"#);
/// // A field another kind uses is an error that names it.
/// let e = r#"{"kind":"sphere","radius":1,"polar":2}"#.parse::<Shape>().unwrap_err();
/// assert_eq!(e.to_string(), "shape: a sphere has no field `polar` (its fields: radius)");
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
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

/// The kinds of [`Shape`], as they are named in JSON.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ShapeKind {
    /// [`Shape::Sphere`].
    Sphere,
    /// [`Shape::Spheroid`].
    Spheroid,
    /// [`Shape::Egg`].
    Egg,
    /// [`Shape::Cylinder`].
    Cylinder,
    /// [`Shape::Cone`].
    Cone,
    /// [`Shape::Profile`].
    Profile,
}

impl ShapeKind {
    /// Every kind, in the order the documentation lists them.
    pub const ALL: [ShapeKind; 6] = [
        ShapeKind::Sphere,
        ShapeKind::Spheroid,
        ShapeKind::Egg,
        ShapeKind::Cylinder,
        ShapeKind::Cone,
        ShapeKind::Profile,
    ];

    /// The JSON name, e.g. `"spheroid"`.
    pub fn name(self) -> &'static str {
        match self {
            ShapeKind::Sphere => "sphere",
            ShapeKind::Spheroid => "spheroid",
            ShapeKind::Egg => "egg",
            ShapeKind::Cylinder => "cylinder",
            ShapeKind::Cone => "cone",
            ShapeKind::Profile => "profile",
        }
    }

    /// The kind named `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The JSON fields of this kind besides `kind`, in their documented order.
    pub fn fields(self) -> &'static [&'static str] {
        match self {
            ShapeKind::Sphere => &["radius"],
            ShapeKind::Spheroid => &["equatorial", "polar"],
            ShapeKind::Egg => &["equatorial", "polar", "taper"],
            ShapeKind::Cylinder | ShapeKind::Cone => &["radius", "height"],
            ShapeKind::Profile => &["radii"],
        }
    }
}

impl Shape {
    /// Which kind of shape this is.
    pub fn kind(&self) -> ShapeKind {
        match self {
            Shape::Sphere { .. } => ShapeKind::Sphere,
            Shape::Spheroid { .. } => ShapeKind::Spheroid,
            Shape::Egg { .. } => ShapeKind::Egg,
            Shape::Cylinder { .. } => ShapeKind::Cylinder,
            Shape::Cone { .. } => ShapeKind::Cone,
            Shape::Profile { .. } => ShapeKind::Profile,
        }
    }

    /// Checks that every dimension is in range: lengths in
    /// `[MIN_RADIUS, MAX_RADIUS]`, axis ratios within [`MAX_ASPECT`], the
    /// taper within [`MAX_TAPER`], and 3 to [`MAX_PROFILE_SAMPLES`] radii.
    /// Convexity is a property of the surface ([`crate::Surface::new`]).
    pub fn validate(&self) -> Result<(), ShapeError> {
        match self {
            Shape::Sphere { radius } => {
                length("radius", *radius)?;
            }
            Shape::Spheroid { equatorial, polar } => {
                aspect(length("equatorial", *equatorial)?, length("polar", *polar)?)?;
            }
            Shape::Egg {
                equatorial,
                polar,
                taper,
            } => {
                aspect(length("equatorial", *equatorial)?, length("polar", *polar)?)?;
                if !(taper.is_finite() && (0.0..=MAX_TAPER).contains(taper)) {
                    return Err(ShapeError::Taper { value: *taper });
                }
            }
            Shape::Cylinder { radius, height } | Shape::Cone { radius, height } => {
                length("radius", *radius)?;
                length("height", *height)?;
            }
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
            }
        }
        Ok(())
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
    #[error("shape.{field}: must be a finite number in [1e-12, 1e12], got {}", Short(*.value))]
    Length {
        /// Field name.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// The axis ratio is too extreme.
    #[error("shape: axis ratio {} is outside [1/{MAX_ASPECT}, {MAX_ASPECT}]", Short(*.ratio))]
    Aspect {
        /// `polar / equatorial`.
        ratio: f64,
    },
    /// The egg's taper is out of range.
    #[error("shape.taper: must be in [0, {MAX_TAPER}], got {}", Short(*.value))]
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
         (relative curvature {}); planning needs κ > 0 everywhere, \
         the controllability analysis accepts it",
        Short(*.curvature)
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

/// The analytic bodies the unit tests share: a prolate and an oblate
/// spheroid and an egg, each of size 1.
#[cfg(test)]
pub(crate) fn test_bodies() -> [Shape; 3] {
    [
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
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kind_names_round_trip() {
        for k in ShapeKind::ALL {
            assert_eq!(ShapeKind::from_name(k.name()), Some(k));
            let json = serde_json::to_string(&k).unwrap();
            assert_eq!(json, format!("\"{}\"", k.name()));
        }
    }

    #[test]
    fn out_of_range_dimensions_name_their_field() {
        let bad = [
            (Shape::Sphere { radius: -1.0 }, "shape.radius"),
            (
                Shape::Egg {
                    equatorial: 1.0,
                    polar: 1.0,
                    taper: 0.5,
                },
                "shape.taper",
            ),
            (Shape::Profile { radii: vec![1.0] }, "shape.radii"),
            (
                Shape::Spheroid {
                    equatorial: 1.0,
                    polar: 0.01,
                },
                "axis ratio",
            ),
        ];
        for (shape, field) in bad {
            let e = shape.validate().unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        }
    }
}
