//! Planning in a scene (docs/MATH.md §11): refusals with their reasons,
//! confined workspaces, seeded post fields, the closed-form constraint
//! check against dense sampling, the JSON boundary, and no panic on any
//! bounded scene. Native only: proptest does not build for wasm32 by
//! default.
#![cfg(not(target_arch = "wasm32"))]

use nalgebra::{UnitQuaternion, Vector2, Vector3};
use plateball::{
    bench_scenes, check_path, check_record, plan, plan_record, random_orientation, Configuration,
    FreeSpace, Obstacle, Plan, PlanError, PlanRequest, PlannerKind, Refusal, Scene, SceneFamily,
    Workspace, DEFAULT_TOLERANCE,
};

mod common;
use common::{rect, strokes};
use proptest::prelude::*;

fn at(x: f64, y: f64) -> Configuration {
    Configuration {
        position: Vector2::new(x, y),
        ..Configuration::identity()
    }
}

fn request(start: Configuration, goal: Configuration, scene: Scene) -> PlanRequest {
    let mut r = PlanRequest::new(start, goal, 1.0);
    r.scene = Some(scene);
    r
}

/// The plan reaches the goal within the tolerance and keeps the scene
/// (closed-form check, to rounding).
fn assert_good(r: &PlanRequest, p: &Plan) {
    let end = p.maneuver.end();
    let error = (end.position_distance(&r.goal) / r.radius).max(end.rotation_distance(&r.goal));
    assert!(error <= DEFAULT_TOLERANCE, "end error {error}");
    let scene = r.scene.as_ref().unwrap();
    let free = FreeSpace::new(scene, scene.margin().unwrap_or(r.radius));
    let c = check_path(&free, p.maneuver.start.position, &strokes(&p.maneuver));
    assert!(c.clearance >= -1e-12, "clearance {}", c.clearance);
}

fn refusal(r: &PlanRequest) -> (Refusal, Option<usize>) {
    match plan(r) {
        Err(PlanError::Refused {
            reason, obstacle, ..
        }) => (reason, obstacle),
        other => panic!("expected a refusal, got {:?}", other.map(|p| p.planner)),
    }
}

#[test]
fn a_corridor_narrower_than_the_ball_is_refused_as_disconnected() {
    // Two rooms joined by a corridor 1.6 wide: the centre would need 2
    // (the ball's diameter, the default margin on each side).
    let scene = Scene::new(
        Some(Workspace::Box {
            min: [-5.0, -4.0],
            max: [5.0, 4.0],
        }),
        vec![rect(-1.0, 0.8, 1.0, 6.0), rect(-1.0, -6.0, 1.0, -0.8)],
        None,
    )
    .unwrap();
    let r = request(at(-3.0, 0.0), at(3.0, 0.0), scene);
    assert_eq!(refusal(&r), (Refusal::Disconnected, None));
}

#[test]
fn a_wall_without_a_gap_is_refused_and_with_one_is_passed() {
    let ws = Some(Workspace::Box {
        min: [-6.0, -4.0],
        max: [6.0, 4.0],
    });
    let wall = Scene::new(ws.clone(), vec![rect(-0.2, -5.0, 0.2, 5.0)], None).unwrap();
    let r = request(at(-3.0, 1.0), at(3.0, -1.0), wall);
    assert_eq!(refusal(&r), (Refusal::Disconnected, None));
    // A gap of 2.5 (free width 0.5 for the centre).
    let gap = Scene::new(
        ws,
        vec![rect(-0.2, 1.25, 0.2, 5.0), rect(-0.2, -5.0, 0.2, -1.25)],
        None,
    )
    .unwrap();
    let r = request(at(-3.0, 1.0), at(3.0, -1.0), gap);
    assert_good(&r, &plan(&r).unwrap());
}

#[test]
fn a_goal_inside_a_post_is_refused_naming_the_post() {
    let scene = Scene::new(
        None,
        vec![
            Obstacle::Disc {
                center: [5.0, 5.0],
                radius: 0.5,
            },
            Obstacle::Disc {
                center: [2.0, 0.0],
                radius: 0.5,
            },
        ],
        None,
    )
    .unwrap();
    // Inside the post itself, and inside only its margin.
    for x in [2.1, 3.4] {
        let r = request(at(-2.0, 0.0), at(x, 0.0), scene.clone());
        assert_eq!(refusal(&r), (Refusal::GoalInObstacle, Some(1)));
    }
    let r = request(at(2.0, 1.0), at(-2.0, 0.0), scene.clone());
    assert_eq!(refusal(&r), (Refusal::StartInObstacle, Some(1)));
    // Touching at exactly the margin is allowed.
    let r = request(at(-2.0, 0.0), at(3.5, 0.0), scene);
    assert_good(&r, &plan(&r).unwrap());
}

