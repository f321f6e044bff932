//! The disturbed plant (docs/MATH.md §12): for a commanded upper-plate
//! velocity `u` relative to the lower plate, the true ball's centre moves at
//! `v = (1 − slip)·u/2` and turns at
//! `ω = e_z × v / r_true + spin·(|v|/r_true)·e_z`, `r_true = r·(1 + radius_error)`.
//! With no disturbance this is the project's rolling (docs/MATH.md §1:
//! `v = V_plate/2`, `ω = e_z × v / r`), so the nominal model is the same
//! function with the parameters zero.
//!
//! A command is held constant over each control period, so `v` and `ω`
//! are constant there and the motion is exact: `p += v·dt`,
//! `q ← exp_q(dt·ω) ⊗ q`. [`resimulate`] is the rule by which anyone can
//! replay a trial's printed commands.

use crate::config::Configuration;
use crate::numeric::sinc;
use crate::rolling::Segment;
use nalgebra::{UnitQuaternion, Vector2, Vector3};

/// The plant's parameters: what the world is, as against the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plant {
    /// The radius the planner was given, world units.
    pub radius: f64,
    /// Fraction of the commanded motion lost.
    pub slip: f64,
    /// Spin about the vertical per rolling rate.
    pub spin: f64,
    /// Relative error of the radius.
    pub radius_error: f64,
}

/// The constant motion of one control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Centre velocity, world units/s.
    pub velocity: Vector2<f64>,
    /// Angular velocity, world frame, rad/s.
    pub omega: Vector3<f64>,
}

impl Plant {
    /// The nominal model: the ball of `radius`, rolling as planned.
    pub fn nominal(radius: f64) -> Self {
        Self {
            radius,
            slip: 0.0,
            spin: 0.0,
            radius_error: 0.0,
        }
    }

    /// The radius the ball rolls with, `r·(1 + radius_error)`.
    pub fn rolling_radius(&self) -> f64 {
        self.radius * (1.0 + self.radius_error)
    }

    /// The ball's motion under the upper-plate velocity `u` (relative to
    /// the lower plate).
    pub fn motion(&self, u: Vector2<f64>) -> Motion {
        let r = self.rolling_radius();
        let velocity = u * ((1.0 - self.slip) * 0.5);
        let speed = velocity.norm();
        // e_z × v = (−v_y, v_x, 0) (docs/MATH.md §1), plus the spin.
        let omega = Vector3::new(-velocity.y / r, velocity.x / r, self.spin * speed / r);
        Motion { velocity, omega }
    }
}

impl Plant {
    /// The configuration after the centre has followed `seg` (centre
    /// velocity `Rot(k t)·v₀`) for time `t` from `c`, the ball rolling as
    /// this plant makes it: the executor's closed form (docs/MATH.md §5)
    /// with the rolling radius and the spin. In the frame that turns with
    /// the velocity the angular velocity is constant,
    /// `ω₀ − k e_z` with `ω₀ = (−v₀y, v₀x, spin·|v₀|)/r_true`.
    pub fn roll(&self, seg: &Segment, c: &Configuration, t: f64) -> Configuration {
        let r = self.rolling_radius();
        let (v0, k) = (seg.velocity, seg.turn_rate);
        let kt = k * t;
        let half = 0.5 * kt;
        let jv0 = Vector2::new(-v0.y, v0.x);
        let dc = v0 * (t * sinc(kt)) + jv0 * (t * half * sinc(half) * sinc(half));
        let omega0 = Vector3::new(-v0.y / r, v0.x / r, self.spin * v0.norm() / r);
        let body_turn = UnitQuaternion::from_scaled_axis((omega0 - Vector3::z() * k) * t);
        let frame_turn = UnitQuaternion::from_scaled_axis(Vector3::z() * kt);
        Configuration {
            position: c.position + dc,
            orientation: frame_turn * body_turn * c.orientation,
        }
    }
}

impl Motion {
    /// The configuration after holding this motion for `dt` from `c`.
    pub fn advance(&self, c: &Configuration, dt: f64) -> Configuration {
        Configuration {
            position: c.position + self.velocity * dt,
            orientation: UnitQuaternion::from_scaled_axis(self.omega * dt) * c.orientation,
        }
    }
}

/// One entry of a trial's commands: the upper-plate velocity `u` sent at
/// time `t` and held until the next entry's time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// When it is sent, seconds.
    pub t: f64,
    /// Upper-plate velocity relative to the lower plate, world units/s.
    pub u: Vector2<f64>,
}

