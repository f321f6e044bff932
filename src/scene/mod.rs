//! Scenes: where on the lower plate the contact point may go. A scene has
//! an optional workspace (a box or a disc the contact point stays inside,
//! boundary included), obstacles (discs and simple polygons the contact
//! point keeps a margin from) and that margin. Geometry only, in world
//! units: validation (the constructor), distances and the exact path
//! check in closed form (`piece`, `free`, `stroke`), and the free space's
//! roadmap for connectivity and shortest planar paths (`roadmap`).
//! docs/MATH.md §11 is the mathematics.

mod free;
mod piece;
mod polygon;
mod roadmap;
mod stroke;

pub use free::{Clearance, FreeSpace, Limit};
pub use piece::{point_segment, segment_segment, Arc, Piece};
pub use roadmap::{shortest_path, PlanarPath};
pub use stroke::{check_path, piece_of, PathCheck, Stroke, CLEARANCE_TOLERANCE};

use crate::numeric::Short;
use nalgebra::Vector2;
use serde::Serialize;
use thiserror::Error;

/// Most corners a scene may have in all (a disc obstacle counts one, a
/// polygon its points): the roadmap's cost grows with their cube.
pub const MAX_SCENE_CORNERS: usize = 256;

/// The region the contact point stays inside (boundary included).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Workspace {
    /// The box `min ≤ (x, y) ≤ max`.
    Box {
        /// Lower corner.
        min: [f64; 2],
        /// Upper corner.
        max: [f64; 2],
    },
    /// The disc `|(x, y) − center| ≤ radius`.
    Disc {
        /// Centre.
        center: [f64; 2],
        /// Radius.
        radius: f64,
    },
}

/// A region of the lower plate the body must not touch.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Obstacle {
    /// A disc (a post).
    Disc {
        /// Centre.
        center: [f64; 2],
        /// Radius.
        radius: f64,
    },
    /// A simple polygon, either orientation, convex or not.
    Polygon {
        /// Its corners, without a repeated closing point.
        points: Vec<[f64; 2]>,
    },
}

/// Why a scene is invalid; `field` names the part, e.g. `obstacles[2].points`.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SceneError {
    /// A number is NaN or infinite.
    #[error("{field}: not a finite number")]
    NonFinite {
        /// Where.
        field: String,
    },
    /// A radius or the margin is not positive.
    #[error("{field}: must be > 0, got {}", Short(*.value))]
    NotPositive {
        /// Where.
        field: String,
        /// The value given.
        value: f64,
    },
    /// A box whose `min` is not below its `max` on some axis.
    #[error("{field}: the box has no interior (min {} is not below max {} in {axis})", Short(*.min), Short(*.max))]
    EmptyBox {
        /// Where.
        field: String,
        /// `x` or `y`.
        axis: &'static str,
        /// Its lower bound on that axis.
        min: f64,
        /// Its upper bound on that axis.
        max: f64,
    },
    /// A polygon with fewer than three points (after dropping a repeated
    /// closing point).
    #[error("{field}: a polygon needs at least 3 points, got {count}")]
    TooFewPoints {
        /// Where.
        field: String,
        /// How many it has.
        count: usize,
    },
    /// A point equal to the one before it.
    #[error("{field}: points[{index}] repeats the point before it")]
    RepeatedPoint {
        /// Where.
        field: String,
        /// The repeated point's index.
        index: usize,
    },
    /// Two edges that meet other than at a shared corner (edge `i` runs
    /// from `points[i]` to the next point).
    #[error("{field}: the polygon is not simple: edges {first} and {second} meet")]
    SelfIntersecting {
        /// Where.
        field: String,
        /// One edge.
        first: usize,
        /// The other.
        second: usize,
    },
    /// A polygon whose points all lie on one line.
    #[error("{field}: the polygon has no area (its points lie on one line)")]
    NoArea {
        /// Where.
        field: String,
    },
    /// More corners than [`MAX_SCENE_CORNERS`].
    #[error(
        "obstacles: {count} corners in all, more than {} (a disc counts one)",
        MAX_SCENE_CORNERS
    )]
    TooManyCorners {
        /// How many there are.
        count: usize,
    },
}

