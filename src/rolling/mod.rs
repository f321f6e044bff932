//! Exact rolling without slip and without spin about the vertical, in the
//! world frame (docs/MATH.md §1, §5, §6): the one executor of maneuvers, for
//! the ball and for bodies of revolution. Every plan is accepted by
//! executing it here, and `sample`/`trace` draw from here.
//!
//! A [`Segment`] holds the velocity of the contact point (the ball's centre)
//! constant in magnitude and turning at a constant rate: `v(t) = Rot(k t) v₀`.
//! The ball's segments have closed forms (`ball`); a body's segment is in
//! closed form when it is a `g₁` arc or a `g₂` line of its chart, and is
//! integrated otherwise (`body`). `profile` is the time model: how long the
//! upper plate takes under speed and acceleration limits; `trajectory`
//! applies it: where the plate is, and how fast it moves, at each instant.

mod ball;
mod body;
mod profile;
mod trajectory;

pub use profile::{
    execution_time, plate_stops, trapezoid_time, Limits, CORNER_ANGLE, DEFAULT_ACCELERATION,
    DEFAULT_SPEED,
};
pub use trajectory::{Place, Run, TimeLaw, Trajectory, TrajectorySample, MAX_TRAJECTORY_SAMPLES};

use crate::config::Configuration;
use crate::surface::Surface;
use nalgebra::{Rotation2, Vector2, Vector3};
use std::sync::Arc;

/// One constant-input piece of a maneuver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Duration `T > 0` in maneuver time units.
    pub duration: f64,
    /// Velocity of the contact point on the lower plate (the ball's
    /// centre) at the segment's start, world units per time unit.
    pub velocity: Vector2<f64>,
    /// Turn rate `k` of the velocity (rad per time unit, counter-clockwise).
    pub turn_rate: f64,
}

impl Segment {
    /// Distance the contact point travels in this segment.
    pub fn length(&self) -> f64 {
        self.velocity.norm() * self.duration
    }

    /// The part of this segment after its first `t`: same turn rate, the
    /// velocity turned by `k t`, the duration `T − t`.
    pub fn rest(&self, t: f64) -> Segment {
        Segment {
            duration: self.duration - t,
            velocity: Rotation2::new(self.turn_rate * t) * self.velocity,
            ..*self
        }
    }
}

/// What rolls between the plates.
#[derive(Debug, Clone, PartialEq)]
pub enum Roller {
    /// The ball of this radius (world units).
    Ball(f64),
    /// A body of revolution; segments give its contact point's motion.
    Body(Arc<Surface>),
}

impl Roller {
    /// The length unit of tolerances and errors: the ball's radius, or the
    /// body's size (its largest `ρ`).
    pub fn unit(&self) -> f64 {
        match self {
            Roller::Ball(r) => *r,
            Roller::Body(s) => s.size,
        }
    }

    /// The body's surface, `None` for the ball.
    pub fn surface(&self) -> Option<&Arc<Surface>> {
        match self {
            Roller::Ball(_) => None,
            Roller::Body(s) => Some(s),
        }
    }

    /// Executes `seg` for time `t` from `c`.
    pub fn advance(&self, seg: &Segment, c: &Configuration, t: f64) -> Configuration {
        match self {
            Roller::Ball(r) => ball::advance(seg, c, *r, t),
            Roller::Body(s) => body::advance(s, c, seg, t),
        }
    }

    /// [`Roller::advance`] in closed form only: `None` for a body's segment
    /// that is neither a `g₁` arc nor a `g₂` line of its chart. Planners
    /// accept their plans by this, so that a wrong segment is refused, not
    /// slowly integrated.
    pub fn advance_closed(
        &self,
        seg: &Segment,
        c: &Configuration,
        t: f64,
    ) -> Option<Configuration> {
        match self {
            Roller::Ball(r) => Some(ball::advance(seg, c, *r, t)),
            Roller::Body(s) => body::advance_closed(s, c, seg, t),
        }
    }
}

