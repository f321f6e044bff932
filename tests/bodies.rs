//! Non-round bodies: spheroids, eggs, user profiles, the sphere
//! through the shape-agnostic planner, and the shapes that cannot be
//! planned. Every plan is checked by world-frame execution and by RK4 of
//! the rigid-body rolling equations. Runs natively and, under
//! wasm-bindgen-test, in Node.
// Reference values from the platform's own libm (std's f64 methods): a
// second implementation beside the library's pure-Rust one.
#![allow(clippy::disallowed_methods)]

mod common;

use common::{egg, oblate, prolate};
use nalgebra::{UnitQuaternion, Vector2, Vector3};
use plateball::{
    body_bench_pairs, integrate_body_rk4, plan, plan_on_surface, shared_surface, Configuration,
    ManeuverDoc, ManeuverInput, Plan, PlanError, PlanRequest, RequestDoc, Shape, ShapeError,
    Surface,
};
use std::sync::Arc;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

fn profile() -> Shape {
    Shape::Profile {
        radii: vec![1.0, 1.02, 1.06, 1.1, 1.12, 1.1, 1.06, 1.02, 1.0],
    }
}

/// RK4 step (rad of rotation) of the independent check: a spline profile's
/// curvature has kinks at the knots, where RK4 drops order, so it gets a
/// finer step.
fn rk4_step(shape: &Shape) -> f64 {
    match shape {
        Shape::Profile { .. } => 2.5e-4,
        _ => 2e-3,
    }
}

/// Plans, then checks the end by world-frame execution (≤ tolerance) and by
/// RK4 of rigid-body rolling (≤ 1e-8 body sizes and rad).
fn plan_and_check(shape: &Shape, start: Configuration, goal: Configuration) -> Plan {
    let req = PlanRequest::for_shape(start, goal, shape.clone());
    let p = plan(&req).unwrap_or_else(|e| panic!("{shape:?}: {e}"));
    let size = p.maneuver.radius();
    let end = p.maneuver.end();
    assert!(end.position_distance(&goal) / size <= 1e-9);
    assert!(end.rotation_distance(&goal) <= 1e-9);
    // RK4 costs ~10⁴ steps per body size of path: checked up to 200.
    if p.maneuver.path_length() / size <= 200.0 {
        let surface = shared_surface(shape).unwrap();
        let rk = integrate_body_rk4(&surface, &start, &p.maneuver.segments, rk4_step(shape));
        let (pos, rot) = (
            rk.position_distance(&goal) / size,
            rk.rotation_distance(&goal),
        );
        assert!(
            pos <= 1e-8 && rot <= 1e-8,
            "{shape:?}: rk4 {pos:e}, {rot:e}"
        );
    }
    p
}

/// Seeded goals per shape (each checked by RK4, the slow part).
const GOALS_PER_SHAPE: usize = 12;

fn lying(shape: &Shape, x: f64, y: f64, spin: f64) -> Configuration {
    let s = Surface::new(shape).unwrap();
    Configuration {
        position: Vector2::new(x, y),
        orientation: s.quaternion_of(&plateball::ChartPoint::new(spin, 0.2, 0.4)),
    }
}

#[test]
fn seeded_body_goals_all_succeed() {
    for shape in [prolate(), oblate(), egg(), profile()] {
        for (start, goal) in body_bench_pairs(GOALS_PER_SHAPE, 11, 1.0) {
            plan_and_check(&shape, start, goal);
        }
    }
}

#[test]
fn starts_and_goals_at_the_tips() {
    // The identity stands a spheroid on its south tip, where the chart is
    // singular: the planner escapes and approaches along meridians.
    let tip = Configuration::identity();
    let flipped = Configuration {
        position: Vector2::new(1.5, -0.5),
        orientation: UnitQuaternion::from_scaled_axis(Vector3::x() * std::f64::consts::PI),
    };
    for shape in [prolate(), oblate(), egg()] {
        plan_and_check(&shape, tip, flipped);
        plan_and_check(&shape, lying(&shape, 0.0, 0.0, 0.3), tip);
        let spun = Configuration {
            position: Vector2::new(0.3, 0.2),
            orientation: UnitQuaternion::from_scaled_axis(Vector3::z() * 1.0),
        };
        plan_and_check(&shape, tip, spun);
    }
}

