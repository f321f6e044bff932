//! The state estimate of the closed-loop controllers (docs/MATH.md §12(d)):
//! an error-state Kalman filter on R² × SO(3), augmented by the plant's
//! three parameters in the form the motion depends on them,
//!
//! * `s`, the slip: `v = (1 − s)·u/2`;
//! * `g = (1 − slip)/(1 + radius_error)`, the rolling gain: the horizontal
//!   angular velocity is `g·ω₀`, `ω₀ = e_z × (u/2) / r` the nominal one;
//! * `c = spin·g`, the spin gain: the vertical angular velocity is `c·|ω₀|`.
//!
//! Between readings it integrates the commanded motion with the model of
//! the current parameters, which start at the nominal ones (`s = 0, g = 1,
//! c = 0`); a contact reading corrects the position (and through their
//! correlation the slip), an orientation reading the orientation (and the
//! rolling and spin gains). Without an orientation sensor `g` and `c` are
//! unobservable and stay nominal: the orientation is the nominal model's
//! integral of the commands.

use super::plant::Plant;
use crate::config::Configuration;
use crate::so3::exp_and_left_jacobian;
use nalgebra::{SMatrix, SVector, UnitQuaternion, Vector2, Vector3};

type Matrix8 = SMatrix<f64, 8, 8>;
type Vector8 = SVector<f64, 8>;

/// Prior standard deviation of the slip.
pub const SLIP_PRIOR: f64 = 0.05;
/// Prior standard deviation of the rolling gain.
pub const GAIN_PRIOR: f64 = 0.15;
/// Prior standard deviation of the spin gain.
pub const SPIN_PRIOR: f64 = 0.05;
/// Process noise of the position per unit of commanded displacement.
pub const POSITION_PROCESS: f64 = 0.005;
/// Process noise of the orientation per radian of commanded rolling.
pub const ROTATION_PROCESS: f64 = 0.005;
/// Smallest measurement variance (radii² and rad²): keeps the filter
/// regular when a sensor is perfect.
const FLOOR: f64 = 1e-24;

/// The estimate: configuration, parameters and their joint covariance
/// (order: position x, y; rotation error x, y, z (world frame); s, g, c).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The time the estimate is for, seconds.
    pub time: f64,
    /// The estimated configuration.
    pub configuration: Configuration,
    radius: f64,
    slip: f64,
    gain: f64,
    spin: f64,
    cov: Matrix8,
}

impl Estimate {
    /// The estimate at time 0 of a ball of nominal radius `radius` placed
    /// at `start` (known exactly), its parameters nominal.
    pub fn new(start: Configuration, radius: f64) -> Self {
        let mut cov = Matrix8::zeros();
        cov[(5, 5)] = SLIP_PRIOR * SLIP_PRIOR;
        cov[(6, 6)] = GAIN_PRIOR * GAIN_PRIOR;
        cov[(7, 7)] = SPIN_PRIOR * SPIN_PRIOR;
        Self {
            time: 0.0,
            configuration: start,
            radius,
            slip: 0.0,
            gain: 1.0,
            spin: 0.0,
            cov,
        }
    }

    /// The plant the estimate believes in.
    pub fn model(&self) -> Plant {
        Plant {
            radius: self.radius,
            slip: self.slip,
            radius_error: (1.0 - self.slip) / self.gain - 1.0,
            spin: self.spin / self.gain,
        }
    }

    /// Variance of each coordinate of the position, world units².
    pub fn position_variance(&self) -> f64 {
        0.5 * (self.cov[(0, 0)] + self.cov[(1, 1)])
    }

    /// Variance of each component of the orientation error, rad².
    pub fn rotation_variance(&self) -> f64 {
        (self.cov[(2, 2)] + self.cov[(3, 3)] + self.cov[(4, 4)]) / 3.0
    }

    /// Carries the estimate to time `t` under the command `u`.
    // Not inlined: the 8×8 products unroll to kilobytes of code at each
    // call site, which the wasm module would carry several times over.
    #[inline(never)]
    pub fn predict(&mut self, u: Vector2<f64>, t: f64) {
        let dt = t - self.time;
        if dt <= 0.0 {
            return;
        }
        let m = self.model().motion(u);
        let nominal = Plant::nominal(self.radius).motion(u).omega;
        let rolled = nominal.norm();
        self.configuration = m.advance(&self.configuration, dt);
        // The error's dynamics over dt: the position drifts with the slip's
        // error, the rotation error is carried by the motion and grows with
        // the gains' errors (docs/MATH.md §12(d)).
        let (e, _) = exp_and_left_jacobian(&(m.omega * dt));
        let mut f = Matrix8::identity();
        f[(0, 5)] = -0.5 * u.x * dt;
        f[(1, 5)] = -0.5 * u.y * dt;
        f.fixed_view_mut::<3, 3>(2, 2).copy_from(&e);
        for i in 0..3 {
            f[(2 + i, 6)] = nominal[i] * dt;
        }
        f[(4, 7)] = rolled * dt;
        self.cov = f * self.cov * f.transpose();
        let step = POSITION_PROCESS * m.velocity.norm() * dt;
        let turn = ROTATION_PROCESS * rolled * dt;
        for i in 0..2 {
            self.cov[(i, i)] += step * step;
        }
        for i in 2..5 {
            self.cov[(i, i)] += turn * turn;
        }
        self.time = t;
    }

