//! The request reader's rules, as every entry point applies them: the
//! maneuver JSON round trip, field-naming messages, and the limits
//! (README "Requests: the rules"). Runs natively and, under
//! wasm-bindgen-test, in Node.

mod common;

use common::{config, from_identity};
use nalgebra::Vector3;
use plateball::{plan, plan_record, ManeuverDoc, ManeuverInput, RequestDoc};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

const OK: &str = r#"{"start":{"position":[0,0],"orientation":[1,0,0,0]},"goal":{"position":[1,2],"orientation":[0,0,0,1]}}"#;

/// `OK` with `extra` inserted as further members.
fn with(extra: &str) -> String {
    format!("{},{extra}}}", &OK[..OK.len() - 1])
}

fn error_of(text: &str) -> String {
    RequestDoc::from_json(text)
        .map_err(|e| e.to_string())
        .and_then(|d| d.to_request().map_err(|e| e.to_string()))
        .and_then(|r| plan(&r).map(|_| ()).map_err(|e| e.to_string()))
        .expect_err(text)
}

#[test]
fn maneuver_json_round_trip_executes_to_the_same_end() {
    let p = plan(&from_identity(
        config(1.5, -2.0, Vector3::new(1.0, 2.0, 3.0), 2.0),
        1.0,
    ))
    .unwrap();
    let doc = ManeuverDoc::from_plan(&p, Some(serde_json::json!({"k": [1, 2]}).into()));
    let text = serde_json::to_string(&doc).unwrap();
    let back = ManeuverInput::from_json(&text).unwrap();
    let m = back.to_maneuver().unwrap();
    assert_eq!(m, p.maneuver);
    let goal = back.goal.unwrap().to_configuration("goal").unwrap();
    assert!(m.end().position_distance(&goal) < 1e-9);
    assert!(m.end().rotation_distance(&goal) < 1e-9);
}

#[test]
fn request_round_trip() {
    let text = with(
        r#""radius":2,"segments":7,"planner":"alternating","seed":3,"tolerance":1e-10,"max_iterations":40,"timing":"length","id":"a""#,
    );
    let doc = RequestDoc::from_json(&text).unwrap();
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
    let cases = [
        (
            OK.replace(
                r#""goal":{"position":[1,2],"orientation":[0,0,0,1]}"#,
                r#""gaol":1"#,
            ),
            "request: unknown field \"gaol\"",
        ),
        (
            OK.replace(
                ",\"goal\":{\"position\":[1,2],\"orientation\":[0,0,0,1]}",
                "",
            ),
            "goal: missing field",
        ),
        (
            OK.replace("[1,2]", "[1]"),
            "goal.position: expected an array of 2 numbers, got 1 element",
        ),
        (
            OK.replace("[1,2]", "[1,2,7]"),
            "goal.position: expected an array of 2 numbers, got 3 elements",
        ),
        (
            OK.replace("[0,0,0,1]", "[0,0,0,1,9]"),
            "goal.orientation: expected an array of 4 numbers, got 5 elements",
        ),
        (
            OK.replace("[1,2]", "[1,\"x\"]"),
            "goal.position[1]: expected a number, got a string",
        ),
        (
            OK.replace("[0,0,0,1]", "[0,0,0,1.5]"),
            "goal.orientation: quaternion norm 1.5 is not 1",
        ),
        (with("\"segments\":4"), "segments: must be 5, 7 or 9, got 4"),
        (
            with("\"segments\":7.5"),
            "segments: expected a whole number in [0, 2^53 - 1], got 7.5",
        ),
        (
            with("\"seed\":18446744073709551615"),
            "seed: expected a whole number in [0, 2^53 - 1], got 1.84467e19",
        ),
        (
            with("\"radius\":0"),
            "radius: must be a number in [1e-12, 1e12], got 0",
        ),
        (
            with("\"radius\":1e308"),
            "radius: must be a number in [1e-12, 1e12], got 1e308",
        ),
        (
            with("\"tolerance\":-1"),
            "tolerance: must be in [1e-13, 0.01]",
        ),
        (with("\"max_iterations\":0"), "max_iterations: must be in"),
        (
            with("\"planner\":3"),
            "planner: must be one of \"auto\", \"alternating\", \"shortest\", \"straight\", \"li-canny\", got 3",
        ),
        (
            with("\"planner\":\"x\",\"planner\":\"y\""),
            "not JSON: duplicate key \"planner\"",
        ),
        ("{\"start\":".to_string(), "not JSON: EOF"),
        (
            "[1,2,3]".to_string(),
            "request: expected an object, got an array",
        ),
        (
            OK.replace("[1,2]", "[100001,0]"),
            "goal.position: more than 100000 radii from the origin (100001 radii)",
        ),
        (
            with("\"radius\":1e-12"),
            "goal.position: more than 100000 radii from the origin (2e12 radii)",
        ),
    ];
    for (text, want) in cases {
        let err = error_of(&text);
        assert!(
            err.starts_with(want),
            "{text}:\n  got  {err}\n  want {want}"
        );
    }
}

/// Regression: a request in the undocumented form `[start, goal]` planned
/// (serde reads a struct from an array); only objects are requests now.
#[test]
fn only_the_documented_request_form_is_read() {
    let pair = r#"[{"position":[0,0],"orientation":[1,0,0,0]},{"position":[1,2],"orientation":[0,0,0,1]}]"#;
    assert_eq!(error_of(pair), "request: expected an object, got an array");
    let config_as_pair = OK.replace(
        r#"{"position":[1,2],"orientation":[0,0,0,1]}"#,
        "[[1,2],[0,0,0,1]]",
    );
    assert_eq!(
        error_of(&config_as_pair),
        "goal: expected an object, got an array"
    );
}

#[test]
fn ids_are_copied_within_their_limits() {
    let (line, ok) = plan_record(&with(r#""id":{"k":[1,2.5,"x"]}"#), 1, &|| 0.0);
    assert!(ok && line.ends_with(r#""id":{"k":[1,2.5,"x"]}}"#), "{line}");
    let big = format!("\"{}\"", "x".repeat(5000));
    assert!(error_of(&with(&format!("\"id\":{big}"))).starts_with("id: longer than 4096 bytes"));
    let deep = format!("{}0{}", "[".repeat(17), "]".repeat(17));
    assert!(error_of(&with(&format!("\"id\":{deep}"))).starts_with("id: nested deeper than 16"));
    let deeper = format!("{}0{}", "[".repeat(20_000), "]".repeat(20_000));
    assert!(
        error_of(&with(&format!("\"id\":{deeper}"))).starts_with("record: nested deeper than 64")
    );
}
