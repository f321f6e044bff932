//! The free space of a scene at a margin: the contact point's clearance,
//! at a point or over a whole piece, in closed form (docs/MATH.md §11a).
//!
//! A disc obstacle of radius `R` grown by the margin `m` is the disc of
//! radius `R + m`; a polygon grown by `m` is the polygon together with the
//! capsules of radius `m` around its edges. So a point's clearance is the
//! least of `|q − c| − R − m` over the discs, `dist(q, edge) − m` over the
//! polygon edges (negative inside a polygon) and, for the workspace, its
//! distance inside the boundary; a piece's clearance is the least over the
//! piece. With `m > 0` a piece that starts outside a polygon and keeps
//! `dist ≥ m` from its edges never enters it, so edges and one start point
//! decide polygons.

use super::piece::{point_segment, Piece};
use super::polygon;
use super::{Obstacle, Scene, Workspace};
use nalgebra::Vector2;

/// What limits a clearance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// The obstacle of this index.
    Obstacle(usize),
    /// The workspace boundary.
    Workspace,
}

/// The smallest clearance found and what it comes from (`limit` is `None`
/// and `value` infinite when nothing constrains).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    /// Distance to the nearest obstacle minus the margin, or to the
    /// workspace boundary from inside; negative where a constraint breaks.
    pub value: f64,
    /// Where the value comes from.
    pub limit: Option<Limit>,
}

impl Clearance {
    const NONE: Clearance = Clearance {
        value: f64::INFINITY,
        limit: None,
    };

    fn take(&mut self, value: f64, limit: Limit) {
        if value < self.value {
            self.value = value;
            self.limit = Some(limit);
        }
    }
}

#[derive(Debug, Clone)]
struct Disc {
    centre: Vector2<f64>,
    /// Obstacle radius plus margin.
    reach: f64,
    obstacle: usize,
}

#[derive(Debug, Clone)]
struct Edge {
    a: Vector2<f64>,
    b: Vector2<f64>,
    obstacle: usize,
}

/// A circle the free space's boundary may follow: a disc obstacle grown
/// by the margin, or a convex polygon corner with the margin's radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Circle {
    pub centre: Vector2<f64>,
    pub radius: f64,
    pub obstacle: usize,
}

/// A scene's free space at a margin.
#[derive(Debug, Clone)]
pub struct FreeSpace {
    margin: f64,
    discs: Vec<Disc>,
    edges: Vec<Edge>,
    polygons: Vec<(usize, Vec<Vector2<f64>>)>,
    workspace: Option<Workspace>,
    circles: Vec<Circle>,
    scale: f64,
}

fn v(p: &[f64; 2]) -> Vector2<f64> {
    Vector2::new(p[0], p[1])
}

/// Lower bound of the distance from a box to a point set whose box is
/// `(lo, hi)`.
fn box_gap(a: &(Vector2<f64>, Vector2<f64>), lo: &Vector2<f64>, hi: &Vector2<f64>) -> f64 {
    let dx = (lo.x - a.1.x).max(a.0.x - hi.x).max(0.0);
    let dy = (lo.y - a.1.y).max(a.0.y - hi.y).max(0.0);
    dx.max(dy)
}

