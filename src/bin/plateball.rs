//! `plateball`: plan, check and benchmark rolling maneuvers from the command
//! line. Every output line is one JSON object. Thin: parsing, I/O, exit codes.

#[path = "plateball/scenes.rs"]
mod scenes;

// The executing subcommands, beside this file (not a binary of their own).
#[path = "plateball/execute.rs"]
mod execute;

use execute::{cmd_simulate, cmd_trajectory};
use plateball::{
    analyse, bench_goals, body_bench_pairs, check_record, error_line, execution_time, plan,
    plan_record, plan_shortest, plate_stops, shared_surface, straight_search, unit_quaternion,
    ConfigDoc, Configuration, Json, LieOptions, Limits, PlanRequest, PlannerKind, Record, Records,
    Shape, StudyDoc, StudyGrid, DEFAULT_TOLERANCE, SHORTEST_PIECES,
};
use serde_json::{json, Value};
use std::io::{self, BufRead, BufReader, BufWriter, Read, Write};
use std::process::ExitCode;
use std::time::Instant;

pub(crate) const USAGE: &str = "usage:
  plateball plan                     plan requests (JSON Lines on stdin) -> maneuvers
  plateball check [FILE]             re-integrate maneuvers (RK4) and print end errors
  plateball bench [--n N] [--seed S] [--shape JSON [--check] [--far]] [--planner NAME [--pieces P]] [--sweep-check]
                                     plan a seeded goal set and print timing figures
                                     (--pieces: the shortest planner's family of 8, 16, 32 or 64 arcs;
                                     --check: with --shape, the independent RK4 check of every plan;
                                     --far: with --shape, goals 20 to 60 body sizes away;
                                     --sweep-check: straight's three-roll sweep against one 16x finer)
  plateball bench --scenes [--n N] [--seed S] [--shape JSON] [--emit-requests]
                                     plan seeded scenes (workspaces, posts, corridors, pockets;
                                     feasible and not) and print success, refusals, timing, length
                                     (--shape: a body of size 1 in boxes, posts, corridors, an L-turn
                                     and the refusals, its circumradius the margin)
  plateball study segments [--threads T] [--out DIR]
                                     the segment-count study (N = 5, 6, 7, 9) on the full grid:
                                     DIR/segments.json and DIR/segments.svg (DIR: docs)
  plateball lie --shape JSON [--state JSON]... [--tolerance T] [--max-depth D]
                                     controllability (Lie bracket growth vector) of a body:
                                     one line per --state ([w,x,y,z] or {\"orientation\":[w,x,y,z]},
                                     body -> world), or for a generic state without one
  plateball trajectory [--rate HZ] [--csv] [--speed V] [--acceleration A] [FILE]
                                     time-stamped samples of maneuvers under the plate limits
                                     (upper plate position and velocity, pose, both contacts)
  plateball simulate [--threads T] [FILE]
                                     execute plans on the disturbed plant: one line per trial,
                                     then one summary line per controller
  plateball simulate --bench [--n N] [--seed S] [--only NAME] [--threads T] [--emit-requests]
                                     the benchmark experiment (radius error 0.1, slip 0.02,
                                     spin 0.01, sensor noise); NAME: open-loop, contact-tracking,
                                     replan, replan-no-camera";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("plan") => cmd_plan(),
        Some("check") => cmd_check(args.get(1).map(String::as_str)),
        Some("bench") => cmd_bench(&args[1..]),
        Some("lie") => cmd_lie(&args[1..]),
        Some("study") => cmd_study(&args[1..]),
        Some("trajectory") => cmd_trajectory(&args[1..]),
        Some("simulate") => cmd_simulate(&args[1..]),
        Some("-h" | "--help" | "help") => {
            println!("{USAGE}");
            Ok(true)
        }
        _ => {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("plateball: {e}");
            ExitCode::from(2)
        }
    }
}

