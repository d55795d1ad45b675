//! A low-precision analytic Sun: the geocentric direction (and distance) of
//! the Sun in the mean equator and equinox of J2000 (≈ GCRF), from the mean
//! anomaly series of Montenbruck & Gill, *Satellite Orbits* (2000), §3.3.2:
//!
//! ```text
//! T = (JD_TT − 2451545)/36525,  M = 357.5256° + 35999.049° T
//! λ = ϖ + M + 6892″ sin M + 72″ sin 2M,   ϖ = 282.9400° + 0.3225° T
//!                                            (ecliptic longitude, β = 0)
//! r = (149.619 − 2.499 cos M − 0.021 cos 2M)·10⁶ km
//! r_eq = r (cos λ, sin λ cos ε, sin λ sin ε),  ε = 23.43929111°
//! ```
//!
//! The perigee longitude ϖ is held fixed in Montenbruck & Gill; its advance
//! in the J2000 frame, 0.3225°/century (Simon et al. 1994, *A&A* 282, the
//! sidereal rate of the Earth's perihelion), is added here: without it the
//! direction drifts by 0.16° over 50 years.
//!
//! The series describes the Sun about the Earth–Moon barycentre; the
//! Earth is 4 700 km from it, toward the Moon, so the geocentric Sun is
//! the series plus r_Moon/(1 + μ_E/μ_M) (μ_E/μ_M = 81.3005690699, DE421's
//! EMRAT; up to 6″ of direction), with the Moon of [`super::moon`].
//!
//! Checked against JPL DE421 (the geometric geocentric Sun) over 2000–2049:
//! within 30″ in direction (observed 26.5″; 31.8″ without the barycentre
//! term), `docs/validation.md`.

use super::ecliptic::to_equator;
use super::moon::moon_position;
use nalgebra::Vector3;

/// The Earth-to-Moon mass ratio (DE421's EMRAT).
const EARTH_MOON_MASS_RATIO: f64 = 81.300_569_069_9;

/// The geocentric Sun position at `tt_seconds_past_j2000`, m, J2000 axes.
pub fn sun_position(tt_seconds_past_j2000: f64) -> Vector3<f64> {
    let t = tt_seconds_past_j2000 / (86_400.0 * 36_525.0);
    let deg = std::f64::consts::PI / 180.0;
    let arcsec = deg / 3600.0;
    let m = (357.5256 + 35_999.049 * t) * deg;
    let perigee = (282.94 + 0.3225 * t) * deg;
    let lambda = perigee + m + 6892.0 * arcsec * m.sin() + 72.0 * arcsec * (2.0 * m).sin();
    let r = (149.619 - 2.499 * m.cos() - 0.021 * (2.0 * m).cos()) * 1e9;
    let (s, c) = lambda.sin_cos();
    let from_barycentre = to_equator(&Vector3::new(r * c, r * s, 0.0));
    from_barycentre + moon_position(tt_seconds_past_j2000) / (1.0 + EARTH_MOON_MASS_RATIO)
}

/// The unit vector from the Earth's centre to the Sun, J2000 axes.
pub fn sun_direction(tt_seconds_past_j2000: f64) -> Vector3<f64> {
    sun_position(tt_seconds_past_j2000).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Deserialize)]
    struct Fixture {
        cases: Vec<Case>,
    }

    #[derive(Deserialize)]
    struct Case {
        tt_seconds_past_j2000: f64,
        direction: [f64; 3],
        distance_km: f64,
    }

    /// Against DE421 (tools/reference/gen_sun.py), 60 epochs 2000–2049:
    /// direction within 30″ (issue #12; observed 26.5″, Montenbruck & Gill
    /// quote about 1′ for the series), distance within 0.1 %.
    #[test]
    fn matches_de421() {
        let text = include_str!("../../tests/data/sun_directions.json");
        let fixture: Fixture = serde_json::from_str(text).unwrap();
        let mut worst = 0.0f64;
        for c in &fixture.cases {
            let got = sun_position(c.tt_seconds_past_j2000);
            let want = Vector3::from(c.direction);
            let angle = got.normalize().cross(&want).norm().atan2(got.normalize().dot(&want));
            worst = worst.max(angle);
            assert!((got.norm() / 1e3 - c.distance_km).abs() < 1e-3 * c.distance_km);
        }
        assert!(worst.to_degrees() * 3600.0 < 30.0, "worst direction error {:.1}″", worst.to_degrees() * 3600.0);
    }
}
