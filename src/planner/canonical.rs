//! The canonical local problem and its seed table.
//!
//! Two symmetries reduce every goal to a two-parameter family. Rolling is
//! right-invariant (`Ṙ = [ω]× R` is unchanged by `R ↦ R Q`), so world
//! segments that take the identity to `G` take any `R₀` to `G R₀`; and it is
//! equivariant under turning the plane about the vertical. After one straight
//! *contact roll* that brings the contact point on the ball to the goal's
//! (docs/MATH.md §7a: the orientations then differ by a spin `R_z(β)`), what is
//! left is, up to those symmetries:
//!
//! > from the identity at the origin to `R_z(β)` at `(ρ, 0)`.
//!
//! In the chart whose origin is the identity with its `g₁` heading along
//! `+x`, this is `q₀ = 0`, `q_goal = (0, 0, −β, ρ, 0)`. Its size in the
//! privileged coordinates of the nilpotent approximation (weights 2 for the
//! spin, 3 for the sideways-free translation) is
//! `λ = (β² + |ρ|^{4/3})^{1/4}`, and its direction on the unit homogeneous
//! circle is `θ` with `β = λ² cos θ`, `ρ = λ³ sgn(sin θ)|sin θ|^{3/2}`.
//! Seven-segment solutions scale as `φ ≈ λ φ̂(θ)` for small goals, so the
//! table stores `φ̂ = φ/λ` on a `(θ, λ)` grid, built once by continuation;
//! a query interpolates a seed and Levenberg–Marquardt polishes it.

use super::lm::Problem;
use crate::flows::{Dynamics, Field};
use crate::numeric::{atan2, cos, powf, powi, sin, sin_cos, sort_by_score, SplitMix64};
use nalgebra::{Matrix5, Vector5};
use std::f64::consts::{PI, TAU};
use std::sync::OnceLock;

/// Unknowns of the canonical solve: seven alternating segments.
pub(crate) const N: usize = 7;

const THETA_STEPS: usize = 64;
const LAMBDA_STEPS: usize = 32;
/// Smallest tabulated size: below it `φ/λ` no longer changes (nilpotent limit).
const LAMBDA_MIN: f64 = 0.02;
/// Largest tabulated size: it covers `|ρ| ≤ 14` radii at any spin.
const LAMBDA_MAX: f64 = 2.6;
/// Angle (rad, CCW) of the offset from the `g₁` heading in the canonical
/// problem. Zero would make a pure translation mirror-symmetric about the
/// heading, and there the seven-segment solutions are degenerate (LM stalls
/// at every seed); a skew breaks that symmetry.
pub(crate) const SKEWS: [f64; 2] = [0.84, 0.84 + std::f64::consts::FRAC_PI_2];

/// Iteration cap of the solves that build the table.
const BUILD_ITERATIONS: usize = 80;

/// Size and direction `(λ, θ)` of the canonical goal `(β, ρ)`.
pub(crate) fn homogeneous(beta: f64, rho: f64) -> (f64, f64) {
    let lambda = (beta * beta + powf(rho.abs(), 4.0 / 3.0)).sqrt().sqrt();
    if lambda == 0.0 {
        return (0.0, 0.0);
    }
    let c = beta / (lambda * lambda);
    let s = powf(rho.abs() / powi(lambda, 3), 2.0 / 3.0).copysign(rho);
    (lambda, atan2(s, c).rem_euclid(TAU))
}

/// The canonical goal `(β, ρ)` at `(λ, θ)`.
fn goal_at(lambda: f64, theta: f64) -> (f64, f64) {
    let (s, c) = sin_cos(theta);
    (
        lambda * lambda * c,
        powi(lambda, 3) * powf(s.abs(), 1.5).copysign(s),
    )
}

