//! Scenarios written in code, validated exactly as a file is: a builder over
//! the file's own types ([`super::schema`]), so nothing a TOML file could not
//! say can be said here and every value passes the same checks.
//!
//! ```
//! use ffsim::scenario::builder::ScenarioBuilder;
//! use ffsim::scenario::presets::Preset;
//! use ffsim::scenario::schema::GravityKind;
//!
//! // The sample mission, one hour, point-mass gravity.
//! let scenario = ScenarioBuilder::preset(Preset::FormationKeeping)
//!     .unwrap()
//!     .duration_s(3600.0)
//!     .edit(|f| f.gravity.model = GravityKind::PointMass)
//!     .edit(|f| f.gravity.degree = None)
//!     .build()
//!     .unwrap();
//! assert_eq!(scenario.duration_s, 3600.0);
//! ```

use super::presets::Preset;
use super::schema::{
    ChiefSection, DeputySection, GravitySection, IntegratorSection, OrbitSection, SafetySection, ScenarioFile,
    SpacecraftSection,
};
use super::{validate, Scenario, ScenarioError};

/// A scenario being written in code.
#[derive(Debug, Clone)]
pub struct ScenarioBuilder {
    file: ScenarioFile,
    source: String,
}

impl ScenarioBuilder {
    /// A scenario from `epoch_utc` (ISO 8601, UTC) for `duration_s`, a row
    /// every `output_interval_s`, around `chief`; no deputies yet.
    pub fn new(epoch_utc: &str, duration_s: f64, output_interval_s: f64, chief: ChiefSection) -> Self {
        Self::from_file(ScenarioFile {
            name: None,
            epoch_utc: epoch_utc.to_string(),
            duration_s,
            output_interval_s,
            gravity: GravitySection::default(),
            integrator: IntegratorSection::default(),
            chief,
            deputies: Vec::new(),
            control_period_s: None,
            safety: SafetySection::default(),
            environment: Default::default(),
        })
    }

    /// Start from a file's content.
    pub fn from_file(file: ScenarioFile) -> Self {
        Self { file, source: "<built in code>".to_string() }
    }

    /// Start from a shipped scenario.
    pub fn preset(preset: Preset) -> Result<Self, ScenarioError> {
        Ok(Self { file: preset.file()?, source: preset.file_name().to_string() })
    }

    /// How error messages name the scenario.
    pub fn source(mut self, source: &str) -> Self {
        self.source = source.to_string();
        self
    }

    pub fn name(mut self, name: &str) -> Self {
        self.file.name = Some(name.to_string());
        self
    }

    pub fn duration_s(mut self, duration_s: f64) -> Self {
        self.file.duration_s = duration_s;
        self
    }

    pub fn output_interval_s(mut self, interval_s: f64) -> Self {
        self.file.output_interval_s = interval_s;
        self
    }

    pub fn control_period_s(mut self, period_s: f64) -> Self {
        self.file.control_period_s = Some(period_s);
        self
    }

    pub fn gravity(mut self, gravity: GravitySection) -> Self {
        self.file.gravity = gravity;
        self
    }

    pub fn integrator(mut self, integrator: IntegratorSection) -> Self {
        self.file.integrator = integrator;
        self
    }

    pub fn safety(mut self, safety: SafetySection) -> Self {
        self.file.safety = safety;
        self
    }

    /// Add a deputy.
    pub fn deputy(mut self, deputy: DeputySection) -> Self {
        self.file.deputies.push(deputy);
        self
    }

    /// Change anything else.
    pub fn edit(mut self, change: impl FnOnce(&mut ScenarioFile)) -> Self {
        change(&mut self.file);
        self
    }

    /// The scenario as it stands (e.g. to write it: [`ScenarioFile::to_toml`]).
    pub fn file(&self) -> &ScenarioFile {
        &self.file
    }

    /// Validate.
    pub fn build(&self) -> Result<Scenario, ScenarioError> {
        validate(self.file.clone(), &self.source)
    }
}

impl OrbitSection {
    /// A circular orbit of radius `semi_major_axis_km` at `inclination_deg`
    /// (the other angles 0).
    pub fn circular(semi_major_axis_km: f64, inclination_deg: f64) -> Self {
        Self {
            semi_major_axis_km: Some(semi_major_axis_km),
            eccentricity: Some(0.0),
            perigee_altitude_km: None,
            apogee_altitude_km: None,
            inclination_deg,
            raan_deg: 0.0,
            arg_perigee_deg: 0.0,
            true_anomaly_deg: 0.0,
        }
    }
}

impl SpacecraftSection {
    /// Mass (kg) and principal moments (kg·m², body axes the principal axes).
    pub fn new(mass_kg: f64, principal_moments_kg_m2: [f64; 3]) -> Self {
        let [a, b, c] = principal_moments_kg_m2;
        Self {
            mass_kg,
            inertia_kg_m2: vec![vec![a, 0.0, 0.0], vec![0.0, b, 0.0], vec![0.0, 0.0, c]],
            panels: Vec::new(),
            residual_dipole_a_m2: None,
        }
    }
}

impl ChiefSection {
    /// A chief on `orbit` with `spacecraft`, aligned with its Hill frame.
    pub fn new(orbit: OrbitSection, spacecraft: SpacecraftSection) -> Self {
        Self { orbit, spacecraft, attitude: Default::default() }
    }
}

impl DeputySection {
    /// An uncontrolled deputy at `position_hill_m` with `velocity_hill_m_s`
    /// (the chief's spacecraft and Hill-aligned attitude).
    pub fn at(position_hill_m: [f64; 3], velocity_hill_m_s: [f64; 3]) -> Self {
        Self {
            name: None,
            position_hill_m: position_hill_m.to_vec(),
            velocity_hill_m_s: velocity_hill_m_s.to_vec(),
            spacecraft: None,
            attitude: Default::default(),
            guidance: None,
            control: None,
            actuators: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A builder scenario is validated like a file: the same errors, with
    /// key paths; and its TOML reads back to the same scenario.
    #[test]
    fn built_scenarios_are_validated_like_files() {
        let chief =
            ChiefSection::new(OrbitSection::circular(7000.0, 51.6), SpacecraftSection::new(100.0, [10.0, 12.0, 14.0]));
        let builder = ScenarioBuilder::new("2026-03-20T12:00:00", 600.0, 60.0, chief)
            .name("built")
            .deputy(DeputySection::at([0.0, 100.0, 0.0], [0.0, 0.0, 0.0]));
        let scenario = builder.build().unwrap();
        assert_eq!((scenario.name.as_str(), scenario.deputies.len()), ("built", 1));
        let back = Scenario::from_toml(&builder.file().to_toml(), "<built in code>").unwrap();
        assert_eq!(back, scenario);

        let bad = builder.clone().deputy(DeputySection::at([0.0, -100.0, 0.0], [0.0; 3])).edit(|f| {
            f.deputies[1].position_hill_m.push(7.0);
        });
        let e = bad.build().unwrap_err();
        assert_eq!(e.key, "deputy[1].position_hill_m");
        assert!(e.detail.contains("expected 3"), "{e}");
        let e = builder.duration_s(-1.0).build().unwrap_err();
        assert_eq!(e.key, "duration_s");
    }
}
