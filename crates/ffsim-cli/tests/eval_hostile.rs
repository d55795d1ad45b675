//! `ffsim eval` end to end on hostile input: every line is answered, in
//! order, and nothing panics, hangs or ends the stream early.
//!
//! Each case is a regression of the hostile-input review: a huge hyperbolic
//! mean anomaly (an `unreachable!` panic), a position or velocity whose square
//! overflows (an endless loop in `propagate`), a line that is not UTF-8 (the
//! end of the stream), a result with a NaN or an infinity (printed as `null`
//! and counted a success), and an indefinite Q with a stabilising solution
//! (CAREX 2.5, rejected).

use serde_json::Value;
use std::io::Write;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Generous: the whole stream takes milliseconds; only a hang gets near it.
const DEADLINE: Duration = Duration::from_secs(120);

/// Run `ffsim` with `stdin` (raw bytes), killing it if it outlives [`DEADLINE`].
fn ffsim(args: &[&str], stdin: &[u8]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ffsim"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the ffsim binary starts");
    let mut pipe = child.stdin.take().unwrap();
    let input = stdin.to_vec();
    // A writer thread, so that a child that stops reading cannot block us.
    let writer = std::thread::spawn(move || {
        let _ = pipe.write_all(&input);
    });
    let started = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed() > DEADLINE {
            child.kill().unwrap();
            panic!("ffsim {args:?} did not finish within {DEADLINE:?} (a hang)");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    writer.join().unwrap();
    child.wait_with_output().unwrap()
}

fn answers(output: &Output) -> Vec<Value> {
    String::from_utf8(output.stdout.clone())
        .expect("eval writes UTF-8")
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("not JSON: {l}: {e}")))
        .collect()
}

fn error(line: &Value) -> &str {
    line["error"].as_str().unwrap_or_else(|| panic!("expected an error line, got {line}"))
}

