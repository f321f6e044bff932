//! The smallest length on the set of paths that reach the goal: feasible
//! points by Gauss–Newton (minimum-norm steps), then Newton's method on the
//! constraint manifold (the null space of the constraints' Jacobian) with
//! the reduced Hessian of the Lagrangian from differences of its exact
//! gradient (forward to steer, central for the evidence), each step
//! followed by a return to the manifold (docs/MATH.md §10(b)).

use super::arcs::{end, Target, FIRST, LENGTH};
use crate::numeric::symmetric_eigen;
use nalgebra::{DMatrix, DVector, Matrix5, Vector5};

/// Eigenvalues and eigenvectors (the columns of `vectors`) of a symmetric matrix.
struct Eigen {
    values: Vec<f64>,
    vectors: DMatrix<f64>,
}

impl Eigen {
    fn of(m: &DMatrix<f64>) -> Eigen {
        let n = m.nrows();
        let (values, v) = symmetric_eigen((0..n * n).map(|k| m[(k / n, k % n)]).collect(), n);
        Eigen {
            values,
            vectors: DMatrix::from_row_slice(n, n, &v),
        }
    }

    fn largest_magnitude(&self) -> f64 {
        self.values.iter().fold(0.0f64, |a, v| a.max(v.abs()))
    }
}

/// A family of paths as the solve sees it: the five boundary residuals
/// at `z` (position, then rotation) and, if asked, their Jacobian
/// (5 × len(z)). The ball's arcs (`arcs`) and a body's (`body_arcs`).
pub(super) trait Family {
    fn end(&self, z: &[f64], jacobian: bool) -> (Vector5<f64>, DMatrix<f64>);
    /// Largest step of the feasibility iteration, in the scaled unknowns.
    fn max_restore_step(&self) -> f64 {
        MAX_RESTORE_STEP
    }
}

impl Family for Target {
    fn end(&self, z: &[f64], jacobian: bool) -> (Vector5<f64>, DMatrix<f64>) {
        end(z, self, jacobian)
    }
}

/// How well a point must meet the five boundary equations (radii, rad)
/// before it counts as feasible: far below the acceptance test, so that
/// world-frame execution, not the solve, sets the end error.
pub(super) const FEASIBLE: f64 = 1e-12;

/// The feasibility bound for a path of length `length` (radii): [`FEASIBLE`]
/// for paths of a radius or more, and `FEASIBLE · L²` below, because a
/// short path's end moves by ~L³ in its weakest directions (continuation),
/// and a slack of 1e-12 there would let the solve shorten the path by
/// leaving the goal; but not below 1e-14, a hundred times the rounding of
/// a product of sixteen rotations.
fn feasible(length: f64) -> f64 {
    let short = length.min(1.0);
    (FEASIBLE * short * short).max(1e-14)
}

/// A point of the family that meets the boundary equations.
#[derive(Debug, Clone)]
pub(super) struct Optimum {
    /// `(θ₀, L, κ₁ … κ_N)`.
    pub z: Vec<f64>,
    /// Newton steps taken.
    pub iterations: usize,
}

/// How much longer (relative) a full Newton step may make the path when it
/// halves the KKT residual: rounding, and the flattest valleys' slope.
const FLAT: f64 = 1e-12;

/// Largest step of the feasibility iteration, in the scaled unknowns.
const MAX_RESTORE_STEP: f64 = 1.0;

/// The Jacobian in the scaled unknowns `ζ = (θ₀, ln L, κ₁L … κ_N L)`: the
/// path's shape apart from its size. A path scaled by `c` has the same
/// `ζ` but for `ln L`, so in `ζ` the problem near the start is the same at
/// every size (its nilpotent approximation, `continuation`), where in `z`
/// the step's norm weighs size against shape by `L⁴` and the steps of
/// small goals go wrong.
fn scaled(mut jac: DMatrix<f64>, z: &[f64]) -> DMatrix<f64> {
    let length = z[LENGTH];
    // Column-major: column k is entries 5k..5k+5.
    let m = jac.as_mut_slice();
    let mut d_log: [f64; 5] = std::array::from_fn(|r| length * m[5 * LENGTH + r]);
    for (i, k) in z[FIRST..].iter().enumerate() {
        let col = &mut m[5 * (FIRST + i)..5 * (FIRST + i) + 5];
        for r in 0..5 {
            d_log[r] -= k * col[r];
            col[r] /= length;
        }
    }
    m[5 * LENGTH..5 * LENGTH + 5].copy_from_slice(&d_log);
    jac
}

