//! Scalars that a meridian profile can be evaluated in: `f64`, and
//! truncated Taylor series for exact automatic differentiation (`lie`).
//!
//! Profiles are written once, generic over [`Real`]; evaluating them on a
//! jet gives their derivatives exactly (no finite differences).

use crate::numeric::{cos, sin, sin_cos};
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
        sin(self)
    }
    fn cos(self) -> Self {
        cos(self)
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn scale(self, k: f64) -> Self {
        self * k
    }
}

/// Highest total degree a [`Jet`] holds.
pub const JET_ORDER: usize = 7;

/// Number of monomials `vⁱψʲ` with `i + j ≤ JET_ORDER`.
const LEN: usize = (JET_ORDER + 1) * (JET_ORDER + 2) / 2;

/// Storage index of `vⁱψʲ`: by total degree `n = i + j`, then by `j`, so
/// that the terms of degree `≤ n` are a prefix.
const fn index(i: usize, j: usize) -> usize {
    let n = i + j;
    n * (n + 1) / 2 + j
}

/// Number of terms of degree `≤ order`.
const fn terms(order: usize) -> usize {
    (order + 1) * (order + 2) / 2
}

/// A truncated bivariate Taylor series in `(v, ψ)` about a point:
/// `Σ c_ij (v − v₀)ⁱ (ψ − ψ₀)ʲ` over `i + j ≤ order`, `order ≤ JET_ORDER`.
///
/// Arithmetic is exact up to the order (products truncated, `sin`, `cos`,
/// `sqrt` and `1/x` composed with their Taylor series at the value); the
/// order of a result is the smallest order of its operands, and each
/// partial derivative lowers it by one. Constants have order `JET_ORDER`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jet {
    /// Coefficients, indexed by [`index`]; zero beyond `order`.
    c: [f64; LEN],
    order: usize,
}

impl Jet {
    /// The constant `x` (exact at every order).
    pub fn from_value(x: f64) -> Self {
        let mut c = [0.0; LEN];
        c[0] = x;
        Self {
            c,
            order: JET_ORDER,
        }
    }

    fn variable(value: f64, order: usize, i: usize, j: usize) -> Self {
        let order = order.min(JET_ORDER);
        let mut c = [0.0; LEN];
        c[0] = value;
        if order > 0 {
            c[index(i, j)] = 1.0;
        }
        Self { c, order }
    }

    /// The variable `v` at `v₀`, valid to `order` (at most `JET_ORDER`).
    pub fn v(v0: f64, order: usize) -> Self {
        Self::variable(v0, order, 1, 0)
    }

    /// The variable `ψ` at `ψ₀`, valid to `order` (at most `JET_ORDER`).
    pub fn psi(psi0: f64, order: usize) -> Self {
        Self::variable(psi0, order, 0, 1)
    }

    /// The total degree up to which the coefficients are exact.
    pub fn order(&self) -> usize {
        self.order
    }

    /// Taylor coefficient of `(v − v₀)ⁱ (ψ − ψ₀)ʲ` (zero beyond the order).
    pub fn coefficient(&self, i: usize, j: usize) -> f64 {
        if i + j <= self.order {
            self.c[index(i, j)]
        } else {
            0.0
        }
    }

    /// The partial derivative `∂ⁱ_v ∂ʲ_ψ` at the point (`i! j!` times the
    /// coefficient); zero beyond the order.
    pub fn derivative(&self, i: usize, j: usize) -> f64 {
        let factorial = |n: usize| (1..=n).map(|k| k as f64).product::<f64>();
        self.coefficient(i, j) * factorial(i) * factorial(j)
    }

    /// Largest coefficient magnitude.
    pub fn max_abs(&self) -> f64 {
        self.c[..terms(self.order)]
            .iter()
            .fold(0.0, |m, x| m.max(x.abs()))
    }

    /// Whether the two agree to `rel` coefficient by coefficient (up to the
    /// lower order): `|a − b| ≤ rel (|a| + |b|)` for every term, so that
    /// `a − b` is rounding noise for `rel` a few ε. Coefficient-wise, because
    /// the terms of a jet may differ by many orders of magnitude.
    pub fn agrees(&self, other: &Self, rel: f64) -> bool {
        let n = terms(self.order.min(other.order));
        self.c[..n]
            .iter()
            .zip(&other.c[..n])
            .all(|(a, b)| (a - b).abs() <= rel * (a.abs() + b.abs()))
    }

