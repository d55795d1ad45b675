use super::embedded::{Tableau, RK87};
use super::*;
use crate::astro::constants::GM_EARTH;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Two-body problem, state [r, v] in m and m/s; records the latest time seen.
struct Kepler {
    max_time_seen: f64,
}

impl OdeSystem for Kepler {
    fn dimension(&self) -> usize {
        6
    }
    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), DerivativeError> {
        self.max_time_seen = self.max_time_seen.max(t);
        let r3 = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]).powf(1.5);
        dydt[..3].copy_from_slice(&y[3..]);
        for i in 0..3 {
            dydt[3 + i] = -GM_EARTH * y[i] / r3;
        }
        Ok(())
    }
}

/// An elliptic orbit: a = 8000 km, e = 0.2, start at periapsis.
fn initial_state() -> (Vec<f64>, f64) {
    let a = 8.0e6;
    let e = 0.2;
    let rp = a * (1.0 - e);
    let vp = (GM_EARTH * (1.0 + e) / rp).sqrt();
    let period = 2.0 * std::f64::consts::PI * (a * a * a / GM_EARTH).sqrt();
    (vec![rp, 0.0, 0.0, 0.0, vp * 0.8, vp * 0.6], period)
}

fn invariants(y: &[f64]) -> (f64, [f64; 3]) {
    let r = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]).sqrt();
    let v2 = y[3] * y[3] + y[4] * y[4] + y[5] * y[5];
    let h = [y[1] * y[5] - y[2] * y[4], y[2] * y[3] - y[0] * y[5], y[0] * y[4] - y[1] * y[3]];
    (0.5 * v2 - GM_EARTH / r, h)
}

fn tight() -> Tolerances {
    Tolerances { relative: 1e-13, absolute: 1e-6, initial_step: None, max_step: None }
}

/// Final state after `steps` equal RK4 steps over one period.
fn rk4_solution(steps: u32) -> Vec<f64> {
    let (mut y, period) = initial_state();
    let mut t = 0.0;
    let mut integ = Integrator::new(Method::Rk4 { step: period / f64::from(steps) }, 6).unwrap();
    integ.advance(&mut Kepler { max_time_seen: 0.0 }, &mut t, &mut y, period).unwrap();
    y
}

