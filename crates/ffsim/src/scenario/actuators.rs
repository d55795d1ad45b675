//! Validation of `[deputy.actuators]` (and of the thruster model the flight
//! software assumes, `control.model.centre_of_mass_body_m`) into the
//! deputy's hardware and the input models of its truth and flight software.
//! Every rejection names the key, the value and what was expected.

use super::checker::Checker;
use super::schema::{ActuatorKind, ActuatorsSection, ControlModeName, LayoutName, ThrusterValues};
use super::ScenarioError;
use crate::actuators::allocation::missing_direction;
use crate::actuators::layout::{corners8, opposed_pairs, pair_actuation, pairs12, wrench_matrix, LayoutKind};
use crate::actuators::thruster::{Firing, Thruster, ThrusterModel, ThrusterPreset};
use crate::actuators::thrusters::{ControlMode, Tank, ThrusterSet};
use crate::gnc::model::ActuationModel;
use nalgebra::Vector3;

/// The largest custom set, thrusters.
pub const MAX_THRUSTERS: usize = 64;
/// The largest static misalignment accepted, deg (1σ).
pub const MAX_MISALIGNMENT_DEG: f64 = 10.0;
/// The largest scale-factor error accepted (1σ).
pub const MAX_SCALE_ERROR: f64 = 0.5;
/// The farthest centre of mass, tank or thruster from the layout origin
/// accepted, m.
pub const MAX_CENTRE_OF_MASS_M: f64 = 100.0;
/// The shortest firing window (duty cycle × control period) accepted, s.
pub const MIN_WINDOW_S: f64 = 1e-6;

/// A deputy's actuators.
#[derive(Debug, Clone, PartialEq)]
pub enum DeputyActuators {
    /// The commanded wrench exactly.
    Ideal,
    /// Thrusters.
    Thrusters(ThrusterSet),
}

impl DeputyActuators {
    /// Its thruster set, if any.
    pub fn thrusters(&self) -> Option<&ThrusterSet> {
        match self {
            Self::Ideal => None,
            Self::Thrusters(set) => Some(set),
        }
    }

    /// Whether the controller's inputs are thruster-pair levels (coupled).
    pub fn coupled(&self) -> bool {
        self.thrusters().is_some_and(|s| s.control == ControlMode::Coupled)
    }
}

/// The actuators validated, and the input models that follow.
pub(super) struct ActuatorSetup {
    pub actuators: DeputyActuators,
    /// How the inputs act on the truth (nominal directions, true centre of
    /// mass: the plant of the checks before the run).
    pub truth_actuation: ActuationModel,
    /// How the flight software believes they act (its centre of mass).
    pub model_actuation: ActuationModel,
}

