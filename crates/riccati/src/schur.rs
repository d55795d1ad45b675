//! Real Schur decomposition `A = Q T Qᵀ` with a standardised quasi-triangular `T`.
//!
//! Our own implementation, in place on column-major buffers, without
//! allocation when the output and a [`SchurWorkspace`] are reused
//! ([`RealSchur::compute_into`]):
//!
//! 1. exact power-of-two scaling if `max |a_ij|` is outside `[2^−300, 2^300]`;
//! 2. Householder reduction to upper Hessenberg form with backward
//!    accumulation of `Q` (Golub & Van Loan, *Matrix Computations*, 4th ed.,
//!    alg. 7.4.2; LAPACK `dgehd2` + `dorghr`; module `hessenberg`);
//! 3. the Francis double-shift implicit QR iteration of LAPACK `dlahqr`
//!    (GvL §7.5): Ahues–Tisseur deflation criterion, search for two consecutive
//!    small subdiagonals, exceptional shifts after 10 and 20 iterations without
//!    deflation (these break the cycling of e.g. cyclic permutation matrices),
//!    at most `30·max(n, 10)` sweeps per active window, transformations
//!    accumulated into `Q`.
//!
//! The result is in the standard form of LAPACK `dhseqr`:
//!
//! - every entry below the first subdiagonal is exactly zero;
//! - a subdiagonal entry that is negligible by the Ahues–Tisseur criterion is
//!   set to exactly zero when it deflates;
//! - every remaining 2×2 diagonal block is in the standard form of LAPACK
//!   `dlanv2`: `[[a, b], [c, a]]` with `b·c < 0` (a genuine complex pair
//!   `a ± i√(−bc)`); a 2×2 block with real eigenvalues is split by a Givens
//!   rotation into two 1×1 blocks, `Q` and `T` being updated consistently.
//!
//! After that the block structure is read off the subdiagonal alone: `T[(i+1, i)]`
//! is nonzero exactly when a 2×2 block starts at `i` ([`RealSchur::blocks`]).
//!
//! [`spectral_abscissa_of`] and [`eigenvalues_of`] run the same iteration
//! without `Q` and updating only the active window (stability checks).

use nalgebra::DMatrix;

use crate::error::RiccatiError;
use crate::hessenberg;

/// QR sweeps allowed per active window, per row (LAPACK `dlahqr`: 30 per
/// eigenvalue, at least 300).
const ITERATIONS_PER_ROW: usize = 30;

/// Real Schur form `A = Q T Qᵀ` of a real square matrix.
///
/// `Q` is orthogonal, `T` is upper quasi-triangular with 1×1 blocks (real
/// eigenvalues) and standardised 2×2 blocks `[[a, b], [c, a]]`, `b·c < 0`
/// (complex pairs `a ± i√(−bc)`). Entries of `T` below the subdiagonal, and
/// subdiagonal entries outside 2×2 blocks, are exactly zero.
#[derive(Debug, Clone, PartialEq)]
pub struct RealSchur {
    /// Orthogonal Schur vectors.
    pub q: DMatrix<f64>,
    /// Upper quasi-triangular Schur form.
    pub t: DMatrix<f64>,
}

impl RealSchur {
    /// Real Schur decomposition of `a` (copied).
    ///
    /// Errors: `DimensionMismatch` if `a` is not square, `NonFinite("A")` for a NaN
    /// or infinity, `NotConverged { method: "real Schur", .. }` if the QR iteration
    /// does not deflate within `30·max(n, 10)` sweeps of an active window.
    pub fn new(a: &DMatrix<f64>) -> Result<Self, RiccatiError> {
        Self::from_matrix(a.clone())
    }

    /// Real Schur decomposition of `a`, consuming it (saves one copy).
    pub fn from_matrix(a: DMatrix<f64>) -> Result<Self, RiccatiError> {
        check_square_finite(&a)?;
        let n = a.nrows();
        let mut schur = Self { q: DMatrix::zeros(n, n), t: a };
        let mut work = SchurWorkspace::new(n);
        schur_in_place(&mut schur.t, Some(&mut schur.q), &mut work)?;
        Ok(schur)
    }

    /// Real Schur decomposition of `a` into `out`, reusing its storage and the
    /// scratch space in `work`: no allocation once `out` and `work` have been
    /// used for an `n × n` matrix. On error `out` holds garbage.
    pub fn compute_into(a: &DMatrix<f64>, out: &mut RealSchur, work: &mut SchurWorkspace) -> Result<(), RiccatiError> {
        check_square_finite(a)?;
        let n = a.nrows();
        if out.t.shape() == (n, n) {
            out.t.copy_from(a);
        } else {
            out.t = a.clone();
        }
        if out.q.shape() != (n, n) {
            out.q = DMatrix::zeros(n, n);
        }
        schur_in_place(&mut out.t, Some(&mut out.q), work)
    }

    /// Order of the matrix.
    pub fn dim(&self) -> usize {
        self.t.nrows()
    }

    /// Diagonal blocks of `T` as `(start, size)`, size 1 or 2, in order.
    pub fn blocks(&self) -> Vec<(usize, usize)> {
        let mut out = Vec::with_capacity(self.dim());
        self.blocks_into(&mut out);
        out
    }

    /// [`Self::blocks`] into a reused buffer (cleared first; no allocation once
    /// its capacity is `n`).
    pub fn blocks_into(&self, out: &mut Vec<(usize, usize)>) {
        quasi_triangular_blocks_into(&self.t, out);
    }

    /// Eigenvalues `(re, im)` block by block; a complex pair is listed as
    /// `(a, +ω)` then `(a, −ω)`.
    pub fn eigenvalues(&self) -> Vec<(f64, f64)> {
        let mut out = Vec::with_capacity(self.dim());
        self.eigenvalues_into(&mut out);
        out
    }

    /// [`Self::eigenvalues`] into a reused buffer (cleared first).
    pub fn eigenvalues_into(&self, out: &mut Vec<(f64, f64)>) {
        out.clear();
        let n = self.dim();
        let mut i = 0;
        while i < n {
            if block_size_at(&self.t, i) == 2 {
                let [l1, l2] =
                    eigenvalues_2x2(self.t[(i, i)], self.t[(i, i + 1)], self.t[(i + 1, i)], self.t[(i + 1, i + 1)]);
                out.push(l1);
                out.push(l2);
                i += 2;
            } else {
                out.push((self.t[(i, i)], 0.0));
                i += 1;
            }
        }
    }

    /// Spectral abscissa `α(A) = max Re λ(A)` (−∞ for an empty matrix).
    pub fn spectral_abscissa(&self) -> f64 {
        // Both eigenvalues of a standardised 2×2 block have real part (t_ii + t_jj)/2;
        // for robustness (public fields) the block formula is used anyway.
        let n = self.dim();
        let mut alpha = f64::NEG_INFINITY;
        let mut i = 0;
        while i < n {
            if block_size_at(&self.t, i) == 2 {
                let [l1, l2] =
                    eigenvalues_2x2(self.t[(i, i)], self.t[(i, i + 1)], self.t[(i + 1, i)], self.t[(i + 1, i + 1)]);
                alpha = alpha.max(l1.0).max(l2.0);
                i += 2;
            } else {
                alpha = alpha.max(self.t[(i, i)]);
                i += 1;
            }
        }
        alpha
    }

    /// `Q T Qᵀ` (for checks).
    pub fn reconstruct(&self) -> DMatrix<f64> {
        &self.q * &self.t * self.q.transpose()
    }

    #[cfg(test)]
    /// Cleans nalgebra's output into the standard form described in the module
    /// documentation. Fails if a diagonal block larger than 2×2 remains.
    fn standardize(&mut self) -> Result<(), RiccatiError> {
        zero_below_subdiagonal(&mut self.t);
        deflate_negligible_subdiagonals(&mut self.t);
        check_quasi_triangular(&self.t).map_err(|i| RiccatiError::NotConverged {
            method: "real Schur",
            iterations: 0,
            detail: format!("diagonal block larger than 2x2 at row {i}"),
        })?;
        let n = self.dim();
        let mut i = 0;
        while i + 1 < n {
            if self.t[(i + 1, i)] != 0.0 {
                self.standardize_block(i);
                i += 2;
            } else {
                i += 1;
            }
        }
        Ok(())
    }

    #[cfg(test)]
    /// Standardises the 2×2 block at `(i, i)` with [`lanv2`] and applies the
    /// rotation to the rest of `T` and to `Q`: `T ← Gᵀ T G`, `Q ← Q G`.
    fn standardize_block(&mut self, i: usize) {
        let n = self.dim();
        let j = i + 1;
        let b = lanv2(self.t[(i, i)], self.t[(i, j)], self.t[(j, i)], self.t[(j, j)]);
        self.t[(i, i)] = b.a;
        self.t[(i, j)] = b.b;
        self.t[(j, i)] = b.c;
        self.t[(j, j)] = b.d;
        let (cs, sn) = (b.cs, b.sn);
        if cs == 1.0 && sn == 0.0 {
            return;
        }
        // Rows i, j of T right of the block: premultiply by Gᵀ = [[cs, sn], [−sn, cs]].
        for k in j + 1..n {
            let (x, y) = (self.t[(i, k)], self.t[(j, k)]);
            self.t[(i, k)] = cs * x + sn * y;
            self.t[(j, k)] = cs * y - sn * x;
        }
        // Columns i, j of T above the block, and of Q: postmultiply by G = [[cs, −sn], [sn, cs]].
        for k in 0..i {
            let (x, y) = (self.t[(k, i)], self.t[(k, j)]);
            self.t[(k, i)] = cs * x + sn * y;
            self.t[(k, j)] = cs * y - sn * x;
        }
        for k in 0..n {
            let (x, y) = (self.q[(k, i)], self.q[(k, j)]);
            self.q[(k, i)] = cs * x + sn * y;
            self.q[(k, j)] = cs * y - sn * x;
        }
    }
}

