//! Periodic relative orbits as the natural Keplerian motion of a virtual
//! deputy (DESIGN §6.1): the chief's quasi-nonsingular elements
//! (a, λ = ω + M, e_x = e cos ω, e_y = e sin ω, i, Ω; D'Amico, *Autonomous
//! Formation Flying in Low Earth Orbit*, PhD thesis, TU Delft 2010, §2.2) plus
//! constant relative orbital elements with δa = 0, so the two mean motions
//! match and the relative motion is exactly periodic about any elliptic
//! chief in the two-body problem:
//!
//! ```text
//! δλ = (λ_d − λ_c) + (Ω_d − Ω_c) cos i_c,  δe = e_d − e_c (vector),
//! δi_x = i_d − i_c,  δi_y = (Ω_d − Ω_c) sin i_c
//! ```
//!
//! given here scaled by the chief's semi-major axis (metres). For a
//! near-circular chief the motion is, to first order in |ρ|/a (D'Amico eq.
//! 2.23, u the chief's mean argument of latitude),
//!
//! ```text
//! x = −a(δe_x cos u + δe_y sin u)
//! y = a(δλ + 2δe_x sin u − 2δe_y cos u)
//! z = a(δi_x sin u − δi_y cos u)
//! ```
//!
//! the Clohessy–Wiltshire periodic orbit: radial amplitude a|δe|, along-track
//! twice that, cross-track a|δi|, centred a·δλ along-track.
//!
//! The target follows the actual chief: at each instant the virtual deputy's
//! elements are the chief's osculating ones plus the offsets, its state
//! differenced with the chief's and taken into the Hill frame; ρ̈_T is the
//! two-body relative acceleration, so the target is natural (the SDC drift d
//! vanishes on it) for a Keplerian chief. Needs an inclined chief orbit
//! (the node defines δi_y): sin i below [`MIN_INCLINATION`] is refused, and
//! so is a node offset δΩ = δi_y / sin i above [`MAX_NODE_OFFSET`] — near
//! an equatorial chief a small δi_y is a large rotation of the node, and the
//! virtual deputy's orbit, still periodic, no longer has the shape of the
//! first-order form above (its cross-track amplitude is off by about
//! |δΩ|/2 of a|δi|; at the limit, 0.5 %).

use crate::astro::elements::ClassicalElements;
use crate::astro::kepler::{eccentric_from_mean, eccentric_from_true, mean_from_eccentric, true_from_eccentric};
use crate::gnc::model::chief::ChiefState;
use crate::gnc::model::target::RelativeState;
use nalgebra::Vector3;

/// Smallest sin i of the chief the offsets are defined for.
pub const MIN_INCLINATION: f64 = 1e-6;
/// Largest node offset δΩ = a·δi_y / (a sin i), rad (module documentation).
pub const MAX_NODE_OFFSET: f64 = 0.01;

/// Relative orbital elements scaled by the chief's semi-major axis, m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RelativeOrbit {
    /// a·δλ: mean along-track offset.
    pub along_track_m: f64,
    /// a·δe_x, a·δe_y: the in-plane ellipse (radial amplitude a|δe|).
    pub ex_m: f64,
    pub ey_m: f64,
    /// a·δi_x, a·δi_y: the cross-track oscillation (amplitude a|δi|).
    pub ix_m: f64,
    pub iy_m: f64,
}

/// Why a relative orbit cannot be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RelativeOrbitError {
    #[error("the chief orbit is not a usable ellipse (e = {0}, a = {1} m)")]
    NotElliptic(f64, f64),
    #[error("the chief orbit is (nearly) equatorial (i = {0:.6}°): the relative inclination vector is undefined")]
    Equatorial(f64),
    #[error("iy_m = {iy_m} m needs a node offset δΩ = iy_m / (a sin i) = {node_offset:.3e} rad at the chief's inclination {inclination_deg:.4}°, above the {limit} rad for which the relative orbit keeps its first-order shape (near-equatorial chief: give the cross-track motion with ix_m)", limit = MAX_NODE_OFFSET)]
    NodeOffset { iy_m: f64, node_offset: f64, inclination_deg: f64 },
    #[error("the virtual deputy's orbit is not an ellipse (e = {0})")]
    DeputyNotElliptic(f64),
}

