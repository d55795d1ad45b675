//! Anomalies and Kepler's equation for every conic.
//!
//! - Ellipse (0 ≤ e < 1): `M = E − e sin E` (Vallado, 4th ed., eq. 2-4);
//! - parabola (e = 1): Barker's equation `M_p = D + D³/3`, `D = tan(ν/2)`,
//!   `M_p = n_p (t − T)` with the parabolic mean motion `n_p = 2√(μ/p³)`
//!   (Vallado §2.2.4);
//! - hyperbola (e > 1): `M = e sinh F − F` (Vallado eq. 2-37).
//!
//! The elliptic and hyperbolic equations are solved by Newton's method
//! safeguarded by bisection inside a bracket that provably contains the single
//! root (`|E − M| ≤ e`; `asinh(M/e) ≤ F ≤ asinh(M/(e − 1))` for M > 0), so the
//! iteration converges for every e and M, including e → 1 and |M| ≫ 1.
//! Barker's equation is solved in closed form: with `D = 2 sinh t`,
//! `D³ + 3D = 2 sinh 3t`, hence `D = 2 sinh(asinh(3M_p/2)/3)`, polished by
//! one Newton step.
//!
//! Every finite input has an answer (the solvers are total):
//!
//! - the elliptic M is reduced modulo 2π with the exact `fmod`, and
//!   `E = M + (E₀ − M₀)` is rebuilt from the reduced pair (E₀, M₀), so
//!   `E − M = e sin E ∈ [−e, e]` holds for any |M| up to `f64::MAX` (beyond
//!   2⁵² rad the anomaly within the revolution is below the resolution of M
//!   itself, and E, ν equal M to within a few ulp);
//! - for a hyperbolic root F ≥ 30 (`M ≳ e·5e12`) the equation is solved in
//!   logarithmic form, `F = ln(M + F) − ln(e/2) + ln(1 + e·e^(−F)/(2(M + F)))`
//!   (exact: it is `e sinh F = M + F` with `e^F` isolated), by fixed-point
//!   iteration, which contracts by `1/(M + F) < 2e-13` per step. Neither
//!   `e sinh F` nor the bracket `asinh(M/(e − 1))` is ever formed there, so
//!   nothing overflows even when F exceeds 710 (where sinh F does): for
//!   |M| → ∞, `F ≈ sign(M) ln(2|M|/e)`;
//! - for |M_p| ≥ 1e30 Barker's D is `cbrt(3 M_p)` (D³/3 then exceeds D by a
//!   factor 1e20, far below rounding), formed without overflow.
//!
//! The `try_*` solvers return a [`KeplerError`] for a non-finite M or an
//! eccentricity outside their conic's range; the plain ones return NaN there
//! (like `f64::sqrt(-1.0)`) and are otherwise identical.

use super::root::{newton_bisect, Convergence};
use std::f64::consts::{PI, TAU};
use thiserror::Error;

/// Stop within 4 ulp of max(|x|, 1); the bisection alone needs < 70 iterations.
const CONVERGENCE: Convergence = Convergence { ulps: 4.0, floor: 1.0, max_iterations: 200 };

/// Below this |M| the elliptic root is found to 4 ulp of itself (it can be
/// as small as M/(1 − e)), not of max(|E|, 1).
const SMALL_MEAN_ANOMALY: f64 = 1e-3;
const RELATIVE_CONVERGENCE: Convergence = Convergence { ulps: 4.0, floor: 0.0, max_iterations: 200 };

/// x − sin x without cancellation: its Taylor series below |x| = 1/2
/// (through x¹⁹: the next term is below 10⁻²² of the sum), the difference
/// above (which loses at most 25 of the 2⁵² of its ulps).
fn x_minus_sin(x: f64) -> f64 {
    if x.abs() >= 0.5 {
        return x - x.sin();
    }
    // x³ Σ_{k=1..9} (−1)^{k+1} x^{2k−2}/(2k+1)!, nested: each term is the
    // one before times −x²/((2k)(2k+1)).
    let x2 = x * x;
    let mut inner = 1.0;
    for k in (2..=9).rev() {
        let n = f64::from(2 * k);
        inner = 1.0 - x2 / (n * (n + 1.0)) * inner;
    }
    x * x2 * inner / 6.0
}

