//! Controllability of a body of revolution rolling on the plate: the flag of
//! Lie brackets of its two rolling vector fields at a state, by exact
//! automatic differentiation (docs/MATH.md §6; no finite differences). The
//! chart is `q = (u, v, ψ, x, y)`; `flag` holds the brackets and ranks,
//! `explain` the words a UI shows.
//!
//! Two pairs of fields span the same rolling distribution:
//! * Montana's physical fields `X₁, X₂` (inputs `w = ω × e_z`, the body's
//!   world angular velocity), which need the curvature form `K` to be
//!   invertible: `α̇_o = M⁻¹K⁻¹R_ψ w`, `ψ̇ = T M α̇_o`, `α̇_f = R_ψ M α̇_o`;
//! * the triangular fields `g₁, g₂` of Proposition 2 (after the feedback of
//!   Proposition 1), defined for every `K`:
//!   `g₁ = (1, 0, τ, ρ cos ψ, −ρ sin ψ)`, `g₂ = (0, 1, 0, −L sin ψ, −L cos ψ)`.
//!
//! `Xⱼ = g₁ A₁ⱼ + g₂ A₂ⱼ` with `A = diag(L/h′, 1/(Lκ)) R_ψ` invertible, so
//! the two pairs generate the same flag: Montana's fields are used where `K`
//! is invertible, the triangular ones where it is not (cylinders and cones,
//! inflections of a user profile).

mod explain;
mod flag;

pub use flag::{montana_fields, triangular_fields, JetField};

use crate::chart::ChartPoint;
use crate::jet::{Jet, Real, JET_ORDER};
use crate::numeric::{atan2, hypot, increasing_root, sin_cos};
use crate::shape::{Shape, ShapeError, MIN_RELATIVE_CURVATURE};
use crate::surface::{analysable_surface, Surface};
use explain::Findings;
use flag::filtration;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use serde::Serialize;
use std::f64::consts::FRAC_1_SQRT_2;
use thiserror::Error;

/// Default rank tolerance: a singular value counts if it exceeds this times
/// the largest one (of the dimensionless bracket matrix).
pub const DEFAULT_RANK_TOLERANCE: f64 = 1e-9;
/// Default number of bracket levels: `Γ₀ … Γ₅`, brackets of length ≤ 6.
pub const DEFAULT_MAX_DEPTH: usize = 5;
/// Most bracket levels the jets support (Montana's fields need two more
/// derivatives of the meridian than there are levels).
pub const MAX_DEPTH: usize = JET_ORDER - 2;
/// How far off a tip (rad of the profile parameter) a body's tip contact is
/// analysed. Rolling on a plane is a (2,3,5) distribution wherever the
/// Gaussian curvatures differ (Bryant–Hsu; Agrachev), an open condition that
/// holds at a convex body's tip (`K = κ² > 0`), so the rank there is the
/// rank just beside it.
pub const TIP_OFFSET: f64 = 0.02;

/// A contact with `ρ < POLE_TOLERANCE · size` is at a tip of the body,
/// where the chart degenerates (Montana's fields grow like `1/ρ`, their
/// brackets lose about `|log₁₀ ρ|` digits per level: still good to `1e-4`).
pub const POLE_TOLERANCE: f64 = 1e-4;
/// How far (rad) the contact normal of a cylinder or cone may be from a
/// normal of its lateral surface.
pub const LATERAL_TOLERANCE: f64 = 1e-6;

/// Options of [`analyse`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LieOptions {
    /// Relative rank tolerance, in `[1e-15, 1e-2]`
    /// ([`DEFAULT_RANK_TOLERANCE`]).
    pub tolerance: f64,
    /// Bracket levels, `1 ..= MAX_DEPTH` ([`DEFAULT_MAX_DEPTH`]).
    pub max_depth: usize,
}

impl Default for LieOptions {
    fn default() -> Self {
        Self {
            tolerance: DEFAULT_RANK_TOLERANCE,
            max_depth: DEFAULT_MAX_DEPTH,
        }
    }
}

/// Why an analysis cannot be made.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LieError {
    /// The shape is invalid (a non-convex profile is not an error here).
    #[error(transparent)]
    Shape(#[from] ShapeError),
    /// The rank tolerance is not a number in `[1e-15, 1e-2]`.
    #[error("tolerance: must be a number in [1e-15, 1e-2]")]
    Tolerance,
    /// `max_depth` is outside `1 ..= MAX_DEPTH`.
    #[error("max_depth: must be 1 to {MAX_DEPTH}, got {0}")]
    Depth(usize),
    /// A chart state `(u, v, ψ)` is not finite, or `v` is outside the patch
    /// of a cylinder or cone.
    #[error("state: (u, v, psi) must be finite, with v in the patch of the {0}")]
    State(&'static str),
    /// A cylinder or cone would rest on a cap, an edge or its apex: only
    /// the lateral surface is modelled.
    #[error(
        "orientation: the {kind} would rest on {on}, not on its lateral surface (the only \
         part modelled); lay it on its side so that a generator touches the plate"
    )]
    NotLateral {
        /// `cylinder` or `cone`.
        kind: &'static str,
        /// What it rests on instead.
        on: &'static str,
    },
}

