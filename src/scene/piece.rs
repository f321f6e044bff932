//! Pieces of a contact-point path, straight segments and circular arcs, and
//! their distances in closed form (docs/MATH.md §11a): to a point, to a
//! segment, and their extent in a direction or from a point. Nothing here
//! samples a piece.
//!
//! An arc is held from its start, not from its centre: `X(α) = p₀ +
//! 2ρ sin²(α/2) n + ρ sin α t` for `α ∈ [0, sweep]`, with `t` the unit
//! tangent at the start and `n` the unit normal towards the centre. Every
//! formula below is written in `d = q − p₀`, so that an arc of a huge radius
//! (a `g₁` segment at a small latitude) loses no digits to its far centre.

use crate::numeric::{atan2, hypot, sin, sin_cos};
use nalgebra::Vector2;
use std::f64::consts::TAU;

/// A circular arc of the contact point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arc {
    /// Where it starts.
    pub start: Vector2<f64>,
    /// Unit tangent at the start (the direction of motion).
    pub tangent: Vector2<f64>,
    /// Unit normal at the start, towards the centre (`±J t`).
    pub normal: Vector2<f64>,
    /// Radius `ρ > 0`.
    pub radius: f64,
    /// Angle turned, `≥ 0` (at least `2π`: the whole circle).
    pub sweep: f64,
}

/// A piece of a path: a segment or an arc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Piece {
    /// The segment from `.0` to `.1`.
    Line(Vector2<f64>, Vector2<f64>),
    /// A circular arc.
    Arc(Arc),
}

