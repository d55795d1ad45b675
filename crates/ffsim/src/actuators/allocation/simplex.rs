//! The LP solver of the allocation and of the span check: a dense revised
//! primal simplex for bounded variables with six rows (V. Chvátal, "Linear
//! Programming", Freeman, 1983: the smallest-subscript rule in ch. 3,
//! upper-bounded variables in ch. 8).
//!
//! [`BoundedSimplex`] minimises cᵀx subject to A x + Σ σᵢ aᵢ eᵢ = b,
//! 0 ≤ x ≤ u. Nonbasic variables sit at either bound, and the ratio test
//! also stops at the entering variable's own opposite bound (a bound flip),
//! so no slack is needed for an upper bound. Six artificial columns start
//! as the basis, so every solve begins from a basic feasible point: for the
//! homogeneous rows of the allocation they are fixed to [0, 0], for the
//! span check they are the phase-1 variables. Variables may be frozen
//! nonbasic, which is how the second objective is kept on the first's
//! optimal face.
//!
//! Pricing is Dantzig's largest reduced cost; after `BLAND_AFTER`
//! consecutive degenerate steps it switches to Bland's rule (smallest
//! index entering and, among tied ratios, leaving; R. G. Bland, Math. Oper.
//! Res. 2(2), 1977) until the next non-degenerate step, so it cannot cycle.
//! The 6 × 6 basis inverse is kept explicitly, updated by the product-form
//! (eta) rule and re-inverted from the original columns (Gauss–Jordan,
//! partial pivoting, columns equilibrated) every `REFACTOR_EVERY` basis
//! changes and at the end of every [`BoundedSimplex::optimise`], which also
//! recomputes the basic values from b. An iteration cap of 50 (n + 6) + 100
//! returns [`AllocationError::IterationLimit`] instead of looping. The
//! pivot, optimality and tie tolerances are explained in the parent
//! module's doc.

use super::AllocationError;
use nalgebra::{Matrix6, Matrix6xX, Vector6};

/// Rows of every LP here: force x, y, z (N) and torque x, y, z (N·m), body axes.
const ROWS: usize = 6;

/// Relative pivot tolerance of the ratio test (see the parent module doc).
const PIVOT_TOL: f64 = 1e-11;
/// Relative reduced-cost tolerance (see the parent module doc).
const OPTIMALITY_TOL: f64 = 1e-11;
/// Smallest pivot accepted by the re-inversion of a column-equilibrated basis.
const SINGULAR_TOL: f64 = 1e-13;
/// Ratio-test tie width, relative to θ.
const TIE_TOL: f64 = 1e-12;
/// A step no longer than this (the variables are O(1)) counts as degenerate.
const DEGENERATE_STEP: f64 = 1e-15;
/// Consecutive degenerate steps after which Bland's rule takes over.
pub(super) const BLAND_AFTER: usize = 12;
/// Basis changes between re-inversions.
const REFACTOR_EVERY: usize = 16;

/// Where a variable sits; `Frozen` nonbasic ones keep their value and never
/// enter (they left the optimal face of an earlier objective).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Status {
    Lower,
    Upper,
    Basic,
    Frozen,
}

/// The ratio test's verdict: how far the entering variable moves and which
/// basic row (and bound) leaves, `None` for a bound flip.
#[derive(Debug, Clone, Copy)]
struct Step {
    theta: f64,
    leave: Option<(usize, Status)>,
}

/// Dense revised bounded-variable primal simplex for
/// min cᵀx subject to A x + Σ σᵢ aᵢ eᵢ = b, 0 ≤ x ≤ u, with six rows, n
/// structural columns and six artificial columns aᵢ (variables n..n+6, signs
/// σᵢ chosen so that they start feasible at |bᵢ|, bounded by [0, 0] in rows
/// with bᵢ = 0). All storage is sized in [`BoundedSimplex::new`].
#[derive(Debug, Clone)]
pub(super) struct BoundedSimplex {
    /// Number of structural columns, and the columns.
    pub(super) n: usize,
    a: Matrix6xX<f64>,
    /// ‖column‖∞ of every variable (1 for artificials).
    col_max: Vec<f64>,
    /// Upper bounds (lower bounds are 0), may be +∞.
    pub(super) upper: Vec<f64>,
    pub(super) cost: Vec<f64>,
    pub(super) x: Vec<f64>,
    pub(super) status: Vec<Status>,
    /// Variable basic in each row.
    pub(super) basis: [usize; ROWS],
    binv: Matrix6<f64>,
    b: Vector6<f64>,
    art_sign: Vector6<f64>,
    pub(super) iterations: usize,
    max_iterations: usize,
    /// Consecutive degenerate steps after which Bland's rule takes over
    /// (`BLAND_AFTER`; tests vary it).
    pub(super) bland_after: usize,
}

