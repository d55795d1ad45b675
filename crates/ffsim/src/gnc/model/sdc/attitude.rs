//! Attitude part of the SDC model: the deputy body B relative to a target
//! frame T (DESIGN §6.2).
//!
//! σ is the MRP set of B relative to T (so `[BT] = [BT](σ)`), ω_T the
//! inertial angular velocity of T in T axes, w = [BT]ω_T, ω_B = δω + w the
//! body's inertial rate, δω the rate error in body axes. Then (Schaub &
//! Junkins, *Analytical Mechanics of Space Systems*, eqs. 3.162 and 4.33, and
//! `d/dt([BT]ω_T)|_B = [BT]ω̇_T − δω × w`)
//!
//! ```text
//! σ̇  = ¼ [B(σ)] δω,   [B(σ)] = (1 − σᵀσ)I + 2[σ×] + 2σσᵀ
//! δω̇ = J⁻¹(−ω_B × Jω_B + τ) − w × δω − [BT]ω̇_T
//! ```
//!
//! Expanding ω_B × Jω_B in δω and w, every term but w × Jw is linear in δω
//! with a state-dependent coefficient; the quadratic δω × Jδω has two
//! natural forms (Çimen 2008, §3, as for the orbit):
//!
//! - [`GyroscopicForm::Design`] (DESIGN §6.2): `δω × Jδω = [δω×] J δω`;
//! - [`GyroscopicForm::Momentum`]: `δω × Jδω = −[(Jδω)×] δω`;
//!
//! with β the weight of the Design form:
//!
//! ```text
//! A_σδω = ¼ [B(σ)]
//! A_δωδω = J⁻¹(−β[δω×]J + (1 − β)[(Jδω)×] + [(Jw)×] − [w×]J) − [w×]
//! d_δω = −J⁻¹(w × Jw) − [BT]ω̇_T          (the part that stays at x = 0)
//! ```

use crate::astro::rotation::{skew, Mrp};
use crate::gnc::model::target::TargetRates;
use nalgebra::{Matrix3, Vector3};

/// The matrix form of the quadratic gyroscopic term.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GyroscopicForm {
    /// `[δω×] J δω` (DESIGN §6.2).
    Design,
    /// `−[(Jδω)×] δω`.
    Momentum,
}

/// The deputy's rigid body as the controller models it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyModel {
    /// Inertia about the centre of mass, body axes, kg·m².
    pub inertia: Matrix3<f64>,
    /// Its inverse.
    pub inertia_inverse: Matrix3<f64>,
}

impl BodyModel {
    /// The body of inertia `inertia` (`None` if it is singular or not
    /// finite); the inverse is formed on the matrix scaled by its largest
    /// entry, so no determinant under- or overflows.
    pub fn new(inertia: Matrix3<f64>) -> Option<Self> {
        let scale = inertia.amax();
        if !(scale.is_finite() && scale > 0.0) {
            return None;
        }
        let inverse = (inertia / scale).try_inverse()? / scale;
        inverse.iter().all(|v| v.is_finite()).then_some(Self { inertia, inertia_inverse: inverse })
    }
}

/// The attitude rows of one instant: `σ̇ = a_sigma_omega δω`,
/// `δω̇ = a_omega_omega δω + drift + J⁻¹τ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeCoefficients {
    /// ¼[B(σ)].
    pub a_sigma_omega: Matrix3<f64>,
    pub a_omega_omega: Matrix3<f64>,
    /// `−J⁻¹(w × Jw) − [BT]ω̇_T`, rad/s².
    pub drift: Vector3<f64>,
    /// `[BT](σ)` (B components of T vectors).
    pub body_from_target: Matrix3<f64>,
}

/// The coefficients at (σ, δω) for the Design weight `beta` in [0, 1].
pub fn coefficients(
    body: &BodyModel,
    target: &TargetRates,
    sigma: &Vector3<f64>,
    delta_omega: &Vector3<f64>,
    beta: f64,
) -> AttitudeCoefficients {
    let mrp = Mrp::from_vector(*sigma);
    let bt = *mrp.to_dcm().matrix();
    let (j, j_inv) = (&body.inertia, &body.inertia_inverse);
    let w = bt * target.omega;
    let wx = skew(&w);
    let quadratic = -beta * skew(delta_omega) * j + (1.0 - beta) * skew(&(j * delta_omega));
    AttitudeCoefficients {
        a_sigma_omega: 0.25 * mrp.kinematics_matrix(),
        a_omega_omega: j_inv * (quadratic + skew(&(j * w)) - wx * j) - wx,
        drift: -j_inv * w.cross(&(j * w)) - bt * target.omega_dot,
        body_from_target: bt,
    }
}

