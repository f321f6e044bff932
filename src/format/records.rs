//! A JSON Lines stream as records, and the one output line each record gets.
//!
//! [`Records`] splits bytes as they arrive: one record per non-blank line,
//! or, when the first non-blank line ends inside a JSON value, the whole
//! input as one pretty-printed document. A leading byte-order mark is
//! dropped; a line that is not UTF-8, or longer than
//! [`MAX_RECORD_BYTES`](super::MAX_RECORD_BYTES), is an error record and
//! its bytes are not kept, so memory is bounded by the longest accepted
//! record however long the input is. The CLI and the wasm batch API feed
//! it the same way, so both classify every line alike.

use super::json::Json;
use super::json::{self, MAX_RECORD_BYTES};
use super::maneuver::{ManeuverDoc, ManeuverInput};
use super::read::field_error;
use super::read::Object;
use super::request::{request_id, RequestDoc};
use super::scene::{limit_name, scene_of};
use super::FormatError;
use crate::check::check;
use crate::planner::{plan, scene_margin, PlanError, PlanRequest, Refusal};
use crate::scene::{check_path, FreeSpace, Stroke, CLEARANCE_TOLERANCE};
use serde::Serialize;

/// One record of the input, numbered by the line where it starts (from 1).
#[derive(Debug, Clone, PartialEq)]
pub enum Record<'a> {
    /// A record's text.
    Text {
        /// Line number.
        line: usize,
        /// The record.
        text: &'a str,
    },
    /// A record that cannot be read as text.
    Error {
        /// Line number.
        line: usize,
        /// Why.
        error: FormatError,
    },
}

#[derive(Debug, Clone, PartialEq)]
enum Mode {
    /// No non-blank line yet.
    Undecided,
    /// One record per line.
    Lines,
    /// One multi-line document, starting at `line`; `None` once it broke a limit.
    Document { line: usize, text: Option<Vec<u8>> },
}

/// Splits a byte stream into records as it arrives (see the module docs).
#[derive(Debug, Clone)]
pub struct Records {
    /// The unfinished last line.
    pending: Vec<u8>,
    /// Lines completed so far.
    lines: usize,
    /// The current line is longer than a record may be: its rest is dropped.
    overlong: bool,
    mode: Mode,
}

impl Default for Records {
    fn default() -> Self {
        Self::new()
    }
}

impl Records {
    /// An empty stream.
    pub fn new() -> Self {
        Self {
            pending: Vec::new(),
            lines: 0,
            overlong: false,
            mode: Mode::Undecided,
        }
    }

    /// Takes the next bytes; calls `out` for every record they complete.
    pub fn push(&mut self, mut chunk: &[u8], mut out: impl FnMut(Record)) {
        while let Some(at) = chunk.iter().position(|&b| b == b'\n') {
            let (head, rest) = (&chunk[..at], &chunk[at + 1..]);
            self.extend(head, &mut out);
            self.end_line(&mut out);
            chunk = rest;
        }
        self.extend(chunk, &mut out);
    }

    /// Ends the input: the last line without a newline, or the document.
    pub fn finish(&mut self, mut out: impl FnMut(Record)) {
        if !self.pending.is_empty() || self.overlong {
            self.end_line(&mut out);
        }
        if let Mode::Document { line, text } = std::mem::replace(&mut self.mode, Mode::Lines) {
            match text.as_deref().map(std::str::from_utf8) {
                Some(Ok(text)) => out(Record::Text { line, text }),
                Some(Err(e)) => out(Record::Error {
                    line,
                    error: not_utf8(e),
                }),
                None => out(Record::Error {
                    line,
                    error: json::too_long(),
                }),
            }
        }
    }

    /// Appends bytes of the current line, or drops them once it is too long.
    fn extend(&mut self, bytes: &[u8], out: &mut impl FnMut(Record)) {
        if self.overlong || bytes.is_empty() {
            return;
        }
        if self.pending.len() + bytes.len() > MAX_RECORD_BYTES {
            self.overlong = true;
            self.pending = Vec::new();
            let line = self.lines + 1;
            match &mut self.mode {
                // A document that grows too long is refused at its end.
                Mode::Document { text, .. } => *text = None,
                _ => out(Record::Error {
                    line,
                    error: json::too_long(),
                }),
            }
            return;
        }
        self.pending.extend_from_slice(bytes);
    }

