//! `plateball simulate` as JSON: the request (a plan request plus
//! `disturbance`, `controller` and `trials`), the line of each trial and the
//! summary line of each controller (docs/MATH.md §12).

use super::json::{self, Json};
use super::read::{choice, field_error, number, numbers, whole, Object};
use super::records::error_line;
use super::request::{request_id, ConfigDoc, RequestDoc, REQUEST_FIELDS};
use super::FormatError;
use crate::config::Configuration;
use crate::sim::{
    validate, ControllerKind, ControllerOptions, Disturbance, DisturbanceSpec, Draw, SimError,
    SimRequest, Stats, Trial,
};
use serde::Serialize;

/// The fields a simulation request has beyond a plan request's.
pub const SIMULATE_FIELDS: [&str; 3] = ["disturbance", "controller", "trials"];
/// The fields of `disturbance`.
pub const DISTURBANCE_FIELDS: [&str; 7] = [
    "slip",
    "spin",
    "radius_error",
    "contact_noise",
    "contact_rate",
    "orientation_noise",
    "orientation_rate",
];
/// The fields of `controller`.
pub const CONTROLLER_FIELDS: [&str; 10] = [
    "kind",
    "rate",
    "replan_period",
    "gain",
    "settle",
    "dwell",
    "max_corrections",
    "position_threshold",
    "rotation_threshold",
    "name",
];

impl From<SimError> for FormatError {
    fn from(e: SimError) -> Self {
        match e {
            SimError::BadOption { field, message } => FormatError::Field { field, message },
            other => field_error("request", other.to_string()),
        }
    }
}

/// A simulation request as JSON, read by the plan request's rules.
#[derive(Debug, Clone, PartialEq)]
pub struct SimRequestDoc {
    /// The plan request (every field but the simulation's).
    pub request: RequestDoc,
    /// The simulation, validated.
    pub simulation: SimRequest,
    /// The controller's label in summaries (`controller.name`), if given.
    pub name: Option<String>,
}

/// A disturbance parameter: a number, or `{"uniform": [low, high]}`.
fn draw_of(value: &Json, path: &str) -> Result<Draw, FormatError> {
    if let Some(x) = value.as_f64() {
        return Ok(Draw::Fixed(x));
    }
    let wrong = || {
        field_error(
            path,
            format!(
                "expected a number or {{\"uniform\": [low, high]}}, got {}",
                value.kind()
            ),
        )
    };
    let Json::Object(members) = value else {
        return Err(wrong());
    };
    if members.len() != 1 || members[0].0 != "uniform" {
        return Err(wrong());
    }
    let [a, b] = numbers::<2>(&members[0].1, &format!("{path}.uniform"))?;
    Ok(Draw::Uniform(a, b))
}

fn disturbance_of(value: &Json) -> Result<DisturbanceSpec, FormatError> {
    let o = Object::of(value, "disturbance")?;
    o.only(&DISTURBANCE_FIELDS)?;
    let d = DisturbanceSpec::default();
    let draw =
        |key: &str, default: Draw| o.get(key).map_or(Ok(default), |v| draw_of(v, &o.path(key)));
    let num = |key: &str, default: f64| o.get(key).map_or(Ok(default), |v| number(v, &o.path(key)));
    Ok(DisturbanceSpec {
        slip: draw("slip", d.slip)?,
        spin: draw("spin", d.spin)?,
        radius_error: draw("radius_error", d.radius_error)?,
        contact_noise: num("contact_noise", d.contact_noise)?,
        contact_rate: num("contact_rate", d.contact_rate)?,
        orientation_noise: num("orientation_noise", d.orientation_noise)?,
        orientation_rate: num("orientation_rate", d.orientation_rate)?,
    })
}