/// Streams `input` through [`Records`], writing `answer(record)` for each:
/// memory stays bounded by the longest record, and the answers of
/// complete lines are flushed before the next read blocks, so `plan` can
/// serve an interactive pipe. Returns whether every record passed.
fn stream(
    input: impl Read,
    mut answer: impl FnMut(&str, usize) -> (String, bool),
) -> io::Result<bool> {
    let mut reader = BufReader::with_capacity(1 << 16, input);
    let mut out = BufWriter::new(io::stdout().lock());
    let mut records = Records::new();
    let mut all_ok = true;
    let mut lines: Vec<String> = Vec::new();
    let mut take = |record: Record, lines: &mut Vec<String>| {
        let (text, ok) = match record {
            Record::Text { line, text } => answer(text, line),
            Record::Error { line, error } => {
                (error_line(&error.to_string(), line, Json::Null), false)
            }
        };
        all_ok &= ok;
        lines.push(text);
    };
    loop {
        let chunk = reader.fill_buf()?;
        if chunk.is_empty() {
            break;
        }
        let n = chunk.len();
        records.push(chunk, |r| take(r, &mut lines));
        reader.consume(n);
        for line in lines.drain(..) {
            writeln!(out, "{line}")?;
        }
        out.flush()?;
    }
    records.finish(|r| take(r, &mut lines));
    for line in lines.drain(..) {
        writeln!(out, "{line}")?;
    }
    out.flush()?;
    Ok(all_ok)
}

fn micros() -> impl Fn() -> f64 {
    let origin = Instant::now();
    move || origin.elapsed().as_secs_f64() * 1e6
}

fn cmd_plan() -> io::Result<bool> {
    let clock = micros();
    stream(io::stdin().lock(), |text, line| {
        plan_record(text, line, &clock)
    })
}

fn cmd_check(path: Option<&str>) -> io::Result<bool> {
    match path {
        Some(p) if p != "-" => stream(std::fs::File::open(p)?, check_record),
        _ => stream(io::stdin().lock(), check_record),
    }
}

/// Most goals one `bench` plans.
pub(crate) const MAX_BENCH_GOALS: usize = 100_000_000;

