//! `ffsim`: run formation-flying scenarios and evaluate individual models.

mod interrupt;
mod progress;

use clap::{Parser, Subcommand};
use ffsim::scenario::Scenario;
use ffsim::sim::{preflight, preflight_with, run_to_directory, RunOptions, RunStatus};
use std::io::{self, BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "ffsim", version, about = "Spacecraft formation-flying simulator")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Propagate a scenario; writes trajectory.csv and summary.json.
    Run {
        /// Scenario file (TOML). Without it, the embedded default scenario runs.
        scenario: Option<PathBuf>,
        /// Output directory (default: out/<scenario name>).
        #[arg(long, short)]
        out: Option<PathBuf>,
    },
    /// Check a scenario without running it: the file, then the checks that
    /// need its models (loop bandwidth, keep-out of the targets).
    Validate {
        /// Scenario file (TOML).
        scenario: PathBuf,
    },
    /// Answer JSON Lines model queries from standard input (see the user guide).
    Eval,
}

/// Exit status of a run stopped by `safety.max_wall_s`.
const EXIT_TIMEOUT: u8 = 3;
/// Exit status of a run stopped by Ctrl-C (128 + SIGINT).
const EXIT_INTERRUPTED: u8 = 130;

fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Run { scenario, out } => run(scenario, out),
        Command::Validate { scenario } => validate(scenario),
        Command::Eval => eval(),
    }
}

/// Write to standard output; a closed pipe (`ffsim run … | head`) is not an
/// error worth a panic: the rest is dropped.
fn say(text: &str) {
    let mut out = io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|_| out.flush());
}

fn load(path: Option<&PathBuf>) -> Result<Scenario, ExitCode> {
    let scenario = match path {
        Some(path) => Scenario::from_file(path),
        None => Ok(Scenario::default_scenario()),
    };
    scenario.map_err(|e| {
        eprintln!("error: {e}");
        ExitCode::FAILURE
    })
}

fn run(path: Option<PathBuf>, out: Option<PathBuf>) -> ExitCode {
    let scenario = match load(path.as_ref()) {
        Ok(s) => s,
        Err(code) => return code,
    };
    // The checks that need the models first: a refused scenario writes
    // nothing, and the warnings come before a long run, not after it.
    let interrupt = interrupt::install();
    let checks = match preflight_with(&scenario, Some(&interrupt)) {
        Ok(checks) => checks,
        Err(ffsim::sim::SimError::Interrupted) => {
            eprintln!("error: interrupted during the checks before the run (nothing written)");
            return ExitCode::from(EXIT_INTERRUPTED);
        }
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    for w in &checks.warnings {
        eprintln!("warning: {w}");
    }
    let directory = out.unwrap_or_else(|| PathBuf::from("out").join(&scenario.name));
    let options = RunOptions { interrupt: Some(interrupt), checks: Some(checks.clone()) };
    let mut display = progress::Display::new();
    let result = run_to_directory(&scenario, &directory, &options, &mut |p| display.update(p));
    display.finish();
    match result {
        Ok(summary) => {
            say(&summary.to_text());
            say(&format!("outputs: {}\n", directory.display()));
            for w in summary.warnings.iter().filter(|w| !checks.warnings.contains(w)) {
                eprintln!("warning: {w}");
            }
            match summary.status {
                RunStatus::Completed => ExitCode::SUCCESS,
                RunStatus::Interrupted => {
                    eprintln!("error: run interrupted: {}", summary.error.as_deref().unwrap_or("Ctrl-C"));
                    ExitCode::from(EXIT_INTERRUPTED)
                }
                RunStatus::Timeout => {
                    eprintln!("error: run timed out: {}", summary.error.as_deref().unwrap_or("max_wall_s"));
                    ExitCode::from(EXIT_TIMEOUT)
                }
                _ => {
                    eprintln!("error: run failed: {}", summary.error.as_deref().unwrap_or("unknown"));
                    ExitCode::FAILURE
                }
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn validate(path: PathBuf) -> ExitCode {
    let scenario = match load(Some(&path)) {
        Ok(s) => s,
        Err(code) => return code,
    };
    match preflight(&scenario) {
        Ok(checks) => {
            for w in &checks.warnings {
                eprintln!("warning: {w}");
            }
            say(&format!(
                "{}: valid ({} deputies, {} s)\n",
                path.display(),
                scenario.deputies.len(),
                scenario.duration_s
            ));
            for (deputy, check) in scenario.deputies.iter().zip(checks.loops.iter().skip(1)) {
                if let Some(check) = check {
                    say(&format!("  {}: {}\n", deputy.name, check.describe()));
                }
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn eval() -> ExitCode {
    let stdin = io::stdin().lock();
    let stdout = BufWriter::new(io::stdout().lock());
    match ffsim::eval::run_stream(stdin, stdout) {
        Ok(report) if report.failed == 0 => ExitCode::SUCCESS,
        Ok(report) => {
            eprintln!("ffsim eval: {} of {} lines failed", report.failed, report.answered);
            ExitCode::FAILURE
        }
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: ffsim eval: {e}");
            ExitCode::FAILURE
        }
    }
}
