//! The feedback-transformed (strictly triangular) sphere system, paper eq. 12,
//! and the exact flows of its two vector fields, paper eqs. 13–14
//! (docs/MATH.md §4–5). Everything here is in units of the radius (`r = 1`):
//! the planner scales positions by `1/r` before and `r` after.
//!
//! A chart state is `q = (u, v, ψ, x, y)`:
//!
//! * `g₁ = (1, 0, sin v, cos v cos ψ, −cos v sin ψ)`: the contact point runs
//!   along a latitude circle and the centre along a circular arc;
//! * `g₂ = (0, 1, 0, −sin ψ, −cos ψ)`: the contact runs along a meridian and
//!   the centre along a straight line.
//!
//! Both flows are exact for every amplitude, across the poles too.
//!
//! [`Dynamics`] runs the same two fields for any surface of revolution
//! (docs/MATH.md §6), with `(x, y)` the contact point in world units.

use crate::numeric::{cos, sin_cos, sinc, sinc_prime};
use crate::surface::Surface;
use nalgebra::Vector2;
use std::sync::Arc;

/// A chart state `(u, v, ψ, x, y)`, positions in radii.
pub type State = [f64; 5];

/// Index of each coordinate in a [`State`].
pub(crate) const U: usize = 0;
pub(crate) const V: usize = 1;
pub(crate) const PSI: usize = 2;
pub(crate) const X: usize = 3;
pub(crate) const Y: usize = 4;

/// The `g₁` flow at constant latitude (docs/MATH.md §4 eq. 13 in sinc form,
/// §6 "Flows"): `u` grows by `φ`, the heading by `τφ`, and the contact point
/// runs along an arc of radius `ρ/|τ|` (straight for `τ = 0`), with
/// `ρ = ρ(v)` and `τ = τ(v)` (the sphere: `ρ = cos v`, `τ = sin v`). The one
/// formula of the ball's and the bodies' flows and of the body executor.
pub(crate) fn arc(q: &State, phi: f64, rho: f64, tau: f64) -> State {
    let sigma = 0.5 * tau * phi;
    let chord = rho * phi * sinc(sigma);
    let (sm, cm) = sin_cos(q[PSI] + sigma);
    [
        q[U] + phi,
        q[V],
        q[PSI] + tau * phi,
        q[X] + chord * cm,
        q[Y] - chord * sm,
    ]
}

/// The two control vector fields of the triangular form.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// `g₁`: change of longitude `u` (arc of the centre).
    G1,
    /// `g₂`: change of latitude `v` (straight line of the centre).
    G2,
}

impl Field {
    /// The field's value at `q`.
    pub fn at(self, q: &State) -> State {
        let (sp, cp) = sin_cos(q[PSI]);
        match self {
            Field::G1 => {
                let (sv, cv) = sin_cos(q[V]);
                [1.0, 0.0, sv, cv * cp, -cv * sp]
            }
            Field::G2 => [0.0, 1.0, 0.0, -sp, -cp],
        }
    }

    /// The exact flow `Φ^g_φ(q)` (paper eq. 13 in sinc form, eq. 14).
    pub fn flow(self, q: &State, phi: f64) -> State {
        match self {
            Field::G1 => {
                let (s, c) = sin_cos(q[V]);
                arc(q, phi, c, s)
            }
            Field::G2 => {
                let (sp, cp) = sin_cos(q[PSI]);
                [q[U], q[V] + phi, q[PSI], q[X] - phi * sp, q[Y] - phi * cp]
            }
        }
    }

