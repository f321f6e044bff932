//! Exact rolling without slip and without spin about the vertical (MATH.md §1, §5).
//!
//! A [`Segment`] holds the centre velocity constant in magnitude and turning
//! at a constant rate: `v(t) = Rot(k t) v₀`. With `ω = e_z × v / r` this has a
//! closed form (MATH.md §5, (C09)):
//!
//! * `Δc = t·sinc(kt)·v₀ + t·(kt/2)·sinc²(kt/2)·J v₀`
//! * `R(t) = R_z(kt) · exp(t[ω₀ − k e_z]×) · R₀`
//!
//! This module knows nothing of charts or planners: it executes maneuvers in
//! the world frame, which is how every plan is accepted.

use crate::config::Configuration;
use crate::surface::Surface;
use nalgebra::{UnitQuaternion, Vector2, Vector3};
use std::sync::Arc;

/// One constant-input piece of a maneuver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Duration `T > 0` in maneuver time units.
    pub duration: f64,
    /// Centre velocity at the segment's start, world units per time unit.
    pub velocity: Vector2<f64>,
    /// Turn rate `k` of the velocity (rad per time unit, counter-clockwise).
    pub turn_rate: f64,
}

impl Segment {
    /// Distance the centre travels in this segment.
    pub fn length(&self) -> f64 {
        self.velocity.norm() * self.duration
    }

    /// The configuration after rolling for time `t` (any real `t`, usually in
    /// `[0, duration]`) from `start`, for a ball of radius `r`.
    pub fn advance(&self, start: &Configuration, r: f64, t: f64) -> Configuration {
        let v0 = self.velocity;
        let k = self.turn_rate;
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
}

/// `sin x / x`, with its series near 0 so that it is smooth there (MATH.md §4).
pub fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-2 {
        let x2 = x * x;
        1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0))
    } else {
        x.sin() / x
    }
}

/// Derivative of [`sinc`], `(x cos x − sin x)/x²`, with its series near 0
/// (MATH.md §5, (C11)).
pub fn sinc_prime(x: f64) -> f64 {
    if x.abs() < 0.1 {
        let x2 = x * x;
        x * (-1.0 / 3.0 + x2 * (1.0 / 30.0 - x2 * (1.0 / 840.0 - x2 / 45360.0)))
    } else {
        (x * x.cos() - x.sin()) / (x * x)
    }
}

/// The ball's full state at one instant of a maneuver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollingState {
    /// Maneuver time of this state.
    pub time: f64,
    /// Index of the segment being executed (the last one at the end).
    pub segment: usize,
    /// Centre position and orientation.
    pub configuration: Configuration,
    /// Contact point on the ball, body coordinates (`|contact| = r`).
    pub contact: Vector3<f64>,
    /// Upper plate's reference point: it starts above the start centre and
    /// moves twice as far as the centre (MATH.md §1); for a body, its
    /// displacement integrates the velocity of the upper contact point.
    pub plate: Vector2<f64>,
    /// World position of the body origin (the ball's centre `(x, y, r)`).
    pub centre: Vector3<f64>,
    /// Height of the upper plate (`2r` for the ball).
    pub plate_height: f64,
}

/// A start configuration plus segments executed one after another.
#[derive(Debug, Clone, PartialEq)]
pub struct Maneuver {
    /// Ball radius, world units.
    pub radius: f64,
    /// Where the maneuver starts.
    pub start: Configuration,
    /// The constant-input segments, in order.
    pub segments: Vec<Segment>,
    /// A non-round body (`None`: the ball of `radius`). Segments then give
    /// the contact point's motion and `radius` is the body's length unit.
    pub body: Option<Arc<Surface>>,
}

impl Maneuver {
    /// Total duration (segment durations add up).
    pub fn duration(&self) -> f64 {
        self.segments.iter().fold(0.0, |acc, s| acc + s.duration)
    }

    /// Centre path length, world units.
    pub fn path_length(&self) -> f64 {
        self.segments.iter().fold(0.0, |acc, s| acc + s.length())
    }

