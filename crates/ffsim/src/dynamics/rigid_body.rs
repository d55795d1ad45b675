//! Rigid-body rotational dynamics and the attitude part of the state.
//!
//! Euler's equation in body axes about the centre of mass (Schaub & Junkins
//! eq. 4.33): `J ω̇ = −ω × (J ω) + τ`, with `ω = ω_{B/N}`; kinematics by the
//! quaternion equation `q̇ = ½ [B(q)] ω` ([`crate::astro::rotation::Quaternion`]).

use nalgebra::{Matrix3, Vector3};

/// `ω̇ = J⁻¹ (τ − ω × Jω)`, rad/s².
pub fn angular_acceleration(
    inertia: &Matrix3<f64>,
    inertia_inverse: &Matrix3<f64>,
    omega_body: &Vector3<f64>,
    torque_body: &Vector3<f64>,
) -> Vector3<f64> {
    inertia_inverse * (torque_body - omega_body.cross(&(inertia * omega_body)))
}

/// Why an inertia matrix is unusable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum InertiaError {
    /// An entry is NaN or infinite.
    #[error("inertia matrix has a non-finite entry")]
    NotFinite,
    /// Not symmetric to 1e-9 relative.
    #[error("inertia matrix is not symmetric")]
    NotSymmetric,
    /// Some eigenvalue ≤ 0.
    #[error("inertia matrix is not positive definite (principal moments {0:?} kg·m²)")]
    NotPositiveDefinite([f64; 3]),
    /// Principal moments violate the triangle inequality J1 + J2 ≥ J3 of any real body.
    #[error("principal moments {0:?} kg·m² violate the triangle inequality (no physical body has them)")]
    NotPhysical([f64; 3]),
}

/// Check an inertia matrix and return its inverse. The checks run on the
/// matrix divided by its largest entry, so a huge or tiny (but finite)
/// inertia is judged on its shape, not lost to overflow.
pub fn validate_inertia(inertia: &Matrix3<f64>) -> Result<Matrix3<f64>, InertiaError> {
    if !inertia.iter().all(|v| v.is_finite()) {
        return Err(InertiaError::NotFinite);
    }
    let scale = inertia.amax();
    if scale == 0.0 {
        return Err(InertiaError::NotPositiveDefinite([0.0; 3]));
    }
    let unit = inertia / scale;
    if (unit - unit.transpose()).amax() > 1e-9 {
        return Err(InertiaError::NotSymmetric);
    }
    let eig = unit.symmetric_eigenvalues() * scale;
    let mut moments = [eig[0], eig[1], eig[2]];
    moments.sort_by(f64::total_cmp);
    if moments[0] <= 0.0 {
        return Err(InertiaError::NotPositiveDefinite(moments));
    }
    if moments[0] + moments[1] < moments[2] * (1.0 - 1e-12) {
        return Err(InertiaError::NotPhysical(moments));
    }
    unit.try_inverse()
        .map(|inverse| inverse / scale)
        .filter(|inverse| inverse.iter().all(|v| v.is_finite()))
        .ok_or(InertiaError::NotPositiveDefinite(moments))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_inertia() {
        assert_eq!(
            validate_inertia(&Matrix3::new(1.0, 0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)),
            Err(InertiaError::NotSymmetric)
        );
        assert!(matches!(
            validate_inertia(&Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0))),
            Err(InertiaError::NotPositiveDefinite(_))
        ));
        assert!(matches!(
            validate_inertia(&Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 5.0))),
            Err(InertiaError::NotPhysical(_))
        ));
        assert!(validate_inertia(&Matrix3::from_diagonal(&Vector3::new(10.0, 12.0, 15.0))).is_ok());
        // A huge (or tiny) inertia is judged on its shape, not lost to
        // overflow (it used to be called "not symmetric").
        assert!(validate_inertia(&Matrix3::from_diagonal(&Vector3::new(1e300, 1.2e300, 1.5e300))).is_ok());
        assert!(validate_inertia(&Matrix3::from_diagonal(&Vector3::new(1e-300, 1.2e-300, 1.5e-300))).is_ok());
        assert!(matches!(
            validate_inertia(&Matrix3::from_diagonal(&Vector3::new(1e300, 1e300, 5e300))),
            Err(InertiaError::NotPhysical(_))
        ));
        let mut nan = Matrix3::identity();
        nan[(0, 1)] = f64::NAN;
        assert_eq!(validate_inertia(&nan), Err(InertiaError::NotFinite));
    }

    #[test]
    fn spin_about_a_principal_axis_is_steady() {
        let j = Matrix3::from_diagonal(&Vector3::new(10.0, 12.0, 15.0));
        let w = Vector3::new(0.0, 0.0, 0.3);
        let wdot = angular_acceleration(&j, &j.try_inverse().unwrap(), &w, &Vector3::zeros());
        assert_eq!(wdot, Vector3::zeros());
    }
}
