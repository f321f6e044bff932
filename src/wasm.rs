//! The WebAssembly boundary: the only module that knows wasm-bindgen and
//! `JsValue`. It converts plain JS objects to and from the core's serde types
//! (`serde-wasm-bindgen`, JSON-compatible) and turns every error into a JS
//! `Error` carrying the core's message. Nothing here can panic on input:
//! all fallible steps return `Result`.

use crate::chart::ChartPoint;
use crate::config::unit_quaternion;
use crate::format::{struct_fields, ConfigDoc, ManeuverDoc, ManeuverInput, RequestDoc};
use crate::lie::{analyse, LieOptions};
use crate::planner::plan as plan_core;
use crate::rolling::Maneuver;
use crate::shape::Shape;
use crate::surface::Surface;
use serde::Serialize;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
extern "C" {
    /// `performance.now()`: `std::time::Instant` panics on wasm32.
    #[wasm_bindgen(js_namespace = performance, js_name = now)]
    fn performance_now() -> f64;
}

fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsError> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&e.to_string()))
}

// serde-wasm-bindgen's messages say what was expected but not where, and
// it ignores `deny_unknown_fields`; `check_request` runs first so that every
// message names its field, as the CLI's do. (The CLI's path-tracking wrapper
// would add ~25 KB to the module.)
fn from_js<T: serde::de::DeserializeOwned>(value: JsValue) -> Result<T, JsError> {
    serde_wasm_bindgen::from_value(value).map_err(|e| {
        let text = e.to_string();
        JsError::new(text.strip_prefix("Error: ").unwrap_or(&text))
    })
}

fn error(path: &str, message: &str) -> JsError {
    JsError::new(&format!("{path}: {message}"))
}

fn is_plain_object(value: &JsValue) -> bool {
    value.is_object() && !js_sys::Array::is_array(value)
}

