//! What a simulation is asked for: the plan request, the disturbance (fixed
//! or drawn per trial), the controller and its settings, the number of
//! trials; their limits, and why a simulation can fail.

use crate::numeric::{Short, SplitMix64};
use crate::planner::{PlanError, PlanRequest};
use crate::shape::Shape;
use serde::Serialize;
use std::f64::consts::PI;
use thiserror::Error;

/// Default controller rate, Hz.
pub const DEFAULT_RATE: f64 = 100.0;
/// Highest controller or sensor rate, Hz.
pub const MAX_RATE: f64 = 10_000.0;
/// Default gain of the contact-tracking feedback, 1/s.
pub const DEFAULT_GAIN: f64 = 5.0;
/// Default settling time of the contact-tracking controller after the
/// plan, seconds.
pub const DEFAULT_SETTLE: f64 = 1.0;
/// Default rest before the replanning controller judges its estimate at
/// the end of a plan, seconds.
pub const DEFAULT_DWELL: f64 = 1.0;
/// Default cap on corrective plans of the replanning controller.
pub const DEFAULT_MAX_CORRECTIONS: u64 = 5;
/// Most corrective plans a request may allow.
pub const MAX_CORRECTIONS: u64 = 100;
/// Default contact-sensor rate, Hz.
pub const DEFAULT_CONTACT_RATE: f64 = 100.0;
/// Most trials of one request.
pub const MAX_TRIALS: u64 = 100_000;
/// Most control periods one trial may take.
pub const MAX_TICKS: usize = 2_000_000;
/// Longest dwell, settle or replan period, seconds.
pub const MAX_SECONDS: f64 = 1e4;

/// Which controller executes the plan (docs/MATH.md §12).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    /// The nominal commands, whatever happens.
    #[default]
    OpenLoop,
    /// The nominal commands plus feedback on the measured contact point's
    /// deviation from the planned contact path.
    ContactTracking,
    /// Re-planning from the estimated state, then corrective plans.
    Replan,
}

impl ControllerKind {
    /// Every controller, in the order the documentation lists them.
    pub const ALL: [ControllerKind; 3] = [
        ControllerKind::OpenLoop,
        ControllerKind::ContactTracking,
        ControllerKind::Replan,
    ];

    /// The JSON name.
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::OpenLoop => "open-loop",
            ControllerKind::ContactTracking => "contact-tracking",
            ControllerKind::Replan => "replan",
        }
    }
}

/// A controller and its settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ControllerOptions {
    /// Which controller.
    pub kind: ControllerKind,
    /// Control rate, Hz: the command is constant over each period `1/rate`.
    pub rate: f64,
    /// Seconds between re-plans (`replan`), rounded to whole periods, at
    /// least one.
    pub replan_period: f64,
    /// Contact-tracking gain, 1/s: the plate velocity gets `2·gain` times
    /// the contact point's deviation (docs/MATH.md §12).
    pub gain: f64,
    /// Contact tracking: seconds of feedback on the goal position after the
    /// plan.
    pub settle: f64,
    /// Replan: seconds at rest before the estimate is judged at the end of
    /// each plan (when a sensor is noisy).
    pub dwell: f64,
    /// Replan: most corrective plans.
    pub max_corrections: u64,
    /// Replan: estimated position error (radii) below which no corrective
    /// plan is made; `None`: from the contact sensor's noise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position_threshold: Option<f64>,
    /// Replan: estimated rotation error (rad) below which no corrective
    /// plan is made; `None`: from the orientation sensor's noise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rotation_threshold: Option<f64>,
}

impl Default for ControllerOptions {
    fn default() -> Self {
        Self {
            kind: ControllerKind::default(),
            rate: DEFAULT_RATE,
            replan_period: 1.0 / DEFAULT_RATE,
            gain: DEFAULT_GAIN,
            settle: DEFAULT_SETTLE,
            dwell: DEFAULT_DWELL,
            max_corrections: DEFAULT_MAX_CORRECTIONS,
            position_threshold: None,
            rotation_threshold: None,
        }
    }
}

impl ControllerOptions {
    /// Control periods between re-plans (at least one).
    pub fn period_ticks(&self) -> usize {
        ((self.replan_period * self.rate).round() as usize).max(1)
    }
}

/// A disturbance parameter: fixed, or drawn per trial.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Draw {
    /// The same value in every trial.
    Fixed(f64),
    /// Uniform in `[low, high]`, drawn with the trial's seed.
    Uniform(f64, f64),
}

impl Default for Draw {
    fn default() -> Self {
        Draw::Fixed(0.0)
    }
}

impl Draw {
    fn ends(&self) -> [f64; 2] {
        match *self {
            Draw::Fixed(x) => [x, x],
            Draw::Uniform(a, b) => [a, b],
        }
    }

    fn draw(&self, rng: &mut SplitMix64) -> f64 {
        match *self {
            Draw::Fixed(x) => x,
            Draw::Uniform(a, b) => a + (b - a) * rng.next_f64(),
        }
    }
}

