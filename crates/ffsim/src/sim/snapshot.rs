//! What is recorded at an output time: the chief in ECI, the deputies in the
//! chief's Hill frame, every attitude as a short-set MRP σ_BN.

use crate::astro::hill::HillFrame;
use crate::astro::rotation::Mrp;
use crate::dynamics::formation::{FormationDynamics, SpacecraftTruth};
use crate::dynamics::integrator::DerivativeError;
use nalgebra::Vector3;

/// Attitude, rate and mass of one spacecraft.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    /// σ_BN, |σ| ≤ 1.
    pub mrp: Vector3<f64>,
    /// ω_BN, body axes, rad/s.
    pub angular_velocity_body: Vector3<f64>,
    /// kg.
    pub mass_kg: f64,
    /// Propellant spent since the epoch, kg.
    pub propellant_kg: f64,
}

/// One deputy relative to the chief, Hill frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeputySnapshot {
    /// ρ, m.
    pub position_hill: Vector3<f64>,
    /// ρ̇ (rotating-frame derivative), m/s.
    pub velocity_hill: Vector3<f64>,
    /// Attitude and rate.
    pub body: BodyState,
}

/// The formation at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// s since the epoch.
    pub time_s: f64,
    /// Chief position, ECI, m.
    pub chief_position_eci: Vector3<f64>,
    /// Chief velocity, ECI, m/s.
    pub chief_velocity_eci: Vector3<f64>,
    /// Chief attitude and rate.
    pub chief_body: BodyState,
    /// Deputies in scenario order.
    pub deputies: Vec<DeputySnapshot>,
}

fn body_state(truth: &SpacecraftTruth) -> BodyState {
    BodyState {
        mrp: *Mrp::from_quaternion(&truth.attitude).vector(),
        angular_velocity_body: truth.angular_velocity_body,
        mass_kg: truth.mass_kg,
        propellant_kg: truth.propellant_kg,
    }
}

impl Snapshot {
    /// Build from the flat truth state at time `t`. The Hill frame uses the
    /// chief's total acceleration (its rate needs the out-of-plane part).
    pub fn from_state(dynamics: &FormationDynamics, t: f64, y: &[f64]) -> Result<Self, DerivativeError> {
        let chief = SpacecraftTruth::read(y, 0);
        let acceleration = dynamics.chief_acceleration(t, y)?;
        let hill =
            HillFrame::new(&chief.position, &chief.velocity, &acceleration, &Vector3::zeros()).ok_or_else(|| {
                DerivativeError {
                    model: "Hill frame".into(),
                    t,
                    detail: "chief position and velocity are parallel".into(),
                }
            })?;
        let deputies = (1..dynamics.spacecraft_count())
            .map(|index| {
                let own = SpacecraftTruth::read(y, index);
                let (rho, rho_dot) = hill.relative_to_hill(&own.position, &own.velocity);
                DeputySnapshot { position_hill: rho, velocity_hill: rho_dot, body: body_state(&own) }
            })
            .collect();
        Ok(Self {
            time_s: t,
            chief_position_eci: chief.position,
            chief_velocity_eci: chief.velocity,
            chief_body: body_state(&chief),
            deputies,
        })
    }
}
