use super::*;
use crate::astro::propagation::propagate_two_body;
use crate::astro::rotation::Mrp;
use crate::scenario::Scenario;
use nalgebra::Vector3;

fn scenario(extra_deputy: &str, integrator: &str) -> Scenario {
    let text = format!(
        r#"
name = "unit"
epoch_utc = "2026-03-20T12:00:00"
duration_s = 5400.0
output_interval_s = 600.0
[gravity]
model = "point_mass"
{integrator}
[chief.orbit]
semi_major_axis_km = 7000.0
eccentricity = 0.05
inclination_deg = 51.6
raan_deg = 20.0
arg_perigee_deg = 30.0
true_anomaly_deg = 40.0
[chief.spacecraft]
mass_kg = 100.0
inertia_kg_m2 = [[10.0, 0.0, 0.0], [0.0, 12.0, 0.0], [0.0, 0.0, 14.0]]
[[deputy]]
name = "d1"
position_hill_m = [10.0, 200.0, -30.0]
velocity_hill_m_s = [0.01, -0.02, 0.03]
[deputy.attitude]
reference = "eci"
mrp = [0.1, 0.2, -0.3]
angular_velocity_deg_s = [0.5, -0.2, 1.0]
{extra_deputy}
"#
    );
    Scenario::from_toml(&text, "unit.toml").unwrap()
}

/// `run_to_directory` with no interrupt and no progress display.
fn write(s: &Scenario, dir: &std::path::Path) -> Result<RunSummary, SimError> {
    run_to_directory(s, dir, &RunOptions::default(), &mut |_| {})
}

#[test]
fn initial_state_reproduces_the_scenario() {
    let s = scenario("", "");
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
    let s = scenario("", "[integrator]\nmethod = \"dp87\"\nrelative_tolerance = 1e-13\nabsolute_tolerance = 1e-12");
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
    let s = scenario("", "[integrator]\nmethod = \"rk4\"\nstep_s = 10.0");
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

#[test]
fn numerical_failure_keeps_rows_and_reports_the_time() {
    // A second deputy placed at the Earth's centre (to rounding): its gravity is
    // singular, the adaptive step collapses and the run must stop, not hang.
    let r_chief = 7000e3 * (1.0 - 0.05 * 0.05) / (1.0 + 0.05 * 40f64.to_radians().cos());
    let bad = format!(
        "[[deputy]]\nname = \"doomed\"\nposition_hill_m = [{}, 0.0, 0.0]\nvelocity_hill_m_s = [0.0, 0.0, 0.0]",
        -r_chief
    );
    let s = scenario(&bad, "[safety]\nmax_range_m = 1e8");
    let dir = std::env::temp_dir().join(format!("ffsim-sim-failure-{}", std::process::id()));
    let summary = write(&s, &dir).unwrap();
    assert_eq!(summary.status, RunStatus::Failed);
    let error = summary.error.clone().unwrap();
    assert!(error.contains("underflow") && error.contains("t = 0"), "{error}");
    assert_eq!(summary.output_rows, 1);
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    assert_eq!(csv.lines().count(), 2, "header and the t = 0 row");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(json["status"], "failed");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn writes_trajectory_and_summary() {
    let s = scenario("", "[integrator]\nmethod = \"rk4\"\nstep_s = 10.0");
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
    let s = scenario("", "[integrator]\nmethod = \"rk4\"\nstep_s = 10.0");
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
    std::fs::remove_file(&blocker).unwrap();
}
