//! Warm-started Newton–Kleinman for sequences of slowly varying CAREs.
//!
//! Kleinman (1968), *IEEE TAC* 13: from a stabilising X_k, the Newton step N_k
//! solves the Lyapunov equation
//!
//! ```text
//! (A − GX_k)ᵀ N_k + N_k (A − GX_k) = −R(X_k),   R(X) = AᵀX + XA − XGX + Q,
//! ```
//!
//! and X_{k+1} = X_k + N_k converges quadratically to the stabilising solution.
//! With an exact line search (Benner & Byers 1998, *IEEE TAC* 43) the step
//! `X_k + t N_k` takes the t ∈ (0, 2] minimising
//! `‖R(X_k + tN_k)‖_F = ‖(1 − t) R(X_k) − t² N_k G N_k‖_F`.
//!
//! **Frozen Schur form (chord steps).** Each Lyapunov solve needs the real
//! Schur form `U T Uᵀ` of the closed loop, the dominant cost (Bartels–Stewart).
//! In the SDRE loop consecutive problems differ little, so [`WarmCare`] keeps
//! the Schur form of a recent closed loop (the *reference*) and solves
//! `TᵀN + NT = −UᵀR(X_k)U` with it: Newton's method with a frozen Jacobian
//! (Kelley, *Iterative Methods for Linear and Nonlinear Equations*, SIAM 1995,
//! §5.4), linearly convergent with rate ≈ ‖A − GX − U T Uᵀ‖ / sep(T, −Tᵀ),
//! ~1e-3 for the SDRE sequences. The whole iteration runs in the reference's
//! coordinates (Ã = UᵀAU, …: the Riccati equation is invariant under
//! orthogonal similarity), so each step costs three n×n products and one
//! quasi-triangular solve. The reference is recomputed (a true Newton step)
//! when there is none, when the measured rate exceeds [`MAX_CHORD_RATE`], or
//! when the closed loop has drifted too far for its abscissa to describe the
//! current one (below).
//!
//! **Verification.** Every result has its normalised residual, and its
//! closed loop `A_c = A − GX` is certified stable by Lyapunov's theorem:
//! `A_cᵀX + XA_c = −W` with `W = Q + XGX − R(X)`, so X ≻ 0 and W ≻ 0 (two
//! Cholesky factorisations, with margins for the rounding in forming W)
//! imply that A_c is Hurwitz. The reported `closed_loop_abscissa` is the exact
//! abscissa of the reference closed loop and `abscissa_drift` =
//! ‖A_c − U T Uᵀ‖_F how far the returned closed loop is from it (for a normal
//! A_c the abscissa moves by at most that much; Bauer–Fike in general). The
//! reference is recomputed at the returned X — making the abscissa exact and
//! the drift zero — when the certificate cannot be established (e.g. Q only
//! semidefinite) or the drift exceeds `max_relative_drift` × |abscissa| ([`NewtonOptions`]).
//! If the start is not stabilising or the iteration fails, the direct method
//! ([`crate::care::solve_care_g`]) takes over and the diagnostics say so.

use crate::care::{
    assemble_residual, check_square_inputs, residual_scale, solve_care_g, CareSolution, Diagnostics, GOrigin, Method,
};
use crate::dense::{frobenius, mul_into, positive_definite};
use crate::error::RiccatiError;
use crate::lyapunov::symmetrize;
use crate::quasi_triangular::{solve_symmetric, Prepared};
use crate::schur::{RealSchur, SchurWorkspace};
use nalgebra::DMatrix;

/// A chord step contracting by less than this (‖N_k‖ / ‖N_{k−1}‖ above it)
/// triggers a new reference Schur form.
pub const MAX_CHORD_RATE: f64 = 0.05;

