//! The run loop (DESIGN §2): truth → sensors → flight software → actuators
//! → truth, boundary by boundary of one ordered queue ([`Timeline`]):
//!
//! 1. integrate the truth to the next boundary, landing on it exactly (and
//!    first on every force or torque model's own discontinuity before it);
//!    the wrench each deputy's actuators apply is held over the interval and
//!    counted by its metrics for the time actually flown;
//! 2. check the safety limits (rate, range: a divergence stops the run; so
//!    does a spacecraft below the Earth's surface) and the keep-out zone
//!    over the interval just flown (entries are events);
//! 3. at an actuator edge, switch to the schedule's next segment;
//! 4. at a tick, for every controlled deputy: sensors sample the truth,
//!    the flight software ticks on the measurements, the actuators schedule
//!    its command (the first segment applied now, later starts queued as
//!    edges), the metrics take the truth against the target;
//! 5. at an output, record a row.
//!
//! The run stops cleanly — every row written so far kept, and a last row
//! written at the stop — on a numerical
//! failure, a divergence, a failed gain update when the scenario says so,
//! an interrupt (Ctrl-C: the flag of [`RunOptions`]) or `safety.max_wall_s`.

use super::disturbances::DisturbanceTracker;
use super::metrics::ControlMetrics;
use super::preflight::{LoopCheck, Preflight};
use super::ranges::RangeTracker;
use super::safety::{KeepOutViolation, SafetyMonitor, SafetyStop};
use super::setup::build;
use super::snapshot::Snapshot;
use super::summary::{EventSummary, IntegratorSummary};
use super::timeline::Timeline;
use super::{SimError, StopReason};
use crate::actuators::thrusters::Thrusters;
use crate::actuators::{Actuators, IdealActuators, Schedule};
use crate::dynamics::formation::{FormationDynamics, SpacecraftTruth};
use crate::dynamics::integrator::{IntegrationError, Integrator, Limits, OdeSystem};
use crate::event_log::{Event, EventLog};
use crate::gnc::guidance::GuidanceEventKind;
use crate::gnc::{FlightSoftware, Measurement};
use crate::scenario::{DeputyActuators, Scenario};
use crate::sensors::{IdealSensors, Sensors};
use nalgebra::Vector3;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How a run is driven from outside.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Raised (by a Ctrl-C handler), it ends the run as `"interrupted"`.
    pub interrupt: Option<Arc<AtomicBool>>,
    /// The checks before the run, already made on this very scenario (by
    /// [`super::preflight`], e.g. to print their warnings first); none: the
    /// run makes them.
    pub checks: Option<Preflight>,
}

/// Where a run is, for a progress display.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Simulated time reached, s, of `duration_s`.
    pub time_s: f64,
    pub duration_s: f64,
    /// Wall time so far, s.
    pub wall_s: f64,
    /// Rows written.
    pub rows: usize,
}

/// A run-level event.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum RunEvent {
    KeepOut(KeepOutViolation),
    Guidance { time_s: f64, deputy: String, what: GuidanceEventKind },
}

impl Event for RunEvent {
    fn kind(&self) -> &'static str {
        match self {
            Self::KeepOut(_) => "keep_out",
            Self::Guidance { .. } => "guidance",
        }
    }
}

impl RunEvent {
    pub(super) fn summary(&self) -> EventSummary {
        match self {
            Self::KeepOut(v) => EventSummary {
                time_s: v.time_s,
                kind: self.kind(),
                detail: format!("{} within {:.3} m of {}", v.second, v.range_m, v.first),
            },
            Self::Guidance { time_s, deputy, what } => {
                EventSummary { time_s: *time_s, kind: self.kind(), detail: format!("{deputy}: {}", what.describe()) }
            }
        }
    }
}

/// A controlled deputy in the loop.
#[derive(Debug)]
pub(super) struct Controlled {
    /// Its index in the formation state (chief = 0).
    pub(super) index: usize,
    pub(super) name: String,
    pub(super) fsw: FlightSoftware,
    pub(super) sensors: Box<dyn Sensors>,
    pub(super) actuators: Box<dyn Actuators>,
    pub(super) metrics: ControlMetrics,
    pub(super) fail_on_gain_failure: bool,
    pub(super) measurements: Vec<Measurement>,
    pub(super) schedule: Schedule,
    /// The segment of `schedule` being applied.
    pub(super) segment: usize,
    /// The wrench applied now (for the metrics), body axes, and the mass at
    /// the start of the interval being flown.
    pub(super) mass_at_start: f64,
    pub(super) force: Vector3<f64>,
    pub(super) torque: Vector3<f64>,
    pub(super) check: Option<LoopCheck>,
}

