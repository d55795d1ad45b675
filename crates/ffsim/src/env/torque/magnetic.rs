//! The magnetic torque on a residual dipole: τ = m × B (Wertz 1978, §17.2),
//! m the spacecraft's residual dipole (body axes, A·m²), B the geomagnetic
//! field ([`crate::env::magnetic`]) at its position, rotated ECI → body
//! through the Earth's orientation and the attitude.

use crate::env::magnetic::MagneticModel;
use crate::env::{Needs, SpacecraftState, TorqueModel};
use nalgebra::Vector3;

/// The magnetic torque on each spacecraft's residual dipole.
#[derive(Debug, Clone, PartialEq)]
pub struct MagneticTorque {
    model: MagneticModel,
    /// `dipoles_body[k]` for spacecraft k, A·m².
    dipoles_body: Vec<Vector3<f64>>,
    name: String,
}

impl MagneticTorque {
    /// With `model` and the residual dipoles of spacecraft 0, 1, …
    pub fn new(model: MagneticModel, dipoles_body: Vec<Vector3<f64>>) -> Self {
        let name = format!("magnetic ({})", model.key());
        Self { model, dipoles_body, name }
    }

    /// B at the spacecraft, body axes, T (zero outside the model's dates,
    /// which the scenario checks refuse before a run).
    pub fn field_body(&self, state: &SpacecraftState) -> Vector3<f64> {
        let m = &state.ephemerides.gcrf_to_itrf;
        let b_ecef = self
            .model
            .field_ecef(&(m * state.position_eci), state.tt_seconds_past_j2000)
            .unwrap_or_else(|_| Vector3::zeros());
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
