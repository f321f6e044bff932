//! The seeded scene benchmark (`plateball bench --scenes`): families of
//! scenes that are feasible by construction (a free lane is kept, or the
//! free region is built from the margin) and families that are not, each
//! with the refusal it must get.

use super::correct::roll_step;
use super::scene_margin;
use crate::config::Configuration;
use crate::goals::random_orientation;
use crate::numeric::{sin_cos, SplitMix64};
use crate::planner::options::{PlanRequest, Refusal};
use crate::rolling::Roller;
use crate::scene::{point_segment, shortest_path, FreeSpace, Obstacle, Scene, Workspace};
use crate::shape::Shape;
use nalgebra::{UnitQuaternion, Vector2, Vector3};
use std::f64::consts::PI;

/// A family of benchmark scenes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum SceneFamily {
    /// A box workspace 2.4–6 radii a side: goals in place (any orientation,
    /// or half turns), and half turns about the vertical to elsewhere.
    Box,
    /// A round plate 2–8 radii in radius.
    Plate,
    /// 4–30 posts between start and goal, a free lane kept.
    Posts,
    /// A straight corridor of free width 0.2–2 radii, start and goal in it.
    Corridor,
    /// A corridor with a right-angle turn (the outer wall a non-convex
    /// polygon), free width 0.3–2.
    LTurn,
    /// A pocket behind a door of free width 0.3–1.5.
    Pocket,
    /// A wall across the workspace: `disconnected`.
    Wall,
    /// Two rooms joined by a corridor narrower than the ball plus margin:
    /// `disconnected`.
    NarrowCorridor,
    /// A gap a nanoradius wide: `too_narrow`.
    Crack,
    /// The goal inside a post's margin: `goal_in_obstacle`.
    GoalInPost,
    /// The start outside the workspace: `start_outside_workspace`.
    StartOutside,
}

impl SceneFamily {
    /// Every family, in the order cases are dealt.
    pub const ALL: [SceneFamily; 11] = [
        SceneFamily::Box,
        SceneFamily::Plate,
        SceneFamily::Posts,
        SceneFamily::Corridor,
        SceneFamily::LTurn,
        SceneFamily::Pocket,
        SceneFamily::Wall,
        SceneFamily::NarrowCorridor,
        SceneFamily::Crack,
        SceneFamily::GoalInPost,
        SceneFamily::StartOutside,
    ];

    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            SceneFamily::Box => "box",
            SceneFamily::Plate => "plate",
            SceneFamily::Posts => "posts",
            SceneFamily::Corridor => "corridor",
            SceneFamily::LTurn => "l_turn",
            SceneFamily::Pocket => "pocket",
            SceneFamily::Wall => "wall",
            SceneFamily::NarrowCorridor => "narrow_corridor",
            SceneFamily::Crack => "crack",
            SceneFamily::GoalInPost => "goal_in_post",
            SceneFamily::StartOutside => "start_outside",
        }
    }
}

/// One benchmark case.
#[derive(Debug, Clone)]
pub struct SceneCase {
    /// Its family.
    pub family: SceneFamily,
    /// The request (radius 1, default margin 1).
    pub request: PlanRequest,
    /// The refusal it must get; `None`: it must be planned.
    pub expected: Option<Refusal>,
    /// The obstacle a `goal_in_obstacle` refusal must name.
    pub obstacle: Option<usize>,
    /// Whether the goal orientation is the one rolling along the shortest
    /// planar path gives.
    pub compatible: bool,
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Obstacle {
    Obstacle::Polygon {
        points: vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]],
    }
}

fn boxed(x0: f64, y0: f64, x1: f64, y1: f64) -> Option<Workspace> {
    Some(Workspace::Box {
        min: [x0, y0],
        max: [x1, y1],
    })
}

struct Dealer(SplitMix64);

impl Dealer {
    fn u(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.0.next_f64()
    }
    fn orientation(&mut self) -> UnitQuaternion<f64> {
        random_orientation(self.0.next_f64(), self.0.next_f64(), self.0.next_f64())
    }
    fn at(&mut self, x: f64, y: f64) -> Configuration {
        Configuration {
            position: Vector2::new(x, y),
            orientation: self.orientation(),
        }
    }
}

/// The length of the shortest planar path of the contact point between
/// the request's start and goal in its scene (a lower bound on any plan's
/// path; 0 without a scene or in place), or `None` when none exists.
pub fn planar_bound(request: &PlanRequest) -> Option<f64> {
    let Some(scene) = &request.scene else {
        return Some(request.start.position_distance(&request.goal));
    };
    let margin = scene_margin(request).ok()??;
    let free = FreeSpace::new(scene, margin);
    shortest_path(&free, request.start.position, request.goal.position, 0.0).map(|p| p.length)
}

