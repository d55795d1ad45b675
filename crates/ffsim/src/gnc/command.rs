//! What the flight software hands to the actuators at a tick: one level per
//! control input (DESIGN §2). Its width N is the flight software's actuation
//! model's ([`crate::gnc::model::actuation`]): for the ideal wrench the body
//! force (N) and torque (N·m), for thrusters one level each. The actuators
//! on the simulation side turn it into the wrench they actually produce.

use nalgebra::DVector;

/// The command of one tick, held until the next.
#[derive(Debug, Clone, PartialEq)]
pub struct Command {
    /// Time of the tick, s since the epoch.
    pub time_s: f64,
    /// The inputs u (N).
    pub inputs: DVector<f64>,
}

impl Command {
    /// A zero command of `inputs` inputs.
    pub fn zeros(inputs: usize) -> Self {
        Self { time_s: 0.0, inputs: DVector::zeros(inputs) }
    }
}
