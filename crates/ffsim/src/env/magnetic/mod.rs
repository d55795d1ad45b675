//! The geomagnetic field: IGRF-14 or its tilted dipole.
//!
//! Both give B in Earth-fixed axes from an Earth-fixed position; the
//! magnetic torque ([`crate::env::torque::magnetic`]) rotates it into the
//! body. The tilted dipole is IGRF's degree-1 part at the same date
//! (Wertz, *Spacecraft Attitude Determination and Control*, 1978, App. H):
//!
//! ```text
//! B = a³ [3 (m·r̂) r̂ − m] / r³,   m = (g₁¹, h₁¹, g₁⁰)   (nT, Earth-fixed)
//! ```
//!
//! (the moment points south, g₁⁰ ≈ −29 400 nT).

pub mod igrf;

use igrf::{Igrf, OutsideIgrf, IGRF_RADIUS_M};
use nalgebra::Vector3;

/// Which geomagnetic field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MagneticModel {
    /// IGRF-14 to degree 13 with its secular variation.
    Igrf14,
    /// The tilted dipole of IGRF-14 at the same date.
    Dipole,
}

impl MagneticModel {
    /// Scenario / eval key.
    pub fn key(self) -> &'static str {
        match self {
            Self::Igrf14 => "igrf14",
            Self::Dipole => "dipole",
        }
    }

    /// The model of a key.
    pub fn from_key(key: &str) -> Option<Self> {
        match key {
            "igrf14" => Some(Self::Igrf14),
            "dipole" => Some(Self::Dipole),
            _ => None,
        }
    }

    /// B at `position` (Earth-fixed, m) and `tt_s` (TT seconds past J2000),
    /// Earth-fixed components, tesla.
    pub fn field_ecef(self, position: &Vector3<f64>, tt_s: f64) -> Result<Vector3<f64>, OutsideIgrf> {
        let igrf = Igrf::shipped();
        match self {
            Self::Igrf14 => igrf.field_ecef(position, tt_s),
            Self::Dipole => {
                let [g10, g11, h11] = igrf.dipole_coefficients(tt_s)?;
                let m = Vector3::new(g11, h11, g10);
                let r = position.norm();
                let u = position / r;
                let scale = (IGRF_RADIUS_M / r).powi(3) * 1e-9;
                Ok(scale * (3.0 * m.dot(&u) * u - m))
            }
        }
    }
}

#[cfg(test)]
mod tests;
