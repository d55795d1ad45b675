//! The triangular stage of Bartels–Stewart: `TᵀY + YT = C` for `T` upper
//! quasi-triangular (a real Schur factor, diagonal blocks of size 1 or 2).
//!
//! Partitioned conformally with the diagonal blocks, block `(k, l)` satisfies
//!
//! `T_kkᵀ Y_kl + Y_kl T_ll = C_kl − Σ_{i<k} T_ikᵀ Y_il − Σ_{j<l} Y_kj T_jl`,
//!
//! a Sylvester system of order `p·q ≤ 4` (`p`, `q` the block sizes), solved in
//! its Kronecker form `(I_q ⊗ T_kkᵀ + T_llᵀ ⊗ I_p) vec Y_kl = vec R_kl` by
//! Gaussian elimination with partial pivoting on stack-allocated 4×4 arrays
//! (Bartels & Stewart 1972, CACM 15(9); Golub & Van Loan, *Matrix
//! Computations*, 4th ed., §7.6.3).
//!
//! Two orders of the same recurrence:
//!
//! - [`solve_symmetric`], for symmetric C (the Lyapunov equations of
//!   Newton–Kleinman): only the blocks k ≥ l, by columns as in LAPACK's
//!   `dtrsyl`. Before block column l is solved, the terms of the solved
//!   columns are subtracted from its right-hand side as axpys down whole
//!   columns, and each solved block is at once subtracted from the rows below
//!   it: no dot product, every inner loop contiguous and independent of the
//!   previous entry (the entrywise form waits on a dot product's additions
//!   for every entry). What depends on T alone (Tᵀ, the inverses of the
//!   block pairs' Kronecker matrices) is [`Prepared`] once per T.
//! - [`solve_general`], any C: every block, each entry from its dot products.

use nalgebra::DMatrix;

/// A Kronecker system of order ≤ 4, row-major: `m[row][col]`.
type Small = [[f64; 4]; 4];

/// A diagonal block of `T`: first row and size.
#[derive(Debug, Clone, Copy)]
struct Block {
    start: usize,
    size: usize,
}

/// What [`solve_symmetric`] needs of T beyond T itself, computed once per
/// Schur form (Newton–Kleinman solves several equations with one T): Tᵀ,
/// whose columns are the rows of T, the diagonal blocks, and the inverse of
/// the Kronecker matrix of every block pair (k, l), k ≥ l, in solve order.
#[derive(Debug, Clone, Default)]
pub(crate) struct Prepared {
    tt: DMatrix<f64>,
    blocks: Vec<(usize, usize)>,
    inverses: Vec<Small>,
}

impl Prepared {
    /// Storage for every T of order n, whatever its blocks: after this (or
    /// after the first [`Prepared::prepare`] at order n) preparing allocates
    /// nothing.
    pub(crate) fn with_capacity(n: usize) -> Self {
        Self { tt: DMatrix::zeros(n, n), blocks: Vec::with_capacity(n), inverses: Vec::with_capacity(max_pairs(n)) }
    }

    /// Prepare for T with the given diagonal blocks, for a single solve: Tᵀ
    /// and the blocks only; [`solve_symmetric`] then solves each block
    /// system as it comes (one elimination each, cheaper than an inverse).
    pub(crate) fn prepare_once(&mut self, t: &DMatrix<f64>, blocks: &[(usize, usize)]) {
        let n = t.nrows();
        if self.tt.shape() != (n, n) {
            self.tt = DMatrix::zeros(n, n);
        }
        t.transpose_to(&mut self.tt);
        self.blocks.clear();
        // Room for n blocks at once, not just these: a T of the same order
        // with more (real) blocks must not grow the vector again.
        self.blocks.reserve(n);
        self.blocks.extend_from_slice(blocks);
        self.inverses.clear();
    }

