//! Shared numerics, the bottom layer: functions every other module may use
//! and that know nothing of rolling (elementary functions, sinc and its
//! derivative, angle wrapping, Gauss–Legendre rules, compensated sums, a
//! seedable PRNG and a small sort).
//!
//! **Elementary functions come from here, never from `f64`'s methods.** The
//! standard library's `sin`, `atan2`, `powf`, … call the platform's C
//! library natively but a Rust port of musl's on wasm32, and the two differ
//! in the last bits; through a nonlinear solve such bits decide which
//! solution a plan converges to. These wrappers call the pure-Rust `libm`
//! crate on every target (and nalgebra is built with `libm-force`), so the
//! CLI, Node and the browser make the same plan for the same request.
//! `clippy.toml` forbids the `f64` methods in the crate. `sqrt` and the
//! arithmetic operators are correctly rounded by IEEE 754 everywhere.

use std::f64::consts::{PI, TAU};

/// Sine.
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// Cosine.
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// `(sin x, cos x)`.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// Four-quadrant arctangent of `y / x`, in `[−π, π]`.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// `eˣ`.
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// Natural logarithm (NaN below 0, −∞ at 0).
#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// Arccosine, in `[0, π]` (NaN outside `[−1, 1]`).
#[inline]
pub fn acos(x: f64) -> f64 {
    libm::acos(x)
}

/// `xʸ`.
#[inline]
pub fn powf(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

/// `xⁿ` by repeated squaring (the same operations on every target).
#[inline]
pub fn powi(x: f64, n: i32) -> f64 {
    let mut base = if n < 0 { 1.0 / x } else { x };
    let mut e = n.unsigned_abs();
    let mut acc = 1.0;
    while e > 0 {
        if e & 1 == 1 {
            acc *= base;
        }
        base *= base;
        e >>= 1;
    }
    acc
}

/// Cube root.
#[inline]
pub fn cbrt(x: f64) -> f64 {
    libm::cbrt(x)
}

/// `√(x² + y²)` without undue overflow or underflow.
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

/// `sin x / x`, with its series near 0 so that it is smooth there
/// (docs/MATH.md §4: the straight-line limit of the `g₁` flow).
pub fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-2 {
        let x2 = x * x;
        1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0))
    } else {
        sin(x) / x
    }
}

/// Derivative of [`sinc`], `(x cos x − sin x)/x²`, with its series near 0
/// (docs/MATH.md §5).
pub fn sinc_prime(x: f64) -> f64 {
    if x.abs() < 0.1 {
        let x2 = x * x;
        x * (-1.0 / 3.0 + x2 * (1.0 / 30.0 - x2 * (1.0 / 840.0 - x2 / 45360.0)))
    } else {
        (x * cos(x) - sin(x)) / (x * x)
    }
}

/// A number as messages print it: at most six significant digits, in
/// positional notation from `1e-4` up to `1e6` and as `1.5e-12` outside
/// (`{}` of an `f64` would print `1e308` with 309 digits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Short(pub f64);

impl std::fmt::Display for Short {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        if !x.is_finite() || x == 0.0 {
            return write!(f, "{}", x + 0.0);
        }
        // Rust's exponent formatting rounds correctly: "-1.23457e-12".
        let text = format!("{x:.5e}");
        let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
        let exponent: i32 = exponent.parse().unwrap_or(0);
        let (sign, mantissa) = match mantissa.strip_prefix('-') {
            Some(m) => ("-", m),
            None => ("", mantissa),
        };
        let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
        let digits = digits.trim_end_matches('0');
        let digits = if digits.is_empty() { "0" } else { digits };
        if !(-4..6).contains(&exponent) {
            let (head, tail) = digits.split_at(1);
            let dot = if tail.is_empty() { "" } else { "." };
            return write!(f, "{sign}{head}{dot}{tail}e{exponent}");
        }
        let point = exponent + 1; // digits before the decimal point
        if point <= 0 {
            let zeros = "0".repeat((-point) as usize);
            write!(f, "{sign}0.{zeros}{digits}")
        } else if point as usize >= digits.len() {
            let zeros = "0".repeat(point as usize - digits.len());
            write!(f, "{sign}{digits}{zeros}")
        } else {
            let (head, tail) = digits.split_at(point as usize);
            write!(f, "{sign}{head}.{tail}")
        }
    }
}

