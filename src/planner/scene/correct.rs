//! The ball in a scene (docs/MATH.md §11c): roll along the free path, then
//! remove the rotation that is left by a closed maneuver at a site with
//! room.
//!
//! Rolling is right-invariant: a maneuver that turns the ball by `C` (world
//! frame) from one orientation does so from every orientation. So after
//! the free path is rolled, what is left is one rotation `E = R_g R_endᵀ`,
//! and a closed maneuver inserted anywhere removes it if it turns the ball
//! by `E` conjugated by the rest of the path (`C = H⁻¹ R_g R_siteᵀ`, `H` the
//! rotation of what follows). Sites are points of the path, moved up the
//! clearance by a straight detour out and back; the one with the most room
//! is tried first. At a site, with room `ρ` (its clearance):
//!
//! * **local**: the alternating planner's plan from the site to itself
//!   turned by `C^{1/k}`, repeated `k` times; `k` grows until the plan's
//!   path keeps the constraints (a plan for a turn `θ/k` wanders about
//!   `1.5 (θ/k)^{1/3}` radii, so `k ≈ θ (1.5 r/ρ)³`);
//! * **train**: in a long free rectangle through the site, loops of
//!   straight rolls (`train`), whose cost grows as `1/w` with the width.
//!
//! The shorter that keeps the constraints wins.

use super::path::ascend;
use super::train::{train, Room};
use super::{
    duration, finish, straight, strokes, unsolved, Step, ALONG_PATH, CORRECTION, ROUNDING,
};
use crate::config::Configuration;
use crate::flows::Field;
use crate::numeric::{cbrt, powi};
use crate::planner::ball;
use crate::planner::options::{PlanError, PlanOptions, PlanRequest, MIN_TOLERANCE};
use crate::planner::plan::{Piece, Plan};
use crate::rolling::{Roller, Segment};
use crate::scene::{check_path, FreeSpace, Piece as PathPiece};
use nalgebra::{Rotation2, UnitQuaternion, Vector2};
use std::f64::consts::FRAC_PI_2;

/// Sites tried, most room first.
const MAX_SITES: usize = 6;
/// Most repeats of a local plan.
const MAX_REPEATS: usize = 256;
/// Sites closer than this (radii) to a better one are not tried.
const SITE_SPACING: f64 = 0.1;
/// Longest half-length (radii) a room is searched to.
const ROOM_REACH: f64 = 8.0;

/// Where a correction goes: before piece `piece` of the path, cut at
/// `fraction`, after a detour from `on_path` through `route` to `at`.
#[derive(Debug, Clone)]
pub(super) struct Site {
    piece: usize,
    fraction: f64,
    on_path: Vector2<f64>,
    direction: Vector2<f64>,
    /// Along the nearest wall: across the clearance gradient at `on_path`.
    wall: Vector2<f64>,
    route: Vec<Vector2<f64>>,
    at: Vector2<f64>,
    room: f64,
}

/// The step that rolls along a piece of the free path.
pub(super) fn roll_step(request: &PlanRequest, piece: &PathPiece, r: f64) -> Step {
    match piece {
        PathPiece::Line(a, b) => straight(request, b - a, r, ALONG_PATH),
        PathPiece::Arc(arc) => {
            let length = arc.length();
            let ccw = arc.tangent.perp(&arc.normal) > 0.0;
            let turn = if ccw { arc.sweep } else { -arc.sweep };
            let t = duration(request, length, r);
            // A centre arc of radius ρ is a g₁ flow at latitude atan(r/ρ),
            // whose longitude advances by L/(r cos v) (docs/MATH.md §5).
            let rho = arc.radius;
            Step {
                segment: Segment {
                    duration: t,
                    velocity: arc.tangent * (length / t),
                    turn_rate: turn / t,
                },
                piece: Piece {
                    field: Field::G1,
                    phi: turn * (rho * rho + r * r).sqrt() / r,
                    step: Some(ALONG_PATH),
                },
            }
        }
    }
}

pub(super) fn run(roller: &Roller, from: Configuration, steps: &[Step]) -> Configuration {
    steps.iter().fold(from, |c, s| {
        roller.advance(&s.segment, &c, s.segment.duration)
    })
}

