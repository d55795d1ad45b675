//! A run protects its user (issue #10): a loop too fast for its tick is
//! refused before the run, or stops within a few simulated seconds with the
//! cause when allowed; a target path through the chief is refused; keep-out
//! entries are events; the step, row, tick and wall-clock budgets hold; an
//! interrupt ends a run cleanly.

mod common;

use common::*;
use ffsim::scenario::presets::Preset;
use ffsim::scenario::schema::{DeputySection, DesignKind, ScenarioFile, TranslationKind, TranslationSection};
use ffsim::scenario::validate;
use ffsim::sim::{run, run_with, RunOptions, RunStatus, SimError};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// The sample mission, one hour, point mass, with an attitude loop too fast
/// for its 1 s tick (torque size ×4: its fastest mode at 2.9 rad/s, 91 % of
/// the Nyquist rate π rad/s; the loop sampled every second has a spectral
/// radius of 2.0).
fn too_fast(allow: bool) -> ScenarioFile {
    preset_file(Preset::FormationKeeping, |f| {
        f.duration_s = 3600.0;
        point_mass(f);
        keplerian(f);
        control(f, 0).weights.torque_n_m = Some(4e-3);
        control(f, 0).allow_fast_loop = allow;
    })
}

#[test]
fn a_loop_too_fast_for_its_tick_is_refused() {
    let scenario = validate(too_fast(false), "fast.toml").unwrap();
    let e = match run(&scenario, |_| Ok(())) {
        Err(SimError::Scenario(e)) => e,
        other => panic!("expected a refusal, got {other:?}"),
    };
    let text = e.to_string();
    eprintln!("{text}");
    assert!(text.starts_with("fast.toml: deputy[0].control.weights: "), "{text}");
    assert!(text.contains("Nyquist") && text.contains("allow_fast_loop = true"), "{text}");
    assert!(text.contains("attitude loop"), "{text}");
    // The numbers the user guide shows for this case.
    assert!(
        text.contains("fastest mode at 2.863 rad/s")
            && text.contains("91.1% of the Nyquist")
            && text.contains("spectral radius of 2.030"),
        "{text}"
    );
    // The same refusal from the checks alone (`ffsim validate`).
    assert!(matches!(ffsim::sim::preflight(&scenario), Err(SimError::Scenario(_))));
}

#[test]
fn an_allowed_fast_loop_diverges_and_stops_with_its_cause() {
    let scenario = validate(too_fast(true), "fast.toml").unwrap();
    let summary = run(&scenario, |_| Ok(())).unwrap();
    eprintln!("{:?}\n{:?}", summary.error, summary.warnings);
    assert_eq!(summary.status, RunStatus::Failed);
    assert_eq!(summary.stop.as_ref().map(|s| s.kind), Some("divergence"));
    let error = summary.error.unwrap();
    assert!(error.contains("deputy1 angular rate") && error.contains("exceeds the 1 rad/s limit"), "{error}");
    assert!(error.contains("is too fast for the 1 s control period"), "{error}");
    // Within seconds of simulated time (3 s), so within seconds of wall time.
    assert!(summary.simulated_s <= 5.0, "{}", summary.simulated_s);
    assert!(summary.output_rows >= 1, "the rows before the divergence are kept");
    assert!(
        summary.warnings.iter().any(|w| w.contains("allow_fast_loop = true: run anyway")),
        "{:?}",
        summary.warnings
    );
}

/// A relative orbit whose along-track excursion reaches the chief: centred
/// 40 m behind with a 20 m radial amplitude (its along-track swing is ±40 m)
/// and no cross-track motion, it passes through the chief when the radial
/// offset crosses zero.
#[test]
fn a_target_through_the_chief_is_refused_before_the_run() {
    let scenario = preset(Preset::FormationKeeping, |f| {
        f.duration_s = 7200.0;
        keplerian(f);
        let t = &mut f.deputies[0].guidance.as_mut().unwrap().translation;
        (t.along_track_m, t.iy_m) = (Some(-40.0), None);
    });
    let e = match run(&scenario, |_| panic!("no row may be written")) {
        Err(SimError::Scenario(e)) => e,
        other => panic!("expected a refusal, got {other:?}"),
    };
    eprintln!("{e}");
    assert_eq!(e.key, "deputy[0].guidance.translation");
    assert!(e.detail.contains("from the chief at t = ") && e.detail.contains("keep_out_radius_m = 5 m"), "{e}");
}

