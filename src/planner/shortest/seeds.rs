//! Starting paths at the coarsest level, each in a different basin.

use super::arcs::Target;
use super::{COARSE, Z};
use crate::numeric::{atan2, sin_cos, sinc, wrap};
use crate::rolling::Maneuver;
use nalgebra::Vector2;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// The alternating plan's path with its corners rounded over one arc; a
/// straight roll towards the goal; circular arcs through the goal turning
/// by ±π/2, ±π and ±3π/2 (a shortest path bends to one side or the other,
/// and by how much decides which minimum Newton finds); and for goals
/// within a radius of the start, loops of radius ½ and 1 each way (a loop
/// is the cheapest way to turn the ball in place, docs/MATH.md §7(a)).
///
/// After a straight lead (far goals) the arcs must start along it: the
/// seeds are then the alternating plan from the lead's end, rounded, and a
/// straight roll on.
pub(super) fn seeds(reference: &Maneuver, target: &Target, r: f64) -> Vec<Z> {
    let mut out = vec![];
    let d = target.offset.norm();
    let toward = if d > 1e-12 {
        atan2(target.offset.y, target.offset.x)
    } else {
        0.0
    };
    if target.lead > 0.0 {
        let (s, c) = sin_cos(toward);
        let rest = target.offset - Vector2::new(c, s) * target.lead;
        out.extend(rounded(reference, r, Some(toward)));
        out.push(constant(toward, rest.norm().max(1.0), 0.0));
        return out;
    }
    if let Some(z) = rounded(reference, r, None) {
        out.push(z);
    }
    if d > 1e-9 {
        out.push(constant(toward, d, 0.0));
        for turn in [FRAC_PI_2, PI, 1.5 * PI] {
            for turn in [turn, -turn] {
                // A chord d under an arc turning by `turn`: L = d / sinc(turn/2).
                let length = d / sinc(0.5 * turn);
                out.push(constant(toward - 0.5 * turn, length.max(0.5), turn));
            }
        }
    }
    if d < 1.0 {
        for radius in [0.5, 1.0] {
            for turn in [TAU, -TAU] {
                out.push(constant(toward, TAU * radius, turn));
            }
        }
    }
    out
}

/// A coarse path of constant curvature: `length` radii turning by `turn`.
pub(super) fn constant(heading: f64, length: f64, turn: f64) -> Z {
    let mut z = vec![heading, length];
    z.extend(std::iter::repeat_n(turn / length, COARSE));
    z
}

/// The alternating plan's path as a coarse G1 path: the heading `θ(s)`
/// sampled at the arcs' ends (its corners fall inside an arc, so they are
/// rounded over it), from `start` if given (a corner there too).
fn rounded(reference: &Maneuver, r: f64, start: Option<f64>) -> Option<Z> {
    let mut heading = None::<f64>;
    let mut pieces = vec![];
    for s in &reference.segments {
        let len = s.length() / r;
        if len <= 0.0 {
            continue;
        }
        let start = atan2(s.velocity.y, s.velocity.x);
        // Unwrap so that a corner turns the short way.
        let start = match heading {
            Some(h) => h + wrap(start - h),
            None => start,
        };
        let turn = s.turn_rate * s.duration;
        pieces.push((start, len, turn));
        heading = Some(start + turn);
    }
    let total: f64 = pieces.iter().map(|p| p.1).sum();
    if total <= 0.0 {
        return None;
    }
    let h = total / COARSE as f64;
    // Heading at arc length s (after any corner at s).
    let heading_at = |s: f64| {
        let mut acc = 0.0;
        for &(start, len, turn) in &pieces {
            if s <= acc + len {
                return start + turn * ((s - acc) / len).clamp(0.0, 1.0);
            }
            acc += len;
        }
        pieces.last().map_or(0.0, |&(a, _, t)| a + t)
    };
    let theta0 = match start {
        Some(s) => pieces[0].0 + wrap(s - pieces[0].0),
        None => pieces[0].0,
    };
    let mut z = vec![theta0, total];
    let mut previous = theta0;
    for i in 1..=COARSE {
        let next = heading_at(i as f64 * h);
        z.push((next - previous) / h);
        previous = next;
    }
    Some(z)
}