/// Settings of the Newton–Kleinman iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// Step cap before falling back to the direct method.
    pub max_iterations: usize,
    /// Stop when the normalised residual is below this.
    pub residual_tolerance: f64,
    /// Stop after a step ‖X_{k+1} − X_k‖_F ≤ this × ‖X_{k+1}‖_F (the rounding
    /// level: nothing is left to gain).
    pub step_tolerance: f64,
    /// Stop when the error left, predicted from the measured contraction
    /// (steps s_{k−1}, s_k relative to ‖X‖, rate ρ = s_k / s_{k−1}, error
    /// ≈ ρ s_k / (1 − ρ)), is below this (relative).
    pub predicted_error: f64,
    /// Use the exact line search on true Newton steps.
    pub line_search: bool,
    /// A returned closed loop farther than this × |abscissa of the reference|
    /// from the reference (Frobenius norm) gets a new reference at the result,
    /// so that the reported abscissa is exact (drift 0). Smaller: a tighter
    /// abscissa, more Schur forms; 0: an exact abscissa every update.
    pub max_relative_drift: f64,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        Self {
            max_iterations: 30,
            residual_tolerance: 1e-15,
            step_tolerance: 4.0 * f64::EPSILON,
            predicted_error: 1e-12,
            line_search: true,
            max_relative_drift: 0.25,
        }
    }
}

/// Solve `AᵀX + XA − XGX + Q = 0` starting from `x0` (ideally stabilising:
/// A − G x0 stable), falling back to the direct method when Newton–Kleinman
/// cannot be used or does not converge. A one-off solve: a sequence should
/// keep one [`WarmCare`], which reuses its Schur form from call to call.
pub fn solve_care_warm(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    x0: &DMatrix<f64>,
    options: &NewtonOptions,
) -> Result<CareSolution, RiccatiError> {
    WarmCare::new(a.nrows()).solve(a, g, q, x0, options)
}

/// State for a sequence of warm-started solves of one size: the reference
/// Schur form carried from call to call, and buffers.
///
/// **Allocation.** [`WarmCare::new`] allocates every buffer. After the first
/// call at a given n, an update by [`WarmCare::solve_in_place`] or
/// [`WarmCare::solve_into`] allocates nothing as long as it needs no fallback
/// to the direct method (`Diagnostics::method` is `NewtonKleinman`), whether
/// it reuses the reference Schur form or computes a new one (none yet, a slow
/// chord step, or at the result), and whether Q is the same as last time or
/// not. What does allocate: a change of n (the state is rebuilt), an error
/// (its message, for most kinds), a fallback to
/// [`crate::care::solve_care_g`] (the direct solver allocates its buffers and
/// its result, and the Schur or Lyapunov failure that leads to it may format
/// a message), and [`WarmCare::solve`], which returns X in a new matrix (one
/// allocation per call). `tests/allocation.rs` checks this with a counting
/// allocator.
///
/// ```
/// use nalgebra::DMatrix;
/// use riccati::newton::{NewtonOptions, WarmCare};
///
/// // ẋ = u, cost ∫ x² + u²: X = 1.
/// let (a, g, q) = (DMatrix::zeros(1, 1), DMatrix::identity(1, 1), DMatrix::identity(1, 1));
/// let mut state = WarmCare::new(1);
/// let mut x = DMatrix::from_element(1, 1, 2.0); // any stabilising start
/// for _ in 0..3 {
///     // The SDRE loop: each tick starts from the previous tick's X, in place.
///     let diagnostics = state.solve_in_place(&a, &g, &q, &mut x, &NewtonOptions::default())?;
///     assert!(diagnostics.residual < 1e-15);
/// }
/// assert!((x[(0, 0)] - 1.0).abs() < 1e-15);
/// # Ok::<(), riccati::RiccatiError>(())
/// ```
#[derive(Debug, Clone)]
pub struct WarmCare {
    /// Schur form `U T Uᵀ` of the reference closed loop, if any.
    reference: RealSchur,
    has_reference: bool,
    /// Uᵀ.
    reference_ut: DMatrix<f64>,
    /// What the triangular solves need of T.
    prepared: Prepared,
    /// Diagonal blocks of T.
    blocks: Vec<(usize, usize)>,
    schur_work: SchurWorkspace,
    /// The last Q whose semidefiniteness was checked, and whether there is one.
    q_seen: DMatrix<f64>,
    q_checked: bool,
    /// Whether `qt` is Q̃ for `q_seen` and the current reference.
    qt_current: bool,
    /// The problem and the iterate in the reference's coordinates: Ã = UᵀAU, …
    at: DMatrix<f64>,
    gt: DMatrix<f64>,
    qt: DMatrix<f64>,
    xt: DMatrix<f64>,
    /// G̃X̃, R(X̃), the step, scratch.
    gx: DMatrix<f64>,
    res: DMatrix<f64>,
    step: DMatrix<f64>,
    tmp: DMatrix<f64>,
    tmp2: DMatrix<f64>,
}