/// The canonical problem for `(β, ρ)` with privileged residual weights.
pub(crate) fn problem(beta: f64, rho: f64, skew: f64, tolerance: f64) -> Problem {
    let (lambda, _) = homogeneous(beta, rho);
    let l = lambda.clamp(1e-12, 1.0);
    // Privileged coordinates at q₀ = 0 (brackets g₁…g₅ at the origin):
    // c = (Δu, Δv, −Δψ, −(Δy + Δv), Δu − Δx), weights λ, λ, λ², λ³, λ³.
    let basis_inverse = Matrix5::new(
        1.0, 0.0, 0.0, 0.0, 0.0, //
        0.0, 1.0, 0.0, 0.0, 0.0, //
        0.0, 0.0, -1.0, 0.0, 0.0, //
        0.0, -1.0, 0.0, 0.0, -1.0, //
        1.0, 0.0, 0.0, -1.0, 0.0,
    );
    let weights = Matrix5::from_diagonal(&Vector5::new(
        1.0 / l,
        1.0 / l,
        1.0 / (l * l),
        powi(l, -3),
        powi(l, -3),
    ));
    Problem {
        dynamics: Dynamics::UnitSphere,
        length: 1.0,
        first: Field::G1,
        q0: [0.0; 5],
        target: [0.0, 0.0, -beta, rho * cos(skew), rho * sin(skew)],
        scale: weights * basis_inverse,
        max_step: (0.6 * lambda).clamp(1e-9, 0.6),
        tolerance,
    }
}

/// `φ/λ` on the `(θ, λ)` grid; `None` where no solution was found.
pub(crate) struct SeedTable {
    /// Angle of the canonical offset from the `g₁` heading.
    pub skew: f64,
    cells: Vec<Option<[f64; N]>>,
}

impl SeedTable {
    fn lambda_at(j: usize) -> f64 {
        LAMBDA_MIN + (LAMBDA_MAX - LAMBDA_MIN) * j as f64 / (LAMBDA_STEPS - 1) as f64
    }

    fn theta_at(i: usize) -> f64 {
        TAU * i as f64 / THETA_STEPS as f64
    }

    fn get(&self, i: usize, j: usize) -> Option<[f64; N]> {
        self.cells[(i % THETA_STEPS) * LAMBDA_STEPS + j]
    }

