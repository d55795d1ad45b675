//! The shipped scenarios (`scenarios/*.toml`), embedded: a user's starting
//! point in code and the one set of fixtures the tests and benchmarks start
//! from (edited as [`ScenarioFile`] values, then validated like any file).

use super::schema::ScenarioFile;
use super::ScenarioError;

/// A shipped scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preset {
    /// `leo-formation-keeping.toml`: the sample mission (the embedded default).
    FormationKeeping,
    /// `leo-orbital-reconfiguration.toml`.
    OrbitalReconfiguration,
    /// `leo-attitude-reconfiguration.toml`.
    AttitudeReconfiguration,
    /// `leo-trailing.toml`.
    Trailing,
    /// `leo-pair.toml`: an uncontrolled pair.
    Pair,
    /// `leo-formation-keeping-feep.toml`: the sample mission, FEEP thrusters.
    FormationKeepingFeep,
    /// `leo-formation-keeping-hall.toml`: the sample mission, Hall thrusters.
    FormationKeepingHall,
    /// `leo-formation-keeping-cold-gas.toml`: the sample mission, pulsed cold gas.
    FormationKeepingColdGas,
    /// `leo-orbital-reconfiguration-hydrazine.toml`.
    OrbitalReconfigurationHydrazine,
    /// `leo-trailing-hall.toml`.
    TrailingHall,
    /// `leo-formation-keeping-feep-environment.toml`: the FEEP mission in the
    /// full environment.
    FormationKeepingFeepEnvironment,
}

impl Preset {
    /// Every shipped scenario.
    pub const ALL: [Preset; 11] = [
        Preset::FormationKeeping,
        Preset::OrbitalReconfiguration,
        Preset::AttitudeReconfiguration,
        Preset::Trailing,
        Preset::Pair,
        Preset::FormationKeepingFeep,
        Preset::FormationKeepingHall,
        Preset::FormationKeepingColdGas,
        Preset::OrbitalReconfigurationHydrazine,
        Preset::TrailingHall,
        Preset::FormationKeepingFeepEnvironment,
    ];

    /// Its file name under `scenarios/`.
    pub fn file_name(&self) -> &'static str {
        match self {
            Self::FormationKeeping => "leo-formation-keeping.toml",
            Self::OrbitalReconfiguration => "leo-orbital-reconfiguration.toml",
            Self::AttitudeReconfiguration => "leo-attitude-reconfiguration.toml",
            Self::Trailing => "leo-trailing.toml",
            Self::Pair => "leo-pair.toml",
            Self::FormationKeepingFeep => "leo-formation-keeping-feep.toml",
            Self::FormationKeepingHall => "leo-formation-keeping-hall.toml",
            Self::FormationKeepingColdGas => "leo-formation-keeping-cold-gas.toml",
            Self::OrbitalReconfigurationHydrazine => "leo-orbital-reconfiguration-hydrazine.toml",
            Self::TrailingHall => "leo-trailing-hall.toml",
            Self::FormationKeepingFeepEnvironment => "leo-formation-keeping-feep-environment.toml",
        }
    }

    /// Its text.
    pub fn toml(&self) -> &'static str {
        match self {
            Self::FormationKeeping => include_str!("../../../../scenarios/leo-formation-keeping.toml"),
            Self::OrbitalReconfiguration => include_str!("../../../../scenarios/leo-orbital-reconfiguration.toml"),
            Self::AttitudeReconfiguration => include_str!("../../../../scenarios/leo-attitude-reconfiguration.toml"),
            Self::Trailing => include_str!("../../../../scenarios/leo-trailing.toml"),
            Self::Pair => include_str!("../../../../scenarios/leo-pair.toml"),
            Self::FormationKeepingFeep => include_str!("../../../../scenarios/leo-formation-keeping-feep.toml"),
            Self::FormationKeepingHall => include_str!("../../../../scenarios/leo-formation-keeping-hall.toml"),
            Self::FormationKeepingColdGas => include_str!("../../../../scenarios/leo-formation-keeping-cold-gas.toml"),
            Self::OrbitalReconfigurationHydrazine => {
                include_str!("../../../../scenarios/leo-orbital-reconfiguration-hydrazine.toml")
            }
            Self::TrailingHall => include_str!("../../../../scenarios/leo-trailing-hall.toml"),
            Self::FormationKeepingFeepEnvironment => {
                include_str!("../../../../scenarios/leo-formation-keeping-feep-environment.toml")
            }
        }
    }

    /// Parsed, not yet validated (to edit, then validate).
    pub fn file(&self) -> Result<ScenarioFile, ScenarioError> {
        ScenarioFile::parse(self.toml(), self.file_name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{validate, Scenario};

    /// Every preset parses and validates, and is the file on disk.
    #[test]
    fn every_preset_is_valid() {
        for preset in Preset::ALL {
            let file = preset.file().unwrap();
            let scenario = validate(file, preset.file_name()).unwrap();
            let path =
                std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(preset.file_name());
            let on_disk = Scenario::from_file(&path).unwrap();
            assert_eq!(Scenario { source: on_disk.source.clone(), ..scenario }, on_disk, "{preset:?}");
        }
    }
}
