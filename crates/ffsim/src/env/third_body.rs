//! The Sun's and the Moon's pull on a spacecraft, relative to the Earth's
//! centre (DESIGN §5): the third-body perturbation
//!
//! ```text
//! a = μ_b [ (s − r)/|s − r|³ − s/|s|³ ]
//! ```
//!
//! with s the body's geocentric position and r the spacecraft's. The two
//! terms are ~1e6 times the result in LEO, so it is evaluated in Battin's
//! form without the cancellation (Battin, *An Introduction to the
//! Mathematics and Methods of Astrodynamics*, rev. ed. 1999, §8.4;
//! Montenbruck & Gill §3.2.2):
//!
//! ```text
//! a = −μ_b/|s − r|³ (r + F(q) s),   q = r·(r − 2s)/|s|²,
//! F(q) = q (3 + 3q + q²) / (1 + (1 + q)^{3/2})
//! ```
//!
//! A deputy's differential acceleration a(r_d) − a(r_c) is the same
//! expression about the chief: s′ = s − r_c, ρ = r_d − r_c in place of s and r
//! (exact, and as well conditioned). Ephemerides: the analytic Sun
//! ([`crate::astro::sun`]) and Moon ([`crate::astro::moon`]); μ_Sun =
//! 1.32712440018e20 m³/s², μ_Moon = 4.9028e12 m³/s² (DE421's).

use crate::astro::{moon::moon_position, sun::sun_position};
use crate::env::{Ephemerides, ForceModel, Needs, SpacecraftState};
use nalgebra::Vector3;

/// The Sun's gravitational parameter, m³/s² (IERS 2010, DE421).
pub const GM_SUN: f64 = 1.327_124_400_18e20;
/// The Moon's gravitational parameter, m³/s² (DE421).
pub const GM_MOON: f64 = 4.902_800_066e12;

/// The perturbing body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Body {
    Sun,
    Moon,
}

/// The third-body perturbation of one body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThirdBody {
    body: Body,
}

impl ThirdBody {
    pub fn new(body: Body) -> Self {
        Self { body }
    }

    /// The body's gravitational parameter, m³/s².
    pub fn mu(&self) -> f64 {
        match self.body {
            Body::Sun => GM_SUN,
            Body::Moon => GM_MOON,
        }
    }

    /// The body's geocentric position in an evaluation's ephemerides, m.
    fn from(&self, ephemerides: &Ephemerides) -> Vector3<f64> {
        match self.body {
            Body::Sun => ephemerides.sun_eci,
            Body::Moon => ephemerides.moon_eci,
        }
    }

    /// The body's geocentric position, m, J2000 axes.
    pub fn position(&self, tt_seconds_past_j2000: f64) -> Vector3<f64> {
        match self.body {
            Body::Sun => sun_position(tt_seconds_past_j2000),
            Body::Moon => moon_position(tt_seconds_past_j2000),
        }
    }
}

/// μ[(s − r)/|s − r|³ − s/|s|³] in Battin's form (module documentation).
pub fn perturbation(mu: f64, s: &Vector3<f64>, r: &Vector3<f64>) -> Vector3<f64> {
    let q = r.dot(&(r - 2.0 * s)) / s.norm_squared();
    let f = q * (3.0 + 3.0 * q + q * q) / (1.0 + (1.0 + q).powf(1.5));
    let d = (s - r).norm();
    -(r + s * f) * (mu / (d * d * d))
}

impl ForceModel for ThirdBody {
    fn name(&self) -> &str {
        match self.body {
            Body::Sun => "third body: Sun",
            Body::Moon => "third body: Moon",
        }
    }

    fn acceleration_eci(&self, state: &SpacecraftState) -> Vector3<f64> {
        perturbation(self.mu(), &self.from(&state.ephemerides), &state.position_eci)
    }

    fn needs(&self) -> Needs {
        Needs { sun: self.body == Body::Sun, moon: self.body == Body::Moon, ..Needs::default() }
    }

    fn differential_acceleration_eci(
        &self,
        chief: &SpacecraftState,
        _deputy: &SpacecraftState,
        relative_position_eci: &Vector3<f64>,
    ) -> Vector3<f64> {
        let s = self.from(&chief.ephemerides) - chief.position_eci;
        perturbation(self.mu(), &s, relative_position_eci)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against the direct difference where it loses few digits (|r| ~ |s|/10),
    /// and against the tidal limit μ/s³ (3ŝ(ŝ·ρ) − ρ) for a small ρ, to its
    /// O(ρ/s).
    #[test]
    fn battin_form_matches_the_direct_difference_and_the_tidal_limit() {
        let s: Vector3<f64> = Vector3::new(1.1e11, -0.7e11, 0.3e11);
        let r: Vector3<f64> = Vector3::new(-2.0e10, 0.5e10, 1.1e10);
        let direct = ((s - r) / (s - r).norm().powi(3) - s / s.norm().powi(3)) * GM_SUN;
        let got = perturbation(GM_SUN, &s, &r);
        assert!((got - direct).norm() <= 1e-13 * direct.norm(), "{got} vs {direct}");
        let rho = Vector3::new(120.0, -45.0, 30.0);
        let moon: Vector3<f64> = Vector3::new(3.1e8, 2.2e8, -0.9e8);
        let u = moon.normalize();
        let tidal = (u * (3.0 * u.dot(&rho)) - rho) * (GM_MOON / moon.norm().powi(3));
        let got = perturbation(GM_MOON, &moon, &rho);
        assert!((got - tidal).norm() <= 10.0 * rho.norm() / moon.norm() * tidal.norm(), "{got} vs {tidal}");
        assert!((got - tidal).norm() > 0.0);
    }

    /// The sizes in LEO: about 5e-7 m/s² from the Sun and 1e-6 from the Moon.
    #[test]
    fn leo_sizes() {
        let r = Vector3::new(7.0e6, 0.0, 0.0);
        for (body, lo, hi) in [(Body::Sun, 2e-7, 1.2e-6), (Body::Moon, 4e-7, 2.5e-6)] {
            let b = ThirdBody::new(body);
            let s = b.position(2.0e8);
            let a = perturbation(b.mu(), &s, &r).norm();
            assert!(a > lo && a < hi, "{body:?}: {a:e}");
        }
    }
}
