//! Commands that reach the goal exactly in the controller's model
//! (docs/MATH.md §12(b)). A piecewise-constant command rolls the ball along a
//! straight chord, so the chords of a plan's arcs end a little off its goal
//! (the holonomy of each thin chord–arc loop, of order `κh³/r²` per period).
//! Gauss–Newton on the commands removes it: the smallest change, weighted by
//! each command's own size (so the plate still rests where it rested), that
//! zeroes the five boundary residuals. Two or three steps reach 1e-13.

use super::plant::Plant;
use crate::config::Configuration;
use crate::so3::{exp_and_left_jacobian, left_jacobian_inverse};
use nalgebra::{Matrix2, Matrix3, Matrix3x2, SMatrix, SVector, Vector2, Vector3};

type Matrix5 = SMatrix<f64, 5, 5>;
type Block = SMatrix<f64, 5, 2>;
type Vector5 = SVector<f64, 5>;

/// Residual (radii and rad) below which commands are left as they are.
pub const REFINED: f64 = 1e-13;
/// Most Gauss–Newton steps.
const MAX_STEPS: usize = 6;

/// The nominal states at every tick under `commands` held for `dts`
/// (`states[0] = start`).
pub fn nominal_states(
    model: &Plant,
    start: &Configuration,
    commands: &[Vector2<f64>],
    dts: &[f64],
) -> Vec<Configuration> {
    let mut out = Vec::with_capacity(commands.len() + 1);
    let mut c = *start;
    out.push(c);
    for (u, &dt) in commands.iter().zip(dts) {
        c = model.motion(*u).advance(&c, dt);
        out.push(c);
    }
    out
}

/// `[(goal − end)/r; log(R_goal R_endᵀ)]`: position in radii, rotation as a
/// world-frame rotation vector.
pub fn residual(goal: &Configuration, end: &Configuration, radius: f64) -> Vector5 {
    let p = (goal.position - end.position) / radius;
    let w = (goal.orientation * end.orientation.inverse()).scaled_axis();
    Vector5::new(p.x, p.y, w.x, w.y, w.z)
}

