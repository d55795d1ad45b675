//! Positive-span check of a thruster layout: whether every wrench is
//! achievable at some scale by one-sided thrusters with no upper bound.
//!
//! [`missing_direction`] checks a layout: W's columns positively span R⁶ iff
//! each of the twelve signed axes ±e_k is a non-negative combination of
//! them (no upper bound). Each is a phase 1 of the allocation's simplex:
//! entries of at most 1e-13 of their column's largest are dropped as
//! round-off (as in the allocation), the rows are scaled to a largest entry
//! of 1 and the columns to unit Euclidean norm (none of which changes the
//! answer), and phase 1 minimises the artificial
//! of row k with the other rows held exactly. Its exact optimum is 0 (±e_k
//! reached) or 1 (not), so [`SPAN_TOLERANCE`] = 1e-9 only separates
//! round-off from 1; the decision on a borderline layout is made by the
//! pivot tolerance (parent module doc), relative to the unit column norms.

use super::simplex::BoundedSimplex;
use super::{check_finite_matrix, matrix_without_roundoff, row_scales, AllocationError};
use nalgebra::{Matrix6xX, Vector6};
use std::fmt;

/// Largest phase-1 optimum (the residual of the unit target's row; exactly
/// 0 or 1 without round-off) at which [`missing_direction`] counts an axis
/// as reached.
pub const SPAN_TOLERANCE: f64 = 1e-9;

/// One of the six wrench components, body axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum WrenchAxis {
    ForceX,
    ForceY,
    ForceZ,
    TorqueX,
    TorqueY,
    TorqueZ,
}

impl WrenchAxis {
    /// In wrench-vector order.
    pub const ALL: [WrenchAxis; 6] = [
        WrenchAxis::ForceX,
        WrenchAxis::ForceY,
        WrenchAxis::ForceZ,
        WrenchAxis::TorqueX,
        WrenchAxis::TorqueY,
        WrenchAxis::TorqueZ,
    ];

    /// Row of the wrench vector [F; τ].
    pub fn index(self) -> usize {
        match self {
            WrenchAxis::ForceX => 0,
            WrenchAxis::ForceY => 1,
            WrenchAxis::ForceZ => 2,
            WrenchAxis::TorqueX => 3,
            WrenchAxis::TorqueY => 4,
            WrenchAxis::TorqueZ => 5,
        }
    }

    fn name(self) -> &'static str {
        match self {
            WrenchAxis::ForceX => "force x",
            WrenchAxis::ForceY => "force y",
            WrenchAxis::ForceZ => "force z",
            WrenchAxis::TorqueX => "torque x",
            WrenchAxis::TorqueY => "torque y",
            WrenchAxis::TorqueZ => "torque z",
        }
    }
}

/// A signed wrench axis ±e_k; displays as e.g. `+force x`, `-torque z`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct SignedAxis {
    pub axis: WrenchAxis,
    pub positive: bool,
}

impl SignedAxis {
    /// The unit wrench along it.
    pub fn unit(self) -> Vector6<f64> {
        let mut e = Vector6::zeros();
        e[self.axis.index()] = if self.positive { 1.0 } else { -1.0 };
        e
    }
}

impl fmt::Display for SignedAxis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}{}", if self.positive { '+' } else { '-' }, self.axis.name())
    }
}

/// Positive-span check of a thruster layout (one-sided thrusters, no upper
/// bound): the first signed axis, in the order +force x, -force x, +force y,
/// …, -torque z, that is not a non-negative combination of the columns of
/// `w` (6 × N, [dᵢ; rᵢ × dᵢ] per newton), or `None` if they positively span
/// R⁶ (every wrench is then achievable at some scale). Phase 1 of the same
/// simplex, tolerance [`SPAN_TOLERANCE`] on the scaled problem (module doc).
///
/// Conservative: a direction that cannot be checked (a non-finite entry, a
/// simplex failure) counts as missing; [`try_missing_direction`] tells
/// those cases apart.
pub fn missing_direction(w: &Matrix6xX<f64>) -> Option<SignedAxis> {
    let first = SignedAxis { axis: WrenchAxis::ForceX, positive: true };
    if w.iter().any(|v| !v.is_finite()) {
        return Some(first);
    }
    let mut lp = span_lp(w);
    for direction in signed_axes() {
        if !matches!(reaches(&mut lp, direction), Ok(true)) {
            return Some(direction);
        }
    }
    None
}

/// [`missing_direction`], with an error for a non-finite entry of `w` or a
/// simplex failure.
pub fn try_missing_direction(w: &Matrix6xX<f64>) -> Result<Option<SignedAxis>, AllocationError> {
    check_finite_matrix(w)?;
    let mut lp = span_lp(w);
    for direction in signed_axes() {
        if !reaches(&mut lp, direction)? {
            return Ok(Some(direction));
        }
    }
    Ok(None)
}

/// The twelve signed axes in check order: +force x, -force x, …, -torque z.
fn signed_axes() -> impl Iterator<Item = SignedAxis> {
    WrenchAxis::ALL.into_iter().flat_map(|axis| [true, false].map(|positive| SignedAxis { axis, positive }))
}

/// The span check's LP: `w` without round-off, rows scaled to a largest
/// entry of 1, columns to unit Euclidean norm, no upper bounds.
fn span_lp(w: &Matrix6xX<f64>) -> BoundedSimplex {
    let n = w.ncols();
    let w = matrix_without_roundoff(w);
    let row_scale = row_scales(&w);
    let mut lp = BoundedSimplex::new(n);
    for j in 0..n {
        let column = w.column(j).component_mul(&row_scale);
        let norm = column.norm();
        let unit = if norm > 0.0 && norm.is_finite() { column / norm } else { Vector6::zeros() };
        lp.set_column(j, &unit);
    }
    lp
}

/// Whether `direction` is a non-negative combination of the span LP's
/// columns: phase 1 minimises the one artificial that can be positive.
fn reaches(lp: &mut BoundedSimplex, direction: SignedAxis) -> Result<bool, AllocationError> {
    let n = lp.n;
    lp.start(&direction.unit());
    lp.upper[..n].fill(f64::INFINITY);
    lp.cost.fill(0.0);
    lp.cost[n + direction.axis.index()] = 1.0;
    lp.optimise()?;
    Ok(lp.objective() <= SPAN_TOLERANCE)
}
