//! Continuous Lyapunov equation `AᵀX + XA + Q = 0` by the Bartels–Stewart
//! algorithm (Bartels & Stewart 1972, "Solution of the matrix equation
//! AX + XB = C", CACM 15(9); Golub & Van Loan, *Matrix Computations*, 4th ed.,
//! §7.6.3), the form needed by Newton–Kleinman for the CARE
//! `AᵀX + XA − XGX + Q = 0`.
//!
//! With the real Schur form `A = U T Uᵀ` ([`RealSchur`]) and `Y = UᵀXU`,
//! `C = UᵀQU`, the equation becomes `TᵀY + YT = −C` with `T` upper
//! quasi-triangular, solved block by block (module `quasi_triangular`:
//! Sylvester systems of order ≤ 4 for the diagonal blocks of `T`).
//!
//! **Symmetry.** When `Q` is symmetric (up to `8·n·u·max|q_ij|`, see
//! [`is_numerically_symmetric`]) so is `Y`, and only the blocks `k ≥ l` are
//! solved, column by column: about half the triangular-solve work, and `X`
//! comes out exactly symmetric, which Newton–Kleinman needs. Dropping the
//! skew part of such a `Q` is a backward perturbation of that size.
//! Otherwise all blocks are solved.
//!
//! **Singularity.** The equation is singular iff `λ_i + λ_j = 0` for two
//! eigenvalues of `A` (Golub & Van Loan Thm. 7.6.2 with `B = A`, `Aᵀ`). It is
//! reported as [`RiccatiError::SingularLyapunov`] when, for some pair,
//! `|λ_i + λ_j| ≤ SINGULARITY_TOLERANCE · n · (|λ_i| + |λ_j|)` (the sum
//! cancels to rounding) or `|λ_i + λ_j| ≤ ε‖A‖_F` (both at the rounding
//! level of the spectrum), or when the solve breaks down or overflows. The
//! test is relative to the pair, not to ‖A‖: stiff systems with a spread
//! spectrum (CAREX 4.4, ‖A‖ ~ 1e12 with eigenvalues ~ 1e-2) are solvable.

use nalgebra::DMatrix;

use crate::dense::mul_into;
use crate::error::RiccatiError;
use crate::quasi_triangular::{solve_general, solve_symmetric, Prepared};
use crate::schur::{check_quasi_triangular, RealSchur};

/// Relative threshold for the singularity test
/// `|λ_i + λ_j| ≤ SINGULARITY_TOLERANCE · n · (|λ_i| + |λ_j|)`.
pub const SINGULARITY_TOLERANCE: f64 = 100.0 * f64::EPSILON;

/// Preallocated buffers for [`solve_lyapunov_with_schur`] at one order `n`.
#[derive(Debug, Clone)]
pub struct LyapunovWorkspace {
    n: usize,
    /// Transformed right-hand side `−UᵀQU`, overwritten by `Y`.
    c: DMatrix<f64>,
    /// Product scratch.
    tmp: DMatrix<f64>,
    /// `Uᵀ`.
    ut: DMatrix<f64>,
    /// What the symmetric triangular solve needs of `T`.
    prepared: Prepared,
    blocks: Vec<(usize, usize)>,
    eigenvalues: Vec<(f64, f64)>,
}

impl LyapunovWorkspace {
    /// Buffers for equations of order `n`.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            c: DMatrix::zeros(n, n),
            tmp: DMatrix::zeros(n, n),
            ut: DMatrix::zeros(n, n),
            prepared: Prepared::default(),
            blocks: Vec::with_capacity(n),
            eigenvalues: Vec::with_capacity(n),
        }
    }

    /// The order this workspace was made for.
    pub fn dim(&self) -> usize {
        self.n
    }
}

