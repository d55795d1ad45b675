//! Thruster allocation: the thrusts of N body-fixed, one-sided thrusters that
//! produce a commanded body wrench, by exact linear programming.
//!
//! # Problem
//!
//! Thruster i pushes along the unit body direction dᵢ from the body point rᵢ
//! with a thrust fᵢ ∈ [0, fmaxᵢ], N. Column i of the 6 × N wrench matrix W is
//! the wrench per newton, `[dᵢ; (rᵢ − r_cm) × dᵢ]` (force, dimensionless;
//! torque about the centre of mass, m; body axes), so the thrusts f give the
//! body wrench W f = [F (N); τ (N·m)]. With per-thruster weights cᵢ ≥ 0
//! (the caller passes 1/(Isp g0), s/m, so cᵀf is the propellant mass flow,
//! kg/s) [`Allocator::allocate`] solves, for a commanded wrench w,
//!
//! 1. maximise s ∈ [0, 1] subject to W f = s w, 0 ≤ f ≤ fmax;
//! 2. then, among the f that reach that s, minimise cᵀf.
//!
//! When w is within authority s = 1 and f is the minimum-propellant exact
//! allocation. Otherwise the wrench is scaled down along its own direction
//! (direction-preserving saturation) to the largest achievable fraction s —
//! the achieved wrench is then the point where w's direction leaves the
//! attainable set, as in Durham's direct allocation — and among the thrusts
//! that achieve it the cheapest is taken. Bodson writes this
//! direction-preserving allocation as the LP "maximise s" and compares it
//! with the other optimisation formulations (M. Bodson, "Evaluation of
//! optimization methods for control allocation", J. Guidance, Control, and
//! Dynamics 25(4), 2002). A direction that no thrust produces gives s = 0 and
//! f = 0; the zero wrench gives f = 0 and s = 1.
//!
//! # Method
//!
//! Variables are normalised thrusts yᵢ = fᵢ/fmaxᵢ ∈ [0, 1] and s ∈ [0, 1];
//! the six equality rows are `R A y − s R w = 0` with A = W diag(fmax) (its
//! entries of at most 1e-13 of their column's largest set to zero: round-off
//! of rᵢ × dᵢ or of a direction, e.g. cos 90° = 6e-17, not authority) and
//! R = diag(1/largest |entry| of each row of A), which balances the force
//! (N) and torque (N·m) rows and does not change the solution. The rows are
//! homogeneous, so the origin is feasible: six artificial columns fixed to
//! [0, 0] form the starting basis and neither a phase 1 nor a big-M weight is
//! needed. The two objectives are applied lexicographically: after
//! "maximise s" every nonbasic variable with a nonzero reduced cost is
//! frozen at its bound, which leaves exactly the face of s-optimal points,
//! and "minimise cᵀf" continues from that basis on that face.
//!
//! The LP solver is a revised primal simplex for bounded variables
//! (V. Chvátal, "Linear Programming", Freeman, 1983: the smallest-subscript
//! rule in ch. 3, upper-bounded variables in ch. 8): nonbasic variables sit
//! at either bound and the ratio test also stops at the entering variable's
//! own opposite bound (a bound flip). The 6 × 6 basis inverse is kept
//! explicitly, updated by the product-form (eta) rule and re-inverted from
//! the original columns (Gauss–Jordan, partial pivoting, columns
//! equilibrated) every 16 basis changes and at the end of every objective.
//! Pricing is Dantzig's largest reduced cost; after 12 consecutive
//! degenerate steps it switches to Bland's rule (smallest index entering
//! and, among tied ratios, leaving; R. G. Bland, Math. Oper. Res. 2(2), 1977)
//! until the next non-degenerate step, so it cannot cycle (the tests include
//! Beale's example, on which pure Dantzig pricing cycles from the slack
//! basis). An
//! iteration cap of 50 (n + 6) + 100 returns
//! [`AllocationError::IterationLimit`] instead of looping; observed counts
//! are far lower (at most 7 for the twelve-thruster layout, 31 for 64 columns of
//! duplicates and zeros).
//!
//! # What "exact" means
//!
//! The result is a vertex of the LP (a basic solution: at most six thrusts
//! strictly between their bounds), optimal up to the reduced-cost tolerance
//! below, and its basic values are recomputed from the original columns with
//! a fresh factorisation at the end, so W f = s w holds to floating-point
//! round-off (≈1e-16 relative for a well-conditioned layout; the tests ask
//! 1e-12 of the wrench, also for wrenches 1e-9 of the authority), not to an
//! iteration or penalty tolerance. No pseudo-inverse, clipping or weighted
//! least squares is involved. (Against the W passed in, the dropped
//! round-off entries add at most 1e-13 of each thrust's own wrench.)
//!
//! # Tolerances (dimensionless, on the scaled problem)
//!
//! - pivot: row i blocks the entering column q only if its
//!   |αᵢ| > 1e-11 ‖row i of B⁻¹‖₁ ‖A_q‖∞ (α = B⁻¹ A_q), a bound on the
//!   round-off in αᵢ; smaller entries are round-off and do not block;
//! - optimality: a reduced cost d_j improves only beyond
//!   1e-11 (|c_j| + ‖y‖₁ ‖A_j‖∞), y the simplex multipliers, a bound on its
//!   round-off; the same test picks the variables frozen between the two
//!   objectives;
//! - ties: ratios within 1e-12 (relative) of the smallest are tied, and the
//!   variable chosen is set exactly to its bound (an error of at most 1e-12
//!   of its motion in that step); s is preferred, so a wrench within
//!   authority ends with s exactly 1, and s within 1e-12 of 1 is reported as
//!   1.
//!
//! # Positive span
//!
//! [`missing_direction`] checks a layout: W's columns positively span R⁶ iff
//! each of the twelve signed axes ±e_k is a non-negative combination of
//! them (no upper bound), each decided by a phase 1 of the same simplex
//! with tolerance [`SPAN_TOLERANCE`] (the `span` submodule's doc has the
//! scaling and the tolerance argument).
//!
//! # Allocation-free hot path
//!
//! [`Allocator::new`] sizes every buffer; [`Allocator::allocate`] only
//! writes into them and into stack-allocated nalgebra statics (`Vector6`,
//! `Matrix6`): there is no `Vec::new`, `collect`, `clone` or `DMatrix` on
//! that path.

