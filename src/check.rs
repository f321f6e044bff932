//! An independent check of maneuvers, by numerical integration of the
//! rolling equations themselves (docs/MATH.md §1, §6):
//!
//! * the ball: classical RK4 on the quaternion ODE `q̇ = ½ (0, ω) ⊗ q`,
//!   `ω = e_z × v(t) / r`, `v(t) = Rot(k t) v₀`, and on `ċ = v(t)`;
//! * a body: RK4 of rigid-body rolling, the state being the orientation and
//!   the body origin, the contact found from `R` at every stage.
//!
//! It shares no code with the chart flows, the executor (`rolling`) or the
//! planners: it reads a [`Maneuver`]'s data only, and the body's geometry
//! (its meridian, inverse Gauss map and curvature form). Nothing outside
//! this module uses it, so a fault in the executor cannot hide here.

use crate::config::Configuration;
use crate::numeric::{sin_cos, Kahan};
use crate::rolling::{Maneuver, Roller, Segment};
use crate::shape::Shape;
use crate::surface::Surface;
use nalgebra::{Quaternion, UnitQuaternion, Vector2};

/// Default RK4 step of the ball, in radians of ball rotation.
pub const DEFAULT_RK4_STEP: f64 = 2e-3;
/// Default RK4 step of a body, in radians of body rotation.
pub const DEFAULT_BODY_RK4_STEP: f64 = 1e-3;
/// End error (radii, rad) a ball's maneuver must meet.
pub const BALL_CHECK_TOLERANCE: f64 = 1e-9;
/// End error (body sizes, rad) a body's maneuver must meet: RK4 of the
/// rigid-body equations at the default step is good to about 1e-10.
pub const BODY_CHECK_TOLERANCE: f64 = 1e-8;

/// What [`check`] found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckReport {
    /// The integrated end configuration.
    pub end: Configuration,
    /// Its distance from the goal, in radii (body sizes).
    pub position_error: f64,
    /// Its rotation from the goal, rad.
    pub rotation_error: f64,
    /// The tolerance applied.
    pub tolerance: f64,
}

impl CheckReport {
    /// Both errors within the tolerance.
    pub fn passed(&self) -> bool {
        self.position_error <= self.tolerance && self.rotation_error <= self.tolerance
    }
}

/// Re-integrates `maneuver` and measures its end against `goal`: the ball
/// by [`integrate_rk4`] to [`BALL_CHECK_TOLERANCE`], a body by
/// [`integrate_body_rk4`] to [`BODY_CHECK_TOLERANCE`].
pub fn check(maneuver: &Maneuver, goal: &Configuration) -> CheckReport {
    let (end, tolerance) = match &maneuver.roller {
        Roller::Ball(_) => (
            integrate_rk4(maneuver, DEFAULT_RK4_STEP),
            BALL_CHECK_TOLERANCE,
        ),
        Roller::Body(body) => {
            let step = match body.shape {
                // Spline knots are kinks of the curvature: RK4 needs a finer step.
                Shape::Profile { .. } => DEFAULT_BODY_RK4_STEP / 16.0,
                _ => DEFAULT_BODY_RK4_STEP,
            };
            let end = integrate_body_rk4(body, &maneuver.start, &maneuver.segments, step);
            (end, BODY_CHECK_TOLERANCE)
        }
    };
    CheckReport {
        end,
        position_error: (end.position - goal.position).norm() / maneuver.roller.unit(),
        rotation_error: end.rotation_distance(goal),
        tolerance,
    }
}

/// The end configuration of `maneuver`, integrated by RK4 with steps of at
/// most `step` radians of ball rotation (and at most `step` rad of turning).
pub fn integrate_rk4(maneuver: &Maneuver, step: f64) -> Configuration {
    let r = maneuver.roller.unit();
    // Positions are summed with Kahan compensation, each segment's
    // displacement from zero: far from the origin, plain sums of a million
    // small steps would lose more than the 1e-9 radii being checked.
    let mut c = Kahan::new(maneuver.start.position);
    let mut q = *maneuver.start.orientation.quaternion();
    for s in &maneuver.segments {
        let angle = s.velocity.norm() * s.duration / r + (s.turn_rate * s.duration).abs();
        let n = ((angle / step).ceil() as usize).clamp(1, 50_000_000);
        let h = s.duration / n as f64;
        let vel = |t: f64| {
            let (sn, cs) = sin_cos(s.turn_rate * t);
            Vector2::new(
                cs * s.velocity.x - sn * s.velocity.y,
                sn * s.velocity.x + cs * s.velocity.y,
            )
        };
        // q̇ = ½ (0, ω) ⊗ q with ω = (−v_y, v_x, 0)/r.
        let qdot = |t: f64, q: &Quaternion<f64>| {
            let v = vel(t);
            Quaternion::new(0.0, -v.y / r, v.x / r, 0.0) * *q * 0.5
        };
        let mut disp = Kahan::new(Vector2::zeros());
        for i in 0..n {
            let t = i as f64 * h;
            let k1 = qdot(t, &q);
            let k2 = qdot(t + h / 2.0, &(q + k1 * (h / 2.0)));
            let k3 = qdot(t + h / 2.0, &(q + k2 * (h / 2.0)));
            let k4 = qdot(t + h, &(q + k3 * h));
            q += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
            q = q.normalize();
            disp.add((vel(t) + vel(t + h / 2.0) * 4.0 + vel(t + h)) * (h / 6.0));
        }
        c.add(disp.sum);
    }
    Configuration {
        position: c.sum,
        orientation: UnitQuaternion::new_normalize(q),
    }
}

