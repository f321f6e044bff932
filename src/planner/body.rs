//! The alternating planner for any surface of revolution rolling on the
//! plane (paper §5, Propositions 1–2; docs/MATH.md §6). It is shape-agnostic:
//! only [`Dynamics::Body`] knows the surface, and the sphere runs through it
//! too (tests compare it with the sphere's faster canonical path).
//!
//! A body's chart `(u, v, ψ, x, y)` has its poles at the body's tips, and
//! unlike the sphere it cannot be rotated away from them. So a plan has up
//! to three stages, all one alternating `g₁/g₂` sequence:
//!
//! 1. **Tip escape and transfer.** A start near a tip first rolls along a
//!    meridian (`g₂`) away from it. A far goal is reached by a turn (`g₁`,
//!    which turns the heading at the rate `τ`) and a straight end-over-end
//!    tumble along a meridian (`g₂`), which ends where the contact is at the
//!    goal's latitude.
//! 2. **Local solve.** Seven alternating segments, found by
//!    Levenberg–Marquardt with the exact Jacobian from seeds that satisfy
//!    the two linear boundary equations (`Σ u̇`, `Σ v̇`), and, when those
//!    fail, by continuation from a seed's own end to the goal.
//! 3. **Tip approach.** A goal near a tip is approached along a meridian:
//!    the local solve aims at a point off the tip and a `g₂` segment ends it.
//!
//! Every candidate is executed in the world frame and accepted only if it
//! reaches the goal within tolerance.

use super::assemble::{self, Assembly, Pieces};
use super::lm::Problem;
use super::options::{PlanError, PlanRequest};
use super::plan::{ChartKind, ChartName, Plan};
use crate::chart::ChartPoint;
use crate::config::Configuration;
use crate::flows::{Dynamics, Field, State, PSI, U, V, X, Y};
use crate::numeric::{atan2, cbrt, cos, hypot, sin, sort_by_score, wrap, SplitMix64};
use crate::rolling::Roller;
use crate::surface::Surface;
use nalgebra::{Matrix5, Vector3, Vector5};
use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::Arc;

/// `ρ/size` below which a start or goal counts as at a tip and is escaped
/// or approached along a meridian.
const TIP_RHO: f64 = 0.35;
/// Latitude (profile parameter) that a tip escape rolls to.
const ESCAPE_LATITUDE: f64 = 0.95;
/// Contact distance (in body sizes) beyond which a goal is reached by a
/// transfer tumble first.
const FAR: f64 = 5.0;
/// `|τ|` below which the heading turn is made at another latitude.
const MIN_TURN_TAU: f64 = 0.45;
/// One way to try a plan; attempts run cheapest first.
#[derive(Debug, Clone, Copy)]
struct Attempt {
    /// Reach a far goal by the transfer tumble first.
    tumble: bool,
    /// Which of the tumble's crossings of the goal latitude (0, 1, 2).
    side: usize,
    /// Alternating segments of the local solve.
    segments: usize,
    /// Solve by continuation from the seeds rather than directly.
    continuation: bool,
    /// A last-resort kick `(arc amplitude, latitude to roll to)` first.
    kick: Option<(f64, f64)>,
}

/// Last-resort kicks `(arc amplitude, latitude to roll to)` before a local
/// solve, for the rare near goals every other attempt misses.
const KICKS: [(f64, f64); 4] = [(0.8, 0.5), (-0.8, -0.5), (1.7, -1.0), (-1.7, 1.0)];
/// Largest LM step (rad of amplitude).
const MAX_STEP: f64 = 1.0;
/// Seeds tried per local problem by direct LM, then by continuation.
const DIRECT_SEEDS: usize = 6;
/// Direct solutions collected before the shortest is taken.
const FOUND_ENOUGH: usize = 1;
const CONTINUATION_SEEDS: usize = 6;
/// Continuation: first step, smallest step and iterations per step.
const CONTINUATION_STEP: f64 = 0.25;
const CONTINUATION_MIN_STEP: f64 = 1.0 / 256.0;
const CONTINUATION_ITERATIONS: usize = 12;

/// A plan in progress: the prefix and suffix stages around a local problem.
struct Stages {
    /// `(field, φ)` of the segments before the local solve, from the start.
    prefix: Vec<(Field, f64)>,
    /// Chart state where the prefix starts.
    from: State,
    /// State after the prefix (standard representative).
    q0: State,
    /// Target of the local solve (standard representative).
    target: State,
    /// The tip approach, if any (`g₂` amplitude).
    suffix: Option<f64>,
}

