//! The thruster OACS in the loop (issue #11): a pulse's impulse in the
//! truth, the propellant bookkeeping of a run, the seeds, the
//! centre-of-mass offset, and the shipped thruster scenarios (the three
//! sample OACS, the Hall trailing formation, the hydrazine reconfiguration)
//! with the numbers `docs/validation.md` quotes.

mod common;

use common::{completed, control_of, InitialErrors, ARCSEC};
use ffsim::actuators::layout::LayoutKind;
use ffsim::actuators::thruster::{Thruster, ThrusterPreset};
use ffsim::actuators::thrusters::{ControlMode, ThrusterSet, Thrusters};
use ffsim::actuators::{Actuators, Schedule};
use ffsim::astro::constants::G0;
use ffsim::astro::rotation::Quaternion;
use ffsim::dynamics::formation::{FormationDynamics, SpacecraftBody, SpacecraftTruth};
use ffsim::dynamics::integrator::{Integrator, Method, OdeSystem, Tolerances};
use ffsim::gnc::command::Command;
use ffsim::random::SeededRng;
use ffsim::scenario::presets::Preset;
use ffsim::scenario::schema::ScenarioFile;
use ffsim::sim::summary::ControlSummary;
use ffsim::sim::{run, RunStatus};
use nalgebra::{DVector, Matrix3, Vector3};

/// Three opposed pairs through the centre of mass (no torque), pulsed 1 N.
fn force_only_pairs() -> ThrusterSet {
    let mut model = ThrusterPreset::Hydrazine.model();
    model.noise_n = 0.0;
    let thrusters = [Vector3::x(), Vector3::y(), Vector3::z()]
        .iter()
        .flat_map(|d| {
            [
                Thruster { position_body_m: Vector3::zeros(), direction_body: *d, model },
                Thruster { position_body_m: Vector3::zeros(), direction_body: -d, model },
            ]
        })
        .collect();
    ThrusterSet {
        thrusters,
        centre_of_mass_body_m: Vector3::zeros(),
        model_centre_of_mass_body_m: Vector3::zeros(),
        tank: None,
        control: ControlMode::Coupled,
        duty_cycle: 1.0,
        schmitt_trigger: false,
        seed: 1,
        preset: "hydrazine",
        layout: LayoutKind::Custom,
    }
}

/// A single 20 ms pulse of 1 N (Isp 220 s) from a 100 kg deputy, flown by
/// the truth's dynamics and integrator across the pulse's closing edge:
/// the velocity changes by the rocket equation's g₀Isp ln(m₀/m₁) to
/// round-off (F·t/m₀ to its first-order mass term), the mass by F·t/(Isp g₀),
/// whatever the integrator and the control period.
#[test]
fn a_single_pulse_changes_velocity_and_mass_by_its_impulse() {
    let (thrust, on_s, isp, m0) = (1.0, 0.02, 220.0, 100.0);
    let tolerances = |h: Option<f64>| Tolerances { relative: 1e-12, absolute: 1e-12, initial_step: None, max_step: h };
    let cases = [
        (Method::Rk4 { step: 0.1 }, 1.0),
        (Method::Rk4 { step: 0.007 }, 0.5),
        (Method::DormandPrince54(tolerances(None)), 10.0),
        (Method::PrinceDormand87(tolerances(Some(0.3))), 2.0),
    ];
    for (method, period) in cases {
        let inertia = Matrix3::from_diagonal(&Vector3::new(10.0, 12.0, 8.0));
        let body = |name: &str| SpacecraftBody {
            name: name.into(),
            inertia_body: inertia,
            inertia_inverse: inertia.try_inverse().unwrap(),
        };
        let mut dynamics = FormationDynamics::new(vec![body("chief"), body("deputy")], vec![], vec![], 0.0);
        let mut y = vec![0.0; dynamics.dimension()];
        let still = |position: Vector3<f64>, mass_kg: f64| SpacecraftTruth {
            position,
            velocity: Vector3::zeros(),
            attitude: Quaternion::identity(),
            angular_velocity_body: Vector3::zeros(),
            mass_kg,
            propellant_kg: 0.0,
        };
        still(Vector3::new(7e6, 0.0, 0.0), 150.0).write(&mut y, 0);
        still(Vector3::new(0.0, -100.0, 0.0), m0).write(&mut y, 1);
        let mut thrusters = Thrusters::new(force_only_pairs()).unwrap();
        let mut schedule = Schedule::default();
        // Pair 0 (±x): the mean thrust of a 20 ms pulse over the period.
        let command = Command { time_s: 0.0, inputs: DVector::from_row_slice(&[on_s * thrust / period, 0.0, 0.0]) };
        thrusters.schedule(&command, period, &mut schedule);
        assert_eq!(schedule.segments.len(), 2, "{method:?}");
        let mut integrator = Integrator::new(method, y.len()).unwrap();
        let mut t = 0.0;
        for (k, segment) in schedule.segments.iter().enumerate() {
            dynamics.set_wrench(1, segment.force_body, segment.torque_body);
            dynamics.set_mass_rate(1, segment.mass_rate_kg_s);
            let end = schedule.segments.get(k + 1).map_or(period, |s| s.start_s);
            integrator.advance(&mut dynamics, &mut t, &mut y, end).unwrap();
        }
        let deputy = SpacecraftTruth::read(&y, 1);
        let spent = thrust * on_s / (isp * G0);
        assert!((deputy.propellant_kg - spent).abs() <= 1e-12 * spent, "{method:?}: propellant");
        assert!((m0 - deputy.mass_kg - spent).abs() <= 4.0 * f64::EPSILON * m0, "{method:?}: mass");
        // g₀Isp ln(m₀/m₁), m₁ = m₀ − spent, without cancellation.
        let rocket = -isp * G0 * (-spent / m0).ln_1p();
        let dv = deputy.velocity;
        assert!((dv.x - rocket).abs() <= 1e-12 * rocket, "{method:?}: {} vs {rocket}", dv.x);
        assert!(dv.y.abs() < 1e-18 && dv.z.abs() < 1e-18);
        let simple = thrust * on_s / m0;
        assert!((dv.x / simple - 1.0).abs() <= spent / m0, "{method:?}: F t / m to its mass term");
    }
}

