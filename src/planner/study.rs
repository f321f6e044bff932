//! The paper's open problem measured (§4: is 2k+1 = 5 the number of
//! segments that always suffices?): the alternating scheme with N = 5, 6,
//! 7 and 9 segments on a seeded grid of goals, each solved from a fixed
//! set of deterministic starts by Levenberg–Marquardt with the exact
//! Jacobian, in the chart the planner uses for the pair (the pair rule of
//! docs/MATH.md §3), and accepted by world-frame execution. For goals no
//! start solves with five segments, the solution branch of a solved
//! neighbour is followed by continuation towards them, and where it ends
//! is reported with the smallest singular value of the 5×5 Jacobian.
//!
//! Results depend on the grid only, not on the number of threads: each
//! goal is a function of its index.

use super::assemble::{self, Assembly};
use super::lm::Problem;
use super::local::{problem, Local};
use super::options::PlanRequest;
use super::plan::{ChartKind, ChartName};
use crate::chart::{contact_of, pair_chart, Chart};
use crate::config::Configuration;
use crate::flows::{Dynamics, Field};
use crate::numeric::{sin_cos, SplitMix64};
use crate::rolling::Roller;
use nalgebra::{DMatrix, UnitQuaternion, Vector2, Vector3};
use serde::Serialize;
use std::f64::consts::{FRAC_1_SQRT_2, PI, TAU};

/// End error (radii, rad) below which a goal counts as solved.
pub const STUDY_TOLERANCE: f64 = 1e-10;
/// A branch that stops with σ_min below this fraction of its start value
/// ends at a turning point (σ_min vanishes there like the square root of
/// the distance to it, so a stop 1e-4 short of it leaves about 1e-2).
pub const TURNING: f64 = 0.1;
/// Levenberg–Marquardt iterations per start.
const ITERATIONS: usize = 80;

/// The axis of a goal's rotation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// About `e_z`: a spin about the vertical.
    Vertical,
    /// About a horizontal axis (seeded direction).
    Horizontal,
    /// About an axis 45° from the vertical (seeded azimuth).
    Mixed,
}

/// The grid of a study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyGrid {
    /// Goal displacements, radii.
    pub distances: Vec<f64>,
    /// Goal rotation angles, rad.
    pub angles: Vec<f64>,
    /// Rotation axes.
    pub axes: Vec<Axis>,
    /// Goals per cell.
    pub goals_per_cell: usize,
    /// Starts per goal.
    pub starts: usize,
    /// Segment counts.
    pub counts: Vec<usize>,
    /// Seed of the goals and starts.
    pub seed: u64,
}

impl StudyGrid {
    /// The full grid: d ∈ {0, ½, 1, 2, 4, 8, 16}, θ ∈ {0, π/8, …, π}, three
    /// axes, 10 goals per cell, 200 starts, N ∈ {5, 6, 7, 9}.
    pub fn full() -> Self {
        Self {
            distances: vec![0.0, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0],
            angles: (0..=8).map(|i| PI * i as f64 / 8.0).collect(),
            axes: vec![Axis::Vertical, Axis::Horizontal, Axis::Mixed],
            goals_per_cell: 10,
            starts: 200,
            counts: vec![5, 6, 7, 9],
            seed: 1,
        }
    }
}

/// What the starts of one goal did with N segments.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tally {
    /// Segments.
    pub n: usize,
    /// Starts whose solve was accepted (either first field for even N).
    pub converged: usize,
}

/// One goal's results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GoalResult {
    /// Index in the grid order (distance, angle, axis, goal).
    pub index: usize,
    /// Displacement, radii; rotation angle, rad; axis.
    pub distance: f64,
    /// Rotation angle, rad.
    pub angle: f64,
    /// Rotation axis category.
    pub axis: Axis,
    /// The goal.
    #[serde(skip)]
    pub goal: Configuration,
    /// Per segment count.
    pub tallies: Vec<Tally>,
    /// A five-segment solution, if any start found one.
    #[serde(skip)]
    pub solution5: Option<Vec<f64>>,
}

/// Where the continuation from a solved neighbour towards an unsolved goal ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Continuation {
    /// The unsolved goal's index.
    pub goal: usize,
    /// The solved neighbour's index.
    pub neighbour: usize,
    /// Whether the branch reached the goal (`s = 1`).
    pub reached: bool,
    /// Homotopy parameter where it ended (0: the neighbour, 1: the goal).
    pub s_end: f64,
    /// Smallest singular value of the 5×5 Jacobian at the start of the branch.
    pub sigma_start: f64,
    /// The same at the last point reached.
    pub sigma_end: f64,
    /// `turning point` (the branch stopped where σ_min has fallen below
    /// a tenth of its start: it goes to 0 at a fold), `stalled` (it
    /// stopped with σ_min not small) or `reached`.
    pub ending: String,
}

/// The study's results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SegmentStudy {
    /// The grid.
    pub grid: StudyGrid,
    /// Per goal.
    pub goals: Vec<GoalResult>,
    /// Continuations for goals never solved with five segments.
    pub continuations: Vec<Continuation>,
}