/// `z` moved by the scaled step `δζ`.
fn step_scaled(z: &[f64], d: &[f64]) -> Vec<f64> {
    let length = z[LENGTH];
    let next = length * crate::numeric::exp(d[LENGTH]);
    let mut out = Vec::with_capacity(z.len());
    out.extend([z[0] + d[0], next]);
    out.extend(
        z[FIRST..]
            .iter()
            .zip(&d[FIRST..])
            .map(|(k, dk)| (k * length + dk) / next),
    );
    out
}

/// Moves `z` onto the feasible set by Levenberg–Marquardt with minimum-norm
/// steps `δζ = −J̃ᵀ(J̃J̃ᵀ + μD)⁻¹ c` in the scaled unknowns (five equations,
/// more unknowns: the step changes the path's shape and size as little as
/// it can; `D` the diagonal of `J̃J̃ᵀ`, so that rows of different sizes are
/// damped alike). Returns whether it got there.
pub(super) fn restore(z: &mut [f64], target: &impl Family, max_iterations: usize) -> bool {
    restored(z, target, max_iterations).is_some()
}

/// [`restore`], returning the scaled Jacobian `J̃` at the feasible point
/// (the iteration's last evaluation, which Newton needs next).
pub(super) fn restored(
    z: &mut [f64],
    target: &impl Family,
    max_iterations: usize,
) -> Option<DMatrix<f64>> {
    if z[LENGTH].is_nan() || z[LENGTH] <= 0.0 {
        return None;
    }
    let mut mu = 1e-6;
    let (mut c, jac) = target.end(z, true);
    let mut jac = scaled(jac, z);
    let mut cost = c.norm_squared();
    for _ in 0..max_iterations {
        if c.amax() <= feasible(z[LENGTH]) {
            return Some(jac);
        }
        let a = gram(&jac);
        let mut damped = a;
        for d in 0..5 {
            damped[(d, d)] += mu * a[(d, d)].max(1e-300);
        }
        let Some(chol) = damped.cholesky() else {
            mu *= 10.0;
            continue;
        };
        let y = chol.solve(&c);
        let mut step: Vec<f64> = jac.column_iter().map(|col| -col.dot(&y)).collect();
        let norm = step.iter().map(|s| s * s).sum::<f64>().sqrt();
        if !norm.is_finite() {
            return None;
        }
        let cap = target.max_restore_step();
        if norm > cap {
            step.iter_mut().for_each(|s| *s *= cap / norm);
        }
        let trial = step_scaled(z, &step);
        let (tc, tj) = target.end(&trial, true);
        let tcost = tc.norm_squared();
        if tcost < cost {
            z.copy_from_slice(&trial);
            (c, jac, cost) = (tc, scaled(tj, &trial), tcost);
            mu = (mu / 10.0).max(1e-15);
        } else {
            mu *= 10.0;
            if mu > 1e6 {
                return None;
            }
        }
    }
    (c.amax() <= feasible(z[LENGTH])).then_some(jac)
}

/// `J Jᵀ` of a 5 × n Jacobian.
fn gram(jac: &DMatrix<f64>) -> Matrix5<f64> {
    let mut a = Matrix5::zeros();
    for col in jac.as_slice().chunks_exact(5) {
        for r in 0..5 {
            for s in r..5 {
                a[(r, s)] += col[r] * col[s];
            }
        }
    }
    for r in 0..5 {
        for s in 0..r {
            a[(r, s)] = a[(s, r)];
        }
    }
    a
}

/// An orthonormal basis of the null space of the 5 × n matrix `jac` (its
/// rows independent): the last n − 5 columns of `Q = H₁ ⋯ H₅`, the
/// Householder reflections of the QR of `jacᵀ`, formed as `H₁(⋯(H₅ E))`
/// (`E` those columns of the identity; each `Hₖ` touches rows k.. only).
fn null_space(jac: &DMatrix<f64>) -> DMatrix<f64> {
    let n = jac.ncols();
    let mut a = jac.transpose();
    let mut reflections: Vec<(usize, DVector<f64>)> = Vec::with_capacity(5);
    for k in 0..5 {
        let x = a.view((k, k), (n - k, 1)).column(0).clone_owned();
        let alpha = -x[0].signum() * x.norm();
        let mut v = x;
        v[0] -= alpha;
        let vn = v.norm();
        if vn == 0.0 {
            continue;
        }
        v /= vn;
        // A ← (I − 2vvᵀ) A on rows k...
        for col in k..5 {
            let mut d = 0.0;
            for i in 0..n - k {
                d += v[i] * a[(k + i, col)];
            }
            for i in 0..n - k {
                a[(k + i, col)] -= 2.0 * v[i] * d;
            }
        }
        reflections.push((k, v));
    }
    let mut basis = DMatrix::<f64>::zeros(n, n - 5);
    for j in 0..n - 5 {
        basis[(5 + j, j)] = 1.0;
    }
    for (k, v) in reflections.iter().rev() {
        for mut col in basis.column_iter_mut() {
            let tail = &mut col.as_mut_slice()[*k..];
            let d: f64 = tail.iter().zip(v.iter()).map(|(b, v)| b * v).sum();
            tail.iter_mut()
                .zip(v.iter())
                .for_each(|(b, v)| *b -= 2.0 * d * v);
        }
    }
    basis
}