/// Solves `AᵀX + XA + Q = 0` (Bartels–Stewart; see the module documentation).
///
/// Errors: `DimensionMismatch` (A not square, Q not n×n), `NonFinite("A" | "Q")`,
/// `NotConverged` (Schur), `SingularLyapunov` (`λ_i + λ_j ≈ 0`).
pub fn solve_lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, RiccatiError> {
    check_shapes(a, q)?;
    let schur = RealSchur::new(a)?;
    let n = a.nrows();
    let mut out = DMatrix::zeros(n, n);
    solve_lyapunov_with_schur(&schur, q, &mut out, &mut LyapunovWorkspace::new(n))?;
    Ok(out)
}

/// Solves the dual (filter) form `AX + XAᵀ + Q = 0`, i.e. [`solve_lyapunov`]
/// with `Aᵀ`. With a workspace: pass the Schur form of `Aᵀ` to
/// [`solve_lyapunov_with_schur`] (its eigenvalues are those of `A`).
pub fn solve_lyapunov_dual(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, RiccatiError> {
    check_shapes(a, q)?;
    solve_lyapunov(&a.transpose(), q)
}

/// Solves `AᵀX + XA + Q = 0` into `out` given the Schur form `A = U T Uᵀ`,
/// using the buffers of `work` (made by `LyapunovWorkspace::new(n)`).
///
/// Nothing is allocated.
///
/// Errors: `DimensionMismatch` (shapes of `schur`, `q`, `out`, `work`, or a `T`
/// that is not upper quasi-triangular), `NonFinite("Q" | "Schur form")`,
/// `SingularLyapunov`.
pub fn solve_lyapunov_with_schur(
    schur: &RealSchur,
    q: &DMatrix<f64>,
    out: &mut DMatrix<f64>,
    work: &mut LyapunovWorkspace,
) -> Result<(), RiccatiError> {
    validate(schur, q, out, work)?;
    let n = schur.dim();
    if n == 0 {
        return Ok(());
    }
    schur.blocks_into(&mut work.blocks);
    schur.eigenvalues_into(&mut work.eigenvalues);
    let (i, j, gap, relative_gap) = closest_opposite_pair(&work.eigenvalues);
    if relative_gap <= SINGULARITY_TOLERANCE * n as f64 || gap <= f64::EPSILON * schur.t.norm() {
        return Err(singular(&work.eigenvalues, i, j));
    }
    let symmetric = is_numerically_symmetric(q);
    transform_rhs(&schur.q, q, work, symmetric);
    let solved = if symmetric {
        work.prepared.prepare_once(&schur.t, &work.blocks);
        solve_symmetric(&schur.t, &work.prepared, &mut work.c)
    } else {
        solve_general(&schur.t, &work.blocks, &mut work.c)
    };
    if solved.is_err() {
        return Err(singular(&work.eigenvalues, i, j));
    }
    // X = U Y Uᵀ.
    mul_into(&mut work.tmp, 1.0, &schur.q, &work.c, 0.0);
    mul_into(out, 1.0, &work.tmp, &work.ut, 0.0);
    if symmetric {
        symmetrize(out);
    }
    if out.iter().any(|v| !v.is_finite()) {
        return Err(singular(&work.eigenvalues, i, j));
    }
    Ok(())
}

/// `true` when `max|q_ij − q_ji| ≤ 8·n·u·max|q_ij|`: the symmetric path of the
/// solver is then used with `(Q + Qᵀ)/2`.
pub fn is_numerically_symmetric(q: &DMatrix<f64>) -> bool {
    let n = q.nrows();
    if q.ncols() != n {
        return false;
    }
    let mut asym: f64 = 0.0;
    for j in 0..n {
        for i in j + 1..n {
            asym = asym.max((q[(i, j)] - q[(j, i)]).abs());
        }
    }
    asym <= 8.0 * n as f64 * f64::EPSILON * q.amax()
}

fn check_shapes(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<(), RiccatiError> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(RiccatiError::DimensionMismatch(format!("A must be square, is {}x{}", n, a.ncols())));
    }
    if q.shape() != (n, n) {
        return Err(RiccatiError::DimensionMismatch(format!("Q must be {n}x{n}, is {}x{}", q.nrows(), q.ncols())));
    }
    Ok(())
}

