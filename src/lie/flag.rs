//! The flag of Lie brackets of two rolling fields, by exact automatic
//! differentiation: fields whose components are jets in `(v, ψ)`, their
//! brackets, and the ranks of `Γ₀ ⊂ Γ₁ ⊂ …` by a small SVD.
//!
//! The fields of a surface of revolution do not depend on `u` (the body is
//! invariant under rotation about its axis) nor on `(x, y)` (the plate is
//! invariant under translation), only on `(v, ψ)`. With docs/MATH.md's
//! convention `[X, Y] = DY·X − DX·Y` the bracket is
//! `[X, Y]ᵢ = Σ_{j ∈ {v, ψ}} (∂_j Yᵢ) X_j − (∂_j Xᵢ) Y_j`, again a field of
//! `(v, ψ)` only, exact to one order less than its operands.

use crate::jet::{Jet, Real};
use crate::surface::Surface;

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
pub(super) struct Flag {
    pub(super) dims: Vec<usize>,
    pub(super) singular_values: Vec<Vec<f64>>,
    /// A level had no non-zero bracket: deeper levels cannot grow.
    pub(super) exhausted: bool,
}

/// `Γ₀ = span{X₁, X₂}`, `Γ_{k+1} = Γ_k + [Xᵢ, new elements of Γ_k]`
/// (left-normed brackets span the Lie algebra; `[X₂, X₁]` and, at each
/// level, brackets equal up to sign to another one or cancelling to
/// rounding are dropped). Stops at rank 5, at `max_depth`, or when a level
/// has no non-zero bracket (then no later level can grow).
/// Ranks count singular values above `tolerance` times the largest.
pub(super) fn filtration(
    generators: &[JetField; 2],
    inv_size: f64,
    tolerance: f64,
    max_depth: usize,
) -> Flag {
    let scaled = |f: &JetField| {
        let mut x = f.value();
        x[3] *= inv_size;
        x[4] *= inv_size;
        x
    };
    let rank = |s: &[f64]| s.iter().filter(|&&x| x > tolerance * s[0]).count();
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
    for depth in 1..=max_depth {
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

#[cfg(test)]
// Reference values from the platform's own libm: a second implementation.
#[allow(clippy::disallowed_methods)]
mod tests {
    use super::*;
    use crate::shape::Shape;

    const TOLERANCE: f64 = 1e-9;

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
        let flag = filtration(&f, 1.0, TOLERANCE, 5);
        assert_eq!(flag.dims, vec![2, 2]);
    }

    #[test]
    fn growth_vector_stops_after_first_repeat() {
        // Any closed convex body reaches 5 at Γ₂, before max_depth matters.
        let s = Surface::sphere(1.0).unwrap();
        let f = montana_fields(&s, 0.3, 0.1, 5);
        let flag = filtration(&f, 1.0, TOLERANCE, 5);
        assert_eq!(flag.dims, vec![2, 3, 5]);
        assert_eq!(flag.singular_values.len(), 3);
    }

    #[test]
    fn montana_fields_match_math_md_for_the_sphere() {
        // Sphere r: M⁻¹K⁻¹ = diag(1/cos v, 1), τ = sin v (docs/MATH.md §4, §6).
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
