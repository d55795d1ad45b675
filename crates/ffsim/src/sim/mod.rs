//! Running a scenario (DESIGN §2): set-up, the checks before the run, the
//! loop truth → sensors → flight software → actuators → truth over one
//! ordered queue of integration boundaries, the safety limits, the truth's
//! metrics, and what is written.
//!
//! - [`setup`]: the truth model and its initial state;
//! - [`preflight`]: the bandwidth of each loop and the keep-out of the
//!   target paths, before the run;
//! - [`timeline`]: the queue of boundaries (outputs, ticks, guidance events,
//!   actuator edges), streamed;
//! - [`runner`]: the loop;
//! - [`safety`]: divergence limits and keep-out during the run;
//! - [`metrics`]: control metrics from the truth;
//! - [`snapshot`], [`trajectory`], [`summary`], [`output`]: what is recorded
//!   and how it is written (the summary built by `report`).

mod closest;
mod disturbances;
pub mod metrics;
pub mod output;
pub mod preflight;
mod ranges;
mod report;
mod run;
mod runner;
pub mod safety;
pub mod setup;
pub mod snapshot;
pub mod summary;
pub mod timeline;
pub mod trajectory;

pub use output::run_to_directory;
pub use preflight::{preflight, preflight_with, Preflight};
pub use run::{run, run_with};
pub use runner::{Progress, RunOptions, Simulation};
pub use summary::{RunStatus, RunSummary};
pub use timeline::output_times;

use crate::dynamics::integrator::{DerivativeError, IntegrationError};
use crate::gnc::control::GainFailure;
use crate::gnc::{FswError, FswSetupError};
use crate::scenario::ScenarioError;
use metrics::MetricsError;
use safety::{BelowSurface, Divergence, SafetyStop};
use std::path::{Path, PathBuf};

/// Why a run could not start or could not write its outputs. (What ends a
/// run that started is a [`StopReason`] in its summary, with everything
/// computed so far kept.)
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The scenario is refused by a check that needs its models (the
    /// bandwidth of a loop, the keep-out of a target path): file and key.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// An environment model cannot be built for this run (a scenario edited
    /// in code after validation: a date outside a data table).
    #[error("{source_name}: environment: {detail}")]
    Environment { source_name: String, detail: String },
    /// The chief's initial state cannot be formed.
    #[error("{source_name}: chief.orbit: {detail}")]
    ChiefOrbit { source_name: String, detail: String },
    /// A spacecraft's properties are unusable (a scenario edited in code
    /// after validation).
    #[error("{name}: {detail}")]
    Spacecraft { name: String, detail: String },
    /// A deputy's flight software commands another number of inputs than
    /// its actuators take (a scenario edited in code after validation).
    #[error("{deputy}: the flight software's actuation model has {flight_software} inputs, the actuators {hardware}")]
    InputWidth { deputy: String, flight_software: usize, hardware: usize },
    /// A deputy's thrusters cannot be flown (a scenario edited in code
    /// after validation).
    #[error("{deputy}: actuators: {source}")]
    Actuators {
        deputy: String,
        #[source]
        source: crate::actuators::thrusters::ThrusterSetupError,
    },
    /// The integrator cannot be built.
    #[error("integrator: {source}")]
    Integrator {
        #[source]
        source: IntegrationError,
    },
    /// A deputy's flight software cannot be built.
    #[error("{deputy}: flight software: {source}")]
    FlightSoftwareSetup {
        deputy: String,
        #[source]
        source: FswSetupError,
    },
    /// A deputy's flight software failed before the run (the checks).
    #[error("{deputy}: flight software at the initial state: {source}")]
    FlightSoftware {
        deputy: String,
        #[source]
        source: FswError,
    },
    /// An output file could not be written.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// Interrupted before the run started (Ctrl-C during the checks).
    #[error("interrupted during the checks before the run")]
    Interrupted,
    /// The summary could not be serialised.
    #[error("summary.json: {0}")]
    Summary(#[source] serde_json::Error),
}

impl SimError {
    fn io(path: &Path, source: std::io::Error) -> Self {
        Self::Io { path: path.to_path_buf(), source }
    }
}

/// What ended a run before its end.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StopReason {
    /// The integration failed (a non-finite state, a model's failure, a
    /// step-size collapse, the step limit per output).
    #[error("integration stopped at t = {time_s:.6} s: {source}")]
    Integration {
        time_s: f64,
        #[source]
        source: IntegrationError,
    },
    /// More integrator steps between two outputs than
    /// `safety.max_steps_per_output`.
    #[error("integration stopped at t = {time_s:.6} s: {steps} steps since the last output, the limit safety.max_steps_per_output (the solution is diverging or stiff; raise the limit if it is neither)")]
    StepLimit { time_s: f64, steps: u64 },
    /// A spacecraft beyond a safety limit.
    #[error(transparent)]
    Divergence(Divergence),
    /// A spacecraft below the Earth's surface.
    #[error(transparent)]
    BelowSurface(BelowSurface),
    /// A deputy's flight software produced no command.
    #[error("{deputy}: {source}")]
    FlightSoftware {
        deputy: String,
        #[source]
        source: FswError,
    },
    /// A gain update failed and the scenario makes that a failure.
    #[error("{deputy}: gain update failed at t = {time_s:.3} s (fail_on_gain_failure = true): {source}")]
    GainFailure {
        deputy: String,
        time_s: f64,
        #[source]
        source: GainFailure,
    },
    /// The target could not be evaluated at the true chief.
    #[error("{deputy}: metrics: {source}")]
    Metrics {
        deputy: String,
        #[source]
        source: MetricsError,
    },
    /// An output row could not be formed.
    #[error("output at t = {time_s} s: {source}")]
    Output {
        time_s: f64,
        #[source]
        source: DerivativeError,
    },
    /// Interrupted (Ctrl-C).
    #[error("interrupted at t = {time_s:.3} s")]
    Interrupted { time_s: f64 },
    /// `safety.max_wall_s` reached.
    #[error("wall-clock limit safety.max_wall_s = {limit_s} s reached at t = {time_s:.3} s")]
    Timeout { time_s: f64, limit_s: f64 },
}

impl From<SafetyStop> for StopReason {
    fn from(stop: SafetyStop) -> Self {
        match stop {
            SafetyStop::Divergence(d) => Self::Divergence(d),
            SafetyStop::BelowSurface(b) => Self::BelowSurface(b),
        }
    }
}

impl StopReason {
    /// From an integration error at `time_s` (an interrupt or a deadline
    /// inside a step is that, not a failure).
    fn from_integration(source: IntegrationError, time_s: f64, wall_limit_s: Option<f64>) -> Self {
        match source {
            IntegrationError::Interrupted { .. } => Self::Interrupted { time_s },
            IntegrationError::Deadline { .. } => Self::Timeout { time_s, limit_s: wall_limit_s.unwrap_or(f64::NAN) },
            IntegrationError::StepLimit { steps, .. } => Self::StepLimit { time_s, steps },
            source => Self::Integration { time_s, source },
        }
    }

    /// Its kind, as in `summary.json`'s `stop.kind`.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Integration { .. } | Self::StepLimit { .. } => "integration",
            Self::Divergence(_) => "divergence",
            Self::BelowSurface(_) => "below_surface",
            Self::FlightSoftware { .. } => "flight_software",
            Self::GainFailure { .. } => "gain_failure",
            Self::Metrics { .. } => "metrics",
            Self::Output { .. } => "output",
            Self::Interrupted { .. } => "interrupted",
            Self::Timeout { .. } => "timeout",
        }
    }
}

#[cfg(test)]
mod tests;
