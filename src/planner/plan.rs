//! A plan: the maneuver a planner found and how it found it.

use super::options::PlannerKind;
use crate::config::Configuration;
use crate::flows::Field;
use crate::rolling::Maneuver;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// What a segment of a planned maneuver is (informative; readers need only
/// the motion).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SegmentKind {
    /// A `g₁` flow: a circular arc (straight when its latitude is 0).
    Arc,
    /// A `g₂` flow: a straight line along a meridian of the body.
    Line,
    /// A straight transfer roll before the alternating part.
    Transfer,
}

/// Evidence that a shortest plan is a strict local minimum of its family.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Optimality {
    /// The family the plan is optimal in: `"g1-arcs"`, paths of equal-length
    /// arcs with a continuous heading.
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
    /// What each segment of the maneuver is.
    pub kinds: Vec<SegmentKind>,
    /// No corner: the heading is continuous from segment to segment, so the
    /// plate never has to stop.
    pub smooth: bool,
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
}