impl FreeSpace {
    /// The free space of `scene` at `margin` (> 0, world units).
    pub fn new(scene: &Scene, margin: f64) -> Self {
        let mut discs = vec![];
        let mut edges = vec![];
        let mut polygons = vec![];
        let mut circles = vec![];
        let mut scale = margin;
        for (i, o) in scene.obstacles().iter().enumerate() {
            match o {
                Obstacle::Disc { center, radius } => {
                    discs.push(Disc {
                        centre: v(center),
                        reach: radius + margin,
                        obstacle: i,
                    });
                    circles.push(Circle {
                        centre: v(center),
                        radius: radius + margin,
                        obstacle: i,
                    });
                    scale = scale.max(center[0].abs()).max(center[1].abs()).max(*radius);
                }
                Obstacle::Polygon { points } => {
                    let pts: Vec<Vector2<f64>> = points.iter().map(v).collect();
                    let n = pts.len();
                    for k in 0..n {
                        edges.push(Edge {
                            a: pts[k],
                            b: pts[(k + 1) % n],
                            obstacle: i,
                        });
                        scale = scale.max(pts[k].amax());
                    }
                    for k in polygon::convex_corners(&pts) {
                        circles.push(Circle {
                            centre: pts[k],
                            radius: margin,
                            obstacle: i,
                        });
                    }
                    polygons.push((i, pts));
                }
            }
        }
        if let Some(w) = scene.workspace() {
            scale = scale.max(match w {
                Workspace::Box { min, max } => v(min).amax().max(v(max).amax()),
                Workspace::Disc { center, radius } => v(center).amax() + radius,
            });
        }
        Self {
            margin,
            discs,
            edges,
            polygons,
            workspace: scene.workspace().cloned(),
            circles,
            scale,
        }
    }

    /// The margin.
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// The largest coordinate or size in the scene (at least the margin).
    pub fn scale(&self) -> f64 {
        self.scale
    }

    pub(crate) fn circles(&self) -> &[Circle] {
        &self.circles
    }

    /// The clearance of the point `q`.
    pub fn point(&self, q: &Vector2<f64>) -> Clearance {
        let mut c = Clearance::NONE;
        for d in &self.discs {
            c.take((q - d.centre).norm() - d.reach, Limit::Obstacle(d.obstacle));
        }
        for e in &self.edges {
            c.take(
                point_segment(q, &e.a, &e.b) - self.margin,
                Limit::Obstacle(e.obstacle),
            );
        }
        for (i, pts) in &self.polygons {
            if polygon::contains(pts, q) {
                let inside = (0..pts.len())
                    .map(|k| point_segment(q, &pts[k], &pts[(k + 1) % pts.len()]))
                    .fold(f64::INFINITY, f64::min);
                c.take(-inside - self.margin, Limit::Obstacle(*i));
            }
        }
        if let Some(w) = &self.workspace {
            c.take(inside_workspace(w, q), Limit::Workspace);
        }
        c
    }

    /// The clearance of a whole piece: the least over its points.
    pub fn piece(&self, piece: &Piece) -> Clearance {
        self.scan(piece, f64::INFINITY, false)
    }

    /// Whether some point of `piece` has a clearance below `need`.
    pub fn blocked(&self, piece: &Piece, need: f64) -> bool {
        self.scan(piece, need, true).value < need
    }

    /// The least clearance over `piece`, skipping whatever cannot come
    /// below `bound` (and the current least); with `early`, stops at the
    /// first value below `bound`.
    fn scan(&self, piece: &Piece, bound: f64, early: bool) -> Clearance {
        let mut c = Clearance::NONE;
        let bounds = piece.bounds();
        let limit = |c: &Clearance| c.value.min(bound);
        for d in &self.discs {
            let r = d.reach + limit(&c);
            if box_gap(
                &bounds,
                &(d.centre.add_scalar(-r)),
                &(d.centre.add_scalar(r)),
            ) > 0.0
            {
                continue;
            }
            c.take(
                piece.distance_to_point(&d.centre) - d.reach,
                Limit::Obstacle(d.obstacle),
            );
            if early && c.value < bound {
                return c;
            }
        }
        for e in &self.edges {
            let r = self.margin + limit(&c);
            if box_gap(
                &bounds,
                &(e.a.inf(&e.b).add_scalar(-r)),
                &(e.a.sup(&e.b).add_scalar(r)),
            ) > 0.0
            {
                continue;
            }
            c.take(
                piece.distance_to_segment(&e.a, &e.b) - self.margin,
                Limit::Obstacle(e.obstacle),
            );
            if early && c.value < bound {
                return c;
            }
        }
        let start = piece.start();
        for (i, pts) in &self.polygons {
            if polygon::contains(pts, &start) {
                c.take(-self.margin, Limit::Obstacle(*i));
            }
        }
        if let Some(w) = &self.workspace {
            let slack = match w {
                Workspace::Box { min, max } => {
                    let (x, y) = (Vector2::x(), Vector2::y());
                    // The least coordinate over the piece is −max(−u·X).
                    (max[0] - piece.max_along(&x))
                        .min(-piece.max_along(&-x) - min[0])
                        .min(max[1] - piece.max_along(&y))
                        .min(-piece.max_along(&-y) - min[1])
                }
                Workspace::Disc { center, radius } => radius - piece.max_distance_from(&v(center)),
            };
            c.take(slack, Limit::Workspace);
        }
        c
    }
}

