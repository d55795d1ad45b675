//! One JSON input line: typed access to its keys, remembering which were
//! used so that every other key can be echoed back.

use nalgebra::{DMatrix, Vector3};
use serde_json::{Map, Value};
use std::cell::RefCell;
use std::collections::BTreeSet;

/// The object of one input line.
#[derive(Debug)]
pub struct Input {
    object: Map<String, Value>,
    used: RefCell<BTreeSet<String>>,
}

impl Input {
    /// Wrap a parsed object. `model` counts as used.
    pub fn new(object: Map<String, Value>) -> Self {
        let used = RefCell::new(BTreeSet::from(["model".to_string()]));
        Self { object, used }
    }

    fn get(&self, key: &str) -> Result<&Value, String> {
        self.used.borrow_mut().insert(key.to_string());
        self.object.get(key).ok_or_else(|| format!("missing key \"{key}\""))
    }

    /// A required finite number.
    pub fn number(&self, key: &str) -> Result<f64, String> {
        let value = self.get(key)?;
        value
            .as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("\"{key}\": expected a finite number, got {value}"))
    }

    /// An optional finite number (absent: `None`).
    pub fn optional_number(&self, key: &str) -> Result<Option<f64>, String> {
        self.used.borrow_mut().insert(key.to_string());
        if self.object.contains_key(key) {
            self.number(key).map(Some)
        } else {
            Ok(None)
        }
    }

    /// A required whole number in `0..=max`.
    pub fn count(&self, key: &str, max: usize) -> Result<usize, String> {
        let value = self.get(key)?;
        value
            .as_u64()
            .filter(|&n| n as usize <= max)
            .map(|n| n as usize)
            .ok_or_else(|| format!("\"{key}\": expected a whole number from 0 to {max}, got {value}"))
    }

    /// A required array of three finite numbers.
    pub fn vector3(&self, key: &str) -> Result<Vector3<f64>, String> {
        let value = self.get(key)?;
        let items = value.as_array().filter(|a| a.len() == 3);
        let numbers: Option<Vec<f64>> =
            items.map(|a| a.iter().map(|x| x.as_f64().filter(|x| x.is_finite())).collect()).unwrap_or(None);
        numbers
            .map(|n| Vector3::new(n[0], n[1], n[2]))
            .ok_or_else(|| format!("\"{key}\": expected an array of 3 finite numbers, got {value}"))
    }

    /// A required string.
    pub fn string(&self, key: &str) -> Result<&str, String> {
        let value = self.get(key)?;
        value.as_str().ok_or_else(|| format!("\"{key}\": expected a string, got {value}"))
    }

    /// A required matrix given as an array of rows (arrays of finite numbers,
    /// all of one length). `[]` is the 0×0 matrix.
    pub fn matrix(&self, key: &str) -> Result<DMatrix<f64>, String> {
        let value = self.get(key)?;
        let bad = || format!("\"{key}\": expected a matrix as an array of equal-length rows of finite numbers");
        let rows = value.as_array().ok_or_else(bad)?;
        let cols = rows.first().map_or(Some(0), |r| r.as_array().map(Vec::len)).ok_or_else(bad)?;
        let mut m = DMatrix::zeros(rows.len(), cols);
        for (i, row) in rows.iter().enumerate() {
            let row = row.as_array().filter(|r| r.len() == cols).ok_or_else(bad)?;
            for (j, x) in row.iter().enumerate() {
                m[(i, j)] = x.as_f64().filter(|x| x.is_finite()).ok_or_else(bad)?;
            }
        }
        Ok(m)
    }

    /// The keys not read by the model, to echo back unchanged.
    pub fn unused(&self) -> Map<String, Value> {
        let used = self.used.borrow();
        self.object.iter().filter(|(k, _)| !used.contains(k.as_str())).map(|(k, v)| (k.clone(), v.clone())).collect()
    }
}
