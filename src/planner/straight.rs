//! The straight planner (docs/MATH.md §9): plans of straight rolls only.
//! Three rolls reach any goal (Hammersley); where the three-roll family
//! gives nothing shorter than the best four-roll plan found, four rolls.
//!
//! * **Three rolls** (six unknowns, five equations: a one-parameter
//!   family). For given lengths the rotation is solved in closed form
//!   (four branches), so the family is a curve in the space of the three
//!   lengths. It is swept along `ℓ₁` at the resolution
//!   [`SWEEP_STEP`]` / refine`, and for each `ℓ₁` the two other lengths on
//!   an [`INNER_STEPS`]² grid of `[0, 2π]²`; the points nearest the family
//!   (position error below [`NEAR`] grid steps), shortest first, are
//!   projected onto it by Gauss–Newton and shortened along it by the
//!   projected descent of `rolls` (exact Jacobians), at most
//!   [`POLISHED`] of them.
//! * **Four rolls**: Becker's two-and-two (two rolls re-orient, two of
//!   length 2πn translate without turning), the re-orientation swept over
//!   its one-parameter family, then shortened along the three-parameter
//!   four-roll family by the same descent.
//!
//! Deterministic (fixed grids, no randomness) and bounded (fixed sample
//! counts and iteration caps).

use super::assemble::{accept, empty_plan, exhausted};
use super::options::{PlanError, PlanRequest, PlannerKind, Timing};
use super::plan::{ChartKind, ChartName, Piece, Plan};
use super::rolls::{three_roll_headings, two_roll, Quat, Rolls, Unknowns};
use crate::flows::Field;
use crate::numeric::sin_cos;
use crate::rolling::{Maneuver, Roller, Segment};
use nalgebra::{Vector2, Vector3};
use std::f64::consts::{PI, TAU};

/// Resolution (radii of `ℓ₁`) of the three-roll sweep at `refine = 1`.
pub const SWEEP_STEP: f64 = TAU / 12.0;
/// Grid steps per side of the `(ℓ₂, ℓ₃)` grid on `[0, 2π]²`.
pub const INNER_STEPS: usize = 12;
/// Grid points whose position error is below this many grid steps are
/// candidates.
const NEAR: f64 = 2.0;
/// Candidates projected and shortened, shortest first.
pub const POLISHED: usize = 16;
/// Candidates within this many grid steps (each length) of one already
/// polished on the same branch are skipped.
const NEIGHBOURS: f64 = 1.5;
/// Samples of the two-roll re-orientation family.
const REORIENT_SAMPLES: usize = 64;
/// Descent steps per candidate.
const DESCENT_STEPS: usize = 80;
/// Rolls shorter than this (radii) are left out when the plan still
/// passes without them.
const TINY_ROLL: f64 = 1e-9;
/// Below this size (radii / rad) the goal equals the start.
const SAME_CONFIGURATION: f64 = 1e-14;

/// The best plan of each class a straight search found (lengths in radii).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StraightSearch {
    /// Shortest three-roll plan found, if any.
    pub three: Option<f64>,
    /// Shortest four-roll plan found.
    pub four: Option<f64>,
}

/// A solved sequence of rolls, unit ball, from the identity.
#[derive(Debug, Clone, Copy)]
struct Found {
    n: usize,
    x: Unknowns,
    length: f64,
}

/// The relative problem of a request: rotation `R_g R_sᵀ` and offset in radii.
fn relative(request: &PlanRequest) -> (nalgebra::UnitQuaternion<f64>, Vector2<f64>) {
    let rotation = request.goal.orientation * request.start.orientation.inverse();
    let delta = (request.goal.position - request.start.position) / request.radius;
    (rotation, delta)
}

/// Runs both searches; `refine` multiplies the resolution of the
/// three-roll sweep (1 for planning; the bench compares 16).
fn search(
    request: &PlanRequest,
    refine: usize,
    iterations: &mut usize,
) -> (Option<Found>, Option<Found>) {
    let (rotation, delta) = relative(request);
    let tol = 1e-3 * request.options.tolerance;
    let three = three_rolls(
        &Rolls::new(3, &rotation, delta),
        delta.norm(),
        refine,
        tol,
        iterations,
    );
    let four = four_rolls(&Rolls::new(4, &rotation, delta), tol, iterations);
    (three, four)
}

/// The lengths of the best three- and four-roll plans found for `request`
/// (the ball; `refine` as for planning is 1).
pub fn straight_search(request: &PlanRequest, refine: usize) -> StraightSearch {
    let mut iterations = 0;
    let (three, four) = search(request, refine.max(1), &mut iterations);
    StraightSearch {
        three: three.map(|f| f.length),
        four: four.map(|f| f.length),
    }
}

