//! 200 dispersed initial errors in the sample formation-keeping mission
//! (issue #4): position up to 10 m per axis, attitude up to 30° about a random
//! axis, rates up to 1 deg/s per axis, about the target at the epoch; zonal
//! J2..J6 truth, the J2-free target, SDRE at 1 Hz, perfect knowledge, ideal
//! actuation. Every case must settle (position within 1 mm and attitude
//! within 0.01°) and stay settled; the worst settling time (observed 970 s)
//! is asserted near. Seeded (`ffsim::random`), two threads.

mod common;

use ffsim::astro::constants::GM_EARTH;
use ffsim::astro::rotation::{Dcm, Mrp};
use ffsim::gnc::guidance::Guidance;
use ffsim::gnc::model::ChiefState;
use ffsim::random::SeededRng;
use ffsim::scenario::presets::Preset;
use ffsim::scenario::schema::{AttitudeReferenceKind, ScenarioFile};
use ffsim::scenario::{validate, Scenario};
use ffsim::sim::{run, RunStatus};
use nalgebra::{Matrix3, Vector3};

const CASES: usize = 200;
const DURATION_S: f64 = 2000.0;

fn base() -> ScenarioFile {
    common::preset_file(Preset::FormationKeeping, |f| {
        f.duration_s = DURATION_S;
        f.output_interval_s = DURATION_S;
        let c = common::control(f, 0);
        c.settling_time_s = Some(1500.0);
        c.settle_position_m = Some(0.001);
        c.settle_attitude_deg = Some(0.01);
    })
}

/// The target at the epoch and the chief's Hill frame rate there (the same
/// for every case).
fn target_at_epoch(base: &ScenarioFile) -> (ffsim::gnc::model::TargetState, Vector3<f64>) {
    let plain = validate(base.clone(), "leo-formation-keeping.toml").unwrap();
    let (position, velocity) = plain.chief.elements.to_cartesian(GM_EARTH).unwrap();
    let chief = ChiefState::keplerian(GM_EARTH, position, velocity).view().unwrap();
    let config = &plain.deputies[0].control.as_ref().unwrap().flight_software.guidance;
    (Guidance::new(config).evaluate(0.0, &chief).unwrap(), chief.hill.angular_velocity_hill)
}

/// The base scenario with deputy 0 started at the target plus the given
/// errors (position, attitude about `axis` by `angle`, rate).
fn dispersed(
    base: &ScenarioFile,
    at_epoch: &(ffsim::gnc::model::TargetState, Vector3<f64>),
    e_p: Vector3<f64>,
    axis: Vector3<f64>,
    angle: f64,
    e_w: Vector3<f64>,
) -> Scenario {
    let (target, hill_rate) = at_epoch;
    // [BT] for the error rotation, [BH] = [BT][TH]; rates relative to H.
    let bt = *Mrp::from_vector(axis.normalize() * (angle / 4.0).tan()).to_dcm().matrix();
    let th: Matrix3<f64> = target.hill_from_target.transpose();
    let bh = bt * th;
    let omega_th = target.rates.omega - th * hill_rate;
    let mut file = base.clone();
    let deputy = &mut file.deputies[0];
    deputy.position_hill_m = (target.position + e_p).as_slice().to_vec();
    deputy.velocity_hill_m_s = target.velocity.as_slice().to_vec();
    deputy.attitude.reference = AttitudeReferenceKind::Hill;
    deputy.attitude.mrp = Some(Mrp::from_dcm(&Dcm::from_matrix_unchecked(bh)).vector().as_slice().to_vec());
    deputy.attitude.angular_velocity_deg_s = Some((bt * omega_th + e_w).map(f64::to_degrees).as_slice().to_vec());
    validate(file, "leo-formation-keeping.toml").unwrap()
}

#[test]
fn every_dispersed_case_settles() {
    let base = base();
    let at_epoch = target_at_epoch(&base);
    let mut rng = SeededRng::new(0x5eed_0fd1_5e75_1234);
    let cases: Vec<_> = (0..CASES)
        .map(|_| {
            let e_p = rng.vector(10.0);
            let axis = rng.vector(1.0);
            let angle = (rng.symmetric() * 0.5 + 0.5) * 30f64.to_radians();
            let e_w = rng.vector(1f64.to_radians());
            dispersed(&base, &at_epoch, e_p, axis, angle, e_w)
        })
        .collect();
    let results: Vec<(usize, Option<f64>, f64, f64)> = std::thread::scope(|scope| {
        let handles: Vec<_> = cases
            .chunks(CASES / 2)
            .enumerate()
            .map(|(half, chunk)| {
                scope.spawn(move || {
                    chunk
                        .iter()
                        .enumerate()
                        .map(|(i, s)| {
                            let case = half * CASES / 2 + i;
                            let summary = run(s, |_| Ok(())).unwrap_or_else(|e| panic!("case {case}: {e}"));
                            assert_eq!(summary.status, RunStatus::Completed, "case {case}: {:?}", summary.error);
                            let m = summary.deputies[0].control.as_ref().unwrap().metrics;
                            (case, m.settling_time_s, m.position_error_max_m, m.attitude_error_max_rad)
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    let mut worst = (0, 0.0);
    for (case, settled, position_max, attitude_max) in &results {
        let t = settled.unwrap_or_else(|| {
            panic!("case {case} did not settle: max errors {position_max:e} m, {attitude_max:e} rad")
        });
        if t > worst.1 {
            worst = (*case, t);
        }
    }
    println!("{CASES} dispersed cases settled; worst settling time {:.0} s (case {})", worst.1, worst.0);
    assert!(worst.1 > 900.0 && worst.1 < 1050.0, "worst settling time {} s", worst.1);
}
