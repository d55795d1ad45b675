//! Orbital part of the SDC model: the deputy's motion relative to a
//! Keplerian chief in the chief's Hill frame (DESIGN §6.2).
//!
//! With θ̇ = h/r_c², θ̈ = −2ṙ_c θ̇/r_c and r_d = |(r_c + x, y, z)| the exact
//! relative equations of motion (Schaub & Junkins, *Analytical Mechanics of
//! Space Systems*, eq. 14.18; an elliptic chief) are
//!
//! ```text
//! ẍ = 2θ̇ẏ + θ̈y + θ̇²x + μ/r_c² − μ(r_c + x)/r_d³ + a_x
//! ÿ = −2θ̇ẋ − θ̈x + θ̇²y − μy/r_d³ + a_y
//! z̈ = −μz/r_d³ + a_z
//! ```
//!
//! and `g(ρ, ρ̇) = A21(ρ) ρ + A22 ρ̇` exactly, with the only nonlinear term
//! split by `μ/r_c² − μr_c/r_d³ = η (r_d² − r_c²) = η (2r_c x + ρᵀρ)`,
//! `η = μ(r_d² + r_d r_c + r_c²)/(r_c² r_d³ (r_d + r_c))` (no cancellation as
//! ρ → 0). The quadratic part η ρᵀρ x̂ admits many matrix forms M(ρ)ρ; two are
//! provided, and any convex combination of them (Çimen 2008, *IFAC Proc.* 41,
//! "State-dependent Riccati equation (SDRE) control: a survey", §3: the SDC
//! forms of one f differ by E(x) with E(x)x = 0):
//!
//! - [`OrbitForm::Design`] (DESIGN §6.2): `M = η x̂ ρᵀ`, all of it in the
//!   radial row;
//! - [`OrbitForm::Symmetric`]: `M = η (ρ x̂ᵀ + x̂ ρᵀ − x I)`, symmetric like
//!   the gravity-gradient tensor it generalises, so the position block
//!   `A21 − (θ̇² I + θ̈ [ẑ×])` is symmetric (the Design form's is not).
//!
//! At ρ → 0 both reduce to Tschauner–Hempel ([`tschauner_hempel`]), and for a
//! circular chief to Clohessy–Wiltshire.

use nalgebra::{Matrix3, Vector3};

/// The chief's motion as the SDC model sees it: a Keplerian orbit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChiefMotion {
    /// Gravitational parameter, m³/s².
    pub mu: f64,
    /// Orbit radius r_c, m.
    pub radius: f64,
    /// Rate of the argument of latitude θ̇ = h/r_c², rad/s.
    pub theta_dot: f64,
    /// θ̈ = −2ṙ_c θ̇/r_c, rad/s².
    pub theta_ddot: f64,
}

impl ChiefMotion {
    /// From the chief's inertial position (m) and velocity (m/s); `None` for
    /// a rectilinear or degenerate state.
    pub fn from_state(mu: f64, position: &Vector3<f64>, velocity: &Vector3<f64>) -> Option<Self> {
        let radius = position.norm();
        let h = position.cross(velocity).norm();
        if !(radius > 0.0 && h > 0.0 && radius.is_finite() && h.is_finite()) {
            return None;
        }
        let radial_rate = position.dot(velocity) / radius;
        let theta_dot = h / (radius * radius);
        Some(Self { mu, radius, theta_dot, theta_ddot: -2.0 * radial_rate * theta_dot / radius })
    }
}

/// The matrix form of the quadratic gravity term (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OrbitForm {
    /// `η x̂ ρᵀ` (DESIGN §6.2).
    Design,
    /// `η (ρ x̂ᵀ + x̂ ρᵀ − x I)`, symmetric.
    Symmetric,
}

/// The coefficients of one instant: `A21(ρ)` and the constant Coriolis block
/// `A22`, so that `ρ̈ = A21 ρ + A22 ρ̇ + a`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitCoefficients {
    pub a21: Matrix3<f64>,
    pub a22: Matrix3<f64>,
}

/// `(μ/r_d³, η)` at ρ.
fn gravity_factors(chief: &ChiefMotion, rho: &Vector3<f64>) -> (f64, f64) {
    let rc = chief.radius;
    let rd = ((rc + rho.x).powi(2) + rho.y * rho.y + rho.z * rho.z).sqrt();
    let mu_rd3 = chief.mu / (rd * rd * rd);
    let eta = chief.mu * (rd * rd + rd * rc + rc * rc) / (rc * rc * rd * rd * rd * (rd + rc));
    (mu_rd3, eta)
}

