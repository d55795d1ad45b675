use super::*;
use crate::astro::time::{parse_utc, tai_minus_utc_s, tt_seconds_past_j2000};
use serde_json::Value;

fn fixture() -> Value {
    serde_json::from_str(include_str!("../../../tests/data/earth_rotation.json")).unwrap()
}

fn matrix(v: &Value) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| v[i][j].as_f64().unwrap())
}

/// TT and UT1 seconds past J2000 of a fixture case.
fn times(case: &Value) -> (f64, f64) {
    let epoch = parse_utc(case["epoch_utc"].as_str().unwrap()).unwrap();
    let tt = tt_seconds_past_j2000(&epoch);
    (tt, tt - TT_MINUS_TAI_S - tai_minus_utc_s(&epoch) + case["ut1_utc"].as_f64().unwrap())
}

/// The largest rotation angle between two matrices, rad (small-angle).
fn angle_between(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    (a * b.transpose() - Matrix3::identity()).abs().max()
}

#[test]
fn cip_series_match_erfa_xy06_and_s06() {
    // pyerfa 2.0.1.5 (tools/reference/gen_earth_rotation.py), 40 epochs 1975–2050.
    for case in fixture()["cases"].as_array().unwrap() {
        let (tt, _) = times(case);
        let [x, y, s] = cip::xys(tt / CENTURY_S);
        for (got, key) in [(x, "x"), (y, "y"), (s, "s")] {
            let want = case[key].as_f64().unwrap();
            assert!((got - want).abs() <= 1e-15, "{} {key}: {got:e} vs {want:e}", case["epoch_utc"]);
        }
    }
}

#[test]
fn gcrf_to_itrf_matches_erfa_c2t06a() {
    // The bound is 1″ (4.8e-6 rad). ERFA's c2t06a takes X, Y from the
    // full precession–nutation matrix, 7e-12 rad from the tab5.2 series this
    // code sums; built from the series (`_xy06`) the matrices agree to 1e-14.
    let (mut worst, mut worst_series): (f64, f64) = (0.0, 0.0);
    for case in fixture()["cases"].as_array().unwrap() {
        let (tt, ut1) = times(case);
        let f = |k: &str| case[k].as_f64().unwrap();
        let m = gcrf_to_itrf(tt, ut1, f("xp"), f("yp"));
        worst = worst.max(angle_between(&m, &matrix(&case["gcrf_to_itrf"])));
        worst_series = worst_series.max(angle_between(&m, &matrix(&case["gcrf_to_itrf_xy06"])));
        // UT1 as one f64 of seconds past J2000 resolves 1.2e-7 s, 9e-12 rad of ERA.
        assert!((earth_rotation_angle(ut1) - f("era")).abs() < 2e-11, "{}", case["epoch_utc"]);
    }
    eprintln!("vs c2t06a {worst:e} rad, vs the series' matrix {worst_series:e} rad");
    assert!(worst <= 3e-11, "vs c2t06a: {worst:e} rad");
    assert!(worst_series <= 2e-11, "vs the series' own matrix: {worst_series:e} rad");
}

#[test]
fn the_eop_table_interpolates_as_iers_says() {
    // Linear between daily rows (the fixture computed it from the same CSV
    // in exact decimals); with its EOP the run's matrix matches c2t06a.
    let table = EopTable::shipped();
    for case in fixture()["eop_cases"].as_array().unwrap() {
        let epoch = parse_utc(case["epoch_utc"].as_str().unwrap()).unwrap();
        let tt = tt_seconds_past_j2000(&epoch);
        let eop = table.at(tt - TT_MINUS_TAI_S).unwrap();
        let f = |k: &str| case[k].as_f64().unwrap();
        let ut1_utc = eop.ut1_minus_tai_s + tai_minus_utc_s(&epoch);
        assert!((ut1_utc - f("ut1_utc")).abs() < 1e-9, "{}: {ut1_utc} vs {}", case["epoch_utc"], f("ut1_utc"));
        assert!((eop.xp_rad - f("xp")).abs() < 1e-14 && (eop.yp_rad - f("yp")).abs() < 1e-14);
        let run = EarthOrientation::for_run(tt - 3600.0, 7200.0, EopSource::Table(table)).unwrap();
        let m = run.gcrf_to_itrf(tt);
        assert!(angle_between(&m, &matrix(&case["gcrf_to_itrf"])) < 2e-11, "{}", case["epoch_utc"]);
    }
    let far = tt_seconds_past_j2000(&parse_utc("2090-01-01T00:00:00").unwrap());
    let err = EarthOrientation::for_run(far, 10.0, EopSource::Table(table)).unwrap_err();
    assert!(err.to_string().contains("1962-01-01"), "{err}");
}

