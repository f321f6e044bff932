//! Levenberg–Marquardt on the alternating-flow residual with the exact
//! Jacobian (docs/MATH.md §5).
//!
//! The step is the minimum-norm damped step `δ = −Jᵀ (J Jᵀ + μ I)⁻¹ F`,
//! which equals the classical `−(JᵀJ + μI)⁻¹ JᵀF` and works unchanged for 5,
//! 7 or 9 unknowns (only a 5×5 system is ever solved). Steps are capped so
//! that a seed does not jump to a far solution family.

use crate::flows::{Dynamics, Field, State, PSI, U};
use crate::numeric::{cholesky5, cholesky5_solve, wrap};
use nalgebra::{Matrix5, Vector5};

/// Iterations over which progress is measured to detect a stall.
const STALL_WINDOW: usize = 4;
/// A run whose cost fell by less than this factor over the window stalls.
const STALL_RATIO: f64 = 0.6;

/// One alternating-flow boundary-value problem in a chart.
#[derive(Debug, Clone)]
pub(crate) struct Problem {
    /// The triangular system (unit sphere or a body).
    pub dynamics: Dynamics,
    /// Field of the first segment; the others alternate.
    pub first: Field,
    /// Start state (chart coordinates, positions in radii).
    pub q0: State,
    /// Goal state; `u` and `ψ` residuals are taken modulo 2π.
    pub target: State,
    /// Residual preconditioner `S` (privileged-coordinate weights).
    pub scale: Matrix5<f64>,
    /// Largest step norm allowed (same units as φ).
    pub max_step: f64,
    /// Convergence threshold on the unscaled residual (max norm): rad for
    /// the angles, `tolerance · length` for the positions.
    pub tolerance: f64,
    /// Length unit of the positions (1 for the unit sphere, a body's size).
    pub length: f64,
}

/// Most unknowns of a solve (nine alternating segments).
pub(crate) const MAX_UNKNOWNS: usize = crate::flows::JACOBIAN_COLUMNS;

/// A converged solution.
#[derive(Debug, Clone)]
pub(crate) struct Solution {
    /// Flow amplitudes `φᵢ`.
    pub phi: Vec<f64>,
    /// Iterations used.
    pub iterations: usize,
}

/// Amplitudes in a fixed-size buffer: one code path serves 5, 7 and 9
/// unknowns (separate instantiations would cost wasm size, not speed).
type Buffer = [f64; MAX_UNKNOWNS];
pub(crate) type Jacobian = [[f64; MAX_UNKNOWNS]; 5];

/// Every residual within `tolerance` (positions within `tolerance · length`);
/// false for NaN (where `amax`, built on `f64::max`, would ignore it).
fn converged(f: &Vector5<f64>, tolerance: f64, length: f64) -> bool {
    f.iter().enumerate().all(|(i, x)| {
        x.abs()
            <= if i >= 3 {
                tolerance * length
            } else {
                tolerance
            }
    })
}

/// Residual, in ulps of the largest knot coordinate (at least 1 rad or one
/// `length`), that counts as converged whatever the tolerance: the flows
/// round each coordinate to a few ulps of its magnitude along the path, so
/// a smaller tolerance (the planners ask for 1e-3 or 0.1 of theirs, 1e-16
/// at the smallest tolerance accepted) would be met only by chance, after
/// every iteration. The world-frame acceptance test still decides.
const ROUNDING_ULPS: f64 = 8.0;

impl Problem {
    /// All knot states `q₀ … q_N`.
    pub fn knots(&self, phi: &[f64]) -> Vec<State> {
        let mut out = Vec::with_capacity(phi.len() + 1);
        out.push(self.q0);
        for (i, &p) in phi.iter().enumerate() {
            let field = Field::alternating(self.first, i);
            let q = self.dynamics.flow(field, out.last().expect("non-empty"), p);
            out.push(q);
        }
        out
    }

    /// Centre path length (radii) of the sequence `phi` (docs/MATH.md §7b).
    pub fn path_length(&self, phi: &[f64]) -> f64 {
        let knots = self.knots(phi);
        phi.iter()
            .enumerate()
            .map(|(i, &p)| {
                self.dynamics
                    .length(Field::alternating(self.first, i), &knots[i], p)
            })
            .sum()
    }

    /// Whether `f`, the residual at `phi`, is at the rounding floor of the
    /// flows (see [`ROUNDING_ULPS`]). Only tried when `f` is already tiny.
    fn at_floor(&self, f: &Vector5<f64>, phi: &[f64]) -> bool {
        let unit = |i: usize| if i >= 3 { self.length } else { 1.0 };
        if (0..5).any(|i| f[i].abs() > 1e-10 * unit(i)) {
            return false;
        }
        let knots = self.knots(phi);
        (0..5).all(|i| {
            let size = knots
                .iter()
                .fold(self.target[i].abs().max(unit(i)), |m, q| m.max(q[i].abs()));
            f[i].abs() <= ROUNDING_ULPS * f64::EPSILON * size
        })
    }

