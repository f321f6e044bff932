//! The ball's local boundary-value problem in one chart (docs/MATH.md §5):
//! the charts to try, residual weights in privileged coordinates of the
//! nilpotent approximation, and seeds, shared by the ball planner's direct
//! solve and its continuation.

use super::lm::Problem;
use super::plan::{ChartKind, ChartName};
use crate::chart::{contact_of, pair_chart, Chart};
use crate::flows::{Dynamics, Field, State, PSI, U, V, X, Y};
use crate::numeric::{cbrt, cos, hypot, powi, sin, sin_cos, sort_by_score, wrap, SplitMix64};
use nalgebra::{Matrix3, Matrix5, Vector2, Vector3, Vector5};
use std::f64::consts::FRAC_PI_2;

/// A local boundary-value problem in radii: from `start` at the origin to
/// `goal` at `offset`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Local {
    pub start: Matrix3<f64>,
    pub goal: Matrix3<f64>,
    pub offset: Vector2<f64>,
}

/// A problem in one chart plus the goal size λ (homogeneous norm).
pub(super) struct Based {
    pub problem: Problem,
    pub lambda: f64,
}

/// Sets up the chart problem with residuals weighted in privileged
/// coordinates of the nilpotent approximation at the start: the goal offset
/// is expressed in the basis `g₁ … g₅(q₀)` (weights 1, 1, 2, 3, 3) and each
/// coordinate is divided by `λ^weight`, λ the goal size.
pub(super) fn problem(local: &Local, chart: &Chart, tolerance: f64) -> Option<Based> {
    let s = chart.coords(&local.start);
    let g = chart.coords(&local.goal);
    let q0 = [s.u, s.v, s.psi, 0.0, 0.0];
    let target = [g.u, g.v, g.psi, local.offset.x, local.offset.y];
    let basis = bracket_basis(&q0);
    let inv = basis.try_inverse()?;
    let mut delta = Vector5::from_fn(|i, _| target[i] - q0[i]);
    delta[U] = wrap(delta[U]);
    delta[PSI] = wrap(delta[PSI]);
    let c = inv * delta;
    let lambda = c[0]
        .abs()
        .max(c[1].abs())
        .max(c[2].abs().sqrt())
        .max(cbrt(c[3].abs()))
        .max(cbrt(c[4].abs()));
    let l = lambda.clamp(1e-300, 1.0);
    let weights = Matrix5::from_diagonal(&Vector5::new(
        1.0 / l,
        1.0 / l,
        1.0 / (l * l),
        1.0 / powi(l, 3),
        1.0 / powi(l, 3),
    ));
    Some(Based {
        problem: Problem {
            dynamics: Dynamics::UnitSphere,
            length: 1.0,
            first: Field::G1,
            q0,
            target,
            scale: weights * inv,
            max_step: (2.0 * lambda).clamp(1e-6, 1.0),
            tolerance: tolerance * 1e-3,
        },
        lambda,
    })
}

/// `[g₁ g₂ g₃ g₄ g₅]` at `q` for the sphere (docs/MATH.md §6):
/// `g₃ = [g₁,g₂] = −cos v ∂ψ`, `g₄`, `g₅` the third-order brackets.
fn bracket_basis(q: &State) -> Matrix5<f64> {
    let (sv, cv) = sin_cos(q[V]);
    let (sp, cp) = sin_cos(q[PSI]);
    let g1 = Field::G1.at(q);
    let g2 = Field::G2.at(q);
    let g3 = [0.0, 0.0, -cv, 0.0, 0.0];
    let g4 = [0.0, 0.0, 0.0, -cv * cv * sp, -cv * cv * cp];
    let g5 = [0.0, 0.0, sv, -cv * cp, cv * sp];
    Matrix5::from_fn(|r, c| [g1, g2, g3, g4, g5][c][r])
}

/// Charts to try for a local problem, most promising first.
pub(super) fn charts(local: &Local) -> Vec<(Chart, ChartKind)> {
    let n_s = contact_of(&local.start);
    let n_g = contact_of(&local.goal);
    let mut out = Vec::with_capacity(4);
    // Start contact on the equator, pole along the world heading of the goal
    // offset (so g₂ at the start rolls sideways and g₁ towards the goal).
    let heading = if local.offset.norm() > 1e-9 {
        Vector3::new(local.offset.x, local.offset.y, 0.0).normalize()
    } else {
        Vector3::x()
    };
    for d in [heading, Vector3::new(-heading.y, heading.x, 0.0)] {
        let pole = local.start.transpose() * d;
        let chart = Chart::with_pole(pole, n_s);
        out.push((
            chart,
            ChartKind {
                name: ChartName::Equator,
                pole: chart.pole(),
            },
        ));
    }
    let cross = n_s.cross(&n_g);
    if cross.norm() > 1e-3 {
        let chart = Chart::with_pole(cross, n_s);
        out.push((
            chart,
            ChartKind {
                name: ChartName::Adapted,
                pole: chart.pole(),
            },
        ));
    }
    let chart = pair_chart(&n_s, &n_g);
    out.push((
        chart,
        ChartKind {
            name: ChartName::Axis,
            pole: chart.pole(),
        },
    ));
    out
}

