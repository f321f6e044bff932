//! A request's (and a maneuver's) scene as JSON: `workspace`, `obstacles`
//! and `margin`, read by the request reader's rules (messages name the
//! field; unknown members are refused), and what a page needs to draw and
//! probe a scene ([`SceneInfo`], [`ProbeDoc`]).

use super::json::Json;
use super::read::{choice, field_error, number, numbers, Object};
use super::FormatError;
use crate::planner::{scene_margin, PlanRequest};
use crate::scene::{FreeSpace, Limit, Obstacle, Scene, Workspace};
use serde::Serialize;

#[derive(Clone, Copy)]
enum Kind {
    Box,
    Disc,
    Polygon,
}

/// Reads `workspace`: `{"kind":"box","min":[x,y],"max":[x,y]}` or
/// `{"kind":"disc","center":[x,y],"radius":R}`.
pub(super) fn workspace_of(value: &Json, path: &str) -> Result<Workspace, FormatError> {
    let o = Object::of(value, path)?;
    let kind = choice(
        o.required("kind")?,
        &o.path("kind"),
        &[("box", Kind::Box), ("disc", Kind::Disc)],
    )?;
    Ok(match kind {
        Kind::Box => {
            o.only(&["kind", "min", "max"])?;
            Workspace::Box {
                min: numbers(o.required("min")?, &o.path("min"))?,
                max: numbers(o.required("max")?, &o.path("max"))?,
            }
        }
        _ => {
            o.only(&["kind", "center", "radius"])?;
            Workspace::Disc {
                center: numbers(o.required("center")?, &o.path("center"))?,
                radius: number(o.required("radius")?, &o.path("radius"))?,
            }
        }
    })
}

/// Reads `obstacles`: an array of `{"kind":"disc","center","radius"}` and
/// `{"kind":"polygon","points":[[x,y],…]}`.
pub(super) fn obstacles_of(value: &Json, path: &str) -> Result<Vec<Obstacle>, FormatError> {
    let Json::Array(items) = value else {
        return Err(field_error(
            path,
            format!("expected an array of obstacles, got {}", value.kind()),
        ));
    };
    items
        .iter()
        .enumerate()
        .map(|(i, item)| {
            let here = format!("{path}[{i}]");
            let o = Object::of(item, &here)?;
            let kind = choice(
                o.required("kind")?,
                &o.path("kind"),
                &[("disc", Kind::Disc), ("polygon", Kind::Polygon)],
            )?;
            Ok(match kind {
                Kind::Polygon => {
                    o.only(&["kind", "points"])?;
                    let at = o.path("points");
                    let Json::Array(points) = o.required("points")? else {
                        return Err(field_error(&at, "expected an array of [x, y] points"));
                    };
                    Obstacle::Polygon {
                        points: points
                            .iter()
                            .enumerate()
                            .map(|(j, p)| numbers(p, &format!("{at}[{j}]")))
                            .collect::<Result<_, _>>()?,
                    }
                }
                _ => {
                    o.only(&["kind", "center", "radius"])?;
                    Obstacle::Disc {
                        center: numbers(o.required("center")?, &o.path("center"))?,
                        radius: number(o.required("radius")?, &o.path("radius"))?,
                    }
                }
            })
        })
        .collect()
}

/// The scene of an object's `workspace`, `obstacles` and `margin` members:
/// `None` when it has none of them.
pub(super) fn scene_of(o: &Object) -> Result<Option<Scene>, FormatError> {
    let workspace = o
        .get("workspace")
        .map(|v| workspace_of(v, &o.path("workspace")))
        .transpose()?;
    let obstacles = o
        .get("obstacles")
        .map(|v| obstacles_of(v, &o.path("obstacles")))
        .transpose()?;
    let margin = o
        .get("margin")
        .map(|v| number(v, &o.path("margin")))
        .transpose()?;
    if workspace.is_none() && obstacles.is_none() && margin.is_none() {
        return Ok(None);
    }
    Ok(Some(Scene::new(
        workspace,
        obstacles.unwrap_or_default(),
        margin,
    )?))
}

/// The name of what limits a clearance: `"obstacles[3]"` or `"workspace"`.
pub(super) fn limit_name(limit: Option<Limit>) -> Option<String> {
    limit.map(|l| match l {
        Limit::Obstacle(i) => format!("obstacles[{i}]"),
        Limit::Workspace => "workspace".into(),
    })
}

/// A scene as a page draws it (`scene_info` of the wasm API): the scene
/// as read (closing points dropped) and the margin in force.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneInfo {
    /// The workspace, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub workspace: Option<Workspace>,
    /// The obstacles.
    pub obstacles: Vec<Obstacle>,
    /// The margin in force (the request's, or the body's default).
    pub margin: f64,
    /// Whether the margin is the default.
    pub default_margin: bool,
}

impl SceneInfo {
    /// The scene of a request (radius, shape and scene fields).
    pub fn of(request: &PlanRequest) -> Result<Self, FormatError> {
        let empty = Scene::new(None, vec![], None)?;
        let scene = request.scene.clone().unwrap_or(empty);
        let mut with = request.clone();
        with.scene = Some(scene.clone());
        let margin = scene_margin(&with)
            .map_err(|e| field_error("shape", e.to_string()))?
            .unwrap_or(request.radius);
        Ok(Self {
            workspace: scene.workspace().cloned(),
            obstacles: scene.obstacles().to_vec(),
            margin,
            default_margin: scene.margin().is_none(),
        })
    }
}

/// Where a contact point stands in a scene (`probe` of the wasm API).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProbeDoc {
    /// Whether it keeps every constraint (the margin from each obstacle,
    /// inside the workspace).
    pub free: bool,
    /// Its clearance: distance to the nearest obstacle less the margin, or
    /// to the workspace boundary from inside (negative: a broken
    /// constraint); `null` when nothing constrains.
    pub clearance: Option<f64>,
    /// What limits it: `"obstacles[i]"` or `"workspace"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub limit: Option<String>,
    /// The obstacle's index, when an obstacle limits it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub obstacle: Option<usize>,
}

impl ProbeDoc {
    /// Probes the contact point `position` in `info`'s scene.
    pub fn of(info: &SceneInfo, position: [f64; 2]) -> Result<Self, FormatError> {
        if !position.iter().all(|x| x.is_finite()) {
            return Err(field_error("position", "not a finite number"));
        }
        let scene = Scene::new(info.workspace.clone(), info.obstacles.clone(), None)?;
        let free = FreeSpace::new(&scene, info.margin);
        let c = free.point(&position.into());
        Ok(Self {
            free: c.value >= 0.0,
            clearance: c.value.is_finite().then_some(c.value),
            limit: limit_name(c.limit),
            obstacle: match c.limit {
                Some(Limit::Obstacle(i)) => Some(i),
                _ => None,
            },
        })
    }
}
