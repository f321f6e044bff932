//! Controllability of a body of revolution rolling on the plate: the flag of
//! Lie brackets of its two rolling vector fields at a state, by exact
//! automatic differentiation (MATH.md §6; no finite differences).
//!
//! The chart is `q = (u, v, ψ, x, y)`. The fields of a surface of revolution
//! do not depend on `u` (the body is invariant under rotation about its
//! axis) nor on `(x, y)` (the plate is invariant under translation), only
//! on `(v, ψ)`. So their components are [`Jet`]s in `(v, ψ)`, and with
//! MATH.md's convention `[X, Y] = DY·X − DX·Y` the bracket is
//! `[X, Y]ᵢ = Σ_{j ∈ {v, ψ}} (∂_j Yᵢ) X_j − (∂_j Xᵢ) Y_j`, again a field of
//! `(v, ψ)` only, exact to one order less than its operands.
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

pub use crate::jet::Jet;
use crate::jet::{Real, JET_ORDER};
use crate::surface::{Shape, ShapeError, Surface, MIN_RELATIVE_CURVATURE};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use serde::Serialize;
use std::f64::consts::FRAC_1_SQRT_2;
use std::sync::{Arc, Mutex};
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

/// The bracket flag at one state. Serialises to JSON as is.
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
    /// `"montana"` or `"triangular"`.
    pub fields: &'static str,
    /// `(u, v, ψ)` in the body's chart.
    pub state: [f64; 3],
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

/// A vector field on `(u, v, ψ, x, y)` whose components are jets in `(v, ψ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JetField(pub [Jet; 5]);

const V: usize = 1;
const PSI: usize = 2;

impl JetField {
    /// The field at the point.
    pub fn value(&self) -> [f64; 5] {
        self.0.map(|c| c.value())
    }

    /// The lowest order of its components.
    pub fn order(&self) -> usize {
        self.0.iter().map(Jet::order).min().unwrap_or(0)
    }

    /// `[self, other] = D other · self − D self · other`.
    pub fn bracket(&self, other: &Self) -> Self {
        let (a, b) = self.bracket_terms(other);
        Self(std::array::from_fn(|i| a[i] - b[i]))
    }

    /// The two terms `D Y·X` and `D X·Y` of `[X, Y]`.
    fn bracket_terms(&self, y: &Self) -> ([Jet; 5], [Jet; 5]) {
        let x = self;
        let along = |f: &Self, g: &Self| -> [Jet; 5] {
            std::array::from_fn(|i| f.0[i].d_v() * g.0[V] + f.0[i].d_psi() * g.0[PSI])
        };
        (along(y, x), along(x, y))
    }
}

/// Jets of the meridian forms at `(v, ψ)`.
struct Forms {
    rho: Jet,
    rho1: Jet,
    h1: Jet,
    l: Jet,
    /// `ρ′h″ − h′ρ″ = κL³`.
    kappa_l3: Jet,
    sin: Jet,
    cos: Jet,
}

fn forms(surface: &Surface, v: f64, psi: f64, order: usize) -> Forms {
    let (rho, h) = surface.meridian_in(Jet::v(v, order + 2));
    let (rho1, h1) = (rho.d_v(), h.d_v());
    let (rho2, h2) = (rho1.d_v(), h1.d_v());
    let (sin, cos) = Jet::psi(psi, order).sin_cos();
    Forms {
        rho,
        rho1,
        h1,
        l: (rho1 * rho1 + h1 * h1).sqrt(),
        kappa_l3: rho1 * h2 - h1 * rho2,
        sin,
        cos,
    }
}

/// The triangular fields `g₁, g₂` of Proposition 2 at `(v, ψ)`, exact to
/// `order` (at most `JET_ORDER − 2`).
pub fn triangular_fields(surface: &Surface, v: f64, psi: f64, order: usize) -> [JetField; 2] {
    let f = forms(surface, v, psi, order);
    let (zero, one) = (Jet::constant(0.0), Jet::constant(1.0));
    let tau = -(f.rho1 / f.l);
    [
        JetField([one, zero, tau, f.rho * f.cos, -(f.rho * f.sin)]),
        JetField([zero, one, zero, -(f.l * f.sin), -(f.l * f.cos)]),
    ]
}