/// The singular sets of Proposition 2 at the analysed state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Singular {
    /// The contact is at a tip (`ρ ≈ 0`): a singularity of the chart.
    pub pole: bool,
    /// `κ = 0` (equivalently `k = 0`): the curvature form is singular.
    pub curvature_zero: bool,
    /// `ρ`, distance of the contact from the axis (world units).
    pub rho: f64,
    /// Meridian normal curvature `κ` (1/length).
    pub kappa: f64,
    /// `k = (ρ′/L)′ = −h′κ`: `[g₁, g₂] = k ∂_ψ`.
    pub k: f64,
    /// `k′ = dk/dv`: `[g₂, [g₁, g₂]]` has `k′` in its `ψ` entry.
    pub k_prime: f64,
}

/// Which pair of fields spans the rolling distribution in an [`Analysis`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Fields {
    /// Montana's physical fields `X₁, X₂` (need an invertible `K`).
    Montana,
    /// The triangular `g₁, g₂` of Proposition 2 (any `K`).
    Triangular,
}

/// The bracket flag at one state. Serialises to JSON as is.
///
/// ```
/// use plateball::{analyse, LieOptions, Shape};
/// let egg = Shape::Egg { equatorial: 1.0, polar: 1.3, taper: 0.2 };
/// let a = analyse(&egg, None, &LieOptions::default()).unwrap();
/// assert_eq!(a.growth_vector, vec![2, 3, 5]);
/// assert!(a.controllable);
/// let cylinder = Shape::Cylinder { radius: 1.0, height: 2.0 };
/// let c = analyse(&cylinder, None, &LieOptions::default()).unwrap();
/// assert_eq!(c.growth_vector, vec![2, 2]);
/// assert!(!c.controllable && c.reason.is_some());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Analysis {
    /// `dim Γ₀, dim Γ₁, …`: until it reaches 5, else up to and including the
    /// first repeat after the last growth within the depth.
    pub growth_vector: Vec<usize>,
    /// The brackets span all five directions at this state (Lie algebra
    /// rank condition).
    pub controllable: bool,
    /// Why the fields or the answer are what they are, when it is not the
    /// plain case (developable body, singular `K`, a tip).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// Which pair of fields generated the flag.
    pub fields: Fields,
    /// `(u, v, ψ)` in the body's chart (JSON: `[u, v, psi]`).
    pub state: ChartPoint,
    /// The singular sets at the state.
    pub singular: Singular,
    /// One or two plain sentences for a UI panel.
    pub explanation: String,
    /// Singular values (largest first) of `[Γ₀]`, `[Γ₁]`, … with the `x, y`
    /// rows divided by the body size.
    pub singular_values: Vec<Vec<f64>>,
    /// The relative rank tolerance used.
    pub tolerance: f64,
}

/// The state used without an orientation: `u = 0.2`, `ψ = 0.5`, `v` at 37 %
/// of the parameter range (away from tips, equators and cone apices).
pub fn generic_state(surface: &Surface) -> ChartPoint {
    let (lo, hi) = surface.parameter_range();
    ChartPoint::new(0.2, lo + 0.37 * (hi - lo), 0.5)
}

/// The chart state of a resting orientation (body → world). Closed bodies:
/// the contact is the supporting point with outward normal `−Rᵀe_z`
/// (docs/MATH.md §6). Cylinders and cones touch along a whole generator:
/// `u` from the normal, `v` mid-patch; a normal that is not one of the
/// lateral surface is [`LieError::NotLateral`].
pub fn contact_state(
    surface: &Surface,
    orientation: &UnitQuaternion<f64>,
) -> Result<ChartPoint, LieError> {
    let r = orientation.to_rotation_matrix().into_inner();
    let n = -r.row(2).transpose();
    let horizontal = hypot(n.x, n.y);
    if surface.is_closed() {
        let mut p = surface.chart_of(&r);
        if matches!(surface.shape, Shape::Profile { .. }) {
            p.v = support_latitude(surface, horizontal, n.z, p.v);
        }
        return Ok(p);
    }
    let (lo, hi) = surface.parameter_range();
    let mid = 0.5 * (lo + hi);
    let lateral = surface.normal_elevation(mid);
    let elevation = atan2(n.z, horizontal);
    let kind = surface.shape.kind().name();
    if (elevation - lateral).abs() > LATERAL_TOLERANCE {
        let on = match (kind, elevation > lateral) {
            ("cone", true) => "its apex",
            ("cone", false) => "its base or the rim of its base",
            _ => "an end cap or the rim of one",
        };
        return Err(LieError::NotLateral { kind, on });
    }
    let u = atan2(n.y, n.x);
    let (su, cu) = sin_cos(u);
    let a = r * Vector3::new(-su, cu, 0.0);
    Ok(ChartPoint::new(u, mid, atan2(-a.y, a.x)))
}