    /// Prepare for T with the given diagonal blocks, for several solves: also
    /// the inverses of the block systems. Fails if a block equation is
    /// singular (λ_i + λ_j = 0 to working precision).
    pub(crate) fn prepare(&mut self, t: &DMatrix<f64>, blocks: &[(usize, usize)]) -> Result<(), ()> {
        self.prepare_once(t, blocks);
        let n = t.nrows();
        // As many pairs as n 1×1 blocks have: grown once per order, whatever
        // the number of complex pairs of this T.
        self.inverses.reserve(max_pairs(n));
        let ts = t.as_slice();
        for (li, &(ls, q)) in blocks.iter().enumerate() {
            for &(ks, p) in &blocks[li..] {
                let (k, l) = (Block { start: ks, size: p }, Block { start: ls, size: q });
                let d = p * q;
                let mut m = block_matrix(ts, n, k, l);
                // Columns of the inverse: the unit vectors solved for, one elimination.
                let mut columns = [[0.0; 4]; 4];
                for (i, e) in columns.iter_mut().enumerate().take(d) {
                    e[i] = 1.0;
                }
                if !gauss_solve_columns(&mut m, &mut columns[..d], d) {
                    return Err(());
                }
                let mut inverse = [[0.0; 4]; 4];
                for (col, e) in columns[..d].iter().enumerate() {
                    for (row, &v) in e[..d].iter().enumerate() {
                        inverse[row][col] = v;
                    }
                }
                if !inverse.iter().flatten().all(|v| v.is_finite()) {
                    return Err(());
                }
                self.inverses.push(inverse);
            }
        }
        Ok(())
    }
}

/// Block pairs (k, l), k ≥ l, of an order-n T with n 1×1 blocks (the most).
fn max_pairs(n: usize) -> usize {
    n * (n + 1) / 2
}

/// Solves `TᵀY + YT = C` in place for symmetric C (`y` holds C on entry,
/// its lower triangle is read; Y, symmetric, on exit), with T
/// [`Prepared`]. Fails if a block system is singular (only possible after
/// [`Prepared::prepare_once`]). Compiled for AVX2 when the CPU has it (the
/// same operations, the same bits).
pub(crate) fn solve_symmetric(t: &DMatrix<f64>, prepared: &Prepared, y: &mut DMatrix<f64>) -> Result<(), ()> {
    let n = t.nrows();
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above).
        return unsafe { symmetric_avx2(n, t.as_slice(), prepared, y.as_mut_slice()) };
    }
    symmetric_portable(n, t.as_slice(), prepared, y.as_mut_slice())
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn symmetric_avx2(n: usize, ts: &[f64], prepared: &Prepared, ys: &mut [f64]) -> Result<(), ()> {
    symmetric_portable(n, ts, prepared, ys)
}

