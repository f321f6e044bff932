//! Plans the seeded body benchmark set for a shape and reports success,
//! timing and path lengths: `cargo run --release --example body_goals -- '<shape JSON>' [n]`.
use plateball::{body_bench_pairs, integrate_body_rk4, plan, shared_surface, PlanRequest, Shape};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let shape: Shape = args
        .get(1)
        .map_or(
            r#"{"kind":"spheroid","equatorial":1,"polar":2}"#,
            String::as_str,
        )
        .parse()
        .expect("shape JSON");
    let n: usize = args.get(2).map_or(1000, |s| s.parse().expect("n"));
    let rk = args.iter().any(|a| a == "--rk4");
    let surface = shared_surface(&shape).expect("shape");
    let mut times = vec![];
    let mut lengths = vec![];
    let mut its: Vec<f64> = vec![];
    let mut failures = 0;
    let mut worst_rk: f64 = 0.0;
    let only: Option<usize> = std::env::var("PB_ONLY").ok().and_then(|s| s.parse().ok());
    for (i, (start, goal)) in body_bench_pairs(n, 1, surface.size).into_iter().enumerate() {
        if only.is_some_and(|o| o != i) {
            continue;
        }
        let mut req = PlanRequest::for_shape(start, goal, shape.clone());
        req.options.segments = std::env::var("PB_SEGS").ok().and_then(|s| s.parse().ok());
        let t0 = Instant::now();
        let result = plan(&req);
        let us = t0.elapsed().as_secs_f64() * 1e6;
        if us > 20_000.0 && i > 0 {
            eprintln!("slow goal {i}: {us:.0} us");
        }
        times.push(us);
        match result {
            Ok(p) => {
                lengths.push(p.maneuver.path_length() / surface.size);
                its.push(p.iterations as f64);
                if rk {
                    let step: f64 = std::env::var("PB_RK")
                        .ok()
                        .and_then(|s| s.parse().ok())
                        .unwrap_or(1e-3);
                    let end = integrate_body_rk4(&surface, &start, &p.maneuver.segments, step);
                    let e = (end.position_distance(&goal) / surface.size)
                        .max(end.rotation_distance(&goal));
                    worst_rk = worst_rk.max(e);
                }
            }
            Err(e) => {
                failures += 1;
                if failures <= 5 {
                    eprintln!("goal {i}: {e}");
                }
            }
        }
    }
    times.sort_by(f64::total_cmp);
    its.sort_by(f64::total_cmp);
    lengths.sort_by(f64::total_cmp);
    let q = |v: &[f64], f: f64| {
        v.get(((v.len() as f64 - 1.0) * f) as usize)
            .copied()
            .unwrap_or(f64::NAN)
    };
    println!(
        "n {n} success {:.4} median_us {:.1} p95_us {:.1} p99_us {:.1} max_us {:.1} median_path {:.2} p95_path {:.2} max_path {:.2} worst_rk4 {:.2e} iterations median {} p95 {}",
        1.0 - failures as f64 / n as f64,
        q(&times, 0.5), q(&times, 0.95), q(&times, 0.99), q(&times, 1.0),
        q(&lengths, 0.5), q(&lengths, 0.95), q(&lengths, 1.0), worst_rk, q(&its, 0.5), q(&its, 0.95)
    );
}
