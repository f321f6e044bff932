//! `plateball trajectory` and `plateball simulate`: executing plans, for a
//! controller (time-stamped samples) and on the disturbed plant (trials and
//! their summaries). Parsing, I/O and exit codes; the rest is the library's.

use super::{MAX_BENCH_GOALS, USAGE};
use plateball::{
    bench_goals, error_line, read_simulation, run_trials, trajectory_record, trial_error_line,
    ConfigDoc, Configuration, Json, Record, Records, SimRequestDoc, Summaries, TrajectoryOptions,
    TrialDoc, TRAJECTORY_CSV_HEADER,
};
use serde_json::json;
use std::io::{self, BufRead, BufReader, BufWriter, Read, Write};
use std::time::Instant;

/// Opens `path` (`-` or none: stdin) for reading.
fn input(path: Option<&str>) -> io::Result<Box<dyn Read>> {
    Ok(match path {
        Some(p) if p != "-" => Box::new(std::fs::File::open(p)?),
        _ => Box::new(io::stdin().lock()),
    })
}

/// Feeds `input` through [`Records`] to `take`, chunk by chunk.
fn each_record(input: impl Read, mut take: impl FnMut(Record)) -> io::Result<()> {
    let mut reader = BufReader::with_capacity(1 << 16, input);
    let mut records = Records::new();
    loop {
        let chunk = reader.fill_buf()?;
        if chunk.is_empty() {
            break;
        }
        let n = chunk.len();
        records.push(chunk, &mut take);
        reader.consume(n);
    }
    records.finish(&mut take);
    Ok(())
}

/// `trajectory`: each maneuver's samples as they are made (JSON Lines, or
/// CSV with one header); a bad maneuver gets an error line (on stderr with
/// `--csv`) and exit status 1.
pub(crate) fn cmd_trajectory(args: &[String]) -> io::Result<bool> {
    let mut options = TrajectoryOptions::default();
    let (mut csv, mut path) = (false, None);
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        if flag == "--csv" {
            csv = true;
            continue;
        }
        if !flag.starts_with("--") {
            path = Some(flag.clone());
            continue;
        }
        let value = it
            .next()
            .ok_or_else(|| io::Error::other(format!("{flag} needs a value")))?;
        let number: f64 = value
            .parse()
            .map_err(|_| io::Error::other(format!("{flag}: not a number: {value}")))?;
        match flag.as_str() {
            "--rate" => options.rate = number,
            "--speed" => options.speed = Some(number),
            "--acceleration" => options.acceleration = Some(number),
            _ => return Err(io::Error::other(format!("unknown option {flag}\n{USAGE}"))),
        }
    }
    let mut out = BufWriter::new(io::stdout().lock());
    let mut failed = io::Result::Ok(false);
    if csv {
        writeln!(out, "{TRAJECTORY_CSV_HEADER}")?;
    }
    let mut written = io::Result::Ok(());
    each_record(input(path.as_deref())?, |record| {
        let mut emit = |line: String| {
            if written.is_ok() {
                written = writeln!(out, "{line}");
            }
        };
        let answer = match record {
            Record::Text { line, text } => trajectory_record(text, line, &options, csv, &mut emit),
            Record::Error { line, error } => Err(error_line(&error.to_string(), line, Json::Null)),
        };
        if let Err(e) = answer {
            failed = Ok(true);
            if csv {
                eprintln!("{e}");
            } else {
                emit(e);
            }
        }
    })?;
    written?;
    out.flush()?;
    Ok(!failed?)
}

/// Trials run together (a batch is written before the next is read).
const SIMULATE_BATCH: usize = 256;

/// The requests of `simulate` waiting to run, and what has been written.
struct Simulation {
    threads: usize,
    pending: Vec<(usize, SimRequestDoc)>,
    trials: usize,
    summaries: Summaries,
    ok: bool,
}

impl Simulation {
    fn new(threads: usize) -> Self {
        Self {
            threads,
            pending: vec![],
            trials: 0,
            summaries: Summaries::new(),
            ok: true,
        }
    }

    fn take(&mut self, record: Record, out: &mut impl Write) -> io::Result<()> {
        match record {
            Record::Text { line, text } => match read_simulation(text, line) {
                Ok(doc) => {
                    self.trials += doc.simulation.trials as usize;
                    self.pending.push((line, doc));
                    if self.trials >= SIMULATE_BATCH {
                        self.run(out)?;
                    }
                    Ok(())
                }
                Err(e) => self.error(e, out),
            },
            Record::Error { line, error } => {
                self.error(error_line(&error.to_string(), line, Json::Null), out)
            }
        }
    }

    fn error(&mut self, line: String, out: &mut impl Write) -> io::Result<()> {
        self.run(out)?;
        self.ok = false;
        writeln!(out, "{line}")
    }

    /// Runs the pending trials on every thread, in slices of a batch, and
    /// writes their lines in input order.
    fn run(&mut self, out: &mut impl Write) -> io::Result<()> {
        let pending = std::mem::take(&mut self.pending);
        self.trials = 0;
        let jobs: Vec<(usize, u64)> = pending
            .iter()
            .enumerate()
            .flat_map(|(i, (_, doc))| (0..doc.simulation.trials).map(move |t| (i, t)))
            .collect();
        for slice in jobs.chunks(SIMULATE_BATCH) {
            let runs: Vec<_> = slice
                .iter()
                .map(|&(i, t)| (&pending[i].1.simulation, t))
                .collect();
            let results = run_trials(&runs, self.threads);
            for (&(i, t), result) in slice.iter().zip(results) {
                let (line, doc) = &pending[i];
                let id = doc.request.id.clone().unwrap_or(Json::Null);
                let label = doc.label();
                let text = match result {
                    Ok(trial) => {
                        self.summaries.add(&label, &trial);
                        let d = TrialDoc::new(&trial, &doc.simulation.controller, id);
                        serde_json::to_string(&d).map_err(io::Error::other)?
                    }
                    Err(e) => {
                        self.summaries.fail(&label);
                        self.ok = false;
                        trial_error_line(&e.to_string(), *line, id, t)
                    }
                };
                writeln!(out, "{text}")?;
            }
            out.flush()?;
        }
        Ok(())
    }

