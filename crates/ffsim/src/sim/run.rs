//! Running a scenario: set-up and checks ([`Simulation::new`]), the loop
//! (`super::runner`), then the summary (`super::report`).

use super::report::summarise;
use super::runner::{run_loop, Progress, RunOptions, Simulation};
use super::snapshot::Snapshot;
use super::summary::RunSummary;
use super::SimError;
use crate::scenario::Scenario;
use std::time::Instant;

/// Run a scenario, handing every output snapshot to `record` as it is made.
/// A numerical failure or a limit ends the run with its status and cause in
/// the summary; only a failure of set-up or of `record` itself is an `Err`.
pub fn run(scenario: &Scenario, record: impl FnMut(&Snapshot) -> Result<(), SimError>) -> Result<RunSummary, SimError> {
    run_with(scenario, &RunOptions::default(), &mut |_| {}, record)
}

/// [`run`] with an interrupt flag and a progress callback (called at every
/// output row).
pub fn run_with(
    scenario: &Scenario,
    options: &RunOptions,
    progress: &mut dyn FnMut(&Progress),
    record: impl FnMut(&Snapshot) -> Result<(), SimError>,
) -> Result<RunSummary, SimError> {
    let start = Instant::now();
    let sim = match &options.checks {
        Some(checks) => Simulation::with_checks(scenario, checks.clone())?,
        None => Simulation::new_with(scenario, options.interrupt.as_deref())?,
    };
    sim.run(scenario, options, progress, record, start)
}

impl Simulation {
    /// The loop from the start of `scenario` (this simulation was built from
    /// it, and possibly given more force models) to its end or its stop;
    /// `start` is when the run's wall clock started.
    pub fn run(
        mut self,
        scenario: &Scenario,
        options: &RunOptions,
        progress: &mut dyn FnMut(&Progress),
        mut record: impl FnMut(&Snapshot) -> Result<(), SimError>,
        start: Instant,
    ) -> Result<RunSummary, SimError> {
        let outcome = run_loop(&mut self, scenario, options, progress, &mut record, start)?;
        Ok(summarise(scenario, &self, &outcome, start.elapsed().as_secs_f64()))
    }
}