#[inline(always)]
fn symmetric_portable(n: usize, ts: &[f64], prepared: &Prepared, ys: &mut [f64]) -> Result<(), ()> {
    let tts = prepared.tt.as_slice();
    let mut inverses = prepared.inverses.iter();
    let inverted = !prepared.inverses.is_empty();
    let blocks = &prepared.blocks;
    for (li, &(ls, q)) in blocks.iter().enumerate() {
        if q == 2 {
            // The upper entry of the diagonal block, from the lower triangle.
            ys[ls + (ls + 1) * n] = ys[ls + 1 + ls * n];
        }
        // Rows ≥ ls of the block's columns c: subtract the solved columns'
        // terms, Σ_{j<ls} Y_rj T_jc + T_jr Y_jc (Y_jc = Y_cj, a lower entry).
        for c in ls..ls + q {
            let (done, rest) = ys.split_at_mut(c * n);
            let col = &mut rest[ls..n];
            for j in 0..ls {
                let (t_jc, y_jc) = (ts[j + c * n], done[c + j * n]);
                let y_col = &done[j * n + ls..(j + 1) * n];
                let t_row = &tts[j * n + ls..(j + 1) * n];
                for ((x, &yv), &tv) in col.iter_mut().zip(y_col).zip(t_row) {
                    *x -= yv * t_jc + tv * y_jc;
                }
            }
        }
        // Down the block column: solve block (k, l), subtract it from the rows below.
        for &(ks, p) in &blocks[li..] {
            let d = p * q;
            let mut r = [0.0; 4];
            for b in 0..q {
                for a in 0..p {
                    r[a + p * b] = ys[ks + a + (ls + b) * n];
                }
            }
            let mut x = [0.0; 4];
            if inverted {
                let inverse = inverses.next().expect("one inverse per block pair");
                for (x, row) in x[..d].iter_mut().zip(inverse) {
                    *x = row[..d].iter().zip(&r[..d]).map(|(m, r)| m * r).sum();
                }
            } else if d == 1 {
                let sum = ts[ks + ks * n] + ts[ls + ls * n];
                if sum == 0.0 || !sum.is_finite() {
                    return Err(());
                }
                x[0] = r[0] / sum;
            } else {
                let mut m = block_matrix(ts, n, Block { start: ks, size: p }, Block { start: ls, size: q });
                if !gauss_solve(&mut m, &mut r, d) {
                    return Err(());
                }
                x = r;
            }
            if ks == ls && q == 2 {
                let off = 0.5 * (x[1] + x[2]);
                x[1] = off;
                x[2] = off;
            }
            for b in 0..q {
                let c = ls + b;
                for a in 0..p {
                    let value = x[a + p * b];
                    ys[ks + a + c * n] = value;
                    // Rows r below block k: T_{ks+a, r} Y_{ks+a, c}.
                    let t_row = &tts[(ks + a) * n + ks + p..(ks + a + 1) * n];
                    let col = &mut ys[c * n + ks + p..(c + 1) * n];
                    for (x, &tv) in col.iter_mut().zip(t_row) {
                        *x -= tv * value;
                    }
                }
            }
        }
    }
    for c in 0..n {
        for r in c + 1..n {
            ys[c + r * n] = ys[r + c * n];
        }
    }
    Ok(())
}

/// Solves `TᵀY + YT = C` in place (`y` holds `C` on entry, `Y` on exit) for `T`
/// upper quasi-triangular with the given blocks, every block (k, l) from its
/// entries' dot products (any C). Fails if an elimination pivot is zero.
pub(crate) fn solve_general(t: &DMatrix<f64>, blocks: &[(usize, usize)], y: &mut DMatrix<f64>) -> Result<(), ()> {
    let n = t.nrows();
    let ts = t.as_slice();
    let ys = y.as_mut_slice();
    for &(start, size) in blocks {
        let l = Block { start, size };
        for &(start, size) in blocks {
            let k = Block { start, size };
            if k.size == 1 && l.size == 1 {
                // Scalar block: (t_kk + t_ll) y_kl = r_kl.
                let (row, col) = (k.start, l.start);
                let r = entry_rhs(ts, ys, n, row, col, k, l);
                let d = ts[row + row * n] + ts[col + col * n];
                if d == 0.0 || !d.is_finite() {
                    return Err(());
                }
                ys[row + col * n] = r / d;
                continue;
            }
            let mut x = block_rhs(ts, ys, n, k, l);
            let mut m = block_matrix(ts, n, k, l);
            if !gauss_solve(&mut m, &mut x, k.size * l.size) {
                return Err(());
            }
            for b in 0..l.size {
                for a in 0..k.size {
                    ys[k.start + a + (l.start + b) * n] = x[a + k.size * b];
                }
            }
        }
    }
    Ok(())
}

/// `R_kl = C_kl − Σ_{i<k} T_ikᵀ Y_il − Σ_{j<l} Y_kj T_jl`, as `vec R_kl`
/// (column-major, index `a + p·b`).
fn block_rhs(t: &[f64], y: &[f64], n: usize, k: Block, l: Block) -> [f64; 4] {
    let mut r = [0.0; 4];
    for b in 0..l.size {
        for a in 0..k.size {
            r[a + k.size * b] = entry_rhs(t, y, n, k.start + a, l.start + b, k, l);
        }
    }
    r
}