/// Above this hyperbolic anomaly (estimated by the asymptote `ln(2M/e)`, a
/// lower bound of the root) Kepler's hyperbolic equation is solved in
/// logarithmic form.
const LOG_FORM_ABOVE: f64 = 30.0;

/// Fixed-point iterations of the logarithmic form: each gains ≥ 12 digits, so
/// 3 reach round-off; the cap only guards against a 1-ulp limit cycle.
const LOG_FORM_ITERATIONS: usize = 16;

/// From this |M_p| on, Barker's equation is `D³/3 = M_p` to within 1e-20.
const BARKER_CUBIC_ABOVE: f64 = 1e30;

/// Why Kepler's equation was not solved.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum KeplerError {
    /// The eccentricity is not finite or outside the solver's conic.
    #[error("eccentricity {e} is outside {expected}")]
    Eccentricity {
        /// The eccentricity given.
        e: f64,
        /// The range the solver accepts, e.g. "[0, 1) (an ellipse)".
        expected: &'static str,
    },
    /// The mean anomaly is NaN or infinite.
    #[error("mean anomaly {0} is not finite")]
    MeanAnomaly(f64),
    /// The safeguarded iteration hit its cap (never seen; reported rather than
    /// returning an unconverged anomaly).
    #[error("Kepler's equation did not converge for e = {e}, M = {mean_anomaly}")]
    NotConverged {
        /// Eccentricity.
        e: f64,
        /// Mean anomaly, rad.
        mean_anomaly: f64,
    },
}

fn finite_mean_anomaly(mean_anomaly: f64) -> Result<f64, KeplerError> {
    if mean_anomaly.is_finite() {
        Ok(mean_anomaly)
    } else {
        Err(KeplerError::MeanAnomaly(mean_anomaly))
    }
}

/// Eccentric anomaly E (rad) from the mean anomaly M (rad), 0 ≤ e < 1.
///
/// The result is in the same 2π-revolution as `mean_anomaly` (E − M ∈ [−e, e]).
/// NaN for an e outside [0, 1) or a non-finite M ([`try_eccentric_from_mean`]
/// says why).
///
/// ```
/// // Vallado (4th ed.) example 2-1: M = 235.4°, e = 0.4 → E = 220.512074767522°.
/// let e = ffsim::astro::kepler::eccentric_from_mean(0.4, 235.4_f64.to_radians());
/// assert!((e.to_degrees() - 220.512_074_767_522).abs() < 1e-9);
/// ```
pub fn eccentric_from_mean(e: f64, mean_anomaly: f64) -> f64 {
    try_eccentric_from_mean(e, mean_anomaly).unwrap_or(f64::NAN)
}