/// `[deputy.actuators]` of deputy `key` (e.g. `deputy[0]`), with the
/// flight software's assumed centre of mass `model_com` (its key `model_key`).
pub(super) fn actuators(
    c: &Checker,
    key: &str,
    section: Option<&ActuatorsSection>,
    model_com: Option<&Vec<f64>>,
    period_s: f64,
    epoch_mass_kg: f64,
) -> Result<ActuatorSetup, ScenarioError> {
    let k = |field: &str| format!("{key}.actuators.{field}");
    let model_key = format!("{key}.control.model.centre_of_mass_body_m");
    let ideal = || ActuatorSetup {
        actuators: DeputyActuators::Ideal,
        truth_actuation: ActuationModel::ideal_wrench(),
        model_actuation: ActuationModel::ideal_wrench(),
    };
    let Some(a) = section.filter(|a| a.kind == ActuatorKind::Thrusters) else {
        if let Some(a) = section {
            refuse_thruster_keys(c, key, a)?;
        }
        if model_com.is_some() {
            return Err(c.error(&model_key, "applies only with [deputy.actuators] kind = \"thrusters\""));
        }
        return Ok(ideal());
    };
    let preset_name = a.preset.as_deref().ok_or_else(|| {
        c.error(&k("preset"), "missing: kind = \"thrusters\" needs a preset (feep, hall, cold_gas, hydrazine)")
    })?;
    let preset = ThrusterPreset::from_name(preset_name).ok_or_else(|| {
        c.error(
            &k("preset"),
            format!("unknown preset {preset_name:?}; expected one of feep, hall, cold_gas, hydrazine"),
        )
    })?;
    let duty_cycle = a.duty_cycle.unwrap_or(1.0);
    if !(duty_cycle > 0.0 && duty_cycle <= 1.0) {
        return Err(c.error(&k("duty_cycle"), format!("got {duty_cycle}, expected a fraction in (0, 1]")));
    }
    let window_s = duty_cycle * period_s;
    if window_s < MIN_WINDOW_S {
        return Err(c.error(
            &k("duty_cycle"),
            format!(
                "a firing window duty_cycle × control_period_s of {window_s:e} s, expected at least {MIN_WINDOW_S:e} s"
            ),
        ));
    }
    let base = model(c, &format!("{key}.actuators"), preset.model(), &a.values(), window_s)?;
    let layout = match a.layout {
        LayoutName::Pairs12 => LayoutKind::Pairs12,
        LayoutName::Corners8 => LayoutKind::Corners8,
        LayoutName::Custom => LayoutKind::Custom,
    };
    let thrusters = match layout {
        LayoutKind::Pairs12 | LayoutKind::Corners8 => {
            if !a.thrusters.is_empty() {
                return Err(c.error(
                    &k("thruster"),
                    format!("given with layout = \"{}\": only a custom layout lists its thrusters", layout.name()),
                ));
            }
            if layout == LayoutKind::Pairs12 {
                pairs12(base)
            } else {
                corners8(base)
            }
        }
        LayoutKind::Custom => {
            if a.thrusters.is_empty() || a.thrusters.len() > MAX_THRUSTERS {
                return Err(c.error(
                    &k("thruster"),
                    format!(
                        "{} thrusters listed, expected 1 to {MAX_THRUSTERS} [[deputy.actuators.thruster]] tables for layout = \"custom\"",
                        a.thrusters.len()
                    ),
                ));
            }
            let mut out = Vec::with_capacity(a.thrusters.len());
            for (i, t) in a.thrusters.iter().enumerate() {
                let tk = format!("{key}.actuators.thruster[{i}]");
                out.push(Thruster {
                    position_body_m: centre_of_mass(
                        c,
                        &format!("{tk}.position_body_m"),
                        Some(&t.position_body_m),
                        &Vector3::zeros(),
                    )?,
                    direction_body: c.direction(&format!("{tk}.direction_body"), &t.direction_body)?,
                    model: model(c, &tk, base, &t.values(), window_s)?,
                });
            }
            out
        }
    };
    let com = centre_of_mass(c, &k("centre_of_mass_body_m"), a.centre_of_mass_body_m.as_ref(), &Vector3::zeros())?;
    let model_com = centre_of_mass(c, &model_key, model_com, &com)?;
    let tank = match &a.tank_position_body_m {
        None => None,
        Some(v) => {
            Some(Tank { position_body_m: centre_of_mass(c, &k("tank_position_body_m"), Some(v), &com)?, epoch_mass_kg })
        }
    };
    if let Some(missing) = missing_direction(&wrench_matrix(&thrusters, &com)) {
        return Err(c.error(
            &k("layout"),
            format!(
                "the {} thrusters cannot produce {missing} about the centre of mass: their force and torque columns do not positively span all six axes",
                thrusters.len()
            ),
        ));
    }
    let control = match a.control {
        ControlModeName::Coupled => ControlMode::Coupled,
        ControlModeName::Allocated => ControlMode::Allocated,
    };
    let (truth_actuation, model_actuation) = match control {
        ControlMode::Coupled => {
            let pairs = opposed_pairs(&thrusters).map_err(|i| {
                c.error(
                    &k("control"),
                    format!("\"coupled\" needs opposed thruster pairs (one signed input each), and thruster {i} has no thruster pushing the opposite way; use control = \"allocated\""),
                )
            })?;
            let build = |com: &Vector3<f64>| {
                pair_actuation(&thrusters, &pairs, com)
                    .map_err(|e| c.error(&k("layout"), format!("the pair inputs: {e}")))
            };
            (build(&com)?, build(&model_com)?)
        }
        ControlMode::Allocated => (ActuationModel::ideal_wrench(), ActuationModel::ideal_wrench()),
    };
    let set = ThrusterSet {
        thrusters,
        centre_of_mass_body_m: com,
        model_centre_of_mass_body_m: model_com,
        tank,
        control,
        duty_cycle,
        schmitt_trigger: a.schmitt_trigger,
        seed: a.seed.unwrap_or(1),
        preset: preset.name(),
        layout,
    };
    Ok(ActuatorSetup { actuators: DeputyActuators::Thrusters(set), truth_actuation, model_actuation })
}

