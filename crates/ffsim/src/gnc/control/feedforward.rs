//! The feed-forward u_ff (DESIGN §6.3): the input that cancels the drift d
//! of the SDC model on the actuated rows, `B u_ff = −d`.
//!
//! With `B_ev = [HB]D/m` and `B_δω = J⁻¹G` this is `W u_ff = w`, W = [D; G]
//! the body-wrench matrix of the inputs and
//!
//! ```text
//! w = [−m [BH] d_ev; −J d_δω]
//! ```
//!
//! the body wrench that cancels the drift. When the inputs with authority
//! make W square and invertible (the ideal wrench: W = I) the solution is
//! unique, `u_ff = W⁻¹w`; otherwise it is the least-squares solution of least
//! weighted norm, minimising uᵀRu (R the input weights, `R = diag(1/sizeᵢ²)`):
//! `u_ff = S (W S)⁺ w` with S = diag(sizeᵢ) (zero for an input without
//! authority, which then gets no feed-forward). This ignores saturation and
//! the sign constraints of real thrusters (the thruster issue's allocation).
//! W⁺ is formed once: W is constant in body axes.

use crate::gnc::model::sdc::model::{DW, EV};
use crate::gnc::model::sdc::SdcSystem;
use crate::gnc::model::ActuationModel;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3, Vector6};

/// Relative threshold below which singular values of W S count as zero.
const RANK_TOLERANCE: f64 = 1e-12;

/// The map from a body wrench to inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Feedforward {
    /// N × 6.
    wrench_to_input: DMatrix<f64>,
}

impl Feedforward {
    /// For `actuation` with input sizes `sizes` (N; 0 for no authority).
    pub fn new(actuation: &ActuationModel, sizes: &DVector<f64>) -> Self {
        let n = actuation.inputs();
        let mut w = DMatrix::zeros(6, n);
        let wrench = actuation.wrench_matrix();
        let present: Vec<bool> = sizes.iter().map(|s| *s > 0.0).collect();
        for j in 0..n {
            if present[j] {
                for i in 0..6 {
                    w[(i, j)] = wrench[(i, j)];
                }
            }
        }
        let unique = if present.iter().filter(|p| **p).count() == 6 && n == 6 { w.clone().try_inverse() } else { None };
        let wrench_to_input = match unique {
            Some(inverse) => inverse,
            None => {
                let scaled = DMatrix::from_fn(6, n, |i, j| w[(i, j)] * sizes[j].max(0.0));
                let svd = scaled.svd(true, true);
                let threshold = RANK_TOLERANCE * svd.singular_values.max();
                match svd.pseudo_inverse(threshold.max(f64::MIN_POSITIVE)) {
                    Ok(pinv) => DMatrix::from_fn(n, 6, |i, j| sizes[i].max(0.0) * pinv[(i, j)]),
                    Err(_) => DMatrix::zeros(n, 6),
                }
            }
        };
        Self { wrench_to_input }
    }

    /// `out` (N) = the inputs of least weighted norm giving the body wrench
    /// `wrench` = [F; τ] (exactly when it can be given).
    pub fn inputs_for(&self, wrench: &Vector6<f64>, out: &mut DVector<f64>) {
        out.gemv(1.0, &self.wrench_to_input, wrench, 0.0);
    }
}

/// The body wrench that cancels the drift of `system` (module
/// documentation): `[−m [BH] d_ev; −J d_δω]`, with [BH] from the state the
/// system was built at.
pub fn drift_wrench(system: &SdcSystem, mass: f64, inertia: &Matrix3<f64>) -> Vector6<f64> {
    let d_ev = Vector3::new(system.d[EV], system.d[EV + 1], system.d[EV + 2]);
    let d_dw = Vector3::new(system.d[DW], system.d[DW + 1], system.d[DW + 2]);
    wrench_for(&(system.hill_from_body.transpose() * d_ev), &d_dw, mass, inertia)
}

/// `[−m d_ev_body; −J d_δω]` for a drift whose e_v part is already in body axes.
pub fn wrench_for(d_ev_body: &Vector3<f64>, d_dw: &Vector3<f64>, mass: f64, inertia: &Matrix3<f64>) -> Vector6<f64> {
    let force = -d_ev_body * mass;
    let torque = -(inertia * d_dw);
    Vector6::new(force.x, force.y, force.z, torque.x, torque.y, torque.z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3xX;

    /// The ideal wrench maps a wrench to itself, exactly; without torque
    /// authority the force part is still exact and the torque inputs zero.
    #[test]
    fn the_ideal_wrench_is_exact() {
        let a = ActuationModel::ideal_wrench();
        let sizes = DVector::from_row_slice(&[0.01, 0.01, 0.01, 1e-3, 1e-3, 1e-3]);
        let ff = Feedforward::new(&a, &sizes);
        let w = Vector6::new(0.1, -0.2, 0.3, 1e-3, 2e-3, -3e-3);
        let mut u = DVector::zeros(6);
        ff.inputs_for(&w, &mut u);
        assert_eq!(u.as_slice(), w.as_slice());
        let no_torque = DVector::from_row_slice(&[0.01, 0.01, 0.01, 0.0, 0.0, 0.0]);
        Feedforward::new(&a, &no_torque).inputs_for(&w, &mut u);
        for i in 0..3 {
            assert!((u[i] - w[i]).abs() <= 1e-15 * w.norm());
            assert_eq!(u[3 + i], 0.0);
        }
    }

    /// A redundant layout (each ideal axis doubled, one copy twice as
    /// strong): the wrench is met exactly, and the inputs are the minimum of
    /// uᵀRu (each copy carries in proportion to its size² times its
    /// strength).
    #[test]
    fn a_redundant_layout_gets_the_least_weighted_norm() {
        let ideal = ActuationModel::ideal_wrench();
        let mut force = Matrix3xX::zeros(12);
        let mut torque = Matrix3xX::zeros(12);
        for j in 0..6 {
            force.set_column(j, &ideal.force().column(j));
            torque.set_column(j, &ideal.torque().column(j));
            force.set_column(6 + j, &(ideal.force().column(j) * 2.0));
            torque.set_column(6 + j, &(ideal.torque().column(j) * 2.0));
        }
        let a = ActuationModel::new(force, torque).unwrap();
        let sizes = DVector::from_element(12, 1.0);
        let ff = Feedforward::new(&a, &sizes);
        let w = Vector6::new(0.5, -1.0, 2.0, 0.1, -0.2, 0.3);
        let mut u = DVector::zeros(12);
        ff.inputs_for(&w, &mut u);
        assert!((a.wrench6(u.as_slice()) - w).norm() <= 1e-14 * w.norm());
        // min u₁² + u₂² s.t. u₁ + 2u₂ = w: u₁ = w/5, u₂ = 2w/5.
        for j in 0..6 {
            assert!((u[j] - w[j] / 5.0).abs() <= 1e-14, "{u}");
            assert!((u[6 + j] - 2.0 * w[j] / 5.0).abs() <= 1e-14, "{u}");
        }
    }
}
