//! The closed loop through the runner: truth → ideal sensors → flight
//! software → ideal actuators → truth, on the shipped scenarios edited as
//! values (`tests/common`). Every number quoted in `docs/validation.md` for
//! these cases is measured here, with a bound near it.

mod common;

use common::*;
use ffsim::scenario::presets::Preset;
use ffsim::scenario::schema::{DesignKind, TranslationKind};
use ffsim::scenario::Scenario;
use ffsim::sim::{run, RunStatus};

/// With a Keplerian truth the relative-orbit target is natural and the loop
/// brings the 45 m / 75° initial error down to round-off (observed 3e-9 m,
/// 7e-10 rad RMS after 40 min): the controller, guidance, error state,
/// wrench application and metrics fit together.
#[test]
fn keplerian_truth_converges_to_the_target() {
    let scenario = preset(Preset::FormationKeeping, |f| {
        f.duration_s = 3600.0;
        point_mass(f);
        keplerian(f);
        control(f, 0).settling_time_s = Some(2400.0);
    });
    let c = control_of(&completed(&scenario), 0);
    let m = &c.metrics;
    eprintln!("{m:?}");
    assert_eq!((c.design, c.order, c.inputs, m.ticks), ("sdre", 12, 6, 3600));
    assert_eq!((c.knowledge, c.actuation, c.errors_from), ("ideal", "ideal", "truth"));
    assert!(m.position_error_rms_m < 5e-9, "{m:?}");
    assert!(m.attitude_error_rms_rad < 1.5e-9, "{m:?}");
    assert!(m.settling_time_s.unwrap() < 2400.0, "{m:?}");
    assert!(m.delta_v_m_s > 0.1 && m.delta_v_m_s < 2.0, "{m:?}");
    assert_eq!(c.gain_update_failures, 0);
    assert!(c.sdre_update_us_median > 0.0 && c.sdre_update_us_p99 >= c.sdre_update_us_median);
}

/// With J2..J6 in the truth (not in the SDC model, and not in the Keplerian
/// target) the error stays at the centimetre level (observed 2.6 cm RMS
/// after the first hour): the controller holds the formation against the
/// unmodelled differential gravity, and pays for it: 0.032 m/s per day
/// after settling, sixty times the J2-free sample mission's 0.00052
/// (`tests/shipped.rs`).
#[test]
fn zonal_truth_is_held_to_centimetres() {
    let scenario = preset(Preset::FormationKeeping, |f| {
        f.duration_s = 7200.0;
        keplerian(f);
    });
    let m = control_of(&completed(&scenario), 0).metrics;
    eprintln!("{m:?}");
    assert!(m.position_error_rms_m > 0.02 && m.position_error_rms_m < 0.03, "{m:?}");
    assert!(m.attitude_error_max_rad < 1e-4, "{m:?}");
    let per_day = m.delta_v_per_day_after_settling_m_s;
    assert!(per_day > 0.028 && per_day < 0.036, "{m:?}");
}

/// The textbook LQR baseline on the same case: one gain update in the run,
/// and it converges too (Keplerian truth), to 0.2 mm RMS (its linear
/// feed-forward leaves what the SDRE's nonlinear one cancels).
#[test]
fn the_lqr_baseline_runs_the_same_case() {
    let scenario = preset(Preset::FormationKeeping, |f| {
        f.duration_s = 3600.0;
        point_mass(f);
        keplerian(f);
        control(f, 0).design = DesignKind::Lqr;
        control(f, 0).settling_time_s = Some(2400.0);
    });
    let c = control_of(&completed(&scenario), 0);
    eprintln!("{:?}", c.metrics);
    assert_eq!((c.design, c.sdre_updates), ("lqr", 1));
    assert!(c.metrics.position_error_rms_m < 0.25e-3, "{:?}", c.metrics);
}

