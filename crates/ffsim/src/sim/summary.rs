//! `summary.json`: how the run went, what it assumed, and its key numbers.
//! Written as `"running"` before the run and replaced at the end (also when
//! it fails, times out or is interrupted: `super::output`).

use super::metrics::MetricsSummary;
use crate::actuators::usage::ThrusterUsage;
use serde::Serialize;
use std::collections::BTreeMap;

/// How the run ended (or that it has not yet).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum RunStatus {
    /// Still going (the summary written before the run).
    Running,
    /// Reached the end of the scenario.
    Completed,
    /// Stopped early by a numerical failure or a limit; `error` says why.
    Failed,
    /// Stopped by `safety.max_wall_s`.
    Timeout,
    /// Stopped by an interrupt (Ctrl-C).
    Interrupted,
}

impl RunStatus {
    /// As printed.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Running => "running",
            Self::Completed => "completed",
            Self::Failed => "FAILED",
            Self::Timeout => "TIMEOUT",
            Self::Interrupted => "INTERRUPTED",
        }
    }
}

/// Where and why a run stopped early.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StopSummary {
    /// `integration`, `divergence`, `flight_software`, `gain_failure`,
    /// `metrics`, `output`, `interrupted`, `timeout`.
    pub kind: &'static str,
    /// Simulation time reached, s.
    pub time_s: f64,
}

/// What the numbers of the run assume.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Assumptions {
    /// The flight software's knowledge of the state: `ideal` (the truth
    /// copied: perfect sensors, no filter).
    pub knowledge: String,
    /// The actuation: `ideal` (the commanded wrench applied exactly).
    pub actuation: String,
    /// The truth's force models.
    pub truth_forces: Vec<String>,
    /// The truth's environment torque models (empty: none).
    pub truth_torques: Vec<String>,
}

/// A run-level event.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EventSummary {
    pub time_s: f64,
    pub kind: &'static str,
    pub detail: String,
}

/// Range statistics of one deputy.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DeputySummary {
    /// Name.
    pub name: String,
    /// |ρ| at the start, m.
    pub initial_range_m: f64,
    /// |ρ| at the last row written, m.
    pub final_range_m: f64,
    /// Smallest |ρ| seen (at every integration boundary), m.
    pub min_range_m: f64,
    /// Largest |ρ| over the rows, m.
    pub max_range_m: f64,
    /// ρ at the last row, Hill frame, m.
    pub final_position_hill_m: [f64; 3],
    /// ρ̇ at the last row, Hill frame, m/s.
    pub final_velocity_hill_m_s: [f64; 3],
    /// Control performance, for a controlled deputy.
    pub control: Option<ControlSummary>,
    /// Each environment model's share of its relative acceleration and of
    /// its torque over the output rows.
    pub disturbances: DisturbanceSummary,
}

/// Each model's differential acceleration (deputy − chief) and torque on a
/// deputy, over the output rows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DisturbanceSummary {
    /// Rows sampled.
    pub samples: usize,
    /// Per force model: |a(deputy) − a(chief)|, m/s².
    pub accelerations_m_s2: Vec<ModelDisturbance>,
    /// Per torque model: |τ| on the deputy, N·m.
    pub torques_n_m: Vec<ModelDisturbance>,
}

/// RMS and maximum of one model's contribution.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelDisturbance {
    pub model: String,
    pub rms: f64,
    pub max: f64,
}

/// The fastest closed-loop modes at the initial state, against the tick:
/// the initial gain on the truth's plant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LoopSummary {
    pub fastest_rad_s: f64,
    pub attitude_rad_s: f64,
    pub translation_rad_s: f64,
    /// fastest × P / π.
    pub fraction_of_nyquist: f64,
    /// The spectral radius of the loop sampled every P (< 1: converges).
    pub sampled_radius: f64,
    /// The fastest mode of the same gain on the flight software's own model
    /// of the plant, when that model differs from the truth's (null: same).
    pub model_fastest_rad_s: Option<f64>,
}

/// Control performance of one deputy.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControlSummary {
    /// `sdre`, `lqr` or `lqr_scheduled`.
    pub design: &'static str,
    /// State order of the SDC model and number of inputs.
    pub order: usize,
    pub inputs: usize,
    /// What the numbers assume (as the run's [`Assumptions`]).
    pub knowledge: &'static str,
    pub actuation: &'static str,
    /// The errors are the truth's against the target at the true chief.
    pub errors_from: &'static str,
    /// The metrics (`sim::metrics`).
    #[serde(flatten)]
    pub metrics: MetricsSummary,
    /// Gain updates made and their wall time per update, µs.
    pub sdre_updates: u64,
    pub sdre_update_us_median: f64,
    pub sdre_update_us_p99: f64,
    pub sdre_update_us_max: f64,
    /// Gain updates not used (no stabilising solution, not controllable).
    pub gain_update_failures: u64,
    /// The initial loop's speed (the bandwidth check), if a gain was designed.
    pub loop_rates: Option<LoopSummary>,
    /// The thrusters and their use, with thruster actuators.
    pub thrusters: Option<ThrustersSummary>,
    /// Where this deputy's flight software spent its wall time.
    pub wall_time_s: WallTime,
    /// The flight software's first events, the counts per kind, the total.
    pub events: Vec<EventSummary>,
    pub event_counts: BTreeMap<&'static str, u64>,
    pub events_total: u64,
}

