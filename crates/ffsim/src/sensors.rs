//! Sensors (simulation side, DESIGN §2): they read the truth and give the
//! flight software [`Measurement`]s, its only view of the world.
//!
//! Today [`IdealSensors`]: every quantity the flight software needs, copied
//! from the truth at the tick — perfect knowledge, made explicit. A run's
//! summary says so (`"knowledge": "ideal"`). Noise, bias, misalignment and
//! rates come with the sensors issue, behind the same trait.

use crate::dynamics::formation::SpacecraftTruth;
use crate::gnc::measurement::Measurement;
use std::fmt::Debug;

/// A deputy's sensor suite.
pub trait Sensors: Debug + Send {
    /// What the summary says of the knowledge these sensors give.
    fn knowledge(&self) -> &'static str;

    /// Replace `out` with the measurements at `time_s` of `deputy` (its
    /// state relative to the chief, ECI axes) flying with `chief`.
    fn sample(&mut self, time_s: f64, chief: &SpacecraftTruth, deputy: &SpacecraftTruth, out: &mut Vec<Measurement>);
}

/// The truth copied: chief orbit, relative position and velocity, attitude
/// and angular rate, exact.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct IdealSensors;

impl Sensors for IdealSensors {
    fn knowledge(&self) -> &'static str {
        "ideal"
    }

    fn sample(&mut self, time_s: f64, chief: &SpacecraftTruth, deputy: &SpacecraftTruth, out: &mut Vec<Measurement>) {
        let _ = time_s;
        out.clear();
        out.push(Measurement::ChiefOrbit { position_eci: chief.position, velocity_eci: chief.velocity });
        out.push(Measurement::RelativePosition { position_eci: deputy.position });
        out.push(Measurement::RelativeVelocity { velocity_eci: deputy.velocity });
        out.push(Measurement::Attitude { body_from_eci: deputy.attitude });
        out.push(Measurement::AngularRate { body: deputy.angular_velocity_body });
    }
}