/// The standard representative of a chart state: `v ∈ [−π/2, π/2]`, using
/// `(u, v, ψ) ≡ (u + π, π − v, ψ + π)` and `2π` periods (docs/MATH.md §3; the
/// meridian is extended through the tips by the same reflection).
fn standard(q: &State) -> State {
    let mut out = *q;
    let w = q[V] - std::f64::consts::TAU * (q[V] / std::f64::consts::TAU).round();
    out[V] = w;
    if !(-FRAC_PI_2..=FRAC_PI_2).contains(&w) {
        out[V] = if w > 0.0 { PI - w } else { -PI - w };
        out[U] += PI;
        out[PSI] += PI;
    }
    out[U] = wrap(out[U]);
    out[PSI] = wrap(out[PSI]);
    out
}

fn chart_state(s: &Surface, c: &Configuration) -> State {
    let ChartPoint { u, v, psi } = s.chart_of(c.orientation.to_rotation_matrix().matrix());
    [u, v, psi, c.position.x, c.position.y]
}

fn near_tip(s: &Surface, v: f64) -> bool {
    s.meridian(v).rho[0].abs() < TIP_RHO * s.size
}

/// The stages of one attempt (`a.side` picks which of the nearest
/// goal-latitude crossings the tumble stops at).
fn stages(s: &Surface, d: &Dynamics, q_start: &State, q_goal: &State, a: &Attempt) -> Stages {
    let (far, side) = (a.tumble, a.side);
    let mut prefix = vec![];
    let mut q = *q_start;
    let mut target = *q_goal;
    let mut suffix = None;
    if near_tip(s, q_goal[V]) {
        let back = ESCAPE_LATITUDE.copysign(q_goal[V]) - q_goal[V];
        target = standard(&d.flow(Field::G2, q_goal, back));
        suffix = Some(-back);
    }
    let turn_at = |v: f64| {
        if v >= 0.0 {
            ESCAPE_LATITUDE
        } else {
            -ESCAPE_LATITUDE
        }
    };
    if let Some((arc, latitude)) = a.kick {
        // Last resort: a small arc, then a line to another latitude, so that
        // the local solve starts from a different state.
        prefix.push((Field::G1, arc));
        q = d.flow(Field::G1, &q, arc);
        prefix.push((Field::G2, latitude - q[V]));
        q = d.flow(Field::G2, &q, latitude - q[V]);
    }
    let escape = near_tip(s, q[V]);
    if far {
        // Roll to a latitude where g₁ turns the heading briskly, turn so that
        // g₂ runs towards the goal, tumble.
        if escape || s.meridian(q[V]).tau().abs() < MIN_TURN_TAU {
            let phi = turn_at(q[V]) - q[V];
            prefix.push((Field::G2, phi));
            q = d.flow(Field::G2, &q, phi);
        }
        let tau = s.meridian(q[V]).tau();
        let (dx, dy) = (target[X] - q[X], target[Y] - q[Y]);
        // g₂ moves along −(sin ψ, cos ψ)·sign(φ): aim the line, either way.
        let want = atan2(-dx, -dy);
        let turn = wrap(2.0 * (want - q[PSI])) / 2.0;
        let amplitude = turn / tau;
        prefix.push((Field::G1, amplitude));
        q = d.flow(Field::G1, &q, amplitude);
        let dir = (-sin(q[PSI]), -cos(q[PSI]));
        let along = (target[X] - q[X]) * dir.0 + (target[Y] - q[Y]) * dir.1;
        // Stop where the contact is back at the goal's latitude: the
        // crossings of the extended meridian are v_g + 2πk and π − v_g + 2πk.
        let v_end = s.advance_along_meridian(q[V], along);
        let vg = target[V];
        let mut crossings = vec![];
        let k0 = ((v_end - vg) / std::f64::consts::TAU).round();
        for k in [k0 - 1.0, k0, k0 + 1.0] {
            crossings.push(vg + std::f64::consts::TAU * k);
            crossings.push(PI - vg + std::f64::consts::TAU * k);
        }
        let mut ranked: Vec<(f64, f64)> =
            crossings.iter().map(|&c| ((c - v_end).abs(), c)).collect();
        sort_by_score(&mut ranked);
        let phi = ranked[side.min(ranked.len() - 1)].1 - q[V];
        prefix.push((Field::G2, phi));
        q = standard(&d.flow(Field::G2, &q, phi));
    } else if escape {
        let phi = turn_at(q[V]) - q[V];
        prefix.push((Field::G2, phi));
        q = d.flow(Field::G2, &q, phi);
    }
    // Neighbouring flows of one field compose exactly (g₁ at constant v,
    // g₂ along one meridian): merge them so that the prefix alternates.
    let mut merged: Vec<(Field, f64)> = vec![];
    for (field, phi) in prefix {
        match merged.last_mut() {
            Some(last) if last.0 == field => last.1 += phi,
            _ => merged.push((field, phi)),
        }
    }
    Stages {
        prefix: merged,
        from: *q_start,
        q0: standard(&q),
        target: standard(&target),
        suffix,
    }
}

