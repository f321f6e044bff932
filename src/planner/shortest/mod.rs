//! The shortest planner: the shortest maneuver within a family of G1 arcs
//! (equal lengths, continuous heading: docs/MATH.md §10), found by a direct
//! method over the family (`arcs`: exact flows and Jacobian; `optimize`:
//! feasibility and Newton on the constraint manifold), seeded by the
//! alternating plan and a few deterministic alternatives (`seeds`), refined
//! coarse to fine, and for far and small goals reached by continuation
//! (`continuation`).

mod arcs;
mod bodies;
mod body_arcs;
mod continuation;
mod optimize;
mod seeds;

pub(in crate::planner) use body_arcs::StraightRolls;

use super::assemble::{accept, direct_plan, exhausted};
use super::ball;
use super::options::{PlanError, PlanRequest, PlannerKind, Timing};
use super::plan::{Optimality, Piece, Plan};
use crate::config::Configuration;
use crate::flows::Field;
use crate::numeric::{sin_cos, wrap};
use crate::rolling::{Maneuver, Segment};
use crate::surface::Surface;
use arcs::{Target, FIRST, LENGTH};
use continuation::Homotopy;
use nalgebra::{Rotation3, UnitQuaternion, Vector2, Vector3};
use optimize::{Family, Optimum, FEASIBLE};
use std::sync::Arc;

/// Arcs of the final family: doubling them to 32 changes the median length
/// of the bench goals' plans by 0.003% (README, "Shortest plans").
pub const SHORTEST_PIECES: usize = 16;
/// Arcs of the coarsest level; each refinement doubles them.
const COARSE: usize = 8;

/// A path of the family as the solve sees it: `(θ₀, L, κ₁ … κ_N)`.
type Z = Vec<f64>;

/// The options the shortest planner refuses: `segments` (the pieces are
/// its own), and piece counts other than the levels.
fn refuse(request: &PlanRequest, pieces: usize) -> Result<(), PlanError> {
    if request.options.segments.is_some() {
        return Err(PlanError::BadOption {
            option: "segments",
            message: "the shortest planner chooses its own pieces; leave `segments` out".into(),
        });
    }
    if !matches!(pieces, 8 | 16 | 32 | 64) {
        return Err(PlanError::BadOption {
            option: "pieces",
            message: format!("must be 8, 16, 32 or 64 (the coarsest level doubled), got {pieces}"),
        });
    }
    Ok(())
}

/// The shortest plan of a body of revolution within the family of
/// `pieces` G1 arcs (`bodies`).
pub(super) fn plan_body(
    request: &PlanRequest,
    surface: Arc<Surface>,
    pieces: usize,
) -> Result<Plan, PlanError> {
    refuse(request, pieces)?;
    let mut auto = request.clone();
    auto.options.planner = PlannerKind::Auto;
    let reference = super::plan_on_surface(&auto, surface.clone())?;
    bodies::plan(request, surface, &reference, pieces)
}

/// The shortest plan within the family of `pieces` G1 arcs (8, 16, 32 or 64).
pub(super) fn plan(request: &PlanRequest, pieces: usize) -> Result<Plan, PlanError> {
    refuse(request, pieces)?;
    let mut auto = request.clone();
    auto.options.planner = PlannerKind::Auto;
    let reference = ball::plan(&auto)?;
    let r = request.radius;
    let reference_length = reference.maneuver.path_length();
    let mut target = Target::new(
        (request.goal.position - request.start.position) / r,
        rotation(&request.goal.orientation) * rotation(&request.start.orientation).transpose(),
    );
    if target.offset.amax() <= FEASIBLE && crate::so3::log(&target.turn).amax() <= FEASIBLE {
        // Already there (to far below any tolerance): no path at all.
        return assemble(request, vec![], vec![], None, 0).ok_or_else(|| exhausted(request));
    }
    // A straight roll that reaches the goal is the shortest path there is
    // (no path is shorter than the distance).
    if let Some(plan) =
        straight(&target, pieces).and_then(|o| finish(request, &target, &o, reference_length))
    {
        return Ok(plan);
    }
    let found = Homotopy::for_target(&target).and_then(|homotopy| {
        let easy = homotopy.at(0.0);
        let easy_plan = ball::plan(&toward(request, &easy)).ok()?;
        let seeds = seeds::seeds(&easy_plan.maneuver, &easy, r);
        let start = direct(seeds, &easy, pieces, Some)?;
        finish(
            request,
            &target,
            &continuation::follow(&homotopy, start)?,
            reference_length,
        )
    });
    if let Some(plan) = found.filter(|p| p.maneuver.path_length() <= reference_length) {
        return Ok(plan);
    }
    // A far goal: a straight lead towards it, then the arcs over the last
    // LOCAL radii (equal arcs of more than a few radii each roll the ball
    // through radians apiece, and cannot bend where a far plan must).
    let distance = target.offset.norm();
    let mut local = reference.maneuver.clone();
    if distance > FAR {
        target.lead = distance - LOCAL;
        let heading = crate::numeric::atan2(target.offset.y, target.offset.x);
        local = ball::plan(&after_lead(request, heading, target.lead))?.maneuver;
    }
    // The direct search: the shortest accepted plan no longer than the
    // alternating one, else the shortest accepted plan.
    let mut fallback: Option<Plan> = None;
    let best = direct(seeds::seeds(&local, &target, r), &target, pieces, |o| {
        let plan = finish(request, &target, &o, reference_length)?;
        if plan.maneuver.path_length() <= reference_length {
            return Some(plan);
        }
        if fallback
            .as_ref()
            .is_none_or(|f| plan.maneuver.path_length() < f.maneuver.path_length())
        {
            fallback = Some(plan);
        }
        None
    });
    best.or(fallback).ok_or_else(|| exhausted(request))
}

