//! The magnetic torque on a residual dipole: τ = m × B (Wertz 1978, §17.2),
//! m the spacecraft's residual dipole (body axes, A·m²), B the geomagnetic
//! field ([`crate::env::magnetic`], its coefficients held at the run's
//! middle: [`HeldField`]) at its position, rotated ECI → body through the
//! Earth's orientation and the attitude.

use crate::env::magnetic::HeldField;
use crate::env::{Needs, SpacecraftState, TorqueModel};
use nalgebra::Vector3;

/// The magnetic torque on each spacecraft's residual dipole.
#[derive(Debug, Clone, PartialEq)]
pub struct MagneticTorque {
    field: HeldField,
    /// `dipoles_body[k]` for spacecraft k, A·m².
    dipoles_body: Vec<Vector3<f64>>,
    name: String,
}

impl MagneticTorque {
    /// With `field` and the residual dipoles of spacecraft 0, 1, …
    pub fn new(field: HeldField, dipoles_body: Vec<Vector3<f64>>) -> Self {
        let name = format!("magnetic ({})", field.model().key());
        Self { field, dipoles_body, name }
    }

    /// B at the spacecraft, body axes, T.
    pub fn field_body(&self, state: &SpacecraftState) -> Vector3<f64> {
        let m = &state.ephemerides.gcrf_to_itrf;
        let b_ecef = self.field.field_ecef(&(m * state.position_eci));
        state.attitude.to_dcm().apply(&(m.transpose() * b_ecef))
    }
}

impl TorqueModel for MagneticTorque {
    fn name(&self) -> &str {
        &self.name
    }

    fn torque_body(&self, state: &SpacecraftState) -> Vector3<f64> {
        match self.dipoles_body.get(state.spacecraft) {
            Some(dipole) if *dipole != Vector3::zeros() => dipole.cross(&self.field_body(state)),
            _ => Vector3::zeros(),
        }
    }

    fn needs(&self) -> Needs {
        Needs { earth: true, ..Needs::default() }
    }
}
