//! A body of revolution's segments in the world frame (docs/MATH.md §6).
//!
//! A segment prescribes the contact point's velocity on the lower plate,
//! `ṗ(t) = Rot(k t) ṗ₀`. Rolling without slip or spin then fixes the body's
//! motion (Montana: `ω = e_z × K_w ṗ`, `K_w` the curvature form in world
//! axes). When the segment is a `g₁` arc (along the latitude circle, turning
//! at `k = −τ u̇`) or a `g₂` line (along a meridian) of the contact chart,
//! its closed-form flow is used; any other segment is integrated here, by
//! RK4 of the orientation alone (the contact point's path is known in
//! closed form). The integration reads the curvature form from the contact
//! normal, not from the chart, so it has no tip singularity.

use super::Segment;
use crate::chart::ChartPoint;
use crate::config::Configuration;
use crate::flows::arc;
use crate::numeric::{atan2, cos, extrapolated_step, hypot, sin, sin_cos, sinc, GAUSS3, GAUSS8};
use crate::shape::Shape;
use crate::surface::Surface;
use nalgebra::{Quaternion, UnitQuaternion, Vector2, Vector3};

/// Relative tolerance of recognising a segment as a `g₁` arc or `g₂` line.
const CLASSIFY_TOLERANCE: f64 = 1e-8;
/// RK4 step (rad of body rotation) for segments that are neither, on a
/// user profile (its curvature has kinks at the spline knots, where a
/// high-order method falls to low order).
const INTEGRATION_STEP: f64 = 5e-4;
/// Extrapolation step (rad of body rotation) for segments that are
/// neither, on the closed-form bodies (smooth curvature): order 12, so
/// 0.25 rad per step is within rounding of the exact flow (docs/MATH.md
/// §10(g)), at 148 evaluations per rad where RK4 at 5e-4 rad needs 8,000.
const EXTRAPOLATION_STEP: f64 = 0.25;

/// What kind of chart flow a segment is, from its start state.
enum Flow {
    /// `g₁` with amplitude rate `δ` (rad of `u` per time unit).
    Arc(f64),
    /// `g₂` with meridian speed `s` (signed length per time unit).
    Line(f64),
    /// Neither: integrate.
    Other,
}

