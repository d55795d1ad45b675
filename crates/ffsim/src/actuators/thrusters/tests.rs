//! The thrusters' impulse bookkeeping, each effect alone against its
//! analytic value, the saturation policy, the allocation and the seeds.

use super::super::layout::{corners8, pairs12, LayoutKind};
use super::super::thruster::{ThrusterModel, ThrusterPreset};
use super::*;
use nalgebra::DVector;

const PERIOD: f64 = 1.0;

/// A model with every imperfection off.
fn clean(preset: ThrusterPreset) -> ThrusterModel {
    let mut m = preset.model();
    (m.time_constant_s, m.noise_n, m.resolution_n, m.min_on_time_s, m.min_thrust_n) = (0.0, 0.0, 0.0, 0.0, 0.0);
    m
}

fn set(model: ThrusterModel, control: ControlMode, duty_cycle: f64) -> ThrusterSet {
    let thrusters = if control == ControlMode::Coupled { pairs12(model) } else { corners8(model) };
    ThrusterSet {
        thrusters,
        centre_of_mass_body_m: Vector3::zeros(),
        model_centre_of_mass_body_m: Vector3::zeros(),
        tank: None,
        control,
        duty_cycle,
        schmitt_trigger: false,
        seed: 1,
        preset: "test",
        layout: if control == ControlMode::Coupled { LayoutKind::Pairs12 } else { LayoutKind::Corners8 },
    }
}

fn command(inputs: &[f64]) -> Command {
    Command { time_s: 10.0, inputs: DVector::from_row_slice(inputs) }
}

/// Each thruster's impulse over the schedule, N·s.
fn impulses(s: &Schedule, period_s: f64) -> Vec<f64> {
    let n = s.thrusters;
    let mut out = vec![0.0; n];
    for (k, seg) in s.segments.iter().enumerate() {
        let end = s.segments.get(k + 1).map_or(s.segments[0].start_s + period_s, |next| next.start_s);
        for (i, o) in out.iter_mut().enumerate() {
            *o += s.thrusts[k * n + i] * (end - seg.start_s);
        }
    }
    out
}

const PAIRS: [f64; 6] = [30e-6, -20e-6, 5e-6, -45e-6, 0.0, 70e-6];

/// Pair j's input u fires thruster 2j (u > 0) or 2j+1 (u < 0): the
/// commanded impulse |u| P exactly, with no lag or quantisation.
#[test]
fn a_pair_command_delivers_its_impulse_exactly() {
    let mut t = Thrusters::new(set(clean(ThrusterPreset::Feep), ControlMode::Coupled, 1.0)).unwrap();
    let mut s = Schedule::default();
    t.schedule(&command(&PAIRS), PERIOD, &mut s);
    assert_eq!(s.segments.len(), 1);
    let got = impulses(&s, PERIOD);
    for (j, u) in PAIRS.iter().enumerate() {
        let (fired, idle) = if *u > 0.0 { (2 * j, 2 * j + 1) } else { (2 * j + 1, 2 * j) };
        assert!((got[fired] - u.abs() * PERIOD).abs() <= 1e-20, "pair {j}");
        assert_eq!(got[idle], 0.0);
    }
    // The wrench is the pair model's exactly (collocated pairs).
    let model = super::super::layout::pair_actuation(
        &t.set().thrusters,
        &opposed_pairs(&t.set().thrusters).unwrap(),
        &Vector3::zeros(),
    )
    .unwrap();
    let (f, tau) = model.wrench(&PAIRS);
    assert!((s.segments[0].force_body - f).norm() < 1e-20 && (s.segments[0].torque_body - tau).norm() < 1e-20);
    // Propellant flow of the thrust: Σ f / (Isp g₀).
    let flow: f64 = PAIRS.iter().map(|u| u.abs()).sum::<f64>() / (6000.0 * crate::astro::constants::G0);
    assert!((s.segments[0].mass_rate_kg_s + flow).abs() < 1e-22);
    assert!((s.commanded_propellant_kg - flow * PERIOD).abs() < 1e-22);
}

/// With the duty cycle δ, the level is f̄/δ over the first δP and the
/// impulse is kept.
#[test]
fn the_duty_cycle_keeps_the_impulse_within_a_window() {
    for duty in [0.25, 0.5, 0.8] {
        let mut t = Thrusters::new(set(clean(ThrusterPreset::Feep), ControlMode::Coupled, duty)).unwrap();
        let mut s = Schedule::default();
        let inputs: Vec<f64> = PAIRS.iter().map(|u| u * 0.2).collect(); // within δ f_max
        t.schedule(&command(&inputs), PERIOD, &mut s);
        assert_eq!(s.segments.len(), 2);
        assert!((s.segments[1].start_s - (10.0 + duty)).abs() < 1e-14);
        assert_eq!(s.segments[1].force_body, Vector3::zeros());
        let got = impulses(&s, PERIOD);
        assert!((got[0] - 6e-6).abs() < 1e-18 && (got[10] - 14e-6).abs() < 1e-18, "{got:?}");
        assert!((s.thrusts[0] - 6e-6 / duty).abs() < 1e-18);
    }
}