/// Rejects keys the struct `T` does not declare, naming the first one.
fn check_keys<'de, T: serde::Deserialize<'de>>(value: &JsValue, path: &str) -> Result<(), JsError> {
    if !is_plain_object(value) {
        return Err(error(path, "expected an object"));
    }
    let allowed = struct_fields::<T>();
    let object: &js_sys::Object = value.unchecked_ref();
    for key in js_sys::Object::keys(object).iter() {
        let key = key.as_string().unwrap_or_default();
        if !allowed.contains(&key.as_str()) {
            return Err(error(
                path,
                &format!(
                    "unknown field `{key}`, expected one of {}",
                    allowed.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

fn field_of(object: &JsValue, key: &str) -> JsValue {
    js_sys::Reflect::get(object, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED)
}

/// An array of `n` numbers (NaN and infinities pass: the core names them).
fn check_numbers(value: &JsValue, n: usize, path: &str) -> Result<(), JsError> {
    let ok = js_sys::Array::is_array(value) && {
        let a: &js_sys::Array = value.unchecked_ref();
        a.length() as usize == n && a.iter().all(|x| x.as_f64().is_some())
    };
    if ok {
        Ok(())
    } else {
        Err(error(path, &format!("expected an array of {n} numbers")))
    }
}

/// Deserialises a request. The shape checks, which name the offending field,
/// run only when serde fails or the keys are more than the fields it read
/// (an unknown field): on the fast path they would cost more than the plan.
fn request_of(request: &JsValue) -> Result<RequestDoc, JsError> {
    let keys =
        |v: &JsValue| js_sys::Object::keys(v.unchecked_ref::<js_sys::Object>()).length() as usize;
    match from_js::<RequestDoc>(request.clone()) {
        Ok(doc) => {
            let options = [
                doc.radius.is_some(),
                doc.shape.is_some(),
                doc.segments.is_some(),
                doc.planner.is_some(),
                doc.seed.is_some(),
                doc.tolerance.is_some(),
                doc.max_iterations.is_some(),
                doc.timing.is_some(),
                doc.id.is_some(),
            ];
            let read = 2 + options.iter().filter(|&&b| b).count();
            let configs = [field_of(request, "start"), field_of(request, "goal")];
            if keys(request) != read || configs.iter().any(|c| keys(c) != 2) {
                check_request(request)?;
            }
            Ok(doc)
        }
        Err(e) => {
            check_request(request)?;
            Err(e)
        }
    }
}

/// Shape checks of a plan request, so that errors name their field.
fn check_request(request: &JsValue) -> Result<(), JsError> {
    check_keys::<RequestDoc>(request, "request")?;
    for name in ["start", "goal"] {
        let config = field_of(request, name);
        if config.is_undefined() {
            return Err(error(name, "missing field"));
        }
        check_keys::<ConfigDoc>(&config, name)?;
        check_numbers(
            &field_of(&config, "position"),
            2,
            &format!("{name}.position"),
        )?;
        check_numbers(
            &field_of(&config, "orientation"),
            4,
            &format!("{name}.orientation"),
        )?;
    }
    for (name, kind) in [
        ("shape", "object"),
        ("radius", "number"),
        ("tolerance", "number"),
        ("planner", "string"),
        ("timing", "string"),
    ] {
        let v = field_of(request, name);
        let ok =
            v.is_undefined() || v.is_null() || v.js_typeof().as_string().as_deref() == Some(kind);
        if !ok {
            let article = if kind == "object" { "an" } else { "a" };
            return Err(error(name, &format!("expected {article} {kind}")));
        }
    }
    let shape = field_of(request, "shape");
    if !(shape.is_undefined() || shape.is_null()) {
        shape_of(shape)?;
    }
    for name in ["segments", "seed", "max_iterations"] {
        let v = field_of(request, name);
        let whole = v
            .as_f64()
            .is_some_and(|x| x >= 0.0 && x.fract() == 0.0 && x <= 9.007_199_254_740_991e15);
        if !(v.is_undefined() || v.is_null() || whole) {
            return Err(error(name, "expected a whole number ≥ 0"));
        }
    }
    Ok(())
}

fn maneuver_of(value: JsValue) -> Result<Maneuver, JsError> {
    let doc: ManeuverInput = from_js(value)?;
    doc.to_maneuver().map_err(|e| JsError::new(&e.to_string()))
}

/// Plans a maneuver for a request object (the CLI's request JSON) and returns
/// a `plateball-maneuver/1` object.
#[wasm_bindgen]
pub fn plan(request: JsValue) -> Result<JsValue, JsError> {
    let doc = request_of(&request)?;
    let request = doc.to_request().map_err(|e| JsError::new(&e.to_string()))?;
    let started = performance_now();
    let p = plan_core(&request).map_err(|e| JsError::new(&e.to_string()))?;
    let micros = (performance_now() - started) * 1e3;
    let mut out = ManeuverDoc::from_plan(&p, doc.id);
    out.solve_time_us = Some(micros);
    to_js(&out)
}

#[derive(Serialize)]
struct SampleDoc {
    t: f64,
    segment: usize,
    position: [f64; 2],
    orientation: [f64; 4],
    contact: [f64; 3],
    plate: [f64; 2],
    centre: [f64; 3],
    plate_height: f64,
}

/// The state of `maneuver` at time `t` (clamped to its duration).
#[wasm_bindgen]
pub fn sample(maneuver: JsValue, t: f64) -> Result<JsValue, JsError> {
    let m = maneuver_of(maneuver)?;
    let s = m.state_at(t);
    to_js(&SampleDoc {
        t: s.time,
        segment: s.segment,
        position: s.configuration.position.into(),
        orientation: s.configuration.orientation_array(),
        contact: s.contact.into(),
        plate: s.plate.into(),
        centre: s.centre.into(),
        plate_height: s.plate_height,
    })
}

/// `per_segment + 1` samples of each segment as typed arrays: `t`,
/// `position` (x, y pairs), `contact` (body x, y, z triples), `segment`,
/// `centre` (world x, y, z triples), `plate` (x, y pairs), `plate_height`.
#[wasm_bindgen]
pub fn trace(maneuver: JsValue, per_segment: u32) -> Result<JsValue, JsError> {
    let m = maneuver_of(maneuver)?;
    let states = m.sample_path(per_segment.clamp(1, 10_000) as usize);
    let t: Vec<f64> = states.iter().map(|s| s.time).collect();
    let position: Vec<f64> = states
        .iter()
        .flat_map(|s| [s.configuration.position.x, s.configuration.position.y])
        .collect();
    let contact: Vec<f64> = states
        .iter()
        .flat_map(|s| [s.contact.x, s.contact.y, s.contact.z])
        .collect();
    let segment: Vec<u32> = states.iter().map(|s| s.segment as u32).collect();
    let centre: Vec<f64> = states
        .iter()
        .flat_map(|s| [s.centre.x, s.centre.y, s.centre.z])
        .collect();
    let height: Vec<f64> = states.iter().map(|s| s.plate_height).collect();
    let plate: Vec<f64> = states.iter().flat_map(|s| [s.plate.x, s.plate.y]).collect();
    let out = js_sys::Object::new();
    let set =
        |k: &str, v: &JsValue| js_sys::Reflect::set(&out, &JsValue::from_str(k), v).map(|_| ());
    set("t", &js_sys::Float64Array::from(t.as_slice()).into())
        .and_then(|_| {
            set(
                "position",
                &js_sys::Float64Array::from(position.as_slice()).into(),
            )
        })
        .and_then(|_| {
            set(
                "contact",
                &js_sys::Float64Array::from(contact.as_slice()).into(),
            )
        })
        .and_then(|_| {
            set(
                "segment",
                &js_sys::Uint32Array::from(segment.as_slice()).into(),
            )
        })
        .and_then(|_| {
            set(
                "centre",
                &js_sys::Float64Array::from(centre.as_slice()).into(),
            )
        })
        .and_then(|_| {
            set(
                "plate_height",
                &js_sys::Float64Array::from(height.as_slice()).into(),
            )
        })
        .and_then(|_| {
            set(
                "plate",
                &js_sys::Float64Array::from(plate.as_slice()).into(),
            )
        })
        .map_err(|_| JsError::new("trace: could not build the result object"))?;
    Ok(out.into())
}

fn shape_of(value: JsValue) -> Result<Shape, JsError> {
    if !is_plain_object(&value) {
        return Err(error(
            "shape",
            "expected an object such as {\"kind\":\"sphere\",\"radius\":1}",
        ));
    }
    serde_wasm_bindgen::from_value(value).map_err(|e| {
        let text = e.to_string();
        error("shape", text.strip_prefix("Error: ").unwrap_or(&text))
    })
}

/// Meridian samples per `shape_info`.
const MERIDIAN_SAMPLES: usize = 129;

#[derive(Serialize)]
struct ShapeInfo {
    kind: &'static str,
    size: f64,
    closed: bool,
    plannable: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<String>,
    range: [f64; 2],
}

/// What the page needs to draw a shape: `{kind, size, closed, plannable,
/// error?, range, rho: Float64Array, h: Float64Array}` (meridian samples
/// over the parameter range; the body point at longitude `u` is
/// `(ρ cos u, ρ sin u, h)`).
#[wasm_bindgen]
pub fn shape_info(shape: JsValue) -> Result<JsValue, JsError> {
    let shape = shape_of(shape)?;
    let surface = Surface::analysable(&shape).map_err(|e| JsError::new(&e.to_string()))?;
    let plannable = Surface::new(&shape).err().map(|e| e.to_string());
    let (a, b) = surface.parameter_range();
    let mut rho = Vec::with_capacity(MERIDIAN_SAMPLES);
    let mut h = Vec::with_capacity(MERIDIAN_SAMPLES);
    for i in 0..MERIDIAN_SAMPLES {
        let v = a + (b - a) * i as f64 / (MERIDIAN_SAMPLES - 1) as f64;
        let (r, z) = surface.meridian_in(v);
        rho.push(r.max(0.0));
        h.push(z);
    }
    let info = ShapeInfo {
        kind: shape.kind().name(),
        size: surface.size,
        closed: surface.is_closed(),
        plannable: plannable.is_none(),
        error: plannable,
        range: [a, b],
    };
    let out = to_js(&info)?;
    let set = |k: &str, v: &[f64]| {
        js_sys::Reflect::set(
            &out,
            &JsValue::from_str(k),
            &js_sys::Float64Array::from(v).into(),
        )
    };
    set("rho", &rho)
        .and_then(|_| set("h", &h))
        .map_err(|_| JsError::new("shape_info: could not build the result object"))?;
    Ok(out)
}

#[derive(Serialize)]
struct PoseDoc {
    centre: [f64; 3],
    contact: [f64; 3],
    top_world: [f64; 3],
    chart: ChartPoint,
}

/// Where a closed body is at `configuration` (`position` = the contact
/// point): `{centre, contact (body coordinates), top_world (upper contact;
/// its z is the plate height), chart: [u, v, ψ]}`.
#[wasm_bindgen]
pub fn pose(shape: JsValue, configuration: JsValue) -> Result<JsValue, JsError> {
    let shape = shape_of(shape)?;
    let surface = Surface::analysable(&shape).map_err(|e| JsError::new(&e.to_string()))?;
    if !surface.is_closed() {
        return Err(error(
            "shape",
            "pose() needs a closed body (a cylinder or cone has no single contact point)",
        ));
    }
    check_keys::<ConfigDoc>(&configuration, "configuration")?;
    let doc: ConfigDoc = from_js(configuration)?;
    let c = doc
        .to_configuration("configuration")
        .map_err(|e| JsError::new(&e.to_string()))?;
    let p = surface.pose(&c);
    to_js(&PoseDoc {
        centre: p.centre.into(),
        contact: p.contact.into(),
        top_world: p.top_world.into(),
        chart: p.chart,
    })
}

/// The controllability analysis of `shape` at a body `orientation`
/// (`[w, x, y, z]`; `undefined` or `null`: a generic state): growth vector,
/// whether it is controllable and why, the singular-set test and a short
/// explanation for the UI (see `lie::Analysis`).
#[wasm_bindgen]
pub fn lie(shape: JsValue, orientation: JsValue) -> Result<JsValue, JsError> {
    let shape = shape_of(shape)?;
    let q = if orientation.is_undefined() || orientation.is_null() {
        None
    } else {
        check_numbers(&orientation, 4, "orientation")?;
        let a: [f64; 4] = from_js(orientation)?;
        Some(unit_quaternion(a, "orientation").map_err(|e| JsError::new(&e.to_string()))?)
    };
    let analysis = analyse(&shape, q.as_ref(), &LieOptions::default())
        .map_err(|e| JsError::new(&e.to_string()))?;
    to_js(&analysis)
}

/// The crate version.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}