pub(super) fn plan(request: &PlanRequest, surface: Arc<Surface>) -> Result<Plan, PlanError> {
    let s = surface.as_ref();
    let d = Dynamics::Body(surface.clone());
    let size = s.size;
    let (start, goal) = (&request.start, &request.goal);
    if start.position_distance(goal) / size < 1e-14 && start.rotation_distance(goal) < 1e-14 {
        // Accepted like any plan: the goal is the start to 1e-14.
        if let Some(p) = finish(request, &surface, &[], 0) {
            return Ok(p);
        }
    }
    // Relative to the start's contact point: positions far from the origin
    // keep their digits for the solve (segments do not depend on x, y).
    let mut q_start = chart_state(s, start);
    let mut q_goal = chart_state(s, goal);
    for q in [&mut q_goal, &mut q_start] {
        q[X] -= start.position.x;
        q[Y] -= start.position.y;
    }
    let distance = start.position_distance(goal) / size;
    let far = distance > FAR;
    let mut best: Option<Plan> = None;
    let mut iterations = 0;
    // Attempts, cheapest first: the direct local solve (near goals only),
    // then with the transfer tumble, which leaves a small local problem at
    // the goal's latitude; seven segments, then nine.
    let counts: Vec<usize> = match request.options.segments {
        Some(n) => vec![n],
        None => vec![7, 9],
    };
    let attempt = |tumble, side, segments, continuation, kick| Attempt {
        tumble,
        side,
        segments,
        continuation,
        kick,
    };
    let mut attempts: Vec<Attempt> = vec![];
    for continuation in [false, true] {
        for &n in &counts {
            if !far {
                attempts.push(attempt(false, 0, n, continuation, None));
            }
            for side in 0..3 {
                attempts.push(attempt(true, side, n, continuation, None));
            }
        }
    }
    for kick in KICKS {
        for &n in &counts {
            attempts.push(attempt(far, 0, n, false, Some(kick)));
        }
    }
    for a in attempts {
        let st = stages(s, &d, &q_start, &q_goal, &a);
        // The local sequence must alternate with the stages around it.
        let firsts: &[Field] = match (st.prefix.last(), st.suffix) {
            (Some(_), _) | (None, Some(_)) => &[Field::G1],
            (None, None) => &[Field::G1, Field::G2],
        };
        for &first in firsts {
            let problem = local_problem(&d, &st, first, request, size);
            let solved = solve(&problem, a.segments, request, size, a.continuation);
            let Some((phi, its)) = solved else {
                continue;
            };
            iterations += its;
            // Each stage runs from its own chart representative (the flows
            // agree physically across representatives, not in amplitudes).
            let local: Vec<(Field, f64)> = phi
                .iter()
                .enumerate()
                .map(|(i, &p)| (Field::alternating(first, i), p))
                .collect();
            let suffix: Vec<(Field, f64)> = st.suffix.map(|b| (Field::G2, b)).into_iter().collect();
            let pieces = [
                (st.from, st.prefix.clone()),
                (st.q0, local),
                (st.target, suffix),
            ];
            let fin = finish(request, &surface, &pieces, iterations);
            if let Some(p) = fin {
                if best
                    .as_ref()
                    .is_none_or(|b| p.maneuver.path_length() < b.maneuver.path_length())
                {
                    best = Some(p);
                }
            }
        }
        if best.is_some() {
            break;
        }
    }
    best.ok_or_else(|| assemble::exhausted(request))
}

fn local_problem(
    d: &Dynamics,
    st: &Stages,
    first: Field,
    request: &PlanRequest,
    size: f64,
) -> Problem {
    let w = 1.0 / size;
    Problem {
        dynamics: d.clone(),
        first,
        q0: st.q0,
        target: st.target,
        scale: Matrix5::from_diagonal(&Vector5::new(1.0, 1.0, 1.0, w, w)),
        max_step: MAX_STEP,
        tolerance: 0.1 * request.options.tolerance,
        length: size,
    }
}

