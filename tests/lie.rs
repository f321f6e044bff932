//! Controllability analysis (`plateball::analyse`): growth vectors of the
//! rolling fields and the closed forms of docs/MATH.md §6 for their brackets.
//! Runs natively and, under wasm-bindgen-test, in Node.
// Reference values from the platform's own libm (std's f64 methods): a
// second implementation beside the library's pure-Rust one.
#![allow(clippy::disallowed_methods)]

mod common;

use common::{egg, oblate, prolate};
use nalgebra::{Matrix5, UnitQuaternion, Vector3};
use plateball::{
    analyse, analyse_at, contact_state, generic_state, growth_vector, montana_fields,
    triangular_fields, Analysis, ChartPoint, Fields, JetField, LieError, LieOptions, Shape,
    Surface, MAX_DEPTH,
};
use std::f64::consts::FRAC_PI_2;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

fn sphere() -> Shape {
    Shape::Sphere { radius: 1.3 }
}
fn convex_profile() -> Shape {
    Shape::Profile {
        radii: vec![1.2, 1.1, 1.0, 0.95, 1.0, 1.1, 1.3],
    }
}
/// A dent at the equator: not convex (κ < 0 there); its spline has six
/// inflection circles, symmetric about the equator.
fn dented_profile() -> Shape {
    Shape::Profile {
        radii: vec![1.0, 1.0, 1.0, 0.6, 1.0, 1.0, 1.0],
    }
}
fn convex_shapes() -> Vec<Shape> {
    vec![sphere(), prolate(), oblate(), egg(), convex_profile()]
}

/// Orientations whose contact is well away from the tips of closed bodies.
fn orientations() -> Vec<UnitQuaternion<f64>> {
    [
        (0.9, 0.3, 0.2),
        (-0.4, 1.3, 0.5),
        (2.0, -0.7, 1.1),
        (0.3, -1.9, -0.8),
        (1.2, 0.0, -2.5),
    ]
    .iter()
    .map(|&(x, y, z)| UnitQuaternion::from_scaled_axis(Vector3::new(x, y, z)))
    .collect()
}

fn options() -> LieOptions {
    LieOptions::default()
}

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol * (1.0 + b.abs()), "{what}: {a} vs {b}");
}

fn close5(a: [f64; 5], b: [f64; 5], what: &str) {
    for i in 0..5 {
        close(a[i], b[i], 1e-12, &format!("{what}[{i}]"));
    }
}

#[test]
fn sphere_is_2_3_5_everywhere_including_its_poles() {
    let a = analyse(&sphere(), None, &options()).unwrap();
    assert_eq!(a.growth_vector, vec![2, 3, 5]);
    assert!(a.controllable && a.reason.is_none(), "{a:?}");
    assert_eq!(a.fields, Fields::Montana);
    for q in orientations() {
        let a = analyse(&sphere(), Some(&q), &options()).unwrap();
        assert_eq!(a.growth_vector, vec![2, 3, 5], "{q:?}");
    }
    // Identity: the contact is the body's south tip (v = −π/2), a chart pole.
    let a = analyse(&sphere(), Some(&UnitQuaternion::identity()), &options()).unwrap();
    assert_eq!(a.growth_vector, vec![2, 3, 5]);
    assert!(a.controllable && a.singular.pole);
    let reason = a.reason.unwrap();
    assert!(
        reason.contains("singularity of the chart, not of the system"),
        "{reason}"
    );
    assert!(reason.contains("world form"), "{reason}");
    // Near the pole too (there the rotated chart is used, silently).
    let s = Surface::analysable(&sphere()).unwrap();
    for v in [FRAC_PI_2 - 1e-3, -FRAC_PI_2 + 1e-8, 1.2] {
        let a = analyse_at(&s, ChartPoint::new(0.3, v, -0.7), &options()).unwrap();
        assert_eq!(a.growth_vector, vec![2, 3, 5], "v = {v}");
        assert_eq!(a.state, ChartPoint::new(0.3, v, -0.7));
    }
}

