//! The straight planner (docs/MATH.md §9): plans of straight rolls only.
//! Three rolls reach any goal (Hammersley); where the three-roll family
//! gives nothing shorter than the best four-roll plan found, four rolls.
//!
//! * **Three rolls** (six unknowns, five equations: a one-parameter
//!   family, a set of curves). Where one roll is a whole number of turns,
//!   `ℓ_k = 2πn`, it does not turn the ball, so the other two make the
//!   rotation: they are the two-roll family of docs/MATH.md §9(c), one
//!   parameter `ψ`, and the position leaves one scalar equation,
//!   `|iΔ − (ℓ_a e^{iθ_a} + ℓ_b e^{iθ_b})| = 2πn`. Sampling `ψ` at
//!   [`FAMILY_SAMPLES`]` · refine` points finds where the family crosses
//!   those faces (sign changes), and from each crossing the length is
//!   minimised along the curve (`Rolls::descend_curve`). Every piece of
//!   the family that crosses a face is reached from its crossings, at
//!   the resolution of a 1-D root scan. Pieces that cross none are
//!   closed curves with every roll shorter than a turn: for them a
//!   [`CUBE_STEPS`]³ grid of the cube `(0, 2π)³` of lengths (closed-form
//!   headings, four branches) gives up to [`CUBE_SEEDS`] candidates near
//!   the family, descended in the same way (docs/MATH.md §9(b)).
//! * **Four rolls**: Becker's two-and-two (two rolls re-orient, two of
//!   length 2πn translate without turning), the re-orientation swept over
//!   its one-parameter family, then shortened along the three-parameter
//!   four-roll family by projected descent (`Rolls::descend`).
//!
//! Deterministic (fixed samples, no randomness) and bounded (a fixed
//! number of samples, at most one descent per crossing and per cube
//! candidate, a fixed step budget per descent).

use super::assemble::{accept, direct_plan, empty_plan, exhausted};
use super::options::{PlanError, PlanRequest, PlannerKind, Timing};
use super::plan::{Piece, Plan};
use super::rolls::{three_roll_ends, three_roll_headings, two_roll, Quat, Rolls, Unknowns};
use crate::flows::Field;
use crate::numeric::{atan2, sin_cos};
use crate::rolling::{Maneuver, Roller, Segment};
use nalgebra::Vector2;
use std::f64::consts::{PI, TAU};

/// Samples of the two-roll family (per sign of the goal quaternion) at
/// `refine = 1`: the three-roll search's resolution in `ψ` is `2π/64`.
pub const FAMILY_SAMPLES: usize = 64;
/// Grid steps per side of the cube `(0, 2π)³` of lengths sampled for the
/// pieces of the three-roll family that touch no face (closed curves of
/// rolls shorter than a turn).
pub const CUBE_STEPS: usize = 12;
/// Grid points of the cube whose position error is below this many grid
/// steps are candidates.
const NEAR: f64 = 2.0;
/// Candidates of the cube descended, shortest first: at most this many
/// descents that reach the family ...
pub const CUBE_SEEDS: usize = 16;
/// ... out of at most this many tried (a grid point near a fold of the
/// closed form can be near no solution).
pub const CUBE_TRIES: usize = 48;
/// Candidates within this many grid steps (each length) of one already
/// taken on the same branch are skipped.
const NEIGHBOURS: f64 = 1.5;
/// Steps of one descent along the three-roll family.
const CURVE_STEPS: usize = 60;
/// Samples of the two-roll re-orientation family (four rolls).
const REORIENT_SAMPLES: usize = 64;
/// Steps of the four-roll descent.
const FAMILY_STEPS: usize = 80;
/// Rolls shorter than this (radii) are left out when the plan still
/// passes without them.
const TINY_ROLL: f64 = 1e-9;
/// Below this size (radii / rad) the goal equals the start.
const SAME_CONFIGURATION: f64 = 1e-14;

/// The best plan of each class a straight search found (lengths in
/// radii), and what it cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StraightSearch {
    /// Shortest three-roll plan found, if any.
    pub three: Option<f64>,
    /// Shortest four-roll plan found.
    pub four: Option<f64>,
    /// Descents along the three-roll family: one from each crossing of a
    /// face `ℓ_k = 2πn` and one from each candidate of the cube.
    pub descents: usize,
    /// Exact Jacobians evaluated (both searches), the unit of effort.
    pub jacobians: usize,
}

