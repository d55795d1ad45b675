//! Atmospheric density models for drag.
//!
//! - [`exponential`]: Vallado's Table 8-4, static.
//! - [`harris_priester`]: Montenbruck & Gill's Table 3.8 with the diurnal
//!   bulge (needs the Sun).
//! - [`nrlmsise`]: NRLMSISE-00 with F10.7, its 81-day mean and Ap, constant
//!   or from the [`space_weather`] table.
//!
//! All take Earth-fixed positions; [`super::drag`] rotates into them.

pub mod exponential;
pub mod harris_priester;
pub mod nrlmsise;
pub mod space_weather;

use nalgebra::Vector3;

/// Which density model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Atmosphere {
    /// Vallado's exponential table.
    Exponential,
    /// Harris–Priester with cosine exponent n.
    HarrisPriester {
        /// The bulge's cosine exponent (2 low inclination … 6 polar).
        cosine_exponent: f64,
    },
    /// NRLMSISE-00 with this activity, on the run's UTC clock.
    Nrlmsise00 {
        /// Constant or from the table.
        weather: nrlmsise::Weather,
        /// The run's UTC calendar.
        clock: nrlmsise::UtcClock,
    },
}

impl Atmosphere {
    /// Its name in reports.
    pub fn name(&self) -> String {
        match self {
            Self::Exponential => "exponential (Vallado Table 8-4)".into(),
            Self::HarrisPriester { cosine_exponent } => format!("Harris–Priester (n = {cosine_exponent})"),
            Self::Nrlmsise00 { weather: nrlmsise::Weather::Table, .. } => "NRLMSISE-00 (space-weather table)".into(),
            Self::Nrlmsise00 { weather: nrlmsise::Weather::Constant(w), .. } => {
                format!("NRLMSISE-00 (F10.7 {}, F10.7a {}, Ap {})", w.f107, w.f107a, w.ap)
            }
        }
    }

    /// Whether it needs the Sun's position.
    pub fn needs_sun(&self) -> bool {
        matches!(self, Self::HarrisPriester { .. })
    }

    /// Density at `position` (Earth-fixed, m) at `tt_s` (TT seconds past
    /// J2000), with the Sun at `sun` (Earth-fixed, m), kg/m³.
    pub fn density(&self, position: &Vector3<f64>, sun: &Vector3<f64>, tt_s: f64) -> f64 {
        match self {
            Self::Exponential => exponential::density(position),
            Self::HarrisPriester { cosine_exponent } => harris_priester::density(position, sun, *cosine_exponent),
            Self::Nrlmsise00 { weather, clock } => nrlmsise::density(position, tt_s, weather, clock),
        }
    }
}

#[cfg(test)]
mod tests;