/// [`eccentric_from_mean`], with a typed error for e ∉ [0, 1) or a non-finite M.
///
/// ```
/// use ffsim::astro::kepler::{try_eccentric_from_mean, KeplerError};
/// assert!(matches!(try_eccentric_from_mean(1.0, 0.5), Err(KeplerError::Eccentricity { .. })));
/// // Any finite M has an answer, E − M = e sin E ∈ [−e, e].
/// let big = try_eccentric_from_mean(0.5, 1e300).unwrap();
/// assert!((big - 1e300).abs() <= 0.5 + 1e300 * f64::EPSILON);
/// ```
pub fn try_eccentric_from_mean(e: f64, mean_anomaly: f64) -> Result<f64, KeplerError> {
    if !(0.0..1.0).contains(&e) {
        return Err(KeplerError::Eccentricity { e, expected: "[0, 1) (an ellipse)" });
    }
    let mean_anomaly = finite_mean_anomaly(mean_anomaly)?;
    // Reduce to [−π, π] so the bracket and the starter are well scaled. `%` is
    // exact (fmod): no rounding of M − k·2π, even for |M| ~ 1e308.
    let m = if mean_anomaly.abs() <= PI {
        mean_anomaly
    } else {
        let r = mean_anomaly % TAU;
        if r > PI {
            r - TAU
        } else if r < -PI {
            r + TAU
        } else {
            r
        }
    };
    // The residual as (1 − e)E + e(E − sin E) − M (1 − e exact, E − sin E by
    // its series near 0, 1 − cos E = 2 sin²(E/2)): no cancellation at
    // periapsis even for e → 1, where E − e sin E loses every digit.
    let one_minus_e = 1.0 - e;
    let residual = |x: f64| {
        let half = (0.5 * x).sin();
        (one_minus_e * x + e * x_minus_sin(x) - m, one_minus_e + 2.0 * e * half * half)
    };
    // The root has the sign of M (|M| ≤ π): the bracket on that side.
    let (lo, hi) = if m >= 0.0 { ((m - e).max(0.0), m + e) } else { (m - e, (m + e).min(0.0)) };
    let (start, convergence) = if m.abs() < SMALL_MEAN_ANOMALY {
        // Near periapsis the root may be far below 1 (M/(1 − e) for M → 0):
        // Newton from above it, from the smaller of the two upper bounds of
        // the convex residual, (1 − e)E ≤ M and eE³/6·(1 − E²/20) ≤ M, to a
        // tolerance relative to E itself.
        let bound = (m.abs() / one_minus_e).min((6.0 * m.abs() / e).cbrt() * 1.1);
        (bound.copysign(m), RELATIVE_CONVERGENCE)
    } else {
        // Danby's starter, E0 = M + 0.85 e sign(sin M), inside |E − M| ≤ e.
        (m + 0.85 * e * m.sin().signum(), CONVERGENCE)
    };
    let x = newton_bisect(residual, lo, hi, start, convergence).ok_or(KeplerError::NotConverged { e, mean_anomaly })?;
    // Back to the revolution of M: E − M = E₀ − M₀ = e sin E.
    Ok(if m == mean_anomaly { x } else { mean_anomaly + (x - m) })
}

/// Hyperbolic anomaly F from the hyperbolic mean anomaly M = e sinh F − F, e > 1.
///
/// NaN for e ≤ 1 or non-finite e or M ([`try_hyperbolic_from_mean`] says why).
pub fn hyperbolic_from_mean(e: f64, mean_anomaly: f64) -> f64 {
    try_hyperbolic_from_mean(e, mean_anomaly).unwrap_or(f64::NAN)
}

/// [`hyperbolic_from_mean`], with a typed error for e ≤ 1 (or not finite) or a
/// non-finite M. Every finite M has an answer, up to `±f64::MAX`.
///
/// ```
/// use ffsim::astro::kepler::try_hyperbolic_from_mean;
/// // Far out, F ≈ ln(2M/e).
/// let f = try_hyperbolic_from_mean(1.5, 1e308).unwrap();
/// assert!((f - (1e308_f64.ln() + (2.0_f64 / 1.5).ln())).abs() < 1e-12 * f);
/// ```
pub fn try_hyperbolic_from_mean(e: f64, mean_anomaly: f64) -> Result<f64, KeplerError> {
    if !(e > 1.0 && e.is_finite()) {
        return Err(KeplerError::Eccentricity { e, expected: "(1, ∞) (a hyperbola)" });
    }
    let mean_anomaly = finite_mean_anomaly(mean_anomaly)?;
    let m = mean_anomaly.abs();
    if m == 0.0 {
        return Ok(0.0);
    }
    let not_converged = KeplerError::NotConverged { e, mean_anomaly };
    // ln(2M/e) ≤ F, formed without overflowing 2M.
    let ln_half_e = (0.5 * e).ln();
    let asymptote = m.ln() - ln_half_e;
    let x = if asymptote >= LOG_FORM_ABOVE {
        hyperbolic_log_form(m, ln_half_e, 0.5 * e, asymptote).ok_or(not_converged)?
    } else {
        // Here F < 30 + ln(e/(e − 1)) < 67, so sinh and the bracket are finite;
        // only e·cosh F can overflow (e ≳ 1e295), and an infinite slope is
        // replaced by NaN so that the step is a bisection, not a false stop.
        let residual = |x: f64| {
            let slope = e * x.cosh() - 1.0;
            (e * x.sinh() - x - m, if slope.is_finite() { slope } else { f64::NAN })
        };
        let (lo, hi) = ((m / e).asinh(), (m / (e - 1.0)).asinh());
        // Starter: the large-M asymptote ln(2M/e) or the small-M linear solution.
        let start = if m > 6.0 * e { asymptote } else { m / (e - 1.0) };
        newton_bisect(residual, lo, hi, start, CONVERGENCE).ok_or(not_converged)?
    };
    Ok(x.copysign(mean_anomaly))
}

