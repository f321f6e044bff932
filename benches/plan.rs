//! Criterion benchmarks of the planner on the bench goal set (issue 2 targets).

#[cfg(not(target_arch = "wasm32"))]
mod native {
    use criterion::{criterion_group, criterion_main, Criterion};
    use plateball::{bench_goals, plan, Configuration, PlanRequest};
    use std::hint::black_box;

    fn plan_bench_set(c: &mut Criterion) {
        let goals = bench_goals(200, 1);
        let mut i = 0;
        c.bench_function("plan/bench-set", |b| {
            b.iter(|| {
                let goal = goals[i % goals.len()];
                i += 1;
                black_box(plan(&PlanRequest::new(Configuration::identity(), goal, 1.0)).is_ok())
            })
        });
        let near = Configuration {
            position: nalgebra::Vector2::new(1e-3, 0.0),
            orientation: nalgebra::UnitQuaternion::from_scaled_axis(nalgebra::Vector3::z() * 1e-3),
        };
        c.bench_function("plan/near-identity", |b| {
            b.iter(|| {
                black_box(plan(&PlanRequest::new(Configuration::identity(), near, 1.0)).is_ok())
            })
        });
    }

    criterion_group!(benches, plan_bench_set);
    criterion_main!(benches);
}
#[cfg(not(target_arch = "wasm32"))]
fn main() {
    native::main();
}

// criterion does not build for wasm32; the bench is native only.
#[cfg(target_arch = "wasm32")]
fn main() {}
