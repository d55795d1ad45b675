//! The fixtures of the integration tests and benchmarks: the shipped
//! scenarios ([`ffsim::scenario::presets`]) edited as values, never as text.
#![allow(dead_code)]

use ffsim::scenario::presets::Preset;
use ffsim::scenario::schema::{
    ControlSection, GravityKind, GravitySection, ModelGravityKind, ScenarioFile, TranslationKind,
};
use ffsim::scenario::{validate, Scenario};
use ffsim::sim::summary::ControlSummary;
use ffsim::sim::{run, RunStatus, RunSummary};

/// A shipped scenario, edited.
pub fn preset(preset: Preset, edit: impl FnOnce(&mut ScenarioFile)) -> Scenario {
    let mut file = preset.file().expect("the shipped scenario parses");
    edit(&mut file);
    validate(file, preset.file_name()).unwrap_or_else(|e| panic!("{e}"))
}

/// The same, not validated (to check a rejection).
pub fn preset_file(preset: Preset, edit: impl FnOnce(&mut ScenarioFile)) -> ScenarioFile {
    let mut file = preset.file().expect("the shipped scenario parses");
    edit(&mut file);
    file
}

/// Point-mass gravity in the truth.
pub fn point_mass(f: &mut ScenarioFile) {
    f.gravity = GravitySection { model: GravityKind::PointMass, degree: None };
}

/// Zonal J2..J6 in the truth.
pub fn zonal(f: &mut ScenarioFile) {
    f.gravity = GravitySection { model: GravityKind::Zonal, degree: Some(6) };
}

/// Deputy `k`'s control section.
pub fn control(f: &mut ScenarioFile, k: usize) -> &mut ControlSection {
    f.deputies[k].control.as_mut().expect("a controlled deputy")
}

/// The first deputy's target made the Keplerian relative orbit of the same
/// size, with a Keplerian flight software.
pub fn keplerian(f: &mut ScenarioFile) {
    f.deputies[0].guidance.as_mut().unwrap().translation.kind = TranslationKind::RelativeOrbit;
    control(f, 0).model_gravity = ModelGravityKind::Keplerian;
}

/// Run to the end; a failed run fails the test with its cause.
pub fn completed(scenario: &Scenario) -> RunSummary {
    let summary = run(scenario, |_| Ok(())).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(summary.status, RunStatus::Completed, "{:?}", summary.error);
    summary
}

/// Deputy `k`'s control summary.
pub fn control_of(summary: &RunSummary, k: usize) -> ControlSummary {
    summary.deputies[k].control.clone().expect("a controlled deputy")
}

/// One arcsecond, rad.
pub const ARCSEC: f64 = std::f64::consts::PI / 180.0 / 3600.0;