/// A solved sequence of rolls, unit ball, from the identity.
#[derive(Debug, Clone, Copy)]
struct Found {
    n: usize,
    x: Unknowns,
    length: f64,
}

/// What a search cost.
#[derive(Debug, Default, Clone, Copy)]
struct Effort {
    descents: usize,
    jacobians: usize,
}

/// The relative problem of a request: rotation `R_g R_sᵀ` and offset in radii.
fn relative(request: &PlanRequest) -> (nalgebra::UnitQuaternion<f64>, Vector2<f64>) {
    let rotation = request.goal.orientation * request.start.orientation.inverse();
    let delta = (request.goal.position - request.start.position) / request.radius;
    (rotation, delta)
}

/// Runs both searches; `refine` multiplies the resolution of the
/// three-roll search (1 for planning; the bench compares 16).
fn search(
    request: &PlanRequest,
    refine: usize,
    effort: &mut Effort,
) -> (Option<Found>, Option<Found>) {
    let (rotation, delta) = relative(request);
    let tol = 1e-3 * request.options.tolerance;
    let three = three_rolls(&Rolls::new(3, &rotation, delta), refine, tol, effort);
    let four = four_rolls(&Rolls::new(4, &rotation, delta), tol, effort);
    (three, four)
}

/// The lengths of the best three- and four-roll plans found for `request`
/// (the ball; `refine` as for planning is 1).
pub fn straight_search(request: &PlanRequest, refine: usize) -> StraightSearch {
    let mut effort = Effort::default();
    let (three, four) = search(request, refine.max(1), &mut effort);
    StraightSearch {
        three: three.map(|f| f.length),
        four: four.map(|f| f.length),
        descents: effort.descents,
        jacobians: effort.jacobians,
    }
}

/// The two rolls of the two-roll family of `goal` at `psi` as
/// `[ℓ_a, ℓ_b, θ_a, θ_b]`, and where they take the centre (complex, as
/// `Rolls::target`).
fn pair(goal: &Quat, psi: f64) -> Option<([f64; 4], Vector2<f64>)> {
    let [(la, ta), (lb, tb)] = two_roll(goal, psi)?;
    let (sa, ca) = sin_cos(ta);
    let (sb, cb) = sin_cos(tb);
    Some((
        [la, lb, ta, tb],
        Vector2::new(ca * la + cb * lb, sa * la + sb * lb),
    ))
}

/// The points where the three-roll family crosses a face `ℓ_k = 2πn`
/// (`n ≥ 1`, the other two rolls the two-roll family of `±G`, so shorter
/// than 2π), with their lengths, shortest first: `samples` values of `ψ`
/// per sign, a crossing of `|iΔ − reach(ψ)| = 2πn` between two
/// neighbours located by linear interpolation, and each one three
/// points of the family (the whole turns first, second or last: a turn
/// commutes with every rotation).
fn crossings(rolls: &Rolls, samples: usize) -> Vec<(f64, Unknowns)> {
    let step = TAU / samples as f64;
    let mut found = Vec::new();
    let mut ring: Vec<Option<f64>> = Vec::with_capacity(samples);
    for sign in [1.0, -1.0] {
        let goal = rolls.goal.map(|g| sign * g);
        ring.clear();
        ring.extend((0..samples).map(|i| {
            pair(&goal, (i as f64 + 0.5) * step).map(|(_, reach)| (rolls.target - reach).norm())
        }));
        for i in 0..samples {
            let (Some(ra), Some(rb)) = (ring[i], ring[(i + 1) % samples]) else {
                continue;
            };
            let mut n = ((ra.min(rb) / TAU).floor() as usize + 1).max(1);
            while TAU * n as f64 <= ra.max(rb) {
                let turns = TAU * n as f64;
                let psi = (i as f64 + 0.5 + (turns - ra) / (rb - ra)) * step;
                n += 1;
                let Some(([la, lb, ta, tb], reach)) = pair(&goal, psi) else {
                    continue;
                };
                let rest = rolls.target - reach;
                let t = atan2(rest.y, rest.x);
                let length = turns + la + lb;
                for x in [
                    [turns, la, lb, t, ta, tb],
                    [la, turns, lb, ta, t, tb],
                    [la, lb, turns, ta, tb, t],
                ] {
                    let mut u = [0.0; 8];
                    u[..6].copy_from_slice(&x);
                    found.push((length, u));
                }
            }
        }
    }
    found.sort_by(|a, b| a.0.total_cmp(&b.0));
    found
}

