//! One trial, tick by tick (docs/MATH.md §12): the controller decides the
//! command of the coming period from its estimate; the plant holds it for
//! the period; the sensors read the true state at their own instants and
//! the estimate takes each reading in time order.

use super::course::{tick_time, Course};
use super::estimator::Estimate;
use super::options::{
    streams, trial_seed, validate, ControllerKind, Disturbance, SimError, SimRequest, MAX_TICKS,
};
use super::plant::{Command, Plant};
use super::sensors::{Reading, Sensors};
use crate::config::Configuration;
use crate::numeric::Short;
use crate::planner::{plan, Plan, PlanRequest};
use nalgebra::Vector2;

/// Deviation (radii and rad) of the estimate from the course's nominal
/// state above which the replanning controller re-plans.
pub const DEADBAND: f64 = 1e-10;

/// What one trial did.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Index of the trial within its request.
    pub trial: u64,
    /// The trial's seed (of its disturbance and sensor streams).
    pub seed: u64,
    /// The disturbance's values in this trial.
    pub disturbance: Disturbance,
    /// The ball's nominal radius.
    pub radius: f64,
    /// Where the ball started (exactly known).
    pub start: Configuration,
    /// The goal.
    pub goal: Configuration,
    /// The commands sent: each held until the next one's time; the last is
    /// zero at the end.
    pub commands: Vec<Command>,
    /// The true state at the end.
    pub true_final: Configuration,
    /// The controller's estimate at the end.
    pub estimated_final: Configuration,
    /// True final position error, radii.
    pub position_error: f64,
    /// True final rotation error, rad.
    pub rotation_error: f64,
    /// Re-plans: warm starts and corrective plans.
    pub replans: u64,
    /// Corrective plans after the end of a plan.
    pub corrections: u64,
    /// Seconds from the first command to the last entry.
    pub duration: f64,
    /// Length of the true centre path, world units.
    pub path_length: f64,
    /// The first plan.
    pub plan: Plan,
    /// The states at each command's time (and at the end), when asked for.
    pub states: Option<Recording>,
}

/// The states of a trial at each command's time and at the end: what is
/// true, what the controller believed, and where the first plan's
/// schedule (in the nominal model, at the same ticks, held at its end
/// after it) put the ball.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Recording {
    /// The true states.
    pub truth: Vec<Configuration>,
    /// The controller's estimates.
    pub estimate: Vec<Configuration>,
    /// The first plan's nominal states.
    pub planned: Vec<Configuration>,
}

impl Recording {
    fn push(&mut self, truth: &Configuration, estimate: &Configuration, planned: Configuration) {
        self.truth.push(*truth);
        self.estimate.push(*estimate);
        self.planned.push(planned);
    }
}

enum Phase {
    Run,
    Dwell { until: usize },
    Done,
}

/// Where the controller of a trial is.
struct Controller<'a> {
    request: &'a SimRequest,
    course: Course,
    phase: Phase,
    replans: u64,
    corrections: u64,
    dwell_ticks: usize,
}

impl Controller<'_> {
    /// The model the controller plans with: the estimate's for the
    /// replanning controller, the nominal one for the others.
    fn model(&self, est: &Estimate) -> Plant {
        match self.request.controller.kind {
            ControllerKind::Replan => est.model(),
            _ => Plant::nominal(self.request.plan.radius),
        }
    }

    /// A fresh plan from `from` to the goal, as a course from tick `k`.
    fn course_from(&self, from: &Configuration, est: &Estimate, k: usize) -> Option<Course> {
        let mut r: PlanRequest = self.request.plan.clone();
        r.start = *from;
        let model = self.model(est);
        r.radius = model.rolling_radius();
        let p = plan(&r).ok()?;
        let c = &self.request.controller;
        Course::new(
            &p.maneuver,
            r.goal,
            &r.options.limits,
            c.rate,
            k,
            MAX_TICKS,
            model,
        )
        .ok()
    }

    /// The command of period `k`, or `None` when the controller is done.
    fn decide(&mut self, k: usize, est: &Estimate) -> Option<Vector2<f64>> {
        let c = self.request.controller;
        let r = self.request.plan.radius;
        let goal = self.request.plan.goal;
        let here = est.configuration;
        loop {
            let i = k - self.course.first_tick();
            let n = self.course.ticks();
            match (c.kind, &self.phase) {
                (_, Phase::Done) => return None,
                (ControllerKind::OpenLoop, _) => {
                    return (i < n).then(|| self.course.command(i));
                }
                (ControllerKind::ContactTracking, _) => {
                    let gain = 2.0 * c.gain;
                    if i < n {
                        let reference = self.course.predicted(i).position;
                        return Some(self.course.command(i) + (reference - here.position) * gain);
                    }
                    let settle = (c.settle * c.rate).round() as usize;
                    let off = goal.position - here.position;
                    let tolerance = self.request.plan.options.tolerance * r;
                    return (i < n + settle && off.norm() > tolerance).then(|| off * gain);
                }
                (ControllerKind::Replan, Phase::Run) => {
                    if i >= n {
                        self.phase = Phase::Dwell {
                            until: k + self.dwell_ticks,
                        };
                        continue;
                    }
                    if i % c.period_ticks() == 0 {
                        let p = self.course.predicted(i);
                        let deviation =
                            (p.position_distance(&here) / r).max(p.rotation_distance(&here));
                        if deviation > DEADBAND {
                            self.replans += 1;
                            self.course.replan(i, &here, est.model());
                        }
                    }
                    return Some(self.course.command(i));
                }
                (ControllerKind::Replan, Phase::Dwell { until }) => {
                    if k < *until {
                        return Some(Vector2::zeros());
                    }
                    let (pt, rt) = thresholds(self.request, est);
                    let near = here.position_distance(&goal) / r <= pt
                        && here.rotation_distance(&goal) <= rt;
                    if near || self.corrections >= c.max_corrections {
                        self.phase = Phase::Done;
                        continue;
                    }
                    match self.course_from(&here, est, k) {
                        Some(fresh) => {
                            self.course = fresh;
                            self.corrections += 1;
                            self.replans += 1;
                            self.phase = Phase::Run;
                        }
                        None => self.phase = Phase::Done,
                    }
                }
            }
        }
    }
}

