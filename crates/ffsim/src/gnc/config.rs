//! The flight software's configuration: everything it knows before the
//! first tick. Its constants are its own (DESIGN §2): a scenario gives them,
//! defaulting to the truth's values, and may set them apart from the truth to
//! study model mismatch (`[deputy.control.model]`, user guide).

use super::control::SdreSettings;
use super::guidance::GuidanceConfig;
use super::model::{ActuationModel, ChiefGravity, SdcOptions};
use nalgebra::Matrix3;

/// The physical constants the flight software assumes.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelConstants {
    /// The Earth's gravitational parameter, m³/s².
    pub mu_m3_s2: f64,
    /// The field of the chief's motion: two-body, or two-body + J2 (with its
    /// J2 and reference radius).
    pub gravity: ChiefGravity,
    /// The deputy's mass, kg.
    pub mass_kg: f64,
    /// The deputy's inertia about its centre of mass, body axes, kg·m².
    pub inertia_kg_m2: Matrix3<f64>,
    /// Whether it models the gravity-gradient torque (in its feed-forward).
    pub gravity_gradient: bool,
}

/// One deputy's flight software.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightSoftwareConfig {
    pub constants: ModelConstants,
    /// How its inputs act on the body (its model of the actuators).
    pub actuation: ActuationModel,
    /// Its targets.
    pub guidance: GuidanceConfig,
    /// The SDC forms and integral states.
    pub sdc: SdcOptions,
    /// The controller.
    pub controller: SdreSettings,
    /// The tick period, s.
    pub period_s: f64,
}
