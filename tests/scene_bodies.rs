//! Bodies of revolution in a scene (docs/MATH.md §11(e)): the contact
//! point rolled along the free path and the orientation corrected by trains
//! of loops, so a body gets a plan through corridors far narrower than
//! itself; refusals with their reasons, in plain words.
#![cfg(not(target_arch = "wasm32"))]

use nalgebra::{UnitQuaternion, Vector2, Vector3};
use plateball::{
    check_path, plan, random_orientation, scene_margin, Configuration, FreeSpace, Obstacle, Plan,
    PlanError, PlanRequest, Refusal, Scene, Shape, Workspace, DEFAULT_TOLERANCE,
};

mod common;
use common::{rect, strokes};

const PROLATE: Shape = Shape::Spheroid {
    equatorial: 1.0,
    polar: 1.5,
};
const OBLATE: Shape = Shape::Spheroid {
    equatorial: 1.0,
    polar: 0.5,
};

fn request(shape: &Shape, start: Configuration, goal: Configuration, scene: Scene) -> PlanRequest {
    let mut r = PlanRequest::for_shape(start, goal, shape.clone());
    r.scene = Some(scene);
    r
}

/// The plan, executed in the world frame, reaches the goal within the
/// tolerance (body sizes; these shapes have size 1) and its contact path
/// keeps the scene with the body's default margin (closed-form check).
fn assert_good(r: &PlanRequest, p: &Plan) {
    let end = p.maneuver.end();
    let error = end
        .position_distance(&r.goal)
        .max(end.rotation_distance(&r.goal));
    assert!(error <= DEFAULT_TOLERANCE, "end error {error}");
    let margin = scene_margin(r).unwrap().unwrap();
    let free = FreeSpace::new(r.scene.as_ref().unwrap(), margin);
    let c = check_path(&free, p.maneuver.start.position, &strokes(&p.maneuver));
    assert!(c.clearance >= -1e-12, "clearance {}", c.clearance);
}

/// Seeded orientations, uniform on SO(3) (SplitMix64 numbers).
fn seeded(seed: u64) -> impl FnMut() -> UnitQuaternion<f64> {
    let mut x = seed;
    let mut next = move || {
        x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = x;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    move || random_orientation(next(), next(), next())
}

/// A straight corridor whose free width for the contact point is `w`
/// (with the body's margin, its circumradius `m`), 12 long.
fn corridor(w: f64, m: f64) -> Scene {
    let y = w / 2.0 + m;
    Scene::new(
        Some(Workspace::Box {
            min: [-6.0, -y - 0.5],
            max: [6.0, y + 0.5],
        }),
        vec![rect(-6.5, y, 6.5, y + 1.0), rect(-6.5, -y - 1.0, 6.5, -y)],
        None,
    )
    .unwrap()
}

fn margin_of(shape: &Shape) -> f64 {
    let r = request(
        shape,
        Configuration::identity(),
        Configuration::identity(),
        Scene::new(None, vec![], None).unwrap(),
    );
    scene_margin(&r).unwrap().unwrap()
}

/// The scene the legs of the former body planner refused as too narrow:
/// a 1 × 1.5 spheroid from −3 to +3 round a post of radius 0.8 (margin
/// 1.5, so the free space is a body size or less round the post's side).
#[test]
fn the_spheroid_round_the_post_from_both_sides_is_planned() {
    let post = Scene::new(
        None,
        vec![Obstacle::Disc {
            center: [0.0, 0.0],
            radius: 0.8,
        }],
        None,
    )
    .unwrap();
    let mut q = seeded(11);
    for _ in 0..4 {
        let start = Configuration {
            position: Vector2::new(-3.0, 0.0),
            orientation: q(),
        };
        let goal = Configuration {
            position: Vector2::new(3.0, 0.0),
            orientation: q(),
        };
        let r = request(&PROLATE, start, goal, post.clone());
        let p = plan(&r).expect("a plan round the post");
        assert_good(&r, &p);
    }
}

/// A body in a corridor of free width 0.3 (a fifth of its length) reaches
/// goals turned by a quarter and a half turn about a horizontal axis, and
/// seeded orientations.
#[test]
fn a_body_in_a_narrow_corridor_reaches_a_turned_goal() {
    for shape in [PROLATE, OBLATE] {
        let scene = corridor(0.3, margin_of(&shape));
        let start = Configuration {
            position: Vector2::new(-3.0, -0.1),
            orientation: UnitQuaternion::identity(),
        };
        let mut q = seeded(5);
        for orientation in [
            UnitQuaternion::from_scaled_axis(Vector3::x() * std::f64::consts::FRAC_PI_2),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.6, 0.8, 0.0) * std::f64::consts::PI),
            q(),
        ] {
            let goal = Configuration {
                position: Vector2::new(2.5, 0.12),
                orientation,
            };
            let r = request(&shape, start, goal, scene.clone());
            let p = plan(&r).unwrap_or_else(|e| panic!("{shape:?}: {e}"));
            assert_good(&r, &p);
        }
        // In place, the corridor only a fifth of the body wide.
        let goal = Configuration {
            orientation: q(),
            ..start
        };
        let r = request(&shape, start, goal, scene);
        assert_good(&r, &plan(&r).expect("a turn in place"));
    }
}

