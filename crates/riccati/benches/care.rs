//! Cost of the dense solvers on the problem sizes of the SDRE loop.
//!
//! - `care_cold`: [`riccati::care::solve_care`] (sign function + Newton refinement),
//! - `care_warm`: the SDRE-loop update, one [`riccati::newton::WarmCare`] kept across
//!   calls and alternating between problem k+1 (A perturbed by ~1e-3 relative) and
//!   problem k, each started from the other's solution: the steady state of a slowly
//!   varying sequence (the reference Schur form is reused, refreshed when the policy
//!   of `riccati::newton` asks),
//! - `care_warm_oneshot`: [`riccati::newton::solve_care_warm`] on problem k+1 started
//!   from the X of problem k with no state (one Schur form per call),
//! - `lyapunov`: [`riccati::lyapunov::solve_lyapunov`] on a stable A,
//!
//! at (n, m) = (12, 6) and (21, 6).
//!
//! The problems come from the tests' xorshift64* generator
//! (`tests/common`) that `bench/peers/care_peers.py` implements bit for bit, so that scipy and SLICOT
//! (slycot) are timed on exactly the same matrices; both print a checksum of the
//! problems to prove it. Run them side by side:
//!
//! ```text
//! cargo bench -p riccati --bench care
//! python3 bench/peers/care_peers.py
//! ```
//!
//! See `bench/peers/README.md`.

#[path = "../tests/common/mod.rs"]
mod common;

use common::Rng;
use criterion::{black_box, BenchmarkId, Criterion};
use nalgebra::DMatrix;
use riccati::care::{control_weight, normalised_residual, solve_care};
use riccati::lyapunov::solve_lyapunov;
use riccati::newton::{solve_care_warm, NewtonOptions, WarmCare};
use std::time::Duration;

/// (n, m) of the benchmarked problems.
const SIZES: [(usize, usize); 2] = [(12, 6), (21, 6)];

/// Relative size of the perturbation of A between two consecutive problems.
const PERTURBATION: f64 = 1e-3;

/// One benchmark problem, all matrices row-major `Vec`s first (the order in
/// which they are drawn and hashed), then as nalgebra matrices.
struct Problem {
    n: usize,
    m: usize,
    /// A of problem k.
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    /// Q = CᵀC + 0.1 I.
    q: DMatrix<f64>,
    /// R = DᵀD + 0.5 I.
    r: DMatrix<f64>,
    /// A of problem k+1: `A ∘ (1 + 1e-3 U)`, U uniform on [−1, 1).
    a_next: DMatrix<f64>,
    /// Stable A for the Lyapunov equation: `A − (max_i Σ_j |a_ij| + 0.1) I`
    /// (Gershgorin: every eigenvalue has real part ≤ −0.1).
    a_lyap: DMatrix<f64>,
    /// FNV-1a over the bit patterns of A, B, Q, R, A_next, A_lyap (row-major).
    checksum: u64,
    /// FNV-1a over A alone.
    checksum_a: u64,
}

/// Σ_k Mᵀ[i][k] M[k][j] + shift δ_ij for a row-major `rows × cols` M, summed in
/// ascending k (the Python side sums in the same order).
fn gram_plus_shift(mat: &[f64], rows: usize, cols: usize, shift: f64) -> Vec<f64> {
    let mut out = vec![0.0; cols * cols];
    for i in 0..cols {
        for j in 0..cols {
            let mut s = 0.0;
            for k in 0..rows {
                s += mat[k * cols + i] * mat[k * cols + j];
            }
            if i == j {
                s += shift;
            }
            out[i * cols + j] = s;
        }
    }
    out
}