/// How far `q` lies inside the workspace boundary (negative outside).
pub(crate) fn inside_workspace(w: &Workspace, q: &Vector2<f64>) -> f64 {
    match w {
        Workspace::Box { min, max } => (q.x - min[0])
            .min(max[0] - q.x)
            .min(q.y - min[1])
            .min(max[1] - q.y),
        Workspace::Disc { center, radius } => radius - (q - v(center)).norm(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene() -> Scene {
        Scene::new(
            Some(Workspace::Box {
                min: [-5.0, -5.0],
                max: [5.0, 5.0],
            }),
            vec![
                Obstacle::Disc {
                    center: [2.0, 0.0],
                    radius: 0.5,
                },
                Obstacle::Polygon {
                    points: vec![[-3.0, -1.0], [-2.0, -1.0], [-2.0, 1.0], [-3.0, 1.0]],
                },
            ],
            None,
        )
        .unwrap()
    }

    #[test]
    fn point_clearances() {
        let f = FreeSpace::new(&scene(), 1.0);
        let c = f.point(&Vector2::new(0.0, 0.0));
        assert!((c.value - 0.5).abs() < 1e-15 && c.limit == Some(Limit::Obstacle(0)));
        let c = f.point(&Vector2::new(-0.5, 0.0));
        assert!((c.value - 0.5).abs() < 1e-15 && c.limit == Some(Limit::Obstacle(1)));
        let c = f.point(&Vector2::new(-2.5, 0.0));
        assert!((c.value + 1.5).abs() < 1e-15, "{c:?}");
        let c = f.point(&Vector2::new(0.0, 4.5));
        assert!((c.value - 0.5).abs() < 1e-15 && c.limit == Some(Limit::Workspace));
    }

    #[test]
    fn piece_clearances_find_the_worst_point() {
        let f = FreeSpace::new(&scene(), 1.0);
        // Through the post's grown disc: its centre line comes within 0.
        let through = Piece::Line(Vector2::new(2.0, -3.0), Vector2::new(2.0, 3.0));
        let c = f.piece(&through);
        assert!((c.value + 1.5).abs() < 1e-15 && c.limit == Some(Limit::Obstacle(0)));
        assert!(f.blocked(&through, 0.0));
        // Out of the box.
        let out = Piece::Line(Vector2::new(0.0, 3.0), Vector2::new(0.0, 6.0));
        let c = f.piece(&out);
        assert!((c.value + 1.0).abs() < 1e-15 && c.limit == Some(Limit::Workspace));
        // A piece wholly inside the polygon, far from its edges.
        let big = Scene::new(
            None,
            vec![Obstacle::Polygon {
                points: vec![[-10.0, -10.0], [10.0, -10.0], [0.0, 10.0]],
            }],
            None,
        )
        .unwrap();
        let f = FreeSpace::new(&big, 0.1);
        let inside = Piece::Line(Vector2::new(0.0, 0.0), Vector2::new(0.5, 0.0));
        assert!(f.piece(&inside).value < 0.0);
    }
}