/// Scratch space for [`RealSchur::compute_into`], [`spectral_abscissa_of`] and
/// [`eigenvalues_of`]; grows to the largest `n` seen and is then reused without
/// allocation.
#[derive(Debug, Clone, Default)]
pub struct SchurWorkspace {
    /// Householder scalars of the Hessenberg reduction.
    tau: Vec<f64>,
    /// Matrix-vector product scratch.
    w: Vec<f64>,
    /// Real and imaginary parts of the eigenvalues, by diagonal position.
    wr: Vec<f64>,
    wi: Vec<f64>,
    /// Hessenberg / Schur matrix of the eigenvalues-only mode.
    h: DMatrix<f64>,
}

impl SchurWorkspace {
    /// Workspace sized for `n × n` matrices.
    pub fn new(n: usize) -> Self {
        let mut w = Self::default();
        w.reserve(n);
        w
    }

    fn reserve(&mut self, n: usize) {
        if self.tau.len() < n {
            self.tau.resize(n, 0.0);
            self.w.resize(n, 0.0);
            self.wr.resize(n, 0.0);
            self.wi.resize(n, 0.0);
        }
    }
}

/// Spectral abscissa `max Re λ(A)` by the Hessenberg QR iteration without
/// Schur vectors and updating only the active window (15–35 % cheaper than
/// [`RealSchur::compute_into`] for n = 12…42: the iteration is bound by the
/// latency of the bulge chase, not by its flops); −∞ for an empty matrix.
///
/// Errors as [`RealSchur::new`].
pub fn spectral_abscissa_of(a: &DMatrix<f64>, work: &mut SchurWorkspace) -> Result<f64, RiccatiError> {
    eigenvalues_in_work(a, work)?;
    let n = a.nrows();
    Ok(work.wr[..n].iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v)))
}

/// Eigenvalues `(re, im)` of `a` into `out` (cleared first), without Schur
/// vectors; complex pairs as `(a, +ω)` then `(a, −ω)`, in the order of the
/// diagonal of the (uncomputed) Schur form. Errors as [`RealSchur::new`].
pub fn eigenvalues_of(
    a: &DMatrix<f64>,
    work: &mut SchurWorkspace,
    out: &mut Vec<(f64, f64)>,
) -> Result<(), RiccatiError> {
    eigenvalues_in_work(a, work)?;
    out.clear();
    let n = a.nrows();
    out.extend(work.wr[..n].iter().zip(&work.wi[..n]).map(|(&r, &i)| (r, i)));
    Ok(())
}

fn eigenvalues_in_work(a: &DMatrix<f64>, work: &mut SchurWorkspace) -> Result<(), RiccatiError> {
    check_square_finite(a)?;
    let n = a.nrows();
    let mut h = std::mem::take(&mut work.h);
    if h.shape() == (n, n) {
        h.copy_from(a);
    } else {
        h = a.clone();
    }
    let r = schur_in_place(&mut h, None, work);
    work.h = h;
    r
}

/// Schur form of `t` in place; Schur vectors into `q` if given (`n × n`,
/// overwritten). Eigenvalues are left in `work.wr`, `work.wi`.
fn schur_in_place(
    t: &mut DMatrix<f64>,
    q: Option<&mut DMatrix<f64>>,
    work: &mut SchurWorkspace,
) -> Result<(), RiccatiError> {
    let n = t.nrows();
    work.reserve(n);
    let amax = t.amax();
    if n == 0 || amax == 0.0 {
        if let Some(q) = q {
            q.fill_with_identity();
        }
        work.wr[..n].fill(0.0);
        work.wi[..n].fill(0.0);
        return Ok(());
    }
    // Exact power-of-two scaling to the nearest end of a safe range (it commutes
    // with the rounding; scaling all the way to 1 would push the small entries
    // of a graded matrix needlessly close to underflow).
    let e = if amax > SCALE_MAX {
        SCALE_EXP - amax.log2().ceil() as i32
    } else if amax < SCALE_MIN {
        -SCALE_EXP - amax.log2().floor() as i32
    } else {
        0
    };
    let ts = t.as_mut_slice();
    if e != 0 {
        scale_pow2(ts, e);
    }
    hessenberg::reduce(ts, n, &mut work.tau, &mut work.w);
    let wantt = q.is_some();
    let qs = q.map(|q| {
        let qs = q.as_mut_slice();
        hessenberg::accumulate_q(ts, n, &work.tau, qs);
        qs
    });
    hessenberg::zero_below_subdiagonal(ts, n);
    lahqr_dispatch(ts, n, qs, wantt, &mut work.wr[..n], &mut work.wi[..n]).map_err(|(iterations, row)| {
        RiccatiError::NotConverged {
            method: "real Schur",
            iterations,
            detail: format!("Francis QR iteration did not deflate row {row}"),
        }
    })?;
    // Guard against anything non-finite slipping through (it cannot deflate, so
    // this is belt and braces).
    let finite = if wantt {
        ts.iter().all(|v| v.is_finite())
    } else {
        work.wr[..n].iter().chain(&work.wi[..n]).all(|v| v.is_finite())
    };
    if !finite {
        return Err(RiccatiError::NotConverged {
            method: "real Schur",
            iterations: 0,
            detail: "non-finite value in the QR iteration".to_string(),
        });
    }
    if e != 0 {
        if wantt {
            scale_pow2(ts, -e);
        }
        scale_pow2(&mut work.wr[..n], -e);
        scale_pow2(&mut work.wi[..n], -e);
    }
    Ok(())
}

/// Matrices with `max |a_ij|` in `[2^−SCALE_EXP, 2^SCALE_EXP]` are not rescaled:
/// products of two entries and sums of squares of a column stay far from
/// overflow and underflow.
const SCALE_EXP: i32 = 300;
const SCALE_MIN: f64 = 4.909093465297727e-91; // 2^−300
const SCALE_MAX: f64 = 2.037035976334486e90; // 2^300

/// `x ← 2^e x` (in steps that stay representable).
fn scale_pow2(x: &mut [f64], mut e: i32) {
    while e != 0 {
        let step = e.clamp(-1000, 1000);
        let f = 2f64.powi(step);
        x.iter_mut().for_each(|v| *v *= f);
        e -= step;
    }
}

#[cfg(test)]
static SWEEPS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// Exceptional shift every `KEXSH` iterations without deflation (LAPACK).
const KEXSH: usize = 10;

/// [`lahqr`], compiled for AVX2 when the CPU has it: the same IEEE operations
/// in the same order (no fused multiply-add), so bit for bit the same result
/// on every x86-64 machine.
fn lahqr_dispatch(
    h: &mut [f64],
    n: usize,
    z: Option<&mut [f64]>,
    wantt: bool,
    wr: &mut [f64],
    wi: &mut [f64],
) -> Result<(), (usize, usize)> {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above).
        return unsafe { lahqr_avx2(h, n, z, wantt, wr, wi) };
    }
    lahqr(h, n, z, wantt, wr, wi)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn lahqr_avx2(
    h: &mut [f64],
    n: usize,
    z: Option<&mut [f64]>,
    wantt: bool,
    wr: &mut [f64],
    wi: &mut [f64],
) -> Result<(), (usize, usize)> {
    lahqr(h, n, z, wantt, wr, wi)
}