    // `inline(never)` on the loops here: inlined at every use they cost
    // tens of KB of wasm and gain nothing measurable.
    #[inline(never)]
    fn partial(&self, along_v: bool) -> Self {
        let order = self.order.saturating_sub(1);
        let mut c = [0.0; LEN];
        if self.order > 0 {
            for n in 0..=order {
                for j in 0..=n {
                    let i = n - j;
                    c[index(i, j)] = if along_v {
                        (i + 1) as f64 * self.c[index(i + 1, j)]
                    } else {
                        (j + 1) as f64 * self.c[index(i, j + 1)]
                    };
                }
            }
        }
        Self { c, order }
    }

    /// `∂/∂v`, valid to one order less (an order-0 jet gives an order-0
    /// zero: it has no derivative information).
    pub fn d_v(&self) -> Self {
        self.partial(true)
    }

    /// `∂/∂ψ`, valid to one order less.
    pub fn d_psi(&self) -> Self {
        self.partial(false)
    }

    /// `Σₙ taylor[n] (self − value)ⁿ` up to the order (Horner; exact, since
    /// `self − value` has no constant term). `taylor` must have
    /// `order + 1` entries.
    #[inline(never)]
    fn compose(self, taylor: &[f64]) -> Self {
        let mut delta = self;
        delta.c[0] = 0.0;
        let mut out = Self::from_value(taylor[self.order]);
        out.order = self.order;
        for &t in taylor[..self.order].iter().rev() {
            out = out * delta;
            out.c[0] += t;
        }
        out
    }

    /// `1 / self` (of a non-zero value).
    pub fn recip(self) -> Self {
        let inv = 1.0 / self.c[0];
        let mut t = [0.0; JET_ORDER + 1];
        let mut term = inv;
        for x in t.iter_mut().take(self.order + 1) {
            *x = term;
            term *= -inv;
        }
        self.compose(&t)
    }

    /// `sin` and `cos` at once.
    pub fn sin_cos(self) -> (Self, Self) {
        let (s, c) = sin_cos(self.c[0]);
        // n-th derivatives cycle sin, cos, −sin, −cos (for sin).
        let cycle = [s, c, -s, -c];
        let (mut ts, mut tc) = ([0.0; JET_ORDER + 1], [0.0; JET_ORDER + 1]);
        let mut factorial = 1.0;
        for n in 0..=self.order {
            if n > 0 {
                factorial *= n as f64;
            }
            ts[n] = cycle[n % 4] / factorial;
            tc[n] = cycle[(n + 1) % 4] / factorial;
        }
        (self.compose(&ts), self.compose(&tc))
    }
}

impl Add for Jet {
    type Output = Self;
    #[inline(never)]
    fn add(mut self, rhs: Self) -> Self {
        self.order = self.order.min(rhs.order);
        let n = terms(self.order);
        for (a, b) in self.c[..n].iter_mut().zip(&rhs.c[..n]) {
            *a += b;
        }
        self.c[n..].fill(0.0);
        self
    }
}

impl Sub for Jet {
    type Output = Self;
    fn sub(self, rhs: Self) -> Self {
        self + -rhs
    }
}

impl Neg for Jet {
    type Output = Self;
    fn neg(mut self) -> Self {
        self.c.iter_mut().for_each(|x| *x = -*x);
        self
    }
}

impl Mul for Jet {
    type Output = Self;
    #[inline(never)]
    fn mul(self, rhs: Self) -> Self {
        let order = self.order.min(rhs.order);
        let mut c = [0.0; LEN];
        // Term (i₁, j₁) of degree n₁ times term (i₂, j₂) of degree n₂ lands
        // at index(n₁ + n₂, j₁ + j₂) = base(n₁ + n₂) + j₁ + j₂.
        for n1 in 0..=order {
            for j1 in 0..=n1 {
                let a = self.c[index(n1 - j1, j1)];
                if a == 0.0 {
                    continue;
                }
                for n2 in 0..=order - n1 {
                    let out = &mut c[index(n1 + n2, 0) + j1..][..=n2];
                    let b = &rhs.c[index(n2, 0)..][..=n2];
                    for (o, b) in out.iter_mut().zip(b) {
                        *o += a * b;
                    }
                }
            }
        }
        Self { c, order }
    }
}

impl Div for Jet {
    type Output = Self;
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn div(self, rhs: Self) -> Self {
        self * rhs.recip()
    }
}

impl Real for Jet {
    fn constant(x: f64) -> Self {
        Self::from_value(x)
    }
    fn value(&self) -> f64 {
        self.c[0]
    }
    fn sin(self) -> Self {
        self.sin_cos().0
    }
    fn cos(self) -> Self {
        self.sin_cos().1
    }
    fn sqrt(self) -> Self {
        let a = self.c[0];
        let mut t = [0.0; JET_ORDER + 1];
        // Binomial series: t_n = t_{n−1} (1/2 − (n − 1)) / (n a).
        t[0] = a.sqrt();
        for n in 1..=self.order {
            t[n] = t[n - 1] * (0.5 - (n - 1) as f64) / (n as f64 * a);
        }
        self.compose(&t)
    }
    fn scale(mut self, k: f64) -> Self {
        self.c.iter_mut().for_each(|x| *x *= k);
        self
    }
}

