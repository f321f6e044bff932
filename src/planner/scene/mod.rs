//! Planning in a scene (docs/MATH.md §11): the contact point must stay in
//! the workspace and keep the margin from every obstacle.
//!
//! 1. **Where start and goal are.** A start or goal closer to an obstacle
//!    than the margin, or outside the workspace, is refused with its
//!    reason; so is a pair the free space does not connect (`path`).
//! 2. **The plain plan.** The planner the request names plans without the
//!    scene; a plan whose path keeps every constraint is returned as it is,
//!    so an open scene costs a plan and one exact check. For `"shortest"`
//!    that is the shortest plan itself; when it leaves the free space the
//!    scene plan of step 3 is returned instead (`planner: "scene"`).
//! 3. **The ball: a free path rolled exactly, then corrected** (`path`,
//!    `correct`, `train`). The shortest planar path of the contact point
//!    (kept [`PATH_CLEARANCE`] off the grown obstacles) is rolled along: it
//!    fixes the position exactly. What is left is a rotation, removed by a
//!    closed maneuver at a site with room: the alternating planner's own
//!    plan for the in-place goal, or `k` repeats of its plan for the
//!    `k`-th root (a maneuver of size ε wanders about 1.5 ε^{1/3}), or in a
//!    corridor a train of thin loops of straight rolls.
//! 4. **Bodies** (`body`): the same free path rolled exactly (a segment
//!    prescribes the contact path; the orientation is integrated), and the
//!    rotation left removed at a site by a train of loops solved on the
//!    body's executed turn (`train::body_train`).
//!
//! Every returned plan is executed in closed form and its path checked
//! against the scene in closed form (`crate::scene::check_path`).

mod bench;
mod body;
mod correct;
mod path;
mod train;

pub use bench::{bench_body_scenes, bench_scenes, planar_bound, SceneCase, SceneFamily};

use super::assemble::{accept, direct_plan};
use super::options::{PlanError, PlanRequest, PlannerKind, Refusal, MAX_POSITION_RADII};
use super::plan::{Piece, Plan};
use crate::config::Configuration;
use crate::flows::Field;
use crate::numeric::Short;
use crate::rolling::{Maneuver, Roller, Segment};
use crate::scene::{check_path, FreeSpace, Limit, Scene, Stroke};
use crate::shape::Shape;
use crate::surface::{shared_surface, Surface};
use nalgebra::Vector2;

/// Narrowest passage (radii, body sizes) through which a plan is
/// guaranteed: start and goal joined by a free passage at least this wide
/// get a plan; narrower ones may be refused as `too_narrow`.
pub const PASSAGE_WIDTH: f64 = 1e-3;
/// Clearance (radii) the rolled free path keeps from the grown obstacles,
/// far below [`PASSAGE_WIDTH`] and far above rounding.
const PATH_CLEARANCE: f64 = 1e-7;
/// Smallest margin (radii): below it the margin could not tell a path that
/// grazes a polygon from one that cuts through its corner within the
/// check's tolerance.
pub const MIN_MARGIN: f64 = 1e-6;
/// Clearance (radii) a plan may lack through rounding and still be
/// returned; `plateball check` allows `CLEARANCE_TOLERANCE` (1e-9).
const ROUNDING: f64 = 1e-12;
/// Clearance (body sizes) above which a plain plan's scene counts as open
/// and the plan is returned without looking for a shorter one round the
/// obstacles.
const OPEN: f64 = 1.0;
/// Most segments a scene plan may have.
const MAX_SEGMENTS: usize = 20_000;

/// The margin a request's scene uses: the one given, else the ball's
/// radius or the body's circumradius (world units).
pub fn scene_margin(request: &PlanRequest) -> Result<Option<f64>, PlanError> {
    let Some(scene) = &request.scene else {
        return Ok(None);
    };
    if let Some(m) = scene.margin() {
        return Ok(Some(m));
    }
    Ok(Some(match &request.shape {
        None | Some(Shape::Sphere { .. }) => request.radius,
        Some(shape) => circumradius(shared_surface(shape)?.as_ref()),
    }))
}

/// The largest distance from a body's origin to its surface, by samples of
/// the meridian refined by golden-section search about the best.
fn circumradius(s: &Surface) -> f64 {
    let (a, b) = s.parameter_range();
    let reach = |v: f64| {
        let m = s.meridian(v);
        (m.rho[0] * m.rho[0] + m.h[0] * m.h[0]).sqrt()
    };
    const N: usize = 512;
    let step = (b - a) / N as f64;
    let best = (0..=N)
        .map(|i| a + step * i as f64)
        .max_by(|x, y| reach(*x).total_cmp(&reach(*y)))
        .unwrap_or(a);
    let (mut lo, mut hi) = ((best - step).max(a), (best + step).min(b));
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..60 {
        let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if reach(x1) > reach(x2) {
            hi = x2;
        } else {
            lo = x1;
        }
    }
    reach(0.5 * (lo + hi)).max(reach(best))
}

