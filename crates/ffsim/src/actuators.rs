//! Actuators (simulation side, DESIGN §2): from the flight software's
//! [`Command`] to the wrench the hardware applies to the truth over the
//! control period — a [`Schedule`] of constant segments whose starts after
//! the first are switching edges, integration boundaries of the runner (none
//! for ideal actuators; the pulsed thrusters of the thruster issue fill
//! them).
//!
//! Today [`IdealActuators`]: the commanded inputs act exactly through the
//! hardware's geometry ([`ActuationModel`]: F = D u, τ = G u, body axes),
//! held for the whole period, no saturation, no dynamics, no noise. A run's
//! summary says so (`"actuation": "ideal"`).

use crate::gnc::command::Command;
use crate::gnc::model::ActuationModel;
use nalgebra::Vector3;
use std::fmt::Debug;

/// One constant piece of a schedule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// When it starts, s since the epoch.
    pub start_s: f64,
    /// Body force, N, and torque, N·m.
    pub force_body: Vector3<f64>,
    pub torque_body: Vector3<f64>,
}

/// The wrench over one control period: segments in time order, the first
/// starting at the tick.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Schedule {
    pub segments: Vec<Segment>,
}

/// A deputy's actuators.
pub trait Actuators: Debug + Send {
    /// What the summary says of the actuation.
    fn actuation(&self) -> &'static str;

    /// Replace `out` with the wrench produced for `command` from its tick
    /// over `period_s`.
    fn schedule(&mut self, command: &Command, period_s: f64, out: &mut Schedule);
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
        out.segments.clear();
        out.segments.push(Segment { start_s: command.time_s, force_body, torque_body });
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
                torque_body: Vector3::new(0.1, 0.2, 0.3)
            }]
        );
    }
}
