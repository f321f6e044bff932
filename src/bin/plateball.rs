use plateball::*;
use std::time::Instant;
fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let goals = bench_goals(n, 1);
    let mut times = vec![]; let mut lens = vec![]; let mut fails = 0; let mut its = 0; let mut att = 0;
    let mut nseg = [0usize; 10]; let mut ntr = 0;
    for g in &goals {
        let req = PlanRequest::new(Configuration::identity(), *g, 1.0);
        let t = Instant::now();
        let p = plan(&req);
        times.push(t.elapsed().as_secs_f64() * 1e6);
        match p { Ok(p) => { lens.push(p.maneuver.path_length()); its += p.iterations; att += p.attempts; nseg[p.alternating_segments] += 1; if p.transfer { ntr += 1; } } Err(_) => fails += 1 }
    }
    let d: Vec<usize> = DBG.iter().map(|a| a.load(std::sync::atomic::Ordering::Relaxed)).collect();
    println!("5seg eq/ad/ax [fail,pole,ok]: {:?}\n7seg: {:?}", &d[0..9], &d[12..21]);
    times.sort_by(f64::total_cmp); lens.sort_by(f64::total_cmp);
    let q = |v: &Vec<f64>, f: f64| v[((v.len() as f64 - 1.0) * f) as usize];
    println!("n {n} fails {fails} med {:.1} p95 {:.1} p99 {:.1} max {:.1} | len med {:.2} p95 {:.2} max {:.2} | its/plan {:.1} att/plan {:.1} segs {:?} transfers {ntr}",
      q(&times,0.5), q(&times,0.95), q(&times,0.99), q(&times,1.0), q(&lens,0.5), q(&lens,0.95), q(&lens,1.0), its as f64 / n as f64, att as f64/n as f64, nseg);
}
