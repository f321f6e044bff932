//! The ball's alternating planner (paper eqs. 12–15, docs/MATH.md §4–5):
//! 2k+1 segments alternating the `g₁` (arc) and `g₂` (line) flows, whose
//! amplitudes solve the five boundary equations. Globalised by a reduced
//! canonical problem with a seed table (`canonical`), chart choice, seeds
//! scaled by the goal size, and a straight transfer roll first for far goals.

use super::assemble::{self, Assembly};
use super::canonical;
use super::lm::Problem;
use super::options::{PlanError, PlanRequest};
use super::plan::{ChartKind, ChartName, Plan};
use crate::chart::{contact_of, pair_chart, Chart};
use crate::flows::{Dynamics, Field, State, PSI, U, V, X, Y};
use crate::numeric::{
    atan2, cbrt, cos, hypot, powi, sin, sin_cos, sort_by_score, wrap, SplitMix64,
};
use crate::rolling::{Roller, Segment};
use nalgebra::{Matrix3, Matrix5, Rotation2, UnitQuaternion, Vector2, Vector3, Vector5};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Goals whose centre lies farther than this (radii) get a straight
/// transfer roll first, so that the alternating solve stays local.
const TRANSFER_DISTANCE: f64 = 6.0;

/// Below this size (radii / rad) the goal equals the start: no segments.
const SAME_CONFIGURATION: f64 = 1e-14;

/// A local boundary-value problem in radii: from `start` at the origin to
/// `goal` at `offset`.
#[derive(Debug, Clone, Copy)]
struct Local {
    start: Matrix3<f64>,
    goal: Matrix3<f64>,
    offset: Vector2<f64>,
}

/// One solved alternating sequence.
#[derive(Debug, Clone)]
struct Candidate {
    kind: ChartKind,
    problem: Problem,
    phi: Vec<f64>,
    length: f64,
    /// Turn (rad, CCW) from the problem's frame to the world's: the
    /// canonical problem is solved with its offset along `+x`.
    heading: f64,
}

/// A reduced plan and what its contact roll was, for [`absorb`].
#[derive(Debug, Clone)]
struct Reduced {
    transfer: Option<Segment>,
    /// Signed length (radii) of the contact roll and its direction.
    roll: f64,
    direction: Vector2<f64>,
    /// The canonical chart, placed on the real start after the roll.
    chart: Chart,
    candidate: Candidate,
}

/// Bookkeeping of the bounded effort.
#[derive(Debug, Default)]
struct Effort {
    iterations: usize,
    attempts: usize,
}

pub(super) fn plan(request: &PlanRequest) -> Result<Plan, PlanError> {
    let r = request.radius;
    let (start, goal) = (&request.start, &request.goal);
    let offset = (goal.position - start.position) / r;
    if offset.norm() < SAME_CONFIGURATION && start.rotation_distance(goal) < SAME_CONFIGURATION {
        return Ok(assemble::empty_plan(request, Roller::Ball(r)));
    }
    let local = Local {
        start: rotation(&start.orientation),
        goal: rotation(&goal.orientation),
        offset,
    };
    let mut effort = Effort::default();
    // Every candidate is executed and checked before it counts (`finish`),
    // so a candidate that fails acceptance only makes way for the next.
    let mut best: Option<Plan> = None;
    let offer =
        |best: &mut Option<Plan>, transfer: Option<Segment>, c: Candidate, effort: &Effort| {
            if let Some(p) = finish(request, transfer, c, effort) {
                if best
                    .as_ref()
                    .is_none_or(|b| p.maneuver.path_length() < b.maneuver.path_length())
                {
                    *best = Some(p);
                }
            }
        };
    let length = |best: &Option<Plan>| {
        best.as_ref()
            .map_or(f64::INFINITY, |p| p.maneuver.path_length() / r)
    };
    let d = offset.norm();
    if matches!(request.options.segments, None | Some(canonical::N)) {
        if let Some(red) = reduced(&local, request, &mut effort) {
            if red.roll != 0.0 {
                if let Some(c) = absorb(&local, &red, request, &mut effort) {
                    offer(&mut best, None, c, &effort);
                }
            }
            offer(&mut best, red.transfer, red.candidate, &effort);
        }
    }
    // The direct solve in charts adapted to the goal: the fallback when the
    // reduced plan is missing (a forced segment count, a far goal) or long.
    if length(&best) > d + REDUCED_EXCESS && d <= TRANSFER_DISTANCE {
        if let Some(c) = solve_local(&local, request, &mut effort) {
            offer(&mut best, None, c, &effort);
        }
    }
    if length(&best) > d + REDUCED_EXCESS && d > TRANSFER_DISTANCE {
        // Keep the shortest of the first few transfer plans; stop early once
        // one is within a few radii of the straight distance.
        let mut found = 0;
        for (segment, rest) in transfers(&local, r) {
            if let Some(c) = solve_local(&rest, request, &mut effort) {
                found += 1;
                offer(&mut best, Some(segment), c, &effort);
                let total = length(&best);
                if total <= d + GOOD_EXCESS || (found >= TRANSFER_TRIES && total <= d + MAX_EXCESS)
                {
                    break;
                }
            }
        }
    }
    if best.is_none() {
        for (segment, rest) in detours(&local, r) {
            if let Some(c) = solve_local(&rest, request, &mut effort) {
                offer(&mut best, Some(segment), c, &effort);
                if best.is_some() {
                    break;
                }
            }
        }
    }
    best.ok_or_else(|| assemble::exhausted(request))
}