/// Order from three solutions at h, h/2, h/4 (no reference needed):
/// p = log2(|y_h − y_{h/2}| / |y_{h/2} − y_{h/4}|).
#[test]
fn rk4_converges_at_order_four() {
    let distance = |a: &[f64], b: &[f64]| (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt();
    let solutions: Vec<_> = [800, 1600, 3200, 6400].into_iter().map(rk4_solution).collect();
    for w in solutions.windows(3) {
        let order = (distance(&w[0], &w[1]) / distance(&w[1], &w[2])).log2();
        assert!((order - 4.0).abs() < 0.1, "measured RK4 order {order}");
    }
}

/// Σ b_i c_i^(k−1) = 1/k (bushy trees) and Σ b_i a_ij c_j^(k−2) = 1/(k(k−1))
/// (tall trees of height 2) for every k up to the order, and a violation at
/// order + 1 where these two families already fail (not for RK8(7)13M's
/// 8th-order weights, which break only other 9th-order trees). The full set of rooted-tree conditions is
/// verified in exact arithmetic by tools/reference/verify_rk87.py.
#[allow(clippy::needless_range_loop)] // b_i a_ij c_j sums read as written
fn check_order_conditions<const S: usize>(tab: &Tableau<S>, weights: &[f64; S], order: i32, fails_above: bool) {
    let quadrature = |k: i32| (0..S).map(|i| weights[i] * tab.c[i].powi(k - 1)).sum::<f64>() - 1.0 / f64::from(k);
    let tall = |k: i32| {
        let mut sum = 0.0;
        for i in 0..S {
            for j in 0..i {
                sum += weights[i] * tab.a[i][j] * tab.c[j].powi(k - 2);
            }
        }
        sum - 1.0 / f64::from(k * (k - 1))
    };
    for k in 1..=order {
        assert!(quadrature(k).abs() < 2e-15, "quadrature condition {k}: {:e}", quadrature(k));
        if k >= 2 {
            assert!(tall(k).abs() < 2e-15, "tall condition {k}: {:e}", tall(k));
        }
    }
    if fails_above {
        assert!(
            quadrature(order + 1).abs().max(tall(order + 1).abs()) > 1e-8,
            "order {} conditions all hold",
            order + 1
        );
    }
}

#[test]
fn dormand_prince_54_order_conditions() {
    check_order_conditions(&dopri54_tableau::TABLEAU, &dopri54_tableau::TABLEAU.b_high, 5, true);
    check_order_conditions(&dopri54_tableau::TABLEAU, &dopri54_tableau::TABLEAU.b_low, 4, true);
}

#[test]
fn prince_dormand_87_order_conditions() {
    check_order_conditions(&RK87, &RK87.b_high, 8, false);
    check_order_conditions(&RK87, &RK87.b_low, 7, true);
}

#[test]
fn tableaus_are_consistent() {
    fn check<const S: usize>(tab: &Tableau<S>) {
        for s in 0..S {
            let row: f64 = tab.a[s].iter().sum();
            assert!((row - tab.c[s]).abs() < 1e-15, "row {s}");
        }
        assert!((tab.b_high.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!((tab.b_low.iter().sum::<f64>() - 1.0).abs() < 1e-15);
    }
    check(&dopri54_tableau::TABLEAU);
    check(&RK87);
    assert_eq!(RK87.c.len(), super::rk87_tableau::STAGES);
}

#[test]
fn pd87_conserves_two_body_invariants_over_ten_orbits() {
    let (y0, period) = initial_state();
    let (e0, h0) = invariants(&y0);
    let mut y = y0.clone();
    let mut t = 0.0;
    let mut integ = Integrator::new(Method::PrinceDormand87(tight()), 6).unwrap();
    let mut sys = Kepler { max_time_seen: 0.0 };
    let mut worst_energy: f64 = 0.0;
    let mut worst_momentum: f64 = 0.0;
    for k in 1..=100 {
        integ.advance(&mut sys, &mut t, &mut y, period * k as f64 / 10.0).unwrap();
        let (e, h) = invariants(&y);
        worst_energy = worst_energy.max(((e - e0) / e0).abs());
        let dh = ((h[0] - h0[0]).powi(2) + (h[1] - h0[1]).powi(2) + (h[2] - h0[2]).powi(2)).sqrt();
        worst_momentum = worst_momentum.max(dh / (h0[0] * h0[0] + h0[1] * h0[1] + h0[2] * h0[2]).sqrt());
    }
    assert!(worst_energy <= 1e-12 && worst_momentum <= 1e-12, "energy {worst_energy:e}, momentum {worst_momentum:e}");
}

#[test]
fn adaptive_methods_land_exactly_and_never_step_across() {
    for method in [Method::DormandPrince54(tight()), Method::PrinceDormand87(tight()), Method::Rk4 { step: 7.0 }] {
        let (mut y, _) = initial_state();
        let mut t = 0.0;
        let mut integ = Integrator::new(method, 6).unwrap();
        let mut sys = Kepler { max_time_seen: 0.0 };
        for boundary in [0.3, 10.0, 10.000_001, 123.456, 1000.0] {
            integ.advance(&mut sys, &mut t, &mut y, boundary).unwrap();
            assert_eq!(t, boundary);
            assert!(sys.max_time_seen <= boundary, "{method:?} evaluated at {} past {boundary}", sys.max_time_seen);
        }
    }
}

#[test]
fn integrates_backwards() {
    let (y0, period) = initial_state();
    let mut y = y0.clone();
    let mut t = 0.0;
    let mut integ = Integrator::new(Method::PrinceDormand87(tight()), 6).unwrap();
    let mut sys = Kepler { max_time_seen: 0.0 };
    integ.advance(&mut sys, &mut t, &mut y, 0.37 * period).unwrap();
    integ.advance(&mut sys, &mut t, &mut y, 0.0).unwrap();
    assert!((0..3).all(|i| (y[i] - y0[i]).abs() < 1e-5));
}

#[test]
fn failures_are_reported_not_panics() {
    struct Blows;
    impl OdeSystem for Blows {
        fn dimension(&self) -> usize {
            1
        }
        fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), DerivativeError> {
            if t > 5.0 {
                return Err(DerivativeError { model: "test".into(), t, detail: "boom".into() });
            }
            dydt[0] = y[0] * y[0];
            Ok(())
        }
    }
    let mut y = [1.0];
    let mut t = 0.0;
    // y' = y² blows up at t = 1.
    let mut integ = Integrator::new(Method::DormandPrince54(tight()), 1).unwrap();
    let err = integ.advance(&mut Blows, &mut t, &mut y, 2.0).unwrap_err();
    assert!(
        matches!(err, IntegrationError::StepSizeUnderflow { .. } | IntegrationError::NonFiniteState { .. }),
        "{err}"
    );
    let mut y = [0.0];
    let mut t = 0.0;
    let mut integ = Integrator::new(Method::Rk4 { step: 1.0 }, 1).unwrap();
    assert!(matches!(integ.advance(&mut Blows, &mut t, &mut y, 10.0), Err(IntegrationError::Derivative(_))));
    assert_eq!(t, 5.0);
    assert!(Integrator::new(Method::Rk4 { step: -1.0 }, 1).is_err());
}

/// The step cap stops an interval that would take too many steps (an RK4
/// step of 1e-300 s used to run forever), and counts afresh after a reset;
/// a raised interrupt flag stops the next step; a past deadline too.
#[test]
fn limits_stop_the_integration() {
    let (y0, period) = initial_state();
    let mut sys = Kepler { max_time_seen: 0.0 };
    let mut integ = Integrator::new(Method::Rk4 { step: 1e-300 }, 6).unwrap();
    integ.set_limits(Limits { max_steps: Some(1000), ..Default::default() });
    let (mut t, mut y) = (0.0, y0.clone());
    let err = integ.advance(&mut sys, &mut t, &mut y, period).unwrap_err();
    assert!(matches!(err, IntegrationError::StepLimit { steps: 1000, .. }), "{err}");
    assert!(err.to_string().contains("1000 integrator steps"));

    let mut integ = Integrator::new(Method::PrinceDormand87(tight()), 6).unwrap();
    integ.set_limits(Limits { max_steps: Some(50), ..Default::default() });
    let (mut t, mut y) = (0.0, y0.clone());
    for k in 1..=4 {
        integ.reset_step_count();
        integ.advance(&mut sys, &mut t, &mut y, period * k as f64 / 4.0).unwrap();
    }
    integ.reset_step_count();
    assert!(matches!(integ.advance(&mut sys, &mut t, &mut y, 100.0 * period), Err(IntegrationError::StepLimit { .. })));

    let flag = Arc::new(AtomicBool::new(true));
    let mut integ = Integrator::new(Method::Rk4 { step: 1.0 }, 6).unwrap();
    integ.set_limits(Limits { interrupt: Some(flag.clone()), ..Default::default() });
    let (mut t, mut y) = (0.0, y0.clone());
    assert_eq!(integ.advance(&mut sys, &mut t, &mut y, 10.0), Err(IntegrationError::Interrupted { t: 0.0 }));
    flag.store(false, Ordering::Relaxed);
    integ.advance(&mut sys, &mut t, &mut y, 10.0).unwrap();

    let mut integ = Integrator::new(Method::Rk4 { step: 1.0 }, 6).unwrap();
    integ.set_limits(Limits { deadline: Some(Instant::now()), ..Default::default() });
    let (mut t, mut y) = (0.0, y0);
    assert!(matches!(integ.advance(&mut sys, &mut t, &mut y, 10.0), Err(IntegrationError::Deadline { .. })));
}
