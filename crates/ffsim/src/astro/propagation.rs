//! Two-body propagation of any conic by universal variables.
//!
//! Universal Kepler equation (Vallado, 4th ed., alg. 8 KEPLER; Battin §4.5):
//!
//! ```text
//! √μ Δt = σ0 χ² c2(ψ) + (1 − α r0) χ³ c3(ψ) + r0 χ,   ψ = α χ²,
//! σ0 = r0·v0/√μ,  α = 2/r0 − v0²/μ = 1/a
//! ```
//!
//! with the Stumpff functions `c2`, `c3`. Its left side is monotonic in χ
//! (the derivative is r/√μ·√μ = r > 0), so Newton's method is safeguarded by
//! bisection inside a bracket and converges for every conic and every Δt of
//! either sign. Elliptic Δt is first reduced modulo the period. The Lagrange
//! coefficients are
//!
//! ```text
//! f = 1 − χ² c2 / r0,          g = (σ0 χ² c2 + r0 χ (1 − ψ c3)) / √μ,
//! ḟ = √μ χ (ψ c3 − 1) / (r r0), ġ = 1 − χ² c2 / r,
//! ```
//!
//! `g` written without the `Δt − χ³c3/√μ` cancellation of the textbook form.
//!
//! Every input is either answered or rejected with a [`PropagationError`] in
//! bounded time: the scalars the formulation needs (|r0|, v0², r0·v0, α,
//! α·r0, the period, √μ Δt) are checked representable before any iteration
//! (e.g. r0 = (1e200, 0, 0) m or v0 = (1e160, 0, 0) m/s overflow |r0|² or
//! v0²), every loop has an iteration cap that returns an error, and a state
//! that does not come out finite is an error, never a NaN or an infinity.

use super::root::{newton_bisect, Convergence};
use nalgebra::Vector3;
use std::f64::consts::PI;
use thiserror::Error;

/// Why a two-body propagation could not be done.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PropagationError {
    /// Bad input (non-finite values, μ ≤ 0, zero position, rectilinear state).
    #[error("invalid two-body state: {0}")]
    InvalidState(&'static str),
    /// Finite inputs whose derived quantity (named) overflows or underflows
    /// f64, e.g. |r0|² for |r0| ≳ 1.3e154 m.
    #[error("two-body state out of range: {0} is not representable in f64")]
    OutOfRange(&'static str),
    /// Δt so large that the universal anomaly or the propagated state overflows
    /// (hyperbolic escape to ~infinity).
    #[error("propagation over {dt} s overflows the universal anomaly or the propagated state")]
    Overflow {
        /// The requested time step, s.
        dt: f64,
    },
    /// The safeguarded Newton iteration did not converge (never seen; reported
    /// rather than returning an unconverged state).
    #[error("universal-variable Kepler equation did not converge for dt = {dt} s")]
    NotConverged {
        /// The requested time step, s.
        dt: f64,
    },
}

/// Stop within 2 ulp of |χ|. Every bisection halves the bracket, so even a
/// bracket [0, far] with far/root ~ 1e300 shrinks to round-off in ~1100
/// halvings: the cap is never reached.
const CONVERGENCE: Convergence = Convergence { ulps: 2.0, floor: 1e-300, max_iterations: 2200 };

/// Halvings or doublings of the bracket end: `f64::MAX` halves to the
/// smallest subnormal in 2098 steps, so a search that needs more has no
/// representable answer.
const MAX_BRACKET_STEPS: usize = 2100;

/// Stumpff functions `c2(ψ) = (1 − cos √ψ)/ψ` and `c3(ψ) = (√ψ − sin √ψ)/√ψ³`,
/// continued to ψ ≤ 0 with cosh/sinh; power series for |ψ| < 1 where the closed
/// forms cancel.
pub fn stumpff(psi: f64) -> (f64, f64) {
    if psi.abs() < 1.0 {
        // c2 = Σ (−ψ)^k/(2k+2)!, c3 = Σ (−ψ)^k/(2k+3)!
        let (mut c2, mut c3) = (0.0, 0.0);
        let (mut t2, mut t3) = (0.5, 1.0 / 6.0);
        for k in 0..12 {
            c2 += t2;
            c3 += t3;
            let kf = k as f64;
            t2 *= -psi / ((2.0 * kf + 3.0) * (2.0 * kf + 4.0));
            t3 *= -psi / ((2.0 * kf + 4.0) * (2.0 * kf + 5.0));
        }
        (c2, c3)
    } else if psi > 0.0 {
        let s = psi.sqrt();
        let half = (0.5 * s).sin();
        (2.0 * half * half / psi, (s - s.sin()) / (psi * s))
    } else {
        let s = (-psi).sqrt();
        let half = (0.5 * s).sinh();
        (-2.0 * half * half / psi, (s.sinh() - s) / (-psi * s))
    }
}

/// `value` if it is finite, else [`PropagationError::OutOfRange`] naming it.
fn representable(value: f64, quantity: &'static str) -> Result<f64, PropagationError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(PropagationError::OutOfRange(quantity))
    }
}

