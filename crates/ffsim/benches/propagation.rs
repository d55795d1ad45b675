//! Truth propagation cost: one chief and one deputy (translation + attitude),
//! RK4 at 1 s, one day: J2 gravity alone, and the full environment (issue
//! #12: EGM96 20×20 on the rotating Earth with the EOP table, NRLMSISE-00
//! drag with the space-weather table, Sun and Moon, radiation pressure with
//! the conical eclipse, on the panel models of
//! `leo-formation-keeping-feep-environment.toml`; gravity-gradient,
//! magnetic (IGRF-14), drag and radiation torques). Criterion's throughput
//! is in spacecraft-steps, so the cost per spacecraft-step is 1 / throughput.
//!
//! `cargo bench -p ffsim --bench propagation`; results in docs/benchmarks.md.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use ffsim::dynamics::integrator::OdeSystem;
use ffsim::scenario::presets::Preset;
use ffsim::scenario::schema::{GravityKind, GravitySection, IntegratorSection, MethodKind};
use ffsim::scenario::Scenario;
use ffsim::sim::Simulation;

const DAY_S: f64 = 86_400.0;
const STEP_S: f64 = 1.0;

/// The shipped uncontrolled pair with J2 only, RK4 at 1 s, one output, both
/// spacecraft tumbling slowly.
fn scenario() -> Scenario {
    common::preset(Preset::Pair, |f| {
        f.output_interval_s = DAY_S;
        f.gravity = GravitySection { model: GravityKind::J2, degree: None, order: None, field: None };
        f.integrator = IntegratorSection { method: MethodKind::Rk4, step_s: Some(STEP_S), ..Default::default() };
        f.chief.attitude.angular_velocity_deg_s = Some(vec![0.1, -0.2, 0.3]);
        f.deputies[0].attitude.angular_velocity_deg_s = Some(vec![0.5, 0.1, -0.2]);
    })
}

/// The same pair in the full environment of the FEEP environment mission.
fn full_environment() -> Scenario {
    let env = Preset::FormationKeepingFeepEnvironment.file().unwrap();
    common::preset(Preset::Pair, |f| {
        f.output_interval_s = DAY_S;
        f.gravity = env.gravity.clone();
        f.environment = env.environment.clone();
        f.chief.spacecraft = env.chief.spacecraft.clone();
        f.deputies[0].spacecraft = env.deputies[0].spacecraft.clone();
        f.integrator = IntegratorSection { method: MethodKind::Rk4, step_s: Some(STEP_S), ..Default::default() };
        f.chief.attitude.angular_velocity_deg_s = Some(vec![0.1, -0.2, 0.3]);
        f.deputies[0].attitude.angular_velocity_deg_s = Some(vec![0.5, 0.1, -0.2]);
    })
}

fn one_day_rk4(c: &mut Criterion) {
    let full = full_environment();
    let mut group = c.benchmark_group("truth");
    group.sample_size(10);
    group.throughput(Throughput::Elements(2 * (DAY_S / STEP_S) as u64));
    group.bench_function("chief+deputy, full environment, RK4 1 s, 1 day", |b| {
        b.iter(|| {
            let mut sim = Simulation::new(&full).unwrap();
            sim.advance_to(DAY_S).unwrap();
            black_box(sim.state()[0])
        })
    });
    group.finish();

    let scenario = scenario();
    let spacecraft = 1 + scenario.deputies.len();
    let mut group = c.benchmark_group("truth");
    group.sample_size(10);
    group.throughput(Throughput::Elements(spacecraft as u64 * (DAY_S / STEP_S) as u64));
    group.bench_function("chief+deputy, J2, RK4 1 s, 1 day", |b| {
        b.iter(|| {
            let mut sim = Simulation::new(&scenario).unwrap();
            sim.advance_to(DAY_S).unwrap();
            black_box(sim.state()[0])
        })
    });
    group.finish();

    let sim = Simulation::new(&scenario).unwrap();
    let y = sim.state().to_vec();
    let mut dydt = vec![0.0; y.len()];
    let mut dynamics = Simulation::new(&scenario).unwrap();
    let mut group = c.benchmark_group("truth");
    group.throughput(Throughput::Elements(spacecraft as u64));
    group.bench_function("derivative, chief+deputy, J2", |b| {
        b.iter(|| {
            dynamics.dynamics_mut().derivative(0.0, black_box(&y), &mut dydt).unwrap();
            black_box(dydt[3])
        })
    });
    group.finish();
}

criterion_group!(benches, one_day_rk4);
criterion_main!(benches);
