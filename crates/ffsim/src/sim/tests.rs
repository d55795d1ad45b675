use super::*;
use crate::astro::propagation::propagate_two_body;
use crate::astro::rotation::Mrp;
use crate::scenario::schema::{
    AttitudeReferenceKind, AttitudeSection, ChiefSection, DeputySection, GravityKind, GravitySection,
    IntegratorSection, MethodKind, OrbitSection, ScenarioFile, SpacecraftSection,
};
use crate::scenario::{Scenario, ScenarioBuilder};
use nalgebra::Vector3;

/// The runner's test scenario: an eccentric chief (e = 0.05) and one deputy
/// whose attitude is given against ECI, point-mass gravity, 1.5 h, edited by
/// `edit` (the builder, validated like a file).
fn scenario(edit: impl FnOnce(&mut ScenarioFile)) -> Scenario {
    let orbit = OrbitSection {
        eccentricity: Some(0.05),
        raan_deg: 20.0,
        arg_perigee_deg: 30.0,
        true_anomaly_deg: 40.0,
        ..OrbitSection::circular(7000.0, 51.6)
    };
    let mut deputy = DeputySection::at([10.0, 200.0, -30.0], [0.01, -0.02, 0.03]);
    deputy.name = Some("d1".into());
    deputy.attitude = AttitudeSection {
        reference: AttitudeReferenceKind::Eci,
        mrp: Some(vec![0.1, 0.2, -0.3]),
        angular_velocity_deg_s: Some(vec![0.5, -0.2, 1.0]),
    };
    ScenarioBuilder::new(
        "2026-03-20T12:00:00",
        5400.0,
        600.0,
        ChiefSection::new(orbit, SpacecraftSection::new(100.0, [10.0, 12.0, 14.0])),
    )
    .name("unit")
    .gravity(GravitySection { model: GravityKind::PointMass, degree: None, order: None, field: None })
    .deputy(deputy)
    .edit(edit)
    .build()
    .unwrap()
}

/// RK4 at `step_s`.
fn rk4(f: &mut ScenarioFile, step_s: f64) {
    f.integrator = IntegratorSection { method: MethodKind::Rk4, step_s: Some(step_s), ..Default::default() };
}

/// `run_to_directory` with no interrupt and no progress display.
fn write(s: &Scenario, dir: &std::path::Path) -> Result<RunSummary, SimError> {
    run_to_directory(s, dir, &RunOptions::default(), &mut |_| {})
}

#[test]
fn initial_state_reproduces_the_scenario() {
    let s = scenario(|_| {});
    let sim = Simulation::new(&s).unwrap();
    let snap = sim.snapshot().unwrap();
    let d = &snap.deputies[0];
    assert!((d.position_hill - s.deputies[0].position_hill_m).norm() < 1e-9);
    assert!((d.velocity_hill - s.deputies[0].velocity_hill_m_s).norm() < 1e-12);
    // Deputy attitude was given against ECI: σ_BN and ω_BN as written.
    assert!((d.body.mrp - Vector3::new(0.1, 0.2, -0.3)).norm() < 1e-14);
    assert!((d.body.angular_velocity_body - Vector3::new(0.5, -0.2, 1.0).map(f64::to_radians)).norm() < 1e-15);
    // Chief defaults to the Hill frame: [BN] = [HN] and ω_BN = ω_HN = (0, 0, h/r²) for a point mass.
    let (r, v) = (snap.chief_position_eci, snap.chief_velocity_eci);
    let body_from_eci = Mrp::from_vector(snap.chief_body.mrp).to_dcm();
    assert!((body_from_eci.apply(&r) - Vector3::new(r.norm(), 0.0, 0.0)).norm() < 1e-6);
    let rate = r.cross(&v).norm() / r.norm_squared();
    assert!((snap.chief_body.angular_velocity_body - Vector3::new(0.0, 0.0, rate)).norm() < 1e-18);
}

#[test]
fn chief_matches_universal_variable_propagation() {
    let s = scenario(|f| {
        f.integrator.relative_tolerance = Some(1e-13);
        f.integrator.absolute_tolerance = Some(1e-12);
    });
    let mut rows = Vec::new();
    let summary = run(&s, |snap| {
        rows.push(snap.clone());
        Ok(())
    })
    .unwrap();
    assert_eq!(summary.status, RunStatus::Completed);
    assert_eq!(summary.output_rows, 10);
    let (r0, v0) = (rows[0].chief_position_eci, rows[0].chief_velocity_eci);
    for row in &rows {
        let (r, v) = propagate_two_body(crate::astro::constants::GM_EARTH, &r0, &v0, row.time_s).unwrap();
        assert!(
            (row.chief_position_eci - r).norm() < 1e-4,
            "t = {}: {}",
            row.time_s,
            (row.chief_position_eci - r).norm()
        );
        assert!((row.chief_velocity_eci - v).norm() < 1e-7);
    }
}

