//! The Earth-fixed models in the truth (issue #12): spherical-harmonic
//! gravity on a rotating Earth, drag with the co-rotating atmosphere, the
//! magnetic torque. RK4 keeps its fourth order with tesseral terms (its
//! stages see the Earth's orientation at their own times); each model off
//! contributes nothing; a deputy with another ballistic coefficient pays the
//! differential drag in Δv.

mod common;

use ffsim::scenario::builder::ScenarioBuilder;
use ffsim::scenario::presets::Preset;
use ffsim::scenario::schema::{
    ChiefSection, DragSection, EarthRotationSection, EopKind, GravityFieldName, GravityKind, GravitySection,
    IntegratorSection, MagneticSection, MethodKind, OrbitSection, PanelSection, ScenarioFile, SpacecraftSection,
};
use ffsim::sim::run;
use nalgebra::Vector3;

fn harmonics(degree: usize) -> GravitySection {
    GravitySection {
        model: GravityKind::SphericalHarmonics,
        degree: Some(degree),
        order: None,
        field: Some(GravityFieldName::Egm96),
    }
}

/// A lone chief in a 500 km, 51.6° orbit (e = 0.01) under EGM96 20×20, RK4
/// at `step_s`, for `duration_s`: its final ECI position.
fn chief_after(step_s: f64, duration_s: f64) -> Vector3<f64> {
    let mut orbit = OrbitSection::circular(6878.137, 51.6);
    orbit.eccentricity = Some(0.01);
    orbit.raan_deg = 40.0;
    let chief = ChiefSection::new(orbit, SpacecraftSection::new(100.0, [10.0, 12.0, 14.0]));
    let s = ScenarioBuilder::new("2024-03-20T00:00:00", duration_s, duration_s, chief)
        .gravity(harmonics(20))
        .integrator(IntegratorSection { method: MethodKind::Rk4, step_s: Some(step_s), ..Default::default() })
        .edit(|f| {
            f.environment.earth_rotation =
                Some(EarthRotationSection { eop: Some(EopKind::Table), ..Default::default() })
        })
        .build()
        .unwrap();
    let mut last = None;
    run(&s, |r| {
        last = Some(r.chief_position_eci);
        Ok(())
    })
    .unwrap();
    last.unwrap()
}

/// Halving RK4's step divides its error by 2⁴ = 16 with tesserals and a
/// rotating Earth (Basilisk's drops to 2: its Earth rotates once per step).
/// Over one orbit (5 700 s) with steps of 30, 15 and 7.5 s against 1.875 s,
/// the successive error ratios are 16 ± 10 % (at 60 s the h⁵ terms still
/// add 15 %).
#[test]
fn rk4_stays_fourth_order_with_tesserals_on_a_rotating_earth() {
    let duration = 5_700.0;
    let reference = chief_after(1.875, duration);
    let errors: Vec<f64> = [30.0, 15.0, 7.5].iter().map(|&h| (chief_after(h, duration) - reference).norm()).collect();
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((ratio / 16.0 - 1.0).abs() < 0.1, "errors {errors:?}: ratio {ratio}");
    }
    eprintln!("RK4 errors at 30, 15, 7.5 s: {errors:?} m");
    assert!(errors[2] > 1e-3, "the 7.5 s error is above round-off: {errors:?}");
}

fn rows(
    edit: impl FnOnce(&mut ScenarioFile),
) -> (Vec<ffsim::sim::snapshot::Snapshot>, ffsim::sim::summary::RunSummary) {
    common::rows(Preset::FormationKeeping, 300.0, edit)
}

fn plate(area_m2: f64) -> PanelSection {
    PanelSection {
        area_m2,
        normal_body: vec![0.0, 1.0, 0.0],
        centroid_body_m: Some(vec![0.2, 0.0, 0.1]),
        specular: None,
        diffuse: None,
        drag_coefficient: Some(2.2),
    }
}