/// The rolling body's full state at one instant of a maneuver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollingState {
    /// Maneuver time of this state.
    pub time: f64,
    /// Index of the segment being executed (the last one at the end).
    pub segment: usize,
    /// Contact point (the ball's centre) and orientation.
    pub configuration: Configuration,
    /// Contact point on the body, body coordinates (`|contact| = r` for the
    /// ball).
    pub contact: Vector3<f64>,
    /// Upper plate's reference point: it starts above the upper contact
    /// and moves with the upper contact's material point; for the ball (and
    /// any centrally symmetric body) twice as far as the centre (docs/MATH.md §1).
    pub plate: Vector2<f64>,
    /// World position of the body origin (the ball's centre `(x, y, r)`).
    pub centre: Vector3<f64>,
    /// Height of the upper plate (`2r` for the ball).
    pub plate_height: f64,
}

/// A start configuration plus segments executed one after another.
///
/// ```
/// use plateball::{Configuration, Maneuver, Segment};
/// use nalgebra::Vector2;
/// use std::f64::consts::PI;
/// // Roll a ball of radius 0.5 straight along +x for one circumference.
/// let m = Maneuver::ball(0.5, Configuration::identity(), vec![Segment {
///     duration: 2.0,
///     velocity: Vector2::new(0.5 * PI, 0.0),
///     turn_rate: 0.0,
/// }]);
/// let end = m.end();
/// assert!((end.position.x - PI).abs() < 1e-12);
/// assert!(end.rotation_distance(&m.start) < 1e-12); // a whole turn
/// assert!((m.plate_travel() - 2.0 * m.path_length()).abs() < 1e-12);
/// let half = m.state_at(1.0); // half way: the ball is upside down
/// assert!((half.contact.z - 0.5).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Maneuver {
    /// What rolls.
    pub roller: Roller,
    /// Where the maneuver starts.
    pub start: Configuration,
    /// The constant-input segments, in order.
    pub segments: Vec<Segment>,
}

impl Maneuver {
    /// A maneuver of the ball of `radius`.
    pub fn ball(radius: f64, start: Configuration, segments: Vec<Segment>) -> Self {
        Self {
            roller: Roller::Ball(radius),
            start,
            segments,
        }
    }

    /// A maneuver of a body of revolution.
    pub fn body(surface: Arc<Surface>, start: Configuration, segments: Vec<Segment>) -> Self {
        Self {
            roller: Roller::Body(surface),
            start,
            segments,
        }
    }

    /// The length unit: the ball's radius, or the body's size.
    pub fn radius(&self) -> f64 {
        self.roller.unit()
    }

    /// Total duration (segment durations add up).
    pub fn duration(&self) -> f64 {
        self.segments.iter().fold(0.0, |acc, s| acc + s.duration)
    }

    /// Path length of the contact point (the ball's centre), world units.
    pub fn path_length(&self) -> f64 {
        self.segments.iter().fold(0.0, |acc, s| acc + s.length())
    }

    /// Upper-plate travel: twice the centre's path for the ball (docs/MATH.md
    /// §1); for a body, the integral of the upper contact's speed.
    pub fn plate_travel(&self) -> f64 {
        match &self.roller {
            Roller::Ball(_) => 2.0 * self.path_length(),
            Roller::Body(b) => {
                let mut c = self.start;
                let mut total = 0.0;
                for s in &self.segments {
                    total += body::plate_travel(b, &c, s, s.duration);
                    c = self.roller.advance(s, &c, s.duration);
                }
                total
            }
        }
    }

    /// Configurations at the start of each segment, plus the final one.
    pub fn knots(&self) -> Vec<Configuration> {
        let mut out = Vec::with_capacity(self.segments.len() + 1);
        let mut c = self.start;
        out.push(c);
        for s in &self.segments {
            c = self.roller.advance(s, &c, s.duration);
            out.push(c);
        }
        out
    }

    /// The configuration at the end of the last segment.
    pub fn end(&self) -> Configuration {
        self.segments
            .iter()
            .fold(self.start, |c, s| self.roller.advance(s, &c, s.duration))
    }

