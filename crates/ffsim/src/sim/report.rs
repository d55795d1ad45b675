//! The run's summary, built from the simulation at its end (or its stop):
//! status and cause, what the numbers assume, warnings, events, and each
//! deputy's ranges and control metrics (`summary.json`,
//! [`super::summary`]).

use super::runner::{Controlled, Outcome, RunEvent, Simulation};
use super::summary::{
    Assumptions, ControlSummary, DeputySummary, EventSummary, LoopSummary, RunStatus, RunSummary, StopSummary,
    ThrustersSummary, WallTime,
};
use super::StopReason;
use crate::astro::time::format_utc;
use crate::dynamics::integrator::{Method, Tolerances};
use crate::event_log::Event;
use crate::scenario::{DeputyActuators, Scenario};

/// The summary of a run that ended with `stop` (none: completed).
pub(super) fn summarise(scenario: &Scenario, sim: &Simulation, outcome: &Outcome, wall_s: f64) -> RunSummary {
    let (tracker, rows, stop) = (&outcome.tracker, outcome.rows, &outcome.stop);
    let status = match &stop {
        None => RunStatus::Completed,
        Some(StopReason::Interrupted { .. }) => RunStatus::Interrupted,
        Some(StopReason::Timeout { .. }) => RunStatus::Timeout,
        Some(_) => RunStatus::Failed,
    };
    let mut warnings = sim.preflight.warnings.clone();
    let knowledge: Vec<&'static str> = sim.deputies.iter().map(|d| d.sensors.knowledge()).collect();
    let actuation: Vec<&'static str> = sim.deputies.iter().map(|d| d.actuators.actuation()).collect();
    let describe = |all: &[&'static str], none: &str| match all.first() {
        None => none.to_string(),
        Some(first) if all.iter().all(|k| k == first) => first.to_string(),
        Some(_) => format!("mixed ({})", all.join(", ")),
    };
    let mut deputies: Vec<DeputySummary> = Vec::new();
    for (i, deputy) in scenario.deputies.iter().enumerate() {
        let control = sim.deputies.iter().find(|d| d.index == i + 1).map(|d| {
            if d.fsw.never_had_a_gain() {
                warnings.push(format!(
                    "{}: every gain update failed ({} of {}): the deputy flew on feed-forward alone (see its events; set fail_on_gain_failure = true to make this a failure)",
                    d.name,
                    d.fsw.controller().failures(),
                    d.fsw.controller().update_times().count()
                ));
            }
            control_summary(d, &deputy.actuators)
        });
        let disturbances = outcome.disturbances.summary(&sim.dynamics, i);
        let mut summary = tracker.deputy(i, deputy.name.clone(), control, disturbances);
        summary.min_range_m = summary.min_range_m.min(sim.safety.min_range(0, i + 1));
        deputies.push(summary);
    }
    if sim.events.count("keep_out") > 0 {
        warnings.push(format!(
            "{} keep-out violation(s): spacecraft came within safety.keep_out_radius_m = {} m of each other (see events)",
            sim.events.count("keep_out"),
            scenario.safety.keep_out_radius_m
        ));
    }
    let last = tracker.last.as_ref();
    RunSummary {
        scenario: scenario.name.clone(),
        source: scenario.source.clone(),
        status,
        error: stop.as_ref().map(|s| s.to_string()),
        stop: stop.as_ref().map(|s| StopSummary { kind: s.kind(), time_s: sim.t }),
        assumptions: Assumptions {
            knowledge: describe(&knowledge, "none (no controlled deputy)"),
            actuation: describe(&actuation, "none (no controlled deputy)"),
            truth_forces: sim.dynamics.force_names(),
            truth_torques: sim.dynamics.torque_names(),
        },
        warnings,
        epoch_utc: format_utc(&scenario.epoch),
        duration_s: scenario.duration_s,
        simulated_s: sim.t,
        output_rows: rows,
        spacecraft: sim.dynamics.spacecraft_count(),
        integrator: sim.integrator_summary(describe_method(&scenario.integrator)),
        wall_time_s: wall_s,
        wall_time_truth_s: sim.truth_s,
        min_separation_m: sim.safety.min_separation(),
        events: sim.events.kept().iter().map(RunEvent::summary).collect(),
        event_counts: sim.events.counts().clone(),
        events_total: sim.events.total(),
        chief_final_position_eci_m: last.map_or([f64::NAN; 3], |s| s.chief_position_eci.into()),
        chief_final_velocity_eci_m_s: last.map_or([f64::NAN; 3], |s| s.chief_velocity_eci.into()),
        deputies,
    }
}

fn control_summary(d: &Controlled, actuators: &DeputyActuators) -> ControlSummary {
    let c = d.fsw.controller();
    let times = c.update_times();
    let log = d.fsw.events();
    ControlSummary {
        design: d.fsw.design().name(),
        order: c.model().order(),
        inputs: c.model().inputs(),
        knowledge: d.sensors.knowledge(),
        actuation: d.actuators.actuation(),
        errors_from: "truth",
        metrics: d.metrics.summary(),
        sdre_updates: times.count(),
        sdre_update_us_median: times.quantile_us(0.5),
        sdre_update_us_p99: times.quantile_us(0.99),
        sdre_update_us_max: if times.count() > 0 { times.max_us() } else { f64::NAN },
        gain_update_failures: c.failures(),
        loop_rates: d.check.and_then(|check| {
            let r = check.rates?;
            Some(LoopSummary {
                fastest_rad_s: r.fastest,
                attitude_rad_s: r.attitude,
                translation_rad_s: r.translation,
                fraction_of_nyquist: check.fraction_of_nyquist()?,
                sampled_radius: r.sampled_radius,
                model_fastest_rad_s: check.model_rates.map(|m| m.fastest),
            })
        }),
        thrusters: actuators.thrusters().zip(d.actuators.usage()).map(|(set, usage)| ThrustersSummary {
            preset: set.preset,
            layout: set.layout.name(),
            control: set.control.name(),
            duty_cycle: set.duty_cycle,
            seed: set.seed,
            count: set.thrusters.len(),
            usage: usage.clone(),
        }),
        wall_time_s: WallTime {
            flight_software: d.fsw.wall_time_s(),
            sdc_build: c.build_time_s(),
            care: times.total_s(),
        },
        events: log
            .kept()
            .iter()
            .map(|e| EventSummary { time_s: e.time_s, kind: e.kind(), detail: e.what.to_string() })
            .collect(),
        event_counts: log.counts().clone(),
        events_total: log.total(),
    }
}

/// The method as a scenario would name it, with its settings.
fn describe_method(method: &Method) -> String {
    let adaptive = |name: &str, t: &Tolerances| {
        let mut text = format!("{name} (relative_tolerance {:e}, absolute_tolerance {:e}", t.relative, t.absolute);
        if let Some(h) = t.initial_step {
            text.push_str(&format!(", initial_step_s {h}"));
        }
        if let Some(h) = t.max_step {
            text.push_str(&format!(", max_step_s {h}"));
        }
        text + ")"
    };
    match method {
        Method::Rk4 { step } => format!("rk4 (step_s {step})"),
        Method::DormandPrince54(t) => adaptive("dp54", t),
        Method::PrinceDormand87(t) => adaptive("dp87", t),
    }
}