/// Montana's fields `X₁, X₂` (the columns for `w = e₁, e₂`, `w = ω × e_z`)
/// at `(v, ψ)`, exact to `order` (at most `JET_ORDER − 2`). Needs `h′ ≠ 0`
/// and `κ ≠ 0` (an invertible curvature form `K`).
pub fn montana_fields(surface: &Surface, v: f64, psi: f64, order: usize) -> [JetField; 2] {
    let f = forms(surface, v, psi, order);
    let tau = -(f.rho1 / f.l);
    // M⁻¹K⁻¹ = diag(L/h′, 1/(Lκ)) = diag(L/h′, L²/(κL³)).
    let a1 = f.l / f.h1;
    let a2 = f.l * f.l / f.kappa_l3;
    let (s, c) = (f.sin, f.cos);
    // R_ψ e₁ = (cos ψ, −sin ψ), R_ψ e₂ = (−sin ψ, −cos ψ).
    [(c, -s), (-s, -c)].map(|(p1, p2)| {
        let du = a1 * p1;
        let dv = a2 * p2;
        let (mu, mv) = (f.rho * du, f.l * dv);
        // α̇_f = R_ψ M α̇_o.
        JetField([du, dv, tau * du, c * mu - s * mv, -(s * mu) - c * mv])
    })
}

/// Singular values, largest first, of the 5 × m matrix with these columns:
/// one-sided Jacobi (Hestenes) on its transpose. The five rows are rotated
/// pairwise until mutually orthogonal; their norms are then the singular
/// values (the largest `min(5, m)` are returned). Rows below `ε‖A‖_F` count
/// as zero (else rank-deficient inputs never settle). Accurate to about
/// `ε σ_max`, and small: no general SVD code in the wasm module.
fn singular_values(columns: &[[f64; 5]]) -> Vec<f64> {
    let m = columns.len();
    // Row-major: a[i m + k] = entry (i, k).
    let mut a = vec![0.0; 5 * m];
    for (k, c) in columns.iter().enumerate() {
        for i in 0..5 {
            a[i * m + k] = c[i];
        }
    }
    let dot = |a: &[f64], p: usize, q: usize| dot(&a[p * m..][..m], &a[q * m..][..m]);
    let floor = f64::EPSILON * f64::EPSILON * (0..5).map(|i| dot(&a, i, i)).sum::<f64>();
    for _sweep in 0..60 {
        let mut rotated = false;
        for p in 0..4 {
            for q in p + 1..5 {
                let (alpha, beta, gamma) = (dot(&a, p, p), dot(&a, q, q), dot(&a, p, q));
                if alpha <= floor
                    || beta <= floor
                    || gamma.abs() <= f64::EPSILON * (alpha * beta).sqrt()
                {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let cs = 1.0 / (1.0 + t * t).sqrt();
                let sn = cs * t;
                for k in 0..m {
                    let (x, y) = (a[p * m + k], a[q * m + k]);
                    a[p * m + k] = cs * x - sn * y;
                    a[q * m + k] = sn * x + cs * y;
                }
            }
        }
        if !rotated {
            break;
        }
    }
    let mut s: Vec<f64> = (0..5).map(|i| dot(&a, i, i).sqrt()).collect();
    // Insertion sort, largest first: five values, and `sort_by` adds ~6 KB
    // of wasm.
    for i in 1..5 {
        let mut j = i;
        while j > 0 && s[j - 1] < s[j] {
            s.swap(j - 1, j);
            j -= 1;
        }
    }
    s.truncate(m.min(5));
    s
}

#[inline(never)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Dimensions and singular values of `Γ₀ … Γ_d`.
struct Flag {
    dims: Vec<usize>,
    singular_values: Vec<Vec<f64>>,
    /// A level had no non-zero bracket: deeper levels cannot grow.
    exhausted: bool,
}

/// `Γ₀ = span{X₁, X₂}`, `Γ_{k+1} = Γ_k + [Xᵢ, new elements of Γ_k]`
/// (left-normed brackets span the Lie algebra; `[X₂, X₁]` and, at each
/// level, brackets equal up to sign to another one or cancelling to
/// rounding are dropped). Stops at rank 5, at `max_depth`, or when a level
/// has no non-zero bracket (then no later level can grow).
fn filtration(generators: &[JetField; 2], inv_size: f64, options: &LieOptions) -> Flag {
    let scaled = |f: &JetField| {
        let mut x = f.value();
        x[3] *= inv_size;
        x[4] *= inv_size;
        x
    };
    let rank = |s: &[f64]| s.iter().filter(|&&x| x > options.tolerance * s[0]).count();
    let mut columns: Vec<[f64; 5]> = generators.iter().map(scaled).collect();
    let s = singular_values(&columns);
    let mut flag = Flag {
        dims: vec![rank(&s)],
        singular_values: vec![s],
        exhausted: false,
    };
    let mut newest: Vec<JetField> = generators.to_vec();
    // Equal up to sign, coefficient by coefficient (a Jacobi identity).
    let same = |a: &JetField, b: &JetField| {
        let agree = |sign: f64| (0..5).all(|i| a.0[i].agrees(&b.0[i].scale(sign), 1e-12));
        agree(1.0) || agree(-1.0)
    };
    for depth in 1..=options.max_depth {
        if flag.dims.last() == Some(&5) {
            break;
        }
        let mut next: Vec<JetField> = Vec::new();
        for (n, y) in newest.iter().enumerate() {
            for (i, x) in generators.iter().enumerate() {
                if depth == 1 && i >= n {
                    continue; // [X₁, X₁], [X₂, X₁] = −[X₁, X₂], [X₂, X₂]
                }
                let (a, b) = x.bracket_terms(y);
                if (0..5).all(|k| a[k].agrees(&b[k], 64.0 * f64::EPSILON)) {
                    continue; // cancels to rounding: the zero field
                }
                let z = JetField(std::array::from_fn(|k| a[k] - b[k]));
                if next.iter().any(|w| same(w, &z)) {
                    continue;
                }
                next.push(z);
            }
        }
        if next.is_empty() {
            let (d, s) = (
                flag.dims[depth - 1],
                flag.singular_values[depth - 1].clone(),
            );
            flag.dims.push(d);
            flag.singular_values.push(s);
            flag.exhausted = true;
            break;
        }
        columns.extend(next.iter().map(scaled));
        let s = singular_values(&columns);
        flag.dims.push(rank(&s));
        flag.singular_values.push(s);
        newest = next;
    }
    // Until 5, or up to the first repeat after the last growth.
    if flag.dims.last() != Some(&5) {
        let last_growth = (1..flag.dims.len())
            .rev()
            .find(|&i| flag.dims[i] > flag.dims[i - 1])
            .unwrap_or(0);
        let keep = (last_growth + 2).min(flag.dims.len());
        flag.dims.truncate(keep);
        flag.singular_values.truncate(keep);
    }
    flag
}

fn kind_name(shape: &Shape) -> &'static str {
    match shape {
        Shape::Sphere { .. } => "sphere",
        Shape::Spheroid { .. } => "spheroid",
        Shape::Egg { .. } => "egg",
        Shape::Cylinder { .. } => "cylinder",
        Shape::Cone { .. } => "cone",
        Shape::Profile { .. } => "profile",
    }
}