    fn finish(mut self, out: &mut impl Write) -> io::Result<(bool, Summaries)> {
        self.run(out)?;
        Ok((self.ok, self.summaries))
    }
}

/// The four configurations of `simulate --bench`.
const BENCH_CONFIGS: [&str; 4] = [
    "open-loop",
    "contact-tracking",
    "replan",
    "replan-no-camera",
];

/// The request lines of the benchmark experiment for `config`: the bench
/// goals from the identity, radius error 0.1, slip 0.02, spin 0.01,
/// contact noise 0.005 radii at 100 Hz and, but for `replan-no-camera`,
/// orientation noise 1° at 10 Hz; the controller at 100 Hz; seed = index.
fn bench_requests(n: usize, seed: u64, config: &str) -> Vec<String> {
    let kind = config.trim_end_matches("-no-camera");
    let camera = !config.ends_with("-no-camera");
    let start = ConfigDoc::from(&Configuration::identity());
    let mut disturbance = json!({"slip": 0.02, "spin": 0.01, "radius_error": 0.1,
                                 "contact_noise": 0.005, "contact_rate": 100});
    if camera {
        disturbance["orientation_noise"] = json!(1f64.to_radians());
        disturbance["orientation_rate"] = json!(10);
    }
    bench_goals(n, seed)
        .iter()
        .enumerate()
        .map(|(i, goal)| {
            json!({"id": i, "start": start, "goal": ConfigDoc::from(goal), "seed": i,
                   "disturbance": disturbance, "controller": {"kind": kind, "rate": 100}})
            .to_string()
        })
        .collect()
}

/// `simulate`: trials on every core (`--threads`), their lines in input
/// order, then a summary line per controller; `--bench` runs the benchmark
/// experiment and prints each configuration's summary with its wall time.
pub(crate) fn cmd_simulate(args: &[String]) -> io::Result<bool> {
    let mut threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let (mut bench, mut emit, mut path) = (false, false, None);
    let (mut n, mut seed, mut only) = (400usize, 1u64, None);
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        match flag.as_str() {
            "--bench" => bench = true,
            "--emit-requests" => emit = true,
            f if !f.starts_with("--") => path = Some(f.to_string()),
            _ => {
                let value = it
                    .next()
                    .ok_or_else(|| io::Error::other(format!("{flag} needs a value")))?;
                let bad = |_| io::Error::other(format!("{flag}: not a whole number: {value}"));
                match flag.as_str() {
                    "--threads" => threads = value.parse().map_err(bad)?,
                    "--n" => n = value.parse().map_err(bad)?,
                    "--seed" => seed = value.parse().map_err(bad)?,
                    "--only" if BENCH_CONFIGS.contains(&value.as_str()) => {
                        only = Some(value.clone())
                    }
                    "--only" => {
                        return Err(io::Error::other(format!(
                            "--only: must be one of {}, got {value}",
                            BENCH_CONFIGS.join(", ")
                        )))
                    }
                    _ => return Err(io::Error::other(format!("unknown option {flag}\n{USAGE}"))),
                }
            }
        }
    }
    if !(1..=MAX_BENCH_GOALS).contains(&n) {
        return Err(io::Error::other(format!(
            "--n: must be in [1, {MAX_BENCH_GOALS}], got {n}"
        )));
    }
    let mut out = BufWriter::new(io::stdout().lock());
    if !bench {
        let mut sim = Simulation::new(threads);
        let mut written = Ok(());
        each_record(input(path.as_deref())?, |record| {
            if written.is_ok() {
                written = sim.take(record, &mut out);
            }
        })?;
        written?;
        let (ok, summaries) = sim.finish(&mut out)?;
        for s in summaries.finish() {
            writeln!(
                out,
                "{}",
                serde_json::to_string(&s).map_err(io::Error::other)?
            )?;
        }
        out.flush()?;
        return Ok(ok);
    }
    let configs: Vec<&str> = match &only {
        Some(o) => vec![o.as_str()],
        None => BENCH_CONFIGS.to_vec(),
    };
    let mut all_ok = true;
    for config in configs {
        let lines = bench_requests(n, seed, config);
        if emit {
            for l in &lines {
                writeln!(out, "{l}")?;
            }
            continue;
        }
        let started = Instant::now();
        let mut sim = Simulation::new(threads);
        let mut sink = io::sink();
        for (i, l) in lines.iter().enumerate() {
            let record = Record::Text {
                line: i + 1,
                text: l,
            };
            sim.take(record, &mut sink)?;
        }
        let (ok, summaries) = sim.finish(&mut sink)?;
        all_ok &= ok;
        let seconds = started.elapsed().as_secs_f64();
        for s in summaries.finish() {
            let mut v = serde_json::to_value(&s).map_err(io::Error::other)?;
            v["bench"] = json!(config);
            v["seconds"] = json!(seconds);
            v["threads"] = json!(threads);
            v["seed"] = json!(seed);
            writeln!(out, "{v}")?;
        }
        out.flush()?;
    }
    out.flush()?;
    Ok(all_ok)
}