#[test]
fn start_and_goal_outside_the_workspace_are_refused() {
    let ws = Scene::new(
        Some(Workspace::Disc {
            center: [0.0, 0.0],
            radius: 3.0,
        }),
        vec![],
        None,
    )
    .unwrap();
    let r = request(at(3.5, 0.0), at(0.0, 0.0), ws.clone());
    assert_eq!(refusal(&r), (Refusal::StartOutsideWorkspace, None));
    let r = request(at(0.0, 0.0), at(0.0, -3.01), ws.clone());
    assert_eq!(refusal(&r), (Refusal::GoalOutsideWorkspace, None));
    // The boundary is included.
    let r = request(at(0.0, 0.0), at(3.0, 0.0), ws);
    assert_good(&r, &plan(&r).unwrap());
}

#[test]
fn a_crack_narrower_than_the_guaranteed_passage_is_refused_as_too_narrow() {
    let gap = 2.0 + 1e-9;
    let scene = Scene::new(
        Some(Workspace::Box {
            min: [-5.0, -4.0],
            max: [5.0, 4.0],
        }),
        vec![
            rect(-1.0, gap / 2.0, 1.0, 6.0),
            rect(-1.0, -6.0, 1.0, -gap / 2.0),
        ],
        None,
    )
    .unwrap();
    let r = request(at(-3.0, 0.5), at(3.0, -0.5), scene);
    assert_eq!(refusal(&r), (Refusal::TooNarrow, None));
}

#[test]
fn a_ball_confined_to_a_small_box_reaches_every_orientation() {
    // The contact point stays in a 2.4 × 2.4-radii box (no margin applies
    // to the workspace).
    let scene = Scene::new(
        Some(Workspace::Box {
            min: [-1.2, -1.2],
            max: [1.2, 1.2],
        }),
        vec![],
        None,
    )
    .unwrap();
    // A seeded grid of uniform variates (golden-ratio sequences).
    let u = |k: usize, a: f64| (k as f64 * a + 0.1).fract();
    let mut goals: Vec<UnitQuaternion<f64>> = (0..24)
        .map(|k| random_orientation(u(k, 0.618_034), u(k, 0.414_214), u(k, 0.732_051)))
        .collect();
    for axis in [Vector3::x(), Vector3::y(), Vector3::z()] {
        goals.push(UnitQuaternion::from_scaled_axis(
            axis * std::f64::consts::PI,
        ));
    }
    for (k, q) in goals.iter().enumerate() {
        // From the centre and from a corner.
        let start = if k % 2 == 0 {
            at(0.0, 0.0)
        } else {
            at(1.1, -1.1)
        };
        let goal = Configuration {
            orientation: *q,
            ..start
        };
        let r = request(start, goal, scene.clone());
        let p = plan(&r).unwrap_or_else(|e| panic!("goal {k}: {e}"));
        assert_good(&r, &p);
    }
}

#[test]
fn seeded_post_fields_and_other_feasible_families_are_solved_and_keep_the_scene() {
    let cases = bench_scenes(220, 7);
    let mut solved = 0;
    for c in cases.iter().filter(|c| c.expected.is_none()) {
        let p = plan(&c.request).unwrap_or_else(|e| panic!("{:?}: {e}", c.family));
        assert_good(&c.request, &p);
        solved += 1;
    }
    assert!(solved > 100);
    assert!(cases.iter().any(|c| c.family == SceneFamily::Posts));
    // Every infeasible case gets its reason.
    for c in cases.iter().filter(|c| c.expected.is_some()) {
        let (reason, obstacle) = refusal(&c.request);
        assert_eq!(Some(reason), c.expected, "{:?}", c.family);
        if c.obstacle.is_some() {
            assert_eq!(obstacle, c.obstacle);
        }
    }
}

