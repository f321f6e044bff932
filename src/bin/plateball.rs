//! `plateball`: plan, check and benchmark rolling maneuvers from the command
//! line. Every output line is one JSON object. Thin: parsing, I/O, exit codes.

use plateball::{
    analyse, bench_goals, body_bench_pairs, check, plan, shared_surface, unit_quaternion,
    Configuration, LieOptions, ManeuverDoc, ManeuverInput, PlanRequest, RequestDoc, Shape,
    DEFAULT_TOLERANCE,
};
use serde::Serialize;
use serde_json::{json, Value};
use std::io::{self, BufWriter, Read, Write};
use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "usage:
  plateball plan                     plan requests (JSON Lines on stdin) -> maneuvers
  plateball check [FILE]             re-integrate maneuvers (RK4) and print end errors
  plateball bench [--n N] [--seed S] [--shape JSON]
                                     plan a seeded goal set and print timing figures
  plateball lie --shape JSON [--state JSON]... [--tolerance T] [--max-depth D]
                                     controllability (Lie bracket growth vector) of a body:
                                     one line per --state ([w,x,y,z] or {\"orientation\":[w,x,y,z]},
                                     body -> world), or for a generic state without one";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("plan") => cmd_plan(),
        Some("check") => cmd_check(args.get(1).map(String::as_str)),
        Some("bench") => cmd_bench(&args[1..]),
        Some("lie") => cmd_lie(&args[1..]),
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

/// The records of an input: the whole text if it is one JSON value (a
/// pretty-printed object), else its non-blank lines, numbered from 1. A line
/// that is not UTF-8 is an error record; a leading byte-order mark is dropped.
fn records(bytes: &[u8]) -> Vec<(usize, Result<&str, String>)> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    if let Ok(text) = std::str::from_utf8(bytes) {
        if text.trim().is_empty() {
            return vec![];
        }
        if serde_json::from_str::<Value>(text).is_ok() {
            return vec![(1, Ok(text))];
        }
    }
    bytes
        .split(|&b| b == b'\n')
        .enumerate()
        .filter(|(_, l)| !l.iter().all(u8::is_ascii_whitespace))
        .map(|(i, l)| {
            (
                i + 1,
                std::str::from_utf8(l).map_err(|_| "line is not valid UTF-8".to_string()),
            )
        })
        .collect()
}

/// The `id` of a record, if it parses as a JSON object with one.
fn record_id(text: &str) -> Value {
    serde_json::from_str::<Value>(text)
        .ok()
        .and_then(|v| v.get("id").cloned())
        .unwrap_or(Value::Null)
}

fn read_stdin() -> io::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    io::stdin().read_to_end(&mut bytes)?;
    Ok(bytes)
}

/// An error line: `{"error","line","id"}`, in that order.
#[derive(Serialize)]
struct ErrorLine<'a> {
    error: &'a str,
    line: usize,
    id: Value,
}

/// A line of `check`: `{"id","position_error","rotation_error"}`.
#[derive(Serialize)]
struct CheckLine {
    id: Value,
    position_error: f64,
    rotation_error: f64,
}

/// Handles every record of `input` and writes one line for each: the
/// handler's JSON and whether it passed, or an error line. Returns whether
/// every record passed.
fn each_record(
    input: &[u8],
    mut handle: impl FnMut(&str) -> Result<(String, bool), String>,
) -> io::Result<bool> {
    let mut out = BufWriter::new(io::stdout().lock());
    let mut all_ok = true;
    for (line, record) in records(input) {
        let text = match record.clone().and_then(&mut handle) {
            Ok((text, ok)) => {
                all_ok &= ok;
                text
            }
            Err(error) => {
                all_ok = false;
                let id = record.map(record_id).unwrap_or(Value::Null);
                serde_json::to_string(&ErrorLine {
                    error: &error,
                    line,
                    id,
                })
                .map_err(io::Error::other)?
            }
        };
        writeln!(out, "{text}")?;
    }
    out.flush()?;
    Ok(all_ok)
}

