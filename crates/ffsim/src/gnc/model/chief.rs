//! What the flight software knows of the chief at one instant: its inertial
//! state and the gravity field it assumes — two-body, or two-body + J2.
//!
//! The Hill frame's orientation follows from (r, v) alone; its rate and
//! angular acceleration (Casotto 1993, `astro::hill`) from the assumed
//! acceleration and jerk: with J2 the out-of-plane acceleration gives the
//! frame a radial rate ω_x = r a_h/h, and the along-track one changes θ̈. The
//! SDC model's chief ([`ChiefMotion`]) takes θ̇ = ω_z and θ̈ = ω̇_z of that
//! frame; what the Keplerian SDC form leaves out (ω_x, the differential J2)
//! is the [`ChiefState::unmodelled_acceleration`] the feed-forward adds.

use crate::astro::hill::HillFrame;
use crate::env::gravity::{point_mass_acceleration, zonal_acceleration};
use crate::gnc::model::sdc::{orbit, ChiefMotion};
use nalgebra::Vector3;

/// The gravity the flight software assumes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ChiefGravity {
    /// μ/r² only.
    Keplerian,
    /// Point mass + J2 (unnormalised J2, reference radius m), zonal about ECI z.
    J2 { j2: f64, radius: f64 },
}

/// The chief's inertial (ECI) state, the gravitational parameter and the
/// assumed field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChiefState {
    /// m³/s².
    pub mu: f64,
    /// m, ECI.
    pub position: Vector3<f64>,
    /// m/s, ECI.
    pub velocity: Vector3<f64>,
    pub gravity: ChiefGravity,
}

/// Time step of the numerical jerk of the J2 term, s (its error is
/// O(Δ²|v|²∇³a), far below what ω̇ needs).
const JERK_STEP_S: f64 = 1.0;

impl ChiefState {
    /// A chief in a two-body field.
    pub fn keplerian(mu: f64, position: Vector3<f64>, velocity: Vector3<f64>) -> Self {
        Self { mu, position, velocity, gravity: ChiefGravity::Keplerian }
    }

    /// The assumed gravitational acceleration at `p`, m/s².
    pub fn gravity(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let central = point_mass_acceleration(self.mu, p);
        match self.gravity {
            ChiefGravity::Keplerian => central,
            ChiefGravity::J2 { j2, radius } => central + zonal_acceleration(self.mu, radius, &[j2], p),
        }
    }

    /// The chief's acceleration and jerk, m/s², m/s³ (two-body jerk exact,
    /// the J2 part's by a central difference along the velocity).
    fn acceleration_and_jerk(&self) -> (Vector3<f64>, Vector3<f64>) {
        let (r, v) = (&self.position, &self.velocity);
        let rn = r.norm();
        let a = self.gravity(r);
        let mut jerk = -self.mu * (v / rn.powi(3) - 3.0 * r.dot(v) * r / rn.powi(5));
        if let ChiefGravity::J2 { j2, radius } = self.gravity {
            let h = JERK_STEP_S;
            let j2_at = |p: Vector3<f64>| zonal_acceleration(self.mu, radius, &[j2], &p);
            jerk += (j2_at(r + v * h) - j2_at(r - v * h)) / (2.0 * h);
        }
        (a, jerk)
    }

    /// The Hill frame with the assumed field's rates (`None` for a
    /// rectilinear state).
    pub fn hill_frame(&self) -> Option<HillFrame> {
        let (a, jerk) = self.acceleration_and_jerk();
        HillFrame::new(&self.position, &self.velocity, &a, &jerk)
    }

    /// The SDC model's view of the chief: θ̇ = ω_z, θ̈ = ω̇_z of the Hill frame
    /// (for a two-body chief, h/r² and −2ṙθ̇/r).
    pub fn motion(&self) -> Option<ChiefMotion> {
        self.view().map(|v| v.motion)
    }

