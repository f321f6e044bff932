//! Paths of `N` equal G1 arcs of a body's contact point (the family of
//! `arcs`), and where the body ends after rolling along one, with the
//! Jacobian from the variational equations (docs/MATH.md §10(g)).
//!
//! The contact point moves on the plate as the ball's centre does in
//! `arcs` (the same chords), but only a body's `g₁` latitude arcs and `g₂`
//! meridian lines have closed-form flows: every other arc is integrated. In
//! the frame that turns with the heading, `R̃ = R_z(−θ) R`, rolling along an
//! arc of curvature κ at unit speed is autonomous,
//!
//! `R̃′ = [Ω(a)]× R̃`, `Ω = (μ a_x a_y, κ_m + μ a_y², −κ)`,
//!
//! with `a = R̃ e_z` the symmetry axis, `κ_m(n_z)` the meridian curvature
//! and `μ(n_z) = (κ_p − κ_m)/(1 − n_z²)` at the contact normal's height
//! `n_z = −a_z` (the curvature form is `K = κ_m I + μ b bᵀ`, `b = (−a_y, a_x)`
//! the parallel's direction times `√(1 − n_z²)`, docs/MATH.md §6). No chart
//! is involved, so the tips are not singular. A left perturbation `[ξ]× R̃`
//! obeys `ξ′ = Ω × ξ + DΩ (ξ × a)`, and one of κ adds `−e_z`. Both are
//! integrated by extrapolation (order 12, `numeric::extrapolated_step`).
//!
//! Lengths are in body sizes, curvatures in 1/size.

use super::arcs::{arc, turn2, FIRST, LENGTH, MAX_PIECES};
use super::optimize::Family;
use crate::numeric::{atan2, cos, extrapolated_step, sin_cos};
use crate::shape::Shape;
use crate::so3::{left_jacobian_inverse, log};
use crate::surface::Surface;
use nalgebra::{DMatrix, Matrix3, Quaternion, UnitQuaternion, Vector2, Vector3, Vector5};
use std::f64::consts::PI;

/// Extrapolation step, in rad of the heading frame's turn: order 12 makes
/// 0.25 rad exact to rounding (the executor takes the same step).
pub(super) const STEP: f64 = 0.25;
/// Most extrapolation steps one path may take (about 2,500 rad of turning):
/// beyond, the path is far longer than any plan and its end is not computed.
const MAX_STEPS: usize = 10_000;
/// Largest feasibility step in the scaled unknowns: twice the ball's (a
/// body's seeds start farther from the goal; at 4 LM gives up on some).
const RESTORE_STEP: f64 = 2.0;
/// Pieces of `n_z ∈ [−1, 1]`, and Chebyshev nodes on each, of the
/// curvature table of a body without closed forms.
const TABLE_PIECES: usize = 16;
const TABLE_NODES: usize = 12;

/// The curvatures at the contact as functions of `n_z`: `(κ_m, μ)` and
/// their derivatives in `n_z`, in 1/size.
#[derive(Debug, Clone)]
pub(super) enum Curvature {
    /// A spheroid of semi-axes `a` (equatorial) and `c` (polar), in sizes:
    /// with `D = √(a² + (c² − a²) n_z²)`, `κ_m = D³/(a²c²)` and
    /// `μ = (c² − a²) D/(a²c²)` (docs/MATH.md §10(g)).
    Spheroid { a: f64, c: f64 },
    /// Chebyshev series of `κ_m` and `μ` (smooth functions of the normal
    /// on a smooth strictly convex body) on each of [`TABLE_PIECES`] equal
    /// pieces of `n_z ∈ [−1, 1]`, interpolating the exact inverse Gauss map
    /// at [`TABLE_NODES`] points of each.
    Table { kappa: Vec<f64>, mu: Vec<f64> },
}

impl Curvature {
    /// The curvatures of `surface`, or `None` for a user profile (a cubic
    /// spline: its curvature has kinks at the knots, which no high-order
    /// integrator crosses at full order).
    pub(super) fn of(surface: &Surface) -> Option<Curvature> {
        let size = surface.size;
        match surface.shape {
            Shape::Sphere { radius } => Some(Curvature::Spheroid {
                a: radius / size,
                c: radius / size,
            }),
            Shape::Spheroid { equatorial, polar } => Some(Curvature::Spheroid {
                a: equatorial / size,
                c: polar / size,
            }),
            Shape::Egg { .. } => Some(Curvature::table(surface)),
            _ => None,
        }
    }