fn rotation(q: &UnitQuaternion<f64>) -> nalgebra::Matrix3<f64> {
    *q.to_rotation_matrix().matrix()
}

/// The request whose goal is `target` from the same start.
fn toward(request: &PlanRequest, target: &Target) -> PlanRequest {
    let mut easy = request.clone();
    easy.options.planner = PlannerKind::Auto;
    let turn = Rotation3::from_matrix_unchecked(target.turn);
    easy.goal = Configuration {
        position: request.start.position + target.offset * request.radius,
        orientation: UnitQuaternion::from_rotation_matrix(&turn) * request.start.orientation,
    };
    easy
}

/// Goals farther than this (radii) get a straight lead.
const FAR: f64 = 16.0;
/// The length (radii) a far goal's arcs cover after the lead.
const LOCAL: f64 = 12.0;

/// The request from the end of a straight lead of `lead` radii at `heading`
/// to the same goal, for the `auto` plan whose path seeds the arcs.
fn after_lead(request: &PlanRequest, heading: f64, lead: f64) -> PlanRequest {
    let (s, c) = sin_cos(heading);
    let roll = UnitQuaternion::from_scaled_axis(Vector3::new(-s, c, 0.0) * lead);
    let mut rest = request.clone();
    rest.options.planner = PlannerKind::Auto;
    rest.start = Configuration {
        position: request.start.position + Vector2::new(c, s) * (lead * request.radius),
        orientation: roll * request.start.orientation,
    };
    rest
}

/// The straight roll to the goal, if it reaches the goal's orientation too.
fn straight(target: &Target, pieces: usize) -> Option<Optimum> {
    let d = target.offset.norm();
    if d <= 0.0 {
        return None;
    }
    let mut z = vec![crate::numeric::atan2(target.offset.y, target.offset.x), d];
    z.resize(FIRST + pieces, 0.0);
    (arcs::residual(&z, target).amax() <= FEASIBLE).then_some(Optimum { z, iterations: 0 })
}

/// Every seed to a local minimum at the coarsest level (cheap); then, the
/// shortest first, each distinct minimum refined to the final family until
/// `take` accepts one. The coarse length ranks the minima well (doubling
/// the arcs moves a minimum by ~0.02% at the median), so the first is
/// usually the one.
fn direct<T>(
    seeds: Vec<Z>,
    target: &impl Family,
    pieces: usize,
    mut take: impl FnMut(Optimum) -> Option<T>,
) -> Option<T> {
    let mut coarse: Vec<Optimum> = seeds
        .into_iter()
        .filter_map(|seed| coarsest(seed, target))
        .collect();
    coarse.sort_by(|a, b| a.z[LENGTH].total_cmp(&b.z[LENGTH]));
    let mut tried: Vec<&Optimum> = vec![];
    for c in &coarse {
        if tried.iter().any(|k| same_minimum(k, c)) {
            continue;
        }
        tried.push(c);
        if let Some(t) = finest(c.clone(), target, pieces).and_then(&mut take) {
            return Some(t);
        }
    }
    None
}

/// Whether two coarse minima are the same point, to the coarse level's
/// loose tolerance (headings compared modulo 2π).
fn same_minimum(a: &Optimum, b: &Optimum) -> bool {
    (a.z[LENGTH] - b.z[LENGTH]).abs() <= 1e-4 * a.z[LENGTH].max(1.0)
        && wrap(a.z[0] - b.z[0]).abs() <= 1e-2
        && a.z[FIRST..]
            .iter()
            .zip(&b.z[FIRST..])
            .all(|(x, y)| (x - y).abs() <= 1e-2)
}

/// Feasibility, then a local minimum, at the coarsest level.
fn coarsest(seed: Z, target: &impl Family) -> Option<Optimum> {
    let mut z = seed;
    let jacobian = optimize::restored(&mut z, target, 60)?;
    // Loose: the coarse minima are only ranked, the finer levels polish.
    optimize::minimise_from(z, Some(jacobian), target, 25, 1e-3)
}