/// (σ̇, δω̇) evaluated directly from the equations of the module (no
/// factorisation), for the body torque `torque` (N·m, body axes).
pub fn error_derivative(
    body: &BodyModel,
    target: &TargetRates,
    sigma: &Vector3<f64>,
    delta_omega: &Vector3<f64>,
    torque: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let mrp = Mrp::from_vector(*sigma);
    let bt = *mrp.to_dcm().matrix();
    let w = bt * target.omega;
    let omega_b = delta_omega + w;
    let j = &body.inertia;
    let omega_b_dot = body.inertia_inverse * (torque - omega_b.cross(&(j * omega_b)));
    (mrp.derivative(delta_omega), omega_b_dot - w.cross(delta_omega) - bt * target.omega_dot)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::rotation::Quaternion;
    use nalgebra::Vector4;

    fn body() -> BodyModel {
        let inertia = Matrix3::new(60.0, 2.0, -1.0, 2.0, 80.0, 1.5, -1.0, 1.5, 50.0);
        BodyModel { inertia, inertia_inverse: inertia.try_inverse().unwrap() }
    }

    /// (σ, δω, target rates, torque).
    type Sample = (Vector3<f64>, Vector3<f64>, TargetRates, Vector3<f64>);

    fn samples() -> Vec<Sample> {
        let mut rng = crate::random::SeededRng::new(0x9e37_79b9_7f4a_7c15);
        let mut out = Vec::new();
        for _ in 0..50 {
            let mut v = || rng.vector(1.0);
            let sigma = v() * 0.5;
            let dw = v() * 0.05;
            let target = TargetRates { omega: v() * 1e-3, omega_dot: v() * 1e-6 };
            let torque = v() * 1e-2;
            out.push((sigma, dw, target, torque));
        }
        out
    }

    /// A(x)x + d + J⁻¹τ equals the direct right-hand side to round-off, for
    /// both forms and their combinations.
    #[test]
    fn every_form_reproduces_the_error_dynamics() {
        let b = body();
        for (sigma, dw, target, torque) in samples() {
            let (sigma_dot, dw_dot) = error_derivative(&b, &target, &sigma, &dw, &torque);
            for beta in [0.0, 0.4, 1.0] {
                let k = coefficients(&b, &target, &sigma, &dw, beta);
                let sdc_dw = k.a_omega_omega * dw + k.drift + b.inertia_inverse * torque;
                let scale = dw_dot.norm() + (b.inertia_inverse * torque).norm() + k.drift.norm();
                assert!((k.a_sigma_omega * dw - sigma_dot).norm() <= 1e-15 * dw.norm());
                assert!((sdc_dw - dw_dot).norm() <= 1e-13 * scale, "β = {beta}");
            }
        }
    }

    /// The error equations against finite differences of an actual motion:
    /// the target frame and the body are integrated as quaternions with their
    /// own rates, σ and δω formed from them, and differentiated numerically.
    #[test]
    fn error_dynamics_match_a_propagated_motion() {
        let b = body();
        // Body: ω_B(t) = ω0 + ω1 t, driven by the torque that makes it so
        // (τ = Jω̇ + ω × Jω); target: ω_T(t) = ν0 + ν1 t.
        let (w0, w1) = (Vector3::new(0.02, -0.01, 0.015), Vector3::new(1e-3, 2e-3, -1.5e-3));
        let (n0, n1) = (Vector3::new(-0.004, 0.011, 0.002), Vector3::new(-2e-4, 1e-4, 3e-4));
        let q_b0 = Quaternion::from_axis_angle(&Vector3::new(1.0, 2.0, -0.5).normalize(), 0.7);
        let q_t0 = Quaternion::from_axis_angle(&Vector3::new(-0.3, 1.0, 0.8).normalize(), -0.4);
        // Quaternion q_XN at time t by RK4 from t = 0 (steps of 1e-4 s).
        let propagate = |q0: &Quaternion, rate: &dyn Fn(f64) -> Vector3<f64>, t: f64| {
            let steps = ((t.abs() / 1e-4).ceil() as usize).max(1);
            let dt = t / steps as f64;
            let f = |q: &Vector4<f64>, s: f64| Quaternion::from_vector(*q).derivative(&rate(s));
            let mut q = *q0.vector();
            for i in 0..steps {
                let s = i as f64 * dt;
                let k1 = f(&q, s);
                let k2 = f(&(q + k1 * (dt / 2.0)), s + dt / 2.0);
                let k3 = f(&(q + k2 * (dt / 2.0)), s + dt / 2.0);
                let k4 = f(&(q + k3 * dt), s + dt);
                q += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
            }
            Quaternion::from_vector(q).normalized()
        };
        let omega_b = |t: f64| w0 + w1 * t;
        let omega_t = |t: f64| n0 + n1 * t;
        // σ (shadow-consistent: no switch near t = 0 for these attitudes) and δω at t.
        let errors = |t: f64| {
            let bn = propagate(&q_b0, &omega_b, t).to_dcm();
            let tn = propagate(&q_t0, &omega_t, t).to_dcm();
            let bt = bn.then_from(&tn.transpose());
            let sigma = *Mrp::from_dcm(&bt).vector();
            (sigma, omega_b(t) - bt.apply(&omega_t(t)))
        };
        let (sigma, dw) = errors(0.0);
        let torque = b.inertia * w1 + w0.cross(&(b.inertia * w0));
        let target = TargetRates { omega: n0, omega_dot: n1 };
        let (sigma_dot, dw_dot) = error_derivative(&b, &target, &sigma, &dw, &torque);
        // Fourth-order central differences (Richardson on h and h/2).
        let h = 2e-2;
        let diff = |f: &dyn Fn(f64) -> Vector3<f64>| {
            let d1 = (f(h) - f(-h)) / (2.0 * h);
            let d2 = (f(h / 2.0) - f(-h / 2.0)) / h;
            (d2 * 4.0 - d1) / 3.0
        };
        let num_sigma_dot = diff(&|t| errors(t).0);
        let num_dw_dot = diff(&|t| errors(t).1);
        assert!((num_sigma_dot - sigma_dot).norm() <= 1e-9 * sigma_dot.norm(), "{num_sigma_dot} vs {sigma_dot}");
        assert!((num_dw_dot - dw_dot).norm() <= 1e-8 * dw_dot.norm(), "{num_dw_dot} vs {dw_dot}");
    }
}