#[test]
fn convex_bodies_are_2_3_5_at_several_states() {
    for shape in convex_shapes() {
        let s = Surface::analysable(&shape).unwrap();
        let a = analyse(&shape, None, &options()).unwrap();
        assert_eq!(a.growth_vector, vec![2, 3, 5], "{shape:?}");
        assert_eq!(a.state, generic_state(&s));
        for q in orientations() {
            let a = analyse(&shape, Some(&q), &options()).unwrap();
            assert_eq!(a.growth_vector, vec![2, 3, 5], "{shape:?} {q:?}");
            assert!(a.controllable);
            assert_eq!(a.fields, Fields::Montana);
            assert!(!a.singular.pole && !a.singular.curvature_zero);
            assert_eq!(a.singular_values.len(), 3);
            assert!(a.singular_values[2].len() == 5 && a.singular_values[2][4] > 1e-3);
            // The state is the contact of q: the chart maps back to q.
            let ChartPoint { u, v, psi } = a.state;
            let r = q.to_rotation_matrix().into_inner();
            assert!(
                (s.rotation_of(&ChartPoint::new(u, v, psi)) - r).norm() < 1e-10,
                "{shape:?}"
            );
        }
        for v in [-1.2, -0.3, 0.0, 0.8, 1.4] {
            for psi in [-2.0, 0.4] {
                let a = analyse_at(&s, ChartPoint::new(0.1, v, psi), &options()).unwrap();
                assert_eq!(a.growth_vector, vec![2, 3, 5], "{shape:?} v = {v}");
            }
        }
    }
}

#[test]
fn cylinder_and_cone_are_2_2_and_not_controllable() {
    let shapes = [
        Shape::Cylinder {
            radius: 1.0,
            height: 3.0,
        },
        Shape::Cone {
            radius: 1.0,
            height: 2.0,
        },
    ];
    for shape in &shapes {
        let a = analyse(shape, None, &options()).unwrap();
        assert_eq!(a.growth_vector, vec![2, 2], "{shape:?}");
        assert!(!a.controllable);
        assert_eq!(a.fields, Fields::Triangular);
        assert!(a.singular.curvature_zero);
        let reason = a.reason.as_deref().unwrap();
        for word in [
            "developable",
            "[g1, g2] = 0",
            "involutive",
            "two-dimensional",
        ] {
            assert!(reason.contains(word), "{word}: {reason}");
        }
        assert!(
            a.explanation.contains("two-dimensional"),
            "{}",
            a.explanation
        );
        // More bracket levels do not help.
        let deep = LieOptions {
            max_depth: MAX_DEPTH,
            ..options()
        };
        assert_eq!(
            analyse(shape, None, &deep).unwrap().growth_vector,
            vec![2, 2]
        );
    }
    // Lying on its side, at any roll about its axis and any heading.
    for roll in [0.0, 0.7, -2.0] {
        for heading in [0.0, 1.1] {
            let q = UnitQuaternion::from_scaled_axis(Vector3::z() * heading)
                * UnitQuaternion::from_scaled_axis(Vector3::x() * FRAC_PI_2)
                * UnitQuaternion::from_scaled_axis(Vector3::z() * roll);
            let a = analyse(&shapes[0], Some(&q), &options()).unwrap();
            assert_eq!(a.growth_vector, vec![2, 2]);
            assert_eq!(a.state.v, 0.0, "mid-patch v");
        }
    }
    // Upright: on an end cap.
    let e = analyse(&shapes[0], Some(&UnitQuaternion::identity()), &options()).unwrap_err();
    assert!(matches!(e, LieError::NotLateral { .. }), "{e}");
    assert!(e.to_string().contains("end cap"), "{e}");
    // Cone: a lateral contact (normal elevation atan2(r, height)) is fine,
    // its base and its apex are not.
    let el = 1.0f64.atan2(2.0);
    for u in [0.0, 2.0] {
        let n = Vector3::new(el.cos() * f64::cos(u), el.cos() * f64::sin(u), el.sin());
        let q = UnitQuaternion::rotation_between(&n, &-Vector3::z()).unwrap();
        let a = analyse(&shapes[1], Some(&q), &options()).unwrap();
        assert_eq!(a.growth_vector, vec![2, 2]);
        assert!((a.state.u - u).abs() < 1e-12 && a.state.v == 0.5);
    }
    let on = |q: UnitQuaternion<f64>| analyse(&shapes[1], Some(&q), &options()).unwrap_err();
    assert!(on(UnitQuaternion::identity()).to_string().contains("base"));
    let apex_down = UnitQuaternion::from_scaled_axis(Vector3::x() * std::f64::consts::PI);
    assert!(on(apex_down).to_string().contains("apex"));
}

