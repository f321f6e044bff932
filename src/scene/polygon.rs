//! Simple polygons: orientation, inside test, the self-intersection test a
//! scene's validation runs, and the convex corners the free-space roadmap
//! wraps around.

use nalgebra::Vector2;

fn cross(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Twice the signed area (positive for counter-clockwise points).
pub(super) fn twice_area(points: &[Vector2<f64>]) -> f64 {
    let n = points.len();
    (0..n)
        .map(|i| cross(&points[i], &points[(i + 1) % n]))
        .sum()
}

/// Whether `q` lies strictly inside (crossing number; points on an edge
/// may go either way, which the margin makes irrelevant: they are at
/// distance 0 < margin from the edge).
pub(super) fn contains(points: &[Vector2<f64>], q: &Vector2<f64>) -> bool {
    let n = points.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (&points[i], &points[(i + 1) % n]);
        if (a.y > q.y) != (b.y > q.y) {
            let x = a.x + (q.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if q.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Whether the closed segments `a b` and `c d` have a point in common.
fn meet(a: &Vector2<f64>, b: &Vector2<f64>, c: &Vector2<f64>, d: &Vector2<f64>) -> bool {
    let o1 = cross(&(b - a), &(c - a));
    let o2 = cross(&(b - a), &(d - a));
    let o3 = cross(&(d - c), &(a - c));
    let o4 = cross(&(d - c), &(b - c));
    let on = |p: &Vector2<f64>, q: &Vector2<f64>, r: &Vector2<f64>| {
        // r on the segment p q, given that the three are collinear.
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    if ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0))
        && ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))
    {
        return true;
    }
    (o1 == 0.0 && on(a, b, c))
        || (o2 == 0.0 && on(a, b, d))
        || (o3 == 0.0 && on(c, d, a))
        || (o4 == 0.0 && on(c, d, b))
}

/// The first pair of edges `(i, j)` (edge `i` from point `i` to `i + 1`)
/// that meet other than at the corner they share, or `None` for a simple
/// polygon. Adjacent edges meet wrongly when the second turns back along
/// the first.
pub(super) fn first_crossing(points: &[Vector2<f64>]) -> Option<(usize, usize)> {
    let n = points.len();
    let edge = |i: usize| (&points[i], &points[(i + 1) % n]);
    for i in 0..n {
        let (a, b) = edge(i);
        let (_, c) = edge((i + 1) % n);
        // Adjacent: collinear and doubling back.
        if cross(&(a - b), &(c - b)) == 0.0 && (a - b).dot(&(c - b)) > 0.0 {
            return Some((i, (i + 1) % n));
        }
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue; // adjacent through the closing corner
            }
            let (c, d) = edge(j);
            if meet(a, b, c, d) {
                return Some((i, j));
            }
        }
    }
    None
}

/// The corners where the polygon turns outward (convex corners), which
/// the grown obstacle's boundary rounds by an arc of the margin's radius.
pub(super) fn convex_corners(points: &[Vector2<f64>]) -> Vec<usize> {
    let n = points.len();
    let sign = twice_area(points).signum();
    (0..n)
        .filter(|&i| {
            let (a, b, c) = (&points[(i + n - 1) % n], &points[i], &points[(i + 1) % n]);
            cross(&(b - a), &(c - b)) * sign > 0.0
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(xy: &[(f64, f64)]) -> Vec<Vector2<f64>> {
        xy.iter().map(|&(x, y)| Vector2::new(x, y)).collect()
    }

    #[test]
    fn a_bow_tie_crosses_and_a_square_does_not() {
        let square = pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
        assert_eq!(first_crossing(&square), None);
        let bow = pts(&[(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)]);
        assert_eq!(first_crossing(&bow), Some((0, 2)));
        // Collinear points are allowed; turning back along an edge is not.
        let collinear = pts(&[(0.0, 0.0), (0.5, 0.0), (1.0, 0.0), (1.0, 1.0)]);
        assert_eq!(first_crossing(&collinear), None);
        let spike = pts(&[(0.0, 0.0), (2.0, 0.0), (1.0, 0.0), (1.0, 1.0)]);
        assert!(first_crossing(&spike).is_some());
        // A vertex touching another edge is a self-intersection.
        let touch = pts(&[(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (1.0, 0.0), (0.0, 2.0)]);
        assert!(first_crossing(&touch).is_some());
    }

    #[test]
    fn inside_orientation_and_convex_corners() {
        // An L, clockwise: the inner corner (1, 1) is not convex.
        let l = pts(&[
            (0.0, 0.0),
            (0.0, 2.0),
            (1.0, 2.0),
            (1.0, 1.0),
            (2.0, 1.0),
            (2.0, 0.0),
        ]);
        assert!(twice_area(&l) < 0.0);
        assert!(contains(&l, &Vector2::new(0.5, 1.5)));
        assert!(!contains(&l, &Vector2::new(1.5, 1.5)));
        assert_eq!(convex_corners(&l), vec![0, 1, 2, 4, 5]);
    }
}
