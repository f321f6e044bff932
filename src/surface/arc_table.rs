//! Meridian arc length `S(v) = ∫_{−π/2}^{v} L dv` of a closed body, tabulated
//! once so that the `g₂` flow (a line as long as the meridian arc, docs/MATH.md
//! §6 "Flows") costs a lookup instead of a quadrature.

use crate::numeric::gauss_legendre16;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// `S(v)` on `[−π/2, π/2]` as quintic Hermite pieces (`S`, `S′ = L`,
/// `S″ = L′` at each node) on equal panels, doubled until every panel
/// matches 16-point Gauss–Legendre to ~20 ulps of the meridian's length
/// (equal panels: a lookup is one division, no search).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct ArcTable {
    /// `[v, S, L, L′]` at each panel edge.
    pub(super) nodes: Vec<[f64; 4]>,
    /// Panel width.
    width: f64,
    /// `S(π/2)`: one meridian from tip to tip.
    half: f64,
}

/// Quintic Hermite interpolation on `[a, b]` from `(S, S′, S″)` at both ends.
fn hermite(a: &[f64; 4], b: &[f64; 4], v: f64) -> f64 {
    let h = b[0] - a[0];
    let t = (v - a[0]) / h;
    let (t2, t3) = (t * t, t * t * t);
    let (t4, t5) = (t3 * t, t3 * t2);
    let h0 = 1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5;
    let h1 = t - 6.0 * t3 + 8.0 * t4 - 3.0 * t5;
    let h2 = 0.5 * (t2 - 3.0 * t3 + 3.0 * t4 - t5);
    let h3 = 0.5 * (t3 - 2.0 * t4 + t5);
    let h4 = -4.0 * t3 + 7.0 * t4 - 3.0 * t5;
    let h5 = 10.0 * t3 - 15.0 * t4 + 6.0 * t5;
    h0 * a[1] + h * (h1 * a[2] + h4 * b[2]) + h * h * (h2 * a[3] + h3 * b[3]) + h5 * b[1]
}

impl ArcTable {
    /// Builds the table from the meridian speed `L(v)` and, at the nodes,
    /// `(L, L′)`. `panels` is the first panel count: a user profile passes
    /// its spline intervals, so that the knots, where `L″` jumps, fall on
    /// panel edges.
    pub(super) fn build(
        l: impl Fn(f64) -> f64,
        speed_and_rate: impl Fn(f64) -> (f64, f64),
        panels: usize,
    ) -> Self {
        let node = |v: f64, length: f64| {
            let (s, ds) = speed_and_rate(v);
            [v, length, s, ds]
        };
        let mut panels = panels;
        // ~20 ulps of the meridian's length: the floor that rounding in the
        // sums themselves sets (a finer target refined the table to its cap,
        // 16k panels and 18 ms to build).
        let rough = gauss_legendre16(&l, -FRAC_PI_2, 0.0) + gauss_legendre16(&l, 0.0, FRAC_PI_2);
        let tolerance = 4e-15 * rough.max(1e-300);
        loop {
            let width = PI / panels as f64;
            let mut nodes = Vec::with_capacity(panels + 1);
            nodes.push(node(-FRAC_PI_2, 0.0));
            let mut worst: f64 = 0.0;
            for i in 0..panels {
                let (a, b) = (
                    -FRAC_PI_2 + i as f64 * width,
                    -FRAC_PI_2 + (i + 1) as f64 * width,
                );
                let last = nodes[i];
                let mid = 0.5 * (a + b);
                let (left, right) = (gauss_legendre16(&l, a, mid), gauss_legendre16(&l, mid, b));
                let whole = gauss_legendre16(&l, a, b);
                let end = node(b, last[1] + left + right);
                let guess = hermite(&last, &end, mid) - last[1];
                worst = worst
                    .max((guess - left).abs())
                    .max((whole - left - right).abs());
                nodes.push(end);
            }
            if worst <= tolerance || panels >= 1 << 12 {
                let half = nodes[panels][1];
                return Self { nodes, width, half };
            }
            panels *= 2;
        }
    }

    /// `S(v)` on `[−π/2, π/2]`.
    fn base(&self, v: f64) -> f64 {
        let last = self.nodes.len() - 2;
        let i = (((v + FRAC_PI_2) / self.width).floor().max(0.0) as usize).min(last);
        hermite(&self.nodes[i], &self.nodes[i + 1], v)
    }

    /// `S(v)` for any real `v`: period `2π` adds two meridians; beyond a tip
    /// the meridian is run back on the other side (docs/MATH.md §6 notes).
    pub(super) fn length_to(&self, v: f64) -> f64 {
        let periods = ((v + FRAC_PI_2) / TAU).floor();
        let w = v - periods * TAU;
        let within = if w <= FRAC_PI_2 {
            self.base(w)
        } else {
            2.0 * self.half - self.base(PI - w)
        };
        periods * 2.0 * self.half + within
    }
}
