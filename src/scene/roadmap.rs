//! The free space's roadmap: shortest planar paths of the contact point
//! (docs/MATH.md §11b). The grown obstacles are bounded by circular arcs
//! (grown discs, convex polygon corners rounded by the margin) and straight
//! offsets of polygon edges, and the workspace is convex, so a shortest
//! path is a chain of segments tangent to those circles and arcs along
//! them. The roadmap is that tangent graph: point–circle and circle–circle
//! tangents that keep the asked clearance, and arcs between consecutive
//! tangent points of one circle, each way round; Dijkstra finds the path.
//! Start and goal are connected in the free space (at that clearance)
//! exactly when the graph connects them.

use super::free::{Circle, FreeSpace};
use super::piece::{perp, Arc, Piece};
use crate::numeric::{atan2, sin_cos};
use nalgebra::Vector2;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::f64::consts::TAU;

/// A planar path of the contact point.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarPath {
    /// Its pieces, start to goal.
    pub pieces: Vec<Piece>,
    /// Its length, world units.
    pub length: f64,
}

/// A node: a tangent point on a circle, travelled one way round it (the
/// point itself is in its edges' pieces).
#[derive(Debug, Clone, Copy)]
struct Node {
    /// `None` for the start or the goal.
    circle: Option<usize>,
    ccw: bool,
    /// Angle of the point about the circle's centre.
    angle: f64,
}

/// An edge to node `to`, tracing `piece`.
#[derive(Debug, Clone, Copy)]
struct Edge {
    to: usize,
    piece: Piece,
}

/// Points where lines through `q` touch the circle (none from inside).
fn point_tangents(q: &Vector2<f64>, c: &Circle) -> Vec<Vector2<f64>> {
    let d = q - c.centre;
    let dist = d.norm();
    if dist <= c.radius {
        return vec![];
    }
    let u = d / dist;
    let cos = c.radius / dist;
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    [1.0, -1.0]
        .iter()
        .map(|s| c.centre + (u * cos + perp(&u) * (s * sin)) * c.radius)
        .collect()
}

/// The common tangent segments of two circles: `(on a, on b)`; outer ones
/// when the circles do not nest, inner ones when they are apart.
fn bitangents(a: &Circle, b: &Circle) -> Vec<(Vector2<f64>, Vector2<f64>)> {
    let d = b.centre - a.centre;
    let dist = d.norm();
    let mut out = vec![];
    if dist == 0.0 {
        return out;
    }
    let u = d / dist;
    // The unit normal n of a tangent line has n·u = (r_a − s r_b)/d and
    // touches a at c_a + r_a n, b at c_b + s r_b n (s = 1 outer, −1 inner).
    for s in [1.0, -1.0] {
        let cos = (a.radius - s * b.radius) / dist;
        if cos.abs() > 1.0 {
            continue;
        }
        let sin = (1.0 - cos * cos).max(0.0).sqrt();
        for t in [1.0, -1.0] {
            let n = u * cos + perp(&u) * (t * sin);
            out.push((a.centre + n * a.radius, b.centre + n * (s * b.radius)));
        }
    }
    out
}

/// The arc of `c` from the point at `from` (angle about the centre),
/// sweeping `sweep ≥ 0` the way `ccw` says.
fn circle_arc(c: &Circle, from: f64, sweep: f64, ccw: bool) -> Piece {
    let (s, co) = sin_cos(from);
    let radial = Vector2::new(co, s);
    Piece::Arc(Arc {
        start: c.centre + radial * c.radius,
        tangent: if ccw { perp(&radial) } else { -perp(&radial) },
        normal: -radial,
        radius: c.radius,
        sweep,
    })
}

#[derive(PartialEq)]
struct Queued(f64, usize);

impl Eq for Queued {}

impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Queued {
    fn cmp(&self, other: &Self) -> Ordering {
        // A min-heap on the distance; ties by node for determinism.
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

/// The shortest path from `a` to `b` whose every point keeps a clearance
/// of at least `need` (world units, ≥ 0), or `None` when the free space at
/// that clearance does not connect them (or `a` or `b` lacks it).
pub fn shortest_path(
    free: &FreeSpace,
    a: Vector2<f64>,
    b: Vector2<f64>,
    need: f64,
) -> Option<PlanarPath> {
    // Tangent points are rounded; a piece may touch its own circles by
    // a few ulps of the scene's coordinates less than `need`.
    let tol = 1e-12 * free.scale();
    let floor = need - tol;
    if free.point(&a).value < floor || free.point(&b).value < floor {
        return None;
    }
    if a == b {
        return Some(PlanarPath {
            pieces: vec![],
            length: 0.0,
        });
    }
    let circles: Vec<Circle> = free
        .circles()
        .iter()
        .map(|c| Circle {
            radius: c.radius + need,
            ..*c
        })
        .collect();
    let mut nodes: Vec<Node> = vec![
        Node {
            circle: None,
            ccw: true,
            angle: 0.0,
        },
        Node {
            circle: None,
            ccw: true,
            angle: 0.0,
        },
    ];
    let mut edges: Vec<Vec<Edge>> = vec![vec![], vec![]];
    let add_node = |nodes: &mut Vec<Node>,
                    edges: &mut Vec<Vec<Edge>>,
                    i: usize,
                    ccw: bool,
                    p: Vector2<f64>| {
        let c = &circles[i];
        let r = p - c.centre;
        nodes.push(Node {
            circle: Some(i),
            ccw,
            angle: atan2(r.y, r.x),
        });
        edges.push(vec![]);
        nodes.len() - 1
    };
    let cross = |x: &Vector2<f64>, y: &Vector2<f64>| x.x * y.y - x.y * y.x;
    let direct = Piece::Line(a, b);
    if !free.blocked(&direct, floor) {
        edges[0].push(Edge {
            to: 1,
            piece: direct,
        });
    }
    for (i, c) in circles.iter().enumerate() {
        for p in point_tangents(&a, c) {
            let piece = Piece::Line(a, p);
            if !free.blocked(&piece, floor) {
                let ccw = cross(&(p - c.centre), &(p - a)) > 0.0;
                let n = add_node(&mut nodes, &mut edges, i, ccw, p);
                edges[0].push(Edge { to: n, piece });
            }
        }
        for p in point_tangents(&b, c) {
            let piece = Piece::Line(p, b);
            if !free.blocked(&piece, floor) {
                let ccw = cross(&(p - c.centre), &(b - p)) > 0.0;
                let n = add_node(&mut nodes, &mut edges, i, ccw, p);
                edges[n].push(Edge { to: 1, piece });
            }
        }
    }
    for i in 0..circles.len() {
        for j in i + 1..circles.len() {
            for (p, q) in bitangents(&circles[i], &circles[j]) {
                let piece = Piece::Line(p, q);
                if free.blocked(&piece, floor) {
                    continue;
                }
                let w = q - p;
                let ccw_i = cross(&(p - circles[i].centre), &w) > 0.0;
                let ccw_j = cross(&(q - circles[j].centre), &w) > 0.0;
                let from = add_node(&mut nodes, &mut edges, i, ccw_i, p);
                let to = add_node(&mut nodes, &mut edges, j, ccw_j, q);
                edges[from].push(Edge { to, piece });
                let back_from = add_node(&mut nodes, &mut edges, j, !ccw_j, q);
                let back_to = add_node(&mut nodes, &mut edges, i, !ccw_i, p);
                edges[back_from].push(Edge {
                    to: back_to,
                    piece: Piece::Line(q, p),
                });
            }
        }
    }
    // Rings: the nodes of one circle and direction, in travel order, each
    // joined to the next by the arc between them if it is free.
    let mut rings: Vec<Vec<usize>> = vec![vec![]; 2 * circles.len()];
    for (k, n) in nodes.iter().enumerate() {
        if let Some(i) = n.circle {
            rings[2 * i + usize::from(n.ccw)].push(k);
        }
    }
    for (r, ring) in rings.iter_mut().enumerate() {
        if ring.len() < 2 {
            continue;
        }
        let ccw = r % 2 == 1;
        let c = circles[r / 2];
        ring.sort_by(|&x, &y| {
            let o = nodes[x].angle.total_cmp(&nodes[y].angle).then(x.cmp(&y));
            if ccw {
                o
            } else {
                o.reverse()
            }
        });
        for k in 0..ring.len() {
            let (from, to) = (ring[k], ring[(k + 1) % ring.len()]);
            let turn = nodes[to].angle - nodes[from].angle;
            let sweep = if ccw { turn } else { -turn }.rem_euclid(TAU);
            let piece = circle_arc(&c, nodes[from].angle, sweep, ccw);
            if !free.blocked(&piece, floor) {
                edges[from].push(Edge { to, piece });
            }
        }
    }
    // Dijkstra from the start (node 0) to the goal (node 1).
    let mut dist = vec![f64::INFINITY; nodes.len()];
    let mut prev: Vec<Option<(usize, Piece)>> = vec![None; nodes.len()];
    let mut heap = BinaryHeap::new();
    dist[0] = 0.0;
    heap.push(Queued(0.0, 0));
    while let Some(Queued(d, k)) = heap.pop() {
        if d > dist[k] {
            continue;
        }
        if k == 1 {
            break;
        }
        for e in &edges[k] {
            let nd = d + e.piece.length();
            if nd < dist[e.to] {
                dist[e.to] = nd;
                prev[e.to] = Some((k, e.piece));
                heap.push(Queued(nd, e.to));
            }
        }
    }
    if !dist[1].is_finite() {
        return None;
    }
    let mut pieces = vec![];
    let mut k = 1;
    while let Some((p, piece)) = prev[k] {
        if piece.length() > 0.0 {
            pieces.push(piece);
        }
        k = p;
    }
    pieces.reverse();
    Some(PlanarPath {
        pieces,
        length: dist[1],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Obstacle, Scene, Workspace};
    use std::f64::consts::PI;

    fn free(obstacles: Vec<Obstacle>, workspace: Option<Workspace>, margin: f64) -> FreeSpace {
        FreeSpace::new(&Scene::new(workspace, obstacles, None).unwrap(), margin)
    }

    #[test]
    fn round_a_post_the_path_hugs_the_grown_disc() {
        let f = free(
            vec![Obstacle::Disc {
                center: [0.0, 0.0],
                radius: 1.0,
            }],
            None,
            1.0,
        );
        let (a, b) = (Vector2::new(-4.0, 0.0), Vector2::new(4.0, 0.0));
        let p = shortest_path(&f, a, b, 0.0).unwrap();
        // Two tangents of length √(16 − 4) and an arc of 2·(π/2 − acos(1/2)).
        let want = 2.0 * 12f64.sqrt() + 2.0 * (PI / 2.0 - PI / 3.0) * 2.0;
        assert!((p.length - want).abs() < 1e-12, "{} {want}", p.length);
        assert_eq!(p.pieces.len(), 3);
        assert!((p.pieces[0].start() - a).norm() < 1e-15);
        assert!((p.pieces[2].end() - b).norm() < 1e-12);
        for w in p.pieces.windows(2) {
            assert!((w[0].end() - w[1].start()).norm() < 1e-12);
        }
    }

    #[test]
    fn a_wall_with_a_gap_is_passed_through_the_gap_and_without_one_not() {
        let wall = |gap: f64| {
            vec![
                Obstacle::Polygon {
                    points: vec![[-0.2, -10.0], [0.2, -10.0], [0.2, -gap], [-0.2, -gap]],
                },
                Obstacle::Polygon {
                    points: vec![[-0.2, gap], [0.2, gap], [0.2, 10.0], [-0.2, 10.0]],
                },
            ]
        };
        let ws = Some(Workspace::Box {
            min: [-5.0, -8.0],
            max: [5.0, 8.0],
        });
        let (a, b) = (Vector2::new(-3.0, 3.0), Vector2::new(3.0, 3.0));
        // Gap 2.2 − 2 margins of 1: free width 0.2 for the contact point.
        let f = free(wall(1.1), ws.clone(), 1.0);
        let p = shortest_path(&f, a, b, 0.0).unwrap();
        assert!(p.length > 6.0 && p.length < 10.0, "{}", p.length);
        assert!(shortest_path(&f, a, b, 0.05).is_some());
        assert!(shortest_path(&f, a, b, 0.11).is_none());
        let closed = free(wall(0.9), ws, 1.0);
        assert!(shortest_path(&closed, a, b, 0.0).is_none());
    }

    #[test]
    fn a_polygon_is_passed_round_its_convex_corners() {
        let f = free(
            vec![Obstacle::Polygon {
                points: vec![[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]],
            }],
            None,
            0.5,
        );
        let p = shortest_path(&f, Vector2::new(-3.0, 0.0), Vector2::new(3.0, 0.0), 0.0).unwrap();
        let check: Vec<f64> = p.pieces.iter().map(|x| f.piece(x).value).collect();
        assert!(check.iter().all(|&c| c > -1e-12), "{check:?}");
        assert!(p.length > 6.0 && p.length < 8.0);
    }
}
