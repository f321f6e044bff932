//! Trajectories: the time model of docs/MATH.md §7(c) applied to a
//! maneuver, so that a controller can follow it. Along each corner-free run
//! of segments the upper plate's arc length follows the trapezoidal
//! profile (accelerate, cruise, brake, zero speed at each stop); a sample at
//! time `τ` is the maneuver's state where the plate has got to, with the
//! plate's velocity relative to the lower plate.
//!
//! [`TimeLaw::ticked`] is the same law with every run stretched to a whole
//! number of control periods, so that stops fall on control ticks: a
//! piecewise-constant command then never spans a corner (docs/MATH.md §12).

use super::profile::{corners, plate_lengths, trapezoid_time};
use super::{Limits, Maneuver, Roller};
use crate::config::Configuration;
use nalgebra::{Rotation2, Vector2, Vector3};

/// Most samples one trajectory may have (`duration × rate`).
pub const MAX_TRAJECTORY_SAMPLES: f64 = 1e7;

/// A corner-free run of segments: the plate starts it and ends it at rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Run {
    /// First segment of the run.
    pub first: usize,
    /// One past its last segment.
    pub end: usize,
    /// Upper-plate path length of the run, world units.
    pub length: f64,
    /// Duration of the fastest profile under the limits, seconds.
    pub profile_time: f64,
    /// Duration the law gives the run (`profile_time`, or that rounded up
    /// to whole control periods), seconds.
    pub duration: f64,
    /// When the run starts, seconds.
    pub start: f64,
    /// Control periods the run takes (0 for an unticked law).
    pub ticks: usize,
    /// The control tick at which the run starts (0 for an unticked law).
    pub first_tick: usize,
}

/// Where the plate is along a maneuver at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Place {
    /// The segment being executed.
    pub segment: usize,
    /// How far along it, as a fraction of its length in `[0, 1]` (for the
    /// ball, also of its duration).
    pub fraction: f64,
    /// The plate's speed relative to the lower plate, world units/s.
    pub speed: f64,
}

/// The time law of a maneuver under plate limits (docs/MATH.md §7(c)).
#[derive(Debug, Clone, PartialEq)]
pub struct TimeLaw {
    runs: Vec<Run>,
    plate: Vec<f64>,
    limits: Limits,
    duration: f64,
    ticks: usize,
}

/// Position (fraction of `length`) and speed at time `tp` of the fastest
/// rest-to-rest profile of `length` under `limits`.
fn trapezoid_at(length: f64, limits: &Limits, tp: f64) -> (f64, f64) {
    let (v, a) = (limits.speed, limits.acceleration);
    let total = trapezoid_time(length, limits);
    let tp = tp.clamp(0.0, total);
    let back = total - tp;
    let (s, speed) = if length >= v * v / a {
        let ramp = v / a;
        if tp < ramp {
            (0.5 * a * tp * tp, a * tp)
        } else if back < ramp {
            (length - 0.5 * a * back * back, a * back)
        } else {
            (0.5 * v * ramp + v * (tp - ramp), v)
        }
    } else if tp <= 0.5 * total {
        (0.5 * a * tp * tp, a * tp)
    } else {
        (length - 0.5 * a * back * back, a * back)
    };
    ((s / length).clamp(0.0, 1.0), speed)
}

impl TimeLaw {
    /// The law of `m` under `limits`: every run at its fastest profile.
    pub fn new(m: &Maneuver, limits: &Limits) -> Self {
        Self::build(m, limits, None)
    }

    /// The law with every run stretched (slowed uniformly in time, so the
    /// limits still hold) to a whole number of periods `1 / rate`.
    pub fn ticked(m: &Maneuver, limits: &Limits, rate: f64) -> Self {
        Self::build(m, limits, Some(rate))
    }