/// Refines `commands` in place so that `model` goes from `start` to
/// `goal`; returns the model's states under the refined commands. If the
/// steps stall (a degenerate plan), the best commands found are kept.
/// Residuals are in units of the model's nominal radius.
pub fn refine(
    model: &Plant,
    start: &Configuration,
    goal: &Configuration,
    commands: &mut [Vector2<f64>],
    dts: &[f64],
) -> Vec<Configuration> {
    let radius = model.radius;
    let largest = commands.iter().fold(0.0f64, |m, u| m.max(u.norm()));
    let mut states = nominal_states(model, start, commands, dts);
    if largest == 0.0 {
        return states;
    }
    let weights: Vec<f64> = commands.iter().map(|u| u.norm() / largest).collect();
    let mut blocks = vec![Block::zeros(); commands.len()];
    // v = (1 − s)·u/2 and ω = (−v_y, v_x, spin·|v|)/r_true.
    let moved = (1.0 - model.slip) * 0.5;
    let r_true = model.rolling_radius();
    for _ in 0..MAX_STEPS {
        let end = states[states.len() - 1];
        let f = residual(goal, &end, radius);
        if f.amax() <= REFINED {
            break;
        }
        let w_end: Vector3<f64> = f.fixed_rows::<3>(2).into_owned();
        let jr_inv = left_jacobian_inverse(&-w_end);
        let mut after = Matrix3::identity();
        let mut normal = Matrix5::zeros();
        for k in (0..commands.len()).rev() {
            let m = model.motion(commands[k]);
            let (e, jl) = exp_and_left_jacobian(&(m.omega * dts[k]));
            let speed = m.velocity.norm();
            let (hx, hy) = if speed > 0.0 {
                (m.velocity.x / speed, m.velocity.y / speed)
            } else {
                (0.0, 0.0)
            };
            let turn = Matrix3x2::new(0.0, -1.0, 1.0, 0.0, model.spin * hx, model.spin * hy)
                * (moved / r_true);
            let rot = -(jr_inv * after * jl * turn * dts[k]);
            let mut b = Block::zeros();
            b.fixed_view_mut::<2, 2>(0, 0)
                .copy_from(&(Matrix2::identity() * (-moved * dts[k] / radius)));
            b.fixed_view_mut::<3, 2>(2, 0).copy_from(&rot);
            normal += b * b.transpose() * weights[k];
            blocks[k] = b;
            after *= e;
        }
        let damping = 1e-14 * (1.0 + normal.trace());
        let Some(chol) = (normal + Matrix5::identity() * damping).cholesky() else {
            break;
        };
        let lambda = chol.solve(&f);
        let previous: Vec<Vector2<f64>> = commands.to_vec();
        for (k, u) in commands.iter_mut().enumerate() {
            *u -= blocks[k].transpose() * lambda * weights[k];
        }
        let trial = nominal_states(model, start, commands, dts);
        if residual(goal, &trial[trial.len() - 1], radius).amax() >= f.amax() {
            commands.copy_from_slice(&previous);
            break;
        }
        states = trial;
    }
    states
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::sin_cos;

    #[test]
    fn chords_of_an_arc_are_refined_onto_its_end() {
        // A quarter circle of the centre, radius 1.5, sampled by 40 chords
        // (plate velocity = twice the chord over each period).
        let (r, a, n) = (0.9, 1.5, 40usize);
        let dts = vec![0.05; n];
        let point = |i: usize| {
            let (s, c) = sin_cos(std::f64::consts::FRAC_PI_2 * i as f64 / n as f64);
            Vector2::new(a * s, a * (1.0 - c))
        };
        let mut commands: Vec<_> = (0..n)
            .map(|i| (point(i + 1) - point(i)) * (2.0 / dts[i]))
            .collect();
        let start = Configuration::identity();
        // The arc's own end by the executor.
        let speed = a * std::f64::consts::FRAC_PI_2 / (0.05 * n as f64);
        let goal = crate::rolling::Maneuver::ball(
            r,
            start,
            vec![crate::rolling::Segment {
                duration: 0.05 * n as f64,
                velocity: Vector2::new(speed, 0.0),
                turn_rate: speed / a,
            }],
        )
        .end();
        let model = Plant::nominal(r);
        let chords = nominal_states(&model, &start, &commands, &dts);
        let before = residual(&goal, &chords[n], r).amax();
        assert!(before > 1e-6, "{before}");
        let states = refine(&model, &start, &goal, &mut commands, &dts);
        assert!(residual(&goal, &states[n], r).amax() <= REFINED);
        assert_eq!(states, nominal_states(&model, &start, &commands, &dts));
    }

    #[test]
    fn a_plate_at_rest_stays_at_rest() {
        let dts = vec![0.1; 6];
        let mut commands = vec![
            Vector2::new(1.0, 0.0),
            Vector2::new(1.0, 0.0),
            Vector2::zeros(),
            Vector2::new(0.0, 1.0),
            Vector2::new(0.0, 1.0),
            Vector2::new(-0.5, 0.5),
        ];
        let start = Configuration::identity();
        let model = Plant {
            radius: 1.0,
            slip: 0.1,
            spin: 0.3,
            radius_error: -0.2,
        };
        // A goal a little off where the commands lead, but reachable by
        // commands of the same pattern.
        let nudged: Vec<_> = commands
            .iter()
            .enumerate()
            .map(|(k, u)| u * (1.0 + 0.01 * k as f64) + Vector2::new(0.0, 0.003) * u.norm())
            .collect();
        let goal = nominal_states(&model, &start, &nudged, &dts)[6];
        let states = refine(&model, &start, &goal, &mut commands, &dts);
        assert_eq!(commands[2], Vector2::zeros());
        assert!(residual(&goal, &states[6], 1.0).amax() <= REFINED);
    }
}