/// The state used without an orientation: `u = 0.2`, `ψ = 0.5`, `v` at 37 %
/// of the parameter range (away from tips, equators and cone apices).
pub fn generic_state(surface: &Surface) -> [f64; 3] {
    let (lo, hi) = surface.parameter_range();
    [0.2, lo + 0.37 * (hi - lo), 0.5]
}

/// The chart state of a resting orientation (body → world). Closed bodies:
/// the contact is the supporting point with outward normal `−Rᵀe_z`
/// (MATH.md §6 chart). Cylinders and cones touch along a whole generator:
/// `u` from the normal, `v` mid-patch; a normal that is not one of the
/// lateral surface is [`LieError::NotLateral`].
pub fn contact_state(
    surface: &Surface,
    orientation: &UnitQuaternion<f64>,
) -> Result<[f64; 3], LieError> {
    let r = orientation.to_rotation_matrix().into_inner();
    let n = -r.row(2).transpose();
    let horizontal = n.x.hypot(n.y);
    if surface.is_closed() {
        let (u, mut v, psi) = surface.chart_of(&r);
        if matches!(surface.shape, Shape::Profile { .. }) {
            v = support_latitude(surface, horizontal, n.z, v);
        }
        return Ok([u, v, psi]);
    }
    let (lo, hi) = surface.parameter_range();
    let mid = 0.5 * (lo + hi);
    let lateral = surface.normal_elevation(mid);
    let elevation = n.z.atan2(horizontal);
    let kind = kind_name(&surface.shape);
    if (elevation - lateral).abs() > LATERAL_TOLERANCE {
        let on = match (kind, elevation > lateral) {
            ("cone", true) => "its apex",
            ("cone", false) => "its base or the rim of its base",
            _ => "an end cap or the rim of one",
        };
        return Err(LieError::NotLateral { kind, on });
    }
    let u = n.y.atan2(n.x);
    let (su, cu) = u.sin_cos();
    let a = r * Vector3::new(-su, cu, 0.0);
    Ok([u, mid, (-a.y).atan2(a.x)])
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
    // Newton on s′ = 0, kept inside the neighbouring grid cells (s′ > 0
    // left of the maximum), bisecting when a step leaves them.
    let (mut lo, mut hi) = (grid(best.saturating_sub(1)), grid((best + 1).min(N)));
    let mut v = grid(best);
    for _ in 0..60 {
        let m = surface.meridian(v);
        let slope = m.rho[1] * horizontal + m.h[1] * nz;
        let curve = m.rho[2] * horizontal + m.h[2] * nz;
        if slope > 0.0 {
            lo = v;
        } else {
            hi = v;
        }
        let next = v - slope / curve;
        let next = if next > lo && next < hi {
            next
        } else {
            0.5 * (lo + hi)
        };
        if (next - v).abs() <= 1e-15 {
            return next;
        }
        v = next;
    }
    v
}

