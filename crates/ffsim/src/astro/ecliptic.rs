//! The mean ecliptic of J2000 and the mean equator of J2000 (≈ GCRF): the
//! ecliptic frame is the equatorial one turned about x by the obliquity
//! ε = 23.43929111° (IAU 1976, at J2000; Montenbruck & Gill 2000, eq. 3.40),
//! so `r_eq = R_x(−ε) r_ecl`.

use nalgebra::Vector3;

/// Obliquity of the ecliptic at J2000, rad.
pub const OBLIQUITY_J2000_RAD: f64 = 23.439_291_11 * std::f64::consts::PI / 180.0;

/// `ecliptic` (J2000 ecliptic axes) in J2000 equatorial axes.
pub fn to_equator(ecliptic: &Vector3<f64>) -> Vector3<f64> {
    let (s, c) = OBLIQUITY_J2000_RAD.sin_cos();
    Vector3::new(ecliptic.x, c * ecliptic.y - s * ecliptic.z, s * ecliptic.y + c * ecliptic.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ecliptic pole is 23.44° from the equator's, toward −y; the
    /// equinox (x) is common.
    #[test]
    fn the_ecliptic_pole_is_tilted_by_the_obliquity() {
        let pole = to_equator(&Vector3::z());
        assert!(
            (pole.z - OBLIQUITY_J2000_RAD.cos()).abs() < 1e-16 && (pole.y + OBLIQUITY_J2000_RAD.sin()).abs() < 1e-16
        );
        assert_eq!(to_equator(&Vector3::x()), Vector3::x());
    }
}