/// Drag and the magnetic torque: off, nothing changes; on, the run differs
/// and names them; their refusals name the key.
#[test]
fn drag_and_magnetic_torque_switch_on_and_off() {
    let equip = |f: &mut ScenarioFile| {
        let sc = f.deputies[0].spacecraft.as_mut().unwrap();
        sc.panels = vec![plate(2.0)];
        sc.residual_dipole_a_m2 = Some(vec![0.5, -0.2, 1.0]);
    };
    let (plain, _) = rows(equip);
    let (off, _) = rows(|f| {
        equip(f);
        f.environment.drag = Some(DragSection { enabled: Some(false), ..Default::default() });
        f.environment.magnetic = Some(MagneticSection { enabled: Some(false), model: None });
    });
    assert_eq!(plain, off);
    let (on, summary) = rows(|f| {
        equip(f);
        f.environment.drag = Some(DragSection::default());
        f.environment.magnetic = Some(MagneticSection::default());
    });
    assert_ne!(plain, on);
    let a = &summary.assumptions;
    assert!(a.truth_forces.iter().any(|n| n.starts_with("drag: Harris–Priester")), "{:?}", a.truth_forces);
    assert!(a.truth_torques.iter().any(|n| n == "magnetic (igrf14)"), "{:?}", a.truth_torques);

    let refused = |edit: &dyn Fn(&mut ScenarioFile)| {
        let mut f = common::preset_file(Preset::FormationKeeping, |_| {});
        edit(&mut f);
        ffsim::scenario::validate(f, "t").unwrap_err()
    };
    assert_eq!(refused(&|f| f.environment.drag = Some(DragSection::default())).key, "environment.drag");
    assert_eq!(refused(&|f| f.environment.magnetic = Some(MagneticSection::default())).key, "environment.magnetic");
    let e = refused(&|f| {
        equip(f);
        f.environment.drag = Some(DragSection { f107: Some(150.0), ..Default::default() });
    });
    assert_eq!(e.key, "environment.drag.f107");
    let e = refused(&|f| {
        f.epoch_utc = "2031-06-01T00:00:00".into();
        equip(f);
        f.environment.magnetic = Some(MagneticSection::default());
    });
    assert!(e.key == "environment.magnetic" && e.to_string().contains("2030.0"), "{e}");
    let e = refused(&|f| {
        f.epoch_utc = "2060-06-01T00:00:00".into();
        f.environment.earth_rotation = Some(EarthRotationSection { eop: Some(EopKind::Table), ..Default::default() });
    });
    assert_eq!(e.key, "environment.earth_rotation.eop");
    let e = refused(&|f| {
        f.environment.earth_rotation = Some(EarthRotationSection { ut1_utc_s: Some(0.1), ..Default::default() })
    });
    assert_eq!(e.key, "environment.earth_rotation.ut1_utc_s");
    let e = refused(&|f| f.gravity = GravitySection { degree: Some(121), ..harmonics(2) });
    assert_eq!(e.key, "gravity.degree");
    let e = refused(&|f| f.gravity = GravitySection { order: Some(9), ..harmonics(8) });
    assert_eq!(e.key, "gravity.order");
}