/// Newton at each finer level, the arcs split in two between levels (the
/// same path, so still feasible).
fn finest(mut found: Optimum, target: &impl Family, pieces: usize) -> Option<Optimum> {
    loop {
        let now = found.z.len() - FIRST;
        if now >= pieces && now == COARSE {
            // The coarsest level is the final one: polish what was only ranked.
            return optimize::minimise(&found.z, target, 40, 1e-9);
        }
        if now >= pieces {
            return Some(found);
        }
        let last = now * 2 >= pieces;
        let z = refine(&found.z);
        found = if last {
            optimize::minimise(&z, target, 40, 1e-9)?
        } else {
            optimize::minimise(&z, target, 25, 1e-6)?
        };
    }
}

/// Each arc split into two of half its length: the same path.
fn refine(z: &[f64]) -> Z {
    let mut out = vec![z[0], z[LENGTH]];
    for &k in &z[FIRST..] {
        out.push(k);
        out.push(k);
    }
    out
}

/// The world-frame maneuver of an optimum, accepted by executing it. Runs
/// of arcs of one curvature (a straight roll's) are one segment.
fn finish(
    request: &PlanRequest,
    target: &Target,
    optimum: &Optimum,
    reference_length: f64,
) -> Option<Plan> {
    let r = request.radius;
    let timing = request.options.timing.unwrap_or(Timing::Length);
    let merged = merged_arcs(&optimum.z, target);
    let pieces: Vec<Piece> = merged
        .iter()
        .map(|&(_, h, k)| {
            // An arc is a g₁ flow about the axis (0, 1, −κ) of the heading's
            // frame, through h·√(1 + κ²) rad; a straight roll a g₂ flow.
            if k == 0.0 {
                Piece {
                    field: Field::G2,
                    phi: h,
                    step: None,
                }
            } else {
                Piece {
                    field: Field::G1,
                    phi: h * (1.0 + k * k).sqrt(),
                    step: None,
                }
            }
        })
        .collect();
    let segments = arc_segments(&merged, r, timing);
    let optimality = optimality(optimum, target, reference_length);
    assemble(
        request,
        segments,
        pieces,
        Some(optimality),
        optimum.iterations,
    )
}

/// The arcs of `z` as `(heading, length, curvature)`, runs of one
/// curvature (a straight roll's) merged into one.
fn merged_arcs(z: &[f64], target: &Target) -> Vec<(f64, f64, f64)> {
    let mut merged: Vec<(f64, f64, f64)> = vec![];
    for (heading, h, k) in arcs::arcs(z, target) {
        match merged.last_mut() {
            Some(last) if last.2 == k => last.1 += h,
            _ => merged.push((heading, h, k)),
        }
    }
    merged
}

/// The segments of merged arcs, lengths in units of `scale` (the ball's
/// radius, a body's size): at unit speed, or one time unit per arc.
fn arc_segments(merged: &[(f64, f64, f64)], scale: f64, timing: Timing) -> Vec<Segment> {
    merged
        .iter()
        .map(|&(heading, h, k)| {
            let (s, c) = sin_cos(heading);
            let duration = match timing {
                Timing::Length => h,
                Timing::Equal => 1.0,
            };
            Segment {
                duration,
                velocity: Vector2::new(c, s) * (scale * h / duration),
                turn_rate: k * h / duration,
            }
        })
        .collect()
}

/// The optimality evidence of an optimum of the family (docs/MATH.md §10(b)).
fn optimality(optimum: &Optimum, target: &impl Family, reference_length: f64) -> Optimality {
    let (kkt, min_eigenvalue) = optimize::evidence(&optimum.z, target);
    Optimality {
        family: "g1-arcs",
        pieces: optimum.z.len() - FIRST,
        kkt_residual: kkt,
        reduced_hessian_min_eigenvalue: min_eigenvalue,
        reference_length,
    }
}

/// The plan of `segments`, if executing them reaches the goal.
fn assemble(
    request: &PlanRequest,
    segments: Vec<Segment>,
    pieces: Vec<Piece>,
    optimality: Option<Optimality>,
    iterations: usize,
) -> Option<Plan> {
    let maneuver = Maneuver::ball(request.radius, request.start, segments);
    let end = maneuver.end_closed()?;
    accepted(
        request,
        maneuver,
        &end,
        request.radius,
        pieces,
        optimality,
        iterations,
    )
}

/// A shortest plan of `maneuver`, whose execution ends at `end`, if that is
/// within the tolerance of the goal (positions in units of `size`).
fn accepted(
    request: &PlanRequest,
    maneuver: Maneuver,
    end: &Configuration,
    size: f64,
    pieces: Vec<Piece>,
    optimality: Option<Optimality>,
    iterations: usize,
) -> Option<Plan> {
    let errors = accept(end, &request.goal, size, request.options.tolerance)?;
    Some(Plan {
        optimality,
        iterations,
        ..direct_plan(
            request,
            maneuver,
            PlannerKind::Shortest,
            Field::G1,
            pieces,
            errors,
        )
    })
}
