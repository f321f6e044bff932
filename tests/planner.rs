//! The planner on seeded random goals and on each hard category of issue 2.
//! Runs natively and, under wasm-bindgen-test, in Node.

mod common;

use common::{config, from_identity, plan_and_verify};
use nalgebra::{UnitQuaternion, Vector2, Vector3};
use plateball::{bench_goals, plan, Configuration, PlanError, PlanRequest};
use std::f64::consts::{FRAC_PI_2, PI};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

#[test]
fn seeded_random_goals_all_succeed() {
    for goal in bench_goals(60, 7) {
        plan_and_verify(&from_identity(goal, 1.0));
    }
}

#[test]
fn near_identity_goals() {
    for (i, axis) in [
        Vector3::x(),
        Vector3::y(),
        Vector3::z(),
        Vector3::new(1.0, -2.0, 0.5),
    ]
    .into_iter()
    .enumerate()
    {
        let goal = config(3e-7 * i as f64, -4e-7, axis, 8e-7);
        plan_and_verify(&from_identity(goal, 1.0));
    }
}

#[test]
fn pure_rotation_about_the_vertical_in_place() {
    for angle in [1e-3, 0.3, FRAC_PI_2, 2.5, PI, -1.0] {
        plan_and_verify(&from_identity(config(0.0, 0.0, Vector3::z(), angle), 1.0));
    }
}

#[test]
fn contact_point_at_each_axis_chart_pole() {
    // Goals whose contact direction −Rᵀe_z is body ±e_x, ±e_y, ±e_z.
    let turns = [
        (Vector3::y(), FRAC_PI_2),
        (Vector3::y(), -FRAC_PI_2),
        (Vector3::x(), FRAC_PI_2),
        (Vector3::x(), -FRAC_PI_2),
        (Vector3::x(), PI),
        (Vector3::z(), 0.7),
    ];
    for (axis, angle) in turns {
        plan_and_verify(&from_identity(config(1.3, -0.4, axis, angle), 1.0));
    }
}

#[test]
fn two_hundred_radii_away() {
    for (x, y) in [(200.0, 0.0), (-141.0, 141.9), (0.0, -200.0)] {
        let p = plan_and_verify(&from_identity(
            config(x, y, Vector3::new(0.3, 0.4, 1.0), 2.0),
            1.0,
        ));
        assert!(p.transfer);
        assert!(
            p.maneuver.path_length() <= 200.0 + 30.0,
            "path {}",
            p.maneuver.path_length()
        );
    }
}

#[test]
fn half_turns() {
    for axis in [
        Vector3::x(),
        Vector3::y(),
        Vector3::z(),
        Vector3::new(1.0, 1.0, 0.0),
        Vector3::new(1.0, -1.0, 1.0),
    ] {
        plan_and_verify(&from_identity(config(0.5, 0.5, axis, PI), 1.0));
        plan_and_verify(&from_identity(config(0.0, 0.0, axis, PI), 1.0));
    }
}

#[test]
fn small_and_large_radii() {
    for r in [0.05, 3.7] {
        for goal in bench_goals(10, 3) {
            let goal = Configuration {
                position: goal.position * r,
                ..goal
            };
            plan_and_verify(&from_identity(goal, r));
        }
    }
}

#[test]
fn start_not_at_the_identity() {
    let start = config(10.0, -3.0, Vector3::new(0.2, -0.9, 0.4), 2.2);
    for goal in bench_goals(10, 11) {
        let goal = Configuration {
            position: goal.position + start.position,
            ..goal
        };
        plan_and_verify(&PlanRequest::new(start, goal, 1.0));
    }
}

#[test]
fn every_segment_count_can_be_forced() {
    let goal = config(1.0, 2.0, Vector3::new(1.0, 0.0, 1.0), 1.0);
    for n in [5, 7, 9] {
        let mut request = from_identity(goal, 1.0);
        request.options.segments = Some(n);
        let p = plan_and_verify(&request);
        assert_eq!(p.alternating_segments, n);
    }
}

#[test]
fn goal_equal_to_start_gives_no_segments() {
    let start = config(1.0, 1.0, Vector3::x(), 0.3);
    let p = plan(&PlanRequest::new(start, start, 1.0)).unwrap();
    assert!(p.maneuver.segments.is_empty());
}

#[test]
fn results_are_deterministic() {
    let goal = bench_goals(1, 99)[0];
    let a = plan(&from_identity(goal, 1.0)).unwrap();
    let b = plan(&from_identity(goal, 1.0)).unwrap();
    assert_eq!(a.maneuver, b.maneuver);
}

#[test]
fn invalid_requests_are_errors_not_panics() {
    let goal = Configuration {
        position: Vector2::new(f64::NAN, 0.0),
        orientation: UnitQuaternion::identity(),
    };
    assert!(matches!(
        plan(&from_identity(goal, 1.0)),
        Err(PlanError::Input(_))
    ));
    assert!(plan(&from_identity(Configuration::identity(), 0.0)).is_err());
    let mut r = from_identity(config(1.0, 0.0, Vector3::z(), 1.0), 1.0);
    r.options.segments = Some(6);
    assert!(matches!(
        plan(&r),
        Err(PlanError::BadOption {
            option: "segments",
            ..
        })
    ));
    let far = config(1e7, 0.0, Vector3::z(), 1.0);
    assert!(plan(&from_identity(far, 1.0)).is_err());
}