/// `k′ = dk/dv` from the closed-form meridian derivatives: `k = −h′κ`,
/// `κ′ = (ρ′h‴ − h′ρ‴)/L³ − 3κL′/L`.
fn k_prime(m: &plateball::Meridian) -> f64 {
    let l = m.speed();
    let kappa = m.kappa();
    let kappa_prime =
        (m.rho[1] * m.h[3] - m.h[1] * m.rho[3]) / l.powi(3) - 3.0 * kappa * m.speed_prime() / l;
    -m.h[2] * kappa - m.h[1] * kappa_prime
}

fn brackets(s: &Surface, v: f64, psi: f64) -> [JetField; 5] {
    let [g1, g2] = triangular_fields(s, v, psi, 3);
    let g3 = g1.bracket(&g2);
    [g1, g2, g3, g1.bracket(&g3), g2.bracket(&g3)]
}

#[test]
fn brackets_match_the_closed_forms_of_math_md() {
    // General h (docs/MATH.md §6): g₃ = k∂_ψ, g₄ = (0,0,0,kρS,kρC),
    // g₅ = (0,0,k′,kLC,−kLS), det[g₁…g₅] = −k³ρL.
    let states = [(-1.1, 0.3), (-0.2, -2.2), (0.45, 1.0), (1.3, -0.6)];
    for shape in convex_shapes().into_iter().chain([dented_profile()]) {
        let s = Surface::analysable(&shape).unwrap();
        for (v, psi) in states {
            let m = s.meridian(v);
            let (rho, l, k, kp) = (m.rho[0], m.speed(), m.k(), k_prime(&m));
            let (sp, cp) = f64::sin_cos(psi);
            let g = brackets(&s, v, psi);
            let what = format!("{shape:?} v={v} ψ={psi}");
            close5(g[2].value(), [0.0, 0.0, k, 0.0, 0.0], &format!("g3 {what}"));
            close5(
                g[3].value(),
                [0.0, 0.0, 0.0, k * rho * sp, k * rho * cp],
                &format!("g4 {what}"),
            );
            close5(
                g[4].value(),
                [0.0, 0.0, kp, k * l * cp, -k * l * sp],
                &format!("g5 {what}"),
            );
            let det = Matrix5::from_fn(|i, j| g[j].value()[i]).determinant();
            close(det, -k.powi(3) * rho * l, 1e-12, &format!("det {what}"));
        }
    }
}

#[test]
fn brackets_match_the_sphere_and_spheroid_special_cases() {
    // Sphere r: g₃ = −C_v∂_ψ, g₄ = (0,0,0,−rC_v²S_ψ,−rC_v²C_ψ),
    // g₅ = (0,0,S_v,−rC_vC_ψ,rC_vS_ψ), det = r²C_v⁴.
    let r = 1.3;
    let s = Surface::analysable(&sphere()).unwrap();
    for (v, psi) in [(0.3, 0.2), (-1.0, 2.5), (1.4, -0.9)] {
        let (sv, cv) = f64::sin_cos(v);
        let (sp, cp) = f64::sin_cos(psi);
        let g = brackets(&s, v, psi);
        close5(g[2].value(), [0.0, 0.0, -cv, 0.0, 0.0], "sphere g3");
        let g4 = [0.0, 0.0, 0.0, -r * cv * cv * sp, -r * cv * cv * cp];
        close5(g[3].value(), g4, "sphere g4");
        close5(
            g[4].value(),
            [0.0, 0.0, sv, -r * cv * cp, r * cv * sp],
            "sphere g5",
        );
        let det = Matrix5::from_fn(|i, j| g[j].value()[i]).determinant();
        close(det, r * r * cv.powi(4), 1e-12, "sphere det");
    }
    // Spheroid (parametric latitude β): L = √(a²S² + c²C²), k = −ac²C/L³,
    // k′ = ac²S/L³ + 3ac²SC²(a² − c²)/L⁵.
    for (a, c) in [(1.0, 2.0), (1.0, 0.5), (0.7, 3.0)] {
        let s = Surface::analysable(&Shape::Spheroid {
            equatorial: a,
            polar: c,
        })
        .unwrap();
        for (b, psi) in [(0.3, 0.2), (-1.0, 2.5), (1.4, -0.9)] {
            let (sb, cb) = f64::sin_cos(b);
            let (sp, cp) = f64::sin_cos(psi);
            let l = (a * a * sb * sb + c * c * cb * cb).sqrt();
            let k = -a * c * c * cb / l.powi(3);
            let kp = a * c * c * sb / l.powi(3)
                + 3.0 * a * c * c * sb * cb * cb * (a * a - c * c) / l.powi(5);
            let rho = a * cb;
            let g = brackets(&s, b, psi);
            let what = format!("spheroid a={a} c={c} β={b}");
            close5(g[2].value(), [0.0, 0.0, k, 0.0, 0.0], &what);
            close5(
                g[3].value(),
                [0.0, 0.0, 0.0, k * rho * sp, k * rho * cp],
                &what,
            );
            close5(g[4].value(), [0.0, 0.0, kp, k * l * cp, -k * l * sp], &what);
        }
    }
}

