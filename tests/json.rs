//! The maneuver JSON round trip and bad-input cases of the request parser.

mod common;

use common::{config, from_identity};
use nalgebra::Vector3;
use plateball::{plan, ManeuverDoc, RequestDoc};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

#[test]
fn maneuver_json_round_trip_executes_to_the_same_end() {
    let p = plan(&from_identity(
        config(1.5, -2.0, Vector3::new(1.0, 2.0, 3.0), 2.0),
        1.0,
    ))
    .unwrap();
    let doc = ManeuverDoc::from_plan(&p, Some(serde_json::json!({"k": [1, 2]})));
    let text = serde_json::to_string(&doc).unwrap();
    let back = ManeuverDoc::from_json(&text).unwrap();
    assert_eq!(back, doc);
    let m = back.to_maneuver().unwrap();
    assert_eq!(m, p.maneuver);
    let goal = back.goal.unwrap().to_configuration("goal").unwrap();
    assert!(m.end().position_distance(&goal) < 1e-9);
    assert!(m.end().rotation_distance(&goal) < 1e-9);
}

#[test]
fn request_round_trip() {
    let text = r#"{"start":{"position":[0,0],"orientation":[1,0,0,0]},"goal":{"position":[1,2],"orientation":[0,0,0,1]},"radius":2,"segments":7,"planner":"alternating","seed":3,"tolerance":1e-10,"max_iterations":40,"id":"a"}"#;
    let doc = RequestDoc::from_json(text).unwrap();
    let again = RequestDoc::from_json(&serde_json::to_string(&doc).unwrap()).unwrap();
    assert_eq!(doc, again);
    let r = doc.to_request().unwrap();
    assert_eq!(
        (
            r.radius,
            r.options.segments,
            r.options.seed,
            r.options.max_iterations
        ),
        (2.0, Some(7), 3, 40)
    );
}

#[test]
fn bad_requests_name_what_is_wrong() {
    let ok = r#"{"start":{"position":[0,0],"orientation":[1,0,0,0]},"goal":{"position":[1,2],"orientation":[0,0,0,1]}}"#;
    let cases = [
        (
            ok.replace(
                r#""goal":{"position":[1,2],"orientation":[0,0,0,1]}"#,
                r#""gaol":1"#,
            ),
            "gaol",
        ),
        (
            ok.replace(
                ",\"goal\":{\"position\":[1,2],\"orientation\":[0,0,0,1]}",
                "",
            ),
            "goal",
        ),
        (ok.replace("[1,2]", "[1]"), "goal.position"),
        (ok.replace("[0,0,0,1]", "[0,0,0,1.5]"), "goal.orientation"),
        (ok.replace("}}", "},\"segments\":4}"), "segments"),
        (ok.replace("}}", "},\"radius\":0}"), "radius"),
        (ok.replace("}}", "},\"tolerance\":-1}"), "tolerance"),
        (
            ok.replace("}}", "},\"max_iterations\":0}"),
            "max_iterations",
        ),
        (ok.replace("}}", "},\"planner\":3}"), "planner"),
        ("{\"start\":".to_string(), "EOF"),
        ("[1,2,3]".to_string(), "invalid type"),
    ];
    for (text, needle) in cases {
        let err = RequestDoc::from_json(&text)
            .map_err(|e| e.to_string())
            .and_then(|d| d.to_request().map_err(|e| e.to_string()))
            .and_then(|r| plan(&r).map(|_| ()).map_err(|e| e.to_string()))
            .expect_err(&text);
        assert!(err.contains(needle), "{text}: {err}");
    }
}