fn controller_of(value: &Json) -> Result<(ControllerOptions, Option<String>), FormatError> {
    let o = Object::of(value, "controller")?;
    o.only(&CONTROLLER_FIELDS)?;
    let kinds: Vec<(&str, ControllerKind)> =
        ControllerKind::ALL.iter().map(|&k| (k.name(), k)).collect();
    let kind = choice(o.required("kind")?, &o.path("kind"), &kinds)?;
    let d = ControllerOptions::default();
    let num = |key: &str| o.get(key).map(|v| number(v, &o.path(key))).transpose();
    let rate = num("rate")?.unwrap_or(d.rate);
    let name = match o.get("name") {
        Some(Json::String(s)) if s.chars().count() <= 64 => Some(s.clone()),
        Some(other) => {
            return Err(field_error(
                &o.path("name"),
                format!(
                    "expected a string of at most 64 characters, got {}",
                    other.kind()
                ),
            ))
        }
        None => None,
    };
    let options = ControllerOptions {
        kind,
        rate,
        replan_period: num("replan_period")?.unwrap_or(1.0 / rate),
        gain: num("gain")?.unwrap_or(d.gain),
        settle: num("settle")?.unwrap_or(d.settle),
        dwell: num("dwell")?.unwrap_or(d.dwell),
        max_corrections: o
            .get("max_corrections")
            .map(|v| whole(v, &o.path("max_corrections")))
            .transpose()?
            .unwrap_or(d.max_corrections),
        position_threshold: num("position_threshold")?,
        rotation_threshold: num("rotation_threshold")?,
    };
    Ok((options, name))
}

impl SimRequestDoc {
    /// Parses one simulation request from JSON text.
    pub fn from_json(text: &str) -> Result<Self, FormatError> {
        Self::from_tree(&json::parse(text)?)
    }

    /// Reads and validates a simulation request: the plan request's fields
    /// by its rules, then the simulation's (their ranges named by field,
    /// e.g. `disturbance.slip`).
    ///
    /// ```
    /// use plateball::SimRequestDoc;
    /// let e = SimRequestDoc::from_json(r#"{"start":{"position":[0,0],"orientation":[1,0,0,0]},
    ///     "goal":{"position":[1,0],"orientation":[1,0,0,0]},"disturbance":{"slip":0.9}}"#);
    /// assert_eq!(e.unwrap_err().to_string(),
    ///            "disturbance.slip: must be in [-0.5, 0.5], got 0.9");
    /// ```
    pub fn from_tree(value: &Json) -> Result<Self, FormatError> {
        let o = Object::of(value, "")?;
        let known: Vec<&str> = REQUEST_FIELDS
            .iter()
            .chain(SIMULATE_FIELDS.iter())
            .copied()
            .collect();
        o.only(&known)?;
        let plan_part = Json::Object(
            o.members()
                .iter()
                .filter(|(k, _)| !SIMULATE_FIELDS.contains(&k.as_str()))
                .cloned()
                .collect(),
        );
        let request = RequestDoc::from_tree(&plan_part)?;
        let disturbance = o
            .get("disturbance")
            .map(disturbance_of)
            .transpose()?
            .unwrap_or_default();
        let (controller, name) = o
            .get("controller")
            .map(controller_of)
            .transpose()?
            .unwrap_or_default();
        let trials = o
            .get("trials")
            .map(|v| whole(v, "trials"))
            .transpose()?
            .unwrap_or(1);
        let simulation = SimRequest {
            plan: request.to_request()?,
            disturbance,
            controller,
            trials,
        };
        validate(&simulation)?;
        Ok(Self {
            request,
            simulation,
            name,
        })
    }

    /// The label of this request's controller in summaries: its `name`,
    /// or its kind with `" (no camera)"` for the replanning controller
    /// without an orientation sensor.
    pub fn label(&self) -> String {
        if let Some(n) = &self.name {
            return n.clone();
        }
        let kind = self.simulation.controller.kind;
        let blind = self.simulation.disturbance.orientation_rate == 0.0;
        if kind == ControllerKind::Replan && blind {
            format!("{} (no camera)", kind.name())
        } else {
            kind.name().to_string()
        }
    }
}

/// Reads one record of a `simulate` stream: the request, or the error line
/// that names what is wrong (with the request's `id` where it has a valid
/// one).
pub fn read_simulation(text: &str, line: usize) -> Result<SimRequestDoc, String> {
    let tree = json::parse(text).map_err(|e| error_line(&e.to_string(), line, Json::Null))?;
    SimRequestDoc::from_tree(&tree).map_err(|e| error_line(&e.to_string(), line, request_id(&tree)))
}

