//! 200 dispersed initial errors in the sample formation-keeping mission
//! (issue #4): position up to 10 m per axis, attitude up to 30° about a random
//! axis, rates up to 1 deg/s per axis, about the target at the epoch; zonal
//! J2..J6 truth, the J2-free target, SDRE at 1 Hz, perfect knowledge, ideal
//! actuation. Every case must settle (position within 1 mm and attitude
//! within 0.01°) and stay settled; the worst settling time (observed 970 s)
//! is asserted near. Seeded (`ffsim::random`), two threads.

mod common;

use ffsim::random::SeededRng;
use ffsim::scenario::presets::Preset;
use ffsim::scenario::schema::ScenarioFile;
use ffsim::sim::{run, RunStatus};
use nalgebra::Vector3;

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

#[test]
fn every_dispersed_case_settles() {
    let base = base();
    let at_epoch = common::target_at_epoch(&base);
    let mut rng = SeededRng::new(0x5eed_0fd1_5e75_1234);
    let cases: Vec<_> = (0..CASES)
        .map(|_| {
            let e_p = rng.vector(10.0);
            let axis = rng.vector(1.0);
            let angle = (rng.symmetric() * 0.5 + 0.5) * 30f64.to_radians();
            let e_w = rng.vector(1f64.to_radians());
            let errors = common::InitialErrors { position: e_p, velocity: Vector3::zeros(), axis, angle, rate: e_w };
            common::dispersed(&base, &at_epoch, &errors)
        })
        .collect();
    let results: Vec<(usize, Option<f64>, f64, f64)> = common::on_two_threads(&cases, |case, s| {
        let summary = run(s, |_| Ok(())).unwrap_or_else(|e| panic!("case {case}: {e}"));
        assert_eq!(summary.status, RunStatus::Completed, "case {case}: {:?}", summary.error);
        let m = summary.deputies[0].control.as_ref().unwrap().metrics;
        (case, m.settling_time_s, m.position_error_max_m, m.attitude_error_max_rad)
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
