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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::rotation::{rotation_z, Quaternion};
    use crate::env::magnetic::MagneticModel;
    use crate::env::Ephemerides;
    use nalgebra::Matrix3;

    /// τ = m × B with B rotated into the body: a body turned 30° about z
    /// sees the Earth-fixed field turned by −30°; the torque is normal to
    /// both m and B; a spacecraft without a dipole feels none.
    #[test]
    fn the_torque_is_the_dipole_cross_the_body_field() {
        let tt = 8.3e8;
        let field = HeldField::at(MagneticModel::Igrf14, tt).unwrap();
        let r = Vector3::new(4.0e6, -3.5e6, 4.1e6);
        let dcm = rotation_z(30f64.to_radians());
        let m = Vector3::new(0.3, -0.1, 0.5);
        let torque = MagneticTorque::new(field.clone(), vec![m, Vector3::zeros()]);
        let state = |spacecraft| SpacecraftState {
            spacecraft,
            time_s: 0.0,
            tt_seconds_past_j2000: tt,
            position_eci: r,
            velocity_eci: Vector3::zeros(),
            attitude: Quaternion::from_dcm(&dcm),
            angular_velocity_body: Vector3::zeros(),
            mass_kg: 100.0,
            inertia_body: Matrix3::identity(),
            ephemerides: Ephemerides::NONE,
        };
        let b_body = dcm.apply(&field.field_ecef(&r));
        let tau = torque.torque_body(&state(0));
        assert!((tau - m.cross(&b_body)).norm() <= 1e-12 * tau.norm(), "{tau}");
        assert!(
            tau.dot(&m).abs() <= 1e-12 * tau.norm() * m.norm()
                && tau.dot(&b_body).abs() <= 1e-12 * tau.norm() * b_body.norm()
        );
        // About |m| |B| ~ 0.6 A·m² × 30 µT.
        assert!(tau.norm() > 1e-6 && tau.norm() < 3e-5, "{tau}");
        assert_eq!(torque.torque_body(&state(1)), Vector3::zeros());
    }
}