/// No torque authority: every gain update is reported, with its time, as
/// not controllable; the run completes without a NaN but says loudly that
/// the deputy flew on feed-forward alone. With `fail_on_gain_failure` the
/// first failed update ends the run as failed, with the cause.
#[test]
fn zero_torque_authority_is_reported() {
    let edit = |fail: bool| {
        move |f: &mut ffsim::scenario::schema::ScenarioFile| {
            f.duration_s = 30.0;
            point_mass(f);
            keplerian(f);
            let c = control(f, 0);
            c.weights.torque_n_m = Some(0.0);
            c.update_every = Some(10);
            c.fail_on_gain_failure = fail;
        }
    };
    let summary = completed(&preset(Preset::FormationKeeping, edit(false)));
    let c = control_of(&summary, 0);
    assert_eq!(c.gain_update_failures, 3);
    assert_eq!(c.events.iter().map(|e| e.time_s).collect::<Vec<_>>(), vec![0.0, 10.0, 20.0]);
    assert_eq!(c.event_counts.get("gain_update_failed"), Some(&3));
    assert!(c.events[0].detail.contains("not controllable"), "{:?}", c.events[0]);
    assert!(summary.deputies[0].final_position_hill_m.iter().all(|v| v.is_finite()));
    assert!(summary.warnings.iter().any(|w| w.contains("every gain update failed (3 of 3)")), "{:?}", summary.warnings);
    let failed = run(&preset(Preset::FormationKeeping, edit(true)), |_| Ok(())).unwrap();
    assert_eq!(failed.status, RunStatus::Failed);
    assert_eq!(failed.stop.as_ref().map(|s| s.kind), Some("gain_failure"));
    let error = failed.error.unwrap();
    assert!(
        error.contains("deputy1: gain update failed at t = 0.000 s") && error.contains("not controllable"),
        "{error}"
    );
}

#[test]
fn control_sections_are_validated() {
    let error = |edit: &dyn Fn(&mut ffsim::scenario::schema::ScenarioFile)| {
        let mut file = Preset::FormationKeeping.file().unwrap();
        edit(&mut file);
        ffsim::scenario::validate(file, "f.toml").unwrap_err().to_string()
    };
    let e = error(&|f| f.deputies[0].guidance.as_mut().unwrap().inertial_mrp = Some(vec![0.0; 3]));
    assert!(e.contains("deputy[0].guidance.inertial_mrp"), "{e}");
    let e = error(&|f| f.deputies[0].guidance.as_mut().unwrap().translation.kind = TranslationKind::Hold);
    assert!(e.contains("deputy[0].guidance.translation.along_track_m"), "{e}");
    let e = error(&|f| control(f, 0).weights.position_m = -0.1);
    assert!(e.contains("deputy[0].control.weights.position_m") && e.contains("-0.1"), "{e}");
    let e = error(&|f| f.deputies[0].guidance.as_mut().unwrap().pointing_axis = Some("+w".into()));
    assert!(e.contains("deputy[0].guidance.pointing_axis") && e.contains("+w"), "{e}");
    let e = error(&|f| control(f, 0).update_every = Some(0));
    assert!(e.contains("deputy[0].control.update_every"), "{e}");
    let e = error(&|f| control(f, 0).integrals = vec![ffsim::scenario::schema::IntegralKind::PositionTwice]);
    assert!(e.contains("deputy[0].control.integrals"), "{e}");
    let e = error(&|f| control(f, 0).model.mass_kg = Some(-3.0));
    assert!(e.contains("deputy[0].control.model.mass_kg") && e.contains("-3"), "{e}");
    let e = error(&|f| {
        control(f, 0).model_gravity = ffsim::scenario::schema::ModelGravityKind::Keplerian;
        control(f, 0).model.j2 = Some(1e-3);
    });
    assert!(e.contains("deputy[0].control.model.j2") && e.contains("model_gravity"), "{e}");
    let e = error(&|f| control(f, 0).model.inertia_kg_m2 = Some(vec![vec![1.0, 0.0, 0.0], vec![0.0, 1.0, 0.0]]));
    assert!(e.contains("deputy[0].control.model.inertia_kg_m2") && e.contains("3 rows"), "{e}");
    let e = error(&|f| f.deputies[0].guidance = None);
    assert!(e.contains("deputy[0].guidance") && e.contains("needs [deputy.guidance]"), "{e}");
}

