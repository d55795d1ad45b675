//! From a [`Scenario`] to the truth model and its initial state.
//!
//! - Chief: ECI state from its osculating elements with the gravity model's μ.
//! - Deputies: the Hill-frame state (ρ, ρ̇) is mapped to ECI with the chief's
//!   Hill frame at the epoch, whose rotation rate includes the out-of-plane
//!   term of the chief's actual (zonal) acceleration ([`HillFrame`]).
//! - Attitudes given against `hill` use the **chief's** Hill frame for every
//!   spacecraft (the formation frame): `[BN] = [BR][HN]` and
//!   `ω_BN = ω_BR + [BN] ω_HN`.

use super::SimError;
use crate::astro::earth_orientation::eop::EopTable;
use crate::astro::earth_orientation::{EarthOrientation, EopSource};
use crate::astro::hill::HillFrame;
use crate::astro::rotation::{Dcm, Quaternion};
use crate::dynamics::formation::{FormationDynamics, SpacecraftBody, SpacecraftTruth, STATE_SIZE};
use crate::env::drag::Drag;
use crate::env::gravity::Gravity;
use crate::env::magnetic::HeldField;
use crate::env::srp::SolarRadiationPressure;
use crate::env::third_body::{Body, ThirdBody};
use crate::env::torque::{GravityGradient, MagneticTorque};
use crate::env::{Ephemerides, ForceModel, TorqueModel};
use crate::scenario::{AttitudeReference, EopSetting, GravityModel, InitialAttitude, Scenario, Spacecraft};
use nalgebra::Vector3;
use std::sync::Arc;

/// The Earth's orientation a scenario's truth uses: as
/// `[environment.earth_rotation]` says, or with no EOP whenever an
/// Earth-fixed model (spherical harmonics, drag, magnetic) is on without it
/// (validation sets it then; a scenario edited in code may not). `None`:
/// Earth-fixed axes taken as the ECI axes, for zonal gravity alone.
pub fn earth_orientation(scenario: &Scenario) -> Result<Option<Arc<EarthOrientation>>, SimError> {
    let e = &scenario.environment;
    let needed = matches!(scenario.gravity, GravityModel::Harmonics { .. }) || e.magnetic.is_some() || e.drag.is_some();
    let Some(setting) = e.earth_rotation.or(needed.then_some(EopSetting::None)) else { return Ok(None) };
    let source = match setting {
        EopSetting::None => EopSource::ZERO,
        EopSetting::Table => EopSource::Table(EopTable::shipped()),
        EopSetting::Constant { ut1_minus_utc_s, xp_rad, yp_rad } => {
            EopSource::Constant { ut1_minus_utc_s, xp_rad, yp_rad }
        }
    };
    let start = crate::astro::time::tt_seconds_past_j2000(&scenario.epoch);
    EarthOrientation::for_run(start, scenario.duration_s, source)
        .map(|e| Some(Arc::new(e)))
        .map_err(|e| SimError::Environment { source_name: scenario.source.clone(), detail: e.to_string() })
}

/// The gravity force model a scenario asks for. (A scenario edited in code
/// after validation can hold a degree out of range: point mass plus the
/// nearest available zonal degree, 2..=6; a harmonic degree beyond the
/// field is an error.) A zonal field rotates with the Earth when the run
/// has an Earth orientation.
pub fn gravity_model(scenario: &Scenario, rotating: bool) -> Result<Gravity, SimError> {
    let zonal = |degree: usize| {
        let degree = degree.clamp(2, crate::env::gravity::MAX_ZONAL_DEGREE);
        let g = Gravity::egm96_zonal(degree).unwrap_or_else(|| Gravity::point_mass(crate::astro::constants::GM_EARTH));
        if rotating {
            g.rotating()
        } else {
            g
        }
    };
    Ok(match scenario.gravity {
        GravityModel::PointMass => Gravity::point_mass(crate::astro::constants::GM_EARTH),
        GravityModel::Zonal { degree } => zonal(degree),
        GravityModel::Harmonics { field, degree, order } => Gravity::spherical_harmonics(field, degree, order)
            .map_err(|e| SimError::Environment {
                source_name: scenario.source.clone(),
                detail: format!("gravity: {e}"),
            })?,
    })
}

