//! The `ffsim` binary end to end: good and malformed scenarios, `eval`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn ffsim(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ffsim"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the ffsim binary starts");
    let mut pipe = child.stdin.take().unwrap();
    pipe.write_all(stdin.unwrap_or("").as_bytes()).unwrap();
    drop(pipe);
    child.wait_with_output().unwrap()
}

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ffsim-cli-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const GOOD: &str = r#"
name = "cli-test"
epoch_utc = "2026-03-20T12:00:00"
duration_s = 600.0
output_interval_s = 60.0
[gravity]
model = "j2"
[integrator]
method = "rk4"
step_s = 1.0
[chief.orbit]
semi_major_axis_km = 7000.0
eccentricity = 0.001
inclination_deg = 51.6
[chief.spacecraft]
mass_kg = 100.0
inertia_kg_m2 = [[10.0, 0.0, 0.0], [0.0, 12.0, 0.0], [0.0, 0.0, 14.0]]
[[deputy]]
position_hill_m = [0.0, 100.0, 0.0]
velocity_hill_m_s = [0.0, 0.0, 0.0]
"#;

fn run_scenario(tag: &str, text: &str) -> (Output, PathBuf) {
    let dir = temp_dir(tag);
    let file = dir.join("scenario.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let output = ffsim(&["run", file.to_str().unwrap(), "--out", out.to_str().unwrap()], None);
    (output, out)
}

#[test]
fn run_writes_outputs() {
    let (output, out) = run_scenario("good", GOOD);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&output.stderr));
    assert!(stdout.contains("completed") && stdout.contains("deputy1: range"), "{stdout}");
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    assert_eq!(csv.lines().count(), 12, "header + 11 rows");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "completed");
    assert_eq!(summary["output_rows"], 11);
}

#[test]
fn malformed_scenarios_give_one_clear_message() {
    let cases = [
        (
            "unknown-key",
            GOOD.replace("mass_kg = 100.0", "mass_kg = 100.0\ncolour = 3"),
            "chief.spacecraft.colour",
            "unknown field",
        ),
        ("wrong-type", GOOD.replace("duration_s = 600.0", "duration_s = \"long\""), "duration_s", "invalid type"),
        (
            "negative-mass",
            GOOD.replace("mass_kg = 100.0", "mass_kg = -1.0"),
            "chief.spacecraft.mass_kg",
            "positive mass",
        ),
        (
            "inertia",
            GOOD.replace("[0.0, 12.0, 0.0]", "[0.0, -12.0, 0.0]"),
            "chief.spacecraft.inertia_kg_m2",
            "not positive definite",
        ),
        (
            "open-orbit",
            GOOD.replace("eccentricity = 0.001", "eccentricity = 1.5"),
            "chief.orbit.eccentricity",
            "closed",
        ),
    ];
    for (tag, text, key, needle) in cases {
        let (output, out) = run_scenario(tag, &text);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(1), "{tag}: {stderr}");
        assert!(stderr.starts_with("error: ") && stderr.contains("scenario.toml: "), "{tag}: {stderr}");
        assert!(stderr.contains(key) && stderr.contains(needle), "{tag}: {stderr}");
        assert!(!stderr.contains("panicked"), "{tag}: {stderr}");
        assert_eq!(stderr.matches("error:").count(), 1, "{tag}: one message: {stderr}");
        assert!(!out.exists(), "{tag}: no outputs for a rejected scenario");
    }
}

#[test]
fn missing_file_is_an_error() {
    let output = ffsim(&["run", "/nonexistent/x.toml"], None);
    assert_eq!(output.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&output.stderr).contains("/nonexistent/x.toml: cannot read the file"));
}

#[test]
fn eval_answers_every_line_and_reports_failure() {
    let input = "{\"model\":\"kepler\",\"e\":0.5,\"M\":1.0,\"id\":\"a\"}\nnot json\n{\"model\":\"kepler\",\"e\":3.0,\"M\":-50.0,\"id\":\"c\"}\n";
    let output = ffsim(&["eval"], Some(input));
    assert_eq!(output.status.code(), Some(1), "one line failed");
    let lines: Vec<serde_json::Value> =
        String::from_utf8_lossy(&output.stdout).lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 3);
    assert_eq!(lines[0]["id"], "a");
    assert!(lines[0]["E"].is_f64());
    assert!(lines[1]["error"].as_str().unwrap().contains("invalid JSON"));
    assert_eq!(lines[2]["id"], "c");
    assert!(lines[2]["F"].as_f64().unwrap() < 0.0);

    let good = ffsim(&["eval"], Some("{\"model\":\"kepler\",\"e\":0.0,\"M\":0.5}\n"));
    assert!(good.status.success());
}

