//! Straight rolls of the unit ball (docs/MATH.md §9): the boundary
//! equations of a sequence of rolls with their exact Jacobian, the
//! closed-form rotation of three rolls of given lengths (both roots at
//! once, and the distance the rolls go before their common heading), the
//! two-roll re-orientation family, and the descents that shorten a
//! solution along its family, each three-roll descent leaving its path so
//! that a later one that reaches it stops there (docs/MATH.md §9(b)).
//! Used by the straight planner.
//!
//! A roll is `(ℓ, θ)`: a rotation by `ℓ` (radii of path) about the
//! horizontal axis `a = (cos θ, sin θ, 0)`, i.e. the unit quaternion
//! `(cos ℓ/2, sin ℓ/2 cos θ, sin ℓ/2 sin θ, 0)`, while the centre moves by
//! `ℓ a × e_z = ℓ (sin θ, −cos θ)` (docs/MATH.md §1, §5: `ω = e_z × v / r`).
//! Rolls compose on the left, `G = h_N ⋯ h_1`; the centre's displacement
//! `Δ` is `Σ ℓ_k a_k × e_z`, i.e. `Σ ℓ_k e^{iθ_k} = iΔ` as complex numbers.
//!
//! Everything here works on fixed-size arrays: a plan evaluates the
//! Jacobian a few hundred times, and neither allocation nor a general
//! factorisation belongs in that loop.

use crate::numeric::{atan2, cholesky5, cholesky5_solve, sin_cos};
#[cfg(test)]
use nalgebra::Quaternion;
use nalgebra::{UnitQuaternion, Vector2};

type Complex = nalgebra::Complex<f64>;

/// Most rolls of one sequence.
pub(super) const MAX_ROLLS: usize = 4;
const MAX_UNKNOWNS: usize = 2 * MAX_ROLLS;

/// Residual (radii, rad) to which a trial step of a descent is projected:
/// the planner polishes the minimum to its own tolerance afterwards, so a
/// trial needs only enough to compare lengths (1e-9 of a radius against
/// length differences the descents resolve to 1e-9 relative); the
/// tighter 1e-11/1e-13 of before cost a Gauss–Newton iteration a step.
const TRIAL_TOLERANCE_CURVE: f64 = 1e-9;
/// The same for the four-roll descent, whose steps are larger.
const TRIAL_TOLERANCE_FAMILY: f64 = 1e-8;

/// A quaternion `[w, x, y, z]`.
pub(super) type Quat = [f64; 4];

/// Unknowns `(ℓ₁ … ℓ_n, θ₁ … θ_n)`.
pub(super) type Unknowns = [f64; MAX_UNKNOWNS];

/// The five boundary residuals: rotation (vector part of `Ḡ q`), position.
type Residual = [f64; 5];

