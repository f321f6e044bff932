//! A body of revolution between two plates, in the world frame: its pose
//! (centre, contact points, upper-plate height) and the exact execution of
//! a segment of contact-point motion (MATH.md §6).
//!
//! A segment prescribes the contact point's velocity on the lower plate,
//! `ṗ(t) = Rot(k t) ṗ₀`. Rolling without slip or spin then fixes the body's
//! motion (Montana: `ω = e_z × K_w ṗ`, `K_w` the curvature form in world
//! axes). When the segment is a `g₁` arc (along the latitude circle, turning
//! at `k = −τ u̇`) or a `g₂` line (along a meridian) of the contact chart,
//! its closed-form flow is used; any other segment is integrated (RK4 of
//! the rigid-body equations, [`crate::integrate_body_rk4`]).

use crate::check::body_step;
use crate::config::Configuration;
use crate::rolling::Segment;
use crate::surface::Surface;
use nalgebra::{Matrix3, UnitQuaternion, Vector2, Vector3};

/// Relative tolerance of recognising a segment as a `g₁` arc or `g₂` line.
const CLASSIFY_TOLERANCE: f64 = 1e-8;
/// RK4 step (rad of body rotation) for segments that are neither.
const FALLBACK_STEP: f64 = 5e-4;

/// Where a body between the plates is, at one configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyPose {
    /// Contact coordinates `(u, v, ψ)` of the orientation.
    pub chart: [f64; 3],
    /// Body point touching the lower plate, body coordinates.
    pub contact: Vector3<f64>,
    /// World position of the body origin (the centre of a spheroid).
    pub centre: Vector3<f64>,
    /// Body point touching the upper plate, body coordinates: the point
    /// whose normal is `+e_z` in the world.
    pub top: Vector3<f64>,
    /// World position of the upper contact; its `z` is the plate height.
    pub top_world: Vector3<f64>,
}

impl Surface {
    /// The pose of the body at `config` (`config.position` is the contact
    /// point on the lower plate).
    pub fn pose(&self, config: &Configuration) -> BodyPose {
        let r = rotation(&config.orientation);
        let (u, v, psi) = self.chart_of(&r);
        let contact = self.point(u, v);
        let p = Vector3::new(config.position.x, config.position.y, 0.0);
        let centre = p - r * contact;
        let el = self.normal_elevation(v);
        let top = self.point(u + std::f64::consts::PI, self.latitude_of_elevation(-el));
        BodyPose {
            chart: [u, v, psi],
            contact,
            centre,
            top,
            top_world: centre + r * top,
        }
    }

    /// World angular velocity when the contact point moves at `pdot`
    /// (horizontal; no spin): `ω = e_z × K_w ṗ`, with `K_w = R_ψ K R_ψ`
    /// the curvature form in world axes (MATH.md §6, Proposition 1).
    pub fn angular_velocity(&self, v: f64, psi: f64, pdot: Vector2<f64>) -> Vector3<f64> {
        let m = self.meridian(v);
        let l = m.speed();
        // Curvature of the parallel, h′/(ρL); at a tip (ρ → 0, h′ → 0) its
        // limit h″/(ρ′L), which equals κ there (an umbilic).
        let k1 = if m.rho[0].abs() > 1e-4 * self.size {
            m.h[1] / (m.rho[0] * l)
        } else {
            m.h[2] / (m.rho[1] * l)
        };
        let k2 = m.kappa();
        let (s, c) = psi.sin_cos();
        // R_ψ = [[c, −s], [−s, −c]] (symmetric, its own inverse).
        let a = Vector2::new(c * pdot.x - s * pdot.y, -s * pdot.x - c * pdot.y);
        let b = Vector2::new(k1 * a.x, k2 * a.y);
        let w = Vector2::new(c * b.x - s * b.y, -s * b.x - c * b.y);
        Vector3::new(-w.y, w.x, 0.0)
    }
}

pub(crate) fn rotation(q: &UnitQuaternion<f64>) -> Matrix3<f64> {
    *q.to_rotation_matrix().matrix()
}

