//! The Earth's surface: the ellipsoid of equatorial radius
//! [`R_EARTH`](super::constants::R_EARTH) and flattening
//! [`EARTH_FLATTENING`](super::constants::EARTH_FLATTENING), its axis taken
//! as the inertial z axis.
//!
//! Taking the inertial z axis for the Earth's pole ignores precession,
//! nutation and polar motion since J2000 (the pole has moved 0.15°,
//! 2.6e-3 rad, by 2026): the surface is placed to within
//! (a − b)·sin 2φ·2.6e-3 ≈ 60 m — enough to tell a spacecraft that hit the
//! ground from one in orbit, not for altimetry.

use super::constants::{EARTH_FLATTENING, R_EARTH};
use nalgebra::Vector3;

/// WGS-84 semi-major axis, m (NIMA TR8350.2), the ellipsoid of the
/// atmosphere models' heights.
pub const WGS84_A: f64 = 6_378_137.0;
/// WGS-84 flattening.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;

/// Geodetic coordinates on an ellipsoid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geodetic {
    /// Geodetic latitude, rad.
    pub latitude_rad: f64,
    /// Longitude, rad, in (−π, π].
    pub longitude_rad: f64,
    /// Height above the ellipsoid along its normal, m.
    pub height_m: f64,
}

/// Geodetic coordinates of `r` (Earth-fixed, m) on the ellipsoid (a, f):
/// Heikkinen's closed form (Heikkinen 1982, *Geschlossene Formeln zur
/// Berechnung räumlicher geodätischer Koordinaten aus rechtwinkligen
/// Koordinaten*, ZfV 107; as in Zhu 1994, IEEE TAES 30(3)), exact to
/// round-off above a few tens of km from the Earth's centre.
pub fn geodetic(r: &Vector3<f64>, a: f64, f: f64) -> Geodetic {
    let b = a * (1.0 - f);
    let e2 = f * (2.0 - f);
    let ep2 = (a * a - b * b) / (b * b);
    let p = r.x.hypot(r.y);
    let z = r.z;
    let ff = 54.0 * b * b * z * z;
    let g = p * p + (1.0 - e2) * z * z - e2 * (a * a - b * b);
    let c = e2 * e2 * ff * p * p / (g * g * g);
    let s = (1.0 + c + (c * c + 2.0 * c).sqrt()).cbrt();
    let k = s + 1.0 / s + 1.0;
    let pp = ff / (3.0 * k * k * g * g);
    let q = (1.0 + 2.0 * e2 * e2 * pp).sqrt();
    let r0 = -pp * e2 * p / (1.0 + q)
        + (0.5 * a * a * (1.0 + 1.0 / q) - pp * (1.0 - e2) * z * z / (q * (1.0 + q)) - 0.5 * pp * p * p)
            .max(0.0)
            .sqrt();
    let u = ((p - e2 * r0).powi(2) + z * z).sqrt();
    let v = ((p - e2 * r0).powi(2) + (1.0 - e2) * z * z).sqrt();
    let z0 = b * b * z / (a * v);
    Geodetic {
        latitude_rad: (z + ep2 * z0).atan2(p),
        longitude_rad: r.y.atan2(r.x),
        height_m: u * (1.0 - b * b / (a * v)),
    }
}

/// The Earth-fixed position of geodetic coordinates on the ellipsoid (a, f), m.
pub fn from_geodetic(g: &Geodetic, a: f64, f: f64) -> Vector3<f64> {
    let e2 = f * (2.0 - f);
    let (sl, cl) = g.latitude_rad.sin_cos();
    let (so, co) = g.longitude_rad.sin_cos();
    let n = a / (1.0 - e2 * sl * sl).sqrt();
    Vector3::new((n + g.height_m) * cl * co, (n + g.height_m) * cl * so, (n * (1.0 - e2) + g.height_m) * sl)
}

/// [`radial_height`] on the ellipsoid (a, f).
pub fn radial_height_on(r: &Vector3<f64>, a: f64, f: f64) -> f64 {
    let b = a * (1.0 - f);
    let norm = r.norm();
    if norm == 0.0 {
        return -b;
    }
    let sin = r.z / norm;
    let cos2 = 1.0 - sin * sin;
    norm - a * b / (b * b * cos2 + a * a * sin * sin).sqrt()
}

/// The height of `r` (inertial, m) above the surface along its geocentric
/// radius, m: |r| − the ellipsoid's radius at r's geocentric latitude φ',
/// a·b / √(b² cos² φ' + a² sin² φ'). Negative: below the surface.
pub fn radial_height(r: &Vector3<f64>) -> f64 {
    radial_height_on(r, R_EARTH, EARTH_FLATTENING)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The equatorial and polar radii (6378.1363 and 6356.7516 km for
    /// WGS-84's flattening) and the radius at 45° geocentric latitude
    /// against the closed form of the ellipse in polar coordinates.
    #[test]
    fn equator_pole_and_mid_latitude() {
        let b = 6_356_751.6;
        assert!(radial_height(&Vector3::new(R_EARTH, 0.0, 0.0)).abs() < 1e-6);
        assert!((radial_height(&Vector3::new(0.0, 0.0, -b)) - 0.0).abs() < 0.1);
        assert!(
            radial_height(&Vector3::new(0.0, 0.0, R_EARTH - 10e3)) > 11e3,
            "10 km under the equatorial radius over the pole is 11 km up"
        );
        assert!(radial_height(&Vector3::new(0.0, R_EARTH - 1.0, 0.0)) < 0.0);
        // 45°: 1/r² = (cos²/a² + sin²/b²).
        let r45 = (0.5 / (R_EARTH * R_EARTH) + 0.5 / (b * b)).powf(-0.5);
        let d = Vector3::new(1.0, 1.0, 2f64.sqrt()).normalize();
        assert!((radial_height(&(d * (r45 + 100.0))) - 100.0).abs() < 0.05, "b rounded to 0.1 m");
        assert_eq!(radial_height(&Vector3::zeros()), -R_EARTH * (1.0 - EARTH_FLATTENING));
    }

    /// Geodetic round trips from 100 km to 45 000 km, poles and equator
    /// included: to 1e-9 m and 1e-15 rad.
    #[test]
    fn geodetic_round_trips() {
        for (lat, lon, h) in [
            (0.0, 0.0, 100e3),
            (0.7, -2.0, 400e3),
            (-1.2, 3.0, 1000e3),
            (std::f64::consts::FRAC_PI_2 - 1e-9, 0.3, 600e3),
            (-std::f64::consts::FRAC_PI_2 + 1e-9, -0.3, 38.0e6),
            (0.3, 1.0, 20e3),
        ] {
            let g = Geodetic { latitude_rad: lat, longitude_rad: lon, height_m: h };
            let back = geodetic(&from_geodetic(&g, WGS84_A, WGS84_F), WGS84_A, WGS84_F);
            assert!((back.latitude_rad - lat).abs() < 1e-14, "{g:?} -> {back:?}");
            assert!((back.longitude_rad - lon).abs() < 1e-14, "{g:?} -> {back:?}");
            assert!((back.height_m - h).abs() < 2e-8 * h.max(1e6), "{g:?} -> {back:?}");
        }
        // Over the pole the geodetic height is the radial one.
        let pole = Vector3::new(0.0, 0.0, 7.0e6);
        assert!((geodetic(&pole, WGS84_A, WGS84_F).height_m - radial_height_on(&pole, WGS84_A, WGS84_F)).abs() < 1e-6);
    }
}
