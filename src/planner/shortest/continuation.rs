//! Small goals, which the direct search cannot reach from its seeds,
//! reached by continuation: a path of targets from one it can (t = 0) to
//! the real one (t = 1), each solved from the last solution, scaled.
//!
//! Near the start the rolling ball is its nilpotent approximation, with
//! privileged coordinates `u = (x, y, ω_z, ω_y − x, ω_x + y)` (ω the
//! exponential coordinates of the turn) of weights `(1, 1, 2, 3, 3)`: the
//! degrees of the brackets of the growth vector (2, 3, 5). A path scaled by
//! `c` (lengths × c, curvatures ÷ c) ends at `δ_c u = (c u₁, c u₂, c² u₃,
//! c³ u₄, c³ u₅)` up to higher order (checked below), so a shortest path is
//! about as long as the homogeneous size `ρ = max(|u₁|, |u₂|, |u₃|^½,
//! |u₄|^⅓, |u₅|^⅓)`; the trivial path, a minimum of the residual, traps the
//! feasibility search for goals of small `ρ`, and the seeds' rounding
//! errors are larger than such goals. The targets are the goal dilated up
//! to size [`SMALL`], then back down; each path is the last one scaled.

use super::arcs::{Target, FIRST, LENGTH};
use super::optimize::{minimise_from, restored, Optimum};
use super::Z;
use crate::numeric::{cbrt, powf};
use crate::so3::{exp_and_left_jacobian, log};
use nalgebra::{Vector2, Vector3};

/// Goals of homogeneous size below this are reached by continuation (the
/// direct search is reliable above about 0.05).
pub(super) const SMALL: f64 = 0.3;

/// The dilations that connect a small goal to one of size [`SMALL`].
#[derive(Debug, Clone, Copy)]
pub(super) struct Homotopy {
    /// The goal's privileged coordinates.
    u: [f64; 5],
    /// Its homogeneous size.
    size: f64,
}

impl Homotopy {
    /// The continuation a target needs, if it is small.
    pub(super) fn for_target(target: &Target) -> Option<Homotopy> {
        let w = log(&target.turn);
        let o = target.offset;
        let u = [o.x, o.y, w.z, w.y - o.x, w.x + o.y];
        let size = u[0]
            .abs()
            .max(u[1].abs())
            .max(u[2].abs().sqrt())
            .max(cbrt(u[3].abs()))
            .max(cbrt(u[4].abs()));
        (size < SMALL && size > 0.0 && target.lead == 0.0).then_some(Homotopy { u, size })
    }

    /// The target at `t` ∈ [0, 1]: the goal dilated by `scale(t)`.
    pub(super) fn at(&self, t: f64) -> Target {
        let u = self.u;
        let c = self.scale(t);
        let (c2, c3) = (c * c, c * c * c);
        let (x, y) = (u[0] * c, u[1] * c);
        let w = Vector3::new(u[4] * c3 - y, u[3] * c3 + x, u[2] * c2);
        Target::new(Vector2::new(x, y), exp_and_left_jacobian(&w).0)
    }

    /// The dilation at `t`: from `SMALL/size` at 0 to 1 at 1, geometrically.
    fn scale(&self, t: f64) -> f64 {
        powf(SMALL / self.size, 1.0 - t)
    }

    /// A warm start at `to` from the solution `z` at `from`: the same
    /// heading profile, scaled with the dilation.
    fn stretch(&self, z: &[f64], from: f64, to: f64) -> Z {
        let length = z[LENGTH];
        let scaled = length * self.scale(to) / self.scale(from);
        let mut out = vec![z[0], scaled];
        out.extend(z[FIRST..].iter().map(|k| k * length / scaled));
        out
    }
}

/// Most continuation steps tried (accepted or halved).
const MAX_STEPS: usize = 200;
/// Smallest step in `t` before the continuation gives up.
const MIN_STEP: f64 = 1.0 / 4096.0;

/// Follows the homotopy from a solution at `t = 0` to `t = 1`, each step
/// made feasible and brought to a local minimum (loosely; tightly at the
/// end), the step grown after a success and halved after a failure.
pub(super) fn follow(homotopy: &Homotopy, start: Optimum) -> Option<Optimum> {
    let mut found = start;
    let (mut t, mut dt) = (0.0f64, 0.25f64);
    let mut iterations = found.iterations;
    for _ in 0..MAX_STEPS {
        let next = (t + dt).min(1.0);
        let last = next >= 1.0;
        let target = homotopy.at(next);
        let mut z = homotopy.stretch(&found.z, t, next);
        let step = restored(&mut z, &target, 40).and_then(|jacobian| {
            if last {
                minimise_from(z, Some(jacobian), &target, 40, 1e-9)
            } else {
                minimise_from(z, Some(jacobian), &target, 20, 1e-6)
            }
        });
        match step {
            Some(s) => {
                iterations += s.iterations;
                found = s;
                t = next;
                if last {
                    found.iterations = iterations;
                    return Some(found);
                }
                dt *= 1.5;
            }
            None => {
                dt *= 0.5;
                if dt < MIN_STEP {
                    return None;
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::super::arcs::residual;
    use super::*;
    use nalgebra::Matrix3;

    /// The dilation the small-goal continuation relies on: a path scaled
    /// by `c` ends at `δ_c u`, the weights (1, 1, 2, 3, 3) exact to leading
    /// order (no weight-2 term hides in the weight-3 coordinates).
    #[test]
    fn privileged_coordinates_scale_with_their_weights() {
        let shape = [0.3, -1.2, 2.0, 0.7, -0.4, 1.5, -2.2, 0.9];
        let at = |c: f64| {
            let mut z = vec![0.4, c];
            z.extend(shape.iter().map(|k| k / c));
            let r = residual(&z, &Target::new(Vector2::zeros(), Matrix3::identity()));
            [
                r[0] / c,
                r[1] / c,
                r[4] / (c * c),
                (r[3] - r[0]) / (c * c * c),
                (r[2] + r[1]) / (c * c * c),
            ]
        };
        let (a, b) = (at(1e-2), at(1e-3));
        for i in 0..5 {
            assert!(
                (a[i] - b[i]).abs() <= 1e-3 * a[i].abs().max(1e-3),
                "coordinate {i}: {} vs {}",
                a[i],
                b[i]
            );
        }
        assert!(
            a[3].abs() > 1e-4 && a[4].abs() > 1e-4,
            "the weight-3 coordinates are not degenerate here"
        );
    }
}
