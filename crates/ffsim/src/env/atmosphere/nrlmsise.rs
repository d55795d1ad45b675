//! NRLMSISE-00 (Picone, Hedin, Drob & Aikin 2002, JGR 107(A12), 1468)
//! through the `nrlmsise00` crate (a Rust port of Brodowski's C version of
//! the reference code, MIT; bit-identical to it on the tests' 60 cases).
//!
//! Inputs as the model defines them: the UTC day of year and seconds of the
//! day, the geodetic latitude, longitude and height on WGS-84, the local
//! solar time `seconds/3600 + longitude/15` h, F10.7 of the previous day,
//! the centred 81-day mean, and the daily Ap (switch 9 = 1; every other
//! switch on). The density is `gtd7d`'s total mass density, anomalous oxygen
//! included (the one for drag).
//!
//! The run's UTC clock is counted from its epoch in SI seconds: a leap
//! second inside a run shifts the model's time of day by that second.

use super::space_weather::{civil_from_mjd, mjd_from_civil, OutsideSpaceWeather, SpaceWeather, SpaceWeatherTable};
use crate::astro::ellipsoid::{geodetic, WGS84_A, WGS84_F};
use nalgebra::Vector3;
use nrlmsise00::{Input, MagneticActivity, Model};
use std::sync::OnceLock;

/// Where the activity comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Weather {
    /// The same every day.
    Constant(SpaceWeather),
    /// The shipped daily table.
    Table,
}

/// A UTC calendar clock from a run's start: day of year and seconds of day.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UtcClock {
    /// TT seconds past J2000 of the start.
    start_tt_s: f64,
    /// UTC MJD (days) and seconds of day at the start.
    start_mjd: i64,
    start_seconds: f64,
}

impl UtcClock {
    /// The clock of a run starting at `epoch`.
    pub fn starting(epoch: &hifitime::Epoch) -> Self {
        let (y, mo, d, h, mi, s, ns) = epoch.to_gregorian(hifitime::TimeScale::UTC);
        let mjd = mjd_from_civil(i64::from(y), i64::from(mo), i64::from(d));
        Self {
            start_tt_s: crate::astro::time::tt_seconds_past_j2000(epoch),
            start_mjd: mjd,
            start_seconds: f64::from(h) * 3600.0 + f64::from(mi) * 60.0 + f64::from(s) + f64::from(ns) * 1e-9,
        }
    }

    /// (UTC MJD, day of year, seconds of day) at `tt_s`.
    pub fn at(&self, tt_s: f64) -> (i64, i32, f64) {
        let total = self.start_seconds + (tt_s - self.start_tt_s);
        let days = (total / 86_400.0).floor();
        let mjd = self.start_mjd + days as i64;
        (mjd, day_of_year(mjd), total - days * 86_400.0)
    }
}

/// Day of the year (1 = 1 January) of an MJD.
fn day_of_year(mjd: i64) -> i32 {
    let (year, _, _) = civil_from_mjd(mjd);
    (mjd - mjd_from_civil(year, 1, 1) + 1) as i32
}

fn model() -> &'static Model {
    static MODEL: OnceLock<Model> = OnceLock::new();
    MODEL.get_or_init(Model::new)
}

/// Total mass density, kg/m³, at geodetic `latitude`, `longitude` (rad) and
/// `altitude` (m) on UTC day of year `doy` at `seconds` of the day.
pub fn density_at(doy: i32, seconds: f64, latitude: f64, longitude: f64, altitude: f64, weather: &SpaceWeather) -> f64 {
    let lon_deg = longitude.to_degrees();
    let input = Input {
        day_of_year: doy,
        seconds_of_day: seconds,
        altitude_km: altitude / 1000.0,
        latitude_deg: latitude.to_degrees(),
        longitude_deg: lon_deg,
        local_solar_time_h: seconds / 3600.0 + lon_deg / 15.0,
        f107_average: weather.f107a,
        f107: weather.f107,
        magnetic: MagneticActivity::Daily { ap: weather.ap },
    };
    model().gtd7d(&input).total_mass
}

/// The activity on UTC day `mjd`.
pub fn weather_on(weather: &Weather, mjd: i64) -> Result<SpaceWeather, OutsideSpaceWeather> {
    match weather {
        Weather::Constant(w) => Ok(*w),
        Weather::Table => SpaceWeatherTable::shipped().day(mjd),
    }
}

/// Density at `position` (Earth-fixed, m) at `tt_s`, kg/m³ (zero on a day
/// the table lacks, which the scenario checks refuse before a run).
pub fn density(position: &Vector3<f64>, tt_s: f64, weather: &Weather, clock: &UtcClock) -> f64 {
    let (mjd, doy, seconds) = clock.at(tt_s);
    let Ok(w) = weather_on(weather, mjd) else { return 0.0 };
    let g = geodetic(position, WGS84_A, WGS84_F);
    // The model's longitude in [0, 360°), as its reference cases give it.
    let longitude = g.longitude_rad.rem_euclid(std::f64::consts::TAU);
    density_at(doy, seconds, g.latitude_rad, longitude, g.height_m, &w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_calendar_helpers_agree_with_known_dates() {
        assert_eq!(day_of_year(mjd_from_civil(2024, 12, 31)), 366);
        assert_eq!(day_of_year(mjd_from_civil(2023, 3, 1)), 60);
        assert_eq!(day_of_year(mjd_from_civil(2000, 1, 1)), 1);
        let epoch = crate::astro::time::parse_utc("2024-12-31T23:00:00").unwrap();
        let clock = UtcClock::starting(&epoch);
        let tt = crate::astro::time::tt_seconds_past_j2000(&epoch);
        assert_eq!(clock.at(tt), (mjd_from_civil(2024, 12, 31), 366, 82_800.0));
        let (mjd, doy, s) = clock.at(tt + 7200.0);
        assert_eq!((mjd, doy), (mjd_from_civil(2025, 1, 1), 1));
        assert!((s - 3600.0).abs() < 1e-6);
    }
}
