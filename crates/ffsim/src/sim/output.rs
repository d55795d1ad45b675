//! Writing a run into a folder: `trajectory.csv` row by row as the run goes,
//! and `summary.json` — first as `"status": "running"` (so a summary left
//! from an earlier run in the same folder can never be taken for this one's,
//! and an unwritable folder fails before the run, not after it), then
//! replaced at the end, also after a failure, a timeout or an interrupt.
//!
//! Both are written safely: the summary goes to a temporary file in the same
//! folder renamed over `summary.json` (atomic on POSIX: a reader sees the old
//! or the new one, never half); `trajectory.csv` is created afresh — an
//! existing file or symbolic link at that name is removed first, never
//! followed — with `create_new`, which refuses to open through a link
//! planted in between.

use super::run::run_with;
use super::runner::{Progress, RunOptions};
use super::summary::{Assumptions, IntegratorSummary, RunStatus, RunSummary};
use super::trajectory::TrajectoryWriter;
use super::SimError;
use crate::astro::time::format_utc;
use crate::scenario::Scenario;
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::Path;

/// Run `scenario` writing `trajectory.csv` and `summary.json` into
/// `directory` (module documentation).
pub fn run_to_directory(
    scenario: &Scenario,
    directory: &Path,
    options: &RunOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<RunSummary, SimError> {
    if directory.exists() && !directory.is_dir() {
        return Err(SimError::io(
            directory,
            std::io::Error::other("exists and is not a folder (the outputs go into a folder)"),
        ));
    }
    std::fs::create_dir_all(directory).map_err(|e| SimError::io(directory, e))?;
    let summary_path = directory.join("summary.json");
    write_summary(&summary_path, &running(scenario))?;
    let csv_path = directory.join("trajectory.csv");
    let file = create_fresh(&csv_path)?;
    let names: Vec<String> = scenario.deputies.iter().map(|d| d.name.clone()).collect();
    let mut writer = TrajectoryWriter::new(BufWriter::new(file), &names).map_err(|e| SimError::io(&csv_path, e))?;
    let summary = match run_with(scenario, options, progress, |snapshot| {
        writer.write(snapshot).map_err(|e| SimError::io(&csv_path, e))
    }) {
        Ok(summary) => summary,
        Err(e) => {
            // The run could not start or could not write a row: say so in
            // the summary too, rather than leave it "running".
            let mut failed = running(scenario);
            failed.status = RunStatus::Failed;
            failed.error = Some(e.to_string());
            let _ = write_summary(&summary_path, &failed);
            return Err(e);
        }
    };
    write_summary(&summary_path, &summary)?;
    Ok(summary)
}

/// The summary of a run about to start.
fn running(scenario: &Scenario) -> RunSummary {
    RunSummary {
        scenario: scenario.name.clone(),
        source: scenario.source.clone(),
        status: RunStatus::Running,
        error: None,
        stop: None,
        assumptions: Assumptions {
            knowledge: String::new(),
            actuation: String::new(),
            truth_forces: Vec::new(),
            truth_torques: Vec::new(),
        },
        warnings: Vec::new(),
        epoch_utc: format_utc(&scenario.epoch),
        duration_s: scenario.duration_s,
        simulated_s: 0.0,
        output_rows: 0,
        spacecraft: scenario.deputies.len() + 1,
        integrator: IntegratorSummary { method: String::new(), accepted_steps: 0, rejected_steps: 0, evaluations: 0 },
        wall_time_s: 0.0,
        wall_time_truth_s: 0.0,
        min_separation_m: f64::NAN,
        events: Vec::new(),
        event_counts: BTreeMap::new(),
        events_total: 0,
        chief_final_position_eci_m: [f64::NAN; 3],
        chief_final_velocity_eci_m_s: [f64::NAN; 3],
        deputies: Vec::new(),
    }
}

/// `path` replaced atomically by the JSON of `summary`.
fn write_summary(path: &Path, summary: &RunSummary) -> Result<(), SimError> {
    let json = serde_json::to_string_pretty(summary).map_err(SimError::Summary)?;
    let temporary = path.with_extension("json.partial");
    let mut file = create_fresh(&temporary)?;
    let written = writeln!(file, "{json}")
        .and_then(|_| file.sync_all())
        .map_err(|e| SimError::io(&temporary, e))
        .and_then(|_| std::fs::rename(&temporary, path).map_err(|e| SimError::io(path, e)));
    if written.is_err() {
        // Nothing half-written is left behind.
        let _ = std::fs::remove_file(&temporary);
    }
    written
}

/// A new file at `path`: whatever is there (a file, a symbolic link) is
/// removed, not followed.
fn create_fresh(path: &Path) -> Result<File, SimError> {
    match std::fs::symlink_metadata(path) {
        Ok(meta) if meta.is_dir() => {
            return Err(SimError::io(path, std::io::Error::other("is a directory, expected a file")));
        }
        Ok(_) => std::fs::remove_file(path).map_err(|e| SimError::io(path, e))?,
        Err(_) => {}
    }
    OpenOptions::new().write(true).create_new(true).open(path).map_err(|e| SimError::io(path, e))
}