/// Replays `commands` on `plant` from `start`: for each entry but the last,
/// `dt = t[k+1] − t[k]` and the motion of `u[k]` held for `dt`
/// ([`Motion::advance`]). The last entry's command is not applied.
pub fn resimulate(plant: &Plant, start: &Configuration, commands: &[Command]) -> Configuration {
    commands.windows(2).fold(*start, |c, w| {
        plant.motion(w[0].u).advance(&c, w[1].t - w[0].t)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rolling::{Maneuver, Segment};
    use nalgebra::Quaternion;

    fn plant() -> Plant {
        Plant {
            radius: 0.8,
            slip: 0.03,
            spin: -0.2,
            radius_error: 0.15,
        }
    }

    /// RK4 of `ṗ = v`, `q̇ = ½ (0, ω) ⊗ q` over `n` steps.
    fn rk4(m: &Motion, c: &Configuration, dt: f64, n: usize) -> Configuration {
        let w = Quaternion::from_parts(0.0, m.omega);
        let f = |q: &Quaternion<f64>| (w * q) * 0.5;
        let h = dt / n as f64;
        let mut q = *c.orientation.quaternion();
        for _ in 0..n {
            let k1 = f(&q);
            let k2 = f(&(q + k1 * (0.5 * h)));
            let k3 = f(&(q + k2 * (0.5 * h)));
            let k4 = f(&(q + k3 * h));
            q += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
        Configuration {
            position: c.position + m.velocity * dt,
            orientation: UnitQuaternion::new_normalize(q),
        }
    }

    #[test]
    fn a_held_command_matches_rk4() {
        let start = Configuration {
            position: Vector2::new(0.3, -1.0),
            orientation: UnitQuaternion::from_scaled_axis(Vector3::new(0.4, -0.2, 1.1)),
        };
        for u in [Vector2::new(1.3, -0.4), Vector2::new(0.0, 2.0)] {
            let m = plant().motion(u);
            let exact = m.advance(&start, 0.7);
            let numeric = rk4(&m, &start, 0.7, 2000);
            assert!(exact.rotation_distance(&numeric) < 1e-12);
            assert!(exact.position_distance(&numeric) < 1e-15);
        }
    }

    #[test]
    fn the_nominal_model_is_the_projects_rolling() {
        // No disturbance: a held command is a straight roll of the executor
        // (docs/MATH.md §1) at half the plate's velocity.
        let u = Vector2::new(0.6, -1.1);
        let start = Configuration {
            position: Vector2::new(1.0, 2.0),
            orientation: UnitQuaternion::from_scaled_axis(Vector3::new(0.1, 0.5, -0.3)),
        };
        let ours = Plant::nominal(0.7).motion(u).advance(&start, 1.9);
        let roll = Maneuver::ball(
            0.7,
            start,
            vec![Segment {
                duration: 1.9,
                velocity: u * 0.5,
                turn_rate: 0.0,
            }],
        )
        .end();
        assert!(ours.position_distance(&roll) < 1e-15);
        assert!(ours.rotation_distance(&roll) < 1e-15);
    }

    #[test]
    fn a_segment_rolled_by_the_plant_is_its_held_commands_in_the_limit() {
        // An arc of the centre, cut into many short chords held in turn.
        let p = plant();
        let seg = Segment {
            duration: 2.0,
            velocity: Vector2::new(0.7, 0.2),
            turn_rate: 0.9,
        };
        let start = Configuration::identity();
        let n = 4000;
        let dt = seg.duration / n as f64;
        let mut c = start;
        for i in 0..n {
            let a = p.roll(&seg, &start, i as f64 * dt).position;
            let b = p.roll(&seg, &start, (i + 1) as f64 * dt).position;
            let u = (b - a) * (2.0 / ((1.0 - p.slip) * dt));
            c = p.motion(u).advance(&c, dt);
        }
        let exact = p.roll(&seg, &start, seg.duration);
        assert!(c.position_distance(&exact) < 1e-12);
        assert!(c.rotation_distance(&exact) < 1e-6);
        // No disturbance: the executor's closed form.
        let m = Maneuver::ball(0.8, start, vec![seg]).end();
        let nominal = Plant::nominal(0.8).roll(&seg, &start, seg.duration);
        assert!(nominal.rotation_distance(&m) < 1e-15 && nominal.position_distance(&m) < 1e-15);
    }

    #[test]
    fn spin_turns_counter_clockwise_and_slip_shortens_the_roll() {
        let p = Plant {
            radius: 1.0,
            slip: 0.1,
            spin: 0.5,
            radius_error: 0.0,
        };
        let m = p.motion(Vector2::new(2.0, 0.0));
        assert!((m.velocity.x - 0.9).abs() < 1e-15);
        assert!((m.omega - Vector3::new(0.0, 0.9, 0.45)).norm() < 1e-15);
    }

    #[test]
    fn resimulation_replays_the_commands_piece_by_piece() {
        let commands = [
            Command {
                t: 0.0,
                u: Vector2::new(1.0, 0.0),
            },
            Command {
                t: 0.25,
                u: Vector2::new(0.0, -3.0),
            },
            Command {
                t: 0.5,
                u: Vector2::zeros(),
            },
        ];
        let p = plant();
        let start = Configuration::identity();
        let by_hand = p
            .motion(commands[1].u)
            .advance(&p.motion(commands[0].u).advance(&start, 0.25), 0.25);
        assert_eq!(resimulate(&p, &start, &commands), by_hand);
    }
}
