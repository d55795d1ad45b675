//! A deterministic sweep of random stabilisable CAREs through `riccati::care::solve_care`.
//!
//! Every order n = 2..=42 with m ∈ {1, ⌈n/3⌉, ⌈2n/3⌉, n} inputs (duplicates removed): 161 problems
//! from a local xorshift64* generator with a fixed seed, so every run sees the same matrices.
//!
//! * A = M − sI, M with entries uniform in [−1, 1) scaled by √(3/n) (spectrum roughly in the unit
//!   disc), the shift s placed halfway between consecutive real parts so that the
//!   k = max(1, min(3m, ⌊n/2⌋)) right-most eigenvalues (one more rather than split a complex pair)
//!   are unstable and the others stable. At most about three unstable modes per input keep the
//!   problems numerically stabilisable: with half of 20–42 modes unstable and m = 1 the stabilising
//!   X reaches 1e10–1e17 and scipy's `solve_continuous_are` itself returns non-stabilising X;
//! * B: n × m uniform; (A, B) is controllable with probability one;
//! * Q = s_Q (CᵀC + 10⁻³ I) with C p × n, p cycling through 1..n: positive definite, and mostly
//!   rank-deficient apart from the 10⁻³ I, so detectability rests on the small term;
//! * R = s_R (LLᵀ + 0.1 I), L m × m; the scales s_Q, s_R cycle through 10⁻², 1, 10² (nine
//!   combinations), so the solution spans several orders of magnitude.
//!
//! Checked for each problem: the solver succeeds; the CAREX normalised residual, recomputed here
//! from an independently formed G = B R⁻¹ Bᵀ (nalgebra Cholesky) and the definition, is ≤ 1e-12, and
//! so is the one in the diagnostics; A − GX is stable by the diagnostics and by the eigenvalues of
//! nalgebra's real Schur form; X is positive semidefinite (Q > 0 makes the stabilising X positive
//! definite). Run with `--nocapture` for the summary.
//!
//! Cross-check, done once outside the test on the same 161 matrices: scipy 1.17.1
//! `solve_continuous_are` solves every one, normalised residual ≤ 4.1e-15, A − GX stable,
//! ‖X‖_F ≤ 1.1e8, Hamiltonian eigenvalues at least 9.3e-3 from the imaginary axis.

// `!(x <= bound)` is deliberate: a NaN must fail the check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod common;

use common::Rng;
use nalgebra::DMatrix;
use riccati::care::solve_care;
use std::time::Instant;

/// Normalised residual allowed (issue requirement).
const RESIDUAL_TOLERANCE: f64 = 1e-12;

/// Real parts of the eigenvalues from nalgebra's real Schur form.
fn eigenvalue_real_parts(m: &DMatrix<f64>) -> Vec<f64> {
    let schur = nalgebra::linalg::Schur::try_new(m.clone(), f64::EPSILON, 100_000)
        .unwrap_or_else(|| panic!("nalgebra Schur did not converge"));
    schur.complex_eigenvalues().iter().map(|z| z.re).collect()
}

fn abscissa(m: &DMatrix<f64>) -> f64 {
    eigenvalue_real_parts(m).into_iter().fold(f64::NEG_INFINITY, f64::max)
}

/// CAREX normalised residual ‖AᵀX + XA − XGX + Q‖_F / (‖Q‖_F + 2‖A‖_F‖X‖_F + ‖G‖_F‖X‖_F²).
fn carex_residual(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
    let res = a.transpose() * x + x * a - x * g * x + q;
    let xn = x.norm();
    res.norm() / (q.norm() + 2.0 * a.norm() * xn + g.norm() * xn * xn)
}

struct Problem {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    q: DMatrix<f64>,
    r: DMatrix<f64>,
    unstable: usize,
    label: String,
}

fn problem(rng: &mut Rng, case: usize, n: usize, m: usize) -> Problem {
    // Spectrum of the random part, then a shift leaving the `wanted` right-most eigenvalues unstable
    // (a complex pair is never split) and the others stable.
    let raw = rng.uniform_by_columns(n, n) * (3.0 / n as f64).sqrt();
    let mut re = eigenvalue_real_parts(&raw);
    re.sort_by(|x, y| y.total_cmp(x));
    let wanted = (3 * m).min(n / 2).max(1);
    let mut k = wanted;
    while k < n && re[k - 1] - re[k] <= 1e-9 * (1.0 + re[k - 1].abs()) {
        k += 1;
    }
    let shift = if k < n { 0.5 * (re[k - 1] + re[k]) } else { re[n - 1] - 0.1 };
    let mut a = raw;
    for i in 0..n {
        a[(i, i)] -= shift;
    }
    let unstable = eigenvalue_real_parts(&a).iter().filter(|&&re| re >= 0.0).count();
    let b = rng.uniform_by_columns(n, m);
    let p = 1 + case % n;
    let c = rng.uniform_by_columns(p, n);
    let l = rng.uniform_by_columns(m, m);
    let scales = [1e-2, 1.0, 1e2];
    let (s_q, s_r) = (scales[case % 3], scales[(case / 3) % 3]);
    let q = (c.transpose() * &c + DMatrix::identity(n, n) * 1e-3) * s_q;
    let r = (&l * l.transpose() + DMatrix::identity(m, m) * 0.1) * s_r;
    let label =
        format!("case {case}: n = {n}, m = {m}, rank C = {p}, s_Q = {s_q:e}, s_R = {s_r:e}, {unstable} unstable");
    Problem { a, b, q, r, unstable, label }
}

