//! The time model of a maneuver (docs/MATH.md §7(c)): how long the upper
//! plate needs to drive it under a speed and an acceleration limit. The
//! plate follows the path at a trapezoidal speed profile along each run of
//! segments without a corner (tangential acceleration only), and stops at
//! every corner, where the contact point's heading jumps. Reported, not
//! applied: segment durations stay as the planner timed them.

use super::{Maneuver, Roller, Segment};
use crate::numeric::atan2;
use nalgebra::Rotation2;
use std::f64::consts::{PI, TAU};

/// Heading jump (rad) above which two segments meet at a corner, where the
/// plate must stop.
pub const CORNER_ANGLE: f64 = 1e-6;

/// Default speed limit of the upper plate, world units per second.
pub const DEFAULT_SPEED: f64 = 1.0;
/// Default acceleration limit of the upper plate, world units per second².
pub const DEFAULT_ACCELERATION: f64 = 1.0;

/// Limits of the upper plate's motion relative to the lower plate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Largest plate speed, world units per second (> 0).
    pub speed: f64,
    /// Largest plate acceleration along its path, world units per second² (> 0).
    pub acceleration: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            speed: DEFAULT_SPEED,
            acceleration: DEFAULT_ACCELERATION,
        }
    }
}

/// The heading (rad) of a segment's velocity at its start and at its end;
/// `None` for a segment that does not move.
fn headings(s: &Segment) -> Option<(f64, f64)> {
    if s.velocity.norm() == 0.0 || s.duration == 0.0 {
        return None;
    }
    let start = atan2(s.velocity.y, s.velocity.x);
    let end_v = Rotation2::new(s.turn_rate * s.duration) * s.velocity;
    Some((start, atan2(end_v.y, end_v.x)))
}

/// The jump of heading from `a` to `b`, in `[0, π]`.
fn jump(a: f64, b: f64) -> f64 {
    let d = (b - a).rem_euclid(TAU);
    d.min(TAU - d).min(PI)
}

/// Whether the plate must stop between segment `i` and segment `i + 1`
/// (segments that do not move are skipped).
pub(super) fn corners(m: &Maneuver) -> Vec<bool> {
    let mut out = Vec::with_capacity(m.segments.len());
    let mut last: Option<f64> = None;
    for s in &m.segments {
        match headings(s) {
            Some((start, end)) => {
                out.push(last.is_some_and(|h| jump(h, start) > CORNER_ANGLE));
                last = Some(end);
            }
            None => out.push(false),
        }
    }
    out
}

/// Corners of the path where the contact point's heading jumps by more
/// than [`CORNER_ANGLE`]: the plate stops there. The start and the end
/// are not counted.
pub fn plate_stops(m: &Maneuver) -> usize {
    corners(m).iter().filter(|&&c| c).count()
}

/// Upper-plate path length of each segment: twice the centre's for the
/// ball (docs/MATH.md §1), the integral of the upper contact's speed for a
/// body.
pub(super) fn plate_lengths(m: &Maneuver) -> Vec<f64> {
    match &m.roller {
        Roller::Ball(_) => m.segments.iter().map(|s| 2.0 * s.length()).collect(),
        Roller::Body(b) => {
            let mut c = m.start;
            m.segments
                .iter()
                .map(|s| {
                    let l = super::body::plate_travel(b, &c, s, s.duration);
                    c = m.roller.advance(s, &c, s.duration);
                    l
                })
                .collect()
        }
    }
}

/// Time to cover `length` from rest to rest with speed at most `v` and
/// acceleration at most `a`: a trapezoid (accelerate, cruise, brake), or a
/// triangle when the run is too short to reach `v`.
pub fn trapezoid_time(length: f64, limits: &Limits) -> f64 {
    let (v, a) = (limits.speed, limits.acceleration);
    if length <= 0.0 {
        0.0
    } else if length >= v * v / a {
        length / v + v / a
    } else {
        2.0 * (length / a).sqrt()
    }
}

/// Execution time (seconds) of the maneuver by the upper plate under
/// `limits`: a trapezoidal profile along each corner-free run, zero speed
/// at each stop, at the start and at the end.
pub fn execution_time(m: &Maneuver, limits: &Limits) -> f64 {
    let lengths = plate_lengths(m);
    let mut total = 0.0;
    let mut run = 0.0;
    for (corner, length) in corners(m).into_iter().zip(lengths) {
        if corner {
            total += trapezoid_time(run, limits);
            run = 0.0;
        }
        run += length;
    }
    total + trapezoid_time(run, limits)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Configuration;
    use nalgebra::Vector2;

    fn seg(v: (f64, f64), k: f64, t: f64) -> Segment {
        Segment {
            duration: t,
            velocity: Vector2::new(v.0, v.1),
            turn_rate: k,
        }
    }

    #[test]
    fn trapezoid_and_triangle() {
        let l = Limits {
            speed: 2.0,
            acceleration: 1.0,
        };
        // Long run: 10/2 cruise + 2/1 for the ramps.
        assert!((trapezoid_time(10.0, &l) - 7.0).abs() < 1e-15);
        // Short run: never reaches 2 (it would need 4 units).
        assert!((trapezoid_time(1.0, &l) - 2.0).abs() < 1e-15);
        // The two agree where the ramps just meet.
        assert!((trapezoid_time(4.0, &l) - 4.0).abs() < 1e-15);
        assert_eq!(trapezoid_time(0.0, &l), 0.0);
    }

    #[test]
    fn corners_split_runs_and_tangent_joins_do_not() {
        let limits = Limits::default();
        // A quarter arc that leaves heading +y, then a line along +y: no
        // corner; then a line along +x: a corner.
        let k = std::f64::consts::FRAC_PI_2;
        let m = Maneuver::ball(
            1.0,
            Configuration::identity(),
            vec![
                seg((1.0, 0.0), k, 1.0),
                seg((0.0, 2.0), 0.0, 1.0),
                seg((3.0, 0.0), 0.0, 1.0),
            ],
        );
        assert_eq!(plate_stops(&m), 1);
        // Plate lengths are twice the centre's: runs of 2·(1 + 2) and 2·3.
        let expected = trapezoid_time(6.0, &limits) + trapezoid_time(6.0, &limits);
        assert!((execution_time(&m, &limits) - expected).abs() < 1e-12);
        // A reversal is a corner too.
        let back = Maneuver::ball(
            1.0,
            Configuration::identity(),
            vec![seg((1.0, 0.0), 0.0, 1.0), seg((-1.0, 0.0), 0.0, 1.0)],
        );
        assert_eq!(plate_stops(&back), 1);
    }

    #[test]
    fn timing_does_not_change_the_execution_time() {
        // The profile depends on the path only: the same line cut in two
        // pieces of different durations takes as long as one piece.
        let limits = Limits {
            speed: 0.5,
            acceleration: 3.0,
        };
        let one = Maneuver::ball(
            1.0,
            Configuration::identity(),
            vec![seg((4.0, 0.0), 0.0, 1.0)],
        );
        let two = Maneuver::ball(
            1.0,
            Configuration::identity(),
            vec![seg((1.0, 0.0), 0.0, 1.0), seg((6.0, 0.0), 0.0, 0.5)],
        );
        assert_eq!(plate_stops(&two), 0);
        let (a, b) = (execution_time(&one, &limits), execution_time(&two, &limits));
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }
}