/// Francis double-shift QR iteration on the upper Hessenberg column-major
/// `n × n` `h` (LAPACK `dlahqr` of LAPACK 3.x: Ahues–Tisseur deflation test,
/// exceptional shifts, 2×2 blocks standardised by [`lanv2`]).
///
/// With `wantt` the full Schur form is computed, otherwise only the eigenvalues
/// (the active window is updated). The transformations are accumulated into
/// `z` (`z ← z U`) if given (requires `wantt`). Eigenvalues go to `wr`, `wi`.
/// On failure returns `(iterations, row)`.
#[inline(always)]
fn lahqr(
    h: &mut [f64],
    n: usize,
    mut z: Option<&mut [f64]>,
    wantt: bool,
    wr: &mut [f64],
    wi: &mut [f64],
) -> Result<(), (usize, usize)> {
    debug_assert!(z.is_none() || wantt);
    if n == 0 {
        return Ok(());
    }
    let ix = |i: usize, j: usize| i + j * n;
    let ulp = f64::EPSILON;
    let smlnum = f64::MIN_POSITIVE * (n as f64 / ulp);
    let itmax = ITERATIONS_PER_ROW * n.max(10);
    let mut kdefl = 0usize;
    let mut total = 0usize;
    let mut i = n - 1;
    loop {
        let mut l = 0usize;
        let mut deflated = false;
        let (mut i1, mut i2) = (0usize, n - 1);
        for _its in 0..=itmax {
            total += 1;
            // Look for a single small subdiagonal element.
            let mut k = i;
            while k > l {
                let hkk1 = h[ix(k, k - 1)].abs();
                if hkk1 <= smlnum {
                    break;
                }
                let (hk1k1, hkk) = (h[ix(k - 1, k - 1)], h[ix(k, k)]);
                let mut tst = hk1k1.abs() + hkk.abs();
                if tst == 0.0 {
                    if k >= 2 {
                        tst += h[ix(k - 1, k - 2)].abs();
                    }
                    if k + 1 < n {
                        tst += h[ix(k + 1, k)].abs();
                    }
                }
                if hkk1 <= ulp * tst {
                    // Ahues & Tisseur (LAWN 122, 1997): conservative small-subdiagonal test.
                    let hk1k = h[ix(k - 1, k)].abs();
                    let (ab, ba) = (hkk1.max(hk1k), hkk1.min(hk1k));
                    let diff = (hk1k1 - hkk).abs();
                    let (aa, bb) = (hkk.abs().max(diff), hkk.abs().min(diff));
                    let s = aa + ab;
                    if ba * (ab / s) <= smlnum.max(ulp * (bb * (aa / s))) {
                        break;
                    }
                }
                k -= 1;
            }
            l = k;
            if l > 0 {
                h[ix(l, l - 1)] = 0.0;
            }
            if l + 1 >= i {
                deflated = true;
                break;
            }
            kdefl += 1;
            #[cfg(test)]
            SWEEPS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            if !wantt {
                i1 = l;
                i2 = i;
            }
            // Shifts.
            let (h11, h12, h21, h22);
            if kdefl.is_multiple_of(2 * KEXSH) {
                let s = h[ix(i, i - 1)].abs() + h[ix(i - 1, i - 2)].abs();
                h11 = 0.75 * s + h[ix(i, i)];
                h12 = -0.4375 * s;
                h21 = s;
                h22 = h11;
            } else if kdefl.is_multiple_of(KEXSH) {
                let s = h[ix(l + 1, l)].abs() + h[ix(l + 2, l + 1)].abs();
                h11 = 0.75 * s + h[ix(l, l)];
                h12 = -0.4375 * s;
                h21 = s;
                h22 = h11;
            } else {
                h11 = h[ix(i - 1, i - 1)];
                h21 = h[ix(i, i - 1)];
                h12 = h[ix(i - 1, i)];
                h22 = h[ix(i, i)];
            }
            let s = h11.abs() + h12.abs() + h21.abs() + h22.abs();
            let (rt1r, rt1i, rt2r, rt2i);
            if s == 0.0 {
                (rt1r, rt1i, rt2r, rt2i) = (0.0, 0.0, 0.0, 0.0);
            } else {
                let (h11, h12, h21, h22) = (h11 / s, h12 / s, h21 / s, h22 / s);
                let tr = 0.5 * (h11 + h22);
                let det = (h11 - tr) * (h22 - tr) - h12 * h21;
                let rtdisc = det.abs().sqrt();
                if det >= 0.0 {
                    // Complex conjugate shifts.
                    rt1r = tr * s;
                    rt2r = rt1r;
                    rt1i = rtdisc * s;
                    rt2i = -rt1i;
                } else {
                    // Real shifts: use the one closer to h22 twice.
                    let (a, b) = (tr + rtdisc, tr - rtdisc);
                    let r = if (a - h22).abs() <= (b - h22).abs() { a * s } else { b * s };
                    (rt1r, rt2r, rt1i, rt2i) = (r, r, 0.0, 0.0);
                }
            }
            // Look for two consecutive small subdiagonal elements.
            let mut m = i - 2;
            let mut v = [0.0f64; 3];
            loop {
                let h21s = h[ix(m + 1, m)];
                let hmm = h[ix(m, m)];
                // s ≥ |h21s| > smlnum: its reciprocal is finite.
                let rs = 1.0 / ((hmm - rt2r).abs() + rt2i.abs() + h21s.abs());
                let h21s = h21s * rs;
                v[0] = h21s * h[ix(m, m + 1)] + (hmm - rt1r) * ((hmm - rt2r) * rs) - rt1i * (rt2i * rs);
                v[1] = h21s * (hmm + h[ix(m + 1, m + 1)] - rt1r - rt2r);
                v[2] = h21s * h[ix(m + 2, m + 1)];
                // The test below is invariant under scaling of v, so v is
                // normalised (LAPACK: to |v|₁ = 1) only once m is chosen.
                if m == l {
                    break;
                }
                let h00 = h[ix(m, m - 1)].abs() * (v[1].abs() + v[2].abs());
                let h01 = v[0].abs() * (h[ix(m - 1, m - 1)].abs() + hmm.abs() + h[ix(m + 1, m + 1)].abs());
                if h00 <= ulp * h01 {
                    break;
                }
                m -= 1;
            }
            let s = v[0].abs() + v[1].abs() + v[2].abs();
            if s >= 4.0 * f64::MIN_POSITIVE {
                let rs = 1.0 / s;
                v.iter_mut().for_each(|x| *x *= rs);
            } else if s > 0.0 {
                v.iter_mut().for_each(|x| *x /= s);
            } else {
                // Everything underflowed: no-op step (an exceptional shift follows).
                v = [1.0, 0.0, 0.0];
            }
            // Double-shift QR step: chase the bulge from row m to row i.
            let win = Window { n, l, i, i1, i2 };
            for k in m..i {
                bulge_step(h, z.as_deref_mut(), &win, m, k, &mut v);
            }
        }
        if !deflated {
            return Err((total, i));
        }
        if l == i {
            // 1×1 block.
            wr[i] = h[ix(i, i)];
            wi[i] = 0.0;
        } else {
            // 2×2 block: standardise, then apply the rotation to the rest.
            let j = i - 1;
            let b = lanv2(h[ix(j, j)], h[ix(j, i)], h[ix(i, j)], h[ix(i, i)]);
            h[ix(j, j)] = b.a;
            h[ix(j, i)] = b.b;
            h[ix(i, j)] = b.c;
            h[ix(i, i)] = b.d;
            wr[j] = b.a;
            wr[i] = b.d;
            if b.c == 0.0 {
                wi[j] = 0.0;
                wi[i] = 0.0;
            } else {
                wi[j] = b.b.abs().sqrt() * b.c.abs().sqrt();
                wi[i] = -wi[j];
            }
            let (cs, sn) = (b.cs, b.sn);
            if wantt && !(cs == 1.0 && sn == 0.0) {
                for k in i + 1..=i2 {
                    let (x, y) = (h[ix(j, k)], h[ix(i, k)]);
                    h[ix(j, k)] = cs * x + sn * y;
                    h[ix(i, k)] = cs * y - sn * x;
                }
                rot_cols(h, n, j, i1, j, cs, sn);
                if let Some(z) = z.as_deref_mut() {
                    rot_cols(z, n, j, 0, n, cs, sn);
                }
            }
        }
        kdefl = 0;
        if l == 0 {
            return Ok(());
        }
        i = l - 1;
    }
}

/// Active window of the QR iteration: rows/columns `l..=i` of an `n × n`
/// matrix, transformations applied to rows `i1..` and columns `..=i2`.
struct Window {
    n: usize,
    l: usize,
    i: usize,
    i1: usize,
    i2: usize,
}

/// One step of a double-shift bulge chase (the body of LAPACK `dlahqr`'s QR
/// sweep): at `k = m` the reflector comes from `v` (the first column of the
/// shift polynomial, introducing the bulge), afterwards from column `k − 1`.
#[inline(always)]
fn bulge_step(h: &mut [f64], z: Option<&mut [f64]>, w: &Window, m: usize, k: usize, v: &mut [f64; 3]) {
    let Window { n, l, i, i1, i2 } = *w;
    let ix = |r: usize, c: usize| r + c * n;
    let nr = 3.min(i - k + 1);
    if k > m {
        v[..nr].copy_from_slice(&h[ix(k, k - 1)..ix(k, k - 1) + nr]);
    }
    let fast = if nr == 3 { hessenberg::householder3_fast(v[0], v[1], v[2]) } else { None };
    let (beta, [t1, t2, t3], [v2, v3]) = match fast {
        Some(f) => f,
        None => {
            let (beta, t1) = hessenberg::householder(v[0], &mut v[1..nr]);
            let v3 = if nr == 3 { v[2] } else { 0.0 };
            (beta, [t1, t1 * v[1], t1 * v3], [v[1], v3])
        }
    };
    if k > m {
        h[ix(k, k - 1)] = beta;
        h[ix(k + 1, k - 1)] = 0.0;
        if k + 1 < i {
            h[ix(k + 2, k - 1)] = 0.0;
        }
    } else if m > l {
        // Not H(k, k−1) = −H(k, k−1): avoids a bug when v(2), v(3) underflow.
        h[ix(k, k - 1)] *= 1.0 - t1;
    }
    if t1 == 0.0 {
        return;
    }
    if nr == 3 {
        // Left: rows k..k+2, columns k..=i2 (one chunk per column).
        for c in h[ix(k, k)..ix(k, i2) + 3].chunks_mut(n) {
            let c: &mut [f64; 3] = (&mut c[..3]).try_into().unwrap();
            let sum = c[0] + v2 * c[1] + v3 * c[2];
            c[0] -= sum * t1;
            c[1] -= sum * t2;
            c[2] -= sum * t3;
        }
        // Right: columns k..k+2, rows i1..=min(k+3, i).
        rotate3(h, n, k, i1, (k + 3).min(i) + 1, [v2, v3], [t1, t2, t3]);
        if let Some(z) = z {
            rotate3(z, n, k, 0, n, [v2, v3], [t1, t2, t3]);
        }
    } else {
        for c in h[ix(k, k)..ix(k, i2) + 2].chunks_mut(n) {
            let c: &mut [f64; 2] = (&mut c[..2]).try_into().unwrap();
            let sum = c[0] + v2 * c[1];
            c[0] -= sum * t1;
            c[1] -= sum * t2;
        }
        rotate2(h, n, k, i1, i + 1, v2, [t1, t2]);
        if let Some(z) = z {
            rotate2(z, n, k, 0, n, v2, [t1, t2]);
        }
    }
}

