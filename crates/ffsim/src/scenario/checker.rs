//! The checks every validator of a scenario uses: one file's name for the
//! messages and the typed conversions (finite, positive, a 3-vector, a 3×3
//! matrix, a name), each failing with the key path, the value and what was
//! expected.

use super::ScenarioError;
use crate::dynamics::rigid_body::validate_inertia;
use nalgebra::{Matrix3, Vector3};

/// The longest name accepted, characters.
pub const MAX_NAME_LENGTH: usize = 100;

/// Checks one file, remembering its name for the messages.
pub(super) struct Checker<'a> {
    pub(super) source: &'a str,
}

impl Checker<'_> {
    pub(super) fn error(&self, key: &str, detail: impl Into<String>) -> ScenarioError {
        ScenarioError::new(self.source, key, detail)
    }

    pub(super) fn finite(&self, key: &str, value: f64) -> Result<f64, ScenarioError> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.error(key, format!("got {value}, expected a finite number")))
        }
    }

    pub(super) fn positive(&self, key: &str, value: f64, what: &str) -> Result<f64, ScenarioError> {
        if self.finite(key, value)? > 0.0 {
            Ok(value)
        } else {
            Err(self.error(key, format!("got {value}, expected {what} (> 0)")))
        }
    }

    pub(super) fn non_negative(&self, key: &str, value: f64, what: &str) -> Result<f64, ScenarioError> {
        if self.finite(key, value)? >= 0.0 {
            Ok(value)
        } else {
            Err(self.error(key, format!("got {value}, expected {what} (≥ 0)")))
        }
    }

    /// `value` in [`lo`, `hi`].
    pub(super) fn within(&self, key: &str, value: f64, lo: f64, hi: f64, what: &str) -> Result<f64, ScenarioError> {
        if (lo..=hi).contains(&self.finite(key, value)?) {
            Ok(value)
        } else {
            Err(self.error(key, format!("got {value}, expected {what} between {lo:e} and {hi:e}")))
        }
    }

    /// A unit direction from the three numbers at `key` (any non-zero finite
    /// size: scaled by its largest component first, so neither 1e200 nor
    /// 1e-200 overflows).
    pub(super) fn direction(&self, key: &str, value: &[f64]) -> Result<Vector3<f64>, ScenarioError> {
        let v = self.vector(key, value)?;
        let largest = v.amax();
        if largest == 0.0 {
            return Err(self.error(key, "got a zero vector, expected a direction"));
        }
        Ok((v / largest).normalize())
    }

    /// Exactly three finite numbers.
    pub(super) fn vector(&self, key: &str, value: &[f64]) -> Result<Vector3<f64>, ScenarioError> {
        if value.len() != 3 {
            return Err(self.error(key, format!("got {} numbers {value:?}, expected 3", value.len())));
        }
        for (i, x) in value.iter().enumerate() {
            self.finite(&format!("{key}[{i}]"), *x)?;
        }
        Ok(Vector3::new(value[0], value[1], value[2]))
    }

    /// A 3-vector that defaults to zero.
    pub(super) fn vector_or_zero(&self, key: &str, value: Option<&Vec<f64>>) -> Result<Vector3<f64>, ScenarioError> {
        value.map_or(Ok(Vector3::zeros()), |v| self.vector(key, v))
    }

    /// Three rows of three finite numbers.
    pub(super) fn matrix(&self, key: &str, rows: &[Vec<f64>]) -> Result<Matrix3<f64>, ScenarioError> {
        if rows.len() != 3 {
            return Err(self.error(key, format!("got {} rows, expected 3 rows of 3 numbers", rows.len())));
        }
        let mut m = Matrix3::zeros();
        for (i, row) in rows.iter().enumerate() {
            m.set_row(i, &self.vector(&format!("{key}[{i}]"), row)?.transpose());
        }
        Ok(m)
    }

    /// A physical inertia matrix (symmetric, positive definite, the
    /// principal moments' triangle inequality), kg·m².
    pub(super) fn inertia(&self, key: &str, rows: &[Vec<f64>]) -> Result<Matrix3<f64>, ScenarioError> {
        let inertia = self.matrix(key, rows)?;
        validate_inertia(&inertia).map_err(|e| self.error(key, format!("got {rows:?}: {e}")))?;
        Ok(inertia)
    }

    /// A name (of a scenario, a spacecraft: also a folder and column
    /// prefixes): 1 to [`MAX_NAME_LENGTH`] letters, digits, '_' or '-'.
    pub(super) fn name(&self, key: &str, value: &str) -> Result<String, ScenarioError> {
        let ok = !value.is_empty()
            && value.len() <= MAX_NAME_LENGTH
            && value.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
        if ok {
            Ok(value.to_string())
        } else {
            let shown: String = value.chars().take(MAX_NAME_LENGTH + 1).collect();
            Err(self.error(
                key,
                format!(
                    "got {shown:?}{}, expected a name of 1 to {MAX_NAME_LENGTH} letters, digits, '_' or '-'",
                    if shown.len() < value.len() { "…" } else { "" }
                ),
            ))
        }
    }
}