/// The multipliers `λ = −(JJᵀ)⁺J g` for an objective gradient `g` (least
/// squares, so that they exist where the constraints' rows are dependent,
/// as on a straight roll) and the KKT residual `‖g + Jᵀλ‖∞`.
fn multipliers(jac: &DMatrix<f64>, g: &DVector<f64>) -> (Vector5<f64>, f64) {
    let a = gram(jac);
    let b = Vector5::from_fn(|r, _| (0..jac.ncols()).map(|k| jac[(r, k)] * g[k]).sum());
    let lambda = match a.cholesky() {
        Some(c) if full_rank(&c) => -c.solve(&b),
        _ => {
            let e = Eigen::of(&DMatrix::from_fn(5, 5, |r, c| a[(r, c)]));
            let floor = RANK * e.largest_magnitude();
            let mut l = Vector5::zeros();
            for i in 0..5 {
                if e.values[i] > floor {
                    let v = Vector5::from_fn(|r, _| e.vectors[(r, i)]);
                    l -= v * (v.dot(&b) / e.values[i]);
                }
            }
            l
        }
    };
    let kkt = (0..jac.ncols())
        .map(|k| (g[k] + (0..5).map(|r| jac[(r, k)] * lambda[r]).sum::<f64>()).abs())
        .fold(0.0, f64::max);
    (lambda, kkt)
}

/// The gradient of the objective `ζ₁ = ln L` in `ζ`: its unit vector.
/// Minimising `ln L` is minimising `L`; in `ζ` the objective is linear and
/// the KKT residual and the Hessian are dimensionless, the same at every
/// scale of goal.
fn objective(n: usize) -> DVector<f64> {
    DVector::from_fn(n, |k, _| if k == LENGTH { 1.0 } else { 0.0 })
}

/// Relative size below which an eigenvalue of `JJᵀ` counts as zero.
const RANK: f64 = 1e-12;

/// Whether the Cholesky factor of `JJᵀ` shows full rank: every pivot
/// `L_ii²` above [`RANK`] times the largest (cheap; [`rank`] where it fails).
fn full_rank(c: &nalgebra::Cholesky<f64, nalgebra::U5>) -> bool {
    let l = c.l_dirty();
    let pivots = Vector5::from_fn(|i, _| l[(i, i)] * l[(i, i)]);
    pivots.min() > RANK * pivots.max()
}

/// The rank of the symmetric positive semi-definite `JJᵀ`.
fn rank(a: &Matrix5<f64>) -> usize {
    let e = Eigen::of(&DMatrix::from_fn(5, 5, |r, c| a[(r, c)]));
    let floor = RANK * e.largest_magnitude();
    e.values.iter().filter(|&&v| v > floor).count()
}

/// An orthonormal basis of the tangent space `{δ : J δ = 0}` whatever the
/// rank of `J` (the eigenvectors of `JᵀJ` with zero eigenvalue): for the
/// evidence, which may be asked at a point where the rows are dependent.
fn tangent(jac: &DMatrix<f64>) -> DMatrix<f64> {
    let a = gram(jac);
    if rank(&a) == 5 {
        return null_space(jac);
    }
    let e = Eigen::of(&(jac.transpose() * jac));
    let floor = RANK * e.largest_magnitude();
    let keep: Vec<usize> = (0..e.values.len())
        .filter(|&i| e.values[i] <= floor)
        .collect();
    DMatrix::from_fn(jac.ncols(), keep.len(), |r, c| e.vectors[(r, keep[c])])
}

/// How the reduced Hessian's columns are differenced.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Differences {
    /// One extra gradient per column (error ∝ √ε): enough to steer Newton.
    Forward,
    /// Two per column (error ∝ ε^⅔): for the eigenvalue that is reported.
    Central,
}

