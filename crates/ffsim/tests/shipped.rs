//! Every shipped scenario, run as shipped (the full duration): the numbers
//! the user guide and `docs/validation.md` quote for them, each with a bound
//! near it, and the same metrics as before the flight-software boundary of
//! issue #10 to 1e-6 relative (`tests/data/shipped_metrics.json`, the
//! regression fixture of `tools/reference/shipped_metrics.py`: commit
//! 6f982cf's results). Perfect knowledge, ideal actuation.

mod common;

use common::*;
use ffsim::scenario::presets::Preset;
use ffsim::sim::summary::ControlSummary;
use ffsim::sim::RunSummary;
use serde_json::Value;

/// The fixture's entry for `name`.
fn fixture(name: &str) -> Value {
    let text = include_str!("data/shipped_metrics.json");
    let all: Value = serde_json::from_str(text).unwrap();
    all["scenarios"][name].clone()
}

/// |a − b| ≤ 1e-6 |b| (with a floor for values that are zero to rounding).
fn close(what: &str, a: f64, b: f64, floor: f64) {
    assert!((a - b).abs() <= 1e-6 * b.abs() + floor, "{what}: {a:e} now, {b:e} before (relative {:e})", (a - b) / b);
}

/// The run's metrics against the fixture's, 1e-6 relative; returns the
/// largest relative difference seen.
fn same_as_before(preset: Preset, summary: &RunSummary) -> f64 {
    let name = preset.file_name().trim_end_matches(".toml");
    let before = fixture(name);
    assert_eq!(summary.output_rows as u64, before["output_rows"].as_u64().unwrap());
    let mut worst: f64 = 0.0;
    let mut check = |what: &str, a: f64, b: &Value, floor: f64| {
        let b = b.as_f64().unwrap_or(f64::NAN);
        close(what, a, b, floor);
        if b != 0.0 && b.is_finite() {
            worst = worst.max(((a - b) / b).abs());
        }
    };
    for i in 0..3 {
        check(
            "chief final position",
            summary.chief_final_position_eci_m[i],
            &before["chief_final_position_eci_m"][i],
            0.0,
        );
    }
    for (k, d) in summary.deputies.iter().enumerate() {
        let b = &before["deputies"][k];
        for i in 0..3 {
            check("final position", d.final_position_hill_m[i], &b["final_position_hill_m"][i], 1e-9);
            check("final velocity", d.final_velocity_hill_m_s[i], &b["final_velocity_hill_m_s"][i], 1e-12);
        }
        let Some(c) = &d.control else { continue };
        let (m, b) = (&c.metrics, &b["control"]);
        assert_eq!(m.ticks, b["ticks"].as_u64().unwrap());
        assert_eq!(m.settling_time_s, b["settling_time_s"].as_f64());
        for (what, value) in [
            ("position_error_rms_m", m.position_error_rms_m),
            ("position_error_max_m", m.position_error_max_m),
            ("attitude_error_rms_rad", m.attitude_error_rms_rad),
            ("attitude_error_max_rad", m.attitude_error_max_rad),
            ("delta_v_m_s", m.delta_v_m_s),
            ("delta_v_after_settling_m_s", m.delta_v_after_settling_m_s),
            ("delta_v_per_day_after_settling_m_s", m.delta_v_per_day_after_settling_m_s),
        ] {
            check(what, value, &b[what], 0.0);
        }
        for i in 0..3 {
            check("position_error_rms_hill_m", m.position_error_rms_hill_m[i], &b["position_error_rms_hill_m"][i], 0.0);
            check("position_error_max_hill_m", m.position_error_max_hill_m[i], &b["position_error_max_hill_m"][i], 0.0);
        }
    }
    eprintln!("{name}: largest relative difference from commit 6f982cf {worst:.1e}");
    worst
}

fn run_as_shipped(preset: Preset) -> (RunSummary, Option<ControlSummary>) {
    let summary = completed(&common::preset(preset, |_| {}));
    same_as_before(preset, &summary);
    let control = summary.deputies[0].control.clone();
    if let Some(c) = &control {
        shipped_loop(preset, c);
    }
    (summary, control)
}

