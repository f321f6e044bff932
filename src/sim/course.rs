//! A plan under way at the control rate (docs/MATH.md §12(b), (c)).
//!
//! The plan's time law is ticked (every run a whole number of periods, so
//! stops fall on ticks); each period's command is the plate velocity that
//! moves the centre along its chord over that period in the controller's
//! model. A new course starts as a **schedule**: the chords refined so
//! that the model ends exactly at the goal (`refine`). When the
//! controller's estimate leaves the schedule, the course becomes its
//! **remaining segments**, re-solved from the estimate: a warm start of the
//! plan, Newton on the remaining segments' displacements and turns, with
//! the time law kept (each tick keeps its fraction of its segment).

use super::plant::Plant;
use super::refine::{refine, residual};
use crate::config::Configuration;
use crate::rolling::{Limits, Maneuver, Place, Segment, TimeLaw};
use crate::so3::left_jacobian_inverse;
use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector2};

/// The time of control tick `k`, seconds: `k / rate`, the same expression
/// everywhere (the commands' printed times are these).
pub fn tick_time(k: usize, rate: f64) -> f64 {
    k as f64 / rate
}

/// Largest change of one unknown (radii or rad) in one Newton step.
const MAX_STEP: f64 = 0.25;
/// Step of the central differences of the warm start (radii and rad).
const DIFFERENCE: f64 = 1e-6;
/// Re-plans that share one Jacobian: the remaining segments change little
/// from one period to the next, and the residual, not the Jacobian, sets
/// where the steps converge (a chord method).
const JACOBIAN_REUSE: usize = 8;

/// The warm start's Jacobian and what it was taken for.
#[derive(Debug, Clone)]
struct Jacobian {
    matrix: DMatrix<f64>,
    j0: usize,
    len: usize,
    rows: usize,
    age: usize,
}

/// The plan's segments from the last re-plan on.
#[derive(Debug, Clone)]
struct Remaining {
    /// The plan's index of `segs[0]`.
    j0: usize,
    /// Fraction of plan segment `j0` at which `segs[0]` starts.
    f0: f64,
    /// What is left: `segs[0]` is the rest of plan segment `j0`.
    segs: Vec<Segment>,
    /// Where each of `segs` starts; `knots[0]` is the re-plan's estimate.
    knots: Vec<Configuration>,
    /// Each of `segs`' effect in the model of the last [`Remaining::tie`].
    effects: Vec<(Vector2<f64>, UnitQuaternion<f64>)>,
    jacobian: Option<Jacobian>,
}

impl Remaining {
    fn new(start: Configuration, segs: Vec<Segment>, model: &Plant) -> Self {
        let mut r = Self {
            j0: 0,
            f0: 0.0,
            segs,
            knots: vec![start],
            effects: vec![],
            jacobian: None,
        };
        r.tie(model);
        r
    }

    /// Recomputes the segments' effects in `model` and the knots from
    /// `knots[0]` by them (right invariance: one roll per segment).
    fn tie(&mut self, model: &Plant) {
        self.effects = self.segs.iter().map(|s| Self::effect(s, model)).collect();
        self.knots.truncate(1);
        for m in 0..self.segs.len().saturating_sub(1) {
            let (dc, q) = self.effects[m];
            let c = self.knots[m];
            self.knots.push(Configuration {
                position: c.position + dc,
                orientation: q * c.orientation,
            });
        }
    }