/// The latitude of the point a possibly non-convex meridian rests on, for
/// the body direction `n = (horizontal (cos u, sin u), nz)`: the maximiser of
/// the support function `s(v) = ρ(v)·horizontal + h(v)·nz`. `guess` (the
/// inverse Gauss map) is kept unless a grid finds a higher point.
fn support_latitude(surface: &Surface, horizontal: f64, nz: f64, guess: f64) -> f64 {
    use std::f64::consts::FRAC_PI_2;
    let support = |v: f64| {
        let (rho, h) = surface.meridian_in(v);
        rho * horizontal + h * nz
    };
    const N: usize = 256;
    let grid = |i: usize| -FRAC_PI_2 + std::f64::consts::PI * i as f64 / N as f64;
    let best = (0..=N)
        .max_by(|&a, &b| support(grid(a)).total_cmp(&support(grid(b))))
        .unwrap_or(0);
    if support(grid(best)) <= support(guess) + 1e-12 * surface.size {
        return guess;
    }
    // The root of −s′ (increasing through the maximum), kept inside the
    // neighbouring grid cells.
    let falling = |v: f64| {
        let m = surface.meridian(v);
        let slope = m.rho[1] * horizontal + m.h[1] * nz;
        let curve = m.rho[2] * horizontal + m.h[2] * nz;
        (-slope, -curve)
    };
    let (lo, hi) = (grid(best.saturating_sub(1)), grid((best + 1).min(N)));
    increasing_root(falling, lo, hi, grid(best), 1e-15)
}

/// Analyses `shape` at `orientation` (body → world), or at
/// [`generic_state`] without one.
pub fn analyse(
    shape: &Shape,
    orientation: Option<&UnitQuaternion<f64>>,
    options: &LieOptions,
) -> Result<Analysis, LieError> {
    let surface = analysable_surface(shape)?;
    let state = match orientation {
        Some(q) => contact_state(&surface, q)?,
        None => generic_state(&surface),
    };
    analyse_at(&surface, state, options)
}

/// Analyses `surface` at the chart state `(u, v, ψ)` (any real `v` for a
/// closed body, `v` in [`Surface::parameter_range`] for a cylinder or cone).
///
/// A ball more than 45° from the chart's equator is analysed in the rotated
/// chart with poles on body `±x`, which has the same equations (docs/MATH.md §3)
/// and is well conditioned there; the reported state is still `state`. Any
/// other body with its contact at a tip (`ρ < POLE_TOLERANCE · size`) is
/// analysed [`TIP_OFFSET`] off the tip along the meridian and reported with
/// `singular.pole` set: the chart is singular at a tip, the rolling is not
/// (see [`TIP_OFFSET`]).
pub fn analyse_at(
    surface: &Surface,
    state: ChartPoint,
    options: &LieOptions,
) -> Result<Analysis, LieError> {
    analyse_chart(surface, state, options, true)
}

