//! The space environment: forces and torques acting on a spacecraft.
//!
//! Every perturbation implements one trait, [`ForceModel`] or
//! [`TorqueModel`]; the equations of motion sum them and know nothing about
//! the physics inside (the Orekit `ForceModel` pattern, CONVENTIONS.md). A
//! model also declares its own discontinuities (eclipse entry and exit, a
//! manoeuvre's edges: [`ForceModel::switching_times`], which the runner makes
//! integration boundaries, so no step straddles one) and, for a force that
//! uses propellant, its mass flow ([`ForceModel::mass_rate`]).

pub mod gravity;
pub mod shadow;
pub mod srp;
pub mod surface;
pub mod third_body;
pub mod torque;

use crate::astro::rotation::Quaternion;
use nalgebra::{Matrix3, Vector3};
use std::fmt::Debug;

/// What a model may know about one spacecraft at one instant.
#[derive(Debug, Clone, Copy)]
pub struct SpacecraftState {
    /// Which spacecraft of the formation (0 the chief, then the deputies in
    /// scenario order): for models with per-spacecraft properties (panels).
    pub spacecraft: usize,
    /// Simulation time, s since the scenario epoch.
    pub time_s: f64,
    /// TT seconds past J2000 at `time_s` (for models tied to the calendar).
    pub tt_seconds_past_j2000: f64,
    /// Position, ECI, m.
    pub position_eci: Vector3<f64>,
    /// Velocity, ECI, m/s.
    pub velocity_eci: Vector3<f64>,
    /// Attitude `[BN]` as a unit quaternion.
    pub attitude: Quaternion,
    /// ω_{B/N}, body components, rad/s.
    pub angular_velocity_body: Vector3<f64>,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Inertia about the centre of mass, body axes, kg·m².
    pub inertia_body: Matrix3<f64>,
}

/// A force per unit mass (an acceleration) acting on a spacecraft.
pub trait ForceModel: Debug + Send + Sync {
    /// Human-readable name, used in error reports ("gravity: J2").
    fn name(&self) -> &str;

    /// Acceleration on the spacecraft, ECI, m/s².
    fn acceleration_eci(&self, state: &SpacecraftState) -> Vector3<f64>;

    /// The rate of change of the spacecraft's mass this model causes, kg/s
    /// (negative when propellant is spent). Default: none.
    fn mass_rate(&self, state: &SpacecraftState) -> f64 {
        let _ = state;
        0.0
    }

    /// Push onto `out` the times in (`t0_s`, `t1_s`] (s since the epoch) at
    /// which this model's acceleration is discontinuous. Default: none.
    fn switching_times(&self, t0_s: f64, t1_s: f64, out: &mut Vec<f64>) {
        let _ = (t0_s, t1_s, out);
    }

    /// `a(deputy) − a(chief)`, ECI, m/s², with `relative_position_eci` the
    /// exact `r_deputy − r_chief` (the deputy's absolute position is rounded
    /// to the chief's magnitude). Models whose difference cancels badly (the
    /// central term of gravity) override this with an algebraically identical
    /// well-conditioned form.
    fn differential_acceleration_eci(
        &self,
        chief: &SpacecraftState,
        deputy: &SpacecraftState,
        relative_position_eci: &Vector3<f64>,
    ) -> Vector3<f64> {
        let _ = relative_position_eci;
        self.acceleration_eci(deputy) - self.acceleration_eci(chief)
    }
}

/// A torque acting on a spacecraft about its centre of mass.
pub trait TorqueModel: Debug + Send + Sync {
    /// Human-readable name, used in error reports.
    fn name(&self) -> &str;

    /// Torque, body axes, N·m.
    fn torque_body(&self, state: &SpacecraftState) -> Vector3<f64>;

    /// As [`ForceModel::switching_times`]: the torque's discontinuities in
    /// (`t0_s`, `t1_s`]. Default: none.
    fn switching_times(&self, t0_s: f64, t1_s: f64, out: &mut Vec<f64>) {
        let _ = (t0_s, t1_s, out);
    }
}
