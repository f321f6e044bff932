//! Property tests (native only: proptest does not build for wasm32 by default).
#![cfg(not(target_arch = "wasm32"))]

mod common;

use nalgebra::{UnitQuaternion, Vector2, Vector3};
use plateball::{
    integrate_rk4, plan, Chart, ChartPoint, Configuration, Field, Maneuver, PlanRequest,
    PlannerKind, RequestDoc, Roller, Segment,
};
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(64)
}

proptest! {
    // PROPTEST_CASES raises the count for a long fuzzing run.
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// The closed-form segment equals RK4 on the quaternion ODE.
    #[test]
    fn closed_form_segments_match_rk4(vx in -2.0..2.0f64, vy in -2.0..2.0f64, k in -3.0..3.0f64,
                                      t in 0.01..3.0f64, r in 0.1..3.0f64, ax in -1.0..1.0f64, ang in -3.0..3.0f64) {
        let start = Configuration {
            position: Vector2::new(0.5, -0.2),
            orientation: UnitQuaternion::from_scaled_axis(Vector3::new(ax, 0.3, -0.5).normalize() * ang),
        };
        let m = Maneuver { roller: Roller::Ball(r), start, segments: vec![Segment { duration: t, velocity: Vector2::new(vx, vy), turn_rate: k }] };
        let (a, b) = (m.end(), integrate_rk4(&m, 1e-3));
        prop_assert!(a.position_distance(&b) < 1e-10 * r.max(1.0));
        prop_assert!(a.rotation_distance(&b) < 1e-10);
    }

    /// Chart flows, mapped to world segments, reproduce the chart state.
    #[test]
    fn chart_flows_match_world_execution(u in -3.0..3.0f64, v in -1.4..1.4f64, psi in -3.0..3.0f64,
                                         phi in -4.0..4.0f64, line in any::<bool>(), px in -1.0..1.0f64, pz in -1.0..1.0f64) {
        let chart = Chart::with_pole(Vector3::new(px, 0.4, pz), Vector3::x());
        let p = ChartPoint { u, v, psi };
        let q = [u, v, psi, 0.0, 0.0];
        let field = if line { Field::G2 } else { Field::G1 };
        let (velocity, turn_rate) = field.segment(&q, phi, 2.0, 1.0);
        let m = Maneuver {
            roller: Roller::Ball(1.0),
            start: Configuration { position: Vector2::zeros(), orientation: chart.quaternion(&p) },
            segments: vec![Segment { duration: 2.0, velocity, turn_rate }],
        };
        let after = field.flow(&q, phi);
        let expect = chart.quaternion(&ChartPoint { u: after[0], v: after[1], psi: after[2] });
        prop_assert!(m.end().orientation.angle_to(&expect) < 1e-12);
        prop_assert!((m.end().position - Vector2::new(after[3], after[4])).norm() < 1e-12);
    }

    /// Chart round trips hold everywhere, poles included.
    #[test]
    fn chart_round_trip(ax in -1.0..1.0f64, ay in -1.0..1.0f64, az in -1.0..1.0f64, ang in -3.2..3.2f64, which in 0usize..3) {
        let axis = Vector3::new(ax, ay, az);
        prop_assume!(axis.norm() > 1e-3);
        let r = *nalgebra::Rotation3::from_scaled_axis(axis.normalize() * ang).matrix();
        let c = plateball::axis_charts()[which];
        let back = c.rotation(&c.coords(&r));
        prop_assert!((back - r).norm() < 1e-12);
    }

    /// Planner on random goals in a wide box, with random start, radius and seed.
    #[test]
    fn planner_reaches_random_goals(x in -30.0..30.0f64, y in -30.0..30.0f64, u1 in 0.0..1.0f64, u2 in 0.0..1.0f64,
                                    u3 in 0.0..1.0f64, r in 0.05..4.0f64, seed in any::<u64>(), ang in -3.2..3.2f64) {
        let goal = Configuration { position: Vector2::new(x, y) * r, orientation: plateball::random_orientation(u1, u2, u3) };
        let start = Configuration { position: Vector2::new(1.0, -2.0) * r, orientation: UnitQuaternion::from_scaled_axis(Vector3::new(0.3, 1.0, 0.2).normalize() * ang) };
        let mut request = PlanRequest::new(start, goal, r);
        request.options.seed = seed;
        let p = common::plan_and_verify(&request);
        prop_assert!(p.maneuver.path_length() / r <= (goal.position - start.position).norm() / r + 30.0 + 1e-9);
    }

    /// The shortest planner on random goals (near, far, tiny) with a random
    /// start and radius: an exact, smooth plan no longer than `auto`'s.
    #[test]
    fn shortest_planner_reaches_random_goals(x in -40.0..40.0f64, y in -40.0..40.0f64, u1 in 0.0..1.0f64, u2 in 0.0..1.0f64,
                                             u3 in 0.0..1.0f64, r in 0.05..4.0f64, shrink in -9.0..0.0f64, ang in -3.2..3.2f64) {
        // Position and turn shrunk together by 10^shrink: tiny goals too.
        let scale = pow10(shrink);
        let turn = plateball::random_orientation(u1, u2, u3);
        let turn = UnitQuaternion::from_scaled_axis(turn.scaled_axis() * scale);
        let start = Configuration { position: Vector2::new(1.0, -2.0) * r, orientation: UnitQuaternion::from_scaled_axis(Vector3::new(0.3, 1.0, 0.2).normalize() * ang) };
        let goal = Configuration { position: start.position + Vector2::new(x, y) * (r * scale), orientation: turn * start.orientation };
        let mut request = PlanRequest::new(start, goal, r);
        request.options.planner = PlannerKind::Shortest;
        let p = common::plan_and_verify(&request);
        prop_assert_eq!(plateball::plate_stops(&p.maneuver), 0);
        let o = p.optimality.expect("evidence");
        prop_assert!(p.maneuver.path_length() <= o.reference_length * (1.0 + 1e-12));
    }

    /// Fuzz the request parser and planner with arbitrary numbers: errors, never panics.
    #[test]
    fn parser_and_planner_never_panic(nums in proptest::collection::vec(prop_oneof![
            Just(f64::NAN), Just(f64::INFINITY), Just(0.0), Just(1.0), Just(-1.0), Just(1e300), Just(1e-300), -1e3..1e3f64], 12),
            segs in 0u64..12, drop in 0usize..8) {
        let f = |x: f64| if x.is_finite() { serde_json::json!(x) } else { serde_json::json!(x.to_string()) };
        let mut v = serde_json::json!({
            "start": {"position": [f(nums[0]), f(nums[1])], "orientation": [1, 0, 0, 0]},
            "goal": {"position": [f(nums[2]), f(nums[3])], "orientation": [f(nums[4]), f(nums[5]), f(nums[6]), f(nums[7])]},
            "radius": f(nums[8]), "segments": segs, "tolerance": f(nums[9].abs() * 1e-9),
        });
        if drop < 3 { v.as_object_mut().unwrap().remove(["goal", "radius", "segments"][drop]); }
        if let Ok(doc) = RequestDoc::from_json(&v.to_string()) {
            if let Ok(req) = doc.to_request() {
                let _ = plan(&req);
            }
        }
        // Normalised quaternions make a valid goal: it must plan.
        let q = Vector3::new(nums[5], nums[6], nums[7]);
        if nums.iter().take(4).all(|x| x.is_finite() && x.abs() < 1e3) && q.iter().all(|x| x.is_finite() && x.abs() < 1e3) {
            let orientation = UnitQuaternion::from_scaled_axis(if q.norm() > 0.0 { q.normalize() * 2.0 } else { q });
            let goal = Configuration { position: Vector2::new(nums[2], nums[3]), orientation };
            let start = Configuration { position: Vector2::new(nums[0], nums[1]), orientation: UnitQuaternion::identity() };
            common::plan_and_verify(&PlanRequest::new(start, goal, 1.0));
        }
    }

    /// The body planner on random convex shapes, starts and goals: every
    /// plan reaches its goal by world-frame execution, and by RK4 of the
    /// rigid-body rolling equations when the path is short enough to check.
    #[test]
    fn body_planner_reaches_random_goals(kind in 0usize..3, a in 0.3..3.0f64, ratio in 0.2..5.0f64, taper in 0.0..0.3f64,
                                         x in -20.0..20.0f64, y in -20.0..20.0f64, s1 in 0.0..1.0f64, s2 in 0.0..1.0f64,
                                         s3 in 0.0..1.0f64, g1 in 0.0..1.0f64, g2 in 0.0..1.0f64, g3 in 0.0..1.0f64, seed in any::<u64>()) {
        let shape = match kind {
            0 => plateball::Shape::Spheroid { equatorial: a, polar: a * ratio },
            1 => plateball::Shape::Egg { equatorial: a, polar: a * ratio.clamp(0.5, 2.0), taper },
            _ => plateball::Shape::Sphere { radius: a },
        };
        let surface = plateball::shared_surface(&shape).unwrap();
        let start = Configuration { position: Vector2::new(1.0, -2.0), orientation: plateball::random_orientation(s1, s2, s3) };
        let goal = Configuration { position: Vector2::new(x, y) * surface.size, orientation: plateball::random_orientation(g1, g2, g3) };
        let mut request = PlanRequest::for_shape(start, goal, shape);
        request.options.seed = seed;
        let p = plateball::plan_on_surface(&request, surface.clone()).unwrap();
        let end = p.maneuver.end();
        prop_assert!(end.position_distance(&goal) / surface.size <= 1e-9);
        prop_assert!(end.rotation_distance(&goal) <= 1e-9);
        if p.maneuver.path_length() / surface.size < 60.0 {
            let rk = plateball::integrate_body_rk4(&surface, &start, &p.maneuver.segments, 2e-3);
            prop_assert!(rk.position_distance(&goal) / surface.size <= 1e-8);
            prop_assert!(rk.rotation_distance(&goal) <= 1e-8);
        }
    }
}

/// `10^x` (std's powf is for reference values only, clippy.toml).
fn pow10(x: f64) -> f64 {
    #[allow(clippy::disallowed_methods)]
    10f64.powf(x)
}
