//! Plan requests as JSON: the reader every entry point uses (the CLI's
//! lines, the wasm API's objects and text, the element's attributes), and
//! the shape and configuration readers they share with maneuvers.

use super::json::{self, Json};
use super::read::{choice, field_error, number, number_list, numbers, whole, Object};
use super::FormatError;
use crate::config::{validate_radius, Configuration, InputError};
use crate::numeric::Short;
use crate::planner::{PlanOptions, PlanRequest, PlannerKind, Timing};
use crate::rolling::Limits;
use crate::scene::Scene;
use crate::shape::{Shape, ShapeKind};
use serde::Serialize;

/// Longest accepted `id`, written as JSON.
pub const MAX_ID_BYTES: usize = 4096;
/// Deepest accepted nesting inside an `id`.
pub const MAX_ID_NESTING: usize = 16;

/// The fields of a request, in the order they are checked.
pub const REQUEST_FIELDS: [&str; 15] = [
    "start",
    "goal",
    "radius",
    "shape",
    "segments",
    "planner",
    "seed",
    "tolerance",
    "max_iterations",
    "timing",
    "limits",
    "workspace",
    "obstacles",
    "margin",
    "id",
];

/// A configuration as JSON: `{"position":[x,y],"orientation":[w,x,y,z]}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ConfigDoc {
    /// Centre position `[x, y]` (for a body: the contact point).
    pub position: [f64; 2],
    /// Orientation quaternion `[w, x, y, z]`, body → world.
    pub orientation: [f64; 4],
}

impl ConfigDoc {
    /// Reads a configuration at `path` of a tree.
    pub fn from_tree(value: &Json, path: &str) -> Result<Self, FormatError> {
        let o = Object::of(value, path)?;
        o.only(&["position", "orientation"])?;
        Ok(Self {
            position: numbers(o.required("position")?, &o.path("position"))?,
            orientation: numbers(o.required("orientation")?, &o.path("orientation"))?,
        })
    }

    /// Validates into a [`Configuration`]; `field` prefixes errors.
    pub fn to_configuration(&self, field: &str) -> Result<Configuration, InputError> {
        Configuration::from_arrays(self.position, self.orientation, field)
    }
}

impl From<&Configuration> for ConfigDoc {
    fn from(c: &Configuration) -> Self {
        Self {
            position: [c.position.x, c.position.y],
            orientation: c.orientation_array(),
        }
    }
}

/// A plan request as JSON (what `plateball plan` reads, one per line).
///
/// ```
/// use plateball::RequestDoc;
/// let doc = RequestDoc::from_json(r#"{"start":{"position":[0,0],"orientation":[1,0,0,0]},
///     "goal":{"position":[2,1],"orientation":[0,0,0,1]},"segments":7.0,"id":"a"}"#).unwrap();
/// assert_eq!(doc.segments, Some(7)); // a whole number, however written
/// let e = RequestDoc::from_json(r#"{"start":{"position":[0,0,9],"orientation":[1,0,0,0]}}"#);
/// assert_eq!(e.unwrap_err().to_string(),
///            "start.position: expected an array of 2 numbers, got 3 elements");
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RequestDoc {
    /// Start configuration.
    pub start: ConfigDoc,
    /// Goal configuration.
    pub goal: ConfigDoc,
    /// Ball radius (default 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// The rolling body (default: the ball of `radius`). For a non-round
    /// body, positions are the contact point on the lower plate.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shape: Option<Shape>,
    /// Alternating segments: 5, 7 or 9 (default: the planner chooses).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub segments: Option<u64>,
    /// The planner (default `auto`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub planner: Option<PlannerKind>,
    /// Seed of the deterministic restarts (default 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// End-error tolerance in radii and rad (default 1e-9).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// Cap on iterations per solve.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_iterations: Option<u64>,
    /// Segment timing (default `equal`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub timing: Option<Timing>,
    /// Upper-plate limits for the reported execution time: `speed` (world
    /// units/s) and `acceleration` (world units/s²), each optional
    /// (default 1 and 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub limits: Option<LimitsRequest>,
    /// Where the contact point may go: `workspace`, `obstacles`, `margin`
    /// (default: anywhere).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub scene: Option<Scene>,
    /// Any JSON value of at most [`MAX_ID_BYTES`], copied to the output.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Json>,
}

