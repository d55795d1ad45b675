//! The output of one model: its keys, every number checked finite (JSON has
//! no NaN or infinity, and serde_json would print `null`), and the epoch
//! input the time-dependent models share.

use super::input::Input;
use crate::astro::time::{parse_utc, tt_seconds_past_j2000};
use nalgebra::{DMatrix, Vector3};
use serde_json::{Map, Value};

/// The output keys of one model, each number checked finite as it is added.
pub(super) struct Output {
    model: &'static str,
    map: Map<String, Value>,
}

impl Output {
    pub(super) fn new(model: &'static str) -> Self {
        Self { model, map: Map::new() }
    }

    fn finite(&self, key: &str, values: &[f64]) -> Result<(), String> {
        match values.iter().find(|x| !x.is_finite()) {
            Some(bad) => Err(format!("model \"{}\" produced a non-finite \"{key}\" ({bad})", self.model)),
            None => Ok(()),
        }
    }

    pub(super) fn number(mut self, key: &str, value: f64) -> Result<Self, String> {
        self.finite(key, &[value])?;
        self.map.insert(key.into(), Value::from(value));
        Ok(self)
    }

    /// A number that may legitimately be absent (`null`).
    pub(super) fn optional(self, key: &str, value: Option<f64>) -> Result<Self, String> {
        match value {
            Some(value) => self.number(key, value),
            None => {
                let mut output = self;
                output.map.insert(key.into(), Value::Null);
                Ok(output)
            }
        }
    }

    pub(super) fn vector(mut self, key: &str, value: &Vector3<f64>) -> Result<Self, String> {
        self.finite(key, value.as_slice())?;
        self.map.insert(key.into(), value.iter().copied().map(Value::from).collect());
        Ok(self)
    }

    /// A matrix as an array of rows.
    pub(super) fn matrix(mut self, key: &str, value: &DMatrix<f64>) -> Result<Self, String> {
        self.finite(key, value.as_slice())?;
        let rows = value.row_iter().map(|row| row.iter().copied().map(Value::from).collect::<Value>()).collect();
        self.map.insert(key.into(), rows);
        Ok(self)
    }

    pub(super) fn done(self) -> Map<String, Value> {
        self.map
    }
}

/// TT seconds past J2000 of the input's `epoch_utc` (ISO 8601, UTC).
pub(super) fn epoch_tt(input: &Input) -> Result<f64, String> {
    let epoch = parse_utc(input.string("epoch_utc")?).map_err(|e| format!("\"epoch_utc\": {e}"))?;
    Ok(tt_seconds_past_j2000(&epoch))
}