fn refusal(r: &PlanRequest) -> (Refusal, Option<usize>, String) {
    match plan(r) {
        Err(PlanError::Refused {
            reason,
            obstacle,
            message,
        }) => (reason, obstacle, message),
        other => panic!("expected a refusal, got {other:?}"),
    }
}

#[test]
fn infeasible_body_scenes_are_refused_with_their_reasons() {
    let m = margin_of(&PROLATE);
    let at = |x: f64, y: f64| Configuration {
        position: Vector2::new(x, y),
        ..Configuration::identity()
    };
    // A wall across the workspace.
    let walled = Scene::new(
        Some(Workspace::Box {
            min: [-6.0, -4.0],
            max: [6.0, 4.0],
        }),
        vec![rect(-0.2, -5.0, 0.2, 5.0)],
        None,
    )
    .unwrap();
    let r = request(&PROLATE, at(-3.0, 0.0), at(3.0, 1.0), walled);
    assert_eq!(refusal(&r).0, Refusal::Disconnected);
    // A crack a nanoradius wide for the contact point.
    let gap = 2.0 * m + 1e-9;
    let cracked = Scene::new(
        Some(Workspace::Box {
            min: [-5.0, -4.0],
            max: [5.0, 4.0],
        }),
        vec![
            rect(-1.0, gap / 2.0, 1.0, 6.0),
            rect(-1.0, -6.0, 1.0, -gap / 2.0),
        ],
        None,
    )
    .unwrap();
    // (Off the crack's centre line: a straight roll along it would pass.)
    let r = request(&PROLATE, at(-3.0, -0.5), at(3.0, 1.0), cracked);
    assert_eq!(refusal(&r).0, Refusal::TooNarrow);
    // A goal within the margin of a post.
    let post = Scene::new(
        None,
        vec![Obstacle::Disc {
            center: [2.0, 0.0],
            radius: 0.5,
        }],
        None,
    )
    .unwrap();
    let r = request(&PROLATE, at(-3.0, 0.0), at(2.0, 1.9), post);
    let (reason, obstacle, _) = refusal(&r);
    assert_eq!((reason, obstacle), (Refusal::GoalInObstacle, Some(0)));
}

/// A box too small for any turn in place: the refusal says why in plain
/// words (regression: it named an internal cap of 20,000 segments).
#[test]
fn a_box_too_small_to_turn_in_is_refused_in_plain_words() {
    let tiny = Scene::new(
        Some(Workspace::Box {
            min: [-0.2, -0.2],
            max: [0.2, 0.2],
        }),
        vec![],
        None,
    )
    .unwrap();
    let start = Configuration::identity();
    let goal = Configuration {
        orientation: UnitQuaternion::from_scaled_axis(Vector3::y() * 2.0),
        ..start
    };
    let r = request(&PROLATE, start, goal, tiny);
    let (reason, _, message) = refusal(&r);
    assert_eq!(reason, Refusal::TooNarrow);
    assert!(!message.contains("segments"), "{message}");
    assert!(message.contains("free strip"), "{message}");
}