fn classify(surface: &Surface, chart: &ChartPoint, seg: &Segment) -> Flow {
    let (v, psi) = (chart.v, chart.psi);
    let speed = seg.velocity.norm();
    if speed == 0.0 {
        return Flow::Line(0.0);
    }
    let (s, c) = sin_cos(psi);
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
pub(super) fn advance(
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
pub(super) fn advance_closed(
    surface: &Surface,
    start: &Configuration,
    seg: &Segment,
    t: f64,
) -> Option<Configuration> {
    let r0 = *start.orientation.to_rotation_matrix().matrix();
    let ChartPoint { mut u, v, mut psi } = surface.chart_of(&r0);
    let mut flow = classify(surface, &ChartPoint { u, v, psi }, seg);
    // At a tip only ψ ∓ u is defined: choose u so that a straight segment
    // runs along the meridian (north tip: (u + δ, ψ + δ) is the same pose).
    // Only as a fallback: off the exact tip the re-chosen chart is another
    // pose (the contact moves by ~ρ·|δ|), and a segment planned in this
    // chart is already recognised (regression: starts 1e-9 rad off the +z
    // tip rolled the wrong way and were refused).
    let tip = surface.meridian(v).rho[0].abs() <= 1e-9 * surface.size;
    if matches!(flow, Flow::Other) && tip && seg.turn_rate == 0.0 && seg.velocity.norm() > 0.0 {
        let want = atan2(-seg.velocity.x, -seg.velocity.y);
        let delta = want - psi;
        psi = want;
        u += if v > 0.0 { delta } else { -delta };
        flow = classify(surface, &ChartPoint { u, v, psi }, seg);
    }
    let (x, y) = (start.position.x, start.position.y);
    let q = [u, v, psi, x, y];
    let [u1, v1, psi1, x1, y1] = match flow {
        Flow::Arc(delta) => {
            let m = surface.meridian(v);
            arc(&q, delta * t, m.rho[0], m.tau())
        }
        Flow::Line(speed) => {
            let len = speed * t;
            let v1 = surface.advance_along_meridian(v, len);
            let (sp, cp) = sin_cos(psi);
            [u, v1, psi, x - len * sp, y - len * cp]
        }
        Flow::Other => return None,
    };
    Some(Configuration {
        position: Vector2::new(x1, y1),
        orientation: surface.quaternion_of(&ChartPoint::new(u1, v1, psi1)),
    })
}

/// The configuration after `t` of `seg` from `start`, by extrapolation
/// (RK4 on a user profile) of `q̇ = ½ (0, ω) ⊗ q` with `ω = e_z × K_w(R) ṗ(t)`, `K_w = κ_m I + (κ_p − κ_m) a aᵀ`
/// (`κ_p`, `κ_m` the principal curvatures along the parallel and the
/// meridian at the contact, `a = R x_o` the parallel's world direction).
/// Near a tip `κ_p → κ_m` (an umbilic), so the direction `a`, undefined at
/// the tip, stops mattering. The contact point moves in closed form.
fn integrate(surface: &Surface, start: &Configuration, seg: &Segment, t: f64) -> Configuration {
    let turning = seg.velocity.norm() * t * surface.max_curvature() + (seg.turn_rate * t).abs();
    let smooth = !matches!(surface.shape, Shape::Profile { .. });
    let step = if smooth {
        EXTRAPOLATION_STEP
    } else {
        INTEGRATION_STEP
    };
    let n = ((turning / step).ceil() as usize).clamp(1, 10_000_000);
    let h = t / n as f64;
    let omega = |time: f64, q: &Quaternion<f64>| {
        let r = *UnitQuaternion::new_normalize(*q)
            .to_rotation_matrix()
            .matrix();
        let normal = -r.row(2).transpose();
        let horizontal = hypot(normal.x, normal.y);
        let v = surface.latitude_of_elevation(atan2(normal.z, horizontal));
        let (k_parallel, k_meridian) = surface.principal_curvatures(v);
        let u = if horizontal > 0.0 {
            atan2(normal.y, normal.x)
        } else {
            0.0
        };
        let a = r * Vector3::new(-sin(u), cos(u), 0.0);
        let pdot = nalgebra::Rotation2::new(seg.turn_rate * time) * seg.velocity;
        let along = a.x * pdot.x + a.y * pdot.y;
        let w = pdot * k_meridian + Vector2::new(a.x, a.y) * ((k_parallel - k_meridian) * along);
        Quaternion::new(0.0, -w.y, w.x, 0.0)
    };
    let qdot = |time: f64, q: &Quaternion<f64>| omega(time, q) * *q * 0.5;
    let mut q = *start.orientation.quaternion();
    if smooth {
        let mut f = |time: f64, y: &[f64; 4]| {
            let d = qdot(time, &Quaternion::new(y[0], y[1], y[2], y[3]));
            [d.w, d.i, d.j, d.k]
        };
        for i in 0..n {
            let y = extrapolated_step(&mut f, i as f64 * h, &[q.w, q.i, q.j, q.k], h);
            q = Quaternion::new(y[0], y[1], y[2], y[3]).normalize();
        }
    }
    for i in (0..n).filter(|_| !smooth) {
        let s = i as f64 * h;
        let k1 = qdot(s, &q);
        let k2 = qdot(s + 0.5 * h, &(q + k1 * (0.5 * h)));
        let k3 = qdot(s + 0.5 * h, &(q + k2 * (0.5 * h)));
        let k4 = qdot(s + h, &(q + k3 * h));
        q = (q + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)).normalize();
    }
    // The contact path: Δp = t sinc(kt) ṗ₀ + t (kt/2) sinc²(kt/2) J ṗ₀.
    let (v0, kt) = (seg.velocity, seg.turn_rate * t);
    let half = 0.5 * kt;
    let dp = v0 * (t * sinc(kt)) + Vector2::new(-v0.y, v0.x) * (t * half * sinc(half) * sinc(half));
    Configuration {
        position: start.position + dp,
        orientation: UnitQuaternion::new_normalize(q),
    }
}

/// Upper-plate displacement over the first `t` of `seg` from `start`: the
/// plate translates with the upper contact's material velocity
/// `ω × (p_top − p)` (no slip there, and the lower contact is at rest).
pub(super) fn plate_displacement(
    surface: &Surface,
    start: &Configuration,
    seg: &Segment,
    t: f64,
) -> Vector2<f64> {
    if t <= 0.0 {
        return Vector2::zeros();
    }
    if surface.is_centrally_symmetric() {
        // p_top − c = −(p − c): the upper contact moves at 2ċ, exactly.
        let (a, b) = (
            surface.pose(start).centre,
            surface.pose(&advance(surface, start, seg, t)).centre,
        );
        return 2.0 * Vector2::new(b.x - a.x, b.y - a.y);
    }
    quadrature(surface, start, seg, t).0
}

/// Upper-plate travel (path length) over the first `t` of `seg`.
pub(super) fn plate_travel(surface: &Surface, start: &Configuration, seg: &Segment, t: f64) -> f64 {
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
        (&GAUSS8, ((turning / 3.0).ceil() as usize).clamp(1, 100_000))
    };
    let h = t / pieces as f64;
    let velocity = |time: f64| {
        let c = advance(surface, start, seg, time);
        let pose = surface.pose(&c);
        let pdot = nalgebra::Rotation2::new(seg.turn_rate * time) * seg.velocity;
        let omega = surface.angular_velocity(pose.chart.v, pose.chart.psi, pdot);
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

#[cfg(test)]
mod tests {
    use super::*;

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
        let exact = super::super::ball::advance(&seg, &start, 0.8, 1.5);
        let got = advance(&ball, &start, &seg, 1.5);
        assert!(exact.position_distance(&got) < 1e-11);
        assert!(exact.rotation_distance(&got) < 1e-11);
    }

    /// The extrapolated integration of a segment that is neither g₁ nor g₂
    /// agrees with the independent rigid-body RK4 at a step fine enough to
    /// be exact to ~1e-13 (docs/MATH.md §10(g): the executor's error per
    /// plan is at most 1e-10; here per long, turning segment far below).
    #[test]
    fn extrapolated_segments_match_a_fine_rigid_body_rk4() {
        for shape in crate::shape::test_bodies() {
            let s = Surface::new(&shape).unwrap();
            let start = Configuration {
                position: Vector2::new(0.5, -1.0),
                orientation: UnitQuaternion::from_scaled_axis(Vector3::new(0.9, -0.4, 0.3)),
            };
            let seg = Segment {
                duration: 4.0,
                velocity: Vector2::new(0.7, 0.4),
                turn_rate: 0.6,
            };
            let got = advance(&s, &start, &seg, seg.duration);
            let reference = crate::check::integrate_body_rk4(&s, &start, &[seg], 2e-5);
            let (dp, dr) = (
                got.position_distance(&reference),
                got.rotation_distance(&reference),
            );
            assert!(dp < 1e-11 && dr < 1e-11, "{shape:?}: {dp:e} {dr:e}");
        }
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
            orientation: s.quaternion_of(&ChartPoint::new(0.0, 0.0, 0.0)),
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
        let shortcut = plate_displacement(&s, &lying, &seg, 1.0);
        assert!((shortcut - disp).norm() < 1e-10, "{shortcut} vs {disp}");
        let end = advance(&s, &lying, &seg, 1.0);
        let dc = s.pose(&end).centre - s.pose(&lying).centre;
        assert!(
            (disp - 2.0 * Vector2::new(dc.x, dc.y)).norm() < 1e-10,
            "{disp} {dc}"
        );
    }
}