/// The reduced plan (see `canonical`): a straight contact roll that brings
/// the contact point on the ball to the goal's, then the seven-segment
/// canonical maneuver for the spin `β` and offset `ρ` that remain, turned
/// into the world. The contact roll can go either way round the ball
/// (lengths `α` and `α − 2π`); the shorter whole plan is kept.
fn reduced(local: &Local, request: &PlanRequest, effort: &mut Effort) -> Option<Reduced> {
    let r = request.radius;
    // w = R_s R_gᵀ e_z must be rolled onto e_z: about the horizontal axis
    // a ∥ w × e_z, by the angle between them; rolling along d = a × e_z.
    let w = local.start * (local.goal.transpose() * Vector3::z());
    let axis = w.cross(&Vector3::z());
    let alpha = atan2(axis.norm(), w.z);
    // Any non-zero axis is accurate: w × e_z = (w_y, −w_x, 0) has no cancellation.
    let d = if axis.norm() > 0.0 {
        let a = axis.normalize();
        Vector2::new(a.y, -a.x)
    } else if local.offset.norm() > 1e-12 {
        // α is 0 or π: any horizontal axis works; roll towards the goal.
        local.offset.normalize()
    } else {
        Vector2::x()
    };
    let tables = canonical::SeedTable::shared();
    let mut best: Option<Reduced> = None;
    // Whole turns of the ball change no orientation: the contact roll may
    // also go the other way round, or once more round towards the goal.
    let rolls: &[f64] = if alpha < 1e-15 {
        &[0.0, TAU, -TAU]
    } else {
        &[alpha, alpha - TAU, alpha + TAU]
    };
    // The table's nearest entries first; the wider ring of entries around
    // them only if no variant solved (they cost a solve each when they fail).
    for wide in [false, true] {
        if best.is_some() {
            break;
        }
        for &length in rolls {
            // A roll longer than the distance it gains cannot pay off.
            if length.abs() > PI && d.dot(&local.offset) * length.signum() < length.abs() - PI {
                continue;
            }
            let turn = nalgebra::Rotation3::from_scaled_axis(Vector3::new(-d.y, d.x, 0.0) * length);
            let after = *turn.matrix() * local.start;
            let spin = local.goal * after.transpose();
            let beta = atan2(spin[(1, 0)], spin[(0, 0)]);
            let rest = local.offset - d * length;
            let rho = rest.norm();
            if !canonical::in_range(beta, rho) {
                continue;
            }
            for table in tables {
                // The canonical offset lies `skew` from the g₁ heading: turn by that.
                let heading = if rho > 1e-300 {
                    atan2(rest.y, rest.x)
                } else {
                    0.0
                } - table.skew;
                let problem =
                    canonical::problem(beta, rho, table.skew, request.options.tolerance * 1e-3);
                for seed in table.seeds(beta, rho, wide) {
                    effort.attempts += 1;
                    let Some(phi) = run(&problem, &seed, request.options.max_iterations, effort)
                    else {
                        continue;
                    };
                    if near_pole(&problem, &phi, request.options.pole_margin) {
                        continue;
                    }
                    let total = length.abs() + problem.path_length(&phi);
                    if best.as_ref().is_none_or(|b| total < b.candidate.length) {
                        let frame =
                            nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), heading);
                        // By right-invariance the canonical chart Q_c, seen from
                        // the real orientation after the roll, is Aᵀ R_z(h) Q_c.
                        let chart = Chart {
                            q: after.transpose() * frame.matrix() * canonical_chart().q,
                        };
                        let transfer = (length != 0.0).then(|| Segment {
                            duration: 1.0,
                            velocity: d * (length * r),
                            turn_rate: 0.0,
                        });
                        let kind = ChartKind {
                            name: ChartName::Canonical,
                            pole: chart.pole(),
                        };
                        best = Some(Reduced {
                            transfer,
                            roll: length,
                            direction: d,
                            chart,
                            candidate: Candidate {
                                kind,
                                problem: problem.clone(),
                                phi,
                                length: total,
                                heading,
                            },
                        });
                    }
                    break;
                }
            }
        }
    }
    best
}

