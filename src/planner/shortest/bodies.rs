//! The shortest planner for a body of revolution (docs/MATH.md §10(g)):
//! the shortest contact path within the family of G1 arcs of the ball's
//! planner, found by the same direct method over the body's family
//! (`body_arcs`: its arcs are no `g₁`/`g₂` flows, so they are integrated,
//! with the variational equations for the Jacobian), seeded by the body's
//! alternating plan and the ball's deterministic alternatives, and accepted
//! by executing the plan in the world frame: the executor integrates these
//! segments too (`rolling`), to within rounding of the exact flow.

use super::super::assemble::exhausted;
use super::super::options::{PlanError, PlanRequest, PlannerKind, Timing};
use super::super::plan::{Optimality, Plan};
use super::super::plan_on_surface;
use super::arcs::{Target, FIRST, LENGTH};
use super::body_arcs::{BodyTarget, Curvature, STEP};
use super::optimize::{self, Optimum, FEASIBLE};
use super::{accepted, arc_segments, merged_arcs, optimality, refine, same_minimum, seeds, Z};
use crate::numeric::{atan2, sin_cos};
use crate::rolling::{Maneuver, Segment};
use crate::surface::Surface;
use nalgebra::{Matrix3, Vector2};
use std::sync::Arc;

/// Goals farther than this (body sizes) from the start get a straight lead
/// towards the goal before the arcs (docs/MATH.md §10(g)): equal arcs over
/// tens of sizes each roll the body through radians apiece and cannot bend
/// where a far plan must.
pub const SHORTEST_BODY_REACH: f64 = 20.0;
/// The lengths (sizes) a far goal's arcs cover after the lead, tried in
/// turn until one gives a plan.
const LOCALS: [f64; 2] = [10.0, 16.0];

/// The shortest plan for `surface` within the family of `pieces` G1 arcs;
/// `request` is validated, its radius the body's size, and `reference` is
/// the body's `auto` plan.
pub(super) fn plan(
    request: &PlanRequest,
    surface: Arc<Surface>,
    reference: &Plan,
    pieces: usize,
) -> Result<Plan, PlanError> {
    let size = surface.size;
    let Some(curvature) = Curvature::of(&surface) else {
        // A profile's curvature has kinks at its spline knots, which the
        // integrated arcs cannot cross to the accuracy of a plan.
        return Ok(fallback(reference));
    };
    let offset = (request.goal.position - request.start.position) / size;
    let reference_length = reference.maneuver.path_length();
    let goal = *request.goal.orientation.to_rotation_matrix().matrix();
    let mut target = BodyTarget {
        offset,
        start: request.start.orientation,
        goal,
        curvature,
        bound: surface.max_curvature() * size,
        step: STEP,
        lead: 0.0,
    };
    if offset.amax() <= FEASIBLE && request.start.rotation_distance(&request.goal) <= FEASIBLE {
        // Already there (to far below any tolerance): no path at all.
        return assemble(request, &surface, vec![], None, 0).ok_or_else(|| exhausted(request));
    }
    let distance = offset.norm();
    // A far goal: the seeds are the `auto` plan from the end of the lead;
    // if no plan is found after it, a shorter lead leaves the arcs more
    // room.
    let locals: &[f64] = if distance > SHORTEST_BODY_REACH {
        &LOCALS
    } else {
        &[0.0]
    };
    let mut best = None;
    for &rest in locals {
        let mut local = reference.maneuver.clone();
        if rest > 0.0 {
            target.lead = distance - rest;
            match after_lead(request, &surface, atan2(offset.y, offset.x), target.lead) {
                Some(m) => local = m,
                None => continue,
            }
        }
        // The ball's seeds read only the offset and lead of a target.
        let mut flat = Target::new(offset, Matrix3::identity());
        flat.lead = target.lead;
        let seeds = seeds::seeds(&local, &flat, size);
        // The shortest accepted plan of the family no longer than the
        // `auto` one; if there is none, the `auto` plan itself, flagged.
        best = search(seeds, &target, pieces, |o| {
            let plan = finish(request, &surface, &target, &o, reference_length)?;
            (plan.maneuver.path_length() <= reference_length).then_some(plan)
        });
        if best.is_some() {
            break;
        }
    }
    Ok(best.unwrap_or_else(|| fallback(reference)))
}

/// The `auto` plan from the end of a straight lead of `lead` sizes at
/// `heading` to the same goal (its path seeds the arcs after the lead):
/// the lead executed in the world frame, as the plan will be.
fn after_lead(
    request: &PlanRequest,
    surface: &Arc<Surface>,
    heading: f64,
    lead: f64,
) -> Option<Maneuver> {
    let (s, c) = sin_cos(heading);
    let segment = Segment {
        duration: lead,
        velocity: Vector2::new(c, s) * surface.size,
        turn_rate: 0.0,
    };
    let mut rest = request.clone();
    rest.options.planner = PlannerKind::Auto;
    rest.start = Maneuver::body(surface.clone(), request.start, vec![segment]).end();
    Some(plan_on_surface(&rest, surface.clone()).ok()?.maneuver)
}