#[test]
fn the_closed_form_check_agrees_with_dense_sampling() {
    let cases = bench_scenes(66, 3);
    let mut compared = 0;
    for c in cases.iter().filter(|c| c.expected.is_none()) {
        // The plain plan (ignoring the scene) breaks constraints in many
        // cases: both signs of clearance are compared.
        let mut plain = c.request.clone();
        plain.scene = None;
        for p in [plan(&c.request), plan(&plain)].into_iter().flatten() {
            let scene = c.request.scene.as_ref().unwrap();
            let free = FreeSpace::new(scene, 1.0);
            let exact = check_path(&free, p.maneuver.start.position, &strokes(&p.maneuver));
            let sampled = p
                .maneuver
                .sample_path(400)
                .iter()
                .map(|s| free.point(&s.configuration.position).value)
                .fold(f64::INFINITY, f64::min);
            // A broken constraint is seen by both; outside the workspace
            // the two measure the breach differently, so the values are
            // compared where the path keeps the scene.
            assert_eq!(
                exact.clearance < -1e-12,
                sampled < -1e-12,
                "{exact:?} {sampled}"
            );
            if exact.clearance < 0.0 {
                compared += 1;
                continue;
            }
            // The exact minimum is never above a sample, and dense samples
            // come close to it (segments are at most a few radii long).
            assert!(exact.clearance <= sampled + 1e-12, "{exact:?} {sampled}");
            let longest = p
                .maneuver
                .segments
                .iter()
                .map(|s| s.velocity.norm() * s.duration)
                .fold(0.0, f64::max);
            assert!(
                sampled - exact.clearance <= 2.0 * longest / 400.0 + 1e-12,
                "{:?}: exact {} sampled {sampled}",
                c.family,
                exact.clearance
            );
            compared += 1;
        }
    }
    assert!(compared > 40);
}

#[test]
fn shortest_is_honoured_in_a_scene() {
    let scene = Scene::new(
        None,
        vec![Obstacle::Disc {
            center: [0.0, 0.0],
            radius: 0.8,
        }],
        None,
    )
    .unwrap();
    let q = UnitQuaternion::from_scaled_axis(Vector3::x() * 1.5);
    // The post lies across the way: the scene plan answers.
    let mut r = request(
        at(-3.0, 0.0),
        Configuration {
            orientation: q,
            ..at(3.0, 0.0)
        },
        scene.clone(),
    );
    r.options.planner = PlannerKind::Shortest;
    let p = plan(&r).unwrap();
    assert_good(&r, &p);
    // Far from the post: the shortest plan itself.
    let mut r = request(
        at(-3.0, 5.0),
        Configuration {
            orientation: q,
            ..at(3.0, 5.0)
        },
        scene,
    );
    r.options.planner = PlannerKind::Shortest;
    let p = plan(&r).unwrap();
    assert_eq!(p.planner, PlannerKind::Shortest);
    assert_good(&r, &p);
}

#[test]
fn planners_that_ignore_the_scene_and_fixed_segments_are_errors_naming_the_field() {
    let scene = Scene::new(None, vec![rect(-0.5, -0.5, 0.5, 0.5)], None).unwrap();
    for planner in [PlannerKind::Straight, PlannerKind::LiCanny] {
        let mut r = request(at(-3.0, 0.0), at(3.0, 0.0), scene.clone());
        r.options.planner = planner;
        match plan(&r) {
            Err(PlanError::BadOption { option, .. }) => assert_eq!(option, "planner"),
            other => panic!("{:?}", other.map(|p| p.planner)),
        }
    }
    let mut r = request(at(-3.0, 0.0), at(3.0, 0.0), scene);
    r.options.segments = Some(7);
    match plan(&r) {
        Err(PlanError::BadOption { option, .. }) => assert_eq!(option, "segments"),
        other => panic!("{:?}", other.map(|p| p.planner)),
    }
}

