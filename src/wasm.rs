//! The WebAssembly boundary: the only module that knows wasm-bindgen and
//! `JsValue`. It converts plain JS objects to and from the core's serde types
//! (`serde-wasm-bindgen`, JSON-compatible) and turns every error into a JS
//! `Error` carrying the core's message. Nothing here can panic on input:
//! all fallible steps return `Result`.

use crate::format::{ManeuverDoc, RequestDoc};
use crate::planner::plan as plan_core;
use crate::rolling::Maneuver;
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

// serde-wasm-bindgen's own messages name unknown and missing fields; a
// path-tracking wrapper (as the CLI uses) would add ~25 KB to the module.
fn from_js<T: serde::de::DeserializeOwned>(value: JsValue) -> Result<T, JsError> {
    serde_wasm_bindgen::from_value(value).map_err(|e| JsError::new(&e.to_string()))
}

fn maneuver_of(value: JsValue) -> Result<Maneuver, JsError> {
    let doc: ManeuverDoc = from_js(value)?;
    doc.to_maneuver().map_err(|e| JsError::new(&e.to_string()))
}

/// Plans a maneuver for a request object (the CLI's request JSON) and returns
/// a `plateball-maneuver/1` object.
#[wasm_bindgen]
pub fn plan(request: JsValue) -> Result<JsValue, JsError> {
    let doc: RequestDoc = from_js(request)?;
    let request = doc.to_request().map_err(|e| JsError::new(&e.to_string()))?;
    let started = performance_now();
    let p = plan_core(&request).map_err(|e| JsError::new(&e.to_string()))?;
    let mut out = ManeuverDoc::from_plan(&p, doc.id);
    out.solve_time_us = Some((performance_now() - started) * 1e3);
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
    })
}

/// `per_segment + 1` samples of each segment as typed arrays: `t`,
/// `position` (x, y pairs), `contact` (body x, y, z triples), `segment`.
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
        .map_err(|_| JsError::new("trace: could not build the result object"))?;
    Ok(out.into())
}

/// The crate version.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}