fn refuse(reason: Refusal, obstacle: Option<usize>, message: String) -> PlanError {
    PlanError::Refused {
        reason,
        obstacle,
        message,
    }
}

/// Refuses a start or goal whose contact point breaks a constraint.
fn locate(free: &FreeSpace, c: &Configuration, start: bool, unit: f64) -> Result<(), PlanError> {
    let at = free.point(&c.position);
    if at.value >= -ROUNDING * unit {
        return Ok(());
    }
    let field = if start { "start" } else { "goal" };
    Err(match at.limit {
        Some(Limit::Obstacle(i)) => refuse(
            if start {
                Refusal::StartInObstacle
            } else {
                Refusal::GoalInObstacle
            },
            Some(i),
            format!(
                "{field}.position: the contact point is inside obstacles[{i}] or nearer to it \
                 than the margin {} (short by {})",
                Short(free.margin()),
                Short(-at.value)
            ),
        ),
        _ => refuse(
            if start {
                Refusal::StartOutsideWorkspace
            } else {
                Refusal::GoalOutsideWorkspace
            },
            None,
            format!(
                "{field}.position: the contact point is outside the workspace (by {})",
                Short(-at.value)
            ),
        ),
    })
}

/// Whether a maneuver's contact path keeps every constraint (to rounding).
fn fits(free: &FreeSpace, m: &Maneuver) -> bool {
    clearance(free, m) >= -ROUNDING * m.roller.unit()
}

/// The least clearance of a maneuver's contact path (world units).
fn clearance(free: &FreeSpace, m: &Maneuver) -> f64 {
    check_path(free, m.start.position, &strokes(&m.segments)).clearance
}

fn strokes(segments: &[Segment]) -> Vec<Stroke> {
    segments
        .iter()
        .map(|s| Stroke {
            velocity: s.velocity,
            turn_rate: s.turn_rate,
            duration: s.duration,
        })
        .collect()
}

/// Plans `request` in `scene`; `unconstrained` is the planner that ignores
/// it (the plain plan of step 2).
pub(super) fn plan(
    request: &PlanRequest,
    scene: &Scene,
    unconstrained: fn(&PlanRequest) -> Result<Plan, PlanError>,
) -> Result<Plan, PlanError> {
    let kind = request.options.planner;
    if matches!(kind, PlannerKind::Straight | PlannerKind::LiCanny) {
        return Err(PlanError::BadOption {
            option: "planner",
            message: format!(
                "\"{}\" ignores workspace and obstacles; use \"auto\" with a scene",
                kind.name()
            ),
        });
    }
    if request.options.segments.is_some() {
        return Err(PlanError::BadOption {
            option: "segments",
            message: "a plan in a scene chooses its segments; leave segments out".into(),
        });
    }
    let margin = scene_margin(request)?.unwrap_or(request.radius);
    let (unit, roller) = match &request.shape {
        None | Some(Shape::Sphere { .. }) => (request.radius, Roller::Ball(request.radius)),
        Some(shape) => {
            let s = shared_surface(shape)?;
            (s.size, Roller::Body(s))
        }
    };
    let mut plain = request.clone();
    plain.scene = None;
    // The plain request's own checks first (positions, radius, options).
    let plain_plan = unconstrained(&plain);
    if let Err(e) = &plain_plan {
        if !matches!(e, PlanError::Exhausted { .. }) {
            return Err(e.clone());
        }
    }
    if scene.extent() / unit > MAX_POSITION_RADII {
        return Err(PlanError::BadOption {
            option: "obstacles",
            message: format!(
                "the scene reaches {} radii from the origin, more than {}",
                Short(scene.extent() / unit),
                Short(MAX_POSITION_RADII)
            ),
        });
    }
    if margin < MIN_MARGIN * unit {
        return Err(PlanError::BadOption {
            option: "margin",
            message: format!(
                "{} is below the smallest margin, {} radii",
                Short(margin),
                Short(MIN_MARGIN)
            ),
        });
    }
    let free = FreeSpace::new(scene, margin);
    locate(&free, &request.start, true, unit)?;
    locate(&free, &request.goal, false, unit)?;
    let straight = request.start.position_distance(&request.goal);
    let plain = match plain_plan.ok().filter(|p| fits(&free, &p.maneuver)) {
        // The shortest plan, when it keeps the scene, is returned as it is;
        // otherwise the scene plan below answers (its `planner` says so).
        Some(p) if kind == PlannerKind::Shortest => return Ok(p),
        // An open scene (the plain plan stays a body size clear of every
        // constraint), or a plain plan near the straight distance: as it is.
        Some(p)
            if clearance(&free, &p.maneuver) >= OPEN * unit
                || p.maneuver.path_length() <= 1.5 * straight =>
        {
            return Ok(p)
        }
        // Otherwise the scene plan is made too, and the shorter wins.
        other => other,
    };
    let course = match path::course(&free, request, unit) {
        Ok(c) => c,
        Err(e) => return plain.ok_or(e),
    };
    let planned = match roller {
        Roller::Ball(_) => correct::plan_ball(request, &free, &course),
        Roller::Body(surface) => body::plan(request, &free, &course, surface),
    };
    match (planned, plain) {
        (Ok(s), Some(p)) if p.maneuver.path_length() <= s.maneuver.path_length() => Ok(p),
        (Ok(s), _) => Ok(s),
        (Err(_), Some(p)) => Ok(p),
        (Err(e), None) => Err(e),
    }
}

