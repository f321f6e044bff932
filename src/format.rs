//! The JSON interchange formats: plan requests and `plateball-maneuver/1`.
//!
//! Requests are strict (an unknown field is an error that names it);
//! maneuvers read by [`ManeuverDoc::to_maneuver`] are validated field by
//! field, and extra fields written by other tools are ignored.

use crate::config::{validate_radius, Configuration, InputError};
use crate::flows::Field;
use crate::planner::{ChartName, Plan, PlanOptions, PlanRequest, PlannerKind, Timing};
use crate::rolling::{Maneuver, Roller, Segment};
use crate::shape::{Shape, ShapeError};
use crate::surface::shared_surface;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use thiserror::Error;

/// The `format` tag of maneuvers written by this version.
pub const MANEUVER_FORMAT: &str = "plateball-maneuver/1";

/// A request or maneuver that cannot be trusted.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FormatError {
    /// The text is not JSON of the expected shape; the message names the
    /// field path where serde stopped (unknown and missing fields included).
    #[error("{0}")]
    Json(String),
    /// A number is invalid (non-finite, bad quaternion norm, bad radius).
    #[error(transparent)]
    Input(#[from] InputError),
    /// The shape is invalid or cannot be planned for.
    #[error(transparent)]
    Shape(#[from] ShapeError),
    /// A field has a value outside what it may hold; `field` names it.
    #[error("{field}: {message}")]
    Field {
        /// Path of the field, e.g. `segments[2].duration`.
        field: String,
        /// What is wrong with the value.
        message: String,
    },
}

/// A configuration as JSON: `{"position":[x,y],"orientation":[w,x,y,z]}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConfigDoc {
    /// Centre position `[x, y]`.
    pub position: [f64; 2],
    /// Orientation quaternion `[w, x, y, z]`, body → world.
    pub orientation: [f64; 4],
}

impl ConfigDoc {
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RequestDoc {
    /// Start configuration.
    pub start: ConfigDoc,
    /// Goal configuration.
    pub goal: ConfigDoc,
    /// Ball radius (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// The rolling body (default: the ball of `radius`). For a non-round
    /// body, positions are the contact point on the lower plate.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<Shape>,
    /// Alternating segments: 5, 7 or 9 (default: the planner chooses).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub segments: Option<u64>,
    /// `"auto"` (default) or `"alternating"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planner: Option<String>,
    /// Seed of the deterministic restarts (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// End-error tolerance in radii and rad (default 1e-9).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// Cap on iterations per solve.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_iterations: Option<u64>,
    /// `"equal"` (default: one time unit per segment) or `"length"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub timing: Option<String>,
    /// Any JSON value, copied to the output.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<Value>,
}

impl RequestDoc {
    /// Parses one request from JSON text.
    pub fn from_json(text: &str) -> Result<Self, FormatError> {
        parse(text)
    }

