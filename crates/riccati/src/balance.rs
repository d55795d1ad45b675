//! Diagonal similarity balancing (Parlett & Reinsch 1969; LAPACK `dgebal`
//! without permutations): `D⁻¹ A D` with D a diagonal of powers of 2 chosen so
//! that each row and the matching column have similar norms. Eigenvalues are
//! unchanged (exactly: powers of 2 add no rounding) and the QR iteration
//! converges on very non-normal matrices where it would otherwise stall.

use nalgebra::DMatrix;

/// `D⁻¹ A D`, balanced.
pub(crate) fn balanced(a: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let mut b = a.clone();
    const RADIX: f64 = 2.0;
    let mut converged = false;
    let mut sweeps = 0;
    while !converged && sweeps < 100 {
        converged = true;
        sweeps += 1;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in (0..n).filter(|&j| j != i) {
                c += b[(j, i)].abs();
                r += b[(i, j)].abs();
            }
            // A zero row or column needs no balancing; a non-finite one
            // cannot be balanced (∞ ≥ 2·∞ would never stop halving).
            if c == 0.0 || r == 0.0 || !c.is_finite() || !r.is_finite() {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let (mut c_scaled, mut r_scaled) = (c, r);
            while c_scaled < r_scaled / RADIX {
                f *= RADIX;
                c_scaled *= RADIX;
                r_scaled /= RADIX;
            }
            while c_scaled >= r_scaled * RADIX {
                f /= RADIX;
                c_scaled /= RADIX;
                r_scaled *= RADIX;
            }
            if (c_scaled + r_scaled) < 0.95 * s {
                converged = false;
                // Column i times f, row i divided by f.
                for j in 0..n {
                    b[(j, i)] *= f;
                    b[(i, j)] /= f;
                }
            }
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A matrix with an infinite entry is returned, not balanced forever.
    #[test]
    fn a_non_finite_matrix_does_not_hang() {
        let a = DMatrix::from_row_slice(2, 2, &[0.5, f64::INFINITY, 0.0, 2.0]);
        let b = balanced(&a);
        assert_eq!(b[(0, 1)], f64::INFINITY);
        let nan = DMatrix::from_row_slice(2, 2, &[f64::NAN, 1.0, 1.0, 1.0]);
        assert!(balanced(&nan)[(0, 0)].is_nan());
    }

    #[test]
    fn keeps_eigenvalues_and_evens_out_norms() {
        let a = DMatrix::from_row_slice(3, 3, &[1.0, 1e6, 0.0, 1e-6, 2.0, 1e6, 0.0, 1e-6, 3.0]);
        let b = balanced(&a);
        let mut ea: Vec<f64> = a.complex_eigenvalues().iter().map(|z| z.re).collect();
        let mut eb: Vec<f64> = b.complex_eigenvalues().iter().map(|z| z.re).collect();
        ea.sort_by(f64::total_cmp);
        eb.sort_by(f64::total_cmp);
        for (x, y) in ea.iter().zip(&eb) {
            assert!((x - y).abs() < 1e-12, "{ea:?} vs {eb:?}");
        }
        assert!(b.norm() < 10.0, "balanced norm {}", b.norm());
    }
}