/// Folds the contact roll of a reduced plan into its alternating part, by
/// continuation: the start slides back along the roll from where the
/// canonical solution starts (s = 1) to the real start (s = 0), and LM
/// follows the solution in the canonical chart, warm-started at each step.
/// The result is a transfer-free seven-segment plan, often shorter.
fn absorb(
    local: &Local,
    red: &Reduced,
    request: &PlanRequest,
    effort: &mut Effort,
) -> Option<Candidate> {
    let tol = request.options.tolerance;
    let axis = Vector3::new(-red.direction.y, red.direction.x, 0.0);
    let at = |s: f64| {
        let turn = nalgebra::Rotation3::from_scaled_axis(axis * (s * red.roll));
        let start = *turn.matrix() * local.start;
        let rest = Local {
            start,
            goal: local.goal,
            offset: local.offset - red.direction * (s * red.roll),
        };
        problem(&rest, &red.chart, tol).map(|b| b.problem)
    };
    let mut phi = red.candidate.phi.clone();
    let (mut s, mut step) = (1.0f64, ABSORB_STEP);
    let mut last = None;
    while s > 0.0 {
        let next = (s - step).max(0.0);
        let p = at(next)?;
        effort.attempts += 1;
        match run(&p, &phi, ABSORB_ITERATIONS, effort) {
            Some(solved) => {
                (phi, s, step) = (solved, next, (step * 1.5).min(0.5));
                last = Some(p);
            }
            None if step > ABSORB_MIN_STEP => step *= 0.5,
            None => return None,
        }
    }
    let problem = last?;
    if near_pole(&problem, &phi, request.options.pole_margin) {
        return None;
    }
    let length = problem.path_length(&phi);
    let kind = ChartKind {
        name: ChartName::Canonical,
        pole: red.chart.pole(),
    };
    Some(Candidate {
        kind,
        problem,
        phi,
        length,
        heading: 0.0,
    })
}

/// First continuation step of [`absorb`], its smallest, and its LM cap.
const ABSORB_STEP: f64 = 0.34;
const ABSORB_MIN_STEP: f64 = 0.02;
const ABSORB_ITERATIONS: usize = 12;

/// The chart in which the identity has coordinates `(0, 0, 0)`: its `g₁`
/// heading at the identity is `+x` (docs/MATH.md §3: `Q = W(0) B(0,0)ᵀ`).
fn canonical_chart() -> Chart {
    Chart {
        q: Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, -1.0, -1.0, 0.0, 0.0),
    }
}

/// Straight transfer rolls toward the goal, best first: each leaves a
/// remaining offset `ρ` and is ranked by the rotation still to be done.
fn transfers(local: &Local, r: f64) -> Vec<(Segment, Local)> {
    let d = local.offset.norm();
    let dir = if d > 0.0 {
        local.offset / d
    } else {
        Vector2::x()
    };
    let mut out: Vec<(f64, (Segment, Local))> = (0..24)
        .filter_map(|i| {
            // Remaining distances over one full turn of the ball (2π radii).
            let rho = 0.5 + 2.0 * PI * i as f64 / 24.0;
            let len = d - rho;
            (len > 0.0).then(|| {
                let axis = Vector3::new(-dir.y, dir.x, 0.0);
                let turn = *nalgebra::Rotation3::from_scaled_axis(axis * len).matrix();
                let mid = turn * local.start;
                let rest = Local {
                    start: mid,
                    goal: local.goal,
                    offset: dir * rho,
                };
                let angle =
                    nalgebra::Rotation3::from_matrix_unchecked(mid.transpose() * local.goal)
                        .angle();
                let seg = Segment {
                    duration: 1.0,
                    velocity: dir * (len * r),
                    turn_rate: 0.0,
                };
                (angle + 0.3 * rho, (seg, rest))
            })
        })
        .collect();
    sort_by_score(&mut out);
    out.into_iter().map(|(_, pair)| pair).collect()
}