/// The controller's settings as a trial line prints them (those its kind
/// uses).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControllerDoc {
    /// `open-loop`, `contact-tracking` or `replan`.
    pub kind: ControllerKind,
    /// Control rate, Hz.
    pub rate: f64,
    /// Contact tracking: the gain, 1/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gain: Option<f64>,
    /// Contact tracking: seconds of settling.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub settle: Option<f64>,
    /// Replan: seconds between re-plans (whole periods).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub replan_period: Option<f64>,
    /// Replan: seconds at rest before the estimate is judged.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dwell: Option<f64>,
    /// Replan: most corrective plans.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_corrections: Option<u64>,
}

impl From<&ControllerOptions> for ControllerDoc {
    fn from(c: &ControllerOptions) -> Self {
        let tracking = c.kind == ControllerKind::ContactTracking;
        let replan = c.kind == ControllerKind::Replan;
        Self {
            kind: c.kind,
            rate: c.rate,
            gain: tracking.then_some(c.gain),
            settle: tracking.then_some(c.settle),
            replan_period: replan.then(|| c.period_ticks() as f64 / c.rate),
            dwell: replan.then_some(c.dwell),
            max_corrections: replan.then_some(c.max_corrections),
        }
    }
}

/// The line of one trial: exactly the fields of docs/MATH.md §12(f).
/// Replaying `commands` from the request's `start` on the plant of
/// `disturbance` (and the request's `radius`) by [`crate::resimulate`]
/// gives `true_final`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrialDoc {
    /// The request's `id` (`null` if it had none).
    pub id: Json,
    /// The trial's index within its request, from 0.
    pub trial: u64,
    /// The controller and the settings it used.
    pub controller: ControllerDoc,
    /// The disturbance's values in this trial.
    pub disturbance: Disturbance,
    /// `[t, u_x, u_y]`: the upper-plate velocity sent at `t`, held until the
    /// next entry's `t`; the last entry is `[t_end, 0, 0]`.
    pub commands: Vec<[f64; 3]>,
    /// The true final state.
    pub true_final: ConfigDoc,
    /// The controller's final estimate.
    pub estimated_final: ConfigDoc,
    /// True final position error, radii.
    pub position_error: f64,
    /// True final rotation error, rad.
    pub rotation_error: f64,
    /// Re-plans made (warm starts and corrective plans).
    pub replans: u64,
    /// Seconds of commands.
    pub duration: f64,
    /// True path length of the centre, world units.
    pub path_length: f64,
}

impl TrialDoc {
    /// The line of `trial`, run for a request with controller `controller`.
    pub fn new(trial: &Trial, controller: &ControllerOptions, id: Json) -> Self {
        let doc = |c: &Configuration| ConfigDoc::from(c);
        Self {
            id,
            trial: trial.trial,
            controller: controller.into(),
            disturbance: trial.disturbance,
            commands: trial.commands.iter().map(|c| [c.t, c.u.x, c.u.y]).collect(),
            true_final: doc(&trial.true_final),
            estimated_final: doc(&trial.estimated_final),
            position_error: trial.position_error,
            rotation_error: trial.rotation_error,
            replans: trial.replans,
            duration: trial.duration,
            path_length: trial.path_length,
        }
    }
}

/// The error line of a trial that could not run:
/// `{"error","line","id","trial"}`.
pub fn trial_error_line(message: &str, line: usize, id: Json, trial: u64) -> String {
    #[derive(Serialize)]
    struct ErrorLine<'a> {
        error: &'a str,
        line: usize,
        id: Json,
        trial: u64,
    }
    serde_json::to_string(&ErrorLine {
        error: message,
        line,
        id,
        trial,
    })
    .unwrap_or_else(|_| "{\"error\":\"unprintable error\"}".into())
}

/// The summary of the trials of one controller label.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SummaryDoc {
    /// The label (see [`SimRequestDoc::label`]).
    pub summary: String,
    /// Trials that ran.
    pub trials: usize,
    /// Trials that could not run.
    pub failed: usize,
    /// True final position error, radii.
    pub position_error: Stats,
    /// True final rotation error, rad.
    pub rotation_error: Stats,
    /// The same in degrees.
    pub rotation_error_deg: Stats,
    /// Re-plans per trial.
    pub replans: Stats,
    /// Corrective plans per trial.
    pub corrections: Stats,
    /// Seconds of commands per trial.
    pub duration: Stats,
}