fn cmd_bench(args: &[String]) -> io::Result<bool> {
    let mut n = 1000usize;
    let mut seed = 1u64;
    let mut shape = None;
    let mut emit = false;
    let mut planner = PlannerKind::Auto;
    let mut sweep_check = false;
    let mut rk4_check = false;
    let mut far = false;
    let mut pieces = None;
    let mut scenes = false;
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        if flag == "--scenes" {
            scenes = true;
            continue;
        }
        if flag == "--emit-requests" {
            emit = true;
            continue;
        }
        if flag == "--sweep-check" {
            sweep_check = true;
            continue;
        }
        if flag == "--check" {
            rk4_check = true;
            continue;
        }
        if flag == "--far" {
            far = true;
            continue;
        }
        let value = it
            .next()
            .ok_or_else(|| io::Error::other(format!("{flag} needs a value")))?;
        let bad = |_| io::Error::other(format!("{flag}: not a whole number: {value}"));
        match flag.as_str() {
            "--n" => n = value.parse().map_err(bad)?,
            "--seed" => seed = value.parse().map_err(bad)?,
            "--shape" => shape = Some(shape_arg(value)?),
            "--planner" => {
                planner = PlannerKind::ALL
                    .into_iter()
                    .find(|k| k.name() == value)
                    .ok_or_else(|| {
                        let names: Vec<&str> = PlannerKind::ALL.iter().map(|k| k.name()).collect();
                        io::Error::other(format!(
                            "--planner: must be one of {}, got {value}",
                            names.join(", ")
                        ))
                    })?
            }
            "--pieces" => pieces = Some(value.parse().map_err(bad)?),
            _ => return Err(io::Error::other(format!("unknown option {flag}\n{USAGE}"))),
        }
    }
    if pieces.is_some() && planner != PlannerKind::Shortest {
        return Err(io::Error::other("--pieces: only with --planner shortest"));
    }
    let run = |request: &PlanRequest| match pieces {
        Some(p) => plan_shortest(request, p),
        None => plan(request),
    };
    if !(1..=MAX_BENCH_GOALS).contains(&n) {
        return Err(io::Error::other(format!(
            "--n: must be in [1, {MAX_BENCH_GOALS}], got {n}"
        )));
    }
    if scenes {
        return scenes::bench(n, seed, emit, shape);
    }
    if emit {
        return emit_requests(n, seed, shape);
    }
    if let Some(shape) = shape {
        return bench_body(n, seed, shape, planner, pieces, rk4_check, far);
    }
    if rk4_check || far {
        return Err(io::Error::other("--check, --far: only with --shape"));
    }
    if sweep_check {
        return bench_sweep(n, seed);
    }
    let request_for = |goal| {
        let mut r = PlanRequest::new(Configuration::identity(), goal, 1.0);
        r.options.planner = planner;
        r
    };
    // The first plan of a process decodes the seed tables; it is timed
    // apart (`first_plan_us`), on a goal outside the set.
    let started = Instant::now();
    let first = run(&request_for(bench_goals(1, seed ^ 0x5EED)[0]));
    let first_plan_us = started.elapsed().as_secs_f64() * 1e6;
    drop(first);
    let limits = Limits::default();
    let mut times = Vec::with_capacity(n);
    let (mut lengths, mut stops, mut exec, mut counts) = (vec![], vec![], vec![], vec![]);
    let mut successes = 0usize;
    let mut worst_error = 0.0f64;
    // Against the alternating plan of the same goal (planned untimed; a
    // shortest plan carries its length): the ratio of lengths.
    let mut ratios = vec![];
    let mut longer = 0usize;
    let (mut worst_kkt, mut smallest_eigenvalue) = (0.0f64, f64::INFINITY);
    for goal in bench_goals(n, seed) {
        let request = request_for(goal);
        let started = Instant::now();
        let result = run(&request);
        times.push(started.elapsed().as_secs_f64() * 1e6);
        if let Ok(p) = result {
            successes += 1;
            worst_error = worst_error.max(p.position_error).max(p.rotation_error);
            let length = p.maneuver.path_length();
            lengths.push(length);
            stops.push(plate_stops(&p.maneuver) as f64);
            exec.push(execution_time(&p.maneuver, &limits));
            counts.push(p.maneuver.segments.len() as f64);
            if planner == PlannerKind::Auto {
                continue;
            }
            let reference = match &p.optimality {
                Some(o) => {
                    worst_kkt = worst_kkt.max(o.kkt_residual);
                    smallest_eigenvalue = smallest_eigenvalue.min(o.reduced_hessian_min_eigenvalue);
                    o.reference_length
                }
                None => {
                    let auto = PlanRequest::new(Configuration::identity(), goal, 1.0);
                    plan(&auto).map_or(f64::NAN, |a| a.maneuver.path_length())
                }
            };
            longer += usize::from(length > reference);
            ratios.push(length / reference);
        }
    }
    times.sort_by(f64::total_cmp);
    let mut report = timing_report(n, successes, &times);
    report["planner"] = json!(planner.name());
    report["max_end_error"] = json!(worst_error);
    for (name, values) in [
        ("path_radii", &mut lengths),
        ("plate_stops", &mut stops),
        ("execution_time_s", &mut exec),
        ("segments", &mut counts),
    ] {
        values.sort_by(f64::total_cmp);
        report[format!("median_{name}")] = json!(percentile(values, 0.5));
        report[format!("p95_{name}")] = json!(percentile(values, 0.95));
    }
    if planner != PlannerKind::Auto {
        ratios.sort_by(f64::total_cmp);
        report["median_ratio_to_alternating"] = json!(percentile(&ratios, 0.5));
        report["p90_ratio_to_alternating"] = json!(percentile(&ratios, 0.9));
        report["max_ratio_to_alternating"] = json!(percentile(&ratios, 1.0));
        report["longer_than_alternating"] = json!(longer);
    }
    if planner == PlannerKind::Shortest {
        report["pieces"] = json!(pieces.unwrap_or(SHORTEST_PIECES));
        report["worst_kkt_residual"] = json!(worst_kkt);
        report["smallest_reduced_hessian_eigenvalue"] = json!(smallest_eigenvalue);
    }
    if planner == PlannerKind::Straight {
        report["rolls"] = roll_counts(n, seed);
    }
    report["first_plan_us"] = json!(first_plan_us);
    println!("{report}");
    Ok(successes == n)
}

/// `bench --planner straight`: how many goals get three rolls and how many
/// four, and the three-roll alternative's length where four won.
fn roll_counts(n: usize, seed: u64) -> Value {
    let (mut three, mut four, mut none) = (0usize, 0usize, 0usize);
    let (mut ratios, mut threes, mut fours) = (vec![], vec![], vec![]);
    for goal in bench_goals(n, seed) {
        let s = straight_search(&PlanRequest::new(Configuration::identity(), goal, 1.0), 1);
        match (s.three, s.four) {
            (Some(t), Some(f)) if t <= f => three += 1,
            (Some(t), Some(f)) => {
                four += 1;
                ratios.push(t / f);
                threes.push(t);
                fours.push(f);
            }
            (Some(_), None) => three += 1,
            (None, _) => {
                four += 1;
                none += 1;
            }
        }
    }
    for v in [&mut ratios, &mut threes, &mut fours] {
        v.sort_by(f64::total_cmp);
    }
    // Where four rolls won: how much longer the three-roll plan would be.
    let won = if ratios.is_empty() {
        Value::Null
    } else {
        json!({"goals": ratios.len(),
               "median_ratio_three_to_four": percentile(&ratios, 0.5),
               "p95_ratio_three_to_four": percentile(&ratios, 0.95),
               "max_ratio_three_to_four": percentile(&ratios, 1.0),
               "median_three_radii": percentile(&threes, 0.5),
               "median_four_radii": percentile(&fours, 0.5)})
    };
    json!({"three": three, "four": four, "no_three_roll_found": none,
           "three_roll_alternative_where_four_won": won})
}

