//! The shortest planner: its exact oracles (a straight roll, a loop around
//! a circle), its optimality evidence on seeded goals, every hard category
//! of goal, and that it is never longer than the alternating plan.
//! Runs natively and, under wasm-bindgen-test, in Node.
// Reference values from the platform's own libm (std's f64 methods): a
// second implementation beside the library's pure-Rust one.
#![allow(clippy::disallowed_methods)]

mod common;

use common::{config, from_identity, plan_and_verify};
use nalgebra::{Vector2, Vector3};
use plateball::{
    bench_goals, plan, plan_shortest, Configuration, Maneuver, Plan, PlanError, PlanRequest,
    PlannerKind, Segment, Timing, SHORTEST_PIECES,
};
use std::f64::consts::{FRAC_PI_2, PI, TAU};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

fn shortest(mut request: PlanRequest) -> PlanRequest {
    request.options.planner = PlannerKind::Shortest;
    request
}

/// The heading of a segment's velocity at its start and at its end.
fn headings(s: &Segment) -> (f64, f64) {
    let start = s.velocity.y.atan2(s.velocity.x);
    (start, start + s.turn_rate * s.duration)
}

fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(TAU) - PI
}

/// Plans with the shortest planner and checks everything a shortest plan
/// promises: the end (world-frame flows and RK4), no corner, unit speed,
/// the optimality evidence, and no more length than the `auto` plan.
fn plan_shortest_and_verify(request: PlanRequest) -> Plan {
    verify(request, Some(1e-6))
}

/// As [`plan_shortest_and_verify`], the optimality evidence bounded by
/// `kkt_bound` and required to show a strict minimum, or (`None`) only
/// present. Spins in place have a symmetry (the path may start at any
/// heading: an eigenvalue 0), and goals within ~1e-5 of the start are
/// nearly central in the nilpotent approximation, their minima in valleys
/// nearly flat along a cyclic shift of the curvature, where Newton stalls.
fn verify(request: PlanRequest, kkt_bound: Option<f64>) -> Plan {
    let request = shortest(request);
    let p = plan_and_verify(&request);
    assert_eq!(p.planner, PlannerKind::Shortest);
    assert_eq!(plateball::plate_stops(&p.maneuver), 0);
    for pair in p.maneuver.segments.windows(2) {
        let corner = wrap(headings(&pair[1]).0 - headings(&pair[0]).1);
        assert!(corner.abs() <= 1e-6, "corner of {corner:e} rad");
    }
    for s in &p.maneuver.segments {
        let speed = s.velocity.norm() / request.radius;
        assert!((speed - 1.0).abs() <= 1e-12, "speed {speed}");
    }
    let o = p.optimality.expect("optimality evidence");
    assert_eq!(o.family, "g1-arcs");
    assert_eq!(o.pieces, SHORTEST_PIECES);
    assert!(o.kkt_residual.is_finite() && o.reduced_hessian_min_eigenvalue.is_finite());
    if let Some(bound) = kkt_bound {
        assert!(o.kkt_residual <= bound, "kkt {:e}", o.kkt_residual);
        assert!(
            o.reduced_hessian_min_eigenvalue > 0.0,
            "reduced Hessian eigenvalue {:e}",
            o.reduced_hessian_min_eigenvalue
        );
    }
    let mut auto = request.clone();
    auto.options.planner = PlannerKind::Auto;
    let auto_length = plan(&auto).unwrap().maneuver.path_length();
    assert!((o.reference_length - auto_length).abs() <= 1e-12 * auto_length);
    assert!(
        p.maneuver.path_length() <= auto_length * (1.0 + 1e-12),
        "shortest {} > auto {auto_length}",
        p.maneuver.path_length()
    );
    p
}

/// One constant-input segment from the identity, executed: its end is a goal.
fn rolled(velocity: Vector2<f64>, turn_rate: f64, duration: f64, radius: f64) -> Configuration {
    Maneuver::ball(
        radius,
        Configuration::identity(),
        vec![Segment {
            duration,
            velocity,
            turn_rate,
        }],
    )
    .end()
}

#[test]
fn segments_option_is_an_error_naming_segments() {
    let mut r = shortest(from_identity(config(1.0, 2.0, Vector3::x(), 1.0), 1.0));
    r.options.segments = Some(7);
    assert!(matches!(
        plan(&r),
        Err(PlanError::BadOption {
            option: "segments",
            ..
        })
    ));
}

#[test]
fn piece_counts_other_than_the_levels_are_refused() {
    let r = shortest(from_identity(config(1.0, 2.0, Vector3::x(), 1.0), 1.0));
    for pieces in [0, 5, 12, 128] {
        assert!(matches!(
            plan_shortest(&r, pieces),
            Err(PlanError::BadOption {
                option: "pieces",
                ..
            })
        ));
    }
}

#[test]
fn a_straight_roll_is_its_own_shortest_plan() {
    for (radius, distance, heading) in [(1.0f64, 3.0, 0.4f64), (0.5, 1.7, -2.0), (2.0, 9.0, 3.0)] {
        let velocity = Vector2::new(heading.cos(), heading.sin()) * radius;
        let goal = rolled(velocity, 0.0, distance, radius);
        let p = plan_shortest_and_verify(from_identity(goal, radius));
        assert_eq!(p.maneuver.segments.len(), 1, "{:?}", p.maneuver.segments);
        let length = p.maneuver.path_length();
        assert!(
            (length - distance * radius).abs() <= 1e-9 * radius,
            "length {length} for a roll of {}",
            distance * radius
        );
    }
}