/// Regression: rolling off a tip gave a half-turn rotation matrix, which
/// nalgebra's iterative `from_matrix` turned into the identity, and the
/// plans from tips spun 180° about the vertical were all refused.
#[test]
fn half_turns_off_a_tip() {
    let spun = Configuration {
        position: Vector2::new(5.9, 2.5),
        orientation: UnitQuaternion::from_scaled_axis(Vector3::z() * std::f64::consts::PI),
    };
    let goal = Configuration {
        position: Vector2::new(3.4, 4.0),
        orientation: UnitQuaternion::from_scaled_axis(
            Vector3::new(0.48, -0.88, 0.0).normalize() * std::f64::consts::PI,
        ),
    };
    let round = Shape::Spheroid {
        equatorial: 1.23,
        polar: 1.23,
    };
    for shape in [round, prolate(), egg()] {
        plan_and_check(&shape, spun, goal);
        plan_and_check(&shape, goal, spun);
    }
}

#[test]
fn far_goals_use_a_tumble_and_stay_short() {
    for shape in [prolate(), oblate()] {
        // 2e4 and 9e4: regression, arcs near the equator (τ ≈ 0) were not
        // recognised by the executor and missed the goal by 2e-9.
        for d in [12.0, 150.0, 3000.0, 2e4, 9e4] {
            let goal = lying(&shape, d, -0.4 * d, 1.3);
            let p = plan_and_check(&shape, lying(&shape, 0.0, 0.0, 0.0), goal);
            let dist = goal.position.norm();
            let path = p.maneuver.path_length();
            assert!(path <= 1.5 * dist + 40.0, "{d}: path {path} for {dist}");
        }
    }
}

#[test]
fn forced_segment_counts() {
    // A near pair (no tumble) and a far one (tumble first): the solve has
    // the count asked for, the stages come on top.
    let mut staged = false;
    let far = (
        lying(&prolate(), 0.0, 0.0, 0.3),
        lying(&prolate(), 12.0, -3.0, 1.1),
    );
    for (start, goal) in [body_bench_pairs(4, 5, 1.0)[1], far] {
        for n in [5, 7, 9] {
            let mut req = PlanRequest::for_shape(start, goal, prolate());
            req.options.segments = Some(n);
            let p = match plan(&req) {
                Ok(p) => p,
                // Five segments leave no freedom: a named refusal is allowed.
                Err(e) if n == 5 => {
                    assert!(
                        e.to_string().starts_with("segments: no 5-segment maneuver"),
                        "{e}"
                    );
                    continue;
                }
                Err(e) => panic!("{n}: {e}"),
            };
            assert_eq!(p.solved.len(), n, "the solve has the count asked for");
            assert!(p.solved.end <= p.maneuver.segments.len());
            staged |= p.solved.len() < p.maneuver.segments.len();
            assert!(p.maneuver.end().position_distance(&goal) <= 1e-9);
        }
    }
    assert!(staged, "a far goal adds a tumble to the solve");
}