    fn table(surface: &Surface) -> Curvature {
        let m = TABLE_NODES;
        // cos(π k (j + ½)/m) = cos(π i/(2m)) with i = k(2j + 1) mod 4m.
        let cosines: Vec<f64> = (0..4 * m)
            .map(|i| cos(PI * i as f64 / (2 * m) as f64))
            .collect();
        let mut kappa = Vec::with_capacity(TABLE_PIECES * m);
        let mut mu = Vec::with_capacity(TABLE_PIECES * m);
        for piece in 0..TABLE_PIECES {
            let width = 2.0 / TABLE_PIECES as f64;
            let (lo, hi) = (
                -1.0 + piece as f64 * width,
                -1.0 + (piece + 1) as f64 * width,
            );
            let samples: Vec<(f64, f64)> = (0..m)
                .map(|j| {
                    let t = cosines[2 * j + 1];
                    let x = 0.5 * (lo + hi) + 0.5 * (hi - lo) * t;
                    let horizontal = (1.0 - x * x).sqrt();
                    let v = surface.latitude_of_elevation(atan2(x, horizontal));
                    let (parallel, meridian) = surface.principal_curvatures(v);
                    let size = surface.size;
                    (
                        meridian * size,
                        (parallel - meridian) * size / (horizontal * horizontal),
                    )
                })
                .collect();
            for k in 0..m {
                let (mut a, mut b) = (0.0, 0.0);
                for (j, &(kj, mj)) in samples.iter().enumerate() {
                    let c = cosines[(k * (2 * j + 1)) % (4 * m)];
                    a += kj * c;
                    b += mj * c;
                }
                let w = if k == 0 { 1.0 } else { 2.0 } / m as f64;
                kappa.push(a * w);
                mu.push(b * w);
            }
        }
        Curvature::Table { kappa, mu }
    }

    /// `[κ_m, μ, dκ_m/dn_z, dμ/dn_z]` at `n_z`.
    fn at(&self, nz: f64) -> [f64; 4] {
        match self {
            Curvature::Spheroid { a, c } => {
                let (a2, c2) = (a * a, c * c);
                let d = (a2 + (c2 - a2) * nz * nz).sqrt();
                let dd = (c2 - a2) * nz / d;
                let w = 1.0 / (a2 * c2);
                [
                    d * d * d * w,
                    (c2 - a2) * d * w,
                    3.0 * d * d * dd * w,
                    (c2 - a2) * dd * w,
                ]
            }
            Curvature::Table { kappa, mu } => {
                // The piece of n_z, and n_z mapped to [−1, 1] on it.
                let half = 1.0 / TABLE_PIECES as f64;
                let at = ((nz.clamp(-1.0, 1.0) + 1.0) * 0.5 * TABLE_PIECES as f64).floor();
                let piece = (at as usize).min(TABLE_PIECES - 1);
                let mid = -1.0 + (2 * piece + 1) as f64 * half;
                let t = (nz - mid) / half;
                let range = piece * TABLE_NODES..(piece + 1) * TABLE_NODES;
                let (k, dk) = chebyshev(&kappa[range.clone()], t);
                let (m, dm) = chebyshev(&mu[range], t);
                [k, m, dk / half, dm / half]
            }
        }
    }
}

/// A Chebyshev series `Σ cₖ Tₖ(x)` and its derivative, by Clenshaw's
/// recurrence on both (`Tₖ′ = k Uₖ₋₁`).
fn chebyshev(c: &[f64], x: f64) -> (f64, f64) {
    let (mut b1, mut b2) = (0.0, 0.0);
    // Derivative: Σ k cₖ Uₖ₋₁(x), Clenshaw with the U recurrence.
    let (mut d1, mut d2) = (0.0, 0.0);
    for k in (1..c.len()).rev() {
        let b = 2.0 * x * b1 - b2 + c[k];
        b2 = b1;
        b1 = b;
        let d = 2.0 * x * d1 - d2 + k as f64 * c[k];
        d2 = d1;
        d1 = d;
    }
    (x * b1 - b2 + c[0], d1)
}