/// The root of an increasing function in `[lo, hi]` (`f(lo) ≤ 0 ≤ f(hi)`),
/// by Newton's method safeguarded by bisection (Numerical Recipes' `rtsafe`):
/// a step that leaves the bracket, or does not at least halve the step
/// before last, is replaced by bisection. Newton alone can cycle inside the
/// bracket (regression: a flat egg's inverse Gauss map bounced between two
/// latitudes for 100 iterations). `f` returns the value and the slope;
/// stops when a step or the bracket is below `x_tol`.
pub fn increasing_root(
    f: impl Fn(f64) -> (f64, f64),
    mut lo: f64,
    mut hi: f64,
    guess: f64,
    x_tol: f64,
) -> f64 {
    let mut x = guess.clamp(lo, hi);
    let (mut step, mut step_before) = (hi - lo, hi - lo);
    for _ in 0..200 {
        let (fx, slope) = f(x);
        if fx == 0.0 {
            return x;
        }
        if fx < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - fx / slope;
        let ok = slope > 0.0
            && newton > lo
            && newton < hi
            && (2.0 * fx).abs() <= (step_before * slope).abs();
        step_before = step;
        let next = if ok { newton } else { 0.5 * (lo + hi) };
        step = (next - x).abs();
        x = next;
        if step <= x_tol || hi - lo <= x_tol {
            return x;
        }
    }
    x
}

/// Angle wrapped to `(−π, π]`.
pub fn wrap(a: f64) -> f64 {
    let w = a - TAU * (a / TAU).round();
    if w <= -PI {
        w + TAU
    } else {
        w
    }
}

/// Nodes and weights of 3-point Gauss–Legendre on `[−1, 1]`.
pub const GAUSS3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];

/// Nodes and weights of 8-point Gauss–Legendre on `[−1, 1]`.
pub const GAUSS8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
];

/// Nodes `±x` and weights of 16-point Gauss–Legendre on `[−1, 1]` (one
/// entry per symmetric pair).
pub const GAUSS16_PAIRS: [(f64, f64); 8] = [
    (0.095_012_509_837_637_44, 0.189_450_610_455_068_5),
    (0.281_603_550_779_258_9, 0.182_603_415_044_923_6),
    (0.458_016_777_657_227_4, 0.169_156_519_395_002_5),
    (0.617_876_244_402_643_7, 0.149_595_988_816_576_7),
    (0.755_404_408_355_003, 0.124_628_971_255_533_9),
    (0.865_631_202_387_831_7, 0.095_158_511_682_492_78),
    (0.944_575_023_073_232_6, 0.062_253_523_938_647_89),
    (0.989_400_934_991_649_9, 0.027_152_459_411_754_1),
];

/// `∫_a^b f` by 16-point Gauss–Legendre.
pub fn gauss_legendre16(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    GAUSS16_PAIRS
        .iter()
        .map(|&(x, w)| w * (f(mid - half * x) + f(mid + half * x)))
        .sum::<f64>()
        * half
}

/// Kahan–Babuška compensated summation of 2-vectors: long sums of small
/// steps far from the origin keep the digits a plain sum would lose.
#[derive(Debug, Clone, Copy)]
pub struct Kahan {
    /// The running sum.
    pub sum: nalgebra::Vector2<f64>,
    carry: nalgebra::Vector2<f64>,
}

impl Kahan {
    /// A sum that starts at `start`.
    pub fn new(start: nalgebra::Vector2<f64>) -> Self {
        Self {
            sum: start,
            carry: nalgebra::Vector2::zeros(),
        }
    }

    /// Adds `x`.
    pub fn add(&mut self, x: nalgebra::Vector2<f64>) {
        let y = x - self.carry;
        let t = self.sum + y;
        self.carry = (t - self.sum) - y;
        self.sum = t;
    }
}

/// Sorts `(score, item)` pairs by ascending score, stably. An insertion
/// sort: the lists are short (at most ~130), and the standard library's
/// sorts would add several kilobytes per element type to the wasm module.
pub fn sort_by_score<T>(items: &mut [(f64, T)]) {
    for i in 1..items.len() {
        let mut j = i;
        while j > 0 && items[j - 1].0 > items[j].0 {
            items.swap(j - 1, j);
            j -= 1;
        }
    }
}

/// A small, fast, seedable PRNG (Vigna's SplitMix64): deterministic and
/// needs no OS randomness, so it runs the same on wasm.
#[derive(Debug, Clone)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Levels of [`extrapolated_step`]: midpoint rules of 2, 4, …, 12 substeps,
/// extrapolated to order 12.
pub const EXTRAPOLATION_LEVELS: usize = 6;