/// The flight software's own constants (`[deputy.control.model]`): the
/// defaults are the truth's; a mass 10 % off and a μ 1e-6 off still fly, with
/// the mismatch felt: 12 µm against 3 nm RMS (Keplerian truth).
#[test]
fn the_flight_software_constants_are_its_own() {
    let scenario = |mass: Option<f64>, mu: Option<f64>| {
        preset(Preset::FormationKeeping, move |f| {
            f.duration_s = 3600.0;
            point_mass(f);
            keplerian(f);
            control(f, 0).settling_time_s = Some(2400.0);
            control(f, 0).model.mass_kg = mass;
            control(f, 0).model.mu_m3_s2 = mu;
        })
    };
    let matched = scenario(None, None);
    let constants = &matched.deputies[0].control.as_ref().unwrap().flight_software.constants;
    assert_eq!(constants.mass_kg, matched.deputies[0].spacecraft.mass_kg);
    assert_eq!(constants.mu_m3_s2, ffsim::astro::constants::GM_EARTH);
    let exact = control_of(&completed(&matched), 0).metrics;
    let off = control_of(&completed(&scenario(Some(132.0), Some(ffsim::astro::constants::GM_EARTH * (1.0 + 1e-6)))), 0)
        .metrics;
    eprintln!("matched {exact:?}\nmismatched {off:?}");
    assert!(off.position_error_rms_m > 1000.0 * exact.position_error_rms_m, "{off:?} vs {exact:?}");
    assert!(off.position_error_rms_m < 2e-5, "{off:?}");
}

/// A hold point 100 m behind the chief with J2..J6 in the truth: a flight
/// software that assumes J2 holds it two orders of magnitude tighter than a
/// Keplerian one (observed 15 µm against 3 mm RMS).
#[test]
fn a_j2_aware_flight_software_holds_a_point_against_j2() {
    let hold = |j2: bool| {
        let scenario = preset(Preset::FormationKeeping, |f| {
            f.duration_s = 7200.0;
            let t = &mut f.deputies[0].guidance.as_mut().unwrap().translation;
            t.kind = TranslationKind::Hold;
            t.position_hill_m = Some(vec![0.0, -100.0, 0.0]);
            (t.along_track_m, t.ex_m, t.iy_m) = (None, None, None);
            if !j2 {
                control(f, 0).model_gravity = ffsim::scenario::schema::ModelGravityKind::Keplerian;
            }
        });
        control_of(&completed(&scenario), 0).metrics
    };
    let (kepler, j2) = (hold(false), hold(true));
    eprintln!("keplerian {kepler:?}\nj2 {j2:?}");
    assert!(kepler.position_error_rms_m > 2e-3 && kepler.position_error_rms_m < 4e-3, "{kepler:?}");
    assert!(j2.position_error_rms_m < 2e-5, "{j2:?}");
    assert!(j2.attitude_error_rms_rad < kepler.attitude_error_rms_rad, "{j2:?}");
}

/// Sun pointing through the loop: the sample mission with body +x on the Sun
/// for two hours tracks its attitude to milliarcseconds (observed 0.0015″
/// RMS after the first hour) while holding the J2-free target.
#[test]
fn sun_pointing_is_tracked() {
    let scenario = preset(Preset::FormationKeeping, |f| {
        f.duration_s = 7200.0;
        f.deputies[0].guidance.as_mut().unwrap().attitude = ffsim::scenario::schema::AttitudeTargetKind::PointAtSun;
    });
    let m = control_of(&completed(&scenario), 0).metrics;
    eprintln!("{m:?}");
    assert!(m.attitude_error_rms_rad < 0.002 * ARCSEC, "{m:?}");
    assert!(m.position_error_max_m < 1e-3, "{m:?}");
}

/// Another body axis toward the chief (`pointing_axis = "-z"`) is tracked as
/// well as +x.
#[test]
fn another_body_axis_points_at_the_chief() {
    let scenario = preset(Preset::FormationKeeping, |f| {
        f.duration_s = 3600.0;
        f.deputies[0].guidance.as_mut().unwrap().pointing_axis = Some("-z".into());
        control(f, 0).settling_time_s = Some(1800.0);
    });
    let m = control_of(&completed(&scenario), 0).metrics;
    assert!(m.attitude_error_max_rad < 0.1 * ARCSEC, "{m:?}");
}

