use super::*;
use crate::care::{control_weight, solve_care_g, Method};
use crate::test_support::{random_care, Rng};

#[test]
fn warm_start_converges_to_the_cold_solution() {
    let mut rng = Rng::new(99);
    for &(n, m) in &[(4, 2), (12, 6), (21, 6)] {
        let [a, b, q, r] = random_care(&mut rng, n, m);
        let g = control_weight(&a, &b, &r).unwrap();
        let cold = solve_care_g(&a, &g, &q).unwrap();
        let start = &cold.x * (1.0 + 1e-3) + rng.spd(n, 0.0) * (1e-4 * cold.x.norm() / n as f64);
        let warm = solve_care_warm(&a, &g, &q, &start, &NewtonOptions::default()).unwrap();
        assert_eq!(warm.diagnostics.method, Method::NewtonKleinman);
        assert!(warm.diagnostics.iterations <= 6, "n = {n}: {} iterations", warm.diagnostics.iterations);
        let error = (&warm.x - &cold.x).norm() / cold.x.norm();
        assert!(error <= 1e-12, "n = {n}: warm vs cold {error:e}");
        assert!(warm.diagnostics.residual <= 1e-13, "{:e}", warm.diagnostics.residual);
    }
}

#[test]
fn slowly_varying_sequence_tracks_cold_solves() {
    let mut rng = Rng::new(5);
    let [a0, b, q, r] = random_care(&mut rng, 12, 6);
    let a1 = rng.matrix(12, 12);
    let g = control_weight(&a0, &b, &r).unwrap();
    let mut x = solve_care_g(&a0, &g, &q).unwrap().x;
    for k in 1..=50 {
        let a = &a0 + &a1 * (1e-3 * k as f64);
        let warm = solve_care_warm(&a, &g, &q, &x, &NewtonOptions::default()).unwrap();
        let cold = solve_care_g(&a, &g, &q).unwrap();
        let error = (&warm.x - &cold.x).norm() / cold.x.norm();
        assert!(error <= 1e-10, "step {k}: {error:e}");
        assert_eq!(warm.diagnostics.method, Method::NewtonKleinman, "step {k}");
        x = warm.x;
    }
}

#[test]
fn a_destabilising_start_falls_back_to_the_direct_method() {
    let mut rng = Rng::new(11);
    let [a, b, q, r] = random_care(&mut rng, 6, 2);
    let a = a + DMatrix::identity(6, 6) * 3.0; // strongly unstable open loop
    let g = control_weight(&a, &b, &r).unwrap();
    let zero = DMatrix::zeros(6, 6);
    let s = solve_care_warm(&a, &g, &q, &zero, &NewtonOptions::default()).unwrap();
    assert_eq!(s.diagnostics.method, Method::NewtonKleinmanFallback);
    assert!(s.diagnostics.residual <= 1e-12);
}

#[test]
fn line_search_never_increases_the_residual_model() {
    let mut rng = Rng::new(3);
    let (r, n, g) = (rng.matrix(5, 5), rng.matrix(5, 5), rng.spd(5, 0.0));
    let (r, n) = (&r + r.transpose(), &n + n.transpose());
    let t = line_search_step(&r, &(&n * &g * &n));
    let f = |t: f64| ((1.0 - t) * &r - t * t * (&n * &g * &n)).norm_squared();
    assert!(t > 0.0 && t <= 2.0);
    for k in 1..=200 {
        let s = 2.0 * k as f64 / 200.0;
        assert!(f(t) <= f(s) * (1.0 + 1e-12), "t = {t} beaten by {s}");
    }
}