/// `bench --sweep-check`: the straight planner's three-roll sweep at its
/// resolution and 16× finer, on the bench goals; reports how often the
/// finer sweep finds a plan shorter by more than 1e-6 relative.
fn bench_sweep(n: usize, seed: u64) -> io::Result<bool> {
    let mut shorter = vec![];
    let mut found = (0usize, 0usize);
    for (i, goal) in bench_goals(n, seed).into_iter().enumerate() {
        let request = PlanRequest::new(Configuration::identity(), goal, 1.0);
        let coarse = straight_search(&request, 1).three;
        let fine = straight_search(&request, 16).three;
        found.0 += coarse.is_some() as usize;
        found.1 += fine.is_some() as usize;
        if let Some(f) = fine {
            if coarse.is_none_or(|c| f < c * (1.0 - 1e-6)) {
                shorter.push(json!({"goal": i, "sweep": coarse, "finer": f}));
            }
        }
    }
    let report = json!({
        "n": n,
        "three_roll_found": found.0,
        "three_roll_found_finer": found.1,
        "finer_is_shorter": shorter.len(),
        "finer_is_shorter_fraction": shorter.len() as f64 / n as f64,
        "cases": shorter,
    });
    println!("{report}");
    Ok(true)
}

/// `--shape JSON`, read by the request reader's rules.
fn shape_arg(text: &str) -> io::Result<Shape> {
    text.parse::<Shape>()
        .map_err(|e| io::Error::other(format!("--shape: {e}")))
}

/// `bench --emit-requests`: the bench's goals as plan requests, one per
/// line, so that `plateball plan` (or the wasm build) can replay them.
fn emit_requests(n: usize, seed: u64, shape: Option<Shape>) -> io::Result<bool> {
    let mut out = BufWriter::new(io::stdout().lock());
    let start = ConfigDoc::from(&Configuration::identity());
    match shape {
        None => {
            for goal in bench_goals(n, seed) {
                let r = json!({"start": start, "goal": ConfigDoc::from(&goal)});
                writeln!(out, "{r}")?;
            }
        }
        Some(shape) => {
            let size = shared_surface(&shape)
                .map_err(|e| io::Error::other(e.to_string()))?
                .size;
            for (s, g) in body_bench_pairs(n, seed, size) {
                let r = json!({"shape": shape, "start": ConfigDoc::from(&s), "goal": ConfigDoc::from(&g)});
                writeln!(out, "{r}")?;
            }
        }
    }
    out.flush()?;
    Ok(true)
}

