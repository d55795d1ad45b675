//! The continuous algebraic Riccati equation
//!
//! ```text
//! AᵀX + XA − XGX + Q = 0,    G = B R⁻¹ Bᵀ,
//! ```
//!
//! solved for the stabilising solution (A − GX stable), and its dual for the
//! estimator, `AP + PAᵀ − PCᵀR⁻¹CP + Q = 0`.
//!
//! Direct method (Roberts 1971; Byers 1987, *Linear Algebra Appl.* 85; Higham,
//! *Functions of Matrices*, ch. 5):
//!
//! 1. Scale: with α = √(‖Q‖/‖G‖), solve for X̃ = X/α with G̃ = αG, Q̃ = Q/α
//!    (balances the two quadratic-form blocks of the Hamiltonian).
//! 2. Matrix sign function of the Hamiltonian `H = [A, −G; −Q, −Aᵀ]` by the
//!    Newton iteration `Z ← (Z/c + cZ⁻¹)/2` with determinant scaling
//!    `c = |det Z|^(1/2n)` while far from convergence.
//! 3. The stable invariant subspace is the null space of `W + I`, W = sign(H),
//!    so `[W12; W22 + I] X = −[W11 + I; W21]`, solved by least squares
//!    (Householder QR, module `least_squares`).
//! 4. Newton refinement: `(A − GX)ᵀΔ + Δ(A − GX) = −Res(X)`, X ← X + Δ, while
//!    the residual decreases (Kleinman 1968; the Lyapunov equations by
//!    Bartels–Stewart, [`crate::lyapunov`]).
//!
//! Eigenvalues of H on the imaginary axis (no stabilising solution) show as a
//! singular iterate or a sign iteration that does not converge; either is
//! [`RiccatiError::NoStabilisingSolution`]. A computed X that does not
//! stabilise A − GX is rejected the same way, with a stabilisability check to
//! tell the causes apart.

use crate::accurate::{control_weight_split, residual_accurate};
use crate::balance::balanced;
use crate::dense::{frobenius, mul_into, positive_definite};
use crate::error::RiccatiError;
use crate::inverse::{invert_in_place, InverseWorkspace};
use crate::least_squares;
use crate::lyapunov::{solve_lyapunov_with_schur, symmetrize, LyapunovWorkspace};
use crate::padded::PaddedMatrix;
use crate::schur::{spectral_abscissa_of, RealSchur, SchurWorkspace};
use crate::structure::{stabilisability, DEFAULT_RANK_TOLERANCE};
use nalgebra::DMatrix;

/// A computed X with a larger normalised residual is not a solution: the
/// problem is reported as having no (numerically computable) stabilising
/// solution.
pub const ACCEPTABLE_RESIDUAL: f64 = 1e-8;

/// How a solution was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Matrix sign function of the Hamiltonian, then Newton refinement.
    SignFunction,
    /// Newton–Kleinman from a given stabilising start ([`crate::newton`]).
    NewtonKleinman,
    /// Newton–Kleinman was tried, failed, and the sign function took over.
    NewtonKleinmanFallback,
}

/// What comes with every solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diagnostics {
    /// CAREX normalised residual `‖Res‖_F / (‖Q‖_F + 2‖A‖_F‖X‖_F + ‖G‖_F‖X‖_F²)`.
    pub residual: f64,
    /// Largest real part of the eigenvalues of A − GX (< 0: stabilising). For
    /// a warm update ([`crate::newton::WarmCare`]) that of the reference closed
    /// loop `A_ref`, `abscissa_drift` away; the returned closed loop is then
    /// certified stable by a Lyapunov argument.
    pub closed_loop_abscissa: f64,
    /// ‖(A − GX) − A_ref‖_F for the closed loop `A_ref` whose eigenvalues gave
    /// `closed_loop_abscissa`: 0 when they are those of A − GX itself.
    pub abscissa_drift: f64,
    /// Sign-function or Newton–Kleinman iterations.
    pub iterations: usize,
    /// Newton refinement steps after the sign function.
    pub refinement_steps: usize,
    /// Method used.
    pub method: Method,
}

/// A stabilising solution with its diagnostics.
#[derive(Debug, Clone, PartialEq)]
pub struct CareSolution {
    /// X, symmetric.
    pub x: DMatrix<f64>,
    /// Diagnostics.
    pub diagnostics: Diagnostics,
}