/// A segment of a scene plan and what it is.
#[derive(Debug, Clone, Copy)]
struct Step {
    segment: Segment,
    piece: Piece,
}

/// The steps a piece of a plan is marked with (`Piece::step`).
const ALONG_PATH: u8 = 1;
const CORRECTION: u8 = 2;

/// Accepts the steps as a plan: closed-form execution must reach the goal
/// within tolerance and the path must keep the scene's constraints.
fn finish(
    request: &PlanRequest,
    free: &FreeSpace,
    roller: Roller,
    steps: Vec<Step>,
    iterations: usize,
    attempts: usize,
) -> Option<Plan> {
    if steps.len() > MAX_SEGMENTS {
        return None;
    }
    let unit = roller.unit();
    let (segments, pieces): (Vec<Segment>, Vec<Piece>) =
        steps.into_iter().map(|s| (s.segment, s.piece)).unzip();
    let maneuver = Maneuver {
        roller,
        start: request.start,
        segments,
    };
    // A body's segments along the course and in its trains are neither
    // latitude arcs nor meridian lines: they are integrated (§10(g)).
    let end = match maneuver.roller {
        Roller::Ball(_) => maneuver.end_closed()?,
        Roller::Body(_) => maneuver.end(),
    };
    let errors = accept(&end, &request.goal, unit, request.options.tolerance)?;
    if !fits(free, &maneuver) {
        return None;
    }
    Some(Plan {
        iterations,
        attempts,
        ..direct_plan(
            request,
            maneuver,
            PlannerKind::Scene,
            Field::G2,
            pieces,
            errors,
        )
    })
}

/// The refusal of a scene whose start and goal the free space joins but
/// where no place along the way leaves room for the orientation
/// correction: `what` says what was missing, in plain words.
fn unsolved(request: &PlanRequest, what: &str) -> PlanError {
    let body = match &request.shape {
        None | Some(Shape::Sphere { .. }) => "ball",
        Some(_) => "body",
    };
    refuse(
        Refusal::TooNarrow,
        None,
        format!(
            "obstacles: the free space joins start and goal, but {what}: the {body} cannot be \
             turned to the goal orientation on the way"
        ),
    )
}

/// A straight segment of `d` (world units), with its timing.
fn straight(request: &PlanRequest, d: Vector2<f64>, unit: f64, step: u8) -> Step {
    let length = d.norm();
    let duration = duration(request, length, unit);
    Step {
        segment: Segment {
            duration,
            velocity: d / duration,
            turn_rate: 0.0,
        },
        piece: Piece {
            field: Field::G2,
            phi: length / unit,
            step: Some(step),
        },
    }
}

fn duration(request: &PlanRequest, length: f64, unit: f64) -> f64 {
    match request.options.timing.unwrap_or_default() {
        super::options::Timing::Equal => 1.0,
        super::options::Timing::Length => (length / unit).max(1e-12),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circumradius_of_a_spheroid_is_its_longer_semi_axis() {
        let s = Surface::new(&Shape::Spheroid {
            equatorial: 1.0,
            polar: 1.7,
        })
        .unwrap();
        assert!((circumradius(&s) - 1.7).abs() < 1e-9);
        let o = Surface::new(&Shape::Spheroid {
            equatorial: 1.2,
            polar: 0.6,
        })
        .unwrap();
        assert!((circumradius(&o) - 1.2).abs() < 1e-9);
    }

    #[test]
    fn a_point_just_inside_the_margin_is_refused_and_one_on_it_is_not() {
        let scene = Scene::new(
            None,
            vec![crate::scene::Obstacle::Disc {
                center: [3.0, 0.0],
                radius: 1.0,
            }],
            None,
        )
        .unwrap();
        let free = FreeSpace::new(&scene, 1.0);
        let at = |x: f64| Configuration {
            position: Vector2::new(x, 0.0),
            ..Configuration::identity()
        };
        assert!(locate(&free, &at(1.0), false, 1.0).is_ok());
        match locate(&free, &at(1.01), false, 1.0) {
            Err(PlanError::Refused {
                reason: Refusal::GoalInObstacle,
                obstacle: Some(0),
                ..
            }) => {}
            other => panic!("{other:?}"),
        }
    }
}
