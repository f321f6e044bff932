//! Exhaustion rate of the ball planner against the tolerance:
//! random start and goal orientations uniform on SO(3), positions uniform in
//! [-5, 5]² radii, for several radii.
//!
//! `cargo run --release --example tol_sweep -- [--n N] [--radii 1,1e-6,...] [--tolerances 1e-13,...] [--seed S] [--span 5]`
//! With `--shape JSON` it plans body pairs instead (tolerance in body sizes).
// Reference values from the platform's own libm (std's f64 methods): a
// second implementation beside the library's pure-Rust one.
#![allow(clippy::disallowed_methods)]
use nalgebra::Vector2;
use plateball::{plan, random_orientation, Configuration, PlanRequest, Shape};
use std::time::Instant;

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn list(s: &str) -> Vec<f64> {
    s.split(',').map(|x| x.parse().expect("number")).collect()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let n: usize = arg("--n").map_or(1000, |s| s.parse().unwrap());
    let seed: u64 = arg("--seed").map_or(1, |s| s.parse().unwrap());
    let span: f64 = arg("--span").map_or(5.0, |s| s.parse().unwrap());
    let radii = arg("--radii").map_or(vec![1.0, 1e-6, 1e6, 1e-12, 1e12], |s| list(&s));
    let tolerances =
        arg("--tolerances").map_or(vec![1e-13, 2e-13, 5e-13, 1e-12, 1e-11], |s| list(&s));
    let shape: Option<Shape> = arg("--shape").map(|s| s.parse().expect("shape"));
    let verbose = args.iter().any(|a| a == "--verbose");
    let radii = if shape.is_some() { vec![1.0] } else { radii };
    for &r in &radii {
        for &tol in &tolerances {
            let mut rng = Rng(seed);
            let (mut failed, mut other) = (0, 0);
            let mut times = vec![];
            let (mut worst_p, mut worst_r): (f64, f64) = (0.0, 0.0);
            for i in 0..n {
                let mut q = || random_orientation(rng.next(), rng.next(), rng.next());
                let (qs, qg) = (q(), q());
                let mut p = || Vector2::new(rng.next() * 2.0 - 1.0, rng.next() * 2.0 - 1.0) * span;
                let (ps, pg) = (p(), p());
                let unit = if shape.is_some() { 1.0 } else { r };
                let start = Configuration {
                    position: ps * unit,
                    orientation: qs,
                };
                let goal = Configuration {
                    position: pg * unit,
                    orientation: qg,
                };
                let mut req = match &shape {
                    Some(s) => PlanRequest::for_shape(start, goal, s.clone()),
                    None => PlanRequest::new(start, goal, r),
                };
                req.options.tolerance = tol;
                let t0 = Instant::now();
                let res = plan(&req);
                let us = t0.elapsed().as_secs_f64() * 1e6;
                times.push(us);
                if verbose && us > 10_000.0 {
                    println!(
                        "  slow #{i} ({us:.0} us, {}): {}",
                        if res.is_ok() { "ok" } else { "failed" },
                        serde_json::json!({
                        "radius": r, "tolerance": tol,
                        "start": {"position": [start.position.x, start.position.y], "orientation": start.orientation_array()},
                        "goal": {"position": [goal.position.x, goal.position.y], "orientation": goal.orientation_array()}})
                    );
                }
                match res {
                    Ok(p) => {
                        worst_p = worst_p.max(p.position_error);
                        worst_r = worst_r.max(p.rotation_error);
                    }
                    Err(plateball::PlanError::Exhausted { .. }) => {
                        failed += 1;
                        if verbose {
                            println!(
                                "  exhausted #{i}: {}",
                                serde_json::json!({
                                "radius": r, "tolerance": tol,
                                "start": {"position": [start.position.x, start.position.y], "orientation": start.orientation_array()},
                                "goal": {"position": [goal.position.x, goal.position.y], "orientation": goal.orientation_array()}})
                            );
                        }
                    }
                    Err(e) => {
                        other += 1;
                        if other <= 2 {
                            println!("  error: {e}");
                        }
                    }
                }
            }
            times.sort_by(f64::total_cmp);
            let pct = |p: f64| times[((times.len() - 1) as f64 * p) as usize];
            println!(
                "radius {r:e} tolerance {tol:e}: exhausted {failed}/{n} ({:.2}%), other errors {other}, median {:.0} us, p99 {:.0} us, max {:.0} us, worst accepted {worst_p:.1e}/{worst_r:.1e}",
                100.0 * failed as f64 / n as f64,
                pct(0.5),
                pct(0.99),
                pct(1.0)
            );
        }
    }
}