/// The run's mass bookkeeping: the truth's initial minus final mass (its
/// propellant state, integrated from zero) is the summary's propellant and
/// Σ impulseᵢ/(Ispᵢ g₀), to 1e-9 relative; the final mass itself is the
/// initial one minus that, to the rounding of the mass (FEEP and Hall:
/// throttled, with PWM at the minimum; cold gas: pulsed).
#[test]
fn the_propellant_is_the_mass_spent() {
    for (preset, isp) in [
        (Preset::FormationKeepingFeep, 6000.0),
        (Preset::FormationKeepingHall, 1500.0),
        (Preset::FormationKeepingColdGas, 65.0),
    ] {
        let scenario = common::preset(preset, |f| f.duration_s = 3600.0);
        let m0 = scenario.deputies[0].spacecraft.mass_kg;
        let (mut final_mass, mut spent) = (f64::NAN, f64::NAN);
        let summary = run(&scenario, |s| {
            (final_mass, spent) = (s.deputies[0].body.mass_kg, s.deputies[0].body.propellant_kg);
            Ok(())
        })
        .unwrap();
        assert_eq!(summary.status, RunStatus::Completed);
        let t = control_of(&summary, 0).thrusters.expect("thrusters");
        assert!((m0 - final_mass - spent).abs() <= 4.0 * f64::EPSILON * m0);
        let by_impulse: f64 = t.usage.thrusters.iter().map(|u| u.impulse_n_s).sum::<f64>() / (isp * G0);
        assert!(spent > 0.0);
        assert!(
            (t.usage.propellant_kg - spent).abs() <= 1e-9 * spent,
            "{preset:?}: {} vs {spent}",
            t.usage.propellant_kg
        );
        assert!((by_impulse - spent).abs() <= 1e-9 * spent, "{preset:?}: {by_impulse} vs {spent}");
    }
}

/// The same scenario and seed give the same outputs, byte for byte; another
/// seed gives other noise and dispersions, hence other outputs.
#[test]
fn the_seed_fixes_the_run() {
    let with_seed = |seed: u64| {
        let scenario = common::preset(Preset::FormationKeepingFeep, |f| {
            f.duration_s = 600.0;
            let a = f.deputies[0].actuators.as_mut().unwrap();
            a.seed = Some(seed);
            a.misalignment_deg = Some(0.1);
            a.scale_error = Some(0.01);
        });
        let mut rows = Vec::new();
        let summary = run(&scenario, |s| {
            rows.push(s.clone());
            Ok(())
        })
        .unwrap();
        (rows, control_of(&summary, 0).thrusters.unwrap().usage)
    };
    let (a, b, c) = (with_seed(1), with_seed(1), with_seed(2));
    assert_eq!(a, b);
    assert_ne!(a.0, c.0);
    assert_ne!(a.1, c.1);
}