/// Entry `(row, col)` of `R_kl` (row in block k, col in block l).
#[inline(always)]
fn entry_rhs(t: &[f64], y: &[f64], n: usize, row: usize, col: usize, k: Block, l: Block) -> f64 {
    let s1: f64 = t[row * n..row * n + k.start].iter().zip(&y[col * n..col * n + k.start]).map(|(a, b)| a * b).sum();
    let s2: f64 = t[col * n..col * n + l.start].iter().enumerate().map(|(j, tj)| y[row + j * n] * tj).sum();
    y[row + col * n] - s1 - s2
}

/// Kronecker matrix `I_q ⊗ T_kkᵀ + T_llᵀ ⊗ I_p` of the block equation
/// `T_kkᵀ Y + Y T_ll = R` (`Y` p×q, `vec` column-major).
fn block_matrix(t: &[f64], n: usize, k: Block, l: Block) -> Small {
    let (p, q) = (k.size, l.size);
    let at = |i: usize, j: usize| t[i + j * n];
    let mut m = [[0.0; 4]; 4];
    for b in 0..q {
        for a in 0..p {
            let row = a + p * b;
            // (T_kkᵀ Y)(a, b) = Σ_a2 T_kk(a2, a) Y(a2, b)
            for a2 in 0..p {
                m[row][a2 + p * b] += at(k.start + a2, k.start + a);
            }
            // (Y T_ll)(a, b) = Σ_b2 Y(a, b2) T_ll(b2, b)
            for b2 in 0..q {
                m[row][a + p * b2] += at(l.start + b2, l.start + b);
            }
        }
    }
    m
}

/// Solves the leading `d×d` system `m x = r` in place (`r` becomes `x`) by
/// Gaussian elimination with partial pivoting (Golub & Van Loan Alg. 3.4.1).
/// Returns `false` on a zero or non-finite pivot.
fn gauss_solve(m: &mut Small, r: &mut [f64; 4], d: usize) -> bool {
    gauss_solve_columns(m, std::slice::from_mut(r), d)
}

