//! Paths of `N` arcs of equal length with a continuous heading (G1), and
//! where the ball ends after rolling along one, with the exact Jacobian.
//!
//! Unknowns `z = (θ₀, L, κ₁ … κ_N)`: the initial heading, the total length
//! (radii) and each arc's curvature (1/radii); each arc is `h = L/N` long and
//! the heading after arc `i` is `θᵢ = θ₀ + h Σ_{j≤i} κⱼ`.
//!
//! In the frame that turns with the heading, the ball's angular velocity is
//! constant along an arc: `wᵢ = (0, 1, −κᵢ)` per unit length (the roll about
//! the lateral axis, less the frame's own turn; docs/MATH.md §5, the closed
//! form of a segment). So with `Eᵢ = exp(h[wᵢ]×)` and `P = E_N ⋯ E₁`,
//!
//! * `R_end = R_z(θ_N) · P · R_z(−θ₀) · R_start`,
//! * `p_end = p_start + Σᵢ Rot(θᵢ₋₁) · h (sinc(κᵢh), (κᵢh/2) sinc²(κᵢh/2))`.
//!
//! A straight lead of length `T` before the arcs (heading `θ₀`) adds
//! `T (cos θ₀, sin θ₀)` to the position and `exp(T[e_y]×)` innermost to `P`.
//!
//! The rotation residual is `log(R_end R_goalᵀ)`; a change `δz` moves
//! `R_end` by `[δφ]× R_end` with world-frame `δφ` given per unknown below.

use crate::numeric::{sin_cos, sinc, sinc_prime};
use crate::so3::{exp_and_left_jacobian, left_jacobian_inverse, log};
use nalgebra::{DMatrix, Matrix3, Vector2, Vector3, Vector5};

/// What a path must reach, relative to its start (radii).
#[derive(Debug, Clone, Copy)]
pub(super) struct Target {
    /// Goal position minus start position.
    pub offset: Vector2<f64>,
    /// `R_goal R_startᵀ`.
    pub turn: Matrix3<f64>,
    /// A straight roll of this length (radii, ≥ 0) at the initial heading
    /// before the arcs: fixed, not an unknown (far goals, `mod.rs`).
    pub lead: f64,
}

impl Target {
    pub(super) fn new(offset: Vector2<f64>, turn: Matrix3<f64>) -> Target {
        Target {
            offset,
            turn,
            lead: 0.0,
        }
    }
}

/// Index of `L` in `z` (`θ₀` is 0, curvatures from 2).
pub(super) const LENGTH: usize = 1;
/// Index of the first curvature in `z`.
pub(super) const FIRST: usize = 2;

/// Most arcs a path may have.
pub(super) const MAX_PIECES: usize = 64;

/// One arc's chord `h (sinc x, (1 − cos x)/x)` (`x = κh`) started along
/// `+x`, and its derivatives in `κ` and in `h`: the planar part of an arc
/// (a body's arcs share it), its sines computed once.
#[derive(Clone, Copy)]
pub(super) struct Arc {
    pub chord: Vector2<f64>,
    pub d_kappa: Vector2<f64>,
    pub d_length: Vector2<f64>,
    /// `(cos x, sin x)`: the heading's turn along the arc.
    pub spin: (f64, f64),
}

pub(super) fn arc(k: f64, h: f64) -> Arc {
    let x = k * h;
    let (s, c) = sin_cos(x);
    // (1 − cos x)/x and its derivative, by series near 0 where they cancel.
    let (v, dv) = if x.abs() < 0.1 {
        let x2 = x * x;
        (
            x * (0.5 - x2 * (1.0 / 24.0 - x2 / 720.0)),
            0.5 - x2 * (1.0 / 8.0 - x2 * (1.0 / 144.0 - x2 / 5760.0)),
        )
    } else {
        ((1.0 - c) / x, (x * s - 1.0 + c) / (x * x))
    };
    let (sx, dsx) = if x.abs() < 0.1 {
        (sinc(x), sinc_prime(x))
    } else {
        (s / x, (x * c - s) / (x * x))
    };
    Arc {
        chord: Vector2::new(sx, v) * h,
        d_kappa: Vector2::new(dsx, dv) * (h * h),
        d_length: Vector2::new(c, s),
        spin: (c, s),
    }
}

