//! `plateball trajectory` as JSON Lines and CSV: a maneuver's time-stamped
//! samples under the plate limits (docs/MATH.md §7(c), §12(b)), for a
//! controller or a robot script. The limits are the options' if given,
//! else the maneuver's `limits`, else the defaults.

use super::json::{self, Json};
use super::maneuver::ManeuverInput;
use super::read::{field_error, number, Object};
use super::records::error_line;
use super::request::{limits_of, request_id};
use super::FormatError;
use crate::numeric::Short;
use crate::planner::MAX_LIMIT;
use crate::rolling::{Limits, Maneuver, Trajectory, TrajectorySample, MAX_TRAJECTORY_SAMPLES};
use crate::sim::MAX_RATE;
use serde::Serialize;

/// Default sample rate of a trajectory, Hz.
pub const DEFAULT_TRAJECTORY_RATE: f64 = 100.0;

/// The CSV header of `plateball trajectory --csv`: `line` is the input
/// line of the maneuver; `x, y` the contact point (the ball's centre) on
/// the lower plate; `q*` the orientation; `centre_z` the body origin's
/// height; `lower_*`, `upper_*` the two contact points (world).
pub const TRAJECTORY_CSV_HEADER: &str = "line,t,segment,plate_x,plate_y,plate_vx,plate_vy,x,y,qw,qx,qy,qz,centre_z,lower_x,lower_y,lower_z,upper_x,upper_y,upper_z";

/// How to sample: the rate and, optionally, limits that override the
/// maneuver's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryOptions {
    /// Samples per second.
    pub rate: f64,
    /// Plate speed limit, world units/s.
    pub speed: Option<f64>,
    /// Plate acceleration limit, world units/s².
    pub acceleration: Option<f64>,
}

impl Default for TrajectoryOptions {
    fn default() -> Self {
        Self {
            rate: DEFAULT_TRAJECTORY_RATE,
            speed: None,
            acceleration: None,
        }
    }
}

impl TrajectoryOptions {
    /// Reads `{rate, speed, acceleration}` (each optional) at `path`.
    pub fn from_tree(value: &Json, path: &str) -> Result<Self, FormatError> {
        let o = Object::of(value, path)?;
        o.only(&["rate", "speed", "acceleration"])?;
        let num = |k: &str| o.get(k).map(|v| number(v, &o.path(k))).transpose();
        Ok(Self {
            rate: num("rate")?.unwrap_or(DEFAULT_TRAJECTORY_RATE),
            speed: num("speed")?,
            acceleration: num("acceleration")?,
        })
    }
}

/// One sample as a JSON line.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrajectorySampleDoc {
    /// The maneuver's `id` (`null` if none).
    pub id: Json,
    /// Seconds from the start.
    pub t: f64,
    /// Segment being executed.
    pub segment: usize,
    /// Upper plate's reference point relative to the lower plate.
    pub plate: [f64; 2],
    /// Upper plate's velocity relative to the lower plate.
    pub plate_velocity: [f64; 2],
    /// Contact point (the ball's centre) on the lower plate.
    pub position: [f64; 2],
    /// Orientation `[w, x, y, z]`, body → world.
    pub orientation: [f64; 4],
    /// World position of the body origin.
    pub centre: [f64; 3],
    /// Contact point on the body, body coordinates.
    pub contact: [f64; 3],
    /// Lower contact, world coordinates.
    pub lower_contact: [f64; 3],
    /// Upper contact, world coordinates.
    pub upper_contact: [f64; 3],
}

impl TrajectorySampleDoc {
    /// The document of sample `s` of the maneuver `id`.
    pub fn new(s: &TrajectorySample, id: Json) -> Self {
        Self {
            id,
            t: s.time,
            segment: s.segment,
            plate: s.plate.into(),
            plate_velocity: s.plate_velocity.into(),
            position: s.configuration.position.into(),
            orientation: s.configuration.orientation_array(),
            centre: s.centre.into(),
            contact: s.contact.into(),
            lower_contact: s.lower_contact.into(),
            upper_contact: s.upper_contact.into(),
        }
    }
}

/// A number as JSON writes it (shortest round trip).
fn csv_number(x: f64) -> String {
    serde_json::to_string(&x).unwrap_or_else(|_| "nan".into())
}

/// One CSV row of sample `s` of the maneuver on input line `line`.
pub fn trajectory_csv_row(s: &TrajectorySample, line: usize) -> String {
    let q = s.configuration.orientation_array();
    let p = s.configuration.position;
    let numbers = [
        s.plate.x,
        s.plate.y,
        s.plate_velocity.x,
        s.plate_velocity.y,
        p.x,
        p.y,
        q[0],
        q[1],
        q[2],
        q[3],
        s.centre.z,
        s.lower_contact.x,
        s.lower_contact.y,
        s.lower_contact.z,
        s.upper_contact.x,
        s.upper_contact.y,
        s.upper_contact.z,
    ];
    let mut row = format!("{line},{},{}", csv_number(s.time), s.segment);
    for x in numbers {
        row.push(',');
        row.push_str(&csv_number(x));
    }
    row
}