/// The first-order lag from rest over one period with a constant command
/// c: impulse c (P − τ(1 − e^{−P/τ})), and the lagged level carried to
/// the next period.
#[test]
fn the_lag_loses_its_analytic_impulse() {
    let mut m = clean(ThrusterPreset::Feep);
    m.time_constant_s = 0.2;
    let mut t = Thrusters::new(set(m, ControlMode::Coupled, 1.0)).unwrap();
    let mut s = Schedule::default();
    t.schedule(&command(&PAIRS), PERIOD, &mut s);
    let expected = |c: f64| c * (PERIOD - 0.2 * (1.0 - (-PERIOD / 0.2f64).exp()));
    let got = impulses(&s, PERIOD);
    assert!((got[0] - expected(30e-6)).abs() < 1e-19, "{} vs {}", got[0], expected(30e-6));
    // Next period, same command: from f(P) = c(1 − e^{−5}).
    t.schedule(&Command { time_s: 11.0, ..command(&PAIRS) }, PERIOD, &mut s);
    let f0 = 30e-6 * (1.0 - (-5.0f64).exp());
    let second = 30e-6 * PERIOD + (f0 - 30e-6) * 0.2 * (1.0 - (-5.0f64).exp());
    let got = impulses(&s, PERIOD)[0];
    assert!((got - second).abs() < 1e-19, "{got:e} vs {second:e}");
}

/// Pulsed hydrazine: the on-time is f̄P/f_max, an edge at the closing;
/// below the minimum impulse bit, the nearer of 0 and the bit.
#[test]
fn pulses_deliver_the_impulse_up_to_the_minimum_impulse_bit() {
    let mut m = ThrusterPreset::Hydrazine.model(); // 1 N, 20 ms
    m.noise_n = 0.0;
    let mut t = Thrusters::new(set(m, ControlMode::Coupled, 1.0)).unwrap();
    let mut s = Schedule::default();
    let inputs = [0.3, -0.05, 0.012, -0.008, 0.0, 0.3];
    t.schedule(&command(&inputs), PERIOD, &mut s);
    // Closings at 12 ms → 20 ms, 50 ms, 300 ms (two merged); 8 ms drops.
    let starts: Vec<f64> = s.segments.iter().map(|x| x.start_s - 10.0).collect();
    assert_eq!(starts.len(), 4, "{starts:?}");
    for (got, want) in starts.iter().zip([0.0, 0.02, 0.05, 0.3]) {
        assert!((got - want).abs() < 1e-12, "{starts:?}");
    }
    let got = impulses(&s, PERIOD);
    let want = [(0, 0.3), (3, 0.05), (4, 0.02), (7, 0.0), (10, 0.3)];
    for (i, v) in want {
        assert!((got[i] - v).abs() < 1e-14, "thruster {i}: {} vs {v}", got[i]);
    }
}

/// A command beyond authority is scaled as a whole: the wrench keeps its
/// direction, the largest thrust is at its bound.
#[test]
fn saturation_preserves_the_direction() {
    let mut t = Thrusters::new(set(clean(ThrusterPreset::Feep), ControlMode::Coupled, 1.0)).unwrap();
    let mut s = Schedule::default();
    let inputs: Vec<f64> = PAIRS.iter().map(|u| u * 5.0).collect(); // 350 µN on one pair
    t.schedule(&command(&inputs), PERIOD, &mut s);
    let got = impulses(&s, PERIOD);
    assert!((got[10] - 100e-6).abs() < 1e-18);
    assert!((got[0] - 30e-6 * 5.0 * 100.0 / 350.0).abs() < 1e-18);
    assert_eq!(t.usage().unwrap().saturated_ticks, 1);
}