/// One arc's rotation `E = exp([v]×)`, `v = h (0, 1, −κ)`, and `J_l(v) e_z`
/// (the one column of the left Jacobian that the curvature's derivative
/// needs), in closed form from `[v]×² = v vᵀ − θ² I` (θ = |v|): with
/// `a = (1 − cos θ)/θ²`, `b = (θ − sin θ)/θ³` (so3.rs),
/// `E = I + sinc θ [v]× + a [v]×²` and `J_l e_z = (a h, −b κh², 1 − b h²)`.
fn arc_turn(k: f64, h: f64) -> (Matrix3<f64>, Vector3<f64>) {
    let (vy, vz) = (h, -k * h);
    let t2 = vy * vy + vz * vz;
    let (a, b, sinc) = if t2 < 1e-6 {
        (0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0, 1.0 - t2 / 6.0)
    } else {
        let theta = t2.sqrt();
        let (hs, hc) = sin_cos(0.5 * theta);
        let s = 2.0 * hs * hc;
        (2.0 * hs * hs / t2, (theta - s) / (t2 * theta), s / theta)
    };
    // [v]× = [[0, −v_z, v_y], [v_z, 0, 0], [−v_y, 0, 0]]; [v]×² = v vᵀ − θ² I.
    let turn = Matrix3::new(
        1.0 - a * t2,
        -sinc * vz,
        sinc * vy,
        sinc * vz,
        1.0 + a * (vy * vy - t2),
        a * vy * vz,
        -sinc * vy,
        a * vy * vz,
        1.0 + a * (vz * vz - t2),
    );
    let jz = Vector3::new(a * vy, b * vy * vz, 1.0 - b * vy * vy);
    (turn, jz)
}

