//! Checks made before a run starts, on the models built from the scenario
//! (DESIGN §2): what a file alone cannot show.
//!
//! - **Bandwidth.** Each controlled deputy's flight software designs its gain
//!   at the initial state (on a copy, from ideal measurements of the initial
//!   truth); the gain is closed on the truth's plant (the flight software's
//!   model with the truth's μ, J2, mass, inertia and actuation: what the
//!   loop will really be; the loop on the flight software's own model is
//!   reported beside it when the two differ by more than
//!   [`MODEL_DIFFERENCE`]), and the fastest mode of `A − BK` is compared
//!   with the control period P ([`crate::gnc::control::bandwidth`]): with
//!   the command held over P, a mode of |λ| turns by |λ|P per tick, against
//!   the Nyquist limit π. The loops LQR designs of double integrators make
//!   (ζ ≥ 1/√2) diverge sampled between 0.32 and 0.64 of the Nyquist rate
//!   π/P depending on the damping (a lightly damped loop sooner, which the
//!   sampled-loop radius below catches); so the run is warned about above
//!   [`WARN_FRACTION`] (a critically damped loop is then within 21 % of
//!   its limit), and refused — unless the scenario says
//!   `allow_fast_loop = true` — above [`REFUSE_FRACTION`] (no damping keeps
//!   it stable) or when the sampled loop of the SDC model frozen at the
//!   initial state is unstable (the spectral radius of Φ − ΓK at least 1).
//!   The limits were measured on the sample mission's loop:
//!   `docs/validation.md`.
//! - **Authority.** With thrusters, the first command is compared with what
//!   they can give ([`Thrusters::overdrive`]): beyond [`OVERDRIVE_WARNING`]
//!   times, a warning (the run starts saturated, and a loop tuned far
//!   beyond its authority can drift away).
//! - **Keep-out of the targets.** Each target path is sampled over the run
//!   (a sample per tick, or [`KEEP_OUT_SAMPLES_PER_ORBIT`] per orbit if that
//!   is fewer, and at the guidance events; a J2-free target propagated in
//!   steps of [`KEEP_OUT_STEP_S`]; within the budget
//!   [`KEEP_OUT_MAX_SAMPLES`], [`KEEP_OUT_MAX_PROPAGATION_STEPS`], beyond
//!   which the first part of the run is checked and a warning says so), its
//!   closest approach between samples by cubic Hermite interpolation of ρ_T
//!   and ρ̇_T, about a two-body propagation of the initial chief (the flight
//!   software's μ): a target within
//!   `safety.keep_out_radius_m` of the chief, or of another deputy's target,
//!   is refused with its time and range — a relative orbit whose along-track
//!   excursion reaches the chief is a common mistake. The propagation leaves
//!   out the truth's perturbations (J2 and beyond move a relative orbit's
//!   shape by parts in 10³ over a day): an estimate, documented.

use super::closest::{hermite, PathSample, EIGHTHS};
use super::setup::build;
use super::SimError;
use crate::actuators::thrusters::{ThrusterSet, Thrusters};
use crate::astro::constants::R_EARTH;
use crate::astro::propagation::propagate_two_body;
use crate::dynamics::formation::SpacecraftTruth;
use crate::env::gravity::EGM96_ZONALS;
use crate::gnc::control::{Design, LoopRates};
use crate::gnc::guidance::{Guidance, GuidanceError};
use crate::gnc::model::chief::{ChiefGravity, ChiefState};
use crate::gnc::{FlightSoftware, FlightSoftwareConfig, FswError};
use crate::scenario::{Deputy, GravityModel, Scenario, ScenarioError};
use crate::sensors::{IdealSensors, Sensors};
use std::sync::atomic::{AtomicBool, Ordering};

