//! What a plan is asked for: the request, its options and their limits, and
//! why a plan can fail.

use crate::config::{validate_radius, Configuration, InputError};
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
/// Smallest accepted tolerance (near the origin; it grows with distance).
pub const MIN_TOLERANCE: f64 = 1e-13;
/// Fewest iterations per solve: fewer cannot converge from any seed.
pub const MIN_ITERATIONS: usize = 10;
/// Default margin (rad) that knot latitudes keep from the chart poles.
pub const DEFAULT_POLE_MARGIN: f64 = 0.1;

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
    /// Segment timing.
    pub timing: Timing,
    /// Margin (rad) that knot latitudes keep from the chart poles.
    pub pole_margin: f64,
}

impl Default for PlanOptions {
    fn default() -> Self {
        Self {
            segments: None,
            planner: PlannerKind::Auto,
            seed: 0,
            tolerance: DEFAULT_TOLERANCE,
            max_iterations: DEFAULT_MAX_ITERATIONS,
            timing: Timing::Equal,
            pole_margin: DEFAULT_POLE_MARGIN,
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
    /// length unit is [`Surface::size`]).
    pub radius: f64,
    /// The rolling body; `None` is the ball of `radius`.
    pub shape: Option<Shape>,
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
    /// The solver found no maneuver within its bounded effort. On a valid
    /// goal this is a bug: please report it with the goal printed here.
    #[error(
        "planner exhausted without a solution (a bug; please report): start {}, goal {}, radius {radius}",
        list(.start),
        list(.goal)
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

/// `[a, b, …]` with `Display` (not `Debug`, whose float code would add
/// ~1.7 KB gzipped to the wasm module).
fn list(xs: &[f64]) -> String {
    let parts: Vec<String> = xs.iter().map(|x| x.to_string()).collect();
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
    let o = &request.options;
    if let Some(n) = o.segments {
        if ![5, 7, 9].contains(&n) {
            return Err(PlanError::BadOption {
                option: "segments",
                message: format!("must be 5, 7 or 9, got {n}"),
            });
        }
    }
    // Double precision resolves a position p (radii) to about 1e-16·p, and a
    // maneuver sums a few dozen such terms: ask for no more than that allows.
    let far = request
        .start
        .position
        .amax()
        .max(request.goal.position.amax())
        / request.radius;
    let finest = MIN_TOLERANCE.max(1e-14 * far);
    if !(o.tolerance.is_finite() && o.tolerance >= finest && o.tolerance <= 1e-2) {
        return Err(PlanError::BadOption {
            option: "tolerance",
            // Display, not `{:e}`: LowerExp's float code would push the wasm
            // module over its size budget.
            message: format!(
                "must be in [{finest}, 0.01] for positions {far} radii from the origin, got {}",
                o.tolerance
            ),
        });
    }
    if !(MIN_ITERATIONS..=10_000).contains(&o.max_iterations) {
        return Err(PlanError::BadOption {
            option: "max_iterations",
            message: format!(
                "must be in {MIN_ITERATIONS}..=10000, got {}",
                o.max_iterations
            ),
        });
    }
    if !(o.pole_margin.is_finite() && (0.0..=0.5).contains(&o.pole_margin)) {
        return Err(PlanError::BadOption {
            option: "pole_margin",
            message: format!("must be in [0, 0.5], got {}", o.pole_margin),
        });
    }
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
    Ok(())
}