    fn build(m: &Maneuver, limits: &Limits, rate: Option<f64>) -> Self {
        let plate = plate_lengths(m);
        let mut runs = Vec::new();
        let (mut start, mut tick) = (0.0, 0usize);
        let mut first = 0usize;
        let corner = corners(m);
        let n = m.segments.len();
        for i in 0..=n {
            if i == n || (corner[i] && i > first) {
                let length: f64 = plate[first..i].iter().sum();
                if length > 0.0 {
                    let profile_time = trapezoid_time(length, limits);
                    let (duration, ticks) = match rate {
                        Some(r) => {
                            // A run of n periods: the rounding keeps a profile
                            // that already ends on a tick from gaining one.
                            let k = ((profile_time * r - 1e-9).ceil() as usize).max(1);
                            (k as f64 / r, k)
                        }
                        None => (profile_time, 0),
                    };
                    runs.push(Run {
                        first,
                        end: i,
                        length,
                        profile_time,
                        duration,
                        start,
                        ticks,
                        first_tick: tick,
                    });
                    start += duration;
                    tick += ticks;
                }
                first = i;
            }
        }
        Self {
            runs,
            plate,
            limits: *limits,
            duration: start,
            ticks: tick,
        }
    }

    /// Total duration, seconds.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Control periods in all (a ticked law; 0 otherwise).
    pub fn ticks(&self) -> usize {
        self.ticks
    }

    /// The runs, in order.
    pub fn runs(&self) -> &[Run] {
        &self.runs
    }

    /// Where the plate is at local time `tau` of run `r` (clamped).
    fn in_run(&self, r: usize, tau: f64) -> Place {
        let run = &self.runs[r];
        let stretch = run.profile_time / run.duration;
        let (fraction, speed) = if tau >= run.duration {
            (1.0, 0.0)
        } else {
            trapezoid_at(run.length, &self.limits, tau * stretch)
        };
        self.locate(run, fraction, speed * stretch)
    }

    /// The segment at `fraction` of a run's plate length; a join goes to
    /// the later segment, the run's end to its last moving segment.
    fn locate(&self, run: &Run, fraction: f64, speed: f64) -> Place {
        let s = fraction * run.length;
        let mut cum = 0.0;
        let mut last = Place {
            segment: run.first,
            fraction: 1.0,
            speed,
        };
        for j in run.first..run.end {
            let l = self.plate[j];
            if l <= 0.0 {
                continue;
            }
            if fraction < 1.0 && s < cum + l {
                return Place {
                    segment: j,
                    fraction: ((s - cum) / l).clamp(0.0, 1.0),
                    speed,
                };
            }
            cum += l;
            last.segment = j;
        }
        last
    }

    /// Where the plate is at time `t` (clamped to `[0, duration]`); at a
    /// stop, the start of the next run.
    pub fn at(&self, t: f64) -> Option<Place> {
        let r = self
            .runs
            .iter()
            .rposition(|run| run.start <= t)
            .unwrap_or(0);
        let run = self.runs.get(r)?;
        Some(self.in_run(r, t - run.start))
    }

    /// Where the plate is at control tick `i` of a ticked law (clamped to
    /// its end); at a stop, the start of the next run. The local time is
    /// `(i − first_tick) / rate`, and a run's last tick is its end exactly.
    pub fn at_tick(&self, i: usize, rate: f64) -> Option<Place> {
        let r = self
            .runs
            .iter()
            .rposition(|run| run.first_tick <= i)
            .unwrap_or(0);
        let run = self.runs.get(r)?;
        let local = i - run.first_tick.min(i);
        if local >= run.ticks {
            return Some(self.locate(run, 1.0, 0.0));
        }
        Some(self.in_run(r, local as f64 / rate))
    }
}

/// One time-stamped sample of a trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectorySample {
    /// Seconds from the start.
    pub time: f64,
    /// The maneuver's own time at this instant (segment durations add up).
    pub maneuver_time: f64,
    /// Segment being executed.
    pub segment: usize,
    /// Upper plate's reference point relative to the lower plate (as
    /// [`crate::RollingState::plate`]).
    pub plate: Vector2<f64>,
    /// Upper plate's velocity relative to the lower plate, world units/s.
    pub plate_velocity: Vector2<f64>,
    /// Contact point (the ball's centre) and orientation.
    pub configuration: Configuration,
    /// World position of the body origin (the ball's centre).
    pub centre: Vector3<f64>,
    /// Contact point on the body, body coordinates.
    pub contact: Vector3<f64>,
    /// Contact with the lower plate, world coordinates (`z = 0`).
    pub lower_contact: Vector3<f64>,
    /// Contact with the upper plate, world coordinates (`z` = plate height).
    pub upper_contact: Vector3<f64>,
}