/// What a successful iteration reports.
struct Outcome {
    iterations: usize,
    residual: f64,
    abscissa: f64,
    drift: f64,
}

impl WarmCare {
    /// State for n×n problems, with no reference yet: every buffer the
    /// updates need, allocated once.
    pub fn new(n: usize) -> Self {
        let z = || DMatrix::zeros(n, n);
        Self {
            reference: RealSchur { q: z(), t: z() },
            has_reference: false,
            reference_ut: z(),
            prepared: Prepared::with_capacity(n),
            blocks: Vec::with_capacity(n),
            schur_work: SchurWorkspace::new(n),
            q_seen: z(),
            q_checked: false,
            qt_current: false,
            at: z(),
            gt: z(),
            qt: z(),
            xt: z(),
            gx: z(),
            res: z(),
            step: z(),
            tmp: z(),
            tmp2: z(),
        }
    }

    /// Forget the reference Schur form (the next solve computes a new one).
    pub fn reset(&mut self) {
        self.has_reference = false;
    }

    /// [`solve_care_warm`] with this state (reset if n changed); X in a new
    /// matrix (one allocation per call: the loop should use
    /// [`WarmCare::solve_in_place`] or [`WarmCare::solve_into`]).
    pub fn solve(
        &mut self,
        a: &DMatrix<f64>,
        g: &DMatrix<f64>,
        q: &DMatrix<f64>,
        x0: &DMatrix<f64>,
        options: &NewtonOptions,
    ) -> Result<CareSolution, RiccatiError> {
        let mut x = DMatrix::zeros(0, 0);
        let diagnostics = self.solve_into(a, g, q, x0, options, &mut x)?;
        Ok(CareSolution { x, diagnostics })
    }

    /// [`WarmCare::solve`] with X written into `x_out`, allocation-free in the
    /// steady state (see [`WarmCare`]): `x_out` is resized to n×n only if its
    /// shape is wrong, and replaced by the direct solver's matrix after a
    /// fallback. `x0` is read (copied in) before `x_out` is written, and
    /// `x_out` only on success: on error it is left unchanged. To start from
    /// the previous result use [`WarmCare::solve_in_place`], or keep two
    /// buffers and `std::mem::swap` them after each call (no copy either way).
    pub fn solve_into(
        &mut self,
        a: &DMatrix<f64>,
        g: &DMatrix<f64>,
        q: &DMatrix<f64>,
        x0: &DMatrix<f64>,
        options: &NewtonOptions,
        x_out: &mut DMatrix<f64>,
    ) -> Result<Diagnostics, RiccatiError> {
        self.load(a, g, q, x0)?;
        self.finish(a, g, q, options, x_out)
    }

    /// The SDRE loop's update: `x` holds the start X0 on entry (n×n, finite)
    /// and X on success (after a fallback, the direct solver's matrix); on
    /// error it is left unchanged. The same results, bit for bit, as
    /// [`WarmCare::solve`] from that X0, and allocation-free in the steady
    /// state (see [`WarmCare`]).
    pub fn solve_in_place(
        &mut self,
        a: &DMatrix<f64>,
        g: &DMatrix<f64>,
        q: &DMatrix<f64>,
        x: &mut DMatrix<f64>,
        options: &NewtonOptions,
    ) -> Result<Diagnostics, RiccatiError> {
        self.load(a, g, q, x)?;
        self.finish(a, g, q, options, x)
    }