    /// Upper-plate travel: twice the centre's path for the ball (MATH.md
    /// §1); for a body, the integral of the upper contact's speed.
    pub fn plate_travel(&self) -> f64 {
        match &self.body {
            None => 2.0 * self.path_length(),
            Some(b) => {
                let mut c = self.start;
                let mut total = 0.0;
                for s in &self.segments {
                    total += crate::body::plate_travel(b, &c, s, s.duration);
                    c = self.advance(s, &c, s.duration);
                }
                total
            }
        }
    }

    /// Executes `s` for time `t` from `c`.
    fn advance(&self, s: &Segment, c: &Configuration, t: f64) -> Configuration {
        match &self.body {
            None => s.advance(c, self.radius, t),
            Some(b) => crate::body::advance(b, c, s, t),
        }
    }

    /// Configurations at the start of each segment, plus the final one.
    pub fn knots(&self) -> Vec<Configuration> {
        let mut out = Vec::with_capacity(self.segments.len() + 1);
        let mut c = self.start;
        out.push(c);
        for s in &self.segments {
            c = self.advance(s, &c, s.duration);
            out.push(c);
        }
        out
    }

    /// The configuration at the end of the last segment.
    pub fn end(&self) -> Configuration {
        self.segments
            .iter()
            .fold(self.start, |c, s| self.advance(s, &c, s.duration))
    }

    /// The state at maneuver time `t`, clamped to `[0, duration]`.
    pub fn state_at(&self, t: f64) -> RollingState {
        let t = if t.is_nan() { 0.0 } else { t.max(0.0) };
        let mut c = self.start;
        let mut t0 = 0.0;
        let mut plate = self.plate_origin();
        let last = self.segments.len().saturating_sub(1);
        for (i, s) in self.segments.iter().enumerate() {
            if t <= t0 + s.duration || i == last {
                let local = (t - t0).min(s.duration);
                let end = self.advance(s, &c, local);
                plate += self.plate_step(s, &c, local);
                return self.state(t0 + local, i, end, plate);
            }
            plate += self.plate_step(s, &c, s.duration);
            c = self.advance(s, &c, s.duration);
            t0 += s.duration;
        }
        self.state(0.0, 0, c, plate)
    }

    /// `per_segment + 1` evenly spaced states in each segment (end points
    /// shared between neighbours are repeated), for drawing the centre path
    /// and the contact curve.
    pub fn sample_path(&self, per_segment: usize) -> Vec<RollingState> {
        let n = per_segment.max(1);
        let mut out = Vec::with_capacity(self.segments.len() * (n + 1) + 1);
        let mut c = self.start;
        let mut t0 = 0.0;
        let mut plate = self.plate_origin();
        if self.segments.is_empty() {
            out.push(self.state(0.0, 0, c, plate));
        }
        for (i, s) in self.segments.iter().enumerate() {
            let mut last = (0.0, c);
            for j in 0..=n {
                let local = s.duration * j as f64 / n as f64;
                let here = self.advance(s, &c, local);
                if self.body.is_some() && j > 0 {
                    // The upper plate's displacement, piece by piece.
                    let rest = Segment {
                        velocity: nalgebra::Rotation2::new(s.turn_rate * last.0) * s.velocity,
                        ..*s
                    };
                    plate += self.plate_step(&rest, &last.1, local - last.0);
                }
                out.push(self.state(t0 + local, i, here, plate));
                last = (local, here);
            }
            c = self.advance(s, &c, s.duration);
            t0 += s.duration;
        }
        out
    }

    /// Where a body's upper-plate reference point starts: above the upper
    /// contact at the start (the ball's plate follows from its centre).
    fn plate_origin(&self) -> Vector2<f64> {
        match &self.body {
            None => Vector2::zeros(),
            Some(b) => {
                let pose = b.pose(&self.start);
                let top = Vector2::new(pose.top_world.x, pose.top_world.y);
                if b.is_centrally_symmetric() {
                    // `state` adds 2·centre: the plate moves twice as far.
                    top - 2.0 * Vector2::new(pose.centre.x, pose.centre.y)
                } else {
                    top
                }
            }
        }
    }