#[test]
fn sphere_through_the_general_planner_agrees_with_its_fast_path() {
    // The sphere is one surface of revolution: the shape-agnostic planner
    // reaches the same goals as the sphere's canonical-table path.
    let r = 0.8;
    let surface = Arc::new(Surface::sphere(r).unwrap());
    for (start, goal) in body_bench_pairs(12, 3, r) {
        let req = PlanRequest::new(start, goal, r);
        let fast = plan(&req).unwrap();
        let general = plan_on_surface(&req, surface.clone()).unwrap();
        let (a, b) = (fast.maneuver.end(), general.maneuver.end());
        for end in [a, b] {
            assert!(end.position_distance(&goal) / r <= 1e-9);
            assert!(end.rotation_distance(&goal) <= 1e-9);
        }
        // The two planners end in the same state, and neither plan is more
        // than a few times the other's length (both are alternating plans
        // of a few radii per unit of rotation).
        assert!(a.position_distance(&b) / r <= 2e-9 && a.rotation_distance(&b) <= 2e-9);
        let (lf, lg) = (
            fast.maneuver.path_length() / r,
            general.maneuver.path_length() / r,
        );
        assert!(lf > 0.0 && lg > 0.0);
        assert!(
            lg / lf < 6.0 && lf / lg < 6.0,
            "lengths {lf} (fast) and {lg} (general)"
        );
        // The general plan, executed as plain ball segments, ends there too.
        let ball = plateball::Maneuver {
            roller: plateball::Roller::Ball(r),
            ..general.maneuver.clone()
        };
        let end = ball.end();
        assert!(end.position_distance(&goal) / r <= 1e-9);
        assert!(end.rotation_distance(&goal) <= 1e-9);
    }
}

#[test]
fn developable_and_nonconvex_shapes_are_refused_with_a_reason() {
    let (start, goal) = body_bench_pairs(1, 2, 1.0)[0];
    for (shape, needle) in [
        (
            Shape::Cylinder {
                radius: 1.0,
                height: 2.0,
            },
            "cylinder cannot be steered",
        ),
        (
            Shape::Cone {
                radius: 1.0,
                height: 2.0,
            },
            "cone cannot be steered",
        ),
        (
            Shape::Profile {
                radii: vec![1.0, 1.0, 0.6, 1.0, 1.0],
            },
            "not strictly convex",
        ),
    ] {
        let e = plan(&PlanRequest::for_shape(start, goal, shape)).unwrap_err();
        assert!(matches!(e, PlanError::Shape(_)), "{e}");
        assert!(e.to_string().contains(needle), "{e}");
    }
    let e = Surface::new(&Shape::Egg {
        equatorial: 1.0,
        polar: 1.0,
        taper: 0.9,
    })
    .unwrap_err();
    assert!(matches!(e, ShapeError::Taper { .. }));
}

#[test]
fn json_requests_and_maneuvers_carry_the_shape() {
    let text = r#"{"shape":{"kind":"spheroid","equatorial":1,"polar":2},
        "start":{"position":[0,0],"orientation":[1,0,0,0]},
        "goal":{"position":[2,1],"orientation":[0,1,0,0]}}"#;
    let req = RequestDoc::from_json(text).unwrap().to_request().unwrap();
    let p = plan(&req).unwrap();
    let doc = ManeuverDoc::from_plan(&p, None);
    assert_eq!(doc.shape, Some(prolate()));
    let json = serde_json::to_string(&doc).unwrap();
    let back = ManeuverInput::from_json(&json)
        .unwrap()
        .to_maneuver()
        .unwrap();
    let end = back.end();
    assert!(end.position_distance(&req.goal) <= 1e-9);
    assert!(end.rotation_distance(&req.goal) <= 1e-9);
    // A radius that disagrees with a sphere shape, or any radius with a
    // non-round body, is an error that names the field.
    for bad in [
        text.replace(
            r#""kind":"spheroid","equatorial":1,"polar":2}"#,
            r#""kind":"sphere","radius":2},"radius":1"#,
        ),
        text.replace("\"start\"", "\"radius\":1,\"start\""),
    ] {
        let e = RequestDoc::from_json(&bad)
            .unwrap()
            .to_request()
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("radius"), "{e}");
    }
    let unknown = text.replace("\"polar\":2", "\"polar\":2,\"axis\":1");
    let e = RequestDoc::from_json(&unknown).unwrap_err().to_string();
    assert_eq!(
        e,
        "shape: a spheroid has no field `axis` (its fields: equatorial, polar)"
    );
}

#[test]
fn length_timing_gives_unit_contact_speed() {
    let (start, goal) = body_bench_pairs(3, 9, 1.0)[2];
    let mut req = PlanRequest::for_shape(start, goal, egg());
    req.options.timing = Some(plateball::Timing::Length);
    let p = plan(&req).unwrap();
    for s in &p.maneuver.segments {
        // One body size per time unit.
        let speed = s.velocity.norm() / p.maneuver.radius();
        assert!((speed - 1.0).abs() < 1e-9 || s.duration <= 1e-12, "{speed}");
    }
}

