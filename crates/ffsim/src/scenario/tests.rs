use super::*;

const MINIMAL: &str = r#"
epoch_utc = "2026-03-20T12:00:00"
duration_s = 600.0
output_interval_s = 60.0
[chief.orbit]
semi_major_axis_km = 7000.0
eccentricity = 0.01
inclination_deg = 51.6
[chief.spacecraft]
mass_kg = 100.0
inertia_kg_m2 = [[10.0, 0.0, 0.0], [0.0, 12.0, 0.0], [0.0, 0.0, 14.0]]
[[deputy]]
position_hill_m = [0.0, 100.0, 0.0]
velocity_hill_m_s = [0.0, 0.0, 0.0]
"#;

fn error_of(text: &str) -> ScenarioError {
    Scenario::from_toml(text, "test.toml").expect_err("the scenario should be rejected")
}

/// `MINIMAL` with `from` replaced by `to` (which must occur once).
fn edited(from: &str, to: &str) -> String {
    assert_eq!(MINIMAL.matches(from).count(), 1, "{from:?} must occur once");
    MINIMAL.replace(from, to)
}

#[test]
fn embedded_default_is_valid() {
    let s = Scenario::from_toml(DEFAULT_SCENARIO_TOML, DEFAULT_SCENARIO_SOURCE).unwrap();
    assert_eq!(s.name, "leo-formation-keeping");
    assert!(s.deputies[0].control.is_some(), "the default is the controlled sample mission");
    assert_eq!(s.deputies.len(), 1);
}

#[test]
fn minimal_scenario_gets_documented_defaults() {
    let s = Scenario::from_toml(MINIMAL, "test.toml").unwrap();
    assert_eq!(s.name, "scenario");
    assert_eq!(s.gravity, GravityModel::Zonal { degree: 6 });
    match s.integrator {
        Method::PrinceDormand87(tol) => {
            assert_eq!(tol.relative, DEFAULT_RELATIVE_TOLERANCE);
            assert_eq!(tol.absolute, DEFAULT_ABSOLUTE_TOLERANCE);
        }
        other => panic!("default integrator is {other:?}"),
    }
    assert_eq!(s.deputies[0].name, "deputy1");
    assert_eq!(s.deputies[0].spacecraft, s.chief.spacecraft);
    assert_eq!(s.chief.attitude.reference, AttitudeReference::Hill);
    assert!((s.chief.elements.p - 7.0e6 * (1.0 - 1e-4)).abs() < 1e-6);
    assert_eq!(s.chief.elements.raan, 0.0);
}

#[test]
fn perigee_and_apogee_altitudes_give_a_and_e() {
    let text = edited(
        "semi_major_axis_km = 7000.0\neccentricity = 0.01",
        "perigee_altitude_km = 600.0\napogee_altitude_km = 60530.0",
    );
    let s = Scenario::from_toml(&text, "p3.toml").unwrap();
    let rp = crate::astro::constants::R_EARTH + 600e3;
    let ra = crate::astro::constants::R_EARTH + 60530e3;
    let e = (ra - rp) / (ra + rp);
    assert!((s.chief.elements.e - e).abs() < 1e-15);
    assert!((s.chief.elements.p / (1.0 + e) - rp).abs() < 1e-6);
}

#[test]
fn unknown_key_is_named_with_its_path() {
    let e = error_of(&edited("mass_kg = 100.0", "mass_kg = 100.0\ncolour = \"red\""));
    assert_eq!(e.source_name, "test.toml");
    assert_eq!(e.key, "chief.spacecraft.colour");
    assert!(e.detail.contains("unknown field `colour`"), "{e}");
}

#[test]
fn wrong_type_is_named_with_its_path() {
    let e = error_of(&edited("duration_s = 600.0", "duration_s = \"ten minutes\""));
    assert_eq!(e.key, "duration_s", "{e}");
    assert!(e.detail.contains("invalid type"), "{e}");
    let e = error_of(&edited("position_hill_m = [0.0, 100.0, 0.0]", "position_hill_m = [0.0, 100.0]"));
    assert_eq!(e.key, "deputy[0].position_hill_m", "{e}");
}

#[test]
fn missing_key_is_reported() {
    let e = error_of(&edited("duration_s = 600.0\n", ""));
    assert!(e.detail.contains("missing field `duration_s`"), "{e}");
}

