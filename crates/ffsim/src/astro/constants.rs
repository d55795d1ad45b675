//! Physical constants (SI).

/// Earth's gravitational parameter of EGM96 (Lemoine et al. 1998), m³/s².
pub const GM_EARTH: f64 = 3.986_004_415e14;

/// Earth's equatorial radius of EGM96, m.
pub const R_EARTH: f64 = 6_378_136.3;

/// Standard gravity for specific impulse, m/s² (CGPM 1901).
pub const G0: f64 = 9.806_65;

/// Earth's flattening of the WGS-84 ellipsoid (NIMA TR8350.2, 2000), used
/// with [`R_EARTH`] for the surface.
pub const EARTH_FLATTENING: f64 = 1.0 / 298.257_223_563;
