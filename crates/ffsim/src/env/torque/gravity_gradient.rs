//! The gravity-gradient torque of a central field on a rigid body (DESIGN
//! §5; Schaub & Junkins, *Analytical Mechanics of Space Systems*, 2nd ed.,
//! §4.6.2; Wie, *Space Vehicle Dynamics and Control*, 2nd ed., §6.3):
//!
//! ```text
//! τ_B = (3μ / R⁵) · r_B × (J r_B),    r_B = [BN] r_N
//! ```
//!
//! with r_N the spacecraft's position from the Earth's centre (ECI), J its
//! inertia about its centre of mass in body axes. It is the first term of
//! the expansion of Σ ρₖ × (−μ mₖ (R + ρₖ)/|R + ρₖ|³) over the body's mass
//! elements in ρ/R: the neglected terms are O(ρ/R) of it (about 1e-7 for a
//! metre-sized spacecraft in LEO), checked against that sum for a body of
//! point masses. The zonal harmonics' contribution to the gradient (a
//! J2 (R_E/R)² ≈ 1e-3 correction) is left out.

use crate::env::{SpacecraftState, TorqueModel};
use nalgebra::Vector3;

/// The gravity-gradient torque of a point-mass Earth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GravityGradient {
    /// The gravitational parameter, m³/s².
    mu: f64,
}

impl GravityGradient {
    /// The torque of the field of gravitational parameter `mu_m3_s2`.
    pub fn new(mu_m3_s2: f64) -> Self {
        Self { mu: mu_m3_s2 }
    }

    /// τ_B for the position `r_body` (body axes, m) and inertia `inertia`.
    pub fn torque(&self, r_body: &Vector3<f64>, inertia: &nalgebra::Matrix3<f64>) -> Vector3<f64> {
        let r2 = r_body.norm_squared();
        let scale = 3.0 * self.mu / (r2 * r2 * r2.sqrt());
        r_body.cross(&(inertia * r_body)) * scale
    }
}

impl TorqueModel for GravityGradient {
    fn name(&self) -> &str {
        "gravity gradient"
    }

    fn torque_body(&self, state: &SpacecraftState) -> Vector3<f64> {
        let r_body = state.attitude.to_dcm().apply(&state.position_eci);
        self.torque(&r_body, &state.inertia_body)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::constants::GM_EARTH;
    use crate::astro::rotation::Quaternion;
    use nalgebra::Matrix3;

    /// Zero along a principal axis; the textbook single-axis value
    /// 3μ/R³ (J_y − J_x) sin θ cos θ off it.
    #[test]
    fn principal_axes_feel_none_and_a_tilt_feels_the_textbook_torque() {
        let gg = GravityGradient::new(GM_EARTH);
        let j = Matrix3::from_diagonal(&Vector3::new(10.0, 12.0, 8.0));
        let radius = 7.0e6;
        for axis in [Vector3::x(), Vector3::y(), Vector3::z()] {
            assert_eq!(gg.torque(&(axis * radius), &j), Vector3::zeros());
        }
        let theta = 0.3f64;
        let r = Vector3::new(theta.cos(), theta.sin(), 0.0) * radius;
        let expected = 3.0 * GM_EARTH / radius.powi(3) * (12.0 - 10.0) * theta.sin() * theta.cos();
        let got = gg.torque(&r, &j);
        assert!((got.z - expected).abs() <= 1e-15 * expected && got.x == 0.0 && got.y == 0.0, "{got}");
    }

    /// Against the exact torque of a body made of point masses, each pulled
    /// by the point-mass field: Σ ρₖ × (−μ mₖ (R + ρₖ)/|R + ρₖ|³), with J
    /// the masses' own inertia; to the expansion's O(ρ/R).
    #[test]
    fn matches_the_exact_torque_of_point_masses() {
        let masses = [
            (3.0, Vector3::new(0.7, 0.1, -0.2)),
            (2.0, Vector3::new(-0.4, 0.9, 0.3)),
            (4.0, Vector3::new(0.2, -0.6, 0.8)),
            (1.5, Vector3::new(-0.5, -0.3, -0.9)),
        ];
        // About the centre of mass.
        let total: f64 = masses.iter().map(|m| m.0).sum();
        let centre = masses.iter().map(|m| m.1 * m.0).sum::<Vector3<f64>>() / total;
        let points: Vec<(f64, Vector3<f64>)> = masses.iter().map(|(m, p)| (*m, p - centre)).collect();
        let inertia = points
            .iter()
            .map(|(m, p)| (Matrix3::identity() * p.norm_squared() - p * p.transpose()) * *m)
            .sum::<Matrix3<f64>>();
        let gg = GravityGradient::new(GM_EARTH);
        let attitude = Quaternion::from_axis_angle(&Vector3::new(0.3, -0.5, 0.8).normalize(), 1.1);
        let position_eci = Vector3::new(4.1e6, -3.3e6, 4.6e6);
        let r_body = attitude.to_dcm().apply(&position_eci);
        let exact = points
            .iter()
            .map(|(m, p)| {
                let s = r_body + p;
                p.cross(&(-s * (GM_EARTH * m / s.norm().powi(3))))
            })
            .sum::<Vector3<f64>>();
        let state = SpacecraftState {
            spacecraft: 0,
            time_s: 0.0,
            tt_seconds_past_j2000: 0.0,
            position_eci,
            velocity_eci: Vector3::zeros(),
            attitude,
            angular_velocity_body: Vector3::zeros(),
            mass_kg: total,
            inertia_body: inertia,
            ephemerides: crate::env::Ephemerides::NONE,
        };
        let got = gg.torque_body(&state);
        // The next term of the expansion is a few ρ/R of the first.
        let rho_over_r = points.iter().map(|(_, p)| p.norm()).fold(0.0, f64::max) / position_eci.norm();
        assert!((got - exact).norm() <= 10.0 * rho_over_r * exact.norm(), "{got} vs {exact}");
        assert!((got - exact).norm() > 1e-3 * rho_over_r * exact.norm(), "the expansion's own error is seen");
        assert!(exact.norm() > 1e-7);
    }
}
