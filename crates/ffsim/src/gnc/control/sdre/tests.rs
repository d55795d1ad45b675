use super::*;
use crate::astro::constants::GM_EARTH;
use crate::gnc::model::sdc::orbit;
use crate::gnc::model::sdc::{BodyModel, IntegralStates, SdcOptions};
use crate::gnc::model::{ActuationModel, TargetRates};
use nalgebra::{Matrix3, Vector3 as V3};

const RADIUS_M: f64 = 6.9e6;

fn chief() -> ChiefMotion {
    let n = (GM_EARTH / RADIUS_M.powi(3)).sqrt();
    ChiefMotion { mu: GM_EARTH, radius: RADIUS_M, theta_dot: n, theta_ddot: 0.0 }
}

/// A hold point 100 m behind the chief, the body aligned with the Hill frame.
fn hold_point(chief: &ChiefMotion) -> TargetState {
    TargetState {
        position: Vector3::new(0.0, -100.0, 0.0),
        velocity: Vector3::zeros(),
        acceleration: Vector3::zeros(),
        hill_from_target: Matrix3::identity(),
        rates: TargetRates { omega: Vector3::new(0.0, 0.0, chief.theta_dot), omega_dot: Vector3::zeros() },
    }
}

fn model(integrals: IntegralStates) -> SdcModel {
    let inertia = Matrix3::new(60.0, 2.0, -1.0, 2.0, 80.0, 1.5, -1.0, 1.5, 50.0);
    SdcModel {
        mass: 340.0,
        body: BodyModel { inertia, inertia_inverse: inertia.try_inverse().unwrap() },
        options: SdcOptions { integrals, ..Default::default() },
        actuation: ActuationModel::ideal_wrench(),
    }
}

fn settings() -> SdreSettings {
    SdreSettings {
        design: Design::Sdre,
        weights: SdreWeights::for_wrench(0.1, 1e-3, 1e-3, 1e-3, 300.0, 0.05, 5e-3),
        update_every: 1,
        delay: false,
        scaling_time_s: 100.0,
        controllability_tolerance: 1e-9,
    }
}

/// The initial error: 10 m per axis, 30° about a skew axis, 1 deg/s.
fn initial_error(n: usize) -> DVector<f64> {
    let mut x = DVector::zeros(n);
    x.rows_mut(0, 3).copy_from(&Vector3::new(10.0, -10.0, 10.0));
    let sigma = Vector3::new(1.0, -2.0, 0.5).normalize() * (30f64.to_radians() / 4.0).tan();
    x.rows_mut(6, 3).copy_from(&sigma);
    x.rows_mut(9, 3).copy_from(&(Vector3::new(1.0, -1.0, 0.5).normalize() * 1f64.to_radians()));
    x
}