    /// Flows `q` by `φ` and carries the Jacobian `jac = ∂q/∂(φ₁…φₙ)` along:
    /// `jac ← D_q Φ · jac`, then column `col` is set to `g(Φ(q))`
    /// (docs/MATH.md §5: `∂_φ Φ^g_φ(q) = g(Φ^g_φ(q))`). `D_q Φ` differs from the
    /// identity only in the ψ, x, y rows, so only those are updated.
    pub fn flow_with_jacobian<const N: usize>(
        self,
        q: &State,
        phi: f64,
        jac: &mut [[f64; N]; 5],
        col: usize,
    ) -> State {
        // The same formulas as `flow` and `at`, with each sine computed once:
        // this is the planner's inner loop.
        let (next, g) = match self {
            Field::G1 => {
                let (s, c) = sin_cos(q[V]);
                let sigma = 0.5 * phi * s;
                let (e, de) = (sinc(sigma), sinc_prime(sigma));
                let (sm, cm) = sin_cos(q[PSI] + sigma);
                let chord = c * phi * e;
                let (dx, dy) = (chord * cm, -chord * sm);
                let psi = q[PSI] + phi * s;
                let next = [q[U] + phi, q[V], psi, q[X] + dx, q[Y] + dy];
                let half = 0.5 * phi * c * c;
                let dpsi_dv = phi * c;
                let dx_dv = phi * (-s * e * cm + half * (de * cm - e * sm));
                let dy_dv = -phi * (-s * e * sm + half * (de * sm + e * cm));
                carry_g1(jac, dpsi_dv, (dx, dy), (dx_dv, dy_dv));
                let (sp, cp) = sin_cos(psi);
                (next, [1.0, 0.0, s, c * cp, -c * sp])
            }
            Field::G2 => {
                let (sp, cp) = sin_cos(q[PSI]);
                let next = [q[U], q[V] + phi, q[PSI], q[X] - phi * sp, q[Y] - phi * cp];
                carry_g2(jac, phi, 0.0, (sp, cp));
                // ψ does not change along g₂, so g₂ at the end uses the same sines.
                (next, [0.0, 1.0, 0.0, -sp, -cp])
            }
        };
        for (row, gi) in jac.iter_mut().zip(g) {
            row[col] = gi;
        }
        next
    }

    /// The world-frame segment that executes this flow from chart state `q`
    /// with amplitude `δ = φ/T` over duration `T`, for radius `r`
    /// (docs/MATH.md §5): returns the initial centre velocity and the turn
    /// rate. `g₁` is an arc with `k = −δ sin v`, `g₂` a line.
    pub fn segment(self, q: &State, phi: f64, duration: f64, r: f64) -> (Vector2<f64>, f64) {
        let delta = phi / duration;
        let (sp, cp) = sin_cos(q[PSI]);
        match self {
            Field::G1 => {
                let (sv, cv) = sin_cos(q[V]);
                (Vector2::new(cp, -sp) * (r * delta * cv), -delta * sv)
            }
            Field::G2 => (Vector2::new(-sp, -cp) * (r * delta), 0.0),
        }
    }

    /// Centre path length of this flow from `q` with amplitude `φ`, in radii
    /// (docs/MATH.md §7b).
    pub fn length(self, q: &State, phi: f64) -> f64 {
        match self {
            Field::G1 => (cos(q[V]) * phi).abs(),
            Field::G2 => phi.abs(),
        }
    }

    /// The field used by segment `i` of an alternating sequence that starts
    /// with `first`.
    pub fn alternating(first: Field, i: usize) -> Field {
        match (first, i % 2) {
            (f, 0) => f,
            (Field::G1, _) => Field::G2,
            (Field::G2, _) => Field::G1,
        }
    }
}

/// `jac ← D_qΦ · jac` for a `g₁` flow: `D_qΦ` differs from the identity
/// only in `∂ψ/∂v₀`, `∂(x, y)/∂ψ₀ = (Δy, −Δx)` and `∂(x, y)/∂v₀` (docs/MATH.md §5).
fn carry_g1<const N: usize>(
    jac: &mut [[f64; N]; 5],
    dpsi_dv: f64,
    (dx, dy): (f64, f64),
    (dx_dv, dy_dv): (f64, f64),
) {
    let [_, rv, rp, rx, ry] = jac;
    for (((jv, jp), jx), jy) in rv
        .iter()
        .zip(rp.iter_mut())
        .zip(rx.iter_mut())
        .zip(ry.iter_mut())
    {
        let old_p = *jp;
        *jp += dpsi_dv * jv;
        *jx += dy * old_p + dx_dv * jv;
        *jy += -dx * old_p + dy_dv * jv;
    }
}

/// `jac ← D_qΦ · jac` for a `g₂` flow of meridian length `len`, whose
/// `v₀`-derivative is `dl = L(v₁) − L(v₀)` (0 on the sphere).
fn carry_g2<const N: usize>(jac: &mut [[f64; N]; 5], len: f64, dl: f64, (sp, cp): (f64, f64)) {
    let [_, rv, rp, rx, ry] = jac;
    for (((jv, jp), jx), jy) in rv
        .iter()
        .zip(rp.iter())
        .zip(rx.iter_mut())
        .zip(ry.iter_mut())
    {
        *jx += -len * cp * jp - dl * sp * jv;
        *jy += len * sp * jp - dl * cp * jv;
    }
}

