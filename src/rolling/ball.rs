//! The ball's segments in closed form (docs/MATH.md §5, "Segment → physical
//! motion"). With the centre velocity `v(t) = Rot(k t) v₀` and no-spin
//! rolling `ω = e_z × v / r`, the angular velocity is constant in the frame
//! that turns with the velocity, so
//!
//! * `Δc = t·sinc(kt)·v₀ + t·(kt/2)·sinc²(kt/2)·J v₀`
//! * `R(t) = R_z(kt) · exp(t[ω₀ − k e_z]×) · R₀`.

use super::Segment;
use crate::config::Configuration;
use crate::numeric::sinc;
use nalgebra::{UnitQuaternion, Vector2, Vector3};

/// The configuration after rolling `seg` for time `t` (any real `t`,
/// usually in `[0, duration]`) from `start`, for a ball of radius `r`.
pub(super) fn advance(seg: &Segment, start: &Configuration, r: f64, t: f64) -> Configuration {
    let v0 = seg.velocity;
    let k = seg.turn_rate;
    let kt = k * t;
    let jv0 = Vector2::new(-v0.y, v0.x);
    let half = 0.5 * kt;
    let dc = v0 * (t * sinc(kt)) + jv0 * (t * half * sinc(half) * sinc(half));
    let omega0 = Vector3::new(-v0.y, v0.x, 0.0) / r;
    let body_turn = UnitQuaternion::from_scaled_axis((omega0 - Vector3::z() * k) * t);
    let frame_turn = UnitQuaternion::from_scaled_axis(Vector3::z() * kt);
    Configuration {
        position: start.position + dc,
        orientation: frame_turn * body_turn * start.orientation,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rolling_in_x_turns_about_world_y() {
        // v = (1,0), r = 1: ω = e_z × v = (0, 1, 0).
        let s = Segment {
            duration: 0.5,
            velocity: Vector2::new(1.0, 0.0),
            turn_rate: 0.0,
        };
        let c = advance(&s, &Configuration::identity(), 1.0, 0.5);
        let expected = UnitQuaternion::from_scaled_axis(Vector3::y() * 0.5);
        assert!(c.orientation.angle_to(&expected) < 1e-15);
    }

    #[test]
    fn a_full_circle_of_radius_sqrt3_is_the_identity() {
        // docs/MATH.md §7(a): a circle of radius a = √3 r has N = 2, and the
        // ball comes back in place, unturned.
        let (r, a) = (0.7, 0.7 * 3f64.sqrt());
        let speed = 1.3;
        let k = speed / a;
        let seg = Segment {
            duration: std::f64::consts::TAU / k,
            velocity: Vector2::new(speed, 0.0),
            turn_rate: k,
        };
        let end = advance(&seg, &Configuration::identity(), r, seg.duration);
        assert!(end.position.norm() < 1e-12);
        assert!(end.orientation.angle() < 1e-12);
    }
}
