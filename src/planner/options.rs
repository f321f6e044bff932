//! What a plan is asked for: the request, its options and their limits, and
//! why a plan can fail.

use crate::config::{validate_radius, Configuration, InputError};
use crate::numeric::Short;
use crate::rolling::Limits;
use crate::scene::Scene;
use crate::shape::{Shape, ShapeError};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Default end-error tolerance, in radii and radians.
pub const DEFAULT_TOLERANCE: f64 = 1e-9;
/// Default cap on Levenberg–Marquardt iterations per solve.
pub const DEFAULT_MAX_ITERATIONS: usize = 60;
/// Farthest a position may lie from the origin, in radii: beyond it double
/// precision cannot resolve the default 1e-9 radii of the acceptance test.
pub const MAX_POSITION_RADII: f64 = 1e5;
/// Smallest accepted tolerance, radii and rad (near the origin; far from it
/// [`RELATIVE_POSITION_FLOOR`] of the distance, when that is larger).
pub const MIN_TOLERANCE: f64 = 1e-13;
/// Largest accepted tolerance, radii and rad.
pub const MAX_TOLERANCE: f64 = 1e-2;
/// The finest tolerance relative to the distance from the origin that
/// double precision supports.
pub const RELATIVE_POSITION_FLOOR: f64 = 1e-14;
/// Most iterations per solve.
pub const MAX_ITERATIONS: usize = 10_000;
/// Fewest iterations per solve: fewer cannot converge from any seed.
pub const MIN_ITERATIONS: usize = 10;
/// Default margin (rad) that knot latitudes keep from the chart poles.
pub const DEFAULT_POLE_MARGIN: f64 = 0.1;
/// Largest plate speed (world units/s) or acceleration (world units/s²)
/// a request may give in `limits`.
pub const MAX_LIMIT: f64 = 1e12;

/// Which planner to use, and which one made a plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PlannerKind {
    /// Let the library choose (today: the alternating planner, with the
    /// segment count chosen per goal).
    #[default]
    Auto,
    /// The alternating g₁/g₂ planner of the paper (eq. 15).
    Alternating,
    /// The shortest plan within a family of G1 arcs (no corner: the plate
    /// never stops).
    Shortest,
    /// Straight rolls only (Hammersley: three rolls reach any goal).
    Straight,
    /// Li and Canny's three-step method.
    #[serde(rename = "li-canny")]
    LiCanny,
    /// Made by the scene planner (docs/MATH.md §11): the contact point's
    /// free path rolled exactly, with orientation corrections where there
    /// is room. `auto` chooses it for a request with a scene whose plain
    /// plan breaks a constraint; a request cannot name it.
    Scene,
}

impl PlannerKind {
    /// Every planner a request may name, in the order the documentation
    /// lists them.
    pub const ALL: [PlannerKind; 5] = [
        PlannerKind::Auto,
        PlannerKind::Alternating,
        PlannerKind::Shortest,
        PlannerKind::Straight,
        PlannerKind::LiCanny,
    ];

    /// The JSON name.
    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::Auto => "auto",
            PlannerKind::Alternating => "alternating",
            PlannerKind::Shortest => "shortest",
            PlannerKind::Straight => "straight",
            PlannerKind::LiCanny => "li-canny",
            PlannerKind::Scene => "scene",
        }
    }
}

/// How segment durations are chosen (rolling is rate-independent, so this
/// changes only the timing, not the path).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Timing {
    /// Every segment lasts one time unit (the paper's equal `T`).
    #[default]
    Equal,
    /// Durations proportional to length: the centre moves at one radius per
    /// time unit.
    Length,
}

impl Timing {
    /// Every timing, default first.
    pub const ALL: [Timing; 2] = [Timing::Equal, Timing::Length];

    /// The JSON name.
    pub fn name(self) -> &'static str {
        match self {
            Timing::Equal => "equal",
            Timing::Length => "length",
        }
    }
}

