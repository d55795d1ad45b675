//! Knowledge read directly from a complete set of measurements: the chief's
//! orbit, the relative position and velocity, the attitude and the angular
//! rate, each taken as it is. This is exact when the sensors are ideal (the
//! truth copied) and is the flight software's whole navigation until the
//! SDRE filter exists; a missing kind is an error, never a silent zero.

use crate::astro::rotation::Quaternion;
use crate::gnc::measurement::{Measurement, MeasurementKind};
use nalgebra::Vector3;

/// What the flight software knows at a tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Knowledge {
    /// The chief, ECI, m and m/s.
    pub chief_position_eci: Vector3<f64>,
    pub chief_velocity_eci: Vector3<f64>,
    /// The deputy minus the chief, ECI axes, m and m/s.
    pub relative_position_eci: Vector3<f64>,
    pub relative_velocity_eci: Vector3<f64>,
    /// `[BN]` of the deputy.
    pub attitude: Quaternion,
    /// ω_BN, body axes, rad/s.
    pub angular_velocity_body: Vector3<f64>,
}

/// Why the measurements do not determine the state.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum NavError {
    #[error("no {} measurement at this tick (direct navigation needs chief orbit, relative position and velocity, attitude and angular rate)", .0.name())]
    Missing(MeasurementKind),
    #[error("a non-finite {} measurement", .0.name())]
    NotFinite(MeasurementKind),
}

impl Knowledge {
    /// The state from `measurements` (the last of each kind counts).
    pub fn from_measurements(measurements: &[Measurement]) -> Result<Self, NavError> {
        let (mut chief, mut position, mut velocity, mut attitude, mut rate) = (None, None, None, None, None);
        for m in measurements {
            let finite = match m {
                Measurement::ChiefOrbit { position_eci, velocity_eci } => {
                    chief = Some((*position_eci, *velocity_eci));
                    finite(position_eci) && finite(velocity_eci)
                }
                Measurement::RelativePosition { position_eci } => {
                    position = Some(*position_eci);
                    finite(position_eci)
                }
                Measurement::RelativeVelocity { velocity_eci } => {
                    velocity = Some(*velocity_eci);
                    finite(velocity_eci)
                }
                Measurement::Attitude { body_from_eci } => {
                    attitude = Some(*body_from_eci);
                    body_from_eci.vector().iter().all(|v| v.is_finite())
                }
                Measurement::AngularRate { body } => {
                    rate = Some(*body);
                    finite(body)
                }
            };
            if !finite {
                return Err(NavError::NotFinite(m.kind()));
            }
        }
        let (chief_position_eci, chief_velocity_eci) = chief.ok_or(NavError::Missing(MeasurementKind::ChiefOrbit))?;
        Ok(Self {
            chief_position_eci,
            chief_velocity_eci,
            relative_position_eci: position.ok_or(NavError::Missing(MeasurementKind::RelativePosition))?,
            relative_velocity_eci: velocity.ok_or(NavError::Missing(MeasurementKind::RelativeVelocity))?,
            attitude: attitude.ok_or(NavError::Missing(MeasurementKind::Attitude))?,
            angular_velocity_body: rate.ok_or(NavError::Missing(MeasurementKind::AngularRate))?,
        })
    }
}

fn finite(v: &Vector3<f64>) -> bool {
    v.iter().all(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn complete() -> Vec<Measurement> {
        vec![
            Measurement::ChiefOrbit { position_eci: Vector3::x() * 7e6, velocity_eci: Vector3::y() * 7.5e3 },
            Measurement::RelativePosition { position_eci: Vector3::new(1.0, 2.0, 3.0) },
            Measurement::RelativeVelocity { velocity_eci: Vector3::new(0.1, 0.2, 0.3) },
            Measurement::Attitude { body_from_eci: Quaternion::identity() },
            Measurement::AngularRate { body: Vector3::new(1e-3, 0.0, 0.0) },
        ]
    }

    #[test]
    fn a_complete_set_is_read_as_it_is() {
        let k = Knowledge::from_measurements(&complete()).unwrap();
        assert_eq!(k.relative_position_eci, Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(k.angular_velocity_body, Vector3::new(1e-3, 0.0, 0.0));
    }

    #[test]
    fn a_missing_or_non_finite_measurement_is_an_error() {
        for (i, kind) in [
            MeasurementKind::ChiefOrbit,
            MeasurementKind::RelativePosition,
            MeasurementKind::RelativeVelocity,
            MeasurementKind::Attitude,
            MeasurementKind::AngularRate,
        ]
        .into_iter()
        .enumerate()
        {
            let mut set = complete();
            set.remove(i);
            assert_eq!(Knowledge::from_measurements(&set), Err(NavError::Missing(kind)));
        }
        let mut set = complete();
        set[1] = Measurement::RelativePosition { position_eci: Vector3::new(f64::NAN, 0.0, 0.0) };
        let e = Knowledge::from_measurements(&set).unwrap_err();
        assert_eq!(e, NavError::NotFinite(MeasurementKind::RelativePosition));
        assert!(e.to_string().contains("relative position"));
    }
}
