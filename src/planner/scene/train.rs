//! Trains of thin loops: turning the ball in place inside a long, narrow
//! free rectangle (a corridor), by straight rolls only (docs/MATH.md §11d).
//!
//! A closed rectangle of straight rolls `a e_a, b e_b, −a e_a, −b e_b`
//! turns the ball about the vertical by about `ab/r²` (§7a: the area the
//! contact encloses), whatever its orientation; `n` of them in a row turn
//! it by `n ab/r²`. Rolled to first along `e_a` by `o` and back afterwards,
//! the same loops turn it about the vertical tilted by `o/r` towards `e_a`:
//! at `o = −πr/2`, about `e_a` itself. So three groups of loops, spin α,
//! spin β about `e_a`, spin γ, make `R_z(γ) R_a(β) R_z(α)`: any rotation,
//! by its Euler angles, in a rectangle of half-width `B` (the loops' width)
//! and half-length `πr/2 + a/2`. The loop widths are then solved exactly by
//! Newton's method on the three rotation equations; the loops close, so
//! the position is exact by construction. A rotation near `β = 0` or `π`
//! (where the Euler angles are singular) is first turned by a group about
//! `e_a` of a quarter turn.
//!
//! A loop of width `b` turns the ball by `ab/r²` for a path of `2(a + b)`,
//! so an orientation correction of angle θ costs a path of about
//! `2θr²/b + 2θr²/a` plus `2πr` for the tilted group: it grows as `1/w`
//! when the free width `w ≈ 2b` shrinks.

use crate::numeric::{acos, atan2, sin};
use nalgebra::{Matrix3, UnitQuaternion, Vector2, Vector3};
use std::f64::consts::FRAC_PI_2;

/// A free rectangle through a site: the unit direction of its length, how
/// far it reaches ahead (along `along`) and behind, and its half-width.
#[derive(Debug, Clone, Copy)]
pub(super) struct Room {
    pub along: Vector2<f64>,
    pub ahead: f64,
    pub behind: f64,
    pub half_width: f64,
}

/// One group of loops.
#[derive(Debug, Clone, Copy)]
struct Group {
    /// Offset of the loops' centroid from the room's centre, along `e_a`.
    centroid: f64,
    /// Loop length along `e_a`.
    a: f64,
    /// Loop width along `e_b` (signed: its sign sets the turn's sense).
    b: f64,
    /// Loops in the group.
    count: usize,
}

/// Largest loop side, radii: bigger loops turn the ball less like a spin.
const MAX_SIDE: f64 = 1.0;
/// Newton iterations, and the residual (rad) that counts as solved.
const ITERATIONS: usize = 40;
const SOLVED: f64 = 1e-14;
/// Where `sin β` is below this the Euler angles are too ill-conditioned.
const SINGULAR: f64 = 0.3;

fn roll(d: &Vector2<f64>, r: f64) -> UnitQuaternion<f64> {
    // A straight roll by d turns the ball about e_z × d by |d|/r (§1).
    UnitQuaternion::from_scaled_axis(Vector3::new(-d.y, d.x, 0.0) / r)
}

impl Room {
    fn across(&self) -> Vector2<f64> {
        Vector2::new(-self.along.y, self.along.x)
    }

    /// The displacements of a group, from the room's centre back to it.
    fn group(&self, g: &Group) -> Vec<Vector2<f64>> {
        let (ea, eb) = (self.along, self.across());
        let corner = ea * (g.centroid - g.a / 2.0) - eb * (g.b / 2.0);
        let mut out = Vec::with_capacity(4 * g.count + 2);
        out.push(corner);
        for _ in 0..g.count {
            out.extend([ea * g.a, eb * g.b, -ea * g.a, -eb * g.b]);
        }
        out.push(-corner);
        out
    }

