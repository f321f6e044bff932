//! Executing plans on the disturbed plant (docs/MATH.md §12): with no
//! disturbance every controller ends at the goal and the printed commands
//! replay to the printed end; open loop errs as a straight roll predicts;
//! trials are deterministic and independent of the thread count.

use nalgebra::{UnitQuaternion, Vector2, Vector3};
use plateball::{
    bench_goals, resimulate, run_trial, run_trials, Configuration, ControllerKind, Disturbance,
    DisturbanceSpec, Draw, Json, PlanRequest, Plant, SimRequest, SimRequestDoc, Trial, TrialDoc,
};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

fn request(goal: Configuration, radius: f64, kind: ControllerKind) -> SimRequest {
    let mut r = SimRequest::new(PlanRequest::new(Configuration::identity(), goal, radius));
    r.controller.kind = kind;
    r
}

fn goals() -> Vec<Configuration> {
    let mut g = bench_goals(3, 21);
    g.push(Configuration {
        position: Vector2::new(-0.4, 0.3),
        orientation: UnitQuaternion::from_scaled_axis(Vector3::new(0.2, -0.1, 0.9)),
    });
    g
}

/// Replays a trial's commands on the plant of its printed disturbance.
fn replay(t: &Trial) -> Configuration {
    let d = &t.disturbance;
    let plant = Plant {
        radius: t.radius,
        slip: d.slip,
        spin: d.spin,
        radius_error: d.radius_error,
    };
    resimulate(&plant, &t.start, &t.commands)
}

#[test]
fn with_no_disturbance_every_controller_ends_at_the_goal() {
    // Perfect sensors, with and without an orientation sensor, at rates
    // that are not the controller's.
    let sensors = [
        Disturbance::none(),
        Disturbance {
            contact_rate: 30.0,
            orientation_rate: 7.0,
            ..Disturbance::none()
        },
    ];
    for (i, goal) in goals().into_iter().enumerate() {
        let radius = [1.0, 0.6, 2.5, 1.0][i];
        for kind in ControllerKind::ALL {
            for s in &sensors {
                let mut r = request(goal, radius, kind);
                r.disturbance.contact_rate = s.contact_rate;
                r.disturbance.orientation_rate = s.orientation_rate;
                let t = run_trial(&r, 0, false).unwrap();
                let what = format!("goal {i}, {kind:?}, sensors {s:?}");
                assert!(t.position_error < 1e-9, "{what}: {}", t.position_error);
                assert!(t.rotation_error < 1e-9, "{what}: {}", t.rotation_error);
                assert_eq!(replay(&t), t.true_final, "{what}");
                assert_eq!(t.commands.last().unwrap().u, Vector2::zeros());
            }
        }
    }
}

fn disturbed(kind: ControllerKind, camera: bool) -> DisturbanceSpec {
    DisturbanceSpec {
        slip: Draw::Fixed(0.02),
        spin: Draw::Fixed(0.01),
        radius_error: Draw::Uniform(0.05, 0.15),
        contact_noise: 0.005,
        contact_rate: 100.0,
        orientation_noise: 1f64.to_radians(),
        orientation_rate: if camera && kind == ControllerKind::Replan {
            10.0
        } else {
            0.0
        },
    }
}

#[test]
fn disturbed_commands_replay_to_the_printed_end_exactly() {
    let goal = goals()[0];
    for kind in ControllerKind::ALL {
        let mut r = request(goal, 1.3, kind);
        r.disturbance = disturbed(kind, true);
        let t = run_trial(&r, 2, false).unwrap();
        assert_eq!(replay(&t), t.true_final, "{kind:?}");
        // And through the trial line: numbers print and read back exactly.
        let line = serde_json::to_string(&TrialDoc::new(&t, &r.controller, Json::Null)).unwrap();
        let v: serde_json::Value = serde_json::from_str(&line).unwrap();
        let commands: Vec<plateball::Command> = v["commands"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| plateball::Command {
                t: c[0].as_f64().unwrap(),
                u: Vector2::new(c[1].as_f64().unwrap(), c[2].as_f64().unwrap()),
            })
            .collect();
        assert_eq!(commands, t.commands);
    }
}