#[test]
fn reusable_state_follows_the_size_and_reset_forgets_the_reference() {
    let mut rng = Rng::new(21);
    let mut warm = WarmCare::new(4);
    for &(n, m) in &[(4, 2), (4, 2), (7, 3), (4, 1)] {
        let [a, b, q, r] = random_care(&mut rng, n, m);
        let g = control_weight(&a, &b, &r).unwrap();
        let cold = solve_care_g(&a, &g, &q).unwrap();
        let start = &cold.x * (1.0 + 1e-4);
        // The reference of the previous (unrelated) problem is carried over:
        // still the right answer.
        let carried = warm.solve(&a, &g, &q, &start, &NewtonOptions::default()).unwrap();
        assert!((&carried.x - &cold.x).norm() <= 1e-12 * cold.x.norm(), "n = {n}");
        // After a reset, exactly what a fresh state computes.
        warm.reset();
        let reset = warm.solve(&a, &g, &q, &start, &NewtonOptions::default()).unwrap();
        let fresh = solve_care_warm(&a, &g, &q, &start, &NewtonOptions::default()).unwrap();
        assert_eq!(reset.x, fresh.x, "n = {n}: nothing but the reference may carry over");
    }
}

#[test]
fn a_sequence_reuses_the_schur_form_and_certifies_each_result() {
    let mut rng = Rng::new(8);
    let [a0, b, q, r] = random_care(&mut rng, 12, 6);
    let a1 = rng.matrix(12, 12);
    let g = control_weight(&a0, &b, &r).unwrap();
    let mut x = solve_care_g(&a0, &g, &q).unwrap().x;
    let mut warm = WarmCare::new(12);
    let mut exact = 0;
    for k in 1..=100 {
        let a = &a0 + &a1 * (2e-4 * k as f64);
        let s = warm.solve(&a, &g, &q, &x, &NewtonOptions::default()).unwrap();
        let cold = solve_care_g(&a, &g, &q).unwrap();
        assert_eq!(s.diagnostics.method, Method::NewtonKleinman, "step {k}");
        let error = (&s.x - &cold.x).norm() / cold.x.norm();
        assert!(error <= 1e-11, "step {k}: {error:e}");
        assert!(s.diagnostics.residual <= 1e-13, "step {k}: {:e}", s.diagnostics.residual);
        // The reported abscissa is within the drift of the true one here (a
        // mildly non-normal closed loop), and the drift is bounded by the policy.
        let true_abscissa = cold.diagnostics.closed_loop_abscissa;
        let d = s.diagnostics;
        assert!(
            d.abscissa_drift <= NewtonOptions::default().max_relative_drift * d.closed_loop_abscissa.abs(),
            "step {k}"
        );
        assert!(
            (d.closed_loop_abscissa - true_abscissa).abs() <= 2.0 * d.abscissa_drift + 1e-12,
            "step {k}: {} vs {true_abscissa} (drift {:e})",
            d.closed_loop_abscissa,
            d.abscissa_drift
        );
        if d.abscissa_drift == 0.0 {
            exact += 1;
        }
        x = s.x;
    }
    // Most updates reuse the reference (no Schur form, drift > 0).
    assert!(exact < 20, "{exact} of 100 updates needed a new Schur form");
}

/// Q is re-checked and re-transformed only when it changes: a changed Q
/// with the same reference gives its own solution, and a Q that turns
/// indefinite is still rejected.
#[test]
fn a_changed_weight_is_noticed_by_the_state() {
    let mut rng = Rng::new(71);
    let [a, b, q, r] = random_care(&mut rng, 8, 3);
    let g = control_weight(&a, &b, &r).unwrap();
    let mut state = WarmCare::new(8);
    let options = NewtonOptions::default();
    let x = state.solve(&a, &g, &q, &solve_care_g(&a, &g, &q).unwrap().x, &options).unwrap().x;
    // Same reference, Q scaled by 1.001: the answer must be the new problem's.
    let q2 = &q * 1.001;
    let warm = state.solve(&a, &g, &q2, &x, &options).unwrap();
    let cold = solve_care_g(&a, &g, &q2).unwrap();
    assert!((&warm.x - &cold.x).norm() <= 1e-11 * cold.x.norm());
    // Back to Q, then an indefinite Q of the same shape.
    let warm = state.solve(&a, &g, &q, &x, &options).unwrap();
    assert!((&warm.x - &x).norm() <= 1e-11 * x.norm());
    let mut indefinite = q.clone();
    indefinite[(0, 0)] = -10.0 * q.norm();
    assert!(matches!(
        state.solve(&a, &g, &indefinite, &x, &options),
        Err(RiccatiError::NotPositiveSemidefinite { name: "Q", .. })
    ));
}
