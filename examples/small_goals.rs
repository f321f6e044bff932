//! Prints path length against goal size for small goals (the bound the
//! README states: ≤ 8.9 ε^(1/3) radii).
// Reference values from the platform's own libm (std's f64 methods): a
// second implementation beside the library's pure-Rust one.
#![allow(clippy::disallowed_methods)]
use nalgebra::{UnitQuaternion, Vector2, Vector3};
use plateball::{plan, random_orientation, Configuration, PlanRequest};
fn main() {
    let mut worst = 0.0f64;
    for (k, eps) in [1e-2, 1e-3, 1e-4, 1e-6].into_iter().enumerate() {
        let mut ratios = vec![];
        for i in 0..40 {
            let f = |j: u64| ((i * 7 + j * 13 + k as u64 * 3) % 97) as f64 / 97.0;
            let kind = i % 4;
            let (pos, rot) = match kind {
                0 => (Vector2::zeros(), Vector3::z() * eps),
                1 => (
                    Vector2::new(eps * (f(1) - 0.5), eps * (f(2) - 0.5)).normalize() * eps,
                    Vector3::zeros(),
                ),
                2 => (
                    Vector2::zeros(),
                    Vector3::new(f(3) - 0.5, f(4) - 0.5, 0.0).normalize() * eps,
                ),
                _ => {
                    let q = random_orientation(f(5), f(6), f(7));
                    (
                        Vector2::new(f(8) - 0.5, f(9) - 0.5) * eps,
                        q.scaled_axis().normalize() * eps * f(10),
                    )
                }
            };
            let goal = Configuration {
                position: pos,
                orientation: UnitQuaternion::from_scaled_axis(rot),
            };
            let size = (pos.norm()).max(rot.norm());
            let p = plan(&PlanRequest::new(Configuration::identity(), goal, 1.0)).unwrap();
            let ratio = p.maneuver.path_length() / size.cbrt();
            ratios.push((ratio, kind, p.alternating_segments));
        }
        ratios.sort_by(|a, b| a.0.total_cmp(&b.0));
        worst = worst.max(ratios.last().unwrap().0);
        println!(
            "eps {eps:e}: median ratio {:.2}, max {:.2} (kind {}, n {})",
            ratios[20].0, ratios[39].0, ratios[39].1, ratios[39].2
        );
    }
    println!("worst {worst:.2}");
}
