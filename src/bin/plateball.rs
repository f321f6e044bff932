//! `plateball`: plan, check and benchmark rolling maneuvers from the command
//! line. Every output line is one JSON object. Thin: parsing, I/O, exit codes.

use plateball::{
    bench_goals, integrate_rk4, plan, Configuration, ManeuverDoc, PlanRequest, RequestDoc,
    DEFAULT_RK4_STEP, DEFAULT_TOLERANCE,
};
use serde_json::{json, Value};
use std::io::{self, BufWriter, Read, Write};
use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "usage:
  plateball plan                     plan requests (JSON Lines on stdin) -> maneuvers
  plateball check [FILE]             re-integrate maneuvers (RK4) and print end errors
  plateball bench [--n N] [--seed S] plan a seeded goal set and print timing figures";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("plan") => cmd_plan(),
        Some("check") => cmd_check(args.get(1).map(String::as_str)),
        Some("bench") => cmd_bench(&args[1..]),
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
/// pretty-printed object), else its non-blank lines, numbered from 1.
fn records(text: &str) -> Vec<(usize, &str)> {
    if text.trim().is_empty() {
        return vec![];
    }
    if serde_json::from_str::<Value>(text).is_ok() {
        return vec![(1, text)];
    }
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| (i + 1, l))
        .collect()
}

/// The `id` of a record, if it parses as a JSON object with one.
fn record_id(text: &str) -> Value {
    serde_json::from_str::<Value>(text)
        .ok()
        .and_then(|v| v.get("id").cloned())
        .unwrap_or(Value::Null)
}

fn read_stdin() -> io::Result<String> {
    let mut text = String::new();
    io::stdin().read_to_string(&mut text)?;
    Ok(text)
}

fn cmd_plan() -> io::Result<bool> {
    let text = read_stdin()?;
    let mut out = BufWriter::new(io::stdout().lock());
    let mut all_ok = true;
    for (line, record) in records(&text) {
        let planned = RequestDoc::from_json(record)
            .map_err(|e| e.to_string())
            .and_then(|doc| {
                let request = doc.to_request().map_err(|e| e.to_string())?;
                let started = Instant::now();
                let p = plan(&request).map_err(|e| e.to_string())?;
                let micros = started.elapsed().as_secs_f64() * 1e6;
                let mut m = ManeuverDoc::from_plan(&p, doc.id.clone());
                m.solve_time_us = Some(micros);
                Ok(m)
            });
        // Serialise the document itself so fields keep the format's order.
        let text = match planned {
            Ok(m) => serde_json::to_string(&m).map_err(io::Error::other)?,
            Err(error) => {
                all_ok = false;
                json!({"error": error, "line": line, "id": record_id(record)}).to_string()
            }
        };
        writeln!(out, "{text}")?;
    }
    out.flush()?;
    Ok(all_ok)
}

fn cmd_check(path: Option<&str>) -> io::Result<bool> {
    let text = match path {
        Some(p) if p != "-" => std::fs::read_to_string(p)?,
        _ => read_stdin()?,
    };
    let mut out = BufWriter::new(io::stdout().lock());
    let mut all_ok = true;
    for (line, record) in records(&text) {
        let id = record_id(record);
        let upstream_error = serde_json::from_str::<Value>(record)
            .ok()
            .and_then(|v| v.get("error").cloned());
        let checked = match upstream_error {
            Some(err) => Err(format!("input line is an error line: {err}")),
            None => ManeuverDoc::from_json(record).map_err(|e| e.to_string()),
        }
        .and_then(|doc| {
            let maneuver = doc.to_maneuver().map_err(|e| e.to_string())?;
            let goal: Configuration = doc
                .goal
                .ok_or("goal: missing; check needs the maneuver's goal")?
                .to_configuration("goal")
                .map_err(|e| e.to_string())?;
            let end = integrate_rk4(&maneuver, DEFAULT_RK4_STEP);
            Ok((
                end.position_distance(&goal) / maneuver.radius,
                end.rotation_distance(&goal),
            ))
        });
        let value = match checked {
            Ok((position_error, rotation_error)) => {
                if !(position_error <= DEFAULT_TOLERANCE && rotation_error <= DEFAULT_TOLERANCE) {
                    all_ok = false;
                }
                json!({"id": id, "position_error": position_error, "rotation_error": rotation_error})
            }
            Err(error) => {
                all_ok = false;
                json!({"id": id, "line": line, "error": error})
            }
        };
        writeln!(out, "{value}")?;
    }
    out.flush()?;
    Ok(all_ok)
}

fn cmd_bench(args: &[String]) -> io::Result<bool> {
    let mut n = 1000usize;
    let mut seed = 1u64;
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let value = it
            .next()
            .ok_or_else(|| io::Error::other(format!("{flag} needs a value")))?;
        let bad = |_| io::Error::other(format!("{flag}: not a whole number: {value}"));
        match flag.as_str() {
            "--n" => n = value.parse().map_err(bad)?,
            "--seed" => seed = value.parse().map_err(bad)?,
            _ => return Err(io::Error::other(format!("unknown option {flag}\n{USAGE}"))),
        }
    }
    if n == 0 {
        return Err(io::Error::other("--n must be at least 1"));
    }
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
    let pct = |v: &[f64], q: f64| {
        if v.is_empty() {
            f64::NAN
        } else {
            v[((v.len() - 1) as f64 * q).round() as usize]
        }
    };
    let report = json!({
        "n": n,
        "success_rate": successes as f64 / n as f64,
        "median_us": pct(&times, 0.5),
        "p95_us": pct(&times, 0.95),
        "p99_us": pct(&times, 0.99),
        "max_us": pct(&times, 1.0),
        "median_path_radii": pct(&lengths, 0.5),
    });
    println!("{report}");
    Ok(successes == n)
}
