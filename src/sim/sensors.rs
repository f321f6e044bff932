//! The sensors of docs/MATH.md §12: a tactile sensor that reads the contact
//! point on the lower plate with Gaussian noise, and an optional
//! orientation sensor (a camera) whose reading is the true orientation
//! turned by a Gaussian angle about a uniformly random axis. Each samples at
//! its own rate, at the instants `j / rate`, from its own seeded stream.

use super::options::Disturbance;
use crate::config::Configuration;
use crate::numeric::{cos, ln, sin_cos, SplitMix64};
use nalgebra::{UnitQuaternion, Vector2, Vector3};
use std::f64::consts::TAU;

/// A standard normal deviate by Box–Muller (one per two uniforms).
pub fn gaussian(rng: &mut SplitMix64) -> f64 {
    let u1 = 1.0 - rng.next_f64(); // in (0, 1]: the logarithm is finite
    let u2 = rng.next_f64();
    (-2.0 * ln(u1)).sqrt() * cos(TAU * u2)
}

/// A direction uniform on the unit sphere (Archimedes: `z` uniform).
pub fn unit_vector(rng: &mut SplitMix64) -> Vector3<f64> {
    let z = 2.0 * rng.next_f64() - 1.0;
    let (s, c) = sin_cos(TAU * rng.next_f64());
    let rho = (1.0 - z * z).max(0.0).sqrt();
    Vector3::new(rho * c, rho * s, z)
}

/// What a sensor read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reading {
    /// The contact point on the lower plate.
    Contact(Vector2<f64>),
    /// The orientation.
    Orientation(UnitQuaternion<f64>),
}

/// One sensor: its rate, noise, stream, and the index of its next reading.
#[derive(Debug, Clone)]
struct Sensor {
    rate: f64,
    noise: f64,
    next: u64,
    rng: SplitMix64,
}

impl Sensor {
    fn next_time(&self) -> f64 {
        self.next as f64 / self.rate
    }
}

/// Both sensors of a trial.
#[derive(Debug, Clone)]
pub struct Sensors {
    contact: Sensor,
    camera: Option<Sensor>,
}

impl Sensors {
    /// The sensors of `d`, drawing their noise from `contact` and `camera`.
    pub fn new(d: &Disturbance, contact: SplitMix64, camera: SplitMix64) -> Self {
        Self {
            contact: Sensor {
                rate: d.contact_rate,
                noise: d.contact_noise,
                next: 0,
                rng: contact,
            },
            camera: (d.orientation_rate > 0.0).then_some(Sensor {
                rate: d.orientation_rate,
                noise: d.orientation_noise,
                next: 0,
                rng: camera,
            }),
        }
    }

    /// Whether there is an orientation sensor.
    pub fn has_camera(&self) -> bool {
        self.camera.is_some()
    }

    /// The time of the next reading of either sensor, if it is at most
    /// `until` (the contact sensor first at equal times).
    pub fn next_before(&self, until: f64) -> Option<f64> {
        let a = self.contact.next_time();
        let b = self
            .camera
            .as_ref()
            .map_or(f64::INFINITY, Sensor::next_time);
        let t = a.min(b);
        (t <= until).then_some(t)
    }

    /// The reading due at `t` (from [`Sensors::next_before`]) of the true
    /// state `truth` at that instant.
    pub fn read(&mut self, t: f64, truth: &Configuration) -> Reading {
        if self.contact.next_time() <= t {
            let s = &mut self.contact;
            s.next += 1;
            let noise = if s.noise > 0.0 {
                Vector2::new(gaussian(&mut s.rng), gaussian(&mut s.rng)) * s.noise
            } else {
                Vector2::zeros()
            };
            return Reading::Contact(truth.position + noise);
        }
        let Some(s) = self.camera.as_mut() else {
            return Reading::Contact(truth.position);
        };
        s.next += 1;
        if s.noise == 0.0 {
            return Reading::Orientation(truth.orientation);
        }
        let angle = s.noise * gaussian(&mut s.rng);
        let axis = unit_vector(&mut s.rng);
        Reading::Orientation(UnitQuaternion::from_scaled_axis(axis * angle) * truth.orientation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_has_unit_variance_and_axes_cover_the_sphere() {
        let mut rng = SplitMix64(11);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| gaussian(&mut rng)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
        assert!(
            mean.abs() < 0.01 && (var - 1.0).abs() < 0.01,
            "{mean} {var}"
        );
        let mut sum = Vector3::zeros();
        for _ in 0..n {
            let a = unit_vector(&mut rng);
            assert!((a.norm() - 1.0).abs() < 1e-12);
            sum += a.component_mul(&a);
        }
        // E[a aᵀ] = I/3 for a uniform direction.
        assert!((sum / n as f64 - Vector3::repeat(1.0 / 3.0)).amax() < 0.01);
    }

    #[test]
    fn readings_come_at_their_rates_contact_first() {
        let d = Disturbance {
            contact_rate: 4.0,
            orientation_rate: 2.0,
            ..Disturbance::none()
        };
        let mut s = Sensors::new(&d, SplitMix64(1), SplitMix64(2));
        let truth = Configuration::identity();
        let mut seen = vec![];
        while let Some(t) = s.next_before(1.0) {
            let kind = match s.read(t, &truth) {
                Reading::Contact(_) => 'c',
                Reading::Orientation(_) => 'o',
            };
            seen.push((t, kind));
        }
        let want = [
            (0.0, 'c'),
            (0.0, 'o'),
            (0.25, 'c'),
            (0.5, 'c'),
            (0.5, 'o'),
            (0.75, 'c'),
            (1.0, 'c'),
            (1.0, 'o'),
        ];
        assert_eq!(seen, want);
    }
}