#[test]
fn same_scenario_same_output() {
    let s = scenario(|f| rk4(f, 10.0));
    let collect = || {
        let mut rows = Vec::new();
        run(&s, |snap| {
            rows.push(snap.clone());
            Ok(())
        })
        .unwrap();
        rows
    };
    assert_eq!(collect(), collect());
}

/// A numerical stop (here the step limit per output) keeps the rows
/// written and ends with a row at the stop, the summary's final state.
#[test]
fn a_numerical_stop_keeps_rows_and_writes_the_stop_state() {
    let s = scenario(|f| {
        f.integrator.relative_tolerance = Some(1e-13);
        f.safety.max_steps_per_output = Some(3);
    });
    let dir = std::env::temp_dir().join(format!("ffsim-sim-failure-{}", std::process::id()));
    let summary = write(&s, &dir).unwrap();
    assert_eq!(summary.status, RunStatus::Failed);
    let error = summary.error.clone().unwrap();
    assert!(error.contains("safety.max_steps_per_output"), "{error}");
    let stop = summary.stop.as_ref().unwrap();
    assert_eq!(stop.kind, "integration");
    assert!(stop.time_s > 0.0 && stop.time_s < 600.0, "{stop:?}");
    assert_eq!(summary.output_rows, 2, "t = 0 and the stop");
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "header, t = 0 and the stop");
    let last: Vec<f64> = csv.lines().last().unwrap().split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(last[0], stop.time_s);
    let d = &summary.deputies[0];
    let hill = Vector3::from(d.final_position_hill_m);
    assert_eq!(hill.norm(), d.final_range_m);
    assert!((d.final_range_m - d.initial_range_m).abs() > 0.0, "the final state is the stop's, not t = 0");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(json["status"], "failed");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A deputy that falls to the ground stops the run there, with its rows.
#[test]
fn a_deputy_under_the_ground_stops_the_run() {
    // The chief is 552 km up at t = 0; the deputy 30 km up, 522 km below
    // it, moving with the Hill frame: too slow for its height, it falls.
    let s = scenario(|f| {
        let r = 7000e3 * (1.0 - 0.05 * 0.05) / (1.0 + 0.05 * 40f64.to_radians().cos());
        let latitude = (51.6f64.to_radians().sin() * 70f64.to_radians().sin()).asin();
        let (a, b) = (6_378_136.3, 6_356_751.6);
        let ground = a * b / (b * b * latitude.cos().powi(2) + a * a * latitude.sin().powi(2)).sqrt();
        let mut falling = DeputySection::at([-(r - ground - 30e3), 0.0, 0.0], [0.0; 3]);
        falling.name = Some("falling".into());
        f.deputies.push(falling);
        f.safety.max_range_m = Some(1e7);
        f.output_interval_s = 60.0;
    });
    let summary = run(&s, |_| Ok(())).unwrap();
    assert_eq!(summary.status, RunStatus::Failed);
    let stop = summary.stop.as_ref().unwrap();
    assert_eq!(stop.kind, "below_surface");
    let error = summary.error.clone().unwrap();
    assert!(error.starts_with("falling is ") && error.contains("below the Earth's surface"), "{error}");
    assert!(stop.time_s > 60.0 && stop.time_s < 1800.0, "{stop:?}");
}

