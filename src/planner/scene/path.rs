//! The free path of the contact point (docs/MATH.md §11b): the shortest
//! planar path that keeps [`PATH_CLEARANCE`] from the grown obstacles and
//! the workspace boundary, with a short escape first (last) when the start
//! (goal) lies closer than that to them; and the refusal of a pair it
//! cannot join, `disconnected` or `too_narrow`.

use super::{refuse, PlanError, Refusal, PATH_CLEARANCE, ROUNDING};
use crate::numeric::{powi, sin_cos, Short};
use crate::planner::options::PlanRequest;
use crate::scene::{shortest_path, FreeSpace, Piece};
use nalgebra::Vector2;
use std::f64::consts::TAU;

/// Directions an escape tries.
const ESCAPE_DIRECTIONS: usize = 32;

/// The free path from the request's start to its goal (contact points).
pub(super) fn course(
    free: &FreeSpace,
    request: &PlanRequest,
    unit: f64,
) -> Result<Vec<Piece>, PlanError> {
    course_clear_by(free, request, unit, PATH_CLEARANCE * unit)
}

/// [`course`] keeping `clearance` (world units, at least
/// [`PATH_CLEARANCE`]) from the grown obstacles: bodies, whose legs wander
/// off the path, ask for more where there is room.
pub(super) fn course_clear_by(
    free: &FreeSpace,
    request: &PlanRequest,
    unit: f64,
    clearance: f64,
) -> Result<Vec<Piece>, PlanError> {
    let (a, b) = (request.start.position, request.goal.position);
    // The clearance must stand clear of the roadmap's rounding too.
    let need = clearance
        .max(PATH_CLEARANCE * unit)
        .max(1e-10 * free.scale());
    let first = escape(free, a, need, unit);
    let last = escape(free, b, need, unit);
    let (Some(first), Some(last)) = (first, last) else {
        return Err(narrow(free, a, b, need, unit));
    };
    let Some(path) = shortest_path(free, first.end(), last.end(), need) else {
        return Err(narrow(free, a, b, need, unit));
    };
    let mut pieces = vec![];
    if first.length() > 0.0 {
        pieces.push(first);
    }
    pieces.extend(path.pieces);
    if last.length() > 0.0 {
        let (p, q) = (last.start(), last.end());
        pieces.push(Piece::Line(q, p));
    }
    Ok(pieces)
}

/// Why no path at the planner's clearance joins `a` and `b`: none at all
/// (`disconnected`), or only through passages narrower than twice it.
fn narrow(free: &FreeSpace, a: Vector2<f64>, b: Vector2<f64>, need: f64, unit: f64) -> PlanError {
    let touching = -ROUNDING * unit;
    let joined = shortest_path(free, a, b, touching.max(0.0)).is_some()
        || shortest_path(free, a, b, 0.0).is_some();
    if joined {
        refuse(
            Refusal::TooNarrow,
            None,
            format!(
                "obstacles: start and goal are joined only through passages narrower than {} \
                 radii (the planner passes any at least {} wide)",
                Short(2.0 * need / unit),
                Short(super::PASSAGE_WIDTH)
            ),
        )
    } else {
        refuse(
            Refusal::Disconnected,
            None,
            format!(
                "obstacles: no free path joins start and goal: the contact point would have to \
                 come nearer than the margin {} to an obstacle, or leave the workspace",
                Short(free.margin())
            ),
        )
    }
}

/// A straight piece from `p` to a point with at least `need` clearance
/// that keeps every constraint on the way (a point piece when `p` has the
/// clearance already), or `None` when no such short piece exists.
pub(super) fn escape(free: &FreeSpace, p: Vector2<f64>, need: f64, unit: f64) -> Option<Piece> {
    if free.point(&p).value >= need {
        return Some(Piece::Line(p, p));
    }
    let floor = -ROUNDING * unit;
    let mut length = 2.0 * need;
    while length <= 0.5 * unit {
        for k in 0..ESCAPE_DIRECTIONS {
            let (s, c) = sin_cos(TAU * k as f64 / ESCAPE_DIRECTIONS as f64);
            let q = p + Vector2::new(c, s) * length;
            let piece = Piece::Line(p, q);
            if free.point(&q).value >= need && !free.blocked(&piece, floor) {
                return Some(piece);
            }
        }
        length *= 2.0;
    }
    None
}

/// Walks from `p` up the clearance: rounds of a line search along the
/// steepest direction (by central differences at half the clearance), each leg a straight piece
/// that keeps every constraint, until a round gains less than a percent.
/// Returns the legs' end points (empty when nothing better is found) and
/// the first round's direction (zero where there is none): across the
/// nearest wall.
pub(super) fn ascend(
    free: &FreeSpace,
    p: Vector2<f64>,
    unit: f64,
) -> (Vec<Vector2<f64>>, Vector2<f64>) {
    let c = |q: Vector2<f64>| free.point(&q).value;
    let floor = -ROUNDING * unit;
    let mut legs = vec![];
    let mut normal = Vector2::zeros();
    let mut at = p;
    let mut here = c(p);
    for round in 0..12 {
        // Differences as wide as half the clearance straddle the ridges
        // where the nearest constraint changes, and point along them.
        let h = (1e-3 * unit).max(0.5 * here);
        let g = Vector2::new(
            c(at + Vector2::x() * h) - c(at - Vector2::x() * h),
            c(at + Vector2::y() * h) - c(at - Vector2::y() * h),
        );
        let Some(dir) = g.try_normalize(1e-300) else {
            break;
        };
        if round == 0 {
            normal = dir;
        }
        let mut best = (here, at);
        for k in 0..14 {
            // Steps from 1e-3 to 8 radii, geometric.
            let q = at + dir * (unit * 1e-3 * powi(2.0, k));
            let value = c(q);
            if value > best.0 && !free.blocked(&Piece::Line(at, q), floor) {
                best = (value, q);
            }
        }
        if best.0 <= here + 0.01 * here.abs().max(1e-3 * unit) {
            if best.0 > here {
                legs.push(best.1);
            }
            break;
        }
        (here, at) = best;
        legs.push(at);
    }
    (legs, normal)
}