/// Every shipped loop as the user guide quotes it: fastest mode 0.707–0.709
/// rad/s (attitude), translation 0.083 rad/s, 22.5–22.6 % of the Nyquist
/// rate at 1 Hz, sampled-loop radius 0.990 (the slow translation modes),
/// the flight software's model of the plant the truth's.
fn shipped_loop(preset: Preset, c: &ControlSummary) {
    let l = c.loop_rates.unwrap();
    let within = |value: f64, lo: f64, hi: f64| value >= lo && value <= hi;
    assert!(
        within(l.fastest_rad_s, 0.706, 0.710) && (l.fastest_rad_s - l.attitude_rad_s).abs() < 1e-12,
        "{preset:?}: {l:?}"
    );
    assert!(within(l.translation_rad_s, 0.0825, 0.0830), "{preset:?}: {l:?}");
    assert!(within(l.fraction_of_nyquist, 0.2245, 0.2260), "{preset:?}: {l:?}");
    assert!(within(l.sampled_radius, 0.9895, 0.9905), "{preset:?}: {l:?}");
    assert_eq!(l.model_fastest_rad_s, None, "{preset:?}");
}

/// The sample mission (the embedded default): one day against J2..J6, the
/// J2-free target and a J2-aware flight software: 10 µm RMS and 0.0026″ RMS
/// after the first hour, 0.71 m/s for the initial 5 m / 20° transient and
/// 0.00052 m/s per day after settling (settled at 848 s).
#[test]
fn the_sample_mission() {
    let (summary, c) = run_as_shipped(Preset::FormationKeeping);
    let m = c.unwrap().metrics;
    assert!(m.position_error_rms_m > 0.9e-5 && m.position_error_rms_m < 1.1e-5, "{m:?}");
    assert!(m.attitude_error_rms_rad < 0.0028 * ARCSEC, "{m:?}");
    assert!(m.delta_v_m_s > 0.70 && m.delta_v_m_s < 0.71, "{m:?}");
    assert!(m.delta_v_per_day_after_settling_m_s < 0.00055, "{m:?}");
    assert_eq!(m.settling_time_s, Some(848.0));
    assert!(summary.warnings.is_empty(), "{:?}", summary.warnings);
    // The closest approach to the chief, at and between the boundaries
    // (60.0845 m over the output rows only, before issue #10).
    let closest = summary.deputies[0].min_range_m;
    assert!(closest > 60.0842 && closest < 60.0845, "{closest}");
}

/// The relative orbit enlarged ten times over one orbit: 0.25 m RMS (the
/// Keplerian targets' mismatch with J2..J6), 2.68 m/s.
#[test]
fn the_orbital_reconfiguration() {
    let (_, c) = run_as_shipped(Preset::OrbitalReconfiguration);
    let m = c.unwrap().metrics;
    assert!(m.position_error_rms_m > 0.24 && m.position_error_rms_m < 0.26, "{m:?}");
    assert!(m.delta_v_m_s > 2.67 && m.delta_v_m_s < 2.69, "{m:?}");
}

/// A 119° slew while holding a point off the orbit plane: position held to
/// 0.28 mm, attitude tracked to 0.67″ (0.15″ RMS) through the slew.
#[test]
fn the_attitude_reconfiguration() {
    let (summary, c) = run_as_shipped(Preset::AttitudeReconfiguration);
    let m = c.unwrap().metrics;
    assert!(m.position_error_max_m < 0.29e-3, "{m:?}");
    assert!(m.attitude_error_max_rad < 0.67 * ARCSEC && m.attitude_error_rms_rad < 0.16 * ARCSEC, "{m:?}");
    assert_eq!(summary.event_counts.get("guidance"), Some(&2), "the slew's start and end: {:?}", summary.events);
}

/// A hold point 1 km behind the chief for three days: 0.13 mm RMS, 0.50 m/s
/// per day after settling (a rigid geometry is not the J2 natural motion).
#[test]
fn the_trailing_formation() {
    let (_, c) = run_as_shipped(Preset::Trailing);
    let m = c.unwrap().metrics;
    assert!(m.position_error_rms_m > 0.12e-3 && m.position_error_rms_m < 0.14e-3, "{m:?}");
    assert!(m.delta_v_per_day_after_settling_m_s > 0.49 && m.delta_v_per_day_after_settling_m_s < 0.51, "{m:?}");
}

/// The uncontrolled pair: the truth propagation alone.
#[test]
fn the_uncontrolled_pair() {
    let (summary, c) = run_as_shipped(Preset::Pair);
    assert!(c.is_none());
    assert_eq!(summary.assumptions.knowledge, "none (no controlled deputy)");
}