impl BoundedSimplex {
    pub(super) fn new(n: usize) -> Self {
        let total = n + ROWS;
        let mut col_max = vec![0.0; total];
        col_max[n..].fill(1.0);
        Self {
            n,
            a: Matrix6xX::zeros(n),
            col_max,
            upper: vec![0.0; total],
            cost: vec![0.0; total],
            x: vec![0.0; total],
            status: vec![Status::Lower; total],
            basis: [0; ROWS],
            binv: Matrix6::identity(),
            b: Vector6::zeros(),
            art_sign: Vector6::repeat(1.0),
            iterations: 0,
            max_iterations: 50 * total + 100,
            bland_after: BLAND_AFTER,
        }
    }

    fn total(&self) -> usize {
        self.n + ROWS
    }

    /// Set structural column j (j < n).
    pub(super) fn set_column(&mut self, j: usize, column: &Vector6<f64>) {
        self.a.set_column(j, column);
        self.col_max[j] = column.amax();
    }

    /// Column of variable j, structural or artificial.
    fn column(&self, j: usize) -> Vector6<f64> {
        if j < self.n {
            self.a.column(j).into_owned()
        } else {
            let mut e = Vector6::zeros();
            e[j - self.n] = self.art_sign[j - self.n];
            e
        }
    }

    /// yᵀ (column j).
    fn column_dot(&self, y: &Vector6<f64>, j: usize) -> f64 {
        if j < self.n {
            y.dot(&self.a.column(j))
        } else {
            y[j - self.n] * self.art_sign[j - self.n]
        }
    }

    /// Reset to the artificial basis for right-hand side b: structurals at
    /// zero, artificials at |bᵢ|.
    pub(super) fn start(&mut self, b: &Vector6<f64>) {
        self.b = *b;
        self.x[..self.n].fill(0.0);
        self.status[..self.n].fill(Status::Lower);
        for i in 0..ROWS {
            let k = self.n + i;
            self.art_sign[i] = if b[i] < 0.0 { -1.0 } else { 1.0 };
            self.x[k] = b[i].abs();
            self.upper[k] = if b[i] == 0.0 { 0.0 } else { f64::INFINITY };
            self.status[k] = Status::Basic;
            self.basis[i] = k;
        }
        self.binv = Matrix6::from_diagonal(&self.art_sign);
        self.iterations = 0;
    }

    /// Simplex multipliers y = B⁻ᵀ c_B.
    fn prices(&self) -> Vector6<f64> {
        let cb = Vector6::from_fn(|i, _| self.cost[self.basis[i]]);
        self.binv.tr_mul(&cb)
    }

    /// Reduced cost of variable j and the tolerance it is judged with.
    fn reduced_cost(&self, y: &Vector6<f64>, y_norm: f64, j: usize) -> (f64, f64) {
        let d = self.cost[j] - self.column_dot(y, j);
        (d, OPTIMALITY_TOL * (self.cost[j].abs() + y_norm * self.col_max[j]))
    }

    /// Nonbasic variable that may move: not frozen, not fixed, nonzero column.
    fn movable(&self, j: usize) -> Option<f64> {
        let dir = match self.status[j] {
            Status::Lower => 1.0,
            Status::Upper => -1.0,
            Status::Basic | Status::Frozen => return None,
        };
        (self.upper[j] > 0.0 && self.col_max[j] > 0.0).then_some(dir)
    }

    /// Entering variable and its direction (+1 up from the lower bound, −1
    /// down from the upper), or `None` at optimality.
    fn entering(&self, y: &Vector6<f64>, bland: bool) -> Option<(usize, f64)> {
        let y_norm = y.lp_norm(1);
        let mut best: Option<(usize, f64, f64)> = None;
        for j in 0..self.total() {
            let Some(dir) = self.movable(j) else { continue };
            let (d, tol) = self.reduced_cost(y, y_norm, j);
            let gain = -dir * d;
            if gain > tol {
                if bland {
                    return Some((j, dir));
                }
                if best.is_none_or(|(_, _, g)| gain > g) {
                    best = Some((j, dir, gain));
                }
            }
        }
        best.map(|(j, dir, _)| (j, dir))
    }

