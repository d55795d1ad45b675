//! The control loop allocates nothing per tick once it is running: after a
//! warm-up (the first gain update, the J2-free target's start), 300 ticks of
//! the sample mission — the truth integrated to the next tick, the ideal
//! sensors, the flight software (navigation, guidance, error state, the SDRE
//! gain update with its warm-started Riccati solve, the feed-forward), the
//! ideal actuators and the truth's metrics — make no heap allocation; nor
//! does the SDRE controller's update alone, at orders 12 and 21 with six
//! inputs and at order 12 with twelve.
//!
//! The global allocator below counts the allocations made on the thread that
//! set its flag (the harness's own threads are not counted); the file holds
//! a single test so nothing else runs in the process while it counts.

mod common;

use ffsim::gnc::control::SdreController;
use ffsim::gnc::model::sdc::{IntegralStates, SdcModel, SdcOptions};
use ffsim::gnc::model::ActuationModel;
use ffsim::scenario::presets::Preset;
use ffsim::sim::Simulation;
use nalgebra::DVector;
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
static ALLOCATOR: Counting = Counting;

/// The allocations `f` makes on this thread.
fn allocations_of(f: impl FnOnce()) -> usize {
    ALLOCATIONS.store(0, Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    ALLOCATIONS.load(Ordering::Relaxed)
}

#[test]
fn the_loop_allocates_nothing_per_tick() {
    // The whole loop, one tick at a time (1 Hz).
    let scenario = common::preset(Preset::FormationKeeping, |_| {});
    let mut sim = Simulation::new(&scenario).unwrap();
    let tick = |sim: &mut Simulation, k: u32| {
        sim.advance_to(f64::from(k)).unwrap();
        sim.tick().unwrap();
    };
    for k in 0..5 {
        tick(&mut sim, k);
    }
    let n = allocations_of(|| {
        for k in 5..305 {
            tick(&mut sim, k);
        }
    });
    let updates = sim.flight_software("deputy1").unwrap().controller().update_times().count();
    assert_eq!(updates, 305, "a gain update at every tick");
    assert_eq!(n, 0, "{n} allocations in 300 ticks of the loop");

    // The SDRE update alone, orders 12 and 21 (six inputs), and 12 with
    // twelve inputs.
    let case = common::hold_point_case();
    let ideal = ActuationModel::ideal_wrench();
    for (integrals, actuation) in [
        (IntegralStates::default(), ideal.clone()),
        (IntegralStates { position: true, attitude: true, position_twice: true, ..Default::default() }, ideal.clone()),
        (IntegralStates::default(), common::opposed_pairs()),
    ] {
        let inputs = actuation.inputs();
        let model = SdcModel {
            mass: 120.0,
            body: case.body,
            options: SdcOptions { integrals, ..Default::default() },
            actuation,
        };
        let order = model.order();
        let mut settings = case.settings.clone();
        if inputs == 12 {
            settings.weights.input_sizes = common::paired_sizes(&settings.weights.input_sizes, 1.0);
        }
        let mut controller = SdreController::new(model, settings).unwrap();
        let mut x = DVector::zeros(order);
        let step = |controller: &mut SdreController, x: &mut DVector<f64>, k: u32| {
            let phi = f64::from(k) * 1e-3;
            x[0] = 0.05 * phi.sin();
            x[1] = 0.03 * phi.cos();
            x[6] = 1e-3 * phi.cos();
            x[9] = 1e-5 * phi.sin();
            let outcome = controller.command(f64::from(k), &case.chief, &case.target, x);
            assert!(outcome.updated && outcome.failure.is_none());
        };
        for k in 0..5 {
            step(&mut controller, &mut x, k);
        }
        let n = allocations_of(|| {
            for k in 5..205 {
                step(&mut controller, &mut x, k);
            }
        });
        assert_eq!(n, 0, "order {order}, {inputs} inputs: {n} allocations in 200 SDRE updates");
    }
}