/// A validated scene. The margin is optional here: its default depends on
/// what rolls (the ball's radius, a body's circumradius) and is resolved
/// by the planner.
///
/// ```
/// use plateball::{Obstacle, Scene, Workspace};
/// let s = Scene::new(
///     Some(Workspace::Box { min: [-3.0, -3.0], max: [3.0, 3.0] }),
///     vec![Obstacle::Polygon { points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 0.0]] }],
///     None,
/// ).unwrap();
/// // The repeated closing point is dropped.
/// assert!(matches!(&s.obstacles()[0], Obstacle::Polygon { points } if points.len() == 3));
/// let bow = Obstacle::Polygon { points: vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]] };
/// assert_eq!(Scene::new(None, vec![bow], None).unwrap_err().to_string(),
///            "obstacles[0].points: the polygon is not simple: edges 0 and 2 meet");
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scene {
    #[serde(skip_serializing_if = "Option::is_none")]
    workspace: Option<Workspace>,
    obstacles: Vec<Obstacle>,
    #[serde(skip_serializing_if = "Option::is_none")]
    margin: Option<f64>,
}

fn finite(values: &[f64], field: &str) -> Result<(), SceneError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(SceneError::NonFinite {
            field: field.into(),
        })
    }
}

fn positive(value: f64, field: &str) -> Result<(), SceneError> {
    finite(&[value], field)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(SceneError::NotPositive {
            field: field.into(),
            value,
        })
    }
}

impl Scene {
    /// Validates a scene (errors name the field) and drops a polygon's
    /// repeated closing point.
    pub fn new(
        workspace: Option<Workspace>,
        obstacles: Vec<Obstacle>,
        margin: Option<f64>,
    ) -> Result<Self, SceneError> {
        match &workspace {
            Some(Workspace::Box { min, max }) => {
                finite(min, "workspace.min")?;
                finite(max, "workspace.max")?;
                for (axis, i) in [("x", 0), ("y", 1)] {
                    if min[i] >= max[i] {
                        return Err(SceneError::EmptyBox {
                            field: "workspace".into(),
                            axis,
                            min: min[i],
                            max: max[i],
                        });
                    }
                }
            }
            Some(Workspace::Disc { center, radius }) => {
                finite(center, "workspace.center")?;
                positive(*radius, "workspace.radius")?;
            }
            None => {}
        }
        let mut out = Vec::with_capacity(obstacles.len());
        let mut corners = 0usize;
        for (i, obstacle) in obstacles.into_iter().enumerate() {
            let field = format!("obstacles[{i}]");
            match obstacle {
                Obstacle::Disc { center, radius } => {
                    finite(&center, &format!("{field}.center"))?;
                    positive(radius, &format!("{field}.radius"))?;
                    corners += 1;
                    out.push(Obstacle::Disc { center, radius });
                }
                Obstacle::Polygon { mut points } => {
                    let field = format!("{field}.points");
                    for (j, p) in points.iter().enumerate() {
                        finite(p, &format!("{field}[{j}]"))?;
                    }
                    if points.len() > 1 && points.first() == points.last() {
                        points.pop();
                    }
                    if points.len() < 3 {
                        return Err(SceneError::TooFewPoints {
                            field,
                            count: points.len(),
                        });
                    }
                    if let Some(j) = (1..points.len()).find(|&j| points[j] == points[j - 1]) {
                        return Err(SceneError::RepeatedPoint { field, index: j });
                    }
                    corners += points.len();
                    if corners > MAX_SCENE_CORNERS {
                        return Err(SceneError::TooManyCorners { count: corners });
                    }
                    let v = vectors(&points);
                    let flat = v.iter().all(|p| (p - v[0]).perp(&(v[1] - v[0])) == 0.0);
                    if flat {
                        return Err(SceneError::NoArea { field });
                    }
                    if let Some((first, second)) = polygon::first_crossing(&v) {
                        return Err(SceneError::SelfIntersecting {
                            field,
                            first,
                            second,
                        });
                    }
                    if polygon::twice_area(&v) == 0.0 {
                        return Err(SceneError::NoArea { field });
                    }
                    out.push(Obstacle::Polygon { points });
                }
            }
            if corners > MAX_SCENE_CORNERS {
                return Err(SceneError::TooManyCorners { count: corners });
            }
        }
        if let Some(m) = margin {
            positive(m, "margin")?;
        }
        Ok(Self {
            workspace,
            obstacles: out,
            margin,
        })
    }

