//! Li and Canny's three-step method for the ball (docs/MATH.md §8, §9(d)):
//!
//! 1. one straight roll takes the centre to the goal position;
//! 2. a closed centre path brings the contact point on the ball to the
//!    goal's: the contact roll (a straight roll by the angle between the
//!    two contact points, about the horizontal axis that carries one onto
//!    the other), then two rolls of length 2πr, which leave the
//!    orientation as it is, back to where it started (an isosceles
//!    triangle);
//! 3. a closed centre path along which the contact follows a latitude
//!    circle settles the spin about the vertical that is left: an arc of a
//!    circle of radius `a = r√(N² − 1)` over which the contact runs once
//!    round a small circle of the ball, enclosing the cap whose area gives
//!    the spin by Gauss–Bonnet (§7a: the arc turns the ball by
//!    `R_z(±2π/N)`, so `N = 2π/|β|`), then two rolls of 2πr back.
//!
//! Each step starts from the state the executor reaches after the previous
//! one, so the plan's end error is rounding only. Every segment carries its
//! step (`Piece::step`).

use super::assemble::{accept, direct_plan, empty_plan, exhausted};
use super::options::{PlanError, PlanRequest, PlannerKind, Timing};
use super::plan::{Piece, Plan};
use crate::config::Configuration;
use crate::flows::Field;
use crate::numeric::{acos, atan2};
use crate::rolling::{Maneuver, Roller, Segment};
use nalgebra::{Rotation2, Vector2, Vector3};
use std::f64::consts::TAU;

/// Below this (radii, rad) a step has nothing to do and is left out.
const NOTHING: f64 = 1e-15;

/// The plan being built: segments and what they are.
struct Builder<'a> {
    request: &'a PlanRequest,
    roller: Roller,
    segments: Vec<Segment>,
    pieces: Vec<Piece>,
    at: Configuration,
}

impl Builder<'_> {
    fn duration(&self, length: f64) -> f64 {
        match self.request.options.timing.unwrap_or(Timing::Equal) {
            Timing::Equal => 1.0,
            Timing::Length => (length / self.request.radius).max(1e-12),
        }
    }

    /// Appends a segment of `length` (world units) and executes it.
    fn push(&mut self, unit_velocity: Vector2<f64>, length: f64, turn: f64, piece: Piece) {
        let duration = self.duration(length);
        let s = Segment {
            duration,
            velocity: unit_velocity * (length / duration),
            turn_rate: turn / duration,
        };
        self.at = self.roller.advance(&s, &self.at, duration);
        self.segments.push(s);
        self.pieces.push(piece);
    }

    /// A straight roll of `length` (world units) along the unit `direction`.
    fn roll(&mut self, direction: Vector2<f64>, length: f64, step: u8) {
        let phi = length / self.request.radius;
        let piece = Piece {
            field: Field::G2,
            phi,
            step: Some(step),
        };
        self.push(direction, length, 0.0, piece);
    }

    /// Two rolls of 2πr that take the centre by `back` (|back| < 4πr)
    /// without changing the orientation (docs/MATH.md §1: a roll of one
    /// circumference is a whole turn).
    fn return_by(&mut self, back: Vector2<f64>, step: u8) {
        let r = self.request.radius;
        let d = back.norm();
        if d < NOTHING * r {
            return;
        }
        let half = acos((d / (2.0 * TAU * r)).min(1.0));
        let e = back / d;
        for angle in [half, -half] {
            self.roll(Rotation2::new(angle) * e, TAU * r, step);
        }
    }
}