#[test]
fn montana_fields_are_the_triangular_ones_times_an_invertible_matrix() {
    // X = [g₁ g₂] A, A = diag(L/h′, 1/(Lκ)) R_ψ (docs/MATH.md §6, Proposition 1).
    for shape in convex_shapes() {
        let s = Surface::analysable(&shape).unwrap();
        for (v, psi) in [(-0.9, 0.3), (0.2, -1.7), (1.1, 2.9)] {
            let m = s.meridian(v);
            let (l, h1, kappa) = (m.speed(), m.h[1], m.kappa());
            let (sp, cp) = f64::sin_cos(psi);
            let rpsi = [[cp, -sp], [-sp, -cp]];
            let d = [l / h1, 1.0 / (l * kappa)];
            let [g1, g2] = triangular_fields(&s, v, psi, 1).map(|f| f.value());
            let x = montana_fields(&s, v, psi, 1).map(|f| f.value());
            for j in 0..2 {
                let (a1, a2) = (d[0] * rpsi[0][j], d[1] * rpsi[1][j]);
                let want: [f64; 5] = std::array::from_fn(|i| g1[i] * a1 + g2[i] * a2);
                close5(x[j], want, &format!("{shape:?} X{}", j + 1));
            }
        }
    }
}

#[test]
fn montana_and_triangular_growth_vectors_agree_on_convex_shapes() {
    let opts = options();
    for shape in convex_shapes() {
        let s = Surface::analysable(&shape).unwrap();
        for (v, psi) in [
            (-1.2, 0.3),
            (-0.4, -1.7),
            (0.0, 0.0),
            (0.6, 2.9),
            (1.3, 1.0),
        ] {
            let t = growth_vector(
                &triangular_fields(&s, v, psi, opts.max_depth),
                s.size,
                &opts,
            );
            let m = growth_vector(&montana_fields(&s, v, psi, opts.max_depth), s.size, &opts);
            assert_eq!(t, m, "{shape:?} v={v}");
            assert_eq!(t, vec![2, 3, 5], "{shape:?} v={v}");
        }
    }
}

/// The latitudes in (−π/2, π/2) where κ changes sign, to rounding.
fn inflections(s: &Surface) -> Vec<f64> {
    let n = 2000;
    let grid: Vec<f64> = (1..n)
        .map(|i| -FRAC_PI_2 + std::f64::consts::PI * i as f64 / n as f64)
        .collect();
    let kappa = |v: f64| s.meridian(v).kappa();
    grid.windows(2)
        .filter(|w| kappa(w[0]) * kappa(w[1]) < 0.0)
        .map(|w| {
            let (mut lo, mut hi) = (w[0], w[1]);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if kappa(mid) * kappa(lo) > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            if kappa(lo).abs() < kappa(hi).abs() {
                lo
            } else {
                hi
            }
        })
        .collect()
}

#[test]
fn an_inflection_of_a_non_convex_profile_drops_the_rank_at_gamma_1() {
    let shape = dented_profile();
    assert!(Surface::new(&shape).is_err(), "not plannable");
    let s = Surface::analysable(&shape).unwrap();
    let roots = inflections(&s);
    assert_eq!(roots.len(), 6, "{roots:?}");
    for v in roots {
        let a = analyse_at(&s, ChartPoint::new(0.2, v, 0.5), &options()).unwrap();
        assert_eq!(a.fields, Fields::Triangular);
        assert!(
            a.singular.curvature_zero && a.singular.kappa.abs() < 1e-12,
            "{a:?}"
        );
        assert!(a.singular.k_prime.abs() > 1e-3, "a simple inflection");
        assert_ne!(a.growth_vector, vec![2, 3, 5]);
        assert_eq!(a.growth_vector[1], 2, "[g1, g2] = k ∂ψ vanishes: {a:?}");
        // k′ ≠ 0: [g2, [g2, [g1, g2]]]-type brackets still reach 5.
        assert_eq!(a.growth_vector, vec![2, 2, 3, 5]);
        assert!(a.controllable);
        assert!(a.reason.as_deref().unwrap().contains("K is singular"));
        // With fewer levels it stops short, and says so.
        let shallow = LieOptions {
            max_depth: 2,
            ..options()
        };
        let a = analyse_at(&s, ChartPoint::new(0.2, v, 0.5), &shallow).unwrap();
        assert_eq!(a.growth_vector, vec![2, 2, 3]);
        assert!(!a.controllable && a.reason.unwrap().contains("span only 3"));
    }
    // In the dent (κ < 0) K is invertible: Montana's fields, [2, 3, 5].
    let a = analyse_at(&s, ChartPoint::new(0.2, 0.0, 0.5), &options()).unwrap();
    assert!(a.singular.kappa < 0.0);
    assert_eq!(
        (a.fields, a.growth_vector.as_slice()),
        (Fields::Montana, &[2, 3, 5][..])
    );
}