fn problem(n: usize, m: usize) -> Problem {
    let mut rng = Rng::new(1000 * n as u64 + m as u64);
    let scale = 1.0 / (n as f64).sqrt();
    let a: Vec<f64> = (0..n * n).map(|_| rng.normalish() * scale).collect();
    let b = rng.uniform_rows(n, m);
    let c = rng.uniform_rows(n, n);
    let q = gram_plus_shift(&c, n, n, 0.1);
    let d = rng.uniform_rows(m, m);
    let r = gram_plus_shift(&d, m, m, 0.5);
    let a_next: Vec<f64> = a.iter().map(|&v| v * (1.0 + PERTURBATION * rng.uniform())).collect();
    let mut gershgorin = 0.0f64;
    for i in 0..n {
        let mut row = 0.0;
        for j in 0..n {
            row += a[i * n + j].abs();
        }
        gershgorin = gershgorin.max(row);
    }
    let shift = gershgorin + 0.1;
    let mut a_lyap = a.clone();
    for i in 0..n {
        a_lyap[i * n + i] -= shift;
    }

    let checksum_a = fnv1a(a.iter());
    let checksum = fnv1a(a.iter().chain(&b).chain(&q).chain(&r).chain(&a_next).chain(&a_lyap));
    Problem {
        n,
        m,
        a: DMatrix::from_row_slice(n, n, &a),
        b: DMatrix::from_row_slice(n, m, &b),
        q: DMatrix::from_row_slice(n, n, &q),
        r: DMatrix::from_row_slice(m, m, &r),
        a_next: DMatrix::from_row_slice(n, n, &a_next),
        a_lyap: DMatrix::from_row_slice(n, n, &a_lyap),
        checksum,
        checksum_a,
    }
}

