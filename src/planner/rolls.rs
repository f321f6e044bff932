//! Straight rolls of the unit ball (docs/MATH.md §9): the boundary
//! equations of a sequence of rolls with their exact Jacobian, the
//! closed-form rotation of three rolls of given lengths, the two-roll
//! re-orientation family, and the projected descent that shortens a
//! solution along its family. Shared by the straight and Li–Canny planners.
//!
//! A roll is `(ℓ, θ)`: a rotation by `ℓ` (radii of path) about the
//! horizontal axis `a = (cos θ, sin θ, 0)`, i.e. the unit quaternion
//! `(cos ℓ/2, sin ℓ/2 cos θ, sin ℓ/2 sin θ, 0)`, while the centre moves by
//! `ℓ a × e_z = ℓ (sin θ, −cos θ)` (docs/MATH.md §1, §5: `ω = e_z × v / r`).
//! Rolls compose on the left, `G = h_N ⋯ h_1`; the centre's displacement
//! `Δ` is `Σ ℓ_k a_k × e_z`, i.e. `Σ ℓ_k e^{iθ_k} = iΔ` as complex numbers.

use crate::numeric::{atan2, sin_cos};
#[cfg(test)]
use nalgebra::Quaternion;
use nalgebra::{Matrix5, UnitQuaternion, Vector2, Vector5};

/// Most rolls of one sequence.
pub(super) const MAX_ROLLS: usize = 4;
const MAX_UNKNOWNS: usize = 2 * MAX_ROLLS;

/// A quaternion `[w, x, y, z]`.
pub(super) type Quat = [f64; 4];