    /// Validates into a [`PlanRequest`].
    pub fn to_request(&self) -> Result<PlanRequest, FormatError> {
        let radius = match (&self.shape, self.radius) {
            (Some(Shape::Sphere { radius: r }), Some(given)) if *r != given => {
                return Err(field(
                    "radius",
                    format!("{given} disagrees with shape.radius {r}; give one of them"),
                ))
            }
            (Some(Shape::Sphere { radius: r }), _) => validate_radius(*r)?,
            (Some(_), Some(_)) => {
                return Err(field(
                    "radius",
                    "only for the ball: a non-round body takes its dimensions from shape".into(),
                ))
            }
            (Some(_), None) => 1.0,
            (None, r) => validate_radius(r.unwrap_or(1.0))?,
        };
        let mut options = PlanOptions::default();
        if let Some(n) = self.segments {
            options.segments = Some(n.min(usize::MAX as u64) as usize);
        }
        options.planner = match self.planner.as_deref() {
            None | Some("auto") => PlannerKind::Auto,
            Some("alternating") => PlannerKind::Alternating,
            Some(other) => {
                return Err(field(
                    "planner",
                    format!("must be \"auto\" or \"alternating\", got {other:?}"),
                ))
            }
        };
        options.timing = match self.timing.as_deref() {
            None | Some("equal") => Timing::Equal,
            Some("length") => Timing::Length,
            Some(other) => {
                return Err(field(
                    "timing",
                    format!("must be \"equal\" or \"length\", got {other:?}"),
                ))
            }
        };
        if let Some(seed) = self.seed {
            options.seed = seed;
        }
        if let Some(t) = self.tolerance {
            options.tolerance = t;
        }
        if let Some(m) = self.max_iterations {
            options.max_iterations = m.min(usize::MAX as u64) as usize;
        }
        Ok(PlanRequest {
            start: self.start.to_configuration("start")?,
            goal: self.goal.to_configuration("goal")?,
            radius,
            shape: self.shape.clone(),
            options,
        })
    }
}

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

/// A segment as JSON. `kind` and `amplitude` are informative extras.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SegmentDoc {
    /// Duration `T > 0`.
    pub duration: f64,
    /// Centre velocity at the segment's start.
    pub velocity: [f64; 2],
    /// Turn rate of the velocity, rad per time unit, counter-clockwise.
    pub turn_rate: f64,
    /// What the segment is.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<SegmentKind>,
    /// Flow amplitude `φᵢ / Tᵢ` (rad per time unit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
}

/// Accuracy of a maneuver's end, measured by executing it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EndErrorDoc {
    /// Position error, radii.
    pub position: f64,
    /// Rotation error, rad.
    pub rotation: f64,
}

/// Which chart the solve ran in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChartDoc {
    /// How it was chosen.
    pub name: ChartName,
    /// Body direction of its north pole.
    pub pole: [f64; 3],
}

/// A `plateball-maneuver/1` document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ManeuverDoc {
    /// Always [`MANEUVER_FORMAT`].
    pub format: String,
    /// Ball radius (for a body: its length unit, the largest `ρ`).
    pub radius: f64,
    /// The rolling body, if not the ball of `radius`; segments then give
    /// the contact point's motion.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<Shape>,
    /// Start configuration.
    pub start: ConfigDoc,
    /// Goal configuration (optional on input).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal: Option<ConfigDoc>,
    /// The segments, executed in order.
    pub segments: Vec<SegmentDoc>,
    /// Planner that made it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planner: Option<PlannerKind>,
    /// Chart of the alternating solve.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chart: Option<ChartDoc>,
    /// Levenberg–Marquardt iterations spent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub iterations: Option<u64>,
    /// Wall time of the plan, µs (set by the CLI and the wasm boundary).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solve_time_us: Option<f64>,
    /// Centre path length, world units.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path_length: Option<f64>,
    /// Upper-plate travel (twice the path length), world units.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plate_travel: Option<f64>,
    /// Total duration.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// End error measured by world-frame execution.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_error: Option<EndErrorDoc>,
    /// The request's `id`, copied.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<Value>,
}

impl ManeuverDoc {
    /// The document of a plan.
    pub fn from_plan(plan: &Plan, id: Option<Value>) -> Self {
        let m = &plan.maneuver;
        let n = m.segments.len();
        let first_alternating = n - plan.alternating_segments;
        let segments = m
            .segments
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let (kind, amplitude) = if i < first_alternating {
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
                }
            })
            .collect();
        Self {
            format: MANEUVER_FORMAT.into(),
            radius: m.radius(),
            shape: m.roller.surface().map(|b| b.shape.clone()),
            start: (&m.start).into(),
            goal: Some((&plan.goal).into()),
            segments,
            planner: Some(plan.planner),
            chart: Some(ChartDoc {
                name: plan.chart.name,
                pole: plan.chart.pole.into(),
            }),
            iterations: Some(plan.iterations as u64),
            solve_time_us: None,
            path_length: Some(m.path_length()),
            plate_travel: Some(m.plate_travel()),
            duration: Some(m.duration()),
            end_error: Some(EndErrorDoc {
                position: plan.position_error,
                rotation: plan.rotation_error,
            }),
            id,
        }
    }

    /// Parses a maneuver from JSON text (extra fields are ignored).
    pub fn from_json(text: &str) -> Result<Self, FormatError> {
        parse(text)
    }

    /// Validates into an executable [`Maneuver`].
    pub fn to_maneuver(&self) -> Result<Maneuver, FormatError> {
        ManeuverInput {
            format: self.format.clone(),
            radius: self.radius,
            shape: self.shape.clone(),
            start: self.start,
            goal: self.goal,
            segments: self
                .segments
                .iter()
                .map(|s| SegmentMotion {
                    duration: s.duration,
                    velocity: s.velocity,
                    turn_rate: s.turn_rate,
                })
                .collect(),
        }
        .to_maneuver()
    }
}

