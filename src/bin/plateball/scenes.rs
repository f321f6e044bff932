//! `plateball bench --scenes`: the seeded scene benchmark.

use super::percentile;
use plateball::{
    bench_scenes, check_path, plan, planar_bound, scene_margin, ConfigDoc, FreeSpace, PlanError,
    RequestDoc, Stroke, DEFAULT_TOLERANCE,
};
use serde_json::{json, Value};
use std::io::{self, BufWriter, Write};
use std::time::Instant;

/// `bench --scenes`: the seeded scene cases (`plateball::bench_scenes`);
/// a feasible case succeeds when its plan reaches the goal within 1e-9 and
/// its path keeps the scene (closed-form check, to rounding); an
/// infeasible one when it is refused with the expected reason (and
/// obstacle). Lengths are compared with the shortest planar path.
pub(crate) fn bench(n: usize, seed: u64, emit: bool) -> io::Result<bool> {
    let cases = bench_scenes(n, seed);
    if emit {
        let mut out = BufWriter::new(io::stdout().lock());
        for c in &cases {
            let r = &c.request;
            let mut doc = serde_json::to_value(RequestDoc {
                start: ConfigDoc::from(&r.start),
                goal: ConfigDoc::from(&r.goal),
                radius: None,
                shape: None,
                segments: None,
                planner: None,
                seed: None,
                tolerance: None,
                max_iterations: None,
                timing: None,
                limits: None,
                scene: r.scene.clone(),
                id: None,
            })
            .map_err(io::Error::other)?;
            doc["id"] = json!(c.family.name());
            writeln!(out, "{doc}")?;
        }
        out.flush()?;
        return Ok(true);
    }
    // The first plan of a process reads the seed tables; untimed.
    drop(plan(&cases[0].request));
    let mut times = vec![];
    let mut refusal_times = vec![];
    let (mut feasible, mut solved, mut infeasible, mut refused) = (0usize, 0usize, 0usize, 0usize);
    let (mut lengths, mut ratios, mut compatible) = (vec![], vec![], vec![]);
    let (mut worst_error, mut least_clearance) = (0.0f64, f64::INFINITY);
    let mut failures = vec![];
    let mut families: std::collections::BTreeMap<&str, (usize, usize, Vec<f64>)> =
        Default::default();
    for (i, c) in cases.iter().enumerate() {
        let started = Instant::now();
        let result = plan(&c.request);
        let ms = started.elapsed().as_secs_f64() * 1e3;
        times.push(ms);
        let fam = families.entry(c.family.name()).or_default();
        fam.0 += 1;
        fam.2.push(ms);
        let ok = match (&c.expected, &result) {
            (None, Ok(p)) => {
                feasible += 1;
                let r = c.request.radius;
                let scene = c.request.scene.as_ref().expect("a scene case");
                let margin = scene_margin(&c.request).ok().flatten().unwrap_or(r);
                let strokes: Vec<Stroke> = p
                    .maneuver
                    .segments
                    .iter()
                    .map(|s| Stroke {
                        velocity: s.velocity,
                        turn_rate: s.turn_rate,
                        duration: s.duration,
                    })
                    .collect();
                let free = FreeSpace::new(scene, margin);
                let clearance =
                    check_path(&free, p.maneuver.start.position, &strokes).clearance / r;
                let end = p.maneuver.end();
                let error = (end.position_distance(&c.request.goal) / r)
                    .max(end.rotation_distance(&c.request.goal));
                worst_error = worst_error.max(error);
                least_clearance = least_clearance.min(clearance);
                let good = error <= DEFAULT_TOLERANCE && clearance >= -1e-12;
                if good {
                    solved += 1;
                    let length = p.maneuver.path_length() / r;
                    lengths.push(length);
                    if let Some(bound) = planar_bound(&c.request).filter(|b| *b > 1e-9 * r) {
                        ratios.push(length * r / bound);
                        if c.compatible {
                            compatible.push(length * r / bound);
                        }
                    }
                }
                good
            }
            (None, Err(_)) => {
                feasible += 1;
                false
            }
            (Some(want), result) => {
                infeasible += 1;
                refusal_times.push(ms);
                let good = matches!(result, Err(PlanError::Refused { reason, obstacle, .. })
                    if reason == want && (c.obstacle.is_none() || *obstacle == c.obstacle));
                refused += usize::from(good);
                good
            }
        };
        if ok {
            fam.1 += 1;
        } else if failures.len() < 20 {
            let what = match &result {
                Ok(p) => format!("planned ({} segments)", p.maneuver.segments.len()),
                Err(e) => e.to_string(),
            };
            failures.push(json!({"case": i, "family": c.family.name(), "result": what}));
        }
    }
    for v in [
        &mut times,
        &mut refusal_times,
        &mut lengths,
        &mut ratios,
        &mut compatible,
    ] {
        v.sort_by(f64::total_cmp);
    }
    let by_family: serde_json::Map<String, Value> = families
        .into_iter()
        .map(|(name, (count, good, mut ms))| {
            ms.sort_by(f64::total_cmp);
            (
                name.to_string(),
                json!({"n": count, "ok": good, "median_ms": percentile(&ms, 0.5),
                       "max_ms": percentile(&ms, 1.0)}),
            )
        })
        .collect();
    let rate = |a: usize, b: usize| if b == 0 { 1.0 } else { a as f64 / b as f64 };
    let report = json!({
        "n": n,
        "feasible": feasible,
        "success_rate": rate(solved, feasible),
        "infeasible": infeasible,
        "refused_correctly": rate(refused, infeasible),
        "median_ms": percentile(&times, 0.5),
        "p95_ms": percentile(&times, 0.95),
        "p99_ms": percentile(&times, 0.99),
        "max_ms": percentile(&times, 1.0),
        "max_refusal_ms": percentile(&refusal_times, 1.0),
        "median_path_radii": percentile(&lengths, 0.5),
        "median_ratio_to_planar": percentile(&ratios, 0.5),
        "p90_ratio_to_planar": percentile(&ratios, 0.9),
        "compatible": compatible.len(),
        "compatible_median_ratio": percentile(&compatible, 0.5),
        "compatible_max_ratio": percentile(&compatible, 1.0),
        "max_end_error": worst_error,
        "min_clearance_radii": least_clearance,
        "by_family": by_family,
        "failures": failures,
    });
    println!("{report}");
    Ok(solved == feasible && refused == infeasible)
}