fn cmd_plan() -> io::Result<bool> {
    each_record(&read_stdin()?, |text| {
        let doc = RequestDoc::from_json(text).map_err(|e| e.to_string())?;
        let request = doc.to_request().map_err(|e| e.to_string())?;
        let started = Instant::now();
        let p = plan(&request).map_err(|e| e.to_string())?;
        let micros = started.elapsed().as_secs_f64() * 1e6;
        let mut m = ManeuverDoc::from_plan(&p, doc.id.clone());
        m.solve_time_us = Some(micros);
        // Serialise the document itself so fields keep the format's order.
        Ok((serde_json::to_string(&m).map_err(|e| e.to_string())?, true))
    })
}

fn cmd_check(path: Option<&str>) -> io::Result<bool> {
    let input = match path {
        Some(p) if p != "-" => std::fs::read(p)?,
        _ => read_stdin()?,
    };
    each_record(&input, |text| {
        let upstream = serde_json::from_str::<Value>(text)
            .ok()
            .and_then(|v| v.get("error").cloned());
        if let Some(err) = upstream {
            return Err(format!("input line is an error line: {err}"));
        }
        let doc = ManeuverInput::from_json(text).map_err(|e| e.to_string())?;
        let maneuver = doc.to_maneuver().map_err(|e| e.to_string())?;
        let goal: Configuration = doc
            .goal
            .ok_or("goal: missing; check needs the maneuver's goal")?
            .to_configuration("goal")
            .map_err(|e| e.to_string())?;
        let report = check(&maneuver, &goal);
        let line = CheckLine {
            id: record_id(text),
            position_error: report.position_error,
            rotation_error: report.rotation_error,
        };
        Ok((
            serde_json::to_string(&line).map_err(|e| e.to_string())?,
            report.passed(),
        ))
    })
}

fn cmd_bench(args: &[String]) -> io::Result<bool> {
    let mut n = 1000usize;
    let mut seed = 1u64;
    let mut shape = None;
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let value = it
            .next()
            .ok_or_else(|| io::Error::other(format!("{flag} needs a value")))?;
        let bad = |_| io::Error::other(format!("{flag}: not a whole number: {value}"));
        match flag.as_str() {
            "--n" => n = value.parse().map_err(bad)?,
            "--seed" => seed = value.parse().map_err(bad)?,
            "--shape" => {
                let s: Shape = serde_json::from_str(value)
                    .map_err(|e| io::Error::other(format!("--shape: {e}")))?;
                shape = Some(s);
            }
            _ => return Err(io::Error::other(format!("unknown option {flag}\n{USAGE}"))),
        }
    }
    if n == 0 {
        return Err(io::Error::other("--n must be at least 1"));
    }
    if let Some(shape) = shape {
        return bench_body(n, seed, shape);
    }
    // The seed tables are built once per process on the first plan; time
    // that apart, so that the per-plan figures are what a long-lived
    // process (a page, a server) sees.
    let started = Instant::now();
    let _ = plan(&PlanRequest::new(
        Configuration::identity(),
        Configuration::identity(),
        1.0,
    ));
    let warm = plan(&PlanRequest::new(
        Configuration::identity(),
        bench_goals(1, seed ^ 0x5EED)[0],
        1.0,
    ));
    let table_build_us = started.elapsed().as_secs_f64() * 1e6;
    drop(warm);
    let mut times = Vec::with_capacity(n);
    let mut lengths = Vec::with_capacity(n);
    let mut successes = 0usize;
    for goal in bench_goals(n, seed) {
        let request = PlanRequest::new(Configuration::identity(), goal, 1.0);
        let started = Instant::now();
        let result = plan(&request);
        times.push(started.elapsed().as_secs_f64() * 1e6);
        if let Ok(p) = result {
            successes += 1;
            lengths.push(p.maneuver.path_length());
        }
    }
    times.sort_by(f64::total_cmp);
    lengths.sort_by(f64::total_cmp);
    let mut report = timing_report(n, successes, &times);
    report["median_path_radii"] = json!(percentile(&lengths, 0.5));
    report["table_build_us"] = json!(table_build_us);
    println!("{report}");
    Ok(successes == n)
}