    /// Input checks (the state is rebuilt if n changed) and the start X0 into
    /// `tmp2`, where [`WarmCare::iterate`] expects it.
    fn load(
        &mut self,
        a: &DMatrix<f64>,
        g: &DMatrix<f64>,
        q: &DMatrix<f64>,
        x0: &DMatrix<f64>,
    ) -> Result<(), RiccatiError> {
        if self.at.nrows() != a.nrows() {
            *self = Self::new(a.nrows());
        }
        // Q is usually the same from call to call (the weights): its
        // semidefiniteness is checked again only when it changes.
        let same_q = self.q_checked && q.shape() == self.q_seen.shape() && q.as_slice() == self.q_seen.as_slice();
        check_square_inputs(a, g, q, !same_q, GOrigin::Given, &mut self.tmp)?;
        if !same_q {
            // Q is n×n (checked), as is `q_seen`: a copy, no allocation.
            self.q_seen.copy_from(q);
            self.q_checked = true;
            self.qt_current = false;
        }
        if x0.nrows() != a.nrows() || x0.ncols() != a.nrows() || !x0.as_slice().iter().all(|v| v.is_finite()) {
            return Err(RiccatiError::DimensionMismatch("the warm start X0 must be a finite n×n matrix".into()));
        }
        self.tmp2.copy_from(x0);
        Ok(())
    }

    /// The update from the start in `tmp2`, X into `x_out` (the direct
    /// method's, moved in, after a fallback).
    fn finish(
        &mut self,
        a: &DMatrix<f64>,
        g: &DMatrix<f64>,
        q: &DMatrix<f64>,
        options: &NewtonOptions,
        x_out: &mut DMatrix<f64>,
    ) -> Result<Diagnostics, RiccatiError> {
        let n = a.nrows();
        if n > 0 {
            if let Some(outcome) = self.iterate(a, g, q, options) {
                if x_out.shape() == (n, n) {
                    x_out.copy_from(&self.tmp2);
                } else {
                    *x_out = self.tmp2.clone();
                }
                return Ok(Diagnostics {
                    residual: outcome.residual,
                    closed_loop_abscissa: outcome.abscissa,
                    abscissa_drift: outcome.drift,
                    iterations: outcome.iterations,
                    refinement_steps: 0,
                    method: Method::NewtonKleinman,
                });
            }
            self.has_reference = false;
        }
        let solution = fallback(a, g, q)?;
        *x_out = solution.x;
        Ok(solution.diagnostics)
    }