/// The Coriolis block `[[0, 2θ̇, 0], [−2θ̇, 0, 0], [0, 0, 0]]`.
fn coriolis(chief: &ChiefMotion) -> Matrix3<f64> {
    let w2 = 2.0 * chief.theta_dot;
    Matrix3::new(0.0, w2, 0.0, -w2, 0.0, 0.0, 0.0, 0.0, 0.0)
}

/// `A21(ρ)`, `A22` for the convex combination `α·Design + (1 − α)·Symmetric`
/// (`alpha` in [0, 1]; 1 is the DESIGN form).
pub fn coefficients(chief: &ChiefMotion, rho: &Vector3<f64>, alpha: f64) -> OrbitCoefficients {
    let (mu_rd3, eta) = gravity_factors(chief, rho);
    let (w, wd, rc) = (chief.theta_dot, chief.theta_ddot, chief.radius);
    let (x, y, z) = (rho.x, rho.y, rho.z);
    // Frame terms and the parts common to both forms: θ̇²ρ − μρ/r_d³ on the
    // diagonal, θ̈ coupling, and 2r_c η x in the radial row.
    let mut a21 = Matrix3::new(w * w - mu_rd3 + 2.0 * eta * rc, wd, 0.0, -wd, w * w - mu_rd3, 0.0, 0.0, 0.0, -mu_rd3);
    // The quadratic term η ρᵀρ x̂ as M ρ.
    let design = Matrix3::new(x, y, z, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let symmetric = Matrix3::new(x, y, z, y, -x, 0.0, z, 0.0, -x);
    a21 += (design * alpha + symmetric * (1.0 - alpha)) * eta;
    OrbitCoefficients { a21, a22: coriolis(chief) }
}

/// `g(ρ, ρ̇)`, the relative acceleration without control (the right-hand side
/// of the module's equations, evaluated directly).
pub fn relative_acceleration(chief: &ChiefMotion, rho: &Vector3<f64>, rho_dot: &Vector3<f64>) -> Vector3<f64> {
    let (mu, rc, w, wd) = (chief.mu, chief.radius, chief.theta_dot, chief.theta_ddot);
    let rd3 = ((rc + rho.x).powi(2) + rho.y * rho.y + rho.z * rho.z).powf(1.5);
    Vector3::new(
        2.0 * w * rho_dot.y + wd * rho.y + w * w * rho.x + mu / (rc * rc) - mu * (rc + rho.x) / rd3,
        -2.0 * w * rho_dot.x - wd * rho.x + w * w * rho.y - mu * rho.y / rd3,
        -mu * rho.z / rd3,
    )
}

/// The linearisation at ρ = 0 (Tschauner–Hempel in time, Hill axes):
/// `A21 = [[θ̇² + 2μ/r_c³, θ̈, 0], [−θ̈, θ̇² − μ/r_c³, 0], [0, 0, −μ/r_c³]]`,
/// the Coriolis `A22`. For a circular chief θ̇² = μ/r_c³ = n², θ̈ = 0: the
/// Clohessy–Wiltshire matrices.
pub fn tschauner_hempel(chief: &ChiefMotion) -> OrbitCoefficients {
    let (w, wd) = (chief.theta_dot, chief.theta_ddot);
    let k = chief.mu / chief.radius.powi(3);
    OrbitCoefficients {
        a21: Matrix3::new(w * w + 2.0 * k, wd, 0.0, -wd, w * w - k, 0.0, 0.0, 0.0, -k),
        a22: coriolis(chief),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::constants::GM_EARTH;
    use crate::astro::hill::HillFrame;

    fn chief(e: f64) -> ChiefMotion {
        // Perigee radius 7000 km, at true anomaly 1 rad (ṙ ≠ 0 when e ≠ 0).
        let p = 7.0e6 * (1.0 + e);
        let nu: f64 = 1.0;
        let r = p / (1.0 + e * nu.cos());
        let h = (GM_EARTH * p).sqrt();
        let theta_dot = h / (r * r);
        let r_dot = (GM_EARTH / p).sqrt() * e * nu.sin();
        ChiefMotion { mu: GM_EARTH, radius: r, theta_dot, theta_ddot: -2.0 * r_dot * theta_dot / r }
    }

    fn states() -> Vec<(Vector3<f64>, Vector3<f64>)> {
        let mut out = Vec::new();
        let mut rng = crate::random::SeededRng::new(0x2545_f491_4f6c_dd1d);
        for scale in [1.0, 1e3, 1e5] {
            for _ in 0..20 {
                out.push((rng.vector(scale), rng.vector(scale * 1e-3)));
            }
        }
        out
    }

    /// Every form and convex combination reproduces g(ρ, ρ̇) to round-off.
    #[test]
    fn every_form_reproduces_the_nonlinear_acceleration() {
        for e in [0.0, 0.1, 0.811] {
            let c = chief(e);
            for (rho, rho_dot) in states() {
                let g = relative_acceleration(&c, &rho, &rho_dot);
                // The size of the terms that cancel: θ̇²|ρ| and μ/r_c²·|ρ|/r_c.
                let scale = (c.theta_dot.powi(2) + c.mu / c.radius.powi(3)) * rho.norm()
                    + c.theta_dot * rho_dot.norm()
                    + c.theta_ddot.abs() * rho.norm();
                // The direct form subtracts two accelerations of size μ/r_c²:
                // its rounding is a floor.
                let floor = 4.0 * f64::EPSILON * c.mu / c.radius.powi(2);
                for alpha in [0.0, 0.3, 1.0] {
                    let k = coefficients(&c, &rho, alpha);
                    let sdc = k.a21 * rho + k.a22 * rho_dot;
                    let err = (sdc - g).norm();
                    assert!(err <= 1e-14 * scale + floor, "e = {e}, α = {alpha}: {:e}", err / scale);
                }
            }
        }
    }

    /// The direct right-hand side against an independent derivation: the ECI
    /// two-body accelerations of chief and deputy, differenced and taken into
    /// the rotating Hill frame by [`HillFrame`] (Casotto's frame rates).
    #[test]
    fn relative_acceleration_matches_the_inertial_difference() {
        let (r, v) = (Vector3::new(7.1e6, -0.4e6, 0.9e6), Vector3::new(600.0, 7.2e3, -1.4e3));
        let gravity = |p: &Vector3<f64>| -GM_EARTH * p / p.norm().powi(3);
        let a = gravity(&r);
        // Jerk of the two-body motion: d/dt(−μr/r³) = −μ(v/r³ − 3(r·v)r/r⁵).
        let jerk = -GM_EARTH * (v / r.norm().powi(3) - 3.0 * r.dot(&v) * r / r.norm().powi(5));
        let frame = HillFrame::new(&r, &v, &a, &jerk).unwrap();
        let c = ChiefMotion::from_state(GM_EARTH, &r, &v).unwrap();
        for (rho, rho_dot) in states() {
            let (dr, _) = frame.relative_from_hill(&rho, &rho_dot);
            let da = gravity(&(r + dr)) - a;
            let expected = frame.relative_acceleration_to_hill(&da, &rho, &rho_dot);
            let got = relative_acceleration(&c, &rho, &rho_dot);
            let scale = c.mu / c.radius.powi(3) * rho.norm() + c.theta_dot * rho_dot.norm();
            // Both difference accelerations of size |a|: that rounding is the floor.
            let floor = 8.0 * f64::EPSILON * a.norm();
            let err = (got - expected).norm();
            assert!(err <= 1e-12 * scale + floor, "{:e} of {scale:e}", err);
        }
    }

    /// At ρ → 0 every form is Tschauner–Hempel; for e = 0 Clohessy–Wiltshire.
    #[test]
    fn reduces_to_tschauner_hempel_and_clohessy_wiltshire() {
        for e in [0.0, 0.3, 0.811] {
            let c = chief(e);
            let th = tschauner_hempel(&c);
            for alpha in [0.0, 0.5, 1.0] {
                let k = coefficients(&c, &Vector3::zeros(), alpha);
                assert!((k.a21 - th.a21).norm() <= 1e-15 * th.a21.norm(), "e = {e}");
                assert_eq!(k.a22, th.a22);
                // Continuity: 1 mm away, the difference is O(|ρ|/r_c).
                let near = coefficients(&c, &Vector3::new(1e-3, -1e-3, 1e-3), alpha);
                assert!((near.a21 - th.a21).norm() <= 1e-8 * th.a21.norm());
            }
        }
        let c = chief(0.0);
        let n2 = c.mu / c.radius.powi(3);
        assert!((c.theta_dot.powi(2) - n2).abs() <= 1e-15 * n2 && c.theta_ddot == 0.0);
        let cw = Matrix3::new(3.0 * n2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -n2);
        assert!((tschauner_hempel(&c).a21 - cw).norm() <= 1e-15 * n2 * 4.0);
    }

    /// The Symmetric form's position block (frame terms removed) is symmetric.
    #[test]
    fn the_symmetric_form_is_symmetric() {
        let c = chief(0.5);
        for (rho, _) in states() {
            let k = coefficients(&c, &rho, 0.0);
            let w2 = c.theta_dot.powi(2);
            let frame = Matrix3::new(w2, c.theta_ddot, 0.0, -c.theta_ddot, w2, 0.0, 0.0, 0.0, 0.0);
            let gravity = k.a21 - frame;
            assert!((gravity - gravity.transpose()).norm() <= 1e-15 * gravity.norm());
        }
    }
}
