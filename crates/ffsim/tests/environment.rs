//! The environment models in the truth (issue #12, started): each one off
//! contributes exactly nothing; on, the truth's equations of motion carry
//! the model's acceleration (the third bodies against their direct formula
//! at the chief; the deputy's differential form is checked against the
//! tidal limit in `env::third_body`).

mod common;

use ffsim::env::third_body::{GM_MOON, GM_SUN};
use ffsim::scenario::presets::Preset;
use ffsim::scenario::schema::{BodyName, ModelSwitch, ScenarioFile, ThirdBodySection};
use ffsim::sim::{run, Simulation};
use nalgebra::Vector3;

fn rows(edit: impl FnOnce(&mut ScenarioFile)) -> (Vec<ffsim::sim::snapshot::Snapshot>, Vec<String>) {
    let (rows, summary) = common::rows(Preset::FormationKeeping, 600.0, edit);
    (rows, summary.assumptions.truth_forces)
}

#[test]
fn a_model_switched_off_contributes_nothing() {
    let (plain, forces) = rows(|_| {});
    let (off, forces_off) = rows(|f| {
        f.environment.third_body = Some(ThirdBodySection { enabled: Some(false), bodies: None });
        f.environment.gravity_gradient = Some(ModelSwitch { enabled: Some(false) });
    });
    assert_eq!(plain, off);
    assert_eq!(forces, forces_off);
    let (on, forces_on) = rows(|f| f.environment.third_body = Some(ThirdBodySection::default()));
    assert_ne!(plain, on);
    assert_eq!(forces_on[1..], ["third body: Sun".to_string(), "third body: Moon".to_string()]);
    let (_, moon_only) = rows(|f| {
        f.environment.third_body = Some(ThirdBodySection { enabled: None, bodies: Some(vec![BodyName::Moon]) })
    });
    assert_eq!(moon_only[1..], ["third body: Moon".to_string()]);
}

/// The chief's acceleration in the truth is the point mass plus each
/// body's direct μ[(s − r)/|s − r|³ − s/|s|³] (the direct form loses about
/// |s|/|r| of its digits: good to ~1e-11 of the perturbation here).
#[test]
fn the_truth_carries_the_third_body_acceleration() {
    let s = common::preset(Preset::FormationKeeping, |f| {
        common::point_mass(f);
        f.environment.third_body = Some(ThirdBodySection::default());
    });
    let sim = Simulation::new(&s).unwrap();
    let y = sim.state();
    let tt = ffsim::astro::time::tt_seconds_past_j2000(&s.epoch);
    let chief = ffsim::dynamics::formation::SpacecraftTruth::read(y, 0);
    let r = chief.position;
    let central = -r * (ffsim::astro::constants::GM_EARTH / r.norm().powi(3));
    let mut expected = Vector3::zeros();
    for (mu, body) in [(GM_SUN, ffsim::astro::sun::sun_position(tt)), (GM_MOON, ffsim::astro::moon::moon_position(tt))]
    {
        let d: Vector3<f64> = body - r;
        let direct = (d / d.norm().powi(3) - body / body.norm().powi(3)) * mu;
        expected += direct;
    }
    // The truth's total less its central term (rounded at 1e-16 of 9 m/s²,
    // 2e-9 of the 1e-6 m/s² perturbation).
    let got = sim.dynamics().chief_acceleration(0.0, y).unwrap() - central;
    assert!(expected.norm() > 1e-7);
    assert!((got - expected).norm() < 1e-8 * expected.norm(), "{got} vs {expected}");
}

/// A box of six 1 m² faces and a 4 m² solar array facing +z, grey.
fn panels() -> Vec<ffsim::scenario::schema::PanelSection> {
    use ffsim::scenario::schema::PanelSection;
    let face = |n: [f64; 3]| PanelSection {
        area_m2: 1.0,
        normal_body: n.to_vec(),
        centroid_body_m: Some(n.iter().map(|x| x * 0.5).collect()),
        specular: Some(0.2),
        diffuse: Some(0.3),
        drag_coefficient: None,
    };
    let mut out: Vec<PanelSection> =
        [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]]
            .into_iter()
            .map(face)
            .collect();
    out.push(PanelSection {
        area_m2: 4.0,
        normal_body: vec![0.0, 0.0, 1.0],
        centroid_body_m: Some(vec![0.0, 1.5, 0.2]),
        specular: Some(0.1),
        diffuse: Some(0.1),
        drag_coefficient: None,
    });
    out
}

/// Radiation pressure on the panels: off (no table, or `enabled = false`)
/// nothing; on, the run differs and names it (force and torque); a table
/// without any surface, and bad panels, are refused with their key.
#[test]
fn radiation_pressure_acts_on_the_panels() {
    let with_panels = |f: &mut ScenarioFile| {
        f.deputies[0].spacecraft.as_mut().unwrap().panels = panels();
    };
    let (plain, _) = rows(with_panels);
    let (off, _) = rows(|f| {
        with_panels(f);
        f.environment.srp = Some(ModelSwitch { enabled: Some(false) });
    });
    assert_eq!(plain, off);
    let s = common::preset(Preset::FormationKeeping, |f| {
        f.duration_s = 600.0;
        with_panels(f);
        f.environment.srp = Some(ModelSwitch::default());
    });
    let mut on = Vec::new();
    let summary = run(&s, |r| {
        on.push(r.clone());
        Ok(())
    })
    .unwrap();
    assert_ne!(plain, on);
    assert!(summary.assumptions.truth_forces.iter().any(|f| f.starts_with("solar radiation pressure")));
    assert_eq!(summary.assumptions.truth_torques, vec!["solar radiation pressure (conical shadow)".to_string()]);
    let refused = |edit: &dyn Fn(&mut ScenarioFile)| {
        let mut f = common::preset_file(Preset::FormationKeeping, |_| {});
        edit(&mut f);
        ffsim::scenario::validate(f, "t").unwrap_err()
    };
    let e = refused(&|f| f.environment.srp = Some(ModelSwitch::default()));
    assert_eq!(e.key, "environment.srp");
    let e = refused(&|f| {
        with_panels(f);
        f.deputies[0].spacecraft.as_mut().unwrap().panels[2].diffuse = Some(0.9);
    });
    assert_eq!(e.key, "deputy[0].spacecraft.panel[2].diffuse");
    let e = refused(&|f| {
        with_panels(f);
        f.deputies[0].spacecraft.as_mut().unwrap().panels[6].normal_body = vec![0.0; 3];
    });
    assert_eq!(e.key, "deputy[0].spacecraft.panel[6].normal_body");
}