    fn end_line(&mut self, out: &mut impl FnMut(Record)) {
        self.lines += 1;
        let line = self.lines;
        let mut bytes = std::mem::take(&mut self.pending);
        if line == 1 && bytes.starts_with(b"\xEF\xBB\xBF") {
            bytes.drain(..3);
        }
        if std::mem::take(&mut self.overlong) {
            return; // already reported
        }
        if let Mode::Document {
            text: Some(doc), ..
        } = &mut self.mode
        {
            if doc.len() + bytes.len() + 1 > MAX_RECORD_BYTES {
                self.mode = Mode::Document {
                    line: match self.mode {
                        Mode::Document { line, .. } => line,
                        _ => line,
                    },
                    text: None,
                };
            } else {
                doc.extend_from_slice(&bytes);
                doc.push(b'\n');
            }
            return;
        }
        if matches!(self.mode, Mode::Document { .. }) {
            return;
        }
        if bytes.iter().all(u8::is_ascii_whitespace) {
            return;
        }
        let text = match std::str::from_utf8(&bytes) {
            Ok(t) => t,
            Err(e) => {
                self.mode = Mode::Lines;
                return out(Record::Error {
                    line,
                    error: not_utf8(e),
                });
            }
        };
        if self.mode == Mode::Undecided {
            if json::is_incomplete(text) {
                let mut doc = bytes.clone();
                doc.push(b'\n');
                self.mode = Mode::Document {
                    line,
                    text: Some(doc),
                };
                return;
            }
            self.mode = Mode::Lines;
        }
        out(Record::Text { line, text });
    }
}

fn not_utf8(e: std::str::Utf8Error) -> FormatError {
    FormatError::Limit(format!(
        "record: not valid UTF-8 (at byte {})",
        e.valid_up_to()
    ))
}

/// An error line: `{"error","line","id"}`, in that order.
pub fn error_line(message: &str, line: usize, id: Json) -> String {
    refusal_line(message, line, id, None)
}

/// An error line with, for a request refused in its scene, the reason a
/// program reads: `{"error","line","id","reason","obstacle"}` (`reason`
/// and `obstacle` only when there is one).
pub fn refusal_line(
    message: &str,
    line: usize,
    id: Json,
    refusal: Option<(Refusal, Option<usize>)>,
) -> String {
    #[derive(Serialize)]
    struct ErrorLine<'a> {
        error: &'a str,
        line: usize,
        id: Json,
        #[serde(skip_serializing_if = "Option::is_none")]
        reason: Option<&'static str>,
        #[serde(skip_serializing_if = "Option::is_none")]
        obstacle: Option<usize>,
    }
    serde_json::to_string(&ErrorLine {
        error: message,
        line,
        id,
        reason: refusal.map(|r| r.0.name()),
        obstacle: refusal.and_then(|r| r.1),
    })
    .unwrap_or_else(|_| format!("{{\"error\":\"unprintable error\",\"line\":{line},\"id\":null}}"))
}

/// The refusal a plan error carries, if it is one.
pub fn refusal_of(e: &PlanError) -> Option<(Refusal, Option<usize>)> {
    match e {
        PlanError::Refused {
            reason, obstacle, ..
        } => Some((*reason, *obstacle)),
        _ => None,
    }
}

/// The output line of one plan request: the maneuver, or an error line
/// naming what is wrong (with the request's `id` where it has a valid one).
/// `clock` reads microseconds, for the maneuver's `solve_time_us`. Returns
/// whether it planned.
pub fn plan_record(text: &str, line: usize, clock: &dyn Fn() -> f64) -> (String, bool) {
    let tree = match json::parse(text) {
        Ok(t) => t,
        Err(e) => return (error_line(&e.to_string(), line, Json::Null), false),
    };
    let answer = RequestDoc::from_tree(&tree)
        .and_then(|doc| Ok((doc.to_request()?, doc)))
        .map_err(|e| (e.to_string(), None))
        .and_then(|(request, doc)| {
            let started = clock();
            let p = plan(&request).map_err(|e| (e.to_string(), refusal_of(&e)))?;
            let mut m = ManeuverDoc::of_request(&p, &request, doc.id);
            m.solve_time_us = Some(clock() - started);
            serde_json::to_string(&m).map_err(|e| (e.to_string(), None))
        });
    match answer {
        Ok(out) => (out, true),
        Err((message, refusal)) => (
            refusal_line(&message, line, request_id(&tree), refusal),
            false,
        ),
    }
}

