//! How fast a closed loop is, from one gain: the eigenvalues λᵢ of the
//! continuous closed-loop matrix `A − BK` (physical units, rad/s), and the
//! stability of that loop sampled every P with the command held (zero-order
//! hold).
//!
//! A sampled loop sees each mode turn by |λ|P per tick; the continuous
//! design is only meaningful while that is small against the Nyquist limit π
//! (DESIGN §2, "a bandwidth check against the control period"). How small
//! depends on the damping. For a double integrator ẍ = u under state
//! feedback u = −ω²x − 2ζωẋ held over P (each axis of the SDC model near
//! its reference), the sampled loop x_{k+1} = (Φ − ΓK) x_k has the
//! characteristic polynomial z² − (2 − 2ζa − a²/2) z + (1 − 2ζa + a²/2),
//! a = ωP, and Jury's conditions make it stable exactly when
//!
//! ```text
//! a < 4ζ   and   a < 1/ζ
//! ```
//!
//! For ζ ≤ 1 the poles are complex with |λ| = ω, so the limit on |λ|P is
//! min(4ζ, 1/ζ): 1 at ζ = 1 (0.32 of Nyquist), √2 at ζ = 1/√2, 2 at
//! ζ = 1/2 (0.64 of Nyquist, the most any damping allows), and 4ζ below
//! ζ = 1/4 — a lightly damped loop can be unstable at any speed (0.4 at
//! ζ = 0.1). For ζ ≥ 1 the fastest real pole is |λ| = ω(ζ + √(ζ² − 1)) and
//! the limit 1 + √(1 − 1/ζ²), from 1 up to 2. LQR designs of double
//! integrators have ζ ≥ 1/√2, so for them the limit is between 1 and 2;
//! measured on the closed loop of the sample mission (`docs/validation.md`).
//! The test at one state is the spectral radius of the sampled closed loop
//! `Φ − ΓK`, Φ = e^{AP}, Γ = ∫₀ᴾ e^{As} ds B (both from one exponential of
//! the augmented matrix `[[A, B], [0, 0]]·P`; Van Loan 1978, *IEEE TAC*
//! 23): below 1 the loop, frozen at that state's SDC model, converges
//! sampled every P.
//!
//! The fastest mode of the whole matrix decides; the translation and
//! attitude blocks' own fastest modes (eigenvalues of the diagonal blocks of
//! A − BK: rows and columns of e_p, e_v and their integrals, and of σ, δω and
//! theirs) name the loop responsible. The blocks are coupled through the gain
//! and, with an attitude error, through B's [HB]: the block values are
//! estimates.

use nalgebra::DMatrix;

/// The fastest closed-loop modes, rad/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopRates {
    /// max |λ| of A − BK.
    pub fastest: f64,
    /// max |λ| of its translation block.
    pub translation: f64,
    /// max |λ| of its attitude block.
    pub attitude: f64,
    /// The spectral radius of the sampled closed loop Φ − ΓK for the period
    /// given (< 1: the sampled loop converges at this state).
    pub sampled_radius: f64,
}

impl LoopRates {
    /// The loop (`"translation"` or `"attitude"`) with the faster block.
    pub fn fastest_loop(&self) -> &'static str {
        if self.attitude >= self.translation {
            "attitude"
        } else {
            "translation"
        }
    }
}

/// The rates of `A − BK` with `translation_rows` and `attitude_rows` the
/// state indices of each loop, and the sampled loop's radius for the period
/// `period_s`; NaN for a non-finite matrix.
pub fn loop_rates(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    k: &DMatrix<f64>,
    period_s: f64,
    translation_rows: &[usize],
    attitude_rows: &[usize],
) -> LoopRates {
    let closed = a - b * k;
    let fastest = spectral_radius(&closed);
    let block = |rows: &[usize]| {
        let m = DMatrix::from_fn(rows.len(), rows.len(), |i, j| closed[(rows[i], rows[j])]);
        spectral_radius(&m)
    };
    LoopRates {
        fastest,
        translation: block(translation_rows),
        attitude: block(attitude_rows),
        sampled_radius: sampled_radius(a, b, k, period_s),
    }
}

/// ρ(Φ − ΓK) for the period `period_s` (module documentation).
pub fn sampled_radius(a: &DMatrix<f64>, b: &DMatrix<f64>, k: &DMatrix<f64>, period_s: f64) -> f64 {
    let (n, m) = (a.nrows(), b.ncols());
    if !(a.iter().chain(b.iter()).chain(k.iter()).all(|v| v.is_finite()) && period_s.is_finite()) {
        return f64::NAN;
    }
    let mut augmented = DMatrix::zeros(n + m, n + m);
    augmented.view_mut((0, 0), (n, n)).copy_from(&(a * period_s));
    augmented.view_mut((0, n), (n, m)).copy_from(&(b * period_s));
    let e = augmented.exp();
    let phi = e.view((0, 0), (n, n)).into_owned();
    let gamma = e.view((0, n), (n, m)).into_owned();
    spectral_radius(&(phi - gamma * k))
}