/// The maneuver of a tree and the limits to sample it under: the options',
/// else the maneuver's `limits`, else the defaults; checked like a
/// request's `limits`, and so that at most [`MAX_TRAJECTORY_SAMPLES`]
/// samples come out.
pub fn trajectory_input(
    tree: &Json,
    options: &TrajectoryOptions,
) -> Result<(Maneuver, Limits), FormatError> {
    if let Some(upstream) = tree.get("error") {
        let message = serde_json::to_string(upstream).unwrap_or_default();
        return Err(field_error(
            "error",
            format!("the input line is an error line: {message}"),
        ));
    }
    let maneuver = ManeuverInput::from_tree(tree)?.to_maneuver()?;
    let given = match tree.get("limits").filter(|v| !matches!(v, Json::Null)) {
        Some(v) => limits_of(v)?,
        None => super::request::LimitsRequest {
            speed: None,
            acceleration: None,
        },
    };
    let d = Limits::default();
    let limits = Limits {
        speed: options.speed.or(given.speed).unwrap_or(d.speed),
        acceleration: options
            .acceleration
            .or(given.acceleration)
            .unwrap_or(d.acceleration),
    };
    for (x, field) in [
        (limits.speed, "limits.speed"),
        (limits.acceleration, "limits.acceleration"),
    ] {
        if !(x.is_finite() && x > 0.0 && x <= MAX_LIMIT) {
            return Err(field_error(
                field,
                format!(
                    "must be a number in (0, {}], got {}",
                    Short(MAX_LIMIT),
                    Short(x)
                ),
            ));
        }
    }
    let rate = options.rate;
    if !(rate.is_finite() && rate > 0.0 && rate <= MAX_RATE) {
        return Err(field_error(
            "rate",
            format!("must be in (0, {}], got {}", Short(MAX_RATE), Short(rate)),
        ));
    }
    let samples = Trajectory::new(&maneuver, &limits).duration() * rate;
    if samples.is_nan() || samples > MAX_TRAJECTORY_SAMPLES {
        return Err(field_error(
            "rate",
            format!(
                "{} samples, more than the limit of {}",
                Short(samples),
                Short(MAX_TRAJECTORY_SAMPLES)
            ),
        ));
    }
    Ok((maneuver, limits))
}

/// Answers one maneuver record of `plateball trajectory`: `out` gets each
/// sample's line (JSON, or a CSV row when `csv`), or `Err` is the error
/// line. Samples stream: memory does not grow with the maneuver's length.
pub fn trajectory_record(
    text: &str,
    line: usize,
    options: &TrajectoryOptions,
    csv: bool,
    out: &mut dyn FnMut(String),
) -> Result<(), String> {
    let tree = json::parse(text).map_err(|e| error_line(&e.to_string(), line, Json::Null))?;
    let id = request_id(&tree);
    let (m, limits) = trajectory_input(&tree, options)
        .map_err(|e| error_line(&e.to_string(), line, id.clone()))?;
    let tr = Trajectory::new(&m, &limits);
    for t in tr.times(options.rate) {
        let s = tr.sample(t);
        if csv {
            out(trajectory_csv_row(&s, line));
        } else {
            let doc = TrajectorySampleDoc::new(&s, id.clone());
            out(serde_json::to_string(&doc)
                .map_err(|e| error_line(&e.to_string(), line, id.clone()))?);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::format::json;
    use crate::format::maneuver::ManeuverDoc;
    use crate::planner::{plan, PlanRequest};
    use crate::Configuration;

    fn maneuver_tree() -> Json {
        let goal = Configuration::from_arrays([1.0, 0.5], [0.0, 1.0, 0.0, 0.0], "goal").unwrap();
        let p = plan(&PlanRequest::new(Configuration::identity(), goal, 1.0)).unwrap();
        let text = serde_json::to_string(&ManeuverDoc::from_plan(&p, None)).unwrap();
        json::parse(&text).unwrap()
    }

    #[test]
    fn limits_come_from_the_options_then_the_maneuver() {
        let tree = maneuver_tree();
        let (_, l) = trajectory_input(&tree, &TrajectoryOptions::default()).unwrap();
        assert_eq!(l, Limits::default());
        let fast = TrajectoryOptions {
            speed: Some(3.0),
            ..TrajectoryOptions::default()
        };
        assert_eq!(trajectory_input(&tree, &fast).unwrap().1.speed, 3.0);
        let bad = TrajectoryOptions {
            rate: 0.0,
            ..TrajectoryOptions::default()
        };
        let e = trajectory_input(&tree, &bad).unwrap_err().to_string();
        assert_eq!(e, "rate: must be in (0, 10000], got 0");
    }

    #[test]
    fn a_csv_row_has_a_value_per_column() {
        let tree = maneuver_tree();
        let (m, l) = trajectory_input(&tree, &TrajectoryOptions::default()).unwrap();
        let tr = Trajectory::new(&m, &l);
        let row = trajectory_csv_row(&tr.sample(0.5), 3);
        assert_eq!(
            row.split(',').count(),
            TRAJECTORY_CSV_HEADER.split(',').count()
        );
        assert!(row.starts_with("3,0.5,"));
    }
}
