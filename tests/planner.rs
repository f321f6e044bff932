//! The planner on seeded random goals and on each hard category of goal
//! (chart poles, near-identity, spins in place, half turns, far goals,
//! radii other than 1).
//! Runs natively and, under wasm-bindgen-test, in Node.
// Reference values from the platform's own libm (std's f64 methods): a
// second implementation beside the library's pure-Rust one.
#![allow(clippy::disallowed_methods)]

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

/// Small goals get small plans: a goal of size ε (the larger of displacement in radii and
/// rotation angle) gets a path of about 6–8 ε^(1/3). Measured here: median
/// 7.1, worst 8.9 over the kinds below; the bound 9 catches regressions of
/// the seed table (a plain five-segment solve gives loops of ~6 radii).
#[test]
fn small_goals_get_small_plans() {
    let mut ratios = vec![];
    for eps in [1e-2, 1e-4, 1e-6] {
        let goals = [
            config(0.0, 0.0, Vector3::z(), eps),            // spin in place
            config(eps, 0.0, Vector3::zeros(), 0.0),        // pure translation
            config(0.0, -eps * 0.6, Vector3::zeros(), 0.0), // pure translation
            config(0.0, 0.0, Vector3::new(1.0, 0.3, 0.0), eps), // tilt in place
            config(eps * 0.5, eps * 0.3, Vector3::new(0.2, -0.7, 0.4), eps), // mixed
            config(
                -eps * 0.7,
                eps * 0.2,
                Vector3::new(-1.0, 0.5, 0.9),
                eps * 0.4,
            ),
        ];
        for goal in goals {
            let size = (goal.position.norm()).max(goal.orientation.angle());
            let p = plan_and_verify(&from_identity(goal, 1.0));
            ratios.push(p.maneuver.path_length() / size.cbrt());
        }
    }
    ratios.sort_by(f64::total_cmp);
    let worst = ratios[ratios.len() - 1];
    assert!(worst <= 9.0, "worst path / ε^(1/3) = {worst}");
    assert!(
        ratios[ratios.len() / 2] <= 8.0,
        "median {}",
        ratios[ratios.len() / 2]
    );
}

/// Regression: with the canonical offset along the g₁ heading a pure
/// translation is a degenerate point where every seed stalls; the skewed
/// canonical problem must solve it directly (no fallback to the direct solve).
#[test]
fn pure_translation_is_solved_by_the_reduced_plan() {
    for x in [1e-3, 0.5, 2.0, 4.0] {
        let p = plan_and_verify(&from_identity(config(x, 0.0, Vector3::zeros(), 0.0), 1.0));
        assert_eq!(p.chart.name, plateball::ChartName::Canonical);
        assert_eq!(p.alternating_segments, 7);
    }
}

/// Plans stay near the straight line: no plan is longer than the start–goal distance plus 30 radii.
#[test]
fn no_plan_is_much_longer_than_the_distance() {
    for goal in bench_goals(80, 23) {
        let p = plan_and_verify(&from_identity(goal, 1.0));
        let d = goal.position.norm();
        assert!(
            p.maneuver.path_length() <= d + 30.0,
            "path {} for distance {d}",
            p.maneuver.path_length()
        );
    }
}

/// Regression: at `MIN_TOLERANCE` (1e-13) ~6% of random ball requests were
/// exhausted. The LM solves asked for 1e-3 of it, 1e-16, below the rounding
/// of the flows (a few ulps of the knot coordinates), met only by chance;
/// they now count the rounding floor as converged and the world-frame
/// acceptance (whose executor rounds to ~1e-14) decides.
#[test]
fn random_pairs_at_the_smallest_tolerance() {
    let starts = bench_goals(150, 21);
    let goals = bench_goals(150, 22);
    for radius in [1.0, 1e-12, 1e12] {
        for (s, g) in starts.iter().zip(&goals) {
            let at = |c: &Configuration| Configuration {
                position: c.position * radius,
                orientation: c.orientation,
            };
            let mut req = PlanRequest::new(at(s), at(g), radius);
            req.options.tolerance = plateball::MIN_TOLERANCE;
            let p = plan(&req).unwrap_or_else(|e| panic!("radius {radius}: {e}"));
            assert!(p.position_error <= 1e-13 && p.rotation_error <= 1e-13);
        }
    }
}
