//! Solar radiation pressure on each spacecraft's panels, with the Earth's
//! shadow (DESIGN §5): the radiation pressure at distance d from the Sun
//! P = P☉ (1 AU/d)² ν, P☉ = 4.56e-6 N/m² (Montenbruck & Gill §3.4: 1367
//! W/m² over c), ν the conical shadow function ([`super::shadow`]); the
//! force and torque of every lit panel ([`super::surface`]); the Sun of
//! [`crate::astro::sun`]. A spacecraft without panels feels none.
//!
//! The conical shadow is continuous (its derivative kinks at the penumbra's
//! edges, which the adaptive integrators meet with a smaller step); the
//! cylindrical model's jump would need the eclipse times as integration
//! boundaries and is not offered in the truth yet.

use super::shadow::{shadow, ShadowModel, SUN_RADIUS_M};
use super::surface::{wrench, Panel};
use super::{Needs, SpacecraftState, WrenchModel};
use crate::astro::constants::R_EARTH;
use nalgebra::Vector3;

/// The solar radiation pressure at 1 AU, N/m².
pub const PRESSURE_1AU_PA: f64 = 4.56e-6;
/// The astronomical unit, m.
pub const AU_M: f64 = 1.495_978_707e11;

/// SRP on the panels of every spacecraft (`panels[k]` for spacecraft k).
#[derive(Debug, Clone, PartialEq)]
pub struct SolarRadiationPressure {
    panels: Vec<Vec<Panel>>,
}

impl SolarRadiationPressure {
    pub fn new(panels: Vec<Vec<Panel>>) -> Self {
        Self { panels }
    }

    /// The body-axes force and torque on spacecraft `state.spacecraft`.
    pub fn wrench_body(&self, state: &SpacecraftState) -> (Vector3<f64>, Vector3<f64>) {
        let (force, torque) = (Vector3::zeros(), Vector3::zeros());
        let Some(panels) = self.panels.get(state.spacecraft).filter(|p| !p.is_empty()) else {
            return (force, torque);
        };
        let sun = state.ephemerides.sun_eci;
        let to_sun = sun - state.position_eci;
        let nu = shadow(ShadowModel::Conical, &state.position_eci, &sun, R_EARTH, SUN_RADIUS_M);
        if nu == 0.0 {
            return (force, torque);
        }
        let d = to_sun.norm();
        let pressure = PRESSURE_1AU_PA * (AU_M / d).powi(2) * nu;
        let e_body = state.attitude.to_dcm().apply(&(to_sun / d));
        wrench(panels, |p| p.radiation_force(&e_body, pressure))
    }
}

impl WrenchModel for SolarRadiationPressure {
    fn name(&self) -> &str {
        "solar radiation pressure (conical shadow)"
    }

    fn wrench_body(&self, state: &SpacecraftState) -> (Vector3<f64>, Vector3<f64>) {
        SolarRadiationPressure::wrench_body(self, state)
    }

    fn needs(&self) -> Needs {
        Needs { sun: true, ..Needs::default() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::rotation::Quaternion;
    use nalgebra::Matrix3;

    fn state(position_eci: Vector3<f64>, spacecraft: usize, tt: f64) -> SpacecraftState {
        SpacecraftState {
            spacecraft,
            time_s: 0.0,
            tt_seconds_past_j2000: tt,
            position_eci,
            velocity_eci: Vector3::zeros(),
            attitude: Quaternion::identity(),
            angular_velocity_body: Vector3::zeros(),
            mass_kg: 100.0,
            inertia_body: Matrix3::identity(),
            ephemerides: crate::env::Ephemerides::at(tt, None, crate::env::Needs { sun: true, ..Default::default() }),
        }
    }

    /// A black 1 m² plate facing the Sun, sunlit: P(1 AU/d)² A / m away
    /// from the Sun; its torque c × F; in the umbra nothing; a spacecraft
    /// without panels nothing.
    #[test]
    fn a_sunlit_plate_is_pushed_away_and_the_umbra_stops_it() {
        let tt = 2.0e8;
        let sun = crate::astro::sun::sun_position(tt);
        let u = sun.normalize();
        let plate = Panel {
            area_m2: 1.0,
            normal_body: u,
            centroid_body_m: Vector3::new(0.0, 0.3, 0.0),
            specular: 0.0,
            diffuse: 0.0,
            drag_coefficient: 2.2,
        };
        let srp = SolarRadiationPressure::new(vec![vec![plate], vec![]]);
        let lit = state(u * 7e6, 0, tt);
        let a = srp.acceleration_eci(&lit);
        let d = (sun - lit.position_eci).norm();
        let expected = -(sun - lit.position_eci).normalize() * (PRESSURE_1AU_PA * (AU_M / d).powi(2) / 100.0);
        assert!((a - expected).norm() <= 1e-15 * expected.norm(), "{a} vs {expected}");
        let (f, tau) = srp.wrench_body(&lit);
        assert!((tau - Vector3::new(0.0, 0.3, 0.0).cross(&f)).norm() <= 1e-25);
        assert_eq!(srp.acceleration_eci(&state(-u * 7e6, 0, tt)), Vector3::zeros());
        assert_eq!(srp.acceleration_eci(&state(u * 7e6, 1, tt)), Vector3::zeros());
    }
}