/// Seeds for `n` amplitudes that meet the linear equations exactly: the
/// `g₁` amplitudes sum to `Δu`, the `g₂` ones to `Δv`, plus a zero-sum loop
/// of size `scale` that makes the Jacobian full rank.
fn seed(p: &Problem, n: usize, rng: &mut SplitMix64, scale: f64) -> Vec<f64> {
    let du = wrap(p.target[U] - p.q0[U]);
    let dv = p.target[V] - p.q0[V];
    let (mut ones, mut twos) = (0usize, 0usize);
    for i in 0..n {
        match Field::alternating(p.first, i) {
            Field::G1 => ones += 1,
            Field::G2 => twos += 1,
        }
    }
    let mut loops: Vec<f64> = (0..n)
        .map(|_| scale * (2.0 * rng.next_f64() - 1.0))
        .collect();
    for field in [Field::G1, Field::G2] {
        let idx: Vec<usize> = (0..n)
            .filter(|&i| Field::alternating(p.first, i) == field)
            .collect();
        let mean = idx.iter().map(|&i| loops[i]).sum::<f64>() / idx.len() as f64;
        for &i in &idx {
            loops[i] -= mean;
        }
    }
    (0..n)
        .map(|i| {
            loops[i]
                + match Field::alternating(p.first, i) {
                    Field::G1 => du / ones as f64,
                    Field::G2 => dv / twos as f64,
                }
        })
        .collect()
}

/// The size of what the loops must produce, in the weights of the
/// nilpotent approximation (spin weight 2, sideways offset weight 3).
fn loop_scale(p: &Problem, size: f64) -> f64 {
    let dpsi = wrap(p.target[PSI] - p.q0[PSI]).abs();
    let dp = (hypot(p.target[X] - p.q0[X], p.target[Y] - p.q0[Y])) / size;
    (dpsi.sqrt() + cbrt(dp)).clamp(0.2, 2.5)
}

fn solve(
    p: &Problem,
    n: usize,
    request: &PlanRequest,
    size: f64,
    continue_from_seeds: bool,
) -> Option<(Vec<f64>, usize)> {
    let mut rng = SplitMix64(request.options.seed ^ 0xB0D1_5EED);
    let scale = loop_scale(p, size);
    let max_it = request.options.max_iterations;
    let margin = sin(request.options.pole_margin) * size;
    let ok = |phi: &[f64]| {
        // g₁ arcs must run off the tips (the chart degenerates there).
        let knots = p.knots(phi);
        (0..phi.len())
            .all(|i| Field::alternating(p.first, i) == Field::G2 || p_rho(p, knots[i][V]) >= margin)
    };
    let mut used = 0;
    let mut found: Vec<(f64, Vec<f64>)> = vec![];
    let mut seeds = if n == 5 { grid_seeds5(p, size) } else { vec![] };
    for _ in 0..DIRECT_SEEDS.max(CONTINUATION_SEEDS) {
        seeds.push(seed(p, n, &mut rng, scale));
    }
    for s in seeds
        .iter()
        .take(if continue_from_seeds { 0 } else { DIRECT_SEEDS })
    {
        match p.solve(s, max_it) {
            Ok(sol) => {
                used += sol.iterations;
                if ok(&sol.phi) {
                    found.push((p.path_length(&sol.phi), sol.phi));
                    if found.len() >= FOUND_ENOUGH {
                        break;
                    }
                }
            }
            Err(it) => used += it,
        }
    }
    if continue_from_seeds {
        for s in seeds.iter().take(CONTINUATION_SEEDS) {
            let (result, it) = continuation(p, s, max_it);
            used += it;
            if let Some(phi) = result {
                if ok(&phi) {
                    found.push((p.path_length(&phi), phi));
                    break;
                }
            }
        }
    }
    sort_by_score(&mut found);
    found.into_iter().next().map(|(_, phi)| (phi, used))
}

/// Grid-point seeds kept for a five-segment solve.
const GRID_SEEDS: usize = 6;

