//! The SDRE loop's update allocates nothing: after a few warm-up calls,
//! `riccati::newton::WarmCare::solve_in_place` and `solve_into` make no heap
//! allocation over 200 updates of a slowly varying sequence, at n = 12 and
//! n = 21 with 6 inputs, including updates that compute a new reference
//! Schur form at the result (reported as `abscissa_drift == 0`, see
//! `riccati::newton`), one after a reset (a new reference at the start), and
//! updates where Q changes.
//!
//! The global allocator below counts the allocations (`alloc`,
//! `alloc_zeroed`, `realloc`) made on the thread that set its flag, so that
//! whatever the test harness does on its own threads is not counted. This
//! file holds a single test so that nothing else runs in the same process
//! while it counts.
//!
//! The problems: the generator of `benches/care.rs` (xorshift64*, A with
//! roughly normal entries scaled by 1/√n, B uniform, Q = CᵀC + 0.1 I,
//! R = DᵀD + 0.5 I), with A and B drifting slowly along the sequence as the
//! state of an SDRE loop moves: A_k = A + s_k A₁, B_k = B + 0.3 s_k B₁, with a
//! smooth s_k.

mod common;

use common::Rng;
use nalgebra::DMatrix;
use riccati::care::{control_weight, solve_care_g, Diagnostics, Method};
use riccati::newton::{NewtonOptions, WarmCare};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

/// `System`, counting the allocations of the threads that ask for it.
struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Whether this thread's allocations are counted (a `const` thread-local
    /// without destructor: reading it allocates nothing).
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    if COUNTING.with(Cell::get) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
}

// SAFETY: every call is forwarded unchanged to `System`; counting touches
// neither the memory nor the layout.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: the caller's contract, passed on.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: the caller's contract, passed on.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: the caller's contract, passed on.
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract, passed on.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made on this thread by `f`.
fn allocations_in<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    let value = f();
    COUNTING.with(|c| c.set(false));
    (value, ALLOCATIONS.load(Ordering::Relaxed) - before)
}

/// One problem of the sequence: A, G = B R⁻¹ Bᵀ (Q is shared).
struct Problem {
    a: DMatrix<f64>,
    g: DMatrix<f64>,
}

/// Q and `steps` problems drifting slowly from the benchmark's (n, m) problem.
fn sequence(n: usize, m: usize, steps: usize) -> (DMatrix<f64>, Vec<Problem>) {
    let mut rng = Rng::new(1000 * n as u64 + m as u64);
    let scale = 1.0 / (n as f64).sqrt();
    let a = rng.matrix_by_rows(n, n, |r| r.normalish() * scale);
    let b = rng.matrix_by_rows(n, m, Rng::uniform);
    let c = rng.matrix_by_rows(n, n, Rng::uniform);
    let q = c.transpose() * &c + DMatrix::identity(n, n) * 0.1;
    let d = rng.matrix_by_rows(m, m, Rng::uniform);
    let r = d.transpose() * &d + DMatrix::identity(m, m) * 0.5;
    let a1 = rng.matrix_by_rows(n, n, |r| r.normalish() * scale);
    let b1 = rng.matrix_by_rows(n, m, Rng::uniform);
    let problems = (0..steps)
        .map(|k| {
            // Slow and smooth, with a trend: the reference Schur form is
            // reused for a while, then replaced.
            let s = 0.03 * (k as f64 / 40.0).sin() + 2e-4 * k as f64;
            let a = &a + &a1 * s;
            let b = &b + &b1 * (0.3 * s);
            let g = control_weight(&a, &b, &r).expect("R is positive definite");
            Problem { a, g }
        })
        .collect();
    (q, problems)
}

/// Warm-up calls (they may allocate) before the counted updates.
const WARM_UP: usize = 5;
/// Updates counted.
const UPDATES: usize = 200;
/// The update before which the states forget their reference.
const RESET_AT: usize = 150;

/// What the counted updates did.
#[derive(Default)]
struct Tally {
    /// Updates with a new reference Schur form at the result (drift 0).
    new_reference_at_result: usize,
    /// Updates that reused the reference (drift > 0).
    reused_reference: usize,
    allocations: usize,
}