/// With `kind = "ideal"`, no thruster key.
fn refuse_thruster_keys(c: &Checker, key: &str, a: &ActuatorsSection) -> Result<(), ScenarioError> {
    let set_keys = [
        ("preset", a.preset.is_some()),
        ("duty_cycle", a.duty_cycle.is_some()),
        ("seed", a.seed.is_some()),
        ("centre_of_mass_body_m", a.centre_of_mass_body_m.is_some()),
        ("tank_position_body_m", a.tank_position_body_m.is_some()),
        ("thruster", !a.thrusters.is_empty()),
        ("schmitt_trigger", a.schmitt_trigger),
        ("layout", a.layout != LayoutName::default()),
        ("control", a.control != ControlModeName::default()),
    ];
    let given = set_keys.into_iter().find_map(|(name, given)| given.then_some(name)).or(a.values().first_given());
    match given {
        Some(field) => {
            Err(c.error(&format!("{key}.actuators.{field}"), "applies only to kind = \"thrusters\", not to \"ideal\""))
        }
        None => Ok(()),
    }
}

/// `base` with the overrides `v` of table `key`, checked; `window_s` the
/// firing window δP (a minimum on-time longer than it could never fire).
fn model(
    c: &Checker,
    key: &str,
    base: ThrusterModel,
    v: &ThrusterValues,
    window_s: f64,
) -> Result<ThrusterModel, ScenarioError> {
    let k = |field: &str| format!("{key}.{field}");
    let pick = |value: Option<f64>, default: f64| value.unwrap_or(default);
    let max = c.positive(&k("max_thrust_n"), pick(v.max_thrust_n, base.max_thrust_n), "a thrust in N")?;
    let min = c.non_negative(&k("min_thrust_n"), pick(v.min_thrust_n, base.min_thrust_n), "a thrust in N")?;
    if min >= max {
        return Err(c.error(&k("min_thrust_n"), format!("got {min} N, expected less than max_thrust_n = {max} N")));
    }
    let resolution =
        c.non_negative(&k("resolution_n"), pick(v.resolution_n, base.resolution_n), "a thrust step in N")?;
    if resolution > max {
        return Err(c.error(&k("resolution_n"), format!("got {resolution} N, expected at most max_thrust_n = {max} N")));
    }
    let min_on = c.non_negative(&k("min_on_time_s"), pick(v.min_on_time_s, base.min_on_time_s), "a time in s")?;
    if min_on > window_s {
        return Err(c.error(
            &k("min_on_time_s"),
            format!("got {min_on} s, longer than the firing window duty_cycle × control_period_s = {window_s} s: the thruster could never fire"),
        ));
    }
    Ok(ThrusterModel {
        firing: match v.pulsed {
            Some(true) => Firing::Pulsed,
            Some(false) => Firing::Throttled,
            None => base.firing,
        },
        max_thrust_n: max,
        min_thrust_n: min,
        isp_s: c.positive(&k("isp_s"), pick(v.isp_s, base.isp_s), "a specific impulse in s")?,
        time_constant_s: c.non_negative(
            &k("time_constant_s"),
            pick(v.time_constant_s, base.time_constant_s),
            "a time constant in s",
        )?,
        noise_n: c.non_negative(&k("noise_n"), pick(v.noise_n, base.noise_n), "a 1-sigma thrust noise in N")?,
        resolution_n: resolution,
        min_on_time_s: min_on,
        misalignment_deg: c.within(
            &k("misalignment_deg"),
            pick(v.misalignment_deg, base.misalignment_deg),
            0.0,
            MAX_MISALIGNMENT_DEG,
            "a 1-sigma misalignment in deg",
        )?,
        scale_error: c.within(
            &k("scale_error"),
            pick(v.scale_error, base.scale_error),
            0.0,
            MAX_SCALE_ERROR,
            "a 1-sigma scale-factor error",
        )?,
    })
}

/// A point at `key` within [`MAX_CENTRE_OF_MASS_M`] of the layout origin
/// (a centre of mass, a tank, a thruster), `default` if not given.
fn centre_of_mass(
    c: &Checker,
    key: &str,
    value: Option<&Vec<f64>>,
    default: &Vector3<f64>,
) -> Result<Vector3<f64>, ScenarioError> {
    let Some(v) = value else { return Ok(*default) };
    let com = c.vector(key, v)?;
    if com.amax() > MAX_CENTRE_OF_MASS_M || com.norm() > MAX_CENTRE_OF_MASS_M {
        return Err(c.error(
            key,
            format!("{:.3} m from the layout origin, expected at most {MAX_CENTRE_OF_MASS_M} m", com.norm()),
        ));
    }
    Ok(com)
}