/// Settings of the direct solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CareOptions {
    /// Cap on sign-function iterations (eigenvalues near the imaginary axis slow it down).
    pub max_sign_iterations: usize,
    /// Cap on Newton refinement steps.
    pub max_refinement_steps: usize,
    /// Reject a Q that is not positive semidefinite (LQR weights always are;
    /// some benchmark problems, e.g. CAREX 1.3, 1.4 and 2.5, have an
    /// indefinite Q and still a stabilising solution).
    pub require_semidefinite_q: bool,
}

impl Default for CareOptions {
    fn default() -> Self {
        Self { max_sign_iterations: 100, max_refinement_steps: 8, require_semidefinite_q: true }
    }
}

/// Solve `AᵀX + XA − XBR⁻¹BᵀX + Q = 0` for the stabilising X.
pub fn solve_care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<CareSolution, RiccatiError> {
    solve_care_with(a, b, q, r, &CareOptions::default())
}

/// [`solve_care`] with explicit settings. G = BR⁻¹Bᵀ is formed in
/// double-double so an ill-conditioned R costs no accuracy in the refinement.
pub fn solve_care_with(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    options: &CareOptions,
) -> Result<CareSolution, RiccatiError> {
    let cholesky = checked_cholesky(a, b, r)?;
    // κ(R) ≥ (max L_ii / min L_ii)²: form G in double-double only when R is
    // ill-conditioned enough for its rounding to matter.
    let diagonal = cholesky.l_dirty().diagonal();
    let kappa_lower_bound = (diagonal.max() / diagonal.min()).powi(2);
    if kappa_lower_bound > 1e4 {
        let (g, g_lo) = control_weight_split(b, r, &cholesky);
        solve(a, &g, Some(&g_lo), q, options, GOrigin::Gram)
    } else {
        solve(a, &weight_from_cholesky(b, &cholesky)?, None, q, options, GOrigin::Gram)
    }
}

/// Solve `AᵀX + XA − XGX + Q = 0` for the stabilising X, with G given.
pub fn solve_care_g(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<CareSolution, RiccatiError> {
    solve_care_g_with(a, g, q, &CareOptions::default())
}

/// [`solve_care_g`] with explicit settings.
pub fn solve_care_g_with(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    options: &CareOptions,
) -> Result<CareSolution, RiccatiError> {
    solve(a, g, None, q, options, GOrigin::Given)
}

/// Where G comes from, for the input checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum GOrigin {
    /// Given by the caller: checked symmetric positive semidefinite.
    Given,
    /// Formed as `(L⁻¹Bᵀ)ᵀ(L⁻¹Bᵀ)` from R = LLᵀ: semidefinite by
    /// construction (checked symmetric only).
    Gram,
}