/// Points of the three-roll family near a grid of the cube `(0, 2π)³`
/// of lengths (`steps` per side, cell centres, the four branches of the
/// closed form of docs/MATH.md §9(a)), for the closed pieces of the family
/// that cross no face `ℓ_k = 2πn`: candidates (position error below
/// [`NEAR`] steps) shortest first (length plus error), at most
/// [`CUBE_TRIES`], none within [`NEIGHBOURS`] steps of one taken before on
/// the same branch. Empty where `|Δ| ≥ 6π`: no such piece reaches.
fn cube_seeds(rolls: &Rolls, steps: usize) -> Vec<Unknowns> {
    let h = TAU / steps as f64;
    if rolls.target.norm() >= 3.0 * TAU {
        return Vec::new();
    }
    let grid: Vec<(f64, (f64, f64))> = (0..steps)
        .map(|j| {
            let l = (j as f64 + 0.5) * h;
            (l, sin_cos(0.5 * l))
        })
        .collect();
    let signs: [Quat; 2] = [rolls.goal, rolls.goal.map(|g| -g)];
    let mut candidates: Vec<(f64, usize, [usize; 3])> = Vec::new();
    // |Σ ℓ_k e^{iθ_k}| ≤ Σ ℓ_k: a point shorter than |Δ| by NEAR steps
    // misses by at least that much, and is no candidate.
    let shortest = rolls.target.norm() - NEAR * h;
    for (i, &(l1, half1)) in grid.iter().enumerate() {
        for (j, &(l2, half2)) in grid.iter().enumerate() {
            for (k, &(l3, half3)) in grid.iter().enumerate() {
                if l1 + l2 + l3 <= shortest {
                    continue;
                }
                let l = [l1, l2, l3];
                for (sheet, goal) in signs.iter().enumerate() {
                    let ends = three_roll_ends([half1, half2, half3], l, goal);
                    for (root, end) in ends.into_iter().enumerate() {
                        let Some(end) = end else {
                            continue;
                        };
                        let miss = (end - rolls.target).norm() / h;
                        if miss < NEAR {
                            let key = l1 + l2 + l3 + miss * h;
                            candidates.push((key, 2 * sheet + root, [i, j, k]));
                        }
                    }
                }
            }
        }
    }
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut taken: Vec<(usize, [f64; 3])> = Vec::new();
    let mut seeds = Vec::new();
    for (_, branch, c) in candidates {
        let l = c.map(|i| grid[i].0);
        if seeds.len() >= CUBE_TRIES {
            break;
        }
        let near = |p: &[f64; 3]| (0..3).all(|k| (p[k] - l[k]).abs() <= NEIGHBOURS * h);
        if taken.iter().any(|(b, p)| *b == branch && near(p)) {
            continue;
        }
        taken.push((branch, l));
        let goal = &signs[branch / 2];
        if let Some(t) = three_roll_headings(l, goal, branch % 2) {
            seeds.push([l[0], l[1], l[2], t[0], t[1], t[2], 0.0, 0.0]);
        }
    }
    seeds
}

/// The shortest three-roll plan the search of docs/MATH.md §9(b) finds:
/// a descent along the family from every face crossing and from the
/// candidates of the cube.
fn three_rolls(rolls: &Rolls, refine: usize, tol: f64, effort: &mut Effort) -> Option<Found> {
    let mut minima: Vec<Unknowns> = Vec::new();
    let mut best: Option<Found> = None;
    let mut consider = |x: Unknowns, best: &mut Option<Found>, effort: &mut Effort| {
        descend_from(rolls, x, tol, &mut minima, best, effort)
    };
    let mut reached = 0;
    let steps = CUBE_STEPS * refine.min(2);
    for x in cube_seeds(rolls, steps) {
        if reached >= CUBE_SEEDS {
            break;
        }
        reached += usize::from(consider(x, &mut best, effort));
    }
    let outside = outside_bound(rolls);
    if best.is_none_or(|b| b.length > outside) {
        for (_, x) in crossings(rolls, FAMILY_SAMPLES * refine) {
            consider(x, &mut best, effort);
        }
    }
    best
}

