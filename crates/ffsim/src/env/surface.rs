//! A spacecraft's outer surface as flat panels (box faces, solar arrays),
//! for the surface forces (radiation pressure; drag with issue #12's rest).
//!
//! Panel k: area A, outward unit normal n (body axes), centroid c (body
//! axes, from the centre of mass), and the fractions of the incident light
//! it reflects specularly ε_s and diffusely ε_d (absorbing the rest,
//! 1 − ε_s − ε_d). A panel is lit from its front only (n·e > 0, e the unit
//! vector toward the Sun): a box is six panels, a two-sided array two.
//!
//! The radiation force on a lit panel (Montenbruck & Gill, *Satellite
//! Orbits*, 2000, eq. 3.75; Vallado, 4th ed., §8.6.4), P the radiation
//! pressure at the spacecraft, cos θ = n·e:
//!
//! ```text
//! F = −P A cos θ [ (1 − ε_s) e + 2 (ε_s cos θ + ε_d/3) n ]
//! ```
//!
//! and its torque about the centre of mass c × F.
//!
//! The drag force on a panel facing the flow (Vallado, 4th ed., eq. 8-28
//! applied per facet, the facet model of Basilisk's `facetDragDynamicEffector`;
//! free-molecular momentum transfer lumped into one coefficient C_D, no lift),
//! v the spacecraft's velocity relative to the atmosphere, v̂ = v/|v|,
//! cos θ = n·v̂:
//!
//! ```text
//! F = −½ ρ C_D A cos θ |v|² v̂      (cos θ > 0; nothing on a panel in the wake)
//! ```
//!
//! Both models ignore self-shadowing between panels.

use nalgebra::Vector3;

/// One flat panel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Panel {
    /// Area, m².
    pub area_m2: f64,
    /// Outward unit normal, body axes.
    pub normal_body: Vector3<f64>,
    /// Centroid from the centre of mass, body axes, m.
    pub centroid_body_m: Vector3<f64>,
    /// Specular and diffuse reflectivities (each in [0, 1], sum ≤ 1).
    pub specular: f64,
    pub diffuse: f64,
    /// Drag coefficient C_D (2.2 is the usual free-molecular value).
    pub drag_coefficient: f64,
}

/// The usual drag coefficient of a flat plate in free-molecular flow.
pub const DEFAULT_DRAG_COEFFICIENT: f64 = 2.2;

/// The body-axes force and its torque about the centre of mass (Σ F_k,
/// Σ c_k × F_k) of `panels`, each panel's force from `force_of`.
pub fn wrench(panels: &[Panel], force_of: impl Fn(&Panel) -> Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    panels.iter().fold((Vector3::zeros(), Vector3::zeros()), |(force, torque), p| {
        let f = force_of(p);
        (force + f, torque + p.centroid_body_m.cross(&f))
    })
}

impl Panel {
    /// The radiation force on it (body axes, N) from light arriving from
    /// the unit direction `toward_sun_body` with pressure `pressure_pa`.
    pub fn radiation_force(&self, toward_sun_body: &Vector3<f64>, pressure_pa: f64) -> Vector3<f64> {
        let cos = self.normal_body.dot(toward_sun_body);
        if cos <= 0.0 {
            return Vector3::zeros();
        }
        -(toward_sun_body * (1.0 - self.specular)
            + self.normal_body * (2.0 * (self.specular * cos + self.diffuse / 3.0)))
            * (pressure_pa * self.area_m2 * cos)
    }

    /// The drag force on it (body axes, N) in a flow of density `density`
    /// (kg/m³) with the spacecraft moving at `relative_velocity_body` (m/s)
    /// through the atmosphere.
    pub fn drag_force(&self, relative_velocity_body: &Vector3<f64>, density: f64) -> Vector3<f64> {
        let speed = relative_velocity_body.norm();
        if speed == 0.0 {
            return Vector3::zeros();
        }
        let cos = self.normal_body.dot(relative_velocity_body) / speed;
        if cos <= 0.0 {
            return Vector3::zeros();
        }
        -relative_velocity_body * (0.5 * density * self.drag_coefficient * self.area_m2 * cos * speed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plate(specular: f64, diffuse: f64) -> Panel {
        Panel {
            area_m2: 2.0,
            normal_body: Vector3::z(),
            centroid_body_m: Vector3::new(0.5, 0.0, 0.0),
            specular,
            diffuse,
            drag_coefficient: 2.2,
        }
    }

    /// Hand-computed flat-plate values: a black plate is pushed along −e by
    /// P A cos θ; a mirror along −n by 2 P A cos² θ; a diffuser by
    /// P A cos θ (e + (2/3) n); a plate lit from behind feels nothing.
    #[test]
    fn flat_plates_at_several_incidences() {
        let p = 4.56e-6;
        for theta in [0.0f64, 30.0, 60.0, 89.0] {
            let t = theta.to_radians();
            let e = Vector3::new(t.sin(), 0.0, t.cos());
            let (a, c) = (2.0, t.cos());
            let black = plate(0.0, 0.0).radiation_force(&e, p);
            assert!((black + e * (p * a * c)).norm() <= 1e-20, "{theta}");
            let mirror = plate(1.0, 0.0).radiation_force(&e, p);
            assert!((mirror + Vector3::z() * (2.0 * p * a * c * c)).norm() <= 1e-20, "{theta}");
            let diffuser = plate(0.0, 1.0).radiation_force(&e, p);
            assert!((diffuser + (e + Vector3::z() * (2.0 / 3.0)) * (p * a * c)).norm() <= 1e-20, "{theta}");
            // A mix is the weighted sum of the three.
            let mix = plate(0.3, 0.2).radiation_force(&e, p);
            assert!((mix - (black * 0.5 + mirror * 0.3 + diffuser * 0.2)).norm() <= 1e-20, "{theta}");
        }
        let behind = Vector3::new(0.0, 0.0, -1.0);
        assert_eq!(plate(0.3, 0.2).radiation_force(&behind, p), Vector3::zeros());
    }

    /// Hand-computed drag on a 2 m² plate, C_D 2.2, ρ = 1e-12 kg/m³ at
    /// 7.5 km/s: ½ρC_D A cos θ v² against the flow, nothing from behind.
    #[test]
    fn drag_on_a_flat_plate_at_several_incidences() {
        let (rho, speed) = (1e-12, 7500.0);
        for theta in [0.0f64, 30.0, 60.0, 89.0] {
            let t = theta.to_radians();
            let v = Vector3::new(t.sin(), 0.0, t.cos()) * speed;
            let f = plate(0.0, 0.0).drag_force(&v, rho);
            let magnitude = 0.5 * rho * 2.2 * 2.0 * t.cos() * speed * speed;
            assert!((f + v.normalize() * magnitude).norm() <= 1e-12 * magnitude, "{theta}: {f}");
        }
        assert_eq!(plate(0.0, 0.0).drag_force(&Vector3::new(0.0, 0.0, -7500.0), rho), Vector3::zeros());
        assert_eq!(plate(0.0, 0.0).drag_force(&Vector3::zeros(), rho), Vector3::zeros());
    }
}
