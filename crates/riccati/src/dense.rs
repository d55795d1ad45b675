//! Small dense kernels for the n ≤ ~50 matrices of the SDRE loop, where a
//! general-purpose GEMM spends more on packing and allocating than on
//! arithmetic.
//!
//! Each kernel is compiled twice, portable and for AVX2, and chosen at run
//! time. Both perform the same IEEE operations in the same order (no fused
//! multiply-add, no reassociation), so results are bit for bit the same on
//! every x86-64 machine: only the vector width changes.

use nalgebra::DMatrix;

/// `C ← α A B + β C` (all n×n or conforming, column-major). No allocation.
/// β = 0 overwrites C (its old contents are ignored, even NaN).
pub(crate) fn mul_into(c: &mut DMatrix<f64>, alpha: f64, a: &DMatrix<f64>, b: &DMatrix<f64>, beta: f64) {
    let (m, k, n) = (a.nrows(), a.ncols(), b.ncols());
    assert!(b.nrows() == k && c.nrows() == m && c.ncols() == n, "mul_into: shapes do not conform");
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above).
        return unsafe { mul_avx2(c.as_mut_slice(), alpha, a.as_slice(), b.as_slice(), beta, m, k) };
    }
    mul_portable(c.as_mut_slice(), alpha, a.as_slice(), b.as_slice(), beta, m, k);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn mul_avx2(c: &mut [f64], alpha: f64, a: &[f64], b: &[f64], beta: f64, m: usize, k: usize) {
    mul_portable(c, alpha, a, b, beta, m, k);
}

/// Column j of C is `β c_j + α Σ_p b_pj a_p`, accumulated over p in
/// registers for blocks of [`ROWS`] rows (then the remaining rows).
#[inline(always)]
fn mul_portable(c: &mut [f64], alpha: f64, a: &[f64], b: &[f64], beta: f64, m: usize, k: usize) {
    const ROWS: usize = 8;
    if m == 0 {
        return;
    }
    let finish = |x: &mut f64, acc: f64| *x = if beta == 0.0 { alpha * acc } else { beta * *x + alpha * acc };
    for (c_col, b_col) in c.chunks_exact_mut(m).zip(b.chunks_exact(k.max(1))) {
        let mut lo = 0;
        while lo + ROWS <= m {
            block::<ROWS>(c_col, a, b_col, m, lo, &finish);
            lo += ROWS;
        }
        if lo + 4 <= m {
            block::<4>(c_col, a, b_col, m, lo, &finish);
            lo += 4;
        }
        while lo < m {
            block::<1>(c_col, a, b_col, m, lo, &finish);
            lo += 1;
        }
    }
}

/// Rows `lo..lo + R` of one column of C, the accumulator in registers.
#[inline(always)]
fn block<const R: usize>(
    c_col: &mut [f64],
    a: &[f64],
    b_col: &[f64],
    m: usize,
    lo: usize,
    finish: &impl Fn(&mut f64, f64),
) {
    let mut acc = [0.0; R];
    for (a_col, &b_pj) in a.chunks_exact(m).zip(b_col) {
        let a_blk: &[f64; R] = a_col[lo..lo + R].try_into().expect("a full block");
        for (s, &y) in acc.iter_mut().zip(a_blk) {
            *s += y * b_pj;
        }
    }
    for (x, s) in c_col[lo..lo + R].iter_mut().zip(acc) {
        finish(x, s);
    }
}

/// Whether the symmetric `m − shift·I` is positive definite: Cholesky
/// (Golub & Van Loan Alg. 4.2.1) in the scratch `work`, which is overwritten.
pub(crate) fn positive_definite(work: &mut DMatrix<f64>, m: &DMatrix<f64>, shift: f64) -> bool {
    let n = m.nrows();
    work.copy_from(m);
    let l = work.as_mut_slice();
    for j in 0..n {
        let mut d = l[j + j * n] - shift;
        for k in 0..j {
            d -= l[j + k * n] * l[j + k * n];
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt();
        l[j + j * n] = d;
        for i in j + 1..n {
            let mut s = l[i + j * n];
            for k in 0..j {
                s -= l[i + k * n] * l[j + k * n];
            }
            l[i + j * n] = s / d;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::Rng;

    #[test]
    fn products_match_nalgebra_and_the_avx2_build_is_bitwise_portable() {
        let mut rng = Rng::new(4);
        for (m, k, n) in [(1, 1, 1), (3, 5, 2), (12, 12, 12), (21, 6, 21), (24, 24, 24), (0, 3, 2)] {
            let (a, b, c0) = (rng.matrix(m, k), rng.matrix(k, n), rng.matrix(m, n));
            for (alpha, beta) in [(1.0, 0.0), (-1.0, 1.0), (0.5, -2.0)] {
                let mut c = c0.clone();
                mul_into(&mut c, alpha, &a, &b, beta);
                let expected = &a * &b * alpha + &c0 * beta;
                assert!((&c - &expected).norm() <= 1e-14 * (1.0 + expected.norm()), "{m}×{k}×{n}");
                let mut p = c0.clone();
                mul_portable(p.as_mut_slice(), alpha, a.as_slice(), b.as_slice(), beta, m, k);
                assert!(c.iter().zip(p.iter()).all(|(x, y)| x.to_bits() == y.to_bits()), "{m}×{k}×{n}");
            }
        }
    }

    #[test]
    fn positive_definite_with_a_margin() {
        let mut rng = Rng::new(6);
        let s = rng.spd(6, 0.5);
        let mut work = DMatrix::zeros(6, 6);
        assert!(positive_definite(&mut work, &s, 0.0));
        let lambda_min = s.clone().symmetric_eigenvalues().min();
        assert!(positive_definite(&mut work, &s, 0.99 * lambda_min));
        assert!(!positive_definite(&mut work, &s, 1.01 * lambda_min));
        assert!(!positive_definite(&mut work, &(-&s), 0.0));
    }
}