/// The goal orientation rolling along the shortest planar path gives.
fn compatible_goal(request: &PlanRequest) -> Option<UnitQuaternion<f64>> {
    let scene = request.scene.as_ref()?;
    let margin = scene_margin(request).ok()??;
    let free = FreeSpace::new(scene, margin);
    let path = shortest_path(&free, request.start.position, request.goal.position, 0.0)?;
    let roller = Roller::Ball(request.radius);
    let end = path.pieces.iter().fold(request.start, |c, p| {
        let s = roll_step(request, p, request.radius).segment;
        roller.advance(&s, &c, s.duration)
    });
    Some(end.orientation)
}

/// What the cases are dealt for: the ball of radius 1, or a body (its
/// default margin, its circumradius, is `margin`).
struct Dealt<'a> {
    shape: Option<&'a Shape>,
    margin: f64,
}

fn case(
    family: SceneFamily,
    start: Configuration,
    goal: Configuration,
    workspace: Option<Workspace>,
    obstacles: Vec<Obstacle>,
    expected: Option<Refusal>,
    dealt: &Dealt,
) -> Option<SceneCase> {
    let mut request = match dealt.shape {
        None => PlanRequest::new(start, goal, 1.0),
        Some(shape) => PlanRequest::for_shape(start, goal, shape.clone()),
    };
    request.scene = Some(Scene::new(workspace, obstacles, None).ok()?);
    Some(SceneCase {
        family,
        request,
        expected,
        obstacle: None,
        compatible: false,
    })
}

