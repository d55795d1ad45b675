//! Small dense kernels for the n ≤ ~50 matrices of the SDRE loop, where a
//! general-purpose GEMM spends more on packing and allocating than on
//! arithmetic.
//!
//! The product and the Cholesky test are compiled twice, portable and for
//! AVX2 (+ FMA for the product), and chosen at run time. The product's sums
//! are fused multiply-adds in a fixed order (the portable build uses
//! `f64::mul_add`, exact in software where the CPU has no FMA), the
//! Cholesky's plain operations, so results are bit for bit the same on every
//! machine. Also the Frobenius norm over the contiguous storage.

use nalgebra::DMatrix;

/// Rows per register block of the product.
const ROWS: usize = 8;

/// Columns of C per register block of the product: independent accumulator
/// chains, so the additions' latency is hidden (one column alone waits on
/// every fused multiply-add).
const COLS: usize = 4;

/// `C ← α A B + β C` (all n×n or conforming, column-major). No allocation.
/// β = 0 overwrites C (its old contents are ignored, even NaN).
pub(crate) fn mul_into(c: &mut DMatrix<f64>, alpha: f64, a: &DMatrix<f64>, b: &DMatrix<f64>, beta: f64) {
    let (m, k, n) = (a.nrows(), a.ncols(), b.ncols());
    assert!(b.nrows() == k && c.nrows() == m && c.ncols() == n, "mul_into: shapes do not conform");
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU supports AVX2 and FMA (checked just above).
        return unsafe { mul_avx2(c.as_mut_slice(), alpha, a.as_slice(), b.as_slice(), beta, m, k) };
    }
    mul_portable(c.as_mut_slice(), alpha, a.as_slice(), b.as_slice(), beta, m, k);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn mul_avx2(c: &mut [f64], alpha: f64, a: &[f64], b: &[f64], beta: f64, m: usize, k: usize) {
    mul_portable(c, alpha, a, b, beta, m, k);
}

/// Column j of C is `β c_j + α Σ_p b_pj a_p`, the sum over p accumulated in
/// registers for blocks of [`ROWS`] rows × [`COLS`] columns (then smaller
/// blocks for the remaining rows and columns).
#[inline(always)]
fn mul_portable(c: &mut [f64], alpha: f64, a: &[f64], b: &[f64], beta: f64, m: usize, k: usize) {
    if m == 0 {
        return;
    }
    let n = c.len() / m;
    let mut j = 0;
    while j < n {
        match n - j {
            1 => rows::<1>(c, alpha, a, b, beta, m, k, j),
            2 => rows::<2>(c, alpha, a, b, beta, m, k, j),
            3 => rows::<3>(c, alpha, a, b, beta, m, k, j),
            _ => rows::<COLS>(c, alpha, a, b, beta, m, k, j),
        }
        j += COLS.min(n - j);
    }
}

/// Columns `j0..j0 + NC` of C, row block by row block.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn rows<const NC: usize>(c: &mut [f64], alpha: f64, a: &[f64], b: &[f64], beta: f64, m: usize, k: usize, j0: usize) {
    let mut lo = 0;
    // Blocks of three vectors first (n = 12, the SDRE loop's most common
    // order, is one block): fewer broadcasts of B per product than 8 + 4.
    while lo + 12 <= m {
        block::<12, NC>(c, alpha, a, b, beta, m, k, j0, lo);
        lo += 12;
    }
    while lo + ROWS <= m {
        block::<ROWS, NC>(c, alpha, a, b, beta, m, k, j0, lo);
        lo += ROWS;
    }
    if lo + 4 <= m {
        block::<4, NC>(c, alpha, a, b, beta, m, k, j0, lo);
        lo += 4;
    }
    while lo < m {
        block::<1, NC>(c, alpha, a, b, beta, m, k, j0, lo);
        lo += 1;
    }
}