    /// The rotation a group makes (left-multiplying, §1).
    fn turn(&self, g: &Group, r: f64) -> UnitQuaternion<f64> {
        let (ea, eb) = (self.along, self.across());
        let corner = ea * (g.centroid - g.a / 2.0) - eb * (g.b / 2.0);
        let rect = roll(&(-eb * g.b), r)
            * roll(&(-ea * g.a), r)
            * roll(&(eb * g.b), r)
            * roll(&(ea * g.a), r);
        let mut loops = UnitQuaternion::identity();
        for _ in 0..g.count {
            loops = rect * loops;
        }
        roll(&-corner, r) * loops * roll(&corner, r)
    }
}

fn total(room: &Room, groups: &[Group], r: f64) -> UnitQuaternion<f64> {
    groups
        .iter()
        .fold(UnitQuaternion::identity(), |h, g| room.turn(g, r) * h)
}

/// Solves the widths of `groups[fixed..]` so that the groups together
/// turn the ball by `target`; `None` if Newton's method fails or a width
/// leaves the room.
fn solve(
    room: &Room,
    groups: &mut [Group],
    fixed: usize,
    target: &UnitQuaternion<f64>,
    r: f64,
) -> Option<()> {
    let residual = |gs: &[Group]| (total(room, gs, r) * target.inverse()).scaled_axis();
    let width = 2.0 * room.half_width;
    let mut e = residual(groups);
    for _ in 0..ITERATIONS {
        if e.norm() < SOLVED {
            return groups[fixed..]
                .iter()
                .all(|g| g.b.abs() <= width)
                .then_some(());
        }
        let mut jac = Matrix3::zeros();
        for i in 0..3 {
            let mut probe = groups.to_vec();
            let h = 1e-7 * groups[fixed + i].b.abs().max(1e-3 * r);
            probe[fixed + i].b += h;
            jac.set_column(i, &((residual(&probe) - e) / h));
        }
        let step = jac.try_inverse()? * (-e);
        let mut scale = 1.0;
        loop {
            let mut trial = groups.to_vec();
            for i in 0..3 {
                trial[fixed + i].b += scale * step[i];
            }
            let et = residual(&trial);
            if et.norm() < e.norm() || scale < 1e-3 {
                groups.copy_from_slice(&trial);
                e = et;
                break;
            }
            scale *= 0.5;
        }
        if !groups
            .iter()
            .all(|g| g.b.is_finite() && g.b.abs() <= 4.0 * width)
        {
            return None;
        }
    }
    None
}

/// Straight rolls (displacements) from the room's centre back to it that
/// turn the ball by `target` (world frame), or `None` when the room is too
/// short for the tilted group or the solve fails.
pub(super) fn train(
    room: &Room,
    target: &UnitQuaternion<f64>,
    r: f64,
) -> Option<Vec<Vector2<f64>>> {
    // The tilted group goes to the longer side: make that `behind`.
    let room = &if room.ahead > room.behind {
        Room {
            along: -room.along,
            ahead: room.behind,
            behind: room.ahead,
            ..*room
        }
    } else {
        *room
    };
    let offset = FRAC_PI_2 * r;
    let tilted_a = (2.0 * (0.95 * room.behind - offset)).min(MAX_SIDE * r);
    let spin_a = (2.0 * 0.95 * room.ahead).min(MAX_SIDE * r);
    if spin_a < 0.05 * r {
        return None;
    }
    let width = (2.0 * 0.8 * room.half_width).min(MAX_SIDE * r);
    if tilted_a < 0.05 * r || width <= 0.0 {
        return None;
    }
    // The sense of a loop's turn: a tiny one's spin.
    let probe = Group {
        centroid: 0.0,
        a: 1e-3 * r,
        b: 1e-3 * r,
        count: 1,
    };
    let sense = room.turn(&probe, r).scaled_axis().z.signum();
    for refine in [1.0, 0.5, 0.25] {
        let mut groups = vec![];
        let mut rest = *target;
        let group = |centroid: f64, a: f64, angle: f64| {
            let a = a * refine;
            let w = width * refine;
            let count = ((angle.abs() * r * r / (a * w * 0.8)).ceil() as usize).max(1);
            Group {
                centroid,
                a,
                b: sense * angle * r * r / (count as f64 * a),
                count,
            }
        };
        let mut euler = euler_zaz(room, &rest);
        if sin(euler.1) < SINGULAR {
            // A quarter turn about e_a first, then what is left.
            let quarter = group(-offset, tilted_a, FRAC_PI_2);
            rest *= room.turn(&quarter, r).inverse();
            groups.push(quarter);
            euler = euler_zaz(room, &rest);
        }
        let fixed = groups.len();
        groups.push(group(0.0, spin_a, euler.0));
        groups.push(group(-offset, tilted_a, euler.1));
        groups.push(group(0.0, spin_a, euler.2));
        if solve(room, &mut groups, fixed, target, r).is_some() {
            return Some(groups.iter().flat_map(|g| room.group(g)).collect());
        }
    }
    None
}