fn deal(family: SceneFamily, i: usize, d: &mut Dealer, dealt: &Dealt) -> Option<SceneCase> {
    let m = dealt.margin; // the default margin: the ball's radius, a body's circumradius
    let case = |family, start, goal, ws, obstacles, expected| {
        case(family, start, goal, ws, obstacles, expected, dealt)
    };
    match family {
        SceneFamily::Box => {
            // A body's turns in place need a strip about a quarter of its
            // meridian long: its boxes are 4–8 a side.
            let (lo, hi) = if dealt.shape.is_some() {
                (4.0, 8.0)
            } else {
                (2.4, 6.0)
            };
            let (w, h) = (d.u(lo, hi), d.u(lo, hi));
            let start = {
                let p = (d.u(-w / 2.0, w / 2.0), d.u(-h / 2.0, h / 2.0));
                d.at(p.0, p.1)
            };
            let goal = match i % 3 {
                0 => Configuration {
                    orientation: d.orientation(),
                    ..start
                },
                1 => {
                    let (s, c) = sin_cos(d.u(0.0, 2.0 * PI));
                    let half = UnitQuaternion::from_scaled_axis(Vector3::new(c, s, 0.0) * PI);
                    Configuration {
                        orientation: half * start.orientation,
                        ..start
                    }
                }
                _ => Configuration {
                    position: Vector2::new(d.u(-w / 2.0, w / 2.0), d.u(-h / 2.0, h / 2.0)),
                    orientation: UnitQuaternion::from_scaled_axis(Vector3::z() * PI)
                        * start.orientation,
                },
            };
            let ws = boxed(-w / 2.0, -h / 2.0, w / 2.0, h / 2.0);
            case(family, start, goal, ws, vec![], None)
        }
        SceneFamily::Plate => {
            let r = d.u(2.0, 8.0);
            let inside = |d: &mut Dealer| {
                let (s, c) = sin_cos(d.u(0.0, 2.0 * PI));
                let rho = r * d.u(0.0, 1.0).sqrt();
                d.at(rho * c, rho * s)
            };
            let (start, goal) = (inside(d), inside(d));
            let ws = Some(Workspace::Disc {
                center: [0.0, 0.0],
                radius: r,
            });
            case(family, start, goal, ws, vec![], None)
        }
        SceneFamily::Posts | SceneFamily::GoalInPost => {
            let start = {
                let p = (-7.0, d.u(-3.0, 3.0));
                d.at(p.0, p.1)
            };
            let goal = {
                let p = (7.0, d.u(-3.0, 3.0));
                d.at(p.0, p.1)
            };
            let lane: Vec<Vector2<f64>> = std::iter::once(start.position)
                .chain(
                    [-3.5, 0.0, 3.5]
                        .iter()
                        .map(|&x| Vector2::new(x, d.u(-3.0, 3.0))),
                )
                .chain(std::iter::once(goal.position))
                .collect();
            let count = 4 + (d.0.next_u64() % 27) as usize;
            let mut posts = vec![];
            for _ in 0..200 {
                if posts.len() == count {
                    break;
                }
                let c = Vector2::new(d.u(-6.0, 6.0), d.u(-4.5, 4.5));
                let radius = d.u(0.2, 0.8);
                let off = lane
                    .windows(2)
                    .map(|w| point_segment(&c, &w[0], &w[1]))
                    .fold(f64::INFINITY, f64::min);
                if off >= radius + m + 0.05 {
                    posts.push(Obstacle::Disc {
                        center: [c.x, c.y],
                        radius,
                    });
                }
            }
            let ws = boxed(-8.0, -4.5, 8.0, 4.5);
            if family == SceneFamily::GoalInPost {
                let j = posts.len() / 2;
                let Some(Obstacle::Disc { center, radius }) = posts.get(j).cloned() else {
                    return None;
                };
                let (s, c) = sin_cos(d.u(0.0, 2.0 * PI));
                let reach = d.u(0.0, 0.98) * (radius + m);
                let goal = {
                    let p = (center[0] + reach * c, center[1] + reach * s);
                    d.at(p.0, p.1)
                };
                if goal.position.x.abs() > 8.0 || goal.position.y.abs() > 4.5 {
                    return None;
                }
                // The post the goal is deepest in (posts may overlap).
                let deepest = posts
                    .iter()
                    .enumerate()
                    .filter_map(|(k, o)| match o {
                        Obstacle::Disc { center, radius } => Some((
                            (goal.position - Vector2::new(center[0], center[1])).norm()
                                - radius
                                - m,
                            k,
                        )),
                        Obstacle::Polygon { .. } => None,
                    })
                    .min_by(|a, b| a.0.total_cmp(&b.0))
                    .map(|(_, k)| k);
                let mut k = case(
                    family,
                    start,
                    goal,
                    ws,
                    posts,
                    Some(Refusal::GoalInObstacle),
                )?;
                k.obstacle = deepest;
                return Some(k);
            }
            case(family, start, goal, ws, posts, None)
        }
        SceneFamily::Corridor => {
            let w = d.u(0.2, 2.0);
            let y = w / 2.0 + m;
            let obstacles = vec![rect(-6.5, y, 6.5, y + 1.0), rect(-6.5, -y - 1.0, 6.5, -y)];
            let ws = boxed(-6.0, -y - 0.5, 6.0, y + 0.5);
            let inside = |d: &mut Dealer| {
                let p = (d.u(-5.0, 5.0), d.u(-0.45, 0.45) * w);
                d.at(p.0, p.1)
            };
            let (start, goal) = (inside(d), inside(d));
            case(family, start, goal, ws, obstacles, None)
        }
        SceneFamily::LTurn => {
            let w = d.u(0.3, 2.0);
            let e = w / 2.0 + m;
            let inner = rect(-7.0, e, -e, 7.0);
            let outer = Obstacle::Polygon {
                points: vec![
                    [-7.0, -e],
                    [e, -e],
                    [e, 7.0],
                    [e + 1.0, 7.0],
                    [e + 1.0, -e - 1.0],
                    [-7.0, -e - 1.0],
                ],
            };
            let ws = boxed(-6.0, -e - 0.5, e + 0.5, 6.0);
            let start = {
                let p = (d.u(-5.0, -2.0), d.u(-0.45, 0.45) * w);
                d.at(p.0, p.1)
            };
            let goal = {
                let p = (d.u(-0.45, 0.45) * w, d.u(2.0, 5.0));
                d.at(p.0, p.1)
            };
            case(family, start, goal, ws, vec![inner, outer], None)
        }
        SceneFamily::Pocket => {
            let p = d.u(2.4, 4.0);
            let door = d.u(0.3, 1.5);
            let (x0, x1, y0) = (2.0 - m, 2.0 + p + m, p / 2.0 + m);
            let obstacles = vec![
                rect(x0 - 0.5, door / 2.0 + m, x0, y0 + 0.5),
                rect(x0 - 0.5, -y0 - 0.5, x0, -door / 2.0 - m),
                rect(x1, -y0 - 0.5, x1 + 0.5, y0 + 0.5),
                rect(x0, y0, x1, y0 + 0.5),
                rect(x0, -y0 - 0.5, x1, -y0),
            ];
            let ws = boxed(-6.0, -6.0, x1 + 1.0, 6.0);
            let start = {
                let p = (-4.0, d.u(-4.0, 4.0));
                d.at(p.0, p.1)
            };
            let goal = {
                let p = (d.u(2.2, 1.8 + p), d.u(-0.4, 0.4) * p);
                d.at(p.0, p.1)
            };
            case(family, start, goal, ws, obstacles, None)
        }
        SceneFamily::Wall => {
            let ws = boxed(-6.0, -4.0, 6.0, 4.0);
            let (start, goal) = (
                {
                    let p = (-3.0, d.u(-3.0, 3.0));
                    d.at(p.0, p.1)
                },
                {
                    let p = (3.0, d.u(-3.0, 3.0));
                    d.at(p.0, p.1)
                },
            );
            let wall = rect(-0.2, -5.0, 0.2, 5.0);
            case(
                family,
                start,
                goal,
                ws,
                vec![wall],
                Some(Refusal::Disconnected),
            )
        }
        SceneFamily::NarrowCorridor | SceneFamily::Crack => {
            let gap = if family == SceneFamily::Crack {
                2.0 * m + 1e-9
            } else {
                d.u(0.8, 1.95) * m
            };
            let ws = boxed(-5.0, -4.0, 5.0, 4.0);
            let (start, goal) = (
                {
                    let p = (-3.0, d.u(-2.0, 2.0));
                    d.at(p.0, p.1)
                },
                {
                    let p = (3.0, d.u(-2.0, 2.0));
                    d.at(p.0, p.1)
                },
            );
            let blocks = vec![
                rect(-1.0, gap / 2.0, 1.0, 6.0),
                rect(-1.0, -6.0, 1.0, -gap / 2.0),
            ];
            let expected = if family == SceneFamily::Crack {
                Refusal::TooNarrow
            } else {
                Refusal::Disconnected
            };
            case(family, start, goal, ws, blocks, Some(expected))
        }
        SceneFamily::StartOutside => {
            let ws = boxed(-3.0, -3.0, 3.0, 3.0);
            let start = {
                let p = (d.u(3.05, 5.0), d.u(-2.0, 2.0));
                d.at(p.0, p.1)
            };
            let goal = {
                let p = (d.u(-2.0, 2.0), d.u(-2.0, 2.0));
                d.at(p.0, p.1)
            };
            case(
                family,
                start,
                goal,
                ws,
                vec![],
                Some(Refusal::StartOutsideWorkspace),
            )
        }
    }
}