/// Last-resort transfers for goals the local solve missed: short rolls in
/// eight directions, each of which turns the problem into a generic one.
fn detours(local: &Local, r: f64) -> Vec<(Segment, Local)> {
    let mut out = Vec::new();
    for len in [1.0, 2.0] {
        for k in 0..8 {
            let dir = Vector2::new(cos(k as f64 * PI / 4.0), sin(k as f64 * PI / 4.0));
            let axis = Vector3::new(-dir.y, dir.x, 0.0);
            let mid = *nalgebra::Rotation3::from_scaled_axis(axis * len).matrix() * local.start;
            let rest = Local {
                start: mid,
                goal: local.goal,
                offset: local.offset - dir * len,
            };
            out.push((
                Segment {
                    duration: 1.0,
                    velocity: dir * (len * r),
                    turn_rate: 0.0,
                },
                rest,
            ));
        }
    }
    out
}

/// Solves one local problem: tries charts, segment counts and seeds, and
/// returns the shortest solution found that keeps its margin from the poles.
fn solve_local(local: &Local, request: &PlanRequest, effort: &mut Effort) -> Option<Candidate> {
    let opts = &request.options;
    let counts: &[usize] = match opts.segments {
        Some(5) => &[5],
        Some(7) => &[7],
        Some(9) => &[9],
        _ => &[5, 7],
    };
    let mut best: Option<Candidate> = None;
    for (chart, kind) in charts(local) {
        let Some(base) = problem(local, &chart, opts.tolerance) else {
            continue;
        };
        for &n in counts {
            // Five segments cannot make small plans (docs/MATH.md §5), so
            // their grid seeds serve small goals too; scaled random seeds follow.
            let mut seeds: Vec<Vec<f64>> = if n == 5 {
                grid_seeds5(&base.problem)
            } else {
                vec![]
            };
            seeds.extend((0..SEEDS_PER_PROBLEM).map(|a| seed_vector(n, a, opts.seed, base.lambda)));
            for seed in seeds {
                effort.attempts += 1;
                let solved = run(&base.problem, &seed, opts.max_iterations, effort);
                let Some(phi) = solved else { continue };
                // Knot latitudes bound |v| along the path (it is linear in g₂).
                if near_pole(&base.problem, &phi, opts.pole_margin) {
                    continue;
                }
                let length = base.problem.path_length(&phi);
                let c = Candidate {
                    heading: 0.0,
                    kind,
                    problem: base.problem.clone(),
                    phi,
                    length,
                };
                if best.as_ref().is_none_or(|b| c.length < b.length) {
                    best = Some(c);
                }
                break;
            }
        }
        if best.as_ref().is_some_and(|b| b.length < good_enough(local)) {
            break;
        }
    }
    best
}

/// A solution this short ends the search: the straight distance plus a
/// few radii is about what the rotation costs on top of a direct roll.
fn good_enough(local: &Local) -> f64 {
    local.offset.norm() + GOOD_EXCESS
}

const GOOD_EXCESS: f64 = 8.0;

/// A reduced plan longer than the straight distance plus this (radii) is
/// raced against the direct solve (issue 2 bounds the excess by 30 radii).
const REDUCED_EXCESS: f64 = 20.0;

/// Transfer plans compared before the shortest is taken.
const TRANSFER_TRIES: usize = 3;

/// Longest accepted excess of a transfer plan over the straight distance
/// while other transfers remain to be tried (issue 2: at most 30 radii).
const MAX_EXCESS: f64 = 25.0;

const SEEDS_PER_PROBLEM: usize = 12;

const A_STEPS: usize = 12;
const T_STEPS: usize = 11;

/// How many of the best grid points become LM seeds.
const GRID_SEEDS: usize = 4;