/// The metrics of a run of `preset` edited by `edit`.
fn metrics_of(preset: Preset, edit: impl FnOnce(&mut ScenarioFile)) -> ControlSummary {
    control_of(&completed(&common::preset(preset, edit)), 0)
}

/// A centre of mass a few centimetres off the layout origin: the coupled B
/// built about it holds the same accuracy; a controller that assumes it at
/// the origin pays for it in pointing (the force commands make torques it
/// does not know of).
#[test]
fn a_centre_of_mass_offset_is_handled_by_the_coupled_b() {
    let offset = vec![0.03, -0.02, 0.04];
    let base = metrics_of(Preset::FormationKeepingFeep, |_| {});
    let known = metrics_of(Preset::FormationKeepingFeep, |f| {
        f.deputies[0].actuators.as_mut().unwrap().centre_of_mass_body_m = Some(offset.clone());
    });
    let ignored = metrics_of(Preset::FormationKeepingFeep, |f| {
        f.deputies[0].actuators.as_mut().unwrap().centre_of_mass_body_m = Some(offset.clone());
        common::control(f, 0).model.centre_of_mass_body_m = Some(vec![0.0; 3]);
    });
    let (b, k, i) = (&base.metrics, &known.metrics, &ignored.metrics);
    println!(
        "position RMS {:.3e} / {:.3e} / {:.3e} m, attitude RMS {:.3} / {:.3} / {:.3} arcsec",
        b.position_error_rms_m,
        k.position_error_rms_m,
        i.position_error_rms_m,
        b.attitude_error_rms_rad / ARCSEC,
        k.attitude_error_rms_rad / ARCSEC,
        i.attitude_error_rms_rad / ARCSEC
    );
    // Measured: position RMS 0.68 / 0.77 / 0.77 mm, attitude RMS 1.48 /
    // 1.52 / 4.30 arcsec (no offset / offset known / offset ignored).
    assert!((k.position_error_rms_m / b.position_error_rms_m - 1.0).abs() < 0.2);
    assert!((k.attitude_error_rms_rad / b.attitude_error_rms_rad - 1.0).abs() < 0.05);
    assert!(i.attitude_error_rms_rad > 2.5 * k.attitude_error_rms_rad);
}

/// FEEP-sized initial errors per axis: 0.5 m, 1 mm/s, 2°, 0.02 deg/s.
fn feep_errors(rng: &mut SeededRng) -> InitialErrors {
    InitialErrors {
        position: rng.vector(0.5),
        velocity: rng.vector(1e-3),
        axis: rng.unit_vector(),
        angle: rng.vector(2f64.to_radians()).norm(),
        rate: rng.vector(0.02f64.to_radians()),
    }
}

/// The FEEP sample mission from `cases` dispersed initial errors (seeded):
/// every case converges and holds position RMS ≤ 5 mm and attitude RMS
/// ≤ 5 arcsec over the day after its 4 h settling window; the worst case.
fn feep_campaign(cases: usize) -> (f64, f64) {
    let base = common::preset_file(Preset::FormationKeepingFeep, |_| {});
    let at_epoch = common::target_at_epoch(&base);
    let mut rng = SeededRng::new(0xfee9_0011);
    let scenarios: Vec<_> = (0..cases).map(|_| common::dispersed(&base, &at_epoch, &feep_errors(&mut rng))).collect();
    let results: Vec<(usize, f64, f64)> = common::on_two_threads(&scenarios, |case, s| {
        let m = control_of(&completed(s), 0).metrics;
        (case, m.position_error_rms_m, m.attitude_error_rms_rad)
    });
    let within = results.iter().filter(|(_, p, a)| *p <= 5e-3 && *a <= 5.0 * ARCSEC).count();
    let worst_p = results.iter().map(|r| r.1).fold(0.0, f64::max);
    let worst_a = results.iter().map(|r| r.2).fold(0.0, f64::max);
    println!(
        "FEEP campaign: {within} of {cases} within 5 mm and 5 arcsec RMS; worst position RMS {worst_p:.3e} m, worst attitude RMS {:.3} arcsec",
        worst_a / ARCSEC
    );
    for (case, p, a) in &results {
        assert!(
            *p <= 5e-3 && *a <= 5.0 * ARCSEC,
            "case {case}: position RMS {p:e} m, attitude RMS {} arcsec",
            a / ARCSEC
        );
    }
    (worst_p, worst_a)
}

