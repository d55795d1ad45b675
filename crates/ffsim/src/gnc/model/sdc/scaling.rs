//! Diagonal non-dimensional scaling of an SDC system before the CARE
//! (DESIGN §6.2: orbital rates of 1e-3 rad/s and attitude rates of 1 rad/s,
//! metres and milliradians, newtons and millinewton-metres in one matrix).
//!
//! With t = T t̃, x = S x̃, u = U ũ (S, U diagonal):
//!
//! ```text
//! Ã = T S⁻¹ A S,   B̃ = T S⁻¹ B U,   d̃ = T S⁻¹ d,
//! Q̃ = S Q S,       R̃ = U R U,       K = U K̃ S⁻¹
//! ```
//!
//! (the cost ∫ xᵀQx + uᵀRu dt becomes T ∫ x̃ᵀQ̃x̃ + ũᵀR̃ũ dt̃; the common
//! factor T changes no gain). The gain is the same as the unscaled
//! problem's; only the conditioning of the Riccati equation improves.

use super::model::{SdcModel, SdcSystem};
use nalgebra::{DMatrix, DVector};

/// Units of time, state and input.
#[derive(Debug, Clone, PartialEq)]
pub struct Scaling {
    /// T, s.
    pub time: f64,
    /// The diagonal of S (units of each state).
    pub state: DVector<f64>,
    /// The diagonal of U (units of each input).
    pub input: DVector<f64>,
}

impl Scaling {
    /// Units from characteristic sizes: time `time_s`, position `length_m`,
    /// attitude `mrp` (an MRP magnitude; 0.01 ≈ 2.3°). Rates follow from the
    /// kinematics (ṗ = v, σ̇ = ¼δω: δω unit 4·mrp/T), integrals from their
    /// integrand times T. The force unit is m·L/T² and the torque unit
    /// J_max·4·mrp/T² (what moves each by one unit in one time unit); input
    /// j's unit is the input that gives one force unit or one torque unit,
    /// whichever comes first: `1 / max(|D_j|/F_unit, |G_j|/τ_unit)` (1 for an
    /// input with neither). For the ideal wrench these are the force and
    /// torque units themselves.
    pub fn for_model(model: &SdcModel, time_s: f64, length_m: f64, mrp: f64) -> Self {
        let t = time_s;
        let base = [length_m, length_m / t, mrp, 4.0 * mrp / t];
        let mut state = DVector::zeros(model.order());
        for (k, unit) in base.iter().enumerate() {
            state.rows_mut(3 * k, 3).fill(*unit);
        }
        // In the order of x, so a double integral finds its single one's unit.
        for (row, source) in model.integral_rows().iter() {
            let unit = state[source] * t;
            state.rows_mut(row, 3).fill(unit);
        }
        let inertia_max = model.body.inertia.diagonal().max();
        let force_unit = model.mass * length_m / (t * t);
        let torque_unit = inertia_max * 4.0 * mrp / (t * t);
        let (d, g) = (model.actuation.force(), model.actuation.torque());
        let input = DVector::from_fn(model.inputs(), |j, _| {
            let per_unit = (d.column(j).norm() / force_unit).max(g.column(j).norm() / torque_unit);
            if per_unit > 0.0 && per_unit.is_finite() {
                1.0 / per_unit
            } else {
                1.0
            }
        });
        Self { time: t, state, input }
    }

    /// `out` = the scaled system (same order).
    pub fn scale_system(&self, system: &SdcSystem, out: &mut SdcSystem) {
        let (s, u, t) = (&self.state, &self.input, self.time);
        let n = s.len();
        for j in 0..n {
            for i in 0..n {
                out.a[(i, j)] = t * system.a[(i, j)] * s[j] / s[i];
            }
            out.d[j] = t * system.d[j] / s[j];
        }
        for j in 0..u.len() {
            for i in 0..n {
                out.b[(i, j)] = t * system.b[(i, j)] * u[j] / s[i];
            }
        }
    }

    /// Q̃ = S Q S, R̃ = U R U.
    pub fn scale_weights(&self, q: &DMatrix<f64>, r: &DMatrix<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
        let (s, u) = (&self.state, &self.input);
        let q_scaled = DMatrix::from_fn(q.nrows(), q.ncols(), |i, j| s[i] * q[(i, j)] * s[j]);
        let r_scaled = DMatrix::from_fn(r.nrows(), r.ncols(), |i, j| u[i] * r[(i, j)] * u[j]);
        (q_scaled, r_scaled)
    }