/// One descent along the three-roll family from `x`: its minimum joins
/// `minima` and, if shorter, becomes `best`. Whether it reached the family.
fn descend_from(
    rolls: &Rolls,
    x: Unknowns,
    tol: f64,
    minima: &mut Vec<Unknowns>,
    best: &mut Option<Found>,
    effort: &mut Effort,
) -> bool {
    effort.descents += 1;
    let Some(m) = rolls.descend_curve(x, minima, CURVE_STEPS, &mut effort.jacobians) else {
        return false;
    };
    if minima.contains(&m) {
        return true;
    }
    minima.push(m);
    if let Some((x, _)) = rolls.project(m, tol.min(1e-13), 20, &mut effort.jacobians) {
        let length = rolls.length(&x);
        if best.is_none_or(|b| length < b.length) {
            *best = Some(Found { n: 3, x, length });
        }
    }
    true
}

/// A lower bound on the length of three rolls with one of them at least a
/// turn (outside the cube): with `ℓ_k = 2πm_k + ε_k`, `ε_k ∈ [0, 2π)`, the
/// rolls `ε_k` make `±G`, so `Σε ≥ angle(G)`, and they end at
/// `iΔ − 2πm e^{iθ_k}`, so `Σε ≥ 2π − |Δ|`: `L ≥ 2π + max(angle, 2π − |Δ|)`.
fn outside_bound(rolls: &Rolls) -> f64 {
    let angle = 2.0 * crate::numeric::acos(rolls.goal[0].abs().min(1.0));
    TAU + angle.max(TAU - rolls.target.norm())
}

/// Becker's two-and-two, swept over the re-orientation family, then
/// shortened as a general four-roll plan.
fn four_rolls(rolls: &Rolls, tol: f64, effort: &mut Effort) -> Option<Found> {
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
            let heading = if d > 0.0 { atan2(rest.y, rest.x) } else { 0.0 };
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
    let jacobians = &mut effort.jacobians;
    let start = rolls
        .project(x, tol, 20, jacobians)
        .map(|(x, _)| Found { n: 4, x, length });
    let shortened = rolls
        .descend(x, FAMILY_STEPS, jacobians)
        .and_then(|x| rolls.project(x, tol.min(1e-13), 20, jacobians))
        .map(|(x, _)| Found {
            n: 4,
            x,
            length: rolls.length(&x),
        });
    match shortened {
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
    let mut effort = Effort::default();
    let (three, four) = search(request, 1, &mut effort);
    let iterations = effort.jacobians;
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
    let errors = accept(&end, &request.goal, r, request.options.tolerance)?;
    Some(Plan {
        iterations,
        ..direct_plan(
            request,
            maneuver,
            PlannerKind::Straight,
            Field::G2,
            pieces,
            errors,
        )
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

    /// A goal whose shortest three-roll plan known (length 9.3044) has
    /// every roll shorter than a turn, on a closed piece of the family
    /// that crosses no face `ℓ_k = 2πn`: the face crossings alone miss it
    /// (they found none at all), the cube's grid must not.
    #[test]
    fn closed_pieces_of_the_family_inside_the_cube_are_found() {
        let x = [
            3.706379285552301,
            1.4622666845062875,
            4.135799501115756,
            -3.2271123473488026,
            -1.0765283475330194,
            0.6938392319483736,
            0.0,
            0.0,
        ];
        let known = x[..3].iter().sum::<f64>();
        assert!(x[..3].iter().all(|&l| l > 0.0 && l < TAU));
        let mut end = Vector2::zeros();
        for k in 0..3 {
            let (s, c) = sin_cos(x[3 + k]);
            end += Vector2::new(c, s) * x[k];
        }
        // Σ ℓ e^{iθ} = iΔ.
        let goal = Configuration {
            position: Vector2::new(end.y, -end.x),
            orientation: super::super::rolls::product(&x, 3),
        };
        let req = PlanRequest::new(Configuration::identity(), goal, 1.0);
        let rolls = Rolls::new(3, &goal.orientation, goal.position);
        let mut effort = Effort::default();
        let only_faces = crossings(&rolls, FAMILY_SAMPLES)
            .into_iter()
            .filter_map(|(_, x)| rolls.descend_curve(x, &[], CURVE_STEPS, &mut effort.jacobians))
            .map(|m| rolls.length(&m))
            .fold(f64::INFINITY, f64::min);
        assert!(only_faces > known + 1e-6, "faces alone: {only_faces}");
        let three = straight_search(&req, 1).three.expect("a three-roll plan");
        assert!(three <= known + 1e-9, "three {three}, known {known}");
        let p = plan(&req).expect("plans");
        assert!(p.maneuver.path_length() <= known + 1e-9);
    }
}