    /// The unscaled Jacobian `∂q_N/∂φ` (5 × n, n = `phi.len()` ≤
    /// [`MAX_UNKNOWNS`]), exact (docs/MATH.md §5).
    pub fn jacobian(&self, phi: &[f64]) -> Jacobian {
        let n = phi.len().min(MAX_UNKNOWNS);
        let mut buffer = [0.0; MAX_UNKNOWNS];
        buffer[..n].copy_from_slice(&phi[..n]);
        self.evaluate(&buffer, n).1
    }

    /// Unscaled residual `q_N − target`, angles wrapped.
    fn residual(&self, q: &State) -> Vector5<f64> {
        let mut f = Vector5::from_fn(|i, _| q[i] - self.target[i]);
        f[U] = wrap(f[U]);
        f[PSI] = wrap(f[PSI]);
        f
    }

    /// Residual and Jacobian at the first `n` amplitudes of `phi`.
    fn evaluate(&self, phi: &Buffer, n: usize) -> (Vector5<f64>, Jacobian) {
        let mut jac = [[0.0; MAX_UNKNOWNS]; 5];
        let mut q = self.q0;
        for (i, &p) in phi[..n].iter().enumerate() {
            let field = Field::alternating(self.first, i);
            q = self.dynamics.flow_with_jacobian(field, &q, p, &mut jac, i);
        }
        (self.residual(&q), jac)
    }

    /// Runs LM from `seed` (at most [`MAX_UNKNOWNS`] amplitudes) for at most
    /// `max_iterations` iterations; on failure, returns the iterations used.
    pub fn solve(&self, seed: &[f64], max_iterations: usize) -> Result<Solution, usize> {
        let n = seed.len().min(MAX_UNKNOWNS);
        let mut phi = [0.0; MAX_UNKNOWNS];
        phi[..n].copy_from_slice(&seed[..n]);
        let (mut f, mut jac) = self.evaluate(&phi, n);
        let mut fs = self.scale * f;
        let mut cost = fs.norm_squared();
        let mut mu = 1e-3;
        let mut rejections = 0;
        // Cost a few iterations back: LM converges quadratically once near a
        // root, so slow progress far from one means a local minimum.
        let mut history = [f64::INFINITY; STALL_WINDOW];
        // Knot coordinates beyond 100 rad or lengths are rare: above this
        // tolerance the floor cannot be reached first (the default's 1e-12
        // never pays for the check).
        let floor = self.tolerance < ROUNDING_ULPS * f64::EPSILON * 100.0;
        let done = |phi: &Buffer, iterations| Solution {
            phi: phi[..n].to_vec(),
            iterations,
        };
        for it in 0..max_iterations {
            if converged(&f, self.tolerance, self.length) || floor && self.at_floor(&f, &phi[..n]) {
                return Ok(done(&phi, it));
            }
            let slot = it % STALL_WINDOW;
            if it >= STALL_WINDOW && cost > STALL_RATIO * history[slot] && f.amax() > 1e-6 {
                return Err(it);
            }
            history[slot] = cost;
            // Scaled Jacobian S J (5 × n) and the 5 × 5 normal matrix.
            let mut js = [[0.0; MAX_UNKNOWNS]; 5];
            for (r, row) in js.iter_mut().enumerate() {
                for (c, x) in row[..n].iter_mut().enumerate() {
                    *x = (0..5).map(|k| self.scale[(r, k)] * jac[k][c]).sum();
                }
            }
            let mut a: Matrix5<f64> =
                Matrix5::from_fn(|r, c| (0..n).map(|k| js[r][k] * js[c][k]).sum());
            let damping = mu * (a.trace() / 5.0).max(1e-300);
            for d in 0..5 {
                a[(d, d)] += damping;
            }
            let rows = std::array::from_fn(|r| std::array::from_fn(|c| a[(r, c)]));
            let Some(l) = cholesky5(&rows, |d| (d > 0.0).then(|| d.sqrt())) else {
                mu *= 10.0;
                continue;
            };
            let y = Vector5::from(cholesky5_solve(&l, &fs.into()));
            let mut step = [0.0; MAX_UNKNOWNS];
            for (c, x) in step[..n].iter_mut().enumerate() {
                *x = -(0..5).map(|r| js[r][c] * y[r]).sum::<f64>();
            }
            let norm = step.iter().map(|s| s * s).sum::<f64>().sqrt();
            if !norm.is_finite() {
                return Err(it);
            }
            if norm > self.max_step {
                step.iter_mut().for_each(|s| *s *= self.max_step / norm);
            }
            let trial: Buffer = std::array::from_fn(|i| phi[i] + step[i]);
            let (tf, tj) = self.evaluate(&trial, n);
            let tfs = self.scale * tf;
            let tcost = tfs.norm_squared();
            if tcost < cost {
                (phi, f, jac, fs, cost) = (trial, tf, tj, tfs, tcost);
                mu = (mu / 5.0).max(1e-12);
                rejections = 0;
            } else {
                mu *= 6.0;
                rejections += 1;
                if rejections > 6 {
                    return Err(it + 1);
                }
            }
        }
        if converged(&f, self.tolerance, self.length) || floor && self.at_floor(&f, &phi[..n]) {
            Ok(done(&phi, max_iterations))
        } else {
            Err(max_iterations)
        }
    }
}