mod simplex;
mod span;
#[cfg(test)]
mod tests;

pub use span::{missing_direction, try_missing_direction, SignedAxis, WrenchAxis, SPAN_TOLERANCE};

use nalgebra::{Matrix6xX, Vector6};
use simplex::BoundedSimplex;

/// A scale within this of 1 is reported as exactly 1.
const SCALE_SNAP: f64 = 1e-12;
/// Entries of a column at most this times its largest are taken as zero.
const ROUNDOFF_ENTRY: f64 = 1e-13;

/// Why an allocation or a span check failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AllocationError {
    /// A NaN or infinity in an input.
    #[error("non-finite {what} at index {index}")]
    NonFinite { what: &'static str, index: usize },
    /// Inputs whose lengths disagree.
    #[error("{what} has length {found}, expected {expected}")]
    BadSize { what: &'static str, expected: usize, found: usize },
    /// A thruster's maximum thrust is not a positive finite number of newtons.
    #[error("thruster {index}: maximum thrust {value} N is not positive")]
    NonPositiveMax { index: usize, value: f64 },
    /// A thruster's cost weight is negative.
    #[error("thruster {index}: cost weight {value} is negative")]
    NegativeCost { index: usize, value: f64 },
    /// The simplex did not finish within its iteration cap.
    #[error("simplex stopped at its iteration limit ({limit})")]
    IterationLimit { limit: usize },
    /// The basis became singular or non-finite (inputs of absurd range).
    #[error("simplex lost numerical accuracy (singular or non-finite basis)")]
    Numerical,
}

/// The outcome of one allocation: the thrusts are in the caller's buffer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocation {
    /// Fraction of the commanded wrench produced, along its direction: 1 when
    /// it is within authority, else the largest achievable, in [0, 1].
    pub scale: f64,
}

/// First non-finite entry of W, as a column-major index.
fn check_finite_matrix(w: &Matrix6xX<f64>) -> Result<(), AllocationError> {
    match w.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(AllocationError::NonFinite { what: "wrench matrix entry", index }),
        None => Ok(()),
    }
}

