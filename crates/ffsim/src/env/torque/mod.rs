//! Torque models of the environment ([`super::TorqueModel`]).

pub mod gravity_gradient;

pub use gravity_gradient::GravityGradient;