/// The root F ≥ `start` ≥ 30 of `e sinh F = m + F` by the fixed point
/// `F = ln(m + F) − ln(e/2) + ln_1p((e/2)·e^(−F)/(m + F))`; None at the cap.
fn hyperbolic_log_form(m: f64, ln_half_e: f64, half_e: f64, start: f64) -> Option<f64> {
    let mut f = start;
    for _ in 0..LOG_FORM_ITERATIONS {
        let next = (m + f).ln() - ln_half_e + (half_e * (-f).exp() / (m + f)).ln_1p();
        if (next - f).abs() <= 4.0 * f64::EPSILON * next {
            return Some(next);
        }
        f = next;
    }
    None
}

/// Parabolic anomaly `D = tan(ν/2)` from Barker's mean anomaly `M_p = D + D³/3`.
///
/// NaN for a non-finite M_p ([`try_parabolic_from_mean`] says why).
pub fn parabolic_from_mean(mean_anomaly: f64) -> f64 {
    try_parabolic_from_mean(mean_anomaly).unwrap_or(f64::NAN)
}

/// [`parabolic_from_mean`], with a typed error for a non-finite M_p. Every
/// finite M_p has an answer, up to `±f64::MAX`.
///
/// ```
/// let d = ffsim::astro::kepler::try_parabolic_from_mean(f64::MAX).unwrap();
/// assert!((d / (3.0 * (f64::MAX / 8.0)).cbrt() - 2.0).abs() < 4.0 * f64::EPSILON);
/// ```
pub fn try_parabolic_from_mean(mean_anomaly: f64) -> Result<f64, KeplerError> {
    let mean_anomaly = finite_mean_anomaly(mean_anomaly)?;
    if mean_anomaly.abs() >= BARKER_CUBIC_ABOVE {
        // D = cbrt(3 M_p) = 2 cbrt(3 M_p / 8): the division by 8 is exact and
        // keeps 3 M_p finite up to f64::MAX.
        return Ok(2.0 * (3.0 * (mean_anomaly / 8.0)).cbrt());
    }
    let d = 2.0 * ((1.5 * mean_anomaly).asinh() / 3.0).sinh();
    // One Newton step removes the error amplified by sinh for large |M|.
    Ok(d - (mean_from_parabolic(d) - mean_anomaly) / (1.0 + d * d))
}

/// Beyond this |E| (rad) an ulp of E is ≥ 1 rad and the revolution count
/// cannot be carried separately.
const LARGE_ANGLE: f64 = 4_503_599_627_370_496.0; // 2^52