fn qmul(a: &Quat, b: &Quat) -> Quat {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// The quaternion of a roll and its derivatives in `ℓ` and `θ`.
fn roll(l: f64, theta: f64) -> (Quat, Quat, Quat) {
    let (s, c) = sin_cos(0.5 * l);
    let (st, ct) = sin_cos(theta);
    (
        [c, s * ct, s * st, 0.0],
        [-0.5 * s, 0.5 * c * ct, 0.5 * c * st, 0.0],
        [0.0, -s * st, s * ct, 0.0],
    )
}

/// The boundary-value problem of `n` rolls from the identity at the origin
/// to the rotation `goal` at the complex point `target = iΔ` (radii).
#[derive(Debug, Clone, Copy)]
pub(super) struct Rolls {
    pub n: usize,
    pub goal: Quat,
    pub target: Vector2<f64>,
}

/// Unknowns `(ℓ₁ … ℓ_n, θ₁ … θ_n)`.
pub(super) type Unknowns = [f64; MAX_UNKNOWNS];

impl Rolls {
    /// The problem for a relative rotation and a displacement in radii.
    pub fn new(n: usize, rotation: &UnitQuaternion<f64>, delta: Vector2<f64>) -> Self {
        let q = rotation.quaternion();
        Self {
            n,
            goal: [q.w, q.i, q.j, q.k],
            target: Vector2::new(-delta.y, delta.x),
        }
    }

    /// Residual (rotation error as the vector part of `Ḡ q`, sign-aligned;
    /// position error) and its exact Jacobian (5 × 2n).
    pub fn evaluate(&self, x: &Unknowns) -> (Vector5<f64>, [[f64; MAX_UNKNOWNS]; 5]) {
        let n = self.n;
        let mut h = [[0.0; 4]; MAX_ROLLS];
        let mut dl = [[0.0; 4]; MAX_ROLLS];
        let mut dt = [[0.0; 4]; MAX_ROLLS];
        for k in 0..n {
            (h[k], dl[k], dt[k]) = roll(x[k], x[n + k]);
        }
        // prefix[k] = h_k ⋯ h_1 (prefix[0] = 1), suffix[k] = h_n ⋯ h_{k+1}.
        let mut prefix = [[1.0, 0.0, 0.0, 0.0]; MAX_ROLLS + 1];
        for k in 0..n {
            prefix[k + 1] = qmul(&h[k], &prefix[k]);
        }
        let mut suffix = [[1.0, 0.0, 0.0, 0.0]; MAX_ROLLS + 1];
        for k in (0..n).rev() {
            suffix[k] = qmul(&suffix[k + 1], &h[k]);
        }
        let gbar = [self.goal[0], -self.goal[1], -self.goal[2], -self.goal[3]];
        let e = qmul(&gbar, &prefix[n]);
        let sign = if e[0] < 0.0 { -1.0 } else { 1.0 };
        let mut f = Vector5::new(sign * e[1], sign * e[2], sign * e[3], 0.0, 0.0);
        let mut jac = [[0.0; MAX_UNKNOWNS]; 5];
        let mut p = -self.target;
        for k in 0..n {
            let (st, ct) = sin_cos(x[n + k]);
            p += Vector2::new(ct, st) * x[k];
            for (col, d) in [(k, &dl[k]), (n + k, &dt[k])] {
                let dq = qmul(&gbar, &qmul(&suffix[k + 1], &qmul(d, &prefix[k])));
                for r in 0..3 {
                    jac[r][col] = sign * dq[r + 1];
                }
            }
            jac[3][k] = ct;
            jac[4][k] = st;
            jac[3][n + k] = -x[k] * st;
            jac[4][n + k] = x[k] * ct;
        }
        f[3] = p.x;
        f[4] = p.y;
        (f, jac)
    }

    /// Min-norm Gauss–Newton from `x` onto the solution set (steps capped
    /// at 0.5), until every residual is below `tolerance`; `None` if it
    /// does not get there in `max_iterations`.
    pub fn project(
        &self,
        mut x: Unknowns,
        tolerance: f64,
        max_iterations: usize,
        iterations: &mut usize,
    ) -> Option<Unknowns> {
        let m = 2 * self.n;
        for _ in 0..max_iterations {
            *iterations += 1;
            let (f, jac) = self.evaluate(&x);
            if f.amax() <= tolerance {
                return Some(x);
            }
            let y = damped(&jac, m).lu().solve(&f)?;
            let mut step = [0.0; MAX_UNKNOWNS];
            for (k, s) in step[..m].iter_mut().enumerate() {
                *s = -(0..5).map(|r| jac[r][k] * y[r]).sum::<f64>();
            }
            let norm = step.iter().map(|s| s * s).sum::<f64>().sqrt();
            if !norm.is_finite() {
                return None;
            }
            let scale = if norm > 0.5 { 0.5 / norm } else { 1.0 };
            for k in 0..m {
                x[k] += step[k] * scale;
            }
        }
        let (f, _) = self.evaluate(&x);
        (f.amax() <= tolerance).then_some(x)
    }

    /// Path length `Σ|ℓ_k|` (radii).
    pub fn length(&self, x: &Unknowns) -> f64 {
        x[..self.n].iter().map(|l| l.abs()).sum()
    }

    /// The projection of `−∇L` on the null space of the Jacobian at `x`
    /// (for three rolls a multiple of the family's tangent).
    fn downhill(&self, x: &Unknowns) -> Option<Unknowns> {
        let m = 2 * self.n;
        let (_, jac) = self.evaluate(x);
        let mut g = [0.0; MAX_UNKNOWNS];
        for k in 0..self.n {
            g[k] = if x[k] < 0.0 { -1.0 } else { 1.0 };
        }
        let jg = Vector5::from_fn(|r, _| (0..m).map(|k| jac[r][k] * g[k]).sum::<f64>());
        let y = damped(&jac, m).lu().solve(&jg)?;
        let mut d = [0.0; MAX_UNKNOWNS];
        for k in 0..m {
            d[k] = -(g[k] - (0..5).map(|r| jac[r][k] * y[r]).sum::<f64>());
        }
        Some(d)
    }

    /// Shortens a three-roll solution along its one-parameter family
    /// (docs/MATH.md §9): the length's derivative along the family is
    /// `D = −|P∇L|` downhill; the step is chosen by the secant rule on `D`
    /// (doubled while `D` keeps its sign), each trial point projected back
    /// onto the family by Gauss–Newton. Stops when `|D|` < 1e-9, the step is
    /// below 1e-12, or after `max_steps`.
    pub fn descend_curve(
        &self,
        mut x: Unknowns,
        max_steps: usize,
        iterations: &mut usize,
    ) -> Unknowns {
        let m = 2 * self.n;
        let Some(mut d) = self.downhill(&x) else {
            return x;
        };
        let mut step = 0.25;
        for _ in 0..max_steps {
            let norm = d.iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm.is_nan() || norm <= 1e-9 || step < 1e-12 {
                break;
            }
            let mut trial = x;
            for k in 0..m {
                trial[k] += step * d[k] / norm;
            }
            let Some(p) = self.project(trial, 1e-13, 8, iterations) else {
                step *= 0.25;
                continue;
            };
            let Some(d1) = self.downhill(&p) else { break };
            // Derivative along the old direction: −|d| before, ±|d₁| after.
            let along: f64 = (0..m).map(|k| d1[k] * d[k]).sum::<f64>() / norm;
            let improved = self.length(&p) < self.length(&x);
            if along > 0.0 && improved {
                // Still downhill: accept and go further.
                (x, d) = (p, d1);
                step *= 2.0;
            } else if improved {
                // Past the minimum: accept, secant step back next time.
                let d1n = d1.iter().map(|v| v * v).sum::<f64>().sqrt();
                (x, d) = (p, d1);
                step *= d1n / (norm + d1n);
            } else {
                step *= norm / (norm + along.abs()).max(norm) * 0.5;
            }
        }
        x
    }

    /// Shortens a solution along its family (docs/MATH.md §9): steps along
    /// the projection of `−∇L` on the null space of the Jacobian, each
    /// followed by a Gauss–Newton projection back onto the solutions, with
    /// the step doubled after a success and halved after a failure; stops
    /// at a KKT point (projected gradient below 1e-10), a step below 1e-10
    /// or `max_steps`.
    pub fn descend(&self, mut x: Unknowns, max_steps: usize, iterations: &mut usize) -> Unknowns {
        let m = 2 * self.n;
        let mut step = 0.25;
        let mut length = self.length(&x);
        for _ in 0..max_steps {
            let (_, jac) = self.evaluate(&x);
            let mut g = [0.0; MAX_UNKNOWNS];
            for k in 0..self.n {
                g[k] = if x[k] < 0.0 { -1.0 } else { 1.0 };
            }
            let jg = Vector5::from_fn(|r, _| (0..m).map(|k| jac[r][k] * g[k]).sum::<f64>());
            let Some(y) = damped(&jac, m).lu().solve(&jg) else {
                break;
            };
            let mut d = [0.0; MAX_UNKNOWNS];
            for k in 0..m {
                d[k] = -(g[k] - (0..5).map(|r| jac[r][k] * y[r]).sum::<f64>());
            }
            let norm = d.iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm.is_nan() || norm <= 1e-10 {
                break;
            }
            let mut moved = false;
            while step > 1e-10 {
                let mut trial = x;
                for k in 0..m {
                    trial[k] += step * d[k] / norm;
                }
                if let Some(p) = self.project(trial, 1e-13, 8, iterations) {
                    let l = self.length(&p);
                    if l < length - 1e-15 * length.max(1.0) {
                        (x, length, moved) = (p, l, true);
                        step *= 2.0;
                        break;
                    }
                }
                step *= 0.5;
            }
            if !moved {
                break;
            }
        }
        x
    }
}

/// `J Jᵀ` with a damping of 1e-14 of its mean diagonal: where the goal has
/// a symmetry (a spin in place can be turned about the vertical) the
/// equations are dependent and `J Jᵀ` is singular; the damped step is still
/// the min-norm one to rounding.
fn damped(jac: &[[f64; MAX_UNKNOWNS]; 5], m: usize) -> Matrix5<f64> {
    let mut a = Matrix5::from_fn(|r, c| (0..m).map(|k| jac[r][k] * jac[c][k]).sum::<f64>());
    let mu = 1e-14 * (a.trace() / 5.0).max(1e-300);
    for d in 0..5 {
        a[(d, d)] += mu;
    }
    a
}

/// `|z|` by the crate's own `hypot` (num-complex's `norm` calls the
/// platform's, which differs between native and wasm builds in the last bit).
fn modulus(z: nalgebra::Complex<f64>) -> f64 {
    crate::numeric::hypot(z.re, z.im)
}

/// The rotation of three rolls of lengths `l` is `goal` for the headings
/// returned, one set per branch (`root` 0 or 1, `goal` taken with either
/// sign): the closed form of docs/MATH.md §9. `None` where the lengths
/// cannot make that rotation. Also returns the complex end point
/// `Σ ℓ_k e^{iθ_k}`.
pub(super) fn three_roll_headings(
    half: [(f64, f64); 3],
    l: [f64; 3],
    goal: &Quat,
    root: usize,
) -> Option<([f64; 3], Vector2<f64>)> {
    type C = nalgebra::Complex<f64>;
    let [(s1, c1), (s2, c2), (s3, c3)] = half;
    let g1 = C::new(goal[0], goal[3]);
    let g2 = C::new(goal[1], goal[2]);
    // z₁ = q_w + i q_z = a + b E₁ − E₂ (c + d E₁), E_k = e^{iδ_k}.
    let (a, b, c, d) = (c1 * c2 * c3, -s1 * s2 * c3, c1 * s2 * s3, s1 * c2 * s3);
    let gg = C::new(a, 0.0) - g1;
    // |gg + b E₁| = |c + d E₁|  ⇔  P cos δ₁ + Q sin δ₁ = R.
    let (p, q) = (2.0 * (b * gg.re - c * d), 2.0 * b * gg.im);
    let r = c * c + d * d - gg.norm_sqr() - b * b;
    let m = (p * p + q * q).sqrt();
    if m.is_nan() || m <= 1e-14 || r.abs() > m {
        return None;
    }
    let x = r / m;
    let y = (1.0 - x * x).max(0.0).sqrt();
    let e1 = C::new(p / m, q / m) * C::new(x, if root == 0 { y } else { -y });
    let den = C::new(c, 0.0) + e1 * d;
    if modulus(den) < 1e-14 {
        return None;
    }
    let e2 = (gg + e1 * b) / den;
    let alpha = C::new(c1 * c2, 0.0) - e1 * (s1 * s2);
    let beta = C::new(c1 * s2, 0.0) + e1 * (s1 * c2);
    let w = beta.conj() * c3 + e2 * alpha.conj() * s3;
    // z₂ = x + i y = e^{iθ₂} w; where z₂ = 0 any θ₂ will do (the descent fixes it).
    let z = g2 * w.conj();
    let h2 = if modulus(z) > 1e-300 {
        z / modulus(z)
    } else {
        C::new(1.0, 0.0)
    };
    let (h1, h3) = (h2 * e1.conj(), h2 * e2 / modulus(e2));
    let end = h1 * l[0] + h2 * l[1] + h3 * l[2];
    Some((
        [
            atan2(h1.im, h1.re),
            atan2(h2.im, h2.re),
            atan2(h3.im, h3.re),
        ],
        Vector2::new(end.re, end.im),
    ))
}

/// The two-roll re-orientations of `goal` (docs/MATH.md §9): with
/// `c_k = cos(ℓ_k/2)`, the product of two rolls is `goal` iff
/// `c_a² + c_b² − 2κ c_a c_b = |G_h|²` (κ the scalar part, `G_h` the
/// horizontal part), an ellipse in `(c_a, c_b)` swept by `ψ`; `s_k ≥ 0`.
/// Returns the rolls `(ℓ_a, θ_a)` first, `(ℓ_b, θ_b)` second, or `None`
/// where the sample leaves `[−1, 1]²` or a roll vanishes.
pub(super) fn two_roll(goal: &Quat, psi: f64) -> Option<[(f64, f64); 2]> {
    type C = nalgebra::Complex<f64>;
    let g1 = C::new(goal[0], goal[3]);
    let g2 = C::new(goal[1], goal[2]);
    let kappa = goal[0];
    let h2 = g2.norm_sqr();
    let (sp, cp) = sin_cos(psi);
    let u = (h2 / (1.0 - kappa).max(1e-300)).sqrt() * cp;
    let v = (h2 / (1.0 + kappa).max(1e-300)).sqrt() * sp;
    let (ca, cb) = (
        (u + v) * std::f64::consts::FRAC_1_SQRT_2,
        (u - v) * std::f64::consts::FRAC_1_SQRT_2,
    );
    if ca.abs() > 1.0 || cb.abs() > 1.0 {
        return None;
    }
    let (sa, sb) = ((1.0 - ca * ca).sqrt(), (1.0 - cb * cb).sqrt());
    if sa * sb < 1e-12 {
        return None;
    }
    // z₁ = c_a c_b − s_a s_b E, z₂ = e^{iθ_a}(c_b s_a + s_b c_a E).
    let e = (C::new(ca * cb, 0.0) - g1) / (sa * sb);
    let e = e / modulus(e);
    let w = C::new(cb * sa, 0.0) + e * (sb * ca);
    // z₂ = 0 (a spin about the vertical): every heading θ_a will do.
    let z = g2 * w.conj();
    let ha = if modulus(z) > 1e-300 {
        z / modulus(z)
    } else {
        C::new(1.0, 0.0)
    };
    let hb = ha * e;
    let la = 2.0 * atan2(sa, ca);
    let lb = 2.0 * atan2(sb, cb);
    Some([(la, atan2(ha.im, ha.re)), (lb, atan2(hb.im, hb.re))])
}

/// The unit quaternion of `n` rolls, for tests and checks.
#[cfg(test)]
pub(super) fn product(x: &Unknowns, n: usize) -> UnitQuaternion<f64> {
    let mut q = [1.0, 0.0, 0.0, 0.0];
    for k in 0..n {
        q = qmul(&roll(x[k], x[n + k]).0, &q);
    }
    UnitQuaternion::new_normalize(Quaternion::new(q[0], q[1], q[2], q[3]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::SplitMix64;

    fn random(rng: &mut SplitMix64, n: usize) -> Unknowns {
        let mut x = [0.0; MAX_UNKNOWNS];
        for k in 0..n {
            x[k] = 5.0 * rng.next_f64();
            x[n + k] = std::f64::consts::TAU * rng.next_f64();
        }
        x
    }

    #[test]
    fn jacobian_matches_central_differences() {
        let mut rng = SplitMix64(3);
        for n in [3, 4] {
            let x = random(&mut rng, n);
            let rolls = Rolls::new(n, &product(&x, n), Vector2::new(0.3, -1.0));
            // Away from the solution, where the sign of Ḡq is stable.
            let mut y = x;
            y[0] += 0.2;
            let (_, jac) = rolls.evaluate(&y);
            for k in 0..2 * n {
                let mut p = y;
                let mut m = y;
                p[k] += 1e-6;
                m[k] -= 1e-6;
                let fd = (rolls.evaluate(&p).0 - rolls.evaluate(&m).0) / 2e-6;
                for r in 0..5 {
                    assert!((fd[r] - jac[r][k]).abs() < 1e-8, "n {n} row {r} col {k}");
                }
            }
        }
    }

    #[test]
    fn three_roll_closed_form_reproduces_the_rotation() {
        let mut rng = SplitMix64(9);
        for _ in 0..50 {
            let x = random(&mut rng, 3);
            let g = product(&x, 3);
            let q = g.quaternion();
            let l = [x[0], x[1], x[2]];
            let half = l.map(|l| sin_cos(0.5 * l));
            let mut found = 0;
            for sign in [1.0, -1.0] {
                let goal = [sign * q.w, sign * q.i, sign * q.j, sign * q.k];
                for root in 0..2 {
                    if let Some((t, _)) = three_roll_headings(half, l, &goal, root) {
                        let y = [l[0], l[1], l[2], t[0], t[1], t[2], 0.0, 0.0];
                        assert!(product(&y, 3).angle_to(&g) < 1e-12);
                        found += 1;
                    }
                }
            }
            assert!(found >= 1);
        }
    }

    #[test]
    fn two_roll_family_reproduces_the_rotation() {
        let mut rng = SplitMix64(4);
        for _ in 0..30 {
            let x = random(&mut rng, 3);
            let g = product(&x, 3);
            let q = g.quaternion();
            let mut found = 0;
            for sign in [1.0, -1.0] {
                let goal = [sign * q.w, sign * q.i, sign * q.j, sign * q.k];
                for i in 0..16 {
                    if let Some([(la, ta), (lb, tb)]) = two_roll(&goal, i as f64 * 0.39) {
                        let y = [la, lb, ta, tb, 0.0, 0.0, 0.0, 0.0];
                        assert!(product(&y, 2).angle_to(&g) < 1e-10);
                        found += 1;
                    }
                }
            }
            assert!(found > 0);
        }
    }
}