/// Quasi-nonsingular elements: a (m), λ = ω + M, e_x, e_y, i, Ω (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuasiNonsingular {
    pub a: f64,
    pub lambda: f64,
    pub ex: f64,
    pub ey: f64,
    pub i: f64,
    pub raan: f64,
}

impl QuasiNonsingular {
    /// From an inertial state (inclined ellipse).
    pub fn from_state(mu: f64, r: &Vector3<f64>, v: &Vector3<f64>) -> Result<Self, RelativeOrbitError> {
        let h = r.cross(v);
        let h_hat = h.normalize();
        let rn = r.norm();
        let a = 1.0 / (2.0 / rn - v.norm_squared() / mu);
        let e_vec = ((v.norm_squared() - mu / rn) * r - r.dot(v) * v) / mu;
        let e = e_vec.norm();
        if !(a > 0.0 && e < 1.0 && a.is_finite()) {
            return Err(RelativeOrbitError::NotElliptic(e, a));
        }
        let sin_i = h_hat.x.hypot(h_hat.y);
        if sin_i < MIN_INCLINATION {
            return Err(RelativeOrbitError::Equatorial(sin_i.atan2(h_hat.z).to_degrees()));
        }
        let node = Vector3::new(-h_hat.y, h_hat.x, 0.0) / sin_i;
        let in_plane = h_hat.cross(&node);
        let (ex, ey) = (e_vec.dot(&node), e_vec.dot(&in_plane));
        // True argument of latitude θ, then λ = ω + M through ν = θ − ω (the
        // ill-defined ω of a near-circular orbit cancels in λ).
        let theta = r.dot(&in_plane).atan2(r.dot(&node));
        let omega = ey.atan2(ex);
        let mean = mean_from_eccentric(e, eccentric_from_true(e, theta - omega));
        Ok(Self { a, lambda: omega + mean, ex, ey, i: sin_i.atan2(h_hat.z), raan: node.y.atan2(node.x) })
    }

    /// The inertial state (position m, velocity m/s).
    pub fn to_state(&self, mu: f64) -> Result<(Vector3<f64>, Vector3<f64>), RelativeOrbitError> {
        let e = self.ex.hypot(self.ey);
        if e >= 1.0 {
            return Err(RelativeOrbitError::DeputyNotElliptic(e));
        }
        let omega = if e > 0.0 { self.ey.atan2(self.ex) } else { 0.0 };
        let nu = true_from_eccentric(e, eccentric_from_mean(e, self.lambda - omega));
        let elements = ClassicalElements { p: self.a * (1.0 - e * e), e, i: self.i, raan: self.raan, argp: omega, nu };
        elements.to_cartesian(mu).map_err(|_| RelativeOrbitError::DeputyNotElliptic(e))
    }
}