/// `ffsim validate` says a good file is valid and refuses a bad one with the
/// key, without writing anything.
#[test]
fn validate_checks_without_running() {
    let dir = temp_dir("validate");
    let file = dir.join("scenario.toml");
    std::fs::write(&file, GOOD).unwrap();
    let output = ffsim(&["validate", file.to_str().unwrap()], None);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert!(String::from_utf8_lossy(&output.stdout).contains("valid"));
    std::fs::write(&file, GOOD.replace("duration_s = 600.0", "duration_s = -600.0")).unwrap();
    let output = ffsim(&["validate", file.to_str().unwrap()], None);
    assert_eq!(output.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&output.stderr).contains("scenario.toml: duration_s: got -600"));
    // A controlled deputy's initial loop, as the shipped sample mission has it.
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/leo-formation-keeping.toml");
    let output = ffsim(&["validate", shipped.to_str().unwrap()], None);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success() && stdout.contains("valid (1 deputies, 86400 s)"), "{stdout}");
    assert!(
        stdout.contains("deputy1: initial loop: fastest mode 0.707 rad/s (attitude 0.707, translation 0.083), 22.5% of the Nyquist rate"),
        "{stdout}"
    );
}

/// `ffsim run … | head`: the reader goes away, the run still ends cleanly
/// (no panic on the broken pipe) with its outputs written.
#[test]
fn a_closed_stdout_is_not_a_panic() {
    let dir = temp_dir("pipe");
    let file = dir.join("scenario.toml");
    std::fs::write(&file, GOOD).unwrap();
    let out = dir.join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_ffsim"))
        .args(["run", file.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(output.status.success(), "{stderr}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "completed");
}

/// Ctrl-C (SIGINT) ends a run cleanly: `trajectory.csv` holds whole rows up
/// to where it stopped and `summary.json` says `"interrupted"`; exit 130.
#[cfg(unix)]
#[test]
fn sigint_leaves_readable_outputs() {
    let dir = temp_dir("sigint");
    let file = dir.join("scenario.toml");
    // Long enough to be interrupted: a controlled day at 1 Hz with a row a second.
    let long =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/leo-formation-keeping.toml"))
            .unwrap()
            .replace("duration_s = 86400.0", "duration_s = 864000.0")
            .replace("output_interval_s = 60.0", "output_interval_s = 1.0");
    std::fs::write(&file, long + "\n[safety]\nmax_output_rows = 2000000\n").unwrap();
    let out = dir.join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_ffsim"))
        .args(["run", file.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until rows are being written, then interrupt.
    let csv = out.join("trajectory.csv");
    let started = std::time::Instant::now();
    while std::fs::read_to_string(&csv).map_or(0, |t| t.lines().count()) < 100 {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
            panic!("the run ended before it could be interrupted: {status}: {err}");
        }
        assert!(started.elapsed().as_secs() < 120, "the run never started writing");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let status = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(status.success());
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("interrupted"), "{stderr}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let width = lines[0].split(',').count();
    assert!(lines.len() > 100);
    for line in &lines[1..] {
        assert_eq!(line.split(',').count(), width, "a whole row: {line}");
        assert!(line.split(',').all(|v| v.parse::<f64>().is_ok()));
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "interrupted");
    assert_eq!(summary["output_rows"].as_u64().unwrap() as usize, lines.len() - 1);
    assert_eq!(summary["stop"]["kind"], "interrupted");
}

/// A loop too fast for its tick is refused by `ffsim run` before anything is
/// written, with the key and the way out.
#[test]
fn a_fast_loop_is_refused_before_any_output() {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/leo-formation-keeping.toml"))
            .unwrap()
            .replace("torque_n_m = 1e-3", "torque_n_m = 4e-3");
    let (output, out) = run_scenario("fast", &text);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("deputy[0].control.weights") && stderr.contains("allow_fast_loop = true"), "{stderr}");
    assert!(!out.exists(), "no outputs for a refused scenario");
}