/// The gradient in `ζ` of the Lagrangian `L + λ·c` at `p`.
fn lagrangian_gradient(p: &[f64], target: &impl Family, lambda: &DVector<f64>) -> DVector<f64> {
    let (_, jac) = target.end(p, true);
    scaled(jac, p).transpose() * lambda + objective(p.len())
}

/// The reduced Hessian `Zᵀ H Z` of the Lagrangian in the scaled unknowns
/// `ζ` at a feasible `z` (`Z` an orthonormal basis of the tangent space of
/// the constraints, `jac` their Jacobian in `ζ`), column by column from
/// differences of the Lagrangian's exact gradient along each basis vector,
/// with the basis. (At a KKT point the signs of its
/// eigenvalues do not depend on the coordinates: a congruence.)
fn reduced(
    z: &[f64],
    target: &impl Family,
    jac: &DMatrix<f64>,
    lambda: &Vector5<f64>,
    differences: Differences,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let basis = match differences {
        Differences::Forward => null_space(jac),
        Differences::Central => tangent(jac),
    };
    let m = basis.ncols();
    if m == 0 {
        // An isolated feasible point (only with fewer arcs than the levels
        // allow): nothing to curve.
        return (basis, DMatrix::zeros(0, 0));
    }
    let lambda = DVector::from_column_slice(lambda.as_slice());
    // ζ's entries are O(1) to O(N·max turn); the steps follow their size.
    let size = 1.0
        + z[FIRST..]
            .iter()
            .fold(0.0f64, |a, k| a.max((k * z[LENGTH]).abs()));
    let here = lagrangian_gradient(z, target, &lambda);
    let along = |j: usize, eps: f64| -> Vec<f64> {
        let d: Vec<f64> = basis.column(j).iter().map(|v| v * eps).collect();
        step_scaled(z, &d)
    };
    let mut w = DMatrix::zeros(m, m);
    for j in 0..m {
        let column = match differences {
            Differences::Forward => {
                let eps = 1e-7 * size;
                basis.transpose() * (lagrangian_gradient(&along(j, eps), target, &lambda) - &here)
                    / eps
            }
            Differences::Central => {
                let eps = 1e-5 * size;
                let a = lagrangian_gradient(&along(j, eps), target, &lambda);
                let b = lagrangian_gradient(&along(j, -eps), target, &lambda);
                basis.transpose() * (a - b) / (2.0 * eps)
            }
        };
        w.set_column(j, &column);
    }
    let w = (&w + w.transpose()) * 0.5;
    (basis, w)
}