/// One step of length `h` of `ẏ = f(t, y)` from `(t, y)` by Gragg–Bulirsch–
/// Stoer extrapolation: the explicit midpoint rule with `n = 2, 4, …, 12`
/// substeps (started by an Euler step, no smoothing) has an error expansion
/// in even powers of `h/n` (Gragg), which Aitken–Neville extrapolation in
/// `(h/n)²` cancels term by term to order 12, at 37 evaluations of `f`.
/// The order and the sequence are fixed, so the result is a smooth function
/// of `y` and `h` (a solve may difference it), and differentiating it is
/// the same scheme applied to the variational equations.
pub fn extrapolated_step<const D: usize>(
    f: &mut impl FnMut(f64, &[f64; D]) -> [f64; D],
    t: f64,
    y: &[f64; D],
    h: f64,
) -> [f64; D] {
    let f0 = f(t, y);
    // table[k]: the k-times extrapolated value of the current level.
    let mut table = [[0.0; D]; EXTRAPOLATION_LEVELS];
    for level in 0..EXTRAPOLATION_LEVELS {
        let n = 2 * (level + 1);
        let step = h / n as f64;
        let mut before = *y;
        let mut now = [0.0; D];
        for d in 0..D {
            now[d] = y[d] + step * f0[d];
        }
        for m in 1..n {
            let slope = f(t + m as f64 * step, &now);
            for d in 0..D {
                let next = before[d] + 2.0 * step * slope[d];
                before[d] = now[d];
                now[d] = next;
            }
        }
        // Neville: row `level` from row `level − 1`, in place from the left
        // (each entry needs its upper neighbour before it is overwritten).
        let mut below = now;
        for k in 1..=level {
            let ratio = (n as f64) / (2 * (level + 1 - k)) as f64;
            let denominator = ratio * ratio - 1.0;
            let mut extrapolated = [0.0; D];
            for d in 0..D {
                extrapolated[d] = below[d] + (below[d] - table[k - 1][d]) / denominator;
            }
            table[k - 1] = below;
            below = extrapolated;
        }
        table[level] = below;
    }
    table[EXTRAPOLATION_LEVELS - 1]
}

/// The lower Cholesky factor `L` of a symmetric 5 × 5 `a` (`a = L Lᵀ`,
/// lower triangle read), each pivot's square root chosen by `pivot` from
/// what is left on the diagonal: `None` there stops the factorisation
/// (e.g. `|d| (d > 0.0).then(|| d.sqrt())` refuses a matrix that is not
/// positive definite, NaN included); a floor keeps dependent rows solvable.
/// Written out because nalgebra's square root comes from `libm`
/// (`libm-force`), a software loop on wasm32 that made a tenth of the
/// alternating planner's time there; `f64::sqrt` is correctly rounded, one
/// instruction, on every target.
pub fn cholesky5(a: &[[f64; 5]; 5], pivot: impl Fn(f64) -> Option<f64>) -> Option<[[f64; 5]; 5]> {
    let mut l = [[0.0; 5]; 5];
    for j in 0..5 {
        let d = l[j][..j].iter().fold(a[j][j], |d, x| d - x * x);
        l[j][j] = pivot(d)?;
        for i in j + 1..5 {
            let x = (l[i][..j].iter().zip(&l[j][..j])).fold(a[i][j], |x, (p, q)| x - p * q);
            l[i][j] = x / l[j][j];
        }
    }
    Some(l)
}

/// `x` with `L Lᵀ x = b`, for `l` from [`cholesky5`].
pub fn cholesky5_solve(l: &[[f64; 5]; 5], b: &[f64; 5]) -> [f64; 5] {
    let mut y = *b;
    for i in 0..5 {
        let x = (l[i][..i].iter().zip(&y[..i])).fold(y[i], |x, (p, q)| x - p * q);
        y[i] = x / l[i][i];
    }
    for i in (0..5).rev() {
        let x = (i + 1..5).fold(y[i], |x, k| x - l[k][i] * y[k]);
        y[i] = x / l[i][i];
    }
    y
}

