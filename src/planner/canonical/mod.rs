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
use crate::numeric::{atan2, cos, powf, powi, sin, sort_by_score};
use nalgebra::{Matrix5, Vector5};
use std::f64::consts::{PI, TAU};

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
    cells: Cells,
}

/// Where a table's cells are.
enum Cells {
    /// Table `index` of `seed_table.bin`, read cell by cell on use.
    Stored { index: usize },
    /// Freshly built (the builder, test code).
    #[cfg(test)]
    Built(Vec<Option<[f64; N]>>),
}

impl SeedTable {
    fn get(&self, i: usize, j: usize) -> Option<[f64; N]> {
        let i = i % THETA_STEPS;
        match &self.cells {
            Cells::Stored { index } => stored_cell(SEED_TABLE, *index, i, j),
            #[cfg(test)]
            Cells::Built(cells) => cells[i * LAMBDA_STEPS + j],
        }
    }

    /// The shared tables, one per skew, read from `seed_table.bin`, which
    /// `builder` (test code) makes and a test checks. Building them costs
    /// 50 ms natively and 150 ms in wasm; a cell is read when a seed needs it
    /// (at most 224 additions), so the first plan costs what any plan costs.
    pub(crate) fn shared() -> &'static [SeedTable] {
        static TABLES: [SeedTable; 2] = [
            SeedTable {
                skew: SKEWS[0],
                cells: Cells::Stored { index: 0 },
            },
            SeedTable {
                skew: SKEWS[1],
                cells: Cells::Stored { index: 1 },
            },
        ];
        &TABLES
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
}

/// Seeds are stored in steps of `1/QUANTUM` of `φ/λ` (|φ/λ| ≤ 8.1 in the
/// table): a seed within 2.5e-4·λ of the built one, which LM polishes the
/// same way; a power of two, so that decoding is exact.
const QUANTUM: f64 = 2048.0;

/// The stored tables (see `builder::encode`).
static SEED_TABLE: &[u8] = include_bytes!("seed_table.bin");

/// Bytes per stored table.
const TABLE_BYTES: usize = THETA_STEPS * LAMBDA_STEPS * N * 2;

/// Cell `(i, j)` of stored table `t` (see `builder::encode` for the
/// layout: per θ column and component, differences along λ, low bytes of
/// every value, then high bytes).
fn stored_cell(bytes: &[u8], t: usize, i: usize, j: usize) -> Option<[f64; N]> {
    if bytes.len() != SKEWS.len() * TABLE_BYTES || t >= SKEWS.len() || j >= LAMBDA_STEPS {
        // Unreachable with the committed file (a test checks it): a missing
        // table only sends every plan to the direct solve.
        return None;
    }
    let count = bytes.len() / 2;
    let value = |n: usize| i16::from_le_bytes([bytes[n], bytes[count + n]]);
    let column = |k: usize| ((t * THETA_STEPS + i) * N + k) * LAMBDA_STEPS;
    if value(column(0) + j) == i16::MIN {
        return None;
    }
    Some(std::array::from_fn(|k| {
        let start = column(k);
        let sum = (0..=j)
            .map(|jj| value(start + jj))
            .filter(|&v| v != i16::MIN)
            .fold(0i16, i16::wrapping_add);
        f64::from(sum) / QUANTUM
    }))
}

/// Whether `(β, ρ)` lies inside the tabulated range.
pub(crate) fn in_range(beta: f64, rho: f64) -> bool {
    beta.abs() <= PI + 1e-12 && homogeneous(beta, rho).0 <= LAMBDA_MAX
}

#[cfg(test)]
mod builder;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_covers_the_grid() {
        let t = &SeedTable::shared()[0];
        let cells = THETA_STEPS * LAMBDA_STEPS;
        let missing = (0..THETA_STEPS)
            .flat_map(|i| (0..LAMBDA_STEPS).map(move |j| (i, j)))
            .filter(|&(i, j)| t.get(i, j).is_none())
            .count();
        assert!(missing * 50 < cells, "{missing} of {cells} cells unsolved");
    }
}