/// `bench --shape`: the seeded body pairs (both orientations uniform on
/// SO(3), goal contact uniform in [-5, 5]² body sizes), each plan checked by
/// world-frame execution; the surface (arc-length table) is built before
/// timing and reported apart. With `--planner shortest` also the ratio of
/// lengths to the `auto` plan (a shortest plan carries it) and the range
/// of the optimality evidence; with `--check` the independent RK4 check of
/// every plan (untimed); with `--far` each goal contact moved along its
/// direction to 20 + 40·frac(0.618·i) body sizes from the start (the
/// orientations kept).
fn bench_body(
    n: usize,
    seed: u64,
    shape: Shape,
    planner: PlannerKind,
    pieces: Option<usize>,
    rk4_check: bool,
    far: bool,
) -> io::Result<bool> {
    let started = Instant::now();
    let surface = shared_surface(&shape).map_err(|e| io::Error::other(e.to_string()))?;
    let surface_build_us = started.elapsed().as_secs_f64() * 1e6;
    let size = surface.size;
    let mut times = Vec::with_capacity(n);
    let mut lengths = Vec::with_capacity(n);
    let mut ratios = vec![];
    let mut longer = 0usize;
    let mut stops = 0usize;
    let (mut kkt, mut eigen) = ((f64::INFINITY, 0.0f64), (f64::INFINITY, f64::NEG_INFINITY));
    let (mut worst_rk4, mut rk4_failed) = (0.0f64, 0usize);
    let (mut fallbacks, mut execute_us) = (0usize, vec![]);
    let mut successes = 0usize;
    for (i, (start, mut goal)) in body_bench_pairs(n, seed, size).into_iter().enumerate() {
        if far {
            let d = goal.position - start.position;
            let want = (20.0 + 40.0 * (0.618_033_988_749_895 * i as f64).fract()) * size;
            goal.position = start.position + d * (want / d.norm().max(1e-300));
        }
        let mut request = PlanRequest::for_shape(start, goal, shape.clone());
        request.options.planner = planner;
        let started = Instant::now();
        let result = match pieces {
            Some(p) => plan_shortest(&request, p),
            None => plan(&request),
        };
        times.push(started.elapsed().as_secs_f64() * 1e6);
        let Ok(p) = result else { continue };
        let end = p.maneuver.end();
        if end.position_distance(&goal) / size > DEFAULT_TOLERANCE
            || end.rotation_distance(&goal) > DEFAULT_TOLERANCE
        {
            continue;
        }
        successes += 1;
        let length = p.maneuver.path_length();
        lengths.push(length / size);
        stops += plate_stops(&p.maneuver);
        if let Some(o) = &p.optimality {
            fallbacks += usize::from(o.family == "auto");
            // The integration a plan costs: executing it once more.
            let started = Instant::now();
            std::hint::black_box(p.maneuver.end());
            execute_us.push(started.elapsed().as_secs_f64() * 1e6);
            ratios.push(length / o.reference_length);
            longer += usize::from(length > o.reference_length);
            kkt = (kkt.0.min(o.kkt_residual), kkt.1.max(o.kkt_residual));
            let e = o.reduced_hessian_min_eigenvalue;
            eigen = (eigen.0.min(e), eigen.1.max(e));
        }
        if rk4_check {
            let report = plateball::check(&p.maneuver, &goal);
            worst_rk4 = worst_rk4
                .max(report.position_error)
                .max(report.rotation_error);
            rk4_failed += usize::from(!report.passed());
        }
    }
    times.sort_by(f64::total_cmp);
    lengths.sort_by(f64::total_cmp);
    let mut report = timing_report(n, successes, &times);
    report["shape"] = json!(shape);
    report["far"] = json!(far);
    report["planner"] = json!(planner.name());
    report["median_path_sizes"] = json!(percentile(&lengths, 0.5));
    report["plate_stops"] = json!(stops);
    report["surface_build_us"] = json!(surface_build_us);
    if planner == PlannerKind::Shortest {
        ratios.sort_by(f64::total_cmp);
        execute_us.sort_by(f64::total_cmp);
        report["auto_fallbacks"] = json!(fallbacks);
        report["median_execute_us"] = json!(percentile(&execute_us, 0.5));
        report["p95_execute_us"] = json!(percentile(&execute_us, 0.95));
        report["pieces"] = json!(pieces.unwrap_or(SHORTEST_PIECES));
        report["median_ratio_to_auto"] = json!(percentile(&ratios, 0.5));
        report["p90_ratio_to_auto"] = json!(percentile(&ratios, 0.9));
        report["max_ratio_to_auto"] = json!(percentile(&ratios, 1.0));
        report["longer_than_auto"] = json!(longer);
        report["kkt_residual_range"] = json!([kkt.0, kkt.1]);
        report["reduced_hessian_min_eigenvalue_range"] = json!([eigen.0, eigen.1]);
    }
    if rk4_check {
        report["max_rk4_error"] = json!(worst_rk4);
        report["rk4_failed"] = json!(rk4_failed);
    }
    println!("{report}");
    Ok(successes == n && rk4_failed == 0)
}

/// The figures both benches print: counts and the sorted times' percentiles.
fn timing_report(n: usize, successes: usize, times: &[f64]) -> Value {
    json!({
        "n": n,
        "success_rate": successes as f64 / n as f64,
        "median_us": percentile(times, 0.5),
        "p95_us": percentile(times, 0.95),
        "p99_us": percentile(times, 0.99),
        "max_us": percentile(times, 1.0),
    })
}

/// The sample at `round((len − 1)·q)` of a sorted list (NaN if empty).
pub(crate) fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        f64::NAN
    } else {
        sorted[((sorted.len() - 1) as f64 * q).round() as usize]
    }
}

