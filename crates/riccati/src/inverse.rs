//! In-place matrix inversion by Gauss–Jordan elimination with partial
//! pivoting (Golub & Van Loan, *Matrix Computations*, 4th ed., §3.2.11 and
//! §3.4), with log|det A| from the pivots: the kernel of the matrix sign
//! function.
//!
//! Every update is an axpy down a column of the column-major storage, so the
//! inner loop is contiguous and vectorises; no allocation beyond the caller's
//! pivot buffer.

use nalgebra::DMatrix;

/// Scratch space of [`invert_in_place`], reused across calls.
#[derive(Debug, Clone, Default)]
pub(crate) struct InverseWorkspace {
    pivots: Vec<usize>,
    /// Column k of the current step (the multipliers), with a zero at k.
    column: Vec<f64>,
    /// Row k of the current step divided by the pivot, with a zero at k.
    row: Vec<f64>,
}

/// Replace `a` by its inverse; returns `Σ log|pivot| = log|det a|`, or `None`
/// for a (numerically) singular matrix (a zero pivot or non-finite result).
///
/// Compiled for AVX2 when the CPU has it. The arithmetic is the same IEEE
/// operations in the same order either way (no fused multiply-add), so the
/// result is bit for bit the same on every x86-64 machine; only the vector
/// width changes.
pub(crate) fn invert_in_place(a: &mut DMatrix<f64>, work: &mut InverseWorkspace) -> Option<f64> {
    let n = a.nrows();
    debug_assert_eq!(n, a.ncols());
    for v in [&mut work.column, &mut work.row] {
        v.clear();
        v.resize(n, 0.0);
    }
    work.pivots.clear();
    work.pivots.resize(n, 0);
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above).
        return unsafe { invert_avx2(a.as_mut_slice(), n, work) };
    }
    invert_portable(a.as_mut_slice(), n, work)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn invert_avx2(data: &mut [f64], n: usize, work: &mut InverseWorkspace) -> Option<f64> {
    invert_portable(data, n, work)
}

/// Gauss–Jordan on the column-major `n × n` `data`; `work` sized to n.
#[inline(always)]
fn invert_portable(data: &mut [f64], n: usize, work: &mut InverseWorkspace) -> Option<f64> {
    let mut log_det = 0.0;
    for k in 0..n {
        // Pivot: largest |a_ik|, i ≥ k; swap rows k and p.
        let mut p = k;
        let mut magnitude = -1.0;
        for (i, x) in data[k * n + k..(k + 1) * n].iter().enumerate() {
            if x.abs() > magnitude {
                (p, magnitude) = (k + i, x.abs());
            }
        }
        if magnitude == 0.0 || !magnitude.is_finite() {
            return None;
        }
        work.pivots[k] = p;
        if p != k {
            for col in data.chunks_exact_mut(n) {
                col.swap(k, p);
            }
        }
        let pivot = data[k * n + k];
        log_det += pivot.abs().ln();
        let inv_pivot = 1.0 / pivot;
        // Rank-one update of every column j ≠ k: a_·j ← a_·j − f r_j with the
        // multipliers f = a_·k (f_k = 0) and r_j = a_kj / pivot (r_k = 0); row k
        // then holds r and column k becomes −f / pivot with 1/pivot at k.
        work.column.copy_from_slice(&data[k * n..(k + 1) * n]);
        work.column[k] = 0.0;
        for (r, col) in work.row.iter_mut().zip(data.chunks_exact(n)) {
            *r = col[k] * inv_pivot;
        }
        work.row[k] = 0.0;
        rank_one_update(data, n, &work.column, &work.row);
        for (col, &r) in data.chunks_exact_mut(n).zip(&work.row) {
            col[k] = r;
        }
        for (x, &f) in data[k * n..(k + 1) * n].iter_mut().zip(&work.column) {
            *x = -f * inv_pivot;
        }
        data[k * n + k] = inv_pivot;
    }
    // Row swaps of A are column swaps of A⁻¹, undone in reverse order.
    for k in (0..n).rev() {
        let p = work.pivots[k];
        if p != k {
            let (lo, hi) = (k.min(p), k.max(p));
            let (left, right) = data.split_at_mut(hi * n);
            left[lo * n..(lo + 1) * n].swap_with_slice(&mut right[..n]);
        }
    }
    data.iter().all(|x| x.is_finite()).then_some(log_det)
}

