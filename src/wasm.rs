//! The WebAssembly boundary: the only module that knows wasm-bindgen and
//! `JsValue`. It converts JavaScript values to the core's JSON tree (by the
//! same limits as text: nesting, counts, sizes, valid Unicode), calls the
//! core, and converts the answers back; every error becomes a JS `Error`
//! with the core's message. Nothing here panics on input, and nothing
//! recurses deeper than the tree's nesting limit, so no input can break
//! the instance for the calls after it.

use crate::config::Configuration;
use crate::format::refusal_of;
#[cfg(feature = "wasm-text")]
use crate::format::{error_line, plan_record, Record, Records};
use crate::format::{
    quaternion_from_tree, shape_from_tree, trajectory_input, ConfigDoc, FormatError, Json,
    ManeuverDoc, ManeuverInput, PoseDoc, RequestDoc, SampleDoc, ShapeInfo, SimRequestDoc,
    TrajectoryOptions, TrialDoc, MAX_ENTRIES, MAX_NESTING, MAX_RECORD_BYTES, MAX_SAFE_INTEGER,
    MAX_VALUES,
};
use crate::lie::{analyse, LieOptions};
use crate::planner::{plan as plan_core, PlanError};
use crate::rolling::{Maneuver, Trajectory};
use crate::shape::Shape;
use crate::sim::run_trial;
use crate::surface::Surface;
use serde::Serialize;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
extern "C" {
    /// `performance.now()`: `std::time::Instant` panics on wasm32.
    #[wasm_bindgen(js_namespace = performance, js_name = now)]
    fn performance_now() -> f64;
}

fn micros() -> f64 {
    performance_now() * 1e3
}

fn js_error(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsError> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(js_error)
}

/// A JavaScript value as the core's JSON tree, as `JSON.stringify` would
/// see it (`undefined` members dropped, array holes `null`), within the
/// limits text has: [`MAX_NESTING`], [`MAX_VALUES`], [`MAX_ENTRIES`], and
/// [`MAX_RECORD_BYTES`] of strings in all.
fn tree(value: &JsValue) -> Result<Json, FormatError> {
    let mut walk = Walk::default();
    walk.value(value, "", 0)
}

#[derive(Default)]
struct Walk {
    values: usize,
    bytes: usize,
}

fn limit(message: String) -> FormatError {
    FormatError::Limit(message)
}

fn at(path: &str) -> &str {
    if path.is_empty() {
        "request"
    } else {
        path
    }
}