fn input_counts(n: usize) -> Vec<usize> {
    let mut ms = vec![1, n.div_ceil(3), (2 * n).div_ceil(3), n];
    ms.sort_unstable();
    ms.dedup();
    ms
}

#[test]
fn random_stabilisable_problems_n_2_to_42() {
    let mut rng = Rng::new(0x5EED_CA8E);
    let start = Instant::now();
    let mut failures = Vec::new();
    let mut cases = 0;
    let mut worst_residual = (0.0_f64, String::new());
    let mut worst_margin = (f64::NEG_INFINITY, String::new());
    let mut worst_mismatch = 0.0_f64;
    let mut total_unstable = 0;
    let mut iterations = Vec::new();
    let mut refinements = Vec::new();
    for n in 2..=42 {
        for m in input_counts(n) {
            let p = problem(&mut rng, cases, n, m);
            cases += 1;
            total_unstable += p.unstable;
            assert!(p.unstable >= 1, "{}: A should have an unstable eigenvalue", p.label);
            let solution = match solve_care(&p.a, &p.b, &p.q, &p.r) {
                Ok(s) => s,
                Err(e) => {
                    failures.push(format!("{}: solve_care failed: {e}", p.label));
                    continue;
                }
            };
            let x = &solution.x;
            // G = B R⁻¹ Bᵀ formed here, not by the crate.
            let chol = p.r.clone().cholesky().expect("R is SPD by construction");
            let g = &p.b * chol.solve(&p.b.transpose());
            let g = (&g + g.transpose()) * 0.5;
            let residual = carex_residual(&p.a, &g, &p.q, x);
            let closed = abscissa(&(&p.a - &g * x));
            let x_min = x.clone().symmetric_eigenvalues().min();
            let d = &solution.diagnostics;
            iterations.push(d.iterations);
            refinements.push(d.refinement_steps);
            if residual > worst_residual.0 || d.residual > worst_residual.0 {
                worst_residual = (residual.max(d.residual), p.label.clone());
            }
            if closed > worst_margin.0 {
                worst_margin = (closed, p.label.clone());
            }
            worst_mismatch = worst_mismatch.max((closed - d.closed_loop_abscissa).abs() / closed.abs());
            if !(residual <= RESIDUAL_TOLERANCE && d.residual <= RESIDUAL_TOLERANCE) {
                failures.push(format!(
                    "{}: normalised residual {residual:.3e} (recomputed), {:.3e} (diagnostics) > \
                     {RESIDUAL_TOLERANCE:e}",
                    p.label, d.residual
                ));
            }
            if !(closed < 0.0 && d.closed_loop_abscissa < 0.0) {
                failures.push(format!(
                    "{}: A − GX not stable: abscissa {closed:e} (nalgebra Schur), {:e} (diagnostics)",
                    p.label, d.closed_loop_abscissa
                ));
            }
            if !(x_min >= -1e-12 * x.norm()) {
                failures.push(format!("{}: X not positive semidefinite, λ_min = {x_min:e}", p.label));
            }
        }
    }
    let elapsed = start.elapsed();
    let mean = |v: &[usize]| v.iter().sum::<usize>() as f64 / v.len().max(1) as f64;
    println!(
        "random sweep: {cases} problems (n = 2..42, {total_unstable} unstable open-loop eigenvalues in all), {:.2} s",
        elapsed.as_secs_f64()
    );
    println!("  max normalised residual {:.3e} ({})", worst_residual.0, worst_residual.1);
    println!("  closed loop closest to the axis: abscissa {:.3e} ({})", worst_margin.0, worst_margin.1);
    println!("  max relative mismatch diagnostics vs nalgebra abscissa {worst_mismatch:.1e}");
    println!(
        "  sign iterations mean {:.1} max {}, refinement steps mean {:.2} max {}",
        mean(&iterations),
        iterations.iter().max().copied().unwrap_or(0),
        mean(&refinements),
        refinements.iter().max().copied().unwrap_or(0)
    );
    assert_eq!(cases, 161);
    assert!(failures.is_empty(), "{} of {cases} random problems failed:\n{}", failures.len(), failures.join("\n"));
}