/// Propagate a two-body state (m, m/s) by `dt` seconds (either sign) under the
/// gravitational parameter `mu` (m³/s²).
///
/// Errors, never a NaN: [`PropagationError::InvalidState`] for non-finite
/// inputs, μ ≤ 0 or r0 = 0, [`PropagationError::OutOfRange`] when a derived
/// scalar is not representable, [`PropagationError::Overflow`] when the result
/// is not. For |Δt| beyond ~2⁵² periods of a bound orbit the phase within the
/// revolution is below the resolution of Δt itself: the state returned is then
/// the exact one for some Δt′ within a relative 2⁻⁵² of Δt (for Δt = 1e308 s
/// in low Earth orbit, the initial state).
///
/// ```
/// use ffsim::astro::propagation::{propagate_two_body, PropagationError};
/// use nalgebra::Vector3;
/// // |r0|² overflows f64: an error at once, not an endless search.
/// let r0 = Vector3::new(1e200, 0.0, 0.0);
/// let v0 = Vector3::new(0.0, 7.5e3, 0.0);
/// assert!(matches!(propagate_two_body(3.986e14, &r0, &v0, 60.0), Err(PropagationError::OutOfRange(_))));
/// ```
pub fn propagate_two_body(
    mu: f64,
    r0: &Vector3<f64>,
    v0: &Vector3<f64>,
    dt: f64,
) -> Result<(Vector3<f64>, Vector3<f64>), PropagationError> {
    if !(mu.is_finite() && mu > 0.0) {
        return Err(PropagationError::InvalidState("mu must be positive and finite"));
    }
    if !(dt.is_finite() && r0.iter().chain(v0.iter()).all(|x| x.is_finite())) {
        return Err(PropagationError::InvalidState("non-finite position, velocity or time step"));
    }
    if r0.iter().all(|&x| x == 0.0) {
        return Err(PropagationError::InvalidState("zero position vector"));
    }
    // |r0| from |r0|², which over- or underflows first: refuse rather than
    // divide by an infinite or zero radius.
    let r0_squared = r0.norm_squared();
    if !(r0_squared.is_finite() && r0_squared >= f64::MIN_POSITIVE) {
        return Err(PropagationError::OutOfRange("|r0|²"));
    }
    let r0n = r0_squared.sqrt();
    let v0_squared = representable(v0.norm_squared(), "v0²")?;
    if dt == 0.0 {
        return Ok((*r0, *v0));
    }
    let sqrt_mu = mu.sqrt();
    let sigma0 = representable(r0.dot(v0), "r0·v0")? / sqrt_mu;
    let sigma0 = representable(sigma0, "r0·v0/√μ")?;
    let alpha = representable(2.0 / r0n - v0_squared / mu, "1/a = 2/|r0| − v0²/μ")?;
    let alpha_r0 = representable(alpha * r0n, "|r0|/a")?;

    // Reduce whole revolutions of a bound orbit (not near-parabolic ones, whose
    // period is astronomically long and would gain nothing).
    let mut dt_reduced = dt;
    if alpha_r0 > 1e-6 {
        let period = 2.0 * PI / (alpha.powf(1.5) * sqrt_mu);
        if period.is_finite() && period > 0.0 {
            dt_reduced -= period * (dt / period).round();
        }
    }
    let dt_reduced = representable(dt_reduced, "Δt modulo the period")?;
    if dt_reduced == 0.0 {
        return Ok((*r0, *v0));
    }
    let target = representable(sqrt_mu * dt_reduced, "√μ Δt")?;
    let kepler = |chi: f64| {
        let psi = alpha * chi * chi;
        let (c2, c3) = stumpff(psi);
        let chi2 = chi * chi;
        let time = sigma0 * chi2 * c2 + (1.0 - alpha_r0) * chi2 * chi * c3 + r0n * chi;
        let radius = chi2 * c2 + sigma0 * chi * (1.0 - psi * c3) + r0n * (1.0 - psi * c2);
        (time - target, radius, c2, c3, psi)
    };

    // Bracket: χ has the sign of Δt. Start from the first-order guess
    // √μΔt/r0 (at most f64::MAX), halve it while the Stumpff functions
    // overflow, then double the far end until the residual changes sign.
    // Both searches are capped: with every scalar above finite, the residual
    // is finite for small enough |χ|, so the halving ends well before the cap.
    let direction = dt_reduced.signum();
    let finite_at = |chi: f64| kepler(chi).0.is_finite();
    let mut far = direction * (target.abs() / r0n).clamp(f64::MIN_POSITIVE, f64::MAX);
    let mut halvings = 0;
    while !finite_at(far) {
        far *= 0.5;
        halvings += 1;
        if halvings > MAX_BRACKET_STEPS || far == 0.0 {
            return Err(PropagationError::Overflow { dt });
        }
    }
    let mut near = 0.0;
    let mut doublings = 0;
    while kepler(far).0 * direction < 0.0 {
        near = far;
        far *= 2.0;
        doublings += 1;
        if doublings > MAX_BRACKET_STEPS || !finite_at(far) {
            return Err(PropagationError::Overflow { dt });
        }
    }
    let (lo, hi) = if direction > 0.0 { (near, far) } else { (far, near) };
    // Newton from a Vallado-style starter, safeguarded by bisection (the
    // halving rule matters far out on a hyperbola, where the residual grows
    // like exp(√(−α) χ) and plain Newton from an overshooting guess creeps
    // down by only ~1/√(−α) per iteration).
    let start = if alpha > 0.0 && alpha_r0 > 1e-6 { sqrt_mu * dt_reduced * alpha } else { 0.5 * (lo + hi) };
    let start = if start.is_finite() { start } else { 0.5 * (lo + hi) };
    let residual = |chi: f64| {
        let (f, radius, ..) = kepler(chi);
        // An overflowed slope would make the Newton step vanish and stop the
        // iteration early; NaN forces a bisection step instead.
        (f, if radius.is_finite() { radius } else { f64::NAN })
    };
    let chi = newton_bisect(residual, lo, hi, start, CONVERGENCE).ok_or(PropagationError::NotConverged { dt })?;
    let (_, radius, c2, c3, psi) = kepler(chi);
    let chi2 = chi * chi;
    let f = 1.0 - chi2 * c2 / r0n;
    let g = (sigma0 * chi2 * c2 + r0n * chi * (1.0 - psi * c3)) / sqrt_mu;
    let fdot = sqrt_mu * chi * (psi * c3 - 1.0) / (radius * r0n);
    let gdot = 1.0 - chi2 * c2 / radius;
    let (r1, v1) = (f * r0 + g * v0, fdot * r0 + gdot * v0);
    if !(radius.is_finite() && r1.iter().chain(v1.iter()).all(|x| x.is_finite())) {
        return Err(PropagationError::Overflow { dt });
    }
    Ok((r1, v1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::constants::GM_EARTH;

    #[test]
    fn stumpff_series_matches_closed_forms() {
        // Where the series is used, |ψ| < 1, the closed forms cancel by at most
        // a factor ~20, so they still check the series to ~1e-14.
        for psi in [-0.999, -0.8, -0.5, -0.3, 0.3, 0.5, 0.8, 0.999] {
            let (c2, c3) = stumpff(psi);
            let (c2_ref, c3_ref) = if psi > 0.0 {
                let s: f64 = psi.sqrt();
                ((1.0 - s.cos()) / psi, (s - s.sin()) / s.powi(3))
            } else {
                let s: f64 = (-psi).sqrt();
                ((s.cosh() - 1.0) / -psi, (s.sinh() - s) / s.powi(3))
            };
            assert!((c2 - c2_ref).abs() < 1e-14 && (c3 - c3_ref).abs() < 1e-14, "psi {psi}");
        }
        assert_eq!(stumpff(0.0), (0.5, 1.0 / 6.0));
    }

    #[test]
    fn forward_then_backward_returns_home() {
        let r0 = Vector3::new(7.0e6, 1.0e5, -2.0e5);
        for speed in [7.0e3, 7.5e3, 10.67e3, 10.7e3, 20.0e3] {
            let v0 = Vector3::new(100.0, speed, 1000.0);
            let (r1, v1) = propagate_two_body(GM_EARTH, &r0, &v0, 12345.6).unwrap();
            let (r2, v2) = propagate_two_body(GM_EARTH, &r1, &v1, -12345.6).unwrap();
            // Round-off relative to the distance reached (up to 2.4e8 m here).
            assert!((r2 - r0).norm() < 1e-13 * r1.norm(), "speed {speed}: {}", (r2 - r0).norm());
            assert!((v2 - v0).norm() < 1e-13 * v0.norm().max(v1.norm()));
        }
    }

    /// Far out on hyperbolas (30 days, |r| up to 7e10 m) the radius agrees with
    /// Kepler's hyperbolic equation. Regression: from the overshooting end of
    /// the bracket, unsafeguarded Newton crept down the exponential branch by
    /// ~1/√(−α) per step and ran out of iterations (|r| off by up to 1e60 m).
    #[test]
    fn far_hyperbolic_radius_matches_kepler() {
        use crate::astro::kepler::hyperbolic_from_mean;
        let r0 = Vector3::new(7.0e6, 1.0e5, -2.0e5);
        let dt = 30.0 * 86400.0;
        for speed in [11.0e3, 12.0e3, 15.0e3, 30.0e3] {
            let v0 = Vector3::new(100.0, speed, 1000.0);
            let (r1, _) = propagate_two_body(GM_EARTH, &r0, &v0, dt).unwrap();
            let a = 1.0 / (2.0 / r0.norm() - v0.norm_squared() / GM_EARTH);
            let e = (((v0.norm_squared() - GM_EARTH / r0.norm()) * r0 - r0.dot(&v0) * v0) / GM_EARTH).norm();
            let f0 = (r0.dot(&v0) / (e * (-GM_EARTH * a).sqrt())).asinh();
            let m1 = e * f0.sinh() - f0 + (GM_EARTH / (-a).powi(3)).sqrt() * dt;
            let radius = a * (1.0 - e * hyperbolic_from_mean(e, m1).cosh());
            assert!(((r1.norm() - radius) / radius).abs() < 1e-12, "speed {speed}: |r| {} vs {radius}", r1.norm());
        }
    }

    /// Regression: r0 = (1e200, 0, 0) made |r0| infinite and the bracket search
    /// halved `far` forever (it never became finite); v0 = (1e160, 0, 0) did the
    /// same through v0² = ∞. Each of these finishes at once with an error.
    #[test]
    fn unrepresentable_states_are_errors_not_hangs() {
        let r = Vector3::new(7.0e6, 0.0, 0.0);
        let v = Vector3::new(0.0, 7.5e3, 0.0);
        let out_of_range = PropagationError::OutOfRange;
        let cases = [
            (GM_EARTH, Vector3::new(1e200, 0.0, 0.0), v, 60.0, out_of_range("|r0|²")),
            (GM_EARTH, Vector3::new(1.2e154, 1.2e154, 0.0), v, 60.0, out_of_range("|r0|²")),
            (GM_EARTH, Vector3::new(1e-200, 0.0, 0.0), v, 60.0, out_of_range("|r0|²")),
            (GM_EARTH, r, Vector3::new(1e160, 0.0, 0.0), 60.0, out_of_range("v0²")),
            (1e-300, Vector3::new(1e100, 0.0, 0.0), Vector3::new(1e100, 0.0, 0.0), 60.0, out_of_range("r0·v0/√μ")),
            (1e-300, r, Vector3::new(0.0, 1e5, 0.0), 60.0, out_of_range("1/a = 2/|r0| − v0²/μ")),
            (1e-290, Vector3::new(1e100, 0.0, 0.0), Vector3::new(0.0, 1e5, 0.0), 1.0, out_of_range("|r0|/a")),
            // A period of 4e-140 s: Δt/period overflows.
            (1e300, r, v, 1e300, out_of_range("Δt modulo the period")),
            (GM_EARTH, r, Vector3::new(0.0, 1e6, 0.0), 1e305, out_of_range("√μ Δt")),
        ];
        for (mu, r0, v0, dt, expected) in cases {
            assert_eq!(propagate_two_body(mu, &r0, &v0, dt), Err(expected), "r0 {r0:?}, v0 {v0:?}, mu {mu}, dt {dt}");
        }
        // Escape to |r| ~ 1e310 m: the propagated state is not representable.
        assert_eq!(
            propagate_two_body(1.0, &Vector3::new(1.0, 0.0, 0.0), &Vector3::new(0.0, 1e10, 0.0), 1e300),
            Err(PropagationError::Overflow { dt: 1e300 })
        );
    }

    /// Large but representable states still propagate (and come back).
    #[test]
    fn extreme_but_representable_states_propagate() {
        // 1e150 m and 1e-60 m/s: the norms are fine, only their squares are large.
        let r0 = Vector3::new(1e150, 2e149, 0.0);
        let v0 = Vector3::new(0.0, 1e-60, 1e-61);
        let (r1, v1) = propagate_two_body(1e300, &r0, &v0, 1e10).unwrap();
        let (r2, v2) = propagate_two_body(1e300, &r1, &v1, -1e10).unwrap();
        assert!((r2 - r0).norm() <= 1e-12 * r0.norm() && (v2 - v0).norm() <= 1e-9 * v1.norm().max(v0.norm()));
        // A hyperbola over 1e12 s (|r| ~ 1e16 m).
        let (r1, v1) =
            propagate_two_body(GM_EARTH, &Vector3::new(7e6, 0.0, 0.0), &Vector3::new(0.0, 2e4, 0.0), 1e12).unwrap();
        assert!(r1.norm() > 1e15 && v1.iter().all(|x| x.is_finite()));
    }

    #[test]
    fn bad_inputs_are_errors() {
        let r = Vector3::new(7.0e6, 0.0, 0.0);
        let v = Vector3::new(0.0, 7.5e3, 0.0);
        assert!(propagate_two_body(-1.0, &r, &v, 1.0).is_err());
        assert!(propagate_two_body(GM_EARTH, &Vector3::zeros(), &v, 1.0).is_err());
        assert!(propagate_two_body(GM_EARTH, &r, &v, f64::NAN).is_err());
    }
}