fn analyse_chart(
    surface: &Surface,
    state: ChartPoint,
    options: &LieOptions,
    may_rotate: bool,
) -> Result<Analysis, LieError> {
    if !(options.tolerance >= 1e-15 && options.tolerance <= 1e-2) {
        return Err(LieError::Tolerance);
    }
    if !(1..=MAX_DEPTH).contains(&options.max_depth) {
        return Err(LieError::Depth(options.max_depth));
    }
    let kind = surface.shape.kind();
    let (lo, hi) = surface.parameter_range();
    let ChartPoint { u, v, psi } = state;
    let in_patch = surface.is_closed() || (lo..=hi).contains(&v);
    if !(u.is_finite() && v.is_finite() && psi.is_finite() && in_patch) {
        return Err(LieError::State(kind.name()));
    }
    let m = surface.meridian(v);
    let pole = m.rho[0].abs() < POLE_TOLERANCE * surface.size;
    let near_pole = m.rho[0].abs() < FRAC_1_SQRT_2 * surface.size;
    if may_rotate && near_pole && surface.sphere_radius().is_some() {
        // A ball's equations are the same in every rotated chart (docs/MATH.md
        // §3): nearer a pole than 45°, re-express the state in the chart
        // with poles on body ±x, where the contact is within 45° of the
        // equator and the chart is well conditioned.
        let q = Matrix3::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0);
        let r = surface.rotation_of(&state) * q;
        let mut a = analyse_chart(surface, surface.chart_of(&r), options, false)?;
        a.state = state;
        a.singular = singular_at(surface, v, pole);
        if pole {
            a.reason = Some(explain::ball_pole_reason());
        }
        return Ok(a);
    }
    if pole {
        let off = v - TIP_OFFSET.copysign(v);
        let mut a = analyse_chart(surface, ChartPoint::new(u, off, psi), options, false)?;
        a.state = state;
        a.singular = singular_at(surface, v, true);
        a.explanation = explain::tip_explanation(kind, TIP_OFFSET, &a.explanation);
        return Ok(a);
    }
    let singular = singular_at(surface, v, false);
    let size = surface.size;
    let k_form = [m.h[1] / (m.rho[0] * m.speed()), m.kappa()];
    let k_singular = k_form
        .iter()
        .any(|x| x.abs() * size < MIN_RELATIVE_CURVATURE);
    let flag_to = |depth: usize| {
        let fields = if k_singular {
            triangular_fields(surface, v, psi, depth)
        } else {
            montana_fields(surface, v, psi, depth)
        };
        filtration(&fields, 1.0 / size, options.tolerance, depth)
    };
    // Jets of order 2 give Γ₀ … Γ₂ exactly, and most states reach rank 5
    // there ([2, 3, 5]) at a tenth of the cost of the full order.
    let mut flag = flag_to(options.max_depth.min(2));
    if flag.dims.last() != Some(&5) && !flag.exhausted && options.max_depth > 2 {
        flag = flag_to(options.max_depth);
    }
    let findings = Findings {
        kind,
        dims: &flag.dims,
        developable: !surface.is_closed(),
        k_singular,
        longest: options.max_depth + 1,
        everywhere: matches!(surface.shape, Shape::Sphere { .. } | Shape::Spheroid { .. }),
    };
    let (reason, explanation) = (findings.reason(), findings.explanation());
    Ok(Analysis {
        controllable: flag.dims.last() == Some(&5),
        growth_vector: flag.dims,
        reason,
        fields: if k_singular {
            Fields::Triangular
        } else {
            Fields::Montana
        },
        // −0 → 0 for the JSON.
        state: ChartPoint::new(u + 0.0, v + 0.0, psi + 0.0),
        singular,
        explanation,
        singular_values: flag.singular_values,
        tolerance: options.tolerance,
    })
}

fn singular_at(surface: &Surface, v: f64, pole: bool) -> Singular {
    let m = surface.meridian(v);
    // k = −τ′ (τ = −ρ′/L), so k′ = −τ″; τ as a jet in v.
    let (rho, h) = surface.meridian_in(Jet::v(v, 3));
    let (rho1, h1) = (rho.d_v(), h.d_v());
    let tau = -(rho1 / (rho1 * rho1 + h1 * h1).sqrt());
    let kappa = m.kappa();
    Singular {
        pole,
        curvature_zero: kappa.abs() * surface.size < MIN_RELATIVE_CURVATURE,
        // `+ 0.0` turns −0 into 0 for the JSON.
        rho: m.rho[0] + 0.0,
        kappa: kappa + 0.0,
        k: -tau.derivative(1, 0) + 0.0,
        k_prime: -tau.derivative(2, 0) + 0.0,
    }
}

/// The growth vector of the flag generated by two fields (any pair, e.g.
/// [`montana_fields`] or [`triangular_fields`] at order `max_depth`), with
/// the `x, y` components divided by `size`.
pub fn growth_vector(fields: &[JetField; 2], size: f64, options: &LieOptions) -> Vec<usize> {
    filtration(fields, 1.0 / size, options.tolerance, options.max_depth).dims
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn support_latitude_leaves_a_concave_guess() {
        // A dented profile: its concave equator (v = 0) has a horizontal
        // normal too, but the body rests on a lobe, where ρ′ = 0 and κ > 0.
        let s = Surface::analysable(&Shape::Profile {
            radii: vec![1.0, 1.0, 1.0, 0.6, 1.0, 1.0, 1.0],
        })
        .unwrap();
        assert!(s.meridian(0.0).kappa() < 0.0);
        let v = support_latitude(&s, 1.0, 0.0, 0.0);
        let m = s.meridian(v);
        assert!(
            v.abs() > 0.4 && m.rho[1].abs() < 1e-12 && m.kappa() > 0.0,
            "{v}"
        );
        // A supporting guess is kept.
        assert_eq!(support_latitude(&s, 1.0, 0.0, v), v);
    }
}