/// The `auto` plan, returned by the shortest planner when it finds no G1
/// plan of its family no longer than it, or for a user profile: its
/// evidence says so,
/// with family `"auto"`, no pieces, and no KKT residual or eigenvalue
/// (NaN, `null` in JSON). Its planner stays the alternating one, its
/// segments `g₁` arcs and `g₂` lines with corners (not smooth).
fn fallback(reference: &Plan) -> Plan {
    let mut plan = reference.clone();
    plan.optimality = Some(Optimality {
        family: "auto",
        pieces: 0,
        kkt_residual: f64::NAN,
        reduced_hessian_min_eigenvalue: f64::NAN,
        reference_length: reference.maneuver.path_length(),
    });
    plan
}

/// Coarse search step (rad of turn): a model good to ~1e-9, enough to rank
/// minima; the final family is solved with [`STEP`].
const COARSE_STEP: f64 = 1.5;
/// A restored seed longer than this times the shortest coarse minimum so
/// far is not minimised: a minimum is rarely that much shorter than the
/// feasible point it came from.
const PRUNE: f64 = 1.3;

/// The direct search of the ball's planner (`direct`), made cheaper: every
/// seed is made feasible in a coarse model, the shortest first brought to
/// a coarse minimum, the long ones pruned; then, shortest first, each
/// distinct minimum is refined to the final family (restored in the final
/// model, then minimised) until `take` accepts one.
fn search<T>(
    seeds: Vec<Z>,
    target: &BodyTarget,
    pieces: usize,
    mut take: impl FnMut(Optimum) -> Option<T>,
) -> Option<T> {
    let coarse_model = BodyTarget {
        step: COARSE_STEP,
        ..target.clone()
    };
    let mut restored: Vec<Z> = seeds
        .into_iter()
        .filter_map(|mut z| optimize::restore(&mut z, &coarse_model, 60).then_some(z))
        .collect();
    restored.sort_by(|a, b| a[LENGTH].total_cmp(&b[LENGTH]));
    let mut coarse: Vec<Optimum> = vec![];
    let mut shortest = f64::INFINITY;
    for z in restored {
        if z[LENGTH] > PRUNE * shortest {
            continue;
        }
        if let Some(o) = optimize::minimise(&z, &coarse_model, 25, 1e-3) {
            shortest = shortest.min(o.z[LENGTH]);
            coarse.push(o);
        }
    }
    coarse.sort_by(|a, b| a.z[LENGTH].total_cmp(&b.z[LENGTH]));
    let mut tried: Vec<&Optimum> = vec![];
    for c in &coarse {
        if tried.iter().any(|k| same_minimum(k, c)) {
            continue;
        }
        tried.push(c);
        if let Some(t) = finest(c, target, pieces).and_then(&mut take) {
            return Some(t);
        }
    }
    None
}

/// A coarse minimum refined level by level to `pieces` arcs (each arc
/// split in two: the same path) in the final model: each level restored
/// (the models differ by ~1e-9), then minimised.
fn finest(found: &Optimum, target: &BodyTarget, pieces: usize) -> Option<Optimum> {
    let mut z = found.z.clone();
    let mut iterations = found.iterations;
    loop {
        if z.len() - FIRST < pieces {
            z = refine(&z);
        }
        let last = z.len() - FIRST >= pieces;
        if !optimize::restore(&mut z, target, 30) {
            return None;
        }
        let o = if last {
            optimize::minimise(&z, target, 40, 1e-9)?
        } else {
            optimize::minimise(&z, target, 25, 1e-6)?
        };
        iterations += o.iterations;
        if last {
            return Some(Optimum { iterations, ..o });
        }
        z = o.z;
    }
}

/// The world-frame maneuver of an optimum, accepted by executing it. Runs
/// of arcs of one curvature are one segment.
fn finish(
    request: &PlanRequest,
    surface: &Arc<Surface>,
    target: &BodyTarget,
    optimum: &Optimum,
    reference_length: f64,
) -> Option<Plan> {
    let size = surface.size;
    let timing = request.options.timing.unwrap_or(Timing::Length);
    let mut flat = Target::new(target.offset, Matrix3::identity());
    flat.lead = target.lead;
    let segments = arc_segments(&merged_arcs(&optimum.z, &flat), size, timing);
    let optimality = optimality(optimum, target, reference_length);
    assemble(
        request,
        surface,
        segments,
        Some(optimality),
        optimum.iterations,
    )
}

/// The plan of `segments`, if executing them reaches the goal. The
/// executor integrates the segments that are no `g₁` arc or `g₂` line
/// (`Maneuver::end`, not the closed forms only of `end_closed`): the one
/// exception to "closed forms only" (docs/ARCHITECTURE.md).
fn assemble(
    request: &PlanRequest,
    surface: &Arc<Surface>,
    segments: Vec<Segment>,
    optimality: Option<Optimality>,
    iterations: usize,
) -> Option<Plan> {
    let maneuver = Maneuver::body(surface.clone(), request.start, segments);
    let end = maneuver.end();
    accepted(
        request,
        maneuver,
        &end,
        surface.size,
        vec![],
        optimality,
        iterations,
    )
}