/// CI: a few dispersed cases of the FEEP campaign.
#[test]
fn feep_dispersed_cases_converge() {
    feep_campaign(4);
}

/// The whole campaign of the issue (200 cases, 3 min on 2 cores in
/// release): `cargo test --release -p ffsim --test thrusters -- --ignored
/// --nocapture feep_campaign_of_200`.
#[test]
#[ignore]
fn feep_campaign_of_200() {
    let (worst_position, worst_attitude) = feep_campaign(200);
    near("worst position RMS", worst_position, 4.32e-4, 0.1);
    near("worst attitude RMS", worst_attitude / ARCSEC, 1.50, 0.1);
}

/// An edit of a scenario file.
type Edit = Box<dyn FnOnce(&mut ScenarioFile)>;

/// The error of validating `preset` edited by `edit`: its key and detail.
fn refused(preset: Preset, edit: impl FnOnce(&mut ScenarioFile)) -> (String, String) {
    let e = ffsim::scenario::validate(common::preset_file(preset, edit), "t.toml").expect_err("refused");
    (e.key, e.detail)
}

/// The positive-span check accepts the presets and names the direction a
/// layout cannot produce; the other refusals name their key.
#[test]
fn bad_thruster_sets_are_refused_with_their_key() {
    use ffsim::scenario::schema::{LayoutName, ThrusterSection};
    for layout in [LayoutName::Pairs12, LayoutName::Corners8] {
        let s = common::preset(Preset::FormationKeepingFeep, |f| {
            let a = f.deputies[0].actuators.as_mut().unwrap();
            a.layout = layout;
            a.control = ffsim::scenario::schema::ControlModeName::Allocated;
            let w = &mut common::control(f, 0).weights;
            (w.thrust_n, w.force_n, w.torque_n_m) = (None, Some(1e-4), Some(5e-5));
        });
        assert!(s.deputies[0].actuators.thrusters().is_some());
    }
    // pairs12 as a custom layout, less its first thruster (+x at (0, 0.5, 0)):
    // the other +x thruster, at (0, −0.5, 0), comes with a +z torque that
    // nothing left can cancel, so +x force is out of reach (the first of
    // the twelve signed axes checked that is).
    let custom = |skip: usize| {
        move |f: &mut ScenarioFile| {
            let a = f.deputies[0].actuators.as_mut().unwrap();
            a.layout = LayoutName::Custom;
            a.thrusters = ffsim::actuators::layout::pairs12(ThrusterPreset::Feep.model())
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != skip)
                .map(|(_, t)| ThrusterSection {
                    position_body_m: t.position_body_m.as_slice().to_vec(),
                    direction_body: t.direction_body.as_slice().to_vec(),
                    ..ThrusterSection::default()
                })
                .collect();
        }
    };
    assert!(ffsim::scenario::validate(common::preset_file(Preset::FormationKeepingFeep, custom(99)), "t").is_ok());
    // Any finite non-zero direction size is a direction; a thruster 1 km out is refused.
    let scaled = |scale: f64| {
        move |f: &mut ScenarioFile| {
            custom(99)(f);
            let t = &mut f.deputies[0].actuators.as_mut().unwrap().thrusters[0];
            t.direction_body = t.direction_body.iter().map(|x| x * scale).collect();
        }
    };
    for scale in [1e200, 1e-200] {
        let s = ffsim::scenario::validate(common::preset_file(Preset::FormationKeepingFeep, scaled(scale)), "t")
            .unwrap_or_else(|e| panic!("{scale}: {e}"));
        assert_eq!(s.deputies[0].actuators.thrusters().unwrap().thrusters[0].direction_body, Vector3::x());
    }
    let (key, detail) = refused(Preset::FormationKeepingFeep, |f| {
        custom(99)(f);
        f.deputies[0].actuators.as_mut().unwrap().thrusters[3].position_body_m = vec![1e3, 0.0, 0.0];
    });
    assert_eq!(key, "deputy[0].actuators.thruster[3].position_body_m", "{detail}");
    // Thrusters on an uncontrolled deputy would never fire.
    let (key, _) = refused(Preset::Pair, |f| {
        f.deputies[0].actuators = Some(ffsim::scenario::schema::ActuatorsSection {
            kind: ffsim::scenario::schema::ActuatorKind::Thrusters,
            preset: Some("feep".into()),
            ..Default::default()
        });
    });
    assert_eq!(key, "deputy[0].actuators");
    let (key, detail) = refused(Preset::FormationKeepingFeep, custom(0));
    assert_eq!(key, "deputy[0].actuators.layout");
    assert!(detail.contains("cannot produce +force x"), "{detail}");
    // Coupled needs opposed pairs.
    let (key, detail) = refused(Preset::FormationKeepingFeep, |f| {
        f.deputies[0].actuators.as_mut().unwrap().layout = LayoutName::Corners8;
    });
    assert_eq!(key, "deputy[0].actuators.control");
    assert!(detail.contains("opposed thruster pairs"), "{detail}");
    // Unknown preset, weights of the wrong input, a minimum on-time that
    // could never fire, a thruster key on ideal actuators.
    let cases: Vec<(Edit, &str, &str)> = vec![
        (
            Box::new(|f| f.deputies[0].actuators.as_mut().unwrap().preset = Some("feeep".into())),
            "deputy[0].actuators.preset",
            "expected one of feep, hall, cold_gas, hydrazine",
        ),
        (
            Box::new(|f| common::control(f, 0).weights.force_n = Some(1e-3)),
            "deputy[0].control.weights.force_n",
            "coupled thrusters take thrust_n",
        ),
        (Box::new(|f| common::control(f, 0).weights.thrust_n = None), "deputy[0].control.weights.thrust_n", "missing"),
        (
            Box::new(|f| f.deputies[0].actuators.as_mut().unwrap().min_on_time_s = Some(2.0)),
            "deputy[0].actuators.min_on_time_s",
            "could never fire",
        ),
        (
            Box::new(|f| f.deputies[0].actuators.as_mut().unwrap().duty_cycle = Some(0.0)),
            "deputy[0].actuators.duty_cycle",
            "(0, 1]",
        ),
        (
            Box::new(|f| f.deputies[0].actuators.as_mut().unwrap().duty_cycle = Some(1e-9)),
            "deputy[0].actuators.duty_cycle",
            "expected at least 1e-6 s",
        ),
        (
            Box::new(|f| f.deputies[0].actuators.as_mut().unwrap().kind = ffsim::scenario::schema::ActuatorKind::Ideal),
            "deputy[0].actuators.preset",
            "applies only to kind = \"thrusters\"",
        ),
        (
            Box::new(|f| f.deputies[0].actuators.as_mut().unwrap().max_thrust_n = Some(-1.0)),
            "deputy[0].actuators.max_thrust_n",
            "a thrust in N",
        ),
        (
            Box::new(|f| f.deputies[0].actuators.as_mut().unwrap().centre_of_mass_body_m = Some(vec![0.0, 1.0])),
            "deputy[0].actuators.centre_of_mass_body_m",
            "expected 3",
        ),
    ];
    for (edit, key, says) in cases {
        let (k, detail) = refused(Preset::FormationKeepingFeep, edit);
        assert_eq!(k, key, "{detail}");
        assert!(detail.contains(says), "{key}: {detail}");
    }
}

