//! Atmospheric drag on each spacecraft's panels, and its torque.
//!
//! The spacecraft moves through an atmosphere that co-rotates with the Earth
//! (Vallado, 4th ed., eq. 8-29; Montenbruck & Gill §3.5.1): the relative
//! velocity is v_rel = v − ω⊕ × r (ECI), ω⊕ the nominal rate about the ITRF
//! pole ([`crate::astro::earth_orientation::EARTH_ANGULAR_VELOCITY`]; the
//! pole is the third row of the evaluation's GCRF → ITRF matrix);
//! winds are neglected. The density ([`super::atmosphere`]) is evaluated at
//! the Earth-fixed position, with the Sun's Earth-fixed position for the
//! models with a diurnal bulge. Each panel facing the flow adds
//! −½ρC_D A cos θ |v_rel|² v̂_rel ([`super::surface::Panel::drag_force`])
//! and its torque c × F about the centre of mass. A spacecraft without
//! panels feels none.

use super::atmosphere::Atmosphere;
use super::surface::Panel;
use super::{Needs, SpacecraftState, WrenchModel};
use crate::astro::earth_orientation::EARTH_ANGULAR_VELOCITY;
use nalgebra::Vector3;

/// Drag on the panels of every spacecraft (`panels[k]` for spacecraft k).
#[derive(Debug, Clone, PartialEq)]
pub struct Drag {
    atmosphere: Atmosphere,
    panels: Vec<Vec<Panel>>,
    name: String,
}

impl Drag {
    /// Drag in `atmosphere` on the panels of spacecraft 0, 1, …
    pub fn new(atmosphere: Atmosphere, panels: Vec<Vec<Panel>>) -> Self {
        let name = format!("drag: {}", atmosphere.name());
        Self { atmosphere, panels, name }
    }

    /// The density at the spacecraft, kg/m³.
    pub fn density(&self, state: &SpacecraftState) -> f64 {
        let m = &state.ephemerides.gcrf_to_itrf;
        self.atmosphere.density(
            &(m * state.position_eci),
            &(m * state.ephemerides.sun_eci),
            state.tt_seconds_past_j2000,
        )
    }

    fn needs(&self) -> Needs {
        Needs { earth: true, sun: self.atmosphere.needs_sun(), moon: false }
    }

    /// The body-axes force and torque on spacecraft `state.spacecraft`.
    pub fn wrench_body(&self, state: &SpacecraftState) -> (Vector3<f64>, Vector3<f64>) {
        let (mut force, mut torque) = (Vector3::zeros(), Vector3::zeros());
        let Some(panels) = self.panels.get(state.spacecraft).filter(|p| !p.is_empty()) else {
            return (force, torque);
        };
        let rho = self.density(state);
        let omega = EARTH_ANGULAR_VELOCITY * state.ephemerides.gcrf_to_itrf.row(2).transpose();
        if rho == 0.0 {
            return (force, torque);
        }
        let relative = state.velocity_eci - omega.cross(&state.position_eci);
        let relative_body = state.attitude.to_dcm().apply(&relative);
        for p in panels {
            let f = p.drag_force(&relative_body, rho);
            force += f;
            torque += p.centroid_body_m.cross(&f);
        }
        (force, torque)
    }
}

impl WrenchModel for Drag {
    fn name(&self) -> &str {
        &self.name
    }

    fn wrench_body(&self, state: &SpacecraftState) -> (Vector3<f64>, Vector3<f64>) {
        Drag::wrench_body(self, state)
    }

    fn needs(&self) -> Needs {
        Drag::needs(self)
    }
}