#[test]
fn rolling_once_around_a_circle_is_an_upper_bound() {
    // Back in place, turned (docs/MATH.md §7(a)): no longer than the circle.
    for a in [0.5, 1.0, 2.0] {
        for radius in [1.0, 0.3] {
            let speed = radius;
            let circle = TAU * a * radius;
            let goal = rolled(
                Vector2::new(speed, 0.0),
                speed / (a * radius),
                circle / speed,
                radius,
            );
            assert!(goal.position.norm() <= 1e-12 * radius);
            let p = plan_shortest_and_verify(from_identity(goal, radius));
            assert!(
                p.maneuver.path_length() <= circle * (1.0 + 1e-9),
                "a = {a}: {} > {circle}",
                p.maneuver.path_length()
            );
        }
    }
}

#[test]
fn seeded_random_goals_are_strict_local_minima() {
    for goal in bench_goals(40, 17) {
        plan_shortest_and_verify(from_identity(goal, 1.0));
    }
}

#[test]
fn near_identity_goals() {
    for (i, axis) in [Vector3::x(), Vector3::z(), Vector3::new(1.0, -2.0, 0.5)]
        .into_iter()
        .enumerate()
    {
        let goal = config(3e-7 * i as f64, -4e-7, axis, 8e-7);
        verify(from_identity(goal, 1.0), None);
    }
    for eps in [1e-2, 1e-4, 1e-6, 1e-9] {
        for goal in [
            config(0.0, 0.0, Vector3::z(), eps),
            config(eps, 0.0, Vector3::zeros(), 0.0),
            config(0.0, 0.0, Vector3::new(1.0, 0.3, 0.0), eps),
            config(eps * 0.5, eps * 0.3, Vector3::new(0.2, -0.7, 0.4), eps),
        ] {
            verify(from_identity(goal, 1.0), None);
        }
    }
}

#[test]
fn the_hard_categories() {
    let mut requests = vec![];
    for (axis, angle) in [
        (Vector3::y(), FRAC_PI_2),
        (Vector3::x(), -FRAC_PI_2),
        (Vector3::x(), PI),
    ] {
        requests.push(from_identity(config(1.3, -0.4, axis, angle), 1.0));
    }
    for axis in [
        Vector3::x(),
        Vector3::new(1.0, 1.0, 0.0),
        Vector3::new(1.0, -1.0, 1.0),
    ] {
        requests.push(from_identity(config(0.5, 0.5, axis, PI), 1.0));
        requests.push(from_identity(config(0.0, 0.0, axis, PI), 1.0));
    }
    for r in [0.05, 3.7] {
        for goal in bench_goals(3, 3) {
            let goal = Configuration {
                position: goal.position * r,
                ..goal
            };
            requests.push(from_identity(goal, r));
        }
    }
    let start = config(10.0, -3.0, Vector3::new(0.2, -0.9, 0.4), 2.2);
    for goal in bench_goals(3, 11) {
        let goal = Configuration {
            position: goal.position + start.position,
            ..goal
        };
        requests.push(PlanRequest::new(start, goal, 1.0));
    }
    for request in requests {
        plan_shortest_and_verify(request);
    }
    for angle in [1e-3, FRAC_PI_2, PI, -1.0] {
        // A spin in place: a circle of minima (any starting heading).
        let p = verify(
            from_identity(config(0.0, 0.0, Vector3::z(), angle), 1.0),
            None,
        );
        let o = p.optimality.unwrap();
        assert!(o.kkt_residual <= 1e-6, "kkt {:e}", o.kkt_residual);
        assert!(o.reduced_hessian_min_eigenvalue > -1e-9);
    }
}

#[test]
fn two_hundred_radii_away() {
    for (x, y) in [(200.0, 0.0), (-141.0, 141.9)] {
        let p = plan_shortest_and_verify(from_identity(
            config(x, y, Vector3::new(0.3, 0.4, 1.0), 2.0),
            1.0,
        ));
        let distance = Vector2::new(x, y).norm();
        assert!(p.maneuver.path_length() <= distance + 10.0);
    }
}

#[test]
fn goal_equal_to_start_gives_no_segments() {
    let start = config(1.0, 1.0, Vector3::x(), 0.3);
    let p = plan(&shortest(PlanRequest::new(start, start, 1.0))).unwrap();
    assert!(p.maneuver.segments.is_empty());
}

#[test]
fn equal_timing_is_honoured() {
    let mut r = shortest(from_identity(config(1.0, 2.0, Vector3::x(), 1.0), 1.0));
    r.options.timing = Some(Timing::Equal);
    let p = plan_and_verify(&r);
    assert!(p.maneuver.segments.iter().all(|s| s.duration == 1.0));
}

#[test]
fn results_are_deterministic() {
    let goal = bench_goals(1, 99)[0];
    let a = plan(&shortest(from_identity(goal, 1.0))).unwrap();
    let b = plan(&shortest(from_identity(goal, 1.0))).unwrap();
    assert_eq!(a.maneuver, b.maneuver);
}

#[test]
fn doubling_the_pieces_barely_moves_the_length() {
    let mut changes = vec![];
    for goal in bench_goals(12, 5) {
        let r = shortest(from_identity(goal, 1.0));
        let a = plan_shortest(&r, 16).unwrap().maneuver.path_length();
        let b = plan_shortest(&r, 32).unwrap().maneuver.path_length();
        changes.push((a - b).abs() / a);
    }
    changes.sort_by(f64::total_cmp);
    assert!(changes[changes.len() / 2] < 5e-3, "{changes:?}");
}