/// Goal `index` of the grid.
fn goal_at(grid: &StudyGrid, index: usize) -> (f64, f64, Axis, Configuration) {
    let k = grid.goals_per_cell;
    let (na, nx) = (grid.angles.len(), grid.axes.len());
    let cell = index / k;
    let (di, rest) = (cell / (na * nx), cell % (na * nx));
    let (ai, xi) = (rest / nx, rest % nx);
    let (d, theta, axis) = (grid.distances[di], grid.angles[ai], grid.axes[xi]);
    let mut rng = SplitMix64(grid.seed ^ (index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let (sd, cd) = sin_cos(TAU * rng.next_f64());
    let (sa, ca) = sin_cos(TAU * rng.next_f64());
    let direction = match axis {
        Axis::Vertical => Vector3::z(),
        Axis::Horizontal => Vector3::new(ca, sa, 0.0),
        Axis::Mixed => Vector3::new(ca * FRAC_1_SQRT_2, sa * FRAC_1_SQRT_2, FRAC_1_SQRT_2),
    };
    let goal = Configuration {
        position: Vector2::new(cd, sd) * d,
        orientation: UnitQuaternion::from_scaled_axis(direction * theta),
    };
    (d, theta, axis, goal)
}

/// Start `i` of a goal: uniform in `[−s, s]^N`, `s = π + d/2` (far goals
/// need long segments), from SplitMix64 seeded by goal, N and `i`.
fn start(grid: &StudyGrid, index: usize, n: usize, i: usize, d: f64) -> Vec<f64> {
    let mut rng =
        SplitMix64(grid.seed ^ 0x5EED ^ ((index as u64) << 20) ^ ((n as u64) << 52) ^ (i as u64));
    let s = PI + 0.5 * d;
    (0..n).map(|_| s * (2.0 * rng.next_f64() - 1.0)).collect()
}

/// The pair-chart problem of a goal from the identity, first field `first`.
fn setup(goal: &Configuration) -> Option<(Problem, Chart)> {
    let local = Local {
        start: nalgebra::Matrix3::identity(),
        goal: *goal.orientation.to_rotation_matrix().matrix(),
        offset: goal.position,
    };
    let chart = pair_chart(&contact_of(&local.start), &contact_of(&local.goal));
    Some((problem(&local, &chart, STUDY_TOLERANCE)?.problem, chart))
}

/// Whether `phi` executed in the world frame reaches `goal` within
/// [`STUDY_TOLERANCE`].
fn accepted(p: &Problem, chart: &Chart, phi: &[f64], goal: &Configuration) -> bool {
    let mut request = PlanRequest::new(Configuration::identity(), *goal, 1.0);
    request.options.tolerance = STUDY_TOLERANCE;
    let piece: Vec<(Field, f64)> = phi
        .iter()
        .enumerate()
        .map(|(i, &x)| (Field::alternating(p.first, i), x))
        .collect();
    assemble::finish(
        &request,
        Assembly {
            roller: Roller::Ball(1.0),
            dynamics: &Dynamics::UnitSphere,
            transfer: None,
            pieces: &[(p.q0, piece)],
            solved_piece: 0,
            frame: None,
            chart: ChartKind {
                name: ChartName::Axis,
                pole: chart.pole(),
            },
            iterations: 0,
            attempts: 0,
        },
    )
    .is_some()
}

fn solve_goal(grid: &StudyGrid, index: usize) -> GoalResult {
    let (distance, angle, axis, goal) = goal_at(grid, index);
    let mut tallies = vec![];
    let mut solution5 = None;
    let base = setup(&goal);
    for &n in &grid.counts {
        let mut converged = 0;
        if let Some((p, chart)) = &base {
            let firsts: &[Field] = if n % 2 == 0 {
                &[Field::G1, Field::G2]
            } else {
                &[Field::G1]
            };
            for i in 0..grid.starts {
                let seed = start(grid, index, n, i, distance);
                let ok = firsts.iter().any(|&first| {
                    let p = Problem { first, ..p.clone() };
                    match p.solve(&seed, ITERATIONS) {
                        Ok(s) if accepted(&p, chart, &s.phi, &goal) => {
                            if n == 5 && solution5.is_none() {
                                solution5 = Some(s.phi);
                            }
                            true
                        }
                        _ => false,
                    }
                });
                converged += ok as usize;
            }
        }
        tallies.push(Tally { n, converged });
    }
    GoalResult {
        index,
        distance,
        angle,
        axis,
        goal,
        tallies,
        solution5,
    }
}

/// Smallest singular value of the 5×N Jacobian at `phi`.
fn sigma_min(p: &Problem, phi: &[f64]) -> f64 {
    let jac = p.jacobian(phi);
    let m = DMatrix::from_fn(5, phi.len(), |r, c| jac[r][c]);
    m.singular_values().min()
}

/// Follows the five-segment solution of `from` towards `to` along the
/// straight homotopy of goals (position linear, rotation by slerp), in the
/// chart of `to`, warm-starting each step.
fn continue_to(from: &GoalResult, to: &GoalResult) -> Option<Continuation> {
    let phi0 = from.solution5.clone()?;
    let (p_to, chart) = setup(&to.goal)?;
    let target_at = |s: f64| {
        let goal = Configuration {
            position: from.goal.position * (1.0 - s) + to.goal.position * s,
            orientation: from.goal.orientation.slerp(&to.goal.orientation, s),
        };
        let g = chart.coords(goal.orientation.to_rotation_matrix().matrix());
        Problem {
            target: [g.u, g.v, g.psi, goal.position.x, goal.position.y],
            ..p_to.clone()
        }
    };
    // The neighbour's solution re-solved in this chart.
    let p0 = target_at(0.0);
    let mut phi = p0.solve(&phi0, ITERATIONS).ok()?.phi;
    let sigma_start = sigma_min(&p0, &phi);
    let (mut s, mut step) = (0.0f64, 0.05f64);
    while s < 1.0 && step >= 1e-4 {
        let next = (s + step).min(1.0);
        match target_at(next).solve(&phi, 30) {
            Ok(sol) => {
                (phi, s) = (sol.phi, next);
                step = (step * 1.5).min(0.1);
            }
            Err(_) => step *= 0.5,
        }
    }
    let sigma_end = sigma_min(&target_at(s), &phi);
    let reached = s >= 1.0;
    let ending = if reached {
        "reached"
    } else if sigma_end < TURNING * sigma_start {
        "turning point"
    } else {
        "stalled"
    };
    Some(Continuation {
        goal: to.index,
        neighbour: from.index,
        reached,
        s_end: s,
        sigma_start,
        sigma_end,
        ending: ending.into(),
    })
}

/// Runs the study on `threads` threads (at least 1); the results do not
/// depend on `threads`.
pub fn study_segments(grid: &StudyGrid, threads: usize) -> SegmentStudy {
    let total = grid.distances.len() * grid.angles.len() * grid.axes.len() * grid.goals_per_cell;
    let goals = parallel(total, threads, |i| solve_goal(grid, i));
    let solved5 = |g: &GoalResult| g.tallies.iter().any(|t| t.n == 5 && t.converged > 0);
    let unsolved: Vec<&GoalResult> = goals
        .iter()
        .filter(|g| grid.counts.contains(&5) && !solved5(g))
        .collect();
    // The nearest goal solved with five segments, in the same chart and
    // axis category: grid distance |Δd|/16 + |Δθ|/π, ties by index.
    let chart_of = |g: &GoalResult| setup(&g.goal).map(|(_, c)| c.pole());
    let continuations = parallel(unsolved.len(), threads, |k| {
        let to = unsolved[k];
        let pole = chart_of(to)?;
        let from = goals
            .iter()
            .filter(|g| g.axis == to.axis && solved5(g) && chart_of(g) == Some(pole))
            .min_by(|a, b| {
                let key = |g: &GoalResult| {
                    (g.distance - to.distance).abs() / 16.0 + (g.angle - to.angle).abs() / PI
                };
                key(a).total_cmp(&key(b)).then(a.index.cmp(&b.index))
            })?;
        continue_to(from, to)
    })
    .into_iter()
    .flatten()
    .collect();
    SegmentStudy {
        grid: grid.clone(),
        goals,
        continuations,
    }
}

/// `f(0) … f(n−1)` computed on `threads` threads, in index order.
fn parallel<T: Send>(n: usize, threads: usize, f: impl Fn(usize) -> T + Sync) -> Vec<T> {
    let threads = threads.clamp(1, n.max(1));
    let mut out: Vec<Option<T>> = (0..n).map(|_| None).collect();
    std::thread::scope(|scope| {
        let chunks: Vec<_> = out.chunks_mut(n.div_ceil(threads).max(1)).collect();
        let mut offset = 0;
        for chunk in chunks {
            let (f, start) = (&f, offset);
            offset += chunk.len();
            scope.spawn(move || {
                for (j, slot) in chunk.iter_mut().enumerate() {
                    *slot = Some(f(start + j));
                }
            });
        }
    });
    out.into_iter()
        .map(|x| x.expect("every index computed"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tiny() -> StudyGrid {
        StudyGrid {
            distances: vec![0.0, 2.0],
            angles: vec![0.0, PI],
            axes: vec![Axis::Vertical, Axis::Horizontal],
            goals_per_cell: 2,
            starts: 6,
            counts: vec![5, 6, 7],
            seed: 3,
        }
    }

    #[test]
    fn the_table_is_deterministic_and_independent_of_threads() {
        let a = study_segments(&tiny(), 1);
        let b = study_segments(&tiny(), 2);
        let c = study_segments(&tiny(), 2);
        assert_eq!(a, b);
        assert_eq!(b, c);
        assert_eq!(a.goals.len(), 16);
        // Something converges: the grid is not trivially empty.
        assert!(a
            .goals
            .iter()
            .any(|g| g.tallies.iter().any(|t| t.converged > 0)));
    }
}