/// What a body's path must reach, relative to its start (sizes), with the
/// body's curvatures.
#[derive(Debug, Clone)]
pub(super) struct BodyTarget {
    /// Goal contact minus start contact, in sizes.
    pub offset: Vector2<f64>,
    /// Start orientation (body → world).
    pub start: UnitQuaternion<f64>,
    /// Goal orientation.
    pub goal: Matrix3<f64>,
    /// The curvatures at the contact.
    pub curvature: Curvature,
    /// Largest principal curvature (1/size): bounds the turn rate.
    pub bound: f64,
    /// Extrapolation step (rad of turn): [`STEP`] for the final family,
    /// larger for a coarse model of the search.
    pub step: f64,
    /// A straight roll of this length (sizes, ≥ 0) at the initial heading
    /// before the arcs: fixed, not an unknown (far goals, `bodies`).
    pub lead: f64,
}

/// The heading-frame axis field: `a`, `Ω` and `DΩ` (rows) at `q`.
struct Field {
    axis: Vector3<f64>,
    omega: Vector3<f64>,
    d_omega: Matrix3<f64>,
}

impl BodyTarget {
    fn field(&self, q: &[f64], kappa: f64) -> Field {
        let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
        // R e_z for R the rotation of q/|q| (exact for a q off the unit sphere).
        let s = 2.0 / (w * w + x * x + y * y + z * z);
        let axis = Vector3::new(
            s * (x * z + w * y),
            s * (y * z - w * x),
            1.0 - s * (x * x + y * y),
        );
        let [km, mu, dkm, dmu] = self.curvature.at(-axis.z);
        let (ax, ay) = (axis.x, axis.y);
        let omega = Vector3::new(mu * ax * ay, km + mu * ay * ay, -kappa);
        // d/da_z = −d/dn_z.
        let d_omega = Matrix3::new(
            mu * ay,
            mu * ax,
            -dmu * ax * ay,
            0.0,
            2.0 * mu * ay,
            -dkm - dmu * ay * ay,
            0.0,
            0.0,
            0.0,
        );
        Field {
            axis,
            omega,
            d_omega,
        }
    }

    /// Steps of an arc of length `h` and curvature `kappa`.
    fn steps(&self, h: f64, kappa: f64) -> usize {
        let turn = h * (self.bound + kappa.abs());
        if turn.is_finite() {
            ((turn / self.step).ceil() as usize).max(1)
        } else {
            usize::MAX
        }
    }

    /// The heading-frame orientation after an arc, from `q`.
    fn roll(&self, q: [f64; 4], h: f64, kappa: f64, n: usize) -> [f64; 4] {
        let mut f = |_: f64, y: &[f64; 4]| {
            let o = self.field(y, kappa).omega;
            rate(&o, y)
        };
        let dt = h / n as f64;
        let mut y = q;
        for i in 0..n {
            y = extrapolated_step(&mut f, i as f64 * dt, &y, dt);
        }
        y
    }

    /// [`BodyTarget::roll`] with the variational equations: the end, the
    /// map `M` of start perturbations `ξ` to end ones, the end's `ξ` per
    /// unit of κ, and `Ω` at the end (its `ξ` per unit of length).
    fn roll_with_tangents(&self, q: [f64; 4], h: f64, kappa: f64, n: usize) -> ArcEnd {
        let mut f = |_: f64, y: &[f64; 16]| {
            let fld = self.field(&y[..4], kappa);
            let mut out = [0.0; 16];
            out[..4].copy_from_slice(&rate(&fld.omega, &y[..4]));
            for t in 0..4 {
                let xi = Vector3::new(y[4 + 3 * t], y[5 + 3 * t], y[6 + 3 * t]);
                let mut d = fld.omega.cross(&xi) + fld.d_omega * xi.cross(&fld.axis);
                if t == 3 {
                    d.z -= 1.0;
                }
                out[4 + 3 * t..7 + 3 * t].copy_from_slice(d.as_slice());
            }
            out
        };
        let mut y = [0.0; 16];
        y[..4].copy_from_slice(&q);
        (y[4], y[8], y[12]) = (1.0, 1.0, 1.0);
        let dt = h / n as f64;
        for i in 0..n {
            y = extrapolated_step(&mut f, i as f64 * dt, &y, dt);
        }
        let end = [y[0], y[1], y[2], y[3]];
        ArcEnd {
            q: end,
            m: Matrix3::from_column_slice(&y[4..13]),
            d_kappa: Vector3::new(y[13], y[14], y[15]),
            omega: self.field(&end, kappa).omega,
        }
    }
}