/// Δv counts the time flown: with a control period longer than the run the
/// one command is charged for the 100 s flown (it used to be charged the
/// whole 1000 s period), and the force metrics are that command's.
#[test]
fn delta_v_counts_only_the_time_flown() {
    let scenario = preset(Preset::FormationKeeping, |f| {
        f.duration_s = 100.0;
        f.output_interval_s = 50.0;
        f.control_period_s = Some(1000.0);
        point_mass(f);
        keplerian(f);
        control(f, 0).allow_fast_loop = true;
        // The held command spins the deputy up: let it.
        f.safety.max_angular_rate_rad_s = Some(1e3);
    });
    let m = control_of(&completed(&scenario), 0).metrics;
    let mass = scenario.deputies[0].spacecraft.mass_kg;
    assert_eq!(m.ticks, 1);
    assert!((m.delta_v_m_s - m.force_max_n / mass * 100.0).abs() <= 1e-12 * m.delta_v_m_s, "{m:?}");
    assert!((m.force_rms_n - m.force_max_n).abs() <= 1e-12 * m.force_max_n);
}

/// Every shipped scenario is valid as shipped.
#[test]
fn shipped_scenarios_are_valid() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            Scenario::from_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            ffsim::sim::preflight(&Scenario::from_file(&path).unwrap()).unwrap();
        }
    }
}

/// Twelve inputs through the whole loop: each axis of the ideal wrench as an
/// opposed pair (D = [d, −d] per axis, and G likewise), on board and in the
/// flight software's model, each input of size s/√2. The pair's optimal split
/// is ±v/2 with the cost of one input of size s, so the closed loop is the
/// six-input one: the same errors and Δv to rounding, with a 12-wide
/// command, margin and feed-forward.
#[test]
fn a_twelve_input_layout_flies_like_the_wrench() {
    let six = preset(Preset::FormationKeeping, |f| {
        f.duration_s = 3600.0;
        point_mass(f);
        keplerian(f);
        control(f, 0).settling_time_s = Some(1800.0);
    });
    let pairs = opposed_pairs();
    let mut twelve = six.clone();
    let deputy = &mut twelve.deputies[0];
    deputy.actuation = pairs.clone();
    let fsw = &mut deputy.control.as_mut().unwrap().flight_software;
    fsw.actuation = pairs;
    fsw.controller.weights.input_sizes =
        paired_sizes(&fsw.controller.weights.input_sizes, std::f64::consts::FRAC_1_SQRT_2);
    let (a, b) = (control_of(&completed(&six), 0), control_of(&completed(&twelve), 0));
    assert_eq!((a.inputs, b.inputs), (6, 12));
    let (a, b) = (a.metrics, b.metrics);
    eprintln!("six {a:?}\ntwelve {b:?}");
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-6 * x.abs().max(y.abs());
    assert!(close(a.delta_v_m_s, b.delta_v_m_s) && close(a.force_max_n, b.force_max_n), "{a:?} vs {b:?}");
    assert!((a.position_error_rms_m - b.position_error_rms_m).abs() < 1e-9, "{a:?} vs {b:?}");
    assert!((a.attitude_error_rms_rad - b.attitude_error_rms_rad).abs() < 1e-9);
}