/// A deputy's thrusters: what they were, and what they did over the time
/// flown (`actuators::usage`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThrustersSummary {
    pub preset: &'static str,
    pub layout: &'static str,
    /// `coupled` or `allocated`.
    pub control: &'static str,
    pub duty_cycle: f64,
    pub seed: u64,
    pub count: usize,
    #[serde(flatten)]
    pub usage: ThrusterUsage,
}

/// Wall time of one deputy's flight software, s: all of it, the SDC model
/// builds, the gain updates (scaling, CARE, gain); the rest is navigation,
/// guidance, the error state, the feed-forward.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WallTime {
    pub flight_software: f64,
    pub sdc_build: f64,
    pub care: f64,
}

/// Integrator work.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IntegratorSummary {
    /// Method and settings, as configured.
    pub method: String,
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Rejected steps.
    pub rejected_steps: u64,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
}

/// The content of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    /// Scenario name.
    pub scenario: String,
    /// Scenario file.
    pub source: String,
    /// How it ended.
    pub status: RunStatus,
    /// Why it stopped early (time, model, detail), if it did.
    pub error: Option<String>,
    pub stop: Option<StopSummary>,
    /// What the numbers assume.
    pub assumptions: Assumptions,
    /// What the user should know (a loop near its limit, every gain update
    /// failed, a keep-out violation, …).
    pub warnings: Vec<String>,
    /// Scenario epoch, UTC.
    pub epoch_utc: String,
    /// Requested duration, s.
    pub duration_s: f64,
    /// Time reached, s.
    pub simulated_s: f64,
    /// Rows in `trajectory.csv`.
    pub output_rows: usize,
    /// Spacecraft propagated (chief included).
    pub spacecraft: usize,
    /// Integrator work.
    pub integrator: IntegratorSummary,
    /// Wall-clock time of the run, s.
    pub wall_time_s: f64,
    /// Of which integrating the truth.
    pub wall_time_truth_s: f64,
    /// The smallest separation between any two spacecraft, m.
    pub min_separation_m: f64,
    /// Run-level events (keep-out entries, guidance events): the first ones,
    /// the counts per kind, the total.
    pub events: Vec<EventSummary>,
    pub event_counts: BTreeMap<&'static str, u64>,
    pub events_total: u64,
    /// Chief ECI position at the last row, m.
    pub chief_final_position_eci_m: [f64; 3],
    /// Chief ECI velocity at the last row, m/s.
    pub chief_final_velocity_eci_m_s: [f64; 3],
    /// Per deputy.
    pub deputies: Vec<DeputySummary>,
}

impl RunSummary {
    /// A few human-readable lines for the terminal.
    pub fn to_text(&self) -> String {
        let mut text = format!(
            "scenario {} ({}): {} at t = {:.3} s of {:.3} s, {} rows, {} steps ({} rejected), {} evaluations, {:.3} s wall ({:.3} s integrating the truth)\n",
            self.scenario,
            self.source,
            self.status.name(),
            self.simulated_s,
            self.duration_s,
            self.output_rows,
            self.integrator.accepted_steps,
            self.integrator.rejected_steps,
            self.integrator.evaluations,
            self.wall_time_s,
            self.wall_time_truth_s,
        );
        let a = &self.assumptions;
        text.push_str(&format!(
            "  assumes: knowledge {}, actuation {}, truth forces: {}; truth torques: {}\n",
            a.knowledge,
            a.actuation,
            a.truth_forces.join(", "),
            if a.truth_torques.is_empty() { "none".to_string() } else { a.truth_torques.join(", ") }
        ));
        if let Some(error) = &self.error {
            text.push_str(&format!("  error: {error}\n"));
        }
        for w in &self.warnings {
            text.push_str(&format!("  WARNING: {w}\n"));
        }
        for d in &self.deputies {
            text.push_str(&format!(
                "  {}: range {:.3} m -> {:.3} m (min {:.3}, max {:.3}); final Hill position [{:.3}, {:.3}, {:.3}] m\n",
                d.name,
                d.initial_range_m,
                d.final_range_m,
                d.min_range_m,
                d.max_range_m,
                d.final_position_hill_m[0],
                d.final_position_hill_m[1],
                d.final_position_hill_m[2],
            ));
        }
        for e in &self.events {
            text.push_str(&format!("  event at t = {:.1} s: {}: {}\n", e.time_s, e.kind, e.detail));
        }
        if self.events_total > self.events.len() as u64 {
            text.push_str(&format!("  … {} events in all\n", self.events_total));
        }
        let controlled: Vec<_> =
            self.deputies.iter().filter_map(|d| d.control.as_ref().map(|c| (&d.name, c))).collect();
        if !controlled.is_empty() {
            text.push_str(&control_table(&controlled));
        }
        text.push_str(&disturbance_table(&self.deputies));
        text
    }
}