/// Two deputies, one drifting through the other's position: the keep-out
/// entry is an event with its time and range, the minimum separation is
/// reported, and a warning says so; the run goes on. (Without control the
/// boundaries, where separations are checked, are the output times.)
#[test]
fn a_keep_out_entry_is_an_event() {
    let scenario = preset(Preset::Pair, |f| {
        f.duration_s = 120.0;
        f.output_interval_s = 10.0;
        f.deputies = vec![
            DeputySection::at([0.0, 60.0, 0.0], [0.0, 0.0, 0.0]),
            DeputySection::at([0.0, 100.0, 0.0], [0.0, -1.0, 0.0]),
        ];
    });
    let summary = completed(&scenario);
    eprintln!("{:?} min {}", summary.events, summary.min_separation_m);
    assert_eq!(summary.event_counts.get("keep_out"), Some(&1));
    let e = &summary.events[0];
    assert!(e.time_s > 30.0 && e.time_s <= 40.0 && e.detail.contains("deputy2 within"), "{e:?}");
    assert!(summary.min_separation_m < 5.0, "{}", summary.min_separation_m);
    assert!(summary.warnings.iter().any(|w| w.contains("keep-out")), "{:?}", summary.warnings);
}

/// The budgets of validation: rows, ticks and RK4 steps per output, each
/// refused with its key and raised by `[safety]`.
#[test]
fn budgets_are_checked_before_the_run() {
    let refused = |edit: &dyn Fn(&mut ScenarioFile)| {
        let mut f = Preset::FormationKeeping.file().unwrap();
        edit(&mut f);
        validate(f, "b.toml").unwrap_err()
    };
    let e = refused(&|f| f.output_interval_s = 1e-3);
    assert_eq!(e.key, "output_interval_s");
    assert!(e.detail.contains("safety.max_output_rows"), "{e}");
    let e = refused(&|f| f.control_period_s = Some(1e-4));
    assert_eq!(e.key, "control_period_s");
    assert!(e.detail.contains("safety.max_ticks"), "{e}");
    let e = refused(&|f| {
        f.integrator.method = ffsim::scenario::schema::MethodKind::Rk4;
        (f.integrator.relative_tolerance, f.integrator.absolute_tolerance) = (None, None);
        f.integrator.step_s = Some(1e-300);
    });
    assert_eq!(e.key, "integrator.step_s");
    let e = refused(&|f| f.duration_s = 1e12);
    assert!(e.key == "output_interval_s", "{e}");
    for scaling in [1e-4, 1e7] {
        let e = refused(&|f| control(f, 0).scaling_time_s = Some(scaling));
        assert_eq!(e.key, "deputy[0].control.scaling_time_s", "{e}");
    }
    // Raised, the rows are accepted.
    let mut f = Preset::FormationKeeping.file().unwrap();
    f.output_interval_s = 1e-1;
    f.safety.max_output_rows = Some(1_000_000_000);
    validate(f, "b.toml").unwrap();
}

/// The integrator's step budget per output interval stops a run whose step
/// count explodes (here simply a tiny budget).
#[test]
fn the_step_budget_stops_the_run() {
    let scenario = preset(Preset::Pair, |f| {
        f.duration_s = 600.0;
        f.output_interval_s = 300.0;
        f.safety.max_steps_per_output = Some(3);
    });
    let summary = run(&scenario, |_| Ok(())).unwrap();
    assert_eq!(summary.status, RunStatus::Failed);
    let error = summary.error.unwrap();
    assert!(error.contains("3 steps since the last output, the limit safety.max_steps_per_output"), "{error}");
    assert_eq!(summary.output_rows, 2, "t = 0 and the stop");
}

