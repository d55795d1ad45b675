use super::*;
use serde_json::Value;

fn fixture() -> Value {
    serde_json::from_str(include_str!("../../../tests/data/atmosphere.json")).unwrap()
}

fn vector(v: &Value) -> Vector3<f64> {
    Vector3::from_iterator(v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
}

#[test]
fn harris_priester_matches_orekit() {
    // Orekit 13.1.9 HarrisPriester.getDensity (tools/reference/gen_atmosphere.py):
    // 30 cases, n = 2, 4, 6, 100–1000 km, bulge apex and antipode, poles.
    let mut worst: f64 = 0.0;
    for case in fixture()["harris_priester"]["cases"].as_array().unwrap() {
        let n = case["cosine_exponent"].as_f64().unwrap();
        let rho = harris_priester::density(&vector(&case["r_ecef"]), &vector(&case["sun_ecef"]), n);
        let want = case["rho"].as_f64().unwrap();
        worst = worst.max((rho / want - 1.0).abs());
    }
    assert!(worst <= 1e-12, "worst relative {worst:e}");
}

#[test]
fn exponential_matches_vallado_table_8_4() {
    let mut worst: f64 = 0.0;
    for case in fixture()["exponential"]["cases"].as_array().unwrap() {
        let rho = exponential::density_at_altitude(case["altitude"].as_f64().unwrap());
        worst = worst.max((rho / case["rho"].as_f64().unwrap() - 1.0).abs());
    }
    assert!(worst <= 1e-13, "worst relative {worst:e}");
    // Sea level is 1.225 kg/m³; the table's bands meet to within 0.15 %
    // (its rounded scale heights; worst at 25 km).
    assert_eq!(exponential::density_at_altitude(0.0), 1.225);
    for h in [25e3, 30e3, 100e3, 150e3, 350e3, 700e3, 1000e3] {
        let (below, above) = (exponential::density_at_altitude(h - 1e-6), exponential::density_at_altitude(h));
        assert!((below / above - 1.0).abs() < 1.5e-3, "{h}: {below} vs {above}");
    }
}

#[test]
fn nrlmsise00_matches_the_reference_c_code() {
    // nrlmsise00 0.1.2 (Brodowski's C, gtd7d d[5]) via tools/reference/gen_atmosphere.py:
    // 60 cases, 100–1000 km, all latitudes, F10.7 74–248, Ap 0–100; pymsis
    // (Fortran, single precision) agrees to 1.4e-6.
    let mut worst: f64 = 0.0;
    for case in fixture()["nrlmsise00"]["cases"].as_array().unwrap() {
        let f = |k: &str| case[k].as_f64().unwrap();
        let weather = space_weather::SpaceWeather { f107: f("f107"), f107a: f("f107a"), ap: f("ap") };
        let doy = case["doy"].as_i64().unwrap() as i32;
        let rho = nrlmsise::density_at(doy, f("sec"), f("latitude"), f("longitude"), f("altitude"), &weather);
        worst = worst.max((rho / f("rho") - 1.0).abs());
    }
    // The issue asks 1e-4; the port reproduces the C code to round-off.
    assert!(worst <= 1e-12, "worst relative {worst:e}");
}
