//! The shortest planner for bodies of revolution: seeded goals reached on
//! spheroids and an egg (world-frame execution and rigid-body RK4), G1
//! corners, unit speed, never longer than the `auto` plan, determinism,
//! `segments` refused, the sphere's fast path, far goals (a straight lead),
//! and the flagged `auto` plan where the family is not planned (a user
//! profile).
// Reference values from the platform's own libm (std's f64 methods): a
// second implementation beside the library's pure-Rust one.
#![allow(clippy::disallowed_methods)]

mod common;

use common::{egg, oblate, prolate};
use nalgebra::{UnitQuaternion, Vector2, Vector3};
use plateball::{
    body_bench_pairs, integrate_body_rk4, plan, plan_shortest, plate_stops, shared_surface,
    Configuration, ManeuverDoc, Plan, PlanError, PlanRequest, PlannerKind, Segment, Shape,
    SHORTEST_PIECES,
};
use std::f64::consts::{PI, TAU};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

fn request(shape: &Shape, start: Configuration, goal: Configuration) -> PlanRequest {
    let mut r = PlanRequest::for_shape(start, goal, shape.clone());
    r.options.planner = PlannerKind::Shortest;
    r
}

fn auto_length(request: &PlanRequest) -> f64 {
    let mut auto = request.clone();
    auto.options.planner = PlannerKind::Auto;
    plan(&auto).unwrap().maneuver.path_length()
}

fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(TAU) - PI
}

/// The heading of a segment's contact velocity at its start and its end.
fn headings(s: &Segment) -> (f64, f64) {
    let start = s.velocity.y.atan2(s.velocity.x);
    (start, start + s.turn_rate * s.duration)
}

/// Plans with `shortest` and checks what a body's shortest plan promises:
/// the end by world-frame execution (≤ 1e-9) and by RK4 of rigid-body
/// rolling (≤ 1e-8), and no more length than the `auto` plan. A G1 plan
/// (family `g1-arcs`) must have no corner above 1e-6 rad, unit speed, no
/// plate stop and say `smooth`; a flagged `auto` plan must be the `auto`
/// plan.
fn plan_and_check(shape: &Shape, start: Configuration, goal: Configuration) -> Plan {
    let req = request(shape, start, goal);
    let p = plan(&req).unwrap_or_else(|e| panic!("{shape:?}: {e}"));
    let size = p.maneuver.radius();
    let end = p.maneuver.end();
    assert!(end.position_distance(&goal) / size <= 1e-9);
    assert!(end.rotation_distance(&goal) <= 1e-9);
    let surface = shared_surface(shape).unwrap();
    // A spline profile's curvature has kinks at the knots, where RK4 drops
    // order: a finer step (as in tests/bodies.rs).
    let step = match shape {
        Shape::Profile { .. } => 2.5e-4,
        _ => 2e-3,
    };
    let rk = integrate_body_rk4(&surface, &start, &p.maneuver.segments, step);
    let (pos, rot) = (
        rk.position_distance(&goal) / size,
        rk.rotation_distance(&goal),
    );
    assert!(
        pos <= 1e-8 && rot <= 1e-8,
        "{shape:?}: rk4 {pos:e}, {rot:e}"
    );
    let reference = auto_length(&req);
    let o = p.optimality.expect("optimality evidence");
    assert!((o.reference_length - reference).abs() <= 1e-12 * reference);
    assert!(
        p.maneuver.path_length() <= reference * (1.0 + 1e-12),
        "{shape:?}: shortest {} > auto {reference}",
        p.maneuver.path_length()
    );
    let doc = ManeuverDoc::from_plan(&p, None);
    if o.family == "g1-arcs" {
        assert_eq!(p.planner, PlannerKind::Shortest);
        assert_eq!(o.pieces, SHORTEST_PIECES);
        assert!(o.kkt_residual <= 1e-6, "kkt {:e}", o.kkt_residual);
        assert_eq!(plate_stops(&p.maneuver), 0);
        assert_eq!(doc.smooth, Some(true));
        for pair in p.maneuver.segments.windows(2) {
            let corner = wrap(headings(&pair[1]).0 - headings(&pair[0]).1);
            assert!(corner.abs() <= 1e-6, "{shape:?}: corner of {corner:e} rad");
        }
        for s in &p.maneuver.segments {
            let speed = s.velocity.norm() / size;
            assert!((speed - 1.0).abs() <= 1e-12, "speed {speed}");
        }
    } else {
        assert_eq!(o.family, "auto");
        assert_eq!(o.pieces, 0);
        assert!(o.kkt_residual.is_nan());
        assert_eq!(p.maneuver.path_length(), reference);
    }
    p
}

/// Seeded goals per shape (each checked by RK4).
const GOALS_PER_SHAPE: usize = 6;