/// Analyses `shape` at `orientation` (body → world), or at
/// [`generic_state`] without one.
pub fn analyse(
    shape: &Shape,
    orientation: Option<&UnitQuaternion<f64>>,
    options: &LieOptions,
) -> Result<Analysis, LieError> {
    let surface = surface_of(shape)?;
    let state = match orientation {
        Some(q) => contact_state(&surface, q)?,
        None => generic_state(&surface),
    };
    analyse_at(&surface, state, options)
}

/// The analysable surface of `shape`, built once per shape in a row: a
/// closed surface builds its arc-length table, which costs far more than the
/// analysis (the analysis does not use it), and a UI re-analyses one shape
/// at many orientations.
fn surface_of(shape: &Shape) -> Result<Arc<Surface>, ShapeError> {
    static LAST: Mutex<Option<Arc<Surface>>> = Mutex::new(None);
    let mut last = LAST.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(s) = last.as_ref().filter(|s| &s.shape == shape) {
        return Ok(s.clone());
    }
    let s = Arc::new(Surface::analysable(shape)?);
    *last = Some(s.clone());
    Ok(s)
}

/// The growth vector of the flag generated by two fields (any pair, e.g.
/// [`montana_fields`] or [`triangular_fields`] at order `max_depth`), with
/// the `x, y` components divided by `size`.
pub fn growth_vector(fields: &[JetField; 2], size: f64, options: &LieOptions) -> Vec<usize> {
    filtration(fields, 1.0 / size, options).dims
}

fn format_growth(dims: &[usize]) -> String {
    let items: Vec<String> = dims.iter().map(usize::to_string).collect();
    format!("[{}]", items.join(", "))
}

/// Analyses `surface` at the chart state `(u, v, ψ)` (any real `v` for a
/// closed body, `v` in [`Surface::parameter_range`] for a cylinder or cone).
///
/// A ball more than 45° from the chart's equator is analysed in the rotated
/// chart with poles on body `±x`, which has the same equations (MATH.md §3)
/// and is well conditioned there; the reported state is still `state`. Any
/// other body with its contact at a tip (`ρ < POLE_TOLERANCE · size`) is
/// analysed [`TIP_OFFSET`] off the tip along the meridian and reported with
/// `singular.pole` set: the chart is singular at a tip, the rolling is not
/// (see [`TIP_OFFSET`]).
pub fn analyse_at(
    surface: &Surface,
    state: [f64; 3],
    options: &LieOptions,
) -> Result<Analysis, LieError> {
    analyse_chart(surface, state, options, true)
}

