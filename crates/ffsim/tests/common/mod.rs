//! The fixtures of the integration tests and benchmarks: the shipped
//! scenarios ([`ffsim::scenario::presets`]) edited as values, never as text.
#![allow(dead_code)]

use ffsim::astro::constants::GM_EARTH;
use ffsim::astro::rotation::{Dcm, Mrp};
use ffsim::gnc::control::{Design, SdreSettings, SdreWeights};
use ffsim::gnc::guidance::Guidance;
use ffsim::gnc::model::sdc::BodyModel;
use ffsim::gnc::model::ChiefState;
use ffsim::gnc::model::{ActuationModel, ChiefMotion, TargetRates, TargetState};
use ffsim::scenario::presets::Preset;
use ffsim::scenario::schema::{
    AttitudeReferenceKind, ControlSection, GravityKind, GravitySection, ModelGravityKind, ScenarioFile, TranslationKind,
};
use ffsim::scenario::{validate, Scenario};
use ffsim::sim::summary::ControlSummary;
use ffsim::sim::{run, RunStatus, RunSummary};
use nalgebra::{DVector, Matrix3, Matrix3xX, Vector3};

/// A shipped scenario, edited.
pub fn preset(preset: Preset, edit: impl FnOnce(&mut ScenarioFile)) -> Scenario {
    let mut file = preset.file().expect("the shipped scenario parses");
    edit(&mut file);
    validate(file, preset.file_name()).unwrap_or_else(|e| panic!("{e}"))
}

/// A shipped scenario, edited, run for `duration_s`: every output row and the summary.
pub fn rows(
    preset_name: Preset,
    duration_s: f64,
    edit: impl FnOnce(&mut ScenarioFile),
) -> (Vec<ffsim::sim::snapshot::Snapshot>, RunSummary) {
    let s = preset(preset_name, |f| {
        f.duration_s = duration_s;
        edit(f);
    });
    let mut out = Vec::new();
    let summary = run(&s, |r| {
        out.push(r.clone());
        Ok(())
    })
    .unwrap();
    (out, summary)
}

/// The same, not validated (to check a rejection).
pub fn preset_file(preset: Preset, edit: impl FnOnce(&mut ScenarioFile)) -> ScenarioFile {
    let mut file = preset.file().expect("the shipped scenario parses");
    edit(&mut file);
    file
}

/// Point-mass gravity in the truth.
pub fn point_mass(f: &mut ScenarioFile) {
    f.gravity = GravitySection { model: GravityKind::PointMass, degree: None, order: None, field: None };
}

