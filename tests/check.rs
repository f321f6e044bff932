//! The independent check (`plateball::check`) against a second integration
//! written here from the meridian alone: the contact found by bisection on
//! the support function (not by the library's inverse Gauss map), the
//! curvature form from the meridian's derivatives, RK4 of the orientation.
//! Runs natively and, under wasm-bindgen-test, in Node.

// Reference values from the platform's own libm (std's f64 methods): a
// second implementation beside the library's pure-Rust one.
#![allow(clippy::disallowed_methods)]

use nalgebra::{Quaternion, UnitQuaternion, Vector2, Vector3};
use plateball::{
    body_bench_pairs, check, integrate_body_rk4, plan, shared_surface, Configuration, Maneuver,
    PlanRequest, Shape, Surface,
};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// The body latitude of the lowest point for the body direction `n`
/// (pointing down in the world): the maximiser of the support function
/// `s(v) = ρ(v)·|n_xy| + h(v)·n_z`, whose derivative falls through zero
/// on a strictly convex meridian; bisection, 60 halvings.
fn contact_latitude(s: &Surface, n: &Vector3<f64>) -> f64 {
    let horizontal = n.x.hypot(n.y);
    let slope = |v: f64| {
        let m = s.meridian(v);
        m.rho[1] * horizontal + m.h[1] * n.z
    };
    let (mut lo, mut hi) = (-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if slope(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The world angular velocity of no-slip, no-spin rolling with contact
/// velocity `pdot`: `ω = e_z × K_w ṗ`, `K_w = κ_p a aᵀ + κ_m b bᵀ` with
/// `a` the parallel's and `b` the meridian's world direction at the contact.
fn omega(s: &Surface, r: &nalgebra::Matrix3<f64>, pdot: Vector2<f64>) -> Vector3<f64> {
    let n = -r.transpose() * Vector3::z();
    let v = contact_latitude(s, &n);
    let m = s.meridian(v);
    let l = (m.rho[1].powi(2) + m.h[1].powi(2)).sqrt();
    let k_m = (m.rho[1] * m.h[2] - m.h[1] * m.rho[2]) / l.powi(3);
    // At a tip the two curvatures agree (an umbilic).
    let k_p = if m.rho[0].abs() > 1e-6 * s.size {
        m.h[1] / (m.rho[0] * l)
    } else {
        k_m
    };
    let u = n.y.atan2(n.x);
    let a3 = r * Vector3::new(-u.sin(), u.cos(), 0.0);
    let a = Vector2::new(a3.x, a3.y).normalize();
    let b = Vector2::new(-a.y, a.x);
    let w = a * (k_p * a.dot(&pdot)) + b * (k_m * b.dot(&pdot));
    Vector3::new(-w.y, w.x, 0.0)
}

/// The end of `m` by this file's integration, steps of at most `step` rad
/// of rotation.
fn second_integration(s: &Surface, m: &Maneuver, step: f64) -> Configuration {
    let kmax = (0..=400)
        .map(|i| {
            let v = (i as f64 / 400.0 - 0.5) * std::f64::consts::PI;
            let me = s.meridian(v);
            let l = (me.rho[1].powi(2) + me.h[1].powi(2)).sqrt();
            ((me.rho[1] * me.h[2] - me.h[1] * me.rho[2]) / l.powi(3)).abs()
        })
        .fold(0.0, f64::max)
        * 1.5
        + 2.0 / s.size;
    let mut q = *m.start.orientation.quaternion();
    let mut p = m.start.position;
    for seg in &m.segments {
        let n = ((seg.length() * kmax + (seg.turn_rate * seg.duration).abs()) / step).ceil();
        let n = n.max(1.0) as usize;
        let h = seg.duration / n as f64;
        let vel = |t: f64| nalgebra::Rotation2::new(seg.turn_rate * t) * seg.velocity;
        let qdot = |t: f64, q: &Quaternion<f64>| {
            let r = UnitQuaternion::new_normalize(*q).to_rotation_matrix();
            let w = omega(s, r.matrix(), vel(t));
            Quaternion::new(0.0, w.x, w.y, w.z) * *q * 0.5
        };
        for i in 0..n {
            let t = i as f64 * h;
            let k1 = qdot(t, &q);
            let k2 = qdot(t + h / 2.0, &(q + k1 * (h / 2.0)));
            let k3 = qdot(t + h / 2.0, &(q + k2 * (h / 2.0)));
            let k4 = qdot(t + h, &(q + k3 * h));
            q = (q + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)).normalize();
            p += (vel(t) + vel(t + h / 2.0) * 4.0 + vel(t + h)) * (h / 6.0);
        }
    }
    Configuration {
        position: p,
        orientation: UnitQuaternion::new_normalize(q),
    }
}

/// Regression: on a flat egg (polar 0.5, taper 0.45) the inverse Gauss map
/// the check relies on cycled between two latitudes at some orientations,
/// and `check` reported 4e-5 … 2e-4 on correct plans.
#[test]
fn check_accepts_flat_egg_plans_and_agrees_with_a_second_integration() {
    let egg = Shape::Egg {
        equatorial: 1.0,
        polar: 0.5,
        taper: 0.45,
    };
    let surface = shared_surface(&egg).unwrap();
    // The request that exposed it, then seeded pairs.
    let reported = (
        Configuration::from_arrays(
            [0.0, 0.0],
            [
                0.11006939044966922,
                0.07299347794413276,
                -0.9877016406892865,
                0.08367885302362345,
            ],
            "start",
        )
        .unwrap(),
        Configuration::from_arrays(
            [1.8008703543118942, -3.06912917319075],
            [
                -0.4312914090786286,
                -0.6007759798530867,
                0.4354079685114349,
                -0.5132989805593615,
            ],
            "goal",
        )
        .unwrap(),
    );
    let n = if cfg!(target_arch = "wasm32") { 2 } else { 8 };
    let pairs = std::iter::once(reported).chain(body_bench_pairs(n, 9, surface.size));
    for (i, (start, goal)) in pairs.enumerate() {
        let p = plan(&PlanRequest::for_shape(start, goal, egg.clone())).unwrap();
        if i > 0 && p.maneuver.path_length() > 30.0 {
            continue; // the second integration is slow; far plans are covered elsewhere
        }
        let report = check(&p.maneuver, &goal);
        assert!(
            report.passed(),
            "pair {i}: check {:e} {:e}",
            report.position_error,
            report.rotation_error
        );
        let other = second_integration(&surface, &p.maneuver, 1e-3);
        assert!(
            other.position_distance(&report.end) < 1e-9
                && other.rotation_distance(&report.end) < 1e-9,
            "pair {i}: the two integrations differ by {:e}, {:e}",
            other.position_distance(&report.end),
            other.rotation_distance(&report.end)
        );
    }
}

/// The executor's closed-form segments (g₁ arcs along a latitude, g₂ lines
/// along a meridian) against RK4 of rigid-body rolling, segment by segment.
#[test]
fn closed_form_segments_agree_with_rigid_body_rolling() {
    let shapes = [
        Shape::Spheroid {
            equatorial: 1.0,
            polar: 2.0,
        },
        Shape::Spheroid {
            equatorial: 1.0,
            polar: 0.5,
        },
        Shape::Egg {
            equatorial: 1.0,
            polar: 1.2,
            taper: 0.25,
        },
    ];
    for shape in shapes {
        let s = shared_surface(&shape).unwrap();
        for (start, goal) in body_bench_pairs(3, 4, s.size) {
            let p = plan(&PlanRequest::for_shape(start, goal, shape.clone())).unwrap();
            let knots = p.maneuver.knots();
            for (i, seg) in p.maneuver.segments.iter().enumerate() {
                let rk = integrate_body_rk4(&s, &knots[i], &[*seg], 1e-3);
                assert!(
                    rk.position_distance(&knots[i + 1]) < 1e-10
                        && rk.rotation_distance(&knots[i + 1]) < 1e-10,
                    "{shape:?} segment {i}: {:e} {:e}",
                    rk.position_distance(&knots[i + 1]),
                    rk.rotation_distance(&knots[i + 1])
                );
            }
        }
    }
}