/// What kind of chart flow a segment is, from its start state.
enum Flow {
    /// `g₁` with amplitude rate `δ` (rad of `u` per time unit).
    Arc(f64),
    /// `g₂` with meridian speed `s` (signed length per time unit).
    Line(f64),
    /// Neither: integrate.
    Other,
}

fn classify(surface: &Surface, chart: [f64; 3], seg: &Segment) -> Flow {
    let [_, v, psi] = chart;
    let speed = seg.velocity.norm();
    if speed == 0.0 {
        return Flow::Line(0.0);
    }
    let (s, c) = psi.sin_cos();
    let along = Vector2::new(c, -s);
    let across = Vector2::new(-s, -c);
    let m = surface.meridian(v);
    let tol = CLASSIFY_TOLERANCE;
    let side = seg.velocity.dot(&across);
    let ahead = seg.velocity.dot(&along);
    if side.abs() <= tol * speed && m.rho[0].abs() > 1e-9 * surface.size {
        let delta = ahead / m.rho[0];
        let expected = -m.tau() * delta;
        // Relative to |δ| (|τ| ≤ 1): near the equator τ ≈ 0 and the knot's
        // latitude is known to ~1e-13 only (regression: a far plan's arcs
        // there fell to numerical integration and missed by 2e-9).
        if (seg.turn_rate - expected).abs() <= tol * (seg.turn_rate.abs() + delta.abs()) {
            return Flow::Arc(delta);
        }
    }
    if ahead.abs() <= tol * speed && seg.turn_rate.abs() <= tol * speed / surface.size {
        return Flow::Line(side);
    }
    Flow::Other
}

/// The configuration after executing `seg` for time `t` from `start`.
pub(crate) fn advance(
    surface: &Surface,
    start: &Configuration,
    seg: &Segment,
    t: f64,
) -> Configuration {
    advance_closed(surface, start, seg, t).unwrap_or_else(|| integrate(surface, start, seg, t))
}

/// [`advance`] when `seg` is a `g₁` arc or `g₂` line from `start` (closed
/// form), `None` otherwise. The planner accepts only plans made of these,
/// so that a wrong segment is refused, not slowly integrated.
pub(crate) fn advance_closed(
    surface: &Surface,
    start: &Configuration,
    seg: &Segment,
    t: f64,
) -> Option<Configuration> {
    let r0 = rotation(&start.orientation);
    let (u, v, mut psi) = surface.chart_of(&r0);
    let mut u = u;
    // At a tip only ψ ∓ u is defined: choose u so that a straight segment
    // runs along the meridian (north tip: (u + δ, ψ + δ) is the same pose).
    let tip = surface.meridian(v).rho[0].abs() <= 1e-9 * surface.size;
    if tip && seg.turn_rate == 0.0 && seg.velocity.norm() > 0.0 {
        let want = (-seg.velocity.x).atan2(-seg.velocity.y);
        let delta = want - psi;
        psi = want;
        u += if v > 0.0 { delta } else { -delta };
    }
    let (x, y) = (start.position.x, start.position.y);
    let (u1, v1, psi1, x1, y1) = match classify(surface, [u, v, psi], seg) {
        Flow::Arc(delta) => {
            let phi = delta * t;
            let m = surface.meridian(v);
            let tau = m.tau();
            let sigma = 0.5 * tau * phi;
            let chord = m.rho[0] * phi * crate::rolling::sinc(sigma);
            let (sm, cm) = (psi + sigma).sin_cos();
            (u + phi, v, psi + tau * phi, x + chord * cm, y - chord * sm)
        }
        Flow::Line(speed) => {
            let len = speed * t;
            let v1 = surface.advance_along_meridian(v, len);
            let (sp, cp) = psi.sin_cos();
            (u, v1, psi, x - len * sp, y - len * cp)
        }
        Flow::Other => return None,
    };
    Some(Configuration {
        position: Vector2::new(x1, y1),
        orientation: surface.quaternion_of(u1, v1, psi1),
    })
}