impl Walk {
    fn value(&mut self, v: &JsValue, path: &str, depth: usize) -> Result<Json, FormatError> {
        self.values += 1;
        if self.values > MAX_VALUES {
            return Err(limit(format!("record: more than {MAX_VALUES} values")));
        }
        if v.is_null() {
            return Ok(Json::Null);
        }
        if let Some(b) = v.as_bool() {
            return Ok(Json::Bool(b));
        }
        if let Some(x) = v.as_f64() {
            return number(x)
                .map(Json::Number)
                .ok_or_else(|| FormatError::Field {
                    field: at(path).into(),
                    message: format!("not a finite number ({x} is not JSON)"),
                });
        }
        if v.is_string() {
            let s: &js_sys::JsString = v.unchecked_ref();
            // Lengths in UTF-16 units bound the UTF-8 bytes to within 3×;
            // checked before copying, so a 10 MB string costs nothing.
            self.bytes += s.length() as usize;
            if self.bytes > MAX_RECORD_BYTES {
                return Err(limit("record: longer than 1 MiB of text".into()));
            }
            if !s.is_valid_utf16() {
                return Err(FormatError::Field {
                    field: at(path).into(),
                    message: "a string with a lone surrogate (not valid Unicode)".into(),
                });
            }
            return Ok(Json::String(String::from(s)));
        }
        if depth >= MAX_NESTING {
            return Err(limit(format!(
                "record: nested deeper than {MAX_NESTING} levels"
            )));
        }
        if js_sys::Array::is_array(v) {
            let a: &js_sys::Array = v.unchecked_ref();
            let n = a.length() as usize;
            if n > MAX_ENTRIES {
                return Err(limit(format!(
                    "record: an array or object with more than {MAX_ENTRIES} entries"
                )));
            }
            let mut items = Vec::with_capacity(n);
            for i in 0..n {
                let item = a.get(i as u32);
                let item = if item.is_undefined() {
                    JsValue::NULL
                } else {
                    item
                };
                items.push(self.value(&item, &format!("{path}[{i}]"), depth + 1)?);
            }
            return Ok(Json::Array(items));
        }
        if v.is_object() && !v.is_function() {
            let object: &js_sys::Object = v.unchecked_ref();
            let keys = js_sys::Object::keys(object);
            let n = keys.length() as usize;
            if n > MAX_ENTRIES {
                return Err(limit(format!(
                    "record: an array or object with more than {MAX_ENTRIES} entries"
                )));
            }
            let mut members = Vec::with_capacity(n);
            for key in keys.iter() {
                let name = key.as_string().unwrap_or_default();
                let child = match js_sys::Reflect::get(v, &key) {
                    Ok(c) => c,
                    Err(_) => {
                        return Err(FormatError::Field {
                            field: join(path, &name),
                            message: "could not be read".into(),
                        })
                    }
                };
                if child.is_undefined() {
                    continue;
                }
                self.bytes += name.len();
                let value = self.value(&child, &join(path, &name), depth + 1)?;
                members.push((name, value));
            }
            return Ok(Json::Object(members));
        }
        let kind = v.js_typeof().as_string().unwrap_or_default();
        Err(FormatError::Field {
            field: at(path).into(),
            message: format!("expected a JSON value, got a {kind}"),
        })
    }
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

/// A JS number as JSON writes it: integers as integers.
fn number(x: f64) -> Option<serde_json::Number> {
    if x.fract() == 0.0 && x.abs() <= MAX_SAFE_INTEGER {
        Some(if x < 0.0 {
            serde_json::Number::from(x as i64)
        } else {
            serde_json::Number::from(x as u64)
        })
    } else {
        serde_json::Number::from_f64(x)
    }
}

fn maneuver_of(value: &JsValue) -> Result<Maneuver, JsError> {
    let doc = ManeuverInput::from_tree(&tree(value)?)?;
    Ok(doc.to_maneuver()?)
}

fn shape_of(value: &JsValue) -> Result<Shape, JsError> {
    Ok(shape_from_tree(&tree(value)?, "shape")?)
}

/// Plans a maneuver for a request object (the CLI's request JSON, scene
/// fields included) and returns a `plateball-maneuver/1` object, which
/// echoes `workspace`, `obstacles` and `margin`. A request refused in its
/// scene throws an `Error` that also carries `reason` (and `obstacle`, the
/// index, where one is concerned), as the CLI's error line does.
#[wasm_bindgen]
pub fn plan(request: JsValue) -> Result<JsValue, JsValue> {
    let doc = RequestDoc::from_tree(&tree(&request).map_err(js_error)?).map_err(js_error)?;
    let request = doc.to_request().map_err(js_error)?;
    let started = micros();
    let p = plan_core(&request).map_err(refused)?;
    let mut out = ManeuverDoc::of_request(&p, &request, doc.id);
    out.solve_time_us = Some(micros() - started);
    Ok(to_js(&out)?)
}

/// A plan error as a JS `Error`, with `reason` and `obstacle` when the
/// scene refused the request.
fn refused(e: PlanError) -> JsValue {
    let error: JsValue = js_sys::Error::new(&e.to_string()).into();
    if let Some((reason, obstacle)) = refusal_of(&e) {
        let _ = js_sys::Reflect::set(&error, &"reason".into(), &reason.name().into());
        if let Some(i) = obstacle {
            let _ = js_sys::Reflect::set(&error, &"obstacle".into(), &JsValue::from(i as f64));
        }
    }
    error
}

/// Plans one request given as JSON text and returns the line `plateball
/// plan` writes for it: a maneuver, or an error line `{"error","line","id"}`.
#[cfg(feature = "wasm-text")]
#[wasm_bindgen]
pub fn plan_line(text: js_sys::JsString) -> String {
    if !text.is_valid_utf16() {
        return error_line(
            "record: a string with a lone surrogate (not valid Unicode)",
            1,
            Json::Null,
        );
    }
    plan_record(&String::from(&text), 1, &micros).0
}

/// A JSON Lines stream of plan requests, fed as bytes: the same records,
/// checks and lines as `plateball plan` (see `Records`).
#[cfg(feature = "wasm-text")]
#[wasm_bindgen]
pub struct PlanBatch {
    records: Records,
    failed: bool,
}

#[cfg(feature = "wasm-text")]
#[wasm_bindgen]
impl PlanBatch {
    /// An empty stream.
    #[wasm_bindgen(constructor)]
    pub fn new() -> PlanBatch {
        PlanBatch {
            records: Records::new(),
            failed: false,
        }
    }

    /// Takes the next bytes; returns the lines (each ending in `\n`) of the
    /// records they complete.
    pub fn push(&mut self, bytes: &[u8]) -> String {
        let mut out = String::new();
        let failed = &mut self.failed;
        self.records.push(bytes, |r| answer(r, &mut out, failed));
        out
    }

