use super::*;
use serde_json::json;

const MU: f64 = 3.986_004_418e14;

fn ok(line: Value) -> Value {
    let (value, success) = answer(&line.to_string());
    assert!(success, "{line} -> {value}");
    value
}

fn fails(line: &str) -> String {
    let (value, success) = answer(line);
    assert!(!success, "{line} -> {value}");
    value["error"].as_str().unwrap().to_string()
}

fn vec3(v: &Value) -> [f64; 3] {
    [v[0].as_f64().unwrap(), v[1].as_f64().unwrap(), v[2].as_f64().unwrap()]
}

#[test]
fn kepler_answers_every_conic() {
    // Vallado (4th ed.) example 2-1.
    let out = ok(json!({"model": "kepler", "e": 0.4, "M": 235.4_f64.to_radians()}));
    assert!((out["E"].as_f64().unwrap().to_degrees() - 220.512_074_767_522).abs() < 1e-9);
    let hyper = ok(json!({"model": "kepler", "e": 2.5, "M": 300.0}));
    let f = hyper["F"].as_f64().unwrap();
    assert!((2.5 * f.sinh() - f - 300.0).abs() < 1e-12, "{hyper}");
    assert!(hyper.get("E").is_none());
    let para = ok(json!({"model": "kepler", "e": 1.0, "M": 0.5}));
    let d = para["D"].as_f64().unwrap();
    assert!((d + d * d * d / 3.0 - 0.5).abs() < 1e-15);
}

#[test]
fn coe2rv_rv2coe_and_propagate_agree() {
    let elements = json!({"model": "coe2rv", "mu": MU, "p": 8.0e6, "e": 0.2, "i": 0.9, "raan": 1.0, "argp": 2.0, "nu": 0.5, "id": 7});
    let rv = ok(elements);
    assert_eq!(rv["id"], 7, "extra keys are echoed");
    let coe = ok(json!({"model": "rv2coe", "mu": MU, "r": rv["r"], "v": rv["v"]}));
    for (key, expected) in [("p", 8.0e6), ("e", 0.2), ("i", 0.9), ("raan", 1.0), ("argp", 2.0), ("nu", 0.5)] {
        let got = coe[key].as_f64().unwrap();
        assert!((got - expected).abs() <= 1e-9 * expected, "{key}: {got}");
    }
    let a = coe["a"].as_f64().unwrap();
    assert!((a - 8.0e6 / (1.0 - 0.04)).abs() < 1e-6);
    let period = 2.0 * std::f64::consts::PI * (a.powi(3) / MU).sqrt();
    let back = ok(json!({"model": "propagate", "mu": MU, "r": rv["r"], "v": rv["v"], "dt": -period}));
    let (r0, r1) = (vec3(&rv["r"]), vec3(&back["r"]));
    let err: f64 = r0.iter().zip(&r1).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
    assert!(err < 1e-6, "one period back: {err} m");
}

#[test]
fn parabola_has_null_semi_major_axis() {
    let rv =
        ok(json!({"model": "coe2rv", "mu": MU, "p": 1.0e7, "e": 1.0, "i": 0.3, "raan": 0.0, "argp": 0.0, "nu": 0.4}));
    let coe = ok(json!({"model": "rv2coe", "mu": MU, "r": rv["r"], "v": rv["v"]}));
    assert!(coe["a"].is_null(), "{coe}");
}