/// A maneuver under a time law: samples at any time.
#[derive(Debug, Clone)]
pub struct Trajectory<'a> {
    maneuver: &'a Maneuver,
    law: TimeLaw,
    starts: Vec<f64>,
}

impl<'a> Trajectory<'a> {
    /// `m` at its fastest under `limits`.
    pub fn new(m: &'a Maneuver, limits: &Limits) -> Self {
        let mut starts = Vec::with_capacity(m.segments.len());
        let mut t = 0.0;
        for s in &m.segments {
            starts.push(t);
            t += s.duration;
        }
        Self {
            maneuver: m,
            law: TimeLaw::new(m, limits),
            starts,
        }
    }

    /// Duration, seconds (the maneuver's `execution_time`).
    pub fn duration(&self) -> f64 {
        self.law.duration()
    }

    /// The sample times at `rate` Hz: `j / rate` up to the duration, and
    /// the duration itself when it is not one of them.
    pub fn times(&self, rate: f64) -> impl Iterator<Item = f64> {
        let total = self.duration();
        let n = (total * rate).floor() as u64;
        let last_on_grid = n as f64 / rate;
        (0..=n)
            .map(move |j| j as f64 / rate)
            .filter(move |&t| t <= total)
            .chain((last_on_grid < total).then_some(total))
    }

    /// The sample at time `t` (clamped to `[0, duration]`).
    pub fn sample(&self, t: f64) -> TrajectorySample {
        let m = self.maneuver;
        let t = t.clamp(0.0, self.duration());
        let Some(place) = self.law.at(t) else {
            // Nothing moves: the start, at rest.
            let s = m.state_at(0.0);
            return self.assemble(t, 0.0, 0, &s, Vector2::zeros());
        };
        let seg = &m.segments[place.segment];
        let local = place.fraction * seg.duration;
        let mt = self.starts[place.segment] + local;
        let state = m.state_at(mt);
        let direction = match &m.roller {
            Roller::Ball(_) => Rotation2::new(seg.turn_rate * local) * seg.velocity,
            Roller::Body(_) => {
                // The upper contact's direction of motion, by a central
                // difference within the segment.
                let h = 1e-6 * seg.duration;
                let (a, b) = (
                    (mt - h).max(self.starts[place.segment]),
                    (mt + h).min(self.starts[place.segment] + seg.duration),
                );
                m.state_at(b).plate - m.state_at(a).plate
            }
        };
        let norm = direction.norm();
        let velocity = if norm > 0.0 && place.speed > 0.0 {
            direction * (place.speed / norm)
        } else {
            Vector2::zeros()
        };
        self.assemble(t, mt, place.segment, &state, velocity)
    }

