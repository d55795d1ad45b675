use super::igrf::{to_spherical, Igrf};
use super::*;
use crate::astro::time::{parse_utc, tt_seconds_past_j2000};
use serde_json::Value;

fn fixture() -> Value {
    serde_json::from_str(include_str!("../../../tests/data/igrf14.json")).unwrap()
}

#[test]
fn igrf14_matches_ppigrf_to_a_picotesla() {
    // ppigrf 2.1.0 (tools/reference/gen_igrf.py): 64 points, 1900–2030,
    // surface to 45 000 km, next to both poles.
    let mut worst: f64 = 0.0;
    for case in fixture()["cases"].as_array().unwrap() {
        let f = |k: &str| case[k].as_f64().unwrap();
        let tt = tt_seconds_past_j2000(&parse_utc(case["epoch_utc"].as_str().unwrap()).unwrap());
        let (r, theta, phi) = (f("r"), f("colatitude"), f("longitude"));
        let position = r * Vector3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
        let b = MagneticModel::Igrf14.field_ecef(&position, tt).unwrap();
        let got = to_spherical(&b, theta, phi);
        for (g, want) in got.iter().zip([f("b_r"), f("b_theta"), f("b_phi")]) {
            worst = worst.max((g - want).abs());
        }
        // ppigrf's time axis skips leap seconds: ≤ 4 s in a 5-year interval.
        assert!((Igrf::shipped().decimal_year(tt) - f("decimal_year")).abs() < 2e-7, "{}", case["epoch_utc"]);
    }
    // The issue asks ≤ 1 nT; the leap seconds ppigrf's time axis ignores
    // (≤ 1 s in 5 years) move B by far less than this bound.
    assert!(worst <= 1e-12, "worst {worst:e} T");
}

#[test]
fn the_dipole_is_the_degree_one_part_of_igrf() {
    let tt = tt_seconds_past_j2000(&parse_utc("2024-03-20T12:00:00").unwrap());
    let igrf = Igrf::shipped();
    let [g10, g11, h11] = igrf.dipole_coefficients(tt).unwrap();
    // IGRF-14 2025.0: g₁⁰ = −29 350.0, g₁¹ = −1 410.3, h₁¹ = 4 545.5 nT (its table).
    assert!((g10 + 29_350.0).abs() < 30.0 && (g11 + 1_410.3).abs() < 30.0 && (h11 - 4_545.5).abs() < 30.0);
    // The closed form equals the Pines sum truncated to degree 1.
    let s3 = 3f64.sqrt();
    let mut c = vec![0.0; 3];
    let mut s = vec![0.0; 3];
    (c[1], c[2], s[2]) = (g10 / s3, g11 / s3, h11 / s3);
    let r2 = IGRF_RADIUS_M * IGRF_RADIUS_M;
    let coefficients = crate::env::gravity::gfc::Coefficients::from_triangles("dipole", r2, IGRF_RADIUS_M, 1, c, s);
    let degree_one = crate::env::gravity::harmonics::HarmonicField::new(&coefficients, 1, 1).unwrap().from_degree(1);
    for p in [Vector3::new(7e6, 0.0, 0.0), Vector3::new(1e6, -2e6, 6.5e6), Vector3::new(0.0, 0.0, -4.2e7)] {
        let dipole = MagneticModel::Dipole.field_ecef(&p, tt).unwrap();
        let sum = -degree_one.acceleration(&p) * 1e-9;
        assert!((dipole - sum).norm() <= 1e-13 * dipole.norm(), "{dipole} vs {sum}");
    }
}

#[test]
fn dates_outside_the_model_are_refused() {
    let tt = tt_seconds_past_j2000(&parse_utc("2031-01-01T00:00:00").unwrap());
    let err = MagneticModel::Igrf14.field_ecef(&Vector3::new(7e6, 0.0, 0.0), tt).unwrap_err();
    assert!(err.to_string().contains("1900.0 to 2030.0"), "{err}");
    let last = tt_seconds_past_j2000(&parse_utc("2030-01-01T00:00:00").unwrap());
    assert!(MagneticModel::Igrf14.field_ecef(&Vector3::new(7e6, 0.0, 0.0), last).is_ok());
}

#[test]
fn a_held_field_is_the_blend_at_its_epoch_and_drifts_by_the_secular_variation() {
    let tt = tt_seconds_past_j2000(&parse_utc("2026-03-20T12:00:00").unwrap());
    let p = Vector3::new(3e6, -4e6, 4.6e6);
    for model in [MagneticModel::Igrf14, MagneticModel::Dipole] {
        let held = HeldField::at(model, tt).unwrap();
        let exact = model.field_ecef(&p, tt).unwrap();
        assert!((held.field_ecef(&p) - exact).norm() <= 1e-12 * exact.norm(), "{model:?}");
        // Ten days later the held field is off by ten days of secular
        // variation: 2.7 nT here, below the 0.4 nT/day bound of the docs.
        let later = model.field_ecef(&p, tt + 10.0 * 86_400.0).unwrap();
        let drift = (held.field_ecef(&p) - later).norm();
        assert!(drift > 0.0 && drift < 4e-9, "{model:?}: {drift:e} T");
    }
}