/// Which triangular system a chart solve runs on: the unit sphere of paper
/// eq. 12 (the planner scales positions by `1/r`), or a surface of
/// revolution in world units (docs/MATH.md §6). Both have the same chart
/// `(u, v, ψ, x, y)`, with `(x, y)` the contact point.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Dynamics {
    /// Paper eqs. 12–14 with `r = 1` (the sphere's fast path).
    UnitSphere,
    /// `g₁ = (1, 0, τ, ρ cos ψ, −ρ sin ψ)`, `g₂ = (0, 1, 0, −L sin ψ, −L cos ψ)`.
    Body(Arc<Surface>),
}

/// Amplitudes carried by a Jacobian buffer (see `planner::lm`).
pub(crate) const JACOBIAN_COLUMNS: usize = 9;

impl Dynamics {
    /// The field's value at `q`.
    #[cfg(test)]
    pub fn at(&self, field: Field, q: &State) -> State {
        match self {
            Dynamics::UnitSphere => field.at(q),
            Dynamics::Body(s) => {
                let m = s.meridian(q[V]);
                let (sp, cp) = sin_cos(q[PSI]);
                match field {
                    Field::G1 => [1.0, 0.0, m.tau(), m.rho[0] * cp, -m.rho[0] * sp],
                    Field::G2 => {
                        let l = m.speed();
                        [0.0, 1.0, 0.0, -l * sp, -l * cp]
                    }
                }
            }
        }
    }

    /// The exact flow (docs/MATH.md §6, "Flows"): `g₁` at constant `v` in sinc
    /// form, `g₂` a straight line as long as the meridian arc.
    pub fn flow(&self, field: Field, q: &State, phi: f64) -> State {
        match self {
            Dynamics::UnitSphere => field.flow(q, phi),
            Dynamics::Body(s) => match field {
                Field::G1 => {
                    let m = s.meridian(q[V]);
                    arc(q, phi, m.rho[0], m.tau())
                }
                Field::G2 => {
                    let len = s.meridian_length(q[V], q[V] + phi);
                    let (sp, cp) = sin_cos(q[PSI]);
                    [q[U], q[V] + phi, q[PSI], q[X] - len * sp, q[Y] - len * cp]
                }
            },
        }
    }

    /// [`Field::flow_with_jacobian`] for either system. For a body, `D_qΦ`
    /// of `g₁` adds the `v`-derivatives through `ρ′` and `τ′ = −k`, and
    /// that of `g₂` the `v`-derivative of the arc length, `L(v₁) − L(v₀)`.
    pub fn flow_with_jacobian(
        &self,
        field: Field,
        q: &State,
        phi: f64,
        jac: &mut [[f64; JACOBIAN_COLUMNS]; 5],
        col: usize,
    ) -> State {
        let s = match self {
            Dynamics::UnitSphere => return field.flow_with_jacobian(q, phi, jac, col),
            Dynamics::Body(s) => s,
        };
        let m = s.meridian(q[V]);
        let (next, g) = match field {
            Field::G1 => {
                let (rho, drho) = (m.rho[0], m.rho[1]);
                let (tau, dtau) = (m.tau(), -m.k());
                let sigma = 0.5 * tau * phi;
                let dsigma = 0.5 * dtau * phi;
                let (e, de) = (sinc(sigma), sinc_prime(sigma));
                let (sm, cm) = sin_cos(q[PSI] + sigma);
                let chord = rho * phi * e;
                let (dx, dy) = (chord * cm, -chord * sm);
                let psi = q[PSI] + tau * phi;
                let next = [q[U] + phi, q[V], psi, q[X] + dx, q[Y] + dy];
                let dpsi_dv = phi * dtau;
                let dx_dv = phi * (drho * e * cm + rho * dsigma * (de * cm - e * sm));
                let dy_dv = -phi * (drho * e * sm + rho * dsigma * (de * sm + e * cm));
                carry_g1(jac, dpsi_dv, (dx, dy), (dx_dv, dy_dv));
                let (sp, cp) = sin_cos(psi);
                (next, [1.0, 0.0, tau, rho * cp, -rho * sp])
            }
            Field::G2 => {
                let len = s.meridian_length(q[V], q[V] + phi);
                let (l0, l1) = (m.speed(), s.meridian(q[V] + phi).speed());
                let (sp, cp) = sin_cos(q[PSI]);
                let next = [q[U], q[V] + phi, q[PSI], q[X] - len * sp, q[Y] - len * cp];
                carry_g2(jac, len, l1 - l0, (sp, cp));
                (next, [0.0, 1.0, 0.0, -l1 * sp, -l1 * cp])
            }
        };
        for (row, gi) in jac.iter_mut().zip(g) {
            row[col] = gi;
        }
        next
    }