/// Above this fraction of the Nyquist rate π/P the run is warned about.
pub const WARN_FRACTION: f64 = 0.25;
/// Above this fraction of π/P (|λ|P > 2) the run is refused unless
/// `allow_fast_loop`, as it is when the sampled loop is unstable.
pub const REFUSE_FRACTION: f64 = 2.0 / std::f64::consts::PI;
/// Above this estimated size of `trajectory.csv`, bytes, the run is warned
/// about; a value takes at most [`BYTES_PER_VALUE`] (`-1.2345678901234567e-123,`).
pub const TRAJECTORY_WARN_BYTES: f64 = 1e9;
pub const BYTES_PER_VALUE: f64 = 25.0;
/// The relative difference from which the loop on the flight software's own
/// model is reported beside the loop on the truth's plant.
pub const MODEL_DIFFERENCE: f64 = 1e-3;
/// At most this many samples of a target path per orbit of the chief (and
/// not more than one per tick).
pub const KEEP_OUT_SAMPLES_PER_ORBIT: f64 = 500.0;
/// The J2-free targets' propagation step for the keep-out check, s.
pub const KEEP_OUT_STEP_S: f64 = 10.0;
/// The check's budget: samples, and RK4 steps of the J2-free targets.
pub const KEEP_OUT_MAX_SAMPLES: u64 = 2_000_000;
pub const KEEP_OUT_MAX_PROPAGATION_STEPS: u64 = 10_000_000;

/// One deputy's loop against its control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopCheck {
    /// The rates of the initial gain on the truth's plant (`None`: no gain
    /// could be designed).
    pub rates: Option<LoopRates>,
    /// The rates of the same gain on the flight software's own model of the
    /// plant, when that differs from the truth's (mass, inertia, μ, J2,
    /// actuation).
    pub model_rates: Option<LoopRates>,
    pub period_s: f64,
}

impl LoopCheck {
    /// Fastest |λ|·P/π.
    pub fn fraction_of_nyquist(&self) -> Option<f64> {
        self.rates.map(|r| r.fastest * self.period_s / std::f64::consts::PI)
    }

    /// One line: the initial loop's rates against the tick.
    pub fn describe(&self) -> String {
        let (Some(r), Some(fraction)) = (self.rates, self.fraction_of_nyquist()) else {
            return "no gain could be designed at the initial state".to_string();
        };
        let mut text = format!(
            "initial loop: fastest mode {:.3} rad/s (attitude {:.3}, translation {:.3}), {:.1}% of the Nyquist rate for control_period_s = {} s, sampled-loop radius {:.3}",
            r.fastest,
            r.attitude,
            r.translation,
            100.0 * fraction,
            self.period_s,
            r.sampled_radius
        );
        if let Some(m) = self.model_rates {
            text.push_str(&format!(
                " (on the truth's plant; {:.3} rad/s on the flight software's own model)",
                m.fastest
            ));
        }
        text
    }

    /// The likely reason of a divergence seen in `loop_name` (`"attitude"`
    /// or `"translation"`).
    pub fn explain_divergence(&self, loop_name: &str) -> String {
        let Some(rates) = self.rates else {
            return "no gain could be designed at the initial state (see the flight software's events)".to_string();
        };
        let own = if loop_name == "attitude" { rates.attitude } else { rates.translation };
        let fraction = rates.fastest * self.period_s / std::f64::consts::PI;
        if fraction > WARN_FRACTION || rates.sampled_radius.is_nan() || rates.sampled_radius >= 1.0 {
            format!(
                "the {loop_name} loop (about {own:.3} rad/s estimated at the start; fastest mode {:.3} rad/s, {:.0}% of the Nyquist rate π/P; sampled-loop radius {:.3}) is too fast for the {} s control period",
                rates.fastest,
                100.0 * fraction,
                rates.sampled_radius,
                self.period_s
            )
        } else {
            format!(
                "the {loop_name} loop was estimated at {own:.3} rad/s at the start, slow against the {} s control period ({:.1}% of the Nyquist rate): a nonlinear instability from the initial state, a target out of reach of the actuators, or an unmodelled force",
                self.period_s,
                100.0 * fraction
            )
        }
    }
}

/// What the checks found that does not stop the run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Preflight {
    /// Per spacecraft (chief first): its loop check, for the controlled ones.
    pub loops: Vec<Option<LoopCheck>>,
    /// Warnings, one line each.
    pub warnings: Vec<String>,
}

/// Run every check on `scenario`.
pub fn preflight(scenario: &Scenario) -> Result<Preflight, SimError> {
    preflight_with(scenario, None)
}