/// The estimated-error thresholds (radii, rad) below which the replanning
/// controller makes no corrective plan: twice the estimate's own standard
/// error (of the position's and of the rotation's magnitude), and at least
/// the plan tolerance (docs/MATH.md §12(e)). An error the estimate cannot
/// tell from its uncertainty is not worth the rolling a correction costs.
fn thresholds(request: &SimRequest, est: &Estimate) -> (f64, f64) {
    let c = &request.controller;
    let tol = request.plan.options.tolerance;
    let position = c.position_threshold.unwrap_or_else(|| {
        tol.max(2.0 * (2.0 * est.position_variance()).sqrt() / request.plan.radius)
    });
    let rotation = c
        .rotation_threshold
        .unwrap_or_else(|| tol.max(2.0 * (3.0 * est.rotation_variance()).sqrt()));
    (position, rotation)
}

/// Takes every reading due at or before `until` into the estimate, each
/// of the true state at its instant: the plant holds `motion` from
/// `truth` at `from`; `after` is the true state at `until`.
#[allow(clippy::too_many_arguments)]
fn take_readings(
    sensors: &mut Sensors,
    est: &mut Estimate,
    d: &Disturbance,
    u: Vector2<f64>,
    motion: &super::plant::Motion,
    truth: &Configuration,
    (from, until): (f64, f64),
    after: &Configuration,
) {
    while let Some(t) = sensors.next_before(until) {
        let at = if t >= until {
            *after
        } else {
            motion.advance(truth, t - from)
        };
        est.predict(u, t);
        match sensors.read(t, &at) {
            Reading::Contact(y) => est.contact(y, d.contact_noise),
            Reading::Orientation(y) => est.orientation(y, d.orientation_noise),
        }
    }
}

/// Runs trial `trial` of `request` (whose settings must be valid); with
/// `record`, keeps the true, estimated and planned states at every tick
/// ([`Recording`]).
pub fn run_trial(request: &SimRequest, trial: u64, record: bool) -> Result<Trial, SimError> {
    validate(request)?;
    let seed = trial_seed(request.plan.options.seed, trial);
    let [mut draws, contact, camera] = streams(seed);
    let d = request.disturbance.draw(&mut draws);
    let r = request.plan.radius;
    let plant = Plant {
        radius: r,
        slip: d.slip,
        spin: d.spin,
        radius_error: d.radius_error,
    };
    let (start, goal) = (request.plan.start, request.plan.goal);
    let c = request.controller;
    let first = plan(&request.plan)?;
    let course = Course::new(
        &first.maneuver,
        goal,
        &request.plan.options.limits,
        c.rate,
        0,
        MAX_TICKS,
        Plant::nominal(r),
    )
    .map_err(|ticks| SimError::TooLong {
        ticks,
        rate: Short(c.rate),
    })?;
    let mut sensors = Sensors::new(&d, contact, camera);
    let noisy = d.contact_noise > 0.0 || (sensors.has_camera() && d.orientation_noise > 0.0);
    let mut controller = Controller {
        request,
        course,
        phase: Phase::Run,
        replans: 0,
        corrections: 0,
        dwell_ticks: if noisy {
            (c.dwell * c.rate).round() as usize
        } else {
            0
        },
    };
    let mut truth = start;
    let mut est = Estimate::new(start, r);
    let rest = plant.motion(Vector2::zeros());
    take_readings(
        &mut sensors,
        &mut est,
        &d,
        Vector2::zeros(),
        &rest,
        &truth,
        (0.0, 0.0),
        &truth,
    );
    let mut commands = Vec::new();
    let mut states = record.then(Recording::default);
    let schedule = record.then(|| controller.course.clone());
    let planned = |k: usize| schedule.as_ref().map_or(start, |c| c.predicted(k));
    let mut path_length = 0.0;
    let mut k = 0usize;
    while k < MAX_TICKS {
        let Some(u) = controller.decide(k, &est) else {
            break;
        };
        let (t0, t1) = (tick_time(k, c.rate), tick_time(k + 1, c.rate));
        let motion = plant.motion(u);
        let next = motion.advance(&truth, t1 - t0);
        if let Some(s) = states.as_mut() {
            s.push(&truth, &est.configuration, planned(k));
        }
        take_readings(
            &mut sensors,
            &mut est,
            &d,
            u,
            &motion,
            &truth,
            (t0, t1),
            &next,
        );
        est.predict(u, t1);
        commands.push(Command { t: t0, u });
        path_length += motion.velocity.norm() * (t1 - t0);
        truth = next;
        k += 1;
    }
    let t_end = tick_time(k, c.rate);
    commands.push(Command {
        t: t_end,
        u: Vector2::zeros(),
    });
    if let Some(s) = states.as_mut() {
        s.push(&truth, &est.configuration, planned(k));
    }
    Ok(Trial {
        trial,
        seed,
        disturbance: d,
        radius: r,
        start,
        goal,
        commands,
        true_final: truth,
        estimated_final: est.configuration,
        position_error: truth.position_distance(&goal) / r,
        rotation_error: truth.rotation_distance(&goal),
        replans: controller.replans,
        corrections: controller.corrections,
        duration: t_end,
        path_length,
        plan: first,
        states,
    })
}