/// The smallest eigenvalue of the symmetric `w` (∞ if it is empty), by
/// bisection on `σ` with `W − σI` positive definite exactly when `σ < λ_min`
/// (its Cholesky factor exists), to within 10⁻¹⁵ of `‖W‖_F`: as accurate as
/// an eigen-decomposition and far cheaper, for the evidence, which needs
/// only this one.
fn smallest(w: &DMatrix<f64>) -> f64 {
    let n = w.nrows();
    if n == 0 {
        return f64::INFINITY;
    }
    let norm = w.norm();
    let positive = |sigma: f64| {
        let mut shifted = w.clone();
        for i in 0..n {
            shifted[(i, i)] -= sigma;
        }
        shifted.cholesky().is_some()
    };
    // Every eigenvalue lies in [−‖W‖_F, ‖W‖_F].
    let (mut lo, mut hi) = (
        -norm * (1.0 + 1e-12) - 1e-300,
        norm * (1.0 + 1e-12) + 1e-300,
    );
    while hi - lo > 1e-15 * norm {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if positive(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Minimises `L` from a feasible `z` by Newton steps on the constraint
/// manifold, in the scaled unknowns `ζ` (where small goals are as well
/// conditioned as large ones; in `z` their `JJᵀ` is singular to rounding),
/// until the KKT residual is below `kkt_tolerance`; an indefinite reduced
/// Hessian is made positive by taking its eigenvalues' absolute values
/// (bounded below), so every step descends.
pub(super) fn minimise(
    z: &[f64],
    target: &impl Family,
    max_iterations: usize,
    kkt_tolerance: f64,
) -> Option<Optimum> {
    minimise_from(z.to_vec(), None, target, max_iterations, kkt_tolerance)
}

/// [`minimise`] from a point [`restored`] returned, with its scaled
/// Jacobian (`None`: evaluated here).
pub(super) fn minimise_from(
    mut z: Vec<f64>,
    mut known: Option<DMatrix<f64>>,
    target: &impl Family,
    max_iterations: usize,
    kkt_tolerance: f64,
) -> Option<Optimum> {
    let mut iterations = 0;
    let g = objective(z.len());
    loop {
        let js = match known.take() {
            Some(js) => js,
            None => {
                let (c, jac) = target.end(&z, true);
                // A residual of NaN (a path too long to roll) is not feasible.
                if c.amax().is_nan() || c.amax() > feasible(z[LENGTH]) * 10.0 {
                    return None;
                }
                scaled(jac, &z)
            }
        };
        let (lambda, kkt) = multipliers(&js, &g);
        if kkt <= kkt_tolerance || iterations >= max_iterations {
            return Some(Optimum { z, iterations });
        }
        let (basis, w) = reduced(&z, target, &js, &lambda, Differences::Forward);
        iterations += 1;
        // Reduced gradient and the modified Newton step in the null space.
        let g_red = basis.transpose() * &g;
        let d_red = newton_step(&w, &g_red);
        let descent = g_red.dot(&d_red);
        let dz = &basis * d_red;
        let mut alpha = 1.0;
        let mut moved = false;
        for _ in 0..12 {
            let d: Vec<f64> = dz.iter().map(|v| v * alpha).collect();
            let mut trial = step_scaled(&z, &d);
            let Some(tj) = restored(&mut trial, target, 30) else {
                alpha *= 0.5;
                continue;
            };
            // Armijo on ln L; or, for the full step, a KKT residual halved
            // at a length within rounding of the last: in a valley as flat
            // as a small goal's (nearly a cyclic shift of the curvature, the
            // goal being nearly central in the nilpotent group) the third-
            // order terms of the return to the manifold outweigh the
            // predicted decrease, and Armijo alone would stall.
            let armijo = trial[LENGTH] <= z[LENGTH] * crate::numeric::exp(1e-4 * alpha * descent);
            let polish = alpha == 1.0
                && trial[LENGTH] <= z[LENGTH] * (1.0 + FLAT)
                && multipliers(&tj, &g).1 <= 0.5 * kkt;
            if armijo || polish {
                z = trial;
                known = Some(tj);
                moved = true;
                break;
            }
            alpha *= 0.5;
        }
        if !moved {
            return Some(Optimum { z, iterations });
        }
    }
}

/// Relative curvature below which a direction counts as flat (a symmetry:
/// a spin in place may start at any heading) and gets no Newton step.
const FLAT_CURVATURE: f64 = 1e-9;

/// The modified Newton step `−V|Λ|⁻¹Vᵀg` of the reduced Hessian
/// `W = VΛVᵀ`, flat directions left out, so that every step descends.
/// Where `W` is positive definite with `1/‖W⁻¹‖_F > FLAT_CURVATURE·‖W‖_F`
/// (then every eigenvalue exceeds the cut: `λ_min ≥ 1/‖W⁻¹‖_F`,
/// `λ_max ≤ ‖W‖_F`) the step is `−W⁻¹g`, from a Cholesky factor, with no
/// eigen-decomposition.
fn newton_step(w: &DMatrix<f64>, g: &DVector<f64>) -> DVector<f64> {
    if w.nrows() == 0 {
        return DVector::zeros(0);
    }
    if let Some(chol) = w.clone().cholesky() {
        if 1.0 / chol.inverse().norm() > FLAT_CURVATURE * w.norm() {
            return -chol.solve(g);
        }
    }
    let eigen = Eigen::of(w);
    let largest = eigen.largest_magnitude().max(1e-300);
    let vt_g = eigen.vectors.transpose() * g;
    let scaled_step = DVector::from_fn(vt_g.len(), |i, _| {
        let l = eigen.values[i].abs();
        if l <= FLAT_CURVATURE * largest {
            0.0
        } else {
            vt_g[i] / l
        }
    });
    -(&eigen.vectors * scaled_step)
}

/// The evidence at a final point, in the scaled unknowns `ζ` with the
/// objective `ln L`: the KKT residual and the smallest eigenvalue of the
/// reduced Hessian (central differences).
pub(super) fn evidence(z: &[f64], target: &impl Family) -> (f64, f64) {
    let (_, jac) = target.end(z, true);
    let js = scaled(jac, z);
    let (lambda, kkt) = multipliers(&js, &objective(z.len()));
    let (_, w) = reduced(z, target, &js, &lambda, Differences::Central);
    (kkt, smallest(&w))
}