fn validate(
    schur: &RealSchur,
    q: &DMatrix<f64>,
    out: &DMatrix<f64>,
    work: &LyapunovWorkspace,
) -> Result<(), RiccatiError> {
    let n = schur.t.nrows();
    let shapes =
        [("T", schur.t.shape()), ("U (Schur vectors)", schur.q.shape()), ("Q", q.shape()), ("out", out.shape())];
    for (name, shape) in shapes {
        if shape != (n, n) {
            return Err(RiccatiError::DimensionMismatch(format!("{name} must be {n}x{n}, is {}x{}", shape.0, shape.1)));
        }
    }
    if work.n != n {
        return Err(RiccatiError::DimensionMismatch(format!("workspace is for n = {}, equation has n = {n}", work.n)));
    }
    if q.iter().any(|v| !v.is_finite()) {
        return Err(RiccatiError::NonFinite("Q"));
    }
    if schur.t.iter().chain(schur.q.iter()).any(|v| !v.is_finite()) {
        return Err(RiccatiError::NonFinite("Schur form"));
    }
    check_quasi_triangular(&schur.t).map_err(|row| {
        RiccatiError::DimensionMismatch(format!("Schur factor T is not upper quasi-triangular (row {row})"))
    })
}

/// Indices `i ≤ j` minimising `|λ_i + λ_j|` and that minimum. The search uses
/// the cheap 1-norm `|Re| + |Im|` of the sum (within √2 of the modulus); the
/// modulus of the pair found is returned.
/// The pair (i ≤ j) with the smallest `|λ_i + λ_j| / (|λ_i| + |λ_j|)`; returns
/// the indices, `|λ_i + λ_j|` and that relative gap (0 for a pair of zeros).
fn closest_opposite_pair(eig: &[(f64, f64)]) -> (usize, usize, f64, f64) {
    // Squared quantities in the pair loop: no square root per pair.
    let mut best = (0, 0, f64::INFINITY);
    for (i, li) in eig.iter().enumerate() {
        let mi = li.0 * li.0 + li.1 * li.1;
        for (j, lj) in eig.iter().enumerate().skip(i) {
            let (sr, si) = (li.0 + lj.0, li.1 + lj.1);
            let gap2 = sr * sr + si * si;
            let mj = lj.0 * lj.0 + lj.1 * lj.1;
            // (|λi| + |λj|)² ≥ |λi|² + |λj|², within a factor 2: the exact
            // scale is recomputed for the best pair below.
            let relative2 = if mi + mj == 0.0 { 0.0 } else { gap2 / (mi + mj) };
            if relative2 < best.2 {
                best = (i, j, relative2);
            }
        }
    }
    let (i, j, _) = best;
    match (eig.get(i), eig.get(j)) {
        (Some(li), Some(lj)) => {
            let gap = (li.0 + lj.0).hypot(li.1 + lj.1);
            let scale = li.0.hypot(li.1) + lj.0.hypot(lj.1);
            (i, j, gap, if scale == 0.0 { 0.0 } else { gap / scale })
        }
        _ => (0, 0, f64::INFINITY, f64::INFINITY),
    }
}

fn singular(eig: &[(f64, f64)], i: usize, j: usize) -> RiccatiError {
    let fmt = |(re, im): (f64, f64)| format!("{re:e}{im:+e}i");
    RiccatiError::SingularLyapunov(fmt(eig[i]), fmt(eig[j]))
}

/// `c = −Uᵀ Q U` (symmetrised on the symmetric path) and `ut = Uᵀ`.
fn transform_rhs(u: &DMatrix<f64>, q: &DMatrix<f64>, work: &mut LyapunovWorkspace, symmetric: bool) {
    u.transpose_to(&mut work.ut);
    mul_into(&mut work.tmp, 1.0, q, u, 0.0);
    mul_into(&mut work.c, -1.0, &work.ut, &work.tmp, 0.0);
    if symmetric {
        symmetrize(&mut work.c);
    }
}