/// True anomaly from the eccentric anomaly (ellipse), in the same revolution.
///
/// For |E| > 2⁵² rad, `ν = E + 2δ` with `δ = ν/2 − E/2 ∈ (−π/2, π/2)` the angle
/// between the vectors `(cos, sin)(E/2)` and `(√(1−e) cos, √(1+e) sin)(E/2)`,
/// which needs no revolution count (and cannot overflow at |E| ~ `f64::MAX`).
pub fn true_from_eccentric(e: f64, eccentric: f64) -> f64 {
    let half = 0.5 * eccentric;
    if eccentric.abs() > LARGE_ANGLE {
        let (s, c) = half.sin_cos();
        let (k_minus, k_plus) = ((1.0 - e).sqrt(), (1.0 + e).sqrt());
        let delta = (s * c * (k_plus - k_minus)).atan2(k_minus * c * c + k_plus * s * s);
        return eccentric + 2.0 * delta;
    }
    let turns = (eccentric / (2.0 * PI)).round();
    let nu = 2.0 * ((1.0 + e).sqrt() * half.sin()).atan2((1.0 - e).sqrt() * half.cos());
    // atan2 gives (−2π, 2π]; bring it to the revolution of E.
    let nu = nu - 2.0 * PI * ((nu - (eccentric - turns * 2.0 * PI)) / (2.0 * PI)).round();
    nu + turns * 2.0 * PI
}

/// Eccentric anomaly from the true anomaly (ellipse), E ∈ (−π, π] for ν ∈ (−π, π].
pub fn eccentric_from_true(e: f64, nu: f64) -> f64 {
    let half = 0.5 * nu;
    2.0 * ((1.0 - e).sqrt() * half.sin()).atan2((1.0 + e).sqrt() * half.cos())
}

/// True anomaly from the hyperbolic anomaly: `tan(ν/2) = √((e+1)/(e−1)) tanh(F/2)`.
pub fn true_from_hyperbolic(e: f64, f: f64) -> f64 {
    2.0 * (((e + 1.0) / (e - 1.0)).sqrt() * (0.5 * f).tanh()).atan()
}

/// Hyperbolic anomaly from the true anomaly (|ν| below the asymptote angle).
pub fn hyperbolic_from_true(e: f64, nu: f64) -> f64 {
    2.0 * (((e - 1.0) / (e + 1.0)).sqrt() * (0.5 * nu).tan()).atanh()
}

/// True anomaly from the parabolic anomaly D = tan(ν/2).
pub fn true_from_parabolic(d: f64) -> f64 {
    2.0 * d.atan()
}

/// Mean anomaly of the ellipse, `M = E − e sin E`.
pub fn mean_from_eccentric(e: f64, eccentric: f64) -> f64 {
    eccentric - e * eccentric.sin()
}

/// Hyperbolic mean anomaly, `M = e sinh F − F`.
pub fn mean_from_hyperbolic(e: f64, f: f64) -> f64 {
    e * f.sinh() - f
}