    /// Applies the correction `dx` of the error state.
    fn correct(&mut self, dx: &Vector8) {
        self.configuration.position += Vector2::new(dx[0], dx[1]);
        let w = Vector3::new(dx[2], dx[3], dx[4]);
        self.configuration.orientation =
            UnitQuaternion::from_scaled_axis(w) * self.configuration.orientation;
        // Kept where the plant is physical: the model must stay a plant.
        self.slip = (self.slip + dx[5]).clamp(-0.5, 0.5);
        self.gain = (self.gain + dx[6]).clamp(0.25, 4.0);
        self.spin = (self.spin + dx[7]).clamp(-1.0, 1.0);
    }

    /// The Kalman update of a reading of rows `at..at + N` of the error
    /// state, innovation `z`, noise variance `var` per component.
    #[inline(never)]
    fn update<const N: usize>(&mut self, at: usize, z: SVector<f64, N>, var: f64) {
        let mut h = SMatrix::<f64, N, 8>::zeros();
        for i in 0..N {
            h[(i, at + i)] = 1.0;
        }
        let noise = SMatrix::<f64, N, N>::identity() * var.max(FLOOR);
        let s = h * self.cov * h.transpose() + noise;
        let Some(inv) = s.try_inverse() else {
            return;
        };
        let k = self.cov * h.transpose() * inv;
        self.correct(&(k * z));
        // Joseph form: stays symmetric and positive.
        let a = Matrix8::identity() - k * h;
        self.cov = a * self.cov * a.transpose() + k * noise * k.transpose();
    }

    /// Corrects by a contact reading `y` of noise `sigma` per coordinate.
    pub fn contact(&mut self, y: Vector2<f64>, sigma: f64) {
        let z = y - self.configuration.position;
        self.update::<2>(0, z, sigma * sigma);
    }

    /// Corrects by an orientation reading `y` whose error angle has
    /// standard deviation `sigma` (so `σ²/3` per component).
    pub fn orientation(&mut self, y: UnitQuaternion<f64>, sigma: f64) {
        let z = (y * self.configuration.orientation.inverse()).scaled_axis();
        self.update::<3>(2, z, sigma * sigma / 3.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::SplitMix64;
    use crate::sim::sensors::gaussian;

    #[test]
    fn perfect_sensors_are_believed_and_the_model_starts_nominal() {
        let mut e = Estimate::new(Configuration::identity(), 1.0);
        assert_eq!(e.model(), Plant::nominal(1.0));
        e.predict(Vector2::new(2.0, 0.0), 0.5);
        assert!((e.configuration.position - Vector2::new(0.5, 0.0)).norm() < 1e-15);
        let turned = UnitQuaternion::from_scaled_axis(Vector3::y() * 0.5);
        assert!(e.configuration.orientation.angle_to(&turned) < 1e-15);
        let truth = UnitQuaternion::from_scaled_axis(Vector3::new(0.2, 0.1, 0.0));
        e.orientation(truth, 0.0);
        assert!(e.configuration.orientation.angle_to(&truth) < 1e-12);
        e.contact(Vector2::new(0.4, 0.1), 0.0);
        assert!((e.configuration.position - Vector2::new(0.4, 0.1)).norm() < 1e-12);
    }

    #[test]
    fn the_filter_learns_the_plant_from_noisy_readings() {
        // Roll back and forth in a square under a plant with all three
        // parameters off; both sensors noisy.
        let truth_plant = Plant {
            radius: 1.0,
            slip: 0.03,
            spin: 0.05,
            radius_error: 0.1,
        };
        let mut rng = SplitMix64(5);
        let mut x = Configuration::identity();
        let mut e = Estimate::new(x, 1.0);
        let (dt, sigma_p, sigma_r) = (0.01, 0.005, 0.0175);
        for k in 0..4000usize {
            let side = (k / 250) % 4;
            let u = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)][side];
            let u = Vector2::new(u.0, u.1);
            x = truth_plant.motion(u).advance(&x, dt);
            let t = (k + 1) as f64 * dt;
            e.predict(u, t);
            let noise = Vector2::new(gaussian(&mut rng), gaussian(&mut rng)) * sigma_p;
            e.contact(x.position + noise, sigma_p);
            if k % 10 == 9 {
                let w = Vector3::new(gaussian(&mut rng), gaussian(&mut rng), gaussian(&mut rng));
                let y =
                    UnitQuaternion::from_scaled_axis(w * (sigma_r / 3f64.sqrt())) * x.orientation;
                e.orientation(y, sigma_r);
            }
        }
        let m = e.model();
        let g = (1.0 - 0.03) / 1.1;
        assert!((m.slip - 0.03).abs() < 0.005, "slip {}", m.slip);
        assert!(((1.0 - m.slip) / (1.0 + m.radius_error) - g).abs() < 0.005);
        assert!((m.spin - 0.05).abs() < 0.01, "spin {}", m.spin);
        assert!(e.configuration.rotation_distance(&x) < 0.01);
    }
}