    /// K = U K̃ S⁻¹ (physical input per physical state) from the scaled gain.
    pub fn unscale_gain(&self, k_scaled: &DMatrix<f64>, out: &mut DMatrix<f64>) {
        let (s, u) = (&self.state, &self.input);
        for j in 0..k_scaled.ncols() {
            for i in 0..k_scaled.nrows() {
                out[(i, j)] = u[i] * k_scaled[(i, j)] / s[j];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::constants::GM_EARTH;
    use crate::gnc::model::sdc::{BodyModel, ChiefMotion, IntegralStates, SdcOptions};
    use crate::gnc::model::{ActuationModel, TargetRates, TargetState};
    use nalgebra::{Matrix3, Vector3};
    use riccati::care::{lqr_gain, solve_care};

    /// The scaled CARE, unscaled, gives the unscaled problem's gain.
    #[test]
    fn the_scaled_problem_has_the_same_gain() {
        let inertia = Matrix3::new(60.0, 2.0, -1.0, 2.0, 80.0, 1.5, -1.0, 1.5, 50.0);
        let model = SdcModel {
            mass: 340.0,
            body: BodyModel { inertia, inertia_inverse: inertia.try_inverse().unwrap() },
            options: SdcOptions {
                integrals: IntegralStates { position: true, ..Default::default() },
                ..Default::default()
            },
            actuation: ActuationModel::ideal_wrench(),
        };
        let n = model.order();
        let r_c: f64 = 6.9e6;
        let n_orb = (GM_EARTH / r_c.powi(3)).sqrt();
        let chief = ChiefMotion { mu: GM_EARTH, radius: r_c, theta_dot: n_orb, theta_ddot: 0.0 };
        let target = TargetState {
            position: Vector3::new(0.0, -100.0, 0.0),
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
            hill_from_target: Matrix3::identity(),
            rates: TargetRates { omega: Vector3::new(0.0, 0.0, n_orb), omega_dot: Vector3::zeros() },
        };
        let mut x = DVector::zeros(n);
        for (i, v) in [1.0, -2.0, 0.5, 1e-3, 2e-3, -1e-3, 0.05, -0.02, 0.01, 1e-3, -2e-3, 5e-4].iter().enumerate() {
            x[i] = *v;
        }
        let mut system = model.zero_system();
        model.build(&chief, &target, &x, &mut system);
        // Weights in physical units: 1/m², 1/(m/s)², 1/rad², …; R in 1/N², 1/(N·m)².
        let q_diag = [1.0, 1.0, 1.0, 1e2, 1e2, 1e2, 1e3, 1e3, 1e3, 1e2, 1e2, 1e2, 1e-4, 1e-4, 1e-4];
        let q = DMatrix::from_diagonal(&DVector::from_row_slice(&q_diag));
        let r = DMatrix::from_diagonal(&DVector::from_row_slice(&[1e3, 1e3, 1e3, 1e4, 1e4, 1e4]));
        let plain = solve_care(&system.a, &system.b, &q, &r).unwrap();
        let k_plain = lqr_gain(&system.b, &r, &plain.x).unwrap();

        let scaling = Scaling::for_model(&model, 1000.0, 1.0, 0.01);
        let mut scaled = model.zero_system();
        scaling.scale_system(&system, &mut scaled);
        let (q_s, r_s) = scaling.scale_weights(&q, &r);
        let solution = solve_care(&scaled.a, &scaled.b, &q_s, &r_s).unwrap();
        let k_scaled = lqr_gain(&scaled.b, &r_s, &solution.x).unwrap();
        let mut k = DMatrix::zeros(model.inputs(), n);
        scaling.unscale_gain(&k_scaled, &mut k);
        // Column by column (the columns have different units).
        for j in 0..n {
            let (a, b) = (k.column(j), k_plain.column(j));
            assert!((a - b).norm() <= 1e-11 * b.norm(), "column {j}: {:e}", (a - b).norm() / b.norm());
        }
        // The scaled problem is the better conditioned one.
        assert!(solution.diagnostics.residual <= 1e-14);
    }
}