    fn assemble(
        &self,
        t: f64,
        mt: f64,
        segment: usize,
        s: &super::RollingState,
        velocity: Vector2<f64>,
    ) -> TrajectorySample {
        let p = s.configuration.position;
        let upper = match &self.maneuver.roller {
            Roller::Ball(r) => Vector3::new(p.x, p.y, 2.0 * r),
            Roller::Body(b) => b.pose(&s.configuration).top_world,
        };
        TrajectorySample {
            time: t,
            maneuver_time: mt,
            segment,
            plate: s.plate,
            plate_velocity: velocity,
            configuration: s.configuration,
            centre: s.centre,
            contact: s.contact,
            lower_contact: Vector3::new(p.x, p.y, 0.0),
            upper_contact: upper,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rolling::{execution_time, Segment};

    fn seg(v: (f64, f64), k: f64, t: f64) -> Segment {
        Segment {
            duration: t,
            velocity: Vector2::new(v.0, v.1),
            turn_rate: k,
        }
    }

    fn two_runs() -> Maneuver {
        Maneuver::ball(
            1.0,
            Configuration::identity(),
            vec![
                seg((1.0, 0.0), std::f64::consts::FRAC_PI_2, 1.0),
                seg((0.0, 2.0), 0.0, 1.0),
                seg((3.0, 0.0), 0.0, 1.0),
            ],
        )
    }

    #[test]
    fn the_law_lasts_the_execution_time_and_ends_at_the_end() {
        let m = two_runs();
        let limits = Limits::default();
        let tr = Trajectory::new(&m, &limits);
        assert!((tr.duration() - execution_time(&m, &limits)).abs() < 1e-12);
        let end = tr.sample(tr.duration());
        assert!(end.configuration.position_distance(&m.end()) < 1e-12);
        assert!(end.configuration.rotation_distance(&m.end()) < 1e-12);
        assert_eq!(end.plate_velocity, Vector2::zeros());
        let start = tr.sample(0.0);
        assert_eq!(start.configuration, m.start);
        // The plate moves twice as far as the centre (docs/MATH.md §1).
        assert!((end.plate - 2.0 * end.configuration.position).norm() < 1e-12);
    }

    #[test]
    fn speed_respects_the_limits_and_integrates_to_the_plate_path() {
        let m = two_runs();
        let limits = Limits {
            speed: 1.5,
            acceleration: 2.0,
        };
        let tr = Trajectory::new(&m, &limits);
        let rate = 1000.0;
        let samples: Vec<_> = tr.times(rate).map(|t| tr.sample(t)).collect();
        let mut travelled = 0.0;
        for w in samples.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            let (va, vb) = (a.plate_velocity.norm(), b.plate_velocity.norm());
            assert!(va <= limits.speed + 1e-12);
            // Acceleration along the path, except across a stop where the
            // heading turns.
            if va > 0.0 && vb > 0.0 {
                assert!((vb - va).abs() / (b.time - a.time) <= limits.acceleration + 1e-6);
            }
            travelled += 0.5 * (va + vb) * (b.time - a.time);
            // The plate velocity is the derivative of the plate position.
            let mid = 0.5 * (a.plate_velocity + b.plate_velocity) * (b.time - a.time);
            assert!((b.plate - a.plate - mid).norm() < 1e-5, "{:?}", a.time);
        }
        assert!((travelled - m.plate_travel()).abs() < 1e-5);
    }

    #[test]
    fn a_ticked_law_stops_on_ticks_and_is_no_faster() {
        let m = two_runs();
        let limits = Limits::default();
        let rate = 7.0;
        let exact = TimeLaw::new(&m, &limits);
        let law = TimeLaw::ticked(&m, &limits, rate);
        assert_eq!(law.runs().len(), 2);
        for (a, b) in exact.runs().iter().zip(law.runs()) {
            assert!(b.duration >= a.duration && b.duration < a.duration + 1.0 / rate);
            assert_eq!(b.duration, b.ticks as f64 / rate);
        }
        // At the stop between the runs: the start of the second run.
        let stop = law.runs()[1].first_tick;
        let p = law.at_tick(stop, rate).unwrap();
        assert_eq!((p.segment, p.fraction, p.speed), (2, 0.0, 0.0));
        let end = law.at_tick(law.ticks(), rate).unwrap();
        assert_eq!((end.segment, end.fraction), (2, 1.0));
        // Half way through the first run's ticks the plate is moving.
        assert!(law.at_tick(stop / 2, rate).unwrap().speed > 0.0);
    }

    #[test]
    fn a_maneuver_that_does_not_move_has_one_sample_at_rest() {
        let m = Maneuver::ball(1.0, Configuration::identity(), vec![]);
        let tr = Trajectory::new(&m, &Limits::default());
        let times: Vec<f64> = tr.times(100.0).collect();
        assert_eq!(times, vec![0.0]);
        assert_eq!(tr.sample(0.0).configuration, m.start);
    }
}
