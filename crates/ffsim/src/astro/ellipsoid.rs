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

/// The height of `r` (inertial, m) above the surface along its geocentric
/// radius, m: |r| − the ellipsoid's radius at r's geocentric latitude φ',
/// a·b / √(b² cos² φ' + a² sin² φ'). Negative: below the surface.
pub fn radial_height(r: &Vector3<f64>) -> f64 {
    let a = R_EARTH;
    let b = a * (1.0 - EARTH_FLATTENING);
    let norm = r.norm();
    if norm == 0.0 {
        return -b;
    }
    let sin = r.z / norm;
    let cos2 = 1.0 - sin * sin;
    norm - a * b / (b * b * cos2 + a * a * sin * sin).sqrt()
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
}