/// Allocated: a feasible wrench is produced exactly by non-negative thrusts
/// within bounds; one beyond authority keeps its direction.
#[test]
fn the_allocation_produces_the_wrench() {
    let mut t = Thrusters::new(set(clean(ThrusterPreset::Feep), ControlMode::Allocated, 1.0)).unwrap();
    let mut s = Schedule::default();
    let wrench = [10e-6, -5e-6, 8e-6, 1e-6, -2e-6, 0.5e-6];
    t.schedule(&command(&wrench), PERIOD, &mut s);
    let seg = &s.segments[0];
    let got = Vector6::new(
        seg.force_body.x,
        seg.force_body.y,
        seg.force_body.z,
        seg.torque_body.x,
        seg.torque_body.y,
        seg.torque_body.z,
    );
    assert!((got - Vector6::from_row_slice(&wrench)).norm() < 1e-17, "{got}");
    assert!(s.thrusts.iter().all(|f| (0.0..=100e-6).contains(f)));
    let big: Vec<f64> = wrench.iter().map(|w| w * 100.0).collect();
    t.schedule(&command(&big), PERIOD, &mut s);
    let f = s.segments[0].force_body;
    let w = Vector3::new(big[0], big[1], big[2]);
    assert!(f.cross(&w).norm() < 1e-9 * f.norm() * w.norm() && f.dot(&w) > 0.0);
    assert_eq!(t.usage().unwrap().saturated_ticks, 1);
}

/// Same seed, same hardware and noise; another seed, others.
#[test]
fn the_seed_fixes_the_dispersions_and_the_noise() {
    let mut m = ThrusterPreset::Feep.model();
    (m.misalignment_deg, m.scale_error) = (0.5, 0.02);
    let run = |seed: u64| {
        let mut config = set(m, ControlMode::Coupled, 1.0);
        config.seed = seed;
        let mut t = Thrusters::new(config).unwrap();
        let mut s = Schedule::default();
        t.schedule(&command(&PAIRS), PERIOD, &mut s);
        (t.hardware(0), s)
    };
    let (a, b, c) = (run(1), run(1), run(2));
    assert_eq!(a, b);
    assert_ne!(a.0, c.0);
    assert_ne!(a.1.thrusts, c.1.thrusts);
    // Misalignment of 0.5° rms per axis: a unit direction, turned by ~0.5°.
    let (d, scale) = a.0;
    assert!((d.norm() - 1.0).abs() < 1e-15);
    let angle = d.dot(&Vector3::x()).clamp(-1.0, 1.0).acos().to_degrees();
    assert!(angle > 0.0 && angle < 3.0, "{angle}");
    assert!((scale - 1.0).abs() < 0.1);
}

#[test]
fn the_lag_mean_is_exact() {
    // Against direct quadrature of c + (f0 − c) e^{−t/τ}.
    let (f0, c, tau, h) = (3.0, 1.0, 0.3, 0.7);
    let steps = 100_000;
    let quad: f64 = (0..steps)
        .map(|k| {
            let t = (k as f64 + 0.5) * h / steps as f64;
            c + (f0 - c) * (-t / tau).exp()
        })
        .sum::<f64>()
        / steps as f64;
    let (mean, end) = lag(f0, c, tau, h);
    assert!((mean - quad).abs() < 1e-9);
    assert!((end - (c + (f0 - c) * (-h / tau).exp())).abs() < 1e-15);
    assert_eq!(lag(f0, c, 0.0, h), (c, c));
    // Tiny steps: no cancellation.
    let (mean, _) = lag(0.0, 1.0, 1.0, 1e-12);
    assert!((mean - 0.5e-12).abs() < 1e-24);
}

#[test]
fn coupled_needs_pairs() {
    let config =
        ThrusterSet { control: ControlMode::Coupled, ..set(clean(ThrusterPreset::Feep), ControlMode::Allocated, 1.0) };
    assert!(matches!(Thrusters::new(config), Err(ThrusterSetupError::Unpaired(0))));
}

/// With a tank, the true arms follow the centre of mass as propellant is
/// spent: (m₀ r₀ − Δm r_tank)/(m₀ − Δm).
#[test]
fn the_arms_follow_a_moving_centre_of_mass() {
    let mut config = set(clean(ThrusterPreset::Feep), ControlMode::Coupled, 1.0);
    config.centre_of_mass_body_m = Vector3::new(0.01, 0.0, 0.0);
    config.tank = Some(Tank { position_body_m: Vector3::new(0.0, 0.0, -0.3), epoch_mass_kg: 100.0 });
    let mut t = Thrusters::new(config).unwrap();
    let arm0 = t.arm(0);
    assert!((arm0 - Vector3::new(-0.01, 0.5, 0.0).cross(&Vector3::x())).norm() < 1e-16);
    t.spent(10.0);
    // (100 (0.01, 0, 0) − 10 (0, 0, −0.3)) / 90 = (1/90, 0, 1/30).
    let com = Vector3::new(1.0 / 90.0, 0.0, 1.0 / 30.0);
    assert!((t.arm(0) - (Vector3::new(0.0, 0.5, 0.0) - com).cross(&Vector3::x())).norm() < 1e-16);
    // Ideal: nothing moves; a tank emptier than the spacecraft keeps the arm.
    t.spent(100.0);
    assert_eq!(t.arm(0), arm0);
}
