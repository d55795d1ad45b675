//! The exponential atmosphere of Vallado's Table 8-4.
//!
//! Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed.
//! (2013), §8.6.2, eq. (8-33) and Table 8-4 (CIRA-72 below 25 km, the
//! U.S. Standard Atmosphere 1976 to 1000 km): in the band h₀ ≤ h < h₁,
//!
//! ```text
//! ρ = ρ₀ exp(−(h − h₀)/H)
//! ```
//!
//! with h the geodetic height above WGS-84. The 350 km density is 9.518e-12,
//! the value consistent with its neighbours' scale heights (the book prints
//! 9.158e-12; GMAT and pyatmos carry the corrected digit). Above 1000 km the
//! last band continues; below 0 km the first.

use crate::astro::ellipsoid::{geodetic, WGS84_A, WGS84_F};
use nalgebra::Vector3;

/// Base height (km), nominal density (kg/m³), scale height (km).
const TABLE: [[f64; 3]; 28] = [
    [0.0, 1.225, 7.249],
    [25.0, 0.03899, 6.349],
    [30.0, 0.01774, 6.682],
    [40.0, 0.003972, 7.554],
    [50.0, 0.001057, 8.382],
    [60.0, 0.0003206, 7.714],
    [70.0, 8.77e-05, 6.549],
    [80.0, 1.905e-05, 5.799],
    [90.0, 3.396e-06, 5.382],
    [100.0, 5.297e-07, 5.877],
    [110.0, 9.661e-08, 7.263],
    [120.0, 2.438e-08, 9.473],
    [130.0, 8.484e-09, 12.636],
    [140.0, 3.845e-09, 16.149],
    [150.0, 2.07e-09, 22.523],
    [180.0, 5.464e-10, 29.74],
    [200.0, 2.789e-10, 37.105],
    [250.0, 7.248e-11, 45.546],
    [300.0, 2.418e-11, 53.628],
    [350.0, 9.518e-12, 53.298],
    [400.0, 3.725e-12, 58.515],
    [450.0, 1.585e-12, 60.828],
    [500.0, 6.967e-13, 63.822],
    [600.0, 1.454e-13, 71.835],
    [700.0, 3.614e-14, 88.667],
    [800.0, 1.17e-14, 124.64],
    [900.0, 5.245e-15, 181.05],
    [1000.0, 3.019e-15, 268.0],
];

/// Density at geodetic height `altitude_m`, kg/m³.
pub fn density_at_altitude(altitude_m: f64) -> f64 {
    let h = altitude_m / 1000.0;
    let i = TABLE.partition_point(|row| row[0] <= h).max(1) - 1;
    let [h0, rho0, scale] = TABLE[i];
    rho0 * (-(h - h0) / scale).exp()
}

/// Density at `position` (Earth-fixed, m), kg/m³.
pub fn density(position: &Vector3<f64>) -> f64 {
    density_at_altitude(geodetic(position, WGS84_A, WGS84_F).height_m)
}