impl Tally {
    fn record(&mut self, n: usize, k: usize, diagnostics: &Diagnostics, allocations: usize) {
        assert_eq!(diagnostics.method, Method::NewtonKleinman, "n = {n}, update {k}: fell back to the direct method");
        assert!(diagnostics.residual <= 1e-13, "n = {n}, update {k}: residual {:e}", diagnostics.residual);
        if diagnostics.abscissa_drift == 0.0 {
            self.new_reference_at_result += 1;
        } else {
            self.reused_reference += 1;
        }
        self.allocations += allocations;
        assert_eq!(allocations, 0, "n = {n}, update {k}: {allocations} allocations ({diagnostics:?})");
    }
}

#[test]
fn warm_updates_allocate_nothing_in_the_steady_state() {
    let options = NewtonOptions::default();
    for n in [12, 21] {
        let (q, problems) = sequence(n, 6, WARM_UP + UPDATES);
        // Q for a few updates of the counted run: a change of weight is
        // checked and transformed again, still without allocating.
        let q_changed = &q * 1.001;
        let q_at = |k: usize| if (100..103).contains(&k) { &q_changed } else { &q };

        // `solve_in_place`: X is the start and the result, the loop's call.
        let first = &problems[0];
        let mut x = solve_care_g(&first.a, &first.g, &q).expect("the cold CARE solves").x;
        let mut state = WarmCare::new(n);
        // The allocating `solve` along the same sequence, for comparison.
        let mut allocating = WarmCare::new(n);
        let mut x_allocating = x.clone();
        // `solve_into` with two buffers swapped at every update.
        let mut into = WarmCare::new(n);
        let (mut x_into, mut x_into_next) = (x.clone(), DMatrix::zeros(n, n));
        let (mut in_place, mut swapped) = (Tally::default(), Tally::default());
        let mut warm_up_allocations = 0;
        for (k, p) in problems.iter().enumerate() {
            let q = q_at(k);
            if k == RESET_AT {
                // No reference: the next update computes one at its start.
                for s in [&mut state, &mut allocating, &mut into] {
                    s.reset();
                }
            }
            let (diagnostics, allocations) = allocations_in(|| state.solve_in_place(&p.a, &p.g, q, &mut x, &options));
            let diagnostics = diagnostics.unwrap_or_else(|e| panic!("n = {n}, update {k}: {e}"));
            let (into_diagnostics, into_allocations) =
                allocations_in(|| into.solve_into(&p.a, &p.g, q, &x_into, &options, &mut x_into_next));
            let into_diagnostics = into_diagnostics.unwrap_or_else(|e| panic!("n = {n}, update {k}: {e}"));
            std::mem::swap(&mut x_into, &mut x_into_next);
            let (reference, solve_allocations) =
                allocations_in(|| allocating.solve(&p.a, &p.g, q, &x_allocating, &options));
            let reference = reference.expect("the warm CARE solves");
            x_allocating = reference.x;
            // The three entry points give the same bits.
            let same_bits = |y: &DMatrix<f64>| x.iter().zip(y.iter()).all(|(u, v)| u.to_bits() == v.to_bits());
            assert!(same_bits(&x_allocating) && same_bits(&x_into), "n = {n}, update {k}: different results");
            assert_eq!(diagnostics, reference.diagnostics, "n = {n}, update {k}");
            assert_eq!(into_diagnostics, reference.diagnostics, "n = {n}, update {k}");
            if k >= WARM_UP {
                in_place.record(n, k, &diagnostics, allocations);
                swapped.record(n, k, &into_diagnostics, into_allocations);
                // `solve` allocates its result and nothing else.
                assert_eq!(solve_allocations, 1, "n = {n}, update {k}: solve");
            } else {
                warm_up_allocations += allocations + into_allocations;
            }
        }
        println!(
            "n = {n}: {UPDATES} updates, {} allocations (solve_in_place), {} (solve_into), after {WARM_UP} \
             warm-up updates with {warm_up_allocations}; {} with a new reference Schur form at the result, {} \
             reusing the reference",
            in_place.allocations, swapped.allocations, in_place.new_reference_at_result, in_place.reused_reference
        );
        // Both kinds of update were exercised.
        assert!(in_place.new_reference_at_result >= 5, "n = {n}: {} new references", in_place.new_reference_at_result);
        assert!(in_place.reused_reference >= 5, "n = {n}: {} reused references", in_place.reused_reference);
    }
}