/// Columns `k, k+1, k+2`, rows `lo..hi` of the column-major `m`:
/// `m ← m (I − τ v vᵀ)` with `v = [1, v2, v3]`, `t = τ·[1, v2, v3]`.
#[inline(always)]
fn rotate3(m: &mut [f64], n: usize, k: usize, lo: usize, hi: usize, [v2, v3]: [f64; 2], [t1, t2, t3]: [f64; 3]) {
    let (_, rest) = m.split_at_mut(k * n);
    let (c0, rest) = rest.split_at_mut(n);
    let (c1, rest) = rest.split_at_mut(n);
    let c2 = &mut rest[..n];
    let (c0, c1, c2) = (&mut c0[lo..hi], &mut c1[lo..hi], &mut c2[lo..hi]);
    let update = |x: &mut f64, y: &mut f64, w: &mut f64| {
        let sum = *x + v2 * *y + v3 * *w;
        *x -= sum * t1;
        *y -= sum * t2;
        *w -= sum * t3;
    };
    // Four rows at a time (one AVX2 register per column), then the rest.
    let (mut x4, mut y4, mut w4) = (c0.chunks_exact_mut(4), c1.chunks_exact_mut(4), c2.chunks_exact_mut(4));
    for ((x, y), w) in (&mut x4).zip(&mut y4).zip(&mut w4) {
        for l in 0..4 {
            update(&mut x[l], &mut y[l], &mut w[l]);
        }
    }
    let rest = x4.into_remainder().iter_mut().zip(y4.into_remainder()).zip(w4.into_remainder());
    for ((x, y), w) in rest {
        update(x, y, w);
    }
}

/// As [`rotate3`] for columns `k, k+1`, `v = [1, v2]`.
#[inline]
fn rotate2(m: &mut [f64], n: usize, k: usize, lo: usize, hi: usize, v2: f64, [t1, t2]: [f64; 2]) {
    let (_, rest) = m.split_at_mut(k * n);
    let (c0, rest) = rest.split_at_mut(n);
    let c1 = &mut rest[..n];
    for (x, y) in c0[lo..hi].iter_mut().zip(&mut c1[lo..hi]) {
        let sum = *x + v2 * *y;
        *x -= sum * t1;
        *y -= sum * t2;
    }
}

/// Plane rotation of columns `k, k+1`, rows `lo..hi` (BLAS `drot`):
/// `x ← cs·x + sn·y`, `y ← cs·y − sn·x`.
#[inline]
fn rot_cols(m: &mut [f64], n: usize, k: usize, lo: usize, hi: usize, cs: f64, sn: f64) {
    let (_, rest) = m.split_at_mut(k * n);
    let (c0, rest) = rest.split_at_mut(n);
    let c1 = &mut rest[..n];
    for (x, y) in c0[lo..hi].iter_mut().zip(&mut c1[lo..hi]) {
        let (a, b) = (*x, *y);
        *x = cs * a + sn * b;
        *y = cs * b - sn * a;
    }
}

/// Size (1 or 2) of the diagonal block of a standardised quasi-triangular `t`
/// starting at row `i` (which must be the start of a block).
pub fn block_size_at(t: &DMatrix<f64>, i: usize) -> usize {
    if i + 1 < t.nrows() && t[(i + 1, i)] != 0.0 {
        2
    } else {
        1
    }
}

/// Blocks `(start, size)` of a quasi-triangular matrix, read from its exactly
/// zero / nonzero subdiagonal, into a reused buffer (cleared first).
pub fn quasi_triangular_blocks_into(t: &DMatrix<f64>, out: &mut Vec<(usize, usize)>) {
    out.clear();
    let n = t.nrows();
    let mut i = 0;
    while i < n {
        let size = block_size_at(t, i);
        out.push((i, size));
        i += size;
    }
}

/// Checks that `t` is square and upper quasi-triangular: zero below the
/// subdiagonal and no two consecutive nonzero subdiagonal entries. On failure
/// returns the first offending row.
pub fn check_quasi_triangular(t: &DMatrix<f64>) -> Result<(), usize> {
    let n = t.nrows();
    if t.ncols() != n {
        return Err(0);
    }
    for j in 0..n {
        for i in j + 2..n {
            if t[(i, j)] != 0.0 {
                return Err(i);
            }
        }
    }
    for i in 1..n.saturating_sub(1) {
        if t[(i, i - 1)] != 0.0 && t[(i + 1, i)] != 0.0 {
            return Err(i);
        }
    }
    Ok(())
}

/// Eigenvalues of `[[a, b], [c, d]]` as `(re, im)`, the one with `im ≥ 0` first.
///
/// `λ = (a + d)/2 ± √(p² + bc)`, `p = (a − d)/2` (Golub & Van Loan §7.4.1),
/// evaluated in units of `max(|p|, |b|, |c|)` so that neither overflows nor
/// underflows; the imaginary part of a standardised block (`p = 0`,
/// `sign b ≠ sign c`) is `√|b|·√|c|`.
fn eigenvalues_2x2(a: f64, b: f64, c: f64, d: f64) -> [(f64, f64); 2] {
    let mean = 0.5 * (a + d);
    let p = 0.5 * (a - d);
    let opposite = b != 0.0 && c != 0.0 && b.signum() != c.signum();
    if p == 0.0 && opposite {
        let w = b.abs().sqrt() * c.abs().sqrt();
        return [(mean, w), (mean, -w)];
    }
    let s = p.abs().max(b.abs()).max(c.abs());
    if s == 0.0 {
        return [(mean, 0.0), (mean, 0.0)];
    }
    let disc = (p / s) * (p / s) + (b / s) * (c / s);
    let r = s * disc.abs().sqrt();
    if disc < 0.0 {
        [(mean, r), (mean, -r)]
    } else {
        [(mean + r, 0.0), (mean - r, 0.0)]
    }
}

fn check_square_finite(a: &DMatrix<f64>) -> Result<(), RiccatiError> {
    if a.nrows() != a.ncols() {
        return Err(RiccatiError::DimensionMismatch(format!("A must be square, is {}x{}", a.nrows(), a.ncols())));
    }
    if a.iter().any(|v| !v.is_finite()) {
        return Err(RiccatiError::NonFinite("A"));
    }
    Ok(())
}

#[cfg(test)]
fn zero_below_subdiagonal(t: &mut DMatrix<f64>) {
    let n = t.nrows();
    for j in 0..n {
        for i in j + 2..n {
            t[(i, j)] = 0.0;
        }
    }
}

#[cfg(test)]
/// Zeroes every subdiagonal entry `h = t[(k+1, k)]` that LAPACK `dlahqr` would
/// deflate: `|h| ≤ u·(|t_kk| + |t_k+1,k+1|)` (neighbouring subdiagonals added
/// when that sum is zero) and the Ahues–Tisseur test
/// `ba·(ab/s) ≤ max(safe_min, u·bb·(aa/s))` with `ab, ba` the max/min of
/// `|h|, |t_k,k+1|`, `aa, bb` the max/min of `|t_k+1,k+1|, |t_kk − t_k+1,k+1|`,
/// `s = aa + ab`. Setting such an entry to zero is a backward error of order
/// `u‖A‖`.
fn deflate_negligible_subdiagonals(t: &mut DMatrix<f64>) {
    let n = t.nrows();
    let ulp = f64::EPSILON;
    let small = f64::MIN_POSITIVE * (n as f64 / ulp);
    for k in 0..n.saturating_sub(1) {
        let h = t[(k + 1, k)].abs();
        if h == 0.0 {
            continue;
        }
        if h <= small {
            t[(k + 1, k)] = 0.0;
            continue;
        }
        let (tkk, tll) = (t[(k, k)], t[(k + 1, k + 1)]);
        let mut tst = tkk.abs() + tll.abs();
        if tst == 0.0 {
            if k > 0 {
                tst += t[(k, k - 1)].abs();
            }
            if k + 2 < n {
                tst += t[(k + 2, k + 1)].abs();
            }
        }
        if h > ulp * tst {
            continue;
        }
        let u = t[(k, k + 1)].abs();
        let (ab, ba) = (h.max(u), h.min(u));
        let diff = (tkk - tll).abs();
        let (aa, bb) = (tll.abs().max(diff), tll.abs().min(diff));
        let s = aa + ab;
        if ba * (ab / s) <= small.max(ulp * (bb * (aa / s))) {
            t[(k + 1, k)] = 0.0;
        }
    }
}

