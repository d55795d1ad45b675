//! `ffsim eval`: a JSON Lines batch interface to individual models, so that
//! anyone can cross-check them against their own tools.
//!
//! Each non-blank input line is one object with a `"model"` key and the
//! model's inputs (SI units, radians); the answer is one line with the
//! model's outputs, in input order. Keys the model does not read are echoed
//! back unchanged (tag lines with an `"id"`). A line that fails is answered
//! `{"error": "..."}` (plus the echoed keys) and the next line is still
//! answered. Blank lines are skipped. Models: [`models::MODELS`].
//!
//! Whatever the bytes, every line gets an answer and the stream goes on:
//!
//! - lines end with `\n` or `\r\n`, and a UTF-8 byte-order mark at the start
//!   of the stream is ignored;
//! - a line that is not valid UTF-8 is answered
//!   `{"error": "line N is not valid UTF-8 (…)"}` (N counts every line from 1,
//!   blank ones included);
//! - a line longer than [`MAX_LINE_BYTES`] is answered
//!   `{"error": "line N is longer than … bytes"}` and skipped, without being
//!   held in memory;
//! - a model whose result holds a NaN or an infinity answers
//!   `{"error": "model \"…\" produced a non-finite \"<key>\" (…)"}`, counted
//!   as failed (JSON cannot carry the number, and `null` would look like a
//!   success).
//!
//! Only an I/O error on the streams themselves ends the run early.

mod environment;
mod input;
pub mod models;
mod output;

use input::Input;
use serde_json::{Map, Value};
use std::io::{self, BufRead, Read, Write};

/// Answer one line. The flag is false when the answer is an error.
pub fn answer(line: &str) -> (Value, bool) {
    let object = match serde_json::from_str::<Value>(line) {
        Ok(Value::Object(map)) => map,
        Ok(other) => return (error_object(format!("expected a JSON object, got {other}"), Map::new()), false),
        Err(e) => return (error_object(format!("invalid JSON: {e}"), Map::new()), false),
    };
    let model_name = object.get("model").cloned();
    let input = Input::new(object);
    let result = match model_name {
        Some(Value::String(name)) => match models::find(&name) {
            Some(model) => model(&input),
            None => Err(format!(
                "unknown model \"{name}\"; expected one of {}",
                models::MODELS.iter().map(|(n, _)| format!("\"{n}\"")).collect::<Vec<_>>().join(", ")
            )),
        },
        Some(other) => Err(format!("\"model\": expected a string, got {other}")),
        None => Err("missing key \"model\"".to_string()),
    };
    match result {
        Ok(mut output) => {
            for (key, value) in input.unused() {
                output.entry(key).or_insert(value);
            }
            (Value::Object(output), true)
        }
        Err(message) => (error_object(message, input.unused()), false),
    }
}

fn error_object(message: String, echo: Map<String, Value>) -> Value {
    let mut map = echo;
    map.insert("error".into(), Value::String(message));
    Value::Object(map)
}

/// Lines answered and lines failed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct EvalReport {
    /// Non-blank lines answered.
    pub answered: usize,
    /// Of which failed.
    pub failed: usize,
}

/// Longest line answered, in bytes (without its line ending): 64 MiB, room
/// for a `care` problem of n ≈ 1000.
pub const MAX_LINE_BYTES: usize = 64 << 20;

/// Answer every line of `input` on `output`, flushing after each answer.
///
/// Lines are read as bytes, so a line that is not UTF-8 or is too long is
/// answered with an error like any other failure (see the [module
/// notes](self)); only an I/O error of `input` or `output` is returned.
pub fn run_stream(input: impl BufRead, output: impl Write) -> io::Result<EvalReport> {
    run_stream_with_limit(input, output, MAX_LINE_BYTES)
}

/// [`run_stream`] with lines of up to `max_line_bytes` (tests use a small one).
fn run_stream_with_limit(
    mut input: impl BufRead,
    mut output: impl Write,
    max_line_bytes: usize,
) -> io::Result<EvalReport> {
    let mut report = EvalReport::default();
    let mut buffer = Vec::new();
    let mut number = 0usize;
    loop {
        buffer.clear();
        let limit = max_line_bytes as u64 + 2; // the content, then "\r\n"
        if (&mut input).take(limit).read_until(b'\n', &mut buffer)? == 0 {
            return Ok(report);
        }
        number += 1;
        let complete = buffer.last() == Some(&b'\n');
        if complete {
            buffer.pop();
            if buffer.last() == Some(&b'\r') {
                buffer.pop();
            }
        }
        let (value, ok) = if buffer.len() > max_line_bytes {
            if !complete {
                input.skip_until(b'\n')?;
            }
            (error_object(format!("line {number} is longer than {max_line_bytes} bytes"), Map::new()), false)
        } else {
            let bytes = if number == 1 { buffer.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&buffer) } else { &buffer };
            match std::str::from_utf8(bytes) {
                Ok(line) if line.trim().is_empty() => continue,
                Ok(line) => answer(line),
                Err(e) => {
                    let message =
                        format!("line {number} is not valid UTF-8 (invalid byte at offset {})", e.valid_up_to());
                    (error_object(message, Map::new()), false)
                }
            }
        };
        report.answered += 1;
        report.failed += usize::from(!ok);
        writeln!(output, "{value}")?;
        output.flush()?;
    }
}

#[cfg(test)]
mod tests;