#[test]
fn bad_values_name_key_value_and_expectation() {
    let cases = [
        ("mass_kg = 100.0", "mass_kg = -5.0", "chief.spacecraft.mass_kg", "-5"),
        ("eccentricity = 0.01", "eccentricity = 1.2", "chief.orbit.eccentricity", "closed"),
        ("eccentricity = 0.01", "eccentricity = 1.0", "chief.orbit.eccentricity", "e < 1"),
        ("duration_s = 600.0", "duration_s = 0.0", "duration_s", "positive"),
        ("duration_s = 600.0", "duration_s = nan", "duration_s", "finite"),
        ("inclination_deg = 51.6", "inclination_deg = 200.0", "chief.orbit.inclination_deg", "180"),
        ("semi_major_axis_km = 7000.0", "semi_major_axis_km = 6000.0", "chief.orbit", "surface"),
        ("[0.0, 12.0, 0.0]", "[0.0, -12.0, 0.0]", "chief.spacecraft.inertia_kg_m2", "positive definite"),
        ("[0.0, 12.0, 0.0]", "[0.5, 12.0, 0.0]", "chief.spacecraft.inertia_kg_m2", "not symmetric"),
        ("epoch_utc = \"2026-03-20T12:00:00\"", "epoch_utc = \"yesterday\"", "epoch_utc", "ISO 8601"),
    ];
    for (from, to, key, needle) in cases {
        let e = error_of(&edited(from, to));
        assert_eq!(e.key, key, "{to}: {e}");
        assert!(e.to_string().contains(needle), "{to}: {e}");
        assert!(e.to_string().starts_with("test.toml: "), "{e}");
    }
}

#[test]
fn integrator_settings_must_match_the_method() {
    let e = error_of(&format!("{MINIMAL}\n[integrator]\nmethod = \"rk4\"\n"));
    assert_eq!(e.key, "integrator.step_s", "{e}");
    let e = error_of(&format!("{MINIMAL}\n[integrator]\nmethod = \"rk4\"\nstep_s = 1.0\nrelative_tolerance = 1e-9\n"));
    assert_eq!(e.key, "integrator.relative_tolerance", "{e}");
    let e = error_of(&format!("{MINIMAL}\n[integrator]\nmethod = \"dp54\"\nstep_s = 1.0\n"));
    assert_eq!(e.key, "integrator.step_s", "{e}");
    let e = error_of(&format!("{MINIMAL}\n[integrator]\nmethod = \"euler\"\n"));
    assert_eq!(e.key, "integrator.method", "{e}");
    let s = Scenario::from_toml(&format!("{MINIMAL}\n[integrator]\nmethod = \"rk4\"\nstep_s = 2.0\n"), "t").unwrap();
    assert_eq!(s.integrator, Method::Rk4 { step: 2.0 });
    // Steps below a microsecond, and a largest step that cannot reach the
    // next output within the step budget.
    let e = error_of(&format!("{MINIMAL}\n[integrator]\nmethod = \"rk4\"\nstep_s = 1e-9\n"));
    assert_eq!(e.key, "integrator.step_s", "{e}");
    assert!(e.detail.contains("a step of at least 1e-6 s"), "{e}");
    let e = error_of(&format!("{MINIMAL}\n[integrator]\nmethod = \"dp54\"\ninitial_step_s = 1e-300\n"));
    assert_eq!(e.key, "integrator.initial_step_s", "{e}");
    let e = error_of(&format!(
        "{MINIMAL}\n[integrator]\nmethod = \"dp87\"\nmax_step_s = 1e-3\n[safety]\nmax_steps_per_output = 1000\n"
    ));
    assert_eq!(e.key, "integrator.max_step_s", "{e}");
    assert!(e.detail.contains("6.000e4 steps per output interval"), "{e}");
}

#[test]
fn deputy_names_are_checked_and_unique() {
    let second =
        "\n[[deputy]]\nname = \"deputy1\"\nposition_hill_m = [1.0, 0.0, 0.0]\nvelocity_hill_m_s = [0.0, 0.0, 0.0]\n";
    let e = error_of(&format!("{MINIMAL}{second}"));
    assert_eq!(e.key, "deputy[1].name", "{e}");
    let e = error_of(&edited("[[deputy]]\n", "[[deputy]]\nname = \"a,b\"\n"));
    assert_eq!(e.key, "deputy[0].name", "{e}");
    let long = "x".repeat(300);
    let e = error_of(&edited("[[deputy]]\n", &format!("[[deputy]]\nname = \"{long}\"\n")));
    assert!(e.detail.contains("1 to 100 letters") && e.detail.contains("…") && e.detail.len() < 250, "{e}");
    let e = error_of(&edited("[[deputy]]\n", &format!("[[deputy]]\nname = \"{}\"\n", &long[..101])));
    assert_eq!(e.key, "deputy[0].name", "{e}");
    Scenario::from_toml(&edited("[[deputy]]\n", &format!("[[deputy]]\nname = \"{}\"\n", &long[..100])), "t").unwrap();
}

