//! The run loop (DESIGN §2): truth → sensors → flight software → actuators
//! → truth, boundary by boundary of one ordered queue ([`Timeline`]):
//!
//! 1. integrate the truth to the next boundary, landing on it exactly (and
//!    first on every force or torque model's own discontinuity before it);
//!    the wrench each deputy's actuators apply is held over the interval and
//!    counted by its metrics for the time actually flown;
//! 2. check the safety limits (rate, range: a divergence stops the run) and
//!    the keep-out zone (entries are events);
//! 3. at an actuator edge, switch to the schedule's next segment;
//! 4. at a tick, for every controlled deputy: sensors sample the truth,
//!    the flight software ticks on the measurements, the actuators schedule
//!    its command (the first segment applied now, later starts queued as
//!    edges), the metrics take the truth against the target;
//! 5. at an output, record a row.
//!
//! The run stops cleanly — every row written so far kept — on a numerical
//! failure, a divergence, a failed gain update when the scenario says so,
//! an interrupt (Ctrl-C: the flag of [`RunOptions`]) or `safety.max_wall_s`.

use super::metrics::ControlMetrics;
use super::preflight::{preflight, LoopCheck, Preflight};
use super::safety::{Divergence, KeepOutViolation, SafetyMonitor};
use super::setup::build;
use super::snapshot::Snapshot;
use super::summary::{
    Assumptions, ControlSummary, DeputySummary, EventSummary, IntegratorSummary, LoopSummary, RunStatus, RunSummary,
    StopSummary, WallTime,
};
use super::timeline::Timeline;
use super::{SimError, StopReason};
use crate::actuators::{Actuators, IdealActuators, Schedule};
use crate::astro::time::format_utc;
use crate::dynamics::formation::{FormationDynamics, SpacecraftTruth};
use crate::dynamics::integrator::{IntegrationError, Integrator, Limits, Method, OdeSystem, Tolerances};
use crate::env::ForceModel;
use crate::event_log::{Event, EventLog};
use crate::gnc::guidance::GuidanceEventKind;
use crate::gnc::{FlightSoftware, Measurement};
use crate::scenario::Scenario;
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
enum RunEvent {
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
    fn summary(&self) -> EventSummary {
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
struct Controlled {
    /// Its index in the formation state (chief = 0).
    index: usize,
    name: String,
    fsw: FlightSoftware,
    sensors: Box<dyn Sensors>,
    actuators: Box<dyn Actuators>,
    metrics: ControlMetrics,
    fail_on_gain_failure: bool,
    measurements: Vec<Measurement>,
    schedule: Schedule,
    /// The segment of `schedule` being applied.
    segment: usize,
    /// The wrench applied now (for the metrics), body axes.
    force: Vector3<f64>,
    torque: Vector3<f64>,
    check: Option<LoopCheck>,
}

/// A formation being propagated.
#[derive(Debug)]
pub struct Simulation {
    dynamics: FormationDynamics,
    integrator: Integrator,
    t: f64,
    y: Vec<f64>,
    deputies: Vec<Controlled>,
    timeline: Timeline,
    safety: SafetyMonitor,
    events: EventLog<RunEvent>,
    /// Every deputy's guidance events in time order, and the next one.
    guidance_events: Vec<(f64, String, GuidanceEventKind)>,
    next_guidance: usize,
    preflight: Preflight,
    truths: Vec<SpacecraftTruth>,
    switches: Vec<f64>,
    truth_s: f64,
}

impl Simulation {
    /// The truth model, integrator, flight software and initial state of a
    /// scenario, after the checks that need them ([`preflight`]).
    pub fn new(scenario: &Scenario) -> Result<Self, SimError> {
        let checks = preflight(scenario)?;
        let (dynamics, y) = build(scenario)?;
        let integrator = Integrator::new(scenario.integrator, dynamics.dimension())
            .map_err(|source| SimError::Integrator { source })?;
        let mut deputies = Vec::new();
        let mut guidance_events = Vec::new();
        for (k, deputy) in scenario.deputies.iter().enumerate() {
            let Some(control) = &deputy.control else { continue };
            let config = &control.flight_software;
            let fsw = FlightSoftware::new(config)
                .map_err(|source| SimError::FlightSoftwareSetup { deputy: deputy.name.clone(), source })?;
            guidance_events
                .extend(config.guidance.events().into_iter().map(|e| (e.time_s, deputy.name.clone(), e.what)));
            deputies.push(Controlled {
                index: k + 1,
                name: deputy.name.clone(),
                sensors: Box::new(IdealSensors),
                actuators: Box::new(IdealActuators::new(deputy.actuation.clone())),
                metrics: ControlMetrics::new(control.metrics, &config.guidance, &config.constants),
                fail_on_gain_failure: control.fail_on_gain_failure,
                measurements: Vec::with_capacity(8),
                schedule: Schedule::default(),
                segment: 0,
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
        let started = Instant::now();
        let result = self.integrator.advance(&mut self.dynamics, &mut self.t, &mut self.y, t_end);
        self.truth_s += started.elapsed().as_secs_f64();
        for d in &mut self.deputies {
            let mass = self.y[d.index * crate::dynamics::formation::STATE_SIZE + 13];
            d.metrics.record_interval(t0, self.t, &d.force, &d.torque, mass);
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
    fn check_safety(&mut self) -> Result<(), Divergence> {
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
    }

    /// Switch every deputy whose next segment starts now.
    fn apply_edges(&mut self) {
        for k in 0..self.deputies.len() {
            let next = self.deputies[k].segment + 1;
            if let Some(s) = self.deputies[k].schedule.segments.get(next) {
                if (s.start_s - self.t).abs() <= super::timeline::COINCIDENT * self.t.abs().max(1.0) {
                    self.apply_segment(k, next);
                }
            }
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
            d.actuators.schedule(command, period, &mut d.schedule);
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
        }
        Ok(())
    }

    /// Record the guidance events of now.
    fn log_guidance(&mut self) {
        let t = self.t;
        while let Some((time_s, deputy, what)) = self.guidance_events.get(self.next_guidance) {
            if *time_s > t + super::timeline::COINCIDENT * t.abs().max(1.0) {
                break;
            }
            self.events.push(RunEvent::Guidance { time_s: *time_s, deputy: deputy.clone(), what: *what });
            self.next_guidance += 1;
        }
    }

    fn integrator_summary(&self, method: String) -> IntegratorSummary {
        let s = self.integrator.statistics();
        IntegratorSummary {
            method,
            accepted_steps: s.accepted_steps,
            rejected_steps: s.rejected_steps,
            evaluations: s.evaluations,
        }
    }
}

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
    let sim = Simulation::new(scenario)?;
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
        run_loop(&mut self, scenario, options, progress, &mut record, start)
    }
}

fn run_loop(
    sim: &mut Simulation,
    scenario: &Scenario,
    options: &RunOptions,
    progress: &mut dyn FnMut(&Progress),
    record: &mut impl FnMut(&Snapshot) -> Result<(), SimError>,
    start: Instant,
) -> Result<RunSummary, SimError> {
    let deadline = scenario.safety.max_wall_s.map(|s| start + Duration::from_secs_f64(s));
    sim.integrator.set_limits(Limits {
        max_steps: Some(scenario.safety.max_steps_per_output),
        interrupt: options.interrupt.clone(),
        deadline,
    });
    let mut tracker = RangeTracker::default();
    let mut stop: Option<StopReason> = None;
    let mut rows = 0;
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
        if let Err(d) = sim.check_safety() {
            stop = Some(StopReason::Divergence(d));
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
                    tracker.update(snapshot);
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
    Ok(summarise(scenario, sim, &tracker, rows, stop, start.elapsed().as_secs_f64()))
}

/// The summary of a run that ended with `stop` (none: completed).
fn summarise(
    scenario: &Scenario,
    sim: &Simulation,
    tracker: &RangeTracker,
    rows: usize,
    stop: Option<StopReason>,
    wall_s: f64,
) -> RunSummary {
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
            control_summary(d)
        });
        let mut summary = tracker.deputy(i, deputy.name.clone(), control);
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
            truth_forces: vec![super::setup::gravity_model(scenario.gravity).name().to_string()],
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

fn control_summary(d: &Controlled) -> ControlSummary {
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
            })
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

/// Range statistics over the recorded rows.
#[derive(Debug, Default)]
struct RangeTracker {
    first: Option<Snapshot>,
    last: Option<Snapshot>,
    min: Vec<f64>,
    max: Vec<f64>,
}

impl RangeTracker {
    /// Takes the row over (it is kept as the last one): no copy per row.
    fn update(&mut self, snapshot: Snapshot) {
        let ranges = snapshot.deputies.iter().map(|d| d.position_hill.norm());
        if self.first.is_none() {
            self.first = Some(snapshot.clone());
            self.min = ranges.clone().collect();
            self.max = ranges.collect();
        } else {
            for (i, r) in ranges.enumerate() {
                self.min[i] = self.min[i].min(r);
                self.max[i] = self.max[i].max(r);
            }
        }
        self.last = Some(snapshot);
    }

    fn deputy(&self, index: usize, name: String, control: Option<ControlSummary>) -> DeputySummary {
        let pick = |s: &Option<Snapshot>| s.as_ref().map(|s| s.deputies[index]);
        let (first, last) = (pick(&self.first), pick(&self.last));
        DeputySummary {
            name,
            initial_range_m: first.map_or(f64::NAN, |d| d.position_hill.norm()),
            final_range_m: last.map_or(f64::NAN, |d| d.position_hill.norm()),
            min_range_m: self.min.get(index).copied().unwrap_or(f64::NAN),
            max_range_m: self.max.get(index).copied().unwrap_or(f64::NAN),
            final_position_hill_m: last.map_or([f64::NAN; 3], |d| d.position_hill.into()),
            final_velocity_hill_m_s: last.map_or([f64::NAN; 3], |d| d.velocity_hill.into()),
            control,
        }
    }
}
