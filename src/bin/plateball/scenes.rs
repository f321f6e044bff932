//! `plateball bench --scenes`: the seeded scene benchmark.

use super::percentile;
use plateball::{
    bench_body_scenes, bench_scenes, check_path, plan, planar_bound, random_orientation,
    scene_margin, shared_surface, ConfigDoc, Configuration, FreeSpace, Obstacle, PlanError,
    PlanRequest, RequestDoc, Scene, Shape, Stroke, Workspace, DEFAULT_TOLERANCE,
};
use serde_json::{json, Value};
use std::io::{self, BufWriter, Write};
use std::time::Instant;

/// `bench --scenes`: the seeded scene cases (`plateball::bench_scenes`);
/// a feasible case succeeds when its plan reaches the goal within 1e-9 and
/// its path keeps the scene (closed-form check, to rounding); an
/// infeasible one when it is refused with the expected reason (and
/// obstacle). Lengths are compared with the shortest planar path.
pub(crate) fn bench(n: usize, seed: u64, emit: bool, shape: Option<Shape>) -> io::Result<bool> {
    let cases = match &shape {
        None => bench_scenes(n, seed),
        Some(s) => bench_body_scenes(n, seed, s),
    };
    if cases.is_empty() {
        return Err(io::Error::other("--shape: no scene cases for this shape"));
    }
    // Lengths in the roller's unit: the ball's radius, the body's size.
    let unit = match &shape {
        None => 1.0,
        Some(s) => {
            shared_surface(s)
                .map_err(|e| io::Error::other(e.to_string()))?
                .size
        }
    };
    if emit {
        let mut out = BufWriter::new(io::stdout().lock());
        for c in &cases {
            let r = &c.request;
            let mut doc = serde_json::to_value(RequestDoc {
                start: ConfigDoc::from(&r.start),
                goal: ConfigDoc::from(&r.goal),
                radius: None,
                shape: r.shape.clone(),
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
                let r = unit;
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
        "shape": shape,
        "correction_by_width": if shape.is_none() { correction_by_width(seed)? } else { Value::Null },
        "failures": failures,
    });
    println!("{report}");
    Ok(solved == feasible && refused == infeasible)
}

/// Free widths (radii, for the centre) of the corridors in which the cost
/// of an orientation correction is measured.
const CORRECTION_WIDTHS: [f64; 8] = [4.0, 2.0, 1.0, 0.5, 0.2, 0.1, 0.05, 0.02];
/// Orientations corrected in each corridor.
const CORRECTION_GOALS: usize = 8;

/// How the cost of an orientation correction grows as the free width
/// shrinks: in a straight corridor 12 radii long (ball of radius 1,
/// default margin), goals in place at seeded orientations; per width the
/// median and largest path (radii), segment count and time.
fn correction_by_width(seed: u64) -> io::Result<Value> {
    let mut rows = vec![];
    let mut rng = plateball_rng(seed);
    let goals: Vec<_> = (0..CORRECTION_GOALS)
        .map(|_| random_orientation(rng(), rng(), rng()))
        .collect();
    for w in CORRECTION_WIDTHS {
        let y = w / 2.0 + 1.0;
        let rect = |y0: f64, y1: f64| Obstacle::Polygon {
            points: vec![[-6.5, y0], [6.5, y0], [6.5, y1], [-6.5, y1]],
        };
        let scene = Scene::new(
            Some(Workspace::Box {
                min: [-6.0, -y - 0.5],
                max: [6.0, y + 0.5],
            }),
            vec![rect(y, y + 1.0), rect(-y - 1.0, -y)],
            None,
        )
        .map_err(io::Error::other)?;
        let (mut lengths, mut segments, mut ms) = (vec![], vec![], vec![]);
        let mut failed = 0usize;
        for q in &goals {
            let start = Configuration::identity();
            let goal = Configuration {
                orientation: *q,
                ..start
            };
            let mut request = PlanRequest::new(start, goal, 1.0);
            request.scene = Some(scene.clone());
            let started = Instant::now();
            let result = plan(&request);
            ms.push(started.elapsed().as_secs_f64() * 1e3);
            match result {
                Ok(p) => {
                    lengths.push(p.maneuver.path_length());
                    segments.push(p.maneuver.segments.len() as f64);
                }
                Err(_) => failed += 1,
            }
        }
        for v in [&mut lengths, &mut segments, &mut ms] {
            v.sort_by(f64::total_cmp);
        }
        rows.push(json!({
            "free_width": w,
            "solved": lengths.len(),
            "failed": failed,
            "median_path_radii": percentile(&lengths, 0.5),
            "max_path_radii": percentile(&lengths, 1.0),
            "median_segments": percentile(&segments, 0.5),
            "median_ms": percentile(&ms, 0.5),
            "max_ms": percentile(&ms, 1.0),
        }));
    }
    Ok(Value::Array(rows))
}

/// A seeded stream of uniform numbers in [0, 1) (SplitMix64).
fn plateball_rng(seed: u64) -> impl FnMut() -> f64 {
    let mut x = seed ^ 0xC0_44EC_7104;
    move || {
        x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = x;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}