/// What a reader of `plateball-maneuver/1` needs of a segment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ManeuverInput {
    /// Must be [`MANEUVER_FORMAT`].
    pub format: String,
    /// Ball radius.
    pub radius: f64,
    /// The rolling body, if not the ball.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<Shape>,
    /// Start configuration.
    pub start: ConfigDoc,
    /// Goal configuration, if given (`plateball check` needs it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal: Option<ConfigDoc>,
    /// The segments, executed in order.
    pub segments: Vec<SegmentMotion>,
}

impl ManeuverInput {
    /// Parses a maneuver from JSON text (extra fields are ignored).
    pub fn from_json(text: &str) -> Result<Self, FormatError> {
        parse(text)
    }

    /// Validates into an executable [`Maneuver`]; errors name the field.
    pub fn to_maneuver(&self) -> Result<Maneuver, FormatError> {
        if self.format != MANEUVER_FORMAT {
            return Err(field(
                "format",
                format!("expected {MANEUVER_FORMAT:?}, got {:?}", self.format),
            ));
        }
        let radius = validate_radius(self.radius)?;
        let roller = match &self.shape {
            None => Roller::Ball(radius),
            Some(Shape::Sphere { radius: r }) => {
                if *r != radius {
                    return Err(field(
                        "radius",
                        format!("{radius} disagrees with shape.radius {r}"),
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
        let segments = self
            .segments
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let name = |f: &str| format!("segments[{i}].{f}");
                if !(s.duration.is_finite() && s.duration > 0.0) {
                    return Err(field(
                        &name("duration"),
                        format!("must be a finite number > 0, got {}", s.duration),
                    ));
                }
                if !s.velocity.iter().all(|v| v.is_finite()) {
                    return Err(field(&name("velocity"), "must be finite".into()));
                }
                if !s.turn_rate.is_finite() {
                    return Err(field(&name("turn_rate"), "must be finite".into()));
                }
                Ok(Segment {
                    duration: s.duration,
                    velocity: Vector2::from(s.velocity),
                    turn_rate: s.turn_rate,
                })
            })
            .collect::<Result<_, _>>()?;
        Ok(Maneuver {
            roller,
            start,
            segments,
        })
    }
}

/// The field names a serde struct declares, read from its `Deserialize`
/// impl (which passes them to `deserialize_struct`), so that callers that
/// check keys themselves cannot drift from the struct.
#[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
pub fn struct_fields<'de, T: Deserialize<'de>>() -> &'static [&'static str] {
    struct Probe(Option<&'static [&'static str]>);
    #[derive(Debug)]
    struct Stop;
    impl std::fmt::Display for Stop {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("probe")
        }
    }
    impl std::error::Error for Stop {}
    impl serde::de::Error for Stop {
        fn custom<M: std::fmt::Display>(_: M) -> Self {
            Stop
        }
    }
    impl<'de> serde::Deserializer<'de> for &mut Probe {
        type Error = Stop;
        fn deserialize_any<V: serde::de::Visitor<'de>>(self, _: V) -> Result<V::Value, Stop> {
            Err(Stop)
        }
        fn deserialize_struct<V: serde::de::Visitor<'de>>(
            self,
            _: &'static str,
            fields: &'static [&'static str],
            _: V,
        ) -> Result<V::Value, Stop> {
            self.0 = Some(fields);
            Err(Stop)
        }
        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes
            byte_buf option unit unit_struct newtype_struct seq tuple tuple_struct map enum
            identifier ignored_any
        }
    }
    let mut probe = Probe(None);
    let _ = T::deserialize(&mut probe);
    probe.0.unwrap_or(&[])
}