#[test]
fn sampled_series_reproduce_the_full_evaluation() {
    // Cubic interpolation of X, Y, s every 3 h over ten days: within 1 µas
    // (4.8e-12 rad) of the series anywhere, and so is the whole matrix.
    let start = tt_seconds_past_j2000(&parse_utc("2026-06-01T00:00:00").unwrap());
    let run = EarthOrientation::for_run(start, 10.0 * 86_400.0, EopSource::ZERO).unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..400 {
        let tt = start + k as f64 * 2_161.3;
        let [x, y, s] = cip::xys(tt / CENTURY_S);
        let [xi, yi, si] = run.xys(tt);
        worst = worst.max((x - xi).abs()).max((y - yi).abs()).max((s - si).abs());
    }
    assert!(worst < 4.8e-12, "interpolation error {worst:e} rad");
    // Past the sampled span the series are evaluated in full, not extrapolated.
    let late = start + 30.0 * 86_400.0;
    assert_eq!(run.xys(late), cip::xys(late / CENTURY_S));
}

#[test]
fn constant_ut1_utc_steps_with_the_leap_second() {
    // Across 2016-12-31T23:59:60 UTC: UT1 − TAI drops by the inserted second.
    let start = tt_seconds_past_j2000(&parse_utc("2016-12-31T12:00:00").unwrap());
    let run = EarthOrientation::for_run(
        start,
        86_400.0,
        EopSource::Constant { ut1_minus_utc_s: 0.3, xp_rad: 0.0, yp_rad: 0.0 },
    )
    .unwrap();
    let before = run.eop(start + 3600.0).ut1_minus_tai_s;
    let after = run.eop(start + 80_000.0).ut1_minus_tai_s;
    assert_eq!((before, after), (0.3 - 36.0, 0.3 - 37.0));
}

#[test]
fn the_angular_velocity_is_the_pole_of_itrf() {
    let start = tt_seconds_past_j2000(&parse_utc("2026-06-01T00:00:00").unwrap());
    let run = EarthOrientation::for_run(start, 60.0, EopSource::ZERO).unwrap();
    // dM/dt Mᵀ = −[ω_ITRF ×]: the rotation angle's rate (1.002 737 811 9 turns
    // per UT1 day) about the pole, plus precession–nutation's 50″/yr (1e-11 rad/s).
    // (Central differences over ±2 s: truncation (ωh)²/6 = 2.6e-13 rad/s,
    // the f64 time argument's 9e-12 rad of rounding 2e-12 rad/s.)
    let h = 2.0;
    let d = (run.gcrf_to_itrf(start + h) - run.gcrf_to_itrf(start - h)) / (2.0 * h);
    let w = -d * run.gcrf_to_itrf(start).transpose();
    let omega_itrf = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
    let nominal = TAU * 1.002_737_811_911_354_5 / 86_400.0;
    assert!((omega_itrf.z - nominal).abs() < 5e-12 && omega_itrf.xy().norm() < 1.5e-11, "{omega_itrf}");
    // IERS Table 1.1 rounds the rate to 7.292 115e-5 rad/s: 2.0e-8 below it.
    assert!((EARTH_ANGULAR_VELOCITY / nominal - 1.0).abs() < 2.1e-8);
}