/// Each environment model's share of each deputy's relative acceleration
/// and torque (nothing when the truth has only central gravity).
fn disturbance_table(deputies: &[DeputySummary]) -> String {
    let mut text = String::new();
    for d in deputies {
        let dist = &d.disturbances;
        let interesting = dist.accelerations_m_s2.iter().chain(&dist.torques_n_m).any(|m| m.max > 0.0);
        if dist.samples == 0 || !interesting {
            continue;
        }
        if text.is_empty() {
            text.push_str(
                "\n  disturbances (deputy − chief acceleration; torque on the deputy), over the output rows:\n",
            );
        }
        for (m, unit) in
            dist.accelerations_m_s2.iter().map(|m| (m, "m/s²")).chain(dist.torques_n_m.iter().map(|m| (m, "N·m")))
        {
            text.push_str(&format!(
                "  {:<14} {:<44} RMS {:>10.3e} {unit:<5} max {:>10.3e}\n",
                d.name, m.model, m.rms, m.max
            ));
        }
    }
    text
}

/// The performance table of the controlled deputies.
fn control_table(rows: &[(&String, &ControlSummary)]) -> String {
    let mut text = String::from(
        "\n  deputy         design        order  pos RMS [m]  pos max [m]  att RMS [arcsec]  att max [arcsec]  Δv [m/s]  F max [N]  τ max [N·m]  settled [s]  SDRE median/p99 [µs]  failures\n",
    );
    let arcsec = 180.0 / std::f64::consts::PI * 3600.0;
    for (name, c) in rows {
        let m = &c.metrics;
        let settled = m.settling_time_s.map_or("not settled".to_string(), |t| format!("{t:.0}"));
        text.push_str(&format!(
            "  {:<14} {:<13} {:>5}  {:>11.3e}  {:>11.3e}  {:>16.3e}  {:>16.3e}  {:>8.4}  {:>9.3e}  {:>11.3e}  {:>11}  {:>9.1}/{:<9.1}  {:>8}\n",
            name,
            c.design,
            c.order,
            m.position_error_rms_m,
            m.position_error_max_m,
            m.attitude_error_rms_rad * arcsec,
            m.attitude_error_max_rad * arcsec,
            m.delta_v_m_s,
            m.force_max_n,
            m.torque_max_n_m,
            settled,
            c.sdre_update_us_median,
            c.sdre_update_us_p99,
            c.gain_update_failures,
        ));
        text.push_str(&format!("    errors from the truth; knowledge {}, actuation {}\n", c.knowledge, c.actuation));
        if let Some(l) = &c.loop_rates {
            text.push_str(&format!(
                "    initial loop: fastest mode {:.3} rad/s (attitude {:.3}, translation {:.3}), {:.1}% of the Nyquist rate, sampled-loop radius {:.3}\n",
                l.fastest_rad_s,
                l.attitude_rad_s,
                l.translation_rad_s,
                100.0 * l.fraction_of_nyquist,
                l.sampled_radius
            ));
            if let Some(m) = l.model_fastest_rad_s {
                text.push_str(&format!(
                    "    (on the truth's plant; {m:.3} rad/s on the flight software's own model of it)\n"
                ));
            }
        }
        if let Some(t) = &c.thrusters {
            let u = &t.usage;
            text.push_str(&format!(
                "    thrusters: {} × {} ({}, {}, duty cycle {}): propellant {:.4e} kg, Δv {:.4e} m/s (every firing), on-time {:.1} s, {} pulses, {:.1} % of the ticks saturated\n",
                t.count,
                t.preset,
                t.layout,
                t.control,
                t.duty_cycle,
                u.propellant_kg,
                u.delta_v_m_s,
                u.total_on_time_s(),
                u.total_pulses(),
                100.0 * u.thrust_saturation_fraction,
            ));
        }
        let w = &c.wall_time_s;
        text.push_str(&format!(
            "    wall time: flight software {:.3} s (SDC model {:.3} s, gain updates {:.3} s, rest {:.3} s)\n",
            w.flight_software,
            w.sdc_build,
            w.care,
            w.flight_software - w.sdc_build - w.care
        ));
        for e in &c.events {
            text.push_str(&format!("    event at t = {:.1} s: {}: {}\n", e.time_s, e.kind, e.detail));
        }
        if c.events_total > c.events.len() as u64 {
            text.push_str(&format!("    … {} events in all\n", c.events_total));
        }
    }
    text
}