#[test]
fn open_loop_errs_as_a_straight_roll_predicts() {
    // A goal one straight roll away: the ball rolls L/(r(1 + e)) instead
    // of L/r and the centre moves (1 − slip)·L.
    let (r, length) = (0.8, 3.0);
    let goal = Configuration {
        position: Vector2::new(length, 0.0),
        orientation: UnitQuaternion::from_scaled_axis(Vector3::y() * (length / r)),
    };
    for (e, slip) in [(0.0, 0.0), (0.05, 0.0), (0.1, 0.0), (0.2, 0.0), (0.1, 0.03)] {
        let mut q = request(goal, r, ControllerKind::OpenLoop);
        q.disturbance.radius_error = Draw::Fixed(e);
        q.disturbance.slip = Draw::Fixed(slip);
        let t = run_trial(&q, 0, false).unwrap();
        let turned = (1.0 - slip) * length / (r * (1.0 + e));
        assert!(
            (t.rotation_error - (length / r - turned)).abs() < 1e-9,
            "e {e}"
        );
        assert!((t.position_error - slip * length / r).abs() < 1e-9, "e {e}");
    }
}

#[test]
fn closed_loops_beat_open_loop_under_disturbance() {
    let goal = goals()[1];
    let run = |kind, camera| {
        let mut r = request(goal, 1.0, kind);
        r.disturbance = disturbed(kind, camera);
        run_trial(&r, 0, false).unwrap()
    };
    let open = run(ControllerKind::OpenLoop, false);
    let tracking = run(ControllerKind::ContactTracking, false);
    let replan = run(ControllerKind::Replan, true);
    assert!(open.position_error > 0.01, "{}", open.position_error);
    assert!(tracking.position_error < 0.01 && replan.position_error < 0.01);
    assert!(open.rotation_error > 0.05, "{}", open.rotation_error);
    assert!(replan.rotation_error < 0.02, "{}", replan.rotation_error);
    assert!(replan.replans > 0);
}

#[test]
fn trials_are_deterministic_and_independent_of_the_thread_count() {
    let mut reqs = vec![];
    for (i, goal) in goals().into_iter().take(2).enumerate() {
        for kind in ControllerKind::ALL {
            let mut r = request(goal, 1.0, kind);
            r.disturbance = disturbed(kind, true);
            r.plan.options.seed = i as u64;
            reqs.push(r);
        }
    }
    let jobs: Vec<(&SimRequest, u64)> = reqs.iter().flat_map(|r| [(r, 0), (r, 1)]).collect();
    let one = run_trials(&jobs, 1);
    assert_eq!(run_trials(&jobs, 1), one);
    // wasm32 has no threads.
    #[cfg(not(target_arch = "wasm32"))]
    for threads in [2, 3] {
        assert_eq!(run_trials(&jobs, threads), one, "{threads} threads");
    }
    // Two trials of one request draw different disturbances and noise: the
    // replanning controller (jobs 4 and 5) sends different commands.
    let (a, b) = (one[4].as_ref().unwrap(), one[5].as_ref().unwrap());
    assert_ne!(a.disturbance.radius_error, b.disturbance.radius_error);
    assert!(a.commands != b.commands);
}

#[test]
fn a_request_line_runs_as_its_struct_does() {
    let line = r#"{"start":{"position":[0,0],"orientation":[1,0,0,0]},
        "goal":{"position":[1,-1],"orientation":[0,0,1,0]},"seed":3,
        "disturbance":{"slip":0.01,"radius_error":{"uniform":[0,0.1]},"contact_noise":0.002},
        "controller":{"kind":"contact-tracking","gain":3},"id":"x"}"#;
    let doc = SimRequestDoc::from_json(&line.replace('\n', " ")).unwrap();
    let s = &doc.simulation;
    assert_eq!(s.controller.gain, 3.0);
    let t = run_trial(s, 0, false).unwrap();
    assert_eq!(t.disturbance.slip, 0.01);
    assert!((0.0..=0.1).contains(&t.disturbance.radius_error));
    assert_eq!(replay(&t), t.true_final);
    assert_eq!(doc.request.id, Some(Json::String("x".into())));
}