/// [`preflight`], stopped with [`SimError::Interrupted`] when `interrupt`
/// is raised (Ctrl-C during a long check).
pub fn preflight_with(scenario: &Scenario, interrupt: Option<&AtomicBool>) -> Result<Preflight, SimError> {
    let (_, y) = build(scenario)?;
    let chief = SpacecraftTruth::read(&y, 0);
    let mut out = Preflight { loops: vec![None], warnings: Vec::new() };
    let source = &scenario.source;
    let source_name = source.as_str();
    // The probes' guidance, started at t = 0, for the keep-out check.
    let mut started = Vec::new();
    let mut measurements = Vec::new();
    for (index, deputy) in scenario.deputies.iter().enumerate() {
        let Some(control) = &deputy.control else {
            out.loops.push(None);
            continue;
        };
        let key = format!("deputy[{index}].control");
        let config = &control.flight_software;
        let fsw = FlightSoftware::new(config)
            .map_err(|source| SimError::FlightSoftwareSetup { deputy: deputy.name.clone(), source })?;
        IdealSensors.sample(0.0, &chief, &SpacecraftTruth::read(&y, index + 1), &mut measurements);
        let probe = fsw.probe(0.0, &measurements).map_err(|source| match &source {
            FswError::Guidance { source: g, .. } => SimError::Scenario(ScenarioError::new(
                source_name,
                guidance_key(index, g),
                format!("the target cannot be evaluated at the initial state: {g}"),
            )),
            _ => SimError::FlightSoftware { deputy: deputy.name.clone(), source },
        })?;
        let model_rates = probe.loop_rates();
        // The same gain on the truth's plant: what the loop will be.
        let twin = truth_twin(scenario, deputy, config);
        let (rates, model_rates) = if twin == *config {
            (model_rates, None)
        } else {
            let truth_rates = probe.latest_gain().and_then(|k| {
                let twin = FlightSoftware::new(&twin).ok()?.probe(0.0, &measurements).ok()?;
                twin.loop_rates_with(k)
            });
            if truth_rates.is_none() && model_rates.is_some() {
                out.warnings.push(format!(
                    "{}: the gain could not be closed on the truth's plant: the bandwidth check is on the flight software's own model",
                    deputy.name
                ));
                (model_rates, None)
            } else {
                // Reported apart only when the two differ to the eye (a
                // model differing in μ or J2 alone moves the rates by parts
                // in 10⁶).
                let differ = match (truth_rates, model_rates) {
                    (Some(t), Some(m)) => {
                        (t.fastest - m.fastest).abs() > MODEL_DIFFERENCE * t.fastest
                            || (t.sampled_radius - m.sampled_radius).abs() > MODEL_DIFFERENCE
                    }
                    _ => true,
                };
                (truth_rates, model_rates.filter(|_| differ))
            }
        };
        if let Some(set) = deputy.actuators.thrusters() {
            authority_warning(&deputy.name, set, probe.command().inputs.as_slice(), &mut out.warnings);
        }
        started.push(probe.guidance().clone());
        let check = LoopCheck { rates, model_rates, period_s: config.period_s };
        if let (Some(r), Some(fraction)) = (rates, check.fraction_of_nyquist()) {
            let mut described = format!(
                "the closed loop at the initial state has its fastest mode at {:.3} rad/s (attitude loop {:.3}, translation loop {:.3} rad/s): {:.1}% of the Nyquist rate π/P = {:.3} rad/s for control_period_s = {} s; sampled every {} s it has a spectral radius of {:.3}",
                r.fastest,
                r.attitude,
                r.translation,
                100.0 * fraction,
                std::f64::consts::PI / config.period_s,
                config.period_s,
                config.period_s,
                r.sampled_radius
            );
            if let Some(m) = model_rates {
                described.push_str(&format!(
                    " (on the truth's plant; on the flight software's own model of it, [deputy.control.model] and its actuation, the fastest mode is at {:.3} rad/s, radius {:.3})",
                    m.fastest, m.sampled_radius
                ));
            }
            let unstable = r.sampled_radius.is_nan() || r.sampled_radius >= 1.0;
            let refused = fraction > REFUSE_FRACTION || unstable;
            if refused && !control.allow_fast_loop {
                let why = if unstable {
                    "the sampled loop is unstable (radius ≥ 1): it would diverge".to_string()
                } else {
                    format!("above the {:.0}% that no damping keeps stable", 100.0 * REFUSE_FRACTION)
                };
                return Err(SimError::Scenario(ScenarioError::new(
                    source,
                    format!("{key}.weights"),
                    format!(
                        "{described}: {why}. Slow the {} loop (larger sizes in [deputy.control.weights]) or shorten control_period_s, or set {key}.allow_fast_loop = true to run it anyway",
                        r.fastest_loop()
                    ),
                )));
            }
            if fraction > WARN_FRACTION || refused {
                out.warnings.push(format!(
                    "{}: {described}, above the {:.0}% advised{}",
                    deputy.name,
                    100.0 * WARN_FRACTION,
                    if refused { " (allow_fast_loop = true: run anyway)" } else { "" }
                ));
            }
        } else {
            out.warnings.push(format!(
                "{}: no gain could be designed at the initial state: the bandwidth check was not made",
                deputy.name
            ));
        }
        out.loops.push(Some(check));
    }
    target_paths(scenario, &chief, started, interrupt, &mut out)?;
    settings_warnings(scenario, &mut out.warnings);
    Ok(out)
}