/// A deputy with a larger ballistic coefficient than the chief pays the
/// differential drag in Δv. At 400 km (NRLMSISE-00, F10.7 150, Ap 15) over
/// 12 000 s, two spacecraft with the same 1 m² plate facing the flow
/// (the chief's on its along-track +y, the deputy's on its +x, which points
/// at the chief ahead; same mass) see little differential drag (their
/// plates tilt by the formation's ±20 m around 100 m); give the deputy 4 m² and
/// its controller must cancel |Δa| ≈ 3/4 of its drag, and its Δv grows by
/// about ∫|Δa| dt (measured 0.82 of it, asserted within 25 %: during the
/// acquisition the drag adds to a larger |F| non-linearly).
#[test]
fn a_larger_ballistic_coefficient_costs_delta_v() {
    let flat = |area: f64, normal: [f64; 3]| PanelSection {
        area_m2: area,
        normal_body: normal.to_vec(),
        centroid_body_m: None,
        specular: None,
        diffuse: None,
        drag_coefficient: Some(2.2),
    };
    let with_deputy_area = |area: f64| {
        let s = common::preset(Preset::FormationKeeping, |f| {
            f.duration_s = 12_000.0;
            f.chief.orbit.semi_major_axis_km = Some(6778.1363);
            f.chief.spacecraft.panels = vec![flat(1.0, [0.0, 1.0, 0.0])];
            f.deputies[0].spacecraft.as_mut().unwrap().panels = vec![flat(area, [1.0, 0.0, 0.0])];
            f.deputies[0].spacecraft.as_mut().unwrap().mass_kg = f.chief.spacecraft.mass_kg;
            f.environment.drag = Some(DragSection {
                atmosphere: Some(ffsim::scenario::schema::AtmosphereName::Nrlmsise00),
                ..Default::default()
            });
        });
        let summary = common::completed(&s);
        let drag = summary.deputies[0]
            .disturbances
            .accelerations_m_s2
            .iter()
            .find(|m| m.model.starts_with("drag"))
            .cloned()
            .unwrap();
        (common::control_of(&summary, 0).metrics.delta_v_m_s, drag)
    };
    let (dv_same, drag_same) = with_deputy_area(1.0);
    let (dv_large, drag_large) = with_deputy_area(4.0);
    assert!(drag_large.rms > 5.0 * drag_same.rms, "{drag_large:?} vs {drag_same:?}");
    let expected = drag_large.rms * 12_000.0;
    let extra = dv_large - dv_same;
    eprintln!("Δv {dv_same:.6} → {dv_large:.6} m/s; ∫|Δa|dt ≈ {expected:.6} m/s");
    assert!((extra / expected - 1.0).abs() < 0.25, "extra Δv {extra:e} vs ∫|Δa| dt {expected:e}");
}

/// The FEEP formation-keeping mission in the full environment
/// (`scenarios/leo-formation-keeping-feep-environment.toml`) for two hours:
/// it completes, the summary names every model and reports each one's
/// share of the deputy's disturbance (gravity beyond μ/r², the third
/// bodies, radiation pressure, drag; the four torques), each finite and
/// of its physical size at 700 km.
#[test]
fn the_feep_mission_in_the_full_environment_reports_its_disturbances() {
    let s = common::preset(Preset::FormationKeepingFeepEnvironment, |f| f.duration_s = 7200.0);
    let summary = common::completed(&s);
    let d = &summary.deputies[0].disturbances;
    assert_eq!(d.samples, 121);
    let size = |list: &[ffsim::sim::summary::ModelDisturbance], prefix: &str| {
        list.iter().find(|m| m.model.starts_with(prefix)).map(|m| m.rms).unwrap_or_else(|| panic!("{prefix}"))
    };
    let a = &d.accelerations_m_s2;
    // J2's gradient over ~100 m dominates gravity's share (5e-7 m/s²).
    assert!((1e-7..2e-6).contains(&size(a, "gravity: EGM96 20×20")));
    assert!((1e-12..1e-10).contains(&size(a, "third body: Sun")));
    assert!((1e-12..1e-10).contains(&size(a, "third body: Moon")));
    assert!((1e-9..1e-7).contains(&size(a, "solar radiation pressure")));
    assert!((1e-9..1e-7).contains(&size(a, "drag: NRLMSISE-00")));
    let t = &d.torques_n_m;
    for (model, lo, hi) in [
        ("gravity gradient", 1e-7, 1e-5),
        ("magnetic (igrf14)", 1e-7, 1e-5),
        ("drag", 1e-9, 1e-6),
        ("solar radiation pressure", 1e-7, 1e-5),
    ] {
        let rms = size(t, model);
        assert!((lo..hi).contains(&rms), "{model}: {rms:e} N·m");
    }
    assert!(summary.to_text().contains("disturbances (deputy − chief acceleration"));
}