/// `bench --shape`: the seeded body pairs (both orientations uniform on
/// SO(3), goal contact uniform in [-5, 5]² body sizes), each plan checked by
/// world-frame execution; the surface (arc-length table) is built before
/// timing and reported apart.
fn bench_body(n: usize, seed: u64, shape: Shape) -> io::Result<bool> {
    let started = Instant::now();
    let surface = shared_surface(&shape).map_err(|e| io::Error::other(e.to_string()))?;
    let surface_build_us = started.elapsed().as_secs_f64() * 1e6;
    let size = surface.size;
    let mut times = Vec::with_capacity(n);
    let mut lengths = Vec::with_capacity(n);
    let mut successes = 0usize;
    for (start, goal) in body_bench_pairs(n, seed, size) {
        let request = PlanRequest::for_shape(start, goal, shape.clone());
        let started = Instant::now();
        let result = plan(&request);
        times.push(started.elapsed().as_secs_f64() * 1e6);
        if let Ok(p) = result {
            let end = p.maneuver.end();
            if end.position_distance(&goal) / size <= DEFAULT_TOLERANCE
                && end.rotation_distance(&goal) <= DEFAULT_TOLERANCE
            {
                successes += 1;
                lengths.push(p.maneuver.path_length() / size);
            }
        }
    }
    times.sort_by(f64::total_cmp);
    lengths.sort_by(f64::total_cmp);
    let mut report = timing_report(n, successes, &times);
    report["shape"] = json!(shape);
    report["median_path_sizes"] = json!(percentile(&lengths, 0.5));
    report["surface_build_us"] = json!(surface_build_us);
    println!("{report}");
    Ok(successes == n)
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
fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        f64::NAN
    } else {
        sorted[((sorted.len() - 1) as f64 * q).round() as usize]
    }
}

/// The orientation of a `lie --state`: `[w,x,y,z]` or `{"orientation":[w,x,y,z]}`.
fn lie_state(text: &str) -> Result<nalgebra::UnitQuaternion<f64>, String> {
    let value: Value = serde_json::from_str(text).map_err(|e| format!("--state: not JSON: {e}"))?;
    let quaternion = match &value {
        Value::Object(map) if map.len() == 1 && map.contains_key("orientation") => {
            &map["orientation"]
        }
        Value::Object(_) => {
            return Err("--state: an object must have exactly one field, \"orientation\"".into())
        }
        other => other,
    };
    let q: [f64; 4] = serde_json::from_value(quaternion.clone())
        .map_err(|_| "--state: orientation must be a quaternion [w, x, y, z] of numbers")?;
    unit_quaternion(q, "--state").map_err(|e| e.to_string())
}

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
            "--shape" => {
                let s: Shape = serde_json::from_str(value)
                    .map_err(|e| io::Error::other(format!("--shape: {e}")))?;
                shape = Some(s);
            }
            "--state" => states.push(Some(lie_state(value).map_err(io::Error::other)?)),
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
    // Analyse every state before printing, so that bad input prints nothing.
    let mut lines = Vec::with_capacity(states.len());
    for state in &states {
        let analysis = analyse(&shape, state.as_ref(), &options).map_err(io::Error::other)?;
        lines.push(serde_json::to_string(&analysis).map_err(io::Error::other)?);
    }
    let mut out = BufWriter::new(io::stdout().lock());
    for line in lines {
        writeln!(out, "{line}")?;
    }
    out.flush()?;
    Ok(true)
}
