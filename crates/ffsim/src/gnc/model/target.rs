//! What guidance hands to control: the target of one instant (DESIGN §6.1).
//!
//! - translation: ρ_T, ρ̇_T, ρ̈_T in the chief's Hill frame (ρ̇_T and ρ̈_T
//!   taken in the rotating frame), [`RelativeState`];
//! - attitude: the target frame T as `[HT]` (Hill components of T's axes),
//!   with T's inertial rate ω_T and its derivative ω̇_T in T axes,
//!   [`AttitudeState`] and [`TargetRates`];
//! - both together, [`TargetState`], the input of the SDC model.

use nalgebra::{Matrix3, Vector3};

/// ρ_T, ρ̇_T, ρ̈_T: Hill axes, m, m/s, m/s².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelativeState {
    pub position: Vector3<f64>,
    pub velocity: Vector3<f64>,
    pub acceleration: Vector3<f64>,
}

impl RelativeState {
    /// At rest at `position` (a hold point).
    pub fn at_rest(position: Vector3<f64>) -> Self {
        Self { position, velocity: Vector3::zeros(), acceleration: Vector3::zeros() }
    }
}

/// The target frame's motion: ω_T and ω̇_T, inertial, T axes (rad/s, rad/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetRates {
    pub omega: Vector3<f64>,
    pub omega_dot: Vector3<f64>,
}

/// `[HT]` and the rates of T.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeState {
    pub hill_from_target: Matrix3<f64>,
    pub rates: TargetRates,
}

/// The guidance target of one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetState {
    /// ρ_T, ρ̇_T, ρ̈_T: Hill axes, m, m/s, m/s² (ρ̇_T, ρ̈_T taken in the
    /// rotating frame).
    pub position: Vector3<f64>,
    pub velocity: Vector3<f64>,
    pub acceleration: Vector3<f64>,
    /// `[HT]`: Hill components of vectors given in T.
    pub hill_from_target: Matrix3<f64>,
    /// ω_T, ω̇_T: T's inertial rate and its derivative, T axes.
    pub rates: TargetRates,
}

impl TargetState {
    /// The translation and attitude targets together.
    pub fn new(translation: &RelativeState, attitude: &AttitudeState) -> Self {
        Self {
            position: translation.position,
            velocity: translation.velocity,
            acceleration: translation.acceleration,
            hill_from_target: attitude.hill_from_target,
            rates: attitude.rates,
        }
    }

    /// Whether every number is finite.
    pub fn is_finite(&self) -> bool {
        [self.position, self.velocity, self.acceleration, self.rates.omega, self.rates.omega_dot]
            .iter()
            .all(|v| v.iter().all(|x| x.is_finite()))
            && self.hill_from_target.iter().all(|x| x.is_finite())
    }

    /// The translation part.
    pub fn translation(&self) -> RelativeState {
        RelativeState { position: self.position, velocity: self.velocity, acceleration: self.acceleration }
    }
}