/// `safety.max_wall_s` ends a run as `"timeout"` with its rows; an interrupt
/// flag raised during the run ends it as `"interrupted"`.
#[test]
fn timeout_and_interrupt_end_a_run_cleanly() {
    let scenario = preset(Preset::FormationKeeping, |f| f.safety.max_wall_s = Some(0.05));
    let mut rows = 0;
    let summary = run(&scenario, |_| {
        rows += 1;
        Ok(())
    })
    .unwrap();
    assert_eq!(summary.status, RunStatus::Timeout, "{:?}", summary.error);
    assert!(summary.simulated_s < scenario.duration_s && summary.output_rows == rows && rows >= 1);
    assert!(summary.error.unwrap().contains("safety.max_wall_s = 0.05 s"));

    let flag = Arc::new(AtomicBool::new(false));
    let options = RunOptions { interrupt: Some(flag.clone()), ..Default::default() };
    let scenario = preset(Preset::FormationKeeping, |_| {});
    let summary = run_with(
        &scenario,
        &options,
        &mut |p| {
            if p.rows == 3 {
                flag.store(true, Ordering::Relaxed);
            }
        },
        |_| Ok(()),
    )
    .unwrap();
    assert_eq!(summary.status, RunStatus::Interrupted);
    assert_eq!(summary.output_rows, 3);
    assert_eq!(summary.stop.as_ref().map(|s| s.kind), Some("interrupted"));
}

/// An uncontrolled deputy beyond `safety.max_range_m` stops the run, and the
/// cause says it is not controlled.
#[test]
fn a_deputy_flying_off_stops_the_run() {
    let scenario = preset(Preset::Pair, |f| {
        f.deputies[0].velocity_hill_m_s = vec![0.0, 0.0, 5.0];
        f.safety.max_range_m = Some(1000.0);
    });
    let summary = run(&scenario, |_| Ok(())).unwrap();
    let error = summary.error.unwrap();
    assert!(error.contains("deputy1 range from the chief") && error.contains("it is not controlled"), "{error}");
    assert!(summary.simulated_s < 300.0, "{}", summary.simulated_s);
}

/// The sample mission with one attitude design (`None`: the shipped
/// weights; `Some(ζ)`: Bryson sizes making each attitude axis a double
/// integrator of natural frequency 1 rad/s and damping ζ ≥ 1/√2 about its
/// smallest principal moment) at control period `period_s`, 20 minutes.
fn attitude_design(zeta: Option<f64>, period_s: f64) -> ffsim::scenario::Scenario {
    preset(Preset::FormationKeeping, |f| {
        f.duration_s = 1200.0;
        f.output_interval_s = 60.0;
        f.control_period_s = Some(period_s);
        point_mass(f);
        keplerian(f);
        let c = control(f, 0);
        if let Some(zeta) = zeta {
            // Per axis (σ ≈ θ/4): ω_n² = τ_s/(J θ_s) and, with
            // k_d² = τ_s²/ω_s² + 2 k_p J, 2ζω_n J = k_d, i.e.
            // ω_s = τ_s / (J ω_n √(4ζ² − 2)) (no rate weight at ζ = 1/√2).
            let (j, torque, omega_n) = (7.99, 1e-3f64, 1.0);
            c.weights.torque_n_m = Some(torque);
            c.weights.attitude_deg = (torque / (j * omega_n * omega_n)).to_degrees();
            let shape = 4.0 * zeta * zeta - 2.0;
            c.weights.rate_deg_s =
                if shape > 1e-12 { (torque / (j * omega_n * shape.sqrt())).to_degrees() } else { 1e12 };
        }
        c.allow_fast_loop = true;
        c.settling_time_s = Some(600.0);
        // A fast loop taking out a 75° error spins past 1 rad/s on the
        // way, stable or not: the divergence limit is raised.
        f.safety.max_angular_rate_rad_s = Some(20.0);
    })
}