/// The end of a body maneuver by RK4 of rigid-body rolling: the state is
/// the orientation quaternion and the body origin `c`; at each stage the
/// contact is found from `R` (inverse Gauss map), `ω = e_z × K_w ṗ(t)` and
/// `ċ = ω × (c − p)` (the contact point has zero velocity). None of the
/// chart flows is used. `step` bounds the body rotation per step (rad).
pub fn integrate_body_rk4(
    surface: &Surface,
    start: &Configuration,
    segments: &[Segment],
    step: f64,
) -> Configuration {
    let mut state = body_step::State::new(surface, start);
    for s in segments {
        let turning = s.velocity.norm() * s.duration * surface.max_curvature()
            + (s.turn_rate * s.duration).abs();
        let n = ((turning / step).ceil() as usize).clamp(1, 50_000_000);
        let h = s.duration / n as f64;
        for i in 0..n {
            state = body_step::rk4(surface, &state, s, i as f64 * h, h);
        }
    }
    state.configuration(surface)
}

/// One RK4 step of rigid-body rolling of a body of revolution.
mod body_step {
    use crate::config::Configuration;
    use crate::numeric::sin_cos;
    use crate::rolling::Segment;
    use crate::surface::Surface;
    use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector2, Vector3};

    /// Orientation (unnormalised between steps) and body origin.
    #[derive(Debug, Clone, Copy)]
    pub struct State {
        q: Quaternion<f64>,
        c: Vector3<f64>,
    }

    fn matrix(q: &Quaternion<f64>) -> Matrix3<f64> {
        *UnitQuaternion::new_normalize(*q)
            .to_rotation_matrix()
            .matrix()
    }

    impl State {
        /// The state of a configuration (`position` = contact point).
        pub fn new(surface: &Surface, c: &Configuration) -> Self {
            let r = *c.orientation.to_rotation_matrix().matrix();
            let chart = surface.chart_of(&r);
            let p = Vector3::new(c.position.x, c.position.y, 0.0);
            Self {
                q: *c.orientation.quaternion(),
                c: p - r * surface.point(chart.u, chart.v),
            }
        }

        /// Back to a configuration: the contact point from the pose.
        pub fn configuration(&self, surface: &Surface) -> Configuration {
            let r = matrix(&self.q);
            let chart = surface.chart_of(&r);
            let p = self.c + r * surface.point(chart.u, chart.v);
            Configuration {
                position: Vector2::new(p.x, p.y),
                orientation: UnitQuaternion::new_normalize(self.q),
            }
        }
    }

    fn derivative(surface: &Surface, s: &State, pdot: Vector2<f64>) -> State {
        let r = matrix(&s.q);
        let chart = surface.chart_of(&r);
        let omega = surface.angular_velocity(chart.v, chart.psi, pdot);
        let p = s.c + r * surface.point(chart.u, chart.v);
        State {
            q: Quaternion::new(0.0, omega.x, omega.y, omega.z) * s.q * 0.5,
            c: omega.cross(&(s.c - p)),
        }
    }

    /// One classical RK4 step of length `h` at segment time `t`.
    pub fn rk4(surface: &Surface, s: &State, seg: &Segment, t: f64, h: f64) -> State {
        let vel = |t: f64| {
            let (sn, cs) = sin_cos(seg.turn_rate * t);
            Vector2::new(
                cs * seg.velocity.x - sn * seg.velocity.y,
                sn * seg.velocity.x + cs * seg.velocity.y,
            )
        };
        let at = |base: &State, k: &State, f: f64| State {
            q: base.q + k.q * f,
            c: base.c + k.c * f,
        };
        let k1 = derivative(surface, s, vel(t));
        let k2 = derivative(surface, &at(s, &k1, h / 2.0), vel(t + h / 2.0));
        let k3 = derivative(surface, &at(s, &k2, h / 2.0), vel(t + h / 2.0));
        let k4 = derivative(surface, &at(s, &k3, h), vel(t + h));
        let q = s.q + (k1.q + k2.q * 2.0 + k3.q * 2.0 + k4.q) * (h / 6.0);
        State {
            q: q.normalize(),
            c: s.c + (k1.c + k2.c * 2.0 + k3.c * 2.0 + k4.c) * (h / 6.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk4_agrees_with_closed_form_on_an_arc() {
        let m = Maneuver::ball(
            0.8,
            Configuration::identity(),
            vec![Segment {
                duration: 2.0,
                velocity: Vector2::new(0.3, -1.1),
                turn_rate: 0.9,
            }],
        );
        let exact = m.end();
        let rk = integrate_rk4(&m, DEFAULT_RK4_STEP);
        assert!(exact.position_distance(&rk) < 1e-11);
        assert!(exact.rotation_distance(&rk) < 1e-11);
    }

    /// Regression: summing RK4 steps onto absolute coordinates lost ~1e-8
    /// radii 1e5 radii from the origin and failed correct plans.
    #[test]
    fn rk4_keeps_precision_far_from_the_origin() {
        let start = Configuration {
            position: Vector2::new(1e5, -3e5),
            ..Configuration::identity()
        };
        let m = Maneuver::ball(
            1.0,
            start,
            vec![
                Segment {
                    duration: 1.0,
                    velocity: Vector2::new(300.0, 40.0),
                    turn_rate: 0.0,
                },
                Segment {
                    duration: 1.0,
                    velocity: Vector2::new(0.3, -1.1),
                    turn_rate: 0.9,
                },
            ],
        );
        let (exact, rk) = (m.end(), integrate_rk4(&m, DEFAULT_RK4_STEP));
        assert!(
            exact.position_distance(&rk) < 1e-10,
            "{}",
            exact.position_distance(&rk)
        );
        assert!(exact.rotation_distance(&rk) < 1e-10);
    }
}
