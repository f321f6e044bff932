//! `plateball-maneuver/1`: maneuvers as the planner writes them
//! ([`ManeuverDoc`]) and as readers need them ([`ManeuverInput`]: only the
//! motion; other tools may add fields).

use super::json::{self, Json};
use super::read::{field_error, number, numbers, string, Object};
use super::request::{shape_from_tree, ConfigDoc};
use super::FormatError;
use crate::config::validate_radius;
use crate::flows::Field;
use crate::numeric::Short;
use crate::planner::{scene_margin, ChartName, Optimality, Plan, PlanRequest, PlannerKind};
use crate::rolling::{execution_time, plate_stops, Limits, Maneuver, Roller, Segment};
use crate::scene::Scene;
use crate::shape::Shape;
use crate::surface::shared_surface;
use nalgebra::Vector2;
use serde::Serialize;

/// The `format` tag of maneuvers written by this version.
pub const MANEUVER_FORMAT: &str = "plateball-maneuver/1";
/// Longest segment a maneuver may hold, in radii (body sizes): beyond it
/// double precision cannot place the ball to the checked 1e-9.
pub const MAX_SEGMENT_LENGTH: f64 = 1e7;
/// Largest turn of a segment's velocity, rad.
pub const MAX_SEGMENT_TURN: f64 = 1e7;

/// What a segment of a planned maneuver is (informative; readers need only
/// the motion).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SegmentKind {
    /// A `g₁` flow: a circular arc (straight when its latitude is 0).
    Arc,
    /// A `g₂` flow: a straight line along a meridian of the body.
    Line,
    /// A straight transfer roll before the alternating part.
    Transfer,
    /// A constant-curvature arc of a body's contact point that is neither
    /// a `g₁` nor a `g₂` flow (the shortest planner's, for a body): its
    /// flow is integrated.
    Curve,
}

/// A segment as JSON. `kind` and `amplitude` are informative extras.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SegmentDoc {
    /// Duration `T > 0`.
    pub duration: f64,
    /// Centre velocity at the segment's start.
    pub velocity: [f64; 2],
    /// Turn rate of the velocity, rad per time unit, counter-clockwise.
    pub turn_rate: f64,
    /// What the segment is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kind: Option<SegmentKind>,
    /// Flow amplitude `φᵢ / Tᵢ` (rad per time unit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    /// The step of a multi-step method (Li–Canny: 1, 2 or 3).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step: Option<u8>,
}

/// The upper plate's limits a maneuver's execution time assumes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LimitsDoc {
    /// Plate speed, world units per second.
    pub speed: f64,
    /// Plate acceleration along its path, world units per second².
    pub acceleration: f64,
}

impl From<&Limits> for LimitsDoc {
    fn from(l: &Limits) -> Self {
        Self {
            speed: l.speed,
            acceleration: l.acceleration,
        }
    }
}

/// Accuracy of a maneuver's end, measured by executing it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EndErrorDoc {
    /// Position error, radii.
    pub position: f64,
    /// Rotation error, rad.
    pub rotation: f64,
}

/// Which chart the solve ran in.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChartDoc {
    /// How it was chosen.
    pub name: ChartName,
    /// Body direction of its north pole.
    pub pole: [f64; 3],
}

/// A `plateball-maneuver/1` document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ManeuverDoc {
    /// Always [`MANEUVER_FORMAT`].
    pub format: String,
    /// Ball radius (for a body: its length unit, the largest `ρ`).
    pub radius: f64,
    /// The rolling body, if not the ball of `radius`; segments then give
    /// the contact point's motion.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shape: Option<Shape>,
    /// Start configuration.
    pub start: ConfigDoc,
    /// Goal configuration (optional on input).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal: Option<ConfigDoc>,
    /// The request's scene (`workspace`, `obstacles`, and the `margin` in
    /// force), which `plateball check` verifies the path against.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub scene: Option<Scene>,
    /// The segments, executed in order.
    pub segments: Vec<SegmentDoc>,
    /// Planner that made it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub planner: Option<PlannerKind>,
    /// Chart of the alternating solve.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub chart: Option<ChartDoc>,
    /// `true` when no segment meets the next at a corner (no plate stop);
    /// absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub smooth: Option<bool>,
    /// A shortest plan's evidence of optimality.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub optimality: Option<Optimality>,
    /// Levenberg–Marquardt iterations spent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iterations: Option<u64>,
    /// Wall time of the plan, µs (set by the CLI and the wasm boundary).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub solve_time_us: Option<f64>,
    /// Centre path length, world units.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub path_length: Option<f64>,
    /// Upper-plate travel (twice the path length), world units.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plate_travel: Option<f64>,
    /// Total duration.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Number of segments.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub segment_count: Option<u64>,
    /// Corners where the heading jumps by more than 1e-6 rad: the plate
    /// stops there (the start and the end not counted).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plate_stops: Option<u64>,
    /// Seconds the upper plate needs under `limits` (a trapezoidal speed
    /// profile along each corner-free run; reported, not applied).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub execution_time: Option<f64>,
    /// The limits `execution_time` assumes (the request's, or the defaults).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub limits: Option<LimitsDoc>,
    /// End error measured by world-frame execution.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub end_error: Option<EndErrorDoc>,
    /// The request's `id`, copied.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Json>,
}