/// Deterministic seed `attempt` for `n` unknowns, scaled by the goal size.
pub(super) fn seed_vector(n: usize, attempt: usize, seed: u64, lambda: f64) -> Vec<f64> {
    let mut rng = SplitMix64(
        seed ^ (0x9E37_79B9_7F4A_7C15u64.wrapping_mul(attempt as u64 + 1)) ^ (n as u64) << 56,
    );
    let scale = (1.5 * lambda).clamp(1e-300, 2.0);
    (0..n)
        .map(|_| scale * (2.0 * rng.next_f64() - 1.0))
        .collect()
}

const A_STEPS: usize = 12;
const T_STEPS: usize = 11;

/// How many of the best grid points become LM seeds.
const GRID_SEEDS: usize = 4;

/// Seeds for five segments `g₁ g₂ g₁ g₂ g₁` that satisfy the three linear
/// boundary equations exactly (docs/MATH.md §5: `Σφ_odd = Δu`, `Σφ_even = Δv`,
/// `Σ φ_odd sin v_i = Δψ`), leaving a 2-parameter family `(a, t)`; the
/// family is sampled on a grid and the points with the smallest position
/// residual (plus a little path length) are returned, best first.
pub(super) fn grid_seeds5(p: &Problem) -> Vec<Vec<f64>> {
    let du = wrap(p.target[U] - p.q0[U]);
    let dv = p.target[V] - p.q0[V];
    let dpsi = wrap(p.target[PSI] - p.q0[PSI]);
    let mut scored: Vec<(f64, [f64; 5])> = Vec::with_capacity(128);
    // Only the middle latitude v₁ = v₀ + a is free; keep it off the poles.
    let reach = FRAC_PI_2 - 0.15;
    for i in 0..A_STEPS {
        let a = -reach + 2.0 * reach * (i as f64 + 0.5) / A_STEPS as f64 - p.q0[V];
        let s = Vector3::new(sin(p.q0[V]), sin(p.q0[V] + a), sin(p.target[V]));
        let ones = Vector3::repeat(1.0);
        let null = ones.cross(&s);
        if null.norm() < 1e-3 {
            continue;
        }
        let null = null.normalize();
        // Minimum-norm solution of [1 1 1; s] φ = [Δu; Δψ]: φ = Aᵀ (A Aᵀ)⁻¹ b.
        let (g11, g12, g22) = (3.0, s.sum(), s.norm_squared());
        let det = g11 * g22 - g12 * g12;
        let y1 = (g22 * du - g12 * dpsi) / det;
        let y2 = (g11 * dpsi - g12 * du) / det;
        let base = ones * y1 + s * y2;
        for j in 0..T_STEPS {
            let t = 3.0 * (j as f64 / (T_STEPS - 1) as f64 * 2.0 - 1.0);
            let odd = base + null * t;
            let phi = [odd[0], a, odd[1], dv - a, odd[2]];
            let end = p.knots(&phi)[5];
            let miss = hypot(end[X] - p.target[X], end[Y] - p.target[Y]);
            let length: f64 = phi.iter().map(|x| x.abs()).sum();
            scored.push((miss + 0.05 * length, phi));
        }
    }
    sort_by_score(&mut scored);
    scored
        .into_iter()
        .take(GRID_SEEDS)
        .map(|(_, phi)| phi.to_vec())
        .collect()
}

/// Whether an arc runs, or the plan ends, within `margin` (rad) of a chart
/// pole. There the `g₁` field degenerates (it only relabels `u`, docs/MATH.md §3)
/// and `(u, ψ)` of the end are ill-defined. Latitudes past ±π/2 are fine
/// (the equivalent point `(u+π, π−v, ψ+π)` lies off the pole), and lines
/// may cross a pole: only the distance to the pole, `|cos v| ≥ sin margin`,
/// counts. `v` changes only on lines, so the knots bound it.
pub(super) fn near_pole(problem: &Problem, phi: &[f64], margin: f64) -> bool {
    let bound = sin(margin);
    problem.knots(phi).iter().any(|q| cos(q[V]).abs() < bound)
}