#[cfg(test)]
// Reference values from the platform's own libm: a second implementation.
#[allow(clippy::disallowed_methods)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, what: &str) {
        assert!(
            (a - b).abs() <= 1e-13 * (1.0 + b.abs()),
            "{what}: {a} vs {b}"
        );
    }

    #[test]
    fn sin_cos_over_sqrt_matches_hand_derivatives() {
        // f = sin v · cos ψ / √(2 + v); g(v) = sin v (2 + v)^(−1/2).
        let (v0, p0) = (0.37, -0.8);
        let v = Jet::v(v0, 6);
        let p = Jet::psi(p0, 6);
        let f = v.sin() * p.cos() / (Jet::constant(2.0) + v).sqrt();
        assert_eq!(f.order(), 6);
        let w = 2.0 + v0;
        let (s, c) = v0.sin_cos();
        let (sp, cp) = p0.sin_cos();
        let g = s * w.powf(-0.5);
        let g1 = c * w.powf(-0.5) - 0.5 * s * w.powf(-1.5);
        let g2 = -s * w.powf(-0.5) - c * w.powf(-1.5) + 0.75 * s * w.powf(-2.5);
        let g3 = -c * w.powf(-0.5) + 1.5 * s * w.powf(-1.5) + 2.25 * c * w.powf(-2.5)
            - 1.875 * s * w.powf(-3.5);
        close(f.value(), g * cp, "f");
        close(f.derivative(1, 0), g1 * cp, "f_v");
        close(f.derivative(0, 1), -g * sp, "f_ψ");
        close(f.derivative(1, 1), -g1 * sp, "f_vψ");
        close(f.derivative(2, 0), g2 * cp, "f_vv");
        close(f.derivative(3, 0), g3 * cp, "f_vvv");
        close(f.derivative(2, 1), -g2 * sp, "f_vvψ");
        close(f.derivative(0, 3), g * sp, "f_ψψψ");
        close(f.derivative(0, 6), -g * cp, "f_ψ⁶");
        // The partial-derivative operators agree with the coefficients.
        let fv = f.d_v();
        assert_eq!(fv.order(), 5);
        close(fv.value(), g1 * cp, "d_v");
        close(fv.derivative(1, 1), -g2 * sp, "d_v then ∂_vψ");
        let fpp = f.d_psi().d_psi();
        assert_eq!(fpp.order(), 4);
        close(fpp.derivative(1, 0), -g1 * cp, "d_ψ d_ψ then ∂_v");
    }

    #[test]
    fn products_are_truncated_binomials() {
        // (1 + v + ψ)⁴ about (0, 0): coefficient of vⁱψʲ is 4!/(i! j! (4−i−j)!).
        let x = Jet::constant(1.0) + Jet::v(0.0, 3) + Jet::psi(0.0, 3);
        let p = x * x * x * x;
        assert_eq!(p.order(), 3);
        close(p.coefficient(1, 1), 12.0, "vψ");
        close(p.coefficient(2, 1), 12.0, "v²ψ");
        close(p.coefficient(0, 3), 4.0, "ψ³");
        assert_eq!(p.coefficient(4, 0), 0.0, "beyond the order");
    }

    #[test]
    fn recip_and_sqrt_invert_exactly() {
        let x = Jet::constant(1.5) + Jet::v(0.2, JET_ORDER).sin() * Jet::psi(0.1, JET_ORDER);
        let one = x * x.recip();
        let back = x.sqrt() * x.sqrt() - x;
        for n in 0..=JET_ORDER {
            for j in 0..=n {
                let want = if n == 0 { 1.0 } else { 0.0 };
                close(one.coefficient(n - j, j), want, "x/x");
                close(back.coefficient(n - j, j), 0.0, "√x² − x");
            }
        }
    }

    #[test]
    fn orders_combine_by_minimum_and_constants_are_exact() {
        let a = Jet::v(0.3, 5);
        let b = Jet::psi(0.1, 2);
        assert_eq!((a * b).order(), 2);
        assert_eq!((a + Jet::constant(2.0)).order(), 5);
        assert_eq!(Jet::constant(2.0).d_v().order(), JET_ORDER - 1);
        let z = Jet::v(0.3, 0).d_v();
        assert_eq!((z.order(), z.value()), (0, 0.0));
    }
}