    /// [`Maneuver::end`] by closed forms only (see [`Roller::advance_closed`]).
    pub fn end_closed(&self) -> Option<Configuration> {
        let mut c = self.start;
        for s in &self.segments {
            c = self.roller.advance_closed(s, &c, s.duration)?;
        }
        Some(c)
    }

    /// The state at maneuver time `t`, clamped to `[0, duration]`; NaN is
    /// the start.
    pub fn state_at(&self, t: f64) -> RollingState {
        let t = if t.is_nan() { 0.0 } else { t.max(0.0) };
        let mut c = self.start;
        let mut t0 = 0.0;
        let mut plate = self.plate_origin();
        let last = self.segments.len().saturating_sub(1);
        for (i, s) in self.segments.iter().enumerate() {
            if t <= t0 + s.duration || i == last {
                let local = (t - t0).min(s.duration);
                let end = self.roller.advance(s, &c, local);
                plate += self.plate_step(s, &c, local);
                return self.state(t0 + local, i, end, plate);
            }
            plate += self.plate_step(s, &c, s.duration);
            c = self.roller.advance(s, &c, s.duration);
            t0 += s.duration;
        }
        self.state(0.0, 0, c, plate)
    }

    /// `per_segment + 1` evenly spaced states in each segment (end points
    /// shared between neighbours are repeated), for drawing the contact
    /// path and the contact curve.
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
                let here = self.roller.advance(s, &c, local);
                if j > 0 && self.roller.surface().is_some() {
                    // The upper plate's displacement, piece by piece.
                    plate += self.plate_step(&s.rest(last.0), &last.1, local - last.0);
                }
                out.push(self.state(t0 + local, i, here, plate));
                last = (local, here);
            }
            c = self.roller.advance(s, &c, s.duration);
            t0 += s.duration;
        }
        out
    }

    /// Where the upper plate's reference point starts: above the upper
    /// contact at the start, less twice the start centre when the plate's
    /// motion follows from the centre's (see [`Maneuver::state`]).
    fn plate_origin(&self) -> Vector2<f64> {
        match &self.roller {
            Roller::Ball(_) => Vector2::zeros(),
            Roller::Body(b) => {
                let pose = b.pose(&self.start);
                let top = Vector2::new(pose.top_world.x, pose.top_world.y);
                if b.is_centrally_symmetric() {
                    top - 2.0 * Vector2::new(pose.centre.x, pose.centre.y)
                } else {
                    top
                }
            }
        }
    }

    /// Upper-plate displacement over the first `t` of `s` from `c`, for
    /// bodies whose plate does not simply follow the centre.
    fn plate_step(&self, s: &Segment, c: &Configuration, t: f64) -> Vector2<f64> {
        match &self.roller {
            Roller::Body(b) if !b.is_centrally_symmetric() => body::plate_displacement(b, c, s, t),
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
        match &self.roller {
            Roller::Ball(r) => RollingState {
                time,
                segment,
                configuration,
                contact: configuration.contact_direction() * *r,
                plate: self.start.position + 2.0 * (configuration.position - self.start.position),
                centre: Vector3::new(configuration.position.x, configuration.position.y, *r),
                plate_height: 2.0 * r,
            },
            Roller::Body(b) => {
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
        let m = Maneuver::ball(
            0.7,
            Configuration::identity(),
            vec![Segment {
                duration: 2.0,
                velocity: Vector2::new(0.7 * std::f64::consts::PI, 0.0),
                turn_rate: 0.0,
            }],
        );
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
    fn state_at_clamps_and_matches_end() {
        let m = Maneuver::ball(
            1.0,
            Configuration::identity(),
            vec![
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
        );
        let end = m.end();
        for t in [3.0, 10.0, f64::INFINITY] {
            let s = m.state_at(t);
            assert_eq!(s.segment, 1);
            assert_relative_eq!(s.configuration.position, end.position, epsilon = 1e-14);
        }
        assert_relative_eq!(m.state_at(-1.0).configuration.position, Vector2::zeros());
        assert_eq!(m.sample_path(4).len(), 10);
        assert_eq!(m.end_closed(), Some(end));
    }
}