fn three_rolls(
    rolls: &Rolls,
    distance: f64,
    refine: usize,
    tol: f64,
    iterations: &mut usize,
) -> Option<Found> {
    let h = TAU / INNER_STEPS as f64;
    let h1 = SWEEP_STEP / refine as f64;
    // ℓ₂, ℓ₃ ≤ 2π, so Σℓ ≥ |Δ| needs ℓ₁ ≥ |Δ| − 4π.
    let lo = (distance - 2.0 * TAU).max(0.0);
    let hi = (distance + PI).max(TAU);
    let k1 = ((hi - lo) / h1).ceil() as usize;
    let inner: Vec<(f64, (f64, f64))> = (0..INNER_STEPS)
        .map(|j| {
            let l = (j as f64 + 0.5) * h;
            (l, sin_cos(0.5 * l))
        })
        .collect();
    let signs: [Quat; 2] = [rolls.goal, rolls.goal.map(|g| -g)];
    let mut candidates: Vec<(f64, (usize, [f64; 6]))> = Vec::new();
    for i in 0..k1 {
        let l1 = lo + (i as f64 + 0.5) * h1;
        let half1 = sin_cos(0.5 * l1);
        for &(l2, half2) in &inner {
            for &(l3, half3) in &inner {
                let l = [l1, l2, l3];
                for (sheet, goal) in signs.iter().enumerate() {
                    for root in 0..2 {
                        let Some((t, end)) =
                            three_roll_headings([half1, half2, half3], l, goal, root)
                        else {
                            continue;
                        };
                        let miss = (end - rolls.target).norm() / h;
                        if miss < NEAR {
                            let x = [l1, l2, l3, t[0], t[1], t[2]];
                            candidates.push((l1 + l2 + l3 + miss * h, (2 * sheet + root, x)));
                        }
                    }
                }
            }
        }
    }
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut best: Option<Found> = None;
    // Neighbours of a polished candidate on its branch mostly lie on the
    // same piece of the family: the budget goes to other pieces.
    let mut polished: Vec<(usize, [f64; 6])> = Vec::new();
    let near = |a: &[f64; 6], b: &[f64; 6]| (0..3).all(|k| (a[k] - b[k]).abs() <= NEIGHBOURS * h);
    for (_, (sheet, c)) in candidates {
        if polished.len() >= POLISHED {
            break;
        }
        if polished.iter().any(|(s, p)| *s == sheet && near(p, &c)) {
            continue;
        }
        polished.push((sheet, c));
        let mut x = [0.0; 8];
        x[..6].copy_from_slice(&c);
        if let Some(found) = polish(rolls, x, tol, iterations) {
            if best.is_none_or(|b| found.length < b.length) {
                best = Some(found);
            }
        }
    }
    best
}

/// Projects `x` onto the solutions, shortens it along its family, and
/// projects it to `tol`.
fn polish(rolls: &Rolls, x: Unknowns, tol: f64, iterations: &mut usize) -> Option<Found> {
    let x = rolls.project(x, 1e-13, 40, iterations)?;
    let x = if rolls.n == 3 {
        rolls.descend_curve(x, DESCENT_STEPS, iterations)
    } else {
        rolls.descend(x, DESCENT_STEPS, iterations)
    };
    let x = rolls.project(x, tol.min(1e-13), 20, iterations)?;
    Some(Found {
        n: rolls.n,
        x,
        length: rolls.length(&x),
    })
}

/// Becker's two-and-two, swept over the re-orientation family, then
/// shortened as a general four-roll plan.
fn four_rolls(rolls: &Rolls, tol: f64, iterations: &mut usize) -> Option<Found> {
    let mut best: Option<(f64, Unknowns)> = None;
    let identity = rolls.goal[0].abs() >= 1.0 - 1e-15;
    for sign in [1.0, -1.0] {
        let goal = rolls.goal.map(|g| sign * g);
        for i in 0..REORIENT_SAMPLES {
            let psi = TAU * (i as f64 + 0.5) / REORIENT_SAMPLES as f64;
            let pair = if identity {
                // No re-orientation: two rolls there and back.
                Some([(1.0, 0.0), (1.0, PI)])
            } else {
                two_roll(&goal, psi)
            };
            let Some([(la, ta), (lb, tb)]) = pair else {
                continue;
            };
            let (sa, ca) = sin_cos(ta);
            let (sb, cb) = sin_cos(tb);
            let reach = Vector2::new(ca, sa) * la + Vector2::new(cb, sb) * lb;
            // The rest by two rolls of 2πn that leave the orientation as it is.
            let rest = rolls.target - reach;
            let d = rest.norm();
            let n = (d / (2.0 * TAU)).ceil().max(1.0);
            let l = TAU * n;
            let half = crate::numeric::acos((d / (2.0 * l)).clamp(-1.0, 1.0));
            let heading = if d > 0.0 {
                crate::numeric::atan2(rest.y, rest.x)
            } else {
                0.0
            };
            let total = la + lb + 2.0 * l;
            if best.as_ref().is_none_or(|b| total < b.0) {
                best = Some((
                    total,
                    [la, lb, l, l, ta, tb, heading + half, heading - half],
                ));
            }
            if identity {
                break;
            }
        }
    }
    let (length, x) = best?;
    // Becker's plan is exact by construction; the descent may shorten it.
    let start = rolls
        .project(x, tol, 20, iterations)
        .map(|x| Found { n: 4, x, length });
    match polish(rolls, x, tol, iterations) {
        Some(f) if start.is_none_or(|s| f.length < s.length) => Some(f),
        _ => start,
    }
}