    /// How far the entering variable may move before the basic variable of
    /// row i reaches a bound, and which bound; `None` if it does not block
    /// (it does not move, or its |αᵢ| is within the round-off `noise`).
    fn row_limit(&self, i: usize, dir: f64, alpha_i: f64, noise: f64) -> Option<(f64, Status)> {
        let v = self.basis[i];
        // Written so that a NaN does not block either.
        let blocks = alpha_i.abs() > noise;
        if !blocks {
            return None;
        }
        let rate = -dir * alpha_i;
        if rate < 0.0 {
            Some((self.x[v].max(0.0) / -rate, Status::Lower))
        } else if self.upper[v].is_finite() {
            Some(((self.upper[v] - self.x[v]).max(0.0) / rate, Status::Upper))
        } else {
            None
        }
    }

    /// Ratio test with bound flips. θ is the smallest ratio; rows whose
    /// ratio is within a relative `TIE_TOL` of it (and the entering
    /// variable's own bound) are tied, and the one that leaves is variable 0
    /// if tied, else the bound flip, else Bland's smallest index or the
    /// largest |αᵢ|. The chosen variable is set exactly to its bound: an
    /// error of at most `TIE_TOL` times its motion in this step.
    fn ratio_test(&self, q: usize, dir: f64, alpha: &Vector6<f64>, bland: bool) -> Step {
        // Round-off scale of each αᵢ = (B⁻¹ A_q)ᵢ: ‖row i of B⁻¹‖₁ ‖A_q‖∞.
        let noise = Vector6::from_fn(|i, _| PIVOT_TOL * self.binv.row(i).lp_norm(1) * self.col_max[q]);
        let mut theta = self.upper[q];
        for i in 0..ROWS {
            if let Some((ratio, _)) = self.row_limit(i, dir, alpha[i], noise[i]) {
                theta = theta.min(ratio);
            }
        }
        let limit = theta * (1.0 + TIE_TOL);
        // (row, bound, preference); row `None` is the bound flip.
        let mut chosen: Option<(Option<usize>, Status, f64)> = None;
        if self.upper[q] <= limit {
            let preference = if q == 0 { f64::INFINITY } else { f64::MAX };
            chosen = Some((None, if dir > 0.0 { Status::Upper } else { Status::Lower }, preference));
        }
        for i in 0..ROWS {
            let Some((ratio, bound)) = self.row_limit(i, dir, alpha[i], noise[i]) else { continue };
            if ratio > limit {
                continue;
            }
            let v = self.basis[i];
            let preference = if v == 0 {
                f64::INFINITY
            } else if bland {
                -(v as f64)
            } else {
                alpha[i].abs()
            };
            if chosen.is_none_or(|(_, _, p)| preference > p) {
                chosen = Some((Some(i), bound, preference));
            }
        }
        match chosen {
            Some((None, _, _)) => Step { theta, leave: None },
            Some((Some(i), bound, _)) => Step { theta, leave: Some((i, bound)) },
            None => Step { theta: f64::INFINITY, leave: None },
        }
    }

    /// Move along the edge and update the basis and its inverse.
    fn apply(&mut self, q: usize, dir: f64, alpha: &Vector6<f64>, step: Step) {
        for i in 0..ROWS {
            let v = self.basis[i];
            self.x[v] -= dir * alpha[i] * step.theta;
        }
        match step.leave {
            None => {
                let (value, status) = if dir > 0.0 { (self.upper[q], Status::Upper) } else { (0.0, Status::Lower) };
                self.x[q] = value;
                self.status[q] = status;
            }
            Some((r, bound)) => {
                self.x[q] += dir * step.theta;
                let v = self.basis[r];
                self.x[v] = if bound == Status::Upper { self.upper[v] } else { 0.0 };
                self.status[v] = bound;
                self.status[q] = Status::Basic;
                self.basis[r] = q;
                self.eta_update(r, alpha);
            }
        }
    }

    /// B⁻¹ ← E B⁻¹ for the pivot on row r of the entering column α.
    fn eta_update(&mut self, r: usize, alpha: &Vector6<f64>) {
        let pivot_row = self.binv.row(r) / alpha[r];
        for i in 0..ROWS {
            if i != r && alpha[i] != 0.0 {
                let row = self.binv.row(i) - pivot_row * alpha[i];
                self.binv.set_row(i, &row);
            }
        }
        self.binv.set_row(r, &pivot_row);
    }