/// The limit the bandwidth check rests on, measured on the closed loop: for
/// attitude designs of damping ζ = 1 and 1/√2 and for the shipped weights,
/// the control period P* at which the sampled-loop radius of the check
/// crosses 1 puts |λ|P* where the double-integrator theory of
/// `gnc::control::bandwidth` says (1.027 for 1 and 1.414 for √2, within
/// 3 %; the shipped, overdamped design at 1.72, between 1 and 2); and the
/// run itself converges at 0.95 P* and diverges by 1.1 P* (the nonlinear
/// loop converging from its 75° initial error is not quite the frozen
/// linearisation: ζ = 1/√2 still converges at 1.05 P*).
/// |λ| is 1.056 rad/s for the designs of ω_n = 1: linearised at the 75°
/// error, the MRP kinematics' factor (1 + |σ|²) speeds the loop up.
#[test]
fn sampled_loops_diverge_where_the_theory_says() {
    let check = |zeta: Option<f64>, period: f64| {
        ffsim::sim::preflight(&attitude_design(zeta, period)).unwrap().loops[1].unwrap().rates.unwrap()
    };
    for (zeta, theory) in
        [(Some(1.0), Some(1.0)), (Some(std::f64::consts::FRAC_1_SQRT_2), Some(2f64.sqrt())), (None, None)]
    {
        let (mut lo, mut hi) = (0.05f64, 20.0f64);
        for _ in 0..40 {
            let mid = (lo * hi).sqrt();
            if check(zeta, mid).sampled_radius < 1.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let fastest = check(zeta, lo).attitude;
        let limit = fastest * lo;
        eprintln!("ζ = {zeta:?}: |λ| = {fastest:.4} rad/s, P* = {lo:.4} s, |λ|P* = {limit:.4}");
        match theory {
            Some(theory) => assert!((limit / theory - 1.0).abs() < 0.03, "ζ = {zeta:?}: |λ|P* = {limit}"),
            None => assert!((limit - 1.72).abs() < 0.02, "shipped: |λ|P* = {limit}"),
        }
        let outcome = |period: f64| {
            let summary = run(&attitude_design(zeta, period), |_| Ok(())).unwrap();
            let error = summary.deputies[0].control.as_ref().unwrap().metrics.attitude_error_max_rad;
            eprintln!(
                "  P = {period:.4} s: {:?}, {:?}, max attitude error after 600 s {error:e} rad",
                summary.status, summary.error
            );
            (summary.status, error)
        };
        let (status, error) = outcome(0.95 * lo);
        assert!(status == RunStatus::Completed && error < 1e-3, "ζ = {zeta:?} at 0.95 P*: {status:?} {error}");
        let (status, error) = outcome(1.1 * lo);
        assert!(status == RunStatus::Failed || error > 0.1, "ζ = {zeta:?} at 1.1 P*: {status:?} {error}");
    }
}

/// The bandwidth check closes the flight software's gain on the truth's
/// plant: a flight software that believes the deputy 100 times heavier in
/// rotation than it is designs an attitude gain it thinks slow (its fastest
/// mode on its own model is the 0.083 rad/s translation loop); on the true
/// inertia that gain makes a 4.0 rad/s loop, unstable sampled every second
/// (radius 3.06) — refused with both estimates, and when allowed it
/// diverges within seconds. With the right inertia there is one estimate.
#[test]
fn the_bandwidth_check_is_made_on_the_truths_plant() {
    let believing = |scale: f64, allow: bool| {
        preset_file(Preset::FormationKeeping, |f| {
            f.duration_s = 600.0;
            let truth = f.deputies[0].spacecraft.clone().unwrap_or(f.chief.spacecraft.clone()).inertia_kg_m2;
            let believed: Vec<Vec<f64>> = truth.iter().map(|row| row.iter().map(|v| v * scale).collect()).collect();
            control(f, 0).model.inertia_kg_m2 = Some(believed);
            control(f, 0).allow_fast_loop = allow;
        })
    };
    let scenario = validate(believing(100.0, false), "wrong.toml").unwrap();
    let text = match ffsim::sim::preflight(&scenario) {
        Err(SimError::Scenario(e)) => e.to_string(),
        other => panic!("expected a refusal, got {other:?}"),
    };
    assert!(text.contains("fastest mode at 4.02") && text.contains("spectral radius of 3.06"), "{text}");
    assert!(text.contains("on the truth's plant; on the flight software's own model"), "{text}");
    assert!(text.contains("the fastest mode is at 0.083 rad/s, radius 0.990"), "{text}");
    let summary = run(&validate(believing(100.0, true), "wrong.toml").unwrap(), |_| Ok(())).unwrap();
    assert_eq!(summary.stop.as_ref().map(|s| s.kind), Some("divergence"), "{:?}", summary.error);
    assert!(summary.simulated_s < 60.0, "{}", summary.simulated_s);
    let check = ffsim::sim::preflight(&validate(believing(1.0, false), "right.toml").unwrap()).unwrap();
    let check = check.loops[1].unwrap();
    assert!(check.model_rates.is_none() && (check.rates.unwrap().fastest - 0.707).abs() < 1e-3, "{check:?}");
}

/// The target paths are evaluated whole before the run: an attitude target
/// that becomes undefined after the start (pointing at the chief from a
/// cross-track hold point, reached by a reconfiguration) and a target
/// beyond `safety.max_range_m` are refused with their keys.
#[test]
fn targets_undefined_or_out_of_range_later_are_refused() {
    let reconfigured = |translation: TranslationSection| {
        let scenario = preset(Preset::OrbitalReconfiguration, |f| {
            f.deputies[0].guidance.as_mut().unwrap().reconfiguration.as_mut().unwrap().translation = translation;
        });
        match ffsim::sim::preflight(&scenario) {
            Err(SimError::Scenario(e)) => e,
            other => panic!("expected a refusal, got {other:?}"),
        }
    };
    let hold = |position: [f64; 3]| TranslationSection {
        kind: TranslationKind::Hold,
        position_hill_m: Some(position.to_vec()),
        along_track_m: None,
        ex_m: None,
        ey_m: None,
        ix_m: None,
        iy_m: None,
    };
    let e = reconfigured(hold([0.0, 0.0, 100.0]));
    assert_eq!(e.key, "deputy[0].guidance.attitude", "{e}");
    assert!(e.detail.contains("along the orbit normal") && e.detail.contains("t = 9500.0 s"), "{e}");
    let e = reconfigured(hold([0.0, -2e5, 0.0]));
    assert_eq!(e.key, "deputy[0].guidance.translation", "{e}");
    assert!(e.detail.contains("beyond safety.max_range_m = 100000 m"), "{e}");
}

/// Settings that do nothing the writer meant are warned about before the
/// run: statistics after the end, a reconfiguration after the end,
/// `update_every` with the constant LQR gain, one tick in the whole run.
#[test]
fn settings_without_effect_are_warned_about() {
    let scenario = preset(Preset::OrbitalReconfiguration, |f| {
        f.duration_s = 3000.0;
        control(f, 0).design = DesignKind::Lqr;
        control(f, 0).update_every = Some(5);
    });
    let warnings = ffsim::sim::preflight(&scenario).unwrap().warnings;
    let has = |text: &str| warnings.iter().any(|w| w.contains(text));
    assert!(has("settling_time_s = 3600 s is not before the end of the run (3000 s)"), "{warnings:?}");
    assert!(has("at t = 3600 s, after the end of the run (3000 s)"), "{warnings:?}");
    assert!(has("update_every = 5 has no effect with design = \"lqr\""), "{warnings:?}");
    let scenario = preset(Preset::Pair, |_| {});
    assert!(ffsim::sim::preflight(&scenario).unwrap().warnings.is_empty());
    // A day at 10 ms: 8.6 million rows of 27 columns, 5.8 GB.
    let scenario = preset(Preset::Pair, |f| {
        f.output_interval_s = 1e-2;
        f.safety.max_output_rows = Some(100_000_000);
    });
    let warnings = ffsim::sim::preflight(&scenario).unwrap().warnings;
    assert!(warnings.iter().any(|w| w.contains("trajectory.csv will take about 5.8 GB")), "{warnings:?}");
    let scenario = preset(Preset::FormationKeeping, |f| {
        f.duration_s = 10.0;
        f.output_interval_s = 10.0;
        f.control_period_s = Some(20.0);
        control(f, 0).allow_fast_loop = true;
    });
    let warnings = ffsim::sim::preflight(&scenario).unwrap().warnings;
    assert!(warnings.iter().any(|w| w.contains("control_period_s = 20 s is not shorter than the run")), "{warnings:?}");
}