    /// Path length of the contact point (world units for a body, radii for
    /// the unit sphere) of this flow from `q` with amplitude `φ`.
    pub fn length(&self, field: Field, q: &State, phi: f64) -> f64 {
        match self {
            Dynamics::UnitSphere => field.length(q, phi),
            Dynamics::Body(s) => match field {
                Field::G1 => (s.meridian(q[V]).rho[0] * phi).abs(),
                Field::G2 => s.meridian_length(q[V], q[V] + phi).abs(),
            },
        }
    }

    /// The world segment of this flow from `q` over duration `T`: initial
    /// contact velocity and turn rate, at constant speed (rolling is
    /// rate-independent, so `g₂` is re-timed to constant speed). For the
    /// unit sphere, velocities are scaled by `r`.
    pub fn segment(
        &self,
        field: Field,
        q: &State,
        phi: f64,
        duration: f64,
        r: f64,
    ) -> (Vector2<f64>, f64) {
        match self {
            Dynamics::UnitSphere => field.segment(q, phi, duration, r),
            Dynamics::Body(s) => {
                let delta = phi / duration;
                let (sp, cp) = sin_cos(q[PSI]);
                match field {
                    Field::G1 => {
                        let m = s.meridian(q[V]);
                        (Vector2::new(cp, -sp) * (m.rho[0] * delta), -m.tau() * delta)
                    }
                    Field::G2 => {
                        let speed = s.meridian_length(q[V], q[V] + phi) / duration;
                        (Vector2::new(-sp, -cp) * speed, 0.0)
                    }
                }
            }
        }
    }
}

#[cfg(test)]
// Reference values from the platform's own libm: a second implementation.
#[allow(clippy::disallowed_methods)]
mod tests {
    use super::*;

    fn run<const N: usize>(first: Field, q0: &State, phi: &[f64; N]) -> (State, [[f64; N]; 5]) {
        let mut jac = [[0.0; N]; 5];
        let mut q = *q0;
        for (i, &p) in phi.iter().enumerate() {
            q = Field::alternating(first, i).flow_with_jacobian(&q, p, &mut jac, i);
        }
        (q, jac)
    }

    #[test]
    fn jacobian_matches_central_differences() {
        let q0 = [0.3, -0.4, 1.1, 0.2, -0.7];
        let phi = [0.7, -1.3, 2.2, 0.4, -0.9, 1e-4, 0.5];
        let (_, jac) = run(Field::G1, &q0, &phi);
        let h = 1e-6;
        for i in 0..7 {
            let (mut p, mut m) = (phi, phi);
            p[i] += h;
            m[i] -= h;
            let (qp, _) = run(Field::G1, &q0, &p);
            let (qm, _) = run(Field::G1, &q0, &m);
            for k in 0..5 {
                let fd = (qp[k] - qm[k]) / (2.0 * h);
                assert!(
                    (fd - jac[k][i]).abs() < 1e-8,
                    "d q{k}/d phi{i}: {fd} vs {}",
                    jac[k][i]
                );
            }
        }
    }