impl RelativeOrbit {
    /// The target's relative state about the chief at this instant.
    pub fn evaluate(&self, chief: &ChiefState) -> Result<RelativeState, RelativeOrbitError> {
        let c = QuasiNonsingular::from_state(chief.mu, &chief.position, &chief.velocity)?;
        let a = c.a;
        // δλ = δu + δΩ cos i (D'Amico eq. 2.2): the node shift has an
        // along-track share, which δλ includes.
        let delta_raan = self.iy_m / (a * c.i.sin());
        if delta_raan.abs() > MAX_NODE_OFFSET {
            return Err(RelativeOrbitError::NodeOffset {
                iy_m: self.iy_m,
                node_offset: delta_raan,
                inclination_deg: c.i.to_degrees(),
            });
        }
        let deputy = QuasiNonsingular {
            a,
            lambda: c.lambda + self.along_track_m / a - delta_raan * c.i.cos(),
            ex: c.ex + self.ex_m / a,
            ey: c.ey + self.ey_m / a,
            i: c.i + self.ix_m / a,
            raan: c.raan + delta_raan,
        };
        let (r_d, v_d) = deputy.to_state(chief.mu)?;
        let frame = chief.hill_frame().ok_or(RelativeOrbitError::NotElliptic(f64::NAN, a))?;
        let (dr, dv) = (r_d - chief.position, v_d - chief.velocity);
        let (position, velocity) = frame.relative_to_hill(&dr, &dv);
        let da = chief.gravity(&r_d) - chief.gravity(&chief.position);
        let acceleration = frame.relative_acceleration_to_hill(&da, &position, &velocity);
        Ok(RelativeState { position, velocity, acceleration })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::constants::GM_EARTH;
    use crate::astro::propagation::propagate_two_body;
    use crate::gnc::model::sdc::orbit;

    fn chief_state(a: f64, e: f64, nu: f64) -> ChiefState {
        let el = ClassicalElements { p: a * (1.0 - e * e), e, i: 0.9, raan: 0.4, argp: 1.1, nu };
        let (position, velocity) = el.to_cartesian(GM_EARTH).unwrap();
        ChiefState::keplerian(GM_EARTH, position, velocity)
    }

    fn sample_orbit() -> RelativeOrbit {
        RelativeOrbit { along_track_m: -200.0, ex_m: 50.0, ey_m: -30.0, ix_m: 40.0, iy_m: 25.0 }
    }

    #[test]
    fn elements_round_trip_for_circular_and_eccentric_orbits() {
        for (a, e) in [(6.9e6, 0.0), (6.9e6, 1e-9), (7.2e6, 0.01), (36_943e3, 0.811)] {
            for nu in [0.0, 2.0, 4.5] {
                let c = chief_state(a, e, nu);
                let q = QuasiNonsingular::from_state(GM_EARTH, &c.position, &c.velocity).unwrap();
                let (r, v) = q.to_state(GM_EARTH).unwrap();
                assert!((r - c.position).norm() <= 1e-8 * c.position.norm(), "a = {a}, e = {e}, ν = {nu}");
                assert!((v - c.velocity).norm() <= 1e-8 * c.velocity.norm());
            }
        }
    }

    /// About a circular chief, the first-order (Clohessy–Wiltshire) orbit of
    /// the module documentation, to O(|ρ|²/a).
    #[test]
    fn near_circular_chief_gives_the_cw_ellipse() {
        let a = 6.9e6;
        let rel = sample_orbit();
        for nu in [0.0, 1.0, 2.5, 4.0, 5.5] {
            let c = chief_state(a, 0.0, nu);
            let got = rel.evaluate(&c).unwrap().position;
            let u = 1.1 + nu; // argument of latitude (ω + ν, circular: M = ν)
            let expected = Vector3::new(
                -(rel.ex_m * u.cos() + rel.ey_m * u.sin()),
                rel.along_track_m + 2.0 * rel.ex_m * u.sin() - 2.0 * rel.ey_m * u.cos(),
                rel.ix_m * u.sin() - rel.iy_m * u.cos(),
            );
            // Second-order terms: |ρ|²/a ≈ 300²/7e6 m ≈ 1.3e-2 m, times a few.
            assert!((got - expected).norm() <= 0.1, "ν = {nu}: {got} vs {expected}");
        }
    }

    /// The target is natural: ρ̈_T is the relative acceleration of the SDC
    /// model at (ρ_T, ρ̇_T), and ρ̇_T, ρ̈_T are the time derivatives of ρ_T,
    /// ρ̇_T along the chief's Keplerian motion (finite differences).
    #[test]
    fn the_target_is_natural_and_consistent_in_time() {
        let rel = sample_orbit();
        for (a, e) in [(6.9e6, 0.001), (36_943e3, 0.811)] {
            for nu in [0.3, 3.0] {
                let c = chief_state(a, e, nu);
                let s = rel.evaluate(&c).unwrap();
                let motion = c.motion().unwrap();
                let g = orbit::relative_acceleration(&motion, &s.position, &s.velocity);
                assert!((g - s.acceleration).norm() <= 1e-7 * s.acceleration.norm(), "{g} vs {}", s.acceleration);
                let at = |dt: f64| {
                    let (r, v) = propagate_two_body(GM_EARTH, &c.position, &c.velocity, dt).unwrap();
                    rel.evaluate(&ChiefState::keplerian(GM_EARTH, r, v)).unwrap()
                };
                // Fourth-order central differences, h = 2 s.
                let h = 2.0;
                let (p1, m1, p2, m2) = (at(h), at(-h), at(2.0 * h), at(-2.0 * h));
                let d =
                    |f: fn(&RelativeState) -> Vector3<f64>| ((f(&p1) - f(&m1)) * 8.0 - (f(&p2) - f(&m2))) / (12.0 * h);
                let velocity = d(|s| s.position);
                let acceleration = d(|s| s.velocity);
                // The floor: ρ is a difference of ECI positions, rounded at ε|r_c|.
                let floor_v = 4.0 * f64::EPSILON * c.position.norm() / h;
                let floor_a = 4.0 * f64::EPSILON * c.velocity.norm() / h;
                let (ev, ea) = ((velocity - s.velocity).norm(), (acceleration - s.acceleration).norm());
                assert!(ev <= 1e-8 * s.velocity.norm() + floor_v, "{velocity} vs {}", s.velocity);
                assert!(ea <= 1e-7 * s.acceleration.norm() + floor_a, "{acceleration} vs {}", s.acceleration);
            }
        }
    }

    /// Periodic: after one period of a Keplerian chief the target is back.
    #[test]
    fn the_relative_orbit_closes_after_one_period() {
        let rel = sample_orbit();
        for (a, e) in [(6.9e6, 0.0), (36_943e3, 0.811)] {
            let c = chief_state(a, e, 0.7);
            let period = 2.0 * std::f64::consts::PI * (a.powi(3) / GM_EARTH).sqrt();
            let (r, v) = propagate_two_body(GM_EARTH, &c.position, &c.velocity, period).unwrap();
            let start = rel.evaluate(&c).unwrap().position;
            let end = rel.evaluate(&ChiefState::keplerian(GM_EARTH, r, v)).unwrap().position;
            assert!((end - start).norm() <= 1e-5 * start.norm(), "{start} vs {end}");
        }
    }

    #[test]
    fn an_equatorial_chief_is_refused() {
        let el = ClassicalElements { p: 7e6, e: 0.0, i: 0.0, raan: 0.0, argp: 0.0, nu: 0.0 };
        let (position, velocity) = el.to_cartesian(GM_EARTH).unwrap();
        let c = ChiefState::keplerian(GM_EARTH, position, velocity);
        let e = sample_orbit().evaluate(&c).unwrap_err();
        assert!(matches!(e, RelativeOrbitError::Equatorial(_)));
        assert!(e.to_string().contains("(i = 0.000000°)"), "{e}");
        // Retrograde equatorial: i = 180°, not its sine.
        let el = ClassicalElements { i: std::f64::consts::PI, ..el };
        let (position, velocity) = el.to_cartesian(GM_EARTH).unwrap();
        let e = sample_orbit().evaluate(&ChiefState::keplerian(GM_EARTH, position, velocity)).unwrap_err();
        assert!(e.to_string().contains("(i = 180.000000°)"), "{e}");
    }

    /// Near an equatorial chief, δi_y is a node rotation δΩ = δi_y / sin i:
    /// up to the limit the target keeps its first-order cross-track
    /// amplitude a|δi| (to |δΩ|/2 of it), beyond it the target is refused.
    #[test]
    fn a_near_equatorial_node_offset_is_bounded() {
        let a = 7e6;
        let orbit = |i: f64| {
            let el = ClassicalElements { p: a, e: 0.0, i, raan: 0.3, argp: 0.0, nu: 0.0 };
            let (position, velocity) = el.to_cartesian(GM_EARTH).unwrap();
            ChiefState::keplerian(GM_EARTH, position, velocity)
        };
        let cross_only = RelativeOrbit { iy_m: 20.0, ..Default::default() };
        // δΩ = 20 / (7e6 · sin i) = 0.009 rad.
        let i = (20.0 / (a * 0.009f64)).asin();
        let c = orbit(i);
        let period = 2.0 * std::f64::consts::PI * (a.powi(3) / GM_EARTH).sqrt();
        let amplitude = (0..64)
            .map(|k| {
                let (r, v) = propagate_two_body(GM_EARTH, &c.position, &c.velocity, k as f64 / 64.0 * period).unwrap();
                cross_only.evaluate(&ChiefState::keplerian(GM_EARTH, r, v)).unwrap().position.z.abs()
            })
            .fold(0.0, f64::max);
        assert!((amplitude / 20.0 - 1.0).abs() < 0.009 / 2.0 + 1e-3, "cross-track amplitude {amplitude} m");
        let e = cross_only.evaluate(&orbit((20.0 / (a * 0.011f64)).asin())).unwrap_err();
        assert!(matches!(e, RelativeOrbitError::NodeOffset { .. }), "{e}");
        assert!(e.to_string().contains("give the cross-track motion with ix_m"), "{e}");
        // ix_m alone is fine at that inclination.
        let tilt = RelativeOrbit { ix_m: 20.0, ..Default::default() };
        assert!(tilt.evaluate(&orbit((20.0 / (a * 0.011f64)).asin())).is_ok());
    }
}
