//! Bodies of revolution in a scene (docs/MATH.md §11e). A body rolls
//! exactly only along its `g₁` arcs and `g₂` lines, so it cannot follow an
//! arbitrary free path as the ball does; instead the body planner plans
//! legs between waypoints of the free path (each leg from the state the
//! last one reached, so the end is exact), and a leg whose path leaves the
//! free space is halved, down to a sixteenth. A leg's plan wanders about
//! one body size, so bodies get plans where the free space leaves about
//! that much room round the path; elsewhere the request is refused.

use super::{fits, unsolved, PlanError, Step, CORRECTION};
use crate::config::Configuration;
use crate::planner::options::PlanRequest;
use crate::planner::plan::{Piece, Plan};
use crate::planner::plan_on_surface;
use crate::rolling::{Maneuver, Roller};
use crate::scene::{FreeSpace, Piece as PathPiece};
use crate::surface::Surface;
use nalgebra::Vector2;
use std::sync::Arc;

/// Leg length (body sizes) to start from, and how often a leg may halve.
const LEG: f64 = 2.0;
const HALVINGS: usize = 4;

/// The point at arc length `s` along the course.
fn point_at(course: &[PathPiece], mut s: f64) -> Vector2<f64> {
    for p in course {
        let l = p.length();
        if s <= l && l > 0.0 {
            return p.split((s / l).clamp(0.0, 1.0)).0.end();
        }
        s -= l;
    }
    course.last().map_or(Vector2::zeros(), |p| p.end())
}

/// How the orientation goes from the start's to the goal's over the legs.
#[derive(Debug, Clone, Copy)]
enum Schedule {
    /// Slerp in proportion to arc length.
    Even,
    /// The start's orientation kept up to the arc-length fraction given
    /// (the roomiest point of the free path), the goal's from there on:
    /// the whole turn is made where there is most room.
    At(f64),
}

/// Points of the free path sampled for the roomiest one.
const ROOM_SAMPLES: usize = 64;

pub(super) fn plan(
    request: &PlanRequest,
    free: &FreeSpace,
    course: &[PathPiece],
    surface: Arc<Surface>,
) -> Result<Plan, PlanError> {
    let total: f64 = course.iter().map(|p| p.length()).sum();
    let roomiest = (0..=ROOM_SAMPLES)
        .map(|i| i as f64 / ROOM_SAMPLES as f64)
        .max_by(|a, b| {
            let c = |f: f64| free.point(&point_at(course, f * total)).value;
            c(*a).total_cmp(&c(*b))
        })
        .unwrap_or(0.0);
    let mut last = None;
    for schedule in [Schedule::Even, Schedule::At(roomiest)] {
        match legs(request, free, course, surface.clone(), schedule) {
            Ok(p) => return Ok(p),
            Err(e) => last = Some(e),
        }
    }
    Err(last.unwrap_or_else(|| unsolved(request, "no schedule")))
}

/// The legs of the body planner through the free path, its orientation
/// following `schedule`.
fn legs(
    request: &PlanRequest,
    free: &FreeSpace,
    course: &[PathPiece],
    surface: Arc<Surface>,
    schedule: Schedule,
) -> Result<Plan, PlanError> {
    let size = surface.size;
    let total: f64 = course.iter().map(|p| p.length()).sum();
    let legs = ((total / (LEG * size)).ceil() as usize).max(1);
    let mut at = request.start;
    let mut steps: Vec<Step> = vec![];
    let (mut iterations, mut attempts) = (0, 0);
    let roller = Roller::Body(surface.clone());
    // Waypoints as arc-length fractions; a failing leg gets a midpoint.
    let mut marks: Vec<f64> = (1..=legs).map(|i| i as f64 / legs as f64).collect();
    if let Schedule::At(f) = schedule {
        if f > 0.0 && f < 1.0 {
            // Reached with the start's orientation, then turned in place.
            let k = marks.partition_point(|m| *m < f);
            marks.insert(k, f);
            if marks.get(k + 1) != Some(&f) {
                marks.insert(k, f);
            }
        }
    }
    let mut from = 0.0;
    let mut turned = false;
    let mut depth = vec![0usize; marks.len()];
    while let Some(&to) = marks.first() {
        let last = marks.len() == 1;
        let goal = if last {
            request.goal
        } else {
            Configuration {
                position: point_at(course, to * total),
                orientation: match schedule {
                    Schedule::Even => request
                        .start
                        .orientation
                        .slerp(&request.goal.orientation, to),
                    Schedule::At(f) if to < f || (to == f && !turned) => request.start.orientation,
                    Schedule::At(_) => request.goal.orientation,
                },
            }
        };
        let mut leg = request.clone();
        leg.scene = None;
        leg.start = at;
        leg.goal = goal;
        let mut found = None;
        for seed in 0..3u64 {
            leg.options.seed = request.options.seed.wrapping_add(seed);
            if let Ok(p) = plan_on_surface(&leg, surface.clone()) {
                iterations += p.iterations;
                attempts += p.attempts;
                if fits(free, &p.maneuver) {
                    found = Some(p);
                    break;
                }
            }
        }
        match found {
            Some(p) => {
                let pieces = if p.pieces.len() == p.maneuver.segments.len() {
                    p.pieces.clone()
                } else {
                    super::correct::pieces_of(&p)
                };
                for (segment, piece) in p.maneuver.segments.iter().zip(pieces) {
                    steps.push(Step {
                        segment: *segment,
                        piece: Piece {
                            step: Some(CORRECTION),
                            ..piece
                        },
                    });
                }
                let m = Maneuver {
                    roller: roller.clone(),
                    start: at,
                    segments: p.maneuver.segments.clone(),
                };
                at = m.end_closed().unwrap_or(goal);
                marks.remove(0);
                depth.remove(0);
                turned |= matches!(schedule, Schedule::At(f) if to == f);
                from = to;
            }
            None if depth[0] < HALVINGS => {
                let d = depth[0] + 1;
                depth[0] = d;
                marks.insert(0, 0.5 * (from + to));
                depth.insert(0, d);
            }
            None => {
                return Err(unsolved(
                    request,
                    "the body planner's legs leave the free space (bodies get plans where it \
                     leaves about a body size round the path)",
                ))
            }
        }
    }
    super::finish(request, free, roller, steps, iterations, attempts).ok_or_else(|| {
        unsolved(
            request,
            "the body's legs did not join exactly (a bug; please report)",
        )
    })
}