#[test]
fn writes_trajectory_and_summary() {
    let s = scenario(|f| rk4(f, 10.0));
    let dir = std::env::temp_dir().join(format!("ffsim-sim-ok-{}", std::process::id()));
    let summary = write(&s, &dir).unwrap();
    assert_eq!(summary.status, RunStatus::Completed);
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + summary.output_rows);
    assert!(csv.starts_with("t_s,chief_x_eci_m,"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(json["status"], "completed");
    assert_eq!(json["deputies"][0]["name"], "d1");
    assert!(summary.to_text().contains("d1: range"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// An output folder is written safely: the summary says "running" before
/// the run (so an old summary is never taken for the new run's) and is
/// replaced at the end; a symbolic link planted at trajectory.csv is
/// replaced, not followed; an unwritable folder fails before the run.
#[test]
fn outputs_are_written_safely() {
    let s = scenario(|f| rk4(f, 10.0));
    let dir = std::env::temp_dir().join(format!("ffsim-sim-safe-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // An old run's summary and a planted link to a file that must survive.
    std::fs::write(dir.join("summary.json"), "{\"status\": \"completed\", \"output_rows\": 1441}").unwrap();
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "keep me").unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(&victim, dir.join("trajectory.csv")).unwrap();
    let mut seen_running = false;
    let summary = run_to_directory(&s, &dir, &RunOptions::default(), &mut |_| {
        let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
        seen_running |= text.contains("\"status\": \"running\"");
    })
    .unwrap();
    assert!(seen_running, "summary.json says running while the run goes");
    assert_eq!(summary.status, RunStatus::Completed);
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me", "the link was not followed");
    assert!(!std::fs::symlink_metadata(dir.join("trajectory.csv")).unwrap().file_type().is_symlink());
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!((json["status"].as_str(), json["output_rows"].as_u64()), (Some("completed"), Some(10)));
    std::fs::remove_dir_all(&dir).unwrap();
    // A folder that cannot be created (a file is in the way): an error
    // before any run.
    let blocker = std::env::temp_dir().join(format!("ffsim-sim-blocker-{}", std::process::id()));
    std::fs::write(&blocker, "").unwrap();
    assert!(matches!(write(&s, &blocker.join("out")), Err(SimError::Io { .. })));
    // The output folder given is a file: said so.
    let e = write(&s, &blocker).unwrap_err();
    assert!(e.to_string().contains("exists and is not a folder"), "{e}");
    std::fs::remove_file(&blocker).unwrap();
    // summary.json cannot be replaced (a folder is in the way): an error,
    // and no summary.json.partial left behind.
    std::fs::create_dir_all(dir.join("summary.json")).unwrap();
    assert!(matches!(write(&s, &dir), Err(SimError::Io { .. })));
    assert!(!dir.join("summary.json.partial").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A force model's declared discontinuity is an integration boundary: no
/// step straddles it (the Orekit `ForceModel` pattern). The model below
/// switches on at 12.345 s and records the times it is evaluated at; with
/// RK4 at 10 s, a step from 10 s to 20 s would evaluate at 15 s and 20 s
/// without ever stopping at 12.345 s.
#[test]
fn a_force_models_switching_time_is_landed_on() {
    use crate::env::{ForceModel, SpacecraftState};
    use std::sync::{Arc, Mutex};

    #[derive(Debug)]
    struct Switched {
        at: f64,
        seen: Arc<Mutex<Vec<f64>>>,
    }
    impl ForceModel for Switched {
        fn name(&self) -> &str {
            "switched"
        }
        fn acceleration_eci(&self, state: &SpacecraftState) -> Vector3<f64> {
            self.seen.lock().unwrap().push(state.time_s);
            if state.time_s >= self.at {
                Vector3::new(1e-6, 0.0, 0.0)
            } else {
                Vector3::zeros()
            }
        }
        fn switching_times(&self, t0: f64, t1: f64, out: &mut Vec<f64>) {
            if t0 < self.at && self.at <= t1 {
                out.push(self.at);
            }
        }
    }
    let s = scenario(|f| rk4(f, 10.0));
    let seen = Arc::new(Mutex::new(Vec::new()));
    let mut sim = Simulation::new(&s).unwrap();
    sim.dynamics_mut().add_force(Box::new(Switched { at: 12.345, seen: seen.clone() }));
    let summary = sim.run(&s, &RunOptions::default(), &mut |_| {}, |_| Ok(()), std::time::Instant::now()).unwrap();
    assert_eq!(summary.status, RunStatus::Completed);
    let seen = seen.lock().unwrap();
    assert!(seen.contains(&12.345), "the integration stopped at the switch");
    // Every evaluation before the switch is of a step that ended at or
    // before it: nothing between 12.345 and 20 except from steps after it.
    let first_after = seen.iter().position(|t| *t > 12.345).unwrap();
    assert!(seen[..first_after].iter().all(|t| *t <= 12.345), "{:?}", &seen[..first_after.min(20)]);
}

/// A segment that starts within the timeline's coincidence of the tick
/// (a valve closing a few ulps after it, late in a long run) has no edge of
/// its own: the tick applies it at once instead of holding the first one.
#[test]
fn a_segment_starting_at_the_tick_is_applied_at_once() {
    let s = crate::scenario::presets::Preset::FormationKeepingColdGas.file().unwrap();
    let s = crate::scenario::validate(s, "cold gas").unwrap();
    let mut sim = Simulation::new(&s).unwrap();
    sim.tick().unwrap();
    let d = &mut sim.deputies[0];
    let first = d.schedule.segments[0];
    let mut closing = first;
    closing.start_s = first.start_s + 1e-300;
    closing.force_body = Vector3::new(0.0, 0.0, 1e-3);
    d.schedule.segments.insert(1, closing);
    d.segment = 0;
    sim.catch_up(0);
    assert!(sim.deputies[0].segment >= 1);
    assert_eq!(sim.deputies[0].force, sim.deputies[0].schedule.segments[sim.deputies[0].segment].force_body);
}
