//! Seeded goal sets for benchmarks and tests.

use crate::config::Configuration;
use crate::numeric::{sin_cos, SplitMix64};
use nalgebra::{Quaternion, UnitQuaternion, Vector2};
use std::f64::consts::TAU;

/// A rotation uniform on SO(3) from three uniforms in `[0, 1)` (Shoemake).
pub fn random_orientation(u1: f64, u2: f64, u3: f64) -> UnitQuaternion<f64> {
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let (s2, c2) = sin_cos(TAU * u2);
    let (s3, c3) = sin_cos(TAU * u3);
    UnitQuaternion::new_normalize(Quaternion::new(b * c3, a * s2, a * c2, b * s3))
}

/// The benchmark set: `n` goals with orientation uniform on SO(3) and
/// position uniform in `[-5, 5]²` (radius 1, start at the identity).
pub fn bench_goals(n: usize, seed: u64) -> Vec<Configuration> {
    let mut rng = SplitMix64(seed);
    (0..n)
        .map(|_| {
            let orientation = random_orientation(rng.next_f64(), rng.next_f64(), rng.next_f64());
            let position = Vector2::new(10.0 * rng.next_f64() - 5.0, 10.0 * rng.next_f64() - 5.0);
            Configuration {
                position,
                orientation,
            }
        })
        .collect()
}

/// The benchmark set for non-round bodies: `n` start–goal pairs, both
/// orientations uniform on SO(3), the start's contact point at the origin
/// and the goal's uniform in `[-5, 5]²` body sizes (`size`).
pub fn body_bench_pairs(n: usize, seed: u64, size: f64) -> Vec<(Configuration, Configuration)> {
    let mut rng = SplitMix64(seed ^ 0x5EED_B0D1);
    (0..n)
        .map(|_| {
            let start = Configuration {
                position: Vector2::zeros(),
                orientation: random_orientation(rng.next_f64(), rng.next_f64(), rng.next_f64()),
            };
            let orientation = random_orientation(rng.next_f64(), rng.next_f64(), rng.next_f64());
            let position =
                Vector2::new(10.0 * rng.next_f64() - 5.0, 10.0 * rng.next_f64() - 5.0) * size;
            (
                start,
                Configuration {
                    position,
                    orientation,
                },
            )
        })
        .collect()
}
