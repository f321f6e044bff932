//! Scalars that a meridian profile can be evaluated in: `f64`, and
//! truncated Taylor series for exact automatic differentiation (`lie`).
//!
//! Profiles are written once, generic over [`Real`]; evaluating them on a
//! jet gives their derivatives exactly (no finite differences).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The arithmetic a meridian profile uses.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A constant.
    fn constant(x: f64) -> Self;
    /// The value part (the point of evaluation, for jets).
    fn value(&self) -> f64;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Square root (of a positive value).
    fn sqrt(self) -> Self;
    /// `self · k` for a constant `k`.
    fn scale(self, k: f64) -> Self {
        self * Self::constant(k)
    }
}

impl Real for f64 {
    fn constant(x: f64) -> Self {
        x
    }
    fn value(&self) -> f64 {
        *self
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn scale(self, k: f64) -> Self {
        self * k
    }
}
