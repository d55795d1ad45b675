//! Torque models of the environment ([`super::TorqueModel`]).

pub mod gravity_gradient;
pub mod magnetic;

pub use gravity_gradient::GravityGradient;
pub use magnetic::MagneticTorque;