/// A first command beyond this many times the thrusters' authority is
/// warned about.
pub const OVERDRIVE_WARNING: f64 = 10.0;

/// The warning for a loop whose first command is far beyond its thrusters'
/// authority (`inputs`, the probe's first command).
fn authority_warning(name: &str, set: &ThrusterSet, inputs: &[f64], warnings: &mut Vec<String>) {
    let Ok(mut thrusters) = Thrusters::new(set.clone()) else { return };
    let ratio = thrusters.overdrive(inputs);
    if ratio > OVERDRIVE_WARNING {
        warnings.push(format!(
            "{name}: the first command asks {ratio:.0} times what the thrusters can give ({} × {}, duty cycle {}): the run starts saturated, the whole command scaled down with its direction kept, and a loop tuned beyond its authority can leave too little for the position and drift away; size [deputy.control.weights] for the authority (user guide, \"Weights for the authority\")",
            set.thrusters.len(),
            set.preset,
            set.duty_cycle
        ));
    }
}

/// The sample times: `k·step` up to `end`, merged in order with the events
/// (each also flagged: a target may jump there, so it is not interpolated
/// across), generated as they are needed.
fn sample_times(step: f64, end: f64, mut events: Vec<f64>) -> impl Iterator<Item = (f64, bool)> {
    events.retain(|t| *t <= end);
    events.sort_by(f64::total_cmp);
    events.dedup();
    let samples = (end / step).ceil() as u64;
    let mut regular = (0..=samples).map(move |k| (k as f64 * step).min(end)).peekable();
    let mut events = events.into_iter().peekable();
    std::iter::from_fn(move || match (regular.peek().copied(), events.peek().copied()) {
        (None, None) => None,
        (Some(r), Some(e)) if e <= r => {
            events.next();
            if e == r {
                regular.next();
            }
            Some((e, true))
        }
        (Some(r), _) => {
            regular.next();
            Some((r, false))
        }
        (None, Some(e)) => {
            events.next();
            Some((e, true))
        }
    })
}

/// `guidance`: each controlled deputy's, in order, started at t = 0.
/// `config` with its model of the plant replaced by the truth's, as far as
/// the model's family can express it: μ of the truth's gravity and its J2
/// (the higher zonals left out), the deputy's mass and inertia, its
/// hardware's actuation.
fn truth_twin(scenario: &Scenario, deputy: &Deputy, config: &FlightSoftwareConfig) -> FlightSoftwareConfig {
    let mut twin = config.clone();
    twin.constants.mu_m3_s2 = scenario.gravity.mu();
    twin.constants.gravity = match scenario.gravity {
        GravityModel::PointMass => ChiefGravity::Keplerian,
        GravityModel::Zonal { .. } => ChiefGravity::J2 { j2: EGM96_ZONALS[0], radius: R_EARTH },
        GravityModel::Harmonics { field, .. } => {
            let c = field.coefficients();
            ChiefGravity::J2 { j2: -c.c(2, 0) * 5f64.sqrt(), radius: c.radius }
        }
    };
    twin.constants.mass_kg = deputy.spacecraft.mass_kg;
    twin.constants.inertia_kg_m2 = deputy.spacecraft.inertia_kg_m2;
    twin.actuation = deputy.actuation.clone();
    twin
}