/// Options of a plan.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanOptions {
    /// Number of alternating segments (5, 7 or 9); `None` lets the planner
    /// choose. A straight transfer segment may come first in either case.
    pub segments: Option<usize>,
    /// The planner.
    pub planner: PlannerKind,
    /// Seed of the deterministic restarts.
    pub seed: u64,
    /// Largest accepted end error, in radii (position) and rad (rotation).
    pub tolerance: f64,
    /// Cap on iterations of one Levenberg–Marquardt solve.
    pub max_iterations: usize,
    /// Segment timing; `None` is the planner's default (`Equal` for the
    /// alternating planner, whose segments meet at corners; `Length`, unit
    /// speed, for the shortest, whose plate never stops).
    pub timing: Option<Timing>,
    /// Margin (rad) that knot latitudes keep from the chart poles.
    pub pole_margin: f64,
    /// Speed and acceleration limits of the upper plate, for the reported
    /// execution time (not applied to the segments' durations).
    pub limits: Limits,
}

impl Default for PlanOptions {
    fn default() -> Self {
        Self {
            segments: None,
            planner: PlannerKind::Auto,
            seed: 0,
            tolerance: DEFAULT_TOLERANCE,
            max_iterations: DEFAULT_MAX_ITERATIONS,
            timing: None,
            pole_margin: DEFAULT_POLE_MARGIN,
            limits: Limits::default(),
        }
    }
}

/// A validated plan request.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanRequest {
    /// Start configuration.
    pub start: Configuration,
    /// Goal configuration.
    pub goal: Configuration,
    /// Ball radius, world units (for a non-round body: ignored, its
    /// length unit is [`crate::Surface::size`]).
    pub radius: f64,
    /// The rolling body; `None` is the ball of `radius`.
    pub shape: Option<Shape>,
    /// Where the contact point may go (workspace, obstacles, margin);
    /// `None`: anywhere.
    pub scene: Option<Scene>,
    /// Options.
    pub options: PlanOptions,
}

impl PlanRequest {
    /// A request with default options, radius `radius`.
    pub fn new(start: Configuration, goal: Configuration, radius: f64) -> Self {
        Self {
            start,
            goal,
            radius,
            shape: None,
            scene: None,
            options: PlanOptions::default(),
        }
    }

    /// A request for `shape`, default options.
    pub fn for_shape(start: Configuration, goal: Configuration, shape: Shape) -> Self {
        let radius = match shape {
            Shape::Sphere { radius } => radius,
            _ => 1.0,
        };
        Self {
            start,
            goal,
            radius,
            shape: Some(shape),
            scene: None,
            options: PlanOptions::default(),
        }
    }
}

/// Why a plan could not be made.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanError {
    /// A configuration or the radius is invalid.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The shape is invalid or cannot be planned for (cylinders, cones,
    /// non-convex profiles).
    #[error(transparent)]
    Shape(#[from] ShapeError),
    /// An option is out of range; `option` names it.
    #[error("{option}: {message}")]
    BadOption {
        /// The option's field name, e.g. `segments`.
        option: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// No maneuver exists that keeps the scene's constraints (or none the
    /// planner may look for: a passage narrower than it guarantees);
    /// `reason` says why in a word a program can read.
    #[error("{message}")]
    Refused {
        /// Why, machine-readable.
        reason: Refusal,
        /// The obstacle concerned (its index in `obstacles`), if one is.
        obstacle: Option<usize>,
        /// Why, in words that name the field.
        message: String,
    },
    /// The solver found no maneuver within its bounded effort. On a valid
    /// goal this is a bug: please report it with the goal printed here.
    #[error(
        "planner exhausted without a solution (a bug; please report): start {}, goal {}, radius {}",
        list(.start),
        list(.goal),
        Short(*.radius)
    )]
    Exhausted {
        /// Start as `[x, y, w, qx, qy, qz]`.
        start: [f64; 6],
        /// Goal as `[x, y, w, qx, qy, qz]`.
        goal: [f64; 6],
        /// Ball radius.
        radius: f64,
    },
}

/// Why a request with a scene has no plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Refusal {
    /// The start's contact point is inside an obstacle or closer to it
    /// than the margin.
    StartInObstacle,
    /// The goal's contact point is inside an obstacle or closer to it than
    /// the margin.
    GoalInObstacle,
    /// The start's contact point is outside the workspace.
    StartOutsideWorkspace,
    /// The goal's contact point is outside the workspace.
    GoalOutsideWorkspace,
    /// No free path joins start and goal (a wall, or no passage wide
    /// enough for the body plus the margin).
    Disconnected,
    /// The only passages are narrower than the planner guarantees to pass.
    TooNarrow,
}