/// Plans with straight rolls only.
pub(super) fn plan(request: &PlanRequest) -> Result<Plan, PlanError> {
    if request.shape.is_some() {
        return Err(PlanError::BadOption {
            option: "planner",
            message: "\"straight\" plans the ball only (no shape)".into(),
        });
    }
    if request.options.segments.is_some() {
        return Err(PlanError::BadOption {
            option: "segments",
            message: "only for the alternating planner (\"straight\" uses three or four rolls)"
                .into(),
        });
    }
    let r = request.radius;
    let (rotation, delta) = relative(request);
    if delta.norm() < SAME_CONFIGURATION && rotation.angle() < SAME_CONFIGURATION {
        let mut p = empty_plan(request, Roller::Ball(r));
        p.planner = PlannerKind::Straight;
        return Ok(p);
    }
    let mut iterations = 0;
    let (three, four) = search(request, 1, &mut iterations);
    let mut choices: Vec<Found> = Vec::new();
    match (three, four) {
        (Some(t), Some(f)) if t.length <= f.length => choices.extend([t, f]),
        (t, f) => choices.extend(f.into_iter().chain(t)),
    }
    for found in choices {
        // A descent that ends at a roll's kink (|ℓ| → 0) leaves a roll of
        // nearly no length: the plan without it, if it still passes.
        let mut pruned = found;
        for k in 0..found.n {
            if found.x[k].abs() < TINY_ROLL {
                pruned.x[k] = 0.0;
            }
        }
        for f in [pruned, found] {
            if let Some(p) = finish(request, &f, iterations) {
                return Ok(p);
            }
        }
    }
    Err(exhausted(request))
}

/// The world segments of `found` for `request`, accepted by executing them.
pub(super) fn roll_segments(n: usize, x: &Unknowns, r: f64, timing: Timing) -> Vec<Segment> {
    (0..n)
        .filter(|&k| x[k] != 0.0)
        .map(|k| {
            let (s, c) = sin_cos(x[n + k]);
            // The centre moves along a × e_z = (sin θ, −cos θ).
            let duration = match timing {
                Timing::Equal => 1.0,
                Timing::Length => x[k].abs(),
            };
            Segment {
                duration,
                velocity: Vector2::new(s, -c) * (x[k] * r / duration),
                turn_rate: 0.0,
            }
        })
        .collect()
}

fn finish(request: &PlanRequest, found: &Found, iterations: usize) -> Option<Plan> {
    let r = request.radius;
    let segments = roll_segments(
        found.n,
        &found.x,
        r,
        request.options.timing.unwrap_or(Timing::Equal),
    );
    let pieces = segments
        .iter()
        .map(|s| Piece {
            field: Field::G2,
            phi: s.length() / r,
            step: None,
        })
        .collect();
    let maneuver = Maneuver {
        roller: Roller::Ball(r),
        start: request.start,
        segments,
    };
    let end = maneuver.end_closed()?;
    let (position_error, rotation_error) =
        accept(&end, &request.goal, r, request.options.tolerance)?;
    let n = maneuver.segments.len();
    Some(Plan {
        maneuver,
        goal: request.goal,
        planner: PlannerKind::Straight,
        chart: ChartKind {
            name: ChartName::None,
            pole: Vector3::z(),
        },
        alternating_segments: 0,
        solved: 0..n,
        transfer: false,
        amplitudes: vec![],
        first_field: Field::G2,
        iterations,
        attempts: 1,
        position_error,
        rotation_error,
        pieces,
        limits: request.options.limits,
        optimality: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Configuration;
    use crate::goals::bench_goals;

    /// The search is a function of the request: the same lengths twice.
    #[test]
    fn the_search_is_deterministic() {
        for g in bench_goals(3, 2) {
            let req = PlanRequest::new(Configuration::identity(), g, 1.0);
            assert_eq!(straight_search(&req, 1), straight_search(&req, 1));
        }
    }
}