/// The scenario key of a guidance error of deputy `index`.
fn guidance_key(index: usize, e: &GuidanceError) -> String {
    match e {
        GuidanceError::RelativeOrbit(_) => format!("deputy[{index}].guidance.translation"),
        GuidanceError::Attitude(_) => format!("deputy[{index}].guidance.attitude"),
        _ => format!("deputy[{index}].guidance"),
    }
}

/// Settings that do not stop a run but do not do what their writer likely
/// meant: warnings.
fn settings_warnings(scenario: &Scenario, warnings: &mut Vec<String>) {
    let duration = scenario.duration_s;
    let rows = (duration / scenario.output_interval_s).ceil() + 1.0;
    let columns = super::trajectory::header(&vec![String::new(); scenario.deputies.len()]).len() as f64;
    let bytes = rows * columns * BYTES_PER_VALUE;
    if bytes > TRAJECTORY_WARN_BYTES {
        warnings.push(format!(
            "trajectory.csv will take about {:.1} GB ({rows:.0} rows of {columns:.0} columns): a longer output_interval_s writes less",
            bytes / 1e9
        ));
    }
    for d in &scenario.deputies {
        let Some(control) = &d.control else { continue };
        let config = &control.flight_software;
        if control.metrics.settling_time_s >= duration {
            warnings.push(format!(
                "{}: settling_time_s = {} s is not before the end of the run ({duration} s): no error statistics (NaN)",
                d.name, control.metrics.settling_time_s
            ));
        }
        if config.period_s >= duration {
            warnings.push(format!(
                "{}: control_period_s = {} s is not shorter than the run ({duration} s): one tick, at t = 0",
                d.name, config.period_s
            ));
        }
        if config.controller.design == Design::Lqr && config.controller.update_every != 1 {
            warnings.push(format!(
                "{}: update_every = {} has no effect with design = \"lqr\" (one constant gain)",
                d.name, config.controller.update_every
            ));
        }
        for e in config.guidance.events().iter().filter(|e| e.time_s > duration) {
            warnings.push(format!(
                "{}: {} at t = {} s, after the end of the run ({duration} s)",
                d.name,
                e.what.describe(),
                e.time_s
            ));
        }
    }
}