/// Result of [`lanv2`]: the standardised block and the rotation.
#[derive(Debug, Clone, Copy)]
struct Lanv2 {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
    cs: f64,
    sn: f64,
}

/// Schur factorisation of a real 2×2 block in standard form (LAPACK `dlanv2`,
/// after Golub & Van Loan §7.4.1):
///
/// `[[a, b], [c, d]] = G [[a', b'], [c', d']] Gᵀ`, `G = [[cs, −sn], [sn, cs]]`,
///
/// where either `c' = 0` (real eigenvalues `a'`, `d'`) or `a' = d'` and
/// `b'·c' < 0` (complex pair `a' ± i√(−b'c')`).
fn lanv2(mut a: f64, mut b: f64, mut c: f64, mut d: f64) -> Lanv2 {
    const MULTPL: f64 = 4.0;
    let eps = f64::EPSILON;
    let (mut cs, mut sn);
    if c == 0.0 {
        cs = 1.0;
        sn = 0.0;
    } else if b == 0.0 {
        // Swap rows and columns.
        cs = 0.0;
        sn = 1.0;
        std::mem::swap(&mut a, &mut d);
        b = -c;
        c = 0.0;
    } else if a - d == 0.0 && b.signum() != c.signum() {
        cs = 1.0;
        sn = 0.0;
    } else {
        let temp = a - d;
        let mut p = 0.5 * temp;
        let bcmax = b.abs().max(c.abs());
        let bcmis = b.abs().min(c.abs()) * b.signum() * c.signum();
        let scale = p.abs().max(bcmax);
        let mut z = (p / scale) * p + (bcmax / scale) * bcmis;
        if z >= MULTPL * eps {
            // Real eigenvalues: compute a and d.
            z = p + (scale.sqrt() * z.sqrt()).copysign(p);
            a = d + z;
            d -= (bcmax / z) * bcmis;
            let tau = c.hypot(z);
            cs = z / tau;
            sn = c / tau;
            b -= c;
            c = 0.0;
        } else {
            // Complex or (almost) equal real eigenvalues: make the diagonal equal.
            let (sigma, temp) = rescale_pair(b + c, temp);
            p = 0.5 * temp;
            let tau = sigma.hypot(temp);
            cs = (0.5 * (1.0 + sigma.abs() / tau)).sqrt();
            sn = -(p / (tau * cs)) * sigma.signum();
            // [aa bb; cc dd] = [a b; c d] [cs −sn; sn cs]
            let aa = a * cs + b * sn;
            let bb = -a * sn + b * cs;
            let cc = c * cs + d * sn;
            let dd = -c * sn + d * cs;
            // [a b; c d] = [cs sn; −sn cs] [aa bb; cc dd]
            a = aa * cs + cc * sn;
            b = bb * cs + dd * sn;
            c = -aa * sn + cc * cs;
            let mean = 0.5 * (a + (-bb * sn + dd * cs));
            a = mean;
            d = mean;
            if c != 0.0 {
                if b != 0.0 {
                    if b.signum() == c.signum() {
                        // Real eigenvalues: reduce to upper triangular form.
                        let sab = b.abs().sqrt();
                        let sac = c.abs().sqrt();
                        p = (sab * sac).copysign(c);
                        let tau = 1.0 / (b + c).abs().sqrt();
                        a = mean + p;
                        d = mean - p;
                        b -= c;
                        c = 0.0;
                        let cs1 = sab * tau;
                        let sn1 = sac * tau;
                        let t = cs * cs1 - sn * sn1;
                        sn = cs * sn1 + sn * cs1;
                        cs = t;
                    }
                } else {
                    b = -c;
                    c = 0.0;
                    let t = cs;
                    cs = -sn;
                    sn = t;
                }
            }
        }
    }
    Lanv2 { a, b, c, d, cs, sn }
}