#[test]
fn the_json_boundary_echoes_the_scene_checks_it_and_gives_reasons() {
    let text = r#"{"start":{"position":[-3,0],"orientation":[1,0,0,0]},"goal":{"position":[3,0],"orientation":[0.7071067811865476,0.7071067811865476,0,0]},"workspace":{"kind":"box","min":[-5,-4],"max":[5,4]},"obstacles":[{"kind":"disc","center":[0,0],"radius":0.8},{"kind":"polygon","points":[[1,1],[2,1],[2,3],[1,3],[1,1]]}],"id":"a"}"#;
    let (out, ok) = plan_record(text, 1, &|| 0.0);
    assert!(ok, "{out}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["workspace"]["kind"], "box");
    assert_eq!(v["obstacles"].as_array().unwrap().len(), 2);
    // The closing point is dropped; the default margin is echoed.
    assert_eq!(v["obstacles"][1]["points"].as_array().unwrap().len(), 4);
    assert_eq!(v["margin"], 1.0);
    let (line, passed) = check_record(&out, 1);
    assert!(passed, "{line}");
    let c: serde_json::Value = serde_json::from_str(&line).unwrap();
    assert!(c["clearance"].as_f64().unwrap() >= -1e-9);
    // A maneuver edited to cross the post fails the check.
    let mut crossing = v.clone();
    crossing["obstacles"] = serde_json::json!([{"kind":"disc","center":[0,0],"radius":3}]);
    crossing["start"]["position"] = serde_json::json!([-5, 0]);
    let (line, passed) = check_record(&crossing.to_string(), 1);
    assert!(!passed, "{line}");
    // Refusals carry a reason (and the obstacle).
    let goal_in = text.replace(r#""position":[3,0]"#, r#""position":[0.5,0]"#);
    let (line, ok) = plan_record(&goal_in, 1, &|| 0.0);
    assert!(!ok);
    let e: serde_json::Value = serde_json::from_str(&line).unwrap();
    assert_eq!(e["reason"], "goal_in_obstacle");
    assert_eq!(e["obstacle"], 0);
    assert_eq!(e["id"], "a");
    // Validation names the field.
    for (bad, field) in [
        (
            r#""obstacles":[{"kind":"polygon","points":[[0,0],[1,1],[1,0],[0,1]]}]"#,
            "obstacles[0].points",
        ),
        (
            r#""obstacles":[{"kind":"polygon","points":[[0,0],[1,1]]}]"#,
            "obstacles[0].points",
        ),
        (
            r#""obstacles":[{"kind":"disc","center":[0,0],"radius":0}]"#,
            "obstacles[0].radius",
        ),
        (
            r#""workspace":{"kind":"box","min":[1,0],"max":[1,4]}"#,
            "workspace",
        ),
        (r#""margin":-1"#, "margin"),
        (r#""workspace":{"kind":"square"}"#, "workspace.kind"),
    ] {
        let t = format!(
            r#"{{"start":{{"position":[-3,0],"orientation":[1,0,0,0]}},"goal":{{"position":[3,0],"orientation":[1,0,0,0]}},{bad}}}"#
        );
        let (line, ok) = plan_record(&t, 1, &|| 0.0);
        assert!(!ok);
        let e: serde_json::Value = serde_json::from_str(&line).unwrap();
        let msg = e["error"].as_str().unwrap();
        assert!(msg.starts_with(field), "{field}: {msg}");
    }
}

fn obstacle() -> impl Strategy<Value = Obstacle> {
    prop_oneof![
        (-6.0..6.0f64, -6.0..6.0f64, 0.01..3.0f64).prop_map(|(x, y, r)| Obstacle::Disc {
            center: [x, y],
            radius: r
        }),
        prop::collection::vec((-6.0..6.0f64, -6.0..6.0f64), 3..7).prop_map(|ps| {
            Obstacle::Polygon {
                points: ps.into_iter().map(|(x, y)| [x, y]).collect(),
            }
        }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn no_scene_panics_and_every_plan_keeps_it(
        obstacles in prop::collection::vec(obstacle(), 0..6),
        boxed in any::<bool>(),
        half in 1.0..8.0f64,
        margin in prop::option::of(0.01..2.0f64),
        sx in -7.0..7.0f64, sy in -7.0..7.0f64,
        gx in -7.0..7.0f64, gy in -7.0..7.0f64,
        u in (0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64),
    ) {
        let ws = boxed.then_some(Workspace::Box { min: [-half, -half], max: [half, half] });
        // Invalid polygons (self-intersecting, flat) are errors, not panics.
        let Ok(scene) = Scene::new(ws, obstacles, margin) else { return Ok(()); };
        let goal = Configuration {
            position: Vector2::new(gx, gy),
            orientation: random_orientation(u.0, u.1, u.2),
        };
        let r = request(at(sx, sy), goal, scene);
        if let Ok(p) = plan(&r) {
            assert_good(&r, &p);
        }
    }
}