/// Straight rolls of a body's contact point by the heading-frame field of
/// this module (`κ = 0`): what the executor does for a straight segment
/// that is no meridian line, with the same scheme and step, but reading
/// the body's closed-form or tabled curvatures instead of its chart. The
/// scene planner's trains of loops are solved with it.
#[derive(Debug, Clone)]
pub(in crate::planner) struct StraightRolls {
    target: BodyTarget,
    size: f64,
}

impl StraightRolls {
    /// For `surface` at extrapolation step `step` (rad of turn); `None` for
    /// a user profile (see [`Curvature::of`]).
    pub(in crate::planner) fn new(surface: &Surface, step: f64) -> Option<Self> {
        let size = surface.size;
        Some(StraightRolls {
            target: BodyTarget {
                offset: Vector2::zeros(),
                start: UnitQuaternion::identity(),
                goal: Matrix3::identity(),
                curvature: Curvature::of(surface)?,
                bound: surface.max_curvature() * size,
                step,
                lead: 0.0,
            },
            size,
        })
    }

    /// The orientation after rolling the contact point straight by `d`
    /// (world units) from `q`.
    pub(in crate::planner) fn roll(
        &self,
        q: &UnitQuaternion<f64>,
        d: &Vector2<f64>,
    ) -> UnitQuaternion<f64> {
        let length = d.norm() / self.size;
        if length == 0.0 {
            return *q;
        }
        let heading = atan2(d.y, d.x);
        let turn = |a: f64| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a);
        let h = (turn(-heading) * q).into_inner();
        let n = self.target.steps(length, 0.0);
        let e = self.target.roll([h.w, h.i, h.j, h.k], length, 0.0, n);
        turn(heading) * UnitQuaternion::new_normalize(Quaternion::new(e[0], e[1], e[2], e[3]))
    }
}

/// `q̇ = ½ (0, Ω) ⊗ q`.
fn rate(o: &Vector3<f64>, q: &[f64]) -> [f64; 4] {
    let (w, v) = (q[0], Vector3::new(q[1], q[2], q[3]));
    let d = o * w + o.cross(&v);
    [-0.5 * o.dot(&v), 0.5 * d.x, 0.5 * d.y, 0.5 * d.z]
}

struct ArcEnd {
    q: [f64; 4],
    m: Matrix3<f64>,
    d_kappa: Vector3<f64>,
    omega: Vector3<f64>,
}

fn matrix(q: &[f64; 4]) -> Matrix3<f64> {
    *UnitQuaternion::new_normalize(Quaternion::new(q[0], q[1], q[2], q[3]))
        .to_rotation_matrix()
        .matrix()
}