/// `study segments`: runs the study on every core (or `--threads`),
/// writes the document and the plot, and prints a summary line.
fn cmd_study(args: &[String]) -> io::Result<bool> {
    if args.first().map(String::as_str) != Some("segments") {
        return Err(io::Error::other(format!(
            "study: expected `segments`\n{USAGE}"
        )));
    }
    let mut threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut out = std::path::PathBuf::from("docs");
    let mut it = args[1..].iter();
    while let Some(flag) = it.next() {
        let value = it
            .next()
            .ok_or_else(|| io::Error::other(format!("{flag} needs a value")))?;
        match flag.as_str() {
            "--threads" => {
                threads = value.parse().map_err(|_| {
                    io::Error::other(format!("--threads: not a whole number: {value}"))
                })?
            }
            "--out" => out = value.into(),
            _ => return Err(io::Error::other(format!("unknown option {flag}\n{USAGE}"))),
        }
    }
    let started = Instant::now();
    let study = plateball::study_segments(&StudyGrid::full(), threads);
    let doc = StudyDoc::from_study(&study);
    std::fs::create_dir_all(&out)?;
    let text = serde_json::to_string(&doc).map_err(io::Error::other)?;
    std::fs::write(out.join("segments.json"), text + "\n")?;
    std::fs::write(out.join("segments.svg"), doc.svg())?;
    let summary = json!({
        "seconds": started.elapsed().as_secs_f64(),
        "threads": threads,
        "goals": doc.goals.len(),
        "by_count": doc.by_count,
        "unsolved_at_5": doc.unsolved_at_5.len(),
        "continuations": doc.continuations.len(),
    });
    println!("{summary}");
    Ok(true)
}

/// The orientation of a `lie --state`: `[w,x,y,z]` or `{"orientation":[w,x,y,z]}`.
fn lie_state(text: &str) -> Result<nalgebra::UnitQuaternion<f64>, String> {
    let value: Value = serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
    let quaternion = match &value {
        Value::Object(map) if map.len() == 1 && map.contains_key("orientation") => {
            &map["orientation"]
        }
        Value::Object(_) => {
            return Err("an object must have exactly one field, \"orientation\"".into())
        }
        other => other,
    };
    let q: [f64; 4] = serde_json::from_value(quaternion.clone())
        .map_err(|_| "orientation must be a quaternion [w, x, y, z] of numbers")?;
    unit_quaternion(q, "orientation").map_err(|e| e.to_string())
}

/// `lie`: one line per `--state`, the analysis or an error line
/// (`{"error","line","id"}` with `line` the state's place among the
/// `--state` arguments, from 1); exit 1 if any state was bad.
fn cmd_lie(args: &[String]) -> io::Result<bool> {
    let mut shape = None;
    let mut states = Vec::new();
    let mut options = LieOptions::default();
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let value = it
            .next()
            .ok_or_else(|| io::Error::other(format!("{flag} needs a value")))?;
        match flag.as_str() {
            "--shape" => shape = Some(shape_arg(value)?),
            "--state" => states.push(Some(value.clone())),
            "--tolerance" => {
                options.tolerance = value
                    .parse()
                    .map_err(|_| io::Error::other(format!("--tolerance: not a number: {value}")))?
            }
            "--max-depth" => {
                options.max_depth = value.parse().map_err(|_| {
                    io::Error::other(format!("--max-depth: not a whole number: {value}"))
                })?
            }
            _ => return Err(io::Error::other(format!("unknown option {flag}\n{USAGE}"))),
        }
    }
    let shape = shape.ok_or_else(|| io::Error::other("lie: --shape is required"))?;
    if states.is_empty() {
        states.push(None);
    }
    let mut out = BufWriter::new(io::stdout().lock());
    let mut all_ok = true;
    for (i, state) in states.iter().enumerate() {
        let analysis = state
            .as_deref()
            .map(lie_state)
            .transpose()
            .map_err(|e| format!("--state: {e}"))
            .and_then(|q| analyse(&shape, q.as_ref(), &options).map_err(|e| e.to_string()));
        let line = match analysis {
            Ok(a) => serde_json::to_string(&a).map_err(io::Error::other)?,
            Err(message) => {
                all_ok = false;
                let id = state.clone().map_or(Json::Null, Json::String);
                error_line(&message, i + 1, id)
            }
        };
        writeln!(out, "{line}")?;
    }
    out.flush()?;
    Ok(all_ok)
}