#[test]
fn a_non_convex_profile_rests_on_its_supporting_point() {
    let s = Surface::analysable(&dented_profile()).unwrap();
    let support = |v: f64, hor: f64, nz: f64| {
        let m = s.meridian(v);
        m.rho[0] * hor + m.h[0] * nz
    };
    for el in [-0.5f64, -0.1, 0.0, 0.05, 0.3, 0.9] {
        let n = Vector3::new(el.cos(), 0.0, el.sin());
        let q = UnitQuaternion::rotation_between(&n, &-Vector3::z()).unwrap();
        let v = contact_state(&s, &q).unwrap().v;
        let best = (0..=20000)
            .map(|i| -FRAC_PI_2 + std::f64::consts::PI * i as f64 / 20000.0)
            .map(|w| support(w, el.cos(), el.sin()))
            .fold(f64::MIN, f64::max);
        assert!(support(v, el.cos(), el.sin()) >= best - 1e-12, "el = {el}");
        assert!(s.meridian(v).kappa() > -1e-9, "a point of the convex hull");
    }
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let s = Surface::analysable(&sphere()).unwrap();
    let bad = |o: LieOptions| analyse_at(&s, ChartPoint::new(0.0, 0.3, 0.0), &o).unwrap_err();
    assert_eq!(
        bad(LieOptions {
            tolerance: f64::NAN,
            ..options()
        }),
        LieError::Tolerance
    );
    for d in [0, MAX_DEPTH + 1] {
        let e = bad(LieOptions {
            max_depth: d,
            ..options()
        });
        assert_eq!(e, LieError::Depth(d));
    }
    assert!(analyse_at(&s, ChartPoint::new(f64::NAN, 0.3, 0.0), &options()).is_err());
    let cyl = Surface::analysable(&Shape::Cylinder {
        radius: 1.0,
        height: 1.0,
    })
    .unwrap();
    assert!(matches!(
        analyse_at(&cyl, ChartPoint::new(0.0, 1.5, 0.0), &options()),
        Err(LieError::State("cylinder"))
    ));
    // A spheroid resting on its tip: a chart singularity, reported as such,
    // with the growth vector of the rolling beside the tip.
    let a = analyse(&prolate(), Some(&UnitQuaternion::identity()), &options()).unwrap();
    assert!(a.singular.pole && a.controllable, "{a:?}");
    assert_eq!(a.growth_vector, vec![2, 3, 5]);
    assert!(
        a.explanation.contains("not of the rolling"),
        "{}",
        a.explanation
    );
    let e = analyse(&Shape::Sphere { radius: -1.0 }, None, &options()).unwrap_err();
    assert!(matches!(e, LieError::Shape(_)), "{e}");
}

#[test]
fn analysis_serialises_to_json() {
    let json = |a: &Analysis| serde_json::to_value(a).unwrap();
    let a = json(&analyse(&prolate(), None, &options()).unwrap());
    for key in [
        "growth_vector",
        "controllable",
        "fields",
        "state",
        "singular",
        "explanation",
        "singular_values",
        "tolerance",
    ] {
        assert!(a.get(key).is_some(), "{key}: {a}");
    }
    assert!(a.get("reason").is_none(), "no reason when plain: {a}");
    assert_eq!(a["growth_vector"], serde_json::json!([2, 3, 5]));
    assert_eq!(a["singular"]["pole"], false);
    let c = json(
        &analyse(
            &Shape::Cylinder {
                radius: 1.0,
                height: 2.0,
            },
            None,
            &options(),
        )
        .unwrap(),
    );
    assert_eq!(c["controllable"], false);
    assert!(c["reason"].as_str().unwrap().contains("developable"));
}