/// What `docs/validation.md` tabulates of a thruster run.
#[derive(Debug, Clone, Copy)]
struct OacsRow {
    position_rms_m: f64,
    attitude_rms_arcsec: f64,
    delta_v_m_s: f64,
    propellant_kg: f64,
    on_time_s: f64,
    pulses: u64,
    settled_s: Option<f64>,
}

impl OacsRow {
    fn of(c: &ControlSummary) -> Self {
        let u = &c.thrusters.as_ref().expect("thrusters").usage;
        OacsRow {
            position_rms_m: c.metrics.position_error_rms_m,
            attitude_rms_arcsec: c.metrics.attitude_error_rms_rad / ARCSEC,
            delta_v_m_s: u.delta_v_m_s,
            propellant_kg: u.propellant_kg,
            on_time_s: u.total_on_time_s(),
            pulses: u.total_pulses(),
            settled_s: c.metrics.settling_time_s,
        }
    }
}

fn oacs_row(preset: Preset) -> OacsRow {
    OacsRow::of(&metrics_of(preset, |_| {}))
}

/// `value` within `fraction` of `expected`.
fn near(what: &str, value: f64, expected: f64, fraction: f64) {
    assert!((value / expected - 1.0).abs() <= fraction, "{what}: {value:e}, expected {expected:e} ± {fraction}");
}

