//! Executing plans on a disturbed plant (docs/MATH.md §12): the plant whose
//! true radius, slip and spin differ from the model (`plant`), the sensors
//! (`sensors`), the state estimate (`estimator`), a plan under way at the
//! control rate with its refinement and warm-started re-plans (`course`,
//! `refine`), and the controllers that run a trial (`control`): open loop,
//! contact tracking, and re-planning from the estimate.
//!
//! Everything is deterministic for a request: each trial draws from
//! SplitMix64 streams of its own seed, and trials run on any number of
//! threads give the same results.

mod control;
mod course;
mod estimator;
mod options;
mod plant;
mod refine;
mod sensors;

pub use control::{run_trial, Recording, Trial, DEADBAND};
pub use course::tick_time;
pub use estimator::{POSITION_PROCESS, ROTATION_PROCESS};
pub use options::{
    trial_seed, validate, ControllerKind, ControllerOptions, Disturbance, DisturbanceSpec, Draw,
    SimError, SimRequest, DEFAULT_CONTACT_RATE, DEFAULT_DWELL, DEFAULT_GAIN,
    DEFAULT_MAX_CORRECTIONS, DEFAULT_RATE, DEFAULT_SETTLE, MAX_CORRECTIONS, MAX_RATE, MAX_SECONDS,
    MAX_TICKS, MAX_TRIALS,
};
pub use plant::{resimulate, Command, Motion, Plant};

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Runs `jobs` (a request and a trial index each) on `threads` threads
/// (1: on this one); results come in the order of `jobs` whatever the
/// thread count. Trials keep no states.
pub fn run_trials(jobs: &[(&SimRequest, u64)], threads: usize) -> Vec<Result<Trial, SimError>> {
    let threads = threads.clamp(1, jobs.len().max(1));
    if threads == 1 {
        return jobs.iter().map(|(r, t)| run_trial(r, *t, false)).collect();
    }
    let next = AtomicUsize::new(0);
    let done: Mutex<Vec<(usize, Result<Trial, SimError>)>> = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some((r, t)) = jobs.get(i) else {
                    break;
                };
                let result = run_trial(r, *t, false);
                if let Ok(mut d) = done.lock() {
                    d.push((i, result));
                }
            });
        }
    });
    let mut done = done.into_inner().unwrap_or_default();
    done.sort_by_key(|(i, _)| *i);
    done.into_iter().map(|(_, r)| r).collect()
}

/// Median, 95th percentile and maximum of a list.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Stats {
    /// The median.
    pub median: f64,
    /// The 95th percentile.
    pub p95: f64,
    /// The largest.
    pub max: f64,
}

impl Stats {
    /// The statistics of `values` (the sample at `round((n − 1)·q)` of the
    /// sorted list, as `plateball bench` reports; NaN if empty).
    pub fn of(values: &[f64]) -> Self {
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let at = |q: f64| {
            if v.is_empty() {
                f64::NAN
            } else {
                v[((v.len() - 1) as f64 * q).round() as usize]
            }
        };
        Self {
            median: at(0.5),
            p95: at(0.95),
            max: at(1.0),
        }
    }
}
