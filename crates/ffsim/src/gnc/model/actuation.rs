//! How the control inputs act on the body (DESIGN §6.2, "coupling through
//! the thrusters"): N inputs u give the body force and torque
//!
//! ```text
//! F = D u   (body axes, N),      τ = G u   (body axes, N·m)
//! ```
//!
//! with D and G constant 3×N matrices (for thruster i: Dᵢ its direction
//! times its thrust per unit input, Gᵢ = rᵢ × Dᵢ about the centre of mass).
//! The SDC model's input matrix is then
//! `B(x) = [0; (1/m)[HB](σ) D; 0; J⁻¹ G]`. The ideal wrench, u = [F; τ],
//! is D = [I 0], G = [0 I] ([`ActuationModel::ideal_wrench`]).
//!
//! The flight software holds its own copy (its model of the geometry, which
//! may differ from the hardware's); the truth side applies the wrench of the
//! actuators it simulates.

use nalgebra::{Matrix3, Matrix3xX, Matrix6xX, Vector3, Vector6};

/// Why an actuation model cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ActuationError {
    #[error("the force and torque matrices have {force} and {torque} columns: one column per input in both")]
    Width { force: usize, torque: usize },
    #[error("no inputs")]
    Empty,
    #[error("input {input}: a non-finite entry")]
    NotFinite { input: usize },
}

/// The inputs' force and torque matrices D (3×N) and G (3×N), body axes.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuationModel {
    force: Matrix3xX<f64>,
    torque: Matrix3xX<f64>,
}

impl ActuationModel {
    /// Inputs with force directions `force` (D, N per unit input) and
    /// torques `torque` (G, N·m per unit input).
    pub fn new(force: Matrix3xX<f64>, torque: Matrix3xX<f64>) -> Result<Self, ActuationError> {
        if force.ncols() != torque.ncols() {
            return Err(ActuationError::Width { force: force.ncols(), torque: torque.ncols() });
        }
        if force.ncols() == 0 {
            return Err(ActuationError::Empty);
        }
        for j in 0..force.ncols() {
            if !(force.column(j).iter().chain(torque.column(j).iter()).all(|v| v.is_finite())) {
                return Err(ActuationError::NotFinite { input: j });
            }
        }
        Ok(Self { force, torque })
    }

    /// The ideal wrench: u = [F; τ], D = [I 0], G = [0 I].
    pub fn ideal_wrench() -> Self {
        let mut force = Matrix3xX::zeros(6);
        let mut torque = Matrix3xX::zeros(6);
        force.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
        torque.fixed_view_mut::<3, 3>(0, 3).copy_from(&Matrix3::identity());
        Self { force, torque }
    }

    /// N, the number of inputs.
    pub fn inputs(&self) -> usize {
        self.force.ncols()
    }

    /// D.
    pub fn force(&self) -> &Matrix3xX<f64> {
        &self.force
    }

    /// G.
    pub fn torque(&self) -> &Matrix3xX<f64> {
        &self.torque
    }

    /// The wrench matrix W = [D; G] (6×N): the body force and torque of u.
    pub fn wrench_matrix(&self) -> Matrix6xX<f64> {
        let mut w = Matrix6xX::zeros(self.inputs());
        w.rows_mut(0, 3).copy_from(&self.force);
        w.rows_mut(3, 3).copy_from(&self.torque);
        w
    }

    /// (F, τ) = (D u, G u), body axes; `u` has N entries.
    pub fn wrench(&self, u: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
        debug_assert_eq!(u.len(), self.inputs());
        let (mut force, mut torque) = (Vector3::zeros(), Vector3::zeros());
        for (j, v) in u.iter().enumerate() {
            force += self.force.column(j) * *v;
            torque += self.torque.column(j) * *v;
        }
        (force, torque)
    }

    /// The same as [`Self::wrench`], as one 6-vector [F; τ].
    pub fn wrench6(&self, u: &[f64]) -> Vector6<f64> {
        let (f, t) = self.wrench(u);
        Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ideal_wrench_is_the_identity() {
        let a = ActuationModel::ideal_wrench();
        assert_eq!(a.inputs(), 6);
        let u = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        assert_eq!(a.wrench(&u), (Vector3::new(1.0, 2.0, 3.0), Vector3::new(4.0, 5.0, 6.0)));
        assert_eq!(a.wrench_matrix(), nalgebra::Matrix6xX::identity(6));
    }

    #[test]
    fn bad_models_are_refused() {
        assert_eq!(
            ActuationModel::new(Matrix3xX::zeros(2), Matrix3xX::zeros(3)),
            Err(ActuationError::Width { force: 2, torque: 3 })
        );
        assert_eq!(ActuationModel::new(Matrix3xX::zeros(0), Matrix3xX::zeros(0)), Err(ActuationError::Empty));
        let mut d = Matrix3xX::zeros(2);
        d[(1, 1)] = f64::NAN;
        assert_eq!(ActuationModel::new(d, Matrix3xX::zeros(2)), Err(ActuationError::NotFinite { input: 1 }));
    }
}