/// The three sample OACS of the thesis on the sample mission (the table of
/// `docs/validation.md`), each from the same FEEP-sized initial errors,
/// errors after 4 h: FEEP holds millimetres and arcseconds; Hall and cold
/// gas are limited by their minimum impulse bits (50 ms at 5 mN, 10 ms at
/// 50 mN), the pointing cost of pulsing.
#[test]
fn the_three_sample_oacs() {
    let rows = [
        (Preset::FormationKeepingFeep, [6.77e-4, 1.48, 1.82e-2, 3.71e-5, 4.93e5, 2046.0]),
        (Preset::FormationKeepingHall, [4.05e-4, 16.6, 2.60e-2, 2.12e-4, 553.0, 9818.0]),
        (Preset::FormationKeepingColdGas, [9.45e-4, 41.2, 3.86e-2, 7.26e-3, 92.6, 8090.0]),
    ];
    for (preset, expected) in rows {
        let r = oacs_row(preset);
        println!("{preset:?}: {r:?}");
        let what = |q: &str| format!("{preset:?} {q}");
        near(&what("position RMS"), r.position_rms_m, expected[0], 0.1);
        near(&what("attitude RMS"), r.attitude_rms_arcsec, expected[1], 0.1);
        near(&what("delta-v"), r.delta_v_m_s, expected[2], 0.05);
        near(&what("propellant"), r.propellant_kg, expected[3], 0.05);
        near(&what("on-time"), r.on_time_s, expected[4], 0.05);
        near(&what("pulses"), r.pulses as f64, expected[5], 0.1);
        assert!(r.settled_s.is_some(), "{preset:?} settles");
    }
}

/// Hall thrusters fly the trailing formation (three days) and hydrazine the
/// orbital reconfiguration (as `docs/validation.md` gives them).
#[test]
fn hall_trails_and_hydrazine_reconfigures() {
    let trailing = oacs_row(Preset::TrailingHall);
    println!("trailing: {trailing:?}");
    near("trailing position RMS", trailing.position_rms_m, 1.27e-3, 0.1);
    near("trailing attitude RMS", trailing.attitude_rms_arcsec, 10.5, 0.1);
    near("trailing delta-v", trailing.delta_v_m_s, 2.01, 0.05);
    near("trailing propellant", trailing.propellant_kg, 1.64e-2, 0.05);
    let reconfiguration = oacs_row(Preset::OrbitalReconfigurationHydrazine);
    println!("reconfiguration: {reconfiguration:?}");
    near("reconfiguration position RMS", reconfiguration.position_rms_m, 0.244, 0.1);
    near("reconfiguration attitude RMS", reconfiguration.attitude_rms_arcsec, 297.0, 0.15);
    near("reconfiguration delta-v", reconfiguration.delta_v_m_s, 8.30, 0.05);
    near("reconfiguration propellant", reconfiguration.propellant_kg, 0.460, 0.05);
}

/// A FEEP loop with tight error sizes (5 cm, 0.1 mm/s, 0.01°, 0.001 deg/s:
/// its first command 173 times the authority, and the run drifts away) is
/// warned about before the run; the shipped FEEP tuning (4 times) is not.
#[test]
fn a_loop_tuned_beyond_its_authority_is_warned_about() {
    let warned = |edit: fn(&mut ScenarioFile)| {
        let s = common::preset(Preset::FormationKeepingFeep, edit);
        ffsim::sim::preflight(&s).unwrap().warnings.into_iter().filter(|w| w.contains("can give")).collect::<Vec<_>>()
    };
    assert!(warned(|_| {}).is_empty());
    // The shipped tuning's first command: 4 times the authority.
    let shipped = common::preset(Preset::FormationKeepingFeep, |_| {});
    let mut sim = ffsim::sim::Simulation::new(&shipped).unwrap();
    sim.tick().unwrap();
    let first = sim.flight_software("deputy1").unwrap().command().inputs.clone();
    let mut thrusters = Thrusters::new(shipped.deputies[0].actuators.thrusters().unwrap().clone()).unwrap();
    near("the shipped first command's overdrive", thrusters.overdrive(first.as_slice()), 4.06, 0.05);
    let w = warned(|f| {
        let w = &mut common::control(f, 0).weights;
        (w.position_m, w.velocity_m_s, w.attitude_deg, w.rate_deg_s) = (0.05, 1e-4, 0.01, 0.001);
    });
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].contains("asks 173 times what the thrusters can give (12 × feep"), "{}", w[0]);
    // And it does drift away: tens of metres in two hours.
    let m = metrics_of(Preset::FormationKeepingFeep, |f| {
        f.duration_s = 7200.0;
        let c = common::control(f, 0);
        c.settling_time_s = Some(3600.0);
        let w = &mut c.weights;
        (w.position_m, w.velocity_m_s, w.attitude_deg, w.rate_deg_s) = (0.05, 1e-4, 0.01, 0.001);
    });
    assert!(m.metrics.position_error_max_m > 50.0, "{}", m.metrics.position_error_max_m);
    assert_eq!(m.thrusters.unwrap().usage.thrust_saturation_fraction, 1.0);
}

