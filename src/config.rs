//! Configurations of the ball on R² × SO(3) and distances between them.
//!
//! Conventions (docs/MATH.md §1): the lower plate is `z = 0`, `e_z` points up, the
//! ball's centre is at `(x, y, r)`, and the orientation maps body coordinates
//! to world coordinates (a body point `p_b` sits at `c + R p_b`).

use crate::numeric::Short;
use nalgebra::{Quaternion, UnitQuaternion, Vector2, Vector3};
use thiserror::Error;

/// How far a quaternion's norm may be from 1 before it is rejected rather
/// than silently normalised.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;

/// Invalid numbers in a configuration or a radius.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum InputError {
    /// A number is NaN or infinite; `field` names where it was found.
    #[error("{field}: not a finite number")]
    NonFinite {
        /// Where the number was found, e.g. `goal.position`.
        field: String,
    },
    /// A quaternion whose norm is off from 1 by more than
    /// [`QUATERNION_NORM_TOLERANCE`]; within that it is normalised silently.
    #[error(
        "{field}: quaternion norm {} is not 1 (tolerance {})",
        Short(*.norm),
        Short(QUATERNION_NORM_TOLERANCE)
    )]
    QuaternionNorm {
        /// Where the quaternion was found, e.g. `start.orientation`.
        field: String,
        /// Its Euclidean norm.
        norm: f64,
    },
    /// A number is finite but too large to plan with in double precision.
    #[error(
        "{field}: more than {} radii from the origin ({} radii)",
        Short(*.limit),
        Short(*.value)
    )]
    OutOfRange {
        /// Where the number was found.
        field: String,
        /// Its size, in radii.
        value: f64,
        /// The largest size accepted, in radii.
        limit: f64,
    },
    /// The ball radius is not a number in `[MIN_RADIUS, MAX_RADIUS]`.
    #[error("radius: must be a number in [1e-12, 1e12], got {}", Short(*.0))]
    Radius(f64),
}

/// The ball's state: centre position on the plate and orientation.
///
/// The radius is not part of it: it belongs to the ball and is carried by
/// [`crate::Maneuver`] and [`crate::PlanRequest`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Configuration {
    /// Centre (equivalently, contact point) on the lower plate, world units.
    pub position: Vector2<f64>,
    /// Rotation body → world.
    pub orientation: UnitQuaternion<f64>,
}

impl Configuration {
    /// The identity orientation at the origin.
    pub fn identity() -> Self {
        Self {
            position: Vector2::zeros(),
            orientation: UnitQuaternion::identity(),
        }
    }

    /// Builds a configuration from `[x, y]` and a quaternion `[w, x, y, z]`,
    /// validating both. `field` prefixes error messages (e.g. `"goal"`).
    pub fn from_arrays(
        position: [f64; 2],
        orientation: [f64; 4],
        field: &str,
    ) -> Result<Self, InputError> {
        if position.iter().any(|c| !c.is_finite()) {
            return Err(InputError::NonFinite {
                field: format!("{field}.position"),
            });
        }
        Ok(Self {
            position: Vector2::from(position),
            orientation: unit_quaternion(orientation, &format!("{field}.orientation"))?,
        })
    }

    /// The quaternion as `[w, x, y, z]`.
    pub fn orientation_array(&self) -> [f64; 4] {
        let q = self.orientation.quaternion();
        [q.w, q.i, q.j, q.k]
    }

    /// Euclidean distance between the centres, world units.
    pub fn position_distance(&self, other: &Self) -> f64 {
        (self.position - other.position).norm()
    }

    /// Rotation angle of `R_selfᵀ R_other`, in `[0, π]` rad.
    pub fn rotation_distance(&self, other: &Self) -> f64 {
        self.orientation.angle_to(&other.orientation)
    }

    /// Direction of the contact point in body coordinates, `n_b = −Rᵀ e_z`.
    pub fn contact_direction(&self) -> Vector3<f64> {
        -(self.orientation.inverse() * Vector3::z())
    }
}

/// Validates a quaternion `[w, x, y, z]`: finite, norm within
/// [`QUATERNION_NORM_TOLERANCE`] of 1, then normalised.
pub fn unit_quaternion(q: [f64; 4], field: &str) -> Result<UnitQuaternion<f64>, InputError> {
    if q.iter().any(|c| !c.is_finite()) {
        return Err(InputError::NonFinite {
            field: field.to_string(),
        });
    }
    let raw = Quaternion::new(q[0], q[1], q[2], q[3]);
    let norm = raw.norm();
    if (norm - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
        return Err(InputError::QuaternionNorm {
            field: field.to_string(),
            norm,
        });
    }
    Ok(UnitQuaternion::new_normalize(raw))
}

/// Smallest accepted ball radius, world units.
pub const MIN_RADIUS: f64 = 1e-12;
/// Largest accepted ball radius, world units.
pub const MAX_RADIUS: f64 = 1e12;

/// Validates a ball radius: in `[MIN_RADIUS, MAX_RADIUS]`.
pub fn validate_radius(r: f64) -> Result<f64, InputError> {
    // Bounded so that squares of positions and radii stay normal numbers.
    if r.is_finite() && (MIN_RADIUS..=MAX_RADIUS).contains(&r) {
        Ok(r)
    } else {
        Err(InputError::Radius(r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn rotation_distance_ignores_quaternion_sign() {
        let a = Configuration::from_arrays([0.0, 0.0], [0.0, 1.0, 0.0, 0.0], "a").unwrap();
        let b = Configuration::from_arrays([0.0, 0.0], [0.0, -1.0, 0.0, 0.0], "b").unwrap();
        assert_relative_eq!(a.rotation_distance(&b), 0.0, epsilon = 1e-15);
    }

    #[test]
    fn near_unit_quaternion_is_normalised_and_far_one_rejected() {
        let q = unit_quaternion([1.0 + 5e-7, 0.0, 0.0, 0.0], "q").unwrap();
        assert_relative_eq!(q.quaternion().norm(), 1.0, epsilon = 1e-15);
        let err = unit_quaternion([1.1, 0.0, 0.0, 0.0], "goal.orientation").unwrap_err();
        assert!(err.to_string().contains("goal.orientation"));
    }

    #[test]
    fn non_finite_and_bad_radius_are_errors() {
        assert!(Configuration::from_arrays([f64::NAN, 0.0], [1.0, 0.0, 0.0, 0.0], "g").is_err());
        assert!(unit_quaternion([f64::INFINITY, 0.0, 0.0, 0.0], "q").is_err());
        assert!(validate_radius(0.0).is_err());
        assert!(validate_radius(-1.0).is_err());
        assert!(validate_radius(f64::NAN).is_err());
        assert!(validate_radius(1e-310).is_err() && validate_radius(1e200).is_err());
        assert_eq!(validate_radius(0.5), Ok(0.5));
    }

    #[test]
    fn contact_direction_of_identity_is_down() {
        let c = Configuration::identity().contact_direction();
        assert_relative_eq!(c, -Vector3::z(), epsilon = 1e-15);
    }
}