    /// Re-invert the basis from the original columns and recompute the basic
    /// values from b and the nonbasic values.
    fn refactor(&mut self) -> Result<(), AllocationError> {
        let mut basis_matrix = Matrix6::zeros();
        for i in 0..ROWS {
            basis_matrix.set_column(i, &self.column(self.basis[i]));
        }
        self.binv = invert6(&basis_matrix).ok_or(AllocationError::Numerical)?;
        let mut rhs = self.b;
        for j in 0..self.total() {
            if self.status[j] != Status::Basic && self.x[j] != 0.0 {
                rhs -= self.column(j) * self.x[j];
            }
        }
        let xb = self.binv * rhs;
        for i in 0..ROWS {
            self.x[self.basis[i]] = xb[i];
        }
        if xb.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(AllocationError::Numerical)
        }
    }

    /// Run the simplex on the current costs to optimality, then re-invert.
    pub(super) fn optimise(&mut self) -> Result<(), AllocationError> {
        let mut degenerate_run = 0;
        let mut since_refactor = 0;
        loop {
            let bland = degenerate_run >= self.bland_after;
            let y = self.prices();
            let Some((q, dir)) = self.entering(&y, bland) else { break };
            if self.iterations >= self.max_iterations {
                return Err(AllocationError::IterationLimit { limit: self.max_iterations });
            }
            let alpha = self.binv * self.column(q);
            let step = self.ratio_test(q, dir, &alpha, bland);
            if !step.theta.is_finite() {
                // Every LP solved here has a bounded objective: only lost
                // accuracy leaves an improving edge unblocked.
                return Err(AllocationError::Numerical);
            }
            self.apply(q, dir, &alpha, step);
            self.iterations += 1;
            degenerate_run = if step.theta <= DEGENERATE_STEP { degenerate_run + 1 } else { 0 };
            if step.leave.is_some() {
                since_refactor += 1;
                if since_refactor >= REFACTOR_EVERY {
                    self.refactor()?;
                    since_refactor = 0;
                }
            }
        }
        self.refactor()
    }

    /// Freeze every nonbasic variable whose reduced cost for the current
    /// costs is nonzero: what remains free is the optimal face.
    pub(super) fn freeze_off_optimal_face(&mut self) {
        let y = self.prices();
        let y_norm = y.lp_norm(1);
        for j in 0..self.total() {
            if matches!(self.status[j], Status::Lower | Status::Upper) {
                let (d, tol) = self.reduced_cost(&y, y_norm, j);
                if d.abs() > tol {
                    self.status[j] = Status::Frozen;
                }
            }
        }
    }

    pub(super) fn objective(&self) -> f64 {
        self.cost.iter().zip(&self.x).map(|(c, x)| c * x).sum()
    }
}

/// Inverse of a 6 × 6 matrix by Gauss–Jordan elimination with partial
/// pivoting on the column-equilibrated matrix; `None` if (numerically)
/// singular.
fn invert6(b: &Matrix6<f64>) -> Option<Matrix6<f64>> {
    let mut a = *b;
    let mut col_scale = Vector6::zeros();
    for j in 0..ROWS {
        let m = a.column(j).amax();
        let s = 1.0 / m;
        if !(m > 0.0 && s.is_finite()) {
            return None;
        }
        col_scale[j] = s;
        a.column_mut(j).scale_mut(s);
    }
    let mut inv = Matrix6::identity();
    for k in 0..ROWS {
        let (mut p, mut best) = (k, a[(k, k)].abs());
        for i in k + 1..ROWS {
            if a[(i, k)].abs() > best {
                (p, best) = (i, a[(i, k)].abs());
            }
        }
        let regular = best > SINGULAR_TOL;
        if !regular {
            return None;
        }
        a.swap_rows(k, p);
        inv.swap_rows(k, p);
        let pivot = a[(k, k)];
        let a_row = a.row(k) / pivot;
        let inv_row = inv.row(k) / pivot;
        a.set_row(k, &a_row);
        inv.set_row(k, &inv_row);
        for i in 0..ROWS {
            let factor = a[(i, k)];
            if i != k && factor != 0.0 {
                let ar = a.row(i) - a_row * factor;
                let ir = inv.row(i) - inv_row * factor;
                a.set_row(i, &ar);
                inv.set_row(i, &ir);
            }
        }
    }
    // (B S)⁻¹ = S⁻¹ B⁻¹, so B⁻¹ = S (B S)⁻¹: scale row j by col_scale[j].
    for j in 0..ROWS {
        inv.row_mut(j).scale_mut(col_scale[j]);
    }
    inv.iter().all(|v| v.is_finite()).then_some(inv)
}