    #[test]
    fn flow_with_jacobian_matches_flow_and_field() {
        let q = [0.3, -0.4, 1.1, 0.2, -0.7];
        for field in [Field::G1, Field::G2] {
            let mut jac = [[0.0; 1]; 5];
            let next = field.flow_with_jacobian(&q, 0.8, &mut jac, 0);
            let (a, g) = (field.flow(&q, 0.8), field.at(&next));
            for k in 0..5 {
                assert!((next[k] - a[k]).abs() < 1e-15 && (jac[k][0] - g[k]).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn g1_flow_is_smooth_through_the_straight_limit() {
        // v = 0 makes the arc a straight line: the paper's tan form is 0/0 here.
        let q = [0.0, 0.0, 0.3, 0.0, 0.0];
        let a = Field::G1.flow(&q, 1.5);
        let b = Field::G1.flow(&[0.0, 1e-9, 0.3, 0.0, 0.0], 1.5);
        for k in 0..5 {
            assert!((a[k] - b[k]).abs() < 1e-8);
        }
        assert!((a[X] - 1.5 * 0.3f64.cos()).abs() < 1e-15);
    }

    fn body_run(d: &Dynamics, first: Field, q0: &State, phi: &[f64]) -> (State, [[f64; 9]; 5]) {
        let mut jac = [[0.0; 9]; 5];
        let mut q = *q0;
        for (i, &p) in phi.iter().enumerate() {
            q = d.flow_with_jacobian(Field::alternating(first, i), &q, p, &mut jac, i);
        }
        (q, jac)
    }

    fn bodies() -> Vec<Dynamics> {
        use crate::shape::Shape;
        [
            Shape::Spheroid {
                equatorial: 1.0,
                polar: 2.0,
            },
            Shape::Egg {
                equatorial: 1.0,
                polar: 1.2,
                taper: 0.25,
            },
            Shape::Profile {
                radii: vec![0.9, 1.0, 1.15, 1.2, 1.1, 1.0],
            },
        ]
        .iter()
        .map(|s| Dynamics::Body(Arc::new(Surface::new(s).unwrap())))
        .collect()
    }

    #[test]
    fn body_jacobian_matches_central_differences() {
        let q0 = [0.3, -0.4, 1.1, 0.2, -0.7];
        let phi = [0.7, -1.3, 2.2, 0.4, -0.9, 1e-4, 0.5];
        for d in bodies() {
            let (_, jac) = body_run(&d, Field::G2, &q0, &phi);
            let h = 1e-6;
            for i in 0..7 {
                let (mut p, mut m) = (phi, phi);
                p[i] += h;
                m[i] -= h;
                let (qp, _) = body_run(&d, Field::G2, &q0, &p);
                let (qm, _) = body_run(&d, Field::G2, &q0, &m);
                for k in 0..5 {
                    let fd = (qp[k] - qm[k]) / (2.0 * h);
                    assert!(
                        (fd - jac[k][i]).abs() < 1e-7,
                        "d q{k}/d phi{i}: {fd} vs {}",
                        jac[k][i]
                    );
                }
            }
        }
    }

    #[test]
    fn sphere_as_a_surface_agrees_with_the_fast_path() {
        // The sphere's special path (paper eq. 12–14, r = 1) and the general
        // surface-of-revolution flows must be the same system.
        let sphere = Dynamics::Body(Arc::new(Surface::sphere(1.0).unwrap()));
        let q0 = [0.3, -0.4, 1.1, 0.2, -0.7];
        let phi = [0.7, -1.3, 2.2, 0.4, -0.9, 3.5, 0.5];
        for first in [Field::G1, Field::G2] {
            let (a, ja) = body_run(&sphere, first, &q0, &phi);
            let (b, jb) = body_run(&Dynamics::UnitSphere, first, &q0, &phi);
            for k in 0..5 {
                assert!((a[k] - b[k]).abs() < 1e-13, "{k}: {} vs {}", a[k], b[k]);
                for i in 0..7 {
                    assert!((ja[k][i] - jb[k][i]).abs() < 1e-12);
                }
            }
        }
    }

    #[test]
    fn body_flow_matches_its_field() {
        // ∂_φ Φ(q, φ) = g(Φ(q, φ)): the flows integrate their own fields.
        for d in bodies() {
            let q = [0.3, -0.4, 1.1, 0.2, -0.7];
            for field in [Field::G1, Field::G2] {
                let h = 1e-6;
                let (p, m) = (d.flow(field, &q, 0.8 + h), d.flow(field, &q, 0.8 - h));
                let g = d.at(field, &d.flow(field, &q, 0.8));
                for k in 0..5 {
                    assert!(((p[k] - m[k]) / (2.0 * h) - g[k]).abs() < 1e-8);
                }
            }
        }
    }
}