/// The direct solver; `g_lo` is the low part of a double-double G, used by the
/// accurate residual of the refinement.
fn solve(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    g_lo: Option<&DMatrix<f64>>,
    q: &DMatrix<f64>,
    options: &CareOptions,
    g_origin: GOrigin,
) -> Result<CareSolution, RiccatiError> {
    let mut scratch = DMatrix::zeros(a.nrows(), a.nrows());
    check_square_inputs(a, g, q, options.require_semidefinite_q, g_origin, &mut scratch)?;
    let n = a.nrows();
    if n == 0 {
        return Ok(CareSolution {
            x: DMatrix::zeros(0, 0),
            diagnostics: Diagnostics {
                residual: 0.0,
                closed_loop_abscissa: f64::NEG_INFINITY,
                abscissa_drift: 0.0,
                iterations: 0,
                refinement_steps: 0,
                method: Method::SignFunction,
            },
        });
    }
    let (g_norm, q_norm) = (frobenius(g), frobenius(q));
    let alpha = if g_norm > 0.0 && q_norm > 0.0 { (q_norm / g_norm).sqrt() } else { 1.0 };
    let g_scaled = map_entries(g, |v| v * alpha);
    let q_scaled = map_entries(q, |v| v / alpha);
    let (x_scaled, iterations) = match sign_function_solution(a, &g_scaled, &q_scaled, options) {
        Ok(v) => v,
        Err(e) => return Err(explain_failure(a, g, e)),
    };
    let mut x = map_entries(&x_scaled, |v| v * alpha);
    let mut eval = Evaluator::new(a, g, q);
    // Plain refinement unless the residual is already at the rounding level
    // (then only if X turns out not to be stabilising).
    let mut residual = eval.residual(a, g, q, &x);
    let at_rounding_level = residual <= f64::EPSILON;
    let (mut refinement_steps, mut last_correction) = if at_rounding_level {
        (0, 0.0)
    } else {
        let steps = refine(a, g, None, q, &mut x, options.max_refinement_steps, false)?;
        residual = eval.residual(a, g, q, &x);
        steps
    };
    let mut diagnostics = eval.diagnose(a, g, &x, residual, iterations, refinement_steps)?;
    if at_rounding_level && diagnostics.closed_loop_abscissa >= 0.0 {
        (refinement_steps, last_correction) = refine(a, g, None, q, &mut x, options.max_refinement_steps, false)?;
        residual = eval.residual(a, g, q, &x);
        diagnostics = eval.diagnose(a, g, &x, residual, iterations, refinement_steps)?;
    }
    // The double-double refinement costs several plain ones: only when the
    // plain one is (or may be) limited by rounding.
    if g_lo.is_some()
        || last_correction > 1e-13
        || needs_accurate_refinement(&eval, &x, diagnostics.closed_loop_abscissa)
    {
        refinement_steps += refine(a, g, g_lo, q, &mut x, options.max_refinement_steps, true)?.0;
        residual = eval.residual(a, g, q, &x);
        diagnostics = eval.diagnose(a, g, &x, residual, iterations, refinement_steps)?;
    }
    if diagnostics.residual.is_nan() || diagnostics.residual > ACCEPTABLE_RESIDUAL {
        return Err(explain_failure(
            a,
            g,
            RiccatiError::NoStabilisingSolution(format!(
                "the best X found has normalised residual {:e} (eigenvalues of H at or near the imaginary axis)",
                diagnostics.residual
            )),
        ));
    }
    // Stabilising in a numerically meaningful sense: the closed-loop abscissa
    // must be negative beyond the rounding level of the eigenvalues.
    let rounding_level = 100.0 * f64::EPSILON * frobenius(&eval.closed);
    if diagnostics.closed_loop_abscissa >= -rounding_level {
        return Err(explain_failure(
            a,
            g,
            RiccatiError::NoStabilisingSolution(format!(
                "the computed X leaves A − GX with spectral abscissa {:e}",
                diagnostics.closed_loop_abscissa
            )),
        ));
    }
    Ok(CareSolution { x, diagnostics })
}

/// `G = B R⁻¹ Bᵀ` after checking R symmetric positive definite (Cholesky).
pub fn control_weight(a: &DMatrix<f64>, b: &DMatrix<f64>, r: &DMatrix<f64>) -> Result<DMatrix<f64>, RiccatiError> {
    weight_from_cholesky(b, &checked_cholesky(a, b, r)?)
}

/// G = B R⁻¹ Bᵀ = (L⁻¹Bᵀ)ᵀ(L⁻¹Bᵀ) from R = LLᵀ, symmetric by construction.
fn weight_from_cholesky(
    b: &DMatrix<f64>,
    cholesky: &nalgebra::Cholesky<f64, nalgebra::Dyn>,
) -> Result<DMatrix<f64>, RiccatiError> {
    let l_inv_bt = cholesky.l().solve_lower_triangular(&b.transpose()).ok_or(RiccatiError::RNotPositiveDefinite)?;
    Ok(l_inv_bt.transpose() * l_inv_bt)
}