#[test]
fn gravity_degree_is_checked() {
    let e = error_of(&format!("{MINIMAL}\n[gravity]\nmodel = \"zonal\"\ndegree = 9\n"));
    assert_eq!(e.key, "gravity.degree", "{e}");
    let e = error_of(&format!("{MINIMAL}\n[gravity]\nmodel = \"j2\"\ndegree = 3\n"));
    assert_eq!(e.key, "gravity.degree", "{e}");
    let s = Scenario::from_toml(&format!("{MINIMAL}\n[gravity]\nmodel = \"point_mass\"\n"), "t").unwrap();
    assert_eq!(s.gravity, GravityModel::PointMass);
}

#[test]
fn unreadable_file_is_an_error() {
    let e = Scenario::from_file(Path::new("/nonexistent/scenario.toml")).unwrap_err();
    assert!(e.to_string().contains("cannot read"), "{e}");
    // A folder or a device is not read; nor is a file of more than 16 MiB.
    let e = Scenario::from_file(&std::env::temp_dir()).unwrap_err();
    assert!(e.to_string().contains("not a regular file"), "{e}");
    if Path::new("/dev/zero").exists() {
        let e = Scenario::from_file(Path::new("/dev/zero")).unwrap_err();
        assert!(e.to_string().contains("not a regular file"), "{e}");
    }
    let big = std::env::temp_dir().join(format!("ffsim-big-{}.toml", std::process::id()));
    let file = std::fs::File::create(&big).unwrap();
    file.set_len(super::MAX_FILE_BYTES + 1).unwrap();
    let e = Scenario::from_file(&big).unwrap_err();
    std::fs::remove_file(&big).unwrap();
    assert!(e.to_string().contains("16777217 bytes, above the 16777216 bytes"), "{e}");
}

/// Hostile values found by a review, each refused with its key and real
/// cause (not truncated, not misreported).
#[test]
fn hostile_values_are_refused_with_their_cause() {
    let cases = [
        // A fourth number used to be dropped silently.
        (
            "position_hill_m = [0.0, 100.0, 0.0]",
            "position_hill_m = [0.0, 100.0, 0.0, 4.0]",
            "deputy[0].position_hill_m",
            "expected 3",
        ),
        (
            "inertia_kg_m2 = [[10.0, 0.0, 0.0], [0.0, 12.0, 0.0], [0.0, 0.0, 14.0]]",
            "inertia_kg_m2 = [[10.0, 0.0, 0.0, 0.0], [0.0, 12.0, 0.0], [0.0, 0.0, 14.0]]",
            "chief.spacecraft.inertia_kg_m2[0]",
            "expected 3",
        ),
        (
            "inertia_kg_m2 = [[10.0, 0.0, 0.0], [0.0, 12.0, 0.0], [0.0, 0.0, 14.0]]",
            "inertia_kg_m2 = [[10.0, 0.0, 0.0], [0.0, 12.0, 0.0], [0.0, 0.0, 14.0], [0.0, 0.0, 0.0]]",
            "chief.spacecraft.inertia_kg_m2",
            "expected 3 rows",
        ),
        // "set-up: chief orbit is rectilinear" with no key, before.
        ("semi_major_axis_km = 7000.0", "semi_major_axis_km = 1e300", "chief.orbit.semi_major_axis_km", "Hill sphere"),
        ("semi_major_axis_km = 7000.0", "semi_major_axis_km = 5e6", "chief.orbit.semi_major_axis_km", "Hill sphere"),
    ];
    for (from, to, key, needle) in cases {
        let e = error_of(&edited(from, to));
        assert_eq!(e.key, key, "{to}: {e}");
        assert!(e.detail.contains(needle), "{to}: {e}");
    }
    // "tolerance too tight" for a tolerance of 1e6, before.
    let e = error_of(&format!("{MINIMAL}\n[integrator]\nmethod = \"dp87\"\nrelative_tolerance = 1e6\n"));
    assert_eq!(e.key, "integrator.relative_tolerance", "{e}");
    assert!(e.detail.contains("between 1e-15 and 1e-3"), "{e}");
    let e = error_of(&format!("{MINIMAL}\n[integrator]\nmethod = \"dp54\"\nabsolute_tolerance = 1e-30\n"));
    assert_eq!(e.key, "integrator.absolute_tolerance", "{e}");
    let e = error_of(&format!("{MINIMAL}[deputy.attitude]\nmrp = [0.1, 0.2]\n"));
    assert_eq!(e.key, "deputy[0].attitude.mrp", "{e}");
    // A huge but well-formed inertia is accepted (it was "not symmetric").
    let s = Scenario::from_toml(
        &edited(
            "inertia_kg_m2 = [[10.0, 0.0, 0.0], [0.0, 12.0, 0.0], [0.0, 0.0, 14.0]]",
            "inertia_kg_m2 = [[1e300, 0.0, 0.0], [0.0, 1.2e300, 0.0], [0.0, 0.0, 1.4e300]]",
        ),
        "t",
    )
    .unwrap();
    assert_eq!(s.chief.spacecraft.inertia_kg_m2[(2, 2)], 1.4e300);
}