/// The shipped scenario `preset` flown with `control = "allocated"`: the
/// SDRE commands the wrench (sizes one pair's force and torque), the LP
/// allocates it.
fn allocated(preset: Preset, force_n: f64, torque_n_m: f64) -> OacsRow {
    let c = metrics_of(preset, |f| {
        f.deputies[0].actuators.as_mut().unwrap().control = ffsim::scenario::schema::ControlModeName::Allocated;
        let w = &mut common::control(f, 0).weights;
        (w.thrust_n, w.force_n, w.torque_n_m) = (None, Some(force_n), Some(torque_n_m));
    });
    OacsRow::of(&c)
}

/// Coupled against allocated on the same pairs12 hardware, the input sizes
/// one pair's force and torque (`docs/validation.md`): allocated spends
/// less (the LP's minimum propellant), coupled points better (its gain
/// knows which firings make which torques) and, with FEEP, holds position
/// better. The coupled numbers are `the_three_sample_oacs`'.
#[test]
fn coupled_and_allocated_control() {
    let feep = allocated(Preset::FormationKeepingFeep, 1e-4, 5e-5);
    println!("FEEP allocated: {feep:?}");
    near("FEEP allocated position RMS", feep.position_rms_m, 2.52e-3, 0.1);
    near("FEEP allocated attitude RMS", feep.attitude_rms_arcsec, 1.97, 0.1);
    near("FEEP allocated propellant", feep.propellant_kg, 3.37e-5, 0.05);
    let cold = allocated(Preset::FormationKeepingColdGas, 1e-2, 5e-3);
    println!("cold gas allocated: {cold:?}");
    near("cold gas allocated position RMS", cold.position_rms_m, 9.71e-4, 0.1);
    near("cold gas allocated attitude RMS", cold.attitude_rms_arcsec, 66.4, 0.1);
    near("cold gas allocated propellant", cold.propellant_kg, 4.95e-3, 0.05);
}

/// A tank position moves the true centre of mass as propellant is spent
/// (hydrazine: half a kilogram in six hours moves it by 0.46/119.5 of the
/// tank's offset, 1.2 mm for a tank 0.3 m off): the run flies it, and the
/// flight software, keeping the centre of mass it was given, holds as well.
#[test]
fn a_tank_moves_the_centre_of_mass() {
    let without = oacs_row(Preset::OrbitalReconfigurationHydrazine);
    let c = metrics_of(Preset::OrbitalReconfigurationHydrazine, |f| {
        f.deputies[0].actuators.as_mut().unwrap().tank_position_body_m = Some(vec![0.0, 0.0, -0.3]);
    });
    let with = c.metrics;
    println!(
        "without {:?}; with {:e} m, {} arcsec",
        without,
        with.position_error_rms_m,
        with.attitude_error_rms_rad / ARCSEC
    );
    assert_ne!(with.position_error_rms_m, without.position_rms_m, "the tank is flown");
    near("position RMS with a tank", with.position_error_rms_m, without.position_rms_m, 0.05);
    near("attitude RMS with a tank", with.attitude_error_rms_rad / ARCSEC, without.attitude_rms_arcsec, 0.2);
    let (key, _) = refused(Preset::FormationKeeping, |f| {
        f.deputies[0].actuators = Some(ffsim::scenario::schema::ActuatorsSection {
            tank_position_body_m: Some(vec![0.0; 3]),
            ..Default::default()
        });
    });
    assert_eq!(key, "deputy[0].actuators.tank_position_body_m");
}