impl RequestDoc {
    /// Parses one request from JSON text.
    pub fn from_json(text: &str) -> Result<Self, FormatError> {
        Self::from_tree(&json::parse(text)?)
    }

    /// Reads a request from a tree; the first field that breaks a rule is
    /// named (fields in the order of [`REQUEST_FIELDS`]).
    pub fn from_tree(value: &Json) -> Result<Self, FormatError> {
        let o = Object::of(value, "")?;
        o.only(&REQUEST_FIELDS)?;
        let planners: Vec<(&str, PlannerKind)> =
            PlannerKind::ALL.iter().map(|&k| (k.name(), k)).collect();
        let timings: Vec<(&str, Timing)> = Timing::ALL.iter().map(|&t| (t.name(), t)).collect();
        Ok(Self {
            start: ConfigDoc::from_tree(o.required("start")?, "start")?,
            goal: ConfigDoc::from_tree(o.required("goal")?, "goal")?,
            radius: o.get("radius").map(|v| number(v, "radius")).transpose()?,
            shape: o
                .get("shape")
                .map(|v| shape_from_tree(v, "shape"))
                .transpose()?,
            segments: o
                .get("segments")
                .map(|v| whole(v, "segments"))
                .transpose()?,
            planner: o
                .get("planner")
                .map(|v| choice(v, "planner", &planners))
                .transpose()?,
            seed: o.get("seed").map(|v| whole(v, "seed")).transpose()?,
            tolerance: o
                .get("tolerance")
                .map(|v| number(v, "tolerance"))
                .transpose()?,
            max_iterations: o
                .get("max_iterations")
                .map(|v| whole(v, "max_iterations"))
                .transpose()?,
            timing: o
                .get("timing")
                .map(|v| choice(v, "timing", &timings))
                .transpose()?,
            limits: o.get("limits").map(limits_of).transpose()?,
            scene: super::scene::scene_of(&o)?,
            id: o.get("id").map(id_of).transpose()?,
        })
    }

    /// Validates into a [`PlanRequest`].
    pub fn to_request(&self) -> Result<PlanRequest, FormatError> {
        let radius = match (&self.shape, self.radius) {
            (Some(Shape::Sphere { radius: r }), Some(given)) if *r != given => {
                return Err(field_error(
                    "radius",
                    format!(
                        "{} disagrees with shape.radius {}; give one of them",
                        Short(given),
                        Short(*r)
                    ),
                ))
            }
            (Some(Shape::Sphere { radius: r }), _) => validate_radius(*r)?,
            (Some(_), Some(_)) => {
                return Err(field_error(
                    "radius",
                    "only for the ball: a non-round body takes its dimensions from shape",
                ))
            }
            (Some(_), None) => 1.0,
            (None, r) => validate_radius(r.unwrap_or(1.0))?,
        };
        let defaults = PlanOptions::default();
        let options = PlanOptions {
            // Whole numbers up to 2^53 fit a usize on every supported target.
            segments: self.segments.map(|n| n as usize),
            planner: self.planner.unwrap_or_default(),
            timing: self.timing,
            seed: self.seed.unwrap_or(defaults.seed),
            tolerance: self.tolerance.unwrap_or(defaults.tolerance),
            max_iterations: self.max_iterations.map_or(defaults.max_iterations, |m| {
                usize::try_from(m).unwrap_or(usize::MAX)
            }),
            limits: self.limits.map_or(defaults.limits, |l| Limits {
                speed: l.speed.unwrap_or(defaults.limits.speed),
                acceleration: l.acceleration.unwrap_or(defaults.limits.acceleration),
            }),
            ..defaults
        };
        Ok(PlanRequest {
            start: self.start.to_configuration("start")?,
            goal: self.goal.to_configuration("goal")?,
            radius,
            shape: self.shape.clone(),
            scene: self.scene.clone(),
            options,
        })
    }
}

/// A request's `limits`, as given (each member optional).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LimitsRequest {
    /// Plate speed, world units per second.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
    /// Plate acceleration, world units per second².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub acceleration: Option<f64>,
}