    /// Which of `segs` a place of the plan is in, and how far along it.
    fn local(&self, p: &Place) -> (usize, f64) {
        if p.segment <= self.j0 {
            let g = if self.f0 < 1.0 && p.segment == self.j0 {
                ((p.fraction - self.f0) / (1.0 - self.f0)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            return (0, g);
        }
        ((p.segment - self.j0).min(self.segs.len() - 1), p.fraction)
    }

    fn state_at(&self, p: &Place, model: &Plant) -> Configuration {
        if self.segs.is_empty() {
            return self.knots[0];
        }
        let (m, g) = self.local(p);
        // Knots past the tied ones are rolled to on demand (a control
        // period rarely reaches past the next knot before the next re-plan).
        let last = m.min(self.knots.len() - 1);
        let knot = self.segs[last..m]
            .iter()
            .fold(self.knots[last], |c, s| model.roll(s, &c, s.duration));
        let s = &self.segs[m];
        model.roll(s, &knot, g * s.duration)
    }

    /// Ties only the first segment's end after a step: the next re-plan's
    /// `rebase` ties them all again in its model, and until then the
    /// commands need at most the next knot. The effects are stale until a
    /// full [`Remaining::tie`].
    fn tie_first(&mut self, model: &Plant) {
        self.effects.clear();
        self.knots.truncate(1);
        if self.segs.len() > 1 {
            let s = &self.segs[0];
            let next = model.roll(s, &self.knots[0], s.duration);
            self.knots.push(next);
        }
    }

    /// Starts what is left at `p`, from `base`.
    fn rebase(&mut self, p: &Place, base: Configuration, model: &Plant) {
        let (m, g) = self.local(p);
        self.segs.drain(..m);
        let s = self.segs[0];
        self.segs[0] = s.rest(g * s.duration);
        self.j0 = self.j0.max(p.segment);
        self.f0 = p.fraction;
        self.knots = vec![base];
        self.tie(model);
    }

    /// `(Δc, Q)` of each segment: rolling is right-invariant, so a segment
    /// moves any configuration `(p, R)` to `(p + Δc, Q R)`.
    fn effect(s: &Segment, model: &Plant) -> (Vector2<f64>, UnitQuaternion<f64>) {
        let c = model.roll(s, &Configuration::identity(), s.duration);
        (c.position, c.orientation)
    }

    fn end(&self, effects: &[(Vector2<f64>, UnitQuaternion<f64>)]) -> Configuration {
        effects
            .iter()
            .fold(self.knots[0], |c, (dc, q)| Configuration {
                position: c.position + dc,
                orientation: q * c.orientation,
            })
    }

    /// One Newton step on the segments' unknowns `(d/r, κ)` (displacement
    /// `d = v₀T` in radii and total turn `κ = kT`, durations kept) towards
    /// `goal`: the least change that zeroes the linearised residual, the
    /// position only if `position_only`. Returns the residual (radii and
    /// rad) before the step.
    fn newton(&mut self, goal: &Configuration, model: &Plant, position_only: bool) -> f64 {
        let r = model.radius;
        let rows = if position_only { 2 } else { 5 };
        // The effects of the last tie: `rebase` ends with one, in this model.
        if self.effects.len() != self.segs.len() {
            self.tie(model);
        }
        let effects = &self.effects;
        let f = residual(goal, &self.end(effects), r);
        let movable: Vec<bool> = self.segs.iter().map(|s| s.duration > 0.0).collect();
        let fresh = match &mut self.jacobian {
            Some(j)
                if j.j0 == self.j0
                    && j.len == self.segs.len()
                    && j.rows == rows
                    && j.age < JACOBIAN_REUSE =>
            {
                j.age += 1;
                false
            }
            _ => true,
        };
        if fresh {
            let matrix = self.jacobian_at(effects, &f, model, rows, &movable);
            self.jacobian = Some(Jacobian {
                matrix,
                j0: self.j0,
                len: self.segs.len(),
                rows,
                age: 1,
            });
        }
        let Some(jac) = self.jacobian.as_ref().map(|j| &j.matrix) else {
            return f.amax();
        };
        let fr = DVector::from_iterator(rows, f.iter().take(rows).copied());
        let normal = jac * jac.transpose();
        let damping = 1e-12 * (1.0 + normal.trace());
        let Some(chol) = (normal + DMatrix::identity(rows, rows) * damping).cholesky() else {
            return f.amax();
        };
        let mut step = -(jac.transpose() * chol.solve(&fr));
        let biggest = step.amax();
        if biggest > MAX_STEP {
            step *= MAX_STEP / biggest;
        }
        for (m, s) in self.segs.iter_mut().enumerate() {
            if movable[m] {
                *s = shifted(s, [step[3 * m], step[3 * m + 1], step[3 * m + 2]], r);
            }
        }
        self.tie_first(model);
        f.iter().take(rows).fold(0.0f64, |a, x| a.max(x.abs()))
    }

    /// The Jacobian of the residual in the unknowns, by central differences
    /// of each segment's effect carried to the end.
    fn jacobian_at(
        &self,
        effects: &[(Vector2<f64>, UnitQuaternion<f64>)],
        f: &nalgebra::SVector<f64, 5>,
        model: &Plant,
        rows: usize,
        movable: &[bool],
    ) -> DMatrix<f64> {
        let r = model.radius;
        let position_only = rows == 2;
        let jr_inv = left_jacobian_inverse(&-f.fixed_rows::<3>(2).into_owned());
        // after[m] = Q_last ⋯ Q_{m+1}: carries a change of Q_m to the end.
        let mut after = vec![UnitQuaternion::identity(); effects.len()];
        for m in (0..effects.len().saturating_sub(1)).rev() {
            after[m] = after[m + 1] * effects[m + 1].1;
        }
        let unknowns = 3 * self.segs.len();
        let mut jac = DMatrix::<f64>::zeros(rows, unknowns);
        for (m, s) in self.segs.iter().enumerate() {
            if !movable[m] {
                continue;
            }
            for k in 0..3 {
                let (plus, minus) = (nudge(s, k, DIFFERENCE, r), nudge(s, k, -DIFFERENCE, r));
                let (a, b) = (Self::effect(&plus, model), Self::effect(&minus, model));
                let dpos = (a.0 - b.0) / (2.0 * DIFFERENCE * r);
                jac[(0, 3 * m + k)] = -dpos.x;
                jac[(1, 3 * m + k)] = -dpos.y;
                if !position_only {
                    let eta = (a.1 * b.1.inverse()).scaled_axis() / (2.0 * DIFFERENCE);
                    let drot = -(jr_inv * (after[m] * eta));
                    for i in 0..3 {
                        jac[(2 + i, 3 * m + k)] = drot[i];
                    }
                }
            }
        }
        jac
    }
}

/// `s` with unknown `k` of `(d_x/r, d_y/r, κ)` changed by `h`.
fn nudge(s: &Segment, k: usize, h: f64, r: f64) -> Segment {
    let mut d = [0.0; 3];
    d[k] = h;
    shifted(s, d, r)
}

/// `s` with its displacement changed by `(dx, dy)·r` and its turn by `dκ`.
fn shifted(s: &Segment, [dx, dy, dk]: [f64; 3], r: f64) -> Segment {
    let t = s.duration;
    Segment {
        duration: t,
        velocity: s.velocity + Vector2::new(dx, dy) * (r / t),
        turn_rate: s.turn_rate + dk / t,
    }
}

#[derive(Debug, Clone)]
enum Mode {
    /// Commands refined onto the goal, with the nominal states they give.
    Schedule {
        commands: Vec<Vector2<f64>>,
        states: Vec<Configuration>,
    },
    /// The remaining segments, re-solved from the estimate.
    Segments(Remaining),
}

/// A plan being executed from control tick `k0` on.
#[derive(Debug, Clone)]
pub struct Course {
    model: Plant,
    rate: f64,
    law: TimeLaw,
    k0: usize,
    goal: Configuration,
    start: Configuration,
    segments: Vec<Segment>,
    mode: Mode,
}

impl Course {
    /// The course of maneuver `m` (its centre path) towards `goal` for a
    /// ball that rolls as `model` believes, at `rate` Hz under `limits`,
    /// starting at tick `k0`; `Err` with the ticks it would need if it
    /// would end after tick `max_tick`. The limits bound the commanded
    /// plate: with slip the plate moves `1/(1 − s)` times as far.
    pub fn new(
        m: &Maneuver,
        goal: Configuration,
        limits: &Limits,
        rate: f64,
        k0: usize,
        max_tick: usize,
        model: Plant,
    ) -> Result<Self, usize> {
        let moved = 1.0 - model.slip;
        let limits = Limits {
            speed: limits.speed * moved,
            acceleration: limits.acceleration * moved,
        };
        let law = TimeLaw::ticked(m, &limits, rate);
        let n = law.ticks();
        if k0.saturating_add(n) > max_tick {
            return Err(n);
        }
        let rem = Remaining::new(m.start, m.segments.clone(), &model);
        let mut course = Self {
            model,
            rate,
            law,
            k0,
            goal,
            start: m.start,
            segments: m.segments.clone(),
            mode: Mode::Schedule {
                commands: vec![],
                states: vec![],
            },
        };
        let dts: Vec<f64> = (0..n).map(|i| course.dt(i)).collect();
        let at = |i: usize| {
            course
                .place(i)
                .map_or(m.start, |p| rem.state_at(&p, &model))
        };
        let positions: Vec<Vector2<f64>> = (0..=n).map(|i| at(i).position).collect();
        let mut commands: Vec<Vector2<f64>> = (0..n)
            .map(|i| (positions[i + 1] - positions[i]) * (2.0 / (moved * dts[i])))
            .collect();
        let states = refine(&model, &m.start, &goal, &mut commands, &dts);
        course.mode = Mode::Schedule { commands, states };
        Ok(course)
    }

    /// Control periods the course takes.
    pub fn ticks(&self) -> usize {
        self.law.ticks()
    }

    /// The control tick at which it started.
    pub fn first_tick(&self) -> usize {
        self.k0
    }

    /// Whether it has been re-solved since it started.
    #[cfg(test)]
    pub fn warm(&self) -> bool {
        matches!(self.mode, Mode::Segments(_))
    }

    /// The length of local period `i`.
    fn dt(&self, i: usize) -> f64 {
        tick_time(self.k0 + i + 1, self.rate) - tick_time(self.k0 + i, self.rate)
    }

    fn place(&self, i: usize) -> Option<Place> {
        self.law.at_tick(i, self.rate)
    }

    /// Where the course puts the ball at local tick `i`, by the nominal model.
    pub fn predicted(&self, i: usize) -> Configuration {
        match &self.mode {
            Mode::Schedule { states, .. } => states[i.min(states.len() - 1)],
            Mode::Segments(rem) => self
                .place(i)
                .map_or(rem.knots[0], |p| rem.state_at(&p, &self.model)),
        }
    }

    /// The upper-plate velocity to hold over local period `i`.
    pub fn command(&self, i: usize) -> Vector2<f64> {
        if i >= self.ticks() {
            return Vector2::zeros();
        }
        match &self.mode {
            Mode::Schedule { commands, .. } => commands[i],
            Mode::Segments(_) => {
                let (a, b) = (self.predicted(i), self.predicted(i + 1));
                (b.position - a.position) * (2.0 / ((1.0 - self.model.slip) * self.dt(i)))
            }
        }
    }

    /// Re-plans from `estimate` at local tick `i` for a ball that rolls as
    /// `model` believes, warm-started from what is left of the course;
    /// returns the residual (radii and rad) of the re-solved remaining
    /// segments. In the last two segments only the position is re-aimed:
    /// there the orientation cannot be steered without large changes
    /// (docs/MATH.md §12(c)); the corrective plans see to it.
    pub fn replan(&mut self, i: usize, estimate: &Configuration, model: Plant) -> f64 {
        self.model = model;
        let Some(p) = self.place(i).filter(|_| i < self.ticks()) else {
            return 0.0;
        };
        if let Mode::Schedule { .. } = self.mode {
            let rem = Remaining::new(self.start, self.segments.clone(), &self.model);
            self.mode = Mode::Segments(rem);
        }
        let Mode::Segments(rem) = &mut self.mode else {
            return 0.0;
        };
        rem.rebase(&p, *estimate, &self.model);
        let position_only = rem.segs.len() <= 2;
        rem.newton(&self.goal, &self.model, position_only)
    }

    /// The model this course's commands are for.
    #[cfg(test)]
    pub fn model(&self) -> Plant {
        self.model
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::{plan, PlanRequest};
    use nalgebra::Vector3;

    fn course() -> (Course, Configuration) {
        let goal = Configuration {
            position: Vector2::new(1.5, -0.5),
            orientation: UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.9, 0.4)),
        };
        let p = plan(&PlanRequest::new(Configuration::identity(), goal, 1.0)).unwrap();
        let model = Plant::nominal(1.0);
        let c = Course::new(
            &p.maneuver,
            goal,
            &Limits::default(),
            50.0,
            3,
            usize::MAX,
            model,
        )
        .unwrap();
        (c, goal)
    }

    #[test]
    fn the_schedule_reaches_the_goal_in_the_nominal_model() {
        let (c, goal) = course();
        let model = c.model();
        let mut x = Configuration::identity();
        for i in 0..c.ticks() {
            x = model.motion(c.command(i)).advance(&x, c.dt(i));
        }
        assert!(x.position_distance(&goal) < 1e-12);
        assert!(x.rotation_distance(&goal) < 1e-12);
        // Stops fall on ticks: the plate is at rest at every run's end.
        assert_eq!(c.command(c.ticks()), Vector2::zeros());
    }

    #[test]
    fn a_replan_from_a_nudged_state_aims_back_at_the_goal() {
        let (mut c, goal) = course();
        let i = c.ticks() / 4;
        let mut off = c.predicted(i);
        off.position += Vector2::new(0.01, -0.02);
        off.orientation =
            UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.02, 0.01)) * off.orientation;
        let model = c.model();
        let mut residual = c.replan(i, &off, model);
        for _ in 0..12 {
            residual = c.replan(i, &off, model);
        }
        assert!(c.warm());
        assert!(residual < 1e-10, "{residual}");
        // The course now starts from the nudged state and, held piece by
        // piece as chords, ends near the goal (chord error only).
        assert_eq!(c.predicted(i), off);
        let model = c.model();
        let mut x = off;
        for k in i..c.ticks() {
            x = model.motion(c.command(k)).advance(&x, c.dt(k));
        }
        assert!(x.position_distance(&goal) < 1e-9);
        assert!(x.rotation_distance(&goal) < 1e-3);
    }
}