/// RK4 of the rigid-body rolling equations over `[0, t]` of `seg`.
fn integrate(surface: &Surface, start: &Configuration, seg: &Segment, t: f64) -> Configuration {
    let turning = seg.velocity.norm() * t * surface.max_curvature() + (seg.turn_rate * t).abs();
    let n = ((turning / FALLBACK_STEP).ceil() as usize).clamp(1, 10_000_000);
    let h = t / n as f64;
    let mut state = body_step::State::new(surface, start);
    for i in 0..n {
        state = body_step::rk4(surface, &state, seg, i as f64 * h, h);
    }
    state.configuration(surface)
}

/// Upper-plate displacement over the first `t` of `seg` from `start` (and,
/// unless the body is centrally symmetric, its travel; else NaN): the plate
/// translates with the upper contact's material velocity `ω × (p_top − p)`
/// (no slip there, and the lower contact is at rest). 16-point Gauss–Legendre per piece of at most 2 rad of rolling
/// (the integrand is smooth within a segment: ~1e-9 relative).
pub(crate) fn plate_displacement(
    surface: &Surface,
    start: &Configuration,
    seg: &Segment,
    t: f64,
) -> (Vector2<f64>, f64) {
    if t <= 0.0 {
        return (Vector2::zeros(), 0.0);
    }
    if surface.is_centrally_symmetric() {
        // p_top − c = −(p − c): the upper contact moves at 2ċ, exactly.
        let (a, b) = (
            surface.pose(start).centre,
            surface.pose(&advance(surface, start, seg, t)).centre,
        );
        let d = 2.0 * Vector2::new(b.x - a.x, b.y - a.y);
        return (d, f64::NAN);
    }
    quadrature(surface, start, seg, t)
}

/// Upper-plate travel (path length) over the first `t` of `seg`.
pub(crate) fn plate_travel(surface: &Surface, start: &Configuration, seg: &Segment, t: f64) -> f64 {
    if t <= 0.0 {
        return 0.0;
    }
    quadrature(surface, start, seg, t).1
}

/// `∫ v_top` and `∫ |v_top|` by Gauss–Legendre on pieces of the segment.
fn quadrature(
    surface: &Surface,
    start: &Configuration,
    seg: &Segment,
    t: f64,
) -> (Vector2<f64>, f64) {
    // The upper contact's velocity is smooth along a segment: 8-point
    // Gauss–Legendre on pieces of at most 3 rad of rolling (~1e-7 relative
    // on the bench bodies), 3-point on the short steps of a trace.
    let turning = seg.velocity.norm() * t * surface.max_curvature();
    let (rule, pieces): (&[(f64, f64)], usize) = if turning <= 0.3 {
        (&GAUSS3, 1)
    } else {
        (&GL8, ((turning / 3.0).ceil() as usize).clamp(1, 100_000))
    };
    let h = t / pieces as f64;
    let velocity = |time: f64| {
        let c = advance(surface, start, seg, time);
        let pose = surface.pose(&c);
        let pdot = nalgebra::Rotation2::new(seg.turn_rate * time) * seg.velocity;
        let [_, v, psi] = pose.chart;
        let omega = surface.angular_velocity(v, psi, pdot);
        let p = Vector3::new(c.position.x, c.position.y, 0.0);
        let top = omega.cross(&(pose.top_world - p));
        Vector2::new(top.x, top.y)
    };
    let mut disp = Vector2::zeros();
    let mut travel = 0.0;
    for i in 0..pieces {
        let (a, b) = (i as f64 * h, (i + 1) as f64 * h);
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        for &(x, w) in rule {
            let vel = velocity(mid + half * x);
            disp += vel * (w * half);
            travel += vel.norm() * w * half;
        }
    }
    (disp, travel)
}