fn qmul(a: &Quat, b: &Quat) -> Quat {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// The quaternion of a roll and its derivatives in `ℓ` and `θ`, and
/// `(cos θ, sin θ)`.
fn roll(l: f64, theta: f64) -> (Quat, Quat, Quat, [f64; 2]) {
    let (s, c) = sin_cos(0.5 * l);
    let (st, ct) = sin_cos(theta);
    (
        [c, s * ct, s * st, 0.0],
        [-0.5 * s, 0.5 * c * ct, 0.5 * c * st, 0.0],
        [0.0, -s * st, s * ct, 0.0],
        [ct, st],
    )
}

fn dot(a: &Unknowns, b: &Unknowns, m: usize) -> f64 {
    (0..m).map(|k| a[k] * b[k]).sum()
}

fn norm(a: &Unknowns, m: usize) -> f64 {
    dot(a, a, m).sqrt()
}

/// The boundary-value problem of `n` rolls from the identity at the origin
/// to the rotation `goal` at the complex point `target = iΔ` (radii).
#[derive(Debug, Clone, Copy)]
pub(super) struct Rolls {
    pub n: usize,
    pub goal: Quat,
    pub target: Vector2<f64>,
}

/// The equations linearised at a point: residual, exact Jacobian
/// (5 × 2n) and the Cholesky factor of `J Jᵀ`, lightly damped: where the
/// goal has a symmetry (a spin in place can be turned about the vertical)
/// the equations are dependent and `J Jᵀ` is singular; the damped steps
/// are still the min-norm ones to rounding.
#[derive(Debug, Clone, Copy)]
pub(super) struct Local {
    pub f: Residual,
    jac: [[f64; MAX_UNKNOWNS]; 5],
    m: usize,
    chol: [[f64; 5]; 5],
}

impl Local {
    /// `(J Jᵀ)⁻¹ r`.
    fn solve(&self, r: &Residual) -> Residual {
        cholesky5_solve(&self.chol, r)
    }

    fn transpose_times(&self, y: &Residual) -> Unknowns {
        let mut d = [0.0; MAX_UNKNOWNS];
        for (k, dk) in d[..self.m].iter_mut().enumerate() {
            *dk = (0..5).map(|r| self.jac[r][k] * y[r]).sum();
        }
        d
    }

    /// The Gauss–Newton step of least norm, `−Jᵀ (J Jᵀ)⁻¹ f`.
    pub fn newton_step(&self) -> Unknowns {
        let d = self.transpose_times(&self.solve(&self.f));
        d.map(|v| -v)
    }

    /// `v` projected on the null space of `J`: the tangent space of the
    /// solutions (for three rolls, the family's tangent line).
    pub fn tangential(&self, v: &Unknowns) -> Unknowns {
        let jv: Residual = std::array::from_fn(|r| dot(&self.jac[r], v, self.m));
        let back = self.transpose_times(&self.solve(&jv));
        let mut t = *v;
        for k in 0..self.m {
            t[k] -= back[k];
        }
        t
    }

    /// Largest residual.
    pub fn error(&self) -> f64 {
        self.f.iter().fold(0.0, |a, v| a.max(v.abs()))
    }
}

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
    /// position error), its exact Jacobian and the factor of `J Jᵀ`.
    /// Column `ℓ_k` of the rotation rows is the vector part of
    /// `Ḡ h_n ⋯ h_{k+1} · ∂h_k · h_{k−1} ⋯ h_1`; the left and right
    /// products are accumulated once.
    pub fn linearize(&self, x: &Unknowns) -> Local {
        let n = self.n;
        let m = 2 * n;
        let mut h = [[0.0; 4]; MAX_ROLLS];
        let mut dl = [[0.0; 4]; MAX_ROLLS];
        let mut dt = [[0.0; 4]; MAX_ROLLS];
        let mut dir = [[0.0; 2]; MAX_ROLLS];
        for k in 0..n {
            (h[k], dl[k], dt[k], dir[k]) = roll(x[k], x[n + k]);
        }
        // Counting rolls from 0: right[k] = h_{k−1} ⋯ h_0 and
        // left[k] = Ḡ h_{n−1} ⋯ h_{k+1}, the factors either side of roll k.
        let mut right = [[1.0, 0.0, 0.0, 0.0]; MAX_ROLLS];
        for k in 1..n {
            right[k] = qmul(&h[k - 1], &right[k - 1]);
        }
        let mut left = [[0.0; 4]; MAX_ROLLS];
        left[n - 1] = [self.goal[0], -self.goal[1], -self.goal[2], -self.goal[3]];
        for k in (0..n - 1).rev() {
            left[k] = qmul(&left[k + 1], &h[k + 1]);
        }
        let e = qmul(&left[0], &h[0]);
        let sign = if e[0] < 0.0 { -1.0 } else { 1.0 };
        let mut f = [sign * e[1], sign * e[2], sign * e[3], 0.0, 0.0];
        let mut jac = [[0.0; MAX_UNKNOWNS]; 5];
        let mut p = -self.target;
        for k in 0..n {
            p += Vector2::new(dir[k][0], dir[k][1]) * x[k];
            for (col, d) in [(k, &dl[k]), (n + k, &dt[k])] {
                let dq = qmul(&qmul(&left[k], d), &right[k]);
                for r in 0..3 {
                    jac[r][col] = sign * dq[r + 1];
                }
            }
            jac[3][k] = dir[k][0];
            jac[4][k] = dir[k][1];
            jac[3][n + k] = -x[k] * dir[k][1];
            jac[4][n + k] = x[k] * dir[k][0];
        }
        f[3] = p.x;
        f[4] = p.y;
        Local {
            f,
            jac,
            m,
            chol: damped_cholesky(&jac, m),
        }
    }

    /// Min-norm Gauss–Newton from `x` onto the solution set (steps capped
    /// at 0.5), until every residual is below `tolerance`: the point and
    /// the equations linearised there, or `None` if it does not get there
    /// in `max_iterations`. `effort` counts the Jacobians evaluated.
    pub fn project(
        &self,
        mut x: Unknowns,
        tolerance: f64,
        max_iterations: usize,
        effort: &mut usize,
    ) -> Option<(Unknowns, Local)> {
        let m = 2 * self.n;
        for _ in 0..=max_iterations {
            *effort += 1;
            let local = self.linearize(&x);
            let error = local.error();
            if error <= tolerance {
                return Some((x, local));
            }
            let step = local.newton_step();
            let length = norm(&step, m);
            if !length.is_finite() || !error.is_finite() {
                return None;
            }
            let scale = if length > 0.5 { 0.5 / length } else { 1.0 };
            for k in 0..m {
                x[k] += step[k] * scale;
            }
        }
        None
    }

    /// Path length `Σ|ℓ_k|` (radii).
    pub fn length(&self, x: &Unknowns) -> f64 {
        x[..self.n].iter().map(|l| l.abs()).sum()
    }

    /// `∇L`: the signs of the lengths (the headings do not count).
    fn gradient(&self, x: &Unknowns) -> Unknowns {
        let mut g = [0.0; MAX_UNKNOWNS];
        for k in 0..self.n {
            g[k] = if x[k] < 0.0 { -1.0 } else { 1.0 };
        }
        g
    }

    /// A unit tangent of the family at a solution: `v` projected on the
    /// null space and normalised (`None` where the projection vanishes).
    fn unit_tangent(&self, local: &Local, v: &Unknowns) -> Option<Unknowns> {
        let t = local.tangential(v);
        let size = norm(&t, 2 * self.n);
        (size > 1e-300 && size.is_finite()).then(|| t.map(|c| c / size))
    }

    /// Shortens a three-roll solution near `x` to a local minimum of the
    /// length along its one-parameter family (docs/MATH.md §9(b)): a 1-D
    /// minimisation along the curve. Each step moves along the unit
    /// tangent `t` (oriented downhill, `D = ∇L·t < 0`) and projects back by
    /// Gauss–Newton; a step that passes the minimum (`D` changes sign)
    /// is followed by the secant step back, one that lengthens the plan
    /// by the minimum of the quadratic through `L` and `D`. Stops where
    /// `|D|` < 1e-9, the step is below 1e-10 or after `max_steps`; or on
    /// reaching the path of a descent in `known` (a point of the same
    /// curve it passed through, [`Descent::passes_near`]): downhill from
    /// there along the curve is the way that descent went, so its minimum
    /// is returned without walking it again.
    pub fn descend_curve(
        &self,
        x: Unknowns,
        known: &[Descent],
        max_steps: usize,
        effort: &mut usize,
    ) -> Option<Descent> {
        let m = 2 * self.n;
        let (mut x, local) = self.project(x, 1e-11, 12, effort)?;
        let mut t = self.unit_tangent(&local, &self.gradient(&x))?.map(|v| -v);
        let mut slope = dot(&self.gradient(&x), &t, m);
        let mut length = self.length(&x);
        let mut step: f64 = 0.5;
        let mut path = Vec::with_capacity(16);
        let mut lengths = Vec::with_capacity(16);
        for _ in 0..max_steps {
            if let Some(k) = known.iter().find(|k| k.passes_near(&x, self.n)) {
                path.push(x);
                lengths.push(length);
                return Some(Descent {
                    path,
                    lengths,
                    minimum: k.minimum,
                    minimum_length: k.minimum_length,
                });
            }
            path.push(x);
            lengths.push(length);
            if slope > -1e-9 || step < 1e-10 {
                break;
            }
            let mut y = x;
            for k in 0..m {
                y[k] += step * t[k];
            }
            let Some((y, local)) = self.project(y, TRIAL_TOLERANCE_CURVE, 6, effort) else {
                step *= 0.25;
                continue;
            };
            let Some(ty) = self.unit_tangent(&local, &t) else {
                step *= 0.25;
                continue;
            };
            let slope_y = dot(&self.gradient(&y), &ty, m);
            let length_y = self.length(&y);
            if length_y >= length {
                // Too far: the minimum of the quadratic with this length,
                // slope and end value.
                let curvature = 2.0 * (length_y - length - slope * step);
                let q = if curvature > 0.0 {
                    -slope * step * step / curvature
                } else {
                    0.25 * step
                };
                step = q.clamp(0.1 * step, 0.5 * step);
                continue;
            }
            if slope_y >= 0.0 {
                // Past the minimum but shorter: turn round, secant step back.
                let back = step * slope_y / (slope_y - slope);
                (x, length) = (y, length_y);
                t = ty.map(|v| -v);
                slope = -slope_y;
                step = back.clamp(1e-12, 0.9 * step);
                continue;
            }
            // Still downhill: on, by the secant estimate of the minimum.
            let next = if slope_y > slope {
                (1.1 * step * slope_y / (slope - slope_y)).clamp(0.3 * step, 3.0 * step)
            } else {
                2.0 * step
            };
            (x, length, t, slope) = (y, length_y, ty, slope_y);
            step = next.min(1.0);
        }
        Some(Descent {
            path,
            lengths,
            minimum: x,
            minimum_length: length,
        })
    }

    /// Shortens a solution along its family of any dimension
    /// (docs/MATH.md §9(c)): steps along the projection of `−∇L` on the
    /// null space of the Jacobian, each followed by a Gauss–Newton
    /// projection back onto the solutions, the step doubled after a
    /// success and halved after a failure; stops at a KKT point (projected
    /// gradient below 1e-10), a step below 1e-10 or after `max_steps`.
    /// A length may pass through zero (lengths are unsigned; the plan has
    /// then lost a roll, which the planner prunes).
    pub fn descend(&self, x: Unknowns, max_steps: usize, effort: &mut usize) -> Option<Unknowns> {
        let m = 2 * self.n;
        let (mut x, mut local) = self.project(x, 1e-11, 20, effort)?;
        let mut step: f64 = 0.25;
        let mut length = self.length(&x);
        for _ in 0..max_steps {
            let d = local.tangential(&self.gradient(&x)).map(|v| -v);
            let size = norm(&d, m);
            if size.is_nan() || size <= 1e-10 {
                break;
            }
            let mut moved = false;
            while step > 1e-10 {
                let mut y = x;
                for k in 0..m {
                    y[k] += step * d[k] / size;
                }
                if let Some((p, lp)) = self.project(y, TRIAL_TOLERANCE_FAMILY, 8, effort) {
                    let l = self.length(&p);
                    if l < length - 1e-15 * length.max(1.0) {
                        (x, local, length, moved) = (p, lp, l, true);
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
        Some(x)
    }
}

/// One descent along the three-roll family: the points it passed
/// through, downhill, and the minimum it reached.
#[derive(Debug, Clone)]
pub(super) struct Descent {
    path: Vec<Unknowns>,
    lengths: Vec<f64>,
    pub minimum: Unknowns,
    minimum_length: f64,
}

/// Distance (radii and rad) within which a point counts as on a descent's path:
/// 0.02 plus the sagitta of a chord of length `c` on a curve of curvature
/// up to 1, `c²/8`.
const ON_PATH: f64 = 0.02;

impl Descent {
    /// Whether `x` (`n` rolls) lies on this descent's path: within
    /// [`ON_PATH`] + `c²/8` of one of its chords `c` (the last one ends at
    /// the minimum), headings compared modulo `2π`.
    pub fn passes_near(&self, x: &Unknowns, n: usize) -> bool {
        let m = 2 * n;
        let length: f64 = x[..n].iter().map(|l| l.abs()).sum();
        // Along the path the length falls from its first point to the
        // minimum; a point off that range by more than the tolerance
        // (which bounds the change of length, |∇L| = √n ≤ 2) is not on it.
        let slack = 2.0 * (ON_PATH + 0.125);
        if length > self.lengths[0] + slack || length < self.minimum_length - slack {
            return false;
        }
        let diff = |a: &Unknowns, b: &Unknowns| -> Unknowns {
            let mut d = [0.0; MAX_UNKNOWNS];
            for k in 0..m {
                d[k] = if k < n {
                    b[k] - a[k]
                } else {
                    crate::numeric::wrap(b[k] - a[k])
                };
            }
            d
        };
        let points = self.path.len();
        for i in 0..points {
            let a = &self.path[i];
            let (b, lb) = if i + 1 < points {
                (&self.path[i + 1], self.lengths[i + 1])
            } else {
                (&self.minimum, self.minimum_length)
            };
            // The chord's length is at most 1 (the largest step), so its
            // sagitta is at most 1/8: lengths out of range by more than
            // twice the tolerance rule the chord out.
            if length > self.lengths[i] + slack || length < lb - slack {
                continue;
            }
            let (ab, ax) = (diff(a, b), diff(a, x));
            let c2 = dot(&ab, &ab, m);
            let t = if c2 > 0.0 {
                (dot(&ax, &ab, m) / c2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let off: f64 = (0..m)
                .map(|k| {
                    let v = ax[k] - t * ab[k];
                    v * v
                })
                .sum();
            let tol = ON_PATH + 0.125 * c2;
            if off < tol * tol {
                return true;
            }
        }
        false
    }
}

/// The Cholesky factor of `J Jᵀ + μI`, `μ` 1e-14 of its mean diagonal; a
/// pivot that rounding leaves below `μ` (dependent equations) is `√μ`.
fn damped_cholesky(jac: &[[f64; MAX_UNKNOWNS]; 5], m: usize) -> [[f64; 5]; 5] {
    let mut a = [[0.0; 5]; 5];
    for r in 0..5 {
        for c in 0..=r {
            a[r][c] = dot(&jac[r], &jac[c], m);
        }
    }
    let trace: f64 = (0..5).map(|d| a[d][d]).sum();
    let mu = 1e-14 * (trace / 5.0).max(1e-300);
    for (d, row) in a.iter_mut().enumerate() {
        row[d] += mu;
    }
    let floor = mu.sqrt();
    cholesky5(&a, |d| Some(if d > mu { d.sqrt() } else { floor }))
        .expect("a floored pivot never stops the factorisation")
}

/// `|z|` by the crate's own `hypot` (num-complex's `norm` calls the
/// platform's, which differs between native and wasm builds in the last bit).
fn modulus(z: nalgebra::Complex<f64>) -> f64 {
    crate::numeric::hypot(z.re, z.im)
}

/// The headings of three rolls on one branch of the closed form, relative
/// to the second (`E₁ = e^{i(θ₂−θ₁)}`, `E₂ = e^{i(θ₃−θ₂)}`), and `z₂ / e^{iθ₂}`:
/// the second heading is the phase of `G₂ / w` (docs/MATH.md §9(a)).
#[derive(Debug, Clone, Copy)]
pub(super) struct Relative {
    e1: Complex,
    e2: Complex,
    w: Complex,
}

impl Relative {
    /// `|Σ ℓ_k e^{iθ_k}|`: the distance the rolls go does not depend on
    /// the common heading.
    pub fn reach(&self, l: [f64; 3]) -> f64 {
        let s = self.e1.conj() * l[0] + Complex::new(l[1], 0.0) + self.e2 * l[2];
        (s.re * s.re + s.im * s.im).sqrt()
    }

    /// The headings `e^{iθ_k}` for the goal's `G₂ = x + i y`; where
    /// `G₂ = 0` (a spin about the vertical) any `θ₂` will do (the descent
    /// fixes it).
    pub fn phases(&self, goal: &Quat) -> [Complex; 3] {
        let modulus = |z: Complex| (z.re * z.re + z.im * z.im).sqrt();
        let z = Complex::new(goal[1], goal[2]) * self.w.conj();
        let h2 = if modulus(z) > 1e-300 {
            z / modulus(z)
        } else {
            Complex::new(1.0, 0.0)
        };
        [h2 * self.e1.conj(), h2, h2 * self.e2]
    }

    /// `Σ ℓ_k e^{iθ_k}` as a point.
    pub fn end(&self, l: [f64; 3], goal: &Quat) -> Vector2<f64> {
        let [h1, h2, h3] = self.phases(goal);
        let end = h1 * l[0] + h2 * l[1] + h3 * l[2];
        Vector2::new(end.re, end.im)
    }
}

/// The rotation of three rolls of lengths `l` is `goal` for the headings
/// of [`Relative`], one set per branch (the two roots of
/// `P cos δ₁ + Q sin δ₁ = R`, `goal` taken with either sign): the closed
/// form of docs/MATH.md §9(a), both roots from one evaluation of what they
/// share; `half[k] = (sin ℓ_k/2, cos ℓ_k/2)`. `None` where the lengths
/// cannot make that rotation. Moduli by `sqrt`, correctly rounded on every
/// target like `hypot`, and cheaper: the search calls this a few thousand
/// times per plan.
pub(super) fn three_roll_phases(half: [(f64, f64); 3], goal: &Quat) -> [Option<Relative>; 2] {
    type C = Complex;
    let modulus = |z: C| (z.re * z.re + z.im * z.im).sqrt();
    let [(s1, c1), (s2, c2), (s3, c3)] = half;
    let g1 = C::new(goal[0], goal[3]);
    // z₁ = q_w + i q_z = a + b E₁ − E₂ (c + d E₁), E_k = e^{iδ_k}.
    let (a, b, c, d) = (c1 * c2 * c3, -s1 * s2 * c3, c1 * s2 * s3, s1 * c2 * s3);
    let gg = C::new(a, 0.0) - g1;
    // |gg + b E₁| = |c + d E₁|  ⇔  P cos δ₁ + Q sin δ₁ = R.
    let (p, q) = (2.0 * (b * gg.re - c * d), 2.0 * b * gg.im);
    let r = c * c + d * d - gg.norm_sqr() - b * b;
    let m2 = p * p + q * q;
    // |R| > m by a margin rounding cannot bridge: no root, found before
    // the square root (the common case on the search's grid).
    if m2.is_nan() || r * r > 1.000001 * m2 {
        return [None, None];
    }
    let m = m2.sqrt();
    if m <= 1e-14 || r.abs() > m {
        return [None, None];
    }
    let x = r / m;
    let y = (1.0 - x * x).max(0.0).sqrt();
    let axis = C::new(p / m, q / m);
    let root = |y: f64| {
        let e1 = axis * C::new(x, y);
        let den = C::new(c, 0.0) + e1 * d;
        if modulus(den) < 1e-14 {
            return None;
        }
        let e2 = (gg + e1 * b) / den;
        let alpha = C::new(c1 * c2, 0.0) - e1 * (s1 * s2);
        let beta = C::new(c1 * s2, 0.0) + e1 * (s1 * c2);
        let w = beta.conj() * c3 + e2 * alpha.conj() * s3;
        Some(Relative {
            e1,
            e2: e2 / modulus(e2),
            w,
        })
    };
    [root(y), root(-y)]
}

/// The headings `θ_k` of three rolls of lengths `l` whose rotation is
/// `goal` on branch `root` (0 or 1; docs/MATH.md §9(a)).
pub(super) fn three_roll_headings(l: [f64; 3], goal: &Quat, root: usize) -> Option<[f64; 3]> {
    let half = l.map(|l| sin_cos(0.5 * l));
    let h = three_roll_phases(half, goal)[root]?.phases(goal);
    Some(h.map(|h| atan2(h.im, h.re)))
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
            let jac = rolls.linearize(&y).jac;
            for k in 0..2 * n {
                let mut p = y;
                let mut m = y;
                p[k] += 1e-6;
                m[k] -= 1e-6;
                let (fp, fm) = (rolls.linearize(&p).f, rolls.linearize(&m).f);
                for r in 0..5 {
                    let fd = (fp[r] - fm[r]) / 2e-6;
                    assert!((fd - jac[r][k]).abs() < 1e-8, "n {n} row {r} col {k}");
                }
            }
        }
    }

    /// The factor solves `J Jᵀ y = r`, and the tangential part of a vector
    /// is in the null space of `J`.
    #[test]
    fn the_factor_solves_and_the_tangent_is_in_the_null_space() {
        let mut rng = SplitMix64(5);
        for n in [3, 4] {
            let x = random(&mut rng, n);
            let local = Rolls::new(n, &product(&random(&mut rng, n), n), Vector2::new(1.0, 2.0))
                .linearize(&x);
            let r = [0.3, -1.0, 0.2, 0.7, -0.4];
            let y = local.solve(&r);
            for (i, ri) in r.iter().enumerate() {
                let jjt: f64 = (0..5)
                    .map(|j| dot(&local.jac[i], &local.jac[j], 2 * n) * y[j])
                    .sum();
                assert!((jjt - ri).abs() < 1e-9, "n {n} row {i}");
            }
            let t = local.tangential(&random(&mut rng, n));
            for row in &local.jac {
                assert!(dot(row, &t, 2 * n).abs() < 1e-9);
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
            let mut found = 0;
            for sign in [1.0, -1.0] {
                let goal = [sign * q.w, sign * q.i, sign * q.j, sign * q.k];
                for root in 0..2 {
                    if let Some(t) = three_roll_headings(l, &goal, root) {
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

    /// `Relative::reach` is the modulus of the end point, which it finds
    /// without the common heading.
    #[test]
    fn the_reach_is_the_distance_to_the_end() {
        let mut rng = SplitMix64(12);
        for _ in 0..50 {
            let x = random(&mut rng, 3);
            let q = product(&x, 3);
            let q = q.quaternion();
            let l = [x[0], x[1], x[2]];
            let half = l.map(|l| sin_cos(0.5 * l));
            for sign in [1.0, -1.0] {
                let goal = [sign * q.w, sign * q.i, sign * q.j, sign * q.k];
                for r in three_roll_phases(half, &goal).into_iter().flatten() {
                    assert!((r.reach(l) - r.end(l, &goal).norm()).abs() < 1e-12);
                }
            }
        }
    }

    /// A descent started on the path of an earlier one stops at once with
    /// its minimum, and one started elsewhere on another curve does not.
    #[test]
    fn a_descent_that_reaches_a_known_path_takes_its_minimum() {
        let mut rng = SplitMix64(8);
        let x = random(&mut rng, 3);
        let mut end = Vector2::zeros();
        for k in 0..3 {
            let (s, c) = sin_cos(x[3 + k]);
            end += Vector2::new(c, s) * x[k];
        }
        // Σ ℓ e^{iθ} = iΔ: `x` is a solution.
        let rolls = Rolls::new(3, &product(&x, 3), Vector2::new(end.y, -end.x));
        let mut effort = 0;
        let mut seed = x;
        seed[0] += 0.3;
        let first = rolls
            .descend_curve(seed, &[], 60, &mut effort)
            .expect("reaches the family");
        assert!(
            first.path.len() >= 2,
            "a descent of {} points",
            first.path.len()
        );
        let known = [first.clone()];
        let again = first.path[first.path.len() / 2];
        let mut cost = 0;
        let second = rolls.descend_curve(again, &known, 60, &mut cost).unwrap();
        assert_eq!(second.minimum, first.minimum);
        assert!(cost <= 2, "{cost} Jacobians to a known minimum");
        assert!(!first.passes_near(&random(&mut rng, 3), 3));
    }
}