/// FNV-1a, one 64-bit word (the IEEE bit pattern) per value.
fn fnv1a<'a>(values: impl Iterator<Item = &'a f64>) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for v in values {
        h ^= v.to_bits();
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Checksums and a one-off check of every solve, outside the timings.
fn report(problems: &[Problem]) {
    println!("riccati bench problems (compare with bench/peers/care_peers.py):");
    for p in problems {
        println!(
            "  n={:2} m={} seed={} checksum={:016x} fnv(A)={:016x}",
            p.n,
            p.m,
            1000 * p.n + p.m,
            p.checksum,
            p.checksum_a
        );
        let cold = solve_care(&p.a, &p.b, &p.q, &p.r).expect("cold CARE solves");
        let d = cold.diagnostics;
        println!(
            "    cold:  residual {:.2e}, abscissa {:+.3}, sign iterations {}, refinement steps {}, {:?}",
            d.residual, d.closed_loop_abscissa, d.iterations, d.refinement_steps, d.method
        );
        let g = control_weight(&p.a_next, &p.b, &p.r).expect("R is SPD");
        let warm = solve_care_warm(&p.a_next, &g, &p.q, &cold.x, &NewtonOptions::default()).expect("warm CARE solves");
        let reference = solve_care(&p.a_next, &p.b, &p.q, &p.r).expect("cold CARE of problem k+1 solves");
        let d = warm.diagnostics;
        println!(
            "    warm:  residual {:.2e}, abscissa {:+.3}, Newton iterations {}, {:?}; \
             ‖X_warm − X_cold‖/‖X_cold‖ = {:.1e}, ‖X_k+1 − X_k‖/‖X_k‖ = {:.1e}",
            d.residual,
            d.closed_loop_abscissa,
            d.iterations,
            d.method,
            (&warm.x - &reference.x).norm() / reference.x.norm(),
            (&reference.x - &cold.x).norm() / cold.x.norm()
        );
        // The steady state timed by `care_warm`: 20 alternating updates with one state.
        let g_k = control_weight(&p.a, &p.b, &p.r).expect("R is SPD");
        let mut state = WarmCare::new(p.n);
        let (mut worst, mut exact, mut iterations) = (0.0f64, 0, 0);
        let mut x = cold.x.clone();
        for k in 0..20 {
            let (a, g, truth) = if k % 2 == 0 { (&p.a_next, &g, &reference.x) } else { (&p.a, &g_k, &cold.x) };
            let s = state.solve(a, g, &p.q, &x, &NewtonOptions::default()).expect("warm CARE solves");
            worst = worst.max((&s.x - truth).norm() / truth.norm());
            exact += usize::from(s.diagnostics.abscissa_drift == 0.0);
            iterations += s.diagnostics.iterations;
            x = s.x;
        }
        println!(
            "    warm sequence (20 updates, one WarmCare): max ‖X − X_cold‖/‖X_cold‖ = {worst:.1e}, \
             mean iterations {:.1}, new Schur forms at the result {exact}",
            iterations as f64 / 20.0
        );
        let x = solve_lyapunov(&p.a_lyap, &p.q).expect("Lyapunov solves");
        let zero = DMatrix::zeros(p.n, p.n);
        println!("    lyap:  residual {:.2e}", normalised_residual(&p.a_lyap, &zero, &p.q, &x));
    }
}

fn care_cold(c: &mut Criterion, problems: &[Problem]) {
    let mut group = c.benchmark_group("care_cold");
    for p in problems {
        group.bench_with_input(BenchmarkId::from_parameter(format!("n{}_m{}", p.n, p.m)), p, |bench, p| {
            bench.iter(|| solve_care(black_box(&p.a), black_box(&p.b), black_box(&p.q), black_box(&p.r)).unwrap())
        });
    }
    group.finish();
}

fn care_warm(c: &mut Criterion, problems: &[Problem]) {
    let mut group = c.benchmark_group("care_warm");
    let options = NewtonOptions::default();
    for p in problems {
        let x_k = solve_care(&p.a, &p.b, &p.q, &p.r).expect("cold CARE solves").x;
        let x_next = solve_care(&p.a_next, &p.b, &p.q, &p.r).expect("cold CARE solves").x;
        let g_k = control_weight(&p.a, &p.b, &p.r).expect("R is SPD");
        let g_next = control_weight(&p.a_next, &p.b, &p.r).expect("R is SPD");
        let mut state = WarmCare::new(p.n);
        let mut toggle = false;
        group.bench_with_input(BenchmarkId::from_parameter(format!("n{}_m{}", p.n, p.m)), p, |bench, p| {
            bench.iter(|| {
                toggle = !toggle;
                let (a, g, x0) = if toggle { (&p.a_next, &g_next, &x_k) } else { (&p.a, &g_k, &x_next) };
                state.solve(black_box(a), black_box(g), black_box(&p.q), black_box(x0), &options).unwrap()
            })
        });
    }
    group.finish();
}

fn care_warm_oneshot(c: &mut Criterion, problems: &[Problem]) {
    let mut group = c.benchmark_group("care_warm_oneshot");
    let options = NewtonOptions::default();
    for p in problems {
        let x0 = solve_care(&p.a, &p.b, &p.q, &p.r).expect("cold CARE solves").x;
        let g = control_weight(&p.a_next, &p.b, &p.r).expect("R is SPD");
        group.bench_with_input(BenchmarkId::from_parameter(format!("n{}_m{}", p.n, p.m)), p, |bench, p| {
            bench.iter(|| {
                solve_care_warm(black_box(&p.a_next), black_box(&g), black_box(&p.q), black_box(&x0), &options).unwrap()
            })
        });
    }
    group.finish();
}

fn lyapunov(c: &mut Criterion, problems: &[Problem]) {
    let mut group = c.benchmark_group("lyapunov");
    for p in problems {
        group.bench_with_input(BenchmarkId::from_parameter(format!("n{}", p.n)), p, |bench, p| {
            bench.iter(|| solve_lyapunov(black_box(&p.a_lyap), black_box(&p.q)).unwrap())
        });
    }
    group.finish();
}

fn main() {
    let problems: Vec<Problem> = SIZES.iter().map(|&(n, m)| problem(n, m)).collect();
    report(&problems);
    let mut criterion = Criterion::default()
        .sample_size(30)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .configure_from_args();
    care_cold(&mut criterion, &problems);
    care_warm(&mut criterion, &problems);
    care_warm_oneshot(&mut criterion, &problems);
    lyapunov(&mut criterion, &problems);
    criterion.final_summary();
}
