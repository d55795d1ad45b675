//! Actuators (simulation side, DESIGN §2): from the flight software's
//! [`Command`] to the wrench the hardware applies to the truth over the
//! control period — a [`Schedule`] of constant segments whose starts after
//! the first are switching edges, integration boundaries of the runner (none
//! for ideal actuators; the pulsed thrusters of the thruster issue fill
//! them).
//!
//! Two kinds:
//! - [`IdealActuators`]: the commanded inputs act exactly through the
//!   hardware's geometry ([`ActuationModel`]: F = D u, τ = G u, body axes),
//!   held for the whole period, no saturation, no dynamics, no noise, no
//!   propellant (`"actuation": "ideal"` in the summary);
//! - [`thrusters::Thrusters`]: body-fixed one-way thrusters with their
//!   saturation, minimum thrust, lag, noise, resolution, static errors,
//!   duty cycle and pulse modulation, and their propellant
//!   (`"actuation": "thrusters"`).

pub mod allocation;
pub mod layout;
pub mod modulation;
pub mod thruster;
pub mod thrusters;
pub mod usage;

use crate::gnc::command::Command;
use crate::gnc::model::ActuationModel;
use nalgebra::Vector3;
use std::fmt::Debug;
use usage::ThrusterUsage;

/// One constant piece of a schedule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// When it starts, s since the epoch.
    pub start_s: f64,
    /// Body force, N, and torque, N·m.
    pub force_body: Vector3<f64>,
    pub torque_body: Vector3<f64>,
    /// The spacecraft's mass rate, kg/s (≤ 0: propellant spent).
    pub mass_rate_kg_s: f64,
}

/// The wrench over one control period: segments in time order, the first
/// starting at the tick; for thrusters, also each thruster's delivered
/// thrust and valve state in each segment.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Schedule {
    pub segments: Vec<Segment>,
    /// Thrusters per segment in `thrusts` and `open` (0: not thrusters).
    pub thrusters: usize,
    /// Delivered thrust of thruster i in segment s at `s * thrusters + i`, N.
    pub thrusts: Vec<f64>,
    /// Whether its valve is open (it is commanded on) there.
    pub open: Vec<bool>,
    /// The propellant of the firing commanded (nominal thrusts and
    /// on-times, before lag, noise and hardware errors), kg: what the
    /// flight software counts for its own mass.
    pub commanded_propellant_kg: f64,
}

impl Schedule {
    /// Empty it for a new period of `thrusters` thrusters.
    pub fn clear(&mut self, thrusters: usize) {
        self.segments.clear();
        self.thrusts.clear();
        self.open.clear();
        self.thrusters = thrusters;
        self.commanded_propellant_kg = 0.0;
    }
}

/// A deputy's actuators.
pub trait Actuators: Debug + Send {
    /// What the summary says of the actuation.
    fn actuation(&self) -> &'static str;

    /// Replace `out` with the wrench produced for `command` from its tick
    /// over `period_s`.
    fn schedule(&mut self, command: &Command, period_s: f64, out: &mut Schedule);

    /// The propellant spent so far by the truth, kg, told before each
    /// schedule (a moving centre of mass; nothing for ideal actuators).
    fn spent(&mut self, propellant_kg: f64) {
        let _ = propellant_kg;
    }

    /// Count segment `segment` of `schedule` as flown for `duration_s` from
    /// a mass of `mass_kg` (the thruster use of the run).
    fn record(&mut self, schedule: &Schedule, segment: usize, duration_s: f64, mass_kg: f64) {
        let _ = (schedule, segment, duration_s, mass_kg);
    }

    /// The thruster use so far (none for ideal actuators).
    fn usage(&self) -> Option<&ThrusterUsage> {
        None
    }
}

/// Inputs applied exactly through the hardware's geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct IdealActuators {
    geometry: ActuationModel,
}

impl IdealActuators {
    pub fn new(geometry: ActuationModel) -> Self {
        Self { geometry }
    }
}

impl Actuators for IdealActuators {
    fn actuation(&self) -> &'static str {
        "ideal"
    }

    fn schedule(&mut self, command: &Command, period_s: f64, out: &mut Schedule) {
        let _ = period_s;
        let (force_body, torque_body) = self.geometry.wrench(command.inputs.as_slice());
        out.clear(0);
        out.segments.push(Segment { start_s: command.time_s, force_body, torque_body, mass_rate_kg_s: 0.0 });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

    #[test]
    fn ideal_actuators_apply_the_command_for_the_period() {
        let mut a = IdealActuators::new(ActuationModel::ideal_wrench());
        let command = Command { time_s: 3.0, inputs: DVector::from_row_slice(&[1.0, 2.0, 3.0, 0.1, 0.2, 0.3]) };
        let mut schedule = Schedule::default();
        a.schedule(&command, 1.0, &mut schedule);
        assert_eq!(
            schedule.segments,
            vec![Segment {
                start_s: 3.0,
                force_body: Vector3::new(1.0, 2.0, 3.0),
                torque_body: Vector3::new(0.1, 0.2, 0.3),
                mass_rate_kg_s: 0.0,
            }]
        );
    }
}
