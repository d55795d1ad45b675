//! Earth gravity: point mass, zonal harmonics J2..J6 in closed form, and the
//! full fully-normalised spherical-harmonic field ([`harmonics`]) of a
//! shipped model ([`gfc::ShippedField`]: EGM96 to 120, JGM-3 to 70).
//!
//! The non-central part is evaluated in Earth-fixed axes. An Earth-fixed
//! field rotates the position GCRF → ITRF with the state's
//! [`Ephemerides::gcrf_to_itrf`] (the Earth's orientation at the
//! evaluation's own time: every integrator stage), and the acceleration
//! back; otherwise the Earth-fixed axes are taken as the ECI axes (zonal
//! fields only: the spin axis along ECI z, precession–nutation neglected),
//! which is what a zonal run without `[environment.earth_rotation]` assumes.

pub mod gfc;
pub mod harmonics;
mod point_mass;
mod zonal;

pub use point_mass::{point_mass_acceleration, point_mass_differential_acceleration};
pub use zonal::{zonal_acceleration, zonal_potential, EGM96_ZONALS, MAX_ZONAL_DEGREE};

use super::{Ephemerides, ForceModel, Needs, SpacecraftState};
use gfc::ShippedField;
use harmonics::{HarmonicField, TruncationError};
use nalgebra::Vector3;

/// The part of the field beyond μ/r².
#[derive(Debug, Clone, PartialEq)]
enum NonCentral {
    None,
    /// `zonals[k]` is J_{k+2}.
    Zonal(Vec<f64>),
    Harmonic(Box<HarmonicField>),
}

/// Central gravity plus zonal or spherical harmonics.
#[derive(Debug, Clone, PartialEq)]
pub struct Gravity {
    mu: f64,
    radius: f64,
    non_central: NonCentral,
    /// Rotating with the Earth (else Earth-fixed axes = ECI axes).
    earth_fixed: bool,
    name: String,
}

impl Gravity {
    /// Point-mass gravity with parameter `mu` (m³/s²).
    pub fn point_mass(mu: f64) -> Self {
        Self { mu, radius: 1.0, non_central: NonCentral::None, earth_fixed: false, name: "gravity: point mass".into() }
    }

    /// Point mass plus zonal terms J2..J`degree` (2 ≤ degree ≤ 6) with the
    /// EGM96 coefficients, μ and radius of [`crate::astro::constants`].
    pub fn egm96_zonal(degree: usize) -> Option<Self> {
        (2..=MAX_ZONAL_DEGREE).contains(&degree).then(|| Self {
            mu: crate::astro::constants::GM_EARTH,
            radius: crate::astro::constants::R_EARTH,
            non_central: NonCentral::Zonal(EGM96_ZONALS[..degree - 1].to_vec()),
            earth_fixed: false,
            name: if degree == 2 { "gravity: J2".into() } else { format!("gravity: zonal J2..J{degree}") },
        })
    }

    /// Custom zonal field: `zonals[k]` = J_{k+2} (unnormalised), reference radius in m.
    pub fn zonal(mu: f64, radius: f64, zonals: Vec<f64>) -> Self {
        let degree = zonals.len() + 1;
        Self {
            mu,
            radius,
            non_central: NonCentral::Zonal(zonals),
            earth_fixed: false,
            name: format!("gravity: zonal J2..J{degree}"),
        }
    }

    /// A shipped spherical-harmonic field truncated to `degree` × `order`,
    /// rotating with the Earth. Its μ and radius are the field's.
    pub fn spherical_harmonics(field: ShippedField, degree: usize, order: usize) -> Result<Self, TruncationError> {
        let harmonic = HarmonicField::new(field.coefficients(), degree, order)?;
        Ok(Self {
            mu: harmonic.gm(),
            radius: harmonic.radius(),
            non_central: NonCentral::Harmonic(Box::new(harmonic)),
            earth_fixed: true,
            name: format!("gravity: {} {degree}×{order}", field.key().to_uppercase()),
        })
    }

    /// The same field with its Earth-fixed axes rotating with the Earth.
    pub fn rotating(mut self) -> Self {
        self.earth_fixed = true;
        self
    }

    /// Gravitational parameter, m³/s².
    pub fn mu(&self) -> f64 {
        self.mu
    }

    /// Acceleration at `position_eci` (m) with the Earth oriented as in `ephemerides`, m/s².
    pub fn acceleration_at(&self, position_eci: &Vector3<f64>, ephemerides: &Ephemerides) -> Vector3<f64> {
        point_mass_acceleration(self.mu, position_eci) + self.non_central_at(position_eci, ephemerides)
    }

    fn non_central_at(&self, position_eci: &Vector3<f64>, ephemerides: &Ephemerides) -> Vector3<f64> {
        let in_earth_axes = |p: &Vector3<f64>| match &self.non_central {
            NonCentral::None => Vector3::zeros(),
            NonCentral::Zonal(zonals) => zonal_acceleration(self.mu, self.radius, zonals, p),
            NonCentral::Harmonic(field) => field.acceleration(p),
        };
        if self.earth_fixed && !matches!(self.non_central, NonCentral::None) {
            let m = &ephemerides.gcrf_to_itrf;
            m.transpose() * in_earth_axes(&(m * position_eci))
        } else {
            in_earth_axes(position_eci)
        }
    }
}

impl ForceModel for Gravity {
    fn name(&self) -> &str {
        &self.name
    }

    fn acceleration_eci(&self, state: &SpacecraftState) -> Vector3<f64> {
        self.acceleration_at(&state.position_eci, &state.ephemerides)
    }

    fn differential_acceleration_eci(
        &self,
        chief: &SpacecraftState,
        deputy: &SpacecraftState,
        relative_position_eci: &Vector3<f64>,
    ) -> Vector3<f64> {
        point_mass_differential_acceleration(self.mu, &chief.position_eci, relative_position_eci)
            + self.differential_perturbation_eci(chief, deputy, relative_position_eci)
    }

    fn needs(&self) -> Needs {
        Needs { earth: self.earth_fixed, ..Needs::default() }
    }

    fn differential_perturbation_eci(
        &self,
        chief: &SpacecraftState,
        deputy: &SpacecraftState,
        _relative_position_eci: &Vector3<f64>,
    ) -> Vector3<f64> {
        self.non_central_at(&deputy.position_eci, &deputy.ephemerides)
            - self.non_central_at(&chief.position_eci, &chief.ephemerides)
    }
}
