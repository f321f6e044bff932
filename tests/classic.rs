//! The classic planners beside the paper's: straight rolls only (three or
//! four) and Li–Canny's three steps; the metrics every plan reports and
//! the request's `limits`. Runs natively and, under wasm-bindgen-test, in Node.
// Reference values from the platform's own libm (std's f64 methods): a
// second implementation beside the library's pure-Rust one.
#![allow(clippy::disallowed_methods)]

mod common;

use common::{config, from_identity, plan_and_verify, prolate};
use nalgebra::Vector3;
use plateball::{
    bench_goals, plan, plan_record, straight_search, Configuration, PlanError, PlanRequest,
    PlannerKind, Shape,
};
use std::f64::consts::{FRAC_PI_2, PI};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

fn with(planner: PlannerKind, mut r: PlanRequest) -> PlanRequest {
    r.options.planner = planner;
    r
}

fn straight(r: PlanRequest) -> plateball::Plan {
    let p = plan_and_verify(&with(PlannerKind::Straight, r));
    assert_eq!(p.planner, PlannerKind::Straight);
    assert!(
        p.maneuver.segments.len() <= 4,
        "{} rolls",
        p.maneuver.segments.len()
    );
    assert!(p.maneuver.segments.iter().all(|s| s.turn_rate == 0.0));
    p
}

#[test]
fn straight_plans_are_at_most_four_straight_rolls() {
    for goal in bench_goals(12, 5) {
        straight(from_identity(goal, 1.0));
    }
    let start = config(10.0, -3.0, Vector3::new(0.2, -0.9, 0.4), 2.2);
    for goal in bench_goals(4, 6) {
        let goal = Configuration {
            position: goal.position * 2.5 + start.position,
            ..goal
        };
        straight(PlanRequest::new(start, goal, 2.5));
    }
    // Spins in place and a far goal.
    straight(from_identity(
        config(0.0, 0.0, Vector3::z(), FRAC_PI_2),
        1.0,
    ));
    straight(from_identity(config(40.0, -10.0, Vector3::x(), 1.0), 1.0));
}

#[test]
fn the_three_roll_family_reaches_random_goals() {
    for goal in bench_goals(25, 17) {
        let s = straight_search(&from_identity(goal, 1.0), 1);
        let three = s.three.expect("a three-roll plan");
        assert!(three >= goal.position.norm() - 1e-9);
        assert!(s.four.is_some());
    }
}

/// The rule: three rolls where the three-roll plan found is no longer
/// than the best four-roll one, otherwise four; the plan is the shorter.
#[test]
fn straight_plans_three_rolls_unless_four_are_shorter() {
    let (mut threes, mut fours) = (0, 0);
    for goal in bench_goals(40, 23) {
        let request = from_identity(goal, 1.0);
        let s = straight_search(&request, 1);
        let (three, four) = (s.three.expect("three rolls"), s.four.expect("four rolls"));
        let p = straight(request);
        let length = p.maneuver.path_length();
        if three <= four {
            threes += 1;
            assert!(p.maneuver.segments.len() <= 3);
            assert!(
                (length - three).abs() <= 1e-9 * three,
                "{length} vs {three}"
            );
        } else {
            fours += 1;
            assert!((length - four).abs() <= 1e-9 * four, "{length} vs {four}");
        }
    }
    // Both classes occur on these goals.
    assert!(threes > 0 && fours > 0, "{threes} three, {fours} four");
}

#[test]
fn li_canny_reaches_every_hard_category() {
    let mut goals = vec![];
    // Near the identity, spins in place, the axis charts' poles, half turns.
    for (i, axis) in [
        Vector3::x(),
        Vector3::y(),
        Vector3::z(),
        Vector3::new(1.0, -2.0, 0.5),
    ]
    .into_iter()
    .enumerate()
    {
        goals.push(config(3e-7 * i as f64, -4e-7, axis, 8e-7));
    }
    for angle in [1e-3, 0.3, FRAC_PI_2, 2.5, PI, -1.0] {
        goals.push(config(0.0, 0.0, Vector3::z(), angle));
    }
    for (axis, angle) in [
        (Vector3::y(), FRAC_PI_2),
        (Vector3::y(), -FRAC_PI_2),
        (Vector3::x(), FRAC_PI_2),
        (Vector3::x(), -FRAC_PI_2),
        (Vector3::x(), PI),
        (Vector3::z(), 0.7),
    ] {
        goals.push(config(1.3, -0.4, axis, angle));
    }
    for axis in [
        Vector3::x(),
        Vector3::new(1.0, 1.0, 0.0),
        Vector3::new(1.0, -1.0, 1.0),
    ] {
        goals.push(config(0.5, 0.5, axis, PI));
        goals.push(config(0.0, 0.0, axis, PI));
    }
    goals.extend(bench_goals(20, 7));
    for goal in goals {
        let p = plan_and_verify(&with(PlannerKind::LiCanny, from_identity(goal, 1.0)));
        assert!(p.pieces.iter().all(|x| x.step.is_some()));
    }
    // Far goals, other radii, a start away from the identity.
    for (x, y) in [(200.0, 0.0), (-141.0, 141.9)] {
        let goal = config(x, y, Vector3::new(0.3, 0.4, 1.0), 2.0);
        plan_and_verify(&with(PlannerKind::LiCanny, from_identity(goal, 1.0)));
    }
    for r in [0.05, 3.7] {
        for goal in bench_goals(5, 3) {
            let goal = Configuration {
                position: goal.position * r,
                ..goal
            };
            plan_and_verify(&with(PlannerKind::LiCanny, from_identity(goal, r)));
        }
    }
    let start = config(10.0, -3.0, Vector3::new(0.2, -0.9, 0.4), 2.2);
    for goal in bench_goals(5, 11) {
        let goal = Configuration {
            position: goal.position + start.position,
            ..goal
        };
        plan_and_verify(&with(
            PlannerKind::LiCanny,
            PlanRequest::new(start, goal, 1.0),
        ));
    }
}