#[test]
fn upper_plate_follows_an_egg() {
    // An egg is not centrally symmetric: the upper plate rises and falls.
    let (start, goal) = body_bench_pairs(2, 4, 1.0)[0];
    let p = plan(&PlanRequest::for_shape(start, goal, egg())).unwrap();
    let heights: Vec<f64> = p
        .maneuver
        .sample_path(8)
        .iter()
        .map(|s| s.plate_height)
        .collect();
    let (lo, hi) = heights
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &h| (a.min(h), b.max(h)));
    assert!(lo >= 2.0 * 0.9 && hi <= 2.0 * 1.6, "{lo} {hi}");
    assert!(hi - lo > 1e-3);
    // The trace's piecewise plate motion and state_at's agree at the end.
    let traced = p.maneuver.sample_path(8).last().unwrap().plate;
    let direct = p.maneuver.state_at(p.maneuver.duration()).plate;
    assert!((traced - direct).norm() < 1e-6, "{traced} vs {direct}");
    assert!(p.maneuver.plate_travel() > 0.0);
}

/// Regression: starts 1e-11 … 2e-9 rad off the +z tip were exhausted. The
/// executor re-chose the chart heading whenever ρ ≤ 1e-9·size, which off
/// the exact tip is another pose (a half turn moves the contact by 2ρ), so
/// the planner's own escape line missed. Both tips, exact and near (a few
/// distances per decade of [1e-16, 1e-6]), several azimuths and spins, at
/// the default and at the smallest tolerance; see `examples/tip_sweep.rs`
/// for the dense sweep.
#[test]
fn starts_and_goals_just_off_the_tips() {
    let near_tip = |tip: f64, d: f64, az: f64, spin: f64| {
        let down = if tip > 0.0 {
            UnitQuaternion::from_scaled_axis(Vector3::x() * std::f64::consts::PI)
        } else {
            UnitQuaternion::identity()
        };
        let axis = Vector3::new(-az.sin(), az.cos(), 0.0);
        UnitQuaternion::from_scaled_axis(Vector3::z() * spin)
            * down
            * UnitQuaternion::from_scaled_axis(axis * d)
    };
    let mut ds = vec![0.0];
    ds.extend((0..=20).map(|i| 10f64.powf(-16.0 + 0.5 * i as f64)));
    for shape in [prolate(), oblate(), egg(), profile()] {
        for tip in [1.0, -1.0] {
            for (k, &d) in ds.iter().enumerate() {
                let (az, spin) = (1.571 + 0.9 * k as f64, 2.3 * k as f64);
                let at_tip = Configuration {
                    position: Vector2::zeros(),
                    orientation: near_tip(tip, d, az, spin),
                };
                let far = Configuration {
                    position: Vector2::new(3.0 + 0.3 * k as f64, -1.0),
                    orientation: UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.8, 0.5)),
                };
                for tolerance in [1e-9, 1e-13] {
                    for (start, goal) in [(at_tip, far), (far, at_tip)] {
                        let mut req = PlanRequest::for_shape(start, goal, shape.clone());
                        req.options.tolerance = tolerance;
                        let p = plan(&req).unwrap_or_else(|e| {
                            panic!("{shape:?} tip {tip} d {d:e} tol {tolerance:e}: {e}")
                        });
                        assert!(p.position_error <= tolerance && p.rotation_error <= tolerance);
                    }
                }
            }
        }
        // RK4 on the case first reported (start 2e-9 rad off the +z tip).
        let start = Configuration {
            position: Vector2::zeros(),
            orientation: near_tip(1.0, 2e-9, std::f64::consts::FRAC_PI_2, 0.0),
        };
        let goal = Configuration {
            position: Vector2::new(3.0, 0.0),
            orientation: UnitQuaternion::identity(),
        };
        plan_and_check(&shape, start, goal);
    }
}
