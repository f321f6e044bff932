//! Criterion benchmarks of the planner on the bench goal set (issue 2 targets).
//! Native only: criterion does not build for wasm32.

#[cfg(not(target_arch = "wasm32"))]
mod native {
    use criterion::{criterion_group, Criterion};
    use plateball::{bench_goals, plan, Configuration, PlanRequest};
    use std::hint::black_box;

    fn plan_bench_set(c: &mut Criterion) {
        let goals = bench_goals(200, 1);
        // Build the seed tables outside the measurement.
        let _ = plan(&PlanRequest::new(Configuration::identity(), goals[0], 1.0));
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
    pub fn run() {
        benches();
        Criterion::default().configure_from_args().final_summary();
    }
}

fn main() {
    #[cfg(not(target_arch = "wasm32"))]
    native::run();
}