    /// The Hill frame and the SDC model's chief together, computed once.
    pub fn view(&self) -> Option<ChiefView> {
        let hill = self.hill_frame()?;
        let motion = ChiefMotion {
            mu: self.mu,
            radius: self.position.norm(),
            theta_dot: hill.angular_velocity_hill.z,
            theta_ddot: hill.angular_acceleration_hill.z,
        };
        Some(ChiefView { state: *self, hill, motion })
    }

    /// See [`ChiefView::unmodelled_acceleration`].
    pub fn unmodelled_acceleration(&self, rho: &Vector3<f64>, rho_dot: &Vector3<f64>) -> Option<Vector3<f64>> {
        Some(self.view()?.unmodelled_acceleration(rho, rho_dot))
    }
}

/// The chief of one tick with what follows from it: its Hill frame (with
/// the assumed field's rates) and the SDC model's [`ChiefMotion`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChiefView {
    pub state: ChiefState,
    pub hill: HillFrame,
    pub motion: ChiefMotion,
}

impl ChiefView {
    /// The relative acceleration of a free deputy at (ρ, ρ̇) (Hill axes) in
    /// the assumed field, minus what the Keplerian SDC form gives there: the
    /// known acceleration the SDC drift must carry (zero for a two-body
    /// chief).
    pub fn unmodelled_acceleration(&self, rho: &Vector3<f64>, rho_dot: &Vector3<f64>) -> Vector3<f64> {
        let chief = &self.state;
        if chief.gravity == ChiefGravity::Keplerian {
            return Vector3::zeros();
        }
        let (dr, _) = self.hill.relative_from_hill(rho, rho_dot);
        let da = chief.gravity(&(chief.position + dr)) - chief.gravity(&chief.position);
        let natural = self.hill.relative_acceleration_to_hill(&da, rho, rho_dot);
        natural - orbit::relative_acceleration(&self.motion, rho, rho_dot)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::constants::{GM_EARTH, R_EARTH};
    use crate::env::gravity::EGM96_ZONALS;

    fn leo(gravity: ChiefGravity) -> ChiefState {
        ChiefState {
            mu: GM_EARTH,
            position: Vector3::new(6.9e6, 0.5e6, 1.2e6),
            velocity: Vector3::new(-1.1e3, 1.5e3, 7.3e3),
            gravity,
        }
    }

    /// With J2 the frame gets its radial rate r a_h/h, θ̈ = ω̇_z; two-body is
    /// the Keplerian chief; the unmodelled acceleration is the differential
    /// J2 plus the frame's ω_x terms, small against the Keplerian part.
    #[test]
    fn j2_chief_frame_and_unmodelled_acceleration() {
        let kepler = leo(ChiefGravity::Keplerian);
        let j2 = leo(ChiefGravity::J2 { j2: EGM96_ZONALS[0], radius: R_EARTH });
        let (fk, fj) = (kepler.hill_frame().unwrap(), j2.hill_frame().unwrap());
        assert!(fk.angular_velocity_hill.x.abs() < 1e-15 * fk.angular_velocity_hill.z, "rounding only");
        let (r, v) = (j2.position, j2.velocity);
        let h = r.cross(&v);
        let a_h = j2.gravity(&r).dot(&h.normalize());
        assert!((fj.angular_velocity_hill.x - r.norm() * a_h / h.norm()).abs() < 1e-18);
        assert!(fj.angular_velocity_hill.x.abs() > 1e-7, "J2 turns the frame about x");
        let m = j2.motion().unwrap();
        assert_eq!(m.theta_ddot, fj.angular_acceleration_hill.z);
        let mk = kepler.motion().unwrap();
        let r_dot = r.dot(&v) / r.norm();
        assert!((mk.theta_ddot + 2.0 * r_dot * mk.theta_dot / r.norm()).abs() < 1e-18);
        let (rho, rho_dot) = (Vector3::new(10.0, -100.0, 20.0), Vector3::new(0.01, -0.02, 0.03));
        assert_eq!(kepler.unmodelled_acceleration(&rho, &rho_dot).unwrap(), Vector3::zeros());
        // Order of magnitude: the J2 gravity gradient, 3 J2 (R/r)² μ/r³ |ρ|.
        let extra = j2.unmodelled_acceleration(&rho, &rho_dot).unwrap();
        let scale = 3.0 * EGM96_ZONALS[0] * (R_EARTH / r.norm()).powi(2) * GM_EARTH / r.norm().powi(3) * rho.norm();
        assert!(extra.norm() > 0.1 * scale && extra.norm() < 10.0 * scale, "{extra} vs {scale:e}");
    }

    /// (ρ, ρ̇).
    type State = (Vector3<f64>, Vector3<f64>);

    /// The natural relative acceleration of the J2 chief's frame (the SDC
    /// form plus the unmodelled part) against a propagated motion: chief and
    /// deputy integrated in the J2 field (RK4, 0.1 s), ρ(t) taken in the
    /// frame of each instant, differentiated twice by finite differences.
    #[test]
    fn natural_relative_acceleration_matches_a_propagated_pair() {
        let field = ChiefGravity::J2 { j2: EGM96_ZONALS[0], radius: R_EARTH };
        let chief0 = leo(field);
        let frame0 = chief0.hill_frame().unwrap();
        let (rho0, rho_dot0) = (Vector3::new(30.0, -200.0, 50.0), Vector3::new(0.05, -0.1, 0.08));
        let (dr0, dv0) = frame0.relative_from_hill(&rho0, &rho_dot0);
        // Both spacecraft from t = 0 to t (either sign).
        let propagate = |r0: Vector3<f64>, v0: Vector3<f64>, t: f64| {
            let steps = ((t.abs() / 0.1).round() as usize).max(1);
            let h = t / steps as f64;
            let (mut r, mut v) = (r0, v0);
            let a = |p: &Vector3<f64>| chief0.gravity(p);
            for _ in 0..steps {
                let (k1r, k1v) = (v, a(&r));
                let (k2r, k2v) = (v + k1v * (h / 2.0), a(&(r + k1r * (h / 2.0))));
                let (k3r, k3v) = (v + k2v * (h / 2.0), a(&(r + k2r * (h / 2.0))));
                let (k4r, k4v) = (v + k3v * h, a(&(r + k3r * h)));
                r += (k1r + k2r * 2.0 + k3r * 2.0 + k4r) * (h / 6.0);
                v += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0);
            }
            (r, v)
        };
        let rho_at = |t: f64| {
            let (rc, vc) = propagate(chief0.position, chief0.velocity, t);
            let (rd, vd) = propagate(chief0.position + dr0, chief0.velocity + dv0, t);
            let c = ChiefState { position: rc, velocity: vc, ..chief0 };
            c.hill_frame().unwrap().relative_to_hill(&(rd - rc), &(vd - vc))
        };
        let h = 2.0;
        let (p1, m1, p2, m2) = (rho_at(h), rho_at(-h), rho_at(2.0 * h), rho_at(-2.0 * h));
        // ρ̇ from the frame agrees with the derivative of ρ (the frame rates),
        // and ρ̈ from differences of ρ̇.
        let d = |f: &dyn Fn(&State) -> Vector3<f64>| ((f(&p1) - f(&m1)) * 8.0 - (f(&p2) - f(&m2))) / (12.0 * h);
        let rho_dot_numeric = d(&|s| s.0);
        assert!((rho_dot_numeric - rho_dot0).norm() < 1e-8 * rho_dot0.norm() + 1e-9, "{rho_dot_numeric} vs {rho_dot0}");
        let rho_ddot_numeric = d(&|s| s.1);
        let model = orbit::relative_acceleration(&chief0.motion().unwrap(), &rho0, &rho_dot0)
            + chief0.unmodelled_acceleration(&rho0, &rho_dot0).unwrap();
        let extra = chief0.unmodelled_acceleration(&rho0, &rho_dot0).unwrap();
        let err = (rho_ddot_numeric - model).norm();
        // Far below the unmodelled part itself: the check resolves it.
        assert!(err < 1e-3 * extra.norm(), "{rho_ddot_numeric} vs {model} (unmodelled {extra})");
    }
}
