//! A plan: the maneuver a planner found and how it found it.

use super::options::PlannerKind;
use crate::config::Configuration;
use crate::flows::Field;
use crate::rolling::{Limits, Maneuver};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Evidence that a shortest plan is a strict local minimum of its family.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Optimality {
    /// The family the plan is optimal in: `"g1-arcs"`, paths of equal-length
    /// arcs with a continuous heading; or `"auto"` when a body's shortest
    /// planner returns the `auto` plan itself (no G1 plan of its family no
    /// longer than it found, a goal too far, or a user profile): then
    /// `pieces` is 0 and the residual and eigenvalue are NaN (`null`).
    pub family: &'static str,
    /// Arcs in the family.
    pub pieces: usize,
    /// `‖∇L + Jᵀλ‖∞` at the plan (L the length, J the Jacobian of the five
    /// boundary equations, λ their multipliers): 0 at a stationary point.
    pub kkt_residual: f64,
    /// Smallest eigenvalue of the Hessian of the Lagrangian on the tangent
    /// space of the constraints: > 0 at a strict local minimum.
    pub reduced_hessian_min_eigenvalue: f64,
    /// Length of the `auto` plan for the same request (world units).
    pub reference_length: f64,
}

/// How the chart of an alternating solve was chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ChartName {
    /// The reduced plan's chart, in which the start after the contact roll
    /// is the origin.
    Canonical,
    /// The start's contact on its equator.
    Equator,
    /// The start's and the goal's contacts on its equator.
    Adapted,
    /// The best of the three axis charts (docs/MATH.md §3).
    Axis,
    /// A body's own chart (poles at its tips).
    Body,
    /// No solve: the maneuver is empty.
    None,
}

/// The chart an alternating solve ran in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChartKind {
    /// How it was chosen.
    pub name: ChartName,
    /// Body direction of its north pole.
    pub pole: Vector3<f64>,
}

/// A planned maneuver and how it was found.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The maneuver, executable in the world frame.
    pub maneuver: Maneuver,
    /// The goal it reaches.
    pub goal: Configuration,
    /// The planner that produced it.
    pub planner: PlannerKind,
    /// The chart the alternating solve ran in.
    pub chart: ChartKind,
    /// Number of alternating segments (0 for an empty maneuver).
    pub alternating_segments: usize,
    /// Indices of the segments the alternating solve made: the count the
    /// `segments` option asks for. The others are stages the planner adds
    /// around it (a transfer roll; for a body a tip escape, a tumble or a
    /// tip approach).
    pub solved: std::ops::Range<usize>,
    /// Whether a straight transfer segment comes first.
    pub transfer: bool,
    /// Flow amplitudes `φᵢ` of the alternating segments (rad).
    pub amplitudes: Vec<f64>,
    /// Field of the first alternating segment; the others alternate.
    pub first_field: Field,
    /// For a shortest plan, the evidence of its optimality.
    pub optimality: Option<Optimality>,
    /// Levenberg–Marquardt iterations spent, over every attempt.
    pub iterations: usize,
    /// Solves attempted.
    pub attempts: usize,
    /// End position error measured by world-frame execution, in radii.
    pub position_error: f64,
    /// End rotation error measured by world-frame execution, in rad.
    pub rotation_error: f64,
    /// What each segment is, for planners other than the alternating one
    /// (empty: the layout above, a transfer and then alternating flows).
    pub pieces: Vec<Piece>,
    /// The request's plate limits, for the execution time reported with it.
    pub limits: Limits,
}

/// One segment of a plan, described by the flow it executes: a straight
/// roll is a `g₂` flow of the chart whose meridian it follows, an arc along
/// which the contact follows a latitude circle is a `g₁` flow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// `g₁` (an arc) or `g₂` (a straight line).
    pub field: Field,
    /// Flow amplitude `φ` (rad).
    pub phi: f64,
    /// The step of a multi-step method the segment belongs to (Li–Canny's
    /// 1, 2, 3), if any.
    pub step: Option<u8>,
}
