//! # plateball
//!
//! Exact motion planning for a ball that rolls without slipping, and without
//! spinning about the vertical, between two flat plates: moving the upper plate
//! moves the ball, and the planner finds plate motions that bring the ball from
//! a start to a goal **position and orientation** (R² × SO(3), two inputs).
//!
//! The method is Bicchi, Prattichizzo & Sastry, *Planning Motions of Rolling
//! Surfaces* (1995): a state feedback puts the rolling kinematics in strictly
//! triangular form, whose two vector fields have closed-form flows (an arc and
//! a straight line of the ball centre); 2k+1 alternating constant-input
//! segments solve five boundary equations. Formulas and conventions are those
//! of `MATH.md` (corrected where the paper has typos).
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

mod body;
mod chart;
mod check;
mod config;
mod flows;
mod format;
mod goals;
mod jet;
mod planner;
mod rolling;
mod surface;
#[cfg(target_arch = "wasm32")]
mod wasm;

pub use body::BodyPose;
pub use chart::{axis_charts, contact_of, pair_chart, Chart, ChartPoint};
pub use check::{integrate_body_rk4, integrate_rk4, DEFAULT_RK4_STEP};
pub use config::{
    unit_quaternion, validate_radius, Configuration, InputError, MAX_RADIUS, MIN_RADIUS,
    QUATERNION_NORM_TOLERANCE,
};
pub use flows::{Field, State};
pub use format::{
    struct_fields, ChartDoc, ConfigDoc, EndErrorDoc, FormatError, ManeuverDoc, ManeuverInput,
    RequestDoc, SegmentDoc, SegmentMotion, MANEUVER_FORMAT,
};
pub use goals::{bench_goals, body_bench_pairs, random_orientation};
pub use jet::Real;
pub use planner::{
    plan, plan_on_surface, shared_surface, ChartKind, Plan, PlanError, PlanOptions, PlanRequest,
    PlannerKind, Timing, DEFAULT_MAX_ITERATIONS, DEFAULT_POLE_MARGIN, DEFAULT_TOLERANCE,
    MAX_POSITION_RADII, MIN_ITERATIONS, MIN_TOLERANCE,
};
pub use rolling::{sinc, sinc_prime, Maneuver, RollingState, Segment};
pub use surface::{
    Meridian, Shape, ShapeDoc, ShapeError, Surface, MAX_ASPECT, MAX_PROFILE_SAMPLES, MAX_TAPER,
    MIN_RELATIVE_CURVATURE,
};
mod lie;
pub use lie::{
    analyse, analyse_at, contact_state, generic_state, growth_vector, montana_fields,
    triangular_fields, Analysis, Jet, JetField, LieError, LieOptions, Singular, DEFAULT_MAX_DEPTH,
    DEFAULT_RANK_TOLERANCE, LATERAL_TOLERANCE, MAX_DEPTH, POLE_TOLERANCE, TIP_OFFSET,
};