/// Reads `limits`: an object with at most `speed` and `acceleration`,
/// numbers (their range is checked with the other options).
pub(super) fn limits_of(value: &Json) -> Result<LimitsRequest, FormatError> {
    let o = Object::of(value, "limits")?;
    o.only(&["speed", "acceleration"])?;
    let num = |key: &str| o.get(key).map(|v| number(v, &o.path(key))).transpose();
    Ok(LimitsRequest {
        speed: num("speed")?,
        acceleration: num("acceleration")?,
    })
}

/// The `id` of a request: any JSON value of at most [`MAX_ID_BYTES`]
/// written as JSON and [`MAX_ID_NESTING`] levels deep.
fn id_of(value: &Json) -> Result<Json, FormatError> {
    if value.depth() > MAX_ID_NESTING {
        return Err(field_error(
            "id",
            format!("nested deeper than {MAX_ID_NESTING} levels"),
        ));
    }
    let bytes = value.written_len();
    if bytes > MAX_ID_BYTES {
        return Err(field_error(
            "id",
            format!("longer than {MAX_ID_BYTES} bytes as JSON ({bytes})"),
        ));
    }
    Ok(value.clone())
}

/// The `id` an error line echoes: the request's, if the record is an
/// object whose `id` keeps the rules; else `null`.
pub fn request_id(record: &Json) -> Json {
    record
        .get("id")
        .and_then(|v| id_of(v).ok())
        .unwrap_or(Json::Null)
}

/// Reads a quaternion `[w, x, y, z]` at `path` (unit within
/// [`crate::QUATERNION_NORM_TOLERANCE`]).
#[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
pub(crate) fn quaternion_from_tree(
    value: &Json,
    path: &str,
) -> Result<nalgebra::UnitQuaternion<f64>, FormatError> {
    Ok(crate::config::unit_quaternion(numbers(value, path)?, path)?)
}

/// Reads a shape at `path`: `kind` and that kind's fields, each a number
/// (`radii` a list of numbers). Ranges are the surface's to check
/// ([`Shape::validate`]).
pub fn shape_from_tree(value: &Json, path: &str) -> Result<Shape, FormatError> {
    let o = Object::of(value, path)?;
    let kind_value = o.required("kind")?;
    let names: Vec<(&str, ShapeKind)> = ShapeKind::ALL.iter().map(|&k| (k.name(), k)).collect();
    let kind = choice(kind_value, &o.path("kind"), &names)?;
    let fields = kind.fields();
    let need = fields.join(", ");
    let a = if kind == ShapeKind::Egg { "an" } else { "a" };
    for (key, _) in o.members() {
        if key != "kind" && !fields.contains(&key.as_str()) {
            return Err(field_error(
                path,
                format!(
                    "{a} {} has no field `{key}` (its fields: {need})",
                    kind.name()
                ),
            ));
        }
    }
    for name in fields {
        if o.get(name).is_none() {
            return Err(field_error(
                path,
                format!("{a} {} needs `{name}` (its fields: {need})", kind.name()),
            ));
        }
    }
    let num = |name: &str| number(o.required(name)?, &o.path(name));
    Ok(match kind {
        ShapeKind::Sphere => Shape::Sphere {
            radius: num("radius")?,
        },
        ShapeKind::Spheroid => Shape::Spheroid {
            equatorial: num("equatorial")?,
            polar: num("polar")?,
        },
        ShapeKind::Egg => Shape::Egg {
            equatorial: num("equatorial")?,
            polar: num("polar")?,
            taper: num("taper")?,
        },
        ShapeKind::Cylinder => Shape::Cylinder {
            radius: num("radius")?,
            height: num("height")?,
        },
        ShapeKind::Cone => Shape::Cone {
            radius: num("radius")?,
            height: num("height")?,
        },
        ShapeKind::Profile => Shape::Profile {
            radii: number_list(o.required("radii")?, &o.path("radii"), json::MAX_ENTRIES)?,
        },
    })
}

impl std::str::FromStr for Shape {
    type Err = FormatError;

    /// Reads a shape from JSON text, by the rules of a request's `shape`.
    fn from_str(text: &str) -> Result<Self, FormatError> {
        shape_from_tree(&json::parse(text)?, "shape")
    }
}
