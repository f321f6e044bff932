//! Criterion benchmarks of the controllability analysis (`plateball::analyse`):
//! target ≤ 1 ms per analysis in wasm, so ≤ 100 µs native.
//! Native only: criterion does not build for wasm32.

#[cfg(not(target_arch = "wasm32"))]
mod native {
    use criterion::{criterion_group, Criterion};
    use plateball::{analyse, analyse_at, generic_state, LieOptions, Shape, Surface};
    use std::hint::black_box;

    fn shapes() -> Vec<(&'static str, Shape)> {
        vec![
            ("sphere", Shape::Sphere { radius: 1.0 }),
            (
                "spheroid",
                Shape::Spheroid {
                    equatorial: 1.0,
                    polar: 2.0,
                },
            ),
            (
                "profile",
                Shape::Profile {
                    radii: vec![1.2, 1.1, 1.0, 0.95, 1.0, 1.1, 1.3],
                },
            ),
            (
                "cylinder",
                Shape::Cylinder {
                    radius: 1.0,
                    height: 2.0,
                },
            ),
        ]
    }

    fn lie_analyse(c: &mut Criterion) {
        let options = LieOptions::default();
        for (name, shape) in shapes() {
            // Repeated calls on one shape (the surface is cached).
            c.bench_function(&format!("lie/analyse/{name}"), |b| {
                b.iter(|| black_box(analyse(black_box(&shape), None, &options).is_ok()))
            });
            // The brackets alone, on a prebuilt surface.
            let surface = Surface::analysable(&shape).unwrap();
            let state = generic_state(&surface);
            c.bench_function(&format!("lie/analyse_at/{name}"), |b| {
                b.iter(|| black_box(analyse_at(&surface, black_box(state), &options).is_ok()))
            });
            // A new shape: building the surface (its arc-length table) too.
            c.bench_function(&format!("lie/cold/{name}"), |b| {
                b.iter(|| {
                    let s = Surface::analysable(black_box(&shape)).unwrap();
                    black_box(analyse_at(&s, generic_state(&s), &options).is_ok())
                })
            });
        }
    }

    criterion_group!(benches, lie_analyse);
    pub fn run() {
        benches();
        Criterion::default().configure_from_args().final_summary();
    }
}

fn main() {
    #[cfg(not(target_arch = "wasm32"))]
    native::run();
}