/// `column` with the entries at most `ROUNDOFF_ENTRY` times its largest set
/// to zero: round-off of rᵢ × dᵢ or of a direction (cos 90° = 6e-17), not
/// authority.
fn without_roundoff(column: &Vector6<f64>) -> Vector6<f64> {
    let floor = ROUNDOFF_ENTRY * column.amax();
    column.map(|v| if v.abs() <= floor { 0.0 } else { v })
}

/// `m` with each column cleaned by [`without_roundoff`].
fn matrix_without_roundoff(m: &Matrix6xX<f64>) -> Matrix6xX<f64> {
    let mut clean = m.clone();
    for mut column in clean.column_iter_mut() {
        let cleaned = without_roundoff(&column.clone_owned());
        column.copy_from(&cleaned);
    }
    clean
}

/// 1 / (largest |entry|) of each row of `m`, or 1 for a zero row.
fn row_scales(m: &Matrix6xX<f64>) -> Vector6<f64> {
    Vector6::from_fn(|k, _| {
        let largest = m.row(k).amax();
        let s = 1.0 / largest;
        if largest > 0.0 && s.is_finite() {
            s
        } else {
            1.0
        }
    })
}

/// Minimum-propellant thruster allocation with direction-preserving
/// saturation for one fixed layout (see the module doc).
#[derive(Debug, Clone)]
pub struct Allocator {
    /// Maximum thrust of each thruster, N.
    max_n: Vec<f64>,
    /// Cost of each LP variable in the second objective (0 for s, then
    /// cᵢ fmaxᵢ normalised to a largest of 1).
    lp_cost: Vec<f64>,
    /// Whether any cost is positive (else the second objective is skipped).
    has_cost: bool,
    /// Row scaling R applied to the wrench.
    row_scale: Vector6<f64>,
    lp: BoundedSimplex,
    /// Simplex iterations of the last allocation.
    last_iterations: usize,
}

impl Allocator {
    /// An allocator for wrench matrix `w` (6 × N, column i = [dᵢ; (rᵢ − r_cm)
    /// × dᵢ], body axes, per newton), maximum thrusts `max_n` (N, finite,
    /// > 0) and cost weights `cost` (≥ 0, e.g. 1/(Isp g0) in s/m).
    pub fn new(w: Matrix6xX<f64>, max_n: Vec<f64>, cost: Vec<f64>) -> Result<Self, AllocationError> {
        let n = w.ncols();
        for (what, len) in [("max_n", max_n.len()), ("cost", cost.len())] {
            if len != n {
                return Err(AllocationError::BadSize { what, expected: n, found: len });
            }
        }
        check_finite_matrix(&w)?;
        for (index, &value) in max_n.iter().enumerate() {
            if !value.is_finite() {
                return Err(AllocationError::NonFinite { what: "maximum thrust", index });
            }
            if value <= 0.0 {
                return Err(AllocationError::NonPositiveMax { index, value });
            }
        }
        for (index, &value) in cost.iter().enumerate() {
            if !value.is_finite() {
                return Err(AllocationError::NonFinite { what: "cost weight", index });
            }
            if value < 0.0 {
                return Err(AllocationError::NegativeCost { index, value });
            }
        }
        let mut full = w;
        for (j, &m) in max_n.iter().enumerate() {
            full.column_mut(j).scale_mut(m);
        }
        check_finite_matrix(&full)?;
        let full = matrix_without_roundoff(&full);
        let row_scale = row_scales(&full);
        let mut lp = BoundedSimplex::new(n + 1);
        for j in 0..n {
            lp.set_column(j + 1, &full.column(j).component_mul(&row_scale));
        }
        let mut lp_cost = vec![0.0; n + 1];
        for j in 0..n {
            lp_cost[j + 1] = cost[j] * max_n[j];
        }
        let largest = lp_cost.iter().fold(0.0_f64, |m, &c| m.max(c));
        if !largest.is_finite() {
            return Err(AllocationError::NonFinite { what: "cost weight × maximum thrust", index: 0 });
        }
        let has_cost = largest > 0.0;
        if has_cost {
            lp_cost.iter_mut().for_each(|c| *c /= largest);
        }
        Ok(Self { max_n, lp_cost, has_cost, row_scale, lp, last_iterations: 0 })
    }

