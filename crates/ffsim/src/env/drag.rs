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
use super::surface::{wrench, Panel};
use super::{Needs, SpacecraftState, WrenchModel};
use crate::astro::earth_orientation::angular_velocity_gcrf;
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
        let (force, torque) = (Vector3::zeros(), Vector3::zeros());
        let Some(panels) = self.panels.get(state.spacecraft).filter(|p| !p.is_empty()) else {
            return (force, torque);
        };
        let rho = self.density(state);
        if rho == 0.0 {
            return (force, torque);
        }
        let omega = angular_velocity_gcrf(&state.ephemerides.gcrf_to_itrf);
        let relative = state.velocity_eci - omega.cross(&state.position_eci);
        let relative_body = state.attitude.to_dcm().apply(&relative);
        wrench(panels, |p| p.drag_force(&relative_body, rho))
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::rotation::Quaternion;
    use crate::env::atmosphere::Atmosphere;
    use crate::env::Ephemerides;
    use nalgebra::Matrix3;

    /// A 1 m² plate 0.4 m off the centre of mass facing the relative wind at
    /// 400 km (exponential density, identity Earth orientation): the force is
    /// ½ρC_D A v_rel² against v_rel with v_rel = v − ω⊕ẑ × r, the acceleration
    /// F/m, the torque c × F; a spacecraft without panels feels nothing.
    #[test]
    fn the_wrench_of_an_offset_plate() {
        let r = Vector3::new(6_778_137.0, 0.0, 0.0);
        let v = Vector3::new(0.0, 7_668.0, 0.0);
        let wind = v - Vector3::z().cross(&r) * crate::astro::earth_orientation::EARTH_ANGULAR_VELOCITY;
        let plate = Panel {
            area_m2: 1.0,
            normal_body: wind.normalize(),
            centroid_body_m: Vector3::new(0.0, 0.0, 0.4),
            specular: 0.0,
            diffuse: 0.0,
            drag_coefficient: 2.2,
        };
        let drag = Drag::new(Atmosphere::Exponential, vec![vec![plate], vec![]]);
        let state = |spacecraft| SpacecraftState {
            spacecraft,
            time_s: 0.0,
            tt_seconds_past_j2000: 0.0,
            position_eci: r,
            velocity_eci: v,
            attitude: Quaternion::identity(),
            angular_velocity_body: Vector3::zeros(),
            mass_kg: 200.0,
            inertia_body: Matrix3::identity(),
            ephemerides: Ephemerides::NONE,
        };
        let rho = crate::env::atmosphere::exponential::density_at_altitude(400e3);
        let expected = -wind.normalize() * (0.5 * rho * 2.2 * wind.norm_squared());
        let (force, torque) = drag.wrench_body(&state(0));
        assert!((force - expected).norm() <= 1e-12 * expected.norm(), "{force} vs {expected}");
        assert!((torque - Vector3::new(0.0, 0.0, 0.4).cross(&force)).norm() <= 1e-20);
        let a = WrenchModel::acceleration_eci(&drag, &state(0));
        assert!((a - expected / 200.0).norm() <= 1e-12 * a.norm());
        assert_eq!(drag.wrench_body(&state(1)), (Vector3::zeros(), Vector3::zeros()));
    }
}
