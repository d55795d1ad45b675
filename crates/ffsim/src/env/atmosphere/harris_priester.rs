//! The Harris–Priester atmosphere with the diurnal bulge.
//!
//! Montenbruck & Gill, *Satellite Orbits* (2000), §3.5.2, eqs. (3.99)–(3.104)
//! and Table 3.8 (mean solar activity, 100–1000 km): between tabulated
//! heights h_i the minimum and maximum densities are interpolated
//! exponentially, and
//!
//! ```text
//! ρ = ρ_min + (ρ_max − ρ_min) cosⁿ(ψ/2),   cos ψ = r̂·ê_b
//! ```
//!
//! with ê_b the apex of the diurnal bulge, the Sun's direction turned 30° east
//! about the Earth's axis (the density lags the Sun by two hours of local
//! time). n is 2 for low-inclination and 6 for polar orbits.
//!
//! The height is |r| minus the WGS-84 ellipsoid's radius at r's geocentric
//! latitude, as Orekit's `HarrisPriester` computes it (the reference of the
//! tests; it differs from the geodetic height by up to 5 m, 1e-4 in density).
//! Below 100 km and above 1000 km the first and last bands are extrapolated,
//! as Orekit does above the table (it refuses below).

use crate::astro::ellipsoid::{radial_height_on, WGS84_A, WGS84_F};
use nalgebra::Vector3;

/// Table 3.8: height (km), ρ_min, ρ_max (kg/m³).
const TABLE: [[f64; 3]; 50] = [
    [100.0, 4.974e-07, 4.974e-07],
    [120.0, 2.49e-08, 2.49e-08],
    [130.0, 8.377e-09, 8.71e-09],
    [140.0, 3.899e-09, 4.059e-09],
    [150.0, 2.122e-09, 2.215e-09],
    [160.0, 1.263e-09, 1.344e-09],
    [170.0, 8.008e-10, 8.758e-10],
    [180.0, 5.283e-10, 6.01e-10],
    [190.0, 3.617e-10, 4.297e-10],
    [200.0, 2.557e-10, 3.162e-10],
    [210.0, 1.839e-10, 2.396e-10],
    [220.0, 1.341e-10, 1.853e-10],
    [230.0, 9.949e-11, 1.455e-10],
    [240.0, 7.488e-11, 1.157e-10],
    [250.0, 5.709e-11, 9.308e-11],
    [260.0, 4.403e-11, 7.555e-11],
    [270.0, 3.43e-11, 6.182e-11],
    [280.0, 2.697e-11, 5.095e-11],
    [290.0, 2.139e-11, 4.226e-11],
    [300.0, 1.708e-11, 3.526e-11],
    [320.0, 1.099e-11, 2.511e-11],
    [340.0, 7.214e-12, 1.819e-11],
    [360.0, 4.824e-12, 1.337e-11],
    [380.0, 3.274e-12, 9.955e-12],
    [400.0, 2.249e-12, 7.492e-12],
    [420.0, 1.558e-12, 5.684e-12],
    [440.0, 1.091e-12, 4.355e-12],
    [460.0, 7.701e-13, 3.362e-12],
    [480.0, 5.474e-13, 2.612e-12],
    [500.0, 3.916e-13, 2.042e-12],
    [520.0, 2.819e-13, 1.605e-12],
    [540.0, 2.042e-13, 1.267e-12],
    [560.0, 1.488e-13, 1.005e-12],
    [580.0, 1.092e-13, 7.997e-13],
    [600.0, 8.07e-14, 6.39e-13],
    [620.0, 6.012e-14, 5.123e-13],
    [640.0, 4.519e-14, 4.121e-13],
    [660.0, 3.43e-14, 3.325e-13],
    [680.0, 2.632e-14, 2.691e-13],
    [700.0, 2.043e-14, 2.185e-13],
    [720.0, 1.607e-14, 1.779e-13],
    [740.0, 1.281e-14, 1.452e-13],
    [760.0, 1.036e-14, 1.19e-13],
    [780.0, 8.496e-15, 9.776e-14],
    [800.0, 7.069e-15, 8.059e-14],
    [840.0, 4.68e-15, 5.741e-14],
    [880.0, 3.2e-15, 4.21e-14],
    [920.0, 2.21e-15, 3.13e-14],
    [960.0, 1.56e-15, 2.36e-14],
    [1000.0, 1.15e-15, 1.81e-14],
];

/// The lag of the bulge apex behind the Sun, rad.
const LAG: f64 = 30.0 * std::f64::consts::PI / 180.0;

/// Density at `position` (Earth-fixed, m) with the Sun at `sun` (Earth-fixed,
/// m), cosine exponent `n`, kg/m³.
pub fn density(position: &Vector3<f64>, sun: &Vector3<f64>, n: f64) -> f64 {
    let h = radial_height_on(position, WGS84_A, WGS84_F) / 1000.0;
    let i = TABLE.partition_point(|row| row[0] <= h).clamp(1, TABLE.len() - 1) - 1;
    let (lo, hi) = (TABLE[i], TABLE[i + 1]);
    let fraction = (lo[0] - h) / (lo[0] - hi[0]);
    let rho_min = lo[1] * (hi[1] / lo[1]).powf(fraction);
    let rho_max = lo[2] * (hi[2] / lo[2]).powf(fraction);
    let (s, c) = LAG.sin_cos();
    let bulge = Vector3::new(c * sun.x - s * sun.y, s * sun.x + c * sun.y, sun.z).normalize();
    let cos_half_squared = 0.5 + 0.5 * position.normalize().dot(&bulge);
    rho_min + (rho_max - rho_min) * cos_half_squared.max(0.0).powf(n / 2.0)
}