    /// Number of thrusters N.
    pub fn thruster_count(&self) -> usize {
        self.max_n.len()
    }

    /// Simplex iterations of the last [`Allocator::allocate`] (both
    /// objectives), for diagnostics.
    pub fn last_iterations(&self) -> usize {
        self.last_iterations
    }

    /// Thrusts `out` (N, one per thruster) for the body wrench `wrench` =
    /// [F (N); τ (N·m) about the centre of mass]: W out = scale · wrench
    /// exactly (to round-off), 0 ≤ out ≤ max, minimum cost among those, and
    /// `scale` the largest achievable fraction in [0, 1] (1 when within
    /// authority). On error `out` is all zero.
    ///
    /// Allocation-free: only the buffers sized in [`Allocator::new`] and
    /// stack statics are used.
    pub fn allocate(&mut self, wrench: &Vector6<f64>, out: &mut [f64]) -> Result<Allocation, AllocationError> {
        let n = self.max_n.len();
        self.last_iterations = 0;
        if out.len() != n {
            return Err(AllocationError::BadSize { what: "thrust buffer", expected: n, found: out.len() });
        }
        out.fill(0.0);
        if let Some(index) = wrench.iter().position(|v| !v.is_finite()) {
            return Err(AllocationError::NonFinite { what: "wrench component", index });
        }
        if wrench.iter().all(|&v| v == 0.0) {
            return Ok(Allocation { scale: 1.0 });
        }
        let target = wrench.component_mul(&self.row_scale);
        if !target.iter().all(|v| v.is_finite()) {
            // Beyond authority by more than f64's range: s underflows to 0.
            return Ok(Allocation { scale: 0.0 });
        }
        let solved = self.solve(&target);
        match solved {
            Ok(true) => self.write_thrusts(out),
            Ok(false) => Ok(Allocation { scale: 0.0 }),
            Err(e) => Err(e),
        }
    }

    /// Both objectives for the scaled target R w; `false` if no positive
    /// fraction of it is achievable (then f = 0).
    fn solve(&mut self, target: &Vector6<f64>) -> Result<bool, AllocationError> {
        let lp = &mut self.lp;
        lp.set_column(0, &-target);
        lp.upper.fill(1.0);
        lp.start(&Vector6::zeros());
        // Objective 1: maximise s (minimise −s).
        lp.cost.fill(0.0);
        lp.cost[0] = -1.0;
        let first = lp.optimise();
        self.last_iterations = lp.iterations;
        first?;
        let reached = lp.x[0] > 0.0;
        if !reached {
            return Ok(false);
        }
        if self.has_cost {
            // Objective 2: minimise cost on the face where s is maximal.
            lp.freeze_off_optimal_face();
            lp.cost[..self.lp_cost.len()].copy_from_slice(&self.lp_cost);
            lp.cost[self.lp_cost.len()..].fill(0.0);
            lp.iterations = 0;
            let second = lp.optimise();
            self.last_iterations += lp.iterations;
            second?;
        }
        Ok(true)
    }

    /// Unscale the LP solution into thrusts (N) and the scale.
    fn write_thrusts(&self, out: &mut [f64]) -> Result<Allocation, AllocationError> {
        let lp = &self.lp;
        // s is exactly 1 when it left the basis at its bound (the tie rule
        // prefers that); a basic s within SCALE_SNAP of 1 is reported as 1.
        let s = lp.x[0];
        if !s.is_finite() {
            return Err(AllocationError::Numerical);
        }
        let scale = if s >= 1.0 - SCALE_SNAP { 1.0 } else { s.max(0.0) };
        for (j, (f, &m)) in out.iter_mut().zip(&self.max_n).enumerate() {
            let y = lp.x[j + 1];
            if !y.is_finite() {
                out.fill(0.0);
                return Err(AllocationError::Numerical);
            }
            *f = m * y.clamp(0.0, 1.0);
        }
        Ok(Allocation { scale })
    }
}