/// The truth model and the flat initial state of a scenario.
pub fn build(scenario: &Scenario) -> Result<(FormationDynamics, Vec<f64>), SimError> {
    let earth = earth_orientation(scenario)?;
    let gravity = gravity_model(scenario, earth.is_some())?;
    let orbit_error = |detail: String| SimError::ChiefOrbit { source_name: scenario.source.clone(), detail };
    let (r, v) = scenario.chief.elements.to_cartesian(gravity.mu()).map_err(|e| orbit_error(e.to_string()))?;
    let epoch_tt = crate::astro::time::tt_seconds_past_j2000(&scenario.epoch);
    let ephemerides = Ephemerides::at(epoch_tt, earth.as_deref(), gravity.needs());
    let acceleration = gravity.acceleration_at(&r, &ephemerides);
    let hill = HillFrame::new(&r, &v, &acceleration, &Vector3::zeros()).ok_or_else(|| {
        orbit_error(format!("the initial state r = {r:?} m, v = {v:?} m/s has no Hill frame (r × v = 0)"))
    })?;

    let mut bodies = vec![body("chief", &scenario.chief.spacecraft)?];
    let mut truths = vec![truth(r, v, &scenario.chief.spacecraft, &scenario.chief.attitude, &hill)];
    for deputy in &scenario.deputies {
        let (dr, dv) = hill.relative_from_hill(&deputy.position_hill_m, &deputy.velocity_hill_m_s);
        bodies.push(body(&deputy.name, &deputy.spacecraft)?);
        truths.push(truth(dr, dv, &deputy.spacecraft, &deputy.attitude, &hill));
    }
    let mut y = vec![0.0; truths.len() * STATE_SIZE];
    for (index, t) in truths.iter().enumerate() {
        t.write(&mut y, index);
    }
    let mut torques: Vec<Box<dyn TorqueModel>> = Vec::new();
    if scenario.environment.gravity_gradient {
        torques.push(Box::new(GravityGradient::new(gravity.mu())));
    }
    let spacecraft: Vec<&Spacecraft> =
        std::iter::once(&scenario.chief.spacecraft).chain(scenario.deputies.iter().map(|d| &d.spacecraft)).collect();
    let panels: Vec<Vec<_>> = spacecraft.iter().map(|s| s.panels.clone()).collect();
    let srp = scenario.environment.srp.then(|| SolarRadiationPressure::new(panels.clone()));
    if let Some(model) = scenario.environment.magnetic {
        let dipoles = spacecraft.iter().map(|s| s.residual_dipole_a_m2).collect();
        let middle = epoch_tt + 0.5 * scenario.duration_s;
        let field = HeldField::at(model, middle)
            .map_err(|e| SimError::Environment { source_name: scenario.source.clone(), detail: e.to_string() })?;
        torques.push(Box::new(MagneticTorque::new(field, dipoles)));
    }
    let drag = scenario.environment.drag.map(|atmosphere| Drag::new(atmosphere, panels));

    let mut forces: Vec<Box<dyn ForceModel>> = vec![Box::new(gravity)];
    for (on, body) in [(scenario.environment.sun, Body::Sun), (scenario.environment.moon, Body::Moon)] {
        if on {
            forces.push(Box::new(ThirdBody::new(body)));
        }
    }
    let mut dynamics = FormationDynamics::new(bodies, forces, torques, epoch_tt);
    if let Some(srp) = srp {
        dynamics.add_wrench_model(Box::new(srp));
    }
    if let Some(drag) = drag {
        dynamics.add_wrench_model(Box::new(drag));
    }
    let dynamics = match earth {
        Some(earth) => dynamics.with_earth_orientation(earth),
        None => dynamics,
    };
    Ok((dynamics, y))
}

fn body(name: &str, spacecraft: &Spacecraft) -> Result<SpacecraftBody, SimError> {
    // Validated with the scenario; checked again for a scenario edited in code.
    let inertia_inverse = crate::dynamics::rigid_body::validate_inertia(&spacecraft.inertia_kg_m2)
        .map_err(|source| SimError::Spacecraft { name: name.to_string(), detail: source.to_string() })?;
    Ok(SpacecraftBody { name: name.to_string(), inertia_body: spacecraft.inertia_kg_m2, inertia_inverse })
}

fn truth(
    position: Vector3<f64>,
    velocity: Vector3<f64>,
    spacecraft: &Spacecraft,
    attitude: &InitialAttitude,
    hill: &HillFrame,
) -> SpacecraftTruth {
    let body_from_reference = attitude.mrp.to_dcm();
    let (body_from_eci, reference_rate_eci): (Dcm, Vector3<f64>) = match attitude.reference {
        AttitudeReference::Eci => (body_from_reference, Vector3::zeros()),
        AttitudeReference::Hill => (body_from_reference.then_from(&hill.hill_from_eci), hill.angular_velocity_eci()),
    };
    SpacecraftTruth {
        position,
        velocity,
        attitude: Quaternion::from_dcm(&body_from_eci).canonical(),
        angular_velocity_body: attitude.angular_velocity_body + body_from_eci.apply(&reference_rate_eci),
        mass_kg: spacecraft.mass_kg,
        propellant_kg: 0.0,
    }
}