/// The target paths (module documentation): each evaluated whole (attitude
/// too) at every sample, within `safety.max_range_m` of the chief, and
/// against the keep-out radius.
fn target_paths(
    scenario: &Scenario,
    chief: &SpacecraftTruth,
    mut guidance: Vec<Guidance>,
    interrupt: Option<&AtomicBool>,
    out: &mut Preflight,
) -> Result<(), SimError> {
    let radius = scenario.safety.keep_out_radius_m;
    let controlled: Vec<(usize, &str, &FlightSoftwareConfig)> = scenario
        .deputies
        .iter()
        .enumerate()
        .filter_map(|(i, d)| d.control.as_ref().map(|c| (i, d.name.as_str(), &c.flight_software)))
        .collect();
    if controlled.is_empty() {
        return Ok(());
    }
    for g in &mut guidance {
        g.set_propagation_step(KEEP_OUT_STEP_S);
    }
    let duration = scenario.duration_s;
    let a = scenario.chief.elements.p / (1.0 - scenario.chief.elements.e.powi(2));
    let mu = controlled[0].2.constants.mu_m3_s2;
    let period = 2.0 * std::f64::consts::PI * (a.powi(3) / mu).sqrt();
    // The budget: J2-free targets propagate the whole span in steps of
    // KEEP_OUT_STEP_S, every target is sampled; a longer span is checked in
    // part, and said so.
    let has_j2_free = controlled.iter().any(|(_, _, c)| c.guidance.has_propagated_target());
    let mut end = duration.min(KEEP_OUT_MAX_SAMPLES as f64 * period / KEEP_OUT_SAMPLES_PER_ORBIT);
    if has_j2_free {
        end = end.min(KEEP_OUT_MAX_PROPAGATION_STEPS as f64 * KEEP_OUT_STEP_S);
    }
    if end < duration {
        out.warnings.push(format!(
            "the keep-out of the target paths was checked over the first {end:.0} s of the {duration:.0} s run (the check's budget)"
        ));
    }
    let step = scenario.control_period_s.max(period / KEEP_OUT_SAMPLES_PER_ORBIT).min(end.max(f64::MIN_POSITIVE));
    let events: Vec<f64> =
        controlled.iter().flat_map(|(_, _, c)| c.guidance.events().into_iter().map(|e| e.time_s)).collect();
    let mut previous: Vec<Option<PathSample>> = vec![None; controlled.len()];
    let mut current: Vec<PathSample> = Vec::with_capacity(controlled.len());
    let refuse = |key: String, detail: String| SimError::Scenario(ScenarioError::new(&scenario.source, key, detail));
    let translation = |index: usize| format!("deputy[{index}].guidance.translation");
    let max_range = scenario.safety.max_range_m;
    for (count, (t, at_event)) in sample_times(step, end, events).enumerate() {
        if count % 1024 == 0 && interrupt.is_some_and(|f| f.load(Ordering::Relaxed)) {
            return Err(SimError::Interrupted);
        }
        current.clear();
        for ((index, name, config), g) in controlled.iter().zip(guidance.iter_mut()) {
            let mu = config.constants.mu_m3_s2;
            let Ok((r, v)) = propagate_two_body(mu, &chief.position, &chief.velocity, t) else {
                out.warnings.push(format!(
                    "{name}: the chief could not be propagated to t = {t:.1} s: the keep-out of the target path was checked up to there"
                ));
                return Ok(());
            };
            let chief_t = ChiefState { mu, position: r, velocity: v, gravity: config.constants.gravity };
            let Some(view) = chief_t.view() else {
                out.warnings.push(format!(
                    "{name}: the chief's propagated state has no Hill frame at t = {t:.1} s: the target path was checked up to there"
                ));
                return Ok(());
            };
            let target = g.evaluate(t, &view).map_err(|e| {
                refuse(guidance_key(*index, &e), format!("the target cannot be evaluated at t = {t:.1} s: {e}"))
            })?;
            let range = target.position.norm();
            if range > max_range {
                return Err(refuse(
                    translation(*index),
                    format!(
                        "the target is {range:.3} m from the chief at t = {t:.1} s, beyond safety.max_range_m = {max_range} m: the run would stop there"
                    ),
                ));
            }
            current.push(PathSample { t, position: target.position, velocity: target.velocity });
        }
        // The closest approach on the segment since the last sample (by
        // interpolation, not across an event where a target may jump).
        let fractions: &[f64] = if at_event { &[1.0] } else { &EIGHTHS };
        for &f in fractions {
            let at = |k: usize| match previous[k] {
                Some(p) if f < 1.0 => hermite(&p, &current[k], f),
                _ => current[k].position,
            };
            let when = previous[0].map_or(t, |p| p.t + f * (t - p.t));
            for a in 0..controlled.len() {
                let range = at(a).norm();
                if range < radius {
                    return Err(refuse(
                        translation(controlled[a].0),
                        format!(
                            "the target passes {range:.3} m from the chief at t = {when:.1} s, inside safety.keep_out_radius_m = {radius} m (a relative orbit whose along-track excursion reaches the chief?)"
                        ),
                    ));
                }
                for b in (a + 1)..controlled.len() {
                    let range = (at(a) - at(b)).norm();
                    if range < radius {
                        return Err(refuse(
                            translation(controlled[b].0),
                            format!(
                                "its target passes {range:.3} m from {}'s target at t = {when:.1} s, inside safety.keep_out_radius_m = {radius} m",
                                controlled[a].1
                            ),
                        ));
                    }
                }
            }
        }
        for (slot, sample) in previous.iter_mut().zip(&current) {
            *slot = Some(*sample);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sample times merge the events in order, flagged, without
    /// listing ahead.
    #[test]
    fn sample_times_merge_the_events() {
        let times: Vec<(f64, bool)> = sample_times(2.0, 7.0, vec![3.0, 4.0, 9.0]).collect();
        assert_eq!(times, vec![(0.0, false), (2.0, false), (3.0, true), (4.0, true), (6.0, false), (7.0, false)]);
        assert_eq!(sample_times(1e-3, 1e12, vec![]).take(3).count(), 3);
    }
}
