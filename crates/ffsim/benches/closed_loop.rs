//! Closed-loop cost (issue #4):
//!
//! - `one_day`: `scenarios/leo-formation-keeping.toml` as shipped — one day,
//!   zonal J2..J6 truth by Prince–Dormand 8(7), the SDRE gain updated at every
//!   1 Hz tick — through `ffsim::sim::run` (no output files). The run's own
//!   breakdown (truth, SDC model, gain updates, rest) is printed once.
//! - `one_day_feep`, `one_day_cold_gas` (issue #11): the same mission flown
//!   by twelve FEEP thrusters (throttled, lagged, noisy) and by twelve
//!   pulsed cold-gas thrusters (pulse-width modulated: every valve closing
//!   an integration boundary), `scenarios/leo-formation-keeping-{feep,cold-gas}.toml`.
//! - `allocation/{pairs12,corners8}`: one minimum-propellant allocation of
//!   a wrench within authority (`actuators::allocation::Allocator`), the
//!   wrench turning from call to call.
//! - `sdre_update/order`: one tick of `SdreController::command` with a gain
//!   update, orders 12, 15, 18, 21, along a slowly varying error state (the
//!   warm start's steady state).
//!
//! `cargo bench -p ffsim --bench closed_loop`; results in docs/benchmarks.md.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ffsim::gnc::control::SdreController;
use ffsim::gnc::model::sdc::{IntegralStates, SdcModel, SdcOptions};
use ffsim::gnc::model::ActuationModel;
use ffsim::scenario::presets::Preset;
use ffsim::scenario::Scenario;
use ffsim::sim::run;
use nalgebra::{DVector, Vector3};
use std::time::Duration;

fn scenario() -> Scenario {
    common::preset(Preset::FormationKeeping, |_| {})
}

fn one_day(c: &mut Criterion) {
    let scenario = scenario();
    let summary = run(&scenario, |_| Ok(())).unwrap();
    let control = summary.deputies[0].control.as_ref().unwrap();
    let w = &control.wall_time_s;
    println!(
        "one day: {:.3} s wall; truth {:.3} s; flight software {:.3} s = SDC model {:.3} s + gain updates {:.3} s + rest {:.3} s; \
         {} updates, median {:.1} µs, p99 {:.1} µs",
        summary.wall_time_s,
        summary.wall_time_truth_s,
        w.flight_software,
        w.sdc_build,
        w.care,
        w.flight_software - w.sdc_build - w.care,
        control.sdre_updates,
        control.sdre_update_us_median,
        control.sdre_update_us_p99
    );
    let mut group = c.benchmark_group("closed_loop");
    group.sample_size(10).measurement_time(Duration::from_secs(15));
    group.bench_function("one_day", |b| b.iter(|| black_box(run(&scenario, |_| Ok(())).unwrap())));
    for (name, preset) in
        [("one_day_feep", Preset::FormationKeepingFeep), ("one_day_cold_gas", Preset::FormationKeepingColdGas)]
    {
        let thrusters = common::preset(preset, |_| {});
        let summary = run(&thrusters, |_| Ok(())).unwrap();
        let w = &summary.deputies[0].control.as_ref().unwrap().wall_time_s;
        println!(
            "{name}: {:.3} s wall; truth {:.3} s; flight software {:.3} s (gain updates {:.3} s); {} integrator steps",
            summary.wall_time_s,
            summary.wall_time_truth_s,
            w.flight_software,
            w.care,
            summary.integrator.accepted_steps
        );
        group.bench_function(name, |b| b.iter(|| black_box(run(&thrusters, |_| Ok(())).unwrap())));
    }
    group.finish();
}

fn allocation(c: &mut Criterion) {
    use ffsim::actuators::allocation::Allocator;
    use ffsim::actuators::layout::{corners8, pairs12, wrench_matrix};
    use ffsim::actuators::thruster::ThrusterPreset;
    let mut group = c.benchmark_group("allocation");
    group.sample_size(30).measurement_time(Duration::from_secs(3));
    let model = ThrusterPreset::Feep.model();
    for (name, set) in [("pairs12", pairs12(model)), ("corners8", corners8(model))] {
        let w = wrench_matrix(&set, &Vector3::zeros());
        let costs = set.iter().map(|t| t.flow_per_newton()).collect();
        let mut allocator = Allocator::new(w, vec![model.max_thrust_n; set.len()], costs).unwrap();
        let mut out = vec![0.0; set.len()];
        let mut k = 0u64;
        group.bench_function(name, |b| {
            b.iter(|| {
                k += 1;
                let phi = k as f64 * 0.01;
                let wrench = nalgebra::Vector6::new(
                    5e-6 * phi.cos(),
                    -3e-6 * phi.sin(),
                    4e-6,
                    1e-6 * phi.sin(),
                    -2e-6,
                    1.5e-6 * phi.cos(),
                );
                black_box(allocator.allocate(&wrench, &mut out).unwrap())
            })
        });
    }
    group.finish();
}

fn sdre_update(c: &mut Criterion) {
    let case = common::hold_point_case();
    let mut group = c.benchmark_group("sdre_update");
    group.sample_size(30).measurement_time(Duration::from_secs(3));
    let orders = [
        IntegralStates::default(),
        IntegralStates { position: true, ..Default::default() },
        IntegralStates { position: true, attitude: true, ..Default::default() },
        IntegralStates { position: true, attitude: true, position_twice: true, ..Default::default() },
    ];
    for integrals in orders {
        let model = SdcModel {
            mass: 120.0,
            body: case.body,
            options: SdcOptions { integrals, ..Default::default() },
            actuation: ActuationModel::ideal_wrench(),
        };
        let n = model.order();
        let mut controller = SdreController::new(model, case.settings.clone()).unwrap();
        // A slowly varying error state: a few cm and arcminutes, turning.
        let state = |k: u64| {
            let phi = k as f64 * 1e-3;
            let mut x = DVector::zeros(n);
            x.rows_mut(0, 3).copy_from(&Vector3::new(0.05 * phi.sin(), 0.03 * phi.cos(), 0.02));
            x.rows_mut(6, 3).copy_from(&Vector3::new(1e-3 * phi.cos(), -5e-4, 2e-4 * phi.sin()));
            x.rows_mut(9, 3).copy_from(&Vector3::new(1e-5, -2e-5 * phi.cos(), 1e-5));
            x
        };
        for k in 0..100 {
            controller.command(k as f64, &case.chief, &case.target, &state(k));
        }
        let mut k = 100u64;
        group.bench_function(format!("order{n}"), |b| {
            b.iter(|| {
                k += 1;
                black_box(controller.command(k as f64, &case.chief, &case.target, &state(k)))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, one_day, allocation, sdre_update);
criterion_main!(benches);
