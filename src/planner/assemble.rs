//! From solved chart amplitudes to an accepted plan, for every planner: the
//! world segments of each flow (docs/MATH.md §5, "Segment → physical
//! motion"), their execution in closed form, and the chart-free acceptance
//! test that every returned plan has passed.

use super::options::{PlanError, PlanRequest, PlannerKind, Timing};
use super::plan::{ChartKind, ChartName, Piece, Plan};
use crate::config::Configuration;
use crate::flows::{Dynamics, Field, State};
use crate::rolling::{Maneuver, Roller, Segment};
use nalgebra::{Rotation2, Vector3};

/// Runs of alternating flows, each from its own chart state: a plan's
/// stages start from their own chart representatives (the flows agree
/// physically across representatives, not in amplitudes).
pub(super) type Pieces = [(State, Vec<(Field, f64)>)];

/// What a planner hands over to be executed and accepted.
pub(super) struct Assembly<'a> {
    /// What rolls.
    pub roller: Roller,
    /// The system the amplitudes were solved in.
    pub dynamics: &'a Dynamics,
    /// A straight roll before the chart pieces (world frame).
    pub transfer: Option<Segment>,
    /// The chart pieces.
    pub pieces: &'a Pieces,
    /// Which piece the alternating solve made (the others are stages).
    pub solved_piece: usize,
    /// Turn from the solve's frame to the world's (the ball's canonical
    /// problem is solved with its offset along a fixed heading).
    pub frame: Option<Rotation2<f64>>,
    /// The chart the solve ran in.
    pub chart: ChartKind,
    /// Levenberg–Marquardt iterations and solves spent.
    pub iterations: usize,
    /// Solves attempted.
    pub attempts: usize,
}

/// The end errors `(position / unit, rotation)` of `end` against `goal`,
/// if both are within `tolerance`: the chart-free acceptance test.
pub(super) fn accept(
    end: &Configuration,
    goal: &Configuration,
    unit: f64,
    tolerance: f64,
) -> Option<(f64, f64)> {
    let position = end.position_distance(goal) / unit;
    let rotation = end.rotation_distance(goal);
    (position <= tolerance && rotation <= tolerance).then_some((position, rotation))
}

/// Builds the world maneuver of `a` and accepts it only if executing it in
/// closed form reaches the goal within tolerance.
pub(super) fn finish(request: &PlanRequest, a: Assembly) -> Option<Plan> {
    let unit = a.roller.unit();
    // Chart lengths are in radii for the unit sphere, world units for a body.
    let chart_unit = match a.dynamics {
        Dynamics::UnitSphere => 1.0,
        Dynamics::Body(s) => s.size,
    };
    let timing = request.options.timing.unwrap_or(Timing::Equal);
    let mut segments: Vec<Segment> = a
        .transfer
        .map(|mut t| {
            if timing == Timing::Length {
                let len = t.length() / unit;
                t.velocity /= len;
                t.duration = len;
            }
            t
        })
        .into_iter()
        .collect();
    let mut amplitudes = vec![];
    let mut first = None;
    let mut solved = 0..0;
    for (k, (from, piece)) in a.pieces.iter().enumerate() {
        if k == a.solved_piece {
            solved = segments.len()..segments.len() + piece.len();
        }
        let mut q = *from;
        for &(field, phi) in piece {
            first.get_or_insert(field);
            amplitudes.push(phi);
            let duration = match timing {
                Timing::Equal => 1.0,
                Timing::Length => (a.dynamics.length(field, &q, phi) / chart_unit).max(1e-12),
            };
            let (velocity, turn_rate) = a.dynamics.segment(field, &q, phi, duration, unit);
            segments.push(Segment {
                duration,
                velocity: a.frame.map_or(velocity, |f| f * velocity),
                turn_rate,
            });
            q = a.dynamics.flow(field, &q, phi);
        }
    }
    let maneuver = Maneuver {
        roller: a.roller,
        start: request.start,
        segments,
    };
    // Closed forms only: a segment the executor does not recognise as a
    // g₁ arc or g₂ line refuses the candidate instead of being integrated.
    let end = maneuver.end_closed()?;
    let (position_error, rotation_error) =
        accept(&end, &request.goal, unit, request.options.tolerance)?;
    Some(Plan {
        maneuver,
        goal: request.goal,
        planner: PlannerKind::Alternating,
        chart: a.chart,
        alternating_segments: amplitudes.len(),
        solved,
        transfer: a.transfer.is_some(),
        amplitudes,
        first_field: first.unwrap_or(Field::G1),
        optimality: None,
        iterations: a.iterations,
        attempts: a.attempts,
        position_error,
        rotation_error,
        pieces: vec![],
        limits: request.options.limits,
    })
}

/// A plan made without a chart or an alternating solve (straight rolls,
/// Li–Canny, shortest, scenes), whose maneuver passed [`accept`] with
/// `errors` (position, rotation). One attempt, no iterations and no
/// optimality evidence: callers that have them set them with `..`.
pub(super) fn direct_plan(
    request: &PlanRequest,
    maneuver: Maneuver,
    planner: PlannerKind,
    first_field: Field,
    pieces: Vec<Piece>,
    errors: (f64, f64),
) -> Plan {
    let n = maneuver.segments.len();
    Plan {
        maneuver,
        goal: request.goal,
        planner,
        chart: ChartKind {
            name: ChartName::None,
            pole: Vector3::z(),
        },
        alternating_segments: 0,
        solved: 0..n,
        transfer: false,
        amplitudes: vec![],
        first_field,
        optimality: None,
        iterations: 0,
        attempts: 1,
        position_error: errors.0,
        rotation_error: errors.1,
        pieces,
        limits: request.options.limits,
    }
}

/// The plan of a goal that equals the start: no segments.
pub(super) fn empty_plan(request: &PlanRequest, roller: Roller) -> Plan {
    let unit = roller.unit();
    Plan {
        maneuver: Maneuver {
            roller,
            start: request.start,
            segments: vec![],
        },
        goal: request.goal,
        planner: PlannerKind::Alternating,
        chart: ChartKind {
            name: ChartName::None,
            pole: Vector3::z(),
        },
        alternating_segments: 0,
        solved: 0..0,
        transfer: false,
        amplitudes: vec![],
        first_field: Field::G1,
        optimality: None,
        iterations: 0,
        attempts: 0,
        position_error: request.start.position_distance(&request.goal) / unit,
        rotation_error: request.start.rotation_distance(&request.goal),
        pieces: vec![],
        limits: request.options.limits,
    }
}

/// The error of a valid goal no attempt reached: a bug to report.
pub(super) fn exhausted(request: &PlanRequest) -> PlanError {
    let flat = |c: &Configuration| {
        let q = c.orientation_array();
        [c.position.x, c.position.y, q[0], q[1], q[2], q[3]]
    };
    PlanError::Exhausted {
        start: flat(&request.start),
        goal: flat(&request.goal),
        radius: request.radius,
    }
}