    /// Ends the stream; returns the lines of the records that were left.
    pub fn finish(&mut self) -> String {
        let mut out = String::new();
        let failed = &mut self.failed;
        self.records.finish(|r| answer(r, &mut out, failed));
        out
    }

    /// Whether any record got an error line.
    #[wasm_bindgen(getter)]
    pub fn failed(&self) -> bool {
        self.failed
    }
}

#[cfg(feature = "wasm-text")]
impl Default for PlanBatch {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(feature = "wasm-text")]
fn answer(record: Record, out: &mut String, failed: &mut bool) {
    let (line, ok) = match record {
        Record::Text { line, text } => plan_record(text, line, &micros),
        Record::Error { line, error } => (error_line(&error.to_string(), line, Json::Null), false),
    };
    *failed |= !ok;
    out.push_str(&line);
    out.push('\n');
}

/// The state of `maneuver` at time `t` (clamped to its duration).
#[wasm_bindgen]
pub fn sample(maneuver: JsValue, t: f64) -> Result<JsValue, JsError> {
    if !t.is_finite() {
        return Err(JsError::new(&format!(
            "t: expected a finite number, got {t}"
        )));
    }
    let m = maneuver_of(&maneuver)?;
    to_js(&SampleDoc::from(&m.state_at(t)))
}

/// `per_segment + 1` samples of each segment as typed arrays: `t`,
/// `position` (x, y pairs), `contact` (body x, y, z triples), `segment`,
/// `centre` (world x, y, z triples), `plate` (x, y pairs), `plate_height`.
#[wasm_bindgen]
pub fn trace(maneuver: JsValue, per_segment: u32) -> Result<JsValue, JsError> {
    let m = maneuver_of(&maneuver)?;
    let states = m.sample_path(per_segment.clamp(1, 10_000) as usize);
    let flat = |f: &dyn Fn(&crate::rolling::RollingState) -> Vec<f64>| -> Vec<f64> {
        states.iter().flat_map(f).collect()
    };
    let out = js_sys::Object::new();
    let arrays: [(&str, Vec<f64>); 6] = [
        ("t", flat(&|s| vec![s.time])),
        (
            "position",
            flat(&|s| vec![s.configuration.position.x, s.configuration.position.y]),
        ),
        ("contact", flat(&|s| s.contact.iter().copied().collect())),
        ("centre", flat(&|s| s.centre.iter().copied().collect())),
        ("plate", flat(&|s| vec![s.plate.x, s.plate.y])),
        ("plate_height", flat(&|s| vec![s.plate_height])),
    ];
    for (key, values) in arrays {
        set(
            &out,
            key,
            &js_sys::Float64Array::from(values.as_slice()).into(),
        )?;
    }
    let segment: Vec<u32> = states.iter().map(|s| s.segment as u32).collect();
    set(
        &out,
        "segment",
        &js_sys::Uint32Array::from(segment.as_slice()).into(),
    )?;
    Ok(out.into())
}

fn set(object: &JsValue, key: &str, value: &JsValue) -> Result<(), JsError> {
    js_sys::Reflect::set(object, &JsValue::from_str(key), value)
        .map(|_| ())
        .map_err(|_| JsError::new("could not build the result object"))
}

/// What the page needs to draw a shape: `{kind, size, closed, plannable,
/// error?, range, rho: Float64Array, h: Float64Array}` (meridian samples
/// over the parameter range).
#[wasm_bindgen]
pub fn shape_info(shape: JsValue) -> Result<JsValue, JsError> {
    let info = ShapeInfo::of(&shape_of(&shape)?)?;
    let out = to_js(&info)?;
    set(
        &out,
        "rho",
        &js_sys::Float64Array::from(info.rho.as_slice()).into(),
    )?;
    set(
        &out,
        "h",
        &js_sys::Float64Array::from(info.h.as_slice()).into(),
    )?;
    Ok(out)
}

/// Where a closed body is at `configuration` (`position` = the contact
/// point): `{centre, contact (body coordinates), top_world (upper contact;
/// its z is the plate height), chart: [u, v, psi]}`.
#[wasm_bindgen]
pub fn pose(shape: JsValue, configuration: JsValue) -> Result<JsValue, JsError> {
    let surface = Surface::analysable(&shape_of(&shape)?)?;
    if !surface.is_closed() {
        return Err(JsError::new(
            "shape: pose() needs a closed body (a cylinder or cone has no single contact point)",
        ));
    }
    let c = ConfigDoc::from_tree(&tree(&configuration)?, "configuration")?
        .to_configuration("configuration")?;
    to_js(&PoseDoc::from(&surface.pose(&c)))
}

/// The controllability analysis of `shape` at a body `orientation`
/// (`[w, x, y, z]`; `undefined` or `null`: a generic state): growth vector,
/// whether it is controllable and why, the singular-set test and a short
/// explanation for the UI (see `lie::Analysis`).
#[wasm_bindgen]
pub fn lie(shape: JsValue, orientation: JsValue) -> Result<JsValue, JsError> {
    let shape = shape_of(&shape)?;
    let q = if orientation.is_undefined() || orientation.is_null() {
        None
    } else {
        Some(quaternion_from_tree(&tree(&orientation)?, "orientation")?)
    };
    let analysis = analyse(&shape, q.as_ref(), &LieOptions::default()).map_err(js_error)?;
    to_js(&analysis)
}

/// `{key: Float64Array}` for each list of numbers, on `object`.
fn set_arrays(object: &JsValue, arrays: &[(&str, Vec<f64>)]) -> Result<(), JsError> {
    for (key, values) in arrays {
        set(
            object,
            key,
            &js_sys::Float64Array::from(values.as_slice()).into(),
        )?;
    }
    Ok(())
}

/// The options object of `trajectory` and `simulate` (absent: defaults).
fn options_tree(options: &JsValue) -> Result<Option<Json>, JsError> {
    if options.is_undefined() || options.is_null() {
        Ok(None)
    } else {
        Ok(Some(tree(options)?))
    }
}

/// Time-stamped samples of `maneuver` at `options.rate` Hz (default 100)
/// under the plate limits (`options.speed`, `options.acceleration`, else
/// the maneuver's `limits`, else 1 and 1), as typed arrays: `t`, `plate`
/// and `plate_velocity` (x, y pairs), `position` (x, y), `orientation`
/// (w, x, y, z), `centre`, `contact` (body), `lower_contact`,
/// `upper_contact` (x, y, z triples), `segment` (Uint32Array), and
/// `duration` (seconds).
#[wasm_bindgen]
pub fn trajectory(maneuver: JsValue, options: JsValue) -> Result<JsValue, JsError> {
    let options = match options_tree(&options)? {
        Some(t) => TrajectoryOptions::from_tree(&t, "options")?,
        None => TrajectoryOptions::default(),
    };
    let (m, limits) = trajectory_input(&tree(&maneuver)?, &options)?;
    let tr = Trajectory::new(&m, &limits);
    let samples: Vec<_> = tr.times(options.rate).map(|t| tr.sample(t)).collect();
    let flat = |f: &dyn Fn(&crate::rolling::TrajectorySample) -> Vec<f64>| -> Vec<f64> {
        samples.iter().flat_map(f).collect()
    };
    let out: JsValue = js_sys::Object::new().into();
    set_arrays(
        &out,
        &[
            ("t", flat(&|s| vec![s.time])),
            ("plate", flat(&|s| vec![s.plate.x, s.plate.y])),
            (
                "plate_velocity",
                flat(&|s| vec![s.plate_velocity.x, s.plate_velocity.y]),
            ),
            (
                "position",
                flat(&|s| vec![s.configuration.position.x, s.configuration.position.y]),
            ),
            (
                "orientation",
                flat(&|s| s.configuration.orientation_array().to_vec()),
            ),
            ("centre", flat(&|s| s.centre.iter().copied().collect())),
            ("contact", flat(&|s| s.contact.iter().copied().collect())),
            (
                "lower_contact",
                flat(&|s| s.lower_contact.iter().copied().collect()),
            ),
            (
                "upper_contact",
                flat(&|s| s.upper_contact.iter().copied().collect()),
            ),
        ],
    )?;
    let segment: Vec<u32> = samples.iter().map(|s| s.segment as u32).collect();
    set(
        &out,
        "segment",
        &js_sys::Uint32Array::from(segment.as_slice()).into(),
    )?;
    set(&out, "duration", &JsValue::from_f64(tr.duration()))?;
    Ok(out)
}

/// One trial of a simulation request (a request line of `plateball
/// simulate`; `options.trial`, default 0, picks the trial): the trial
/// line's fields (`id`, `trial`, `controller`, `disturbance`,
/// `true_final`, `estimated_final`, `position_error`, `rotation_error`,
/// `replans`, `duration`, `path_length`) with `commands` a Float64Array of
/// `t, u_x, u_y` triples, plus `seed`, `corrections`, `maneuver` (the first
/// plan) and the states at each command's time and at the end (one more
/// than the commands): `t`; `true_position`, `estimated_position`,
/// `planned_position` (x, y pairs); `true_orientation`,
/// `estimated_orientation`, `planned_orientation` (w, x, y, z).
#[wasm_bindgen]
pub fn simulate(request: JsValue, options: JsValue) -> Result<JsValue, JsError> {
    let doc = SimRequestDoc::from_tree(&tree(&request)?)?;
    let trial = match options_tree(&options)? {
        Some(t) => match t.get("trial") {
            Some(v) => v
                .as_f64()
                .filter(|x| x.fract() == 0.0 && *x >= 0.0 && *x < doc.simulation.trials as f64)
                .ok_or_else(|| {
                    JsError::new(&format!(
                        "options.trial: expected a whole number below trials ({})",
                        doc.simulation.trials
                    ))
                })? as u64,
            None => 0,
        },
        None => 0,
    };
    let t = run_trial(&doc.simulation, trial, true).map_err(js_error)?;
    let mut line = TrialDoc::new(
        &t,
        &doc.simulation.controller,
        doc.request.id.unwrap_or(Json::Null),
    );
    let commands: Vec<f64> = std::mem::take(&mut line.commands)
        .into_iter()
        .flatten()
        .collect();
    let out = to_js(&line)?;
    let times: Vec<f64> = t.commands.iter().map(|c| c.t).collect();
    let s = t.states.unwrap_or_default();
    let positions = |s: &[Configuration]| -> Vec<f64> {
        s.iter()
            .flat_map(|c| [c.position.x, c.position.y])
            .collect()
    };
    let orientations = |s: &[Configuration]| -> Vec<f64> {
        s.iter().flat_map(|c| c.orientation_array()).collect()
    };
    set_arrays(
        &out,
        &[
            ("commands", commands),
            ("t", times),
            ("true_position", positions(&s.truth)),
            ("true_orientation", orientations(&s.truth)),
            ("estimated_position", positions(&s.estimate)),
            ("estimated_orientation", orientations(&s.estimate)),
            ("planned_position", positions(&s.planned)),
            ("planned_orientation", orientations(&s.planned)),
        ],
    )?;
    // Seeds are below 2^53: exact as a JS number.
    set(&out, "seed", &JsValue::from_f64(t.seed as f64))?;
    set(
        &out,
        "corrections",
        &JsValue::from_f64(t.corrections as f64),
    )?;
    set(
        &out,
        "maneuver",
        &to_js(&ManeuverDoc::from_plan(&t.plan, None))?,
    )?;
    Ok(out)
}

/// Runs once when the module is instantiated (`init()` in a page, `require`
/// in Node): plans one ordinary request through [`plan`] and drops the
/// answer. Engines compile wasm functions lazily, on their first call; the
/// default plan path (request conversion, the alternating planner, the
/// acceptance run, the maneuver's conversion) is ~115 KB of code whose
/// compilation would otherwise land on the page's first `plan()` (~5 ms in
/// Node, ~9 ms in Chromium). Planning here moves that cost into loading,
/// where the page already waits for the module. Nothing is kept: the
/// planner has no cache, so later plans compute from scratch.
#[wasm_bindgen(start)]
fn compile_plan_path() {
    if let Ok(value) = js_sys::JSON::parse(LOAD_TIME_REQUEST) {
        let _ = plan(value);
    }
}

/// What [`compile_plan_path`] plans: a goal off the axes, turned about a
/// tilted axis, so that the whole default path runs (not a shortcut such as
/// the empty plan or a single roll).
const LOAD_TIME_REQUEST: &str = r#"{"start":{"position":[0,0],"orientation":[1,0,0,0]},
    "goal":{"position":[-1.5,0.75],"orientation":[0.8,0.36,0,0.48]}}"#;

/// The crate version.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    fn field(object: &JsValue, key: &str) -> JsValue {
        js_sys::Reflect::get(object, &key.into()).unwrap()
    }

    /// The start function ignores errors (loading must not fail), so a
    /// request that stopped parsing or planning would silently compile
    /// nothing: this catches that.
    #[wasm_bindgen_test]
    fn the_load_time_request_runs_the_alternating_planner() {
        let request = js_sys::JSON::parse(LOAD_TIME_REQUEST).unwrap();
        let maneuver = plan(request).unwrap();
        assert_eq!(
            field(&maneuver, "planner").as_string().as_deref(),
            Some("alternating")
        );
        let segments = js_sys::Array::from(&field(&maneuver, "segments"));
        assert!(segments.length() >= 5, "{} segments", segments.length());
    }
}