/// Scales `(sigma, temp)` by a power of two into a range where `hypot` and the
/// divisions of [`lanv2`] neither overflow nor underflow (as LAPACK 3.5+ does).
fn rescale_pair(mut sigma: f64, mut temp: f64) -> (f64, f64) {
    let safmn2 = 2f64.powi(-511);
    let safmx2 = 1.0 / safmn2;
    for _ in 0..20 {
        let scale = temp.abs().max(sigma.abs());
        if scale >= safmx2 {
            sigma *= safmn2;
            temp *= safmn2;
        } else if scale <= safmn2 && scale > 0.0 {
            sigma *= safmx2;
            temp *= safmx2;
        } else {
            break;
        }
    }
    (sigma, temp)
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(super) use crate::test_support::Rng;

    /// Checks the contract of a decomposition and returns the relative
    /// reconstruction error ‖QTQᵀ − A‖_F / ‖A‖_F.
    fn check(a: &DMatrix<f64>, s: &RealSchur) -> f64 {
        let n = a.nrows();
        let nf = n.max(1) as f64;
        let anorm = a.norm().max(f64::MIN_POSITIVE);
        let rec = (s.reconstruct() - a).norm() / anorm;
        assert!(rec <= 1e-13 * nf, "n = {n}: reconstruction {rec:e}");
        let orth = (s.q.transpose() * &s.q - DMatrix::identity(n, n)).norm();
        assert!(orth <= 1e-13 * nf, "n = {n}: orthogonality {orth:e}");
        assert_eq!(check_quasi_triangular(&s.t), Ok(()), "n = {n}: not quasi-triangular");
        for (i, size) in s.blocks() {
            if size == 2 {
                let (a, b, c, d) = (s.t[(i, i)], s.t[(i, i + 1)], s.t[(i + 1, i)], s.t[(i + 1, i + 1)]);
                assert_eq!(a, d, "2x2 block at {i} not standardised");
                assert!(b.signum() != c.signum(), "2x2 block at {i} has real eigenvalues");
            }
        }
        assert_eq!(s.eigenvalues().len(), n);
        rec
    }

    /// Matches two eigenvalue lists greedily and returns the largest distance.
    fn eig_distance(mut got: Vec<(f64, f64)>, want: &[(f64, f64)]) -> f64 {
        assert_eq!(got.len(), want.len());
        let mut worst: f64 = 0.0;
        for w in want {
            let (k, d) = got
                .iter()
                .enumerate()
                .map(|(k, g)| (k, (g.0 - w.0).hypot(g.1 - w.1)))
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .unwrap();
            worst = worst.max(d);
            got.swap_remove(k);
        }
        worst
    }

    /// `S D S⁻¹` with `D` block diagonal holding the given eigenvalues
    /// (complex pairs as `[[re, im], [−im, re]]`), `S` random well conditioned.
    fn with_spectrum(rng: &mut Rng, eig: &[(f64, f64)]) -> DMatrix<f64> {
        let n = eig.len();
        let mut d = DMatrix::zeros(n, n);
        let mut i = 0;
        while i < n {
            let (re, im) = eig[i];
            d[(i, i)] = re;
            if im != 0.0 {
                d[(i, i + 1)] = im;
                d[(i + 1, i)] = -im;
                d[(i + 1, i + 1)] = re;
                i += 2;
            } else {
                i += 1;
            }
        }
        let s = rng.matrix(n, n) + DMatrix::identity(n, n) * 3.0;
        let si = s.clone().try_inverse().unwrap();
        s * d * si
    }

    /// The AVX2 build of the QR iteration gives the portable result bit for bit.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn avx2_build_is_bitwise_identical() {
        if !std::is_x86_feature_detected!("avx2") {
            return;
        }
        let mut rng = Rng::new(12);
        for n in [2, 5, 12, 21, 33] {
            let mut h = rng.matrix(n, n);
            let mut work = SchurWorkspace::new(n);
            work.reserve(n);
            hessenberg::reduce(h.as_mut_slice(), n, &mut work.tau, &mut work.w);
            hessenberg::zero_below_subdiagonal(h.as_mut_slice(), n);
            let (mut h1, mut h2) = (h.clone(), h.clone());
            let (mut z1, mut z2) = (DMatrix::identity(n, n), DMatrix::identity(n, n));
            let (mut wr1, mut wi1, mut wr2, mut wi2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            lahqr(h1.as_mut_slice(), n, Some(z1.as_mut_slice()), true, &mut wr1, &mut wi1).unwrap();
            // SAFETY: AVX2 checked above.
            unsafe { lahqr_avx2(h2.as_mut_slice(), n, Some(z2.as_mut_slice()), true, &mut wr2, &mut wi2) }.unwrap();
            let same = |x: &[f64], y: &[f64]| x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits());
            assert!(same(h1.as_slice(), h2.as_slice()) && same(z1.as_slice(), z2.as_slice()), "n = {n}");
            assert!(same(&wr1, &wr2) && same(&wi1, &wi2), "n = {n}");
        }
    }

    #[test]
    fn random_matrices_n_1_to_40_and_beyond() {
        let mut rng = Rng::new(1);
        let mut worst: f64 = 0.0;
        for n in (1..=40).chain([42, 60]) {
            for _ in 0..3 {
                let a = rng.matrix(n, n);
                let s = RealSchur::new(&a).unwrap();
                worst = worst.max(check(&a, &s) / n as f64);
            }
        }
        eprintln!("worst reconstruction / n: {worst:e}");
    }

    #[test]
    fn known_spectrum_with_complex_pairs() {
        let mut rng = Rng::new(2);
        let eig = [(-1.0, 2.0), (-1.0, -2.0), (0.5, 0.0), (-3.0, 0.0), (0.1, 0.7), (0.1, -0.7), (2.0, 0.0)];
        let a = with_spectrum(&mut rng, &eig);
        let s = RealSchur::new(&a).unwrap();
        check(&a, &s);
        let dist = eig_distance(s.eigenvalues(), &eig);
        assert!(dist < 1e-12, "eigenvalue error {dist:e}");
        assert!((s.spectral_abscissa() - 2.0).abs() < 1e-12);
        assert_eq!(s.blocks().iter().filter(|b| b.1 == 2).count(), 2);
    }

    #[test]
    fn companion_matrix_eigenvalues() {
        // p(λ) = (λ − 1)(λ − 2)(λ + 3)(λ² + 1) = λ⁵ − λ³ − 6λ² − 7λ + ... built from roots.
        let roots = [(1.0, 0.0), (2.0, 0.0), (-3.0, 0.0), (0.0, 1.0), (0.0, -1.0)];
        // Monic coefficients by expanding the product (complex pair as λ² + 1).
        let mut coeffs = vec![1.0];
        for factor in [vec![1.0, -1.0], vec![1.0, -2.0], vec![1.0, 3.0], vec![1.0, 0.0, 1.0]] {
            let mut next = vec![0.0; coeffs.len() + factor.len() - 1];
            for (i, c) in coeffs.iter().enumerate() {
                for (j, f) in factor.iter().enumerate() {
                    next[i + j] += c * f;
                }
            }
            coeffs = next;
        }
        let n = coeffs.len() - 1;
        let mut a = DMatrix::zeros(n, n);
        for j in 0..n {
            a[(0, j)] = -coeffs[j + 1];
        }
        for i in 1..n {
            a[(i, i - 1)] = 1.0;
        }
        let s = RealSchur::new(&a).unwrap();
        check(&a, &s);
        let dist = eig_distance(s.eigenvalues(), &roots);
        assert!(dist < 1e-12, "eigenvalue error {dist:e}");
    }

    #[test]
    fn real_2x2_blocks_are_split() {
        // n = 2 goes through nalgebra's closed-form path.
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 3.0, 4.0]);
        let s = RealSchur::new(&a).unwrap();
        check(&a, &s);
        assert_eq!(s.blocks(), vec![(0, 1), (1, 1)]);
        // Equal real eigenvalues, non-normal: stays split (b·c < 0 fails).
        let a = DMatrix::from_row_slice(2, 2, &[3.0, 1.0, 0.0, 3.0]);
        let s = RealSchur::new(&a).unwrap();
        assert_eq!(s.blocks(), vec![(0, 1), (1, 1)]);
        // A rotation: complex pair ±i.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, -1.0, 1.0, 0.0]);
        let s = RealSchur::new(&a).unwrap();
        check(&a, &s);
        assert_eq!(s.blocks(), vec![(0, 2)]);
        assert!(eig_distance(s.eigenvalues(), &[(0.0, 1.0), (0.0, -1.0)]) < 1e-15);
    }

    #[test]
    fn lanv2_standard_forms() {
        let cases = [
            [1.0, 2.0, 3.0, 4.0],
            [0.0, -1.0, 1.0, 0.0],
            [1.0, 1e-9, -1e-9, 1.0 + 1e-17],
            [2.0, 5.0, 0.0, 1.0],
            [2.0, 0.0, 5.0, 1.0],
            [1.0, 4.0, -1.0, 1.0],
            [1.0, 1.0, 1e-20, 1.0],
            [1e-300, 1e-300, -1e-300, 2e-300],
            [1e300, 1e300, -1e300, 0.5e300],
        ];
        for [a, b, c, d] in cases {
            let r = lanv2(a, b, c, d);
            let g = DMatrix::from_row_slice(2, 2, &[r.cs, -r.sn, r.sn, r.cs]);
            // Compare in units of max|m_ij| (the Frobenius norm of 1e-300 entries underflows).
            let unit = a.abs().max(b.abs()).max(c.abs()).max(d.abs());
            let m = DMatrix::from_row_slice(2, 2, &[a, b, c, d]) / unit;
            let std = DMatrix::from_row_slice(2, 2, &[r.a, r.b, r.c, r.d]) / unit;
            let rec = (&g * std * g.transpose() - &m).norm() / m.norm();
            assert!(rec < 1e-15, "{a:e} {b:e} {c:e} {d:e}: {rec:e}");
            assert!((r.cs.hypot(r.sn) - 1.0).abs() < 1e-15);
            assert!(r.c == 0.0 || (r.a == r.d && r.b.signum() != r.c.signum()), "{a:e} {b:e} {c:e} {d:e}: {r:?}");
            // The block eigenvalues are those of the input.
            let want = eigenvalues_2x2(a, b, c, d);
            let got = eigenvalues_2x2(r.a, r.b, r.c, r.d);
            let mut dist = (want[0].0 - got[0].0).hypot(want[0].1 - got[0].1);
            dist = dist.min((want[0].0 - got[1].0).hypot(want[0].1 - got[1].1));
            assert!(dist <= 1e-15 * unit, "{a:e} {b:e} {c:e} {d:e}: {want:?} vs {got:?}");
        }
    }

    #[test]
    fn standardize_splits_and_deflates() {
        // Hand-made "nalgebra output": a 2×2 block with real eigenvalues at 0,
        // a negligible subdiagonal at (3, 2), a complex block at 3, roundoff
        // below the subdiagonal.
        let t = DMatrix::from_row_slice(
            5,
            5,
            &[
                1.0, 2.0, 0.3, -0.4, 0.5, //
                0.5, 3.0, 0.7, 0.1, -0.2, //
                1e-18, 0.0, -1.0, 0.6, 0.9, //
                0.0, 0.0, 1e-20, 0.5, 2.0, //
                0.0, 1e-19, 0.0, -3.0, 1.5,
            ],
        );
        let mut s = RealSchur { q: DMatrix::identity(5, 5), t: t.clone() };
        s.standardize().unwrap();
        check(&t, &s);
        assert_eq!(s.blocks(), vec![(0, 1), (1, 1), (2, 1), (3, 2)]);
        // Eigenvalues of [[1, 2], [0.5, 3]]: 2 ± √2; of [[0.5, 2], [−3, 1.5]]: 1 ± i√5.75.
        let want = [
            (2.0 + 2f64.sqrt(), 0.0),
            (2.0 - 2f64.sqrt(), 0.0),
            (-1.0, 0.0),
            (1.0, 5.75f64.sqrt()),
            (1.0, -(5.75f64.sqrt())),
        ];
        assert!(eig_distance(s.eigenvalues(), &want) < 1e-14);
        // A block larger than 2×2 is reported, not silently accepted.
        let mut bad = RealSchur { q: DMatrix::identity(3, 3), t: DMatrix::from_element(3, 3, 1.0) };
        bad.t[(2, 0)] = 0.0;
        assert!(matches!(bad.standardize(), Err(RiccatiError::NotConverged { method: "real Schur", .. })));
    }

    #[test]
    fn jordan_and_nearly_defective() {
        let mut rng = Rng::new(3);
        for n in [3, 5, 8, 12] {
            // Single Jordan block λ = 0.5 conjugated by a random well-conditioned S.
            let mut j = DMatrix::identity(n, n) * 0.5;
            for i in 0..n - 1 {
                j[(i, i + 1)] = 1.0;
            }
            let s = rng.matrix(n, n) + DMatrix::identity(n, n) * 3.0;
            let a = &s * j * s.clone().try_inverse().unwrap();
            let schur = RealSchur::new(&a).unwrap();
            check(&a, &schur);
            // Eigenvalues of a Jordan block are perturbed like u^(1/n).
            let err = schur.eigenvalues().iter().map(|e| (e.0 - 0.5).hypot(e.1)).fold(0.0, f64::max);
            assert!(err < 10.0 * (f64::EPSILON * a.norm()).powf(1.0 / n as f64), "n = {n}: {err:e}");
        }
        // Nilpotent (all eigenvalues zero, zero diagonal): deflation by the norm.
        for n in [3, 6, 10] {
            let mut j = DMatrix::zeros(n, n);
            for i in 0..n - 1 {
                j[(i, i + 1)] = 1.0;
            }
            let s = rng.matrix(n, n) + DMatrix::identity(n, n) * 3.0;
            let a = &s * j * s.clone().try_inverse().unwrap();
            let schur = RealSchur::new(&a).unwrap();
            check(&a, &schur);
        }
    }

    #[test]
    fn badly_scaled() {
        let mut rng = Rng::new(4);
        for n in [4, 10, 21] {
            let d =
                DMatrix::from_fn(n, n, |i, j| if i == j { 10f64.powf(-6.0 + 12.0 * i as f64 / n as f64) } else { 0.0 });
            let di = d.map(|v| if v != 0.0 { 1.0 / v } else { 0.0 });
            let a = &d * rng.matrix(n, n) * &di;
            let s = RealSchur::new(&a).unwrap();
            check(&a, &s);
            for scale in [1e-150, 1e150] {
                let b = &a * scale;
                let s = RealSchur::new(&b).unwrap();
                check(&b, &s);
            }
        }
    }

    #[test]
    fn permutation_and_special_matrices() {
        for n in [2, 3, 4, 7, 12] {
            // Cyclic shift: eigenvalues are the n-th roots of unity.
            let mut p = DMatrix::zeros(n, n);
            for i in 0..n {
                p[((i + 1) % n, i)] = 1.0;
            }
            let s = RealSchur::new(&p).unwrap();
            check(&p, &s);
            let want: Vec<(f64, f64)> = (0..n)
                .map(|k| {
                    let th = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                    (th.cos(), th.sin())
                })
                .collect();
            assert!(eig_distance(s.eigenvalues(), &want) < 1e-12, "n = {n}");
        }
        for n in [0, 1, 5] {
            let z = DMatrix::zeros(n, n);
            let s = RealSchur::new(&z).unwrap();
            assert_eq!(s.t, z);
            assert_eq!(s.blocks().len(), n);
            let i = DMatrix::identity(n, n);
            check(&i, &RealSchur::new(&i).unwrap());
        }
        assert_eq!(RealSchur::new(&DMatrix::zeros(0, 0)).unwrap().spectral_abscissa(), f64::NEG_INFINITY);
    }

    #[test]
    fn bad_input_is_an_error() {
        let mut a = DMatrix::identity(3, 3);
        a[(1, 2)] = f64::NAN;
        assert_eq!(RealSchur::new(&a), Err(RiccatiError::NonFinite("A")));
        a[(1, 2)] = f64::INFINITY;
        assert_eq!(RealSchur::new(&a), Err(RiccatiError::NonFinite("A")));
        assert!(matches!(RealSchur::new(&DMatrix::zeros(2, 3)), Err(RiccatiError::DimensionMismatch(_))));
    }
    /// ‖QTQᵀ − A‖_F/‖A‖_F and ‖QᵀQ − I‖_F of a decomposition.
    fn errors(a: &DMatrix<f64>, q: &DMatrix<f64>, t: &DMatrix<f64>) -> (f64, f64) {
        let n = a.nrows();
        let rec = (q * t * q.transpose() - a).norm() / a.norm().max(f64::MIN_POSITIVE);
        let orth = (q.transpose() * q - DMatrix::identity(n, n)).norm();
        (rec, orth)
    }

    fn nalgebra_eigenvalues(a: &DMatrix<f64>) -> Vec<(f64, f64)> {
        a.complex_eigenvalues().iter().map(|z| (z.re, z.im)).collect()
    }

    #[test]
    fn agrees_with_nalgebra_and_is_accurate() {
        let mut rng = Rng::new(11);
        let mut work = SchurWorkspace::default();
        let mut out = RealSchur { q: DMatrix::zeros(0, 0), t: DMatrix::zeros(0, 0) };
        let mut eig = Vec::new();
        let (mut worst_rec, mut worst_orth, mut na_rec, mut na_orth, mut worst_eig) =
            (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for n in 1..=42 {
            for trial in 0..4 {
                let mut a = rng.matrix(n, n);
                if trial == 3 {
                    a *= if n % 2 == 0 { 1e150 } else { 1e-150 };
                }
                RealSchur::compute_into(&a, &mut out, &mut work).unwrap();
                check(&a, &out);
                let nf = n as f64;
                let (rec, orth) = errors(&a, &out.q, &out.t);
                assert!(rec <= 1e-14 * nf && orth <= 1e-14 * nf, "n = {n}: {rec:e} {orth:e}");
                worst_rec = worst_rec.max(rec / nf);
                worst_orth = worst_orth.max(orth / nf);
                // Same result as the allocating constructor.
                assert_eq!(RealSchur::new(&a).unwrap(), out);
                if trial < 3 {
                    let s = nalgebra::linalg::Schur::new(a.clone());
                    let (q, t) = s.unpack();
                    let (r, o) = errors(&a, &q, &t);
                    na_rec = na_rec.max(r / nf);
                    na_orth = na_orth.max(o / nf);
                    let scale = a.norm();
                    let d = eig_distance(out.eigenvalues(), &nalgebra_eigenvalues(&a)) / scale;
                    // Well-separated random spectra: both backward stable.
                    assert!(d < 1e-10, "n = {n}: eigenvalue distance {d:e}");
                    worst_eig = worst_eig.max(d);
                }
                // Eigenvalues-only mode: same values (different rounding: no Q, window-only updates).
                eigenvalues_of(&a, &mut work, &mut eig).unwrap();
                let d = eig_distance(eig.clone(), &out.eigenvalues()) / a.norm();
                assert!(d < 1e-10, "n = {n}: eigenvalues-only distance {d:e}");
                let alpha = spectral_abscissa_of(&a, &mut work).unwrap();
                assert!((alpha - out.spectral_abscissa()).abs() <= 1e-10 * a.norm(), "n = {n}");
            }
        }
        eprintln!(
            "ours: rec/n {worst_rec:e} orth/n {worst_orth:e}; nalgebra: rec/n {na_rec:e} orth/n {na_orth:e}; \
             eig distance/‖A‖ {worst_eig:e}"
        );
    }

    #[test]
    fn workspace_reuse_does_not_reallocate() {
        let mut rng = Rng::new(12);
        let mut work = SchurWorkspace::new(12);
        let a = rng.matrix(12, 12);
        let mut out = RealSchur::new(&a).unwrap();
        let (pq, pt) = (out.q.as_ptr(), out.t.as_ptr());
        for _ in 0..5 {
            let b = rng.matrix(12, 12);
            RealSchur::compute_into(&b, &mut out, &mut work).unwrap();
            check(&b, &out);
            assert_eq!((out.q.as_ptr(), out.t.as_ptr()), (pq, pt));
        }
        // A different size resizes the output and the workspace.
        let c = rng.matrix(5, 5);
        RealSchur::compute_into(&c, &mut out, &mut work).unwrap();
        check(&c, &out);
        assert!(matches!(
            RealSchur::compute_into(&DMatrix::zeros(2, 3), &mut out, &mut work),
            Err(RiccatiError::DimensionMismatch(_))
        ));
        assert!(matches!(
            spectral_abscissa_of(&DMatrix::zeros(2, 3), &mut work),
            Err(RiccatiError::DimensionMismatch(_))
        ));
        assert_eq!(spectral_abscissa_of(&DMatrix::zeros(0, 0), &mut work), Ok(f64::NEG_INFINITY));
    }

    #[test]
    fn cyclic_permutations_that_stall_nalgebra() {
        let mut work = SchurWorkspace::default();
        for n in [12, 20, 33] {
            let mut p = DMatrix::zeros(n, n);
            for i in 0..n {
                p[((i + 1) % n, i)] = 1.0;
            }
            let stalls = nalgebra::linalg::Schur::try_new(p.clone(), f64::EPSILON, 40 * n + 100).is_none();
            eprintln!("n = {n}: nalgebra stalls: {stalls}");
            let s = RealSchur::new(&p).unwrap();
            let (rec, orth) = errors(&p, &s.q, &s.t);
            assert!(rec <= 1e-14 * n as f64 && orth <= 1e-14 * n as f64, "n = {n}: {rec:e} {orth:e}");
            check(&p, &s);
            let want: Vec<(f64, f64)> = (0..n)
                .map(|k| {
                    let th = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                    (th.cos(), th.sin())
                })
                .collect();
            assert!(eig_distance(s.eigenvalues(), &want) < 1e-12, "n = {n}");
            let alpha = spectral_abscissa_of(&p, &mut work).unwrap();
            assert!((alpha - 1.0).abs() < 1e-12, "n = {n}: {alpha}");
        }
    }

    #[test]
    fn structured_inputs() {
        let mut rng = Rng::new(13);
        for n in [1, 2, 3, 6, 13] {
            // Zero and identity.
            let z = DMatrix::zeros(n, n);
            let s = RealSchur::new(&z).unwrap();
            assert_eq!((s.t.clone(), s.q.clone()), (z.clone(), DMatrix::identity(n, n)));
            let i = DMatrix::identity(n, n) * -2.5;
            let s = RealSchur::new(&i).unwrap();
            assert_eq!((s.t.clone(), s.q.clone()), (i.clone(), DMatrix::identity(n, n)));
            // Upper triangular: already a Schur form, returned unchanged.
            let u = rng.matrix(n, n).upper_triangle();
            let s = RealSchur::new(&u).unwrap();
            check(&u, &s);
            assert_eq!((s.t.clone(), s.q.clone()), (u.clone(), DMatrix::identity(n, n)));
            // Lower triangular and upper Hessenberg.
            let lo = rng.matrix(n, n).lower_triangle();
            check(&lo, &RealSchur::new(&lo).unwrap());
            let mut h = rng.matrix(n, n);
            for j in 0..n {
                for i in j + 2..n {
                    h[(i, j)] = 0.0;
                }
            }
            let s = RealSchur::new(&h).unwrap();
            check(&h, &s);
            let d = eig_distance(s.eigenvalues(), &nalgebra_eigenvalues(&h));
            assert!(d < 1e-10, "n = {n}: {d:e}");
            // Transposed Jordan block (lower bidiagonal: Hessenberg and defective),
            // and a companion-like Hessenberg with a double complex pair.
            let mut jt = DMatrix::identity(n, n) * 0.5;
            for i in 1..n {
                jt[(i, i - 1)] = 1.0;
            }
            let s = RealSchur::new(&jt).unwrap();
            check(&jt, &s);
            let err = s.eigenvalues().iter().map(|e| (e.0 - 0.5).hypot(e.1)).fold(0.0, f64::max);
            assert!(err < 10.0 * f64::EPSILON.powf(1.0 / n as f64), "n = {n}: {err:e}");
            let v = rng.matrix(n, 1);
            let r1 = &v * v.transpose();
            check(&r1, &RealSchur::new(&r1).unwrap());
        }
    }

    #[test]
    fn tiny_and_huge_entries() {
        let mut rng = Rng::new(14);
        for n in [2, 5, 12, 21] {
            let a = rng.matrix(n, n);
            let base = RealSchur::new(&a).unwrap();
            for e in [-1000, -600, -500, -300, 300, 500, 1000] {
                // Power-of-two scaling commutes with the rounding except for the
                // absolute thresholds (underflow guards, dlanv2's `z ≥ 4u`), so the
                // eigenvalues agree but the order of a real pair may differ.
                let f = 2f64.powi(e);
                let b = &a * f;
                let s = RealSchur::new(&b).unwrap();
                let t = &s.t * (1.0 / f);
                let eig: Vec<(f64, f64)> = s.eigenvalues().iter().map(|&(r, i)| (r / f, i / f)).collect();
                let d = eig_distance(eig, &base.eigenvalues());
                assert!(d < 1e-13, "n = {n}, 2^{e}: {d:e}");
                let (rec, orth) = errors(&a, &s.q, &t);
                assert!(rec <= 1e-14 * n as f64 && orth <= 1e-14 * n as f64, "n = {n}, 2^{e}: {rec:e} {orth:e}");
                assert_eq!(check_quasi_triangular(&s.t), Ok(()));
            }
            // Subnormal magnitudes.
            let b = &a * 1e-310;
            let s = RealSchur::new(&b).unwrap();
            let rec = ((&s.q * (&s.t * 1e300 * 1e10) * s.q.transpose()) - &a).norm() / a.norm();
            assert!(rec < 1e-3, "n = {n}: {rec:e}");
            // Graded entries over 300 decades.
            let g = DMatrix::from_fn(n, n, |i, j| {
                rng.uniform() * 10f64.powi(150 - 300 * ((i + j) as i32) / (2 * n as i32))
            });
            check(&g, &RealSchur::new(&g).unwrap());
        }
    }

    /// Release-mode timing against nalgebra:
    /// `cargo test --release -p riccati --lib schur::tests::timing -- --ignored --nocapture`.
    #[test]
    #[ignore]
    fn timing() {
        use std::time::Instant;
        let mut rng = Rng::new(15);
        for n in [6, 12, 21, 24, 42] {
            // Closed-loop-like stable matrices: random minus a shift.
            let mats: Vec<DMatrix<f64>> =
                (0..64).map(|_| rng.matrix(n, n) - DMatrix::identity(n, n) * (0.6 * (n as f64).sqrt())).collect();
            let reps = 400 / n;
            let mut work = SchurWorkspace::new(n);
            let mut out = RealSchur::new(&mats[0]).unwrap();
            let mut sink = 0.0;
            // Minimum over batches: robust against other processes on the machine.
            let time = |f: &mut dyn FnMut(&DMatrix<f64>) -> f64, sink: &mut f64| {
                let mut best = f64::INFINITY;
                for _ in 0..200 {
                    let t0 = Instant::now();
                    for r in 0..reps {
                        *sink += f(&mats[r % mats.len()]);
                    }
                    best = best.min(t0.elapsed().as_secs_f64() / reps as f64 * 1e6);
                }
                best
            };
            let t_na = time(&mut |a| nalgebra::linalg::Schur::new(a.clone()).unpack().1[(0, 0)], &mut sink);
            let t_new = time(&mut |a| RealSchur::new(a).unwrap().t[(0, 0)], &mut sink);
            // The previous implementation: nalgebra's Schur, then standardisation.
            let t_old = time(
                &mut |a| {
                    let (q, t) =
                        nalgebra::linalg::Schur::try_new(a.clone(), f64::EPSILON, 40 * n + 100).unwrap().unpack();
                    let mut s = RealSchur { q, t };
                    s.standardize().unwrap();
                    s.t[(0, 0)]
                },
                &mut sink,
            );
            let t_into = time(
                &mut |a| {
                    RealSchur::compute_into(a, &mut out, &mut work).unwrap();
                    out.t[(0, 0)]
                },
                &mut sink,
            );
            let mut w3 = SchurWorkspace::new(n);
            let mut hb = mats[0].clone();
            let mut qb = mats[0].clone();
            let t_hess = time(
                &mut |a| {
                    hb.copy_from(a);
                    hessenberg::reduce(hb.as_mut_slice(), n, &mut w3.tau, &mut w3.w);
                    hb[(0, 0)]
                },
                &mut sink,
            );
            let t_hessq = time(
                &mut |a| {
                    hb.copy_from(a);
                    hessenberg::reduce(hb.as_mut_slice(), n, &mut w3.tau, &mut w3.w);
                    hessenberg::accumulate_q(hb.as_slice(), n, &w3.tau, qb.as_mut_slice());
                    qb[(0, 0)]
                },
                &mut sink,
            );
            let sweeps0 = SWEEPS.load(std::sync::atomic::Ordering::Relaxed);
            RealSchur::compute_into(&mats[1], &mut out, &mut work).unwrap();
            let sweeps = SWEEPS.load(std::sync::atomic::Ordering::Relaxed) - sweeps0;
            eprintln!("n = {n}: hessenberg {t_hess:.2} µs, +Q {t_hessq:.2} µs, sweeps {sweeps}");
            let mut w2 = SchurWorkspace::new(n);
            let t_abs = time(&mut |a| spectral_abscissa_of(a, &mut w2).unwrap(), &mut sink);
            eprintln!(
                "n = {n:2}: nalgebra Schur {t_na:7.2} µs, +standardise (old new) {t_old:7.2} µs | RealSchur::new {t_new:7.2} µs | compute_into {t_into:7.2} µs \
                 ({:.2}x vs old) | spectral_abscissa_of {t_abs:7.2} µs   [{sink:.1e}]",
                t_old / t_into
            );
        }
    }
    #[test]
    fn stress_structured_families() {
        // Families that are hard for QR iterations: symmetric, skew-symmetric,
        // orthogonal (eigenvalues on the unit circle), sparse integer, repeated
        // eigenvalues, direct sums, and random Hessenberg with tiny subdiagonals.
        let mut rng = Rng::new(16);
        let mut work = SchurWorkspace::default();
        let mut out = RealSchur { q: DMatrix::zeros(0, 0), t: DMatrix::zeros(0, 0) };
        let mut worst: f64 = 0.0;
        for n in [3, 5, 8, 12, 17, 24] {
            for family in 0..8 {
                let r = rng.matrix(n, n);
                let a = match family {
                    0 => &r + r.transpose(),
                    1 => &r - r.transpose(),
                    2 => r.clone().qr().q(),
                    3 => r.map(|x| (3.0 * x).round()).map(|x| if x.abs() > 1.0 { 0.0 } else { x }),
                    4 => {
                        let s = &r + DMatrix::identity(n, n) * 3.0;
                        let mut d = DMatrix::identity(n, n);
                        for i in 0..n / 2 {
                            d[(i, i)] = -1.0;
                        }
                        &s * d * s.clone().try_inverse().unwrap()
                    }
                    5 => {
                        let mut m = DMatrix::zeros(n, n);
                        let h = n / 2;
                        m.view_mut((0, 0), (h, h)).copy_from(&r.view((0, 0), (h, h)));
                        m.view_mut((h, h), (n - h, n - h)).copy_from(&r.view((0, 0), (n - h, n - h)));
                        m
                    }
                    6 => {
                        let mut m = r.clone();
                        for j in 0..n {
                            for i in j + 2..n {
                                m[(i, j)] = 0.0;
                            }
                            if j + 1 < n && j % 3 == 1 {
                                m[(j + 1, j)] = 1e-17;
                            }
                        }
                        m
                    }
                    _ => DMatrix::from_fn(n, n, |i, j| if (i + 2 * j) % 5 == 0 { 1.0 } else { 0.0 }),
                };
                RealSchur::compute_into(&a, &mut out, &mut work)
                    .unwrap_or_else(|e| panic!("n {n} family {family}: {e}"));
                check(&a, &out);
                let (rec, orth) = errors(&a, &out.q, &out.t);
                assert!(rec <= 1e-14 * n as f64 && orth <= 1e-14 * n as f64, "n {n} family {family}: {rec:e} {orth:e}");
                worst = worst.max(rec / n as f64);
                let alpha = spectral_abscissa_of(&a, &mut work).unwrap();
                assert!((alpha - out.spectral_abscissa()).abs() <= 1e-8 * a.norm().max(1.0), "n {n} family {family}");
            }
        }
        eprintln!("structured families: worst rec/n {worst:e}");
    }
}
