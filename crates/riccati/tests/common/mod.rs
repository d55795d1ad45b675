//! The random problems' generator of the tests and the benchmark: one
//! xorshift64*, mirrored bit for bit by `Rng` in `bench/peers/care_peers.py`
//! (change both or neither). Local to the tests: the crate has no random
//! helpers of its own.
#![allow(dead_code)]

use nalgebra::DMatrix;

/// √(3/4): the sum of four uniforms on [−1, 1) scaled to unit variance.
pub const IRWIN_HALL_SCALE: f64 = 0.8660254037844386;

/// xorshift64*, uniform in [−1, 1).
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11;
        2.0 * (bits as f64 / (1u64 << 53) as f64) - 1.0
    }

    /// Roughly standard normal (Irwin–Hall, four terms): plain arithmetic
    /// only, so that Python reproduces it exactly (no libm).
    pub fn normalish(&mut self) -> f64 {
        let s = self.uniform() + self.uniform() + self.uniform() + self.uniform();
        s * IRWIN_HALL_SCALE
    }

    /// Uniform draws, row-major, `rows × cols`.
    pub fn uniform_rows(&mut self, rows: usize, cols: usize) -> Vec<f64> {
        (0..rows * cols).map(|_| self.uniform()).collect()
    }

    /// A `rows × cols` matrix of `draw`s, drawn row by row.
    pub fn matrix_by_rows(&mut self, rows: usize, cols: usize, mut draw: impl FnMut(&mut Self) -> f64) -> DMatrix<f64> {
        DMatrix::from_row_iterator(rows, cols, (0..rows * cols).map(|_| draw(self)).collect::<Vec<_>>())
    }

    /// A `rows × cols` matrix of uniform draws, drawn column by column.
    pub fn uniform_by_columns(&mut self, rows: usize, cols: usize) -> DMatrix<f64> {
        DMatrix::from_fn(rows, cols, |_, _| self.uniform())
    }
}