fn rz(a: f64) -> Matrix3<f64> {
    let (s, c) = sin_cos(a);
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// A residual no solve accepts: for paths too long to roll.
fn unreachable(len: usize, jacobian: bool) -> (Vector5<f64>, DMatrix<f64>) {
    let jac = if jacobian {
        DMatrix::from_element(5, len, f64::NAN)
    } else {
        DMatrix::zeros(0, 0)
    };
    (Vector5::repeat(f64::NAN), jac)
}

impl Family for BodyTarget {
    fn max_restore_step(&self) -> f64 {
        RESTORE_STEP
    }

    /// Residual (position in sizes, then `log(R_end R_goalᵀ)`) and, if
    /// asked, its Jacobian (5 × len(z)). At most [`MAX_PIECES`] arcs.
    fn end(&self, z: &[f64], jacobian: bool) -> (Vector5<f64>, DMatrix<f64>) {
        let n = (z.len() - FIRST).min(MAX_PIECES);
        let h = z[LENGTH] / n as f64;
        let kappa = &z[FIRST..FIRST + n];
        let steps: Vec<usize> = kappa.iter().map(|&k| self.steps(h, k)).collect();
        let lead_steps = if self.lead > 0.0 {
            self.steps(self.lead, 0.0)
        } else {
            0
        };
        let total = steps.iter().fold(lead_steps, |a, &s| a.saturating_add(s));
        if h.is_nan() || h <= 0.0 || total > MAX_STEPS {
            return unreachable(z.len(), jacobian);
        }
        // The chords, as in `arcs`.
        let (s0, c0) = sin_cos(z[0]);
        let mut heading = [(1.0, 0.0); MAX_PIECES + 1];
        heading[0] = (c0, s0);
        let mut turned = [Vector2::zeros(); MAX_PIECES];
        let mut chords = Vec::with_capacity(n);
        // The lead runs straight along the first arc's heading.
        let mut reach = Vector2::new(c0, s0) * self.lead;
        let mut theta = z[0];
        for i in 0..n {
            let a = arc(kappa[i], h);
            let ((c, s), (dc, ds)) = (heading[i], a.spin);
            heading[i + 1] = (c * dc - s * ds, s * dc + c * ds);
            turned[i] = turn2(heading[i], &a.chord);
            reach += turned[i];
            theta += h * kappa[i];
            chords.push(a);
        }
        // The heading frame at the start: R̃₀ = R_z(−θ₀) R_start.
        let (hs, hc) = sin_cos(0.5 * z[0]);
        let q0 = UnitQuaternion::from_quaternion(Quaternion::new(hc, 0.0, 0.0, -hs)) * self.start;
        let mut q = [q0.w, q0.i, q0.j, q0.k];
        let mut lead_map = Matrix3::identity();
        if lead_steps > 0 {
            if jacobian {
                let e = self.roll_with_tangents(q, self.lead, 0.0, lead_steps);
                (q, lead_map) = (e.q, e.m);
            } else {
                q = self.roll(q, self.lead, 0.0, lead_steps);
            }
        }
        let mut ends = Vec::with_capacity(if jacobian { n } else { 0 });
        for i in 0..n {
            if jacobian {
                let e = self.roll_with_tangents(q, h, kappa[i], steps[i]);
                q = e.q;
                ends.push(e);
            } else {
                q = self.roll(q, h, kappa[i], steps[i]);
            }
        }
        let world = rz(theta);
        let r_end = world * matrix(&q);
        let r = log(&(r_end * self.goal.transpose()));
        let pos = reach - self.offset;
        let res = Vector5::new(pos.x, pos.y, r.x, r.y, r.z);
        if !res.iter().all(|v| v.is_finite()) {
            return unreachable(z.len(), jacobian);
        }
        if !jacobian {
            return (res, DMatrix::zeros(0, 0));
        }
        let mut jac = DMatrix::zeros(5, z.len());
        let jinv = left_jacobian_inverse(&r);
        let ez = Vector3::z();
        let perp = |v: Vector2<f64>| Vector2::new(-v.y, v.x);
        let mut put = |col: usize, dp: Vector2<f64>, dphi: Vector3<f64>| {
            let dr = jinv * dphi;
            jac[(0, col)] = dp.x;
            jac[(1, col)] = dp.y;
            jac[(2, col)] = dr.x;
            jac[(3, col)] = dr.y;
            jac[(4, col)] = dr.z;
        };
        // Backwards: `later` carries a perturbation at the end of arc i to
        // the world at the end (R_z(θ_N) M_N ⋯ M_{i+1}).
        let mut later = world;
        let mut after = Vector2::zeros();
        let mut dl_phi = Vector3::zeros();
        let mut dl_pos = Vector2::zeros();
        let total: f64 = kappa.iter().sum();
        let mut before = total;
        for i in (0..n).rev() {
            before -= kappa[i];
            let e = &ends[i];
            let dphi = ez * h + later * e.d_kappa;
            let dp = turn2(heading[i], &chords[i].d_kappa) + perp(after) * h;
            put(FIRST + i, dp, dphi);
            dl_phi += later * e.omega;
            dl_pos += turn2(heading[i], &chords[i].d_length) + perp(turned[i]) * before;
            after += turned[i];
            later *= e.m;
        }
        // θ₀ turns the start of the heading frame (ξ₀ = −e_z), carried
        // through the lead too, and the end.
        later *= lead_map;
        put(0, perp(reach), ez - later * ez);
        let scale = 1.0 / n as f64;
        put(LENGTH, dl_pos * scale, (ez * total + dl_phi) * scale);
        (res, jac)
    }
}

#[cfg(test)]
// The executor test builds segments with std's sin/cos: a second libm.
#[allow(clippy::disallowed_methods)]
mod tests {
    use super::super::arcs::arcs;
    use super::super::arcs::Target;
    use super::*;
    use crate::config::Configuration;
    use crate::rolling::{Maneuver, Segment};
    use std::sync::Arc;

    fn shapes() -> Vec<Shape> {
        crate::shape::test_bodies().to_vec()
    }

    fn sample(surface: &Surface) -> (Vec<f64>, BodyTarget) {
        let z = vec![0.4, 5.0, 0.3, -0.7, 1.2, 0.05, -0.4, 0.9];
        let target = BodyTarget {
            offset: Vector2::new(1.0, -2.0),
            start: UnitQuaternion::from_scaled_axis(Vector3::new(0.9, -0.4, 0.3)),
            goal: *UnitQuaternion::from_scaled_axis(Vector3::new(0.2, 1.0, -0.5))
                .to_rotation_matrix()
                .matrix(),
            curvature: Curvature::of(surface).unwrap(),
            bound: surface.max_curvature() * surface.size,
            step: STEP,
            lead: 0.0,
        };
        (z, target)
    }

    /// The table of a body without closed forms matches the exact inverse
    /// Gauss map, and the spheroid's closed forms the general formulas.
    #[test]
    fn curvatures_match_the_surface() {
        for shape in shapes() {
            let s = Surface::new(&shape).unwrap();
            let c = Curvature::of(&s).unwrap();
            for i in 0..=400 {
                let nz = -0.9995 + 1.999 * i as f64 / 400.0;
                let v = s.latitude_of_elevation(nz.asin());
                let (kp, km) = s.principal_curvatures(v);
                let (kp, km) = (kp * s.size, km * s.size);
                let [k, mu, dk, dmu] = c.at(nz);
                assert!((k - km).abs() < 1e-12, "{shape:?} {nz}: {k} vs {km}");
                let mu_exact = (kp - km) / (1.0 - nz * nz);
                assert!(
                    (mu - mu_exact).abs() < 1e-10,
                    "{shape:?} {nz}: {mu} vs {mu_exact}"
                );
                let e = 1e-6;
                let (p, m) = (c.at(nz + e), c.at(nz - e));
                assert!((dk - (p[0] - m[0]) / (2.0 * e)).abs() < 1e-6);
                assert!((dmu - (p[1] - m[1]) / (2.0 * e)).abs() < 1e-6);
            }
        }
    }

    /// Every body without a lead, and one with (a far goal's).
    fn cases() -> Vec<(Shape, f64)> {
        let mut out: Vec<(Shape, f64)> = shapes().into_iter().map(|s| (s, 0.0)).collect();
        out.push((shapes()[1].clone(), 3.5));
        out
    }

    #[test]
    fn the_end_state_is_what_the_executor_rolls_to() {
        for (shape, lead) in cases() {
            let s = Arc::new(Surface::new(&shape).unwrap());
            let (z, target) = sample(&s);
            let target = BodyTarget { lead, ..target };
            let start = Configuration {
                position: Vector2::new(3.0, 1.0),
                orientation: target.start,
            };
            let mut flat = Target::new(target.offset, Matrix3::identity());
            flat.lead = lead;
            let segments = arcs(&z, &flat)
                .into_iter()
                .map(|(heading, h, k)| Segment {
                    duration: h,
                    velocity: Vector2::new(heading.cos(), heading.sin()) * s.size,
                    turn_rate: k,
                })
                .collect();
            let end = Maneuver::body(s.clone(), start, segments).end();
            let (res, _) = target.end(&z, false);
            let r_end = *end.orientation.to_rotation_matrix().matrix();
            let want_rot = log(&(r_end * target.goal.transpose()));
            let want_pos = (end.position - start.position) / s.size - target.offset;
            assert!((Vector2::new(res[0], res[1]) - want_pos).norm() < 1e-12);
            let d = (Vector3::new(res[2], res[3], res[4]) - want_rot).norm();
            assert!(d < 1e-11, "{shape:?}: {d:e}");
        }
    }

    #[test]
    fn jacobian_matches_central_differences() {
        for (shape, lead) in cases() {
            let s = Surface::new(&shape).unwrap();
            let (z, target) = sample(&s);
            let target = BodyTarget { lead, ..target };
            let (r0, jac) = target.end(&z, true);
            assert_eq!(r0, target.end(&z, false).0);
            let h = 1e-6;
            for c in 0..z.len() {
                let (mut a, mut b) = (z.clone(), z.clone());
                a[c] += h;
                b[c] -= h;
                let fd = (target.end(&a, false).0 - target.end(&b, false).0) / (2.0 * h);
                for row in 0..5 {
                    assert!(
                        (fd[row] - jac[(row, c)]).abs() < 1e-6,
                        "{shape:?} row {row} col {c}: {} vs {}",
                        fd[row],
                        jac[(row, c)]
                    );
                }
            }
        }
    }
}
