//! Checks made before a run starts, on the models built from the scenario
//! (DESIGN §2): what a file alone cannot show.
//!
//! - **Bandwidth.** Each controlled deputy's flight software designs its gain
//!   at the initial state (on a copy, from ideal measurements of the initial
//!   truth), and the fastest mode of the closed loop `A − BK` is compared
//!   with the control period P ([`crate::gnc::control::bandwidth`]): with
//!   the command held over P, a mode of |λ| turns by |λ|P per tick, against
//!   the Nyquist limit π. The sampled loop diverges somewhere between 0.32
//!   and 0.64 of the Nyquist rate π/P, depending on the damping; so the run
//!   is warned about above [`WARN_FRACTION`] (a critically damped loop is
//!   then within 21 % of its limit), and refused — unless the scenario says
//!   `allow_fast_loop = true` — above [`REFUSE_FRACTION`] (no damping keeps
//!   it stable) or when the sampled loop linearised at the initial state is
//!   unstable (the spectral radius of Φ − ΓK at least 1). The limits were
//!   measured on the sample mission's loop: `docs/validation.md`.
//! - **Keep-out of the targets.** Each target path is sampled over the run
//!   (at most one sample per tick and [`KEEP_OUT_SAMPLES_PER_ORBIT`] per
//!   orbit, evenly spaced, and at the guidance events; a J2-free target
//!   propagated in steps of [`KEEP_OUT_STEP_S`]) about a two-body
//!   propagation of the initial chief (the flight software's μ): a target within
//!   `safety.keep_out_radius_m` of the chief, or of another deputy's target,
//!   is refused with its time and range — a relative orbit whose along-track
//!   excursion reaches the chief is a common mistake. The propagation leaves
//!   out the truth's perturbations (J2 and beyond move a relative orbit's
//!   shape by parts in 10³ over a day): an estimate, documented.

use super::setup::build;
use super::SimError;
use crate::astro::propagation::propagate_two_body;
use crate::dynamics::formation::SpacecraftTruth;
use crate::gnc::control::LoopRates;
use crate::gnc::guidance::Guidance;
use crate::gnc::model::chief::ChiefState;
use crate::gnc::{FlightSoftware, FlightSoftwareConfig};
use crate::scenario::{Scenario, ScenarioError};
use crate::sensors::{IdealSensors, Sensors};

/// Above this fraction of the Nyquist rate π/P the run is warned about.
pub const WARN_FRACTION: f64 = 0.25;
/// Above this fraction of π/P (|λ|P > 2) the run is refused unless
/// `allow_fast_loop`, as it is when the sampled loop is unstable.
pub const REFUSE_FRACTION: f64 = 2.0 / std::f64::consts::PI;
/// At most this many samples of a target path per orbit of the chief (and
/// not more than one per tick).
pub const KEEP_OUT_SAMPLES_PER_ORBIT: f64 = 500.0;
/// The J2-free targets' propagation step for the keep-out check, s (RK4 at
/// 10 s keeps a LEO relative orbit to micrometres over a day).
pub const KEEP_OUT_STEP_S: f64 = 10.0;

/// One deputy's loop against its control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopCheck {
    /// The rates of the initial gain (`None`: no gain could be designed).
    pub rates: Option<LoopRates>,
    pub period_s: f64,
}

