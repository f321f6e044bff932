//! Criterion benchmarks of the planner on the bench goal sets (the ball's
//! and the bodies' speed targets, README "Figures").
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

    /// Issue 4: non-round bodies on their seeded bench pairs (the mean over
    /// 200 pairs; `plateball bench --shape` reports the median).
    fn plan_bodies(c: &mut Criterion) {
        use plateball::{body_bench_pairs, Shape};
        for (name, shape) in [
            (
                "plan/prolate-spheroid",
                Shape::Spheroid {
                    equatorial: 1.0,
                    polar: 2.0,
                },
            ),
            (
                "plan/oblate-spheroid",
                Shape::Spheroid {
                    equatorial: 1.0,
                    polar: 0.5,
                },
            ),
            (
                "plan/egg",
                Shape::Egg {
                    equatorial: 1.0,
                    polar: 1.3,
                    taper: 0.2,
                },
            ),
        ] {
            let pairs = body_bench_pairs(200, 1, 1.0);
            let mut i = 0;
            c.bench_function(name, |b| {
                b.iter(|| {
                    let (start, goal) = pairs[i % pairs.len()];
                    i += 1;
                    black_box(plan(&PlanRequest::for_shape(start, goal, shape.clone())).is_ok())
                })
            });
        }
    }

    criterion_group!(benches, plan_bench_set, plan_bodies);
    pub fn run() {
        benches();
        Criterion::default().configure_from_args().final_summary();
    }
}

fn main() {
    #[cfg(not(target_arch = "wasm32"))]
    native::run();
}