#[test]
fn classic_planners_refuse_shapes_and_segment_counts_naming_the_field() {
    let goal = config(1.0, 2.0, Vector3::z(), 1.0);
    for planner in [PlannerKind::Straight, PlannerKind::LiCanny] {
        let mut r = with(
            planner,
            PlanRequest::for_shape(Configuration::identity(), goal, prolate()),
        );
        assert!(matches!(
            plan(&r),
            Err(PlanError::BadOption {
                option: "planner",
                ..
            })
        ));
        r.shape = Some(Shape::Sphere { radius: 1.0 });
        assert!(matches!(
            plan(&r),
            Err(PlanError::BadOption {
                option: "planner",
                ..
            })
        ));
        let mut r = with(planner, from_identity(goal, 1.0));
        r.options.segments = Some(7);
        assert!(matches!(
            plan(&r),
            Err(PlanError::BadOption {
                option: "segments",
                ..
            })
        ));
    }
}

fn line(extra: &str) -> String {
    format!(
        r#"{{"start":{{"position":[0,0],"orientation":[1,0,0,0]}},"goal":{{"position":[2,1],"orientation":[0.7071068,0,0,0.7071068]}}{extra}}}"#
    )
}

fn answer(extra: &str) -> serde_json::Value {
    let (text, _) = plan_record(&line(extra), 1, &|| 0.0);
    serde_json::from_str(&text).unwrap()
}

#[test]
fn every_plan_reports_its_metrics() {
    for planner in ["alternating", "straight", "li-canny"] {
        let m = answer(&format!(r#","planner":"{planner}""#));
        let n = m["segments"].as_array().unwrap().len() as u64;
        assert_eq!(m["segment_count"], n, "{planner}");
        let stops = m["plate_stops"].as_u64().unwrap();
        assert!(stops < n, "{planner}: {stops} stops in {n} segments");
        assert!(m["execution_time"].as_f64().unwrap() > 0.0);
        assert_eq!(
            m["limits"],
            serde_json::json!({"speed": 1.0, "acceleration": 1.0})
        );
        assert_eq!(m["planner"], planner);
        let steps = m["segments"][0].get("step").is_some();
        assert_eq!(steps, planner == "li-canny");
    }
    // The alternating plan stops at every switch.
    let m = answer(r#","planner":"alternating","segments":7"#);
    assert_eq!(m["plate_stops"], 6);
}

#[test]
fn limits_are_read_echoed_and_change_only_the_execution_time() {
    let slow = answer(r#","limits":{"speed":0.5}"#);
    let fast = answer(r#","limits":{"speed":4,"acceleration":8}"#);
    assert_eq!(
        slow["limits"],
        serde_json::json!({"speed": 0.5, "acceleration": 1.0})
    );
    assert_eq!(
        fast["limits"],
        serde_json::json!({"speed": 4.0, "acceleration": 8.0})
    );
    assert_eq!(slow["segments"], fast["segments"]);
    assert!(slow["execution_time"].as_f64() > fast["execution_time"].as_f64());
    let null = answer(r#","limits":null"#);
    assert_eq!(
        null["limits"],
        serde_json::json!({"speed": 1.0, "acceleration": 1.0})
    );
}

#[test]
fn bad_limits_name_the_field() {
    for (extra, message) in [
        (
            r#","limits":{"speed":-1}"#,
            "limits.speed: must be a number in (0, 1e12], got -1",
        ),
        (
            r#","limits":{"speed":0}"#,
            "limits.speed: must be a number in (0, 1e12], got 0",
        ),
        (
            r#","limits":{"acceleration":1e13}"#,
            "limits.acceleration: must be a number in (0, 1e12], got 1e13",
        ),
        (
            r#","limits":{"speed":"fast"}"#,
            "limits.speed: expected a number, got a string",
        ),
        (
            r#","limits":{"jerk":1}"#,
            "limits: unknown field \"jerk\", expected one of speed, acceleration",
        ),
        (
            r#","limits":[1,1]"#,
            "limits: expected an object, got an array",
        ),
    ] {
        let (text, ok) = plan_record(&line(extra), 3, &|| 0.0);
        assert!(!ok, "{extra}");
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["error"], message, "{extra}");
    }
}
