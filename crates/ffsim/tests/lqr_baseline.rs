//! The SDRE against its linear baselines (issue #10): the textbook LQR (one
//! constant gain on the model linearised at the reference at the first
//! tick, and that linear model's feed-forward) and the scheduled LQR (the
//! gain re-designed on the linearised model at every update, with the
//! SDRE's nonlinear feed-forward). Point-mass truth and Keplerian targets,
//! so that the comparison is the controllers'.

mod common;

use common::*;
use ffsim::scenario::presets::Preset;
use ffsim::scenario::schema::{DesignKind, ScenarioFile};
use ffsim::sim::metrics::MetricsSummary;

fn with(design: DesignKind, edit: impl Fn(&mut ScenarioFile)) -> (MetricsSummary, u64) {
    let scenario = preset(Preset::OrbitalReconfiguration, |f| {
        point_mass(f);
        edit(f);
        control(f, 0).design = design;
    });
    let c = control_of(&completed(&scenario), 0);
    eprintln!("{design:?}: {:?} updates {}", c.metrics, c.sdre_updates);
    (c.metrics, c.sdre_updates)
}

/// The orbital reconfiguration (the relative orbit enlarged ten times over
/// one orbit from t = 1 h), three hours: all three reach the new orbit; the
/// SDRE with the least Δv (observed 2.65 against 2.86 m/s for both LQRs: its
/// B(x) knows the initial attitude error that turns the force); the
/// textbook LQR, whose Clohessy–Wiltshire feed-forward misses the
/// relative orbit's nonlinearity (|ρ|²/r over a 1 km orbit), 16 times the
/// SDRE's position error (observed 2.3 mm against 0.14 mm RMS).
#[test]
fn the_reconfiguration_in_a_near_circular_orbit() {
    let short = |f: &mut ScenarioFile| f.duration_s = 10_800.0;
    let (sdre, _) = with(DesignKind::Sdre, short);
    let (lqr, updates) = with(DesignKind::Lqr, short);
    let (scheduled, _) = with(DesignKind::LqrScheduled, short);
    assert_eq!(updates, 1, "one constant gain");
    assert!(sdre.delta_v_m_s < 0.95 * scheduled.delta_v_m_s && sdre.delta_v_m_s < 0.95 * lqr.delta_v_m_s);
    assert!((sdre.delta_v_m_s - 2.65).abs() < 0.01 && (lqr.delta_v_m_s - 2.86).abs() < 0.01);
    assert!(sdre.position_error_rms_m < 0.16e-3 && scheduled.position_error_rms_m < 0.16e-3, "{sdre:?}");
    assert!(lqr.position_error_rms_m > 2.0e-3 && lqr.position_error_rms_m < 2.6e-3, "{lqr:?}");
}

/// An eccentric chief (e = 0.3, a = 10 000 km: perigee 7000 km, one orbit)
/// with the reconfiguration over its first 3000 s from large initial errors:
/// the textbook LQR's constant model, taken at perigee, is wrong over the
/// rest of the orbit and never settles (observed 0.71 m RMS after 5000 s);
/// the SDRE's model is exact at every state (observed 4e-9 m RMS, and 8 %
/// less Δv: 2.44 against 2.64 m/s). The scheduled LQR, with the SDRE's
/// nonlinear feed-forward, follows as well as the SDRE but with the LQR's
/// Δv: the feed-forward makes the accuracy, the state-dependent gain the
/// saving.
#[test]
fn an_eccentric_chief_with_large_errors() {
    let eccentric = |f: &mut ScenarioFile| {
        f.duration_s = 10_000.0;
        f.chief.orbit.semi_major_axis_km = Some(10_000.0);
        f.chief.orbit.eccentricity = Some(0.3);
        f.deputies[0].position_hill_m = vec![20.0, -120.0, 15.0];
        f.deputies[0].attitude.mrp = Some(vec![0.2, -0.3, 0.1]);
        let c = control(f, 0);
        c.settling_time_s = Some(5000.0);
        // The reconfiguration starts at once and lasts the first 3000 s.
        let g = f.deputies[0].guidance.as_mut().unwrap();
        let r = g.reconfiguration.as_mut().unwrap();
        (r.start_s, r.duration_s) = (0.0, 3000.0);
    };
    let (sdre, _) = with(DesignKind::Sdre, eccentric);
    let (lqr, _) = with(DesignKind::Lqr, eccentric);
    let (scheduled, _) = with(DesignKind::LqrScheduled, eccentric);
    assert!(sdre.position_error_rms_m < 1e-8 && scheduled.position_error_rms_m < 1e-8, "{sdre:?}");
    assert!(lqr.position_error_rms_m > 0.6 && lqr.position_error_rms_m < 0.8, "{lqr:?}");
    assert!(lqr.settling_time_s.is_none() && sdre.settling_time_s.is_some());
    assert!((sdre.delta_v_m_s - 2.44).abs() < 0.01 && (lqr.delta_v_m_s - 2.64).abs() < 0.01, "{sdre:?} {lqr:?}");
    assert!((scheduled.delta_v_m_s - lqr.delta_v_m_s).abs() < 0.01);
}
