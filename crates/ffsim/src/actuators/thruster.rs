//! One thruster: where it is, which way it pushes, and how it behaves
//! (DESIGN §6.5), with the presets of the four classes the project models.
//!
//! A thruster pushes one way only: its force on the spacecraft is
//! `F = f d` with `f ∈ {0} ∪ [f_min, f_max]` and `d` a unit vector in body
//! axes; its torque about the centre of mass is `(r − r_cm) × F`. Its
//! propellant flow is `ṁ = −f / (Isp g₀)` (g₀ = 9.80665 m/s², the
//! definition of Isp in seconds).
//!
//! Two ways of commanding it:
//! - **throttled** (electric: FEEP, Hall): a level held over the firing
//!   window; below `f_min` it fires at `f_min` for the fraction of the window
//!   that gives the commanded impulse;
//! - **pulsed** (chemical: cold gas, hydrazine): on/off at `f_max`, the
//!   on-time giving the commanded impulse (pulse-width modulation).
//!
//! The presets are representative of their class, not a product (sources:
//! Mueller, Hofer & Ziemer, "Survey of propulsion technologies applicable
//! to cubesats", NASA JPL 2010; Marcuccio et al., "Experimental
//! performance of field emission microthrusters", J. Propulsion and Power
//! 14(5), 1998; Goebel & Katz, "Fundamentals of Electric Propulsion: Ion
//! and Hall Thrusters", JPL 2008, ch. 7; Sutton & Biblarz, "Rocket
//! Propulsion Elements", 8th ed., tables 7-3 and 3-3; Wertz & Larson,
//! SMAD 3rd ed., table 17-5). `docs/theory.md` lists every value.

use nalgebra::Vector3;

/// How a thruster is commanded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Firing {
    /// A level in [f_min, f_max] over the window (PWM at f_min below it).
    Throttled,
    /// On/off at f_max, pulse-width modulated.
    Pulsed,
}

/// The behaviour of a thruster (every field overridable from a scenario).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrusterModel {
    pub firing: Firing,
    /// Largest thrust, N.
    pub max_thrust_n: f64,
    /// Smallest thrust when on, N (0: down to nothing).
    pub min_thrust_n: f64,
    /// Specific impulse, s.
    pub isp_s: f64,
    /// First-order thrust response time constant, s (0: instantaneous).
    pub time_constant_s: f64,
    /// White thrust noise, 1σ, N (one deviate per control period, held
    /// while the thruster is open).
    pub noise_n: f64,
    /// Thrust command resolution, N (0: continuous).
    pub resolution_n: f64,
    /// Shortest firing, s (0: any); with a pulsed thruster, the minimum
    /// impulse bit is `max_thrust_n × min_on_time_s`.
    pub min_on_time_s: f64,
    /// Static direction error, 1σ per transverse axis, deg (drawn from the seed).
    pub misalignment_deg: f64,
    /// Static thrust scale-factor error, 1σ (drawn from the seed).
    pub scale_error: f64,
}

/// The thruster classes with presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ThrusterPreset {
    Feep,
    Hall,
    ColdGas,
    Hydrazine,
}

impl ThrusterPreset {
    /// Every preset, in the order the docs list them.
    pub const ALL: [ThrusterPreset; 4] =
        [ThrusterPreset::Feep, ThrusterPreset::Hall, ThrusterPreset::ColdGas, ThrusterPreset::Hydrazine];