/// `A ← A − f rᵀ` on the column-major n-row `data`. `f` is not part of
/// `data`, so the inner loop vectorises without alias checks. Rows in blocks
/// of [`ROWS`]: a block of `f` stays in registers while the loop runs across
/// the columns.
#[inline(always)]
fn rank_one_update(data: &mut [f64], n: usize, f: &[f64], r: &[f64]) {
    const ROWS: usize = 8;
    let blocks = n / ROWS;
    for b in 0..blocks {
        let lo = b * ROWS;
        let fb: [f64; ROWS] = f[lo..lo + ROWS].try_into().expect("a full block");
        for (col, &t) in data.chunks_exact_mut(n).zip(r) {
            let x: &mut [f64; ROWS] = (&mut col[lo..lo + ROWS]).try_into().expect("a full block");
            for (x, y) in x.iter_mut().zip(fb) {
                *x -= y * t;
            }
        }
    }
    let lo = blocks * ROWS;
    if lo < n {
        for (col, &t) in data.chunks_exact_mut(n).zip(r) {
            for (x, &y) in col[lo..].iter_mut().zip(&f[lo..]) {
                *x -= y * t;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::Rng;

    #[test]
    fn inverts_random_matrices_and_gives_the_determinant() {
        let mut rng = Rng::new(17);
        let mut work = InverseWorkspace::default();
        for n in 1..=30 {
            let a = rng.matrix(n, n);
            let mut inv = a.clone();
            let log_det = invert_in_place(&mut inv, &mut work).unwrap();
            let error = (&a * &inv - DMatrix::identity(n, n)).norm();
            let condition = a.norm() * inv.norm();
            assert!(error <= 1e-15 * condition * n as f64, "n = {n}: {error:e} (κ ~ {condition:e})");
            let expected = a.clone().lu().determinant().abs().ln();
            assert!((log_det - expected).abs() <= 1e-12 * (1.0 + expected.abs()), "n = {n}");
        }
    }

    /// The AVX2 build of the kernel must give the portable result bit for bit
    /// (the claim that makes runs reproducible across machines).
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn avx2_build_is_bitwise_identical() {
        if !std::is_x86_feature_detected!("avx2") {
            return;
        }
        let mut rng = Rng::new(3);
        for n in [1, 5, 8, 12, 17, 24, 42] {
            let a = rng.matrix(n, n);
            let (mut x, mut y) = (a.clone(), a.clone());
            let mut work = InverseWorkspace::default();
            invert_in_place(&mut x, &mut work).unwrap();
            let log_det_portable = invert_portable(y.as_mut_slice(), n, &mut work).unwrap();
            let mut z = a.clone();
            // SAFETY: AVX2 checked above.
            let log_det_avx2 = unsafe { invert_avx2(z.as_mut_slice(), n, &mut work) }.unwrap();
            assert_eq!(log_det_portable.to_bits(), log_det_avx2.to_bits());
            assert!(y.iter().zip(z.iter()).all(|(p, q)| p.to_bits() == q.to_bits()), "n = {n}");
            assert!(x.iter().zip(z.iter()).all(|(p, q)| p.to_bits() == q.to_bits()), "n = {n}");
        }
    }

    #[test]
    fn needs_pivoting_and_reports_singularity() {
        let mut work = InverseWorkspace::default();
        let mut a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 1.0, 0.0]);
        invert_in_place(&mut a, &mut work).unwrap();
        assert_eq!(a, DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 1.0, 0.0]));
        let mut singular = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
        assert!(invert_in_place(&mut singular, &mut work).is_none());
    }
}