/// max |λ| (NaN for a non-finite matrix).
fn spectral_radius(m: &DMatrix<f64>) -> f64 {
    if m.nrows() == 0 {
        return 0.0;
    }
    if !m.iter().all(|v| v.is_finite()) {
        return f64::NAN;
    }
    // The QR iteration capped (it converges in a few dozen sweeps on a
    // finite matrix): NaN if it does not.
    match nalgebra::Schur::try_new(m.clone(), f64::EPSILON, 10_000) {
        Some(schur) => schur.complex_eigenvalues().iter().map(|l| l.norm()).fold(0.0, f64::max),
        None => f64::NAN,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two decoupled double integrators under PD gains: λ² + k_d λ + k_p = 0,
    /// |λ| = √k_p for complex poles; the blocks name the faster one.
    #[test]
    fn double_integrators_have_their_natural_frequency() {
        let a = DMatrix::from_row_slice(4, 4, &[0., 1., 0., 0., 0., 0., 0., 0., 0., 0., 0., 1., 0., 0., 0., 0.]);
        let b = DMatrix::from_row_slice(4, 2, &[0., 0., 1., 0., 0., 0., 0., 1.]);
        // Translation ω = 0.1 (ζ = 0.5), attitude ω = 2 (ζ = 0.7).
        let k = DMatrix::from_row_slice(2, 4, &[0.01, 0.1, 0., 0., 0., 0., 4.0, 2.8]);
        let rates = loop_rates(&a, &b, &k, 0.1, &[0, 1], &[2, 3]);
        assert!((rates.translation - 0.1).abs() < 1e-12, "{rates:?}");
        assert!((rates.attitude - 2.0).abs() < 1e-12, "{rates:?}");
        assert!((rates.fastest - 2.0).abs() < 1e-12);
        assert!(rates.sampled_radius < 1.0, "{rates:?}");
        assert_eq!(rates.fastest_loop(), "attitude");
        let nan = DMatrix::from_element(4, 4, f64::NAN);
        assert!(loop_rates(&nan, &b, &k, 0.1, &[0, 1], &[2, 3]).fastest.is_nan());
    }

    /// The sampled loop of one double integrator ẍ = u, u = −k_p x − k_d ẋ held
    /// over P, against its closed form: x_{k+1} = Φ x_k with
    /// Φ = [[1 − k_pP²/2, P − k_dP²/2], [−k_pP, 1 − k_dP]]; and the stability
    /// limits of the module documentation, from lightly damped (ζ = 0.1:
    /// |λ|P = 0.4) to overdamped (ζ = 2: 1.87).
    #[test]
    fn the_sampled_radius_has_its_closed_form_and_limits() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let (kp, kd, p) = (0.5, 0.9, 1.3);
        let k = DMatrix::from_row_slice(1, 2, &[kp, kd]);
        let phi = DMatrix::from_row_slice(2, 2, &[1.0 - kp * p * p / 2.0, p - kd * p * p / 2.0, -kp * p, 1.0 - kd * p]);
        let expected = phi.complex_eigenvalues().iter().map(|l| l.norm()).fold(0.0, f64::max);
        assert!((sampled_radius(&a, &b, &k, p) - expected).abs() < 1e-12);
        // ω = 1 rad/s: k_p = ω², k_d = 2ζω; at the limits ρ = 1. The limit
        // on |λ|P: min(4ζ, 1/ζ) for ζ ≤ 1, 1 + √(1 − 1/ζ²) for ζ ≥ 1.
        for (zeta, limit) in [
            (1.0, 1.0),
            (std::f64::consts::FRAC_1_SQRT_2, std::f64::consts::SQRT_2),
            (0.5, 2.0),
            (0.25, 1.0),
            (0.1, 0.4),
            (2.0, 1.0 + 0.75f64.sqrt()),
        ] {
            let k = DMatrix::from_row_slice(1, 2, &[1.0, 2.0 * zeta]);
            let fastest = loop_rates(&a, &b, &k, 1.0, &[0, 1], &[]).fastest;
            let expected = if zeta <= 1.0 { 1.0 } else { zeta + (zeta * zeta - 1.0f64).sqrt() };
            assert!((fastest - expected).abs() < 1e-6, "{fastest}");
            let period = limit / fastest;
            assert!(sampled_radius(&a, &b, &k, period * 0.99) < 1.0, "ζ = {zeta}");
            assert!(sampled_radius(&a, &b, &k, period * 1.01) > 1.0, "ζ = {zeta}");
        }
    }
}