/// Seeds for five segments on a grid that meets the three linear boundary
/// equations exactly (`Σ u̇ = Δu + 2πm`, `Σ v̇ = Δv`, `Σ τ u̇ = Δψ + 2πn`, the
/// last linear once the latitudes are fixed): two grid coordinates (the free
/// latitudes, or one latitude and one amplitude) and the windings `m, n`;
/// the points with the smallest position residual become LM seeds. Five
/// segments leave no slack, and random seeds rarely converge.
fn grid_seeds5(p: &Problem, size: f64) -> Vec<Vec<f64>> {
    let Dynamics::Body(s) = &p.dynamics else {
        return vec![];
    };
    let tau = |v: f64| s.meridian(v).tau();
    let (v0, vg) = (p.q0[V], p.target[V]);
    let du = wrap(p.target[U] - p.q0[U]);
    let dpsi = wrap(p.target[PSI] - p.q0[PSI]);
    let lat = |i: usize| -1.35 + 2.7 * i as f64 / 11.0;
    let mut scored: Vec<(f64, Vec<f64>)> = vec![];
    for m in [-1.0, 0.0, 1.0] {
        for k in [-1.0, 0.0, 1.0] {
            let (eu, ep) = (
                du + std::f64::consts::TAU * m,
                dpsi + std::f64::consts::TAU * k,
            );
            for i in 0..12 {
                for j in 0..12 {
                    let phi = match p.first {
                        // g₂ g₁ g₂ g₁ g₂: arcs at the free latitudes v₁, v₂.
                        Field::G2 => {
                            let (v1, v2) = (lat(i), lat(j));
                            let (t1, t2) = (tau(v1), tau(v2));
                            if (t2 - t1).abs() < 1e-3 {
                                continue;
                            }
                            let a2 = (ep - t1 * eu) / (t2 - t1);
                            vec![v1 - v0, eu - a2, v2 - v1, a2, vg - v2]
                        }
                        // g₁ g₂ g₁ g₂ g₁: arcs at v₀, v₁ (free), v_g; a₂ free.
                        Field::G1 => {
                            let v1 = lat(i);
                            let a2 =
                                -std::f64::consts::PI + std::f64::consts::TAU * j as f64 / 12.0;
                            let (t0, t1, tg) = (tau(v0), tau(v1), tau(vg));
                            if (tg - t0).abs() < 1e-3 {
                                continue;
                            }
                            let a3 = (ep - t1 * a2 - t0 * (eu - a2)) / (tg - t0);
                            vec![eu - a2 - a3, v1 - v0, a2, vg - v1, a3]
                        }
                    };
                    let end = *p.knots(&phi).last().expect("non-empty");
                    let miss = hypot(end[X] - p.target[X], end[Y] - p.target[Y]) / size;
                    if miss.is_finite() {
                        scored.push((miss, phi));
                    }
                }
            }
        }
    }
    sort_by_score(&mut scored);
    scored
        .into_iter()
        .take(GRID_SEEDS)
        .map(|(_, phi)| phi)
        .collect()
}

fn p_rho(p: &Problem, v: f64) -> f64 {
    match &p.dynamics {
        Dynamics::Body(s) => s.meridian(v).rho[0].abs(),
        Dynamics::UnitSphere => cos(v).abs(),
    }
}

/// Continuation from `seed`: the target slides from the seed's own end to
/// the goal (chart-linearly, angles the short way), each step corrected by
/// LM from the last solution; steps shrink on failure.
fn continuation(p: &Problem, seed: &[f64], max_iterations: usize) -> (Option<Vec<f64>>, usize) {
    let knots = p.knots(seed);
    let from = *knots.last().expect("non-empty");
    let mut delta = [0.0; 5];
    for i in 0..5 {
        delta[i] = p.target[i] - from[i];
    }
    delta[U] = wrap(delta[U]);
    delta[PSI] = wrap(delta[PSI]);
    let mut phi = seed.to_vec();
    let (mut t, mut h, mut used) = (0.0, CONTINUATION_STEP, 0);
    let mut sub = p.clone();
    while t < 1.0 {
        let t1 = (t + h).min(1.0);
        for i in 0..5 {
            sub.target[i] = from[i] + t1 * delta[i];
        }
        let last = t1 >= 1.0;
        sub.tolerance = if last { p.tolerance } else { 1e-6 };
        let cap = if last {
            max_iterations
        } else {
            CONTINUATION_ITERATIONS
        };
        match sub.solve(&phi, cap) {
            Ok(sol) => {
                used += sol.iterations;
                phi = sol.phi;
                t = t1;
                h = (h * 1.6).min(0.5);
            }
            Err(it) => {
                used += it;
                h *= 0.5;
                if h < CONTINUATION_MIN_STEP {
                    return (None, used);
                }
            }
        }
    }
    (Some(phi), used)
}

/// Executes an alternating sequence from the request's start and accepts it
/// only if it reaches the goal (world frame, closed forms, chart-free test).
fn finish(
    request: &PlanRequest,
    surface: &Arc<Surface>,
    pieces: &Pieces,
    iterations: usize,
) -> Option<Plan> {
    assemble::finish(
        request,
        Assembly {
            roller: Roller::Body(surface.clone()),
            dynamics: &Dynamics::Body(surface.clone()),
            transfer: None,
            pieces,
            solved_piece: 1,
            frame: None,
            chart: ChartKind {
                name: ChartName::Body,
                pole: Vector3::z(),
            },
            iterations,
            attempts: 1,
        },
    )
}