impl ManeuverDoc {
    /// The document of a plan for `request`: [`ManeuverDoc::from_plan`]
    /// with the request's scene echoed, its margin resolved.
    pub fn of_request(plan: &Plan, request: &PlanRequest, id: Option<Json>) -> Self {
        let mut doc = Self::from_plan(plan, id);
        doc.scene = request.scene.as_ref().map(|s| match scene_margin(request) {
            Ok(Some(m)) => s.with_margin(m).unwrap_or_else(|_| s.clone()),
            _ => s.clone(),
        });
        doc
    }

    /// The document of a plan.
    pub fn from_plan(plan: &Plan, id: Option<Json>) -> Self {
        let m = &plan.maneuver;
        let n = m.segments.len();
        let first_alternating = n.saturating_sub(plan.alternating_segments);
        let segments = m
            .segments
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let piece = plan.pieces.get(i);
                let (kind, amplitude) = if let Some(p) = piece {
                    let kind = match p.field {
                        Field::G1 => SegmentKind::Arc,
                        Field::G2 => SegmentKind::Line,
                    };
                    (kind, p.phi / s.duration)
                } else if plan.planner == PlannerKind::Shortest {
                    // A body's shortest plan: its arcs are no chart flows.
                    (SegmentKind::Curve, s.length() / m.radius() / s.duration)
                } else if i < first_alternating {
                    (SegmentKind::Transfer, s.length() / m.radius() / s.duration)
                } else {
                    let j = i - first_alternating;
                    let kind = match Field::alternating(plan.first_field, j) {
                        Field::G1 => SegmentKind::Arc,
                        Field::G2 => SegmentKind::Line,
                    };
                    (kind, plan.amplitudes[j] / s.duration)
                };
                SegmentDoc {
                    duration: s.duration,
                    velocity: [s.velocity.x, s.velocity.y],
                    turn_rate: s.turn_rate,
                    kind: Some(kind),
                    amplitude: Some(amplitude),
                    step: piece.and_then(|p| p.step),
                }
            })
            .collect();
        Self {
            format: MANEUVER_FORMAT.into(),
            radius: m.radius(),
            shape: m.roller.surface().map(|b| b.shape.clone()),
            start: (&m.start).into(),
            goal: Some((&plan.goal).into()),
            scene: None,
            segments,
            planner: Some(plan.planner),
            chart: Some(ChartDoc {
                name: plan.chart.name,
                pole: plan.chart.pole.into(),
            }),
            smooth: (plate_stops(m) == 0).then_some(true),
            optimality: plan.optimality,
            iterations: Some(plan.iterations as u64),
            solve_time_us: None,
            path_length: Some(m.path_length()),
            plate_travel: Some(m.plate_travel()),
            duration: Some(m.duration()),
            segment_count: Some(n as u64),
            plate_stops: Some(plate_stops(m) as u64),
            execution_time: Some(execution_time(m, &plan.limits)),
            limits: Some((&plan.limits).into()),
            end_error: Some(EndErrorDoc {
                position: plan.position_error,
                rotation: plan.rotation_error,
            }),
            id,
        }
    }
}

/// What a reader of `plateball-maneuver/1` needs of a segment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SegmentMotion {
    /// Duration `T > 0`.
    pub duration: f64,
    /// Centre velocity at the segment's start.
    pub velocity: [f64; 2],
    /// Turn rate of the velocity, rad per time unit, counter-clockwise.
    pub turn_rate: f64,
}

/// What a reader of `plateball-maneuver/1` needs: every other field of
/// [`ManeuverDoc`] is ignored. Reading only these keeps `sample` in wasm
/// fast and its module small.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ManeuverInput {
    /// Must be [`MANEUVER_FORMAT`].
    pub format: String,
    /// Ball radius.
    pub radius: f64,
    /// The rolling body, if not the ball.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shape: Option<Shape>,
    /// Start configuration.
    pub start: ConfigDoc,
    /// Goal configuration, if given (`plateball check` needs it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal: Option<ConfigDoc>,
    /// The segments, executed in order.
    pub segments: Vec<SegmentMotion>,
}