/// Plans by the three steps.
pub(super) fn plan(request: &PlanRequest) -> Result<Plan, PlanError> {
    if request.shape.is_some() {
        return Err(PlanError::BadOption {
            option: "planner",
            message: "\"li-canny\" plans the ball only (no shape)".into(),
        });
    }
    if request.options.segments.is_some() {
        return Err(PlanError::BadOption {
            option: "segments",
            message: "only for the alternating planner (\"li-canny\" has its three steps)".into(),
        });
    }
    let r = request.radius;
    let goal = &request.goal;
    if request.start.position_distance(goal) < NOTHING * r
        && request.start.rotation_distance(goal) < NOTHING
    {
        let mut p = empty_plan(request, Roller::Ball(r));
        p.planner = PlannerKind::LiCanny;
        return Ok(p);
    }
    let mut b = Builder {
        request,
        roller: Roller::Ball(r),
        segments: vec![],
        pieces: vec![],
        at: request.start,
    };
    // Step 1: the centre to the goal position.
    let offset = goal.position - b.at.position;
    if offset.norm() > NOTHING * r {
        b.roll(offset / offset.norm(), offset.norm(), 1);
    }
    // Step 2: the contact roll (as in the reduced plan of `ball`): w =
    // R Rᵍᵀ e_z must be turned onto e_z about a ∥ w × e_z, rolling along
    // d = a × e_z; then back by two whole turns.
    let (rotation, goal_rotation) = (
        b.at.orientation.to_rotation_matrix(),
        goal.orientation.to_rotation_matrix(),
    );
    let w = rotation.matrix() * (goal_rotation.matrix().transpose() * Vector3::z());
    let axis = w.cross(&Vector3::z());
    let alpha = atan2(axis.norm(), w.z);
    if alpha > NOTHING {
        let d = if axis.norm() > 0.0 {
            let a = axis.normalize();
            Vector2::new(a.y, -a.x)
        } else {
            Vector2::x()
        };
        let from = b.at.position;
        b.roll(d, alpha * r, 2);
        b.return_by(from - b.at.position, 2);
    }
    // Step 3: the spin β with R_g = R_z(β) R, by the arc of §7a with
    // N = 2π/|β|, then back by two whole turns.
    let spin = goal_rotation.matrix() * b.at.orientation.to_rotation_matrix().matrix().transpose();
    let beta = atan2(spin[(1, 0)], spin[(0, 0)]);
    if beta.abs() > NOTHING {
        let n = TAU / beta.abs();
        let radius = r * (n * n - 1.0).max(0.0).sqrt();
        let sweep = beta.signum() * TAU / n;
        let from = b.at.position;
        let piece = Piece {
            field: Field::G1,
            phi: beta.signum() * TAU,
            step: Some(3),
        };
        b.push(Vector2::x(), radius * sweep.abs(), sweep, piece);
        b.return_by(from - b.at.position, 3);
    }
    finish(b).ok_or_else(|| exhausted(request))
}

fn finish(b: Builder) -> Option<Plan> {
    let request = b.request;
    let r = request.radius;
    let maneuver = Maneuver {
        roller: b.roller,
        start: request.start,
        segments: b.segments,
    };
    let end = maneuver.end_closed()?;
    let errors = accept(&end, &request.goal, r, request.options.tolerance)?;
    Some(direct_plan(
        request,
        maneuver,
        PlannerKind::LiCanny,
        Field::G2,
        b.pieces,
        errors,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;
    use std::f64::consts::PI;

    /// docs/MATH.md §7(a), §9(d): the arc over which the contact runs once
    /// round its small circle turns the ball by R_z(sgn Ω · 2π/N) exactly.
    #[test]
    fn the_step_three_arc_is_a_pure_spin() {
        for (r, beta) in [(1.0, 0.3), (0.7, -2.0), (2.0, PI), (1.0, 1e-6)] {
            let n: f64 = TAU / f64::abs(beta);
            let a = r * (n * n - 1.0).sqrt();
            let sweep = beta.signum() * TAU / n;
            let seg = Segment {
                duration: 1.0,
                velocity: Vector2::new(a * sweep.abs(), 0.0),
                turn_rate: sweep,
            };
            let end = Roller::Ball(r).advance(&seg, &Configuration::identity(), 1.0);
            let expected = UnitQuaternion::from_scaled_axis(Vector3::z() * beta);
            assert!(
                end.orientation.angle_to(&expected) < 1e-12,
                "r {r} β {beta}"
            );
        }
    }

    #[test]
    fn step_two_is_closed_and_sets_the_contact() {
        let start = Configuration::identity();
        let goal = Configuration {
            position: Vector2::zeros(),
            orientation: UnitQuaternion::from_scaled_axis(Vector3::new(0.4, -1.1, 0.3)),
        };
        let mut request = PlanRequest::new(start, goal, 1.3);
        request.options.planner = PlannerKind::LiCanny;
        let p = plan(&request).unwrap();
        let steps: Vec<u8> = p.pieces.iter().filter_map(|x| x.step).collect();
        assert_eq!(steps, [2, 2, 2, 3, 3, 3]);
        // After step 2 the centre is back and the contact is the goal's.
        let m = Maneuver {
            segments: p.maneuver.segments[..3].to_vec(),
            ..p.maneuver.clone()
        };
        let after = m.end();
        assert!(after.position.norm() < 1e-12);
        assert!((after.contact_direction() - goal.contact_direction()).norm() < 1e-12);
    }
}
