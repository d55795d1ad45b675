//! Astrodynamics core: time, rotations, orbital elements, Kepler's equation,
//! two-body propagation and the Hill frame. Knows nothing of forces beyond
//! the two-body problem.

pub mod constants;
pub mod earth_orientation;
pub mod ecliptic;
pub mod elements;
pub mod ellipsoid;
pub mod hill;
pub mod kepler;
pub mod moon;
pub mod propagation;
mod root;
pub mod rotation;
pub mod sun;
pub mod time;