/// The disturbance as asked for: the plant's three parameters (fixed or
/// drawn) and the sensors.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DisturbanceSpec {
    /// Fraction of the commanded motion lost (`v = (1 − slip)·u/2`).
    pub slip: Draw,
    /// Spin about the vertical per rolling rate (positive: counter-clockwise
    /// seen from above).
    pub spin: Draw,
    /// Relative error of the radius (`r_true = r·(1 + radius_error)`).
    pub radius_error: Draw,
    /// Standard deviation of each coordinate of a contact reading, world units.
    pub contact_noise: f64,
    /// Contact readings per second.
    pub contact_rate: f64,
    /// Standard deviation of the angle of an orientation reading's error, rad.
    pub orientation_noise: f64,
    /// Orientation readings per second; 0: no orientation sensor.
    pub orientation_rate: f64,
}

impl Default for DisturbanceSpec {
    fn default() -> Self {
        Self {
            slip: Draw::default(),
            spin: Draw::default(),
            radius_error: Draw::default(),
            contact_noise: 0.0,
            contact_rate: DEFAULT_CONTACT_RATE,
            orientation_noise: 0.0,
            orientation_rate: 0.0,
        }
    }
}

/// The disturbance of one trial: the values used.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Disturbance {
    /// Fraction of the commanded motion lost.
    pub slip: f64,
    /// Spin about the vertical per rolling rate.
    pub spin: f64,
    /// Relative error of the radius.
    pub radius_error: f64,
    /// Contact reading noise (standard deviation per coordinate), world units.
    pub contact_noise: f64,
    /// Contact readings per second.
    pub contact_rate: f64,
    /// Orientation reading noise (standard deviation of the angle), rad.
    pub orientation_noise: f64,
    /// Orientation readings per second (0: none).
    pub orientation_rate: f64,
}

impl Disturbance {
    /// No disturbance and perfect sensors (the contact sensor at the
    /// default rate, no orientation sensor).
    pub fn none() -> Self {
        DisturbanceSpec::default().draw(&mut SplitMix64(0))
    }
}

impl DisturbanceSpec {
    /// The values of one trial: `slip`, `spin`, `radius_error` drawn in
    /// that order from `rng` (fixed values draw nothing).
    pub fn draw(&self, rng: &mut SplitMix64) -> Disturbance {
        Disturbance {
            slip: self.slip.draw(rng),
            spin: self.spin.draw(rng),
            radius_error: self.radius_error.draw(rng),
            contact_noise: self.contact_noise,
            contact_rate: self.contact_rate,
            orientation_noise: self.orientation_noise,
            orientation_rate: self.orientation_rate,
        }
    }
}

/// A simulation request: what to plan, how the world disturbs it, which
/// controller executes it, how many trials.
#[derive(Debug, Clone, PartialEq)]
pub struct SimRequest {
    /// The plan (start, goal, radius, planner and its options; its `seed`
    /// also seeds the trials).
    pub plan: PlanRequest,
    /// The disturbance.
    pub disturbance: DisturbanceSpec,
    /// The controller.
    pub controller: ControllerOptions,
    /// Trials (each with its own seed).
    pub trials: u64,
}

impl SimRequest {
    /// One trial of `plan` with no disturbance, executed open-loop.
    pub fn new(plan: PlanRequest) -> Self {
        Self {
            plan,
            disturbance: DisturbanceSpec::default(),
            controller: ControllerOptions::default(),
            trials: 1,
        }
    }
}

/// Why a simulation could not run.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// The plan request is invalid, or the first plan failed.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// A setting is out of range; `field` names it.
    #[error("{field}: {message}")]
    BadOption {
        /// The field, e.g. `disturbance.slip`.
        field: String,
        /// What is wrong with it.
        message: String,
    },
    /// The plan is too long to execute at the controller's rate.
    #[error(
        "the maneuver takes {ticks} control periods at {rate} Hz, more than the limit of {MAX_TICKS}"
    )]
    TooLong {
        /// Control periods the first plan needs.
        ticks: usize,
        /// The controller rate.
        rate: Short,
    },
}

fn bad(field: &str, message: String) -> SimError {
    SimError::BadOption {
        field: field.into(),
        message,
    }
}

/// Checks `x` lies in `[low, high]` (or `(low, high]` when `open`).
fn within(field: &str, x: f64, low: f64, high: f64, open: bool) -> Result<(), SimError> {
    let ok = x.is_finite() && (if open { x > low } else { x >= low }) && x <= high;
    if ok {
        Ok(())
    } else {
        let (l, r) = if open { ("(", "]") } else { ("[", "]") };
        Err(bad(
            field,
            format!(
                "must be in {l}{}, {}{r}, got {}",
                Short(low),
                Short(high),
                Short(x)
            ),
        ))
    }
}

fn draw_within(field: &str, d: &Draw, low: f64, high: f64) -> Result<(), SimError> {
    let [a, b] = d.ends();
    within(field, a, low, high, false)?;
    within(field, b, low, high, false)?;
    if a > b {
        return Err(bad(
            field,
            format!("uniform range [{}, {}] is empty", Short(a), Short(b)),
        ));
    }
    Ok(())
}

