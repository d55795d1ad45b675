//! What the flight software is given at a tick: measurements, never the
//! truth (DESIGN §2, "two sides never mix"). The sensors that produce them
//! live on the simulation side (`crate::sensors`); this is the message type
//! they share with the flight software, in the flight software's terms.
//!
//! Every vector says its frame in its name. Relative quantities are the
//! deputy's minus the chief's.

use crate::astro::rotation::Quaternion;
use nalgebra::Vector3;

/// One measurement of one sensor at one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Measurement {
    /// The chief's inertial state (its orbit determination: GNSS or ground
    /// tracking): position (m) and velocity (m/s), ECI.
    ChiefOrbit { position_eci: Vector3<f64>, velocity_eci: Vector3<f64> },
    /// The deputy's position relative to the chief (inter-satellite
    /// metrology), ECI axes, m.
    RelativePosition { position_eci: Vector3<f64> },
    /// The deputy's velocity relative to the chief, ECI axes, m/s.
    RelativeVelocity { velocity_eci: Vector3<f64> },
    /// The deputy's attitude `[BN]` (star tracker).
    Attitude { body_from_eci: Quaternion },
    /// The deputy's inertial angular rate ω_BN in body axes (gyro), rad/s.
    AngularRate { body: Vector3<f64> },
}

/// The kinds of [`Measurement`], for messages and bookkeeping.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum MeasurementKind {
    ChiefOrbit,
    RelativePosition,
    RelativeVelocity,
    Attitude,
    AngularRate,
}

impl MeasurementKind {
    /// As written in messages.
    pub fn name(&self) -> &'static str {
        match self {
            Self::ChiefOrbit => "chief orbit",
            Self::RelativePosition => "relative position",
            Self::RelativeVelocity => "relative velocity",
            Self::Attitude => "attitude",
            Self::AngularRate => "angular rate",
        }
    }
}

impl Measurement {
    /// Its kind.
    pub fn kind(&self) -> MeasurementKind {
        match self {
            Self::ChiefOrbit { .. } => MeasurementKind::ChiefOrbit,
            Self::RelativePosition { .. } => MeasurementKind::RelativePosition,
            Self::RelativeVelocity { .. } => MeasurementKind::RelativeVelocity,
            Self::Attitude { .. } => MeasurementKind::Attitude,
            Self::AngularRate { .. } => MeasurementKind::AngularRate,
        }
    }
}