impl Refusal {
    /// The JSON name (`"start_in_obstacle"`, …).
    pub fn name(self) -> &'static str {
        match self {
            Refusal::StartInObstacle => "start_in_obstacle",
            Refusal::GoalInObstacle => "goal_in_obstacle",
            Refusal::StartOutsideWorkspace => "start_outside_workspace",
            Refusal::GoalOutsideWorkspace => "goal_outside_workspace",
            Refusal::Disconnected => "disconnected",
            Refusal::TooNarrow => "too_narrow",
        }
    }
}

/// `[a, b, …]` exactly (shortest round-trip digits, `{:e}`), so that a
/// report reproduces the goal.
fn list(xs: &[f64]) -> String {
    let parts: Vec<String> = xs.iter().map(|x| format!("{x:e}")).collect();
    format!("[{}]", parts.join(", "))
}

/// Checks the request's numbers and options against their limits; errors
/// name the field.
pub(super) fn validate(request: &PlanRequest) -> Result<(), PlanError> {
    validate_radius(request.radius)?;
    for (config, field) in [(&request.start, "start"), (&request.goal, "goal")] {
        if !config.position.iter().all(|c| c.is_finite()) {
            return Err(InputError::NonFinite {
                field: format!("{field}.position"),
            }
            .into());
        }
        if !config.orientation.coords.iter().all(|c| c.is_finite()) {
            return Err(InputError::NonFinite {
                field: format!("{field}.orientation"),
            }
            .into());
        }
    }
    // Positions before the options: a tolerance that cannot be met is a
    // consequence of a far position, so the position is what to name.
    for (config, field) in [(&request.start, "start"), (&request.goal, "goal")] {
        let far = config.position.amax() / request.radius;
        if far > MAX_POSITION_RADII {
            return Err(InputError::OutOfRange {
                field: format!("{field}.position"),
                value: far,
                limit: MAX_POSITION_RADII,
            }
            .into());
        }
    }
    let o = &request.options;
    if let Some(n) = o.segments {
        if ![5, 7, 9].contains(&n) {
            return Err(PlanError::BadOption {
                option: "segments",
                message: format!("must be 5, 7 or 9, got {n}"),
            });
        }
    }
    if !(o.tolerance.is_finite() && (MIN_TOLERANCE..=MAX_TOLERANCE).contains(&o.tolerance)) {
        return Err(PlanError::BadOption {
            option: "tolerance",
            message: format!(
                "must be in [{}, {}], got {}",
                Short(MIN_TOLERANCE),
                Short(MAX_TOLERANCE),
                Short(o.tolerance)
            ),
        });
    }
    // Double precision resolves a position p (radii) to about 1e-16·p, and a
    // maneuver sums a few dozen such terms.
    let far = request
        .start
        .position
        .amax()
        .max(request.goal.position.amax())
        / request.radius;
    let finest = RELATIVE_POSITION_FLOOR * far;
    if o.tolerance < finest {
        return Err(PlanError::BadOption {
            option: "tolerance",
            message: format!(
                "{} is finer than double precision resolves positions {} radii from the \
                 origin (at least {} of their distance, here {})",
                Short(o.tolerance),
                Short(far),
                Short(RELATIVE_POSITION_FLOOR),
                Short(finest)
            ),
        });
    }
    if !(MIN_ITERATIONS..=MAX_ITERATIONS).contains(&o.max_iterations) {
        return Err(PlanError::BadOption {
            option: "max_iterations",
            message: format!(
                "must be in [{MIN_ITERATIONS}, {MAX_ITERATIONS}], got {}",
                o.max_iterations
            ),
        });
    }
    for (value, option) in [
        (o.limits.speed, "limits.speed"),
        (o.limits.acceleration, "limits.acceleration"),
    ] {
        if !(value.is_finite() && value > 0.0 && value <= MAX_LIMIT) {
            return Err(PlanError::BadOption {
                option,
                message: format!(
                    "must be a number in (0, {}], got {}",
                    Short(MAX_LIMIT),
                    Short(value)
                ),
            });
        }
    }
    if !(o.pole_margin.is_finite() && (0.0..=0.5).contains(&o.pole_margin)) {
        return Err(PlanError::BadOption {
            option: "pole_margin",
            message: format!("must be in [0, 0.5], got {}", Short(o.pole_margin)),
        });
    }
    Ok(())
}