    /// Upper-plate displacement over the first `t` of `s` from `c` (bodies
    /// only; the ball's plate follows from its centre).
    fn plate_step(&self, s: &Segment, c: &Configuration, t: f64) -> Vector2<f64> {
        match &self.body {
            // The ball's and a spheroid's plates follow from the centre.
            Some(b) if !b.is_centrally_symmetric() => crate::body::plate_displacement(b, c, s, t).0,
            _ => Vector2::zeros(),
        }
    }

    fn state(
        &self,
        time: f64,
        segment: usize,
        configuration: Configuration,
        plate: Vector2<f64>,
    ) -> RollingState {
        match &self.body {
            None => RollingState {
                time,
                segment,
                configuration,
                contact: configuration.contact_direction() * self.radius,
                plate: self.start.position + 2.0 * (configuration.position - self.start.position),
                centre: Vector3::new(
                    configuration.position.x,
                    configuration.position.y,
                    self.radius,
                ),
                plate_height: 2.0 * self.radius,
            },
            Some(b) => {
                let pose = b.pose(&configuration);
                let plate = if b.is_centrally_symmetric() {
                    // p_top − c = −(p − c): the plate moves twice as far as c
                    // (`plate` holds the origin minus twice the start centre).
                    plate + 2.0 * Vector2::new(pose.centre.x, pose.centre.y)
                } else {
                    plate
                };
                RollingState {
                    time,
                    segment,
                    configuration,
                    contact: pose.contact,
                    plate,
                    centre: pose.centre,
                    plate_height: pose.top_world.z,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn straight_roll_of_one_circumference_returns_orientation() {
        let m = Maneuver {
            radius: 0.7,
            start: Configuration::identity(),
            body: None,
            segments: vec![Segment {
                duration: 2.0,
                velocity: Vector2::new(0.7 * std::f64::consts::PI, 0.0),
                turn_rate: 0.0,
            }],
        };
        let end = m.end();
        assert_relative_eq!(
            end.position.x,
            2.0 * std::f64::consts::PI * 0.7,
            epsilon = 1e-12
        );
        assert!(end.orientation.angle_to(&m.start.orientation) < 1e-12);
        assert_relative_eq!(m.plate_travel(), 2.0 * m.path_length());
    }

    #[test]
    fn rolling_in_x_turns_about_world_y() {
        // v = (1,0), r = 1: ω = e_z × v = (0, 1, 0).
        let s = Segment {
            duration: 0.5,
            velocity: Vector2::new(1.0, 0.0),
            turn_rate: 0.0,
        };
        let c = s.advance(&Configuration::identity(), 1.0, 0.5);
        let expected = UnitQuaternion::from_scaled_axis(Vector3::y() * 0.5);
        assert!(c.orientation.angle_to(&expected) < 1e-15);
    }

    #[test]
    fn state_at_clamps_and_matches_end() {
        let m = Maneuver {
            radius: 1.0,
            start: Configuration::identity(),
            body: None,
            segments: vec![
                Segment {
                    duration: 1.0,
                    velocity: Vector2::new(1.0, 0.5),
                    turn_rate: 0.3,
                },
                Segment {
                    duration: 2.0,
                    velocity: Vector2::new(-0.2, 0.5),
                    turn_rate: 0.0,
                },
            ],
        };
        let end = m.end();
        for t in [3.0, 10.0, f64::INFINITY] {
            let s = m.state_at(t);
            assert_eq!(s.segment, 1);
            assert_relative_eq!(s.configuration.position, end.position, epsilon = 1e-14);
        }
        assert_relative_eq!(m.state_at(-1.0).configuration.position, Vector2::zeros());
        assert_eq!(m.sample_path(4).len(), 10);
    }

    #[test]
    fn sinc_series_branches_are_continuous() {
        // Just inside each series branch the series must match the closed form.
        for x in [1e-2f64 * (1.0 - 1e-9), 0.1 * (1.0 - 1e-9)] {
            assert_relative_eq!(sinc(x), x.sin() / x, epsilon = 1e-15);
            let exact = (x * x.cos() - x.sin()) / (x * x);
            assert_relative_eq!(sinc_prime(x), exact, epsilon = 1e-13);
        }
    }
}
