//! Bodies of revolution in a scene (docs/MATH.md §11(e)): the contact
//! point rolls exactly along the free path, as the ball's does, and the
//! orientation left over is removed by a closed train of thin loops at a
//! site with room.
//!
//! A segment prescribes the contact point's path on the plate (a line or
//! an arc); the body's orientation follows from it, in closed form along
//! its `g₁` arcs and `g₂` lines and integrated otherwise (`rolling`,
//! §10(g)). So the course of the free path is rolled as it is, whatever the
//! corridor's width. What is left differs from the ball's in one way: a
//! body's rolling is not right-invariant, so the rotation a correction
//! must make depends on where it is made. At a site, the orientation that
//! the rest of the course takes to the goal is found by rolling the rest
//! backwards from the goal (rolling without slip or spin retraces itself
//! when the contact path is reversed), and the train
//! ([`super::train::body_train`]) turns the body from the orientation it
//! arrives with to that one, its loops' widths solved on the executed
//! turn. A train needs a free strip about a quarter of the body's
//! meridian long (its roll-out tips the body by a quarter turn); its width
//! only sets how many loops it takes.

use super::correct::{around, rooms, run, sites};
use super::train::{body_train, long_enough, Room, Turner, COARSE_STEP, EXTRAPOLATION_STEP};
use super::{finish, unsolved, PlanError, Step, CORRECTION};
use crate::config::Configuration;
use crate::flows::Field;
use crate::planner::options::PlanRequest;
use crate::planner::plan::{Piece, Plan};
use crate::rolling::{Roller, Segment};
use crate::scene::{FreeSpace, Piece as PathPiece};
use crate::surface::Surface;
use nalgebra::{Rotation2, UnitQuaternion, Vector2};
use std::sync::Arc;

/// How often a correction that the train cannot make at once is split in
/// two (each half from the orientation the first reached).
const SPLITS: usize = 2;

/// The step that rolls a body along a piece of the free path: the ball's,
/// with the amplitude in body sizes (the arc is no latitude flow).
fn roll_step(request: &PlanRequest, piece: &PathPiece, unit: f64) -> Step {
    let mut step = super::correct::roll_step(request, piece, unit);
    step.piece.phi = piece.length() / unit;
    step
}

/// The steps with their arcs' amplitudes in body sizes (the ball's
/// `roll_step` gives a latitude flow's).
fn in_sizes(steps: Vec<Step>, unit: f64) -> Vec<Step> {
    steps
        .into_iter()
        .map(|s| Step {
            piece: Piece {
                phi: if s.piece.field == Field::G1 {
                    s.segment.length() / unit
                } else {
                    s.piece.phi
                },
                ..s.piece
            },
            ..s
        })
        .collect()
}

/// The reverse of `steps`: the same contact path traced backwards.
fn reversed(steps: &[Step]) -> Vec<Step> {
    steps
        .iter()
        .rev()
        .map(|s| {
            let t = s.segment.duration;
            let k = s.segment.turn_rate;
            Step {
                segment: Segment {
                    duration: t,
                    velocity: -(Rotation2::new(k * t) * s.segment.velocity),
                    turn_rate: -k,
                },
                piece: s.piece,
            }
        })
        .collect()
}

/// A train (or two, or four) at `at` that turns the body by `c`, within
/// one of the site's rooms.
fn correction(
    rooms: &[Room],
    turners: (&Turner, &Turner),
    at: &Configuration,
    c: &UnitQuaternion<f64>,
) -> Option<Vec<Vector2<f64>>> {
    rooms
        .iter()
        .find_map(|room| within(room, turners, at, c, SPLITS))
}

/// A train in `room` that turns the body by `c`, or two for its halves
/// (each from the orientation the first reached), `splits` times over.
fn within(
    room: &Room,
    turners: (&Turner, &Turner),
    at: &Configuration,
    c: &UnitQuaternion<f64>,
    splits: usize,
) -> Option<Vec<Vector2<f64>>> {
    if let Some(ds) = body_train(room, turners, at, c) {
        return Some(ds);
    }
    if splits == 0 {
        return None;
    }
    let half = UnitQuaternion::from_scaled_axis(c.scaled_axis() * 0.5);
    let first = within(room, turners, at, &half, splits - 1)?;
    let mid = Configuration {
        orientation: turners.1.roll(at, &first),
        ..*at
    };
    let rest = c * at.orientation * mid.orientation.inverse();
    let second = within(room, turners, &mid, &rest, splits - 1)?;
    Some(first.into_iter().chain(second).collect())
}

pub(super) fn plan(
    request: &PlanRequest,
    free: &FreeSpace,
    course: &[PathPiece],
    surface: Arc<Surface>,
) -> Result<Plan, PlanError> {
    let unit = surface.size;
    let roller = Roller::Body(surface);
    let coarse = Turner::new(&roller, COARSE_STEP);
    let fine = Turner::new(&roller, EXTRAPOLATION_STEP);
    let along: Vec<Step> = course.iter().map(|p| roll_step(request, p, unit)).collect();
    if let Some(p) = finish(request, free, roller.clone(), along.clone(), 0, 1) {
        return Ok(p);
    }
    let end = run(&roller, request.start, &along);
    let theta = (request.goal.orientation * end.orientation.inverse()).angle();
    // Whether some site had a room long enough for a train: what a refusal
    // says was missing.
    let mut long = false;
    for site in sites(free, course, request.start.position, theta, unit) {
        let (prefix, suffix) = around(request, course, &site, unit);
        let (prefix, suffix) = (in_sizes(prefix, unit), in_sizes(suffix, unit));
        let at = run(&roller, request.start, &prefix);
        // The orientation the rest takes to the goal: the rest rolled
        // backwards from the goal.
        let want = run(&roller, request.goal, &reversed(&suffix));
        let c = want.orientation * at.orientation.inverse();
        let rooms = rooms(free, &site, unit);
        long |= rooms.iter().any(|r| long_enough(r, &coarse, &at));
        let Some(ds) = correction(&rooms, (&coarse, &fine), &at, &c) else {
            continue;
        };
        let loops = ds
            .iter()
            .map(|d| super::straight(request, *d, unit, CORRECTION));
        let all: Vec<Step> = prefix.iter().copied().chain(loops).chain(suffix).collect();
        if let Some(p) = finish(request, free, roller.clone(), all, 0, 1) {
            return Ok(p);
        }
    }
    Err(unsolved(
        request,
        if long {
            "the free space along the way is so narrow that the loops turning the body in place \
             would be too many"
        } else {
            "no place along the way leaves a free strip long enough for the body's turns in place \
             (about a quarter of its meridian)"
        },
    ))
}
