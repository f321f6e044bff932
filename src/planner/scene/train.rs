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

use crate::config::Configuration;
use crate::numeric::{acos, atan2, sin};
use crate::planner::shortest::StraightRolls;
use crate::rolling::{Roller, Segment};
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
/// The residual (rad) that counts as solved for a body, whose turns are
/// integrated (docs/MATH.md §10(g): within about 1e-14 of the exact flow).
const SOLVED_BODY: f64 = 1e-12;
/// Largest turn (rad) of one loop of a body's train: small loops keep
/// the executed turn near the linear model the widths start from.
const MAX_LOOP_TURN: f64 = 0.2;
/// Extrapolation step (rad of turn) of a body's straight rolls: the
/// executor's, and the coarse model's (order 12: within about 1e-9 of the
/// exact turn), in which the widths are solved before they are refined.
pub(super) const EXTRAPOLATION_STEP: f64 = 0.25;
pub(super) const COARSE_STEP: f64 = 1.0;
/// The coarse model's residual (rad) that hands over to the fine one.
const COARSE_SOLVED: f64 = 1e-8;
/// How many times its first count of loops a group of a body's train may
/// grow to while its widths are solved: more means the solve is running
/// away (a split correction does better).
const MAX_GROWTH: usize = 4;
/// Newton–Broyden iterations of a body's coarse solve, and the most
/// evaluations of its turn one solve may spend.
const BODY_ITERATIONS: usize = 30;
const MAX_EVALUATIONS: usize = 150;
/// Where `sin β` is below this the Euler angles are too ill-conditioned.
const SINGULAR: f64 = 0.3;

fn roll(d: &Vector2<f64>, r: f64) -> UnitQuaternion<f64> {
    // A straight roll by d turns the ball about e_z × d by |d|/r (§1).
    UnitQuaternion::from_scaled_axis(Vector3::new(-d.y, d.x, 0.0) / r)
}