fn rz(a: f64) -> Matrix3<f64> {
    let (s, c) = sin_cos(a);
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// `v` turned by the angle whose `(cos, sin)` is `cs`.
pub(super) fn turn2(cs: (f64, f64), v: &Vector2<f64>) -> Vector2<f64> {
    let (c, s) = cs;
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// The rotation residual `log(R_end R_goalᵀ)` and the position residual, at `z`.
pub(super) fn residual(z: &[f64], target: &Target) -> Vector5<f64> {
    end(z, target, false).0
}

/// Residual and, if asked, its exact Jacobian (5 × len(z)): rows `x, y`
/// (radii), then the rotation's three (rad). At most [`MAX_PIECES`] arcs.
///
/// One pass along the arcs. The world-frame `δφ` of arc `i`'s exponent is
/// carried through the later arcs `Sᵢ = E_N ⋯ E_{i+1} = P Pᵢᵀ` (`Pᵢ = Eᵢ ⋯ E₁`,
/// rotations), so each column needs only `Pᵢᵀ` times a vector, known when
/// the pass reaches arc `i`, and `R_z(θ_N) P` and `J_l⁻¹(log)` once at the
/// end; likewise a chord's derivative turns every later chord, whose sum
/// is the total less the sum so far.
pub(super) fn end(z: &[f64], target: &Target, jacobian: bool) -> (Vector5<f64>, DMatrix<f64>) {
    let n = (z.len() - FIRST).min(MAX_PIECES);
    let h = z[LENGTH] / n as f64;
    let kappa = &z[FIRST..FIRST + n];
    let perp = |v: Vector2<f64>| Vector2::new(-v.y, v.x);
    // The headings' (cos, sin) carried along by each arc's own turn (the
    // same sines, so no more are needed; rounding grows by an ulp per arc).
    let (s0, c0) = sin_cos(z[0]);
    let mut heading = (c0, s0);
    let mut theta_n = z[0];
    let (mut p, mut reach) = if target.lead > 0.0 {
        let t = target.lead;
        (
            exp_and_left_jacobian(&Vector3::new(0.0, t, 0.0)).0,
            Vector2::new(c0, s0) * t,
        )
    } else {
        (Matrix3::identity(), Vector2::zeros())
    };
    // With the Jacobian: column FIRST + i holds, until the end, the chord's
    // own derivative less h·perp(the chords so far) and Pᵢᵀ J_l(h wᵢ) e_z;
    // the L column's sums over the arcs.
    let mut jac = DMatrix::zeros(if jacobian { 5 } else { 0 }, z.len());
    let mut dl_pos = Vector2::zeros();
    let mut dl_phi = Vector3::zeros();
    let mut before = 0.0;
    for (i, &k) in kappa.iter().enumerate() {
        let arc = arc(k, h);
        let (turn, jz) = arc_turn(k, h);
        theta_n += h * k;
        let turned = turn2(heading, &arc.chord);
        p = turn * p;
        if jacobian {
            let own = turn2(heading, &arc.d_kappa) - perp(reach + turned) * h;
            let carried = p.tr_mul(&jz);
            jac.column_mut(FIRST + i)
                .copy_from_slice(&[own.x, own.y, carried.x, carried.y, carried.z]);
            // L (through h = L/N): every exponent grows, every heading turns.
            dl_phi += p.tr_mul(&Vector3::new(0.0, 1.0, -k));
            dl_pos += turn2(heading, &arc.d_length) + perp(turned) * before;
            before += k;
        }
        reach += turned;
        let ((c, s), (dc, ds)) = (heading, arc.spin);
        heading = (c * dc - s * ds, s * dc + c * ds);
    }
    let world = rz(theta_n);
    let ends = world * p;
    let delta = ends * rz(-z[0]) * target.turn.transpose();
    let r = log(&delta);
    let pos = reach - target.offset;
    let res = Vector5::new(pos.x, pos.y, r.x, r.y, r.z);
    if !jacobian {
        return (res, jac);
    }
    let jinv = left_jacobian_inverse(&r);
    let ez = Vector3::z();
    let put = |jac: &mut DMatrix<f64>, col: usize, dp: Vector2<f64>, dphi: Vector3<f64>| {
        let dr = jinv * dphi;
        jac.column_mut(col)
            .copy_from_slice(&[dp.x, dp.y, dr.x, dr.y, dr.z]);
    };
    // θ₀ turns the whole path: positions by J, the rotation at both ends.
    put(&mut jac, 0, perp(reach), ez - ends * ez);
    // κᵢ: the later headings turn by h each (positions), the final heading
    // by h, and Eᵢ's exponent by h (0, 0, −1), carried by Sᵢ = P Pᵢᵀ.
    let all = perp(reach) * h;
    for i in 0..n {
        let col = FIRST + i;
        let c = jac.column(col);
        let own = Vector2::new(c[0], c[1]);
        let carried = Vector3::new(c[2], c[3], c[4]);
        put(&mut jac, col, own + all, ez * h - ends * (carried * h));
    }
    let total: f64 = kappa.iter().sum();
    let scale = 1.0 / n as f64;
    put(
        &mut jac,
        LENGTH,
        dl_pos * scale,
        (ez * total + ends * dl_phi) * scale,
    );
    (res, jac)
}

/// The world-frame segments of the path: `(heading at start, length,
/// curvature)` per arc, lengths in radii.
/// The lead, if any, comes first.
pub(super) fn arcs(z: &[f64], target: &Target) -> Vec<(f64, f64, f64)> {
    let n = z.len() - FIRST;
    let h = z[LENGTH] / n as f64;
    let mut heading = z[0];
    let lead = (target.lead > 0.0).then_some((heading, target.lead, 0.0));
    lead.into_iter()
        .chain(z[FIRST..].iter().map(|&k| {
            let arc = (heading, h, k);
            heading += h * k;
            arc
        }))
        .collect()
}

#[cfg(test)]
// The executor test builds segments with std's sin/cos: a second libm.
#[allow(clippy::disallowed_methods)]
mod tests {
    use super::*;
    use crate::config::Configuration;
    use crate::rolling::{Maneuver, Segment};
    use nalgebra::UnitQuaternion;

    fn sample() -> (Vec<f64>, Target) {
        let z = vec![0.4, 5.0, 0.3, -0.7, 1.2, 0.05, -0.4, 0.9];
        let target = Target {
            offset: Vector2::new(1.0, -2.0),
            turn: *UnitQuaternion::from_scaled_axis(Vector3::new(0.2, 1.0, -0.5))
                .to_rotation_matrix()
                .matrix(),
            lead: 0.0,
        };
        (z, target)
    }

    #[test]
    fn the_end_state_is_what_the_executor_rolls_to() {
        let (z, target) = sample();
        let start = Configuration {
            position: Vector2::new(3.0, 1.0),
            orientation: UnitQuaternion::from_scaled_axis(Vector3::new(-0.3, 0.1, 0.6)),
        };
        for lead in [0.0, 2.5] {
            let target = Target { lead, ..target };
            let segments = arcs(&z, &target)
                .into_iter()
                .map(|(heading, h, k)| Segment {
                    duration: h,
                    velocity: Vector2::new(heading.cos(), heading.sin()),
                    turn_rate: k,
                })
                .collect();
            let end = Maneuver::ball(1.0, start, segments).end();
            let (res, _) = end_of(&z, &target);
            // Residual against a goal: rebuild what the residual measures.
            let r_end = *end.orientation.to_rotation_matrix().matrix();
            let r_goal = target.turn * start.orientation.to_rotation_matrix().matrix();
            let want_rot = log(&(r_end * r_goal.transpose()));
            let want_pos = end.position - start.position - target.offset;
            assert!((Vector2::new(res[0], res[1]) - want_pos).norm() < 1e-12);
            assert!((Vector3::new(res[2], res[3], res[4]) - want_rot).norm() < 1e-12);
        }
    }

    fn end_of(z: &[f64], target: &Target) -> (Vector5<f64>, DMatrix<f64>) {
        end(z, target, true)
    }

    #[test]
    fn jacobian_matches_central_differences() {
        let (z, target) = sample();
        for lead in [0.0, 2.5] {
            let target = Target { lead, ..target };
            let (_, jac) = end_of(&z, &target);
            let h = 1e-6;
            for c in 0..z.len() {
                let (mut a, mut b) = (z.clone(), z.clone());
                a[c] += h;
                b[c] -= h;
                let fd = (residual(&a, &target) - residual(&b, &target)) / (2.0 * h);
                for row in 0..5 {
                    assert!(
                        (fd[row] - jac[(row, c)]).abs() < 1e-7,
                        "row {row} col {c}: {} vs {}",
                        fd[row],
                        jac[(row, c)]
                    );
                }
            }
        }
    }
}