/// Barker's mean anomaly, `M_p = D + D³/3`.
pub fn mean_from_parabolic(d: f64) -> f64 {
    d + d * d * d / 3.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Elliptic residual over the whole (e, M) grid the issue asks for.
    #[test]
    fn elliptic_residual_below_1e14() {
        let mut worst: f64 = 0.0;
        for i in 0..=400 {
            let e = 0.999 * i as f64 / 400.0;
            for j in 0..=400 {
                let m = -PI + 2.0 * PI * j as f64 / 400.0;
                let ecc = eccentric_from_mean(e, m);
                worst = worst.max((ecc - e * ecc.sin() - m).abs());
            }
        }
        // Near-parabolic corner, where the derivative 1 − e cos E vanishes.
        for k in 0..200 {
            let m = 1e-12 * 10f64.powf(k as f64 / 20.0);
            for e in [0.999, 0.9999, 0.999_999_999] {
                let ecc = eccentric_from_mean(e, m);
                worst = worst.max((ecc - e * ecc.sin() - m).abs());
            }
        }
        assert!(worst <= 1e-14, "worst elliptic residual {worst:e}");
    }

    /// Near periapsis with e → 1 (a review's case: e = 1 − 10⁻⁹, M = 1e-300
    /// came out negative): E has the sign of M and the relative accuracy of
    /// the small-E expansion M = (1 − e)E + eE³/6 − eE⁵/120, whose root is
    /// found here independently by bisection in that form; and x − sin x
    /// against its direct difference where that is exact enough.
    #[test]
    fn tiny_mean_anomalies_near_the_parabola() {
        let mut compared = 0;
        for e in [0.0, 0.5, 0.999, 0.999_999_999] {
            for m in [1e-300, 1e-200, 1e-30, 1e-12, 1e-6, 9.9e-4] {
                for m in [m, -m] {
                    let big_e = eccentric_from_mean(e, m);
                    assert!(big_e.signum() == m.signum() && big_e.abs() >= m.abs(), "e {e}, M {m:e}: E {big_e:e}");
                    // The expansion's root by bisection, compared where the
                    // next term, eE⁷/5040, is below 1e-15 of the retained
                    // (1 − e)E + eE³/6.
                    let series = |x: f64| (1.0 - e) * x + e * x * x * x / 6.0 * (1.0 - x * x / 20.0) - m.abs();
                    let (mut lo, mut hi) = (0.0, m.abs() / (1.0 - e).max(1e-300));
                    hi = hi.min(1.0);
                    for _ in 0..2000 {
                        let mid = 0.5 * (lo + hi);
                        if mid == lo || mid == hi {
                            break;
                        }
                        if series(mid) > 0.0 {
                            hi = mid
                        } else {
                            lo = mid
                        }
                    }
                    let root = 0.5 * (lo + hi);
                    if e * root.powi(6) / 5040.0 <= 1e-15 * (1.0 - e + e * root * root / 6.0) {
                        compared += 1;
                        assert!(
                            (big_e.abs() - root).abs() <= 1e-13 * root,
                            "e {e}, M {m:e}: E {big_e:e}, expansion {root:e}"
                        );
                    }
                }
            }
        }
        assert!(compared >= 30, "{compared} cases compared");
        // Where the direct difference is exact to its rounding (2 ulp of x).
        for x in [1e-3, 0.1, 0.3, 0.49, 0.5, 0.7, 2.0] {
            let direct = x - f64::sin(x);
            assert!((x_minus_sin(x) - direct).abs() <= 2.0 * f64::EPSILON * x, "{x}");
            assert_eq!(x_minus_sin(-x), -x_minus_sin(x));
        }
        assert_eq!(eccentric_from_mean(0.999_999_999, 0.0), 0.0);
    }

    /// Hyperbolic residual, relative to max(1, |M|) because |M| up to 1000 has an
    /// ulp of 1.1e-13: e ∈ (1, 10], |M| ≤ 1000.
    #[test]
    fn hyperbolic_residual_below_1e14() {
        let mut worst: f64 = 0.0;
        for i in 1..=300 {
            let e = 1.0 + 9.0 * (i as f64 / 300.0).powi(2);
            for j in 0..=400 {
                let m = -1000.0 + 2000.0 * (j as f64 / 400.0);
                let f = hyperbolic_from_mean(e, m);
                worst = worst.max((e * f.sinh() - f - m).abs() / m.abs().max(1.0));
            }
        }
        for e in [1.000_001, 1.0001, 1.01] {
            for k in 0..100 {
                let m = 1e-10 * 10f64.powf(k as f64 / 8.0);
                let f = hyperbolic_from_mean(e, m);
                worst = worst.max((e * f.sinh() - f - m).abs() / m.abs().max(1.0));
            }
        }
        assert!(worst <= 1e-14, "worst hyperbolic residual {worst:e}");
    }

    /// Regression: e = 1.5, M = 1e308 overflowed the bracket `asinh(M/(e − 1))`
    /// and hit an `unreachable!` (a panic that ended `ffsim eval`). Every
    /// finite M now has an F, checked against the equation in logarithmic form
    /// (`ln(e sinh F) = ln(M + F)`, exact to round-off: no overflow), with
    /// ln(e sinh F) = ln(e/2) + F + ln(1 − e^(−2F)).
    #[test]
    fn hyperbolic_is_total_up_to_f64_max() {
        let eccentricities = [1.0 + f64::EPSILON, 1.0 + 1e-9, 1.000_001, 1.5, 3.0, 1e3, 1e100, 1e300, f64::MAX];
        let means = [1e-300, 1.0, 1e3, 1e13, 1e15, 1e50, 1e100, 1e200, 1e300, 1e307, 1e308, 1.5e308, f64::MAX];
        for e in eccentricities {
            for m in means.iter().flat_map(|&m| [m, -m]) {
                let f = try_hyperbolic_from_mean(e, m).unwrap_or_else(|err| panic!("e {e:e}, M {m:e}: {err}"));
                assert!(f.is_finite() && f.signum() == m.signum(), "e {e:e}, M {m:e}: F {f}");
                let (f, m) = (f.abs(), m.abs());
                let direct = e * f.sinh();
                let error = if f <= 30.0 && direct.is_finite() {
                    (direct - f - m).abs() / m.max(1.0)
                } else {
                    // Relative residual of e sinh F = M + F (≈ the log difference).
                    let ln_lhs = (0.5 * e).ln() + f + (-(-2.0 * f).exp()).ln_1p();
                    (ln_lhs - (m + f).ln()).abs()
                };
                // F has an ulp of up to 1.1e-13 (F ≤ 710): that much relative
                // residual is the resolution of F itself.
                let tolerance = 1e-14f64.max(8.0 * f64::EPSILON * f);
                assert!(error <= tolerance, "e {e:e}, M {m:e}: F {f}, residual {error:e}");
                if m / e > 1e20 {
                    // The asymptote ln(2M/e) (e^(−F) and F/M below 1e-20).
                    let asymptote = m.ln() - (0.5 * e).ln();
                    assert!((f - asymptote).abs() <= 4.0 * f64::EPSILON * f + 1e-15, "e {e:e}, M {m:e}");
                }
            }
        }
        // The case of the report, through the plain function.
        assert!((hyperbolic_from_mean(3.0, 1e308) - (1e308_f64.ln() + (2.0_f64 / 3.0).ln())).abs() < 1e-12);
        assert!((hyperbolic_from_mean(1.5, -1e308) + (1e308_f64.ln() + (2.0_f64 / 1.5).ln())).abs() < 1e-12);
    }

    /// |M| up to f64::MAX: E − M = e sin E ∈ [−e, e] (to the rounding of M),
    /// and ν stays in the revolution of E.
    #[test]
    fn elliptic_is_total_up_to_f64_max() {
        for e in [0.0, 0.3, 0.999, 1.0 - f64::EPSILON / 2.0] {
            for m in [7.0, 1e3, 1e15, 4.6e15, 1e16, 1e100, 1e300, 1e308, f64::MAX].iter().flat_map(|&m| [m, -m]) {
                let big_e = try_eccentric_from_mean(e, m).unwrap();
                let slack = 2.0 * f64::EPSILON * m.abs();
                assert!(big_e.is_finite() && (big_e - m).abs() <= e + slack, "e {e}, M {m:e}: E {big_e:e}");
                // The residual in the reduced revolution, where it is meaningful.
                if m.abs() < 1e4 {
                    assert!((big_e - e * big_e.sin() - m).abs() < 1e-12, "e {e}, M {m}");
                }
                let nu = true_from_eccentric(e, big_e);
                assert!(nu.is_finite() && (nu - big_e).abs() <= PI + slack, "e {e}, M {m:e}: nu {nu:e}");
            }
        }
        // ν from the large-angle formula agrees with the revolution-counting one
        // just below the switch (where both apply), to the rounding of E.
        for e in [0.1_f64, 0.7, 0.99] {
            for k in 0..50 {
                let big_e = LARGE_ANGLE * (1.0 - 1e-3 * k as f64);
                let half = 0.5 * big_e;
                let (s, c) = half.sin_cos();
                let (k_minus, k_plus) = ((1.0 - e).sqrt(), (1.0 + e).sqrt());
                let nu_large = big_e + 2.0 * (s * c * (k_plus - k_minus)).atan2(k_minus * c * c + k_plus * s * s);
                let nu = true_from_eccentric(e, big_e);
                assert!((nu - nu_large).abs() <= 4.0, "e {e}, E {big_e:e}: {nu} vs {nu_large}");
            }
        }
    }

    /// |M_p| up to f64::MAX: D finite, D³/3 + D = M_p to round-off (checked
    /// scaled by cbrt(M_p)³ so that nothing overflows).
    #[test]
    fn barker_is_total_up_to_f64_max() {
        for m in [1e29, 1e30, 1e31, 1e100, 1e200, 1e307, 1e308, f64::MAX].iter().flat_map(|&m| [m, -m]) {
            let d = try_parabolic_from_mean(m).unwrap();
            let scale = m.abs().cbrt().copysign(m);
            let u = d / scale;
            // (D³/3 + D)/M_p − 1 = u³/3 + u/scale² − 1.
            let residual = (u * u * u / 3.0 + u / (scale * scale) - 1.0).abs();
            assert!(d.is_finite() && residual <= 8.0 * f64::EPSILON, "M {m:e}: D {d:e}, residual {residual:e}");
            assert!(true_from_parabolic(d).is_finite());
        }
    }

    #[test]
    fn invalid_inputs_are_typed_errors_or_nan() {
        for e in [-0.1, 1.0, 2.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(try_eccentric_from_mean(e, 1.0), Err(KeplerError::Eccentricity { .. })), "{e}");
            assert!(eccentric_from_mean(e, 1.0).is_nan());
        }
        for e in [0.5, 1.0, f64::NAN, f64::INFINITY, -3.0] {
            assert!(matches!(try_hyperbolic_from_mean(e, 1.0), Err(KeplerError::Eccentricity { .. })), "{e}");
            assert!(hyperbolic_from_mean(e, 1.0).is_nan());
        }
        for m in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(matches!(try_eccentric_from_mean(0.5, m), Err(KeplerError::MeanAnomaly(_))));
            assert!(matches!(try_hyperbolic_from_mean(2.0, m), Err(KeplerError::MeanAnomaly(_))));
            assert!(matches!(try_parabolic_from_mean(m), Err(KeplerError::MeanAnomaly(_))));
            assert!(parabolic_from_mean(m).is_nan());
        }
        let message = try_hyperbolic_from_mean(0.5, 1.0).unwrap_err().to_string();
        assert!(message.contains("0.5") && message.contains("hyperbola"), "{message}");
    }

    #[test]
    fn barker_closed_form_solves_the_cubic() {
        for k in -300..=300 {
            let m = (k as f64 / 10.0).sinh();
            let d = parabolic_from_mean(m);
            assert!((mean_from_parabolic(d) - m).abs() <= 2e-15 * m.abs().max(1.0));
        }
    }

    #[test]
    fn anomaly_conversions_invert_each_other() {
        for e in [0.0, 0.1, 0.7, 0.99] {
            for k in -17..=17 {
                let nu = k as f64 * 0.18;
                let ecc = eccentric_from_true(e, nu);
                assert!((true_from_eccentric(e, ecc) - nu).abs() < 1e-12);
            }
        }
        for e in [1.01, 2.0, 9.0] {
            let limit = (-1.0_f64 / e).acos();
            for k in -9..=9 {
                let nu = limit * k as f64 / 10.0;
                let f = hyperbolic_from_true(e, nu);
                assert!((true_from_hyperbolic(e, f) - nu).abs() < 1e-12);
            }
        }
        // Revolution bookkeeping: E and ν stay in the same turn.
        let ecc = 7.0 * PI + 0.1;
        let nu = true_from_eccentric(0.5, ecc);
        assert!((nu - ecc).abs() < PI);
    }
}