/// [`gauss_solve`] for several right-hand sides at once (one elimination).
fn gauss_solve_columns(m: &mut Small, rs: &mut [[f64; 4]], d: usize) -> bool {
    for col in 0..d {
        let mut piv = col;
        for row in col + 1..d {
            if m[row][col].abs() > m[piv][col].abs() {
                piv = row;
            }
        }
        let pivot = m[piv][col];
        if pivot == 0.0 || !pivot.is_finite() {
            return false;
        }
        if piv != col {
            m.swap(piv, col);
            rs.iter_mut().for_each(|r| r.swap(piv, col));
        }
        for row in col + 1..d {
            let f = m[row][col] / pivot;
            if f != 0.0 {
                let pivot_row = m[col];
                for (x, p) in m[row][col + 1..d].iter_mut().zip(&pivot_row[col + 1..d]) {
                    *x -= f * p;
                }
                rs.iter_mut().for_each(|r| r[row] -= f * r[col]);
            }
        }
    }
    for r in rs.iter_mut() {
        for row in (0..d).rev() {
            let mut s = r[row];
            for c in row + 1..d {
                s -= m[row][c] * r[c];
            }
            r[row] = s / m[row][row];
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schur::RealSchur;
    use crate::test_support::Rng;

    /// The column-oriented symmetric solve agrees with the entrywise general
    /// one and satisfies the equation, with real and complex eigenvalues.
    #[test]
    fn symmetric_columns_agree_with_the_general_solve() {
        let mut rng = Rng::new(61);
        for n in [1, 2, 3, 5, 12, 21] {
            for _ in 0..5 {
                let a = rng.matrix(n, n) - DMatrix::identity(n, n) * 3.0;
                let schur = RealSchur::new(&a).unwrap();
                let (t, blocks) = (&schur.t, schur.blocks());
                let c = rng.matrix(n, n);
                let c = &c + c.transpose();
                let mut general = c.clone();
                solve_general(t, &blocks, &mut general).unwrap();
                let mut symmetric = c.clone();
                let mut prepared = Prepared::default();
                prepared.prepare(t, &blocks).unwrap();
                solve_symmetric(t, &prepared, &mut symmetric).unwrap();
                let mut once = c.clone();
                prepared.prepare_once(t, &blocks);
                solve_symmetric(t, &prepared, &mut once).unwrap();
                assert!((&once - &symmetric).norm() <= 1e-14 * symmetric.norm(), "n = {n}: once vs prepared");
                let scale = general.norm();
                assert!((&symmetric - &general).norm() <= 1e-13 * scale, "n = {n}");
                assert_eq!(symmetric, symmetric.transpose(), "n = {n}: not exactly symmetric");
                let residual = t.transpose() * &symmetric + &symmetric * t - &c;
                assert!(residual.norm() <= 1e-13 * (t.norm() * scale + c.norm()), "n = {n}");
            }
        }
    }

    #[test]
    #[cfg(target_arch = "x86_64")]
    fn avx2_build_is_bitwise_identical() {
        if !std::is_x86_feature_detected!("avx2") {
            return;
        }
        let mut rng = Rng::new(67);
        for n in [3, 12, 21] {
            let a = rng.matrix(n, n) - DMatrix::identity(n, n) * 3.0;
            let schur = RealSchur::new(&a).unwrap();
            let mut prepared = Prepared::default();
            prepared.prepare(&schur.t, &schur.blocks()).unwrap();
            let c = rng.matrix(n, n);
            let c = &c + c.transpose();
            let (mut x, mut y) = (c.clone(), c.clone());
            symmetric_portable(n, schur.t.as_slice(), &prepared, x.as_mut_slice()).unwrap();
            // SAFETY: AVX2 checked above.
            unsafe { symmetric_avx2(n, schur.t.as_slice(), &prepared, y.as_mut_slice()) }.unwrap();
            assert!(x.iter().zip(y.iter()).all(|(p, q)| p.to_bits() == q.to_bits()), "n = {n}");
        }
    }

    /// Preparing a T of the same order again reuses the storage, whatever its
    /// blocks: from complex pairs only (few block pairs) to real eigenvalues
    /// only (the most).
    #[test]
    fn preparing_again_at_the_same_order_does_not_grow_the_storage() {
        let n = 10;
        let mut pairs = DMatrix::zeros(n, n);
        for i in (0..n).step_by(2) {
            pairs[(i, i)] = -1.0 - i as f64;
            pairs[(i + 1, i + 1)] = -1.0 - i as f64;
            pairs[(i, i + 1)] = 2.0;
            pairs[(i + 1, i)] = -3.0;
        }
        let real = DMatrix::from_fn(n, n, |i, j| {
            if i == j {
                -1.0 - i as f64
            } else if j > i {
                0.5
            } else {
                0.0
            }
        });
        for mut prepared in [Prepared::default(), Prepared::with_capacity(n)] {
            let schur = RealSchur { q: DMatrix::identity(n, n), t: pairs.clone() };
            prepared.prepare(&schur.t, &schur.blocks()).unwrap();
            let storage = |p: &Prepared| {
                (p.tt.as_ptr(), p.blocks.as_ptr(), p.blocks.capacity(), p.inverses.as_ptr(), p.inverses.capacity())
            };
            let before = storage(&prepared);
            let schur = RealSchur { q: DMatrix::identity(n, n), t: real.clone() };
            assert_eq!(schur.blocks().len(), n);
            prepared.prepare(&schur.t, &schur.blocks()).unwrap();
            assert_eq!(prepared.inverses.len(), max_pairs(n));
            assert_eq!(storage(&prepared), before);
        }
    }

    #[test]
    fn a_singular_equation_is_reported() {
        // λ = ±1: λ_1 + λ_2 = 0.
        let t = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.0, -1.0]);
        let blocks = [(0, 1), (1, 1)];
        assert!(Prepared::default().prepare(&t, &blocks).is_err());
        let mut once = Prepared::default();
        once.prepare_once(&t, &blocks);
        let mut y = DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.5, 1.0]);
        assert!(solve_symmetric(&t, &once, &mut y).is_err());
        let mut y = DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.5, 1.0]);
        assert!(solve_general(&t, &blocks, &mut y).is_err());
    }
}