/// `m ← (m + mᵀ)/2` in place.
pub(crate) fn symmetrize(m: &mut DMatrix<f64>) {
    let n = m.nrows();
    let s = m.as_mut_slice();
    for j in 0..n {
        for i in j + 1..n {
            let v = 0.5 * (s[i + j * n] + s[j + i * n]);
            s[i + j * n] = v;
            s[j + i * n] = v;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::test_support::Rng;

    /// `‖AᵀX + XA + Q‖_F / (2‖A‖_F‖X‖_F + ‖Q‖_F)`.
    fn residual(a: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
        let r = a.transpose() * x + x * a + q;
        r.norm() / (2.0 * a.norm() * x.norm() + q.norm())
    }

    /// Random matrix shifted to be stable: `M − (α(M) + margin) I`.
    fn stable(rng: &mut Rng, n: usize, margin: f64) -> DMatrix<f64> {
        let m = rng.matrix(n, n);
        let alpha = RealSchur::new(&m).unwrap().spectral_abscissa();
        m - DMatrix::identity(n, n) * (alpha + margin)
    }

    /// Dense reference: `(I ⊗ Aᵀ + Aᵀ ⊗ I) vec X = −vec Q` by LU.
    fn kronecker_solve(a: &DMatrix<f64>, q: &DMatrix<f64>) -> DMatrix<f64> {
        let n = a.nrows();
        let mut k = DMatrix::zeros(n * n, n * n);
        for j in 0..n {
            for i in 0..n {
                let row = i + n * j;
                for i2 in 0..n {
                    k[(row, i2 + n * j)] += a[(i2, i)];
                }
                for j2 in 0..n {
                    k[(row, i + n * j2)] += a[(j2, j)];
                }
            }
        }
        let rhs = -nalgebra::DVector::from_column_slice(q.as_slice());
        let x = k.full_piv_lu().solve(&rhs).unwrap();
        DMatrix::from_column_slice(n, n, x.as_slice())
    }

    fn assert_residual(a: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>, what: &str) -> f64 {
        let n = a.nrows();
        let res = residual(a, q, x);
        assert!(res <= 1e-14 * n as f64, "{what}, n = {n}: residual {res:e}");
        res / n as f64
    }

    #[test]
    fn random_stable_n_1_to_42() {
        let mut rng = Rng::new(11);
        let mut worst: f64 = 0.0;
        for n in 1..=42 {
            let a = stable(&mut rng, n, 0.5);
            let q = rng.spd(n, 0.1);
            let x = solve_lyapunov(&a, &q).unwrap();
            worst = worst.max(assert_residual(&a, &q, &x, "spd Q"));
            assert_eq!(x, x.transpose(), "X must be exactly symmetric");
            let min_eig = x.clone().symmetric_eigenvalues().min();
            assert!(min_eig > 0.0, "n = {n}: X not positive definite ({min_eig:e})");
            // Non-symmetric Q: full solve.
            let q = rng.matrix(n, n);
            let x = solve_lyapunov(&a, &q).unwrap();
            worst = worst.max(assert_residual(&a, &q, &x, "general Q"));
        }
        eprintln!("random stable: worst residual / n = {worst:e}");
    }

    #[test]
    fn matches_kronecker_solve() {
        let mut rng = Rng::new(12);
        let mut worst: f64 = 0.0;
        for n in 1..=6 {
            for trial in 0..4 {
                // Unstable A too: only λ_i + λ_j ≠ 0 matters.
                let a = if trial % 2 == 0 { stable(&mut rng, n, 0.3) } else { rng.matrix(n, n) };
                let q = if trial < 2 { rng.spd(n, 0.1) } else { rng.matrix(n, n) };
                let want = kronecker_solve(&a, &q);
                let got = solve_lyapunov(&a, &q).unwrap();
                let rel = (&got - &want).norm() / want.norm();
                assert!(rel <= 1e-12, "n = {n}, trial {trial}: relative difference {rel:e}");
                worst = worst.max(rel);
            }
        }
        eprintln!("vs Kronecker: worst relative difference {worst:e}");
    }

    #[test]
    fn complex_pairs_nearly_defective_badly_scaled() {
        let mut rng = Rng::new(13);
        let mut worst: f64 = 0.0;
        for n in [2, 5, 12, 21] {
            // Lightly damped oscillators: many 2×2 blocks.
            let mut d = DMatrix::zeros(n, n);
            let mut i = 0;
            while i + 1 < n {
                let w = 1.0 + i as f64;
                d[(i, i)] = -0.01;
                d[(i + 1, i + 1)] = -0.01;
                d[(i, i + 1)] = w;
                d[(i + 1, i)] = -w;
                i += 2;
            }
            if i < n {
                d[(i, i)] = -1.0;
            }
            let s = rng.matrix(n, n) + DMatrix::identity(n, n) * 3.0;
            let a = &s * d * s.clone().try_inverse().unwrap();
            let q = rng.spd(n, 0.1);
            let x = solve_lyapunov(&a, &q).unwrap();
            worst = worst.max(assert_residual(&a, &q, &x, "oscillators"));
            // Nearly defective: Jordan block at −1 perturbed by 1e-8.
            let mut j = DMatrix::identity(n, n) * -1.0;
            for i in 0..n - 1 {
                j[(i, i + 1)] = 1.0;
                j[(i + 1, i)] = 1e-8 * rng.uniform();
            }
            let a = &s * j * s.clone().try_inverse().unwrap();
            let x = solve_lyapunov(&a, &q).unwrap();
            worst = worst.max(assert_residual(&a, &q, &x, "nearly defective"));
            // Badly scaled: D M D⁻¹, D spanning 1e-4..1e4, made stable.
            let dd: Vec<f64> = (0..n).map(|i| 10f64.powf(-4.0 + 8.0 * i as f64 / n as f64)).collect();
            let m = stable(&mut rng, n, 0.2);
            let a = DMatrix::from_fn(n, n, |i, k| dd[i] * m[(i, k)] / dd[k]);
            let x = solve_lyapunov(&a, &q).unwrap();
            worst = worst.max(assert_residual(&a, &q, &x, "badly scaled"));
            for scale in [1e-100, 1e100] {
                let (a, q) = (&a * scale, &q * scale);
                let x = solve_lyapunov(&a, &q).unwrap();
                worst = worst.max(assert_residual(&a, &q, &x, "scaled by 1e±100"));
            }
        }
        eprintln!("structured: worst residual / n = {worst:e}");
    }

    #[test]
    fn dual_form() {
        let mut rng = Rng::new(14);
        for n in [1, 3, 10, 20] {
            let a = stable(&mut rng, n, 0.5);
            let q = rng.spd(n, 0.1);
            let x = solve_lyapunov_dual(&a, &q).unwrap();
            let r = &a * &x + &x * a.transpose() + &q;
            let res = r.norm() / (2.0 * a.norm() * x.norm() + q.norm());
            assert!(res <= 1e-14 * n as f64, "n = {n}: dual residual {res:e}");
        }
    }

    #[test]
    fn workspace_reuse_matches_allocating_solve() {
        let mut rng = Rng::new(15);
        let n = 15;
        let mut work = LyapunovWorkspace::new(n);
        let mut out = DMatrix::from_element(n, n, f64::NAN); // never read
        for _ in 0..5 {
            let a = stable(&mut rng, n, 0.1);
            let q = rng.spd(n, 0.1);
            let schur = RealSchur::new(&a).unwrap();
            solve_lyapunov_with_schur(&schur, &q, &mut out, &mut work).unwrap();
            assert_eq!(out, solve_lyapunov(&a, &q).unwrap());
            assert_residual(&a, &q, &out, "workspace");
        }
    }

    #[test]
    fn nearly_symmetric_q_takes_symmetric_path() {
        let mut rng = Rng::new(16);
        let n = 8;
        let a = stable(&mut rng, n, 0.5);
        let g = rng.spd(n, 0.1);
        let x0 = rng.spd(n, 0.1);
        // (GX)ᵀX: symmetric in exact arithmetic, not in floating point.
        let q = rng.spd(n, 0.1) + (&g * &x0).transpose() * &x0;
        assert!(is_numerically_symmetric(&q));
        let x = solve_lyapunov(&a, &q).unwrap();
        assert_eq!(x, x.transpose());
        assert_residual(&a, &q, &x, "nearly symmetric Q");
        assert!(!is_numerically_symmetric(&rng.matrix(n, n)));
    }

    #[test]
    fn singular_equation_is_reported() {
        // λ = ±1: 1 + (−1) = 0, hidden by an orthogonal change of basis.
        let c = 0.6;
        let s = 0.8;
        let u = DMatrix::from_row_slice(3, 3, &[c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0]);
        let d = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, -1.0, -2.0]));
        let a = &u * d * u.transpose();
        let q = DMatrix::identity(3, 3);
        assert!(matches!(solve_lyapunov(&a, &q), Err(RiccatiError::SingularLyapunov(_, _))));
        // Undamped oscillator: λ + λ̄ = 0 within one 2×2 block.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 2.0, -2.0, 0.0]);
        let err = solve_lyapunov(&a, &DMatrix::identity(2, 2)).unwrap_err();
        assert!(matches!(err, RiccatiError::SingularLyapunov(_, _)), "{err:?}");
        // Zero eigenvalue (double integrator).
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        assert!(matches!(solve_lyapunov(&a, &DMatrix::identity(2, 2)), Err(RiccatiError::SingularLyapunov(_, _))));
        assert!(matches!(solve_lyapunov(&DMatrix::zeros(3, 3), &q), Err(RiccatiError::SingularLyapunov(_, _))));
    }

    #[test]
    fn bad_input_is_an_error() {
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -2.0]);
        let q = DMatrix::identity(2, 2);
        assert!(matches!(solve_lyapunov(&a, &DMatrix::identity(3, 3)), Err(RiccatiError::DimensionMismatch(_))));
        assert!(matches!(solve_lyapunov(&DMatrix::zeros(2, 3), &q), Err(RiccatiError::DimensionMismatch(_))));
        let mut bad = q.clone();
        bad[(0, 1)] = f64::NAN;
        assert_eq!(solve_lyapunov(&a, &bad), Err(RiccatiError::NonFinite("Q")));
        let mut bad = a.clone();
        bad[(1, 1)] = f64::INFINITY;
        assert_eq!(solve_lyapunov(&bad, &q), Err(RiccatiError::NonFinite("A")));
        let schur = RealSchur::new(&a).unwrap();
        let mut out = DMatrix::zeros(2, 2);
        let mut work = LyapunovWorkspace::new(3);
        assert!(matches!(
            solve_lyapunov_with_schur(&schur, &q, &mut out, &mut work),
            Err(RiccatiError::DimensionMismatch(_))
        ));
        let not_schur = RealSchur { q: DMatrix::identity(3, 3), t: DMatrix::from_element(3, 3, 1.0) };
        let mut out = DMatrix::zeros(3, 3);
        assert!(matches!(
            solve_lyapunov_with_schur(&not_schur, &DMatrix::identity(3, 3), &mut out, &mut work),
            Err(RiccatiError::DimensionMismatch(_))
        ));
        // n = 0 is a valid, empty equation.
        assert_eq!(solve_lyapunov(&DMatrix::zeros(0, 0), &DMatrix::zeros(0, 0)).unwrap().shape(), (0, 0));
    }

    #[test]
    fn known_scalar_and_diagonal_solutions() {
        // a x + x a + q = 0 → x = −q / (2a).
        let x = solve_lyapunov(&DMatrix::from_element(1, 1, -2.0), &DMatrix::from_element(1, 1, 3.0)).unwrap();
        assert_eq!(x[(0, 0)], 0.75);
        // Diagonal A: x_ij = −q_ij / (a_i + a_j).
        let a = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![-1.0, -2.0, -4.0]));
        let q = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 3.0, 2.0, 5.0, 6.0, 3.0, 6.0, 9.0]);
        let x = solve_lyapunov(&a, &q).unwrap();
        let want = DMatrix::from_fn(3, 3, |i, j| q[(i, j)] / -(a[(i, i)] + a[(j, j)]));
        assert!((x - want).amax() < 1e-15);
    }
}