    /// The iteration from the start X0 in `tmp2` (n ≥ 1), the result in
    /// `tmp2`; `None` when it cannot continue (start not stabilising, singular
    /// Lyapunov equation, no convergence).
    fn iterate(
        &mut self,
        a: &DMatrix<f64>,
        g: &DMatrix<f64>,
        q: &DMatrix<f64>,
        options: &NewtonOptions,
    ) -> Option<Outcome> {
        let (a_norm, g_norm, q_norm) = (frobenius(a), frobenius(g), frobenius(q));
        // X̃ in the reference's coordinates (a new reference at X0 if none).
        symmetrize(&mut self.tmp2);
        let mut fresh = !self.has_reference;
        if fresh {
            self.new_reference(a, g)?;
        }
        self.transform_problem(a, g, q);
        let mut last_step = f64::INFINITY;
        let mut step_before = f64::INFINITY;
        for iteration in 0..=options.max_iterations {
            // G̃X̃ and R(X̃) = Q̃ + X̃Ã + ÃᵀX̃ − X̃G̃X̃.
            mul_into(&mut self.gx, 1.0, &self.gt, &self.xt, 0.0);
            mul_into(&mut self.tmp, 1.0, &self.xt, &self.at, 0.0);
            mul_into(&mut self.tmp2, 1.0, &self.xt, &self.gx, 0.0);
            let residual_norm = assemble_residual(&mut self.res, &self.qt, &self.tmp, &self.tmp2);
            let x_norm = frobenius(&self.xt);
            let residual = residual_norm / residual_scale(a_norm, g_norm, q_norm, x_norm).max(f64::MIN_POSITIVE);
            if !residual.is_finite() {
                return None;
            }
            let (s_k, s_before) = (last_step / x_norm, step_before / x_norm);
            let rate = if s_before.is_finite() { s_k / s_before } else { f64::INFINITY };
            let predicted = if rate < 1.0 { rate * s_k / (1.0 - rate) } else { f64::INFINITY };
            if iteration > 0
                && (s_k <= options.step_tolerance
                    || residual <= options.residual_tolerance
                    || predicted <= options.predicted_error)
            {
                return self.verify(a, g, options, iteration, residual);
            }
            if iteration == options.max_iterations {
                return None;
            }
            // A chord step that contracts too slowly: new reference at X̃ (the
            // next step is a true Newton step).
            if !fresh && iteration >= 2 && rate > MAX_CHORD_RATE {
                self.back_to_original();
                self.new_reference(a, g)?;
                self.transform_problem(a, g, q);
                fresh = true;
                continue;
            }
            // TᵀN + NT = −R̃.
            for (s, r) in self.step.as_mut_slice().iter_mut().zip(self.res.as_slice()) {
                *s = -r;
            }
            solve_symmetric(&self.reference.t, &self.prepared, &mut self.step).ok()?;
            let t = if fresh && options.line_search {
                mul_into(&mut self.tmp, 1.0, &self.step, &self.gt, 0.0);
                mul_into(&mut self.tmp2, 1.0, &self.tmp, &self.step, 0.0);
                line_search_step(&self.res, &self.tmp2)
            } else {
                1.0
            };
            for (x, d) in self.xt.as_mut_slice().iter_mut().zip(self.step.as_slice()) {
                *x += t * d;
            }
            symmetrize(&mut self.xt);
            fresh = false;
            step_before = last_step;
            last_step = t * frobenius(&self.step);
        }
        None
    }

    /// Certify the result (see the module documentation); a new reference at
    /// the result when the certificate fails or the drift is too large. Leaves
    /// the result X = U X̃ Uᵀ in `tmp2`.
    fn verify(
        &mut self,
        a: &DMatrix<f64>,
        g: &DMatrix<f64>,
        options: &NewtonOptions,
        iterations: usize,
        residual: f64,
    ) -> Option<Outcome> {
        // Closed loop M = Ã − G̃X̃ (gx is current), its drift from T, and
        // W = −(MᵀX̃ + X̃M).
        self.tmp.copy_from(&self.at);
        self.tmp -= &self.gx;
        let n = a.nrows();
        let mut drift_sq = 0.0;
        for (m, t) in self.tmp.as_slice().iter().zip(self.reference.t.as_slice()) {
            drift_sq += (m - t) * (m - t);
        }
        let drift = drift_sq.sqrt();
        let m_norm = frobenius(&self.tmp);
        mul_into(&mut self.tmp2, -1.0, &self.xt, &self.tmp, 0.0);
        self.step.copy_from(&self.tmp2);
        add_transpose(&mut self.step, &self.tmp2);
        let x_norm = frobenius(&self.xt);
        let rounding = 4.0 * (n as f64) * f64::EPSILON;
        let certified = drift <= options.max_relative_drift * self.reference.spectral_abscissa().abs()
            && positive_definite(&mut self.tmp2, &self.xt, rounding * x_norm)
            && positive_definite(&mut self.res, &self.step, 2.0 * rounding * m_norm * x_norm);
        self.back_to_original();
        if certified {
            return Some(Outcome { iterations, residual, abscissa: self.reference.spectral_abscissa(), drift });
        }
        // Exact abscissa: new reference at the result.
        self.new_reference(a, g)?;
        Some(Outcome { iterations, residual, abscissa: self.reference.spectral_abscissa(), drift: 0.0 })
    }

    /// `tmp2 ← X = U X̃ Uᵀ` (the current iterate in original coordinates).
    fn back_to_original(&mut self) {
        mul_into(&mut self.tmp, 1.0, &self.reference.q, &self.xt, 0.0);
        mul_into(&mut self.tmp2, 1.0, &self.tmp, &self.reference_ut, 0.0);
        symmetrize(&mut self.tmp2);
    }

