//! The planners, one file each, over shared pieces: the request and its
//! limits (`options`), a plan (`plan`), Levenberg–Marquardt with the exact
//! Jacobian (`lm`), and the assembly that executes and accepts every plan
//! (`assemble`). [`plan`] picks the planner.
//!
//! * `ball`: the paper's alternating planner for the ball (eqs. 12–15),
//!   globalised by a reduced canonical problem and its seed table
//!   (`canonical`), rotated charts and transfer rolls;
//! * `body`: the same alternating scheme for any body of revolution;
//! * `straight`: straight rolls only, three or four (Hammersley, Becker),
//!   over the roll algebra of `rolls`;
//! * `li_canny`: Li and Canny's three-step method for the ball;
//! * `study`: the paper's open question (how many segments suffice),
//!   measured on a grid of goals.

mod assemble;
mod ball;
mod body;
mod canonical;
mod li_canny;
mod lm;
mod local;
mod options;
mod plan;
mod rolls;
mod scene;
mod shortest;
mod straight;
mod study;

pub use options::{
    PlanError, PlanOptions, PlanRequest, PlannerKind, Refusal, Timing, DEFAULT_MAX_ITERATIONS,
    DEFAULT_POLE_MARGIN, DEFAULT_TOLERANCE, MAX_ITERATIONS, MAX_LIMIT, MAX_POSITION_RADII,
    MAX_TOLERANCE, MIN_ITERATIONS, MIN_TOLERANCE, RELATIVE_POSITION_FLOOR,
};
pub use plan::{ChartKind, ChartName, Optimality, Piece, Plan};
pub use scene::{
    bench_body_scenes, bench_scenes, planar_bound, scene_margin, SceneCase, SceneFamily,
    MIN_MARGIN, PASSAGE_WIDTH,
};
pub use shortest::SHORTEST_PIECES;
pub use straight::{straight_search, StraightSearch};
pub use study::{
    study_segments, Axis, Continuation, GoalResult, SegmentStudy, StudyGrid, Tally, STUDY_TOLERANCE,
};

use crate::shape::Shape;
use crate::surface::{shared_surface, Surface};
use std::sync::Arc;

/// Plans a maneuver from `request.start` to `request.goal`.
///
/// Deterministic for a given request. Every returned plan has been executed
/// through the world-frame segment flows and reaches the goal within
/// `options.tolerance`.
///
/// ```
/// use plateball::{plan, Configuration, PlanRequest};
/// use nalgebra::{UnitQuaternion, Vector2, Vector3};
///
/// let goal = Configuration {
///     position: Vector2::new(2.0, -1.0),
///     orientation: UnitQuaternion::from_scaled_axis(Vector3::z() * 1.0),
/// };
/// let p = plan(&PlanRequest::new(Configuration::identity(), goal, 1.0)).unwrap();
/// // Executing the segments in the world frame reaches the goal.
/// let end = p.maneuver.end();
/// assert!(end.position_distance(&goal) < 1e-9);
/// assert!(end.rotation_distance(&goal) < 1e-9);
/// ```
pub fn plan(request: &PlanRequest) -> Result<Plan, PlanError> {
    match &request.scene {
        Some(scene) => scene::plan(request, scene, unconstrained),
        None => unconstrained(request),
    }
}

/// [`plan`] without looking at the scene.
fn unconstrained(request: &PlanRequest) -> Result<Plan, PlanError> {
    match request.options.planner {
        PlannerKind::Auto | PlannerKind::Alternating => {}
        PlannerKind::Shortest => return plan_shortest(request, SHORTEST_PIECES),
        PlannerKind::Straight => {
            options::validate(request)?;
            return straight::plan(request);
        }
        PlannerKind::LiCanny => {
            options::validate(request)?;
            return li_canny::plan(request);
        }
        PlannerKind::Scene => {
            return Err(PlanError::BadOption {
                option: "planner",
                message: "\"scene\" names the plans the scene planner makes; ask for \"auto\""
                    .into(),
            })
        }
    }
    match &request.shape {
        None | Some(Shape::Sphere { .. }) => {
            options::validate(request)?;
            ball::plan(request)
        }
        Some(shape) => {
            let surface = shared_surface(shape)?;
            plan_on_surface(request, surface)
        }
    }
}

/// The shortest planner with a chosen family size: `pieces` G1 arcs (8,
/// 16, 32 or 64; [`plan`] uses [`SHORTEST_PIECES`]). For convergence
/// studies: the length found for N, 2N and 4N arcs shows how far the
/// family is from the continuous optimum.
pub fn plan_shortest(request: &PlanRequest, pieces: usize) -> Result<Plan, PlanError> {
    match &request.shape {
        None | Some(Shape::Sphere { .. }) => {
            options::validate(request)?;
            shortest::plan(request, pieces)
        }
        Some(shape) => shortest::plan_body(request, shared_surface(shape)?, pieces),
    }
}

/// Plans on any surface of revolution with the shape-agnostic planner,
/// the sphere included (which [`plan`] sends to its faster special path).
pub fn plan_on_surface(request: &PlanRequest, surface: Arc<Surface>) -> Result<Plan, PlanError> {
    let mut unit = request.clone();
    unit.radius = surface.size;
    options::validate(&unit)?;
    match (body::plan(&unit, surface.clone()), request.options.segments) {
        // A forced count can be impossible or too hard from here (five
        // segments leave no freedom): say so, if the default count works.
        (Err(PlanError::Exhausted { .. }), Some(n)) => {
            unit.options.segments = None;
            let free = body::plan(&unit, surface)?;
            Err(PlanError::BadOption {
                option: "segments",
                message: format!(
                    "no {n}-segment maneuver found for this goal; without `segments` the \
                     planner finds one of {} segments",
                    free.maneuver.segments.len()
                ),
            })
        }
        (result, _) => result,
    }
}