/// A formation being propagated.
#[derive(Debug)]
pub struct Simulation {
    pub(super) dynamics: FormationDynamics,
    pub(super) integrator: Integrator,
    pub(super) t: f64,
    pub(super) y: Vec<f64>,
    pub(super) deputies: Vec<Controlled>,
    pub(super) timeline: Timeline,
    pub(super) safety: SafetyMonitor,
    pub(super) events: EventLog<RunEvent>,
    /// Every deputy's guidance events in time order, and the next one.
    pub(super) guidance_events: Vec<(f64, String, GuidanceEventKind)>,
    pub(super) next_guidance: usize,
    pub(super) preflight: Preflight,
    pub(super) truths: Vec<SpacecraftTruth>,
    pub(super) switches: Vec<f64>,
    pub(super) truth_s: f64,
}

impl Simulation {
    /// The truth model, integrator, flight software and initial state of a
    /// scenario, after the checks that need them ([`preflight`]).
    pub fn new(scenario: &Scenario) -> Result<Self, SimError> {
        Self::new_with(scenario, None)
    }

    /// [`Simulation::new`], its checks stopped when `interrupt` is raised.
    pub fn new_with(scenario: &Scenario, interrupt: Option<&AtomicBool>) -> Result<Self, SimError> {
        Self::with_checks(scenario, super::preflight::preflight_with(scenario, interrupt)?)
    }

    /// The simulation of `scenario` with its checks already made (`checks`:
    /// [`super::preflight`] of this very scenario).
    pub fn with_checks(scenario: &Scenario, checks: Preflight) -> Result<Self, SimError> {
        let (dynamics, y) = build(scenario)?;
        let integrator = Integrator::new(scenario.integrator, dynamics.dimension())
            .map_err(|source| SimError::Integrator { source })?;
        let mut deputies = Vec::new();
        let mut guidance_events = Vec::new();
        for (k, deputy) in scenario.deputies.iter().enumerate() {
            let Some(control) = &deputy.control else { continue };
            let config = &control.flight_software;
            if config.actuation.inputs() != deputy.actuation.inputs() {
                return Err(SimError::InputWidth {
                    deputy: deputy.name.clone(),
                    flight_software: config.actuation.inputs(),
                    hardware: deputy.actuation.inputs(),
                });
            }
            let fsw = FlightSoftware::new(config)
                .map_err(|source| SimError::FlightSoftwareSetup { deputy: deputy.name.clone(), source })?;
            guidance_events
                .extend(config.guidance.events().into_iter().map(|e| (e.time_s, deputy.name.clone(), e.what)));
            deputies.push(Controlled {
                index: k + 1,
                name: deputy.name.clone(),
                sensors: Box::new(IdealSensors),
                actuators: match &deputy.actuators {
                    DeputyActuators::Ideal => Box::new(IdealActuators::new(deputy.actuation.clone())),
                    DeputyActuators::Thrusters(set) => {
                        let thrusters = Thrusters::new(set.clone())
                            .map_err(|source| SimError::Actuators { deputy: deputy.name.clone(), source })?;
                        if thrusters.inputs() != config.actuation.inputs() {
                            return Err(SimError::InputWidth {
                                deputy: deputy.name.clone(),
                                flight_software: config.actuation.inputs(),
                                hardware: thrusters.inputs(),
                            });
                        }
                        Box::new(thrusters)
                    }
                },
                metrics: ControlMetrics::new(control.metrics, &config.guidance, &config.constants),
                fail_on_gain_failure: control.fail_on_gain_failure,
                measurements: Vec::with_capacity(8),
                schedule: Schedule::default(),
                segment: 0,
                mass_at_start: deputy.spacecraft.mass_kg,
                force: Vector3::zeros(),
                torque: Vector3::zeros(),
                check: checks.loops.get(k + 1).copied().flatten(),
                fsw,
            });
        }
        guidance_events.sort_by(|a, b| a.0.total_cmp(&b.0));
        let timeline = Timeline::new(
            scenario.duration_s,
            scenario.output_interval_s,
            (!deputies.is_empty()).then_some(scenario.control_period_s),
            guidance_events.iter().map(|e| e.0),
        );
        let names =
            std::iter::once("chief".to_string()).chain(scenario.deputies.iter().map(|d| d.name.clone())).collect();
        let count = dynamics.spacecraft_count();
        Ok(Self {
            safety: SafetyMonitor::new(scenario.safety, names, checks.loops.clone()),
            dynamics,
            integrator,
            t: 0.0,
            y,
            deputies,
            timeline,
            events: EventLog::default(),
            guidance_events,
            next_guidance: 0,
            preflight: checks,
            truths: Vec::with_capacity(count),
            switches: Vec::new(),
            truth_s: 0.0,
        })
    }

    /// Time reached, s since the epoch.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The flat truth state ([`crate::dynamics::formation`] layout).
    pub fn state(&self) -> &[f64] {
        &self.y
    }