/// Twelve thrusters whose every firing both pushes and turns the deputy
/// (two per face, each 0.5 m off the centre along the face's normal and
/// firing tangentially, opposite ways: the coupled layout of
/// `gnc::model::sdc` tests), unbounded: position and attitude controlled
/// together through one set of inputs converge from the sample mission's
/// 45 m / 75° initial errors and hold to the wrench's accuracy (ideal
/// actuation: no saturation, every thruster also fires negative).
#[test]
fn a_coupled_thruster_layout_controls_position_and_attitude_together() {
    use ffsim::gnc::model::ActuationModel;
    use nalgebra::{DVector, Matrix3xX, Vector3};
    let (mut force, mut torque) = (Matrix3xX::zeros(12), Matrix3xX::zeros(12));
    for k in 0..6 {
        let axis = k / 2;
        let mut arm = Vector3::zeros();
        arm[axis] = if k % 2 == 0 { 0.5 } else { -0.5 };
        let mut tangent = Vector3::zeros();
        tangent[(axis + 1) % 3] = 1.0;
        for (j, d) in [tangent, -tangent].iter().enumerate() {
            force.set_column(2 * k + j, d);
            torque.set_column(2 * k + j, &arm.cross(d));
        }
    }
    let layout = ActuationModel::new(force, torque).unwrap();
    let wrench = preset(Preset::FormationKeeping, |f| {
        f.duration_s = 3600.0;
        point_mass(f);
        keplerian(f);
        control(f, 0).settling_time_s = Some(1800.0);
    });
    let mut thrusters = wrench.clone();
    let deputy = &mut thrusters.deputies[0];
    deputy.actuation = layout.clone();
    let fsw = &mut deputy.control.as_mut().unwrap().flight_software;
    fsw.actuation = layout;
    // Each thruster sized 1 mN: the attitude loop comes out as the
    // wrench's (0.707 rad/s), the translation loop slower (0.015 rad/s).
    fsw.controller.weights.input_sizes = DVector::from_element(12, 1e-3);
    let (a, b) = (control_of(&completed(&wrench), 0), control_of(&completed(&thrusters), 0));
    assert_eq!(b.inputs, 12);
    eprintln!("wrench {:?}\nthrusters {:?}\nloop {:?}", a.metrics, b.metrics, b.loop_rates);
    let l = b.loop_rates.unwrap();
    assert!((l.attitude_rad_s - 0.707).abs() < 2e-3 && (l.translation_rad_s - 0.0148).abs() < 2e-4, "{l:?}");
    // Settled at 820 s (the wrench: 848 s), 36 nm and 0.96 nrad RMS after
    // 30 minutes (the wrench: 116 nm, 0.96 nrad).
    let m = b.metrics;
    assert!(m.settling_time_s.is_some_and(|t| t < 900.0), "{m:?}");
    assert!(m.position_error_rms_m < 5e-8 && m.attitude_error_rms_rad < 1.1e-9, "{m:?}");
}

/// With ideal sensors the flight software's own error state and the truth's
/// metrics (the target re-evaluated at the true chief by a guidance of their
/// own) agree at every tick — observed bit for bit: the two paths compute
/// the same thing independently; and so does a third path, the recorded
/// row's Hill-frame ρ (the output's own frame) minus the flight software's
/// target.
#[test]
fn with_ideal_knowledge_the_flight_software_sees_the_truth() {
    let scenario = preset(Preset::FormationKeeping, |f| f.duration_s = 600.0);
    let mut sim = ffsim::sim::Simulation::new(&scenario).unwrap();
    let mut worst: (f64, f64, f64) = (0.0, 0.0, 0.0);
    for k in 0..600 {
        sim.advance_to(k as f64).unwrap();
        sim.tick().unwrap();
        let x = sim.flight_software("deputy1").unwrap().error_state();
        let truth = sim.metrics("deputy1").unwrap().last();
        let fsw_position = nalgebra::Vector3::new(x[0], x[1], x[2]);
        let fsw_angle = 4.0 * nalgebra::Vector3::new(x[6], x[7], x[8]).norm().atan();
        worst.0 = worst.0.max((fsw_position - truth.position_hill_m).norm());
        worst.1 = worst.1.max((fsw_angle - truth.attitude_rad).abs());
        let row = sim.snapshot().unwrap();
        let target = sim.flight_software("deputy1").unwrap().target().unwrap().position;
        worst.2 = worst.2.max((row.deputies[0].position_hill - target - fsw_position).norm());
    }
    eprintln!("largest difference: {:e} m, {:e} rad; recorded row {:e} m", worst.0, worst.1, worst.2);
    assert!(worst.0 < 1e-9 && worst.1 < 1e-12 && worst.2 < 1e-9, "{worst:?}");
}
