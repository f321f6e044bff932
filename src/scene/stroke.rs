//! The path a maneuver's segments trace, as pieces, and the exact check of
//! that path against a free space (docs/MATH.md §11a).
//!
//! A segment holds the contact point's speed and turn rate constant:
//! `v(t) = Rot(k t) v₀`, so it traces a circular arc of radius `|v₀|/|k|`
//! (a segment when `k = 0`) over the angle `|k| T`. Its end is
//! `p₀ + T sinc(kT) v₀ + T (kT/2) sinc²(kT/2) J v₀` (docs/MATH.md §5).

use super::free::{FreeSpace, Limit};
use super::piece::{perp, Arc, Piece};
use crate::numeric::sinc;
use nalgebra::Vector2;

/// Default tolerance of the path check, in radii (body sizes): a path
/// passes where every point keeps the margin less this, which covers the
/// rounding of positions summed over a maneuver.
pub const CLEARANCE_TOLERANCE: f64 = 1e-9;

/// Below this turn (rad) a segment is checked as its chord, widened by its
/// sagitta: a radius over 10⁹ times the length would cost digits.
const CHORD_TURN: f64 = 1e-9;

/// One segment's motion of the contact point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke {
    /// Velocity at the start, world units per time unit.
    pub velocity: Vector2<f64>,
    /// Turn rate of the velocity, rad per time unit, counter-clockwise.
    pub turn_rate: f64,
    /// Duration.
    pub duration: f64,
}

impl Stroke {
    /// The displacement over the whole stroke, in closed form.
    pub fn displacement(&self) -> Vector2<f64> {
        let (k, t) = (self.turn_rate, self.duration);
        let half = sinc(k * t / 2.0);
        self.velocity * (t * sinc(k * t)) + perp(&self.velocity) * (t * (k * t / 2.0) * half * half)
    }
}

/// The piece `stroke` traces from `start`, and a bound on how far the
/// true path may lie from it (0 except for near-straight arcs checked as
/// their chord).
pub fn piece_of(start: Vector2<f64>, stroke: &Stroke) -> (Piece, f64) {
    let speed = stroke.velocity.norm();
    let turn = (stroke.turn_rate * stroke.duration).abs();
    let length = speed * stroke.duration;
    if length == 0.0 || stroke.turn_rate == 0.0 || turn.is_nan() || turn < CHORD_TURN {
        let end = start + stroke.displacement();
        // Sagitta of an arc over the angle θ: ρ(1 − cos θ/2) ≤ L θ / 8.
        let slack = if turn.is_finite() {
            length * turn / 8.0
        } else {
            0.0
        };
        return (Piece::Line(start, end), slack);
    }
    let tangent = stroke.velocity / speed;
    let normal = perp(&tangent) * stroke.turn_rate.signum();
    (
        Piece::Arc(Arc {
            start,
            tangent,
            normal,
            radius: speed / stroke.turn_rate.abs(),
            sweep: turn,
        }),
        0.0,
    )
}

/// The least clearance over a path and where it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathCheck {
    /// Least clearance, world units (infinite when nothing constrains;
    /// negative where the path breaks a constraint).
    pub clearance: f64,
    /// What it comes from.
    pub limit: Option<Limit>,
    /// The segment where it is.
    pub segment: Option<usize>,
}

/// Checks the path of `strokes` from `start` against `free`, piece by
/// piece in closed form.
pub fn check_path(free: &FreeSpace, start: Vector2<f64>, strokes: &[Stroke]) -> PathCheck {
    let mut out = PathCheck {
        clearance: f64::INFINITY,
        limit: None,
        segment: None,
    };
    let mut at = start;
    let point = free.point(&start);
    if point.value < out.clearance {
        out = PathCheck {
            clearance: point.value,
            limit: point.limit,
            segment: None,
        };
    }
    for (i, s) in strokes.iter().enumerate() {
        let (piece, slack) = piece_of(at, s);
        let c = free.piece(&piece);
        let value = c.value - slack;
        if value < out.clearance {
            out = PathCheck {
                clearance: value,
                limit: c.limit,
                segment: Some(i),
            };
        }
        at += s.displacement();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Obstacle, Scene};

    #[test]
    fn an_arc_stroke_ends_where_its_piece_does() {
        let s = Stroke {
            velocity: Vector2::new(0.3, -0.4),
            turn_rate: 0.7,
            duration: 2.0,
        };
        let (p, slack) = piece_of(Vector2::new(1.0, 2.0), &s);
        assert_eq!(slack, 0.0);
        assert!((p.end() - (Vector2::new(1.0, 2.0) + s.displacement())).norm() < 1e-15);
        assert!((p.length() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn a_path_round_a_post_has_the_clearance_of_its_arc() {
        let scene = Scene::new(
            None,
            vec![Obstacle::Disc {
                center: [0.0, 0.0],
                radius: 1.0,
            }],
            None,
        )
        .unwrap();
        let free = FreeSpace::new(&scene, 0.5);
        // A half circle of radius 2 round the post, then a straight line.
        let strokes = [
            Stroke {
                velocity: Vector2::new(0.0, 2.0 * std::f64::consts::PI),
                turn_rate: std::f64::consts::PI,
                duration: 1.0,
            },
            Stroke {
                velocity: Vector2::new(0.0, -1.0),
                turn_rate: 0.0,
                duration: 1.0,
            },
        ];
        let c = check_path(&free, Vector2::new(2.0, 0.0), &strokes);
        assert!((c.clearance - 0.5).abs() < 1e-14, "{c:?}");
        assert_eq!(c.limit, Some(Limit::Obstacle(0)));
    }
}