/// The output line of one maneuver to check:
/// `{"id","position_error","rotation_error"}` from the independent
/// integration ([`crate::check()`]), or an error line; a maneuver with a
/// scene adds `clearance` (radii: the least over its path of the distance
/// to an obstacle less the margin, or to the workspace boundary from
/// inside, in closed form) and `limit` (what it comes from). Returns
/// whether the maneuver reached its goal within the check's tolerance and
/// kept its scene to [`CLEARANCE_TOLERANCE`].
pub fn check_record(text: &str, line: usize) -> (String, bool) {
    #[derive(Serialize)]
    struct CheckLine {
        id: Json,
        position_error: f64,
        rotation_error: f64,
        #[serde(skip_serializing_if = "Option::is_none")]
        clearance: Option<f64>,
        #[serde(skip_serializing_if = "Option::is_none")]
        limit: Option<String>,
    }
    let tree = match json::parse(text) {
        Ok(t) => t,
        Err(e) => return (error_line(&e.to_string(), line, Json::Null), false),
    };
    let id = request_id(&tree);
    let answer = (|| {
        if let Some(upstream) = tree.get("error") {
            let message = serde_json::to_string(upstream).unwrap_or_default();
            return Err(field_error(
                "error",
                format!("the input line is an error line: {message}"),
            ));
        }
        let doc = ManeuverInput::from_tree(&tree)?;
        let maneuver = doc.to_maneuver()?;
        let goal = doc
            .goal
            .ok_or_else(|| field_error("goal", "missing; check needs the maneuver's goal"))?
            .to_configuration("goal")?;
        let report = check(&maneuver, &goal);
        let scene = match scene_of(&Object::of(&tree, "")?)? {
            Some(scene) => {
                let mut request = PlanRequest::new(maneuver.start, goal, doc.radius);
                request.shape = doc.shape.clone();
                request.scene = Some(scene.clone());
                let margin = scene_margin(&request)
                    .map_err(|e| field_error("shape", e.to_string()))?
                    .unwrap_or(doc.radius);
                let strokes: Vec<Stroke> = maneuver
                    .segments
                    .iter()
                    .map(|s| Stroke {
                        velocity: s.velocity,
                        turn_rate: s.turn_rate,
                        duration: s.duration,
                    })
                    .collect();
                let free = FreeSpace::new(&scene, margin);
                Some(check_path(&free, maneuver.start.position, &strokes))
            }
            None => None,
        };
        Ok((report, scene, maneuver.roller.unit()))
    })();
    match answer {
        Ok((report, scene, unit)) => {
            let clearance = scene.map(|c| c.clearance / unit).filter(|c| c.is_finite());
            let out = CheckLine {
                id: id.clone(),
                position_error: report.position_error,
                rotation_error: report.rotation_error,
                clearance,
                limit: scene.and_then(|c| limit_name(c.limit)),
            };
            let kept = clearance.is_none_or(|c| c >= -CLEARANCE_TOLERANCE);
            match serde_json::to_string(&out) {
                Ok(text) => (text, report.passed() && kept),
                Err(e) => (error_line(&e.to_string(), line, id), false),
            }
        }
        Err(e) => (error_line(&e.to_string(), line, id), false),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn split(input: &[u8], chunk: usize) -> Vec<String> {
        let mut r = Records::new();
        let mut out = vec![];
        let mut take = |rec: Record| {
            out.push(match rec {
                Record::Text { line, text } => format!("{line}:{text}"),
                Record::Error { line, error } => format!("{line}!{error}"),
            })
        };
        for c in input.chunks(chunk.max(1)) {
            r.push(c, &mut take);
        }
        r.finish(&mut take);
        out
    }

    #[test]
    fn lines_blank_lines_bom_and_chunking() {
        let input = b"\xEF\xBB\xBF{\"a\":1}\n\n  \n{\"b\":2}\r\n[3]";
        let want = vec!["1:{\"a\":1}", "4:{\"b\":2}\r", "5:[3]"];
        for chunk in [1, 2, 3, 7, 1000] {
            assert_eq!(split(input, chunk), want, "chunk {chunk}");
        }
    }

    #[test]
    fn a_first_line_that_ends_inside_a_value_starts_a_document() {
        let input = b"\n{\n  \"a\": [1,\n 2]\n}\n";
        assert_eq!(split(input, 3), vec!["2:{\n  \"a\": [1,\n 2]\n}\n"]);
    }

    #[test]
    fn bad_utf8_and_overlong_lines_are_error_records_and_the_rest_goes_on() {
        let mut input = b"{\"a\":1}\n\xff\xfe\n".to_vec();
        input.extend(std::iter::repeat_n(b'x', MAX_RECORD_BYTES + 10));
        input.extend(b"\n{\"b\":2}\n");
        let out = split(&input, 4096);
        assert_eq!(out.len(), 4, "{out:?}");
        assert_eq!(out[0], "1:{\"a\":1}");
        assert!(
            out[1].starts_with("2!record: not valid UTF-8"),
            "{}",
            out[1]
        );
        assert!(
            out[2].starts_with("3!record: longer than 1 MiB"),
            "{}",
            out[2]
        );
        assert_eq!(out[3], "4:{\"b\":2}");
    }

    #[test]
    fn error_lines_keep_a_valid_id_only() {
        let (line, ok) = plan_record(r#"{"start":1,"id":[1,{"k":"v"}]}"#, 7, &|| 0.0);
        assert!(!ok);
        assert_eq!(
            line,
            r#"{"error":"start: expected an object, got a number","line":7,"id":[1,{"k":"v"}]}"#
        );
        let deep = format!("{}1{}", "[".repeat(20), "]".repeat(20));
        let (line, _) = plan_record(&format!(r#"{{"start":1,"id":{deep}}}"#), 1, &|| 0.0);
        assert!(line.ends_with("\"id\":null}"), "{line}");
    }
}
