//! The ball's alternating planner (paper eqs. 12–15, docs/MATH.md §4–5):
//! 2k+1 segments alternating the `g₁` (arc) and `g₂` (line) flows, whose
//! amplitudes solve the five boundary equations. Globalised by a reduced
//! canonical problem with a seed table (`canonical`), chart choice, seeds
//! scaled by the goal size, and a straight transfer roll first for far goals.

use super::assemble::{self, Assembly};
use super::canonical;
use super::lm::Problem;
use super::local::{charts, grid_seeds5, near_pole, problem, seed_vector, Local};
use super::options::{PlanError, PlanRequest};
use super::plan::{ChartKind, ChartName, Plan};
use crate::chart::Chart;
use crate::flows::{Dynamics, Field};
use crate::numeric::{atan2, cos, sin, sort_by_score};
use crate::rolling::{Roller, Segment};
use nalgebra::{Matrix3, Rotation2, UnitQuaternion, Vector2, Vector3};
use std::f64::consts::{PI, TAU};

/// Goals whose centre lies farther than this (radii) get a straight
/// transfer roll first, so that the alternating solve stays local.
const TRANSFER_DISTANCE: f64 = 6.0;

/// Below this size (radii / rad) the goal equals the start: no segments.
const SAME_CONFIGURATION: f64 = 1e-14;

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
/// raced against the direct solve (plans stay within 30 radii of it: `tests/planner.rs`).
const REDUCED_EXCESS: f64 = 20.0;

/// Transfer plans compared before the shortest is taken.
const TRANSFER_TRIES: usize = 3;

/// Longest accepted excess of a transfer plan over the straight distance
/// while other transfers remain to be tried (the bound is 30 radii).
const MAX_EXCESS: f64 = 25.0;

const SEEDS_PER_PROBLEM: usize = 12;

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
            solved_piece: 0,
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
    use crate::numeric::SplitMix64;
    use nalgebra::Matrix5;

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
