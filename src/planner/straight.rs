//! The straight planner (docs/MATH.md §9): plans of straight rolls only.
//! Three rolls reach any goal (Hammersley); where the three-roll family
//! gives nothing shorter than the best four-roll plan found, four rolls.
//!
//! * **Three rolls** (six unknowns, five equations: a one-parameter
//!   family, a set of curves; docs/MATH.md §9(b)). First the cube
//!   `(0, 2π)³` of lengths: a [`CUBE_STEPS`]³ grid (cell centres; those
//!   shorter than `|Δ|` by two steps skipped, they cannot end near it),
//!   the closed-form headings of §9(a) on each of four branches, and
//!   grid points whose position error is below [`NEAR`] steps are
//!   candidates; up to [`CUBE_SEEDS`] of them, shortest first, are
//!   descended along the family (`Rolls::descend_curve`). A descent that
//!   reaches the path of an earlier one stops there and takes its minimum:
//!   downhill along the curve from that point is the way already walked.
//!   Then the plans with a roll of a whole turn or more, which the cube
//!   leaves out, and which are at least `2π + max(angle(G), 2π − |Δ|)`
//!   long ([`outside_bound`]): only where the cube found nothing shorter,
//!   the family's crossings of the faces `ℓ_k = 2πn` (there the other two
//!   rolls are the two-roll family of §9(c), one parameter `ψ`, sampled
//!   at [`FAMILY_SAMPLES`]` · refine` points, and the position leaves one
//!   scalar equation) are descended in the same way.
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
use super::rolls::{
    three_roll_headings, three_roll_phases, two_roll, Descent, Quat, Rolls, Unknowns,
};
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
/// Steps of the four-roll descent (80 gave the same plans on the bench
/// goals once its trial steps were projected to 1e-8 only).
const FAMILY_STEPS: usize = 40;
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
/// closed form of docs/MATH.md §9(a)): candidates (position error below
/// [`NEAR`] steps) shortest first (length plus error), at most
/// [`CUBE_TRIES`], none within [`NEIGHBOURS`] steps of one taken before on
/// the same branch. Empty where `|Δ| ≥ 6π`: no point of the cube reaches.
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
    let distance = rolls.target.norm();
    let shortest = distance - NEAR * h;
    for (i, &(l1, half1)) in grid.iter().enumerate() {
        for (j, &(l2, half2)) in grid.iter().enumerate() {
            for (k, &(l3, half3)) in grid.iter().enumerate() {
                if l1 + l2 + l3 <= shortest {
                    continue;
                }
                let l = [l1, l2, l3];
                for (sheet, goal) in signs.iter().enumerate() {
                    let branches = three_roll_phases([half1, half2, half3], goal);
                    for (root, relative) in branches.into_iter().enumerate() {
                        let Some(relative) = relative else {
                            continue;
                        };
                        // The miss is at least ||end| − |Δ||, which needs no
                        // common heading: most points end there.
                        if (relative.reach(l) - distance).abs() >= NEAR * h {
                            continue;
                        }
                        let end = relative.end(l, goal);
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
/// descents along the family from the candidates of the cube, then, only
/// where a plan with a whole turn could still be shorter
/// ([`outside_bound`]), from every face crossing.
fn three_rolls(rolls: &Rolls, refine: usize, tol: f64, effort: &mut Effort) -> Option<Found> {
    let mut descents: Vec<Descent> = Vec::new();
    let mut best: Option<Found> = None;
    let mut consider = |x: Unknowns, best: &mut Option<Found>, effort: &mut Effort| {
        descend_from(rolls, x, tol, &mut descents, best, effort)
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

/// One descent along the three-roll family from `x`: it joins `descents`
/// (its path stops later ones) and its minimum, if shorter, becomes
/// `best`. Whether it reached the family.
fn descend_from(
    rolls: &Rolls,
    x: Unknowns,
    tol: f64,
    descents: &mut Vec<Descent>,
    best: &mut Option<Found>,
    effort: &mut Effort,
) -> bool {
    effort.descents += 1;
    let Some(d) = rolls.descend_curve(x, descents, CURVE_STEPS, &mut effort.jacobians) else {
        return false;
    };
    let m = d.minimum;
    let known = descents.iter().any(|k| k.minimum == m);
    descents.push(d);
    if known {
        return true;
    }
    if let Some((x, _)) = rolls.project(m, tol.min(1e-13), 20, &mut effort.jacobians) {
        let length = rolls.length(&x);
        if best.is_none_or(|b| length < b.length) {
            *best = Some(Found { n: 3, x, length });
        }
    }
    true
}

/// A lower bound on the length of three rolls with one of them at least a
/// turn long, outside the cube (docs/MATH.md §9(b)). With
/// `|ℓ_k| = 2πm_k + ε_k`, `ε_k ∈ [0, 2π)`, a roll of `2πm` more turns the
/// ball the same up to sign, so the rolls `ε_k` make `±G` and
/// `Σε ≥ angle(G)` (angles add at most); with `Σm = 1` they end at
/// `iΔ − 2π e^{iθ_k}`, so `Σε ≥ 2π − |Δ|`; with `Σm ≥ 2`, `L ≥ 4π` anyway.
/// Hence `L ≥ 2π + max(angle(G), 2π − |Δ|)`.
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
        // nearly no length: the plan without it, solved again on the
        // family of the rolls left (from within TINY_ROLL of it), else
        // as it is with the roll set to zero, if that still passes.
        let mut pruned = found;
        for k in 0..found.n {
            if found.x[k].abs() < TINY_ROLL {
                pruned.x[k] = 0.0;
            }
        }
        let candidates = [
            resolved(request, &pruned, &mut effort),
            Some(pruned),
            Some(found),
        ];
        for f in candidates.into_iter().flatten() {
            if let Some(p) = finish(request, &f, iterations) {
                return Ok(p);
            }
        }
    }
    Err(exhausted(request))
}

/// `found` without its rolls of zero length, projected again onto the
/// family of the rolls left (five equations in `2n'` unknowns, `n' = 3`:
/// a kink of the four-roll family is a three-roll plan); `None` if no roll
/// was left out, fewer than three are left, or it does not converge.
fn resolved(request: &PlanRequest, found: &Found, effort: &mut Effort) -> Option<Found> {
    let kept: Vec<usize> = (0..found.n).filter(|&k| found.x[k] != 0.0).collect();
    let n = kept.len();
    if n == found.n || n < 3 {
        return None;
    }
    let mut x = [0.0; 8];
    for (i, &k) in kept.iter().enumerate() {
        x[i] = found.x[k];
        x[n + i] = found.x[found.n + k];
    }
    let (rotation, delta) = relative(request);
    let rolls = Rolls::new(n, &rotation, delta);
    let tol = (1e-3 * request.options.tolerance).min(1e-13);
    let (x, _) = rolls.project(x, tol, 20, &mut effort.jacobians)?;
    Some(Found {
        n,
        x,
        length: rolls.length(&x),
    })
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
            .map(|d| rolls.length(&d.minimum))
            .fold(f64::INFINITY, f64::min);
        assert!(only_faces > known + 1e-6, "faces alone: {only_faces}");
        let three = straight_search(&req, 1).three.expect("a three-roll plan");
        assert!(three <= known + 1e-9, "three {three}, known {known}");
        let p = plan(&req).expect("plans");
        assert!(p.maneuver.path_length() <= known + 1e-9);
    }

    /// Three rolls `x` (headings after lengths) and the goal they reach
    /// from the identity, as a request's relative problem.
    fn reached(x: &Unknowns) -> Rolls {
        let mut end = Vector2::zeros();
        for k in 0..3 {
            let (s, c) = sin_cos(x[3 + k]);
            end += Vector2::new(c, s) * x[k];
        }
        // Σ ℓ e^{iθ} = iΔ.
        let delta = Vector2::new(end.y, -end.x);
        Rolls::new(3, &super::super::rolls::product(x, 3), delta)
    }

    /// The bound that lets the search skip the faces is a lower bound: no
    /// three rolls with one of a whole turn or more are shorter.
    #[test]
    fn no_plan_with_a_whole_turn_is_shorter_than_the_outside_bound() {
        let mut rng = crate::numeric::SplitMix64(21);
        for i in 0..2000 {
            let mut x = [0.0; 8];
            for k in 0..3 {
                x[k] = TAU * rng.next_f64();
                x[3 + k] = TAU * rng.next_f64();
            }
            // One roll (or, every fourth sample, two) of at least a turn.
            x[i % 3] += TAU * (1.0 + (i % 2) as f64 * rng.next_f64());
            if i % 4 == 0 {
                x[(i + 1) % 3] += TAU;
            }
            let rolls = reached(&x);
            let length = rolls.length(&x);
            assert!(
                length >= outside_bound(&rolls) - 1e-9,
                "sample {i}: length {length}, bound {}",
                outside_bound(&rolls)
            );
        }
    }

    /// The bound is not empty: a goal whose plans all lie in the cube and
    /// beat it needs no face (the search's usual case), and a far goal,
    /// which the cube cannot reach, is planned from the faces.
    #[test]
    fn the_faces_are_searched_only_where_the_cube_can_be_beaten() {
        let near_goal = [1.0, 1.5, 2.0, 0.3, 2.0, -1.0, 0.0, 0.0];
        let rolls = reached(&near_goal);
        let mut effort = Effort::default();
        let found = three_rolls(&rolls, 1, 1e-12, &mut effort).expect("three rolls");
        assert!(found.length <= 4.5 + 1e-9 && found.length < outside_bound(&rolls));
        // Every descent was one of the cube's: none from the faces, which
        // would have had seeds.
        let cube = cube_seeds(&rolls, CUBE_STEPS).len();
        assert!(
            effort.descents <= cube,
            "{} descents, {cube} cube seeds",
            effort.descents
        );
        assert!(!crossings(&rolls, FAMILY_SAMPLES).is_empty());
        // |Δ| ≥ 6π: no cube candidates at all, the faces plan it.
        let turn = nalgebra::UnitQuaternion::from_axis_angle(&nalgebra::Vector3::x_axis(), 1.0);
        let far = Rolls::new(3, &turn, Vector2::new(30.0, 4.0));
        assert!(cube_seeds(&far, CUBE_STEPS).is_empty());
        let mut effort = Effort::default();
        let found = three_rolls(&far, 1, 1e-12, &mut effort).expect("three rolls");
        assert!(found.length >= crate::numeric::hypot(30.0, 4.0) - 1e-9);
    }
}
