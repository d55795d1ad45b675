//! The controllability margin of the SDC model, cheaply (DESIGN §6.3).
//!
//! The model is a fully actuated second-order system — ė_p = e_v,
//! σ̇ = ¼B(σ)δω with B(σ) invertible, the inputs entering only e_v and δω —
//! so (A, B) is controllable exactly when the 6 × N actuated block F of B
//! (rows e_v and δω) has full row rank 6; the integral states are chains of
//! integrators of controllable positions, which keeps it so. The margin is
//! σ_min(F̃)/σ_max(F̃) of the scaled block: 0 for fewer than six inputs or a
//! layout that does not span force and torque.
//!
//! For N = 6 they are the static 6 × 6 SVD's of F̃ itself; for more inputs
//! the singular values of F̃ are those of the 6 × 6 triangle R of the
//! Householder QR of F̃ᵀ (N × 6; Golub & Van Loan, *Matrix
//! Computations*, 4th ed., alg. 5.2.1), whose SVD is a static 6 × 6 one; the
//! Gram matrix F̃F̃ᵀ would square the condition number and lose a margin of
//! 1e-9 below rounding. A preallocated workspace: nothing is allocated per
//! update.

use crate::gnc::model::sdc::model::{DW, EV};
use nalgebra::{DMatrix, Matrix6};

/// A cap on the SVD's iterations (it converges in a few dozen on any finite
/// 6 × 6 matrix).
const SVD_ITERATIONS: usize = 1000;

/// Workspace for the margin of an N-input model.
#[derive(Debug, Clone, PartialEq)]
pub struct MarginWorkspace {
    /// F̃ᵀ, N × 6, overwritten by its QR.
    transposed: DMatrix<f64>,
}

impl MarginWorkspace {
    /// For N inputs.
    pub fn new(inputs: usize) -> Self {
        Self { transposed: DMatrix::zeros(inputs, 6) }
    }

    /// σ_min/σ_max of the rows e_v and δω of `b` (n × N, scaled); 0 for fewer
    /// than 6 inputs or a zero block, NaN for a non-finite one.
    pub fn margin(&mut self, b: &DMatrix<f64>) -> f64 {
        let inputs = b.ncols();
        if inputs < 6 {
            return 0.0;
        }
        // The SVD iterates on its input: a non-finite one never converges.
        for j in 0..inputs {
            for i in 0..3 {
                if !(b[(EV + i, j)].is_finite() && b[(DW + i, j)].is_finite()) {
                    return f64::NAN;
                }
            }
        }
        let square = if inputs == 6 {
            // Square: the block itself (its SVD is static and allocation-free).
            Matrix6::from_fn(|i, j| b[(if i < 3 { EV + i } else { DW + i - 3 }, j)])
        } else {
            let f = &mut self.transposed;
            for j in 0..inputs {
                for i in 0..3 {
                    f[(j, i)] = b[(EV + i, j)];
                    f[(j, 3 + i)] = b[(DW + i, j)];
                }
            }
            householder_triangle(f);
            Matrix6::from_fn(|i, j| if i <= j { f[(i, j)] } else { 0.0 })
        };
        let Some(svd) = nalgebra::SVD::try_new(square, false, false, f64::EPSILON, SVD_ITERATIONS) else {
            return f64::NAN;
        };
        let s = svd.singular_values;
        let (min, max) = (s.min(), s.max());
        if max.is_nan() || min.is_nan() {
            f64::NAN
        } else if max > 0.0 {
            min / max
        } else {
            0.0
        }
    }
}

/// Reduce the m × k matrix `a` (m ≥ k) to R in place by Householder
/// reflections: on return its upper k × k triangle is R of a = QR (the rest
/// holds nothing useful).
fn householder_triangle(a: &mut DMatrix<f64>) {
    let (m, k) = a.shape();
    for col in 0..k {
        // The reflector v = x + sign(x₀)|x| e₀ of x = a[col.., col].
        let norm = (col..m).map(|i| a[(i, col)] * a[(i, col)]).sum::<f64>().sqrt();
        if norm == 0.0 {
            continue;
        }
        let alpha = if a[(col, col)] >= 0.0 { -norm } else { norm };
        let v0 = a[(col, col)] - alpha;
        // vᵀv = |x|² − 2αx₀ + α² = 2α(α − x₀) = −2α v₀.
        let vtv = -2.0 * alpha * v0;
        if vtv == 0.0 {
            continue;
        }
        for j in (col + 1)..k {
            let mut dot = v0 * a[(col, j)];
            for i in (col + 1)..m {
                dot += a[(i, col)] * a[(i, j)];
            }
            let scale = 2.0 * dot / vtv;
            a[(col, j)] -= scale * v0;
            for i in (col + 1)..m {
                let vi = a[(i, col)];
                a[(i, j)] -= scale * vi;
            }
        }
        a[(col, col)] = alpha;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::SeededRng;

    fn b_with(f: &DMatrix<f64>) -> DMatrix<f64> {
        let n = 12;
        let mut b = DMatrix::zeros(n, f.ncols());
        for j in 0..f.ncols() {
            for i in 0..3 {
                b[(EV + i, j)] = f[(i, j)];
                b[(DW + i, j)] = f[(3 + i, j)];
            }
        }
        b
    }

    /// Against nalgebra's SVD of the 6 × N block, for N = 6, 8, 12 and a
    /// block with a margin of 1e-10 (which a Gram matrix would lose).
    #[test]
    fn the_margin_is_the_singular_value_ratio() {
        let mut rng = SeededRng::new(11);
        for inputs in [6, 8, 12] {
            let f = DMatrix::from_fn(6, inputs, |_, _| rng.symmetric());
            let s = f.clone().singular_values();
            let expected = s.min() / s.max();
            let got = MarginWorkspace::new(inputs).margin(&b_with(&f));
            assert!((got - expected).abs() <= 1e-13 * expected, "N = {inputs}: {got} vs {expected}");
        }
        let mut f = DMatrix::from_fn(6, 6, |i, j| if i == j { 1.0 } else { 0.0 });
        f[(5, 5)] = 1e-10;
        let got = MarginWorkspace::new(6).margin(&b_with(&f));
        assert!((got - 1e-10).abs() <= 1e-22, "{got:e}");
    }

    /// A non-finite block has a NaN margin, at once (the SVD would not
    /// converge on it).
    #[test]
    fn a_non_finite_block_is_nan_not_a_hang() {
        let mut f = DMatrix::from_fn(6, 6, |i, j| if i == j { 1.0 } else { 0.0 });
        f[(2, 3)] = f64::NAN;
        assert!(MarginWorkspace::new(6).margin(&b_with(&f)).is_nan());
        f[(2, 3)] = f64::INFINITY;
        assert!(MarginWorkspace::new(6).margin(&b_with(&f)).is_nan());
    }

    /// Fewer than six inputs, a layout without torque, an empty block.
    #[test]
    fn rank_deficient_blocks_have_no_margin() {
        let f = DMatrix::from_fn(6, 5, |i, j| if i == j { 1.0 } else { 0.0 });
        assert_eq!(MarginWorkspace::new(5).margin(&b_with(&f)), 0.0);
        let mut no_torque = DMatrix::zeros(6, 8);
        for j in 0..8 {
            no_torque[(j % 3, j)] = 1.0;
        }
        assert!(MarginWorkspace::new(8).margin(&b_with(&no_torque)) < 1e-15);
        assert_eq!(MarginWorkspace::new(6).margin(&DMatrix::zeros(12, 6)), 0.0);
    }
}