    /// The workspace, if any.
    pub fn workspace(&self) -> Option<&Workspace> {
        self.workspace.as_ref()
    }

    /// The obstacles, in the request's order (indices name them).
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// The margin as given (`None`: the default of what rolls).
    pub fn margin(&self) -> Option<f64> {
        self.margin
    }

    /// The same scene with the margin set (resolved).
    pub fn with_margin(&self, margin: f64) -> Result<Self, SceneError> {
        positive(margin, "margin")?;
        Ok(Self {
            margin: Some(margin),
            ..self.clone()
        })
    }

    /// Whether it constrains anything (a workspace or an obstacle).
    pub fn is_empty(&self) -> bool {
        self.workspace.is_none() && self.obstacles.is_empty()
    }

    /// The largest absolute coordinate or size in the scene (for range
    /// checks against the ball's size).
    pub fn extent(&self) -> f64 {
        let mut m = 0.0f64;
        let mut add = |xs: &[f64]| {
            for x in xs {
                m = m.max(x.abs());
            }
        };
        match &self.workspace {
            Some(Workspace::Box { min, max }) => {
                add(min);
                add(max);
            }
            Some(Workspace::Disc { center, radius }) => {
                add(center);
                add(&[*radius]);
            }
            None => {}
        }
        for o in &self.obstacles {
            match o {
                Obstacle::Disc { center, radius } => {
                    add(center);
                    add(&[*radius]);
                }
                Obstacle::Polygon { points } => points.iter().for_each(|p| add(p)),
            }
        }
        if let Some(margin) = self.margin {
            add(&[margin]);
        }
        m
    }
}

fn vectors(points: &[[f64; 2]]) -> Vec<Vector2<f64>> {
    points.iter().map(|p| Vector2::new(p[0], p[1])).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn polygon(points: &[[f64; 2]]) -> Obstacle {
        Obstacle::Polygon {
            points: points.to_vec(),
        }
    }

    #[test]
    fn validation_names_the_field() {
        let bad = |w: Option<Workspace>, o: Vec<Obstacle>, m: Option<f64>| {
            Scene::new(w, o, m).unwrap_err().to_string()
        };
        assert_eq!(
            bad(
                Some(Workspace::Box {
                    min: [0.0, 1.0],
                    max: [2.0, 1.0]
                }),
                vec![],
                None
            ),
            "workspace: the box has no interior (min 1 is not below max 1 in y)"
        );
        assert_eq!(
            bad(
                Some(Workspace::Disc {
                    center: [0.0, f64::NAN],
                    radius: 1.0
                }),
                vec![],
                None
            ),
            "workspace.center: not a finite number"
        );
        assert_eq!(
            bad(
                None,
                vec![Obstacle::Disc {
                    center: [0.0, 0.0],
                    radius: 0.0
                }],
                None
            ),
            "obstacles[0].radius: must be > 0, got 0"
        );
        assert_eq!(
            bad(
                None,
                vec![polygon(&[[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]])],
                None
            ),
            "obstacles[0].points: a polygon needs at least 3 points, got 2"
        );
        assert_eq!(
            bad(
                None,
                vec![polygon(&[[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]])],
                None
            ),
            "obstacles[0].points: points[2] repeats the point before it"
        );
        assert_eq!(
            bad(
                None,
                vec![polygon(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]])],
                None
            ),
            "obstacles[0].points: the polygon has no area (its points lie on one line)"
        );
        assert_eq!(bad(None, vec![], Some(-1.0)), "margin: must be > 0, got -1");
        let many: Vec<Obstacle> = (0..=MAX_SCENE_CORNERS)
            .map(|i| Obstacle::Disc {
                center: [i as f64, 0.0],
                radius: 0.1,
            })
            .collect();
        assert!(bad(None, many, None).starts_with("obstacles: 257 corners"));
    }
}