/// Shape and finiteness checks of B and R, and the Cholesky factor of R.
fn checked_cholesky(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<nalgebra::Cholesky<f64, nalgebra::Dyn>, RiccatiError> {
    let n = a.nrows();
    if b.nrows() != n {
        return Err(RiccatiError::DimensionMismatch(format!("B has {} rows, A is {n}×{n}", b.nrows())));
    }
    let m = b.ncols();
    if r.nrows() != m || r.ncols() != m {
        return Err(RiccatiError::DimensionMismatch(format!("R is {}×{}, B has {m} columns", r.nrows(), r.ncols())));
    }
    finite("B", b)?;
    finite("R", r)?;
    if !is_symmetric(r) {
        return Err(RiccatiError::RNotPositiveDefinite);
    }
    r.clone().cholesky().ok_or(RiccatiError::RNotPositiveDefinite)
}

/// The LQR gain `K = R⁻¹BᵀX` (u = −Kx).
pub fn lqr_gain(b: &DMatrix<f64>, r: &DMatrix<f64>, x: &DMatrix<f64>) -> Result<DMatrix<f64>, RiccatiError> {
    if b.nrows() != x.nrows() || r.nrows() != b.ncols() {
        return Err(RiccatiError::DimensionMismatch("lqr_gain: B, R, X do not fit".into()));
    }
    let cholesky = r.clone().cholesky().ok_or(RiccatiError::RNotPositiveDefinite)?;
    Ok(cholesky.solve(&(b.transpose() * x)))
}

/// The estimator Riccati equation `AP + PAᵀ − PCᵀR⁻¹CP + Q = 0` (the dual of
/// the CARE with Aᵀ, Cᵀ) for the stabilising P (A − PCᵀR⁻¹C stable).
pub fn solve_filter_care(
    a: &DMatrix<f64>,
    c: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<CareSolution, RiccatiError> {
    solve_care(&a.transpose(), &c.transpose(), q, r)
}

/// The estimator gain `L = PCᵀR⁻¹`.
pub fn kalman_gain(c: &DMatrix<f64>, r: &DMatrix<f64>, p: &DMatrix<f64>) -> Result<DMatrix<f64>, RiccatiError> {
    Ok(lqr_gain(&c.transpose(), r, p)?.transpose())
}

/// The CAREX normalised residual of X.
pub fn normalised_residual(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
    let res = residual(a, g, q, x);
    let denominator = residual_scale(a.norm(), g.norm(), q.norm(), x.norm());
    if denominator == 0.0 {
        res.norm()
    } else {
        res.norm() / denominator
    }
}

/// The CAREX residual scale `‖Q‖_F + 2‖A‖_F‖X‖_F + ‖G‖_F‖X‖_F²` from the norms.
pub(crate) fn residual_scale(a_norm: f64, g_norm: f64, q_norm: f64, x_norm: f64) -> f64 {
    q_norm + 2.0 * a_norm * x_norm + g_norm * x_norm * x_norm
}

/// `AᵀX + XA − XGX + Q`.
pub fn residual(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> DMatrix<f64> {
    let xa = x * a;
    let mut res = &xa + xa.transpose() - x * g * x + q;
    symmetrize(&mut res);
    res
}

/// Shapes, finiteness, symmetry of Q and G, G ⪰ 0 and (if asked) Q ⪰ 0;
/// `scratch` (n×n) holds the Cholesky factors, so nothing is allocated unless
/// an error is reported.
pub(crate) fn check_square_inputs(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    require_semidefinite_q: bool,
    g_origin: GOrigin,
    scratch: &mut DMatrix<f64>,
) -> Result<(), RiccatiError> {
    let n = a.nrows();
    for (name, m) in [("A", a), ("G", g), ("Q", q)] {
        if m.nrows() != n || m.ncols() != n {
            return Err(RiccatiError::DimensionMismatch(format!(
                "{name} is {}×{}, expected {n}×{n} (A is {}×{})",
                m.nrows(),
                m.ncols(),
                a.nrows(),
                a.ncols()
            )));
        }
        finite(name, m)?;
    }
    for (name, m) in [("Q", q), ("G", g)] {
        if !is_symmetric(m) {
            return Err(RiccatiError::NotSymmetric(name));
        }
        if (name == "G" && g_origin == GOrigin::Given) || (name == "Q" && require_semidefinite_q) {
            check_semidefinite(name, m, scratch)?;
        }
    }
    Ok(())
}

/// Symmetric positive semidefinite to a relative tolerance δ = 1e-12·n:
/// Cholesky of `M + δ‖M‖_F I` exists iff (to rounding) λ_min(M) > −δ‖M‖_F.
/// The cheap test (n³/6 flops) runs every solve; the eigenvalues are computed
/// only to report a failure.
fn check_semidefinite(name: &'static str, m: &DMatrix<f64>, scratch: &mut DMatrix<f64>) -> Result<(), RiccatiError> {
    let n = m.nrows();
    let shift = 1e-12 * (n as f64) * frobenius(m);
    if shift == 0.0 {
        return Ok(()); // the zero matrix
    }
    if positive_definite(scratch, m, -shift) {
        return Ok(());
    }
    let min_eigenvalue = m.clone().symmetric_eigenvalues().min();
    if min_eigenvalue >= -shift {
        return Ok(()); // Cholesky failed on rounding only
    }
    Err(RiccatiError::NotPositiveSemidefinite { name, min_eigenvalue })
}

fn finite(name: &'static str, m: &DMatrix<f64>) -> Result<(), RiccatiError> {
    if m.as_slice().iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(RiccatiError::NonFinite(name))
    }
}

fn is_symmetric(m: &DMatrix<f64>) -> bool {
    let n = m.nrows();
    let s = m.as_slice();
    let mut skew = 0.0;
    for j in 0..n {
        for i in j + 1..n {
            let d = s[i + j * n] - s[j + i * n];
            skew += 2.0 * d * d;
        }
    }
    skew.sqrt() <= 1e-12 * frobenius(m).max(f64::MIN_POSITIVE) * (n.max(1) as f64)
}

/// The Hamiltonian `[A, −G; −Q, −Aᵀ]`.
fn hamiltonian(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    let (hs, a, g, q) = (h.as_mut_slice(), a.as_slice(), g.as_slice(), q.as_slice());
    for j in 0..n {
        for i in 0..n {
            hs[i + j * 2 * n] = a[i + j * n];
            hs[i + (j + n) * 2 * n] = -g[i + j * n];
            hs[i + n + j * 2 * n] = -q[i + j * n];
            hs[i + n + (j + n) * 2 * n] = -a[j + i * n];
        }
    }
    h
}

/// `f` applied to every entry, over the contiguous storage.
fn map_entries(m: &DMatrix<f64>, f: impl Fn(f64) -> f64) -> DMatrix<f64> {
    let mut out = m.clone();
    out.as_mut_slice().iter_mut().for_each(|x| *x = f(*x));
    out
}

/// Steps 2 and 3: X from the sign of the Hamiltonian; also the iteration count.
fn sign_function_solution(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    options: &CareOptions,
) -> Result<(DMatrix<f64>, usize), RiccatiError> {
    let n = a.nrows();
    let (w, iterations) = matrix_sign(&hamiltonian(a, g, q), options.max_sign_iterations)?;
    // [W12; W22 + I] X = −[W11 + I; W21]: column j of the left side is
    // column n + j of W (+1 at row n + j), of the right side −column j of W
    // (−1 at row j).
    let mut lhs = DMatrix::zeros(2 * n, n);
    let mut rhs = DMatrix::zeros(2 * n, n);
    for j in 0..n {
        lhs.as_mut_slice()[j * 2 * n..(j + 1) * 2 * n].copy_from_slice(w.column(n + j));
        for (r, &v) in rhs.as_mut_slice()[j * 2 * n..(j + 1) * 2 * n].iter_mut().zip(w.column(j)) {
            *r = -v;
        }
        lhs[(n + j, j)] += 1.0;
        rhs[(j, j)] -= 1.0;
    }
    least_squares::solve_in_place(&mut lhs, &mut rhs).ok_or_else(|| {
        RiccatiError::NoStabilisingSolution("the stable invariant subspace has no graph form [I; X]".into())
    })?;
    let mut x = DMatrix::zeros(n, n);
    for (x, r) in x.as_mut_slice().chunks_exact_mut(n).zip(rhs.as_slice().chunks_exact(2 * n)) {
        x.copy_from_slice(&r[..n]);
    }
    if !x.as_slice().iter().all(|v| v.is_finite()) {
        return Err(RiccatiError::NoStabilisingSolution("the stable subspace gives a non-finite X".into()));
    }
    symmetrize(&mut x);
    Ok((x, iterations))
}

/// Newton iteration for sign(Z) with determinant scaling (Byers 1987).
///
/// Both the iterate and its inverse are [`PaddedMatrix`]es (aligned columns
/// for the inversion kernel); the sign step sweeps their zero padding rows
/// along, which keeps them zero.
fn matrix_sign(h: &DMatrix<f64>, max_iterations: usize) -> Result<(PaddedMatrix, usize), RiccatiError> {
    let dim = h.nrows();
    let mut z = PaddedMatrix::default();
    z.copy_from(h);
    let mut inverse = z.clone();
    let mut work = InverseWorkspace::default();
    let mut scaling = true;
    let mut previous_change = f64::INFINITY;
    for iteration in 1..=max_iterations {
        // `inverse` holds the iterate: a copy at first, then the sign step's
        // second output.
        invert_in_place(&mut inverse, &mut work).ok_or_else(|| {
            RiccatiError::NoStabilisingSolution("a sign-function iterate is singular (eigenvalue at 0)".into())
        })?;
        let log_det = if scaling { work.log_abs_determinant() } else { f64::NAN };
        let c = if scaling && log_det.is_finite() { (log_det / dim as f64).exp() } else { 1.0 };
        let (change, size) = sign_step(z.data_mut(), inverse.data_mut(), c);
        let change = (change / size).sqrt();
        // Scaling speeds up the start and would spoil the quadratic end phase.
        if change < 1e-2 {
            scaling = false;
        }
        // Quadratic phase: the error after this step is about ½‖Z⁻¹‖·change²,
        // at the rounding level once the change is below 1e-8; the Newton
        // refinement polishes X in any case.
        if !scaling && change <= 1e-8 {
            return Ok((z, iteration));
        }
        // Stagnation at the rounding level of an ill-conditioned H: the
        // quadratic phase has ended; the Newton refinement polishes X.
        if !scaling && change < 1e-4 && change > 0.5 * previous_change {
            return Ok((z, iteration));
        }
        if !change.is_finite() {
            return Err(RiccatiError::NoStabilisingSolution("the sign iteration diverged".into()));
        }
        previous_change = change;
    }
    // Not converged: eigenvalues of H very close to the imaginary axis make
    // sign(H) so ill-conditioned that the iterates wander at the level of the
    // change. The last iterate still carries an approximate stable subspace;
    // Newton refinement and the acceptance tests of the caller decide.
    Ok((z, max_iterations))
}

/// One Newton step `z ← (z/c + c z⁻¹)/2` (`inverse` = z⁻¹ on entry, the new
/// z on exit, ready to be inverted) and the squared Frobenius norms of the
/// change and of the new z, in one pass. The sums run in four lanes:
/// independent chains the compiler can vectorise, where one running sum would
/// make every entry wait for the previous one's addition. Compiled for AVX2
/// when the CPU has it (same operations, same bits).
fn sign_step(z: &mut [f64], inverse: &mut [f64], c: f64) -> (f64, f64) {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above).
        return unsafe { sign_step_avx2(z, inverse, c) };
    }
    sign_step_portable(z, inverse, c)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn sign_step_avx2(z: &mut [f64], inverse: &mut [f64], c: f64) -> (f64, f64) {
    sign_step_portable(z, inverse, c)
}

#[inline(always)]
fn sign_step_portable(z: &mut [f64], inverse: &mut [f64], c: f64) -> (f64, f64) {
    // z/c, not z·(1/c): the near-axis CAREX records (2.4, 2.5) are decided
    // by the last bits of the scaling phase. Without scaling (c = 1, most
    // steps) the division is skipped, which changes no bit.
    if c == 1.0 {
        sign_step_lanes(z, inverse, |x, y| 0.5 * (x + y))
    } else {
        sign_step_lanes(z, inverse, |x, y| 0.5 * (x / c + c * y))
    }
}

/// `z ← next(z, z⁻¹)` entrywise into both buffers, with the sums of squares
/// of the change and of the result in four lanes.
#[inline(always)]
fn sign_step_lanes(z: &mut [f64], inverse: &mut [f64], next: impl Fn(f64, f64) -> f64) -> (f64, f64) {
    const LANES: usize = 4;
    let mut change = [0.0; LANES];
    let mut size = [0.0; LANES];
    let mut zs = z.chunks_exact_mut(LANES);
    let mut ys = inverse.chunks_exact_mut(LANES);
    for (x, y) in (&mut zs).zip(&mut ys) {
        for lane in 0..LANES {
            let new = next(x[lane], y[lane]);
            change[lane] += (new - x[lane]) * (new - x[lane]);
            size[lane] += new * new;
            x[lane] = new;
            y[lane] = new;
        }
    }
    for (x, y) in zs.into_remainder().iter_mut().zip(ys.into_remainder()) {
        let new = next(*x, *y);
        change[0] += (new - *x) * (new - *x);
        size[0] += new * new;
        *x = new;
        *y = new;
    }
    ((change[0] + change[1]) + (change[2] + change[3]), (size[0] + size[1]) + (size[2] + size[3]))
}

/// Whether rounding in the plain residual can limit the accuracy of X: the
/// refinement's fixed point is off by about `L⁻¹(δRes)`, with
/// `‖δRes‖ ≈ ε(‖Q‖ + 2‖A‖‖X‖ + ‖G‖‖X‖²)` and `‖L⁻¹‖ ≳ 1/(2|α|)` for the
/// closed-loop abscissa α. Above 1e-11 relative the double-double residual is used.
fn needs_accurate_refinement(eval: &Evaluator, x: &DMatrix<f64>, closed_loop_abscissa: f64) -> bool {
    let xn = frobenius(x);
    let (a_norm, g_norm, q_norm) = eval.norms;
    let noise = f64::EPSILON * residual_scale(a_norm, g_norm, q_norm, xn);
    let estimate = noise / (2.0 * closed_loop_abscissa.abs() * xn);
    estimate.is_nan() || estimate > 1e-11
}

/// Step 4: Newton refinement while the residual decreases. Returns the steps taken.
fn refine(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    g_lo: Option<&DMatrix<f64>>,
    q: &DMatrix<f64>,
    x: &mut DMatrix<f64>,
    max_steps: usize,
    accurate: bool,
) -> Result<(usize, f64), RiccatiError> {
    let residual_of =
        |x: &DMatrix<f64>| if accurate { residual_accurate(a, g, g_lo, q, x) } else { residual(a, g, q, x) };
    let (a_norm, g_norm, q_norm) = (a.norm(), g.norm(), q.norm());
    let normalised = |res: &DMatrix<f64>, x: &DMatrix<f64>| {
        res.norm() / residual_scale(a_norm, g_norm, q_norm, x.norm()).max(f64::MIN_POSITIVE)
    };
    let n = a.nrows();
    let mut work = LyapunovWorkspace::new(n);
    let mut delta = DMatrix::zeros(n, n);
    let mut res = residual_of(x);
    let mut current = normalised(&res, x);
    let mut steps = 0;
    // ‖Δ‖/‖X‖ of the last correction computed (accepted or not): the size of
    // what the refinement could still change.
    let mut last_correction = 0.0;
    while steps < max_steps {
        // Newton's method converges locally to the stabilising solution also
        // from a slightly non-stabilising X (an eigenvalue of A − GX just
        // right of the axis); the Lyapunov equation stays solvable.
        let closed = a - g * &*x;
        let Ok(schur) = RealSchur::new(&closed) else { break };
        let stabilising = schur.spectral_abscissa() < 0.0;
        // Plain arithmetic cannot see below ε; the accurate residual can.
        if stabilising && (current == 0.0 || (!accurate && current <= f64::EPSILON)) {
            break;
        }
        if solve_lyapunov_with_schur(&schur, &res, &mut delta, &mut work).is_err() {
            break;
        }
        last_correction = delta.norm() / x.norm().max(f64::MIN_POSITIVE);
        let mut candidate = &*x + &delta;
        symmetrize(&mut candidate);
        let candidate_res = residual_of(&candidate);
        let next = normalised(&candidate_res, &candidate);
        // Keep a step that lowers the residual, or any finite step while X is
        // not yet stabilising.
        if !next.is_finite() || (stabilising && next >= current) {
            break;
        }
        *x = candidate;
        res = candidate_res;
        current = next;
        steps += 1;
        if delta.norm() <= 4.0 * f64::EPSILON * x.norm() {
            break;
        }
    }
    Ok((steps, last_correction))
}

/// Evaluations of candidate solutions X in the direct solver: the data's
/// norms (once), and scratch for the residual's products and the closed loop,
/// reused from one X to the next.
struct Evaluator {
    /// ‖A‖_F, ‖G‖_F, ‖Q‖_F.
    norms: (f64, f64, f64),
    /// X A, then the residual.
    xa: DMatrix<f64>,
    /// X G.
    xg: DMatrix<f64>,
    /// A − G X of the last [`Evaluator::diagnose`].
    closed: DMatrix<f64>,
    schur: SchurWorkspace,
}

impl Evaluator {
    fn new(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) -> Self {
        let n = a.nrows();
        Self {
            norms: (frobenius(a), frobenius(g), frobenius(q)),
            xa: DMatrix::zeros(n, n),
            xg: DMatrix::zeros(n, n),
            closed: DMatrix::zeros(n, n),
            schur: SchurWorkspace::new(n),
        }
    }

    /// The CAREX normalised residual of X (as [`normalised_residual`]).
    fn residual(&mut self, a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
        mul_into(&mut self.xa, 1.0, x, a, 0.0);
        mul_into(&mut self.xg, 1.0, x, g, 0.0);
        // XGX into `closed` (scratch until the next diagnose), the residual into `xg`.
        mul_into(&mut self.closed, 1.0, &self.xg, x, 0.0);
        let norm = assemble_residual(&mut self.xg, q, &self.xa, &self.closed);
        let (a_norm, g_norm, q_norm) = self.norms;
        let scale = residual_scale(a_norm, g_norm, q_norm, frobenius(x));
        if scale == 0.0 {
            norm
        } else {
            norm / scale
        }
    }

    /// Diagnostics of X with its residual already computed: the closed loop
    /// A − GX (kept in `self.closed`) and its spectral abscissa.
    fn diagnose(
        &mut self,
        a: &DMatrix<f64>,
        g: &DMatrix<f64>,
        x: &DMatrix<f64>,
        residual: f64,
        iterations: usize,
        refinement_steps: usize,
    ) -> Result<Diagnostics, RiccatiError> {
        if !x.iter().all(|v| v.is_finite()) {
            return Err(RiccatiError::NoStabilisingSolution(
                "the computed X is not finite (its entries overflow)".into(),
            ));
        }
        self.closed.copy_from(a);
        mul_into(&mut self.closed, -1.0, g, x, 1.0);
        // Eigenvalues only (no Schur vectors). Very non-normal closed loops
        // (CAREX 1.6) can stall the QR iteration; balancing leaves the
        // eigenvalues unchanged.
        let abscissa = spectral_abscissa_of(&self.closed, &mut self.schur)
            .or_else(|_| spectral_abscissa_of(&balanced(&self.closed), &mut self.schur))?;
        Ok(Diagnostics {
            residual,
            closed_loop_abscissa: abscissa,
            abscissa_drift: 0.0,
            iterations,
            refinement_steps,
            method: Method::SignFunction,
        })
    }
}

/// The CARE residual `R = Q + P + Pᵀ − (S + Sᵀ)/2` (symmetric by
/// construction) for P = XA, S = XGX, in one pass over the lower triangle;
/// returns ‖R‖_F. Shared by the direct solver and the warm iteration.
pub(crate) fn assemble_residual(r: &mut DMatrix<f64>, q: &DMatrix<f64>, p: &DMatrix<f64>, s: &DMatrix<f64>) -> f64 {
    let n = r.nrows();
    let (rs, qs, ps, ss) = (r.as_mut_slice(), q.as_slice(), p.as_slice(), s.as_slice());
    let mut sum = 0.0;
    for j in 0..n {
        for i in j..n {
            let (lower, upper) = (i + j * n, j + i * n);
            let value = qs[lower] + (ps[lower] + ps[upper]) - 0.5 * (ss[lower] + ss[upper]);
            rs[lower] = value;
            rs[upper] = value;
            sum += if i == j { value * value } else { 2.0 * value * value };
        }
    }
    sum.sqrt()
}

/// Prefer "not stabilisable" when that is the cause of a failure.
fn explain_failure(a: &DMatrix<f64>, g: &DMatrix<f64>, error: RiccatiError) -> RiccatiError {
    match stabilisability(a, g, DEFAULT_RANK_TOLERANCE) {
        Ok(report) if !report.passes => RiccatiError::NotStabilisable(format!(
            "(A, B) has an uncontrollable mode at {:e}{:+e}i with PBH margin {:e}",
            report.worst_eigenvalue.0, report.worst_eigenvalue.1, report.margin
        )),
        _ => error,
    }
}

#[cfg(test)]
mod tests;