    /// The truth model.
    pub fn dynamics(&self) -> &FormationDynamics {
        &self.dynamics
    }

    /// The truth model, mutable (to evaluate it directly, e.g. in benchmarks).
    pub fn dynamics_mut(&mut self) -> &mut FormationDynamics {
        &mut self.dynamics
    }

    /// The flight software of the controlled deputy `name`.
    pub fn flight_software(&self, name: &str) -> Option<&FlightSoftware> {
        self.deputies.iter().find(|d| d.name == name).map(|d| &d.fsw)
    }

    /// The truth's metrics of the controlled deputy `name`.
    pub fn metrics(&self, name: &str) -> Option<&ControlMetrics> {
        self.deputies.iter().find(|d| d.name == name).map(|d| &d.metrics)
    }

    /// What the checks before the run found.
    pub fn preflight(&self) -> &Preflight {
        &self.preflight
    }

    /// Propagate to `t_end` exactly, counting the interval flown in the
    /// metrics. On failure the state is the last accepted step.
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), IntegrationError> {
        let t0 = self.t;
        for d in &mut self.deputies {
            d.mass_at_start = SpacecraftTruth::read(&self.y, d.index).mass_kg;
        }
        let started = Instant::now();
        let result = self.integrator.advance(&mut self.dynamics, &mut self.t, &mut self.y, t_end);
        self.truth_s += started.elapsed().as_secs_f64();
        for d in &mut self.deputies {
            d.metrics.record_interval(t0, self.t, &d.force, &d.torque, d.mass_at_start);
            d.actuators.record(&d.schedule, d.segment, self.t - t0, d.mass_at_start);
        }
        result
    }

    /// The recorded quantities now.
    pub fn snapshot(&self) -> Result<Snapshot, crate::dynamics::integrator::DerivativeError> {
        Snapshot::from_state(&self.dynamics, self.t, &self.y)
    }

    fn read_truths(&mut self) {
        self.truths.clear();
        for i in 0..self.dynamics.spacecraft_count() {
            self.truths.push(SpacecraftTruth::read(&self.y, i));
        }
    }

    /// The limits and the keep-out at the current state.
    fn check_safety(&mut self) -> Result<(), SafetyStop> {
        self.read_truths();
        let events = &mut self.events;
        self.safety.check(self.t, &self.truths, &mut |v| events.push(RunEvent::KeepOut(v)))
    }

    /// Apply deputy `k`'s segment `segment`.
    fn apply_segment(&mut self, k: usize, segment: usize) {
        let d = &mut self.deputies[k];
        let s = d.schedule.segments[segment];
        d.segment = segment;
        d.force = s.force_body;
        d.torque = s.torque_body;
        self.dynamics.set_wrench(d.index, s.force_body, s.torque_body);
        self.dynamics.set_mass_rate(d.index, s.mass_rate_kg_s);
    }

    /// Switch every deputy whose next segment starts now.
    fn apply_edges(&mut self) {
        for k in 0..self.deputies.len() {
            self.catch_up(k);
        }
    }

    /// Switch deputy `k` to the last of its segments starting by now (a
    /// segment starting within the timeline's coincidence of now has no
    /// edge of its own: it is applied at once).
    pub(super) fn catch_up(&mut self, k: usize) {
        let mut next = self.deputies[k].segment + 1;
        let mut reached = None;
        while let Some(s) = self.deputies[k].schedule.segments.get(next) {
            if !(s.start_s <= self.t || super::timeline::same(s.start_s, self.t)) {
                break;
            }
            reached = Some(next);
            next += 1;
        }
        if let Some(segment) = reached {
            self.apply_segment(k, segment);
        }
    }

    /// Every controlled deputy's flight software ticks now (module
    /// documentation, step 4).
    pub fn tick(&mut self) -> Result<(), StopReason> {
        self.read_truths();
        let t = self.t;
        for k in 0..self.deputies.len() {
            let chief = self.truths[0];
            let d = &mut self.deputies[k];
            let own = self.truths[d.index];
            d.sensors.sample(t, &chief, &own, &mut d.measurements);
            let period = d.fsw.period_s();
            let command = d
                .fsw
                .tick(t, &d.measurements)
                .map_err(|source| StopReason::FlightSoftware { deputy: d.name.clone(), source })?;
            d.actuators.spent(own.propellant_kg);
            d.actuators.schedule(command, period, &mut d.schedule);
            d.fsw.spend_propellant(d.schedule.commanded_propellant_kg);
            d.metrics
                .record_tick(t, &chief, &own)
                .map_err(|source| StopReason::Metrics { deputy: d.name.clone(), source })?;
            // A failed gain update ends the run if the scenario says so.
            if d.fail_on_gain_failure {
                if let Some(source) = d.fsw.tick_failure() {
                    return Err(StopReason::GainFailure { deputy: d.name.clone(), time_s: t, source: source.clone() });
                }
            }
            for s in d.schedule.segments.iter().skip(1) {
                self.timeline.add_edge(s.start_s, t);
            }
            self.apply_segment(k, 0);
            self.catch_up(k);
        }
        Ok(())
    }

    /// Record the guidance events of now.
    fn log_guidance(&mut self) {
        let t = self.t;
        while let Some((time_s, deputy, what)) = self.guidance_events.get(self.next_guidance) {
            if *time_s > t && !super::timeline::same(*time_s, t) {
                break;
            }
            self.events.push(RunEvent::Guidance { time_s: *time_s, deputy: deputy.clone(), what: *what });
            self.next_guidance += 1;
        }
    }

    pub(super) fn integrator_summary(&self, method: String) -> IntegratorSummary {
        let s = self.integrator.statistics();
        IntegratorSummary {
            method,
            accepted_steps: s.accepted_steps,
            rejected_steps: s.rejected_steps,
            evaluations: s.evaluations,
        }
    }
}