fn analyse_chart(
    surface: &Surface,
    state: [f64; 3],
    options: &LieOptions,
    may_rotate: bool,
) -> Result<Analysis, LieError> {
    if !(options.tolerance >= 1e-15 && options.tolerance <= 1e-2) {
        return Err(LieError::Tolerance);
    }
    if !(1..=MAX_DEPTH).contains(&options.max_depth) {
        return Err(LieError::Depth(options.max_depth));
    }
    let kind = kind_name(&surface.shape);
    let (lo, hi) = surface.parameter_range();
    let [u, v, psi] = state;
    let in_patch = surface.is_closed() || (lo..=hi).contains(&v);
    if !(u.is_finite() && v.is_finite() && psi.is_finite() && in_patch) {
        return Err(LieError::State(kind));
    }
    let m = surface.meridian(v);
    let pole = m.rho[0].abs() < POLE_TOLERANCE * surface.size;
    let near_pole = m.rho[0].abs() < FRAC_1_SQRT_2 * surface.size;
    if may_rotate && near_pole && surface.sphere_radius().is_some() {
        // A ball's equations are the same in every rotated chart (MATH.md
        // §3): nearer a pole than 45°, re-express the state in the chart
        // with poles on body ±x, where the contact is within 45° of the
        // equator and the chart is well conditioned.
        let q = Matrix3::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0);
        let r = surface.rotation_of(u, v, psi) * q;
        let (u2, v2, psi2) = surface.chart_of(&r);
        let mut a = analyse_chart(surface, [u2, v2, psi2], options, false)?;
        a.state = state;
        a.singular = singular_at(surface, v, pole);
        if pole {
            a.reason = Some(
                "the contact is at a tip of the ball (rho = 0), where the chart (u, v, psi) is \
                 singular: a singularity of the chart, not of the system. In the world form \
                 (MATH.md §2) the brackets span all five directions at every orientation; the \
                 state was analysed in the rotated chart with its poles on body ±x, which has \
                 the same equations (§3)"
                    .into(),
            );
        }
        return Ok(a);
    }
    if pole {
        let off = v - TIP_OFFSET.copysign(v);
        let mut a = analyse_chart(surface, [u, off, psi], options, false)?;
        a.state = state;
        a.singular = singular_at(surface, v, true);
        a.explanation = format!(
            concat!(
                "The contact is at a tip of the {}, where the chart (u, v, psi) is singular ",
                "(only psi - u or psi + u is defined there): a singularity of the chart, not of ",
                "the rolling. Rolling on a plane is a (2,3,5) system wherever the body's Gaussian ",
                "curvature differs from the plane's (zero), and the tip is an umbilic with ",
                "K = kappa^2 > 0; the brackets were taken {} rad off the tip. {}"
            ),
            kind, TIP_OFFSET, a.explanation
        );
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
        let o = LieOptions {
            max_depth: depth,
            ..*options
        };
        filtration(&fields, 1.0 / size, &o)
    };
    // Jets of order 2 give Γ₀ … Γ₂ exactly, and most states reach rank 5
    // there ([2, 3, 5]) at a tenth of the cost of the full order.
    let mut flag = flag_to(options.max_depth.min(2));
    if flag.dims.last() != Some(&5) && !flag.exhausted && options.max_depth > 2 {
        flag = flag_to(options.max_depth);
    }
    let dims = flag.dims;
    let controllable = dims.last() == Some(&5);
    let growth = format_growth(&dims);
    let longest = options.max_depth + 1;
    let top = dims.last().copied().unwrap_or(0);
    let developable = !surface.is_closed();
    let reason = if developable {
        Some(format!(
            "a {kind} is developable (kappa = 0 along its generators): its curvature form K is \
             singular, so Montana's fields and the feedback of Proposition 1 (both need K^-1) \
             do not exist and the triangular fields g1, g2 of Proposition 2 are used. \
             [g1, g2] = 0 identically, so {{g1, g2}} is involutive and, by Frobenius, the set \
             reachable from any state is two-dimensional: not controllable (rolling without \
             slip or spin is controllable only if the surfaces are not isometric, and a {kind} \
             is isometric to the plane)"
        ))
    } else if k_singular {
        let mut s = String::from(
            "the curvature form K is singular at this state (kappa = 0: the meridian has an \
             inflection or a flat point here), so Montana's fields, which need K^-1, are \
             undefined; the triangular fields g1, g2 of Proposition 2, which span the same \
             rolling distribution wherever both are defined, are used instead",
        );
        if !controllable {
            s += &format!(
                "; brackets up to length {longest} span only {top} of the five directions here"
            );
        }
        Some(s)
    } else if !controllable {
        Some(format!(
            "brackets up to length {longest} span only {top} of the five directions at this state"
        ))
    } else {
        None
    };
    let (a, b) = if k_singular {
        ("g1", "g2")
    } else {
        ("X1", "X2")
    };
    let everywhere = matches!(surface.shape, Shape::Sphere { .. } | Shape::Spheroid { .. });
    let explanation = if developable {
        format!(
            "[g1, g2] = 0 on a {kind}: the two rolling directions never generate a third, so \
             from any start the body reaches only a two-dimensional set of positions and \
             orientations."
        )
    } else if dims == [2, 3, 5] {
        let reach = if everywhere {
            "as at every state of this body, so any position and orientation can be reached"
        } else {
            "so every nearby position and orientation can be reached from here"
        };
        format!(
            "[{a}, {b}] spins the body about the vertical; [{a}, [{a}, {b}]] and \
             [{b}, [{a}, {b}]] displace it on the plate without turning it: five independent \
             directions, {reach}."
        )
    } else if controllable && dims[1] == 2 {
        format!(
            "Here [{a}, {b}] adds no direction (k = 0: an inflection of the meridian), but \
             longer brackets still give five independent directions (growth {growth}), so every \
             nearby position and orientation can be reached, by slower bracket motions."
        )
    } else if controllable {
        format!(
            "Brackets up to length {} give five independent directions (growth {growth}), so \
             every nearby position and orientation can be reached from here.",
            dims.len()
        )
    } else {
        format!(
            "Brackets up to length {longest} span only {top} of the five directions at this \
             state (growth {growth}): the rank condition fails here."
        )
    };
    Ok(Analysis {
        growth_vector: dims,
        controllable,
        reason,
        fields: if k_singular { "triangular" } else { "montana" },
        state: state.map(|x| x + 0.0), // −0 → 0 for the JSON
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_singular_values_of_known_matrices() {
        // Columns e₁, 2e₂, 3e₁ + 4e₃: singular values of [[1,0,3],[0,2,0],[0,0,4]].
        let cols = [
            [1.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 2.0, 0.0, 0.0, 0.0],
            [3.0, 0.0, 4.0, 0.0, 0.0],
        ];
        let s = singular_values(&cols);
        // AᵀA eigenvalues: 4 and the roots of λ² − 26λ + 16 = 0.
        let r = (169.0f64 - 16.0).sqrt();
        let want = [(13.0 + r).sqrt(), 2.0, (13.0 - r).sqrt()];
        for (a, b) in s.iter().zip(want) {
            assert!((a - b).abs() < 1e-14, "{s:?}");
        }
        // Rank deficient: two equal columns.
        let s = singular_values(&[[1.0, 2.0, 3.0, 4.0, 5.0]; 3]);
        assert!((s[0] - 55f64.sqrt() * 3f64.sqrt()).abs() < 1e-13);
        assert!(s[1] < 1e-14 && s[2] < 1e-14, "{s:?}");
    }

    #[test]
    fn cancellation_drops_cylinder_brackets() {
        let s = Surface::analysable(&Shape::Cylinder {
            radius: 1.0,
            height: 2.0,
        })
        .unwrap();
        let f = triangular_fields(&s, 0.1, 0.3, 4);
        let flag = filtration(&f, 1.0, &LieOptions::default());
        assert_eq!(flag.dims, vec![2, 2]);
    }

    #[test]
    fn growth_vector_stops_after_first_repeat() {
        // Any closed convex body reaches 5 at Γ₂, before max_depth matters.
        let s = Surface::sphere(1.0).unwrap();
        let f = montana_fields(&s, 0.3, 0.1, 5);
        let flag = filtration(&f, 1.0, &LieOptions::default());
        assert_eq!(flag.dims, vec![2, 3, 5]);
        assert_eq!(flag.singular_values.len(), 3);
    }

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

    #[test]
    fn montana_fields_match_math_md_for_the_sphere() {
        // Sphere r: M⁻¹K⁻¹ = diag(1/cos v, 1), τ = sin v (MATH.md §4, §6).
        let (r, v, psi) = (1.5f64, 0.4f64, 0.7f64);
        let s = Surface::sphere(r).unwrap();
        let [x1, _] = montana_fields(&s, v, psi, 2);
        let (sp, cp) = psi.sin_cos();
        let du = cp / v.cos();
        let dv = -sp;
        let want = [
            du,
            dv,
            v.sin() * du,
            cp * r * v.cos() * du - sp * r * dv,
            -sp * r * v.cos() * du - cp * r * dv,
        ];
        for (a, b) in x1.value().iter().zip(want) {
            assert!((a - b).abs() < 1e-14, "{:?}", x1.value());
        }
    }
}