impl LoopCheck {
    /// Fastest |λ|·P/π.
    pub fn fraction_of_nyquist(&self) -> Option<f64> {
        self.rates.map(|r| r.fastest * self.period_s / std::f64::consts::PI)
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
    let (_, y) = build(scenario)?;
    let chief = SpacecraftTruth::read(&y, 0);
    let mut out = Preflight { loops: vec![None], warnings: Vec::new() };
    let source = &scenario.source;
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
        let probe = fsw
            .probe(0.0, &measurements)
            .map_err(|source| SimError::FlightSoftware { deputy: deputy.name.clone(), source })?;
        let rates = probe.loop_rates();
        started.push(probe.guidance().clone());
        let check = LoopCheck { rates, period_s: config.period_s };
        if let (Some(r), Some(fraction)) = (rates, check.fraction_of_nyquist()) {
            let described = format!(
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
    keep_out(scenario, &chief, started, &mut out)?;
    Ok(out)
}

/// The target paths against the keep-out radius (module documentation).
/// `guidance`: each controlled deputy's, in order, started at t = 0.
fn keep_out(
    scenario: &Scenario,
    chief: &SpacecraftTruth,
    mut guidance: Vec<Guidance>,
    out: &mut Preflight,
) -> Result<(), SimError> {
    let radius = scenario.safety.keep_out_radius_m;
    let controlled: Vec<(usize, &str, &FlightSoftwareConfig)> = scenario
        .deputies
        .iter()
        .enumerate()
        .filter_map(|(i, d)| d.control.as_ref().map(|c| (i, d.name.as_str(), &c.flight_software)))
        .collect();
    if controlled.is_empty() || radius <= 0.0 {
        return Ok(());
    }
    for g in &mut guidance {
        g.set_propagation_step(KEEP_OUT_STEP_S);
    }
    let duration = scenario.duration_s;
    let ticks = (duration / scenario.control_period_s).ceil();
    let a = scenario.chief.elements.p / (1.0 - scenario.chief.elements.e.powi(2));
    let mu = controlled.first().map_or(crate::astro::constants::GM_EARTH, |(_, _, c)| c.constants.mu_m3_s2);
    let orbits = duration / (2.0 * std::f64::consts::PI * (a.powi(3) / mu).sqrt());
    let samples = ticks.min((orbits * KEEP_OUT_SAMPLES_PER_ORBIT).ceil()).clamp(1.0, 1e7) as usize;
    let step = duration / samples as f64;
    let mut times: Vec<f64> = (0..=samples).map(|k| (k as f64 * step).min(duration)).collect();
    for (_, _, c) in &controlled {
        times.extend(c.guidance.events().iter().map(|e| e.time_s).filter(|t| *t <= duration));
    }
    times.sort_by(f64::total_cmp);
    times.dedup();
    let mut positions = vec![nalgebra::Vector3::zeros(); controlled.len()];
    for t in times {
        for (k, ((index, name, config), g)) in controlled.iter().zip(guidance.iter_mut()).enumerate() {
            let mu = config.constants.mu_m3_s2;
            let Ok((r, v)) = propagate_two_body(mu, &chief.position, &chief.velocity, t) else {
                out.warnings.push(format!(
                    "{name}: the chief could not be propagated to t = {t:.1} s: the keep-out of the target path was checked up to there"
                ));
                return Ok(());
            };
            let chief_t = ChiefState { mu, position: r, velocity: v, gravity: config.constants.gravity };
            let target = match g.translation(t, &chief_t) {
                Ok(target) => target,
                Err(e) => {
                    return Err(SimError::Scenario(ScenarioError::new(
                        &scenario.source,
                        format!("deputy[{index}].guidance.translation"),
                        format!("the target cannot be evaluated at t = {t:.1} s: {e}"),
                    )))
                }
            };
            let range = target.position.norm();
            if range < radius {
                return Err(SimError::Scenario(ScenarioError::new(
                    &scenario.source,
                    format!("deputy[{index}].guidance.translation"),
                    format!(
                        "the target passes {range:.3} m from the chief at t = {t:.1} s, inside safety.keep_out_radius_m = {radius} m (a relative orbit whose along-track excursion reaches the chief?)"
                    ),
                )));
            }
            positions[k] = target.position;
        }
        for a in 0..controlled.len() {
            for b in (a + 1)..controlled.len() {
                let range = (positions[a] - positions[b]).norm();
                if range < radius {
                    return Err(SimError::Scenario(ScenarioError::new(
                        &scenario.source,
                        format!("deputy[{}].guidance.translation", controlled[b].0),
                        format!(
                            "its target passes {range:.3} m from {}'s target at t = {t:.1} s, inside safety.keep_out_radius_m = {radius} m",
                            controlled[a].1
                        ),
                    )));
                }
            }
        }
    }
    Ok(())
}