#[test]
fn bad_lines_are_answered_with_an_error() {
    assert!(fails("{not json").contains("invalid JSON"));
    assert!(fails("[1, 2]").contains("expected a JSON object"));
    assert!(fails(r#"{"e": 0.1, "M": 1}"#).contains("missing key \"model\""));
    assert!(fails(r#"{"model": "warp", "id": 1}"#).contains("unknown model \"warp\""));
    assert!(fails(r#"{"model": "kepler", "e": "big", "M": 1}"#).contains("\"e\": expected a finite number"));
    assert!(fails(r#"{"model": "kepler", "e": -0.1, "M": 1}"#).contains("e >= 0"));
    assert!(fails(r#"{"model": "propagate", "mu": 4e14, "r": [1, 2], "v": [0, 0, 0], "dt": 1}"#)
        .contains("3 finite numbers"));
    assert!(fails(r#"{"model": "rv2coe", "mu": 4e14, "r": [7e6, 0, 0], "v": [7e3, 0, 0]}"#).contains("rectilinear"));
    assert!(fails(r#"{"model": "propagate", "mu": -1, "r": [7e6, 0, 0], "v": [0, 7e3, 0], "dt": 1}"#).contains("mu"));
    assert!(fails(r#"{"model": "coe2rv", "mu": 4e14, "p": 7e6, "e": 2.0, "i": 0, "raan": 0, "argp": 0, "nu": 3.0}"#)
        .contains("asymptote"));
    let (value, _) = answer(r#"{"model": "warp", "id": "x"}"#);
    assert_eq!(value["id"], "x", "failed lines echo their tags too");
}

#[test]
fn stream_keeps_going_after_a_failure() {
    let input = "{\"model\":\"kepler\",\"e\":0.1,\"M\":1.0,\"id\":1}\n\n{oops}\n{\"model\":\"kepler\",\"e\":0.1,\"M\":2.0,\"id\":3}\n";
    let mut output = Vec::new();
    let report = run_stream(input.as_bytes(), &mut output).unwrap();
    assert_eq!(report, EvalReport { answered: 3, failed: 1 });
    let lines: Vec<Value> =
        String::from_utf8(output).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 3);
    assert_eq!(lines[0]["id"], 1);
    assert!(lines[1]["error"].is_string());
    assert_eq!(lines[2]["id"], 3);
}

#[test]
fn care_answers_and_reports_no_solution() {
    // Laub (1979) example 1: X = [[2, 1], [1, 2]].
    let out = ok(json!({"model": "care", "A": [[0.0, 1.0], [0.0, 0.0]], "B": [[0.0], [1.0]],
        "Q": [[1.0, 0.0], [0.0, 2.0]], "R": [[1.0]], "id": "laub"}));
    let x = &out["X"];
    for (i, j, expected) in [(0, 0, 2.0), (0, 1, 1.0), (1, 0, 1.0), (1, 1, 2.0)] {
        assert!((x[i][j].as_f64().unwrap() - expected).abs() < 1e-13, "{out}");
    }
    assert!(out["residual"].as_f64().unwrap() < 1e-15);
    assert_eq!(out["id"], "laub");
    let e = fails(r#"{"model": "care", "A": [[0.0]], "B": [[0.0]], "Q": [[0.0]], "R": [[1.0]]}"#);
    assert!(e.contains("stabilis"), "{e}");
    assert!(fails(r#"{"model": "care", "A": [[0.0, 1.0], [0.0]], "B": [[0.0]], "Q": [[0.0]], "R": [[1.0]]}"#)
        .contains("equal-length rows"));
    // Beyond 1000 states: refused at once, not solved for minutes.
    let zeros = |n: usize, m: usize| vec![vec![0.0; m]; n];
    let big =
        json!({"model": "care", "A": zeros(1001, 1001), "B": zeros(1001, 1), "Q": zeros(1001, 1001), "R": [[1.0]]});
    let e = fails(&big.to_string());
    assert!(e.contains("at most 1000 states and inputs"), "{e}");
}

/// Regression: e = 1.5, M = 1e308 hit an `unreachable!` in the hyperbolic
/// solver, a panic that ended the stream. Every finite M is answered now, up
/// to f64::MAX, for every conic (F ≈ ln(2M/e) far out).
#[test]
fn kepler_answers_huge_mean_anomalies() {
    for (e, m) in [(1.5, 1e308), (3.0, 1e308), (3.0, -1e308), (1.0 + f64::EPSILON, f64::MAX), (1e300, -f64::MAX)] {
        let out = ok(json!({"model": "kepler", "e": e, "M": m}));
        let f = out["F"].as_f64().unwrap();
        let asymptote = m.abs().ln() - (0.5 * e).ln();
        assert!((f.abs() - asymptote).abs() < 1e-12 * asymptote && f.signum() == m.signum(), "{out}");
        assert!(out["nu"].is_f64(), "{out}");
    }
    let para = ok(json!({"model": "kepler", "e": 1.0, "M": f64::MAX}));
    assert!(para["D"].as_f64().unwrap() > 8e102 && para["nu"].is_f64(), "{para}");
    let ellipse = ok(json!({"model": "kepler", "e": 0.5, "M": -f64::MAX}));
    assert!((ellipse["E"].as_f64().unwrap() + f64::MAX).abs() <= 0.5 + f64::MAX * f64::EPSILON, "{ellipse}");
    assert!(ellipse["nu"].is_f64(), "{ellipse}");
}

/// Regression: |r0|² or v0² overflowing made `propagate` loop forever.
#[test]
fn propagate_rejects_unrepresentable_states_at_once() {
    let e = fails(r#"{"model": "propagate", "mu": 3.986e14, "r": [1e200, 0, 0], "v": [0, 7.5e3, 0], "dt": 60}"#);
    assert!(e.contains("out of range") && e.contains("|r0|²"), "{e}");
    let e = fails(r#"{"model": "propagate", "mu": 3.986e14, "r": [7e6, 0, 0], "v": [1e160, 0, 0], "dt": 60}"#);
    assert!(e.contains("out of range") && e.contains("v0²"), "{e}");
    // Escape to |r| ~ 1e310 m: the state itself overflows.
    let e = fails(r#"{"model": "propagate", "mu": 1, "r": [1, 0, 0], "v": [0, 1e10, 0], "dt": 1e300}"#);
    assert!(e.contains("overflows"), "{e}");
}

/// Regression: a result with a NaN or an infinity was printed with `null`s
/// and counted as a success.
#[test]
fn non_finite_results_are_errors() {
    // √(μ/p) overflows: v is infinite.
    let e = fails(r#"{"model": "coe2rv", "mu": 1e300, "p": 1e-300, "e": 0.5, "i": 0, "raan": 0, "argp": 0, "nu": 0}"#);
    assert!(e.contains("model \"coe2rv\" produced a non-finite \"v\""), "{e}");
    // h²/μ overflows: p is infinite.
    let e = fails(r#"{"model": "rv2coe", "mu": 1e-300, "r": [7e6, 0, 0], "v": [0, 7e3, 0], "id": 5}"#);
    assert!(e.contains("model \"rv2coe\" produced a non-finite \"p\""), "{e}");
    let input = "{\"model\":\"rv2coe\",\"mu\":1e-300,\"r\":[7e6,0,0],\"v\":[0,7e3,0],\"id\":5}\n";
    let mut output = Vec::new();
    assert_eq!(run_stream(input.as_bytes(), &mut output).unwrap(), EvalReport { answered: 1, failed: 1 });
    let line: Value = serde_json::from_slice(&output).unwrap();
    assert_eq!(line["id"], 5, "{line}");
    assert!(line.get("p").is_none(), "no partial result: {line}");
    // A legitimate null is still a success.
    let rv =
        ok(json!({"model": "coe2rv", "mu": MU, "p": 1.0e7, "e": 1.0, "i": 0.3, "raan": 0.0, "argp": 0.0, "nu": 0.4}));
    assert!(ok(json!({"model": "rv2coe", "mu": MU, "r": rv["r"], "v": rv["v"]}))["a"].is_null());
}

fn stream(input: &[u8], max_line_bytes: usize) -> (EvalReport, Vec<Value>) {
    let mut output = Vec::new();
    let report = run_stream_with_limit(input, &mut output, max_line_bytes).unwrap();
    let lines = String::from_utf8(output).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    (report, lines)
}

/// Regression: a line that was not UTF-8 ended the whole stream (an I/O error
/// from `lines()`). It is answered, and the next lines too; `\r\n` endings and
/// a leading byte-order mark are accepted.
#[test]
fn stream_answers_bytes_that_are_not_utf8() {
    let mut input = b"\xEF\xBB\xBF{\"model\":\"kepler\",\"e\":0.1,\"M\":1.0,\"id\":1}\r\n".to_vec();
    input.extend_from_slice(b"{\"model\":\"kepler\",\"e\":0.1,\"M\":\"\xFF\xFE\",\"id\":2}\r\n");
    input.extend_from_slice(b"\r\n");
    input.extend_from_slice(b"\xC3\n");
    input.extend_from_slice(b"{\"model\":\"kepler\",\"e\":0.1,\"M\":2.0,\"id\":5}");
    let (report, lines) = stream(&input, MAX_LINE_BYTES);
    assert_eq!(report, EvalReport { answered: 4, failed: 2 });
    assert_eq!(lines.len(), 4);
    assert_eq!(lines[0]["id"], 1, "{}", lines[0]);
    assert!(lines[0]["E"].is_f64());
    assert_eq!(lines[1]["error"], "line 2 is not valid UTF-8 (invalid byte at offset 31)");
    assert_eq!(lines[2]["error"], "line 4 is not valid UTF-8 (invalid byte at offset 0)");
    assert_eq!(lines[3]["id"], 5, "the last line needs no line ending");
}

/// A line over the limit is answered with an error and skipped, and the
/// stream goes on.
#[test]
fn stream_skips_overlong_lines() {
    let good = "{\"model\":\"kepler\",\"e\":0.1,\"M\":1.0}";
    let limit = good.len();
    let long = format!("{{\"model\":\"kepler\",\"e\":0.1,\"M\":1.0,\"pad\":\"{}\"}}", "x".repeat(200));
    let input = format!("{good}\r\n{long}\n{good}\n{long}\r\n{good}x\n{good}");
    let (report, lines) = stream(input.as_bytes(), limit);
    assert_eq!(report, EvalReport { answered: 6, failed: 3 });
    let errors: Vec<&str> = lines.iter().filter_map(|l| l["error"].as_str()).collect();
    assert_eq!(
        errors,
        [
            format!("line 2 is longer than {limit} bytes"),
            format!("line 4 is longer than {limit} bytes"),
            format!("line 5 is longer than {limit} bytes"),
        ]
    );
    assert!(lines[0]["E"].is_f64() && lines[2]["E"].is_f64() && lines[5]["E"].is_f64());
}

/// A CAREX record (Abels & Benner 1999) from riccati's fixture, with A, B, Q,
/// R and X_ref parsed from its decimal strings.
fn carex_record(id: &str, par: f64) -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../riccati/tests/data/carex.json");
    let file: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let record = file["records"].as_array().unwrap().iter().find(|r| r["id"] == id && r["par"] == par).unwrap();
    let matrix = |key: &str| -> Value {
        let rows = record[key].as_array().unwrap();
        rows.iter()
            .map(|row| row.as_str().unwrap().split_whitespace().map(|x| x.parse::<f64>().unwrap()).collect::<Value>())
            .collect()
    };
    json!({"A": matrix("A"), "B": matrix("B"), "Q": matrix("Q"), "R": matrix("R"), "X_ref": matrix("X_ref")})
}

/// Regression: `care` rejected CAREX 2.5 (Laub's H∞ example: Q = [[−10.6,
/// −4.8], [−4.8, −1.8]] indefinite at ε = 0.1) although it has the stabilising
/// solution X = [[2, 1], [1, 1]]. An indefinite Q with no stabilising solution
/// is still an error, and so are a non-symmetric Q and an R that is not
/// positive definite.
#[test]
fn care_accepts_an_indefinite_q_with_a_stabilising_solution() {
    let record = carex_record("2.5", 0.1);
    let line = json!({"model": "care", "A": record["A"], "B": record["B"], "Q": record["Q"], "R": record["R"]});
    let out = ok(line);
    let (mut difference, mut reference) = (0.0, 0.0);
    for i in 0..2 {
        for j in 0..2 {
            let x_ref = record["X_ref"][i][j].as_f64().unwrap();
            difference += (out["X"][i][j].as_f64().unwrap() - x_ref).powi(2);
            reference += x_ref * x_ref;
        }
    }
    let relative = (difference / reference).sqrt();
    assert!(relative <= 1e-10, "‖X − X_ref‖/‖X_ref‖ = {relative:e}: {out}");
    assert!(out["residual"].as_f64().unwrap() < 1e-14, "{out}");

    // Scalar X² − 2aX − q = 0 with a = 0, q = −1: no real solution, the
    // Hamiltonian has eigenvalues ±i.
    let e = fails(r#"{"model": "care", "A": [[0.0]], "B": [[1.0]], "Q": [[-1.0]], "R": [[1.0]], "id": "none"}"#);
    assert!(e.contains("no stabilising solution"), "{e}");
    let e = fails(
        r#"{"model": "care", "A": [[0.0, 1.0], [0.0, 0.0]], "B": [[0.0], [1.0]], "Q": [[1.0, 0.5], [0.0, 1.0]], "R": [[1.0]]}"#,
    );
    assert!(e.contains("Q is not symmetric"), "{e}");
    let e = fails(
        r#"{"model": "care", "A": [[0.0, 1.0], [0.0, 0.0]], "B": [[0.0], [1.0]], "Q": [[1.0, 0.0], [0.0, 1.0]], "R": [[-1.0]]}"#,
    );
    assert!(e.contains("R is not symmetric positive definite"), "{e}");
}

/// `sun` and `moon` answer the analytic ephemerides at a UTC epoch (TT
/// taken from it), and refuse a bad epoch with the key.
#[test]
fn sun_and_moon_answer_their_ephemerides() {
    let epoch = "2024-03-20T12:00:00";
    let tt = crate::astro::time::tt_seconds_past_j2000(&crate::astro::time::parse_utc(epoch).unwrap());
    let sun = vec3(&ok(json!({"model": "sun", "epoch_utc": epoch}))["r_gcrf"]);
    assert_eq!(nalgebra::Vector3::from(sun), crate::astro::sun::sun_position(tt));
    let moon = vec3(&ok(json!({"model": "moon", "epoch_utc": epoch}))["r_gcrf"]);
    assert_eq!(nalgebra::Vector3::from(moon), crate::astro::moon::moon_position(tt));
    assert!(fails(r#"{"model":"moon","epoch_utc":"2024-13-40"}"#).contains("epoch_utc"));
    assert!(fails(r#"{"model":"sun","epoch_utc":5}"#).contains("expected a string"));
    assert!(fails(r#"{"model":"sun"}"#).contains("missing key \"epoch_utc\""));
}

/// `shadow`: sunlit, umbra and penumbra by both models; bad inputs refused.
#[test]
fn shadow_answers_both_models() {
    let (re, rs) = (6.378_136_3e6, 6.957e8);
    let sun = [1.496e11, 0.0, 0.0];
    let nu = |model: &str, r: [f64; 3]| {
        ok(json!({"model": "shadow", "shadow_model": model, "r_gcrf": r, "sun_gcrf": sun, "earth_radius": re, "sun_radius": rs}))["nu"]
            .as_f64()
            .unwrap()
    };
    assert_eq!(nu("conical", [7e6, 0.0, 0.0]), 1.0);
    assert_eq!(nu("conical", [-7e6, 0.0, 0.0]), 0.0);
    assert_eq!(nu("cylindrical", [-7e6, 0.0, 0.0]), 0.0);
    // At the cylinder's edge the cone's penumbra is partial.
    let edge = nu("conical", [-7e6, re, 0.0]);
    assert!(edge > 0.0 && edge < 1.0, "{edge}");
    assert_eq!(nu("cylindrical", [-7e6, re * 1.0001, 0.0]), 1.0);
    assert!(fails(r#"{"model":"shadow","shadow_model":"spherical","r_gcrf":[7e6,0,0],"sun_gcrf":[1.5e11,0,0],"earth_radius":6.4e6,"sun_radius":7e8}"#).contains("expected \"conical\""));
    assert!(fails(r#"{"model":"shadow","shadow_model":"conical","r_gcrf":[1e6,0,0],"sun_gcrf":[1.5e11,0,0],"earth_radius":6.4e6,"sun_radius":7e8}"#).contains("outside both"));
}

fn fixture(text: &str) -> Value {
    serde_json::from_str(text).unwrap()
}

/// The environment models answer their fixtures' first cases through the
/// eval line format (the models' own tests cover the whole fixtures).
#[test]
fn environment_models_answer_their_references() {
    let g = fixture(include_str!("../../tests/data/gravity_egm96.json"));
    let case = g["cases"].as_array().unwrap().iter().find(|c| c["degree"] == 20).unwrap();
    let a = vec3(
        &ok(json!({"model": "gravity", "field": "egm96", "degree": 20, "order": 20, "r_ecef": case["r_ecef"]}))
            ["a_ecef"],
    );
    let want = vec3(&case["a_ecef"]);
    let error: f64 = (0..3).map(|i| (a[i] - want[i]).powi(2)).sum::<f64>().sqrt();
    assert!(error <= 1e-14 * want.iter().map(|x| x * x).sum::<f64>().sqrt(), "{a:?} vs {want:?}");

    let e = fixture(include_str!("../../tests/data/earth_rotation.json"));
    let case = e["cases"].as_array().unwrap().iter().find(|c| c["xp"] != 0.0).unwrap();
    let m = ok(json!({"model": "earth_rotation", "epoch_utc": case["epoch_utc"], "ut1_utc": case["ut1_utc"],
        "xp": case["xp"], "yp": case["yp"]}))["gcrf_to_itrf"]
        .clone();
    for i in 0..3 {
        for j in 0..3 {
            let (got, want) = (m[i][j].as_f64().unwrap(), case["gcrf_to_itrf"][i][j].as_f64().unwrap());
            assert!((got - want).abs() < 3e-11, "{i}{j}: {got} vs {want}");
        }
    }

    let b = fixture(include_str!("../../tests/data/igrf14.json"));
    let case = &b["cases"][5];
    let answer = ok(json!({"model": "magnetic", "field": "igrf14", "epoch_utc": case["epoch_utc"], "r": case["r"],
        "colatitude": case["colatitude"], "longitude": case["longitude"]}));
    for key in ["b_r", "b_theta", "b_phi"] {
        assert!((answer[key].as_f64().unwrap() - case[key].as_f64().unwrap()).abs() < 1e-12, "{key}");
    }

    let d = fixture(include_str!("../../tests/data/atmosphere.json"));
    let case = &d["harris_priester"]["cases"][3];
    let rho = ok(json!({"model": "density", "atmosphere": "harris_priester", "r_ecef": case["r_ecef"],
        "sun_ecef": case["sun_ecef"], "cosine_exponent": case["cosine_exponent"]}))["rho"]
        .as_f64()
        .unwrap();
    assert!((rho / case["rho"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    let case = &d["nrlmsise00"]["cases"][7];
    let rho = ok(json!({"model": "density", "atmosphere": "nrlmsise00", "epoch_utc": case["epoch_utc"],
        "latitude": case["latitude"], "longitude": case["longitude"], "altitude": case["altitude"],
        "f107": case["f107"], "f107a": case["f107a"], "ap": case["ap"]}))["rho"]
        .as_f64()
        .unwrap();
    assert!((rho / case["rho"].as_f64().unwrap() - 1.0).abs() < 1e-12, "{rho} vs {}", case["rho"]);
    let rho = ok(json!({"model": "density", "atmosphere": "exponential", "altitude": 400e3}))["rho"].as_f64().unwrap();
    assert!((rho / (3.725e-12 * (-(400.0 - 400.0) / 58.515f64).exp()) - 1.0).abs() < 1e-15);
}

#[test]
fn environment_models_refuse_bad_input() {
    assert!(fails(r#"{"model":"gravity","field":"egm2008","degree":2,"order":0,"r_ecef":[7e6,0,0]}"#).contains("field"));
    assert!(
        fails(r#"{"model":"gravity","field":"egm96","degree":121,"order":0,"r_ecef":[7e6,0,0]}"#).contains("degree")
    );
    assert!(fails(r#"{"model":"gravity","field":"jgm3","degree":4,"order":5,"r_ecef":[7e6,0,0]}"#).contains("order"));
    assert!(fails(r#"{"model":"gravity","field":"egm96","degree":4,"order":4,"r_ecef":[0,0,0]}"#).contains("r_ecef"));
    assert!(fails(r#"{"model":"earth_rotation","epoch_utc":"2024-03-20T12:00:00","ut1_utc":3}"#).contains("ut1_utc"));
    assert!(fails(r#"{"model":"magnetic","field":"igrf14","epoch_utc":"1850-01-01T00:00:00","r":7e6,"colatitude":1,"longitude":0}"#)
        .contains("1900.0 to 2030.0"));
    assert!(fails(r#"{"model":"magnetic","field":"igrf14","epoch_utc":"2020-01-01T00:00:00","r":7e6,"colatitude":4,"longitude":0}"#)
        .contains("colatitude"));
    assert!(fails(r#"{"model":"density","atmosphere":"jacchia","altitude":4e5}"#).contains("atmosphere"));
}