#[test]
fn every_hostile_line_is_answered_and_the_stream_goes_on() {
    let mut input = Vec::new();
    let mut line = |text: &[u8]| {
        input.extend_from_slice(text);
        input.push(b'\n');
    };
    // 1: e = 1.5, M = 1e308 overflowed the bracket asinh(M/(e − 1)): a panic.
    line(br#"{"model":"kepler","e":1.5,"M":1e308,"id":"hyperbola"}"#);
    line(br#"{"model":"kepler","e":3,"M":-1.7976931348623157e308,"id":"hyperbola-max"}"#);
    // 3, 4: |r0|², v0² overflow: `propagate` looped for ever.
    line(br#"{"model":"propagate","mu":3.986e14,"r":[1e200,0,0],"v":[0,7500,0],"dt":60,"id":"big-r"}"#);
    line(br#"{"model":"propagate","mu":3.986e14,"r":[7e6,0,0],"v":[1e160,0,0],"dt":60,"id":"big-v"}"#);
    // 5: not UTF-8 (a Latin-1 "é"): the stream ended here.
    line(b"{\"model\":\"kepler\",\"e\":0.1,\"M\":1,\"id\":\"caf\xE9\"}");
    // 6: a CRLF line ending.
    line(b"{\"model\":\"kepler\",\"e\":0.1,\"M\":1,\"id\":\"crlf\"}\r");
    // 7: v = √(μ/p) overflows: printed as [null, null, null] and counted a success.
    line(br#"{"model":"coe2rv","mu":1e300,"p":1e-300,"e":0.5,"i":0,"raan":0,"argp":0,"nu":0,"id":"inf-v"}"#);
    // 8: CAREX 2.5 at ε = 0.1 (Q indefinite): X = [[2, 1], [1, 1]]; was rejected.
    line(br#"{"model":"care","A":[[2.9,1],[4,1.9]],"B":[[1],[1]],"Q":[[-10.6,-4.8],[-4.8,-1.8]],"R":[[1]],"id":"carex-2.5"}"#);
    // 9: indefinite Q and no stabilising solution (X² + 1 = 0).
    line(br#"{"model":"care","A":[[0]],"B":[[1]],"Q":[[-1]],"R":[[1]],"id":"no-solution"}"#);
    // 10: blank (skipped), 11: still answered at the end.
    line(b"");
    line(br#"{"model":"kepler","e":0.5,"M":1.0,"id":"last"}"#);

    let output = ffsim(&["eval"], &input);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(output.status.code(), Some(1), "some lines failed: {stderr}");
    assert!(stderr.contains("ffsim eval: 5 of 10 lines failed"), "{stderr}");

    let lines = answers(&output);
    assert_eq!(lines.len(), 10, "one answer per non-blank line: {lines:?}");
    let f = lines[0]["F"].as_f64().unwrap();
    assert!((f - (1e308_f64.ln() - 0.75_f64.ln())).abs() < 1e-10, "{}", lines[0]);
    assert_eq!(lines[0]["id"], "hyperbola");
    assert!(lines[1]["F"].as_f64().unwrap() < -709.0, "{}", lines[1]);
    assert!(error(&lines[2]).contains("out of range") && lines[2]["id"] == "big-r", "{}", lines[2]);
    assert!(error(&lines[3]).contains("out of range") && lines[3]["id"] == "big-v", "{}", lines[3]);
    assert!(error(&lines[4]).starts_with("line 5 is not valid UTF-8"), "{}", lines[4]);
    assert_eq!(lines[5]["id"], "crlf", "{}", lines[5]);
    assert!(lines[5]["E"].is_f64());
    assert!(error(&lines[6]).contains("produced a non-finite \"v\""), "{}", lines[6]);
    assert_eq!(lines[6]["id"], "inf-v");
    let x = &lines[7]["X"];
    for (i, j, expected) in [(0, 0, 2.0), (0, 1, 1.0), (1, 0, 1.0), (1, 1, 1.0)] {
        let got = x[i][j].as_f64().unwrap_or_else(|| panic!("{}", lines[7]));
        assert!((got - expected).abs() <= 1e-10 * expected, "X[{i}][{j}] = {got}: {}", lines[7]);
    }
    assert!(error(&lines[8]).contains("no stabilising solution"), "{}", lines[8]);
    assert_eq!(lines[9]["id"], "last");
    assert!(lines[9]["E"].is_f64());
}

/// Output is never a `null` number: every answer is either all finite numbers
/// or an error, over a grid of extreme but finite inputs.
#[test]
fn extreme_inputs_give_numbers_or_errors_never_nulls() {
    let magnitudes = ["0", "5e-324", "1e-300", "1", "1e15", "1e154", "1e200", "1e308", "1.7976931348623157e308"];
    let mut input = String::new();
    for e in ["0", "0.5", "0.9999999999999999", "1", "1.0000000000000002", "3", "1e300"] {
        for m in magnitudes {
            input += &format!(
                "{{\"model\":\"kepler\",\"e\":{e},\"M\":{m}}}\n{{\"model\":\"kepler\",\"e\":{e},\"M\":-{m}}}\n"
            );
        }
    }
    for r in magnitudes {
        for v in magnitudes {
            for dt in ["1", "-1e10", "1e300"] {
                input += &format!(
                    "{{\"model\":\"propagate\",\"mu\":3.986e14,\"r\":[{r},1,0],\"v\":[0,{v},1],\"dt\":{dt}}}\n"
                );
            }
            input += &format!("{{\"model\":\"rv2coe\",\"mu\":3.986e14,\"r\":[{r},1,0],\"v\":[0,{v},1]}}\n");
        }
        input += &format!(
            "{{\"model\":\"coe2rv\",\"mu\":{r},\"p\":7e6,\"e\":0.5,\"i\":1,\"raan\":2,\"argp\":3,\"nu\":1}}\n"
        );
    }
    let count = input.lines().count();
    let output = ffsim(&["eval"], input.as_bytes());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    let lines = answers(&output);
    assert_eq!(lines.len(), count, "{stderr}");
    fn has_null(value: &Value) -> bool {
        match value {
            Value::Null => true,
            Value::Array(items) => items.iter().any(has_null),
            Value::Object(map) => map.iter().any(|(key, v)| key != "a" && has_null(v)),
            _ => false,
        }
    }
    for (k, line) in lines.iter().enumerate() {
        assert!(line.get("error").is_some() || !has_null(line), "line {}: {line}", k + 1);
    }
}

/// A hang found by fuzzing `care` (now fixed in riccati):
/// `riccati::balance::balanced` (called to diagnose the closed loop A − GX
/// when the plain QR iteration fails) never left its inner halving loop once a
/// row and column sum of A − GX were infinite (`∞ ≥ ∞·2`). Here the unstable
/// mode at 2 is controllable only through B = −1e-300 and the sign-function X
/// overflows: the answer is an error line, at once.
#[test]
fn care_with_an_overflowing_solution_is_an_error_line() {
    let line = br#"{"model":"care","A":[[0.5,4e14],[0,2]],"B":[[2],[-1e-300]],"Q":[[1e154,0],[0,0]],"R":[[1]]}"#;
    let output = ffsim(&["eval"], line);
    let lines = answers(&output);
    assert_eq!(lines.len(), 1);
    assert!(lines[0]["error"].is_string(), "{}", lines[0]);
}