/// `(α, β, γ)` with `target = R_z(γ) R_a(β) R_z(α)` in the room's frame
/// `(e_a, e_b, e_z)`, `β ∈ [0, π]`.
fn euler_zaz(room: &Room, target: &UnitQuaternion<f64>) -> (f64, f64, f64) {
    let (ea, eb) = (room.along, room.across());
    let frame = Matrix3::new(ea.x, eb.x, 0.0, ea.y, eb.y, 0.0, 0.0, 0.0, 1.0);
    let m = frame.transpose() * target.to_rotation_matrix().matrix() * frame;
    // Third row (sβ sα, sβ cα, cβ), third column (sγ sβ, −cγ sβ, cβ).
    let beta = acos(m[(2, 2)].clamp(-1.0, 1.0));
    (
        atan2(m[(2, 0)], m[(2, 1)]),
        beta,
        atan2(m[(0, 2)], -m[(1, 2)]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::goals::random_orientation;
    use crate::numeric::SplitMix64;

    fn check(room: &Room, target: &UnitQuaternion<f64>, r: f64) -> Vec<Vector2<f64>> {
        let ds = train(room, target, r).expect("a train");
        let turned = ds
            .iter()
            .fold(UnitQuaternion::identity(), |h, d| roll(d, r) * h);
        assert!(
            turned.angle_to(target) < 1e-12,
            "{}",
            turned.angle_to(target)
        );
        // Closed, and inside the room.
        let mut at = Vector2::zeros();
        let across = room.across();
        for d in &ds {
            at += d;
            let s = at.dot(&room.along);
            assert!(s <= room.ahead + 1e-12 && -s <= room.behind + 1e-12);
            assert!(at.dot(&across).abs() <= room.half_width + 1e-12);
        }
        assert!(at.norm() < 1e-12);
        ds
    }

    #[test]
    fn any_rotation_in_a_corridor() {
        let room = Room {
            along: Vector2::new(0.6, 0.8),
            ahead: 0.4,
            behind: 3.0,
            half_width: 0.1,
        };
        let mut rng = SplitMix64(3);
        for _ in 0..20 {
            let q = random_orientation(rng.next_f64(), rng.next_f64(), rng.next_f64());
            check(&room, &q, 1.0);
        }
        // Near the singular Euler angles: a pure spin, and nothing at all.
        check(
            &room,
            &UnitQuaternion::from_scaled_axis(Vector3::z() * 0.3),
            1.0,
        );
        check(
            &room,
            &UnitQuaternion::from_scaled_axis(Vector3::x() * 1e-9),
            1.0,
        );
    }

    #[test]
    fn a_narrower_corridor_costs_more_path() {
        let q = UnitQuaternion::from_scaled_axis(Vector3::new(0.5, -1.0, 2.0));
        let length = |w: f64| {
            let room = Room {
                along: Vector2::x(),
                ahead: 3.0,
                behind: 3.0,
                half_width: w / 2.0,
            };
            check(&room, &q, 1.0).iter().map(|d| d.norm()).sum::<f64>()
        };
        let (wide, narrow) = (length(1.0), length(0.2));
        assert!(narrow > 2.0 * wide, "{wide} {narrow}");
    }
}