fn cross(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// `J v`: `v` turned a quarter turn counter-clockwise.
pub(crate) fn perp(v: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

/// Distance from `q` to the segment `a b`.
pub fn point_segment(q: &Vector2<f64>, a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    let e = b - a;
    let len2 = e.norm_squared();
    let s = if len2 > 0.0 {
        ((q - a).dot(&e) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (q - (a + e * s)).norm()
}

/// Distance between the segments `a b` and `c d` (0 where they meet).
pub fn segment_segment(
    a: &Vector2<f64>,
    b: &Vector2<f64>,
    c: &Vector2<f64>,
    d: &Vector2<f64>,
) -> f64 {
    let (e, f) = (b - a, d - c);
    let den = cross(&e, &f);
    if den != 0.0 {
        let t = cross(&(c - a), &f) / den;
        let u = cross(&(c - a), &e) / den;
        if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u) {
            return 0.0;
        }
    }
    // Apart (or parallel): the closest pair has an end point in it.
    point_segment(a, c, d)
        .min(point_segment(b, c, d))
        .min(point_segment(c, a, b))
        .min(point_segment(d, a, b))
}

impl Arc {
    /// The arc's point at angle `α` from its start.
    pub fn point(&self, alpha: f64) -> Vector2<f64> {
        let half = sin(alpha / 2.0);
        // ρ(1 − cos α) as 2ρ sin²(α/2): no cancellation at small α.
        self.start
            + self.normal * (2.0 * self.radius * half * half)
            + self.tangent * (self.radius * sin(alpha))
    }

    /// Its end point.
    pub fn end(&self) -> Vector2<f64> {
        self.point(self.sweep)
    }

    /// Its centre.
    pub fn centre(&self) -> Vector2<f64> {
        self.start + self.normal * self.radius
    }

    /// Arc length.
    pub fn length(&self) -> f64 {
        self.radius * self.sweep
    }

    /// Whether the arc passes the angle `α` (measured from its start in
    /// its direction of travel, any real number).
    fn covers(&self, alpha: f64) -> bool {
        self.sweep >= TAU || alpha.rem_euclid(TAU) <= self.sweep
    }

    /// Angle (from the start) of the direction from the centre to `q`, and
    /// `|q − centre|`.
    fn angle_of(&self, q: &Vector2<f64>) -> (f64, f64) {
        let d = q - self.start;
        let (dt, dn) = (d.dot(&self.tangent), d.dot(&self.normal));
        // q − centre = (d·t) t − (ρ − d·n) n, and X(α) − centre =
        // ρ (sin α t − cos α n).
        (atan2(dt, self.radius - dn), hypot(dt, self.radius - dn))
    }

    /// Distance from `q` to the arc.
    pub fn distance_to_point(&self, q: &Vector2<f64>) -> f64 {
        let (alpha, h) = self.angle_of(q);
        if self.covers(alpha) {
            let d = q - self.start;
            // |q − c| − ρ = (|d|² − 2ρ d·n) / (|q − c| + ρ).
            (d.norm_squared() - 2.0 * self.radius * d.dot(&self.normal)).abs() / (h + self.radius)
        } else {
            (q - self.start).norm().min((q - self.end()).norm())
        }
    }

    /// Distance from the arc to the segment `a b` (0 where they meet).
    pub fn distance_to_segment(&self, a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
        let e = b - a;
        let len2 = e.norm_squared();
        if len2 == 0.0 {
            return self.distance_to_point(a);
        }
        // Crossings: |a + s e − c|² = ρ², i.e. |d(s)|² − 2ρ n·d(s) = 0 with
        // d(s) = a − p₀ + s e, a quadratic A s² + B s + C.
        let da = a - self.start;
        let qa = len2;
        let qb = 2.0 * (da.dot(&e) - self.radius * self.normal.dot(&e));
        let qc = da.norm_squared() - 2.0 * self.radius * self.normal.dot(&da);
        let disc = qb * qb - 4.0 * qa * qc;
        if disc >= 0.0 {
            let root = disc.sqrt();
            let q = -0.5 * (qb + if qb >= 0.0 { root } else { -root });
            let mut roots = [q / qa, if q != 0.0 { qc / q } else { q / qa }];
            if q == 0.0 {
                roots[1] = roots[0];
            }
            for s in roots {
                if (0.0..=1.0).contains(&s) && self.covers(self.angle_of(&(a + e * s)).0) {
                    return 0.0;
                }
            }
        }
        let mut best = self
            .distance_to_point(a)
            .min(self.distance_to_point(b))
            .min(point_segment(&self.start, a, b))
            .min(point_segment(&self.end(), a, b));
        // Interior pairs: the arc's tangent parallel to the segment, at
        // tangent(α) = cos α t + sin α n ∥ e.
        let critical = atan2(e.dot(&self.normal), e.dot(&self.tangent));
        for alpha in [critical, critical + std::f64::consts::PI] {
            if self.covers(alpha) {
                best = best.min(point_segment(&self.point(alpha.rem_euclid(TAU)), a, b));
            }
        }
        best
    }

    /// The largest `u · X` over the arc, `u` a unit vector.
    pub fn max_along(&self, u: &Vector2<f64>) -> f64 {
        let (un, ut) = (u.dot(&self.normal), u.dot(&self.tangent));
        // u·X(α) = u·p₀ + ρ un + ρ (ut sin α − un cos α), largest at
        // α = atan2(ut, −un), where the bracket is |u| = 1.
        let alpha = atan2(ut, -un);
        let ends = u.dot(&self.start).max(u.dot(&self.end()));
        if self.covers(alpha) {
            let r = hypot(un, ut);
            // un + r without cancellation when un < 0.
            let lift = if un >= 0.0 {
                un + r
            } else {
                ut * ut / (r - un)
            };
            (u.dot(&self.start) + self.radius * lift).max(ends)
        } else {
            ends
        }
    }

    /// The largest distance from `q` to a point of the arc.
    pub fn max_distance_from(&self, q: &Vector2<f64>) -> f64 {
        let d = q - self.start;
        let (dt, dn) = (d.dot(&self.tangent), d.dot(&self.normal));
        // The farthest point of the circle lies on the ray from q through
        // the centre: X − c ∥ c − q = −(d·t) t + (ρ − d·n) n.
        let alpha = atan2(-dt, dn - self.radius);
        let ends = d.norm().max((q - self.end()).norm());
        if self.covers(alpha) {
            (hypot(dt, self.radius - dn) + self.radius).max(ends)
        } else {
            ends
        }
    }
}

impl Piece {
    /// Where the piece starts.
    pub fn start(&self) -> Vector2<f64> {
        match self {
            Piece::Line(a, _) => *a,
            Piece::Arc(arc) => arc.start,
        }
    }

    /// Where it ends.
    pub fn end(&self) -> Vector2<f64> {
        match self {
            Piece::Line(_, b) => *b,
            Piece::Arc(arc) => arc.end(),
        }
    }

    /// Its length.
    pub fn length(&self) -> f64 {
        match self {
            Piece::Line(a, b) => (b - a).norm(),
            Piece::Arc(arc) => arc.length(),
        }
    }

    /// Distance from `q` to the piece.
    pub fn distance_to_point(&self, q: &Vector2<f64>) -> f64 {
        match self {
            Piece::Line(a, b) => point_segment(q, a, b),
            Piece::Arc(arc) => arc.distance_to_point(q),
        }
    }

    /// Distance from the piece to the segment `a b`.
    pub fn distance_to_segment(&self, a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
        match self {
            Piece::Line(p, q) => segment_segment(p, q, a, b),
            Piece::Arc(arc) => arc.distance_to_segment(a, b),
        }
    }

    /// The largest `u · X` over the piece (`u` a unit vector).
    pub fn max_along(&self, u: &Vector2<f64>) -> f64 {
        match self {
            Piece::Line(a, b) => u.dot(a).max(u.dot(b)),
            Piece::Arc(arc) => arc.max_along(u),
        }
    }

    /// The largest distance from `q` to the piece.
    pub fn max_distance_from(&self, q: &Vector2<f64>) -> f64 {
        match self {
            Piece::Line(a, b) => (a - q).norm().max((b - q).norm()),
            Piece::Arc(arc) => arc.max_distance_from(q),
        }
    }

    /// An axis-aligned box `(min, max)` that contains the piece.
    pub fn bounds(&self) -> (Vector2<f64>, Vector2<f64>) {
        match self {
            Piece::Line(a, b) => (a.inf(b), a.sup(b)),
            Piece::Arc(_) => {
                let x = Vector2::x();
                let y = Vector2::y();
                (
                    Vector2::new(-self.max_along(&-x), -self.max_along(&-y)),
                    Vector2::new(self.max_along(&x), self.max_along(&y)),
                )
            }
        }
    }

    /// The point at fraction `f ∈ [0, 1]` of the piece, and the two pieces
    /// it splits into there.
    pub fn split(&self, f: f64) -> (Piece, Piece) {
        match self {
            Piece::Line(a, b) => {
                let m = a + (b - a) * f;
                (Piece::Line(*a, m), Piece::Line(m, *b))
            }
            Piece::Arc(arc) => {
                let alpha = arc.sweep * f;
                let m = arc.point(alpha);
                let (s, c) = sin_cos(alpha);
                let first = Arc {
                    sweep: alpha,
                    ..*arc
                };
                let second = Arc {
                    start: m,
                    tangent: arc.tangent * c + arc.normal * s,
                    normal: arc.normal * c - arc.tangent * s,
                    radius: arc.radius,
                    sweep: arc.sweep - alpha,
                };
                (Piece::Arc(first), Piece::Arc(second))
            }
        }
    }

    /// The unit direction of motion at fraction `f` (zero for a point).
    pub fn direction(&self, f: f64) -> Vector2<f64> {
        match self {
            Piece::Line(a, b) => (b - a).try_normalize(0.0).unwrap_or_else(Vector2::zeros),
            Piece::Arc(arc) => {
                let (s, c) = sin_cos(arc.sweep * f);
                arc.tangent * c + arc.normal * s
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::cos;

    fn arc(cx: f64, cy: f64, r: f64, from: f64, sweep: f64, ccw: bool) -> Arc {
        let (s, c) = sin_cos(from);
        let radial = Vector2::new(c, s);
        let tangent = if ccw { perp(&radial) } else { -perp(&radial) };
        Arc {
            start: Vector2::new(cx, cy) + radial * r,
            tangent,
            normal: -radial,
            radius: r,
            sweep,
        }
    }

    /// The minimum over dense samples of the arc: what the closed forms
    /// must match (from above by at most the sampling error).
    fn sampled<F: Fn(&Vector2<f64>) -> f64>(a: &Arc, f: F) -> f64 {
        (0..=20_000)
            .map(|i| f(&a.point(a.sweep * i as f64 / 20_000.0)))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn arc_points_lie_on_the_circle_and_end_where_the_sweep_does() {
        let a = arc(1.0, 2.0, 3.0, 0.4, 2.0, true);
        for k in 0..10 {
            let p = a.point(2.0 * k as f64 / 9.0);
            assert!(((p - a.centre()).norm() - 3.0).abs() < 1e-14);
        }
        let want = Vector2::new(1.0 + 3.0 * cos(2.4), 2.0 + 3.0 * sin(2.4));
        assert!((a.end() - want).norm() < 1e-14);
        let cw = arc(0.0, 0.0, 1.0, 0.0, 1.0, false);
        assert!((cw.end() - Vector2::new(cos(-1.0), sin(-1.0))).norm() < 1e-15);
    }

    #[test]
    fn closed_forms_match_dense_sampling() {
        let arcs = [
            arc(0.0, 0.0, 1.0, 0.3, 2.5, true),
            arc(0.5, -0.2, 2.0, -1.0, 4.0, false),
            arc(0.0, 0.0, 0.7, 0.0, 7.0, true),
            arc(3.0, 1.0, 50.0, 3.0, 0.05, true),
        ];
        let points = [
            Vector2::new(0.1, 0.2),
            Vector2::new(2.0, 0.5),
            Vector2::new(-1.5, -1.0),
            Vector2::new(0.0, 3.0),
        ];
        let segments = [
            (Vector2::new(-2.0, 1.5), Vector2::new(2.0, 1.6)),
            (Vector2::new(0.2, 0.1), Vector2::new(0.3, -0.1)),
            (Vector2::new(-3.0, -3.0), Vector2::new(3.0, 3.0)),
            (Vector2::new(1.0, 1.0), Vector2::new(1.0, 1.0)),
        ];
        for a in &arcs {
            // Sampling error: the chord between samples deviates by ρ h²/8.
            let h = a.sweep.min(TAU) / 20_000.0;
            let slack = a.radius * h * h / 8.0 + a.radius * h;
            for q in &points {
                let exact = a.distance_to_point(q);
                let dense = sampled(a, |x| (x - q).norm());
                assert!(
                    exact <= dense + 1e-12 && dense <= exact + slack,
                    "{exact} {dense}"
                );
                let far = a.max_distance_from(q);
                let dense_far = -sampled(a, |x| -(x - q).norm());
                assert!(far + 1e-12 >= dense_far && far <= dense_far + slack);
            }
            for (p, q) in &segments {
                let exact = a.distance_to_segment(p, q);
                let dense = sampled(a, |x| point_segment(x, p, q));
                assert!(
                    exact <= dense + 1e-12 && dense <= exact + slack,
                    "{exact} {dense}"
                );
            }
            for u in [Vector2::x(), -Vector2::y(), Vector2::new(0.6, 0.8)] {
                let exact = a.max_along(&u);
                let dense = -sampled(a, |x| -u.dot(x));
                assert!(exact + 1e-12 >= dense && exact <= dense + slack);
            }
        }
    }

    #[test]
    fn a_huge_radius_loses_no_digits() {
        // A g₁ segment at latitude 1e-9: radius 1e9, two radii long.
        let a = arc(0.0, 1e9, 1e9, -std::f64::consts::FRAC_PI_2, 2e-9, true);
        assert!((a.start - Vector2::zeros()).norm() < 1e-6);
        let a = Arc {
            start: Vector2::zeros(),
            ..a
        };
        let q = Vector2::new(1.0, 0.5);
        // The arc bulges by ρ(1 − cos) ≈ 5e-10 at its middle.
        let d = a.distance_to_point(&q);
        assert!((d - (0.5 - 1.0 / 2e9)).abs() < 1e-12, "{d}");
        let s = a.distance_to_segment(&Vector2::new(0.5, 1e-9), &Vector2::new(1.5, 1e-9));
        assert!((0.0..1e-9).contains(&s), "{s}");
    }

    #[test]
    fn segments_that_cross_are_at_distance_zero() {
        let (a, b) = (Vector2::new(0.0, 0.0), Vector2::new(1.0, 1.0));
        let (c, d) = (Vector2::new(0.0, 1.0), Vector2::new(1.0, 0.0));
        assert_eq!(segment_segment(&a, &b, &c, &d), 0.0);
        let e = Vector2::new(2.0, 0.0);
        assert!((segment_segment(&a, &b, &e, &(e + Vector2::y())) - 1.0).abs() < 1e-15);
        let circle = arc(0.0, 0.0, 1.0, 0.0, 1.0, true);
        assert_eq!(
            circle.distance_to_segment(&Vector2::new(0.5, 0.5), &Vector2::new(2.0, 2.0)),
            0.0
        );
        // The same line crosses the circle outside the arc's span.
        let other = arc(0.0, 0.0, 1.0, 2.0, 1.0, true);
        assert!(other.distance_to_segment(&Vector2::new(0.5, 0.5), &Vector2::new(2.0, 2.0)) > 0.1);
    }

    #[test]
    fn split_pieces_join_where_the_whole_does() {
        let p = Piece::Arc(arc(1.0, 0.0, 2.0, 0.5, 2.0, false));
        let (a, b) = p.split(0.3);
        assert!((a.end() - b.start()).norm() < 1e-15);
        assert!((b.end() - p.end()).norm() < 1e-14);
        assert!((a.length() + b.length() - p.length()).abs() < 1e-14);
    }
}