fn field(name: &str, message: String) -> FormatError {
    FormatError::Field {
        field: name.to_string(),
        message,
    }
}

/// Parses JSON text into `T`; errors name the field path.
fn parse<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, FormatError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let doc = serde_path_to_error::deserialize(&mut de).map_err(path_error)?;
    de.end().map_err(|e| FormatError::Json(e.to_string()))?;
    Ok(doc)
}

fn path_error(e: serde_path_to_error::Error<serde_json::Error>) -> FormatError {
    let path = e.path().to_string();
    let inner = e.into_inner();
    if path == "." || path.is_empty() {
        FormatError::Json(inner.to_string())
    } else {
        FormatError::Json(format!("{path}: {inner}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const REQ: &str = r#"{"start":{"position":[0,0],"orientation":[1,0,0,0]},"goal":{"position":[1,2],"orientation":[0,0,0,1]}}"#;

    #[test]
    fn struct_fields_are_read_from_serde() {
        assert_eq!(struct_fields::<ConfigDoc>(), &["position", "orientation"]);
        let fields = struct_fields::<RequestDoc>();
        assert!(fields.contains(&"max_iterations") && fields.contains(&"id") && fields.len() == 11);
    }

    #[test]
    fn request_defaults() {
        let r = RequestDoc::from_json(REQ).unwrap().to_request().unwrap();
        assert_eq!(r.radius, 1.0);
        assert_eq!(r.options, PlanOptions::default());
    }

    #[test]
    fn unknown_field_is_named() {
        let text = REQ.replace("\"goal\"", "\"colour\":1,\"goal\"");
        let e = RequestDoc::from_json(&text).unwrap_err().to_string();
        assert!(e.contains("colour"), "{e}");
    }

    #[test]
    fn wrong_type_names_the_path() {
        let text = REQ.replace("[1,2]", "[1,\"x\"]");
        let e = RequestDoc::from_json(&text).unwrap_err().to_string();
        assert!(e.contains("goal.position"), "{e}");
    }

    #[test]
    fn bad_values_are_named() {
        let text = REQ.replace("[0,0,0,1]", "[0,0,0,2]");
        let e = RequestDoc::from_json(&text)
            .unwrap()
            .to_request()
            .unwrap_err()
            .to_string();
        assert!(e.contains("goal.orientation"), "{e}");
        let text = REQ.replace("}}", "},\"planner\":\"fast\"}");
        let e = RequestDoc::from_json(&text)
            .unwrap()
            .to_request()
            .unwrap_err()
            .to_string();
        assert!(e.contains("planner"), "{e}");
        assert!(
            RequestDoc::from_json(&REQ.replace("}}", "},\"radius\":-1}"))
                .unwrap()
                .to_request()
                .is_err()
        );
    }

    #[test]
    fn maneuver_validation_names_the_segment() {
        let text = r#"{"format":"plateball-maneuver/1","radius":1,"start":{"position":[0,0],"orientation":[1,0,0,0]},
            "segments":[{"duration":1,"velocity":[1,0],"turn_rate":0},{"duration":0,"velocity":[1,0],"turn_rate":0}]}"#;
        let e = ManeuverDoc::from_json(text)
            .unwrap()
            .to_maneuver()
            .unwrap_err()
            .to_string();
        assert!(e.contains("segments[1].duration"), "{e}");
        let e = ManeuverDoc::from_json(&text.replace("/1", "/2"))
            .unwrap()
            .to_maneuver()
            .unwrap_err()
            .to_string();
        assert!(e.contains("format"), "{e}");
    }
}