/// Seeds for five segments `g₁ g₂ g₁ g₂ g₁` that satisfy the three linear
/// boundary equations exactly (docs/MATH.md §5: `Σφ_odd = Δu`, `Σφ_even = Δv`,
/// `Σ φ_odd sin v_i = Δψ`), leaving a 2-parameter family `(a, t)`; the
/// family is sampled on a grid and the points with the smallest position
/// residual (plus a little path length) are returned, best first.
fn grid_seeds5(p: &Problem) -> Vec<Vec<f64>> {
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

fn run(
    problem: &Problem,
    seed: &[f64],
    max_iterations: usize,
    effort: &mut Effort,
) -> Option<Vec<f64>> {
    match problem.solve(seed, max_iterations) {
        Ok(sol) => {
            effort.iterations += sol.iterations;
            Some(sol.phi)
        }
        Err(it) => {
            effort.iterations += it;
            None
        }
    }
}

/// A problem in one chart plus the goal size λ (homogeneous norm).
struct Based {
    problem: Problem,
    lambda: f64,
}

/// Sets up the chart problem with residuals weighted in privileged
/// coordinates of the nilpotent approximation at the start: the goal offset
/// is expressed in the basis `g₁ … g₅(q₀)` (weights 1, 1, 2, 3, 3) and each
/// coordinate is divided by `λ^weight`, λ the goal size.
fn problem(local: &Local, chart: &Chart, tolerance: f64) -> Option<Based> {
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
fn charts(local: &Local) -> Vec<(Chart, ChartKind)> {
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
fn seed_vector(n: usize, attempt: usize, seed: u64, lambda: f64) -> Vec<f64> {
    let mut rng = SplitMix64(
        seed ^ (0x9E37_79B9_7F4A_7C15u64.wrapping_mul(attempt as u64 + 1)) ^ (n as u64) << 56,
    );
    let scale = (1.5 * lambda).clamp(1e-300, 2.0);
    (0..n)
        .map(|_| scale * (2.0 * rng.next_f64() - 1.0))
        .collect()
}

/// Whether an arc runs, or the plan ends, within `margin` (rad) of a chart
/// pole. There the `g₁` field degenerates (it only relabels `u`, MATH.md §3)
/// and `(u, ψ)` of the end are ill-defined. Latitudes past ±π/2 are fine
/// (the equivalent point `(u+π, π−v, ψ+π)` lies off the pole), and lines
/// may cross a pole: only the distance to the pole, `|cos v| ≥ sin margin`,
/// counts. `v` changes only on lines, so the knots bound it.
fn near_pole(problem: &Problem, phi: &[f64], margin: f64) -> bool {
    let bound = sin(margin);
    problem.knots(phi).iter().any(|q| cos(q[V]).abs() < bound)
}

fn rotation(q: &UnitQuaternion<f64>) -> Matrix3<f64> {
    *q.to_rotation_matrix().matrix()
}

/// Turns the chosen candidate into a world-frame maneuver and accepts it only
/// if executing it reaches the goal within tolerance (chart-free test).
fn finish(
    request: &PlanRequest,
    transfer: Option<Segment>,
    c: Candidate,
    effort: &Effort,
) -> Option<Plan> {
    let first = c.problem.first;
    let piece: Vec<(Field, f64)> = c
        .phi
        .iter()
        .enumerate()
        .map(|(i, &p)| (Field::alternating(first, i), p))
        .collect();
    // A transfer that precedes a g₁ at the same heading could merge; kept
    // apart so the alternating part stays 2k+1 segments.
    assemble::finish(
        request,
        Assembly {
            roller: Roller::Ball(request.radius),
            dynamics: &Dynamics::UnitSphere,
            transfer,
            pieces: &[(c.problem.q0, piece)],
            frame: Some(Rotation2::new(c.heading)),
            chart: c.kind,
            iterations: effort.iterations,
            attempts: effort.attempts,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// LM with the exact Jacobian converges from seeds near a known root
    /// (docs/MATH.md §5); this catches Jacobian or step errors.
    #[test]
    fn lm_converges_from_nearby_seeds() {
        let mut rng = SplitMix64(5);
        let (mut ok, mut iterations) = (0, 0);
        for _ in 0..100 {
            let phi: [f64; 5] = std::array::from_fn(|_| 3.0 * (2.0 * rng.next_f64() - 1.0));
            let q0 = [0.3, 0.2, 0.1, 0.0, 0.0];
            let mut p = Problem {
                dynamics: Dynamics::UnitSphere,
                length: 1.0,
                first: Field::G1,
                q0,
                target: q0,
                scale: Matrix5::identity(),
                max_step: 1.0,
                tolerance: 1e-12,
            };
            p.target = p.knots(&phi)[5];
            let seed: [f64; 5] =
                std::array::from_fn(|i| phi[i] + 0.05 * (2.0 * rng.next_f64() - 1.0));
            if let Ok(s) = p.solve(&seed, 60) {
                ok += 1;
                iterations += s.iterations;
            }
        }
        assert!(ok >= 98, "{ok} of 100 converged");
        assert!(
            iterations <= 8 * ok,
            "{iterations} iterations for {ok} solves"
        );
    }

    #[test]
    fn canonical_chart_puts_the_identity_at_its_origin() {
        let p = canonical_chart().coords(&Matrix3::identity());
        assert!(p.u.abs() < 1e-15 && p.v.abs() < 1e-15 && p.psi.abs() < 1e-15);
        // Its g₁ heading is +x: a g₁ segment there rolls along +x.
        let (v, k) = Field::G1.segment(&[0.0; 5], 1.0, 1.0, 1.0);
        assert!((v - Vector2::x()).norm() < 1e-15 && k == 0.0);
    }
}