/// RK4 over one control period with the command held (the plant is the
/// model's own nonlinear equations: perfect knowledge, ideal actuation).
fn step(m: &SdcModel, c: &ChiefMotion, t: &TargetState, x: &DVector<f64>, u: &DVector<f64>, dt: f64) -> DVector<f64> {
    let u = u.as_slice();
    let substeps = 10;
    let h = dt / substeps as f64;
    let mut y = x.clone();
    for _ in 0..substeps {
        let k1 = m.derivative(c, t, &y, u);
        let k2 = m.derivative(c, t, &(&y + &k1 * (h / 2.0)), u);
        let k3 = m.derivative(c, t, &(&y + &k2 * (h / 2.0)), u);
        let k4 = m.derivative(c, t, &(&y + &k3 * h), u);
        y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    y
}

/// The closed loop from a large initial error converges, for orders 12, 15
/// and 21, the gain updated at every 1 Hz tick.
#[test]
fn closed_loop_converges_from_a_large_error() {
    const TICKS: usize = 7200;
    for integrals in [
        IntegralStates::default(),
        IntegralStates { position: true, ..Default::default() },
        IntegralStates { position: true, attitude: true, position_twice: true, ..Default::default() },
    ] {
        let m = model(integrals);
        let n = m.order();
        let mut controller = SdreController::new(m.clone(), settings()).unwrap();
        let (c, target) = (chief(), hold_point(&chief()));
        let mut x = initial_error(n);
        // Two hours: the double integral of order 21 settles slowest.
        for k in 0..TICKS {
            controller.command(k as f64, &c, &target, &x);
            x = step(&m, &c, &target, &x, controller.input(), 1.0);
            assert!(x.iter().all(|v| v.is_finite()), "n = {n}, tick {k}");
        }
        let position = x.rows(0, 3).norm();
        let angle = 4.0 * x.rows(6, 3).norm().atan();
        assert!(position < 1e-3, "n = {n}: position error {position:e} m");
        assert!(angle < 1e-5, "n = {n}: attitude error {angle:e} rad");
        assert_eq!(controller.failures(), 0);
        assert_eq!(controller.update_times().count(), TICKS as u64);
    }
}

/// The warm-started gain is the cold solve's at the same state.
#[test]
fn warm_gain_matches_a_cold_solve() {
    let m = model(IntegralStates::default());
    let mut controller = SdreController::new(m.clone(), settings()).unwrap();
    let (c, target) = (chief(), hold_point(&chief()));
    let mut x = initial_error(12);
    for k in 0..50 {
        controller.command(k as f64, &c, &target, &x);
        x = step(&m, &c, &target, &x, controller.input(), 1.0);
    }
    controller.command(50.0, &c, &target, &x);
    let warm = controller.gain().unwrap().clone();
    let mut fresh = SdreController::new(m, settings()).unwrap();
    fresh.command(50.0, &c, &target, &x);
    let cold = fresh.gain().unwrap();
    assert!((&warm - cold).norm() <= 1e-9 * cold.norm(), "{:e}", (&warm - cold).norm() / cold.norm());
}

/// No torque authority: every update reports the loss of controllability
/// with its time, the command stays finite (feed-forward force only).
#[test]
fn zero_torque_authority_is_reported_not_diverged() {
    let m = model(IntegralStates::default());
    let mut s = settings();
    s.weights.input_sizes.rows_mut(3, 3).fill(0.0);
    s.update_every = 10;
    let mut controller = SdreController::new(m, s).unwrap();
    let (c, target) = (chief(), hold_point(&chief()));
    let x = initial_error(12);
    let mut failed_at = Vec::new();
    for k in 0..30 {
        let outcome = controller.command(k as f64, &c, &target, &x);
        let u = controller.input();
        assert!(u.iter().all(|v| v.is_finite()));
        assert_eq!(&u.as_slice()[3..], &[0.0; 3]);
        assert_eq!(u, controller.feedforward_input());
        if let Some(failure) = outcome.failure {
            assert!(matches!(failure, GainFailure::NotControllable { .. }), "{failure}");
            assert!(failure.to_string().contains("not controllable"));
            failed_at.push(k);
        }
    }
    assert!(controller.gain().is_none());
    assert_eq!(failed_at, vec![0, 10, 20]);
    assert_eq!(controller.failures(), 3);
}

/// The gain is held between updates; with the delay it applies a tick late.
#[test]
fn gain_is_held_between_updates_and_delayed_by_a_tick() {
    let m = model(IntegralStates::default());
    let (c, target) = (chief(), hold_point(&chief()));
    let mut s = settings();
    s.update_every = 5;
    let mut controller = SdreController::new(m.clone(), s.clone()).unwrap();
    let mut x = initial_error(12);
    let mut gains = Vec::new();
    for k in 0..12 {
        let outcome = controller.command(k as f64, &c, &target, &x);
        assert_eq!(outcome.updated, k % 5 == 0);
        gains.push(controller.gain().unwrap().clone());
        x = step(&m, &c, &target, &x, controller.input(), 1.0);
    }
    assert!(gains[1..5].iter().all(|g| g == &gains[0]));
    assert!(gains[5] != gains[4] && gains[6..10].iter().all(|g| g == &gains[5]));

    s.delay = true;
    let mut delayed = SdreController::new(m, s).unwrap();
    let x = initial_error(12);
    let first = delayed.command(0.0, &c, &target, &x);
    assert!(first.updated && delayed.gain().is_none() && delayed.input() == delayed.feedforward_input());
    let second = delayed.command(1.0, &c, &target, &x);
    assert!(!second.updated && delayed.gain().is_some() && delayed.input() != delayed.feedforward_input());
}

#[test]
fn bad_settings_are_rejected() {
    let m = model(IntegralStates::default());
    let mut s = settings();
    s.update_every = 0;
    assert_eq!(SdreController::new(m.clone(), s).unwrap_err(), SdreSetupError::UpdateEvery);
    let mut s = settings();
    s.weights.position_m = -1.0;
    assert!(matches!(SdreController::new(m.clone(), s), Err(SdreSetupError::Weight("position_m", _))));
    let mut s = settings();
    s.weights.input_sizes = DVector::from_element(5, 1.0);
    assert_eq!(SdreController::new(m.clone(), s).unwrap_err(), SdreSetupError::InputWidth { sizes: 5, inputs: 6 });
    let mut s = settings();
    s.weights.input_sizes[2] = f64::NAN;
    assert!(matches!(SdreController::new(m, s), Err(SdreSetupError::InputSize { index: 2, .. })));
    let bad = model(IntegralStates { position_twice: true, ..Default::default() });
    assert_eq!(SdreController::new(bad, settings()).unwrap_err(), SdreSetupError::Integrals);
}

/// The textbook LQR baseline: one constant gain, designed at the first tick
/// on the model at the chief (Clohessy–Wiltshire here) with zero attitude
/// error, equal to the SDRE gain at x = 0 with the target at the chief; a
/// single gain update over the run; with ideal actuation it brings the large
/// initial error back too.
#[test]
fn the_linear_lqr_has_one_constant_gain() {
    let m = model(IntegralStates::default());
    let (c, target) = (chief(), hold_point(&chief()));
    let mut s = settings();
    s.design = Design::Lqr;
    let mut lqr = SdreController::new(m.clone(), s).unwrap();
    let mut x = initial_error(12);
    let mut first = None;
    for k in 0..3000 {
        let outcome = lqr.command(k as f64, &c, &target, &x);
        assert_eq!(outcome.updated, k == 0);
        let g = lqr.gain().unwrap().clone();
        let reference = first.get_or_insert_with(|| g.clone());
        assert_eq!(&g, &*reference, "tick {k}");
        x = step(&m, &c, &target, &x, lqr.input(), 1.0);
    }
    assert_eq!(lqr.update_times().count(), 1);
    // The SDRE gain at the origin of a target at the chief.
    let origin = TargetState { position: Vector3::zeros(), ..target };
    let mut sdre = SdreController::new(m, settings()).unwrap();
    sdre.command(0.0, &c, &origin, &DVector::zeros(12));
    let at_origin = sdre.gain().unwrap();
    let reference = first.unwrap();
    assert!((&reference - at_origin).norm() <= 1e-9 * at_origin.norm());
    assert!(x.iter().all(|v| v.is_finite()) && x.rows(0, 3).norm() < 1e-2);
}

/// The linear LQR's feed-forward is that of its linear model, not the SDRE's
/// at the state: for a hold point (a non-natural target) with an attitude
/// error, the SDRE's force feed-forward turns with the body ([BH]) while the
/// LQR's assumes the body on the target frame and the CW gravity gradient.
#[test]
fn the_linear_lqr_feeds_forward_its_linear_model() {
    let m = model(IntegralStates::default());
    let (c, target) = (chief(), hold_point(&chief()));
    let mut s = settings();
    s.design = Design::Lqr;
    let mut lqr = SdreController::new(m.clone(), s.clone()).unwrap();
    let mut sdre = SdreController::new(m.clone(), settings()).unwrap();
    let x = initial_error(12);
    // Off the along-track axis, where the CW gravity gradient is not zero.
    let target = TargetState { position: V3::new(10.0, -100.0, 5.0), ..target };
    lqr.command(0.0, &c, &target, &x);
    sdre.command(0.0, &c, &target, &x);
    // CW at ρ_T: d_ev = A21 ρ_T, the body on T = H.
    let cw = orbit::tschauner_hempel(&c);
    let expected = -(cw.a21 * target.position) * m.mass;
    let got = lqr.feedforward_input().fixed_rows::<3>(0).into_owned();
    assert!((got - expected).norm() <= 1e-14 * expected.norm(), "{got} vs {expected}");
    let nonlinear = sdre.feedforward_input().fixed_rows::<3>(0).into_owned();
    assert!((nonlinear - expected).norm() > 0.1 * expected.norm(), "the SDRE's turns with the 30° error");
    // At zero error the two agree (up to the O(ρ/r) difference of the forms).
    let zero = DVector::zeros(12);
    lqr.command(1.0, &c, &target, &zero);
    sdre.command(1.0, &c, &target, &zero);
    let (a, b): (V3<f64>, V3<f64>) = (
        lqr.feedforward_input().fixed_rows::<3>(0).into_owned(),
        sdre.feedforward_input().fixed_rows::<3>(0).into_owned(),
    );
    assert!((a - b).norm() <= 1e-4 * b.norm(), "{a} vs {b}");
}

/// Twelve inputs (each axis of the ideal wrench doubled): the controller
/// runs with an N = 12 gain, the margin and the feed-forward work, and the
/// loop converges as with the six-input wrench.
#[test]
fn a_redundant_twelve_input_layout_converges() {
    let ideal = ActuationModel::ideal_wrench();
    let mut force = nalgebra::Matrix3xX::zeros(12);
    let mut torque = nalgebra::Matrix3xX::zeros(12);
    for j in 0..6 {
        force.set_column(2 * j, &ideal.force().column(j));
        force.set_column(2 * j + 1, &(-ideal.force().column(j)));
        torque.set_column(2 * j, &ideal.torque().column(j));
        torque.set_column(2 * j + 1, &(-ideal.torque().column(j)));
    }
    let mut m = model(IntegralStates::default());
    m.actuation = ActuationModel::new(force, torque).unwrap();
    let mut s = settings();
    s.weights.input_sizes =
        DVector::from_iterator(12, (0..12).map(|j| if j < 6 { 0.05 / 2f64.sqrt() } else { 5e-3 / 2f64.sqrt() }));
    let mut controller = SdreController::new(m.clone(), s).unwrap();
    let (c, target) = (chief(), hold_point(&chief()));
    let mut x = initial_error(12);
    for k in 0..3600 {
        let outcome = controller.command(k as f64, &c, &target, &x);
        assert!(outcome.failure.is_none(), "tick {k}: {:?}", outcome.failure);
        assert_eq!(controller.input().len(), 12);
        x = step(&m, &c, &target, &x, controller.input(), 1.0);
    }
    assert_eq!(controller.gain().unwrap().shape(), (12, 12));
    assert!(x.rows(0, 3).norm() < 1e-3 && 4.0 * x.rows(6, 3).norm().atan() < 1e-5, "{x}");
}