/// Eigenvalues and orthonormal eigenvectors of the symmetric `n × n`
/// matrix `a` (row-major), by cyclic Jacobi rotations: `(values, vectors)`,
/// `vectors[k n + i]` the `k`-th entry of the `i`-th eigenvector (so the
/// vectors are the columns of the row-major `n × n` result). Accurate to
/// about `ε‖a‖` in every eigenvalue, deterministic, and small: no general
/// eigen-solver code in the wasm module. For the small matrices of the
/// shortest planner (n ≤ 62).
pub fn symmetric_eigen(mut a: Vec<f64>, n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut v = vec![0.0; n * n];
    for i in 0..n {
        v[i * n + i] = 1.0;
    }
    let norm: f64 = a.iter().map(|x| x * x).sum();
    for _sweep in 0..60 {
        let off: f64 = (0..n)
            .flat_map(|p| (0..n).filter(move |&q| q != p).map(move |q| (p, q)))
            .map(|(p, q)| a[p * n + q] * a[p * n + q])
            .sum();
        if off <= f64::EPSILON * f64::EPSILON * norm {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = a[p * n + q];
                if apq == 0.0 {
                    continue;
                }
                // The rotation that zeroes a[p][q] (Golub & Van Loan 8.4.2).
                let theta = (a[q * n + q] - a[p * n + p]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (x, y) = (a[k * n + p], a[k * n + q]);
                    a[k * n + p] = c * x - s * y;
                    a[k * n + q] = s * x + c * y;
                }
                for k in 0..n {
                    let (x, y) = (a[p * n + k], a[q * n + k]);
                    a[p * n + k] = c * x - s * y;
                    a[q * n + k] = s * x + c * y;
                }
                for k in 0..n {
                    let (x, y) = (v[k * n + p], v[k * n + q]);
                    v[k * n + p] = c * x - s * y;
                    v[k * n + q] = s * x + c * y;
                }
            }
        }
    }
    ((0..n).map(|i| a[i * n + i]).collect(), v)
}