    /// The shared tables, one per skew, built on first use.
    pub(crate) fn shared() -> &'static [SeedTable] {
        static TABLES: OnceLock<Vec<SeedTable>> = OnceLock::new();
        TABLES.get_or_init(|| SKEWS.iter().map(|&s| SeedTable::build(s)).collect())
    }

    /// Seeds for `(β, ρ)`, best first: the interpolated one, then the four
    /// surrounding grid entries; with `wide`, instead the twelve entries
    /// around those.
    pub(crate) fn seeds(&self, beta: f64, rho: f64, wide: bool) -> Vec<[f64; N]> {
        let (lambda, theta) = homogeneous(beta, rho);
        let x = theta / TAU * THETA_STEPS as f64;
        let i0 = x.floor() as usize % THETA_STEPS;
        let fx = x - x.floor();
        let y = ((lambda.max(LAMBDA_MIN) - LAMBDA_MIN) / (LAMBDA_MAX - LAMBDA_MIN)
            * (LAMBDA_STEPS - 1) as f64)
            .min((LAMBDA_STEPS - 1) as f64);
        let j0 = (y.floor() as usize).min(LAMBDA_STEPS - 2);
        let fy = y - j0 as f64;
        let corners = [
            (i0, j0, (1.0 - fx) * (1.0 - fy)),
            (i0 + 1, j0, fx * (1.0 - fy)),
            (i0, j0 + 1, (1.0 - fx) * fy),
            (i0 + 1, j0 + 1, fx * fy),
        ];
        let found: Vec<([f64; N], f64)> = corners
            .iter()
            .filter_map(|&(i, j, w)| self.get(i, j).map(|c| (c, w)))
            .collect();
        let mut out = Vec::with_capacity(12);
        if wide {
            // Where the corners' branch folds, a neighbour's branch often
            // still reaches the goal.
            for dj in [-1i64, 0, 1, 2] {
                for di in [-1i64, 0, 1, 2] {
                    let corner = (0..=1).contains(&di) && (0..=1).contains(&dj);
                    let j = j0 as i64 + dj;
                    if corner || j < 0 || j >= LAMBDA_STEPS as i64 {
                        continue;
                    }
                    let i = (i0 as i64 + di).rem_euclid(THETA_STEPS as i64) as usize;
                    if let Some(c) = self.get(i, j as usize) {
                        out.push(std::array::from_fn(|k| lambda * c[k]));
                    }
                }
            }
            return out;
        }
        let consistent = found.len() == 4
            && found.iter().all(|(a, _)| {
                found
                    .iter()
                    .all(|(b, _)| (0..N).all(|k| (a[k] - b[k]).abs() < 0.5))
            });
        if consistent {
            out.push(std::array::from_fn(|k| {
                lambda * found.iter().map(|(c, w)| c[k] * w).sum::<f64>()
            }));
        }
        // Then the corners, nearest (largest weight) first.
        let mut by_weight: Vec<(f64, [f64; N])> = found.iter().map(|&(c, w)| (-w, c)).collect();
        sort_by_score(&mut by_weight);
        out.extend(
            by_weight
                .iter()
                .map(|(_, c)| std::array::from_fn(|k| lambda * c[k])),
        );
        out
    }

    fn build(skew: f64) -> SeedTable {
        let mut cells = vec![None; THETA_STEPS * LAMBDA_STEPS];
        let mut rng = SplitMix64(0x5EED_7AB1E);
        let idx = |i: usize, j: usize| (i % THETA_STEPS) * LAMBDA_STEPS + j;
        // Innermost ring: multistart, continued round the circle, shortest kept.
        let lambda = Self::lambda_at(0);
        let mut previous: Option<[f64; N]> = None;
        for i in 0..THETA_STEPS {
            let (beta, rho) = goal_at(lambda, Self::theta_at(i));
            let p = problem(beta, rho, skew, 1e-13);
            let mut seeds: Vec<[f64; N]> = previous.iter().map(|s| s.map(|x| x * lambda)).collect();
            let restarts = if previous.is_some() { 6 } else { 40 };
            seeds.extend(
                (0..restarts)
                    .map(|_| std::array::from_fn(|_| lambda * 1.6 * (2.0 * rng.next_f64() - 1.0))),
            );
            let best = shortest(&p, &seeds, lambda);
            cells[idx(i, 0)] = best;
            previous = best.or(previous);
        }
        // Then ring by ring outward. Each cell keeps the shortest solution
        // continued from its solved neighbours (the ring inside and the cell
        // before it on its own ring), so a shorter branch found anywhere
        // spreads round the ring.
        for j in 1..LAMBDA_STEPS {
            let lambda = Self::lambda_at(j);
            for i in 0..THETA_STEPS {
                let (beta, rho) = goal_at(lambda, Self::theta_at(i));
                let p = problem(beta, rho, skew, 1e-13);
                let around = [
                    cells[idx(i, j - 1)],
                    cells[idx(i + 1, j - 1)],
                    cells[idx(i + THETA_STEPS - 1, j - 1)],
                    cells[idx(i + THETA_STEPS - 1, j)],
                ];
                let mut seeds: Vec<[f64; N]> = around
                    .iter()
                    .flatten()
                    .map(|s| s.map(|x| x * lambda))
                    .collect();
                if cells[idx(i, j - 1)].is_none() {
                    let scale = lambda.min(1.5) * 1.6;
                    seeds
                        .extend((0..12).map(|_| {
                            std::array::from_fn(|_| scale * (2.0 * rng.next_f64() - 1.0))
                        }));
                }
                cells[idx(i, j)] = shortest(&p, &seeds, lambda);
            }
        }
        SeedTable { skew, cells }
    }
}

/// Scaled solution `φ/λ` of the shortest converged seed.
fn shortest(p: &Problem, seeds: &[[f64; N]], lambda: f64) -> Option<[f64; N]> {
    seeds
        .iter()
        .filter_map(|s| p.solve(s, BUILD_ITERATIONS).ok())
        .map(|sol| (p.path_length(&sol.phi), sol.phi))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, phi)| std::array::from_fn(|k| phi[k] / lambda))
}

/// Whether `(β, ρ)` lies inside the tabulated range.
pub(crate) fn in_range(beta: f64, rho: f64) -> bool {
    beta.abs() <= PI + 1e-12 && homogeneous(beta, rho).0 <= LAMBDA_MAX
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn homogeneous_coordinates_invert() {
        for (beta, rho) in [
            (0.3, -1.2),
            (-2.0, 0.0),
            (0.0, 4.0),
            (1e-6, 1e-9),
            (PI, -TAU),
        ] {
            let (l, t) = homogeneous(beta, rho);
            let (b, r) = goal_at(l, t);
            assert!(
                (b - beta).abs() < 1e-12 && (r - rho).abs() < 1e-12,
                "{beta} {rho}: {b} {r}"
            );
        }
    }

    #[test]
    fn table_covers_the_grid() {
        let t = &SeedTable::shared()[0];
        let missing = t.cells.iter().filter(|c| c.is_none()).count();
        assert!(
            missing * 50 < t.cells.len(),
            "{missing} of {} cells unsolved",
            t.cells.len()
        );
    }
}