/// `n` seeded cases, dealt round the families; in the posts, L-turn and
/// pocket families every other goal takes the orientation rolling along
/// the shortest planar path gives.
pub fn bench_scenes(n: usize, seed: u64) -> Vec<SceneCase> {
    let ball = Dealt {
        shape: None,
        margin: 1.0,
    };
    let mut out = Vec::with_capacity(n);
    let mut i = 0usize;
    while out.len() < n {
        let family = SceneFamily::ALL[i % SceneFamily::ALL.len()];
        let round = i / SceneFamily::ALL.len();
        let mut d = Dealer(SplitMix64(
            seed ^ 0x005C_E4E5_u64.wrapping_mul(i as u64 + 1) ^ (family as u64) << 48,
        ));
        i += 1;
        let Some(mut c) = deal(family, round, &mut d, &ball) else {
            continue;
        };
        let wants = matches!(
            family,
            SceneFamily::Posts | SceneFamily::LTurn | SceneFamily::Pocket
        ) && round % 2 == 1;
        if wants {
            if let Some(q) = compatible_goal(&c.request) {
                c.request.goal.orientation = q;
                c.compatible = true;
            }
        }
        out.push(c);
    }
    out
}

/// The families [`bench_body_scenes`] deals: a box, posts, corridors of
/// free width 0.2–2 and an L-turn of 0.3–2 for the contact point, and the
/// refusals (a wall, a crack, a goal in a post, a start outside).
const BODY_FAMILIES: [SceneFamily; 8] = [
    SceneFamily::Box,
    SceneFamily::Posts,
    SceneFamily::Corridor,
    SceneFamily::LTurn,
    SceneFamily::Wall,
    SceneFamily::Crack,
    SceneFamily::GoalInPost,
    SceneFamily::StartOutside,
];

/// `n` seeded cases for a body of revolution, dealt round the families
/// box, posts, corridor, L-turn, wall, crack, goal in a post and start
/// outside as [`bench_scenes`] deals them for the ball, with the
/// body's default margin (its circumradius) in place of the ball's radius
/// and lengths in body sizes (the shapes of the benchmark have size 1).
pub fn bench_body_scenes(n: usize, seed: u64, shape: &Shape) -> Vec<SceneCase> {
    let probe = {
        let mut r = PlanRequest::for_shape(
            Configuration::identity(),
            Configuration::identity(),
            shape.clone(),
        );
        r.scene = Scene::new(None, vec![], None).ok();
        r
    };
    let Ok(Some(margin)) = scene_margin(&probe) else {
        return vec![];
    };
    let body = Dealt {
        shape: Some(shape),
        margin,
    };
    let mut out = Vec::with_capacity(n);
    let mut i = 0usize;
    while out.len() < n && i < 100 * n + 100 {
        let family = BODY_FAMILIES[i % BODY_FAMILIES.len()];
        let round = i / BODY_FAMILIES.len();
        let mut d = Dealer(SplitMix64(
            seed ^ 0x00B0_D1E5_u64.wrapping_mul(i as u64 + 1) ^ (family as u64) << 48,
        ));
        i += 1;
        if let Some(c) = deal(family, round, &mut d, &body) {
            out.push(c);
        }
    }
    out
}