/// Zonal J2..J6 in the truth.
pub fn zonal(f: &mut ScenarioFile) {
    f.gravity = GravitySection { model: GravityKind::Zonal, degree: Some(6), order: None, field: None };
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

/// Twelve inputs: each axis of the ideal wrench as an opposed pair
/// (D = [d, −d] per axis, and G likewise).
pub fn opposed_pairs() -> ActuationModel {
    let ideal = ActuationModel::ideal_wrench();
    let (mut force, mut torque) = (Matrix3xX::zeros(12), Matrix3xX::zeros(12));
    for j in 0..6 {
        force.set_column(2 * j, &ideal.force().column(j));
        force.set_column(2 * j + 1, &(-ideal.force().column(j)));
        torque.set_column(2 * j, &ideal.torque().column(j));
        torque.set_column(2 * j + 1, &(-ideal.torque().column(j)));
    }
    ActuationModel::new(force, torque).expect("the pairs span force and torque")
}

/// `sizes` of the six wrench inputs, each repeated for its opposed pair
/// ([`opposed_pairs`]) and multiplied by `scale`.
pub fn paired_sizes(sizes: &DVector<f64>, scale: f64) -> DVector<f64> {
    DVector::from_iterator(12, (0..12).map(|j| sizes[j / 2] * scale))
}

/// The SDRE update case of the tick benchmark and the allocation test: the
/// sample mission's deputy body, a hold point 100 m behind a circular chief
/// at 7078 km, the shipped weights with a 100 s scaling time.
pub struct HoldPointCase {
    pub body: BodyModel,
    pub chief: ChiefMotion,
    pub target: TargetState,
    pub settings: SdreSettings,
}

pub fn hold_point_case() -> HoldPointCase {
    let inertia = Matrix3::new(10.0, 0.2, 0.0, 0.2, 12.0, 0.1, 0.0, 0.1, 8.0);
    let radius = 7.078e6f64;
    let n_orb = (GM_EARTH / radius.powi(3)).sqrt();
    HoldPointCase {
        body: BodyModel { inertia, inertia_inverse: inertia.try_inverse().expect("a positive definite inertia") },
        chief: ChiefMotion { mu: GM_EARTH, radius, theta_dot: n_orb, theta_ddot: 0.0 },
        target: TargetState {
            position: Vector3::new(0.0, -100.0, 0.0),
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
            hill_from_target: Matrix3::identity(),
            rates: TargetRates { omega: Vector3::new(0.0, 0.0, n_orb), omega_dot: Vector3::zeros() },
        },
        settings: SdreSettings {
            design: Design::Sdre,
            weights: SdreWeights::for_wrench(0.1, 1e-3, 0.1f64.to_radians(), 0.01f64.to_radians(), 600.0, 0.01, 1e-3),
            update_every: 1,
            delay: false,
            scaling_time_s: 100.0,
            controllability_tolerance: 1e-9,
        },
    }
}

/// A deputy's initial errors about its target at the epoch.
#[derive(Debug, Clone, Copy)]
pub struct InitialErrors {
    /// Hill frame, m and m/s.
    pub position: Vector3<f64>,
    pub velocity: Vector3<f64>,
    /// The attitude error: a rotation by `angle` (rad) about `axis` (target axes).
    pub axis: Vector3<f64>,
    pub angle: f64,
    /// The rate error, body axes, rad/s.
    pub rate: Vector3<f64>,
}

/// Deputy 0's target at the epoch in `base` and the chief's Hill frame
/// rate there (the same for every case of a campaign).
pub fn target_at_epoch(base: &ScenarioFile) -> (TargetState, Vector3<f64>) {
    let plain = validate(base.clone(), "<dispersion base>").unwrap_or_else(|e| panic!("{e}"));
    let (position, velocity) = plain.chief.elements.to_cartesian(GM_EARTH).unwrap();
    let chief = ChiefState::keplerian(GM_EARTH, position, velocity).view().unwrap();
    let config = &plain.deputies[0].control.as_ref().unwrap().flight_software.guidance;
    (Guidance::new(config).evaluate(0.0, &chief).unwrap(), chief.hill.angular_velocity_hill)
}

/// `base` with deputy 0 started at its target plus `errors`.
pub fn dispersed(base: &ScenarioFile, at_epoch: &(TargetState, Vector3<f64>), errors: &InitialErrors) -> Scenario {
    let (target, hill_rate) = at_epoch;
    // [BT] for the error rotation, [BH] = [BT][TH]; rates relative to H.
    let bt = *Mrp::from_vector(errors.axis.normalize() * (errors.angle / 4.0).tan()).to_dcm().matrix();
    let th: Matrix3<f64> = target.hill_from_target.transpose();
    let bh = bt * th;
    let omega_th = target.rates.omega - th * hill_rate;
    let mut file = base.clone();
    let deputy = &mut file.deputies[0];
    deputy.position_hill_m = (target.position + errors.position).as_slice().to_vec();
    deputy.velocity_hill_m_s = (target.velocity + errors.velocity).as_slice().to_vec();
    deputy.attitude.reference = AttitudeReferenceKind::Hill;
    deputy.attitude.mrp = Some(Mrp::from_dcm(&Dcm::from_matrix_unchecked(bh)).vector().as_slice().to_vec());
    deputy.attitude.angular_velocity_deg_s =
        Some((bt * omega_th + errors.rate).map(f64::to_degrees).as_slice().to_vec());
    validate(file, "<dispersed case>").unwrap_or_else(|e| panic!("{e}"))
}

/// `f(index, item)` for every item, split over two threads (the machines
/// have two cores), the results in item order.
pub fn on_two_threads<T: Sync, R: Send>(items: &[T], f: impl Fn(usize, &T) -> R + Sync) -> Vec<R> {
    let half = items.len().div_ceil(2).max(1);
    let f = &f;
    std::thread::scope(|scope| {
        let handles: Vec<_> = items
            .chunks(half)
            .enumerate()
            .map(|(k, chunk)| {
                scope.spawn(move || chunk.iter().enumerate().map(|(i, x)| f(k * half + i, x)).collect::<Vec<_>>())
            })
            .collect();
        handles.into_iter().flat_map(|h| h.join().unwrap()).collect()
    })
}