/// Rows `lo..lo + R` of columns `j0..j0 + NC` of C, the accumulators in
/// registers.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn block<const R: usize, const NC: usize>(
    c: &mut [f64],
    alpha: f64,
    a: &[f64],
    b: &[f64],
    beta: f64,
    m: usize,
    k: usize,
    j0: usize,
    lo: usize,
) {
    let mut acc = [[0.0; R]; NC];
    for (p, a_col) in a.chunks_exact(m).enumerate().take(k) {
        let a_blk: &[f64; R] = a_col[lo..lo + R].try_into().expect("a full block");
        for (col, acc) in acc.iter_mut().enumerate() {
            let b_pj = b[(j0 + col) * k + p];
            for (s, &y) in acc.iter_mut().zip(a_blk) {
                *s = y.mul_add(b_pj, *s);
            }
        }
    }
    for (col, acc) in acc.iter().enumerate() {
        let c_col = &mut c[(j0 + col) * m + lo..(j0 + col) * m + lo + R];
        for (x, &s) in c_col.iter_mut().zip(acc) {
            *x = if beta == 0.0 { alpha * s } else { beta.mul_add(*x, alpha * s) };
        }
    }
}

/// ‖m‖_F over the contiguous storage, the sum of squares in four lanes
/// (nalgebra's `norm` walks a strided iterator one entry at a time).
pub(crate) fn frobenius(m: &DMatrix<f64>) -> f64 {
    let mut lanes = [0.0; 4];
    let chunks = m.as_slice().chunks_exact(4);
    let tail: f64 = chunks.remainder().iter().map(|x| x * x).sum();
    for c in chunks {
        for (s, x) in lanes.iter_mut().zip(c) {
            *s += x * x;
        }
    }
    ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + tail).sqrt()
}

/// Whether the symmetric `m − shift·I` is positive definite: Cholesky
/// (outer-product form, Golub & Van Loan §4.2.5) in the scratch `work`, which
/// is overwritten. Compiled for AVX2 when the CPU has it (the same bits).
pub(crate) fn positive_definite(work: &mut DMatrix<f64>, m: &DMatrix<f64>, shift: f64) -> bool {
    let n = m.nrows();
    work.copy_from(m);
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above).
        return unsafe { cholesky_avx2(work.as_mut_slice(), n, shift) };
    }
    cholesky_portable(work.as_mut_slice(), n, shift)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn cholesky_avx2(l: &mut [f64], n: usize, shift: f64) -> bool {
    cholesky_portable(l, n, shift)
}

/// Right-looking Cholesky of `l − shift·I` in place (lower triangle): each
/// column, once final, is subtracted from the trailing columns as axpys down
/// contiguous columns.
#[inline(always)]
fn cholesky_portable(l: &mut [f64], n: usize, shift: f64) -> bool {
    for j in 0..n {
        l[j + j * n] -= shift;
    }
    for j in 0..n {
        let d = l[j + j * n];
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt();
        let (done, rest) = l.split_at_mut((j + 1) * n);
        let column = &mut done[j * n..];
        column[j] = d;
        for x in &mut column[j + 1..] {
            *x /= d;
        }
        for (k, trailing) in rest.chunks_exact_mut(n).enumerate() {
            let k = j + 1 + k;
            let l_kj = column[k];
            for (x, &y) in trailing[k..].iter_mut().zip(&column[k..]) {
                *x -= y * l_kj;
            }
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
    fn frobenius_norm_matches_nalgebra() {
        let mut rng = Rng::new(8);
        for (r, c) in [(0, 0), (1, 1), (3, 5), (12, 12), (21, 21)] {
            let m = rng.matrix(r, c);
            assert!((frobenius(&m) - m.norm()).abs() <= 1e-15 * m.norm().max(1.0));
        }
    }

    #[test]
    #[cfg(target_arch = "x86_64")]
    fn cholesky_avx2_build_is_bitwise_identical() {
        if !std::is_x86_feature_detected!("avx2") {
            return;
        }
        let mut rng = Rng::new(9);
        for n in [1, 5, 12, 21] {
            let s = rng.spd(n, 0.1);
            let (mut x, mut y) = (s.clone(), s.clone());
            assert!(cholesky_portable(x.as_mut_slice(), n, 0.0));
            // SAFETY: AVX2 checked above.
            assert!(unsafe { cholesky_avx2(y.as_mut_slice(), n, 0.0) });
            assert!(x.iter().zip(y.iter()).all(|(p, q)| p.to_bits() == q.to_bits()), "n = {n}");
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
