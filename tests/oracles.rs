//! The test oracles of docs/MATH.md §7, checked on the world-frame executor.
// Reference values from the platform's own libm (std's f64 methods): a
// second implementation beside the library's pure-Rust one.
#![allow(clippy::disallowed_methods)]

use nalgebra::{UnitQuaternion, Vector2, Vector3};
use plateball::{
    integrate_rk4, Chart, ChartPoint, Configuration, Field, Maneuver, Roller, Segment,
};
use std::f64::consts::{PI, TAU};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// World segments of an alternating chart sequence from the identity.
fn chart_maneuver(chart: &Chart, first: Field, phis: &[f64], r: f64) -> Maneuver {
    let start = Configuration::identity();
    let p = chart.coords_of(&start.orientation);
    let mut q = [p.u, p.v, p.psi, 0.0, 0.0];
    let mut segments = vec![];
    for (i, &phi) in phis.iter().enumerate() {
        let field = Field::alternating(first, i);
        let (velocity, turn_rate) = field.segment(&q, phi, 1.0, r);
        segments.push(Segment {
            duration: 1.0,
            velocity,
            turn_rate,
        });
        q = field.flow(&q, phi);
    }
    Maneuver {
        roller: Roller::Ball(r),
        start,
        segments,
    }
}

#[test]
fn gauss_bonnet_latitude_loop() {
    // g₁ with φ = 2π at latitude v: the contact runs once round the latitude
    // circle and the ball turns about the vertical by β = −2π sin v (§7a).
    let r = 1.3;
    for v in [-0.9f64, -0.3, 0.2, 0.7] {
        // A chart in which the identity's contact point (body −e_z) has latitude v.
        let pole = Vector3::new(v.cos(), 0.0, -v.sin());
        let chart = Chart::with_pole(pole, Vector3::y());
        assert!((chart.coords_of(&UnitQuaternion::identity()).v - v).abs() < 1e-12);
        let m = chart_maneuver(&chart, Field::G1, &[TAU], r);
        let end = m.end();
        assert!((end.contact_direction() - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-12);
        let expected = UnitQuaternion::from_scaled_axis(Vector3::z() * (-TAU * v.sin()));
        assert!(end.orientation.angle_to(&expected) < 1e-12, "v = {v}");
    }
}

#[test]
fn chart_rectangle_loop() {
    // g₂(a), g₁(b), g₂(−a), g₁(−b): β = −b (sin(v₀ + a) − sin v₀) (§7a).
    let chart = Chart::with_pole(Vector3::new(1.0, 0.0, 0.4), Vector3::y());
    let v0 = chart.coords_of(&UnitQuaternion::identity()).v;
    let (a, b) = (0.6, -1.1);
    let m = chart_maneuver(&chart, Field::G2, &[a, b, -a, -b], 1.0);
    let end = m.end();
    let beta = -b * ((v0 + a).sin() - v0.sin());
    let expected = UnitQuaternion::from_scaled_axis(Vector3::z() * beta);
    assert!(end.orientation.angle_to(&expected) < 1e-12);
}

#[test]
fn circle_of_radius_sqrt3_returns_the_identity() {
    // Centre on a circle of radius a = √3 r: N = 2, so one full loop is the
    // identity (§7a); with a = r it is not.
    let r = 0.8;
    for (a, identity) in [(3f64.sqrt() * r, true), (r, false)] {
        let omega = 0.7;
        let duration = TAU / omega;
        // Start on the circle at angle 0 (centre at O + a e_x): v = aΩ e_y.
        let m = Maneuver {
            roller: Roller::Ball(r),
            start: Configuration::identity(),
            segments: vec![Segment {
                duration,
                velocity: Vector2::new(0.0, a * omega),
                turn_rate: omega,
            }],
        };
        let end = m.end();
        assert!(end.position.norm() < 1e-12);
        let angle = end.orientation.angle();
        assert_eq!(angle < 1e-9, identity, "a = {a}: angle {angle}");
        let n = (1.0 + (a / r).powi(2)).sqrt();
        let dist = (n - n.round()).abs();
        assert!((angle - TAU * dist).abs() < 1e-9);
        let rk = integrate_rk4(&m, 1e-3);
        assert!(rk.rotation_distance(&end) < 1e-10 && rk.position_distance(&end) < 1e-10);
    }
}

#[test]
fn chart_point_equivalence_survives_execution() {
    // Rolling g₂ past the pole is physically exact.
    let chart = Chart::standard();
    let p = ChartPoint {
        u: 0.3,
        v: 1.2,
        psi: 0.1,
    };
    let start = Configuration {
        position: Vector2::zeros(),
        orientation: chart.quaternion(&p),
    };
    let q = [p.u, p.v, p.psi, 0.0, 0.0];
    let (velocity, turn_rate) = Field::G2.segment(&q, 1.0, 1.0, 1.0);
    let m = Maneuver {
        roller: Roller::Ball(1.0),
        start,
        segments: vec![Segment {
            duration: 1.0,
            velocity,
            turn_rate,
        }],
    };
    let after = Field::G2.flow(&q, 1.0);
    let expect = chart.quaternion(&ChartPoint {
        u: after[0],
        v: after[1],
        psi: after[2],
    });
    assert!(m.end().orientation.angle_to(&expect) < 1e-12);
    assert!((m.end().position - Vector2::new(after[3], after[4])).norm() < 1e-12);
    let _ = PI;
}