impl Room {
    /// The same room, turned so that its longer side is `behind`: the
    /// tilted group goes there.
    fn longer_behind(&self) -> Room {
        if self.ahead > self.behind {
            Room {
                along: -self.along,
                ahead: self.behind,
                behind: self.ahead,
                ..*self
            }
        } else {
            *self
        }
    }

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

/// Solves the widths of `groups[fixed..fixed + 3]` so that `residual`
/// (the rotation vector of the groups' turn against the target) vanishes
/// to `solved` rad; `None` if Newton's method fails or a width leaves the
/// room (`width`, the loops' widest).
fn solve(
    groups: &mut [Group],
    fixed: usize,
    width: f64,
    scale: f64,
    solved: f64,
    residual: &dyn Fn(&[Group]) -> Vector3<f64>,
) -> Option<()> {
    let mut e = residual(groups);
    for _ in 0..ITERATIONS {
        if e.norm() < solved {
            return groups[fixed..fixed + 3]
                .iter()
                .all(|g| g.b.abs() <= width)
                .then_some(());
        }
        let mut jac = Matrix3::zeros();
        for i in 0..3 {
            let mut probe = groups.to_vec();
            let h = 1e-7 * groups[fixed + i].b.abs().max(1e-3 * scale);
            probe[fixed + i].b += h;
            jac.set_column(i, &((residual(&probe) - e) / h));
        }
        let step = jac.try_inverse()? * (-e);
        let mut damping = 1.0;
        loop {
            let mut trial = groups.to_vec();
            for i in 0..3 {
                trial[fixed + i].b += damping * step[i];
            }
            let et = residual(&trial);
            if et.norm() < e.norm() || damping < 1e-3 {
                groups.copy_from_slice(&trial);
                e = et;
                break;
            }
            damping *= 0.5;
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

/// A train's residual: the rotation vector of its turn against the target.
type Residual<'a> = dyn Fn(&[Group]) -> Vector3<f64> + 'a;

/// The widths of a body's `groups[fixed..fixed + 3]` (see [`solve`]): a
/// Newton–Broyden iteration on the `coarse` residual (a finite-difference
/// Jacobian at the start and whenever the loops change, rank-one updates
/// in between), then on the `fine` one from where it ended. A group whose
/// loops grow wider than `widest` takes more loops instead, the same
/// area in all. `None` if it fails, a width leaves the room (`width`) or
/// the `spent` evaluations pass [`MAX_EVALUATIONS`].
fn solve_body(
    groups: &mut [Group],
    fixed: usize,
    (widest, width): (f64, f64),
    scale: f64,
    coarse: &dyn Fn(&[Group]) -> Vector3<f64>,
    fine: &dyn Fn(&[Group]) -> Vector3<f64>,
    spent: &std::cell::Cell<usize>,
) -> Option<()> {
    let unknowns = |gs: &[Group]| Vector3::new(gs[fixed].b, gs[fixed + 1].b, gs[fixed + 2].b);
    let set = |gs: &mut [Group], x: &Vector3<f64>| {
        for i in 0..3 {
            gs[fixed + i].b = x[i];
        }
    };
    let jacobian = |gs: &[Group], e: &Vector3<f64>, residual: &dyn Fn(&[Group]) -> Vector3<f64>| {
        let mut jac = Matrix3::zeros();
        for i in 0..3 {
            let mut probe = gs.to_vec();
            let h = 1e-7 * gs[fixed + i].b.abs().max(1e-3 * scale);
            probe[fixed + i].b += h;
            jac.set_column(i, &((residual(&probe) - e) / h));
        }
        jac
    };
    // The last Jacobian found, kept for the fine model (the two differ by
    // about 1e-9).
    let (mut jac, mut last) = (None, None);
    let counted = |f: &dyn Fn(&[Group]) -> Vector3<f64>, gs: &[Group]| {
        spent.set(spent.get() + 1);
        f(gs)
    };
    let coarse = |gs: &[Group]| counted(coarse, gs);
    let fine = |gs: &[Group]| counted(fine, gs);
    let phases: [(&Residual, f64, usize); 2] = [
        (&coarse, COARSE_SOLVED, BODY_ITERATIONS),
        (&fine, SOLVED_BODY, 8),
    ];
    for (residual, solved, iterations) in phases {
        let mut e = residual(groups);
        let mut x = unknowns(groups);
        let first: Vec<usize> = groups.iter().map(|g| g.count.max(8)).collect();
        for _ in 0..iterations {
            if e.norm() < solved {
                break;
            }
            let j = match jac {
                Some(j) => j,
                None => jacobian(groups, &e, residual),
            };
            let step = j.try_inverse()? * (-e);
            let mut damping = 1.0;
            let (xt, et) = loop {
                let xt = x + step * damping;
                let mut trial = groups.to_vec();
                set(&mut trial, &xt);
                let et = residual(&trial);
                if et.norm() < e.norm() || damping < 1e-2 {
                    break (xt, et);
                }
                damping *= 0.5;
            };
            let (dx, de) = (xt - x, et - e);
            // A step that hardly helped: a fresh Jacobian next time.
            let updated = (dx.norm_squared() > 0.0)
                .then(|| j + (de - j * dx) * dx.transpose() / dx.norm_squared());
            jac = updated.filter(|_| et.norm() < 0.5 * e.norm());
            last = updated;
            set(groups, &xt);
            x = xt;
            e = et;
            let mut grown = false;
            for g in groups[fixed..fixed + 3].iter_mut() {
                if g.b.is_finite() && g.b.abs() > widest {
                    let count = (g.count as f64 * g.b.abs() / (0.7 * widest)).ceil() as usize;
                    g.b *= g.count as f64 / count as f64;
                    g.count = count;
                    grown = true;
                }
            }
            if grown {
                x = unknowns(groups);
                e = residual(groups);
                (jac, last) = (None, None);
            }
            if spent.get() > MAX_EVALUATIONS
                || !groups
                    .iter()
                    .zip(&first)
                    .all(|(g, n)| g.b.is_finite() && g.count <= MAX_GROWTH * n)
            {
                return None;
            }
        }
        if e.norm() >= solved {
            return None;
        }
        jac = last;
    }
    groups[fixed..fixed + 3]
        .iter()
        .all(|g| g.b.abs() <= width)
        .then_some(())
}

/// Straight rolls (displacements) from the room's centre back to it that
/// turn the ball by `target` (world frame), or `None` when the room is too
/// short for the tilted group or the solve fails.
pub(super) fn train(
    room: &Room,
    target: &UnitQuaternion<f64>,
    r: f64,
) -> Option<Vec<Vector2<f64>>> {
    let room = &room.longer_behind();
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
        let residual = |gs: &[Group]| (total(room, gs, r) * target.inverse()).scaled_axis();
        if solve(
            &mut groups,
            fixed,
            2.0 * room.half_width,
            r,
            SOLVED,
            &residual,
        )
        .is_some()
        {
            return Some(groups.iter().flat_map(|g| room.group(g)).collect());
        }
    }
    None
}

/// How a body's turn under straight rolls is found: by the heading-frame
/// field with the body's closed-form or tabled curvatures (the executor's
/// scheme and step, docs/MATH.md §10(g)), or, for a user profile, by the
/// executor itself.
pub(super) enum Turner {
    /// The heading-frame field, and the body's size.
    Field(StraightRolls, f64),
    /// The executor.
    Executed(Roller),
}

impl Turner {
    /// For `roller`, at extrapolation step `step` (rad of turn).
    pub(super) fn new(roller: &Roller, step: f64) -> Turner {
        roller
            .surface()
            .and_then(|s| StraightRolls::new(s, step).map(|f| Turner::Field(f, s.size)))
            .unwrap_or_else(|| Turner::Executed(roller.clone()))
    }

    fn unit(&self) -> f64 {
        match self {
            Turner::Field(_, size) => *size,
            Turner::Executed(r) => r.unit(),
        }
    }

    /// The orientation after straight rolls by `ds` from `at`.
    pub(super) fn roll(&self, at: &Configuration, ds: &[Vector2<f64>]) -> UnitQuaternion<f64> {
        match self {
            Turner::Field(f, _) => ds.iter().fold(at.orientation, |q, d| f.roll(&q, d)),
            Turner::Executed(roller) => {
                ds.iter()
                    .fold(*at, |c, d| {
                        let segment = Segment {
                            duration: 1.0,
                            velocity: *d,
                            turn_rate: 0.0,
                        };
                        roller.advance(&segment, &c, 1.0)
                    })
                    .orientation
            }
        }
    }

    /// The turn (world frame, left-multiplying) that straight rolls by
    /// `ds` give the body from `at`: rolled, since a body's rolling is not
    /// right-invariant.
    fn turn(&self, at: &Configuration, ds: &[Vector2<f64>]) -> UnitQuaternion<f64> {
        self.roll(at, ds) * at.orientation.inverse()
    }
}

/// The roll-out (world units, towards `−along`) after which the body's
/// turn has tipped the vertical by a quarter turn, at most `longest`.
fn quarter_offset(room: &Room, turner: &Turner, at: &Configuration, longest: f64) -> Option<f64> {
    let s = turner.unit();
    let tipped = |o: f64| (turner.turn(at, &[-room.along * o]) * Vector3::z()).z;
    let (mut lo, mut hi) = (0.0, 0.0);
    let mut o = 0.0;
    while tipped(hi) > 0.0 {
        lo = o;
        o += 0.1 * s;
        if o > longest {
            return None;
        }
        hi = o;
    }
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if tipped(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(hi)
}

/// `(α, β, γ)` with `target = R_s(γ) R_n(β) R_s(α)`, the generalised
/// Euler angles about a spin axis `s` and a tilt axis `n` (made
/// orthogonal to `s`), `β ∈ [0, π]`.
fn euler_about(
    s: &Vector3<f64>,
    n: &Vector3<f64>,
    target: &UnitQuaternion<f64>,
) -> (f64, f64, f64) {
    let e3 = s.normalize();
    let e1 = (n - e3 * n.dot(&e3)).normalize();
    let e2 = e3.cross(&e1);
    let frame = Matrix3::from_columns(&[e1, e2, e3]);
    let m = frame.transpose() * target.to_rotation_matrix().matrix() * frame;
    let beta = acos(m[(2, 2)].clamp(-1.0, 1.0));
    (
        atan2(m[(2, 0)], m[(2, 1)]),
        beta,
        atan2(m[(0, 2)], -m[(1, 2)]),
    )
}

/// Whether `room` is long enough for a body's train from `at`: the
/// roll-out that tips the body by a quarter turn, and loops beyond it.
pub(super) fn long_enough(room: &Room, turner: &Turner, at: &Configuration) -> bool {
    let room = &room.longer_behind();
    let s = turner.unit();
    quarter_offset(room, turner, at, 0.95 * room.behind - 0.025 * s)
        .is_some_and(|o| 2.0 * (0.95 * room.behind - o) >= 0.05 * s && room.ahead >= 0.025 * s)
}

/// Straight rolls (displacements) from the room's centre back to it that
/// turn a body at `at` by `target` (world frame): the ball's three groups
/// (docs/MATH.md §11(d)), with what a body needs instead of the ball's
/// constants. A loop's turn is about the vertical at a rate of the
/// Gaussian curvature times its area, which varies over the body, and the
/// roll-out that tips the vertical by a quarter turn depends on the
/// curvature along the way: both are measured here by executing small
/// probes from `at`, and the widths are then solved by Newton's method on
/// the executed turn. The position is exact (the loops close); `None` when
/// the room is too short for the roll-out or the solve fails.
pub(super) fn body_train(
    room: &Room,
    (turner, fine): (&Turner, &Turner),
    at: &Configuration,
    target: &UnitQuaternion<f64>,
) -> Option<Vec<Vector2<f64>>> {
    let room = &room.longer_behind();
    let s = turner.unit();
    let spin_a = (2.0 * 0.95 * room.ahead).min(MAX_SIDE * s);
    let width = (2.0 * 0.8 * room.half_width).min(MAX_SIDE * s);
    if spin_a < 0.05 * s || width <= 0.0 {
        return None;
    }
    let longest = 0.95 * room.behind - 0.025 * s;
    // The tilted group's loop length after a roll-out by `o`.
    let tilted_a = |o: f64| (2.0 * (0.95 * room.behind - o)).min(MAX_SIDE * s);
    let turn = |gs: &[Group]| {
        let ds: Vec<Vector2<f64>> = gs.iter().flat_map(|g| room.group(g)).collect();
        turner.turn(at, &ds)
    };
    let turn_fine = |gs: &[Group]| {
        let ds: Vec<Vector2<f64>> = gs.iter().flat_map(|g| room.group(g)).collect();
        fine.turn(at, &ds)
    };
    // Every evaluation rolls the whole train: a budget of them for all
    // refinements, beyond which the solve is running away (a split
    // correction does better).
    let spent = std::cell::Cell::new(0usize);
    for refine in [1.0, 0.5, 0.25] {
        if spent.get() > MAX_EVALUATIONS {
            return None;
        }
        let w = width * refine;
        // A thin probe loop's turn from `from`: its axis (signed: positive
        // width) and its rate per unit area.
        let probe = |from: &Configuration, centroid: f64, a: f64| {
            let b = 1e-3 * w;
            let g = Group {
                centroid,
                a,
                b,
                count: 1,
            };
            let v = turner.turn(from, &room.group(&g)).scaled_axis();
            v.try_normalize(1e-300)
                .map(|axis| (axis, v.norm() / (a * b)))
        };
        let group = |centroid: f64, a: f64, gain: f64, angle: f64| {
            let count = ((angle.abs() / (gain * a * w * 0.8)).ceil() as usize)
                .max((angle.abs() / MAX_LOOP_TURN).ceil() as usize)
                .max(1);
            Group {
                centroid,
                a,
                b: angle / (gain * count as f64 * a),
                count,
            }
        };
        // The tilted group from `from`: its roll-out, loop length, axis
        // and gain; `None` when the room is too short for it.
        let tilted = |from: &Configuration| {
            let o = quarter_offset(room, turner, from, longest)?;
            let a = tilted_a(o) * refine;
            if a < 0.05 * s {
                return None;
            }
            let (axis, gain) = probe(from, -o, a)?;
            Some((o, a, axis, gain))
        };
        let a_spin = spin_a * refine;
        let mut groups = vec![];
        let mut rest = *target;
        let mut from = *at;
        let (mut spin_axis, mut spin_gain) = probe(at, 0.0, a_spin)?;
        let (o, a, tilt_axis, tilt_gain) = tilted(at)?;
        let euler = euler_about(&spin_axis, &tilt_axis, &rest);
        if sin(euler.1) < SINGULAR {
            // A quarter turn about the tilt axis first, then what is left.
            let quarter = group(-o, a, tilt_gain, FRAC_PI_2);
            let q = turner.turn(at, &room.group(&quarter));
            rest *= q.inverse();
            groups.push(quarter);
            from.orientation = q * at.orientation;
            (spin_axis, spin_gain) = probe(&from, 0.0, a_spin)?;
        }
        // The tilted group starts from the orientation the first spin
        // leaves, which its roll-out depends on: a few rounds of fixed
        // point, the spin taken about its axis.
        let mut before = from;
        let mut last = None;
        for _ in 0..3 {
            let (o, a, axis, gain) = tilted(&before)?;
            let euler = euler_about(&spin_axis, &axis, &rest);
            before.orientation =
                UnitQuaternion::from_scaled_axis(spin_axis * euler.0) * from.orientation;
            last = Some((o, a, gain, euler));
        }
        let (o, a, tilt_gain, euler) = last?;
        let fixed = groups.len();
        groups.push(group(0.0, a_spin, spin_gain, euler.0));
        groups.push(group(-o, a, tilt_gain, euler.1));
        groups.push(group(0.0, a_spin, spin_gain, euler.2));
        let coarse = |gs: &[Group]| (turn(gs) * target.inverse()).scaled_axis();
        let fine = |gs: &[Group]| (turn_fine(gs) * target.inverse()).scaled_axis();
        let widths = (
            0.9 * (2.0 * room.half_width).min(MAX_SIDE * s),
            2.0 * room.half_width,
        );
        if solve_body(&mut groups, fixed, widths, s, &coarse, &fine, &spent).is_some() {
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

    #[test]
    fn a_body_train_turns_a_body_in_a_corridor() {
        use crate::shape::Shape;
        use crate::surface::shared_surface;
        for shape in [
            Shape::Spheroid {
                equatorial: 1.0,
                polar: 1.5,
            },
            Shape::Egg {
                equatorial: 1.0,
                polar: 1.3,
                taper: 0.2,
            },
        ] {
            let roller = Roller::Body(shared_surface(&shape).unwrap());
            let turners = (
                &Turner::new(&roller, COARSE_STEP),
                &Turner::new(&roller, EXTRAPOLATION_STEP),
            );
            let room = Room {
                along: Vector2::new(0.6, 0.8),
                ahead: 3.0,
                behind: 3.0,
                half_width: 0.15,
            };
            let mut rng = SplitMix64(5);
            for _ in 0..3 {
                let at = Configuration {
                    position: Vector2::new(1.0, -2.0),
                    orientation: random_orientation(rng.next_f64(), rng.next_f64(), rng.next_f64()),
                };
                let target = random_orientation(rng.next_f64(), rng.next_f64(), rng.next_f64());
                let ds = body_train(&room, turners, &at, &target).expect("a train");
                // Executed by the executor itself: the turn asked for.
                let end = ds.iter().fold(at, |c, d| {
                    let s = Segment {
                        duration: 1.0,
                        velocity: *d,
                        turn_rate: 0.0,
                    };
                    roller.advance(&s, &c, 1.0)
                });
                let want = target * at.orientation;
                assert!(end.orientation.angle_to(&want) < 1e-10, "{shape:?}");
                // Closed, and inside the room.
                assert!((end.position - at.position).norm() < 1e-12);
                let mut p = Vector2::zeros();
                for d in &ds {
                    p += d;
                    let s = p.dot(&room.along);
                    assert!(s <= room.ahead + 1e-12 && -s <= room.behind + 1e-12);
                    assert!(p.dot(&room.across()).abs() <= room.half_width + 1e-12);
                }
            }
        }
    }
}