    /// Reference Schur form of `A − G X`, X in `tmp2` (original coordinates);
    /// `None` if it cannot be computed or is not stable.
    fn new_reference(&mut self, a: &DMatrix<f64>, g: &DMatrix<f64>) -> Option<()> {
        self.tmp.copy_from(a);
        mul_into(&mut self.tmp, -1.0, g, &self.tmp2, 1.0);
        RealSchur::compute_into(&self.tmp, &mut self.reference, &mut self.schur_work).ok()?;
        self.reference.q.transpose_to(&mut self.reference_ut);
        self.qt_current = false;
        self.reference.blocks_into(&mut self.blocks);
        self.has_reference =
            self.reference.spectral_abscissa() < 0.0 && self.prepared.prepare(&self.reference.t, &self.blocks).is_ok();
        self.has_reference.then_some(())
    }

    /// Ã = UᵀAU, G̃ = UᵀGU, Q̃ = UᵀQU, X̃ = UᵀXU with X in `tmp2`.
    /// Q̃ is kept while neither Q nor the reference changes.
    fn transform_problem(&mut self, a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) {
        let u = &self.reference.q;
        let skip_q = self.qt_current;
        for (index, (m, out, symmetric)) in [
            (a, &mut self.at, false),
            (g, &mut self.gt, true),
            (q, &mut self.qt, true),
            (&self.tmp2, &mut self.xt, true),
        ]
        .into_iter()
        .enumerate()
        {
            if skip_q && index == 2 {
                continue;
            }
            mul_into(&mut self.tmp, 1.0, m, u, 0.0);
            mul_into(out, 1.0, &self.reference_ut, &self.tmp, 0.0);
            if symmetric {
                symmetrize(out);
            }
        }
        self.qt_current = true;
    }
}

/// `m ← m + tᵀ`.
fn add_transpose(m: &mut DMatrix<f64>, t: &DMatrix<f64>) {
    let n = m.nrows();
    let (ms, ts) = (m.as_mut_slice(), t.as_slice());
    for j in 0..n {
        for i in 0..n {
            ms[i + j * n] += ts[j + i * n];
        }
    }
}

fn fallback(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<CareSolution, RiccatiError> {
    let mut solution = solve_care_g(a, g, q)?;
    solution.diagnostics.method = Method::NewtonKleinmanFallback;
    Ok(solution)
}

/// Benner–Byers exact line search: the t ∈ (0, 2] minimising
/// `f(t) = ‖(1 − t)R − t²V‖²_F`, V = NGN (given); f' is the cubic
/// `4β t³ + 6γ t² + (2α − 4γ) t − 2α` with α = ‖R‖², β = ‖V‖², γ = ⟨R, V⟩.
fn line_search_step(r: &DMatrix<f64>, v: &DMatrix<f64>) -> f64 {
    let (alpha, beta, gamma) = (r.norm_squared(), v.norm_squared(), r.dot(v));
    let f = |t: f64| (1.0 - t).powi(2) * alpha - 2.0 * (1.0 - t) * t * t * gamma + t.powi(4) * beta;
    let df = |t: f64| 4.0 * beta * t.powi(3) + 6.0 * gamma * t * t + (2.0 * alpha - 4.0 * gamma) * t - 2.0 * alpha;
    if !(alpha.is_finite() && beta.is_finite()) || alpha == 0.0 {
        return 1.0;
    }
    let mut best = (1.0, f(1.0));
    let mut consider = |t: f64| {
        let value = f(t);
        if t > 0.0 && value < best.1 {
            best = (t, value);
        }
    };
    consider(2.0);
    // Roots of f' in (0, 2]: bracket sign changes on a grid, then bisect.
    const PIECES: usize = 16;
    for k in 0..PIECES {
        let (mut lo, mut hi) = (2.0 * k as f64 / PIECES as f64, 2.0 * (k + 1) as f64 / PIECES as f64);
        if df(lo).signum() == df(hi).signum() {
            continue;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if df(mid).signum() == df(lo).signum() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        consider(0.5 * (lo + hi));
    }
    best.0
}

#[cfg(test)]
mod tests;