/// The same mission over its full day (`cargo test --release -p ffsim --test
/// earth_fixed -- --ignored`, about 40 s): after the 4 h settling window,
/// position error RMS 11.6 mm and attitude error RMS 22.6″ — not the issue's
/// ≤ 5 mm and ≤ 10″ (see docs/validation.md: the unmodelled differential
/// drag and radiation pressure against a translation loop sized for FEEP
/// acquisition, the unmodelled magnetic and radiation torques against the
/// attitude loop; a faster loop saturates from the initial errors).
#[test]
#[ignore = "a day-long run: about 40 s in release"]
fn the_feep_mission_in_the_full_environment_over_a_day() {
    let s = common::preset(Preset::FormationKeepingFeepEnvironment, |_| {});
    let summary = common::completed(&s);
    let m = &common::control_of(&summary, 0).metrics;
    let arcsec = m.attitude_error_rms_rad / common::ARCSEC;
    eprintln!("position RMS {:.4} m, attitude RMS {arcsec:.2}″", m.position_error_rms_m);
    assert!(m.position_error_rms_m < 0.013, "{}", m.position_error_rms_m);
    assert!(arcsec < 25.0, "{arcsec}");
    // The day's disturbances as docs/validation.md quotes them, within 25 %.
    let d = &summary.deputies[0].disturbances;
    let quoted = [
        ("gravity: EGM96", 5.7e-7),
        ("solar radiation pressure", 2.0e-8),
        ("drag", 1.9e-8),
        ("third body: Sun", 6.4e-12),
        ("third body: Moon", 1.7e-11),
    ];
    for (model, rms) in quoted {
        let got = d.accelerations_m_s2.iter().find(|m| m.model.starts_with(model)).unwrap().rms;
        assert!((got / rms - 1.0).abs() < 0.25, "{model}: {got:e} m/s²");
    }
    let quoted =
        [("gravity gradient", 1.2e-6), ("magnetic", 3.7e-6), ("solar radiation pressure", 1.7e-6), ("drag", 8.9e-8)];
    for (model, rms) in quoted {
        let got = d.torques_n_m.iter().find(|m| m.model.starts_with(model)).unwrap().rms;
        assert!((got / rms - 1.0).abs() < 0.25, "{model}: {got:e} N·m");
    }
}

/// A highly elliptical chief (Proba-3's 600 × 60 530 km) with every model
/// on and each atmosphere in turn: the density far above the models'
/// tables (NRLMSISE-00 is fitted to 1 000 km; the others extrapolate)
/// stays finite and tiny, and the run completes from perigee to 30 000 km.
#[test]
fn a_highly_elliptical_chief_in_the_full_environment() {
    let env = Preset::FormationKeepingFeepEnvironment.file().unwrap();
    for atmosphere in [
        ffsim::scenario::schema::AtmosphereName::Nrlmsise00,
        ffsim::scenario::schema::AtmosphereName::HarrisPriester,
        ffsim::scenario::schema::AtmosphereName::Exponential,
    ] {
        let s = common::preset(Preset::Pair, |f| {
            f.duration_s = 4.0 * 3600.0;
            f.output_interval_s = 600.0;
            f.chief.orbit.semi_major_axis_km = None;
            f.chief.orbit.eccentricity = None;
            f.chief.orbit.perigee_altitude_km = Some(600.0);
            f.chief.orbit.apogee_altitude_km = Some(60_530.0);
            f.chief.orbit.inclination_deg = 59.0;
            f.gravity = env.gravity.clone();
            f.environment = env.environment.clone();
            let drag = f.environment.drag.as_mut().unwrap();
            drag.atmosphere = Some(atmosphere);
            drag.space_weather = None;
            f.chief.spacecraft = env.chief.spacecraft.clone();
            f.deputies[0].spacecraft = env.deputies[0].spacecraft.clone();
        });
        let summary = common::completed(&s);
        let r = Vector3::from(summary.chief_final_position_eci_m).norm();
        assert!(r > 2.5e7, "{atmosphere:?}: the chief climbed to {r:e} m");
        let d = &summary.deputies[0].disturbances;
        for m in d.accelerations_m_s2.iter().chain(&d.torques_n_m) {
            assert!(m.rms.is_finite() && m.max.is_finite(), "{atmosphere:?}: {m:?}");
        }
    }
}