/// `[safety]`: documented defaults, each key checked.
#[test]
fn safety_defaults_and_checks() {
    let s = Scenario::from_toml(MINIMAL, "t").unwrap();
    assert_eq!(s.safety.keep_out_radius_m, DEFAULT_KEEP_OUT_RADIUS_M);
    assert_eq!(s.safety.max_angular_rate_rad_s, DEFAULT_MAX_ANGULAR_RATE_RAD_S);
    assert_eq!(s.safety.max_range_m, DEFAULT_MAX_RANGE_M);
    assert_eq!(s.safety.max_steps_per_output, DEFAULT_MAX_STEPS_PER_OUTPUT);
    assert_eq!(s.safety.max_output_rows, DEFAULT_MAX_OUTPUT_ROWS);
    assert_eq!(s.safety.max_ticks, DEFAULT_MAX_TICKS);
    assert_eq!(s.safety.max_wall_s, None);
    let e = error_of(&format!("{MINIMAL}\n[safety]\nmax_ticks = 0\n"));
    assert_eq!(e.key, "safety.max_ticks", "{e}");
    let e = error_of(&format!("{MINIMAL}\n[safety]\nmax_wall_s = -1.0\n"));
    assert_eq!(e.key, "safety.max_wall_s", "{e}");
    // The initial state against the limits: a deputy inside the keep-out
    // radius, beyond the range, or spinning beyond the rate limit.
    let e = error_of(&edited("position_hill_m = [0.0, 100.0, 0.0]", "position_hill_m = [0.0, 1.0, 0.0]"));
    assert_eq!(e.key, "deputy[0].position_hill_m", "{e}");
    assert!(e.detail.contains("keep_out_radius_m"), "{e}");
    let e = error_of(&edited("position_hill_m = [0.0, 100.0, 0.0]", "position_hill_m = [0.0, 2e5, 0.0]"));
    assert!(e.detail.contains("max_range_m"), "{e}");
    let e = error_of(&format!("{MINIMAL}[deputy.attitude]\nangular_velocity_deg_s = [90.0, 0.0, 0.0]\n"));
    assert_eq!(e.key, "deputy[0].attitude.angular_velocity_deg_s", "{e}");
    let e = error_of(&edited(
        "[chief.spacecraft]",
        "[chief.attitude]\nangular_velocity_deg_s = [0.0, 0.0, 60.0]\n[chief.spacecraft]",
    ));
    assert_eq!(e.key, "chief.attitude.angular_velocity_deg_s", "{e}");
    // Under the ground (the chief is at perigee, 552 km up over the
    // equator), or on another orbit.
    let far = |position: &str| {
        format!("{}\n[safety]\nmax_range_m = 1e7\n", edited("position_hill_m = [0.0, 100.0, 0.0]", position))
    };
    let e = error_of(&far("position_hill_m = [-600e3, 0.0, 0.0]"));
    assert_eq!(e.key, "deputy[0].position_hill_m", "{e}");
    assert!(e.detail.contains("48.136 km") && e.detail.contains("km below the Earth's surface"), "{e}");
    Scenario::from_toml(&far("position_hill_m = [-500e3, 0.0, 0.0]"), "test.toml").unwrap();
    let e = error_of(&edited("velocity_hill_m_s = [0.0, 0.0, 0.0]", "velocity_hill_m_s = [0.0, 2e4, 0.0]"));
    assert_eq!(e.key, "deputy[0].velocity_hill_m_s", "{e}");
    assert!(e.detail.contains("at most 10000 m/s"), "{e}");
}