/// A rough cost (path length) of a correction by `theta` at a site with
/// `room`, reached by a detour of `detour` (out and back): what orders the
/// sites. A local plan for a turn `θ` runs about `8 θ^{1/3}` radii and
/// wanders about `1.5 θ^{1/3}`; a train about `2θr²/b` with loops `b`
/// wide.
fn estimate(theta: f64, room: f64, detour: f64, r: f64) -> f64 {
    if room <= 0.0 {
        return f64::INFINITY;
    }
    let k = (theta * powi(1.5 * r / (0.9 * room), 3)).ceil().max(1.0);
    let local = if k <= MAX_REPEATS as f64 {
        8.0 * r * k * cbrt(theta / k)
    } else {
        f64::INFINITY
    };
    let b = (1.6 * room).min(r);
    let train = 2.0 * theta * r * r / b + 2.0 * theta * r + std::f64::consts::PI * r;
    2.0 * detour + local.min(train)
}

/// The candidate sites, cheapest (by [`estimate`]) first: points of the
/// path, each as it is and moved up the clearance.
pub(super) fn sites(
    free: &FreeSpace,
    course: &[PathPiece],
    start: Vector2<f64>,
    theta: f64,
    r: f64,
) -> Vec<Site> {
    let mut cuts = vec![];
    if course.is_empty() {
        cuts.push((0, 0.0, start, Vector2::x()));
    }
    for (j, piece) in course.iter().enumerate() {
        for f in [0.0, 1.0 / 3.0, 2.0 / 3.0] {
            let p = if f == 0.0 {
                piece.start()
            } else {
                piece.split(f).0.end()
            };
            cuts.push((j, f, p, piece.direction(f)));
        }
        if j + 1 == course.len() {
            cuts.push((course.len(), 0.0, piece.end(), piece.direction(1.0)));
        }
    }
    let mut out: Vec<(f64, Site)> = vec![];
    for (piece, fraction, on_path, direction) in cuts {
        let (route, normal) = ascend(free, on_path, r);
        let wall = Vector2::new(-normal.y, normal.x);
        let mut detour = 0.0;
        let mut from = on_path;
        for q in &route {
            detour += (q - from).norm();
            from = *q;
        }
        for (route, detour) in [(vec![], 0.0), (route, detour)] {
            let at = route.last().copied().unwrap_or(on_path);
            let room = free.point(&at).value;
            let site = Site {
                piece,
                fraction,
                on_path,
                direction,
                wall,
                route,
                at,
                room,
            };
            out.push((estimate(theta, room, detour, r), site));
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut kept: Vec<Site> = vec![];
    for (cost, s) in out {
        if cost.is_finite()
            && kept.len() < MAX_SITES
            && kept.iter().all(|k| (k.at - s.at).norm() > SITE_SPACING * r)
        {
            kept.push(s);
        }
    }
    kept
}

/// The plan through `site` with the correction `make` builds for the
/// rotation left there.
struct Through {
    prefix: Vec<Step>,
    suffix: Vec<Step>,
    at: Configuration,
    /// The rotation the site's correction must make.
    correction: UnitQuaternion<f64>,
}

/// The steps before and after the correction at `site`: the course up to
/// the site and the detour out (`prefix`), the detour back and the rest of
/// the course (`suffix`); `unit` is the ball's radius or the body's size.
pub(super) fn around(
    request: &PlanRequest,
    course: &[PathPiece],
    site: &Site,
    unit: f64,
) -> (Vec<Step>, Vec<Step>) {
    let r = unit;
    let (mut before, mut after) = (vec![], vec![]);
    for (j, p) in course.iter().enumerate() {
        match j.cmp(&site.piece) {
            std::cmp::Ordering::Less => before.push(*p),
            std::cmp::Ordering::Greater => after.push(*p),
            std::cmp::Ordering::Equal if site.fraction > 0.0 => {
                let (a, b) = p.split(site.fraction);
                before.push(a);
                after.push(b);
            }
            std::cmp::Ordering::Equal => after.push(*p),
        }
    }
    let mut prefix: Vec<Step> = before.iter().map(|p| roll_step(request, p, r)).collect();
    let mut suffix = vec![];
    let mut from = site.on_path;
    for q in &site.route {
        prefix.push(straight(request, q - from, r, CORRECTION));
        from = *q;
    }
    for q in site
        .route
        .iter()
        .rev()
        .skip(1)
        .chain(std::iter::once(&site.on_path))
    {
        suffix.push(straight(request, q - from, r, CORRECTION));
        from = *q;
    }
    suffix.extend(after.iter().map(|p| roll_step(request, p, r)));
    (prefix, suffix)
}

fn through(request: &PlanRequest, course: &[PathPiece], site: &Site) -> Through {
    let r = request.radius;
    let roller = Roller::Ball(r);
    let (prefix, suffix) = around(request, course, site, r);
    let at = run(&roller, request.start, &prefix);
    let rest = run(
        &roller,
        Configuration {
            position: at.position,
            orientation: UnitQuaternion::identity(),
        },
        &suffix,
    );
    let correction =
        rest.orientation.inverse() * request.goal.orientation * at.orientation.inverse();
    Through {
        prefix,
        suffix,
        at,
        correction,
    }
}

/// The pieces of a plan's segments, marked as a correction.
pub(super) fn pieces_of(p: &Plan) -> Vec<Piece> {
    let n = p.maneuver.segments.len();
    let first = n - p.alternating_segments.min(n);
    (0..n)
        .map(|i| {
            if let Some(piece) = p.pieces.get(i) {
                Piece {
                    step: Some(CORRECTION),
                    ..*piece
                }
            } else if i < first {
                Piece {
                    field: Field::G2,
                    phi: p.maneuver.segments[i].length() / p.maneuver.radius(),
                    step: Some(CORRECTION),
                }
            } else {
                Piece {
                    field: Field::alternating(p.first_field, i - first),
                    phi: p.amplitudes[i - first],
                    step: Some(CORRECTION),
                }
            }
        })
        .collect()
}

/// `k` repeats of the alternating planner's plan for `C^{1/k}` in place.
fn local(
    request: &PlanRequest,
    free: &FreeSpace,
    at: &Configuration,
    correction: &UnitQuaternion<f64>,
    room: f64,
    effort: &mut (usize, usize),
) -> Option<Vec<Step>> {
    let r = request.radius;
    let floor = -ROUNDING * r;
    let far = at.position.amax() / r;
    let mut k = 1usize;
    for _ in 0..8 {
        let turn = UnitQuaternion::from_scaled_axis(correction.scaled_axis() / k as f64);
        let tolerance = (request.options.tolerance / (4.0 * k as f64))
            .max(MIN_TOLERANCE)
            .max(1e-13 * far);
        let sub = PlanRequest {
            start: *at,
            goal: Configuration {
                position: at.position,
                orientation: turn * at.orientation,
            },
            radius: r,
            shape: None,
            scene: None,
            options: PlanOptions {
                tolerance,
                timing: request.options.timing,
                seed: request.options.seed,
                max_iterations: request.options.max_iterations,
                ..PlanOptions::default()
            },
        };
        let p = ball::plan(&sub).ok()?;
        effort.0 += p.iterations;
        effort.1 += p.attempts;
        let path = strokes(&p.maneuver.segments);
        if check_path(free, at.position, &path).clearance >= floor {
            let pieces = pieces_of(&p);
            let one: Vec<Step> = p
                .maneuver
                .segments
                .iter()
                .zip(pieces)
                .map(|(&segment, piece)| Step { segment, piece })
                .collect();
            return Some(one.iter().copied().cycle().take(k * one.len()).collect());
        }
        // How far it went: the repeats scale as (1/k)^{1/3}.
        let mut reach = 0.0f64;
        let mut q = at.position;
        for s in &path {
            let (piece, _) = crate::scene::piece_of(q, s);
            reach = reach.max(piece.max_distance_from(&at.position));
            q += s.displacement();
        }
        let grow = powi(reach / (0.9 * room.max(1e-300)), 3);
        let next = ((k as f64) * grow).ceil();
        k = if next.is_finite() && next > 2.0 * k as f64 {
            next as usize
        } else {
            2 * k
        };
        if k > MAX_REPEATS {
            return None;
        }
    }
    None
}

/// Free rectangles through `site.at`, best first: along the path, along
/// the wall the path point is nearest to (across the clearance gradient)
/// and directions close to those, each at a few widths below the site's
/// room; the widest whose length admits the tilted group of a train comes
/// first.
pub(super) fn rooms(free: &FreeSpace, site: &Site, r: f64) -> Vec<Room> {
    if site.room <= 0.0 {
        return vec![];
    }
    // How far a capsule of radius `width` reaches from the site along `d`.
    let reach = |d: Vector2<f64>, width: f64| {
        let free_at = |len: f64| !free.blocked(&PathPiece::Line(site.at, site.at + d * len), width);
        let (mut lo, mut hi) = (0.0, ROOM_REACH * r);
        if free_at(hi) {
            return hi;
        }
        while hi - lo > 1e-3 * r {
            let mid = 0.5 * (lo + hi);
            if free_at(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    };
    let mut bases = vec![];
    for d in [site.direction, site.wall] {
        if let Some(d) = d.try_normalize(1e-300) {
            bases.push(d);
        }
    }
    if bases.is_empty() {
        bases.extend([Vector2::x(), Vector2::y()]);
    }
    let mut out: Vec<Room> = vec![];
    for base in bases {
        for tilt in [0.0, 0.01, -0.01, 0.03, -0.03, 0.1, -0.1, FRAC_PI_2] {
            let along = Rotation2::new(tilt) * base;
            for share in [0.9, 0.6, 0.35, 0.2] {
                let width = share * site.room;
                out.push(Room {
                    along,
                    ahead: reach(along, width),
                    behind: reach(-along, width),
                    half_width: width,
                });
            }
        }
    }
    // Long enough for the tilted group first, then the widest.
    let fits = |room: &Room| {
        room.ahead.max(room.behind) >= (FRAC_PI_2 + 0.1) * r
            && room.ahead.min(room.behind) >= 0.1 * r
    };
    let length = |room: &Room| room.ahead + room.behind;
    out.sort_by(|a, b| {
        fits(b)
            .cmp(&fits(a))
            .then(b.half_width.total_cmp(&a.half_width))
            .then(length(b).total_cmp(&length(a)))
    });
    out.truncate(4);
    out
}

/// A train of loops in one of the site's rooms.
fn loops(
    request: &PlanRequest,
    free: &FreeSpace,
    site: &Site,
    c: &UnitQuaternion<f64>,
) -> Option<Vec<Step>> {
    let r = request.radius;
    for room in rooms(free, site, r) {
        if let Some(ds) = train(&room, c, r) {
            return Some(
                ds.iter()
                    .map(|d| straight(request, *d, r, CORRECTION))
                    .collect(),
            );
        }
    }
    None
}

/// Plans the ball along `course` with a correction at the best site.
pub(super) fn plan_ball(
    request: &PlanRequest,
    free: &FreeSpace,
    course: &[PathPiece],
) -> Result<Plan, PlanError> {
    let r = request.radius;
    let roller = Roller::Ball(r);
    let mut effort = (0usize, 0usize);
    let along: Vec<Step> = course.iter().map(|p| roll_step(request, p, r)).collect();
    if let Some(p) = finish(request, free, roller.clone(), along.clone(), 0, 1) {
        return Ok(p);
    }
    let end = run(&roller, request.start, &along);
    let theta = (request.goal.orientation * end.orientation.inverse()).angle();
    for site in sites(free, course, request.start.position, theta, r) {
        let t = through(request, course, &site);
        let mut best: Option<Plan> = None;
        let mut offer = |steps: Option<Vec<Step>>, effort: &(usize, usize)| {
            let Some(steps) = steps else { return };
            let all: Vec<Step> = t
                .prefix
                .iter()
                .chain(&steps)
                .chain(&t.suffix)
                .copied()
                .collect();
            if let Some(p) = finish(request, free, roller.clone(), all, effort.0, effort.1) {
                if best
                    .as_ref()
                    .is_none_or(|b| p.maneuver.path_length() < b.maneuver.path_length())
                {
                    best = Some(p);
                }
            }
        };
        let steps = local(request, free, &t.at, &t.correction, site.room, &mut effort);
        if std::env::var("PB_DEBUG").is_ok() {
            eprintln!(
                "site {:?} room {} local {}",
                site.at,
                site.room,
                steps.is_some()
            );
        }
        offer(steps, &effort);
        let steps = loops(request, free, &site, &t.correction);
        if std::env::var("PB_DEBUG").is_ok() {
            eprintln!(
                "  rooms {:?} loops {}",
                rooms(free, &site, r)
                    .iter()
                    .map(|r| (r.ahead, r.behind, r.half_width))
                    .collect::<Vec<_>>(),
                steps.is_some()
            );
        }
        offer(steps, &effort);
        if let Some(p) = best {
            return Ok(p);
        }
    }
    Err(unsolved(
        request,
        "no place along the way leaves room for the turns in place",
    ))
}
