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

use crate::env::gravity::harmonics::HarmonicField;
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
                Ok(dipole_field(&Vector3::new(g11, h11, g10), position))
            }
        }
    }
}

/// A geomagnetic field with its coefficients held at one epoch (the truth's:
/// a run freezes IGRF's secular variation at its middle; the field changes
/// by up to about 150 nT a year at the surface, 0.4 nT a day, so a run of d
/// days is off by at most about 0.2·d nT in a field of 20 000–60 000 nT
/// (measured 2.7 nT ten days out in LEO); one evaluation per call instead of
/// the two of a blend).
#[derive(Debug, Clone, PartialEq)]
pub struct HeldField {
    model: MagneticModel,
    /// IGRF-14's potential (nT·m).
    potential: Option<HarmonicField>,
    /// The dipole moment (g₁¹, h₁¹, g₁⁰), nT.
    dipole: Vector3<f64>,
}

impl HeldField {
    /// `model` with its coefficients at `tt_s` (TT seconds past J2000).
    pub fn at(model: MagneticModel, tt_s: f64) -> Result<Self, OutsideIgrf> {
        let igrf = Igrf::shipped();
        let [g10, g11, h11] = igrf.dipole_coefficients(tt_s)?;
        let potential = match model {
            MagneticModel::Igrf14 => Some(igrf.potential_at(tt_s)?),
            MagneticModel::Dipole => None,
        };
        Ok(Self { model, potential, dipole: Vector3::new(g11, h11, g10) })
    }

    /// Which model.
    pub fn model(&self) -> MagneticModel {
        self.model
    }

    /// B at `position` (Earth-fixed, m), Earth-fixed components, tesla.
    pub fn field_ecef(&self, position: &Vector3<f64>) -> Vector3<f64> {
        match &self.potential {
            Some(v) => -v.acceleration(position) * 1e-9,
            None => dipole_field(&self.dipole, position),
        }
    }
}

/// The dipole field of moment `m` = (g₁¹, h₁¹, g₁⁰) nT at `position`, tesla.
fn dipole_field(m: &Vector3<f64>, position: &Vector3<f64>) -> Vector3<f64> {
    let r = position.norm();
    let u = position / r;
    let scale = (IGRF_RADIUS_M / r).powi(3) * 1e-9;
    scale * (3.0 * m.dot(&u) * u - m)
}

#[cfg(test)]
mod tests;