    /// The scenario's name of it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Feep => "feep",
            Self::Hall => "hall",
            Self::ColdGas => "cold_gas",
            Self::Hydrazine => "hydrazine",
        }
    }

    /// The preset of `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }

    /// Its model (values and sources: module documentation, `docs/theory.md`).
    pub fn model(self) -> ThrusterModel {
        match self {
            // Field-emission electric propulsion: 0–100 µN continuously
            // throttled, Isp ~ 6000 s, response ~ 50 ms, noise and
            // resolution at the 0.1 µN level (Marcuccio et al. 1998).
            Self::Feep => ThrusterModel {
                firing: Firing::Throttled,
                max_thrust_n: 100e-6,
                min_thrust_n: 0.0,
                isp_s: 6000.0,
                time_constant_s: 0.05,
                noise_n: 0.1e-6,
                resolution_n: 0.1e-6,
                min_on_time_s: 0.0,
                misalignment_deg: 0.0,
                scale_error: 0.0,
            },
            // A small Hall thruster: 5–20 mN when on (a discharge cannot be
            // throttled to zero), Isp ~ 1500 s, slower response, firings of
            // at least 50 ms (Goebel & Katz 2008, ch. 7; Mueller et al. 2010).
            Self::Hall => ThrusterModel {
                firing: Firing::Throttled,
                max_thrust_n: 20e-3,
                min_thrust_n: 5e-3,
                isp_s: 1500.0,
                time_constant_s: 0.5,
                noise_n: 0.05e-3,
                resolution_n: 0.01e-3,
                min_on_time_s: 0.05,
                misalignment_deg: 0.0,
                scale_error: 0.0,
            },
            // Cold-gas (nitrogen) valve thruster: 50 mN, Isp ~ 65 s,
            // 10 ms minimum on-time (SMAD table 17-5; Mueller et al. 2010).
            Self::ColdGas => ThrusterModel {
                firing: Firing::Pulsed,
                max_thrust_n: 50e-3,
                min_thrust_n: 0.0,
                isp_s: 65.0,
                time_constant_s: 0.0,
                noise_n: 0.0,
                resolution_n: 0.0,
                min_on_time_s: 0.01,
                misalignment_deg: 0.0,
                scale_error: 0.0,
            },
            // 1 N monopropellant hydrazine: Isp ~ 220 s in pulse mode,
            // 20 ms minimum on-time, a 20 mN·s minimum impulse bit (Sutton &
            // Biblarz table 7-3; SMAD table 17-5).
            Self::Hydrazine => ThrusterModel {
                firing: Firing::Pulsed,
                max_thrust_n: 1.0,
                min_thrust_n: 0.0,
                isp_s: 220.0,
                time_constant_s: 0.0,
                noise_n: 0.0,
                resolution_n: 0.0,
                min_on_time_s: 0.02,
                misalignment_deg: 0.0,
                scale_error: 0.0,
            },
        }
    }
}

/// A thruster on the spacecraft: its place, direction and model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thruster {
    /// Position of its nozzle in body axes, from the layout origin, m.
    pub position_body_m: Vector3<f64>,
    /// Unit direction of its force on the spacecraft, body axes.
    pub direction_body: Vector3<f64>,
    pub model: ThrusterModel,
}

impl Thruster {
    /// Its torque per newton about `centre_of_mass_body_m`, body axes, m:
    /// `(r − r_cm) × d`.
    pub fn arm(&self, centre_of_mass_body_m: &Vector3<f64>) -> Vector3<f64> {
        (self.position_body_m - centre_of_mass_body_m).cross(&self.direction_body)
    }

    /// Propellant flow per newton of thrust, kg/s/N: 1 / (Isp g₀).
    pub fn flow_per_newton(&self) -> f64 {
        1.0 / (self.model.isp_s * crate::astro::constants::G0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_named_and_physical() {
        for p in ThrusterPreset::ALL {
            assert_eq!(ThrusterPreset::from_name(p.name()), Some(p));
            let m = p.model();
            assert!(m.max_thrust_n > m.min_thrust_n && m.min_thrust_n >= 0.0 && m.isp_s > 0.0);
        }
        assert_eq!(ThrusterPreset::from_name("feeep"), None);
        // The classes as the issue sizes them: FEEP µN, Hall mN with a
        // minimum, chemical pulsed 10 mN – 1 N with tens of ms on-time.
        assert!(ThrusterPreset::Feep.model().max_thrust_n <= 1e-3);
        assert!(ThrusterPreset::Hall.model().min_thrust_n > 0.0);
        for p in [ThrusterPreset::ColdGas, ThrusterPreset::Hydrazine] {
            let m = p.model();
            assert_eq!(m.firing, Firing::Pulsed);
            assert!((10e-3..=1.0).contains(&m.max_thrust_n) && m.min_on_time_s >= 0.01);
        }
    }

    #[test]
    fn the_arm_is_about_the_centre_of_mass() {
        let t = Thruster {
            position_body_m: Vector3::new(0.0, 0.5, 0.0),
            direction_body: Vector3::x(),
            model: ThrusterPreset::Feep.model(),
        };
        assert_eq!(t.arm(&Vector3::zeros()), Vector3::new(0.0, 0.0, -0.5));
        assert_eq!(t.arm(&Vector3::new(0.0, 0.5, 0.0)), Vector3::zeros());
        assert!((t.flow_per_newton() - 1.0 / (6000.0 * 9.80665)).abs() < 1e-20);
    }
}
