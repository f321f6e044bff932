//! # plateball
//!
//! Exact motion planning for a ball that rolls without slipping, and without
//! spinning about the vertical, between two flat plates: moving the upper plate
//! moves the ball, and the planner finds plate motions that bring the ball from
//! a start to a goal **position and orientation** (R² × SO(3), two inputs).
//! Convex bodies of revolution (spheroids, eggs, user profiles) roll and plan
//! the same way.
//!
//! The method is Bicchi, Prattichizzo & Sastry, *Planning Motions of Rolling
//! Surfaces* (1995): a state feedback puts the rolling kinematics in strictly
//! triangular form, whose two vector fields have closed-form flows (an arc and
//! a straight line of the contact point); 2k+1 alternating constant-input
//! segments solve five boundary equations. Formulas and conventions are those
//! of `docs/MATH.md` (corrected where the paper has typos); the layers of the
//! crate are in `docs/ARCHITECTURE.md`.
//!
//! ```
//! use plateball::{plan, Configuration, PlanRequest};
//! use nalgebra::{UnitQuaternion, Vector2, Vector3};
//!
//! let start = Configuration::identity();
//! let goal = Configuration {
//!     position: Vector2::new(2.0, -1.0),
//!     orientation: UnitQuaternion::from_scaled_axis(Vector3::z() * 1.0),
//! };
//! let plan = plan(&PlanRequest::new(start, goal, 1.0)).unwrap();
//! // Executing the segments in the world frame reaches the goal.
//! let end = plan.maneuver.end();
//! assert!(end.position_distance(&goal) < 1e-9);
//! assert!(end.rotation_distance(&goal) < 1e-9);
//! ```
#![deny(missing_docs)]

// Layers, bottom up (docs/ARCHITECTURE.md); a module imports only from
// layers below its own.
mod chart; // 1: configurations, charts, shapes
mod check; // 5: independent check, analysis, planners
mod config;
mod flows; // 3: the triangular system and its flows
mod format; // 6: interchange formats
mod goals;
mod jet;
mod lie;
mod numeric; // 0: shared numerics
mod planner;
mod rolling; // 4: the world-frame executor
mod scene; // 2: workspace limits and obstacles (geometry)
mod shape;
mod sim; // executing plans: the disturbed plant and its controllers
mod so3;
mod surface; // 2: surfaces of revolution
#[cfg(target_arch = "wasm32")]
mod wasm; // 7: the WebAssembly boundary (the CLI is src/bin)

pub use chart::{axis_charts, contact_of, pair_chart, Chart, ChartPoint};
pub use check::{
    check, integrate_body_rk4, integrate_rk4, CheckReport, BALL_CHECK_TOLERANCE,
    BODY_CHECK_TOLERANCE, DEFAULT_BODY_RK4_STEP, DEFAULT_RK4_STEP,
};
pub use config::{
    unit_quaternion, validate_radius, Configuration, InputError, MAX_RADIUS, MIN_RADIUS,
    QUATERNION_NORM_TOLERANCE,
};
pub use flows::{Field, State};
pub use format::{
    check_record, error_line, plan_record, refusal_line, refusal_of, CellDoc, ChartDoc, ConfigDoc,
    EndErrorDoc, FormatError, Fractions, Json, LimitsDoc, LimitsRequest, ManeuverDoc,
    ManeuverInput, PoseDoc, ProbeDoc, Record, Records, RequestDoc, SampleDoc, SceneInfo,
    SegmentDoc, SegmentKind, SegmentMotion, ShapeInfo, StudyDoc, MANEUVER_FORMAT, MAX_ENTRIES,
    MAX_ID_BYTES, MAX_ID_NESTING, MAX_NESTING, MAX_RECORD_BYTES, MAX_SAFE_INTEGER,
    MAX_SEGMENT_LENGTH, MAX_SEGMENT_TURN, MAX_VALUES, MERIDIAN_SAMPLES, REQUEST_FIELDS,
    STUDY_FORMAT,
};
pub use format::{
    read_simulation, trajectory_csv_row, trajectory_input, trajectory_record, trial_error_line,
    ControllerDoc, SimRequestDoc, Summaries, SummaryDoc, TrajectoryOptions, TrajectorySampleDoc,
    TrialDoc, CONTROLLER_FIELDS, DEFAULT_TRAJECTORY_RATE, DISTURBANCE_FIELDS, SIMULATE_FIELDS,
    TRAJECTORY_CSV_HEADER,
};
pub use goals::{bench_goals, body_bench_pairs, random_orientation};
pub use jet::{Jet, Real};
pub use lie::{
    analyse, analyse_at, contact_state, generic_state, growth_vector, montana_fields,
    triangular_fields, Analysis, Fields, JetField, LieError, LieOptions, Singular,
    DEFAULT_MAX_DEPTH, DEFAULT_RANK_TOLERANCE, LATERAL_TOLERANCE, MAX_DEPTH, POLE_TOLERANCE,
    TIP_OFFSET,
};
pub use planner::{
    bench_body_scenes, bench_scenes, plan, plan_on_surface, plan_shortest, planar_bound,
    scene_margin, straight_search, study_segments, Axis, ChartKind, ChartName, Continuation,
    GoalResult, Optimality, Piece, Plan, PlanError, PlanOptions, PlanRequest, PlannerKind, Refusal,
    SceneCase, SceneFamily, SegmentStudy, StraightSearch, StudyGrid, Tally, Timing,
    DEFAULT_MAX_ITERATIONS, DEFAULT_POLE_MARGIN, DEFAULT_TOLERANCE, MAX_ITERATIONS, MAX_LIMIT,
    MAX_POSITION_RADII, MAX_TOLERANCE, MIN_ITERATIONS, MIN_MARGIN, MIN_TOLERANCE, PASSAGE_WIDTH,
    RELATIVE_POSITION_FLOOR, SHORTEST_PIECES, STUDY_TOLERANCE,
};
pub use rolling::{
    execution_time, plate_stops, trapezoid_time, Limits, Maneuver, Place, Roller, RollingState,
    Run, Segment, TimeLaw, Trajectory, TrajectorySample, CORNER_ANGLE, DEFAULT_ACCELERATION,
    DEFAULT_SPEED, MAX_TRAJECTORY_SAMPLES,
};
pub use scene::{
    check_path, piece_of, point_segment, segment_segment, shortest_path, Arc, Clearance, FreeSpace,
    Limit, Obstacle, PathCheck, Piece as PathPiece, PlanarPath, Scene, SceneError, Stroke,
    Workspace, CLEARANCE_TOLERANCE, MAX_SCENE_CORNERS,
};
pub use shape::{
    Shape, ShapeError, ShapeKind, MAX_ASPECT, MAX_PROFILE_SAMPLES, MAX_TAPER,
    MIN_RELATIVE_CURVATURE,
};
pub use sim::{
    resimulate, run_trial, run_trials, tick_time, trial_seed, Command, ControllerKind,
    ControllerOptions, Disturbance, DisturbanceSpec, Draw, Motion, Plant, Recording, SimError,
    SimRequest, Stats, Trial, DEADBAND, DEFAULT_CONTACT_RATE, DEFAULT_DWELL, DEFAULT_GAIN,
    DEFAULT_MAX_CORRECTIONS, DEFAULT_RATE, DEFAULT_SETTLE, MAX_CORRECTIONS, MAX_RATE, MAX_SECONDS,
    MAX_TICKS, MAX_TRIALS, POSITION_PROCESS, ROTATION_PROCESS,
};
pub use surface::{analysable_surface, shared_surface, BodyPose, Meridian, Surface};