/// Collects trials into one summary per label, in order of first use.
#[derive(Debug, Clone, Default)]
pub struct Summaries {
    groups: Vec<(String, Vec<[f64; 5]>, usize)>,
}

impl Summaries {
    /// No trials yet.
    pub fn new() -> Self {
        Self::default()
    }

    fn group(&mut self, label: &str) -> &mut (String, Vec<[f64; 5]>, usize) {
        let at = match self.groups.iter().position(|g| g.0 == label) {
            Some(i) => i,
            None => {
                self.groups.push((label.to_string(), vec![], 0));
                self.groups.len() - 1
            }
        };
        &mut self.groups[at]
    }

    /// Adds a trial that ran under `label`.
    pub fn add(&mut self, label: &str, t: &Trial) {
        self.group(label).1.push([
            t.position_error,
            t.rotation_error,
            t.replans as f64,
            t.corrections as f64,
            t.duration,
        ]);
    }

    /// Counts a trial of `label` that could not run.
    pub fn fail(&mut self, label: &str) {
        self.group(label).2 += 1;
    }

    /// One summary per label.
    pub fn finish(&self) -> Vec<SummaryDoc> {
        self.groups
            .iter()
            .map(|(label, rows, failed)| {
                let col = |i: usize| Stats::of(&rows.iter().map(|r| r[i]).collect::<Vec<_>>());
                let rot = col(1);
                let deg = |x: f64| x.to_degrees();
                SummaryDoc {
                    summary: label.clone(),
                    trials: rows.len(),
                    failed: *failed,
                    position_error: col(0),
                    rotation_error: rot,
                    rotation_error_deg: Stats {
                        median: deg(rot.median),
                        p95: deg(rot.p95),
                        max: deg(rot.max),
                    },
                    replans: col(2),
                    corrections: col(3),
                    duration: col(4),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = r#""start":{"position":[0,0],"orientation":[1,0,0,0]},"goal":{"position":[1,0.5],"orientation":[1,0,0,0]}"#;

    fn read(extra: &str) -> Result<SimRequestDoc, FormatError> {
        SimRequestDoc::from_json(&format!("{{{BASE}{extra}}}"))
    }

    #[test]
    fn defaults_and_values_are_read() {
        let d = read("").unwrap();
        assert_eq!(d.simulation.controller, ControllerOptions::default());
        assert_eq!(d.simulation.trials, 1);
        let d = read(
            r#","disturbance":{"slip":{"uniform":[0,0.05]},"orientation_rate":10},"controller":{"kind":"replan","rate":50},"trials":3,"seed":4"#,
        )
        .unwrap();
        let s = &d.simulation;
        assert_eq!(s.disturbance.slip, Draw::Uniform(0.0, 0.05));
        assert_eq!(s.controller.kind, ControllerKind::Replan);
        assert_eq!(s.controller.replan_period, 0.02);
        assert_eq!((s.trials, s.plan.options.seed), (3, 4));
        assert_eq!(d.label(), "replan");
    }

    #[test]
    fn messages_name_the_field() {
        for (extra, message) in [
            (
                r#","controller":{"kind":"pid"}"#,
                r#"controller.kind: must be one of "open-loop", "contact-tracking", "replan", got "pid""#,
            ),
            (
                r#","controller":{"rate":10}"#,
                "controller.kind: missing field",
            ),
            (
                r#","disturbance":{"spin":"lots"}"#,
                r#"disturbance.spin: expected a number or {"uniform": [low, high]}, got a string"#,
            ),
            (
                r#","disturbance":{"jitter":1}"#,
                "disturbance: unknown field \"jitter\", expected one of slip, spin, radius_error, contact_noise, contact_rate, orientation_noise, orientation_rate",
            ),
            (r#","trials":0"#, "trials: must be in [1, 100000], got 0"),
            (
                r#","shape":{"kind":"spheroid","equatorial":1,"polar":2}"#,
                "shape: the disturbed plant is defined for the ball only",
            ),
        ] {
            assert_eq!(read(extra).unwrap_err().to_string(), message, "{extra}");
        }
        let unknown = read(r#","speed":1"#).unwrap_err().to_string();
        assert!(
            unknown.contains("disturbance, controller, trials"),
            "{unknown}"
        );
    }
}