#[cfg(test)]
// Reference values from the platform's own libm: a second implementation.
#[allow(clippy::disallowed_methods)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn sinc_series_branches_are_continuous() {
        // Just inside each series branch the series must match the closed form.
        for x in [1e-2f64 * (1.0 - 1e-9), 0.1 * (1.0 - 1e-9)] {
            assert_relative_eq!(sinc(x), x.sin() / x, epsilon = 1e-15);
            let exact = (x * x.cos() - x.sin()) / (x * x);
            assert_relative_eq!(sinc_prime(x), exact, epsilon = 1e-13);
        }
    }

    #[test]
    fn wrap_is_into_the_half_open_interval() {
        assert_eq!(wrap(PI), PI);
        assert!((wrap(-PI) - PI).abs() < 1e-15);
        assert!((wrap(7.0) - (7.0 - 2.0 * PI)).abs() < 1e-15);
    }

    #[test]
    fn gauss_rules_integrate_polynomials_exactly() {
        // An n-point rule is exact for degree 2n − 1.
        let rule = |r: &[(f64, f64)], f: &dyn Fn(f64) -> f64| -> f64 {
            r.iter().map(|&(x, w)| w * f(x)).sum()
        };
        assert_relative_eq!(rule(&GAUSS3, &|x| x.powi(4)), 0.4, epsilon = 1e-15);
        assert_relative_eq!(rule(&GAUSS8, &|x| x.powi(14)), 2.0 / 15.0, epsilon = 1e-15);
        let f = |x: f64| x.powi(30) + x.powi(3);
        assert_relative_eq!(gauss_legendre16(f, -1.0, 1.0), 2.0 / 31.0, epsilon = 1e-15);
    }

    #[test]
    fn increasing_root_converges_where_plain_newton_cycles() {
        // Newton on atan(x) from x₀ = 1.5 diverges in a widening cycle; the
        // safeguard bisects instead.
        let f = |x: f64| (x.atan(), 1.0 / (1.0 + x * x));
        let x = increasing_root(f, -10.0, 10.0, 1.5, 1e-15);
        assert!(x.abs() < 1e-14, "{x}");
        // x³ − 2 from the far end of the bracket.
        let g = |x: f64| (x * x * x - 2.0, 3.0 * x * x);
        let r = increasing_root(g, 0.0, 10.0, 10.0, 1e-15);
        assert!((r - 2f64.cbrt()).abs() < 1e-14);
    }

    #[test]
    fn short_numbers_have_at_most_six_digits() {
        let cases = [
            (1e-9, "1e-9"),
            (1e308, "1e308"),
            (5e-324, "4.94066e-324"),
            (-0.000123456789, "-0.000123457"),
            (123456.7, "123457"),
            (999999.7, "1e6"),
            (0.01, "0.01"),
            (1e5, "100000"),
            (2.5, "2.5"),
            (-0.0, "0"),
            (100001.0, "100001"),
            (0.00000000100001, "1.00001e-9"),
        ];
        for (x, want) in cases {
            assert_eq!(Short(x).to_string(), want, "{x:e}");
        }
    }

    #[test]
    fn sort_by_score_is_stable() {
        let mut v = vec![(2.0, 'a'), (1.0, 'b'), (2.0, 'c'), (0.5, 'd')];
        sort_by_score(&mut v);
        assert_eq!(v.iter().map(|p| p.1).collect::<String>(), "dbac");
    }

    #[test]
    fn kahan_keeps_small_steps_far_from_the_origin() {
        let mut k = Kahan::new(nalgebra::Vector2::new(1e8, 0.0));
        for _ in 0..1_000_000 {
            k.add(nalgebra::Vector2::new(1e-9, 0.0));
        }
        assert!((k.sum.x - (1e8 + 1e-3)).abs() < 1e-8);
    }

    /// Order 12: a rotation at a rate that grows with t (non-autonomous),
    /// 4 rad in 16 steps, lands within rounding, and halving the step
    /// shrinks the error by about 2¹².
    #[test]
    fn extrapolated_steps_are_of_order_twelve() {
        let mut f = |t: f64, y: &[f64; 2]| {
            let w = 1.0 + t;
            [-w * y[1], w * y[0]]
        };
        let run = |steps: usize, f: &mut dyn FnMut(f64, &[f64; 2]) -> [f64; 2]| {
            let mut y = [1.0, 0.0];
            let h = 2.0 / steps as f64;
            let mut g = |t: f64, y: &[f64; 2]| f(t, y);
            for i in 0..steps {
                y = extrapolated_step(&mut g, i as f64 * h, &y, h);
            }
            y
        };
        // The angle is ∫(1 + t) = 4 at t = 2.
        let exact = [4.0f64.cos(), 4.0f64.sin()];
        let err = |y: [f64; 2]| ((y[0] - exact[0]).powi(2) + (y[1] - exact[1]).powi(2)).sqrt();
        assert!(err(run(16, &mut f)) < 1e-14);
        // Global order 12: 2¹² = 4096 per halving, asymptotically.
        let (e4, e8) = (err(run(4, &mut f)), err(run(8, &mut f)));
        assert!(e4 > 1e-10 && e8 < e4 / 2000.0, "{e4:e} {e8:e}");
    }

    #[test]
    fn symmetric_eigen_diagonalises() {
        let n = 6;
        let mut rng = SplitMix64(7);
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in i..n {
                let x = rng.next_f64() * 2.0 - 1.0;
                a[i * n + j] = x;
                a[j * n + i] = x;
            }
        }
        let (values, vectors) = symmetric_eigen(a.clone(), n);
        for i in 0..n {
            for r in 0..n {
                let av: f64 = (0..n).map(|k| a[r * n + k] * vectors[k * n + i]).sum();
                assert!(
                    (av - values[i] * vectors[r * n + i]).abs() < 1e-13,
                    "A v = λ v"
                );
            }
            for j in 0..n {
                let d: f64 = (0..n)
                    .map(|k| vectors[k * n + i] * vectors[k * n + j])
                    .sum();
                assert!(
                    (d - if i == j { 1.0 } else { 0.0 }).abs() < 1e-13,
                    "orthonormal"
                );
            }
        }
    }

    fn positive(d: f64) -> Option<f64> {
        (d > 0.0).then(|| d.sqrt())
    }

    #[test]
    fn cholesky5_agrees_with_nalgebra_and_refuses_what_it_refuses() {
        let mut rng = SplitMix64(7);
        let rows = |m: &nalgebra::Matrix5<f64>| {
            std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)]))
        };
        for _ in 0..200 {
            let m = nalgebra::Matrix5::from_fn(|_, _| rng.next_f64() - 0.5);
            let a = m * m.transpose() + nalgebra::Matrix5::identity() * 1e-3;
            let b: [f64; 5] = std::array::from_fn(|_| rng.next_f64() - 0.5);
            let x = nalgebra::Vector5::from(cholesky5_solve(
                &cholesky5(&rows(&a), positive).unwrap(),
                &b,
            ));
            let b = nalgebra::Vector5::from(b);
            let y = a.cholesky().unwrap().solve(&b);
            assert!((x - y).amax() <= 1e-9 * y.amax().max(1.0), "{x} {y}");
            assert!((a * x - b).amax() <= 1e-9);
        }
        let indefinite =
            nalgebra::Matrix5::from_diagonal(&nalgebra::Vector5::new(1.0, 2.0, -1.0, 3.0, 4.0));
        assert!(indefinite.cholesky().is_none());
        assert!(cholesky5(&rows(&indefinite), positive).is_none());
        assert!(cholesky5(&[[f64::NAN; 5]; 5], positive).is_none());
        // A floor on the pivots factors a singular matrix all the same.
        let floored = cholesky5(&[[1.0; 5]; 5], |d| Some(d.max(1e-6).sqrt())).unwrap();
        assert!(floored.iter().enumerate().all(|(i, r)| r[i] >= 1e-3));
    }
}