/// Gauss–Legendre nodes and weights on `[−1, 1]`.
const GAUSS3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];
const GL8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::integrate_body_rk4;
    use crate::flows::{Dynamics, Field};
    use crate::rolling::Maneuver;
    use crate::surface::Shape;
    use std::sync::Arc;

    fn bodies() -> Vec<Surface> {
        [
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
        ]
        .iter()
        .map(|s| Surface::new(s).unwrap())
        .collect()
    }

    /// Chart flows → world segments → closed-form execution, against RK4 of
    /// the rigid-body rolling equations (MATH.md [C17], [C18]).
    #[test]
    fn chart_flows_agree_with_rigid_body_rolling() {
        for s in bodies() {
            let start = Configuration {
                position: Vector2::new(0.3, -0.2),
                orientation: s.quaternion_of(0.4, 0.3, 1.0),
            };
            let d = Dynamics::Body(Arc::new(s.clone()));
            let mut q = [0.4, 0.3, 1.0, 0.3, -0.2];
            let mut segments = vec![];
            for (i, &phi) in [0.8, -0.6, 1.3, 0.9, -0.7].iter().enumerate() {
                let f = Field::alternating(Field::G1, i);
                let (velocity, turn_rate) = d.segment(f, &q, phi, 1.0, 1.0);
                segments.push(Segment {
                    duration: 1.0,
                    velocity,
                    turn_rate,
                });
                q = d.flow(f, &q, phi);
            }
            let m = Maneuver {
                body: Some(Arc::new(s.clone())),
                radius: 1.0,
                start,
                segments,
            };
            let end = m.end();
            assert!((end.position - Vector2::new(q[3], q[4])).norm() < 1e-12);
            let chart = s.chart_of(&rotation(&end.orientation));
            assert!((chart.1 - q[1]).abs() < 1e-12);
            let rk = integrate_body_rk4(&s, &start, &m.segments, 1e-3);
            assert!(
                end.position_distance(&rk) < 1e-10,
                "{}",
                end.position_distance(&rk)
            );
            assert!(end.rotation_distance(&rk) < 1e-10);
        }
    }

    /// A segment that is neither a g₁ arc nor a g₂ line is integrated; on
    /// the sphere-as-a-surface it must match the ball's closed form.
    #[test]
    fn general_segments_on_the_sphere_match_the_ball() {
        let ball = Surface::sphere(0.8).unwrap();
        let start = Configuration {
            position: Vector2::new(1.0, 2.0),
            orientation: UnitQuaternion::from_scaled_axis(nalgebra::Vector3::new(0.3, -0.5, 0.9)),
        };
        let seg = Segment {
            duration: 1.5,
            velocity: Vector2::new(0.4, 0.9),
            turn_rate: 0.7,
        };
        let exact = seg.advance(&start, 0.8, 1.5);
        let got = advance(&ball, &start, &seg, 1.5);
        assert!(exact.position_distance(&got) < 1e-11);
        assert!(exact.rotation_distance(&got) < 1e-11);
    }

    #[test]
    fn spheroid_plate_height_and_travel() {
        // A spheroid lying on its equator: plate at 2a; standing: at 2c.
        let s = Surface::new(&Shape::Spheroid {
            equatorial: 1.0,
            polar: 2.0,
        })
        .unwrap();
        let lying = Configuration {
            position: Vector2::zeros(),
            orientation: s.quaternion_of(0.0, 0.0, 0.0),
        };
        assert!((s.pose(&lying).top_world.z - 2.0).abs() < 1e-12);
        let standing = Configuration::identity();
        assert!((s.pose(&standing).top_world.z - 4.0).abs() < 1e-12);
        // Centrally symmetric: the upper plate moves twice as far as the
        // centre. The general quadrature must agree with that closed form.
        let seg = Segment {
            duration: 1.0,
            velocity: Vector2::new(0.0, -1.3),
            turn_rate: 0.0,
        };
        let (disp, _) = quadrature(&s, &lying, &seg, 1.0);
        // The shortcut the executor takes for spheroids agrees with the
        // quadrature (before: compared with its own formula, unfailable).
        let shortcut = plate_displacement(&s, &lying, &seg, 1.0).0;
        assert!((shortcut - disp).norm() < 1e-10, "{shortcut} vs {disp}");
        let end = advance(&s, &lying, &seg, 1.0);
        let dc = s.pose(&end).centre - s.pose(&lying).centre;
        assert!(
            (disp - 2.0 * Vector2::new(dc.x, dc.y)).norm() < 1e-10,
            "{disp} {dc}"
        );
    }
}