/// How a loop ended: its rows, ranges and stop (none: completed).
#[derive(Debug)]
pub(super) struct Outcome {
    pub(super) tracker: RangeTracker,
    pub(super) disturbances: DisturbanceTracker,
    pub(super) rows: usize,
    pub(super) stop: Option<StopReason>,
}

/// The loop (module documentation) from the simulation's current state to
/// the end of `scenario` or its stop.
pub(super) fn run_loop(
    sim: &mut Simulation,
    scenario: &Scenario,
    options: &RunOptions,
    progress: &mut dyn FnMut(&Progress),
    record: &mut impl FnMut(&Snapshot) -> Result<(), SimError>,
    start: Instant,
) -> Result<Outcome, SimError> {
    let deadline = scenario.safety.max_wall_s.map(|s| start + Duration::from_secs_f64(s));
    sim.integrator.set_limits(Limits {
        max_steps: Some(scenario.safety.max_steps_per_output),
        interrupt: options.interrupt.clone(),
        deadline,
    });
    let mut tracker = RangeTracker::default();
    let mut disturbances = DisturbanceTracker::default();
    let mut stop: Option<StopReason> = None;
    let mut rows = 0;
    let mut last_row_s = f64::NAN;
    while let Some(b) = sim.timeline.next_boundary() {
        // The force and torque models' own discontinuities before it.
        sim.switches.clear();
        sim.dynamics.switching_times(sim.t, b.time_s, &mut sim.switches);
        sim.switches.sort_by(f64::total_cmp);
        let mut failed = None;
        for k in 0..sim.switches.len() {
            let s = sim.switches[k];
            if s > sim.t && s < b.time_s {
                if let Err(e) = sim.advance_to(s) {
                    failed = Some(e);
                    break;
                }
            }
        }
        if failed.is_none() {
            failed = sim.advance_to(b.time_s).err();
        }
        if let Some(e) = failed {
            stop = Some(StopReason::from_integration(e, sim.t, scenario.safety.max_wall_s));
            break;
        }
        if let Err(s) = sim.check_safety() {
            stop = Some(s.into());
            break;
        }
        if b.edge {
            sim.apply_edges();
        }
        if b.guidance {
            sim.log_guidance();
        }
        if b.tick {
            if let Err(reason) = sim.tick() {
                stop = Some(reason);
                break;
            }
        }
        if b.output {
            match sim.snapshot() {
                Ok(snapshot) => {
                    record(&snapshot)?;
                    rows += 1;
                    last_row_s = sim.t;
                    tracker.update(snapshot);
                    disturbances.record(&sim.dynamics, sim.t, &sim.y);
                }
                Err(source) => {
                    stop = Some(StopReason::Output { time_s: sim.t, source });
                    break;
                }
            }
            sim.integrator.reset_step_count();
            progress(&Progress {
                time_s: sim.t,
                duration_s: scenario.duration_s,
                wall_s: start.elapsed().as_secs_f64(),
                rows,
            });
        }
        if options.interrupt.as_ref().is_some_and(|f| f.load(Ordering::Relaxed)) {
            stop = Some(StopReason::Interrupted { time_s: sim.t });
            break;
        }
        if deadline.is_some_and(|d| Instant::now() >= d) && sim.timeline.peek_time().is_some() {
            stop = Some(StopReason::Timeout { time_s: sim.t, limit_s: scenario.safety.max_wall_s.unwrap_or(0.0) });
            break;
        }
    }
    // A run that stopped ends with a row at the stop: its summary's final
    // state is where it stopped (unless the state cannot be recorded).
    if stop.is_some() && last_row_s != sim.t {
        if let Ok(snapshot) = sim.snapshot() {
            record(&snapshot)?;
            rows += 1;
            tracker.update(snapshot);
        }
    }
    Ok(Outcome { tracker, disturbances, rows, stop })
}