/// Checks the simulation's settings against their limits; errors name the
/// field. The plan request itself is checked by the planner.
pub fn validate(request: &SimRequest) -> Result<(), SimError> {
    if let Some(shape) = &request.plan.shape {
        if !matches!(shape, Shape::Sphere { .. }) {
            return Err(bad(
                "shape",
                "the disturbed plant is defined for the ball only".into(),
            ));
        }
    }
    let r = request.plan.radius;
    let d = &request.disturbance;
    draw_within("disturbance.slip", &d.slip, -0.5, 0.5)?;
    draw_within("disturbance.spin", &d.spin, -1.0, 1.0)?;
    draw_within("disturbance.radius_error", &d.radius_error, -0.5, 1.0)?;
    within(
        "disturbance.contact_noise",
        d.contact_noise / r,
        0.0,
        10.0,
        false,
    )
    .map_err(|_| bad("disturbance.contact_noise", in_radii(d.contact_noise, r)))?;
    within(
        "disturbance.contact_rate",
        d.contact_rate,
        0.0,
        MAX_RATE,
        true,
    )?;
    within(
        "disturbance.orientation_noise",
        d.orientation_noise,
        0.0,
        PI,
        false,
    )?;
    within(
        "disturbance.orientation_rate",
        d.orientation_rate,
        0.0,
        MAX_RATE,
        false,
    )?;
    let c = &request.controller;
    within("controller.rate", c.rate, 0.0, MAX_RATE, true)?;
    within(
        "controller.replan_period",
        c.replan_period,
        0.0,
        MAX_SECONDS,
        true,
    )?;
    within("controller.gain", c.gain, 0.0, c.rate, false)?;
    within("controller.settle", c.settle, 0.0, MAX_SECONDS, false)?;
    within("controller.dwell", c.dwell, 0.0, MAX_SECONDS, false)?;
    if c.max_corrections > MAX_CORRECTIONS {
        return Err(bad(
            "controller.max_corrections",
            format!(
                "must be at most {MAX_CORRECTIONS}, got {}",
                c.max_corrections
            ),
        ));
    }
    for (x, field) in [
        (c.position_threshold, "controller.position_threshold"),
        (c.rotation_threshold, "controller.rotation_threshold"),
    ] {
        if let Some(x) = x {
            within(field, x, 0.0, 1e3, false)?;
        }
    }
    if !(1..=MAX_TRIALS).contains(&request.trials) {
        return Err(bad(
            "trials",
            format!("must be in [1, {MAX_TRIALS}], got {}", request.trials),
        ));
    }
    Ok(())
}

fn in_radii(noise: f64, r: f64) -> String {
    format!(
        "must be in [0, 10] radii ({} world units here), got {}",
        Short(10.0 * r),
        Short(noise)
    )
}

/// The seed of trial `trial` of a request seeded `seed`: SplitMix64 of
/// the pair, so that neighbouring trials share no stream; 53 bits, so that
/// JSON readers in JavaScript read it exactly.
pub fn trial_seed(seed: u64, trial: u64) -> u64 {
    SplitMix64(seed ^ trial.wrapping_mul(0xD1B5_4A32_D192_ED03)).next_u64() >> 11
}

/// The independent random streams of one trial (docs/MATH.md §12):
/// the disturbance's draws, the contact sensor, the orientation sensor.
pub(super) fn streams(trial_seed: u64) -> [SplitMix64; 3] {
    [1u64, 2, 3].map(|k| SplitMix64(SplitMix64(trial_seed ^ k).next_u64()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Configuration;

    fn request() -> SimRequest {
        SimRequest::new(PlanRequest::new(
            Configuration::identity(),
            Configuration::identity(),
            1.0,
        ))
    }

    #[test]
    fn messages_name_the_field_and_the_range() {
        let mut r = request();
        r.disturbance.slip = Draw::Uniform(0.1, 0.7);
        assert_eq!(
            validate(&r).unwrap_err().to_string(),
            "disturbance.slip: must be in [-0.5, 0.5], got 0.7"
        );
        let mut r = request();
        r.controller.rate = 0.0;
        assert_eq!(
            validate(&r).unwrap_err().to_string(),
            "controller.rate: must be in (0, 10000], got 0"
        );
        let mut r = request();
        r.disturbance.radius_error = Draw::Uniform(0.2, 0.1);
        assert!(validate(&r).unwrap_err().to_string().contains("is empty"));
        assert_eq!(validate(&request()), Ok(()));
    }

    #[test]
    fn draws_are_reproducible_and_within_their_range() {
        let spec = DisturbanceSpec {
            slip: Draw::Uniform(0.0, 0.05),
            spin: Draw::Fixed(0.01),
            ..DisturbanceSpec::default()
        };
        let a = spec.draw(&mut streams(trial_seed(7, 3))[0]);
        let b = spec.draw(&mut streams(trial_seed(7, 3))[0]);
        let c = spec.draw(&mut streams(trial_seed(7, 4))[0]);
        assert_eq!(a, b);
        assert_ne!(a.slip, c.slip);
        assert!((0.0..=0.05).contains(&a.slip));
        assert_eq!(a.spin, 0.01);
    }
}
