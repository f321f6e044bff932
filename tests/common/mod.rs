//! Shared helpers of the integration tests.
#![allow(dead_code)]

use nalgebra::{UnitQuaternion, Vector2, Vector3};
use plateball::{
    integrate_rk4, plan, Configuration, Maneuver, Obstacle, Plan, PlanRequest, Shape, Stroke,
};

/// Plans, then checks the end by world-frame execution and by RK4.
pub fn plan_and_verify(request: &PlanRequest) -> Plan {
    let p = plan(request).unwrap_or_else(|e| panic!("{e}"));
    let r = request.radius;
    let end = p.maneuver.end();
    let pos = end.position_distance(&request.goal) / r;
    let rot = end.rotation_distance(&request.goal);
    assert!(
        pos <= 1e-9 && rot <= 1e-9,
        "end error {pos:e} radii, {rot:e} rad"
    );
    if p.maneuver.path_length() / r < 500.0 {
        let rk = integrate_rk4(&p.maneuver, 5e-3);
        assert!(
            rk.position_distance(&request.goal) / r <= 1e-8,
            "rk4 position"
        );
        assert!(rk.rotation_distance(&request.goal) <= 1e-8, "rk4 rotation");
    }
    p
}

pub fn config(x: f64, y: f64, axis: Vector3<f64>, angle: f64) -> Configuration {
    let orientation = if axis.norm() > 0.0 {
        UnitQuaternion::from_scaled_axis(axis.normalize() * angle)
    } else {
        UnitQuaternion::identity()
    };
    Configuration {
        position: Vector2::new(x, y),
        orientation,
    }
}

pub fn from_identity(goal: Configuration, radius: f64) -> PlanRequest {
    PlanRequest::new(Configuration::identity(), goal, radius)
}

/// The test bodies shared by `tests/bodies.rs` and `tests/lie.rs`.
pub fn prolate() -> Shape {
    Shape::Spheroid {
        equatorial: 1.0,
        polar: 2.0,
    }
}

pub fn oblate() -> Shape {
    Shape::Spheroid {
        equatorial: 1.0,
        polar: 0.5,
    }
}

pub fn egg() -> Shape {
    Shape::Egg {
        equatorial: 1.0,
        polar: 1.3,
        taper: 0.2,
    }
}

/// The rectangle `[x0, x1] × [y0, y1]` as a polygon obstacle.
pub fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Obstacle {
    Obstacle::Polygon {
        points: vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]],
    }
}

/// A maneuver's segments as the plate's strokes (what `check_path` reads).
pub fn strokes(m: &Maneuver) -> Vec<Stroke> {
    m.segments
        .iter()
        .map(|s| Stroke {
            velocity: s.velocity,
            turn_rate: s.turn_rate,
            duration: s.duration,
        })
        .collect()
}