/// The flight software's mass is its own: its configuration's, less the
/// propellant of the firings it commanded (nominal levels and on-times) —
/// close to the truth's spent mass, not equal to it (the lag, noise and
/// resolution are the hardware's).
#[test]
fn the_flight_software_counts_its_own_propellant() {
    // FEEP: one segment per tick, so ticks and whole-second steps fly it.
    let scenario = common::preset(Preset::FormationKeepingFeep, |f| f.duration_s = 600.0);
    let m0 = scenario.deputies[0].spacecraft.mass_kg;
    let mut sim = ffsim::sim::Simulation::new(&scenario).unwrap();
    for k in 0..600 {
        sim.tick().unwrap();
        sim.advance_to((k + 1) as f64).unwrap();
    }
    let believed = m0 - sim.flight_software("deputy1").unwrap().constants().mass_kg;
    let spent = SpacecraftTruth::read(sim.state(), 1).propellant_kg;
    println!("flight software {believed:e} kg, truth {spent:e} kg");
    assert!(believed > 0.0 && believed != spent);
    near("the flight software's propellant", believed, spent, 1e-3);
}

/// The gravity-gradient torque (issue #12's first model) on the FEEP sample
/// mission: switched off (the table absent, or `enabled = false`) it
/// contributes exactly nothing; on, the loop — whose flight software does
/// not model it — holds position but points at 119″ RMS instead of 1.5″,
/// 56″ with an attitude integral (the torque turns at twice the orbit rate,
/// faster than the integral's 600 s); modelled in the flight software's
/// feed-forward (`control.model.gravity_gradient`), 1.4″ (`docs/validation.md`).
#[test]
fn the_gravity_gradient_torque_on_the_feep_mission() {
    use ffsim::scenario::schema::ModelSwitch;
    let short = |f: &mut ScenarioFile| f.duration_s = 1800.0;
    let rows_of = |edit: &dyn Fn(&mut ScenarioFile)| {
        let s = common::preset(Preset::FormationKeepingFeep, |f| {
            short(f);
            edit(f);
        });
        let mut rows = Vec::new();
        let summary = run(&s, |r| {
            rows.push(r.clone());
            Ok(())
        })
        .unwrap();
        (rows, summary.assumptions.truth_torques)
    };
    let (plain, none) = rows_of(&|_| {});
    let (off, none_either) = rows_of(&|f| f.environment.gravity_gradient = Some(ModelSwitch { enabled: Some(false) }));
    assert_eq!(plain, off);
    assert!(none.is_empty() && none_either.is_empty());
    let (on, named) = rows_of(&|f| f.environment.gravity_gradient = Some(ModelSwitch::default()));
    assert_ne!(plain, on);
    assert_eq!(named, vec!["gravity gradient".to_string()]);
    let day = metrics_of(Preset::FormationKeepingFeep, |f| {
        f.environment.gravity_gradient = Some(ModelSwitch::default());
    });
    println!(
        "FEEP with gravity gradient: {:.3e} m, {:.3} arcsec",
        day.metrics.position_error_rms_m,
        day.metrics.attitude_error_rms_rad / ARCSEC
    );
    // An attitude integral state takes the unmodelled torque out.
    let integral = metrics_of(Preset::FormationKeepingFeep, |f| {
        f.environment.gravity_gradient = Some(ModelSwitch::default());
        common::control(f, 0).integrals = vec![ffsim::scenario::schema::IntegralKind::Attitude];
    });
    println!(
        "with an attitude integral: {:.3e} m, {:.3} arcsec",
        integral.metrics.position_error_rms_m,
        integral.metrics.attitude_error_rms_rad / ARCSEC
    );
    // The flight software modelling it in its feed-forward.
    let modelled = metrics_of(Preset::FormationKeepingFeep, |f| {
        f.environment.gravity_gradient = Some(ModelSwitch::default());
        common::control(f, 0).model.gravity_gradient = true;
    });
    println!(
        "modelled by the flight software: {:.3e} m, {:.3} arcsec",
        modelled.metrics.position_error_rms_m,
        modelled.metrics.attitude_error_rms_rad / ARCSEC
    );
    near("pointing with the gradient", day.metrics.attitude_error_rms_rad / ARCSEC, 118.6, 0.1);
    near("pointing with the gradient and an integral", integral.metrics.attitude_error_rms_rad / ARCSEC, 56.0, 0.1);
    near("pointing with the gradient modelled", modelled.metrics.attitude_error_rms_rad / ARCSEC, 1.38, 0.1);
    assert!(day.metrics.position_error_rms_m < 1e-3 && integral.metrics.position_error_rms_m < 1e-3);
}