#[test]
fn seeded_goals_are_reached_by_shorter_g1_plans() {
    for shape in [prolate(), oblate(), egg()] {
        let (mut g1, mut ratio) = (0, 0.0);
        for (start, goal) in body_bench_pairs(GOALS_PER_SHAPE, 21, 1.0) {
            let p = plan_and_check(&shape, start, goal);
            let o = p.optimality.unwrap();
            if o.family == "g1-arcs" {
                g1 += 1;
                ratio += p.maneuver.path_length() / o.reference_length;
            }
        }
        // Not a stub that hands back the `auto` plan: on these goals the
        // family is found, and shorter on average.
        assert!(g1 >= GOALS_PER_SHAPE - 1, "{shape:?}: {g1} G1 plans");
        assert!(ratio / (g1 as f64) < 0.95, "{shape:?}: mean ratio {ratio}");
    }
}

#[test]
fn scaled_bodies_and_a_start_off_the_identity() {
    let shape = Shape::Spheroid {
        equatorial: 2.0,
        polar: 3.0,
    };
    let start = Configuration {
        position: Vector2::new(-1.0, 2.0),
        orientation: UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -1.1, 0.4)),
    };
    let goal = Configuration {
        position: Vector2::new(4.0, -3.0),
        orientation: UnitQuaternion::from_scaled_axis(Vector3::new(-0.8, 0.2, 1.5)),
    };
    let p = plan_and_check(&shape, start, goal);
    assert_eq!(p.optimality.unwrap().family, "g1-arcs");
}

#[test]
fn plans_are_deterministic() {
    let (start, goal) = body_bench_pairs(1, 5, 1.0).remove(0);
    for shape in [prolate(), egg()] {
        let a = plan(&request(&shape, start, goal)).unwrap();
        let b = plan(&request(&shape, start, goal)).unwrap();
        assert_eq!(a.maneuver.segments, b.maneuver.segments);
        assert_eq!(a.optimality, b.optimality);
    }
}

#[test]
fn segments_is_an_error_naming_segments() {
    let (start, goal) = body_bench_pairs(1, 5, 1.0).remove(0);
    let mut req = request(&prolate(), start, goal);
    req.options.segments = Some(7);
    match plan(&req) {
        Err(PlanError::BadOption { option, .. }) => assert_eq!(option, "segments"),
        other => panic!("expected an error naming segments, got {other:?}"),
    }
}

#[test]
fn a_sphere_shape_takes_the_balls_fast_path() {
    let shape = Shape::Sphere { radius: 2.0 };
    let goal = Configuration {
        position: Vector2::new(3.0, 1.0),
        orientation: UnitQuaternion::from_scaled_axis(Vector3::new(0.5, 0.9, -0.2)),
    };
    let p = plan_and_check(&shape, Configuration::identity(), goal);
    assert_eq!(p.optimality.unwrap().family, "g1-arcs");
    // The ball's plan at the same radius.
    let mut ball = PlanRequest::new(Configuration::identity(), goal, 2.0);
    ball.options.planner = PlannerKind::Shortest;
    let q = plan_shortest(&ball, SHORTEST_PIECES).unwrap();
    assert!((p.maneuver.path_length() - q.maneuver.path_length()).abs() < 1e-9);
}

#[test]
fn a_profile_gets_the_auto_plan_flagged() {
    let shape = Shape::Profile {
        radii: vec![1.0, 1.02, 1.06, 1.1, 1.12, 1.1, 1.06, 1.02, 1.0],
    };
    let (start, goal) = body_bench_pairs(1, 3, 1.0).remove(0);
    let p = plan_and_check(&shape, start, goal);
    assert_eq!(p.optimality.unwrap().family, "auto");
}

/// Far goals (beyond `SHORTEST_BODY_REACH` sizes) get a G1 plan with a
/// straight lead: before, they got the `auto` plan flagged.
#[test]
fn a_far_goal_gets_a_g1_plan_with_a_straight_lead() {
    let goals = [
        (
            prolate(),
            Vector2::new(30.0, 0.0),
            Vector3::new(0.0, 0.7, 0.0),
        ),
        (
            oblate(),
            Vector2::new(-25.0, 31.0),
            Vector3::new(0.4, -0.2, 1.1),
        ),
        (
            egg(),
            Vector2::new(12.0, -55.0),
            Vector3::new(-0.9, 0.3, 0.5),
        ),
    ];
    for (shape, position, axis) in goals {
        let size = shared_surface(&shape).unwrap().size;
        let goal = Configuration {
            position: position * size,
            orientation: UnitQuaternion::from_scaled_axis(axis),
        };
        let p = plan_and_check(&shape, Configuration::identity(), goal);
        let o = p.optimality.unwrap();
        assert_eq!(o.family, "g1-arcs", "{shape:?}");
        assert!(o.reduced_hessian_min_eigenvalue > 0.0, "{shape:?}");
        // The lead is one straight segment, the first.
        assert_eq!(p.maneuver.segments[0].turn_rate, 0.0);
        assert!(p.maneuver.segments[0].length() / size > 10.0);
    }
}

#[test]
fn staying_in_place_is_no_path() {
    let start = Configuration {
        position: Vector2::new(1.0, 1.0),
        orientation: UnitQuaternion::from_scaled_axis(Vector3::new(0.2, 0.1, 0.0)),
    };
    let p = plan(&request(&egg(), start, start)).unwrap();
    assert_eq!(p.maneuver.path_length(), 0.0);
}