impl ManeuverInput {
    /// Parses a maneuver from JSON text (fields other than these are ignored).
    pub fn from_json(text: &str) -> Result<Self, FormatError> {
        Self::from_tree(&json::parse(text)?)
    }

    /// Reads a maneuver from a tree: `format`, `radius`, `shape`, `start`,
    /// `goal` and each segment's `duration`, `velocity`, `turn_rate`; other
    /// fields, which other tools may add, are ignored.
    pub fn from_tree(value: &Json) -> Result<Self, FormatError> {
        let o = Object::of(value, "")?;
        let format = string(o.required("format")?, "format")?.to_string();
        if format != MANEUVER_FORMAT {
            return Err(field_error(
                "format",
                format!("expected {MANEUVER_FORMAT:?}, got {format:?}"),
            ));
        }
        let segments = match o.required("segments")? {
            Json::Array(items) => items
                .iter()
                .enumerate()
                .map(|(i, item)| {
                    let s = Object::of(item, &format!("segments[{i}]"))?;
                    Ok(SegmentMotion {
                        duration: number(s.required("duration")?, &s.path("duration"))?,
                        velocity: numbers(s.required("velocity")?, &s.path("velocity"))?,
                        turn_rate: number(s.required("turn_rate")?, &s.path("turn_rate"))?,
                    })
                })
                .collect::<Result<_, FormatError>>()?,
            other => {
                return Err(field_error(
                    "segments",
                    format!("expected an array, got {}", other.kind()),
                ))
            }
        };
        Ok(Self {
            format,
            radius: number(o.required("radius")?, "radius")?,
            shape: o
                .get("shape")
                .map(|v| shape_from_tree(v, "shape"))
                .transpose()?,
            start: ConfigDoc::from_tree(o.required("start")?, "start")?,
            goal: o
                .get("goal")
                .map(|v| ConfigDoc::from_tree(v, "goal"))
                .transpose()?,
            segments,
        })
    }

    /// Validates into an executable [`Maneuver`]; errors name the field.
    /// Each segment must last a finite time `> 0`, move at most
    /// [`MAX_SEGMENT_LENGTH`] length units and turn at most
    /// [`MAX_SEGMENT_TURN`] rad.
    pub fn to_maneuver(&self) -> Result<Maneuver, FormatError> {
        if self.format != MANEUVER_FORMAT {
            return Err(field_error(
                "format",
                format!("expected {MANEUVER_FORMAT:?}, got {:?}", self.format),
            ));
        }
        let radius = validate_radius(self.radius)?;
        let roller = match &self.shape {
            None => Roller::Ball(radius),
            Some(Shape::Sphere { radius: r }) => {
                if *r != radius {
                    return Err(field_error(
                        "radius",
                        format!(
                            "{} disagrees with shape.radius {}",
                            Short(radius),
                            Short(*r)
                        ),
                    ));
                }
                Roller::Ball(radius)
            }
            Some(shape) => Roller::Body(shared_surface(shape)?),
        };
        let start = self.start.to_configuration("start")?;
        if let Some(goal) = &self.goal {
            goal.to_configuration("goal")?;
        }
        let unit = roller.unit();
        let segments = self
            .segments
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let name = |f: &str| format!("segments[{i}].{f}");
                if !(s.duration.is_finite() && s.duration > 0.0) {
                    return Err(field_error(
                        &name("duration"),
                        format!("must be a finite number > 0, got {}", Short(s.duration)),
                    ));
                }
                if !s.velocity.iter().all(|v| v.is_finite()) {
                    return Err(field_error(&name("velocity"), "must be finite"));
                }
                if !s.turn_rate.is_finite() {
                    return Err(field_error(&name("turn_rate"), "must be finite"));
                }
                let segment = Segment {
                    duration: s.duration,
                    velocity: Vector2::from(s.velocity),
                    turn_rate: s.turn_rate,
                };
                let length = segment.length() / unit;
                if length.is_nan() || length > MAX_SEGMENT_LENGTH {
                    return Err(field_error(
                        &format!("segments[{i}]"),
                        format!(
                            "moves {} radii, more than the limit of {}",
                            Short(length),
                            Short(MAX_SEGMENT_LENGTH)
                        ),
                    ));
                }
                let turn = (s.turn_rate * s.duration).abs();
                if turn.is_nan() || turn > MAX_SEGMENT_TURN {
                    return Err(field_error(
                        &format!("segments[{i}]"),
                        format!(
                            "turns {} rad, more than the limit of {}",
                            Short(turn),
                            Short(MAX_SEGMENT_TURN)
                        ),
                    ));
                }
                Ok(segment)
            })
            .collect::<Result<_, _>>()?;
        Ok(Maneuver {
            roller,
            start,
            segments,
        })
    }
}
